/* The trajectory and the outcome: the accumulated roll, the trip, quarter-turn segments and the
 * peak roll rate after each step, the trajectory samples at settings.trajectory_rate, and at the
 * end the rest orientation, distances, decelerations and the state hash. */
#include "sim/rollover_internal.h"

#include <stdlib.h>
#include <string.h>

#include "sim/base/vec3.h"

static double horizontal_speed(const rs_body_state *s)
{
    return hypot(s->velocity[0], s->velocity[1]);
}

static double wrap_angle(double a)
{
    while (a > M_PI) a -= 2.0 * M_PI;
    while (a <= -M_PI) a += 2.0 * M_PI;
    return a;
}

static void euler_angles(const double R[9], double *roll, double *pitch, double *yaw)
{
    *yaw = atan2(R[3], R[0]);
    *pitch = asin(fmax(-1.0, fmin(1.0, -R[6])));
    *roll = atan2(R[7], R[8]);
}

int seq_add_sample(run_context *c, const rs_body_state *s, double roll, bool impact)
{
    rs_run *run = c->run;
    if (run->sample_count == run->sample_capacity) {
        int capacity = run->sample_capacity ? 2 * run->sample_capacity : 4096;
        rs_trajectory_sample *grown = realloc(run->samples, (size_t)capacity * sizeof *grown);
        if (!grown) return -1;
        run->samples = grown;
        run->sample_capacity = capacity;
    }
    rs_trajectory_sample *out = &run->samples[run->sample_count++];
    double R[9], euler_roll;
    rs_quat_to_matrix(s->orientation, R);
    out->time = s->time;
    memcpy(out->position, s->position, sizeof out->position);
    memcpy(out->velocity, s->velocity, sizeof out->velocity);
    memcpy(out->orientation, s->orientation, sizeof out->orientation);
    euler_angles(R, &euler_roll, &out->pitch, &out->yaw);
    out->roll = roll;
    rs_rotate_transpose(R, s->angular_velocity, out->body_rates);
    out->impact = impact;
    return 0;
}

/* The impacts' share of a flight from `from` to t: what their constant rates added to the
 * velocity, the angular velocity and the position by t (as seq_apply_pulses adds them). */
static void pulse_motion(const run_context *c, double from, double t, double dv[3], double dw[3],
                         double dx[3])
{
    for (int k = 0; k < 3; k++) dv[k] = dw[k] = dx[k] = 0.0;
    for (int i = 0; i < c->pulse_count; i++) {
        const impact_pulse *p = &c->pulses[i];
        double overlap, displacement;
        if (!seq_pulse_share(p, from, t, &overlap, &displacement)) continue;
        for (int k = 0; k < 3; k++) {
            dv[k] += p->acceleration[k] * overlap;
            dw[k] += p->angular[k] * overlap;
            dx[k] += p->acceleration[k] * displacement;
        }
    }
}

/* Samples from a to b at the trajectory rate. In flight, the CG on its parabola with the impacts'
 * constant-rate share (exact: an impact's samples are where the body was), the angular velocity
 * between the ends with the impacts' share exact; in contact, between the step's ends. The
 * orientation by normalised linear quaternion blend, the accumulated roll linear. Called before
 * the step's finished impacts are dropped. */
