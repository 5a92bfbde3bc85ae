#include "sim/analysis.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim/base/error.h"
#include "sim/base/units.h"

/* Intervals within this fraction of T (or of n T) are even (or a gap). */
#define SAMPLING_TOLERANCE 0.02

rs_motion_def rs_default_motion_def(void)
{
    return (rs_motion_def){
        .step = 0.040,
        .force_threshold = 1.5,
        .gravity = RS_STANDARD_GRAVITY,
    };
}

/* ---- the formulas ---------------------------------------------------------------------- */

double rs_velocity_uncertainty(double position_uncertainty, double step)
{
    return sqrt(2.0) * position_uncertainty / (2.0 * step);
}

double rs_acceleration_uncertainty(double position_uncertainty, double step)
{
    return sqrt(6.0) * position_uncertainty / (4.0 * step * step);
}

rs_measured rs_kinetic_energy(const rs_motion_body *body, rs_measured horizontal_speed,
                              rs_measured vertical_velocity, const rs_measured *rates)
{
    double m = body->mass, twice = 0.0, variance = 0.0;
    const rs_measured linear[2] = {horizontal_speed, vertical_velocity};
    for (int i = 0; i < 2; i++) {
        twice += linear[i].value * linear[i].value;
        variance += pow(linear[i].value * linear[i].uncertainty, 2);
    }
    for (int i = 0; i < 3; i++) {
        double k2 = body->gyration[i] * body->gyration[i];
        twice += k2 * rates[i].value * rates[i].value;
        variance += pow(k2 * rates[i].value * rates[i].uncertainty, 2);
    }
    return (rs_measured){0.5 * m * twice, m * sqrt(variance)};
}

rs_measured rs_measured_change(rs_measured before, rs_measured after)
{
    return (rs_measured){after.value - before.value, hypot(before.uncertainty, after.uncertainty)};
}

/* ---- the samples ----------------------------------------------------------------------- */

typedef enum wrapped_angle { WRAPPED_ROLL, WRAPPED_YAW } wrapped_angle;

static double *angle_of(rs_pose_sample *sample, wrapped_angle which)
{
    return which == WRAPPED_ROLL ? &sample->roll : &sample->yaw;
}

static int unwrap(rs_pose_sample *samples, int count, wrapped_angle which, int *first)
{
    const double turn = 2.0 * M_PI;
    double offset = 0.0, previous = 0.0;
    int jumps = 0;
    *first = -1;
    for (int i = 0; i < count; i++) {
        double *angle = angle_of(&samples[i], which), raw = *angle;
        if (i > 0 && fabs(raw - previous) > M_PI) {
            double turns = round((raw - previous) / turn);   /* |turns| >= 1 here */
            offset -= turns * turn;
            /* Counted in double and capped: angles of any size never overflow the count. */
            jumps = (int)fmin((double)jumps + fabs(turns), (double)INT_MAX);
            if (*first < 0) *first = i;
        }
        previous = raw;
        *angle = raw + offset;
    }
    return jumps;
}

int rs_unwrap_roll(rs_pose_sample *samples, int count, int *first)
{
    return unwrap(samples, count, WRAPPED_ROLL, first);
}

int rs_unwrap_yaw(rs_pose_sample *samples, int count, int *first)
{
    return unwrap(samples, count, WRAPPED_YAW, first);
}

int rs_snap_to_frames(rs_pose_sample *samples, int count, double fps, double *largest_shift,
                      char *err, size_t errlen)
{
    *largest_shift = 0.0;
    if (!(fps > 0.0) || !isfinite(fps))
        return rs_error(err, errlen, "the frame rate must be > 0 frames per second");
    if (count < 1) return 0;
    double t0 = samples[0].time;
    long previous = -1;
    for (int i = 0; i < count; i++) {
        double frames = (samples[i].time - t0) * fps;
        long frame = lround(frames);
        if (!isfinite(frames) || fabs(frames - (double)frame) > 0.25)
            return rs_error(err, errlen, "line %d: time %.6g s is %.2f frames from the first "
                            "sample's, not within a quarter frame of a whole frame at %.6g fps",
                            samples[i].line, samples[i].time, frames, fps);
        if (i > 0 && frame <= previous)
            return rs_error(err, errlen, "line %d: time %.6g s falls on frame %ld at %.6g fps, "
                            "as the sample before it (line %d) does: is the frame rate right?",
                            samples[i].line, samples[i].time, frame, fps, samples[i - 1].line);
        previous = frame;
        double snapped = t0 + (double)frame / fps;
        *largest_shift = fmax(*largest_shift, fabs(snapped - samples[i].time));
        samples[i].time = snapped;
    }
    return 0;
}

