/* rollsim bench --peer NAME: the same vehicle and release state in rollsim and in a peer engine.
 *
 * Both rates are whole rollovers from release to rest (or the time limit) on one thread, in five
 * batches, the median batch's with the best and worst beside it, as plain `rollsim bench`; the
 * two engines' batches alternate. What a
 * run includes is alike on both sides: rollsim's makes and frees its ODE world, a peer's makes
 * and frees its world (ODE) or data (MuJoCo); what is built once from the scenario (the parsed
 * vehicle; a peer's hull faces or compiled mjModel) is not timed. */
#include "tools/bench_peer.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sim/rollover.h"
#include "tools/cli.h"
#include "tools/peers/peer.h"

enum { BATCHES = 5 };

/* A step-halved outcome is "unchanged" when its quarter-turns, rest orientation and end are the
 * same and its roll distance and duration moved by less than this fraction. */
#define CONVERGED_FRACTION 0.05

typedef struct rate_figures {
    long rollovers;
    double seconds;
    int batches;
    double median, best, worst;   /* rollovers per second */
} rate_figures;

/* One whole rollover; 0, or -1 with err. */
typedef int (*rollover_fn)(void *context, char *err, size_t errlen);

typedef struct rollsim_side {
    const rs_scenario *scenario;
    rs_run run;
} rollsim_side;

typedef struct peer_side {
    const rs_peer_engine *engine;
    void *model;
    rs_peer_outcome outcome;
} peer_side;

static int rollsim_rollover(void *context, char *err, size_t errlen)
{
    rollsim_side *side = context;
    if (rs_simulate(side->scenario, &side->run) == 0) return 0;
    snprintf(err, errlen, "rollsim: %s", side->run.error);
    return -1;
}

