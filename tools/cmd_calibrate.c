/* rollsim calibrate: the free parameters that make the simulation match what was measured. */
#include <cjson/cJSON.h>
#include <math.h>
#include <nlopt.h>
#include <stdlib.h>
#include <string.h>

#include "sim/batch.h"
#include "sim/config.h"
#include "sim/error.h"
#include "tools/cli.h"
#include "tools/csv_cells.h"
#include "tools/progress.h"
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
    {"free", RS_OPTION_LIST, RS_DIM_NONE, "a path free within a range: KEY=LO:HI (0.1:0.3); repeatable"},
    {"set", RS_OPTION_LIST, RS_DIM_NONE, "a fixed override (as for run)"},
    {"starts", RS_OPTION_INTEGER, RS_DIM_NONE, "points of the global stage (default 32 per free parameter)"},
    {"refine", RS_OPTION_INTEGER, RS_DIM_NONE, "best points refined locally (default 3)"},
    {"threads", RS_OPTION_INTEGER, RS_DIM_NONE, "threads for the global stage (default: all cores)"},
    {"json", RS_OPTION_FLAG, RS_DIM_NONE, "print the result as JSON (SI)"},
    {"quiet", RS_OPTION_FLAG, RS_DIM_NONE, "no progress bar"},
};
enum { CALIBRATE_OPTION_COUNT = sizeof calibrate_options / sizeof calibrate_options[0] };

void rs_help_calibrate(FILE *out)
{
    fprintf(out,
            "usage: rollsim calibrate SCENARIO.yaml --targets TARGETS.yaml --free KEY=LO:HI ...\n"
            "                         [--set KEY=VALUE ...] [--starts N] [--refine K] [--json]\n\n"
            "Finds the values of the --free paths, within their ranges, that make the simulation\n"
            "match the measurements, each weighted by its uncertainty: minimises the sum of\n"
            "squared residuals in uncertainties. Outcomes jump when the sequence of impacts\n"
            "changes, so a global stage runs a Halton set of points over the ranges, then over\n"
            "boxes a fifth as wide around the best point, four times (in parallel), then NLopt's\n"
            "Subplex refines the best few. Prints the parameters, every target's residual, and\n"
            "how many simulations it took.\n\n"
            "TARGETS.yaml (each value with its unit; any subset):\n"
            "  quarter_turns: {value: 4, uncertainty: 0.5}\n"
            "  rest_orientation: wheels          # a mismatch costs a 3-sigma miss\n"
            "  roll_distance: {value: 70 ft, uncertainty: 3 ft}\n"
            "  travel_distance, duration, trip_speed, average_deceleration, peak_roll_rate: likewise\n"
            "  impacts:                          # the simulated impacts, in order; dvy, dvz, dw\n"
            "                                    # are set beside each one's net change over dt\n"
            "    - {impact: 1, time: {value: 0.16 s, uncertainty: 0.02 s},\n"
            "       vy: {value: 29.5 mph, uncertainty: 0.7 mph}, vz: ..., w: ..., dvy: ..., dvz: ..., dw: ...}\n\n"
            "TARGETS.csv: measured impacts, one row each in order, laid out like\n"
            "tests/data/impacts-2008-01-0178.csv or 'rollsim analyze --csv' (the unit in each\n"
            "column name): vy_i, vz_i, w_i, video_dvy, video_dvz, video_dw, each with its\n"
            "uncertainty (vy_i_unc, vz_i_unc, w_i_unc, dvy_unc, dvz_unc, dw_unc). With analyze's\n"
            "dt_s, window_start_s and pre_s the simulation is referred by free flight to the\n"
            "measurement: v_z,i by +g (window start - pre), dVz by -g (dt_s - dt).\n\n");
    rs_option_value values[CALIBRATE_OPTION_COUNT];
    rs_option_set set = {"calibrate", calibrate_options, CALIBRATE_OPTION_COUNT, values, {0}, 0};
    rs_print_option_help(&set, out);
}

