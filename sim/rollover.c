/* The rollover sequence: launch -> flight -> touchdown -> impulse -> flight -> ... -> rest.
 *
 * Two modes alternate:
 * - Flight: ODE integrates the rotation (gyroscopic term on, no gravity in the ODE world) while
 *   the CG follows the exact parabola, so translation never drifts. After every step the parts'
 *   clearance to the ground is checked; the first overlap is bracketed by bisection in time to
 *   settings.touchdown_tolerance.
 * - Sustained contact: ODE steps the body with gravity and contact joints (Coulomb friction) for
 *   the points of the parts that touch. Slow touchdowns land here, so a vehicle settles instead
 *   of hopping on the gravity impulse of the impact model.
 * A touchdown is an impact when the contact point approaches fast enough that the impact, not the
 * weight, dominates the ground impulse: (1+e)|v_zc| >= impact_speed_ratio * g dt and
 * |v_zc| >= sustained_contact_speed. It is then resolved by the planar model (sim/impact.h) in the
 * roll plane, with the geometry of the representative pose (settings.pose_rule, point_rule), and
 * its impulses are applied at the touchdown instant. */
#include "sim/rollover.h"

#include "sim/domain.h"

#include <ode/ode.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim/vec3.h"

#define MAX_OUTLINE 2 * RS_CYLINDER_RIM_POINTS + RS_HULL_MAX_VERTICES
#define MAX_CONTACTS 64
#define MAX_POINTS_PER_PART 3

typedef enum mode { MODE_FLIGHT, MODE_CONTACT } mode;

/* A share of an impact's impulse acting at a constant rate over [start, end] (see try_impact):
 * an impact in progress has one to three. */
typedef struct impact_pulse {
    int impact;                 /* its record */
    double start, end;          /* s */
    double acceleration[3];     /* world */
    double angular[3];          /* world */
    bool closes;                /* the impact's last: it ends at t0 + dt */
} impact_pulse;

#define MAX_PULSES 16

_Static_assert(RS_GROUND_MAX_PIECES <= 32, "a part's touched pieces fit an unsigned mask");

typedef struct run_context {
    const rs_scenario *sc;
    const rs_sim_settings *set;
    rs_run *run;
    dWorldID world;
    dBodyID body;
    dJointGroupID contacts;
    dThreadingImplementationID threading;
    double gravity;
    double inertia[9];                     /* vehicle frame, row-major */
    mode mode;
    impact_pulse pulses[MAX_PULSES];
    int pulse_count;
    dJointFeedback feedback[MAX_CONTACTS];   /* the contact joints' forces in the last step */
    int feedback_count;
    unsigned touching[RS_VEHICLE_MAX_PARTS];   /* bit k: in sustained contact with piece k at the
                                                * last step */
    double roll;                           /* accumulated roll, rad */
    double trip_position[3];
    double max_abs_roll;
    bool tripped;
    bool trip_is_impact;                   /* the trip so far is an impact, not a settling */
    double trip_roll;                      /* the accumulated roll then, rad */
    int segment_index;
    double segment_start_time, segment_start_speed;
    double next_sample_time;
    /* Each part's clearance at clearance_state (a pose: impacts change no pose). */
    double clearance[RS_VEHICLE_MAX_PARTS];
    rs_body_state clearance_state;
    bool clearance_valid;
    /* The state when the vehicle last became slow: rest, once rest_hold confirms it. */
    rs_body_state settled;
    double settled_roll;
    rs_outcome settled_outcome;            /* the accounts as they stood then */
    int settled_samples;                   /* and the trajectory's length */
} run_context;

const char *rs_rest_orientation_name(rs_rest_orientation o)
{
    static const char *const names[] = {"wheels", "passenger_side", "roof", "driver_side",
                                        "nose", "tail", "none"};
    return (o >= RS_REST_WHEELS && o <= RS_REST_NONE) ? names[o] : "none";
}

const char *rs_run_end_name(rs_run_end end)
{
    static const char *const names[] = {"rest", "max_time", "max_impacts", "step_limit"};
    return (end >= RS_END_REST && end <= RS_END_STEP_LIMIT) ? names[end] : "?";
}

/* ODE reports an LCP it could not solve exactly as a message and carries on with its best
 * answer; the run goes on too, so the messages would only clutter standard error. */
static void quiet_ode_message(int errnum, const char *msg, va_list ap)
{
    (void)errnum;
    (void)msg;
    (void)ap;
}

/* ODE's internal errors and failed assertions must not return (ODE aborts if they do). The input
 * domain (sim/domain.h) and the state check after every step are there so that none is ever
 * reached; should one be, the process ends with a message saying so and exit status 1 rather
 * than a bare abort. */
static void ode_internal_error(int errnum, const char *msg, va_list ap)
{
    fprintf(stderr, "rollsim: ODE internal error %d: ", errnum);
    vfprintf(stderr, msg, ap);
    fprintf(stderr, "\nrollsim: a value outside the documented input domain reached ODE; this is "
                    "a bug of rollsim's checks (docs/reliability.md): please report it with the "
                    "scenario and its --set values\n");
    exit(1);
}

void rs_sim_init(void)
{
    dInitODE2(0);
    dSetMessageHandler(quiet_ode_message);
    dSetErrorHandler(ode_internal_error);
    dSetDebugHandler(ode_internal_error);
}

void rs_sim_thread_init(void) { dAllocateODEDataForThread(dAllocateMaskAll); }

/* ---- state, pose, energy ----------------------------------------------------------------- */

static void get_state(const run_context *c, double time, rs_body_state *s)
{
    const dReal *p = dBodyGetPosition(c->body), *q = dBodyGetQuaternion(c->body);
    const dReal *v = dBodyGetLinearVel(c->body), *w = dBodyGetAngularVel(c->body);
    s->time = time;
    for (int i = 0; i < 3; i++) {
        s->position[i] = p[i];
        s->velocity[i] = v[i];
        s->angular_velocity[i] = w[i];
    }
    for (int i = 0; i < 4; i++) s->orientation[i] = q[i];
}

static void set_state(run_context *c, const rs_body_state *s)
{
    dQuaternion q = {s->orientation[0], s->orientation[1], s->orientation[2], s->orientation[3]};
    dBodySetPosition(c->body, s->position[0], s->position[1], s->position[2]);
    dBodySetQuaternion(c->body, q);
    dBodySetLinearVel(c->body, s->velocity[0], s->velocity[1], s->velocity[2]);
    dBodySetAngularVel(c->body, s->angular_velocity[0], s->angular_velocity[1],
                       s->angular_velocity[2]);
}

static void pose_of(const rs_body_state *s, rs_part_pose *pose)
{
    memcpy(pose->position, s->position, sizeof pose->position);
    rs_quat_to_matrix(s->orientation, pose->rotation);
}

/* I_world w for the state's orientation. */
static void world_angular_momentum(const run_context *c, const double R[9], const double w[3],
                                   double out[3])
{
    double wb[3], Lb[3];
    rs_rotate_transpose(R, w, wb);
    rs_rotate(c->inertia, wb, Lb);
    rs_rotate(R, Lb, out);
}

static double mechanical_energy(const run_context *c, const rs_body_state *s)
{
    double R[9], L[3];
    rs_quat_to_matrix(s->orientation, R);
    world_angular_momentum(c, R, s->angular_velocity, L);
    double m = c->sc->vehicle.mass;
    return 0.5 * m * rs_dot(s->velocity, s->velocity) + 0.5 * rs_dot(s->angular_velocity, L) +
           m * c->gravity * s->position[2];
}

static double horizontal_speed(const rs_body_state *s)
{
    return hypot(s->velocity[0], s->velocity[1]);
}

/* The roll plane of a pose on a ground of normal n: l = the vehicle's x axis in the ground plane,
 * t = n x l (docs/model.md section 1). */
static int roll_plane(const double R[9], const double n[3], double l[3], double t[3])
{
    const double x_axis[3] = {R[0], R[3], R[6]};
    rs_scale_add(x_axis, -rs_dot(x_axis, n), n, l);
    if (rs_normalize(l) != 0) return -1;   /* nose straight down or up */
    rs_cross(n, l, t);
    return 0;
}

/* The roll angle about l from upright: z_v = cos(theta) n - sin(theta) t. */
double rs_roll_angle(const double R[9])
{
    const double up[3] = {0, 0, 1};
    double l[3], t[3];
    if (roll_plane(R, up, l, t) != 0) return 0.0;
    const double z_axis[3] = {R[2], R[5], R[8]};
    return atan2(-rs_dot(z_axis, t), rs_dot(z_axis, up));
}

static double wrap_angle(double a)
{
    while (a > M_PI) a -= 2.0 * M_PI;
    while (a <= -M_PI) a += 2.0 * M_PI;
    return a;
}

/* ---- the ODE world --------------------------------------------------------------------- */