void seq_record_between(run_context *c, const rs_body_state *a, const rs_body_state *b,
                        double roll_a, double roll_b, bool flight)
{
    if (!c->run->record_trajectory) return;
    double period = 1.0 / c->set->trajectory_rate;
    double dw_end[3] = {0}, unused[6];   /* the impacts' share of the step's angular change */
    if (flight) pulse_motion(c, a->time, b->time, unused, dw_end, unused + 3);
    while (c->next_sample_time <= b->time + 1e-12) {
        double tau = c->next_sample_time - a->time, span = b->time - a->time;
        double f = span > 0.0 ? tau / span : 1.0;
        rs_body_state s;
        s.time = c->next_sample_time;
        double dot = rs_dot(a->orientation + 1, b->orientation + 1) + a->orientation[0] * b->orientation[0];
        double sign = dot < 0.0 ? -1.0 : 1.0, norm = 0.0;
        for (int i = 0; i < 4; i++) {
            s.orientation[i] = (1 - f) * a->orientation[i] + f * sign * b->orientation[i];
            norm += s.orientation[i] * s.orientation[i];
        }
        for (int i = 0; i < 4; i++) s.orientation[i] /= sqrt(norm);
        double dv[3] = {0}, dw[3] = {0}, dx[3] = {0};
        if (flight) pulse_motion(c, a->time, s.time, dv, dw, dx);
        for (int i = 0; i < 3; i++) {
            s.angular_velocity[i] = (1 - f) * a->angular_velocity[i] +
                                    f * (b->angular_velocity[i] - dw_end[i]) + dw[i];
            if (flight) {
                s.velocity[i] = a->velocity[i] + dv[i];
                s.position[i] = a->position[i] + a->velocity[i] * tau + dx[i];
            } else {
                s.velocity[i] = (1 - f) * a->velocity[i] + f * b->velocity[i];
                s.position[i] = (1 - f) * a->position[i] + f * b->position[i];
            }
        }
        if (flight) {
            s.velocity[2] -= c->gravity * tau;
            s.position[2] -= 0.5 * c->gravity * tau * tau;
        }
        seq_add_sample(c, &s, (1 - f) * roll_a + f * roll_b, false);
        c->next_sample_time += period;
    }
}

/* Accumulated roll, quarter-turn segments and the peak roll rate, after each step. */
void seq_track_roll(run_context *c, const rs_body_state *s)
{
    double R[9], l[3];
    rs_quat_to_matrix(s->orientation, R);
    double roll = 0.0;   /* one roll plane for the angle and the rate */
    bool level_axis = seq_roll_angle_and_axis(R, &roll, l) == 0;
    double previous = wrap_angle(c->roll);
    c->roll += wrap_angle(roll - previous);
    rs_outcome *o = &c->run->outcome;
    if (level_axis && c->tripped) {
        double rate = fabs(rs_dot(s->angular_velocity, l));
        if (rate > o->peak_roll_rate) {
            o->peak_roll_rate = rate;
            o->peak_roll_rate_time = s->time;
        }
    }
    if (!c->tripped) return;
    c->max_abs_roll = fmax(c->max_abs_roll, fabs(c->roll));
    int reached = (int)floor(c->max_abs_roll / (0.5 * M_PI));
    while (c->segment_index < reached && o->segment_count < RS_MAX_SEGMENTS - 1) {
        double speed = horizontal_speed(s), span = s->time - c->segment_start_time;
        o->segment_deceleration[o->segment_count] =
            span > 0.0 ? (c->segment_start_speed - speed) / span : 0.0;
        o->segment_end_time[o->segment_count++] = s->time;
        c->segment_start_time = s->time;
        c->segment_start_speed = speed;
        c->segment_index++;
    }
}

/* The trip: the first ground contact, unless that was the vehicle settling on the ground
 * (no impact), in which case the first impact before the vehicle has rolled TRIP_ROLL since is
 * the trip (a sedan sliding on its tires trips at the curb strike, not when its tires settle). */
#define TRIP_ROLL (15.0 * M_PI / 180.0)

void seq_mark_trip(run_context *c, const rs_body_state *s, bool impact)
{
    rs_outcome *o = &c->run->outcome;
    if (c->tripped && (c->trip_is_impact || !impact || fabs(c->roll - c->trip_roll) >= TRIP_ROLL))
        return;
    if (c->tripped) {   /* a settling gives way to the impact that trips the vehicle */
        o->peak_roll_rate = 0.0;
        o->peak_roll_rate_time = 0.0;
        o->segment_count = 0;
    }
    c->tripped = true;
    c->trip_is_impact = impact;
    c->trip_roll = c->roll;
    o->trip_time = s->time;
    o->trip_speed = horizontal_speed(s);
    c->segment_start_time = s->time;
    c->segment_start_speed = o->trip_speed;
    c->segment_index = (int)floor(fabs(c->roll) / (0.5 * M_PI));
    c->max_abs_roll = fabs(c->roll);
    memcpy(c->trip_position, s->position, sizeof c->trip_position);
}

bool rs_rest_step(const rs_sim_settings *settings, double h, double speed, double rate,
                  double *held)
{
    bool slow = speed < settings->rest_speed && rate < settings->rest_rate;
    *held = slow ? *held + h : 0.0;
    return slow && *held >= settings->rest_hold;   /* slow: also with a rest_hold of 0 */
}

