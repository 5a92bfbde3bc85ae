/* rollsim calibrate: the free parameters that make the simulation match what was measured. */
#include <cjson/cJSON.h>
#include <limits.h>
#include <math.h>
#include <nlopt.h>
#include <stdlib.h>
#include <string.h>

#include "sim/base/config.h"
#include "sim/base/error.h"
#include "sim/batch.h"
#include "tools/calibration_library.h"
#include "tools/cli.h"
#include "tools/csv_cells.h"
#include "tools/progress.h"
#include "tools/report.h"
#include "tools/run_output.h"
#include "tools/vary.h"

#define MAX_FREE 8
#define MAX_TARGETS 64
/* A rest orientation other than the one measured costs as much as a 3-sigma miss. */
#define REST_MISMATCH_CHI2 9.0
/* A measured impact the simulation does not have costs this many sigma^2 per measurement. */
#define MISSING_IMPACT_CHI2 25.0

static const rs_option_spec calibrate_options[] = {
    {"targets", RS_OPTION_TEXT, RS_DIM_NONE, "the measurements: a YAML file, or a CSV of impacts (see help)"},
    {"library", RS_OPTION_TEXT, RS_DIM_NONE, "tests fitted together (see help), for SCENARIO --targets"},
    {"free", RS_OPTION_LIST, RS_DIM_NONE, "a path free within a range: KEY=LO:HI (0.1:0.3); repeatable"},
    {"set", RS_OPTION_LIST, RS_DIM_NONE, "a fixed override (as for run)"},
    {"starts", RS_OPTION_INTEGER, RS_DIM_NONE, "points of the global stage (default 32 per free parameter)"},
    {"refine", RS_OPTION_INTEGER, RS_DIM_NONE, "best points refined locally (default 3)"},
    {"threads", RS_OPTION_INTEGER, RS_DIM_NONE, "threads (default: all cores)"},
    {"json", RS_OPTION_FLAG, RS_DIM_NONE, "print the result as JSON (SI)"},
    {"units", RS_OPTION_TEXT, RS_DIM_NONE,
     "printed targets: si (m, m/s; default) or us (ft, mph); g and deg/s in both"},
    {"quiet", RS_OPTION_FLAG, RS_DIM_NONE, "no progress bar"},
};
enum { CALIBRATE_OPTION_COUNT = sizeof calibrate_options / sizeof calibrate_options[0] };

void rs_help_calibrate(FILE *out)
{
    fprintf(out,
            "usage: rollsim calibrate SCENARIO.yaml --targets TARGETS.yaml --free KEY=LO:HI ...\n"
            "                         [--set KEY=VALUE ...] [--starts N] [--refine K] [--json]\n"
            "       rollsim calibrate --library LIBRARY.yaml --free KEY=LO:HI ... [the same options]\n\n"
            "Finds the values of the --free paths, within their ranges, that make the simulation\n"
            "match the measurements, each weighted by its uncertainty: minimises the sum of\n"
            "squared residuals in uncertainties. Outcomes jump when the sequence of impacts\n"
            "changes, so a global stage runs a Halton set of points over the ranges, then over\n"
            "boxes a fifth as wide around the best point, four times (in parallel), then NLopt's\n"
            "Subplex refines the best few. Prints the parameters, every target's residual, and\n"
            "how many simulations it took. KEY=V:V holds a path at V; with every --free so, the\n"
            "objective is evaluated once, there (the chi^2 of given parameters).\n\n"
            "TARGETS.yaml (each value with its unit; any subset):\n"
            "  quarter_turns: {value: 4, uncertainty: 0.5}\n"
            "  rest_orientation: wheels          # a mismatch costs a 3-sigma miss\n"
            "  roll_distance: {value: 70 ft, uncertainty: 3 ft}\n"
            "  travel_distance, duration, trip_speed, average_deceleration, peak_roll_rate: likewise\n"
            "  average_deceleration_distance: {value: 0.43 g, uncertainty: 0.02 g}\n"
            "                                    # trip speed^2 / (2 roll distance): the v^2/(2 g d)\n"
            "                                    # published tests quote; summary.json's\n"
            "                                    # average_deceleration_distance_g\n"
            "  impacts:                          # the simulated impacts, in order; dvy, dvz, dw\n"
            "                                    # are set beside each one's net change over dt\n"
            "    - {impact: 1, time: {value: 0.16 s, uncertainty: 0.02 s},\n"
            "       vy: {value: 29.5 mph, uncertainty: 0.7 mph}, vz: ..., w: ..., dvy: ..., dvz: ..., dw: ...}\n\n"
            "TARGETS.csv: measured impacts, one row each in order, laid out like\n"
            "tests/data/impacts-2008-01-0178.csv or 'rollsim analyze --csv' (the units in a row\n"
            "under the names, or in each name: vy_i_mph): vy_i, vz_i, w_i, video_dvy, video_dvz,\n"
            "video_dw, each with its uncertainty (vy_i_unc, vz_i_unc, w_i_unc, dvy_unc, dvz_unc,\n"
            "dw_unc). With analyze's dt, window_start and pre the simulation is referred by free\n"
            "flight to the measurement: v_z,i by +g (window start - pre), dVz by -g (dt - the\n"
            "impact's dt).\n\n"
            "LIBRARY.yaml: one parameter set fitted to several tests together:\n"
            "  tests:\n"
            "    - name: sae-2008-01-0178-ford-31mph\n"
            "      scenario: sae-2008-01-0178-ford-31mph.yaml          # relative to the library\n"
            "      targets: sae-2008-01-0178-ford-31mph.targets.yaml   # as --targets: YAML or CSV\n"
            "      role: calibration                                   # or held_out\n"
            "      source: \"...\"                                       # free text, optional\n"
            "Every --free and --set path applies to every test's scenario. The objective is the\n"
            "sum of the calibration tests' chi^2 (each what the single form gives for that\n"
            "scenario and targets); held_out tests are simulated at the parameters found and\n"
            "reported, not fitted. Prints each test's chi^2 and targets, calibration tests first.\n\n");
    rs_option_value values[CALIBRATE_OPTION_COUNT];
    rs_option_set set = {"calibrate", calibrate_options, CALIBRATE_OPTION_COUNT, values, {0}, 0};
    rs_print_option_help(&set, out);
    static const char *const examples[] = {
        "rollsim calibrate configs/scenarios/j2114-ford-suv.yaml \\",
        "    --targets configs/targets/j2114-ford-suv-paper.yaml \\",
        "    --free vehicle.contact.roof.friction=0.1:0.3 --free vehicle.contact.wheel.friction=0.3:0.6",
        "rollsim calibrate --library configs/tests/library.yaml \\",
        "    --free vehicle.contact.roof.friction=0.1:0.3 --free vehicle.contact.wheel.friction=0.3:0.6",
        NULL};
    rs_print_examples(out, examples);
}

typedef enum target_kind {
    T_QUARTER_TURNS, T_ROLL_DISTANCE, T_TRAVEL_DISTANCE, T_DURATION, T_TRIP_SPEED,
    T_AVERAGE_DECELERATION, T_AVERAGE_DECELERATION_DISTANCE, T_PEAK_ROLL_RATE,
    T_IMPACT_TIME, T_IMPACT_VY, T_IMPACT_VZ, T_IMPACT_W, T_IMPACT_DVY, T_IMPACT_DVZ, T_IMPACT_DW
} target_kind;