static int peer_rollover(void *context, char *err, size_t errlen)
{
    peer_side *side = context;
    return side->engine->simulate(side->model, &side->outcome, err, errlen);
}

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int compare_doubles(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* One engine's timing, batch by batch. */
typedef struct rate_sampler {
    rollover_fn rollover;
    void *context;
    double rates[BATCHES];
    rate_figures figures;
} rate_sampler;

/* One batch: batch_runs rollovers, or (0) as many as fit in seconds (at least one). */
static int time_batch(rate_sampler *sampler, int batch, long batch_runs, double seconds,
                      char *err, size_t errlen)
{
    long in_batch = 0;
    double start = now_seconds(), elapsed = 0.0;
    while (batch_runs ? in_batch < batch_runs : (in_batch == 0 || elapsed < seconds)) {
        if (sampler->rollover(sampler->context, err, errlen) != 0) return -1;
        in_batch++;
        elapsed = now_seconds() - start;
    }
    sampler->rates[batch] = elapsed > 0.0 ? in_batch / elapsed : 0.0;
    sampler->figures.rollovers += in_batch;
    sampler->figures.seconds += elapsed;
    return 0;
}

static void summarise_rates(rate_sampler *sampler, int batches)
{
    rate_figures *f = &sampler->figures;
    f->batches = batches;
    qsort(sampler->rates, (size_t)batches, sizeof sampler->rates[0], compare_doubles);
    f->median = sampler->rates[batches / 2];
    f->best = sampler->rates[batches - 1];
    f->worst = sampler->rates[0];
}

/* Five batches each of `runs` rollovers in all, or of budget / 5 seconds each, the two engines'
 * batches alternated so that both meet the same machine (its clock, its neighbours). */
static int measure_rates(rate_sampler samplers[2], long runs, double budget, char *err,
                         size_t errlen)
{
    int batches = runs && runs < BATCHES ? (int)runs : BATCHES;
    for (int batch = 0; batch < batches; batch++) {
        long batch_runs = runs ? (runs + batches - 1 - batch) / batches : 0;
        for (int side = 0; side < 2; side++)
            if (time_batch(&samplers[side], batch, batch_runs, budget / batches, err, errlen))
                return -1;
    }
    for (int side = 0; side < 2; side++) summarise_rates(&samplers[side], batches);
    return 0;
}

static void print_rate(FILE *out, const char *who, const rate_figures *f)
{
    fprintf(out, "%s rollovers per second: %.1f (median of %d batches; best %.1f, worst %.1f; "
            "%ld rollovers in %.3f s; %.3f ms each)\n", who, f->median, f->batches, f->best,
            f->worst, f->rollovers, f->seconds, f->median > 0.0 ? 1e3 / f->median : 0.0);
}

/* ---- outcomes ----------------------------------------------------------------------------- */

/* The measures compared, from either engine. */
typedef struct outcome_measures {
    rs_run_end end;
    int quarter_turns;
    double total_roll;
    rs_rest_orientation rest_orientation;
    double trip_time, roll_distance, duration, peak_roll_rate;
    long steps;                   /* to rest (the hold that confirms it not counted) */
} outcome_measures;

static outcome_measures rollsim_measures(const rs_outcome *o)
{
    return (outcome_measures){o->end, o->quarter_turns, o->total_roll, o->rest_orientation,
                              o->trip_time, o->roll_distance, o->duration, o->peak_roll_rate,
                              o->steps};
}

static outcome_measures peer_measures(const rs_peer_outcome *o)
{
    return (outcome_measures){o->end, o->quarter_turns, o->total_roll, o->rest_orientation,
                              o->tripped ? o->trip_time : NAN, o->roll_distance, o->duration,
                              o->peak_roll_rate, o->steps};
}

/* Distances as the run report gives them: m, or ft. */
static const char *distance_unit(rs_unit_system units) { return units == RS_UNITS_US ? "ft" : "m"; }
static double distance_out(double metres, rs_unit_system units)
{
    return units == RS_UNITS_US ? metres / 0.3048 : metres;
}

enum { OUTCOME_COLUMNS = 4 };   /* rollsim, rollsim halved, the peer, the peer halved */

static void print_outcome_row(FILE *out, const char *label,
                              const char *const cells[OUTCOME_COLUMNS])
{
    fprintf(out, "  %-24s", label);
    for (int c = 0; c < OUTCOME_COLUMNS; c++)   /* no trailing blanks */
        fprintf(out, c + 1 < OUTCOME_COLUMNS ? " %-17s" : " %s", cells[c]);
    fprintf(out, "\n");
}

/* A row of one number per column: format applied to value(column). */
#define NUMBER_ROW(label, format, expression)                                                 \
    do {                                                                                      \
        char text_[OUTCOME_COLUMNS][24];                                                      \
        const char *cells_[OUTCOME_COLUMNS];                                                  \
        for (int c = 0; c < OUTCOME_COLUMNS; c++) {                                           \
            const outcome_measures *m = &columns[c];                                          \
            snprintf(text_[c], sizeof text_[c], format, expression);                          \
            cells_[c] = text_[c];                                                             \
        }                                                                                     \
        print_outcome_row(out, label, cells_);                                                \
    } while (0)

static void print_outcomes(FILE *out, const char *const headings[OUTCOME_COLUMNS],
                           const outcome_measures columns[OUTCOME_COLUMNS], rs_unit_system units)
{
    char distance[48];
    snprintf(distance, sizeof distance, "roll distance [%s]", distance_unit(units));
    fprintf(out, "\n");
    print_outcome_row(out, "outcome", headings);
    const char *cells[OUTCOME_COLUMNS];
    for (int c = 0; c < OUTCOME_COLUMNS; c++) cells[c] = rs_run_end_name(columns[c].end);
    print_outcome_row(out, "end", cells);
    NUMBER_ROW("quarter-turns", "%d", m->quarter_turns);
    NUMBER_ROW("total roll [deg]", "%.1f", m->total_roll * 180.0 / M_PI);
    for (int c = 0; c < OUTCOME_COLUMNS; c++)
        cells[c] = rs_rest_orientation_name(columns[c].rest_orientation);
    print_outcome_row(out, "rest orientation", cells);
    NUMBER_ROW("trip [s]", "%.3f", m->trip_time);
    NUMBER_ROW(distance, "%.2f", distance_out(m->roll_distance, units));
    NUMBER_ROW("duration [s]", "%.3f", m->duration);
    NUMBER_ROW("peak roll rate [deg/s]", "%.1f", m->peak_roll_rate * 180.0 / M_PI);
    NUMBER_ROW("steps", "%ld", m->steps);
}

static double relative_change(double from, double to)
{
    return from != 0.0 ? (to - from) / fabs(from) : (to == 0.0 ? 0.0 : INFINITY);
}

static bool unchanged(const outcome_measures *a, const outcome_measures *b)
{
    return a->end == b->end && a->quarter_turns == b->quarter_turns &&
           a->rest_orientation == b->rest_orientation &&
           fabs(relative_change(a->roll_distance, b->roll_distance)) < CONVERGED_FRACTION &&
           fabs(relative_change(a->duration, b->duration)) < CONVERGED_FRACTION;
}

static void print_convergence(FILE *out, const char *who, const outcome_measures *a,
                              const outcome_measures *b, rs_unit_system units)
{
    fprintf(out, "  %s: %s, quarter-turns %d -> %d, rest %s -> %s, roll distance %.2f -> %.2f %s "
            "(%+.1f %%), duration %.3f -> %.3f s (%+.1f %%): %s\n", who,
            a->end == b->end ? rs_run_end_name(b->end) : "END CHANGES", a->quarter_turns,
            b->quarter_turns, rs_rest_orientation_name(a->rest_orientation),
            rs_rest_orientation_name(b->rest_orientation),
            distance_out(a->roll_distance, units),
            distance_out(b->roll_distance, units), distance_unit(units),
            100.0 * relative_change(a->roll_distance, b->roll_distance), a->duration,
            b->duration, 100.0 * relative_change(a->duration, b->duration),
            unchanged(a, b) ? "unchanged" : "CHANGES");
}

/* rollsim's outcome with its steps halved (flight, contact, touchdown tolerance). */
static int rollsim_halved(const rs_scenario *scenario, outcome_measures *measures, char *err,
                          size_t errlen)
{
    rs_scenario *halved = malloc(sizeof *halved);
    if (!halved) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    *halved = *scenario;
    halved->settings.flight_step *= 0.5;
    halved->settings.contact_step *= 0.5;
    halved->settings.touchdown_tolerance *= 0.5;
    rollsim_side side = {.scenario = halved};
    int status = rollsim_rollover(&side, err, errlen);
    if (status == 0) *measures = rollsim_measures(&side.run.outcome);
    rs_run_free(&side.run);
    free(halved);
    return status;
}

/* The peer's outcome at a step: a model of its own (a model is never written). */
static int peer_outcome_at(const rs_peer_engine *engine, const rs_scenario *scenario, double step,
                           rs_peer_outcome *outcome, char *err, size_t errlen)
{
    rs_peer_settings settings = rs_peer_default_settings(scenario);
    settings.step = step;
    void *model = engine->build(scenario, &settings, err, errlen);
    if (!model) return -1;
    int status = engine->simulate(model, outcome, err, errlen);
    engine->destroy(model);
    return status;
}

/* ---- the command -------------------------------------------------------------------------- */

void rs_bench_peer_help(FILE *out)
{
    fprintf(out, "Peers built in: %s%s.\n", rs_peer_names(),
#ifdef ROLLSIM_WITH_MUJOCO
            ""
#else
            "; for mujoco: apt-get install -y libmujoco-dev, then configure and build again"
#endif
    );
}

static const rs_peer_engine *find_peer(const char *name, FILE *err)
{
    const rs_peer_engine *engine = rs_peer_find(name);
    if (engine) return engine;
    if (strcmp(name, "mujoco") == 0)
        fprintf(err, "rollsim bench: --peer mujoco: this rollsim was built without MuJoCo "
                "(apt-get install -y libmujoco-dev, then configure and build again); built in: "
                "%s\n", rs_peer_names());
    else
        fprintf(err, "rollsim bench: --peer %s: no such peer; built in: %s\n", name,
                rs_peer_names());
    return NULL;
}

static int compare_and_report(const rs_scenario *scenario, peer_side *peer, rollsim_side *own,
                              long runs, double budget, rs_unit_system units, FILE *out,
                              char *err, size_t errlen)
{
    const char *name = peer->engine->name;
    rate_sampler samplers[2] = {{.rollover = rollsim_rollover, .context = own},
                                {.rollover = peer_rollover, .context = peer}};
    if (measure_rates(samplers, runs, budget, err, errlen) != 0) return -1;
    const rate_figures own_rate = samplers[0].figures, peer_rate = samplers[1].figures;
    rs_peer_settings settings = rs_peer_default_settings(scenario);
    fprintf(out, "scenario: %s\n", scenario->name);
    fprintf(out, "peer: %s: %s, %g ms step\n", name, peer->engine->description,
            1e3 * settings.step);
    fprintf(out, "whole rollovers on one thread, release to rest (or %g s):\n",
            settings.max_time);
    print_rate(out, "rollsim", &own_rate);
    char who[64];
    snprintf(who, sizeof who, "%s", name);
    print_rate(out, who, &peer_rate);
    fprintf(out, "ratio rollsim/%s: %.2f\n", name,
            peer_rate.median > 0.0 ? own_rate.median / peer_rate.median : INFINITY);
    outcome_measures own_outcome = rollsim_measures(&own->run.outcome);
    outcome_measures peer_outcome = peer_measures(&peer->outcome);
    outcome_measures own_halved, peer_halved;
    rs_peer_outcome halved;
    if (rollsim_halved(scenario, &own_halved, err, errlen) != 0 ||
        peer_outcome_at(peer->engine, scenario, 0.5 * settings.step, &halved, err, errlen) != 0)
        return -1;
    peer_halved = peer_measures(&halved);
    char peer_heading[2][32];
    snprintf(peer_heading[0], sizeof peer_heading[0], "%s %g ms", name, 1e3 * settings.step);
    snprintf(peer_heading[1], sizeof peer_heading[1], "%s %g ms", name, 0.5e3 * settings.step);
    const char *const headings[OUTCOME_COLUMNS] = {"rollsim", "rollsim halved", peer_heading[0],
                                                   peer_heading[1]};
    const outcome_measures columns[OUTCOME_COLUMNS] = {own_outcome, own_halved, peer_outcome,
                                                       peer_halved};
    print_outcomes(out, headings, columns, units);
    fprintf(out, "\nconvergence, step halved (unchanged: the same end, quarter-turns and rest "
            "orientation, roll distance and duration within %g %%):\n", 100 * CONVERGED_FRACTION);
    char label[96];
    snprintf(label, sizeof label, "rollsim (flight %g -> %g ms, contact %g -> %g ms)",
             1e3 * scenario->settings.flight_step, 0.5e3 * scenario->settings.flight_step,
             1e3 * scenario->settings.contact_step, 0.5e3 * scenario->settings.contact_step);
    print_convergence(out, label, &own_outcome, &own_halved, units);
    snprintf(label, sizeof label, "%s (%g -> %g ms)", name, 1e3 * settings.step,
             0.5e3 * settings.step);
    print_convergence(out, label, &peer_outcome, &peer_halved, units);
    return 0;
}

int rs_bench_peer(const rs_scenario *scenario, const char *peer, long runs, double budget,
                  rs_unit_system units, FILE *out, FILE *err)
{
    const rs_peer_engine *engine = find_peer(peer, err);
    if (!engine) return RS_EXIT_USAGE;
    char why[640] = "";
    rs_peer_settings settings = rs_peer_default_settings(scenario);
    peer_side peer_run = {.engine = engine, .model = engine->build(scenario, &settings, why,
                                                                    sizeof why)};
    if (!peer_run.model) {
        fprintf(err, "rollsim bench: %s\n", why);
        return RS_EXIT_FAILURE;
    }
    rs_sim_init();
    rs_sim_thread_init();
    rollsim_side own = {.scenario = scenario};
    int status = compare_and_report(scenario, &peer_run, &own, runs, budget, units, out, why,
                                    sizeof why);
    if (status == 0 && (fflush(out) != 0 || ferror(out))) {
        snprintf(why, sizeof why, "writing the comparison to standard output failed");
        status = -1;
    }
    if (status != 0) fprintf(err, "rollsim bench: %s\n", why);
    rs_run_free(&own.run);
    engine->destroy(peer_run.model);
    return status == 0 ? RS_EXIT_OK : RS_EXIT_FAILURE;
}