static int compare_doubles(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median_interval(const rs_pose_sample *s, int count)
{
    double *intervals = malloc((size_t)(count - 1) * sizeof *intervals);
    if (!intervals) return NAN;
    for (int i = 1; i < count; i++) intervals[i - 1] = s[i].time - s[i - 1].time;
    qsort(intervals, (size_t)(count - 1), sizeof *intervals, compare_doubles);
    double median = intervals[(count - 1) / 2];
    free(intervals);
    return median;
}

static int check_times(const rs_pose_sample *s, int count, char *err, size_t errlen)
{
    if (count < 3) return rs_error(err, errlen, "%d samples: at least 3 are needed", count);
    for (int i = 0; i < count; i++) {
        if (!isfinite(s[i].time))
            return rs_error(err, errlen, "line %d: the time is not a finite number", s[i].line);
        if (i > 0 && !(s[i].time > s[i - 1].time))
            return rs_error(err, errlen,
                            "line %d: time %.6g s is not after the previous sample's %.6g s "
                            "(line %d): the samples must be in increasing time",
                            s[i].line, s[i].time, s[i - 1].time, s[i - 1].line);
    }
    return 0;
}

/* 0 for an even interval, n - 1 (>= 1) for a gap of n periods, -1 for an uneven one. */
static int classify_interval(double interval, double period)
{
    double periods = interval / period;
    long whole = lround(periods);
    if (whole < 1 || fabs(periods - (double)whole) > SAMPLING_TOLERANCE) return -1;
    return (int)(whole - 1);
}

int rs_check_sampling(const rs_pose_sample *s, int count, rs_sampling *sampling,
                      rs_sampling_break **breaks, int *break_count, char *err, size_t errlen)
{
    *breaks = NULL;
    *break_count = 0;
    if (check_times(s, count, err, errlen) != 0) return -1;
    *sampling = (rs_sampling){.period = median_interval(s, count)};
    if (!(sampling->period > 0.0)) return rs_error(err, errlen, "out of memory");
    rs_sampling_break *found = NULL;
    int n = 0;
    for (int i = 1; i < count; i++) {
        int missing = classify_interval(s[i].time - s[i - 1].time, sampling->period);
        if (missing == 0) continue;
        if (missing > 0) {
            sampling->gap_count++;
            sampling->missing_count += missing;
        } else {
            sampling->uneven_count++;
        }
        rs_sampling_break *grown = realloc(found, (size_t)(n + 1) * sizeof *grown);
        if (!grown) {
            free(found);
            return rs_error(err, errlen, "out of memory");
        }
        found = grown;
        found[n++] = (rs_sampling_break){i, s[i].line, s[i - 1].time, s[i].time,
                                          missing > 0 ? missing : 0};
    }
    *breaks = found;
    *break_count = n;
    return 0;
}

/* ---- the estimates --------------------------------------------------------------------- */

/* Samples lie on one even stretch when no break falls between them: stretch[i] counts the
 * breaks up to sample i. */
static bool same_stretch(const int *stretch, int count, int a, int b)
{
    return a >= 0 && b < count && stretch[a] == stretch[b];
}

static double centred(double before, double after, double span)
{
    return (after - before) / span;
}

/* The ground direction t and the heading l of a sample (see the header). */
static void roll_plane_directions(double yaw, double t[2], double l[2])
{
    t[0] = -sin(yaw);
    t[1] = cos(yaw);
    l[0] = cos(yaw);
    l[1] = sin(yaw);
}

static void estimate_velocity(const rs_pose_sample *s, int i, int k, const rs_motion_def *def,
                              rs_motion_estimate *e)
{
    const rs_pose_sample *a = &s[i - k], *b = &s[i + k];
    double span = b->time - a->time, half = 0.5 * span;
    double v[3];
    for (int c = 0; c < 3; c++) v[c] = centred(a->position[c], b->position[c], span);
    double dv = rs_velocity_uncertainty(def->position_uncertainty, half);
    double dw = rs_velocity_uncertainty(def->angle_uncertainty, half);
    double t[2], l[2];
    roll_plane_directions(s[i].yaw, t, l);
    double ground = v[0] * t[0] + v[1] * t[1], along = v[0] * l[0] + v[1] * l[1];
    /* The yaw's own error turns v_y by dpsi: the longitudinal speed leaks in. */
    e->ground_velocity = (rs_measured){ground, hypot(dv, along * def->angle_uncertainty)};
    e->longitudinal_velocity = (rs_measured){along, hypot(dv, ground * def->angle_uncertainty)};
    e->horizontal_speed = (rs_measured){hypot(v[0], v[1]), dv};
    e->vertical_velocity = (rs_measured){v[2], dv};
    e->rate[0] = (rs_measured){centred(a->roll, b->roll, span), dw};
    e->rate[1] = (rs_measured){centred(a->pitch, b->pitch, span), dw};
    e->rate[2] = (rs_measured){centred(a->yaw, b->yaw, span), dw};
    e->has_velocity = true;
    if (def->body.mass > 0.0) {
        e->kinetic_energy = rs_kinetic_energy(&def->body, e->horizontal_speed,
                                              e->vertical_velocity, e->rate);
        e->has_energy = true;
    }
}

/* From the velocities one step either side: a = (x(t+2dt) - 2x(t) + x(t-2dt)) / (4dt^2). */
static void estimate_acceleration(const rs_motion_estimate *est, int i, int k,
                                  const rs_motion_def *def, rs_motion_estimate *e)
{
    const rs_motion_estimate *a = &est[i - k], *b = &est[i + k];
    double span = b->time - a->time, half = 0.5 * span, g = def->gravity;
    double da = rs_acceleration_uncertainty(def->position_uncertainty, half);
    /* v_y either side turns with its own yaw's error. */
    double yaw_part = hypot(a->longitudinal_velocity.value, b->longitudinal_velocity.value) *
                      def->angle_uncertainty / span;
    double ground = centred(a->ground_velocity.value, b->ground_velocity.value, span);
    double vertical = centred(a->vertical_velocity.value, b->vertical_velocity.value, span);
    e->ground_acceleration = (rs_measured){ground, hypot(da, yaw_part)};
    e->vertical_acceleration = (rs_measured){vertical, da};
    e->ground_force = (rs_measured){ground / g, e->ground_acceleration.uncertainty / g};
    e->vertical_force = (rs_measured){vertical / g + 1.0, da / g};
    e->has_acceleration = true;
}

static int check_motion_def(const rs_motion_def *def, char *err, size_t errlen)
{
    if (!(def->step > 0.0) || !isfinite(def->step))
        return rs_error(err, errlen, "the difference step must be > 0 s");
    if (!(def->position_uncertainty >= 0.0) || !(def->angle_uncertainty >= 0.0) ||
        !isfinite(def->position_uncertainty) || !isfinite(def->angle_uncertainty))
        return rs_error(err, errlen, "the position and angle uncertainties must be >= 0");
    if (!(def->gravity > 0.0) || !isfinite(def->force_threshold))
        return rs_error(err, errlen, "gravity must be > 0 and the force threshold finite");
    if (!(def->body.mass >= 0.0) || !isfinite(def->body.mass))
        return rs_error(err, errlen, "the mass must be >= 0 kg");
    for (int i = 0; i < 3; i++)
        if (!(def->body.gyration[i] >= 0.0) || !isfinite(def->body.gyration[i]))
            return rs_error(err, errlen, "the radii of gyration must be >= 0 m");
    return 0;
}

static int *stretch_indices(int count, const rs_sampling_break *breaks, int break_count)
{
    int *stretch = malloc((size_t)count * sizeof *stretch);
    if (!stretch) return NULL;
    for (int i = 0, b = 0; i < count; i++) {
        while (b < break_count && breaks[b].index <= i) b++;
        stretch[i] = b;
    }
    return stretch;
}

int rs_analyze_motion(const rs_pose_sample *samples, int count, const rs_motion_def *def,
                      rs_motion_series *series, char *err, size_t errlen)
{
    *series = (rs_motion_series){0};
    if (check_motion_def(def, err, errlen) != 0) return -1;
    if (rs_check_sampling(samples, count, &series->sampling, &series->breaks,
                          &series->break_count, err, errlen) != 0)
        return -1;
    double period = series->sampling.period;
    series->step_samples = (int)lround(def->step / period);
    if (series->step_samples < 1) {
        rs_motion_series_free(series);
        return rs_error(err, errlen, "the step %.4g s is shorter than the sampling period %.4g s",
                        def->step, period);
    }
    series->step = series->step_samples * period;
    series->count = count;
    series->estimates = calloc((size_t)count, sizeof *series->estimates);
    int *stretch = stretch_indices(count, series->breaks, series->break_count);
    if (!series->estimates || !stretch) {
        free(stretch);
        rs_motion_series_free(series);
        return rs_error(err, errlen, "out of memory");
    }
    int k = series->step_samples;
    for (int i = 0; i < count; i++) {
        series->estimates[i].time = samples[i].time;
        if (same_stretch(stretch, count, i - k, i + k))
            estimate_velocity(samples, i, k, def, &series->estimates[i]);
    }
    for (int i = 0; i < count; i++)
        if (same_stretch(stretch, count, i - 2 * k, i + 2 * k))
            estimate_acceleration(series->estimates, i, k, def, &series->estimates[i]);
    free(stretch);
    return 0;
}

void rs_motion_series_free(rs_motion_series *series)
{
    free(series->estimates);
    free(series->breaks);
    *series = (rs_motion_series){0};
}

/* ---- impacts --------------------------------------------------------------------------- */

static bool above_threshold(const rs_motion_estimate *e, double threshold)
{
    return e->has_acceleration && e->vertical_force.value > threshold;
}

/* A run from sample start to end is an impact if it lasts at least one step. */
static int add_window(const rs_motion_series *series, int start, int end, rs_impact_window *windows,
                      int max, int found)
{
    const rs_motion_estimate *e = series->estimates;
    if (end - start < series->step_samples) return found;
    bool cut = start == 0 || !e[start - 1].has_acceleration || end == series->count - 1 ||
               !e[end + 1].has_acceleration;
    if (found < max) windows[found] = (rs_impact_window){e[start].time, e[end].time, cut};
    return found + 1;
}

int rs_find_impact_windows(const rs_motion_series *series, double threshold,
                           rs_impact_window *windows, int max)
{
    int k = series->step_samples, found = 0, start = -1, end = -1;
    for (int i = 0; i < series->count; i++) {
        if (!above_threshold(&series->estimates[i], threshold)) continue;
        if (start >= 0 && i - end <= k) {   /* at most one step after the run: the same impact */
            end = i;
            continue;
        }
        if (start >= 0) found = add_window(series, start, end, windows, max, found);
        start = end = i;
    }
    if (start >= 0) found = add_window(series, start, end, windows, max, found);
    return found;
}

/* The last sample at or before t (-1 if none) and the first at or after it (count if none). */
static int sample_at_or_before(const rs_motion_series *series, double t)
{
    double tolerance = 1e-9 + 1e-6 * series->sampling.period;
    int lo = 0, hi = series->count;   /* the first sample after t + tolerance */
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        if (series->estimates[mid].time <= t + tolerance) lo = mid + 1;
        else hi = mid;
    }
    return lo - 1;
}

