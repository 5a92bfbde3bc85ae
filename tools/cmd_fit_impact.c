/* rollsim fit-impact: find e, mu, phi, r that reproduce measured impacts (the paper's Table 2). */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim/fit_impact.h"
#include "tools/cli.h"
#include "tools/impact_domain.h"
#include "tools/impact_table.h"
#include "tools/report.h"

static const rs_option_spec fit_options[] = {
    {"weight", RS_OPTION_QUANTITY, RS_DIM_FORCE, "vehicle weight (4494lb); or --mass"},
    {"mass", RS_OPTION_QUANTITY, RS_DIM_MASS, "vehicle mass (2038kg); or --weight"},
    {"k", RS_OPTION_QUANTITY, RS_DIM_LENGTH, "roll radius of gyration (2.12ft)"},
    {"vy", RS_OPTION_QUANTITY, RS_DIM_SPEED, "measured ground-plane velocity before (29.5mph)"},
    {"vz", RS_OPTION_QUANTITY, RS_DIM_SPEED, "measured vertical velocity before (-3.4mph)"},
    {"omega", RS_OPTION_QUANTITY, RS_DIM_ANGULAR_RATE, "measured roll velocity before (-62deg/s)"},
    {"dt", RS_OPTION_QUANTITY, RS_DIM_TIME, "impact duration (0.225s)"},
    {"e", RS_OPTION_QUANTITY, RS_DIM_NONE, "fix the restitution"},
    {"e-range", RS_OPTION_RANGE, RS_DIM_NONE, "free restitution within LO:HI (default 0:1)"},
    {"mu", RS_OPTION_QUANTITY, RS_DIM_NONE, "fix the impulse ratio"},
    {"mu-range", RS_OPTION_RANGE, RS_DIM_NONE, "free impulse ratio within LO:HI (default -1:1)"},
    {"phi", RS_OPTION_QUANTITY, RS_DIM_ANGLE, "fix the impact angle"},
    {"phi-range", RS_OPTION_RANGE, RS_DIM_ANGLE, "free impact angle within LO:HI (88:109deg)"},
    {"r", RS_OPTION_QUANTITY, RS_DIM_LENGTH, "fix the impact radius"},
    {"r-range", RS_OPTION_RANGE, RS_DIM_LENGTH, "free impact radius within LO:HI (36.3:37.9in)"},
    {"dvy", RS_OPTION_QUANTITY, RS_DIM_SPEED, "measured ground-plane velocity change"},
    {"dvz", RS_OPTION_QUANTITY, RS_DIM_SPEED, "measured vertical velocity change"},
    {"domega", RS_OPTION_QUANTITY, RS_DIM_ANGULAR_RATE, "measured roll velocity change"},
    {"unc-dvy", RS_OPTION_QUANTITY, RS_DIM_SPEED, "uncertainty of --dvy (> 0)"},
    {"unc-dvz", RS_OPTION_QUANTITY, RS_DIM_SPEED, "uncertainty of --dvz (> 0)"},
    {"unc-domega", RS_OPTION_QUANTITY, RS_DIM_ANGULAR_RATE, "uncertainty of --domega (> 0)"},
    {"csv", RS_OPTION_TEXT, RS_DIM_NONE,
     "fit every row of FILE (layout of tests/data/impacts-2008-01-0178.csv)"},
    {"csv-targets", RS_OPTION_TEXT, RS_DIM_NONE,
     "with --csv: fit the video_* columns (default) or the paper's model_* columns"},
    {"csv-fix", RS_OPTION_TEXT, RS_DIM_NONE,
     "with --csv: fix e, mu or both (\"e,mu\") at each row's model_e, model_mu"},
    {"starts", RS_OPTION_INTEGER, RS_DIM_NONE, "multistart points of the global stage (default 32)"},
    {"units", RS_OPTION_TEXT, RS_DIM_NONE, "output units: si (default) or us"},
    {"json", RS_OPTION_FLAG, RS_DIM_NONE, "print JSON (SI values)"},
};
enum { FIT_OPTION_COUNT = sizeof fit_options / sizeof fit_options[0] };