typedef struct target {
    target_kind kind;
    char name[48];
    int impact;                 /* 1-based, for impact targets */
    double value, uncertainty;  /* SI */
    /* From a CSV of measured impacts: vz_i measured `lead` s before the impact's start, dVz
     * over a span of `span` s (0: as the simulation logs them, at the start and over dt). */
    double lead, span;
} target;

/* A scenario and what was measured in it. The single form is one test without a name. */
typedef struct test_case {
    const char *name;           /* the library's, or NULL */
    const char *scenario_file, *targets_file, *source_text;   /* source_text: "" when none */
    bool held_out;              /* simulated at the parameters found, not fitted */
    target targets[MAX_TARGETS];
    int target_count;
    int rest;                   /* measured rest orientation, or -1 */
    rs_scenario_source *source;
} test_case;

typedef struct calibration {
    rs_vary free[MAX_FREE];     /* count 2: [lo, hi] in the unit typed */
    const char *free_text[MAX_FREE];   /* each --free as typed, for messages */
    int free_count;
    /* The calibration tests first (tests[0 .. calibration_count - 1]), then the held-out ones,
     * each group in the library's order: the order their chi^2 are summed and printed in. */
    test_case *tests;
    int test_count, calibration_count;
    int threads;                /* --threads, 0 for all cores */
    long evaluations;           /* simulations */
    rs_unit_system units;       /* --units: how targets are printed */
} calibration;

/* ---- targets ------------------------------------------------------------------------------ */

static void read_value(rs_config_reader *rd, const rs_config_node *map, const char *key,
                       rs_dimension dim, target_kind kind, int impact, test_case *cal)
{
    const rs_config_node *t = rs_config_get(rd, map, key, RS_CONFIG_MAP, false);
    if (!t || rd->failed) return;
    if (cal->target_count == MAX_TARGETS) {
        rs_config_fail(rd, t, "more than %d targets", MAX_TARGETS);
        return;
    }
    target *x = &cal->targets[cal->target_count++];
    x->kind = kind;
    x->impact = impact;
    if (impact) snprintf(x->name, sizeof x->name, "impact %d %s", impact, key);
    else snprintf(x->name, sizeof x->name, "%s", key);
    x->value = rs_config_quantity(rd, t, "value", dim, 0.0, true);
    x->uncertainty = rs_config_positive(rd, t, "uncertainty", dim, 1.0, true);
}

/* Targets from a CSV of measured impacts, one row per impact in order (the layout of
 * tests/data/impacts-2008-01-0178.csv and of 'rollsim analyze --csv'): each of vy_i, vz_i, w_i,
 * video_dvy, video_dvz, video_dw present with its uncertainty column (vy_i_unc, ..., dvy_unc,
 * dvz_unc, dw_unc) becomes a target. analyze's dt_s (post - pre) and window_start_s, pre_s say
 * over what span dVz was measured and how long before the impact vz_i. */
static int read_csv_targets(const char *path, test_case *cal, char *err, size_t errlen)
{
    static const struct { const char *value, *unc, *name; rs_dimension dim; target_kind kind; }
        columns[] = {
            {"vy_i", "vy_i_unc", "vy", RS_DIM_SPEED, T_IMPACT_VY},
            {"vz_i", "vz_i_unc", "vz", RS_DIM_SPEED, T_IMPACT_VZ},
            {"w_i", "w_i_unc", "w", RS_DIM_ANGULAR_RATE, T_IMPACT_W},
            {"video_dvy", "dvy_unc", "dvy", RS_DIM_SPEED, T_IMPACT_DVY},
            {"video_dvz", "dvz_unc", "dvz", RS_DIM_SPEED, T_IMPACT_DVZ},
            {"video_dw", "dw_unc", "dw", RS_DIM_ANGULAR_RATE, T_IMPACT_DW},
        };
    rs_csv_cells t;
    if (rs_csv_read(path, &t, err, errlen) != 0) return -1;
    int status = 0;
    if (t.rows < 2) status = rs_error(err, errlen, "%s: expected a header line and impacts", path);
    double s_span = 1.0, s_start = 1.0, s_pre = 1.0;
    int span_col = rs_csv_unit_column(&t, "dt", RS_DIM_TIME, &s_span);
    int start_col = rs_csv_unit_column(&t, "window_start", RS_DIM_TIME, &s_start);
    int pre_col = rs_csv_unit_column(&t, "pre", RS_DIM_TIME, &s_pre);
    bool measured_span = span_col >= 0 && start_col >= 0 && pre_col >= 0;
    for (int row = 1; status == 0 && row < t.rows; row++) {
        double span = 0.0, lead = 0.0, start, pre;
        if (measured_span) {
            status = rs_csv_number(&t, path, row, span_col, s_span, &span, err, errlen);
            if (status == 0)
                status = rs_csv_number(&t, path, row, start_col, s_start, &start, err, errlen);
            if (status == 0)
                status = rs_csv_number(&t, path, row, pre_col, s_pre, &pre, err, errlen);
            lead = status == 0 ? start - pre : 0.0;
        }
        for (size_t k = 0; status == 0 && k < sizeof columns / sizeof columns[0]; k++) {
            double scale, unc_scale;
            int c = rs_csv_unit_column(&t, columns[k].value, columns[k].dim, &scale);
            if (c < 0) continue;
            int u = rs_csv_unit_column(&t, columns[k].unc, columns[k].dim, &unc_scale);
            if (u < 0) {
                status = rs_error(err, errlen, "%s: line 1: column '%s' has no uncertainty "
                                  "column '%s_UNIT'", path, t.cells[0][c], columns[k].unc);
                break;
            }
            if (cal->target_count == MAX_TARGETS) {
                status = rs_error(err, errlen, "%s: more than %d targets", path, MAX_TARGETS);
                break;
            }
            target *x = &cal->targets[cal->target_count];
            *x = (target){.kind = columns[k].kind, .impact = row};
            snprintf(x->name, sizeof x->name, "impact %d %s", row, columns[k].name);
            status = rs_csv_number(&t, path, row, c, scale, &x->value, err, errlen);
            if (status == 0)
                status = rs_csv_number(&t, path, row, u, unc_scale, &x->uncertainty, err, errlen);
            if (status == 0 && !(x->uncertainty > 0.0))
                status = rs_error(err, errlen, "%s: line %d: column '%s': the uncertainty must "
                                  "be > 0", path, rs_csv_line(&t, row), t.cells[0][u]);
            if (columns[k].kind == T_IMPACT_VZ) x->lead = lead;
            if (columns[k].kind == T_IMPACT_DVZ) x->span = span;
            if (status == 0) cal->target_count++;
        }
    }
    if (status == 0 && cal->target_count == 0)
        status = rs_error(err, errlen, "%s: no targets: no vy_i, vz_i, w_i, video_dvy, video_dvz "
                          "or video_dw column with its uncertainty", path);
    rs_csv_free(&t);
    return status;
}