static int create_world(run_context *c)
{
    const rs_vehicle *v = &c->sc->vehicle;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) c->inertia[3 * i + j] = v->inertia[i][j];
    c->world = dWorldCreate();
    c->threading = dThreadingAllocateSelfThreadedImplementation();
    dWorldSetStepThreadingImplementation(c->world, dThreadingImplementationGetFunctions(c->threading),
                                         c->threading);
    dWorldSetGravity(c->world, 0, 0, 0);
    dWorldSetContactSurfaceLayer(c->world, 0.0);
    /* Deep overlaps (a part that sank during its impact) come out slowly, not as a launch. */
    dWorldSetContactMaxCorrectingVel(c->world, c->set->contact_correction_speed);
    c->body = dBodyCreate(c->world);
    dMass mass;
    dMassSetParameters(&mass, v->mass, 0, 0, 0, v->inertia[0][0], v->inertia[1][1],
                       v->inertia[2][2], v->inertia[0][1], v->inertia[0][2], v->inertia[1][2]);
    dBodySetMass(c->body, &mass);
    dBodySetGyroscopicMode(c->body, 1);
    /* The orientation turned by the exact rotation of the step's angular velocity: ODE's
     * default first-order update turns by 2 atan(|w| h / 2), short by (|w| h)^2 / 12 (0.06 % at
     * 245 deg/s and a 20 ms flight step), which the roll angle would accumulate. */
    dBodySetFiniteRotationMode(c->body, 1);
    dBodySetFiniteRotationAxis(c->body, 0, 0, 0);
    dBodySetAutoDisableFlag(c->body, 0);
    dBodySetDamping(c->body, 0, 0);
    c->contacts = dJointGroupCreate(0);
    return 0;
}

static void destroy_world(run_context *c)
{
    dJointGroupDestroy(c->contacts);
    dWorldDestroy(c->world);
    dThreadingFreeImplementation(c->threading);
}

static void set_mode(run_context *c, mode m)
{
    c->mode = m;
    dWorldSetGravity(c->world, 0, 0, m == MODE_CONTACT ? -c->gravity : 0);
}

/* How much of pulse p acts between from and to: the overlap of the two spans, and the
 * displacement per unit acceleration it gives by `to` (its own, and the speed it gave since).
 * False when they do not overlap. */
static bool pulse_share(const impact_pulse *p, double from, double to, double *overlap,
                        double *displacement)
{
    double lo = fmax(from, p->start), hi = fmin(to, p->end);
    *overlap = hi - lo;
    if (!(*overlap > 0.0)) return false;
    *displacement = 0.5 * *overlap * *overlap + *overlap * (to - hi);
    return true;
}

/* Adds the impacts' share of [t, t + h] to s; the energy each adds goes into work[]. */
static void apply_pulses(const run_context *c, double t, double h, rs_body_state *s,
                         double work[MAX_PULSES])
{
    for (int i = 0; i < c->pulse_count; i++) {
        const impact_pulse *p = &c->pulses[i];
        double overlap, displacement, turn[3];
        work[i] = 0.0;
        /* Moved and turned as well (ODE turned the body by the angular velocity it had). */
        if (!pulse_share(p, t, t + h, &overlap, &displacement)) continue;
        double before = mechanical_energy(c, s);
        for (int k = 0; k < 3; k++) {
            s->position[k] += p->acceleration[k] * displacement;
            s->velocity[k] += p->acceleration[k] * overlap;
            s->angular_velocity[k] += p->angular[k] * overlap;
            turn[k] = p->angular[k] * displacement;
        }
        rs_quat_turn(s->orientation, turn);
        work[i] = mechanical_energy(c, s) - before;
    }
}

/* The record's velocity change over its duration, on its own t, n and l. */
static void book_net_change(rs_impact_record *rec)
{
    double dv[3], dw[3];
    rs_sub(rec->velocity_after, rec->velocity_before, dv);
    rs_sub(rec->angular_velocity_after, rec->angular_velocity_before, dw);
    rec->net_change = (rs_roll_plane_velocity){rs_dot(dv, rec->ground_direction),
                                               rs_dot(dv, rec->normal),
                                               rs_dot(dw, rec->roll_axis)};
}

/* Books the pulses' work of an accepted step against their impacts, and drops finished ones. */
static void accept_pulses(run_context *c, const double work[MAX_PULSES], const rs_body_state *s)
{
    int kept = 0;
    for (int i = 0; i < c->pulse_count; i++) {
        rs_impact_record *rec = &c->run->impacts[c->pulses[i].impact];
        rec->energy_dissipated -= work[i];
        c->run->outcome.energy_impacts -= work[i];
        if (c->pulses[i].end > s->time + 1e-9) {
            c->pulses[kept++] = c->pulses[i];
            continue;
        }
        if (!c->pulses[i].closes) continue;
        /* Nothing but gravity acted since the end: a flight step's remainder (contact steps
         * end where a pulse does). */
        memcpy(rec->velocity_after, s->velocity, sizeof rec->velocity_after);
        rec->velocity_after[2] += c->gravity * (s->time - c->pulses[i].end);
        memcpy(rec->angular_velocity_after, s->angular_velocity, sizeof s->angular_velocity);
        book_net_change(rec);
    }
    c->pulse_count = kept;
}

static const double *clearances(run_context *c, const rs_body_state *s);
static bool over_duration(const rs_sim_settings *s);

/* Whether a part at this clearance has crushed its whole crush_depth (0: it never bottoms). */
static bool bottomed_out(const rs_part *part, double clearance)
{
    return part->contact.crush_depth > 0.0 && clearance < -part->contact.crush_depth;
}

/* The normal speed of the deepest point of `part` at s, its lever from the CG, and the ground's
 * normal there; false if the part does not touch. */
static bool deepest_point_motion(const run_context *c, int part, const rs_body_state *s,
                                 double *speed, double arm[3], double normal[3])
{
    rs_part_pose pose;
    pose_of(s, &pose);
    rs_ground_contact contact;
    if (!rs_ground_part_contact(&c->sc->ground, &c->sc->vehicle.parts[part], &pose, &contact))
        return false;
    double spin[3];
    rs_sub(contact.point, s->position, arm);
    rs_cross(s->angular_velocity, arm, spin);
    memcpy(normal, contact.normal, sizeof contact.normal);
    *speed = rs_dot(s->velocity, normal) + rs_dot(spin, normal);
    return true;
}

/* settings.bottoming: arrest. The part of impact `impact`'s region at the crush depth goes no
 * deeper: the share f of what is left of the impulse that stops its deepest point acts now, and
 * the rest, (1 - f) of it, over what is left of dt. The impulse over dt stays the model's, and
 * the region's give never passes the crush depth by more than a step's travel. True if the
 * point was stopped (or is already leaving); false if what is left cannot stop it (it ends then,
 * as bottoming: end does). */
static bool arrest_impact(run_context *c, rs_body_state *s, int impact, int part)
{
    double speed, arm[3], normal[3];
    if (!deepest_point_motion(c, part, s, &speed, arm, normal)) return true;
    if (speed >= 0.0) return true;
    double dv[3] = {0}, dw[3] = {0};
    for (int i = 0; i < c->pulse_count; i++) {
        const impact_pulse *p = &c->pulses[i];
        double left = p->end - fmax(p->start, s->time);
        if (p->impact != impact || !(left > 0.0)) continue;
        for (int k = 0; k < 3; k++) {
            dv[k] += p->acceleration[k] * left;
            dw[k] += p->angular[k] * left;
        }
    }
    double spin[3];
    rs_cross(dw, arm, spin);
    double effect = rs_dot(dv, normal) + rs_dot(spin, normal);
    if (!(effect > -speed)) return false;
    double f = -speed / effect, before = mechanical_energy(c, s);
    for (int k = 0; k < 3; k++) {
        s->velocity[k] += f * dv[k];
        s->angular_velocity[k] += f * dw[k];
    }
    for (int i = 0; i < c->pulse_count; i++) {
        impact_pulse *p = &c->pulses[i];
        if (p->impact != impact) continue;
        for (int k = 0; k < 3; k++) {
            p->acceleration[k] *= 1.0 - f;
            p->angular[k] *= 1.0 - f;
        }
    }
    double taken = before - mechanical_energy(c, s);
    rs_impact_record *rec = &c->run->impacts[impact];
    rec->energy_dissipated += taken;
    c->run->outcome.energy_impacts += taken;
    rec->arrests++;
    return true;
}

/* arrest_impact for every part of the impact's region past its crush depth; false if one of
 * them cannot be stopped. */
static bool arrest_region(run_context *c, rs_body_state *s, int impact, const double *clearance)
{
    const rs_impact_record *rec = &c->run->impacts[impact];
    for (int k = 0; k < c->sc->vehicle.part_count; k++)
        if ((rec->contact_parts & (1u << k)) && bottomed_out(&c->sc->vehicle.parts[k], clearance[k]) &&
            !arrest_impact(c, s, impact, k))
            return false;
    return true;
}

/* Ends the impacts in progress any part of whose region has crushed its crush_depth into
 * the ground: the structure has bottomed out, and from now the ground's contact (an inelastic
 * constraint with Coulomb friction) takes what is left, rather than the impulse and the contact
 * both pushing. With settings.bottoming: arrest the impact instead stops the part there and
 * goes on (arrest_impact). True if one ended. */