/* The paper reports its model's changes to 0.1 mph and 1 deg/s: fitting those figures, half a
 * last digit is their uncertainty. */
#define MODEL_SPEED_RESOLUTION (0.05 * 0.44704)
#define MODEL_RATE_RESOLUTION (0.5 * 3.14159265358979323846 / 180.0)

static const char *const parameter_option[RS_FIT_PARAMETER_COUNT] = {"e", "mu", "phi", "r"};
static const char *const target_option[RS_FIT_TARGET_COUNT] = {"dvy", "dvz", "domega"};

void rs_help_fit_impact(FILE *out)
{
    fprintf(out,
            "usage: rollsim fit-impact --weight W --k K --vy V --vz V --omega W --dt T\n"
            "           (--e E | --e-range LO:HI) (--mu MU | --mu-range LO:HI)\n"
            "           (--phi A | --phi-range LO:HI) (--r R | --r-range LO:HI)\n"
            "           [--dvy V --unc-dvy U] [--dvz V --unc-dvz U] [--domega W --unc-domega U]\n"
            "       rollsim fit-impact --csv FILE [--csv-targets video|model] [--csv-fix e,mu]\n\n"
            "Finds the restitution, impulse ratio, impact angle and radius of the planar impact\n"
            "model that reproduce a measured impact, as SAE 2008-01-0178 did for its Table 2.\n"
            "Minimises the sum of squared residuals in units of their uncertainty with NLopt\n"
            "(BOBYQA from the middle of the ranges and --starts Halton points; deterministic).\n"
            "With more free parameters than measurements, the solution nearest the middle of\n"
            "the ranges is reported. With --csv, phi and r are free in each row's measured\n"
            "ranges, e and mu free unless fixed.\n\n");
    rs_option_value values[FIT_OPTION_COUNT];
    rs_option_set set = {"fit-impact", fit_options, FIT_OPTION_COUNT, values, {0}, 0};
    rs_print_option_help(&set, out);
    static const char *const examples[] = {
        "rollsim fit-impact --weight 4494lb --k 2.12ft --vy 29.5mph --vz -3.4mph --omega -62deg/s \\",
        "    --dt 0.225s --phi-range 88:109deg --r-range 36.3:37.9in \\",
        "    --dvy -4.9mph --unc-dvy 1mph --dvz 6.7mph --unc-dvz 1mph --domega -163deg/s --unc-domega 25deg/s",
        "rollsim fit-impact --csv tests/data/impacts-2008-01-0178.csv --units us",
        "rollsim fit-impact --csv tests/data/impacts-2008-01-0178.csv --csv-fix e,mu --csv-targets model",
        NULL};
    rs_print_examples(out, examples);
}

/* One parameter from --X or --X-range, else the given default range (none: required). */
static int read_parameter(const rs_option_set *set, rs_fit_parameter p, const double *default_range,
                          rs_fit_range *range, FILE *err)
{
    char range_name[32];
    snprintf(range_name, sizeof range_name, "%s-range", parameter_option[p]);
    bool fixed = rs_option_is_set(set, parameter_option[p]);
    bool ranged = rs_option_is_set(set, range_name);
    if (fixed && ranged) {
        fprintf(err, "rollsim fit-impact: give --%s or --%s, not both\n", parameter_option[p],
                range_name);
        return -1;
    }
    if (fixed) {
        *range = (rs_fit_range){.free = false, .value = rs_option(set, parameter_option[p])->value};
    } else if (ranged) {
        const rs_option_value *v = rs_option(set, range_name);
        *range = (rs_fit_range){.free = true, .lo = v->lo, .hi = v->hi};
    } else if (default_range) {
        *range = (rs_fit_range){.free = true, .lo = default_range[0], .hi = default_range[1]};
    } else {
        fprintf(err, "rollsim fit-impact: give --%s or --%s\n", parameter_option[p], range_name);
        return -1;
    }
    return 0;
}