/* label: where the file was named, for messages ("--targets", "test NAME: targets"). */
static int read_targets(const char *path, test_case *cal, const char *label, FILE *err)
{
    size_t length = strlen(path);
    if (length > 4 && strcmp(path + length - 4, ".csv") == 0) {
        char message[600];
        cal->rest = -1;
        if (read_csv_targets(path, cal, message, sizeof message) != 0) {
            fprintf(err, "rollsim calibrate: %s: %s\n", label, message);
            return -1;
        }
        return 0;
    }
    static const char *const rests[] = {"wheels", "passenger_side", "roof", "driver_side",
                                        "nose", "tail", NULL};
    rs_config *config;
    char message[512];
    if (rs_config_load(path, &config, message, sizeof message) != 0) {
        fprintf(err, "rollsim calibrate: %s: %s\n", label, message);
        return -1;
    }
    rs_config_reader rd = {.config = config};
    read_value(&rd, NULL, "quarter_turns", RS_DIM_NONE, T_QUARTER_TURNS, 0, cal);
    read_value(&rd, NULL, "roll_distance", RS_DIM_LENGTH, T_ROLL_DISTANCE, 0, cal);
    read_value(&rd, NULL, "travel_distance", RS_DIM_LENGTH, T_TRAVEL_DISTANCE, 0, cal);
    read_value(&rd, NULL, "duration", RS_DIM_TIME, T_DURATION, 0, cal);
    read_value(&rd, NULL, "trip_speed", RS_DIM_SPEED, T_TRIP_SPEED, 0, cal);
    read_value(&rd, NULL, "average_deceleration", RS_DIM_ACCELERATION, T_AVERAGE_DECELERATION, 0, cal);
    read_value(&rd, NULL, "average_deceleration_distance", RS_DIM_ACCELERATION,
               T_AVERAGE_DECELERATION_DISTANCE, 0, cal);
    read_value(&rd, NULL, "peak_roll_rate", RS_DIM_ANGULAR_RATE, T_PEAK_ROLL_RATE, 0, cal);
    cal->rest = -1;
    if (rs_config_get(&rd, NULL, "rest_orientation", RS_CONFIG_SCALAR, false))
        cal->rest = rs_config_choice(&rd, NULL, "rest_orientation", rests, -1, false);
    const rs_config_node *impacts = rs_config_get(&rd, NULL, "impacts", RS_CONFIG_SEQUENCE, false);
    for (int i = 0; impacts && !rd.failed && i < rs_config_length(impacts); i++) {
        const rs_config_node *m = rs_config_item(impacts, i);
        if (rs_config_type(m) != RS_CONFIG_MAP) {
            rs_config_fail(&rd, m, "expected a map {impact: N, time: {...}, ...}");
            break;
        }
        int n = rs_config_integer(&rd, m, "impact", i + 1, false, 1, RS_BATCH_MAX_IMPACTS);
        read_value(&rd, m, "time", RS_DIM_TIME, T_IMPACT_TIME, n, cal);
        read_value(&rd, m, "vy", RS_DIM_SPEED, T_IMPACT_VY, n, cal);
        read_value(&rd, m, "vz", RS_DIM_SPEED, T_IMPACT_VZ, n, cal);
        read_value(&rd, m, "w", RS_DIM_ANGULAR_RATE, T_IMPACT_W, n, cal);
        read_value(&rd, m, "dvy", RS_DIM_SPEED, T_IMPACT_DVY, n, cal);
        read_value(&rd, m, "dvz", RS_DIM_SPEED, T_IMPACT_DVZ, n, cal);
        read_value(&rd, m, "dw", RS_DIM_ANGULAR_RATE, T_IMPACT_DW, n, cal);
    }
    rs_config_check_unused(&rd);
    if (!rd.failed && cal->target_count == 0 && cal->rest < 0)
        rs_config_fail(&rd, NULL, "no targets: give quarter_turns, roll_distance, impacts, ...");
    rs_config_free(config);
    if (rd.failed) {
        fprintf(err, "rollsim calibrate: %s: %s\n", label, rd.error);
        return -1;
    }
    return 0;
}

/* ---- the objective ------------------------------------------------------------------------ */

static double simulated(const target *t, const rs_batch_result *r, bool *missing)
{
    const rs_outcome *o = &r->outcome;
    *missing = false;
    if (t->impact) {
        if (t->impact > r->kept_impacts) {
            *missing = true;
            return NAN;
        }
        const rs_impact_record *m = &r->impacts[t->impact - 1];
        switch (t->kind) {
        case T_IMPACT_TIME: return m->time;
        case T_IMPACT_VY: return m->model.before.ground;
        /* referred by free flight to when and over what the measurement took them */
        case T_IMPACT_VZ: return m->model.before.vertical + RS_STANDARD_GRAVITY * t->lead;
        case T_IMPACT_W: return m->model.before.roll_rate;
        /* what the vehicle did over dt, as a measurement sees it (impacts.csv net_*) */
        case T_IMPACT_DVY: return m->net_change.ground;
        case T_IMPACT_DVZ:
            return m->net_change.vertical -
                   (t->span > 0.0 ? RS_STANDARD_GRAVITY * (t->span - m->model.contact.duration)
                                  : 0.0);
        default: return m->net_change.roll_rate;
        }
    }
    switch (t->kind) {
    case T_QUARTER_TURNS: return o->quarter_turns;
    case T_ROLL_DISTANCE: return o->roll_distance;
    case T_TRAVEL_DISTANCE: return o->travel_distance;
    case T_DURATION: return o->duration;
    case T_TRIP_SPEED: return o->trip_speed;
    case T_AVERAGE_DECELERATION: return o->average_deceleration;
    case T_AVERAGE_DECELERATION_DISTANCE: return o->average_deceleration_distance;
    default: return o->peak_roll_rate;
    }
}

static double chi_squared(const test_case *cal, const rs_batch_result *r)
{
    if (!r->ok) return INFINITY;
    double chi2 = 0.0;
    for (int i = 0; i < cal->target_count; i++) {
        bool missing;
        double z = (simulated(&cal->targets[i], r, &missing) - cal->targets[i].value) /
                   cal->targets[i].uncertainty;
        chi2 += missing ? MISSING_IMPACT_CHI2 : z * z;
    }
    if (cal->rest >= 0 && (int)r->outcome.rest_orientation != cal->rest) chi2 += REST_MISMATCH_CHI2;
    return chi2;
}

/* The assignments of a point of the unit cube. */
static void assignments_at(const calibration *cal, const double *unit, rs_batch_assignments *a)
{
    a->count = cal->free_count;
    for (int k = 0; k < cal->free_count; k++) {
        const rs_vary *v = &cal->free[k];
        double u = unit[k] < 0.0 ? 0.0 : (unit[k] > 1.0 ? 1.0 : unit[k]);
        double value = v->values[0] + u * (v->values[1] - v->values[0]);
        snprintf(a->text[k], sizeof a->text[k], "%s=%.17g%s", v->key, value, v->unit);
    }
}

static double halton(long index, int base)
{
    double f = 1.0, r = 0.0;
    for (long i = index; i > 0; i /= base) {
        f /= base;
        r += f * (double)(i % base);
    }
    return r;
}

static const int halton_bases[MAX_FREE] = {2, 3, 5, 7, 11, 13, 17, 19};

/* Point 0 is the middle of the ranges, then the Halton sequence. */
static void start_point(long index, int dims, double *x)
{
    for (int k = 0; k < dims; k++) x[k] = index == 0 ? 0.5 : halton(index, halton_bases[k]);
}