typedef enum target_kind {
    T_QUARTER_TURNS, T_ROLL_DISTANCE, T_TRAVEL_DISTANCE, T_DURATION, T_TRIP_SPEED,
    T_AVERAGE_DECELERATION, T_PEAK_ROLL_RATE,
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

typedef struct calibration {
    rs_vary free[MAX_FREE];     /* count 2: [lo, hi] in the unit typed */
    int free_count;
    target targets[MAX_TARGETS];
    int target_count;
    int rest;                   /* measured rest orientation, or -1 */
    const rs_scenario_source *source;
    long evaluations;
    /* the global stage's points, in the unit cube */
    const double *points;
} calibration;

/* ---- targets ------------------------------------------------------------------------------ */

static void read_value(rs_config_reader *rd, const rs_config_node *map, const char *key,
                       rs_dimension dim, target_kind kind, int impact, calibration *cal)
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
static int read_csv_targets(const char *path, calibration *cal, char *err, size_t errlen)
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
                                  "be > 0", path, row + 1, t.cells[0][u]);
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

static int read_targets(const char *path, calibration *cal, FILE *err)
{
    size_t length = strlen(path);
    if (length > 4 && strcmp(path + length - 4, ".csv") == 0) {
        char message[600];
        cal->rest = -1;
        if (read_csv_targets(path, cal, message, sizeof message) != 0) {
            fprintf(err, "rollsim calibrate: --targets: %s\n", message);
            return -1;
        }
        return 0;
    }
    static const char *const rests[] = {"wheels", "passenger_side", "roof", "driver_side",
                                        "nose", "tail", NULL};
    rs_config *config;
    char message[512];
    if (rs_config_load(path, &config, message, sizeof message) != 0) {
        fprintf(err, "rollsim calibrate: --targets: %s\n", message);
        return -1;
    }
    rs_config_reader rd = {.config = config};
    read_value(&rd, NULL, "quarter_turns", RS_DIM_NONE, T_QUARTER_TURNS, 0, cal);
    read_value(&rd, NULL, "roll_distance", RS_DIM_LENGTH, T_ROLL_DISTANCE, 0, cal);
    read_value(&rd, NULL, "travel_distance", RS_DIM_LENGTH, T_TRAVEL_DISTANCE, 0, cal);
    read_value(&rd, NULL, "duration", RS_DIM_TIME, T_DURATION, 0, cal);
    read_value(&rd, NULL, "trip_speed", RS_DIM_SPEED, T_TRIP_SPEED, 0, cal);
    read_value(&rd, NULL, "average_deceleration", RS_DIM_ACCELERATION, T_AVERAGE_DECELERATION, 0, cal);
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
        fprintf(err, "rollsim calibrate: --targets: %s\n", rd.error);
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
    default: return o->peak_roll_rate;
    }
}

static double chi_squared(const calibration *cal, const rs_batch_result *r)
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

static double local_objective(unsigned n, const double *x, double *grad, void *data)
{
    (void)n;
    (void)grad;
    calibration *cal = data;
    rs_batch_assignments a;
    rs_batch_result *r = malloc(sizeof *r);
    if (!r) return HUGE_VAL;
    assignments_at(cal, x, &a);
    rs_batch_run_one(cal->source, &a, r);
    cal->evaluations++;
    double chi2 = chi_squared(cal, r);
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
            fprintf(err, "rollsim calibrate: --free %s: expected KEY=LO:HI with LO < HI\n", text);
            return -1;
        }
        cal->free_count++;
        if (!(cal->free[i].values[0] < cal->free[i].values[1])) {
            fprintf(err, "rollsim calibrate: --free %s: LO must be below HI\n", text);
            return -1;
        }
    }
    return 0;
}

