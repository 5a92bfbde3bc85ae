#include "tools/impact_domain.h"

#include <math.h>
#include <stdio.h>

#include "sim/base/domain.h"
#include "sim/base/error.h"

/* lo <= value <= hi (so finite), or -1 with err naming the option, the range and the unit. */
static int within(const char *option, double value, double lo, double hi, const char *unit,
                  char *err, size_t errlen)
{
    if (value >= lo && value <= hi) return 0;
    const char *space = unit[0] ? " " : "";
    return rs_error(err, errlen, "--%s %g%s%s is out of range, expected between %g and %g%s%s "
                    "(docs/reliability.md)", option, value, space, unit, lo, hi, space, unit);
}

static int body_in_domain(const rs_impact_body *body, char *err, size_t errlen)
{
    if (within("mass", body->mass, RS_MIN_VEHICLE_MASS, RS_MAX_VEHICLE_MASS, "kg", err,
               errlen) != 0)
        return -1;
    return within("k", body->roll_gyration, RS_MIN_GYRATION, RS_MAX_GYRATION, "m", err, errlen);
}

static int before_in_domain(const rs_roll_plane_velocity *v, double duration, char *err,
                            size_t errlen)
{
    if (within("vy", v->ground, -RS_MAX_SPEED, RS_MAX_SPEED, "m/s", err, errlen) != 0 ||
        within("vz", v->vertical, -RS_MAX_SPEED, RS_MAX_SPEED, "m/s", err, errlen) != 0 ||
        within("omega", v->roll_rate, -RS_MAX_BODY_RATE, RS_MAX_BODY_RATE, "rad/s", err,
               errlen) != 0)
        return -1;
    return within("dt", duration, 0.0, RS_MAX_CONTACT_DURATION, "s", err, errlen);
}

int rs_impact_def_in_domain(const rs_impact_def *def, char *err, size_t errlen)
{
    if (body_in_domain(&def->body, err, errlen) != 0 ||
        before_in_domain(&def->before, def->contact.duration, err, errlen) != 0)
        return -1;
    if (within("r", def->pose.impact_radius, 0.0, RS_MAX_VEHICLE_SIZE, "m", err, errlen) != 0 ||
        within("phi", def->pose.impact_angle, -RS_MAX_ANGLE, RS_MAX_ANGLE, "rad", err,
               errlen) != 0 ||
        within("mu", def->contact.impulse_ratio, -RS_MAX_FRICTION, RS_MAX_FRICTION, "", err,
               errlen) != 0)
        return -1;
    return within("e", def->contact.restitution, 0.0, 1.0, "", err, errlen);
}

/* The option of a parameter, its bounds and unit. */
static const struct {
    const char *option;
    double lo, hi;
    const char *unit;
} k_parameters[RS_FIT_PARAMETER_COUNT] = {
    {"e", 0.0, 1.0, ""},
    {"mu", -RS_MAX_FRICTION, RS_MAX_FRICTION, ""},
    {"phi", -RS_MAX_ANGLE, RS_MAX_ANGLE, "rad"},
    {"r", 0.0, RS_MAX_VEHICLE_SIZE, "m"},
};

static const struct {
    const char *option, *uncertainty;
    double limit;
    const char *unit;
} k_targets[RS_FIT_TARGET_COUNT] = {
    {"dvy", "unc-dvy", 2.0 * RS_MAX_SPEED, "m/s"},
    {"dvz", "unc-dvz", 2.0 * RS_MAX_SPEED, "m/s"},
    {"domega", "unc-domega", 2.0 * RS_MAX_BODY_RATE, "rad/s"},
};

int rs_fit_impact_def_in_domain(const rs_fit_impact_def *def, char *err, size_t errlen)
{
    if (body_in_domain(&def->body, err, errlen) != 0 ||
        before_in_domain(&def->before, def->duration, err, errlen) != 0)
        return -1;
    for (int p = 0; p < RS_FIT_PARAMETER_COUNT; p++) {
        const rs_fit_range *range = &def->parameter[p];
        double lo = k_parameters[p].lo, hi = k_parameters[p].hi;
        const char *unit = k_parameters[p].unit, *option = k_parameters[p].option;
        char name[24];
        snprintf(name, sizeof name, "%s-range", option);
        if (!range->free && within(option, range->value, lo, hi, unit, err, errlen) != 0)
            return -1;
        if (range->free && (within(name, range->lo, lo, hi, unit, err, errlen) != 0 ||
                            within(name, range->hi, lo, hi, unit, err, errlen) != 0))
            return -1;
    }
    for (int t = 0; t < RS_FIT_TARGET_COUNT; t++) {
        const rs_fit_target *target = &def->target[t];
        double limit = k_targets[t].limit;
        if (target->used &&
            (within(k_targets[t].option, target->value, -limit, limit, k_targets[t].unit, err,
                    errlen) != 0 ||
             within(k_targets[t].uncertainty, target->uncertainty, 1e-9, limit,
                    k_targets[t].unit, err, errlen) != 0))
            return -1;
    }
    if (def->starts < 1 || def->starts > RS_MAX_FIT_STARTS)
        return rs_error(err, errlen, "--starts %d is out of range, expected 1 to %d "
                        "(RS_MAX_FIT_STARTS: docs/reliability.md)", def->starts,
                        RS_MAX_FIT_STARTS);
    return 0;
}

static bool all_finite(const double *values, int count)
{
    for (int i = 0; i < count; i++)
        if (!isfinite(values[i])) return false;
    return true;
}

int rs_impact_result_in_domain(const rs_impact_result *r, char *err, size_t errlen)
{
    const double values[] = {r->change.ground, r->change.vertical, r->change.roll_rate,
                             r->after.ground, r->after.vertical, r->after.roll_rate,
                             r->contact_vertical_before, r->contact_vertical_after,
                             r->contact_ground_before, r->contact_ground_after,
                             r->impulse_vertical, r->impulse_ground, r->energy_before,
                             r->energy_loss, r->energy_loss_fraction};
    if (all_finite(values, (int)(sizeof values / sizeof values[0])) &&
        !isnan(r->critical_impulse_ratio))
        return 0;
    return rs_error(err, errlen, "the impact model's answer is not finite for these inputs "
                    "(dVy %g, dVz %g m/s, dw %g rad/s, dE %g J): check --k, --r, --phi and --mu",
                    r->change.ground, r->change.vertical, r->change.roll_rate, r->energy_loss);
}

int rs_fit_impact_result_in_domain(const rs_fit_impact_def *def,
                                   const rs_fit_impact_result *result, char *err, size_t errlen)
{
    const rs_impact_def *f = &result->fitted;
    const double fitted[] = {f->contact.restitution, f->contact.impulse_ratio,
                             f->pose.impact_angle, f->pose.impact_radius, result->chi_squared};
    if (!all_finite(fitted, (int)(sizeof fitted / sizeof fitted[0])))
        return rs_error(err, errlen, "the fit did not converge to finite parameters (e %g, mu %g, "
                        "phi %g rad, r %g m, chi^2 %g)", fitted[0], fitted[1], fitted[2],
                        fitted[3], fitted[4]);
    for (int t = 0; t < RS_FIT_TARGET_COUNT; t++)
        if (def->target[t].used && !isfinite(result->residual[t]))
            return rs_error(err, errlen, "the fit's residual of --%s is not finite",
                            k_targets[t].option);
    return rs_impact_result_in_domain(&result->impact, err, errlen);
}