static int read_targets(const rs_option_set *set, rs_fit_impact_def *def, FILE *err)
{
    for (int t = 0; t < RS_FIT_TARGET_COUNT; t++) {
        char unc_name[32];
        snprintf(unc_name, sizeof unc_name, "unc-%s", target_option[t]);
        bool value = rs_option_is_set(set, target_option[t]);
        bool unc = rs_option_is_set(set, unc_name);
        if (value != unc) {
            fprintf(err, "rollsim fit-impact: --%s and --%s go together\n", target_option[t],
                    unc_name);
            return -1;
        }
        if (!value) continue;
        def->target[t] = (rs_fit_target){true, rs_option(set, target_option[t])->value,
                                         rs_option(set, unc_name)->value};
        if (!(def->target[t].uncertainty > 0.0)) {
            fprintf(err, "rollsim fit-impact: --%s must be > 0\n", unc_name);
            return -1;
        }
    }
    return 0;
}

static const double default_restitution_range[2] = {0.0, 1.0};
static const double default_impulse_ratio_range[2] = {-1.0, 1.0};

static int read_single_fit(const rs_option_set *set, rs_fit_impact_def *def, FILE *err)
{
    if (rs_read_impact_body(set, &def->body, err) != 0) return -1;
    if (rs_read_velocity_before(set, &def->before, err) != 0) return -1;
    if (rs_require_options(set, (const char *const[]){"dt", NULL}, err) != 0) return -1;
    def->duration = rs_option(set, "dt")->value;
    const double *defaults[RS_FIT_PARAMETER_COUNT] = {default_restitution_range,
                                                      default_impulse_ratio_range, NULL, NULL};
    bool any_free = false, any_target = false;
    for (int p = 0; p < RS_FIT_PARAMETER_COUNT; p++) {
        if (read_parameter(set, p, defaults[p], &def->parameter[p], err) != 0) return -1;
        any_free |= def->parameter[p].free;
    }
    if (read_targets(set, def, err) != 0) return -1;
    for (int t = 0; t < RS_FIT_TARGET_COUNT; t++) any_target |= def->target[t].used;
    if (any_free && !any_target) {
        fprintf(err, "rollsim fit-impact: free parameters need at least one measured change: "
                     "--dvy, --dvz or --domega, each with its --unc-\n");
        return -1;
    }
    return 0;
}

/* --csv-fix "e", "mu", "e,mu": which parameters come from the model_* columns. */
static int read_csv_fix(const rs_option_set *set, bool fix[RS_FIT_PARAMETER_COUNT], FILE *err)
{
    memset(fix, 0, RS_FIT_PARAMETER_COUNT * sizeof *fix);
    if (!rs_option_is_set(set, "csv-fix")) return 0;
    char list[64];
    snprintf(list, sizeof list, "%s", rs_option(set, "csv-fix")->text);
    for (char *save = NULL, *word = strtok_r(list, ",", &save); word;
         word = strtok_r(NULL, ",", &save)) {
        if (strcmp(word, "e") == 0) fix[RS_FIT_RESTITUTION] = true;
        else if (strcmp(word, "mu") == 0) fix[RS_FIT_IMPULSE_RATIO] = true;
        else {
            fprintf(err, "rollsim fit-impact: --csv-fix: '%s' is not e or mu\n", word);
            return -1;
        }
    }
    return 0;
}

typedef struct csv_settings {
    bool model_targets;
    bool fix[RS_FIT_PARAMETER_COUNT];
} csv_settings;