/* A stage of the global search: Halton points in boxes of the unit cube, point i in box
 * i % boxes. */
#define ZOOM_BOXES 4

typedef struct stage_box {
    const calibration *cal;
    int boxes;
    double lo[ZOOM_BOXES][MAX_FREE], width;
} stage_box;

static void box_point(const stage_box *box, long index, double *x)
{
    int b = (int)(index % box->boxes);
    start_point(index / box->boxes, box->cal->free_count, x);
    for (int k = 0; k < box->cal->free_count; k++) x[k] = box->lo[b][k] + box->width * x[k];
}

static int global_job(const void *data, long index, rs_batch_assignments *out)
{
    const stage_box *box = data;
    double x[MAX_FREE];
    box_point(box, index, x);
    assignments_at(box->cal, x, out);
    return 0;
}

/* Runs tests[0 .. count - 1] at the point x of the unit cube, results[t] test t's, the tests in
 * parallel. Each result depends on its test and x alone, so not on the thread count. */
static void run_tests_at(const calibration *cal, const double *x, int count,
                         rs_batch_result *results)
{
    rs_batch_assignments a;
    assignments_at(cal, x, &a);
    int threads = rs_batch_threads(cal->threads);
    if (threads > count) threads = count;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads) if (threads > 1)
    for (int t = 0; t < count; t++) {
        rs_sim_thread_init();   /* ODE's per-thread data; a no-op where it is there already */
        rs_batch_run_one(cal->tests[t].source, &a, &results[t]);
    }
}

/* The objective: the calibration tests' chi^2 at x, summed in their order. */
static double local_objective(unsigned n, const double *x, double *grad, void *data)
{
    (void)n;
    (void)grad;
    calibration *cal = data;
    rs_batch_result *r = malloc((size_t)cal->calibration_count * sizeof *r);
    if (!r) return HUGE_VAL;
    run_tests_at(cal, x, cal->calibration_count, r);
    cal->evaluations += cal->calibration_count;
    double chi2 = 0.0;
    for (int t = 0; t < cal->calibration_count; t++) chi2 += chi_squared(&cal->tests[t], &r[t]);
    free(r);
    return isfinite(chi2) ? chi2 : 1e30;
}

/* Subplex from x within the unit cube; x becomes the best point it found. */
static double refine(calibration *cal, double *x, int max_evaluations)
{
    nlopt_opt opt = nlopt_create(NLOPT_LN_SBPLX, (unsigned)cal->free_count);
    nlopt_set_lower_bounds1(opt, 0.0);
    nlopt_set_upper_bounds1(opt, 1.0);
    nlopt_set_min_objective(opt, local_objective, cal);
    nlopt_set_maxeval(opt, max_evaluations);
    nlopt_set_xtol_abs1(opt, 1e-4);
    nlopt_set_initial_step1(opt, 0.05);
    double f = HUGE_VAL;
    if (nlopt_optimize(opt, x, &f) < 0) f = local_objective((unsigned)cal->free_count, x, NULL, cal);
    nlopt_destroy(opt);
    return f;
}

/* ---- the command -------------------------------------------------------------------------- */

static int read_free(const rs_option_set *set, calibration *cal, FILE *err)
{
    const rs_option_value *free_option = rs_option(set, "free");
    if (!free_option->set || free_option->item_count > MAX_FREE) {
        fprintf(err, "rollsim calibrate: give 1 to %d --free KEY=LO:HI\n", MAX_FREE);
        return -1;
    }
    for (int i = 0; i < free_option->item_count; i++) {
        const char *text = free_option->items[i];
        char with_count[256], message[256];
        if (strchr(text, '=') && strchr(strchr(text, '='), ':') &&
            strchr(strchr(strchr(text, '='), ':') + 1, ':')) {
            fprintf(err, "rollsim calibrate: --free %s: expected KEY=LO:HI\n", text);
            return -1;
        }
        snprintf(with_count, sizeof with_count, "%s:2", text);
        if (!strchr(text, '=') || !strchr(strchr(text, '='), ':') ||
            rs_vary_parse(with_count, &cal->free[i], message, sizeof message) != 0) {
            fprintf(err, "rollsim calibrate: --free %s: expected KEY=LO:HI with LO <= HI\n", text);
            return -1;
        }
        cal->free_text[cal->free_count++] = text;
        /* LO = HI holds the path there: the objective at given parameters */
        if (cal->free[i].values[0] > cal->free[i].values[1]) {
            fprintf(err, "rollsim calibrate: --free %s: LO must not be above HI\n", text);
            return -1;
        }
    }
    return 0;
}

static int integer_option(const rs_option_set *set, const char *name, int fallback, int lo,
                          FILE *err)
{
    long v;
    long hi = strcmp(name, "threads") == 0 ? RS_MAX_THREADS : INT_MAX;
    if (rs_option_whole(set, name, fallback, lo, hi, &v, err) != 0) return -1;
    return (int)v;
}

typedef struct ranked {
    double chi2;
    double x[MAX_FREE];
} ranked;

static int by_chi2(const void *a, const void *b)
{
    const ranked *p = a, *q = b;
    if (p->chi2 != q->chi2) return (p->chi2 > q->chi2) - (p->chi2 < q->chi2);
    for (int k = 0; k < MAX_FREE; k++)   /* ties by position: the same order on any libc */
        if (p->x[k] != q->x[k]) return (p->x[k] > q->x[k]) - (p->x[k] < q->x[k]);
    return 0;
}

static double value_of(const calibration *cal, int k, const double *x)
{
    const rs_vary *v = &cal->free[k];
    return v->values[0] + x[k] * (v->values[1] - v->values[0]);
}

/* ---- the single form's report ------------------------------------------------------------- */

static double near_bound(const calibration *cal, int k, const double *x);
static rs_dimension target_dimension(target_kind kind);
static double printed(const target *t, double value_si, rs_unit_system u);
static const char *target_unit(const target *t, rs_unit_system u);

/* A warning for each parameter that ended on (within 1 % of) its range's bound. */
static void print_bound_warnings(FILE *out, const calibration *cal, const double *x)
{
    for (int k = 0; k < cal->free_count; k++) {
        double end = near_bound(cal, k, x);
        if (!isnan(end))
            fprintf(out, "  warning: %s ends within 1 %% of its range's bound %g%s%s: the best "
                         "fit may lie beyond it (widen the range if the physics allows)\n",
                    cal->free[k].key, end, cal->free[k].unit[0] ? " " : "", cal->free[k].unit);
    }
}

