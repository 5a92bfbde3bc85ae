/* Peers: rollsim's default rollover run in another physics engine as a user of that engine would
 * build it, for `rollsim bench --peer NAME` (docs/performance.md, "Peers"). Not part of the
 * simulator: nothing in sim/, vehicle/ or ground/ calls this.
 *
 * A peer takes the scenario's vehicle (mass, inertia, parts), its ground planes and surfaces, and
 * rollsim's release state (rs_release_state), and lets the engine's own contact model carry the
 * rollover from there: one rigid body, the parts as the engine's geoms, the ground as a plane,
 * gravity on, a fixed step. The outcome is measured as rollsim measures its own (sim/outcome.c):
 * the accumulated roll about the vehicle's horizontal x axis, quarter-turns, the trip (here the
 * first step with a ground contact), the roll distance from trip to rest, rest when speed and
 * rate stay under settings.rest_speed and rest_rate for rest_hold.
 *
 * The model (the engine's geometry, built once from the scenario) is never written by a run; each
 * run makes and frees its own world or data. SI units, world frame as rollsim's. */
#ifndef ROLLSIM_TOOLS_PEERS_PEER_H
#define ROLLSIM_TOOLS_PEERS_PEER_H

#include <stdbool.h>
#include <stddef.h>

#include "sim/rollover.h"

typedef struct rs_peer_settings {
    double step;        /* s: the engine's fixed time step (1 ms) */
    double max_time;    /* s after release: the run ends there if not at rest */
} rs_peer_settings;

/* A 1 ms step and the scenario's max_time. */
rs_peer_settings rs_peer_default_settings(const rs_scenario *scenario);

/* What a peer's run gave, in the terms of rs_outcome. */
typedef struct rs_peer_outcome {
    rs_run_end end;                  /* RS_END_REST or RS_END_MAX_TIME */
    int quarter_turns;
    double total_roll;               /* accumulated roll at the end, rad (signed) */
    rs_rest_orientation rest_orientation;
    bool tripped;                    /* the vehicle touched the ground */
    double trip_time;                /* s after release: the start of the first step in contact */
    double trip_speed;               /* horizontal CG speed then, m/s */
    double roll_distance;            /* horizontal CG travel from trip to rest, m */
    double travel_distance;          /* from release to rest, m */
    double duration;                 /* trip to rest, s */
    double rest_time;                /* release to rest, s */
    double peak_roll_rate;           /* largest |roll rate| after the trip, rad/s */
    long steps;
    rs_body_state release;           /* as the engine holds it after it was set */
    rs_body_state rest;
} rs_peer_outcome;

/* The rigid body's mass as the engine holds it: about the CG, vehicle axes. */
typedef struct rs_peer_mass {
    double mass;                     /* kg */
    double inertia[3][3];            /* kg m^2 */
} rs_peer_mass;

/* An engine. A model is built once from a scenario that must outlive it; `simulate` may be called
 * any number of times on it (one thread at a time). Functions return 0, or -1 with err. */
typedef struct rs_peer_engine {
    const char *name;                /* "ode", "mujoco": the --peer name */
    const char *description;         /* one line: the engine, its version, how it is built */
    void *(*build)(const rs_scenario *scenario, const rs_peer_settings *settings, char *err,
                   size_t errlen);   /* NULL with err on failure */
    int (*simulate)(void *model, rs_peer_outcome *outcome, char *err, size_t errlen);
    int (*body_mass)(void *model, rs_peer_mass *mass, char *err, size_t errlen);
    void (*destroy)(void *model);
} rs_peer_engine;

/* The engine called name, or NULL when there is none built in. */
const rs_peer_engine *rs_peer_find(const char *name);

/* The names of the engines built in, comma separated ("ode, mujoco"). */
const char *rs_peer_names(void);

/* The engines (defined in peer_ode.c and, with ROLLSIM_WITH_MUJOCO, peer_mujoco.c). */
extern const rs_peer_engine rs_peer_ode;
#ifdef ROLLSIM_WITH_MUJOCO
extern const rs_peer_engine rs_peer_mujoco;
#endif

/* ---- for the engines: what the peers share ------------------------------------------------ */

/* The outcome's bookkeeping, step by step, as sim/outcome.c keeps its own. */
typedef struct rs_peer_tracker {
    const rs_sim_settings *settings;
    rs_peer_outcome *outcome;
    double roll;                     /* accumulated roll, rad */
    double trip_position[3];
    double rest_timer;               /* s below the rest thresholds */
    rs_peer_outcome settled;         /* the outcome as it stood when the vehicle became slow */
    double settled_roll;
} rs_peer_tracker;

/* Starts at the release state (time 0). */
void rs_peer_track_release(rs_peer_tracker *tracker, const rs_sim_settings *settings,
                           const rs_body_state *release, rs_peer_outcome *outcome);

/* After a step of h that ended in `state`, from `before`; in_contact: the step had ground
 * contacts. True at rest (the outcome then holds the state at which the vehicle became slow). */
bool rs_peer_track_step(rs_peer_tracker *tracker, const rs_body_state *before,
                        const rs_body_state *state, bool in_contact, double h);

/* Fills the outcome at the end state (rest or the time limit). */
void rs_peer_track_finish(rs_peer_tracker *tracker, const rs_body_state *state, rs_run_end end);

/* Checks that a scenario is one a peer can build: every ground piece a plane, the wheels locked
 * (settings.free_rolling_wheels false). 0, or -1 with err naming the peer and what is not. */
int rs_peer_check_scenario(const char *peer, const rs_scenario *scenario, char *err,
                           size_t errlen);

/* A part's contact on a ground piece at a point: its sliding friction and its restitution, each
 * scaled by the surface there. */
double rs_peer_friction(const rs_scenario *scenario, int part, int piece, const double point[3]);
double rs_peer_restitution(const rs_scenario *scenario, int part, int piece,
                           const double point[3]);

#endif