static int read_csv_settings(const rs_option_set *set, csv_settings *cs, FILE *err)
{
    static const char *const from_file[] = {"weight", "mass", "k", "vy", "vz", "omega", "dt",
                                            "phi", "phi-range", "r", "r-range", "dvy", "dvz",
                                            "domega", "unc-dvy", "unc-dvz", "unc-domega"};
    for (size_t i = 0; i < sizeof from_file / sizeof *from_file; i++)
        if (rs_option_is_set(set, from_file[i])) {
            fprintf(err, "rollsim fit-impact: --%s comes from the file with --csv\n", from_file[i]);
            return -1;
        }
    cs->model_targets = false;
    if (rs_option_is_set(set, "csv-targets")) {
        const char *which = rs_option(set, "csv-targets")->text;
        if (strcmp(which, "model") == 0) cs->model_targets = true;
        else if (strcmp(which, "video") != 0) {
            fprintf(err, "rollsim fit-impact: --csv-targets: '%s' is not video or model\n", which);
            return -1;
        }
    }
    return read_csv_fix(set, cs->fix, err);
}

static int csv_row_fit(const rs_option_set *set, const csv_settings *cs, const char *path,
                       const rs_impact_row *row, rs_fit_impact_def *def, FILE *err)
{
    def->body = row->body;
    def->before = row->before;
    def->duration = row->duration;
    if ((cs->model_targets || cs->fix[0] || cs->fix[1]) && !row->has_model) {
        fprintf(err, "rollsim fit-impact: %s: line %d: model_e, model_mu, model_dvy, model_dvz, "
                     "model_dw are needed for --csv-targets model and --csv-fix\n", path, row->line);
        return -1;
    }
    const double *defaults[2] = {default_restitution_range, default_impulse_ratio_range};
    const double model_value[2] = {row->model_restitution, row->model_impulse_ratio};
    for (int p = 0; p < 2; p++) {
        if (cs->fix[p]) def->parameter[p] = (rs_fit_range){.free = false, .value = model_value[p]};
        else if (read_parameter(set, p, defaults[p], &def->parameter[p], err) != 0) return -1;
    }
    def->parameter[RS_FIT_IMPACT_ANGLE] = (rs_fit_range){true, 0, row->phi_min, row->phi_max};
    def->parameter[RS_FIT_IMPACT_RADIUS] = (rs_fit_range){true, 0, row->r_min, row->r_max};
    rs_roll_plane_velocity change = cs->model_targets ? row->model_change : row->video_change;
    rs_roll_plane_velocity unc = cs->model_targets
        ? (rs_roll_plane_velocity){MODEL_SPEED_RESOLUTION, MODEL_SPEED_RESOLUTION,
                                   MODEL_RATE_RESOLUTION}
        : row->video_change_unc;
    def->target[RS_FIT_DELTA_GROUND] = (rs_fit_target){true, change.ground, unc.ground};
    def->target[RS_FIT_DELTA_VERTICAL] = (rs_fit_target){true, change.vertical, unc.vertical};
    def->target[RS_FIT_DELTA_ROLL_RATE] = (rs_fit_target){true, change.roll_rate, unc.roll_rate};
    return 0;
}

