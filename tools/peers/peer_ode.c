/* The ODE peer: rollsim's vehicle as an ODE user builds a rigid body that tumbles on a plane.
 *
 * One dBody with the vehicle's mass and inertia (the body frame at the CG, as ODE requires), each
 * part a geom offset on it (dCreateBox, dCreateConvex with the hull's faces, dCreateCylinder
 * turned so its axis is the vehicle's y), each ground plane a static dCreatePlane, all in one
 * simple space. Every step dSpaceCollide finds the candidate pairs, dCollide their contacts
 * (at most CONTACTS_PER_PAIR), and each becomes a contact joint with Coulomb friction (ODE's
 * friction pyramid scaled by the normal force, dContactApprox1; mu the part's sliding friction)
 * and a bounce of the part's restitution; then dWorldStep (the direct LCP solver, deterministic)
 * with gravity on. ODE's defaults otherwise: ERP 0.2, CFM 1e-5, gyroscopic term on, a 1 mm
 * surface layer so resting contacts do not chatter (the value of ODE's own demos). */
#include <math.h>
#include <ode/ode.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tools/peers/peer.h"
#include "tools/peers/peer_hull.h"

#define CONTACTS_PER_PAIR 8
#define BOUNCE_SPEED 0.1         /* m/s: slower approaches do not bounce (ODE's demos' value) */
#define SURFACE_LAYER 0.001      /* m */

/* The model: what the scenario gives, and the hulls' faces (ODE keeps pointers to them). */
typedef struct ode_model {
    const rs_scenario *scenario;
    rs_peer_settings settings;
    rs_peer_hull hulls[RS_VEHICLE_MAX_PARTS];
} ode_model;

/* One run's world. A geom's data is its part's or its ground piece's index. */
typedef struct ode_run {
    const ode_model *model;
    dWorldID world;
    dSpaceID space;
    dBodyID body;
    dJointGroupID contacts;
    dGeomID part_geoms[RS_VEHICLE_MAX_PARTS];
    dGeomID ground_geoms[RS_GROUND_MAX_PIECES];
    int contact_count;           /* in the last step */
} ode_run;

static void *ode_build(const rs_scenario *scenario, const rs_peer_settings *settings, char *err,
                       size_t errlen)
{
    if (rs_peer_check_scenario("ode", scenario, err, errlen) != 0) return NULL;
    ode_model *model = calloc(1, sizeof *model);
    if (!model) {
        snprintf(err, errlen, "peer ode: out of memory");
        return NULL;
    }
    model->scenario = scenario;
    model->settings = *settings;
    const rs_vehicle *v = &scenario->vehicle;
    for (int i = 0; i < v->part_count; i++) {
        if (v->parts[i].shape != RS_SHAPE_HULL) continue;
        char why[160];
        if (rs_peer_hull_faces(&v->parts[i], &model->hulls[i], why, sizeof why) != 0) {
            snprintf(err, errlen, "peer ode: %s", why);
            free(model);
            return NULL;
        }
    }
    return model;
}

static void ode_destroy(void *model) { free(model); }

/* ODE's dMass of the vehicle, as sim/rollover.c sets it: dMassSetParameters takes the tensor's
 * off-diagonal elements (minus the products of inertia), which rs_vehicle.inertia holds. */
static void vehicle_mass(const rs_vehicle *v, dMass *mass)
{
    dMassSetParameters(mass, v->mass, 0, 0, 0, v->inertia[0][0], v->inertia[1][1],
                       v->inertia[2][2], v->inertia[0][1], v->inertia[0][2], v->inertia[1][2]);
}

static dGeomID part_geom(const ode_run *run, int index)
{
    const rs_part *part = &run->model->scenario->vehicle.parts[index];
    const rs_peer_hull *hull = &run->model->hulls[index];
    dGeomID geom = NULL;
    switch (part->shape) {
    case RS_SHAPE_BOX:
        geom = dCreateBox(run->space, 2.0 * part->half_extents[0], 2.0 * part->half_extents[1],
                          2.0 * part->half_extents[2]);
        break;
    case RS_SHAPE_CYLINDER:
        geom = dCreateCylinder(run->space, part->radius, 2.0 * part->half_width);
        break;
    case RS_SHAPE_HULL:
        geom = dCreateConvex(run->space, hull->planes, hull->face_count, hull->points,
                             hull->point_count, hull->polygons);
        break;
    }
    dGeomSetBody(geom, run->body);
    dGeomSetData(geom, (void *)(intptr_t)index);
    const double *centre = part->shape == RS_SHAPE_HULL ? hull->centre : part->center;
    dGeomSetOffsetPosition(geom, centre[0], centre[1], centre[2]);
    if (part->shape == RS_SHAPE_CYLINDER) {
        /* ODE's cylinder axis is its z; a wheel's is the vehicle's y: -90 deg about x. */
        dMatrix3 R;
        dRFromAxisAndAngle(R, 1, 0, 0, -0.5 * M_PI);
        dGeomSetOffsetRotation(geom, R);
    }
    return geom;
}

static void create_world(ode_run *run)
{
    const rs_scenario *sc = run->model->scenario;
    run->world = dWorldCreate();
    dWorldSetGravity(run->world, 0, 0, -sc->gravity);
    dWorldSetContactSurfaceLayer(run->world, SURFACE_LAYER);
    run->space = dSimpleSpaceCreate(0);
    run->contacts = dJointGroupCreate(0);
    run->body = dBodyCreate(run->world);
    dMass mass;
    vehicle_mass(&sc->vehicle, &mass);
    dBodySetMass(run->body, &mass);
    for (int i = 0; i < sc->vehicle.part_count; i++) run->part_geoms[i] = part_geom(run, i);
    for (int k = 0; k < sc->ground.piece_count; k++) {
        const rs_ground_piece *piece = &sc->ground.pieces[k];
        run->ground_geoms[k] = dCreatePlane(run->space, piece->normal[0], piece->normal[1],
                                            piece->normal[2], piece->offset);
        dGeomSetData(run->ground_geoms[k], (void *)(intptr_t)k);
    }
}