static void print_result(FILE *out, const calibration *cal, const double *x, double chi2,
                         const rs_batch_result *r)
{
    const test_case *test = &cal->tests[0];
    fprintf(out, "calibration: %ld simulations, chi^2 %.4g\n\nparameters\n", cal->evaluations, chi2);
    for (int k = 0; k < cal->free_count; k++) {
        const char *unit = cal->free[k].unit, *space = unit[0] ? " " : "";
        fprintf(out, "  %-40s %12.6g%s%s   (free in %g .. %g%s%s)\n", cal->free[k].key,
                value_of(cal, k, x), space, unit, cal->free[k].values[0], cal->free[k].values[1],
                space, unit);
    }
    print_bound_warnings(out, cal, x);
    rs_unit_system u = cal->units;
    fprintf(out, "\n  %-28s %-6s %14s %12s %14s %12s\n", "target", "unit", "measured",
            "uncertainty", "simulated", "residual/unc");
    bool within = true;
    for (int i = 0; i < test->target_count; i++) {
        const target *t = &test->targets[i];
        bool missing;
        double s = simulated(t, r, &missing), z = (s - t->value) / t->uncertainty;
        within = within && !missing && fabs(z) <= 1.0;
        fprintf(out, "  %-28s %-6s %14.6g %12.4g ", t->name, target_unit(t, u),
                printed(t, t->value, u), printed(t, t->uncertainty, u));
        if (missing) fprintf(out, "%14s %12s\n", "(none)", "-");
        else fprintf(out, "%14.6g %+12.2f\n", printed(t, s, u), z);
    }
    if (test->rest >= 0) {
        bool same = (int)r->outcome.rest_orientation == test->rest;
        within = within && same;
        fprintf(out, "  %-28s %-6s %14s %12s %14s %12s\n", "rest_orientation", "",
                rs_rest_orientation_name((rs_rest_orientation)test->rest), "-",
                rs_rest_orientation_name(r->outcome.rest_orientation), same ? "match" : "MISMATCH");
    }
    fprintf(out, "\nevery target within its uncertainty: %s\n", within ? "yes" : "no");
}

static cJSON *result_json(const calibration *cal, const double *x, double chi2,
                          const rs_batch_result *r)
{
    const test_case *test = &cal->tests[0];
    cJSON *j = cJSON_CreateObject();
    cJSON *params = cJSON_AddObjectToObject(j, "parameters");
    for (int k = 0; k < cal->free_count; k++) {
        cJSON *p = cJSON_AddObjectToObject(params, cal->free[k].key);
        cJSON_AddNumberToObject(p, "value", value_of(cal, k, x));
        cJSON_AddStringToObject(p, "unit", cal->free[k].unit);
    }
    cJSON *targets = cJSON_AddObjectToObject(j, "residuals");
    bool within = true;
    for (int i = 0; i < test->target_count; i++) {
        bool missing;
        double z = (simulated(&test->targets[i], r, &missing) - test->targets[i].value) /
                   test->targets[i].uncertainty;
        within = within && !missing && fabs(z) <= 1.0;
        if (missing) cJSON_AddNullToObject(targets, test->targets[i].name);
        else cJSON_AddNumberToObject(targets, test->targets[i].name, z);
    }
    if (test->rest >= 0) {
        bool same = (int)r->outcome.rest_orientation == test->rest;
        within = within && same;
        cJSON_AddBoolToObject(j, "rest_orientation_matches", same);
    }
    cJSON_AddBoolToObject(j, "within_uncertainty", within);
    cJSON_AddNumberToObject(j, "chi_squared", chi2);
    cJSON_AddNumberToObject(j, "evaluations", (double)cal->evaluations);
    cJSON_AddNumberToObject(j, "quarter_turns", r->outcome.quarter_turns);
    cJSON_AddStringToObject(j, "rest_orientation", rs_rest_orientation_name(r->outcome.rest_orientation));
    char hash[17];
    rs_format_state_hash(r->outcome.state_hash, hash);
    cJSON_AddStringToObject(j, "state_hash", hash);
    return j;
}

/* ---- the library's report ----------------------------------------------------------------- */

/* The SI unit a target's value is printed in. */
static rs_dimension target_dimension(target_kind kind)
{
    switch (kind) {
    case T_QUARTER_TURNS: return RS_DIM_NONE;
    case T_ROLL_DISTANCE: case T_TRAVEL_DISTANCE: return RS_DIM_LENGTH;
    case T_DURATION: case T_IMPACT_TIME: return RS_DIM_TIME;
    case T_AVERAGE_DECELERATION: case T_AVERAGE_DECELERATION_DISTANCE:
        return RS_DIM_ACCELERATION;
    case T_PEAK_ROLL_RATE: case T_IMPACT_W: case T_IMPACT_DW: return RS_DIM_ANGULAR_RATE;
    default: return RS_DIM_SPEED;
    }
}

/* The SI unit of a target's value, as --json gives it. */
static const char *target_si_unit(target_kind kind)
{
    switch (kind) {
    case T_QUARTER_TURNS: return "";
    case T_ROLL_DISTANCE: case T_TRAVEL_DISTANCE: return "m";
    case T_DURATION: case T_IMPACT_TIME: return "s";
    case T_AVERAGE_DECELERATION: case T_AVERAGE_DECELERATION_DISTANCE: return "m/s^2";
    case T_PEAK_ROLL_RATE: case T_IMPACT_W: case T_IMPACT_DW: return "rad/s";
    default: return "m/s";
    }
}

/* A target's value as printed: in g, deg/s, m or ft, m/s or mph, s. */
static double printed(const target *t, double value_si, rs_unit_system u)
{
    return rs_to_outcome_unit(value_si, target_dimension(t->kind), u);
}

static const char *target_unit(const target *t, rs_unit_system u)
{
    const char *unit = rs_outcome_unit(target_dimension(t->kind), u);
    return unit[0] ? unit : "-";
}

/* A parameter within 1 % of its range's width of an end: the best fit may lie beyond it. The
 * end's value, or NAN. A held path (LO = HI) is at both ends by design, never reported. */
static double near_bound(const calibration *cal, int k, const double *x)
{
    const rs_vary *v = &cal->free[k];
    double lo = v->values[0], hi = v->values[1], value = value_of(cal, k, x);
    double margin = 0.01 * (hi - lo);
    if (!(hi > lo)) return NAN;
    if (value - lo <= margin) return lo;
    if (hi - value <= margin) return hi;
    return NAN;
}

/* What one test's run at the parameters found gives. */
typedef struct test_report {
    double chi2;                /* INFINITY when the run failed */
    int targets;                /* the rest orientation counted as one */
    bool within;                /* every target within its uncertainty */
} test_report;

static test_report report_of(const test_case *test, const rs_batch_result *r)
{
    test_report p = {chi_squared(test, r), test->target_count + (test->rest >= 0), r->ok};
    for (int i = 0; r->ok && i < test->target_count; i++) {
        bool missing;
        double z = (simulated(&test->targets[i], r, &missing) - test->targets[i].value) /
                   test->targets[i].uncertainty;
        p.within = p.within && !missing && fabs(z) <= 1.0;
    }
    if (r->ok && test->rest >= 0)
        p.within = p.within && (int)r->outcome.rest_orientation == test->rest;
    return p;
}

static const char *role_label(const test_case *test)
{
    return test->held_out ? "held out: not in the total" : "calibration";
}