static cJSON *fit_json(const rs_fit_impact_def *def, const rs_fit_impact_result *fit)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "units", "SI");
    cJSON_AddNumberToObject(o, "restitution", fit->fitted.contact.restitution);
    cJSON_AddNumberToObject(o, "impulse_ratio", fit->fitted.contact.impulse_ratio);
    cJSON_AddNumberToObject(o, "phi", fit->fitted.pose.impact_angle);
    cJSON_AddNumberToObject(o, "r", fit->fitted.pose.impact_radius);
    cJSON_AddNumberToObject(o, "delta_vz", fit->impact.change.vertical);
    cJSON_AddNumberToObject(o, "delta_vy", fit->impact.change.ground);
    cJSON_AddNumberToObject(o, "delta_omega", fit->impact.change.roll_rate);
    cJSON_AddNumberToObject(o, "energy_loss", fit->impact.energy_loss);
    cJSON_AddNumberToObject(o, "energy_loss_fraction", fit->impact.energy_loss_fraction);
    cJSON *residuals = cJSON_AddObjectToObject(o, "residuals");
    for (int t = 0; t < RS_FIT_TARGET_COUNT; t++)
        if (def->target[t].used)
            cJSON_AddNumberToObject(residuals, rs_fit_target_name(t), fit->residual[t]);
    cJSON_AddBoolToObject(o, "within_uncertainty", fit->within_uncertainty);
    cJSON *free_list = cJSON_AddArrayToObject(o, "free_parameters");
    for (int p = 0; p < RS_FIT_PARAMETER_COUNT; p++)
        if (def->parameter[p].free)
            cJSON_AddItemToArray(free_list, cJSON_CreateString(rs_fit_parameter_name(p)));
    cJSON_AddBoolToObject(o, "underdetermined", fit->underdetermined);
    cJSON_AddNumberToObject(o, "chi_squared", fit->chi_squared);
    cJSON_AddNumberToObject(o, "evaluations", fit->evaluations);
    return o;
}

static void print_json(FILE *out, cJSON *json)
{
    char *text = cJSON_Print(json);
    fprintf(out, "%s\n", text);
    free(text);
    cJSON_Delete(json);
}

static void print_parameter(FILE *out, const char *label, rs_fit_parameter p,
                            const rs_fit_impact_def *def, double value, rs_dimension dim,
                            rs_unit_system u, int decimals)
{
    const rs_fit_range *range = &def->parameter[p];
    char v[48], lo[48], hi[48];
    rs_format_quantity(v, sizeof v, value, dim, u, decimals);
    if (range->free)
        fprintf(out, "  %-22s %16s   free in %s .. %s\n", label, v,
                rs_format_quantity(lo, sizeof lo, range->lo, dim, u, decimals),
                rs_format_quantity(hi, sizeof hi, range->hi, dim, u, decimals));
    else
        fprintf(out, "  %-22s %16s   fixed\n", label, v);
}

static void print_fit(FILE *out, const rs_fit_impact_def *def, const rs_fit_impact_result *fit,
                      rs_unit_system u)
{
    const rs_impact_def *f = &fit->fitted;
    fprintf(out, "Fit of the planar impact model (SAE 2008-01-0178), units %s\n",
            u == RS_UNITS_US ? "US" : "SI");
    fprintf(out, "  %d free parameter%s, %d measured change%s", fit->free_count,
            fit->free_count == 1 ? "" : "s", fit->target_count, fit->target_count == 1 ? "" : "s");
    if (fit->underdetermined)
        fprintf(out, ":\n  more unknowns than measurements, so a family of solutions fits; this is\n"
                     "  the member nearest the middle of the ranges");
    fprintf(out, "\n\nparameters\n");
    print_parameter(out, "restitution e", RS_FIT_RESTITUTION, def, f->contact.restitution,
                    RS_DIM_NONE, u, 3);
    print_parameter(out, "impulse ratio mu", RS_FIT_IMPULSE_RATIO, def, f->contact.impulse_ratio,
                    RS_DIM_NONE, u, 3);
    print_parameter(out, "impact angle phi", RS_FIT_IMPACT_ANGLE, def, f->pose.impact_angle,
                    RS_DIM_ANGLE, u, 2);
    print_parameter(out, "impact radius r", RS_FIT_IMPACT_RADIUS, def, f->pose.impact_radius,
                    RS_DIM_LENGTH, u, 3);
    fprintf(out, "\n  %-22s %16s %16s %16s\n", "change", "model", "measured", "residual/unc");
    static const rs_dimension dims[RS_FIT_TARGET_COUNT] = {RS_DIM_SPEED, RS_DIM_SPEED,
                                                           RS_DIM_ANGULAR_RATE};
    static const char *const labels[RS_FIT_TARGET_COUNT] = {"dVy", "dVz", "dw"};
    const double model[RS_FIT_TARGET_COUNT] = {fit->impact.change.ground,
                                               fit->impact.change.vertical,
                                               fit->impact.change.roll_rate};
    for (int t = 0; t < RS_FIT_TARGET_COUNT; t++) {
        char m[48], meas[48] = "-", res[32] = "-";
        int decimals = dims[t] == RS_DIM_SPEED ? 2 : 1;
        rs_format_quantity(m, sizeof m, model[t], dims[t], u, decimals);
        if (def->target[t].used) {
            rs_format_quantity(meas, sizeof meas, def->target[t].value, dims[t], u, decimals);
            snprintf(res, sizeof res, "%+.2f", fit->residual[t]);
        }
        fprintf(out, "  %-22s %16s %16s %16s\n", labels[t], m, meas, res);
    }
    char energy[48];
    fprintf(out, "  %-22s %16s   (%.1f %% of the pre-impact kinetic energy)\n", "energy loss dE",
            rs_format_quantity(energy, sizeof energy, fit->impact.energy_loss, RS_DIM_ENERGY, u, 0),
            100.0 * fit->impact.energy_loss_fraction);
    fprintf(out, "\nwithin measurement uncertainty: %s (chi^2 %.3g, %d model evaluations)\n",
            fit->within_uncertainty ? "yes" : "no", fit->chi_squared, fit->evaluations);
}