static int sample_at_or_after(const rs_motion_series *series, double t)
{
    double tolerance = 1e-9 + 1e-6 * series->sampling.period;
    int lo = 0, hi = series->count;
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        if (series->estimates[mid].time < t - tolerance) lo = mid + 1;
        else hi = mid;
    }
    return lo;
}

static rs_roll_plane_measurement roll_plane_values(const rs_motion_estimate *e)
{
    return (rs_roll_plane_measurement){e->ground_velocity, e->vertical_velocity, e->rate[0]};
}

static void peak_forces(const rs_motion_series *series, int first, int last,
                        rs_measured_impact *impact)
{
    impact->peak_vertical_force = NAN;
    impact->peak_ground_force = NAN;
    for (int i = first; i <= last; i++) {
        const rs_motion_estimate *e = &series->estimates[i];
        if (!e->has_acceleration) continue;
        if (!(e->vertical_force.value <= impact->peak_vertical_force))
            impact->peak_vertical_force = e->vertical_force.value;
        if (!(fabs(e->ground_force.value) <= fabs(impact->peak_ground_force)))
            impact->peak_ground_force = e->ground_force.value;
    }
}

static void measure_energy(const rs_motion_estimate *pre, const rs_motion_estimate *post,
                           rs_measured_impact *impact)
{
    impact->has_energy = pre->has_energy && post->has_energy;
    if (!impact->has_energy) return;
    impact->energy_before = pre->kinetic_energy;
    impact->energy_after = post->kinetic_energy;
    impact->energy_loss = rs_measured_change(post->kinetic_energy, pre->kinetic_energy);
    /* dE / E0 = 1 - E1 / E0: the loss and E0 share E0's error, so propagate through E1 / E0. */
    double e0 = pre->kinetic_energy.value, e1 = post->kinetic_energy.value;
    if (!(e0 > 0.0)) {
        impact->energy_loss_fraction = (rs_measured){NAN, NAN};
        return;
    }
    impact->energy_loss_fraction = (rs_measured){
        1.0 - e1 / e0, hypot(post->kinetic_energy.uncertainty / e0,
                             e1 * pre->kinetic_energy.uncertainty / (e0 * e0))};
}

