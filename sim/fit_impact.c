/* Fitting e, mu, phi, r of the impact model to a measured impact. See fit_impact.h. */
#include "sim/fit_impact.h"

#include <math.h>
#include <nlopt.h>
#include <stdio.h>

#include "sim/base/units.h"

/* A pose or parameter set the model rejects costs this much more than any real misfit, so the
 * optimiser walks back into the valid region. */
#define INVALID_PENALTY 1e12
/* Two chi^2 values closer than this are the same minimum (residuals are in uncertainties). */
#define CHI_SQUARED_TIE 1e-8
#define LOCAL_MAX_EVALUATIONS 4000

typedef struct fit_problem {
    const rs_fit_impact_def *def;
    int free_index[RS_FIT_PARAMETER_COUNT];   /* which parameter each optimiser coordinate is */
    int free_count;
    int evaluations;
    double chi_squared_limit;                  /* for the nearest-the-middle stage */
} fit_problem;

rs_fit_impact_def rs_default_fit_impact_def(void)
{
    rs_fit_impact_def def = {0};
    def.gravity = RS_STANDARD_GRAVITY;
    def.starts = 32;
    return def;
}

const char *rs_fit_parameter_name(rs_fit_parameter p)
{
    static const char *const names[RS_FIT_PARAMETER_COUNT] = {
        "restitution", "impulse_ratio", "phi", "r"};
    return (p >= 0 && p < RS_FIT_PARAMETER_COUNT) ? names[p] : "?";
}

const char *rs_fit_target_name(rs_fit_target_kind t)
{
    static const char *const names[RS_FIT_TARGET_COUNT] = {"delta_vy", "delta_vz", "delta_omega"};
    return (t >= 0 && t < RS_FIT_TARGET_COUNT) ? names[t] : "?";
}

/* The impact definition at a point of the unit cube of free parameters. */
static rs_impact_def impact_at(const fit_problem *fp, const double *unit)
{
    const rs_fit_impact_def *def = fp->def;
    double value[RS_FIT_PARAMETER_COUNT];
    for (int p = 0; p < RS_FIT_PARAMETER_COUNT; p++) value[p] = def->parameter[p].value;
    for (int i = 0; i < fp->free_count; i++) {
        const rs_fit_range *range = &def->parameter[fp->free_index[i]];
        double u = fmin(1.0, fmax(0.0, unit[i]));
        value[fp->free_index[i]] = range->lo + u * (range->hi - range->lo);
    }
    rs_impact_def impact = rs_default_impact_def();
    impact.body = def->body;
    impact.before = def->before;
    impact.contact.gravity = def->gravity;
    impact.contact.duration = def->duration;
    impact.contact.restitution = value[RS_FIT_RESTITUTION];
    impact.contact.impulse_ratio = value[RS_FIT_IMPULSE_RATIO];
    impact.pose.impact_angle = value[RS_FIT_IMPACT_ANGLE];
    impact.pose.impact_radius = value[RS_FIT_IMPACT_RADIUS];
    return impact;
}

static double model_change(const rs_impact_result *r, rs_fit_target_kind t)
{
    switch (t) {
    case RS_FIT_DELTA_GROUND: return r->change.ground;
    case RS_FIT_DELTA_VERTICAL: return r->change.vertical;
    default: return r->change.roll_rate;
    }
}

/* chi^2 of the model at a point; residuals written when asked. */
static double chi_squared_at(fit_problem *fp, const double *unit, double *residual,
                             rs_impact_status *status)
{
    fp->evaluations++;
    rs_impact_def impact = impact_at(fp, unit);
    rs_impact_result result;
    rs_impact_status s = rs_impact_solve(&impact, &result);
    if (status) *status = s;
    if (s != RS_IMPACT_OK) return INVALID_PENALTY;
    double chi2 = 0.0;
    for (int t = 0; t < RS_FIT_TARGET_COUNT; t++) {
        const rs_fit_target *target = &fp->def->target[t];
        double z = target->used ? (model_change(&result, t) - target->value) / target->uncertainty
                                : NAN;
        if (residual) residual[t] = z;
        if (target->used) chi2 += z * z;
    }
    return chi2;
}