static void print_csv_header(FILE *out, rs_unit_system u)
{
    char unit[5][20];
    const rs_dimension dims[5] = {RS_DIM_ANGLE, RS_DIM_LENGTH, RS_DIM_SPEED, RS_DIM_ANGULAR_RATE,
                                  RS_DIM_ENERGY};
    for (int i = 0; i < 5; i++) snprintf(unit[i], sizeof unit[i], "[%s]", rs_output_unit(dims[i], u));
    fprintf(out, "%-7s %-20s %6s %7s %7s %7s %7s %7s %8s %8s %6s %6s %6s %s\n", "impact", "part",
            "e", "mu", "phi", "r", "dVy", "dVz", "dw", "dE", "z_dVy", "z_dVz", "z_dw", "within");
    fprintf(out, "%-7s %-20s %6s %7s %7s %7s %7s %7s %8s %8s\n", "", "", "", "", unit[0], unit[1],
            unit[2], unit[2], unit[3], unit[4]);
}

static void print_csv_row(FILE *out, const rs_impact_row *row, const rs_fit_impact_result *fit,
                          rs_unit_system u)
{
    fprintf(out, "%-7s %-20.20s %6.3f %7.3f %7.2f %7.3f %7.2f %7.2f %8.1f %8.0f %+6.2f %+6.2f "
                 "%+6.2f %s\n",
            row->label, row->part, fit->fitted.contact.restitution,
            fit->fitted.contact.impulse_ratio,
            rs_to_output(fit->fitted.pose.impact_angle, RS_DIM_ANGLE, u),
            rs_to_output(fit->fitted.pose.impact_radius, RS_DIM_LENGTH, u),
            rs_to_output(fit->impact.change.ground, RS_DIM_SPEED, u),
            rs_to_output(fit->impact.change.vertical, RS_DIM_SPEED, u),
            rs_to_output(fit->impact.change.roll_rate, RS_DIM_ANGULAR_RATE, u),
            rs_to_output(fit->impact.energy_loss, RS_DIM_ENERGY, u),
            fit->residual[0], fit->residual[1], fit->residual[2],
            fit->within_uncertainty ? "yes" : "no");
}