static bool bottom_out(run_context *c, rs_body_state *s)
{
    if (!over_duration(c->set) || c->pulse_count == 0) return false;
    const double *clearance = clearances(c, s);
    bool ended = false;
    for (int i = 0; i < c->pulse_count; i++) {
        int impact = c->pulses[i].impact;
        rs_impact_record *rec = &c->run->impacts[impact];
        int deep = -1;
        for (int k = 0; k < c->sc->vehicle.part_count && deep < 0; k++)
            if ((rec->contact_parts & (1u << k)) && bottomed_out(&c->sc->vehicle.parts[k], clearance[k]))
                deep = k;
        if (deep < 0) continue;
        if (rec->bottomed == 0.0) {
            rec->bottomed = fmax(s->time - rec->time, 1e-9);
            rec->bottomed_part = deep;
        }
        if (c->set->bottoming == RS_BOTTOMING_ARREST && arrest_region(c, s, impact, clearance))
            continue;
        for (int j = 0; j < c->pulse_count; j++) {
            impact_pulse *p = &c->pulses[j];
            if (p->impact != impact) continue;
            p->end = fmax(p->start, fmin(p->end, s->time));
        }
        rec->undisturbed = false;
        ended = true;
    }
    return ended;
}

static double total_work(const run_context *c, const double work[MAX_PULSES])
{
    double sum = 0.0;
    for (int i = 0; i < c->pulse_count; i++) sum += work[i];
    return sum;
}

/* One flight step from s: ODE turns the body, the CG moves on its exact parabola, impacts in
 * progress add their share. */
static void flight_step(run_context *c, const rs_body_state *s, double h, rs_body_state *out,
                        double work[MAX_PULSES])
{
    set_state(c, s);
    dWorldStep(c->world, h);
    get_state(c, s->time + h, out);
    for (int i = 0; i < 3; i++) {
        out->position[i] = s->position[i] + s->velocity[i] * h;
        out->velocity[i] = s->velocity[i];
    }
    out->position[2] -= 0.5 * c->gravity * h * h;
    out->velocity[2] -= c->gravity * h;
    apply_pulses(c, s->time, h, out, work);
    set_state(c, out);
}

/* Whether an impact's impulse acts over its duration (spread, phased), the ground's push on the
 * parts of its contact region meanwhile. */
static bool over_duration(const rs_sim_settings *s)
{
    return s->impulse == RS_IMPULSE_SPREAD || s->impulse == RS_IMPULSE_PHASED ||
           s->impulse == RS_IMPULSE_ARREST;
}

/* ---- ground queries -------------------------------------------------------------------- */

/* Whether a part can touch the ground now: while an impact spreads its whole impulse over dt,
 * that impulse is the ground's push on the parts in its contact region (those cutting the ground
 * in the representative pose: one side's in a rolling impact, all four wheels in a flat landing).
 * Other parts touching meanwhile are in sustained contact (one impact at a time), so nothing
 * sinks through the ground. */
static bool part_active(const run_context *c, int part, double clearance)
{
    if (!over_duration(c->set)) return true;
    /* A structure crushes only so far: deeper, the ground stops it (bottoming: end; with arrest
     * the impact itself stops it, arrest_impact). */
    if (c->set->bottoming == RS_BOTTOMING_END && bottomed_out(&c->sc->vehicle.parts[part], clearance))
        return true;
    for (int i = 0; i < c->pulse_count; i++)
        if (c->run->impacts[c->pulses[i].impact].contact_parts & (1u << part)) return false;
    return true;
}

/* settings.joining: region: a part that touches while an impact is in progress (and is not
 * resting on the ground already) joins that impact's region, its give the impact's to its crush
 * depth, instead of getting a contact of its own: the impact's impulse is then the ground's
 * whole push over dt, as the paper measured it, not the impulse and a contact both. */
static void absorb_joining_parts(run_context *c, const double *clearance)
{
    if (c->set->joining != RS_JOINING_REGION || !over_duration(c->set) || c->pulse_count == 0)
        return;
    rs_impact_record *rec = &c->run->impacts[c->pulses[0].impact];
    for (int i = 0; i < c->sc->vehicle.part_count; i++)
        if (clearance[i] <= 0.0 && !bottomed_out(&c->sc->vehicle.parts[i], clearance[i]) &&
            !c->touching[i])
            rec->contact_parts |= 1u << i;
}

/* Each part's clearance to the ground at s, computed once per pose. */
static const double *clearances(run_context *c, const rs_body_state *s)
{
    if (c->clearance_valid &&
        memcmp(c->clearance_state.position, s->position, sizeof s->position) == 0 &&
        memcmp(c->clearance_state.orientation, s->orientation, sizeof s->orientation) == 0)
        return c->clearance;
    rs_part_pose pose;
    pose_of(s, &pose);
    const rs_vehicle *v = &c->sc->vehicle;
    for (int i = 0; i < v->part_count; i++)
        c->clearance[i] = rs_ground_clearance(&c->sc->ground, &v->parts[i], &pose);
    c->clearance_state = *s;
    c->clearance_valid = true;
    return c->clearance;
}

/* The deepest overlapping part at s, or -1. */
static int deepest_overlap(run_context *c, const rs_body_state *s, rs_ground_contact *best)
{
    const double *clearance = clearances(c, s);
    absorb_joining_parts(c, clearance);
    rs_part_pose pose;
    pose_of(s, &pose);
    int found = -1;
    const rs_vehicle *v = &c->sc->vehicle;
    for (int i = 0; i < v->part_count; i++) {
        if (!part_active(c, i, clearance[i]) || clearance[i] > 0.0) continue;
        rs_ground_contact contact;
        if (!rs_ground_part_contact(&c->sc->ground, &v->parts[i], &pose, &contact)) continue;
        if (found < 0 || contact.depth > best->depth) {
            *best = contact;
            found = i;
        }
    }
    return found;
}

static double min_clearance(run_context *c, const rs_body_state *s)
{
    const double *clearance = clearances(c, s);
    double least = INFINITY;
    for (int i = 0; i < c->sc->vehicle.part_count; i++) least = rs_min(least, clearance[i]);
    return least;
}

/* ---- the representative contact geometry ----------------------------------------------- */

/* The pose `delay` after s if nothing touched: CG on its parabola, rotation at the constant
 * angular velocity of s. Cheap, and exact for rotation about a principal axis. */
static void ballistic_pose(const run_context *c, const rs_body_state *s, double delay,
                           rs_part_pose *pose)
{
    double R[9], turn[9], axis[3];
    rs_quat_to_matrix(s->orientation, R);
    memcpy(axis, s->angular_velocity, sizeof axis);
    double rate = rs_norm(axis);
    if (rate > 0.0 && delay > 0.0) {
        rs_normalize(axis);
        rs_axis_angle_matrix(axis, rate * delay, turn);
        rs_matmul(turn, R, R);
    }
    memcpy(pose->rotation, R, sizeof R);
    for (int i = 0; i < 3; i++) pose->position[i] = s->position[i] + s->velocity[i] * delay;
    pose->position[2] -= 0.5 * c->gravity * delay * delay;
}

/* The region where the vehicle cuts a ground plane, along the roll plane's t direction: a convex
 * part's section spans its points below the plane and every crossing of the plane by a segment
 * between two of its points (the part holds all such segments). */
typedef struct penetration_extent {
    double t_min, t_max, l_sum;
    int inside;
    double depth_sum, depth_t_sum;   /* for the centre of pressure */
    unsigned parts;                  /* bit i: part i cuts the plane */
} penetration_extent;

/* The ground surface an impact's region is measured against: the plane of the face touched,
 * and, for a face of a box or hull, that solid (solid >= 0), inside which a point must lie to
 * count (a curb's face plane runs on above the curb). */
typedef struct face_surface {
    const rs_ground_piece *plane;
    const rs_ground *ground;
    int solid;                       /* the piece, or -1 for a plane */
} face_surface;

static void add_part_penetration(const rs_vehicle *v, int index, const rs_part_pose *pose,
                                 const face_surface *face, const double l[3],
                                 const double t[3], penetration_extent *ext)
{
    const rs_ground_piece *plane = face->plane;
    const rs_part *part = &v->parts[index];
    double local[MAX_OUTLINE][3], world[MAX_OUTLINE][3], depth[MAX_OUTLINE];
    int n = rs_part_points(part, local, MAX_OUTLINE), inside = 0;
    for (int i = 0; i < n; i++) {
        double w[3];
        rs_rotate(pose->rotation, local[i], w);
        rs_scale_add(pose->position, 1.0, w, world[i]);
        depth[i] = plane->offset - rs_dot(plane->normal, world[i]);
        if (depth[i] > 0.0 && face->solid >= 0 &&
            !(rs_ground_point_depth(face->ground, face->solid, world[i]) > 0.0))
            depth[i] = 0.0;   /* beside the solid: not in its contact */
        if (depth[i] <= 0.0) continue;
        double tc = rs_dot(world[i], t);
        ext->t_min = rs_min(ext->t_min, tc);
        ext->t_max = rs_max(ext->t_max, tc);
        ext->l_sum += rs_dot(world[i], l);
        ext->depth_sum += depth[i];
        ext->depth_t_sum += depth[i] * tc;
        inside++;
    }
    ext->inside += inside;
    if (inside > 0) ext->parts |= 1u << index;
    for (int i = 0; inside > 0 && i < n; i++) {
        if (depth[i] <= 0.0) continue;
        for (int j = 0; j < n; j++) {
            if (depth[j] > 0.0) continue;
            double f = depth[i] / (depth[i] - depth[j]), crossing[3], d[3];
            rs_sub(world[j], world[i], d);
            rs_scale_add(world[i], f, d, crossing);
            double tc = rs_dot(crossing, t);
            ext->t_min = rs_min(ext->t_min, tc);
            ext->t_max = rs_max(ext->t_max, tc);
        }
    }
}