static double chi_squared_objective(unsigned n, const double *x, double *grad, void *data)
{
    (void)n;
    (void)grad;
    return chi_squared_at(data, x, NULL, NULL);
}

/* The constraint of the nearest-the-middle stage: chi^2 - limit <= 0. */
static double chi_squared_constraint(unsigned n, const double *x, double *grad, void *data)
{
    (void)n;
    (void)grad;
    fit_problem *fp = data;
    return chi_squared_at(fp, x, NULL, NULL) - fp->chi_squared_limit;
}

static double distance_from_middle(unsigned n, const double *x, double *grad, void *data)
{
    (void)data;
    double sum = 0.0;
    for (unsigned i = 0; i < n; i++) {
        if (grad) grad[i] = 2.0 * (x[i] - 0.5);
        sum += (x[i] - 0.5) * (x[i] - 0.5);
    }
    return sum;
}

/* The i-th point of the Halton sequence in base b: a fixed, well-spread set of starts. */
static double halton(int index, int base)
{
    double f = 1.0, r = 0.0;
    for (int i = index; i > 0; i /= base) {
        f /= base;
        r += f * (i % base);
    }
    return r;
}

static nlopt_opt unit_cube_optimizer(nlopt_algorithm algorithm, int n)
{
    nlopt_opt opt = nlopt_create(algorithm, (unsigned)n);
    nlopt_set_lower_bounds1(opt, 0.0);
    nlopt_set_upper_bounds1(opt, 1.0);
    nlopt_set_xtol_abs1(opt, 1e-12);
    nlopt_set_ftol_abs(opt, 1e-15);
    nlopt_set_maxeval(opt, LOCAL_MAX_EVALUATIONS);
    nlopt_set_initial_step1(opt, 0.05);
    return opt;
}

/* Local BOBYQA (Subplex in one dimension, where BOBYQA has no quadratic model to build) from x;
 * x becomes the local minimum. */
static double local_minimum(fit_problem *fp, double *x)
{
    nlopt_opt opt = unit_cube_optimizer(fp->free_count >= 2 ? NLOPT_LN_BOBYQA : NLOPT_LN_SBPLX,
                                        fp->free_count);
    nlopt_set_min_objective(opt, chi_squared_objective, fp);
    double f = INVALID_PENALTY;
    if (nlopt_optimize(opt, x, &f) < 0) f = chi_squared_at(fp, x, NULL, NULL);
    nlopt_destroy(opt);
    return f;
}

/* Among chi^2-minimal points, moves x toward the middle of the ranges. Keeps x if the
 * constrained optimiser does not find a better feasible point. */
static void nearest_middle(fit_problem *fp, double chi_squared_min, double *x)
{
    int n = fp->free_count;
    double trial[RS_FIT_PARAMETER_COUNT];
    for (int i = 0; i < n; i++) trial[i] = x[i];
    fp->chi_squared_limit = chi_squared_min + CHI_SQUARED_TIE;
    nlopt_opt opt = unit_cube_optimizer(NLOPT_AUGLAG, n);
    nlopt_opt local = unit_cube_optimizer(n >= 2 ? NLOPT_LN_BOBYQA : NLOPT_LN_SBPLX, n);
    nlopt_set_local_optimizer(opt, local);
    nlopt_destroy(local);
    nlopt_set_maxeval(opt, 50000);
    nlopt_set_min_objective(opt, distance_from_middle, NULL);
    nlopt_add_inequality_constraint(opt, chi_squared_constraint, fp, 1e-9);
    double f;
    nlopt_optimize(opt, trial, &f);
    nlopt_destroy(opt);
    for (int i = 0; i < n; i++) trial[i] = fmin(1.0, fmax(0.0, trial[i]));
    bool feasible = chi_squared_at(fp, trial, NULL, NULL) <= fp->chi_squared_limit + 1e-9;
    if (feasible && distance_from_middle(n, trial, NULL, NULL) < distance_from_middle(n, x, NULL, NULL))
        for (int i = 0; i < n; i++) x[i] = trial[i];
}