int rs_measure_impact(const rs_motion_series *series, rs_impact_window window,
                      rs_measured_impact *impact, char *err, size_t errlen)
{
    *impact = (rs_measured_impact){0};
    if (window.cut)
        return rs_error(err, errlen, "impact window %.4g:%.4g s: the force is above the "
                        "threshold where its estimate begins or ends (at a break in the "
                        "sampling or the data's end), so where the impact starts or ends is "
                        "not known", window.start, window.end);
    if (!(window.end >= window.start))
        return rs_error(err, errlen, "impact window %.4g:%.4g s ends before it starts",
                        window.start, window.end);
    /* Widened to whole samples, so that a window around an impact still holds all of it. */
    int first = sample_at_or_before(series, window.start);
    int last = sample_at_or_after(series, window.end);
    if (first < 0 || last >= series->count)
        return rs_error(err, errlen, "impact window %.4g:%.4g s reaches beyond the data "
                        "(%.4g s to %.4g s)", window.start, window.end, series->estimates[0].time,
                        series->estimates[series->count - 1].time);
    int k = series->step_samples;
    int pre = first - k;
    /* A one-sample window would let the two velocities share that sample. */
    int post = last + k + (last == first ? 1 : 0);
    bool no_pre = pre < 0 || !series->estimates[pre].has_velocity;
    bool no_post = post >= series->count || !series->estimates[post].has_velocity;
    if (no_pre || no_post)
        return rs_error(err, errlen,
                        "impact window %.4g:%.4g s: no %s-impact velocity one step (%.4g s) %s "
                        "it: the window is too near the %s of the data or a break in the sampling",
                        window.start, window.end, no_pre ? "pre" : "post", series->step,
                        no_pre ? "before" : "after", no_pre ? "start" : "end");
    const rs_motion_estimate *before = &series->estimates[pre], *after = &series->estimates[post];
    impact->window = (rs_impact_window){series->estimates[first].time,
                                        series->estimates[last].time, false};
    impact->pre_time = before->time;
    impact->post_time = after->time;
    impact->before = roll_plane_values(before);
    impact->after = roll_plane_values(after);
    impact->change.ground = rs_measured_change(impact->before.ground, impact->after.ground);
    impact->change.vertical = rs_measured_change(impact->before.vertical, impact->after.vertical);
    impact->change.roll_rate = rs_measured_change(impact->before.roll_rate,
                                                  impact->after.roll_rate);
    peak_forces(series, first, last, impact);
    measure_energy(before, after, impact);
    return 0;
}