/* The middle of the region where the whole vehicle cuts the plane in this pose, on the plane:
 * one side's parts in a rolling impact, both sides' in a flat landing. */
static bool middle_of_penetration(const rs_vehicle *v, const rs_part_pose *pose,
                                  const face_surface *face, const double l[3],
                                  const double t[3], rs_point_rule rule, double point[3],
                                  unsigned *parts)
{
    const rs_ground_piece *plane = face->plane;
    penetration_extent ext = {INFINITY, -INFINITY, 0.0, 0, 0.0, 0.0, 0u};
    for (int i = 0; i < v->part_count; i++)
        add_part_penetration(v, i, pose, face, l, t, &ext);
    if (ext.inside == 0) return false;
    *parts = ext.parts;
    double tm = rule == RS_POINT_PRESSURE ? ext.depth_t_sum / ext.depth_sum
                                          : 0.5 * (ext.t_min + ext.t_max);
    double lm = ext.l_sum / ext.inside;
    for (int i = 0; i < 3; i++)
        point[i] = tm * t[i] + lm * l[i] + plane->offset * plane->normal[i];
    return true;
}

typedef struct contact_geometry {
    double normal[3], roll_axis[3], direction[3];   /* n, l, t */
    double point[3];                                /* C */
    double cg[3];                                   /* the CG of the representative pose */
    unsigned parts;                                 /* bit i: part i is in the contact */
} contact_geometry;

/* n, l, t from the first touch; C and the CG from the pose the settings choose. */
static int representative_geometry(const run_context *c, int part, const rs_body_state *s,
                                   const rs_ground_contact *touch, double duration,
                                   contact_geometry *g)
{
    double R[9];
    rs_quat_to_matrix(s->orientation, R);
    memcpy(g->normal, touch->normal, sizeof g->normal);
    if (roll_plane(R, g->normal, g->roll_axis, g->direction) != 0) return -1;

    double delay = c->set->pose_rule == RS_POSE_DELAYED ? c->set->pose_fraction * duration : 0.0;
    rs_part_pose pose;
    ballistic_pose(c, s, delay, &pose);
    memcpy(g->cg, pose.position, sizeof g->cg);
    const rs_part *p = &c->sc->vehicle.parts[part];
    /* The plane of the face touched: the piece itself for a plane, so that a flat face of a box
     * or hull gives the geometry a plane there would. */
    rs_ground_piece face;
    rs_ground_face_plane(&c->sc->ground, touch->piece, touch->normal, &face);
    if (face.shape == RS_GROUND_PLANE) memcpy(g->normal, face.normal, sizeof g->normal);
    if (roll_plane(R, g->normal, g->roll_axis, g->direction) != 0) return -1;
    g->parts = 1u << part;
    unsigned region = 0u;
    const rs_ground_piece *piece = &c->sc->ground.pieces[touch->piece];
    face_surface surface = {&face, &c->sc->ground,
                            piece->shape == RS_GROUND_PLANE ? -1 : touch->piece};
    if (c->set->point_rule != RS_POINT_DEEPEST && face.shape == RS_GROUND_PLANE &&
        middle_of_penetration(&c->sc->vehicle, &pose, &surface, g->roll_axis, g->direction,
                              c->set->point_rule, g->point, &region)) {
        g->parts |= region;
        return 0;
    }
    rs_ground_contact later;
    if (delay > 0.0 && rs_ground_part_contact(&c->sc->ground, p, &pose, &later)) {
        memcpy(g->point, later.point, sizeof g->point);
        return 0;
    }
    memcpy(g->point, touch->point, sizeof g->point);   /* first touch: the deepest point */
    memcpy(g->cg, s->position, sizeof g->cg);
    return 0;
}

/* ---- impacts --------------------------------------------------------------------------- */

static rs_impact_record *new_impact(rs_run *run)
{
    if (run->impact_count == run->impact_capacity) {
        int capacity = run->impact_capacity ? 2 * run->impact_capacity : 32;
        rs_impact_record *grown = realloc(run->impacts, (size_t)capacity * sizeof *grown);
        if (!grown) return NULL;
        run->impacts = grown;
        run->impact_capacity = capacity;
    }
    return &run->impacts[run->impact_count++];
}

/* k_r about the roll axis l for this orientation: I_l = l.I l. */
static double roll_gyration(const run_context *c, const double R[9], const double l[3])
{
    double lb[3], Il[3];
    rs_rotate_transpose(R, l, lb);
    rs_rotate(c->inertia, lb, Il);
    return sqrt(rs_dot(lb, Il) / c->sc->vehicle.mass);
}

/* An impact's duration: the part's, or the time to roll settings.impact_roll_span at `rate`
 * if shorter (rad/s). */
static double rolling_duration(const run_context *c, double duration, double rate)
{
    double span = c->set->impact_roll_span;
    return span > 0.0 && rate * duration > span ? span / rate : duration;
}

/* The impulse ratio (capped by friction, held off the jam) and the impact's solution. */
static int solve_impact(rs_impact_def *def, rs_impact_record *rec)
{
    if (rs_capped_impulse_ratio(def, rec->mu_available, &def->contact.impulse_ratio) !=
        RS_IMPACT_OK)
        return -1;
    /* Keep D = k^2 + r^2 (c^2 - mu s c) positive: a ratio beyond the singular one jams. */
    double cs = cos(def->pose.impact_angle), sn = sin(def->pose.impact_angle);
    double k2 = def->body.roll_gyration * def->body.roll_gyration;
    double r2 = def->pose.impact_radius * def->pose.impact_radius;
    if (k2 + r2 * (cs * cs - def->contact.impulse_ratio * sn * cs) <= 0.1 * k2)
        def->contact.impulse_ratio = (0.9 * k2 + r2 * cs * cs) / (r2 * sn * cs);
    return rs_impact_solve(def, &rec->result) == RS_IMPACT_OK ? 0 : -1;
}

/* Sets up the impact model for a touchdown; false when the touchdown is not an impact (the
 * contact point does not approach fast enough: sustained contact takes it). */
static bool impact_model(const run_context *c, int part, const rs_body_state *s,
                         const rs_ground_contact *touch, rs_impact_record *rec)
{
    const rs_part *p = &c->sc->vehicle.parts[part];
    contact_geometry g;
    double duration = rolling_duration(c, p->contact.duration, rs_norm(s->angular_velocity));
    if (representative_geometry(c, part, s, touch, duration, &g) != 0) return false;
    const rs_surface *surface = rs_ground_surface_at(&c->sc->ground, touch->piece, g.point);
    double R[9], rho[3];
    rs_quat_to_matrix(s->orientation, R);
    rs_sub(g.point, g.cg, rho);
    double rho_t = rs_dot(rho, g.direction), rho_n = rs_dot(rho, g.normal);

    rs_impact_def *def = &rec->model;
    *def = rs_default_impact_def();
    /* The weight the ground carries through the impact is its share along the normal: all of
     * it on level ground, none against a wall or the side of a curb. */
    def->contact.gravity = c->gravity * rs_max(0.0, g.normal[2]);
    def->body.mass = c->sc->vehicle.mass;
    def->body.roll_gyration = roll_gyration(c, R, g.roll_axis);
    def->before.ground = rs_dot(s->velocity, g.direction);
    def->before.vertical = rs_dot(s->velocity, g.normal);
    def->before.roll_rate = rs_dot(s->angular_velocity, g.roll_axis);
    def->pose.impact_radius = hypot(rho_t, rho_n);
    def->pose.impact_angle = atan2(-rho_n, -rho_t);
    def->contact.restitution = fmin(1.0, p->contact.restitution * surface->restitution_scale);
    def->contact.duration = duration;
    rec->mu_available = p->contact.friction * surface->friction_scale;

    double vzc = rs_contact_vertical_velocity(def->before, def->pose);
    /* The structure returns at most its elastic limit: past it the crush is plastic. */
    if (vzc < 0.0)
        def->contact.restitution = fmin(def->contact.restitution, c->set->rebound_speed / -vzc);
    double e = def->contact.restitution, g_dt = def->contact.gravity * def->contact.duration;
    if (!(vzc < 0.0) || -vzc < c->set->sustained_contact_speed ||
        (1.0 + e) * -vzc < c->set->impact_speed_ratio * g_dt)
        return false;
    if (solve_impact(def, rec) != 0) return false;
    /* A contact region stays in contact only while the body rolls through a limited angle:
     * at high roll rates the impact is shorter than the part's measured duration. */
    for (int pass = 0; c->set->impact_roll_span > 0.0 && pass < 2; pass++) {
        double mean_rate = fabs(def->before.roll_rate + 0.5 * rec->result.change.roll_rate);
        double limited = rolling_duration(c, p->contact.duration, mean_rate);
        if (limited == def->contact.duration) break;
        def->contact.duration = limited;
        if (solve_impact(def, rec) != 0) return false;
    }

    rec->part = part;
    rec->contact_parts = g.parts;
    rec->piece = touch->piece;
    snprintf(rec->surface, sizeof rec->surface, "%s", surface->name);
    memcpy(rec->contact_point, g.point, sizeof g.point);
    memcpy(rec->normal, g.normal, sizeof g.normal);
    memcpy(rec->roll_axis, g.roll_axis, sizeof g.roll_axis);
    memcpy(rec->ground_direction, g.direction, sizeof g.direction);
    return true;
}