static void print_test(FILE *out, int number, const test_case *test, const rs_batch_result *r,
                       rs_unit_system u)
{
    test_report p = report_of(test, r);
    fprintf(out, "\ntest %d: %s (%s)\n  scenario %s\n  targets  %s\n", number, test->name,
            role_label(test), test->scenario_file, test->targets_file);
    if (test->source_text[0]) fprintf(out, "  source   %s\n", test->source_text);
    if (!r->ok) fprintf(out, "  the run failed: %s\n", r->error);
    else
        fprintf(out, "  chi^2 %.4g from %d targets; every target within its uncertainty: %s\n",
                p.chi2, p.targets, p.within ? "yes" : "no");
    fprintf(out, "  %-30s %-6s %14s %12s %14s %12s\n", "target", "unit", "measured",
            "uncertainty", "simulated", "residual/unc");
    for (int i = 0; i < test->target_count; i++) {
        const target *t = &test->targets[i];
        bool missing = true;
        double s = r->ok ? simulated(t, r, &missing) : NAN, z = (s - t->value) / t->uncertainty;
        fprintf(out, "  %-30s %-6s %14.6g %12.4g ", t->name, target_unit(t, u),
                printed(t, t->value, u), printed(t, t->uncertainty, u));
        if (missing) fprintf(out, "%14s %12s\n", "(none)", "-");
        else fprintf(out, "%14.6g %+12.2f\n", printed(t, s, u), z);
    }
    if (test->rest >= 0) {
        bool same = r->ok && (int)r->outcome.rest_orientation == test->rest;
        fprintf(out, "  %-30s %-6s %14s %12s %14s %12s\n", "rest_orientation", "",
                rs_rest_orientation_name((rs_rest_orientation)test->rest), "-",
                r->ok ? rs_rest_orientation_name(r->outcome.rest_orientation) : "(none)",
                same ? "match" : "MISMATCH");
    }
}

/* The sums over the calibration tests and over the held-out ones, in the tests' order. */
typedef struct library_totals {
    double chi2[2];             /* [0] calibration, [1] held out */
    int tests[2], targets[2];
    bool within[2];
} library_totals;

static library_totals totals_of(const calibration *cal, const rs_batch_result *results)
{
    library_totals s = {{0.0, 0.0}, {0, 0}, {0, 0}, {true, true}};
    for (int t = 0; t < cal->test_count; t++) {
        test_report p = report_of(&cal->tests[t], &results[t]);
        int g = cal->tests[t].held_out;
        s.chi2[g] += p.chi2;
        s.tests[g]++;
        s.targets[g] += p.targets;
        s.within[g] = s.within[g] && p.within;
    }
    return s;
}

static void print_library(FILE *out, const calibration *cal, const double *x,
                          const rs_batch_result *results)
{
    library_totals s = totals_of(cal, results);
    fprintf(out, "calibration: %ld simulations, total chi^2 %.4g over %d calibration test%s "
                 "(%d held out)\n\nparameters\n", cal->evaluations, s.chi2[0], s.tests[0],
            s.tests[0] == 1 ? "" : "s", s.tests[1]);
    for (int k = 0; k < cal->free_count; k++) {
        const rs_vary *v = &cal->free[k];
        const char *space = v->unit[0] ? " " : "";
        if (v->values[0] == v->values[1])
            fprintf(out, "  %-40s %12.6g%s%s   (held)\n", v->key, value_of(cal, k, x), space,
                    v->unit);
        else
            fprintf(out, "  %-40s %12.6g%s%s   (free in %g .. %g%s%s)\n", v->key,
                    value_of(cal, k, x), space, v->unit, v->values[0], v->values[1], space,
                    v->unit);
    }
    print_bound_warnings(out, cal, x);
    for (int t = 0; t < cal->test_count; t++) print_test(out, t + 1, &cal->tests[t], &results[t], cal->units);
    fprintf(out, "\ntotal chi^2 %.4g from %d targets of %d calibration test%s; every target within "
                 "its uncertainty: %s\n", s.chi2[0], s.targets[0], s.tests[0],
            s.tests[0] == 1 ? "" : "s", s.within[0] ? "yes" : "no");
    if (s.tests[1] > 0)
        fprintf(out, "held out (not in the total): chi^2 %.4g from %d targets of %d test%s; every "
                     "target within its uncertainty: %s\n", s.chi2[1], s.targets[1], s.tests[1],
                s.tests[1] == 1 ? "" : "s", s.within[1] ? "yes" : "no");
}

/* A number, or null for a failed run's infinite chi^2 (JSON has no infinity). */
static void add_number(cJSON *object, const char *name, double value)
{
    if (isfinite(value)) cJSON_AddNumberToObject(object, name, value);
    else cJSON_AddNullToObject(object, name);
}

static cJSON *test_json(const test_case *test, const rs_batch_result *r)
{
    test_report p = report_of(test, r);
    cJSON *j = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "name", test->name);
    cJSON_AddStringToObject(j, "role", test->held_out ? "held_out" : "calibration");
    cJSON_AddStringToObject(j, "source", test->source_text);
    cJSON_AddStringToObject(j, "scenario", test->scenario_file);
    cJSON_AddStringToObject(j, "targets_file", test->targets_file);
    cJSON_AddBoolToObject(j, "ok", r->ok);
    if (!r->ok) cJSON_AddStringToObject(j, "error", r->error);
    add_number(j, "chi_squared", p.chi2);
    cJSON_AddNumberToObject(j, "target_count", p.targets);
    cJSON_AddBoolToObject(j, "within_uncertainty", p.within);
    cJSON *targets = cJSON_AddArrayToObject(j, "targets");
    for (int i = 0; i < test->target_count; i++) {
        const target *t = &test->targets[i];
        bool missing = true;
        double s = r->ok ? simulated(t, r, &missing) : NAN;
        cJSON *x = cJSON_CreateObject();
        cJSON_AddStringToObject(x, "name", t->name);
        cJSON_AddStringToObject(x, "unit", target_si_unit(t->kind));
        cJSON_AddNumberToObject(x, "measured", t->value);
        cJSON_AddNumberToObject(x, "uncertainty", t->uncertainty);
        add_number(x, "simulated", missing ? NAN : s);
        add_number(x, "residual", missing ? NAN : (s - t->value) / t->uncertainty);
        cJSON_AddItemToArray(targets, x);
    }
    if (test->rest >= 0) {
        cJSON *rest = cJSON_AddObjectToObject(j, "rest_orientation_target");
        cJSON_AddStringToObject(rest, "measured",
                                rs_rest_orientation_name((rs_rest_orientation)test->rest));
        cJSON_AddBoolToObject(rest, "matches",
                              r->ok && (int)r->outcome.rest_orientation == test->rest);
    }
    if (r->ok) {
        cJSON_AddNumberToObject(j, "quarter_turns", r->outcome.quarter_turns);
        cJSON_AddStringToObject(j, "rest_orientation",
                                rs_rest_orientation_name(r->outcome.rest_orientation));
        char hash[17];
        rs_format_state_hash(r->outcome.state_hash, hash);
        cJSON_AddStringToObject(j, "state_hash", hash);
    }
    return j;
}