int rs_quarter_turns(double roll) { return (int)lround(fabs(roll) / (0.5 * M_PI)); }

rs_rest_orientation rs_rest_orientation_of(double x_up, double roll)
{
    if (x_up < -0.7) return RS_REST_NOSE;
    if (x_up > 0.7) return RS_REST_TAIL;
    double a = wrap_angle(roll);
    if (fabs(a) <= 0.25 * M_PI) return RS_REST_WHEELS;
    if (fabs(a) >= 0.75 * M_PI) return RS_REST_ROOF;
    return a > 0.0 ? RS_REST_PASSENGER_SIDE : RS_REST_DRIVER_SIDE;
}

double rs_average_deceleration(double trip_speed, double duration)
{
    return duration > 0.0 ? trip_speed / duration : 0.0;
}

double rs_average_deceleration_distance(double trip_speed, double roll_distance)
{
    return roll_distance > 0.0 ? trip_speed * trip_speed / (2.0 * roll_distance) : 0.0;
}

static rs_rest_orientation rest_orientation(const rs_body_state *s, double roll)
{
    double R[9];
    rs_quat_to_matrix(s->orientation, R);
    return rs_rest_orientation_of(R[6], roll);   /* R[6]: the vehicle x axis's vertical part */
}

static uint64_t fnv1a(uint64_t hash, const void *data, size_t size)
{
    const unsigned char *bytes = data;
    for (size_t i = 0; i < size; i++) {
        hash ^= bytes[i];
        hash *= 0x100000001b3ULL;
    }
    return hash;
}

static uint64_t state_hash(const rs_run *run)
{
    uint64_t h = 0xcbf29ce484222325ULL;
    const rs_body_state *r = &run->outcome.rest;
    h = fnv1a(h, r, sizeof *r);
    h = fnv1a(h, &run->impact_count, sizeof run->impact_count);
    for (int i = 0; i < run->impact_count; i++) {
        const rs_impact_record *rec = &run->impacts[i];
        h = fnv1a(h, &rec->time, sizeof rec->time);
        h = fnv1a(h, &rec->result.change, sizeof rec->result.change);
    }
    return h;
}

/* The deepest overlap of any part with the ground in s: a diagnostic of the end state. */
static void end_penetration(const run_context *c, const rs_body_state *s, rs_outcome *o)
{
    rs_part_pose pose;
    seq_pose_of(s, &pose);
    o->rest_penetration = 0.0;
    o->rest_penetration_part = -1;
    for (int i = 0; i < c->sc->vehicle.part_count; i++) {
        rs_ground_contact touch;
        if (rs_ground_part_contact(&c->sc->ground, &c->sc->vehicle.parts[i], &pose, &touch) &&
            touch.depth > o->rest_penetration) {
            o->rest_penetration = touch.depth;
            o->rest_penetration_part = i;
        }
    }
}

void seq_finish_outcome(run_context *c, const rs_body_state *s, rs_run_end end)
{
    rs_outcome *o = &c->run->outcome;
    o->end = end;
    end_penetration(c, s, o);
    o->total_roll = c->roll;
    o->quarter_turns = rs_quarter_turns(c->roll);
    o->rest_orientation = rest_orientation(s, c->roll);
    const double *trip_position = c->tripped ? c->trip_position : s->position;
    o->rest = *s;
    o->rest_time = s->time;
    o->roll_distance = hypot(s->position[0] - trip_position[0], s->position[1] - trip_position[1]);
    o->travel_distance = hypot(s->position[0] - o->release.position[0],
                               s->position[1] - o->release.position[1]);
    o->duration = c->tripped ? s->time - o->trip_time : 0.0;
    o->average_deceleration = rs_average_deceleration(o->trip_speed, o->duration);
    o->average_deceleration_distance =
        rs_average_deceleration_distance(o->trip_speed, o->roll_distance);
    if (c->tripped && o->segment_count < RS_MAX_SEGMENTS) {   /* the last, partial segment */
        double span = s->time - c->segment_start_time;
        if (span > 0.0) {
            o->segment_deceleration[o->segment_count] =
                (c->segment_start_speed - horizontal_speed(s)) / span;
            o->segment_end_time[o->segment_count++] = s->time;
        }
    }
    o->energy_final = seq_mechanical_energy(c, s);
    o->state_hash = state_hash(c->run);
}