/* The impact's velocity change in the world: dVy t + dVz n (its dw is about l). */
static void world_change(const rs_impact_record *rec, double dv[3])
{
    const rs_roll_plane_velocity *d = &rec->result.change;
    for (int k = 0; k < 3; k++)
        dv[k] = d->ground * rec->ground_direction[k] + d->vertical * rec->normal[k];
}

/* A pulse of `share` of the impact's change (dv, dw) plus `support` of the gravity impulse
 * g dt n, at a constant rate over [start, end]. */
static impact_pulse make_pulse(const rs_impact_record *rec, int index, double start, double end,
                               double share, double support, bool closes)
{
    impact_pulse p = {.impact = index, .start = start, .end = end, .closes = closes};
    double span = end - start, g_dt = rec->model.contact.gravity * rec->model.contact.duration;
    double dv[3], dw = rec->result.change.roll_rate;
    world_change(rec, dv);
    for (int k = 0; k < 3; k++) {
        p.acceleration[k] = (share * dv[k] + support * g_dt * rec->normal[k]) / span;
        p.angular[k] = share * dw * rec->roll_axis[k] / span;
    }
    return p;
}

/* Adds to s what acts at touchdown, and returns the pulses of what acts over dt (none for
 * literal), per settings.impulse:
 * - phased: the change in two phases as the contact point lives them, compression (v_zc from
 *   its value to 0: a share 1/(1+e) of the impulse) then restitution (to -e v_zc: e/(1+e)),
 *   over t_c = e dt / (1+e) and dt - t_c. The point moves -v_zc t_c / 2 in the first and
 *   e v_zc (dt - t_c) / 2 in the second, which cancel: contact ends at the end of dt with the
 *   point back at the ground (to the rotation's change of the geometry meanwhile), after a
 *   deepest overlap, the crush, of |v_zc| e dt / (2 (1+e)). With e = 0 the compression is
 *   instant. The gravity impulse acts at a constant rate over dt: the ground carries the weight.
 * - spread: the whole of it at a constant rate over dt (the point ends |v_zc| (1-e) dt / 2
 *   inside the ground: 0.17 m for a wheel at 3 m/s);
 * - instant: the change at touchdown, the gravity impulse over dt;
 * - literal: all of it at touchdown. */
static int impact_pulses(const run_context *c, rs_impact_record *rec, int index, rs_body_state *s,
                         impact_pulse pulses[3])
{
    double dt = rec->model.contact.duration, t0 = s->time, t1 = t0 + dt;
    double e = rec->model.contact.restitution, at_once = 0.0, gravity_at_once = 0.0;
    int count = 0;
    rec->compression_time = 0.0;
    rec->compression_share = 1.0;
    switch (c->set->impulse) {
    case RS_IMPULSE_PHASED: {
        double t_c = e * dt / (1.0 + e);
        pulses[count++] = make_pulse(rec, index, t0, t1, 0.0, 1.0, true);
        if (t_c > 1e-6) {
            pulses[count++] = make_pulse(rec, index, t0, t0 + t_c, 1.0 / (1.0 + e), 0.0, false);
            rec->compression_time = t_c;
            rec->compression_share = 1.0 / (1.0 + e);
        } else {
            at_once = 1.0 / (1.0 + e);
        }
        if (e > 0.0)
            pulses[count++] = make_pulse(rec, index, t0 + t_c, t1, e / (1.0 + e), 0.0, false);
        break;
    }
    case RS_IMPULSE_ARREST: {
        /* The share of the normal impulse m k^2 (g dt + (1+e)|v_zc|) / D that stops the point,
         * m k^2 |v_zc| / D, acts at once (friction and the roll change in proportion); the rest
         * raises the point to e |v_zc| at a constant rate while carrying the weight. */
        double vzc = -rs_contact_vertical_velocity(rec->model.before, rec->model.pose);
        double g_dt = rec->model.contact.gravity * dt;
        double arrest = vzc / ((1.0 + e) * vzc + g_dt);
        at_once = gravity_at_once = arrest;
        pulses[count++] = make_pulse(rec, index, t0, t1, 1.0 - arrest, 1.0 - arrest, true);
        rec->compression_share = arrest;
        break;
    }
    case RS_IMPULSE_SPREAD:
        pulses[count++] = make_pulse(rec, index, t0, t1, 1.0, 1.0, true);
        rec->compression_time = dt;
        break;
    case RS_IMPULSE_INSTANT:
        at_once = 1.0;
        pulses[count++] = make_pulse(rec, index, t0, t1, 0.0, 1.0, true);
        break;
    case RS_IMPULSE_LITERAL:
        at_once = gravity_at_once = 1.0;
        break;
    }
    double g_dt = rec->model.contact.gravity * dt, dv[3], dw = rec->result.change.roll_rate;
    world_change(rec, dv);
    for (int k = 0; k < 3; k++) {
        s->velocity[k] += at_once * dv[k] + gravity_at_once * g_dt * rec->normal[k];
        s->angular_velocity[k] += at_once * dw * rec->roll_axis[k];
    }
    return count;
}

/* Resolves a touchdown of `part` at s as an impact if it is one; true if it is.
 *
 * The impulse is P = m (dVy t + (dVz + g dt) n) with dw about l; dt later the paper's dVy, dVz
 * and dw hold exactly, whichever way it is applied (settings.impulse):
 * - spread: all of it at a constant rate over dt, the impact being the vehicle's one contact
 *   meanwhile: the vehicle rolls through the impact as the paper's did (20-30 deg);
 * - instant: all of it at touchdown but the gravity impulse m g dt, which acts as the force
 *   m g n over dt (the ground carrying the weight);
 * - literal: all of it at touchdown, as docs/model.md writes it. It throws the body up by g dt
 *   and leaves it g dt^2 / 2 high after dt; the contact point leaves at g dt - e v_zc, faster
 *   than it came when |v_zc| < g dt / (1 - e) (4.2 m/s for a wheel): the perpetual hop. */
static bool try_impact(run_context *c, int part, rs_body_state *s, const rs_ground_contact *touch)
{
    rs_impact_record rec = {0};
    /* One impact at a time: a part touching down while an impact is in progress (the other
     * side's wheels of a landing, a rocking car) is in sustained contact, not a second impact. */
    if (c->pulse_count > 0) return false;
    /* The touching point itself approaching slower than a sustained contact: no impact, and
     * no need to build the model (the representative geometry is the costly part). */
    double arm[3], spin[3];
    rs_sub(touch->point, s->position, arm);
    rs_cross(s->angular_velocity, arm, spin);
    double closing = -(rs_dot(s->velocity, touch->normal) + rs_dot(spin, touch->normal));
    if (closing < c->set->sustained_contact_speed) return false;
    if (!impact_model(c, part, s, touch, &rec)) return false;
    rs_impact_record *slot = new_impact(c->run);
    if (!slot) return false;
    rec.time = s->time;
    rec.roll_angle = c->roll;
    memcpy(rec.position, s->position, sizeof rec.position);
    memcpy(rec.velocity_before, s->velocity, sizeof rec.velocity_before);
    memcpy(rec.angular_velocity_before, s->angular_velocity, sizeof rec.angular_velocity_before);

    rec.undisturbed = true;
    rec.bottomed_part = -1;
    int index = c->run->impact_count - 1;
    double before = mechanical_energy(c, s);
    impact_pulse pulses[3];
    int count = impact_pulses(c, &rec, index, s, pulses);
    rec.energy_dissipated = before - mechanical_energy(c, s);
    c->run->outcome.energy_impacts += rec.energy_dissipated;
    if (count == 0) {   /* literal: what gravity alone makes of it dt later */
        double dt = rec.model.contact.duration;
        memcpy(rec.velocity_after, s->velocity, sizeof rec.velocity_after);
        rec.velocity_after[2] -= c->gravity * dt;
        memcpy(rec.angular_velocity_after, s->angular_velocity, sizeof rec.angular_velocity_after);
        book_net_change(&rec);
    }
    for (int i = 0; i < count; i++) c->pulses[c->pulse_count++] = pulses[i];
    *slot = rec;
    set_state(c, s);
    return true;
}

/* ---- sustained contact ----------------------------------------------------------------- */

typedef struct contact_point {
    double position[3], normal[3], depth;
    double friction, rolling[3];   /* rolling: a wheel's rolling direction, or zero */
    int part, piece;
} contact_point;