static int integer_option(const rs_option_set *set, const char *name, int fallback, int lo,
                          FILE *err)
{
    if (!rs_option_is_set(set, name)) return fallback;
    int v = (int)rs_option(set, name)->value;
    if (v < lo) {
        fprintf(err, "rollsim calibrate: --%s must be at least %d\n", name, lo);
        return -1;
    }
    return v;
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

static void print_result(FILE *out, const calibration *cal, const double *x, double chi2,
                         const rs_batch_result *r)
{
    fprintf(out, "calibration: %ld simulations, chi^2 %.4g\n\nparameters\n", cal->evaluations, chi2);
    for (int k = 0; k < cal->free_count; k++)
        fprintf(out, "  %-40s %12.6g %s   (free in %g .. %g %s)\n", cal->free[k].key,
                value_of(cal, k, x), cal->free[k].unit, cal->free[k].values[0],
                cal->free[k].values[1], cal->free[k].unit);
    fprintf(out, "\n  %-28s %14s %14s %12s   (SI)\n", "target", "measured", "simulated", "residual/unc");
    bool within = true;
    for (int i = 0; i < cal->target_count; i++) {
        const target *t = &cal->targets[i];
        bool missing;
        double s = simulated(t, r, &missing), z = (s - t->value) / t->uncertainty;
        within = within && !missing && fabs(z) <= 1.0;
        if (missing) fprintf(out, "  %-28s %14.6g %14s %12s\n", t->name, t->value, "(none)", "-");
        else fprintf(out, "  %-28s %14.6g %14.6g %+12.2f\n", t->name, t->value, s, z);
    }
    if (cal->rest >= 0) {
        bool same = (int)r->outcome.rest_orientation == cal->rest;
        within = within && same;
        fprintf(out, "  %-28s %14s %14s %12s\n", "rest_orientation",
                rs_rest_orientation_name((rs_rest_orientation)cal->rest),
                rs_rest_orientation_name(r->outcome.rest_orientation), same ? "match" : "MISMATCH");
    }
    fprintf(out, "\nevery target within its uncertainty: %s\n", within ? "yes" : "no");
}

static cJSON *result_json(const calibration *cal, const double *x, double chi2,
                          const rs_batch_result *r)
{
    cJSON *j = cJSON_CreateObject();
    cJSON *params = cJSON_AddObjectToObject(j, "parameters");
    for (int k = 0; k < cal->free_count; k++) {
        cJSON *p = cJSON_AddObjectToObject(params, cal->free[k].key);
        cJSON_AddNumberToObject(p, "value", value_of(cal, k, x));
        cJSON_AddStringToObject(p, "unit", cal->free[k].unit);
    }
    cJSON *targets = cJSON_AddObjectToObject(j, "residuals");
    bool within = true;
    for (int i = 0; i < cal->target_count; i++) {
        bool missing;
        double z = (simulated(&cal->targets[i], r, &missing) - cal->targets[i].value) /
                   cal->targets[i].uncertainty;
        within = within && !missing && fabs(z) <= 1.0;
        if (missing) cJSON_AddNullToObject(targets, cal->targets[i].name);
        else cJSON_AddNumberToObject(targets, cal->targets[i].name, z);
    }
    if (cal->rest >= 0) {
        bool same = (int)r->outcome.rest_orientation == cal->rest;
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

/* Outcomes jump where the sequence of impacts changes, and the basin that matches a measured
 * rollover can be narrow. The global search therefore zooms: a Halton set over the whole ranges,
 * then sets over boxes a fifth as wide around each of the ZOOM_BOXES best distinct points so
 * far, ZOOM_STAGES stages in all, each in parallel; Subplex then refines the best
 * `refine_count` points found. */
#define ZOOM_STAGES 4
#define ZOOM_FACTOR 0.2

static double calibrate(calibration *cal, int starts, int refine_count, int threads, bool quiet,
                        FILE *err, double *best)
{
    int dims = cal->free_count;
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
        rs_progress progress;
        rs_progress_init(&progress, err, "points", quiet);
        rs_batch_def def = {cal->source, global_job, &box, 0, starts, threads, rs_progress_update,
                            &progress};
        rs_batch_run(&def, results);
        rs_progress_finish(&progress);
        cal->evaluations += starts;
        for (long i = 0; i < starts; i++, n++) {
            seen[n].chi2 = chi_squared(cal, &results[i]);
            box_point(&box, i, seen[n].x);
        }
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

int rs_cmd_calibrate(int argc, char **argv, FILE *out, FILE *err)
{
    rs_option_value values[CALIBRATE_OPTION_COUNT];
    rs_option_set set = {"calibrate", calibrate_options, CALIBRATE_OPTION_COUNT, values, {0}, 0};
    if (rs_parse_options(&set, argc, argv, err) != 0) return RS_EXIT_USAGE;
    calibration *cal = calloc(1, sizeof *cal);
    if (!cal) return RS_EXIT_FAILURE;
    int status = RS_EXIT_OK;
    int threads = integer_option(&set, "threads", 0, 0, err);
    int refine_count = integer_option(&set, "refine", 3, 1, err);
    if (set.positional_count != 1) {
        fprintf(err, "rollsim calibrate: give one scenario file; see 'rollsim help calibrate'\n");
        status = RS_EXIT_USAGE;
    } else if (!rs_option_is_set(&set, "targets")) {
        fprintf(err, "rollsim calibrate: --targets TARGETS.yaml is required\n");
        status = RS_EXIT_USAGE;
    } else if (threads < 0 || refine_count < 0 || read_free(&set, cal, err) != 0) {
        status = RS_EXIT_USAGE;
    }
    int starts = status == RS_EXIT_OK
                     ? integer_option(&set, "starts", 32 * cal->free_count, 1, err) : 0;
    if (starts < 0) status = RS_EXIT_USAGE;
    if (status == RS_EXIT_OK && read_targets(rs_option(&set, "targets")->text, cal, err) != 0)
        status = RS_EXIT_FAILURE;
    rs_scenario_source *source = NULL;
    if (status == RS_EXIT_OK && rs_load_scenario_source(&set, &source, err) != 0)
        status = RS_EXIT_FAILURE;
    if (status == RS_EXIT_OK) {
        /* A misspelt --free key fails every point alike: say so now. */
        cal->source = source;
        stage_box probe = {.cal = cal, .boxes = 1, .width = 1.0};
        rs_batch_def check = {source, global_job, &probe, 0, 1, 1, NULL, NULL};
        char message[RS_BATCH_ERROR_MAX];
        if (rs_batch_check_paths(&check, message, sizeof message) != 0) {
            fprintf(err, "rollsim calibrate: --free %s\n",
                    strncmp(message, "--set ", 6) == 0 ? message + 6 : message);
            status = RS_EXIT_USAGE;
        }
    }
    if (status == RS_EXIT_OK) {
        rs_sim_init();
        rs_sim_thread_init();
        cal->source = source;
        double x[MAX_FREE] = {0};
        double chi2 = calibrate(cal, starts, refine_count, threads, rs_option_is_set(&set, "quiet"),
                                err, x);
        rs_batch_assignments a;
        rs_batch_result *r = malloc(sizeof *r);
        assignments_at(cal, x, &a);
        if (r) rs_batch_run_one(source, &a, r);
        if (!r || !isfinite(chi2) || !r->ok) {
            fprintf(err, "rollsim calibrate: no point of the ranges gave a run: %s\n",
                    r ? r->error : "out of memory");
            status = RS_EXIT_FAILURE;
        } else if (rs_option_is_set(&set, "json")) {
            cJSON *json = result_json(cal, x, chi2, r);
            char *text = cJSON_Print(json);
            fprintf(out, "%s\n", text);
            free(text);
            cJSON_Delete(json);
        } else {
            print_result(out, cal, x, chi2, r);
        }
        free(r);
    }
    rs_scenario_source_free(source);
    for (int k = 0; k < cal->free_count; k++) rs_vary_free(&cal->free[k]);
    free(cal);
    return status;
}