/* The sample nearest time t (series->estimates are one per sample, in time order). */
static int sample_at(const rs_motion_series *series, double t)
{
    int best = 0;
    for (int i = 1; i < series->count; i++)
        if (fabs(series->estimates[i].time - t) < fabs(series->estimates[best].time - t)) best = i;
    return best;
}

/* Rest by rs_rest_step over the estimates (a break or a sample without a velocity ends a slow
 * stretch): its first sample, and how the motion ends. */
static int rest_sample(const rs_motion_series *series, const rs_sim_settings *settings,
                       rs_motion_end *end)
{
    double held = 0.0;
    int start = -1, last = series->count - 1;
    while (last > 0 && !series->estimates[last].has_velocity) last--;
    for (int i = 1; i <= last; i++) {
        const rs_motion_estimate *e = &series->estimates[i];
        if (!e->has_velocity) {
            held = 0.0;
            continue;
        }
        double rate = sqrt(e->rate[0].value * e->rate[0].value +
                           e->rate[1].value * e->rate[1].value +
                           e->rate[2].value * e->rate[2].value);
        bool was_slow = held > 0.0;
        bool at_rest = rs_rest_step(settings, e->time - series->estimates[i - 1].time,
                                    hypot(e->horizontal_speed.value, e->vertical_velocity.value),
                                    rate, &held);
        if (!was_slow && held > 0.0) start = i;
        if (at_rest) {
            *end = RS_MOTION_REST;
            return start;
        }
    }
    /* The estimates end a step before the data: slow to their end is slow to the end. */
    if (held > 0.0) {
        *end = RS_MOTION_SLOW_AT_END;
        return start;
    }
    *end = RS_MOTION_MOVING_AT_END;
    return series->count - 1;
}