/* A wheel's lowest point on each rim against a plane, analytically (sampled rims miss it). */
static int wheel_points(const rs_part *part, const rs_part_pose *pose, const double n[3],
                        double out[2][3])
{
    double axis[3], centre[3], down[3];
    const double y_axis[3] = {0, 1, 0};
    rs_rotate(pose->rotation, y_axis, axis);
    rs_rotate(pose->rotation, part->center, centre);
    rs_scale_add(pose->position, 1.0, centre, centre);
    rs_scale_add(n, -rs_dot(n, axis), axis, down);
    if (rs_normalize(down) != 0) return 0;   /* lying flat: the rim points will do */
    for (int side = 0; side < 2; side++) {
        double rim[3];
        rs_scale_add(centre, side ? part->half_width : -part->half_width, axis, rim);
        rs_scale_add(rim, -part->radius, down, out[side]);
    }
    return 2;
}

static int part_contact_points(const run_context *c, int part, const rs_part_pose *pose,
                               contact_point *out, int max)
{
    const rs_part *p = &c->sc->vehicle.parts[part];
    const rs_ground *ground = &c->sc->ground;
    int count = 0;
    for (int k = 0; k < ground->piece_count && count < max; k++) {
        const rs_ground_piece *piece = &ground->pieces[k];
        double points[MAX_OUTLINE][3], depths[MAX_OUTLINE];
        int n = 0;
        /* On a box or hull, the face the part touches, as a plane: a wheel on a flat face gets
         * the points it would get on a plane there, and every point that face's normal. */
        rs_ground_piece face;
        if (piece->shape != RS_GROUND_PLANE) {
            rs_ground_contact gc;
            if (!rs_ground_piece_contact(ground, k, p, pose, &gc)) continue;
            rs_ground_face_plane(ground, k, gc.normal, &face);
            piece = &face;
        }
        if (piece->shape == RS_GROUND_PLANE && p->shape == RS_SHAPE_CYLINDER) {
            double rims[2][3];
            n = wheel_points(p, pose, piece->normal, rims);
            int kept = 0;
            for (int i = 0; i < n; i++) {
                double d = piece->offset - rs_dot(piece->normal, rims[i]);
                if (d <= 0.0) continue;
                memcpy(points[kept], rims[i], sizeof rims[i]);
                depths[kept++] = d;
            }
            if (kept == 2) {   /* a tread flat on the ground: one point at its middle */
                for (int j = 0; j < 3; j++) points[0][j] = 0.5 * (points[0][j] + points[1][j]);
                depths[0] = 0.5 * (depths[0] + depths[1]);
                kept = 1;
            }
            n = kept;
        }
        if (n == 0) n = rs_ground_part_patch(ground, k, p, pose, points, depths, MAX_OUTLINE);
        for (int i = 0; i < n && count < max; i++) {
            contact_point *cp = &out[count++];
            memcpy(cp->position, points[i], sizeof cp->position);
            memcpy(cp->normal, piece->normal, sizeof cp->normal);   /* this piece's (face's) */
            cp->depth = depths[i];
            cp->part = part;
            cp->piece = k;
            const rs_surface *s = rs_ground_surface_at(ground, k, cp->position);
            cp->friction = p->contact.sliding_friction * s->friction_scale;
            memset(cp->rolling, 0, sizeof cp->rolling);
            if (p->kind == RS_PART_WHEEL && c->set->free_rolling_wheels) {
                const double y_axis[3] = {0, 1, 0};
                double axle[3];
                rs_rotate(pose->rotation, y_axis, axle);
                rs_cross(axle, cp->normal, cp->rolling);
                if (rs_normalize(cp->rolling) != 0) memset(cp->rolling, 0, sizeof cp->rolling);
            }
        }
    }
    return count;
}

/* At most `keep` points of a patch: the deepest, then those farthest from the ones kept, so a
 * face lying on the ground keeps its corners and the LCP gets no redundant rows. */
static int keep_deepest(contact_point *points, int n, int keep)
{
    if (n <= keep) return n;
    int deepest = 0;
    for (int i = 1; i < n; i++)
        if (points[i].depth > points[deepest].depth) deepest = i;
    contact_point chosen[MAX_POINTS_PER_PART];
    bool taken[MAX_CONTACTS] = {false};
    chosen[0] = points[deepest];
    taken[deepest] = true;
    for (int k = 1; k < keep; k++) {
        int best = -1;
        double best_distance = -1.0;
        for (int i = 0; i < n; i++) {
            if (taken[i]) continue;
            double nearest = INFINITY;
            for (int j = 0; j < k; j++) {
                double d[3];
                rs_sub(points[i].position, chosen[j].position, d);
                nearest = fmin(nearest, rs_dot(d, d));
            }
            if (nearest > best_distance) {
                best_distance = nearest;
                best = i;
            }
        }
        taken[best] = true;
        chosen[k] = points[best];
    }
    for (int k = 0; k < keep; k++) points[k] = chosen[k];
    return keep;
}

/* A contact sliding faster than this gets its friction along the slip only (one LCP row, not
 * two): the same Coulomb force, a smaller problem. Slower, both directions hold it. */
#define SLIDING_SPEED 0.1

static void add_contact_joint(run_context *c, const rs_body_state *s, const contact_point *cp)
{
    dContact contact;
    memset(&contact, 0, sizeof contact);
    contact.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
    contact.surface.mu = cp->friction;
    /* ODE's spring-damper form: ERP = h kp / (h kp + kd), CFM = 1 / (h kp + kd). */
    double h = c->set->contact_step, kp = c->set->contact_stiffness, kd = c->set->contact_damping;
    contact.surface.soft_erp = h * kp / (h * kp + kd);
    contact.surface.soft_cfm = 1.0 / (h * kp + kd);
    if (rs_norm(cp->rolling) > 0.0) {
        contact.surface.mode |= dContactMu2 | dContactFDir1;
        contact.surface.mu = c->set->rolling_resistance;
        contact.surface.mu2 = cp->friction;
        for (int i = 0; i < 3; i++) contact.fdir1[i] = cp->rolling[i];
    } else if (cp->friction > 0.0) {
        double arm[3], spin[3], slip[3];
        rs_sub(cp->position, s->position, arm);
        rs_cross(s->angular_velocity, arm, spin);
        rs_scale_add(s->velocity, 1.0, spin, slip);
        rs_scale_add(slip, -rs_dot(slip, cp->normal), cp->normal, slip);
        if (rs_norm(slip) > SLIDING_SPEED && rs_normalize(slip) == 0) {
            contact.surface.mode |= dContactMu2 | dContactFDir1;
            contact.surface.mu2 = 0.0;
            for (int i = 0; i < 3; i++) contact.fdir1[i] = slip[i];
        }
    }
    for (int i = 0; i < 3; i++) {
        contact.geom.pos[i] = cp->position[i];
        contact.geom.normal[i] = cp->normal[i];
    }
    contact.geom.depth = cp->depth;
    dJointID joint = dJointCreateContact(c->world, c->contacts, &contact);
    dJointAttach(joint, c->body, 0);
    if (c->feedback_count < MAX_CONTACTS)
        dJointSetFeedback(joint, &c->feedback[c->feedback_count++]);
}

/* The work the contact joints' forces did on the body over a step of h, from their feedback:
 * F . (v0 + v1) / 2 h + T . (w0 + w1) / 2 h with the velocities before and after ODE's step
 * (the force and torque constant over it). */
static double contact_work(const run_context *c, const rs_body_state *before,
                           const rs_body_state *after, double h)
{
    double work = 0.0;
    for (int i = 0; i < c->feedback_count; i++) {
        const dJointFeedback *f = &c->feedback[i];
        for (int k = 0; k < 3; k++)
            work += 0.5 * h * (f->f1[k] * (before->velocity[k] + after->velocity[k]) +
                               f->t1[k] * (before->angular_velocity[k] +
                                           after->angular_velocity[k]));
    }
    return work;
}

/* A part newly touching in sustained contact may hit hard (a roof coming down while the car
 * slides): such touchdowns are impacts too. */
static void impacts_in_contact(run_context *c, rs_body_state *s)
{
    rs_part_pose pose;
    pose_of(s, &pose);
    const double *clearance = clearances(c, s);
    const rs_vehicle *v = &c->sc->vehicle;
    const rs_ground *ground = &c->sc->ground;
    for (int i = 0; i < v->part_count; i++) {
        if (!part_active(c, i, clearance[i]) || clearance[i] > 0.0) continue;
        /* A piece the part was not touching: a tire sliding on the road meeting a curb face
         * is an impact there, not more of its sustained contact with the road. */
        for (int k = 0; k < ground->piece_count; k++) {
            rs_ground_contact touch;
            if (c->touching[i] & (1u << k)) continue;
            if (!rs_ground_piece_contact(ground, k, &v->parts[i], &pose, &touch)) continue;
            try_impact(c, i, s, &touch);   /* changes velocities only: the pose stands */
        }
    }
}