static cJSON *library_json(const calibration *cal, const double *x, const rs_batch_result *results)
{
    library_totals s = totals_of(cal, results);
    cJSON *j = cJSON_CreateObject();
    cJSON *params = cJSON_AddObjectToObject(j, "parameters");
    cJSON *warnings = cJSON_CreateArray();
    for (int k = 0; k < cal->free_count; k++) {
        cJSON *p = cJSON_AddObjectToObject(params, cal->free[k].key);
        cJSON_AddNumberToObject(p, "value", value_of(cal, k, x));
        cJSON_AddStringToObject(p, "unit", cal->free[k].unit);
        cJSON_AddNumberToObject(p, "lo", cal->free[k].values[0]);
        cJSON_AddNumberToObject(p, "hi", cal->free[k].values[1]);
        double end = near_bound(cal, k, x);
        cJSON_AddBoolToObject(p, "near_bound", !isnan(end));
        if (!isnan(end)) {
            char text[256];
            snprintf(text, sizeof text, "%s ends within 1 %% of its range's bound %g%s",
                     cal->free[k].key, end, cal->free[k].unit);
            cJSON_AddItemToArray(warnings, cJSON_CreateString(text));
        }
    }
    cJSON_AddItemToObject(j, "warnings", warnings);
    add_number(j, "chi_squared", s.chi2[0]);
    cJSON_AddNumberToObject(j, "target_count", s.targets[0]);
    cJSON_AddBoolToObject(j, "within_uncertainty", s.within[0]);
    add_number(j, "held_out_chi_squared", s.chi2[1]);
    cJSON_AddNumberToObject(j, "held_out_target_count", s.targets[1]);
    cJSON_AddNumberToObject(j, "evaluations", (double)cal->evaluations);
    cJSON *tests = cJSON_AddArrayToObject(j, "tests");
    for (int t = 0; t < cal->test_count; t++)
        cJSON_AddItemToArray(tests, test_json(&cal->tests[t], &results[t]));
    return j;
}

/* ---- the search --------------------------------------------------------------------------- */

/* The progress of a stage's batches, one per calibration test, as one bar. */
typedef struct stage_progress {
    rs_progress bar;
    long done_before, total;
} stage_progress;

static void stage_progress_update(void *data, long done, long total)
{
    (void)total;
    stage_progress *p = data;
    rs_progress_update(&p->bar, p->done_before + done, p->total);
}

/* Outcomes jump where the sequence of impacts changes, and the basin that matches a measured
 * rollover can be narrow. The global search therefore zooms: a Halton set over the whole ranges,
 * then sets over boxes a fifth as wide around each of the ZOOM_BOXES best distinct points so
 * far, ZOOM_STAGES stages in all, each in parallel; Subplex then refines the best
 * `refine_count` points found. A stage runs each calibration test's points as one batch (over
 * threads and processes) and sums each point's chi^2 over the tests in their order. */
#define ZOOM_STAGES 4
#define ZOOM_FACTOR 0.2

static double calibrate(calibration *cal, int starts, int refine_count, bool quiet, FILE *err,
                        double *best)
{
    int dims = cal->free_count;
    bool held = true;   /* every path held (LO = HI): one point to evaluate */
    for (int k = 0; k < dims; k++) held = held && cal->free[k].values[0] == cal->free[k].values[1];
    if (held) {
        for (int k = 0; k < dims; k++) best[k] = 0.5;
        return local_objective((unsigned)dims, best, NULL, cal);
    }
    long total = (long)starts * ZOOM_STAGES;
    rs_batch_result *results = calloc((size_t)starts, sizeof *results);
    ranked *seen = calloc((size_t)total, sizeof *seen);
    if (!results || !seen) {
        free(results);
        free(seen);
        return NAN;
    }
    stage_box box = {.cal = cal, .boxes = 1, .width = 1.0};
    long n = 0;
    for (int stage = 0; stage < ZOOM_STAGES; stage++) {
        if (stage > 0) box.boxes = 0;
        for (long i = 0; stage > 0 && i < n && box.boxes < ZOOM_BOXES; i++) {
            bool distinct = true;   /* not inside a box already chosen */
            for (int b = 0; b < box.boxes && distinct; b++) {
                bool inside = true;
                for (int k = 0; k < dims; k++)
                    inside = inside && fabs(seen[i].x[k] - (box.lo[b][k] + 0.5 * box.width)) <=
                                           0.5 * box.width;
                distinct = !inside;
            }
            if (!distinct) continue;
            for (int k = 0; k < dims; k++)
                box.lo[box.boxes][k] =
                    fmax(0.0, fmin(1.0 - box.width, seen[i].x[k] - 0.5 * box.width));
            box.boxes++;
        }
        if (stage == 0)
            for (int k = 0; k < dims; k++) box.lo[0][k] = 0.0;
        for (long i = 0; i < starts; i++) {
            seen[n + i].chi2 = 0.0;
            box_point(&box, i, seen[n + i].x);
        }
        stage_progress progress = {.total = (long)starts * cal->calibration_count};
        rs_progress_init(&progress.bar, err, cal->calibration_count > 1 ? "runs" : "points", quiet);
        for (int t = 0; t < cal->calibration_count; t++) {
            rs_batch_def def = {.source = cal->tests[t].source, .job = global_job,
                                .job_data = &box, .count = starts, .threads = cal->threads,
                                .progress = stage_progress_update, .progress_data = &progress};
            rs_batch_run(&def, results);
            progress.done_before += starts;
            for (long i = 0; i < starts; i++)
                seen[n + i].chi2 += chi_squared(&cal->tests[t], &results[i]);
        }
        rs_progress_finish(&progress.bar);
        cal->evaluations += (long)starts * cal->calibration_count;
        n += starts;
        qsort(seen, (size_t)n, sizeof *seen, by_chi2);
        box.width *= ZOOM_FACTOR;
    }
    double best_chi2 = INFINITY;
    for (int k = 0; k < refine_count && k < n; k++) {
        double x[MAX_FREE];
        memcpy(x, seen[k].x, sizeof x);
        double chi2 = refine(cal, x, 40 * dims + 40);
        if (!(chi2 < seen[k].chi2)) {   /* Subplex found nothing better: keep the point */
            chi2 = seen[k].chi2;
            memcpy(x, seen[k].x, sizeof x);
        }
        if (chi2 < best_chi2) {
            best_chi2 = chi2;
            memcpy(best, x, (size_t)dims * sizeof *x);
        }
    }
    free(results);
    free(seen);
    return best_chi2;
}

/* ---- loading the tests -------------------------------------------------------------------- */

/* A --free path the scenario lacks, or a range without its unit, fails every point alike: say
 * so before any run. label: "" for the single form, "test NAME: " for a library's. */
static int check_free_paths(calibration *cal, const test_case *test, const char *label, FILE *err)
{
    stage_box probe = {.cal = cal, .boxes = 1, .width = 1.0};
    rs_batch_def check = {.source = test->source, .job = global_job, .job_data = &probe,
                          .count = 1, .threads = 1};
    char message[RS_BATCH_ERROR_MAX];
    if (rs_batch_check_paths(&check, message, sizeof message) != 0) {
        fprintf(err, "rollsim calibrate: %s--free %s\n", label,
                strncmp(message, "--set ", 6) == 0 ? message + 6 : message);
        return -1;
    }
    for (int k = 0; k < cal->free_count; k++)   /* and so does a range without its unit */
        if (rs_vary_check_units(&cal->free[k], test->source, message, sizeof message) != 0) {
            fprintf(err, "rollsim calibrate: %s--free %s: %s\n", label, cal->free_text[k],
                    message);
            return -1;
        }
    return 0;
}