static int run_fit(rs_fit_impact_def *def, const rs_option_set *set, rs_fit_impact_result *fit,
                   const char *where, FILE *err)
{
    if (rs_option_is_set(set, "starts")) def->starts = (int)rs_option(set, "starts")->value;
    char message[300];
    if (rs_fit_impact_def_in_domain(def, message, sizeof message) != 0 ||
        rs_fit_impact(def, fit, message, sizeof message) != 0 ||
        rs_fit_impact_result_in_domain(def, fit, message, sizeof message) != 0) {
        fprintf(err, "rollsim fit-impact: %s%s\n", where, message);
        return -1;
    }
    return 0;
}

static int fit_csv(const rs_option_set *set, rs_unit_system units, FILE *out, FILE *err)
{
    csv_settings cs;
    if (read_csv_settings(set, &cs, err) != 0) return RS_EXIT_USAGE;
    const char *path = rs_option(set, "csv")->text;
    rs_impact_row *rows;
    int count;
    char message[512];
    if (rs_read_impact_table(path, &rows, &count, message, sizeof message) != 0) {
        fprintf(err, "rollsim fit-impact: %s\n", message);
        return RS_EXIT_FAILURE;
    }
    bool json = rs_option_is_set(set, "json");
    cJSON *array = json ? cJSON_CreateArray() : NULL;
    int status = RS_EXIT_OK;
    for (int i = 0; i < count && status == RS_EXIT_OK; i++) {
        rs_fit_impact_def def = rs_default_fit_impact_def();
        rs_fit_impact_result fit;
        char where[300];
        snprintf(where, sizeof where, "%s: line %d: ", path, rows[i].line);
        if (csv_row_fit(set, &cs, path, &rows[i], &def, err) != 0) status = RS_EXIT_USAGE;
        else if (run_fit(&def, set, &fit, where, err) != 0) status = RS_EXIT_FAILURE;
        else if (json) {
            cJSON *o = fit_json(&def, &fit);
            cJSON_AddStringToObject(o, "impact", rows[i].label);
            cJSON_AddStringToObject(o, "part", rows[i].part);
            cJSON_AddItemToArray(array, o);
        } else {
            if (i == 0) print_csv_header(out, units);
            print_csv_row(out, &rows[i], &fit, units);
        }
    }
    if (json && status == RS_EXIT_OK) print_json(out, array);
    else cJSON_Delete(array);
    free(rows);
    return status;
}

int rs_cmd_fit_impact(int argc, char **argv, FILE *out, FILE *err)
{
    rs_option_value values[FIT_OPTION_COUNT];
    rs_option_set set = {"fit-impact", fit_options, FIT_OPTION_COUNT, values, {0}, 0};
    rs_unit_system units;
    if (rs_parse_options(&set, argc, argv, err) != 0) return RS_EXIT_USAGE;
    if (set.positional_count > 0) {
        fprintf(err, "rollsim fit-impact: unexpected argument '%s'\n", set.positional[0]);
        return RS_EXIT_USAGE;
    }
    if (rs_read_unit_system(&set, &units, err) != 0) return RS_EXIT_USAGE;
    if (rs_option_is_set(&set, "starts") && rs_option(&set, "starts")->value < 1) {
        fprintf(err, "rollsim fit-impact: --starts must be at least 1\n");
        return RS_EXIT_USAGE;
    }
    if (rs_option_is_set(&set, "csv")) return fit_csv(&set, units, out, err);
    if (rs_option_is_set(&set, "csv-targets") || rs_option_is_set(&set, "csv-fix")) {
        fprintf(err, "rollsim fit-impact: --csv-targets and --csv-fix need --csv\n");
        return RS_EXIT_USAGE;
    }

    rs_fit_impact_def def = rs_default_fit_impact_def();
    rs_fit_impact_result fit;
    if (read_single_fit(&set, &def, err) != 0) return RS_EXIT_USAGE;
    if (run_fit(&def, &set, &fit, "", err) != 0) return RS_EXIT_FAILURE;
    if (rs_option_is_set(&set, "json")) print_json(out, fit_json(&def, &fit));
    else print_fit(out, &def, &fit, units);
    return RS_EXIT_OK;
}
