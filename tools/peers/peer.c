/* What the peers share: the engine table, and the outcome measured as sim/outcome.c measures
 * rollsim's (the roll, the trip, rest, quarter-turns, rest orientation), so that the two outcomes
 * side by side differ by the physics only. */
#include "tools/peers/peer.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sim/base/vec3.h"

static const rs_peer_engine *const peer_engines[] = {
    &rs_peer_ode,
#ifdef ROLLSIM_WITH_MUJOCO
    &rs_peer_mujoco,
#endif
};
enum { PEER_ENGINE_COUNT = sizeof peer_engines / sizeof peer_engines[0] };

const rs_peer_engine *rs_peer_find(const char *name)
{
    for (int i = 0; name && i < PEER_ENGINE_COUNT; i++)
        if (strcmp(peer_engines[i]->name, name) == 0) return peer_engines[i];
    return NULL;
}

const char *rs_peer_names(void)
{
#ifdef ROLLSIM_WITH_MUJOCO
    return "ode, mujoco";
#else
    return "ode";
#endif
}

rs_peer_settings rs_peer_default_settings(const rs_scenario *scenario)
{
    return (rs_peer_settings){.step = 1e-3, .max_time = scenario->settings.max_time};
}

/* ---- the outcome, as sim/outcome.c keeps it ------------------------------------------------- */

static double wrap_angle(double a)
{
    while (a > M_PI) a -= 2.0 * M_PI;
    while (a <= -M_PI) a += 2.0 * M_PI;
    return a;
}

static double horizontal_speed(const rs_body_state *s)
{
    return hypot(s->velocity[0], s->velocity[1]);
}

/* The roll rate: the angular velocity about l, the vehicle's x axis in the ground plane
 * (sim/rollover.c's seq_roll_plane); 0 with the nose straight up or down. */
static double roll_rate(const rs_body_state *s)
{
    double R[9];
    rs_quat_to_matrix(s->orientation, R);
    double l[3] = {R[0], R[3], 0.0};
    if (rs_normalize(l) != 0) return 0.0;
    return rs_dot(s->angular_velocity, l);
}

/* The rest orientation by the simulator's own rule (rs_rest_orientation_of). */
static rs_rest_orientation rest_orientation(const rs_body_state *s, double roll)
{
    double R[9];
    rs_quat_to_matrix(s->orientation, R);
    return rs_rest_orientation_of(R[6], roll);
}

void rs_peer_track_release(rs_peer_tracker *tracker, const rs_sim_settings *settings,
                           const rs_body_state *release, rs_peer_outcome *outcome)
{
    memset(outcome, 0, sizeof *outcome);
    outcome->release = *release;
    *tracker = (rs_peer_tracker){.settings = settings, .outcome = outcome};
    double R[9];
    rs_quat_to_matrix(release->orientation, R);
    tracker->roll = rs_roll_angle(R);
}

static void mark_trip(rs_peer_tracker *tracker, const rs_body_state *at_touch)
{
    rs_peer_outcome *o = tracker->outcome;
    o->tripped = true;
    o->trip_time = at_touch->time;
    o->trip_speed = horizontal_speed(at_touch);
    memcpy(tracker->trip_position, at_touch->position, sizeof tracker->trip_position);
}

bool rs_peer_track_step(rs_peer_tracker *tracker, const rs_body_state *before,
                        const rs_body_state *state, bool in_contact, double h)
{
    rs_peer_outcome *o = tracker->outcome;
    o->steps++;
    if (in_contact && !o->tripped) mark_trip(tracker, before);
    double R[9];
    rs_quat_to_matrix(state->orientation, R);
    tracker->roll += wrap_angle(rs_roll_angle(R) - wrap_angle(tracker->roll));
    if (o->tripped) o->peak_roll_rate = fmax(o->peak_roll_rate, fabs(roll_rate(state)));
    const rs_sim_settings *set = tracker->settings;
    bool slow = in_contact && rs_norm(state->velocity) < set->rest_speed &&
                rs_norm(state->angular_velocity) < set->rest_rate;
    if (slow && tracker->rest_timer == 0.0) {
        tracker->settled = *o;
        tracker->settled.rest = *state;
        tracker->settled_roll = tracker->roll;
    }
    tracker->rest_timer = slow ? tracker->rest_timer + h : 0.0;
    if (tracker->rest_timer < set->rest_hold) return false;
    /* Rest is when the vehicle stopped; the hold only confirmed it. */
    *o = tracker->settled;
    tracker->roll = tracker->settled_roll;
    return true;
}

void rs_peer_track_finish(rs_peer_tracker *tracker, const rs_body_state *state, rs_run_end end)
{
    rs_peer_outcome *o = tracker->outcome;
    o->end = end;
    o->rest = *state;
    o->rest_time = state->time;
    o->total_roll = tracker->roll;
    o->quarter_turns = rs_quarter_turns(tracker->roll);
    o->rest_orientation = rest_orientation(state, tracker->roll);
    const double *from = o->tripped ? tracker->trip_position : state->position;
    o->roll_distance = hypot(state->position[0] - from[0], state->position[1] - from[1]);
    o->travel_distance = hypot(state->position[0] - o->release.position[0],
                               state->position[1] - o->release.position[1]);
    o->duration = o->tripped ? state->time - o->trip_time : 0.0;
}

/* ---- what a peer can build ---------------------------------------------------------------- */

int rs_peer_check_scenario(const char *peer, const rs_scenario *scenario, char *err,
                           size_t errlen)
{
    const rs_ground *ground = &scenario->ground;
    for (int k = 0; k < ground->piece_count; k++)
        if (ground->pieces[k].shape != RS_GROUND_PLANE) {
            snprintf(err, errlen, "peer %s: ground piece '%s' is not a plane; the peers build "
                     "plane grounds only", peer, ground->pieces[k].name);
            return -1;
        }
    if (scenario->settings.free_rolling_wheels) {
        snprintf(err, errlen, "peer %s: settings.free_rolling_wheels is true; the peers' wheels "
                 "are locked to the body (set it false)", peer);
        return -1;
    }
    return 0;
}

double rs_peer_friction(const rs_scenario *scenario, int part, int piece, const double point[3])
{
    const rs_surface *surface = rs_ground_surface_at(&scenario->ground, piece, point);
    return scenario->vehicle.parts[part].contact.sliding_friction * surface->friction_scale;
}

double rs_peer_restitution(const rs_scenario *scenario, int part, int piece,
                           const double point[3])
{
    const rs_surface *surface = rs_ground_surface_at(&scenario->ground, piece, point);
    return fmin(1.0, scenario->vehicle.parts[part].contact.restitution *
                         surface->restitution_scale);
}