/* One step of sustained contact from s; returns the work its contact forces did. */
static double contact_step(run_context *c, rs_body_state *s, double h, double work[MAX_PULSES])
{
    set_state(c, s);
    c->feedback_count = 0;
    rs_part_pose pose;
    pose_of(s, &pose);
    const double *clearance = clearances(c, s);
    absorb_joining_parts(c, clearance);
    contact_point points[MAX_CONTACTS];
    const rs_vehicle *v = &c->sc->vehicle;
    int count = 0;
    for (int i = 0; i < v->part_count; i++) {
        c->touching[i] = 0u;
        if (!part_active(c, i, clearance[i]) || clearance[i] > 0.0) continue;
        int n = part_contact_points(c, i, &pose, points + count, MAX_CONTACTS - count);
        for (int j = 0; j < n; j++) c->touching[i] |= 1u << points[count + j].piece;
        n = keep_deepest(points + count, n, MAX_POINTS_PER_PART);
        count += n;
    }
    /* Parts joining an impact in progress (not absorbed into its region) get the ground's normal
     * reaction, so they do not sink. With settings.joining: contact they get their Coulomb
     * friction too, as any ground contact does (a normal reaction without friction lifts the
     * vehicle without slowing it); by default none: the impact's impulse ratio is then the
     * contact's only friction. */
    bool frictionless = over_duration(c->set) && c->pulse_count > 0 &&
                        c->set->joining == RS_JOINING_FRICTIONLESS;
    for (int i = 0; i < count; i++) {
        if (frictionless) {
            points[i].friction = 0.0;
            memset(points[i].rolling, 0, sizeof points[i].rolling);
        }
        add_contact_joint(c, s, &points[i]);
    }
    if (count > 0 && c->pulse_count > 0) c->run->impacts[c->pulses[0].impact].undisturbed = false;
    dWorldStep(c->world, h);   /* the direct LCP: deterministic (QuickStep reorders at random) */
    dJointGroupEmpty(c->contacts);
    rs_body_state before = *s;
    double t = s->time;
    get_state(c, t + h, s);
    double forces = contact_work(c, &before, s, h);
    apply_pulses(c, t, h, s, work);
    set_state(c, s);
    return forces;
}

/* ---- trajectory and outcome ------------------------------------------------------------- */

static void euler_angles(const double R[9], double *roll, double *pitch, double *yaw)
{
    *yaw = atan2(R[3], R[0]);
    *pitch = asin(fmax(-1.0, fmin(1.0, -R[6])));
    *roll = atan2(R[7], R[8]);
}

static int add_sample(run_context *c, const rs_body_state *s, double roll, bool impact)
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
 * velocity, the angular velocity and the position by t (as apply_pulses adds them). */