void rs_motion_outcome_of(const rs_pose_sample *samples, const rs_motion_series *series,
                          const rs_measured_impact *first_impact, const rs_sim_settings *settings,
                          rs_motion_outcome *o)
{
    *o = (rs_motion_outcome){.tripped = first_impact != NULL};
    o->rest_sample = rest_sample(series, settings, &o->end);
    const rs_pose_sample *rest = &samples[o->rest_sample], *first = &samples[0];
    if (o->tripped) {
        o->trip_sample = sample_at(series, first_impact->window.start);
        o->trip_time = samples[o->trip_sample].time - first->time;
        o->trip_speed = series->estimates[sample_at(series, first_impact->pre_time)]
                            .horizontal_speed.value;
        const rs_pose_sample *trip = &samples[o->trip_sample];
        o->duration = fmax(rest->time - trip->time, 0.0);
        o->roll_distance = hypot(rest->position[0] - trip->position[0],
                                 rest->position[1] - trip->position[1]);
        for (int i = o->trip_sample; i < series->count; i++)
            if (series->estimates[i].has_velocity)
                o->peak_roll_rate = fmax(o->peak_roll_rate,
                                         fabs(series->estimates[i].rate[0].value));
    }
    o->rest_time = rest->time - first->time;
    o->travel_distance = hypot(rest->position[0] - first->position[0],
                               rest->position[1] - first->position[1]);
    o->average_deceleration = rs_average_deceleration(o->trip_speed, o->duration);
    o->average_deceleration_distance =
        rs_average_deceleration_distance(o->trip_speed, o->roll_distance);
    o->total_roll = rest->roll;
    o->quarter_turns = rs_quarter_turns(rest->roll);
    /* z-y-x Euler angles: the vehicle x axis's vertical component is -sin(pitch). */
    o->rest_orientation = rs_rest_orientation_of(-sin(rest->pitch), rest->roll);
}

/* ---- comparison with a simulation ------------------------------------------------------ */

int rs_match_simulated_impact(const rs_measured_impact *measured,
                              const rs_simulated_impact *simulated, int count)
{
    int best = -1;
    double best_overlap = 0.0;
    for (int i = 0; i < count; i++) {
        double overlap = fmin(measured->window.end, simulated[i].time + simulated[i].duration) -
                         fmax(measured->window.start, simulated[i].time);
        if (overlap > best_overlap) {
            best = i;
            best_overlap = overlap;
        }
    }
    return best;
}

static double z_score(double simulated, rs_measured measured)
{
    return measured.uncertainty > 0.0 ? (simulated - measured.value) / measured.uncertainty : NAN;
}

void rs_compare_impact(const rs_measured_impact *m, const rs_simulated_impact *s, double gravity,
                       rs_impact_comparison *c)
{
    double span = m->post_time - m->pre_time;
    c->before = s->before;
    c->before.vertical -= gravity * (m->pre_time - s->time);
    c->change = s->change;
    c->change.vertical -= gravity * (span - s->duration);
    c->energy_loss = s->energy_loss;
    c->before_z = (rs_roll_plane_velocity){z_score(c->before.ground, m->before.ground),
                                           z_score(c->before.vertical, m->before.vertical),
                                           z_score(c->before.roll_rate, m->before.roll_rate)};
    c->change_z = (rs_roll_plane_velocity){z_score(c->change.ground, m->change.ground),
                                           z_score(c->change.vertical, m->change.vertical),
                                           z_score(c->change.roll_rate, m->change.roll_rate)};
    c->energy_loss_z = m->has_energy ? z_score(c->energy_loss, m->energy_loss) : NAN;
}