static void destroy_world(ode_run *run)
{
    dJointGroupDestroy(run->contacts);
    dSpaceDestroy(run->space);   /* and its geoms (cleanup mode on by default) */
    dWorldDestroy(run->world);
}

static void set_release(ode_run *run, const rs_body_state *s)
{
    dQuaternion q = {s->orientation[0], s->orientation[1], s->orientation[2], s->orientation[3]};
    dBodySetPosition(run->body, s->position[0], s->position[1], s->position[2]);
    dBodySetQuaternion(run->body, q);
    dBodySetLinearVel(run->body, s->velocity[0], s->velocity[1], s->velocity[2]);
    dBodySetAngularVel(run->body, s->angular_velocity[0], s->angular_velocity[1],
                       s->angular_velocity[2]);
}

static void get_state(const ode_run *run, double time, rs_body_state *s)
{
    const dReal *p = dBodyGetPosition(run->body), *q = dBodyGetQuaternion(run->body);
    const dReal *v = dBodyGetLinearVel(run->body), *w = dBodyGetAngularVel(run->body);
    s->time = time;
    for (int i = 0; i < 3; i++) {
        s->position[i] = p[i];
        s->velocity[i] = v[i];
        s->angular_velocity[i] = w[i];
    }
    for (int i = 0; i < 4; i++) s->orientation[i] = q[i];
}

/* The pair's contacts as joints: friction and bounce of the part at the surface there. */
static void near_callback(void *data, dGeomID a, dGeomID b)
{
    ode_run *run = data;
    dBodyID body_a = dGeomGetBody(a), body_b = dGeomGetBody(b);
    if ((body_a != NULL) == (body_b != NULL)) return;   /* two parts, or two ground pieces */
    dGeomID part_geom = body_a ? a : b, ground_geom = body_a ? b : a;
    int part = (int)(intptr_t)dGeomGetData(part_geom);
    int piece = (int)(intptr_t)dGeomGetData(ground_geom);
    dContact contacts[CONTACTS_PER_PAIR];
    int n = dCollide(a, b, CONTACTS_PER_PAIR, &contacts[0].geom, sizeof contacts[0]);
    const rs_scenario *sc = run->model->scenario;
    for (int i = 0; i < n; i++) {
        dContact *c = &contacts[i];
        const double point[3] = {c->geom.pos[0], c->geom.pos[1], c->geom.pos[2]};
        memset(&c->surface, 0, sizeof c->surface);
        c->surface.mode = dContactApprox1 | dContactBounce;
        c->surface.mu = rs_peer_friction(sc, part, piece, point);
        c->surface.bounce = rs_peer_restitution(sc, part, piece, point);
        c->surface.bounce_vel = BOUNCE_SPEED;
        dJointID joint = dJointCreateContact(run->world, run->contacts, c);
        dJointAttach(joint, body_a, body_b);
    }
    run->contact_count += n;
}

static int ode_simulate(void *model_data, rs_peer_outcome *outcome, char *err, size_t errlen)
{
    const ode_model *model = model_data;
    const rs_scenario *sc = model->scenario;
    rs_body_state state;
    if (rs_release_state(sc, &state, err, errlen) != 0) return -1;
    ode_run run = {.model = model};
    create_world(&run);
    set_release(&run, &state);
    get_state(&run, 0.0, &state);   /* the release as ODE holds it (its quaternion normalised) */
    rs_peer_tracker tracker;
    rs_peer_track_release(&tracker, &sc->settings, &state, outcome);
    double h = model->settings.step;
    rs_run_end end = RS_END_MAX_TIME;
    for (long step = 1; state.time < model->settings.max_time; step++) {
        rs_body_state before = state;
        run.contact_count = 0;
        dSpaceCollide(run.space, &run, near_callback);
        dWorldStep(run.world, h);
        dJointGroupEmpty(run.contacts);
        get_state(&run, (double)step * h, &state);   /* not a sum: no drift over 30 000 steps */
        if (rs_peer_track_step(&tracker, &before, &state, run.contact_count > 0, h)) {
            state = outcome->rest;
            end = RS_END_REST;
            break;
        }
    }
    rs_peer_track_finish(&tracker, &state, end);
    destroy_world(&run);
    return 0;
}

static int ode_body_mass(void *model_data, rs_peer_mass *out, char *err, size_t errlen)
{
    (void)err;
    (void)errlen;
    const ode_model *model = model_data;
    ode_run run = {.model = model};
    create_world(&run);
    dMass mass;
    dBodyGetMass(run.body, &mass);
    out->mass = mass.mass;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) out->inertia[i][j] = mass.I[4 * i + j];   /* dMatrix3 rows */
    destroy_world(&run);
    return 0;
}

const rs_peer_engine rs_peer_ode = {
    .name = "ode",
    .description = "Open Dynamics Engine: one dBody, the parts as box, convex and cylinder geoms, "
                   "a plane, dSpaceCollide + dCollide contact joints (Coulomb friction, bounce), "
                   "dWorldStep",
    .build = ode_build,
    .simulate = ode_simulate,
    .body_mass = ode_body_mass,
    .destroy = ode_destroy,
};