static void pulse_motion(const run_context *c, double from, double t, double dv[3], double dw[3],
                         double dx[3])
{
    for (int k = 0; k < 3; k++) dv[k] = dw[k] = dx[k] = 0.0;
    for (int i = 0; i < c->pulse_count; i++) {
        const impact_pulse *p = &c->pulses[i];
        double overlap, displacement;
        if (!pulse_share(p, from, t, &overlap, &displacement)) continue;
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
static void record_between(run_context *c, const rs_body_state *a, const rs_body_state *b,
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
        add_sample(c, &s, (1 - f) * roll_a + f * roll_b, false);
        c->next_sample_time += period;
    }
}

/* Accumulated roll, quarter-turn segments and the peak roll rate, after each step. */
static void track_roll(run_context *c, const rs_body_state *s)
{
    double R[9], l[3], t[3];
    const double up[3] = {0, 0, 1};
    rs_quat_to_matrix(s->orientation, R);
    double previous = wrap_angle(c->roll);
    c->roll += wrap_angle(rs_roll_angle(R) - previous);
    rs_outcome *o = &c->run->outcome;
    if (roll_plane(R, up, l, t) == 0 && c->tripped) {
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

static void mark_trip(run_context *c, const rs_body_state *s, bool impact)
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

static rs_rest_orientation rest_orientation(const rs_body_state *s, double roll)
{
    double R[9];
    rs_quat_to_matrix(s->orientation, R);
    double x_up = R[6];   /* the vehicle x axis's vertical component */
    if (x_up < -0.7) return RS_REST_NOSE;
    if (x_up > 0.7) return RS_REST_TAIL;
    double a = wrap_angle(roll);
    if (fabs(a) <= 0.25 * M_PI) return RS_REST_WHEELS;
    if (fabs(a) >= 0.75 * M_PI) return RS_REST_ROOF;
    return a > 0.0 ? RS_REST_PASSENGER_SIDE : RS_REST_DRIVER_SIDE;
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
    pose_of(s, &pose);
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

static void finish_outcome(run_context *c, const rs_body_state *s, rs_run_end end)
{
    rs_outcome *o = &c->run->outcome;
    o->end = end;
    end_penetration(c, s, o);
    o->total_roll = c->roll;
    o->quarter_turns = (int)lround(fabs(c->roll) / (0.5 * M_PI));
    o->rest_orientation = rest_orientation(s, c->roll);
    const double *trip_position = c->tripped ? c->trip_position : s->position;
    o->rest = *s;
    o->rest_time = s->time;
    o->roll_distance = hypot(s->position[0] - trip_position[0], s->position[1] - trip_position[1]);
    o->travel_distance = hypot(s->position[0] - o->release.position[0],
                               s->position[1] - o->release.position[1]);
    o->duration = c->tripped ? s->time - o->trip_time : 0.0;
    o->average_deceleration = o->duration > 0.0 ? o->trip_speed / o->duration : 0.0;
    o->average_deceleration_distance =
        o->roll_distance > 0.0 ? o->trip_speed * o->trip_speed / (2.0 * o->roll_distance) : 0.0;
    if (c->tripped && o->segment_count < RS_MAX_SEGMENTS) {   /* the last, partial segment */
        double span = s->time - c->segment_start_time;
        if (span > 0.0) {
            o->segment_deceleration[o->segment_count] =
                (c->segment_start_speed - horizontal_speed(s)) / span;
            o->segment_end_time[o->segment_count++] = s->time;
        }
    }
    o->energy_final = mechanical_energy(c, s);
    o->state_hash = state_hash(c->run);
}

/* ---- the event loop -------------------------------------------------------------------- */

/* Brackets the first touch in the flight step a -> b (b overlaps, a does not) to the tolerance;
 * a becomes the state just before it, the part and contact those just after. */
static int bisect_touchdown(run_context *c, rs_body_state *a, rs_body_state *b, int part,
                            rs_ground_contact *touch, double work[MAX_PULSES])
{
    double a_work[MAX_PULSES] = {0};
    while (b->time - a->time > c->set->touchdown_tolerance) {
        rs_body_state mid;
        double mid_work[MAX_PULSES];
        flight_step(c, a, 0.5 * (b->time - a->time), &mid, mid_work);
        rs_ground_contact contact;
        int p = deepest_overlap(c, &mid, &contact);
        if (p >= 0) {
            *b = mid;
            part = p;
            *touch = contact;
        } else {
            *a = mid;
            for (int i = 0; i < c->pulse_count; i++) a_work[i] += mid_work[i];
        }
    }
    for (int i = 0; i < c->pulse_count; i++) work[i] = a_work[i];
    set_state(c, a);
    return part;
}

static void reset_run(rs_run *run)
{
    run->impact_count = 0;
    run->sample_count = 0;
    memset(&run->outcome, 0, sizeof run->outcome);
    run->outcome.max_penetration_part = -1;
    run->error[0] = '\0';
}

static int check_state(run_context *c, const rs_body_state *s);

static int start(run_context *c, rs_body_state *s)
{
    rs_run *run = c->run;
    if (rs_release_state(c->sc, s, run->error, sizeof run->error) != 0) return -1;
    if (check_state(c, s) != 0) return -1;   /* before ODE sees it */
    set_state(c, s);
    rs_ground_contact touch;
    int part = deepest_overlap(c, s, &touch);
    if (part >= 0) {
        snprintf(run->error, sizeof run->error,
                 "the vehicle starts inside the ground: part '%s' is %.1f mm into piece '%s'",
                 c->sc->vehicle.parts[part].name, 1000.0 * touch.depth,
                 c->sc->ground.pieces[touch.piece].name);
        return -1;
    }
    double R[9];
    rs_quat_to_matrix(s->orientation, R);
    c->roll = rs_roll_angle(R);
    run->outcome.release = *s;
    run->outcome.energy_initial = mechanical_energy(c, s);
    if (run->record_trajectory) {
        add_sample(c, s, c->roll, false);
        c->next_sample_time = 1.0 / c->set->trajectory_rate;
    }
    set_mode(c, MODE_FLIGHT);
    return 0;
}

/* The least time in which any point of the vehicle could reach ground piece k from s, over a
 * step of up to `longest`: its clearance (a lower bound) over a bound on the closing speed. For
 * a level plane that speed is the CG's fall, the roll's reach and gravity's gain; for any other
 * piece, which may lie in any direction, the CG's whole speed instead of its fall. */
static double time_to_reach(run_context *c, const rs_body_state *s, int k, double longest)
{
    const rs_ground_piece *piece = &c->sc->ground.pieces[k];
    double reach = c->sc->vehicle.bound_radius * rs_norm(s->angular_velocity);
    bool level = piece->shape == RS_GROUND_PLANE && piece->normal[2] >= 1.0;
    double approach = level ? fmax(0.0, -s->velocity[2]) : rs_norm(s->velocity);
    double closing = approach + reach + c->gravity * longest;
    double clear = INFINITY;
    if (c->sc->ground.piece_count == 1) {
        clear = min_clearance(c, s);
    } else {
        rs_part_pose pose;
        pose_of(s, &pose);
        for (int i = 0; i < c->sc->vehicle.part_count; i++)
            clear = fmin(clear, rs_ground_piece_clearance(&c->sc->ground, k, &c->sc->vehicle.parts[i],
                                                          &pose));
    }
    return clear <= 0.0 ? 0.0 : clear / fmax(closing, 1e-9);
}

/* Far from the ground, longer steps cannot miss a touchdown: no point of the vehicle can close
 * its clearance to any piece in a step of up to four flight steps that its speed bound allows
 * (time_to_reach). Near it, the flight step, and the bisection finds the touch. A piece the
 * vehicle never comes near leaves the steps as they are without it. */
static double flight_step_size(run_context *c, const rs_body_state *s)
{
    double h = c->set->flight_step, longest = 4.0 * h, soonest = INFINITY;
    if (min_clearance(c, s) <= 0.0) return h;
    for (int k = 0; k < c->sc->ground.piece_count && soonest > h; k++)
        soonest = fmin(soonest, time_to_reach(c, s, k, longest));
    return fmin(longest, fmax(h, soonest));
}

/* The deepest overlap of any part with the ground over the run, after every step. */
static void note_overlap(run_context *c, const rs_body_state *s)
{
    rs_outcome *o = &c->run->outcome;
    const double *clearance = clearances(c, s);
    for (int i = 0; i < c->sc->vehicle.part_count; i++) {
        if (-clearance[i] <= o->max_penetration) continue;
        o->max_penetration = -clearance[i];
        o->max_penetration_time = s->time;
        o->max_penetration_part = i;
    }
}

/* One flight step, or the part of it up to a touchdown, which is then resolved. */
static void advance_in_flight(run_context *c, rs_body_state *s)
{
    rs_body_state next, previous = *s;
    double energy = mechanical_energy(c, s), roll = c->roll;
    rs_ground_contact touch;
    /* Overlapping already: a part that sank during a spread impulse, now free to touch. */
    int part = deepest_overlap(c, s, &touch);
    bool touched = part >= 0;
    double work[MAX_PULSES] = {0};
    if (!touched) {
        flight_step(c, s, flight_step_size(c, s), &next, work);
        part = deepest_overlap(c, &next, &touch);
        touched = part >= 0;
        if (touched) part = bisect_touchdown(c, s, &next, part, &touch, work);
        else *s = next;
    }
    c->run->outcome.energy_flight_drift += mechanical_energy(c, s) - energy - total_work(c, work);
    c->run->outcome.steps++;
    note_overlap(c, s);
    track_roll(c, s);
    record_between(c, &previous, s, roll, c->roll, true);
    bottom_out(c, s);
    accept_pulses(c, work, s);
    if (!touched) return;
    rs_body_state at_touch = *s;
    if (c->run->record_trajectory) add_sample(c, s, c->roll, true);
    bool impact = try_impact(c, part, s, &touch);
    mark_trip(c, &at_touch, impact);
    if (!impact) set_mode(c, MODE_CONTACT);
}

/* The contact step, shortened to end where an impact in progress does, so that the record's
 * velocity after it is the state at its end (not a step's worth of sustained contact later). */
static double contact_step_size(const run_context *c, double t)
{
    double h = c->set->contact_step;
    for (int i = 0; i < c->pulse_count; i++) {
        double left = c->pulses[i].end - t;
        if (left > 1e-9 && left < h) h = left;
    }
    return h;
}

/* One step of sustained contact; true at rest. */
static bool advance_in_contact(run_context *c, rs_body_state *s, double *rest_timer)
{
    rs_outcome *o = &c->run->outcome;
    rs_body_state previous = *s;
    double roll = c->roll;
    double work[MAX_PULSES] = {0};
    int impact_count = c->run->impact_count;
    mark_trip(c, s, false);
    if (bottom_out(c, s)) accept_pulses(c, work, s);
    double energy = mechanical_energy(c, s);   /* after an arrest, booked to its impact */
    impacts_in_contact(c, s);
    if (c->run->impact_count > impact_count) mark_trip(c, &previous, true);
    /* The trajectory's impact instant is the state just before it, as in flight. */
    if (c->run->impact_count > impact_count && c->run->record_trajectory)
        add_sample(c, &previous, roll, true);
    double h = contact_step_size(c, s->time);
    double forces = contact_step(c, s, h, work);
    double at_once = 0.0, pulses = total_work(c, work);   /* what impacts did in the step */
    for (int i = impact_count; i < c->run->impact_count; i++)
        at_once += c->run->impacts[i].energy_dissipated;
    accept_pulses(c, work, s);
    /* The contact forces' own work is what sustained contact took; what the step changed
     * beyond it, and beyond the impacts' share, is the integration's error. */
    o->energy_contact -= forces;
    o->energy_contact_drift += mechanical_energy(c, s) - energy + at_once - pulses - forces;
    o->steps++;
    note_overlap(c, s);
    track_roll(c, s);
    record_between(c, &previous, s, roll, c->roll, false);
    if (min_clearance(c, s) > c->set->contact_margin) {
        set_mode(c, MODE_FLIGHT);
        memset(c->touching, 0, sizeof c->touching);
    }
    bool slow = rs_norm(s->velocity) < c->set->rest_speed &&
                rs_norm(s->angular_velocity) < c->set->rest_rate;
    if (slow && *rest_timer == 0.0) {
        c->settled = *s;
        c->settled_roll = c->roll;
        c->settled_outcome = *o;
        c->settled_samples = c->run->sample_count;
    }
    *rest_timer = slow ? *rest_timer + h : 0.0;
    return *rest_timer >= c->set->rest_hold;
}

static bool all_finite(const double *values, int count)
{
    for (int i = 0; i < count; i++)
        if (!isfinite(values[i])) return false;
    return true;
}

/* After each step: a state ODE can go on from, finite and within sim/domain.h's speeds, rates
 * and distances. Else the run ends with an error naming the time, the state and the settings to
 * suspect. Only reads the state: the physics is unchanged. */
static int check_state(run_context *c, const rs_body_state *s)
{
    double speed = rs_norm(s->velocity), rate = rs_norm(s->angular_velocity);
    double distance = rs_norm(s->position);
    bool finite = isfinite(s->time) && all_finite(s->position, 3) &&
                  all_finite(s->velocity, 3) && all_finite(s->angular_velocity, 3) &&
                  all_finite(s->orientation, 4);
    if (finite && speed <= RS_MAX_STATE_SPEED && rate <= RS_MAX_STATE_RATE &&
        distance <= RS_MAX_STATE_DISTANCE)
        return 0;
    snprintf(c->run->error, sizeof c->run->error,
             "the state left its domain at t = %.6g s (step %d): position [%.4g, %.4g, %.4g] m, "
             "velocity [%.4g, %.4g, %.4g] m/s, angular velocity [%.4g, %.4g, %.4g] rad/s "
             "(expected finite, within %g m/s, %g rad/s and %g m: docs/reliability.md); suspect "
             "settings.flight_step, settings.contact_step, settings.contact_stiffness, "
             "settings.contact_damping and the vehicle's mass and inertia",
             s->time, c->run->outcome.steps, s->position[0], s->position[1], s->position[2],
             s->velocity[0], s->velocity[1], s->velocity[2], s->angular_velocity[0],
             s->angular_velocity[1], s->angular_velocity[2], RS_MAX_STATE_SPEED,
             RS_MAX_STATE_RATE, RS_MAX_STATE_DISTANCE);
    return -1;
}

int rs_simulate(const rs_scenario *scenario, rs_run *run)
{
    reset_run(run);
    run_context c = {.sc = scenario, .set = &scenario->settings, .run = run,
                     .gravity = scenario->gravity};
    create_world(&c);
    rs_body_state s;
    int status = start(&c, &s);
    double rest_timer = 0.0;
    rs_run_end end = RS_END_REST;
    while (status == 0) {
        if (s.time >= c.set->max_time) { end = RS_END_MAX_TIME; break; }
        if (run->impact_count >= c.set->max_impacts) { end = RS_END_MAX_IMPACTS; break; }
        if (run->outcome.steps >= c.set->max_steps) { end = RS_END_STEP_LIMIT; break; }
        bool at_rest = false;
        if (c.mode == MODE_FLIGHT) advance_in_flight(&c, &s);
        else at_rest = advance_in_contact(&c, &s, &rest_timer);
        if ((status = check_state(&c, &s)) != 0) break;
        if (at_rest) {
            /* Rest is when the vehicle stopped; the hold only confirmed it. */
            s = c.settled;
            c.roll = c.settled_roll;
            run->outcome = c.settled_outcome;
            run->sample_count = c.settled_samples;
            break;
        }
    }
    if (status == 0) finish_outcome(&c, &s, end);
    destroy_world(&c);
    return status;
}

void rs_run_free(rs_run *run)
{
    free(run->impacts);
    free(run->samples);
    run->impacts = NULL;
    run->samples = NULL;
    run->impact_count = run->impact_capacity = 0;
    run->sample_count = run->sample_capacity = 0;
}