static int check_definition(const rs_fit_impact_def *def, char *err, size_t errlen)
{
    for (int p = 0; p < RS_FIT_PARAMETER_COUNT; p++) {
        const rs_fit_range *range = &def->parameter[p];
        if (range->free && !(isfinite(range->lo) && isfinite(range->hi) && range->lo <= range->hi)) {
            snprintf(err, errlen, "the range of %s must be finite with LO <= HI",
                     rs_fit_parameter_name(p));
            return -1;
        }
    }
    int free_count = 0, target_count = 0;
    for (int p = 0; p < RS_FIT_PARAMETER_COUNT; p++) free_count += def->parameter[p].free;
    for (int t = 0; t < RS_FIT_TARGET_COUNT; t++) {
        const rs_fit_target *target = &def->target[t];
        if (!target->used) continue;
        target_count++;
        if (!isfinite(target->value) || !(isfinite(target->uncertainty) && target->uncertainty > 0)) {
            snprintf(err, errlen, "the measured %s needs a finite value and an uncertainty > 0",
                     rs_fit_target_name(t));
            return -1;
        }
    }
    if (free_count > 0 && target_count == 0) {
        snprintf(err, errlen, "free parameters need at least one measured change to fit "
                              "(delta_vy, delta_vz or delta_omega)");
        return -1;
    }
    if (def->starts < 1) {
        snprintf(err, errlen, "the fit needs at least one start, got %d", def->starts);
        return -1;
    }
    return 0;
}

static void make_problem(const rs_fit_impact_def *def, fit_problem *fp)
{
    *fp = (fit_problem){.def = def};
    for (int p = 0; p < RS_FIT_PARAMETER_COUNT; p++)
        if (def->parameter[p].free) fp->free_index[fp->free_count++] = p;
}

/* The global stage: the middle of the ranges, then def->starts Halton points, each polished
 * locally; the lowest chi^2 wins, and among ties the one nearest the middle. */
static double global_minimum(fit_problem *fp, double *best)
{
    static const int bases[RS_FIT_PARAMETER_COUNT] = {2, 3, 5, 7};
    int n = fp->free_count;
    double best_chi2 = INFINITY;
    for (int start = 0; start <= fp->def->starts; start++) {
        double x[RS_FIT_PARAMETER_COUNT];
        for (int i = 0; i < n; i++) x[i] = start == 0 ? 0.5 : halton(start, bases[i]);
        double chi2 = local_minimum(fp, x);
        bool better = chi2 < best_chi2 - CHI_SQUARED_TIE;
        bool tie_nearer = fabs(chi2 - best_chi2) <= CHI_SQUARED_TIE &&
                          distance_from_middle(n, x, NULL, NULL) <
                              distance_from_middle(n, best, NULL, NULL);
        if (better || tie_nearer) {
            best_chi2 = fmin(chi2, best_chi2);
            for (int i = 0; i < n; i++) best[i] = x[i];
        }
    }
    return best_chi2;
}

int rs_fit_impact(const rs_fit_impact_def *def, rs_fit_impact_result *result,
                  char *err, size_t errlen)
{
    if (check_definition(def, err, errlen) != 0) return -1;
    fit_problem fp;
    make_problem(def, &fp);
    rs_fit_impact_result out = {0};
    out.free_count = fp.free_count;
    for (int t = 0; t < RS_FIT_TARGET_COUNT; t++) out.target_count += def->target[t].used;
    out.underdetermined = out.free_count > out.target_count;

    double x[RS_FIT_PARAMETER_COUNT] = {0.5, 0.5, 0.5, 0.5};
    if (fp.free_count > 0) {
        double chi2 = global_minimum(&fp, x);
        if (out.underdetermined) nearest_middle(&fp, chi2, x);
    }
    rs_impact_status status;
    out.chi_squared = chi_squared_at(&fp, x, out.residual, &status);
    if (status != RS_IMPACT_OK) {
        snprintf(err, errlen, "no impact model in the given ranges: %s",
                 rs_impact_status_message(status));
        return -1;
    }
    out.fitted = impact_at(&fp, x);
    rs_impact_solve(&out.fitted, &out.impact);
    out.within_uncertainty = true;
    for (int t = 0; t < RS_FIT_TARGET_COUNT; t++)
        if (def->target[t].used && fabs(out.residual[t]) > 1.0) out.within_uncertainty = false;
    out.evaluations = fp.evaluations;
    *result = out;
    return 0;
}