/* The single form: SCENARIO --targets FILE. An exit status. */
static int load_single(const rs_option_set *set, calibration *cal, FILE *err)
{
    cal->tests = calloc(1, sizeof *cal->tests);
    if (!cal->tests) return RS_EXIT_FAILURE;
    cal->test_count = cal->calibration_count = 1;
    test_case *test = &cal->tests[0];
    test->scenario_file = set->positional[0];
    test->targets_file = rs_option(set, "targets")->text;
    test->source_text = "";
    if (read_targets(test->targets_file, test, "--targets", err) != 0) return RS_EXIT_FAILURE;
    if (rs_load_scenario_source(set, &test->source, err) != 0) return RS_EXIT_FAILURE;
    return check_free_paths(cal, test, "", err) == 0 ? RS_EXIT_OK : RS_EXIT_USAGE;
}

/* --library FILE: every test's targets read, its scenario loaded with the --set assignments
 * and its --free paths checked, before any run. An exit status. */
static int load_library(const rs_option_set *set, const rs_library *library, calibration *cal,
                        FILE *err)
{
    cal->tests = calloc((size_t)library->count, sizeof *cal->tests);
    if (!cal->tests) return RS_EXIT_FAILURE;
    for (int pass = 0; pass < 2; pass++)   /* the calibration tests, then the held-out ones */
        for (int i = 0; i < library->count; i++) {
            const rs_library_test *entry = &library->tests[i];
            if ((entry->role == RS_LIBRARY_HELD_OUT) != (pass == 1)) continue;
            test_case *test = &cal->tests[cal->test_count++];
            test->name = entry->name;
            test->scenario_file = entry->scenario;
            test->targets_file = entry->targets;
            test->source_text = entry->source;
            test->held_out = pass == 1;
            cal->calibration_count += pass == 0;
        }
    const rs_option_value *sets = rs_option(set, "set");
    for (int t = 0; t < cal->test_count; t++) {
        test_case *test = &cal->tests[t];
        char label[RS_BATCH_ERROR_MAX], message[1024];
        snprintf(label, sizeof label, "test %s: targets", test->name);
        if (read_targets(test->targets_file, test, label, err) != 0) return RS_EXIT_FAILURE;
        if (rs_scenario_source_load(test->scenario_file, sets->set ? sets->items : NULL,
                                    sets->set ? sets->item_count : 0, &test->source, message,
                                    sizeof message) != 0) {
            test->source = NULL;
            fprintf(err, "rollsim calibrate: test %s: %s\n", test->name, message);
            return RS_EXIT_FAILURE;
        }
        snprintf(label, sizeof label, "test %s: ", test->name);
        if (check_free_paths(cal, test, label, err) != 0) return RS_EXIT_USAGE;
    }
    return RS_EXIT_OK;
}

static void print_json(FILE *out, cJSON *json)
{
    char *text = cJSON_Print(json);
    fprintf(out, "%s\n", text);
    free(text);
    cJSON_Delete(json);
}

/* Fits and reports; an exit status. */
static int run_calibration(const rs_option_set *set, calibration *cal, int starts,
                           int refine_count, bool library, FILE *out, FILE *err)
{
    rs_sim_init();
    rs_sim_thread_init();
    double x[MAX_FREE] = {0};
    double chi2 = calibrate(cal, starts, refine_count, rs_option_is_set(set, "quiet"), err, x);
    /* every test at the parameters found, the held-out ones for the first time */
    rs_batch_result *results = malloc((size_t)cal->test_count * sizeof *results);
    if (results) run_tests_at(cal, x, cal->test_count, results);
    int failed = -1;   /* the first calibration test whose run failed */
    for (int t = 0; results && t < cal->calibration_count && failed < 0; t++)
        if (!results[t].ok) failed = t;
    int status = RS_EXIT_OK;
    if (!results || !isfinite(chi2) || failed >= 0) {
        const char *why = !results ? "out of memory" : failed >= 0 ? results[failed].error : "";
        if (library && failed >= 0)
            fprintf(err, "rollsim calibrate: no point of the ranges gave a run of every "
                         "calibration test: test %s: %s\n", cal->tests[failed].name, why);
        else
            fprintf(err, "rollsim calibrate: no point of the ranges gave a run: %s\n", why);
        status = RS_EXIT_FAILURE;
    } else if (library) {
        if (rs_option_is_set(set, "json")) print_json(out, library_json(cal, x, results));
        else print_library(out, cal, x, results);
    } else if (rs_option_is_set(set, "json")) {
        print_json(out, result_json(cal, x, chi2, &results[0]));
    } else {
        print_result(out, cal, x, chi2, &results[0]);
    }
    free(results);
    return status;
}

int rs_cmd_calibrate(int argc, char **argv, FILE *out, FILE *err)
{
    rs_option_value values[CALIBRATE_OPTION_COUNT];
    rs_option_set set = {"calibrate", calibrate_options, CALIBRATE_OPTION_COUNT, values, {0}, 0};
    if (rs_parse_options(&set, argc, argv, err) != 0) return RS_EXIT_USAGE;
    calibration *cal = calloc(1, sizeof *cal);
    if (!cal) return RS_EXIT_FAILURE;
    rs_library library = {0};
    bool from_library = rs_option_is_set(&set, "library");
    int status = RS_EXIT_OK;
    int threads = integer_option(&set, "threads", 0, 0, err);
    int refine_count = integer_option(&set, "refine", 3, 1, err);
    if (from_library && (set.positional_count != 0 || rs_option_is_set(&set, "targets"))) {
        fprintf(err, "rollsim calibrate: --library names each test's scenario and targets: give "
                     "no SCENARIO or --targets with it\n");
        status = RS_EXIT_USAGE;
    } else if (!from_library && set.positional_count != 1) {
        fprintf(err, "rollsim calibrate: give one scenario file; see 'rollsim help calibrate'\n");
        status = RS_EXIT_USAGE;
    } else if (!from_library && !rs_option_is_set(&set, "targets")) {
        fprintf(err, "rollsim calibrate: --targets TARGETS.yaml is required\n");
        status = RS_EXIT_USAGE;
    } else if (threads < 0 || refine_count < 0 || read_free(&set, cal, err) != 0 ||
               rs_read_unit_system(&set, &cal->units, err) != 0) {
        status = RS_EXIT_USAGE;
    }
    cal->threads = threads;
    int starts = status == RS_EXIT_OK
                     ? integer_option(&set, "starts", 32 * cal->free_count, 1, err) : 0;
    if (starts < 0) status = RS_EXIT_USAGE;
    char why[300];
    if (status == RS_EXIT_OK && rs_batch_memory_check(starts, why, sizeof why) != 0) {
        fprintf(err, "rollsim calibrate: --starts %d: %s\n", starts, why);
        status = RS_EXIT_USAGE;
    }
    if (status == RS_EXIT_OK && from_library) {
        char message[1024];
        if (rs_library_read(rs_option(&set, "library")->text, &library, message,
                            sizeof message) != 0) {
            fprintf(err, "rollsim calibrate: --library: %s\n", message);
            status = RS_EXIT_USAGE;
        } else {
            status = load_library(&set, &library, cal, err);
        }
    } else if (status == RS_EXIT_OK) {
        status = load_single(&set, cal, err);
    }
    if (status == RS_EXIT_OK)
        status = run_calibration(&set, cal, starts, refine_count, from_library, out, err);
    for (int t = 0; cal->tests && t < cal->test_count; t++)
        rs_scenario_source_free(cal->tests[t].source);
    free(cal->tests);
    rs_library_free(&library);
    for (int k = 0; k < cal->free_count; k++) rs_vary_free(&cal->free[k]);
    free(cal);
    return status;
}
