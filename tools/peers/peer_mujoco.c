/* The MuJoCo peer (built with ROLLSIM_WITH_MUJOCO): rollsim's vehicle as a MuJoCo 2.2 user builds
 * it, from MJCF XML written at run time and compiled once into the mjModel.
 *
 * One body with a free joint and an explicit <inertial> (the vehicle's mass and full inertia
 * tensor at the CG, so the geoms add none), each part a geom on it: box, mesh (a hull's vertices;
 * MuJoCo collides with their convex hull), cylinder (fromto along the vehicle's y); each ground
 * plane a plane geom of the world body. Geom friction is the part's sliding friction scaled by the
 * surface of the first ground piece at the release point (MuJoCo takes the larger of the two
 * geoms' and the plane's is 0); the torsional and rolling coefficients are MuJoCo's defaults.
 * Everything else is MuJoCo's default: the soft contact model (solref 0.02 s, damping ratio 1;
 * MuJoCo has no coefficient of restitution, so the parts' restitution does not enter), the
 * pyramidal cone, the Newton solver, the Euler integrator, gravity -g z, timestep 1 ms. */
#include <math.h>
#include <mujoco/mujoco.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim/base/vec3.h"
#include "tools/peers/peer.h"

#define XML_NAME "rollsim-peer.xml"
#define MJ_ERROR_SIZE 1000

typedef struct mujoco_model {
    const rs_scenario *scenario;
    rs_peer_settings settings;
    mjModel *model;
} mujoco_model;

/* ---- the MJCF text -------------------------------------------------------------------------- */

static double part_friction(const rs_scenario *sc, int part)
{
    rs_body_state release;
    char err[8];
    double point[3] = {0, 0, 0};
    if (rs_release_state(sc, &release, err, sizeof err) == 0) {
        point[0] = release.position[0];
        point[1] = release.position[1];
    }
    return rs_peer_friction(sc, part, 0, point);
}

static void write_meshes(FILE *xml, const rs_vehicle *v)
{
    fprintf(xml, "  <asset>\n");
    for (int i = 0; i < v->part_count; i++) {
        const rs_part *p = &v->parts[i];
        if (p->shape != RS_SHAPE_HULL) continue;
        fprintf(xml, "    <mesh name=\"hull%d\" vertex=\"", i);
        for (int k = 0; k < p->vertex_count; k++)
            fprintf(xml, "%s%.17g %.17g %.17g", k ? " " : "", p->vertices[k][0],
                    p->vertices[k][1], p->vertices[k][2]);
        fprintf(xml, "\"/>\n");
    }
    fprintf(xml, "  </asset>\n");
}

static void write_part(FILE *xml, const rs_scenario *sc, int i)
{
    const rs_part *p = &sc->vehicle.parts[i];
    fprintf(xml, "      <geom name=\"part%d\" friction=\"%.17g 0.005 0.0001\" ", i,
            part_friction(sc, i));
    const double *c = p->center;
    switch (p->shape) {
    case RS_SHAPE_BOX:
        fprintf(xml, "type=\"box\" pos=\"%.17g %.17g %.17g\" size=\"%.17g %.17g %.17g\"/>\n", c[0],
                c[1], c[2], p->half_extents[0], p->half_extents[1], p->half_extents[2]);
        break;
    case RS_SHAPE_CYLINDER:
        fprintf(xml, "type=\"cylinder\" fromto=\"%.17g %.17g %.17g %.17g %.17g %.17g\" "
                "size=\"%.17g\"/>\n", c[0], c[1] - p->half_width, c[2], c[0],
                c[1] + p->half_width, c[2], p->radius);
        break;
    case RS_SHAPE_HULL:
        fprintf(xml, "type=\"mesh\" mesh=\"hull%d\"/>\n", i);
        break;
    }
}

static void write_vehicle(FILE *xml, const rs_scenario *sc)
{
    const rs_vehicle *v = &sc->vehicle;
    const double (*I)[3] = v->inertia;
    fprintf(xml, "    <body name=\"vehicle\">\n      <freejoint/>\n");
    /* fullinertia: I11 I22 I33 I12 I13 I23, the tensor's own elements as rs_vehicle holds them. */
    fprintf(xml, "      <inertial pos=\"0 0 0\" mass=\"%.17g\" fullinertia=\"%.17g %.17g %.17g "
            "%.17g %.17g %.17g\"/>\n", v->mass, I[0][0], I[1][1], I[2][2], I[0][1], I[0][2],
            I[1][2]);
    for (int i = 0; i < v->part_count; i++) write_part(xml, sc, i);
    fprintf(xml, "    </body>\n");
}

static void write_mjcf(FILE *xml, const rs_scenario *sc, const rs_peer_settings *settings)
{
    fprintf(xml, "<mujoco model=\"rollsim peer\">\n");
    fprintf(xml, "  <option timestep=\"%.17g\" gravity=\"0 0 %.17g\"/>\n", settings->step,
            -sc->gravity);
    write_meshes(xml, &sc->vehicle);
    fprintf(xml, "  <worldbody>\n");
    for (int k = 0; k < sc->ground.piece_count; k++) {
        const rs_ground_piece *g = &sc->ground.pieces[k];
        fprintf(xml, "    <geom name=\"ground%d\" type=\"plane\" size=\"0 0 1\" friction=\"0 0 0\" "
                "pos=\"%.17g %.17g %.17g\" zaxis=\"%.17g %.17g %.17g\"/>\n", k,
                g->offset * g->normal[0], g->offset * g->normal[1], g->offset * g->normal[2],
                g->normal[0], g->normal[1], g->normal[2]);
    }
    write_vehicle(xml, sc);
    fprintf(xml, "  </worldbody>\n</mujoco>\n");
}

/* The MJCF text of the scenario, malloc'ed; NULL with err. */
static char *mjcf_text(const rs_scenario *sc, const rs_peer_settings *settings, size_t *size,
                       char *err, size_t errlen)
{
    char *text = NULL;
    FILE *xml = open_memstream(&text, size);
    if (!xml) {
        snprintf(err, errlen, "peer mujoco: cannot write the model's XML in memory");
        return NULL;
    }
    write_mjcf(xml, sc, settings);
    bool failed = ferror(xml) != 0;
    if (fclose(xml) != 0 || failed) {
        snprintf(err, errlen, "peer mujoco: writing the model's XML in memory failed");
        free(text);
        return NULL;
    }
    return text;
}

/* ---- the model ------------------------------------------------------------------------------ */

/* Compiles the text through a virtual file (MuJoCo 2.2 loads XML from files only). */
static mjModel *compile_mjcf(const char *text, size_t size, char *err, size_t errlen)
{
    mjVFS *vfs = malloc(sizeof *vfs);   /* 2 MB of file names: not for the stack */
    if (!vfs) {
        snprintf(err, errlen, "peer mujoco: out of memory");
        return NULL;
    }
    mj_defaultVFS(vfs);
    mjModel *model = NULL;
    int file = -1;
    if (mj_makeEmptyFileVFS(vfs, XML_NAME, (int)size) == 0) file = mj_findFileVFS(vfs, XML_NAME);
    if (file < 0) {
        snprintf(err, errlen, "peer mujoco: cannot make MuJoCo's virtual file for the model");
    } else {
        memcpy(vfs->filedata[file], text, size);
        char mj_error[MJ_ERROR_SIZE] = "";
        model = mj_loadXML(XML_NAME, vfs, mj_error, sizeof mj_error);
        if (!model) snprintf(err, errlen, "peer mujoco: MuJoCo rejected the model: %s", mj_error);
    }
    mj_deleteVFS(vfs);
    free(vfs);
    return model;
}

static void *mujoco_build(const rs_scenario *scenario, const rs_peer_settings *settings,
                          char *err, size_t errlen)
{
    if (rs_peer_check_scenario("mujoco", scenario, err, errlen) != 0) return NULL;
    if (mj_version() != mjVERSION_HEADER) {
        snprintf(err, errlen, "peer mujoco: libmujoco is version %d, its headers %d: reinstall "
                 "libmujoco-dev", mj_version(), mjVERSION_HEADER);
        return NULL;
    }
    size_t size = 0;
    char *text = mjcf_text(scenario, settings, &size, err, errlen);
    if (!text) return NULL;
    mjModel *compiled = compile_mjcf(text, size, err, errlen);
    free(text);
    if (!compiled) return NULL;
    mujoco_model *model = malloc(sizeof *model);
    if (!model) {
        mj_deleteModel(compiled);
        snprintf(err, errlen, "peer mujoco: out of memory");
        return NULL;
    }
    *model = (mujoco_model){scenario, *settings, compiled};
    return model;
}

static void mujoco_destroy(void *model_data)
{
    mujoco_model *model = model_data;
    if (!model) return;
    mj_deleteModel(model->model);
    free(model);
}

/* ---- a run ---------------------------------------------------------------------------------- */

/* A free joint: qpos = position, quaternion (w, x, y, z); qvel = world linear velocity, angular
 * velocity in the body frame. */
static void set_release(mjData *d, const rs_body_state *s)
{
    double R[9], body_rates[3];
    rs_quat_to_matrix(s->orientation, R);
    rs_rotate_transpose(R, s->angular_velocity, body_rates);
    for (int i = 0; i < 3; i++) {
        d->qpos[i] = s->position[i];
        d->qvel[i] = s->velocity[i];
        d->qvel[3 + i] = body_rates[i];
    }
    for (int i = 0; i < 4; i++) d->qpos[3 + i] = s->orientation[i];
}

static void get_state(const mjData *d, double time, rs_body_state *s)
{
    double R[9], body_rates[3];
    s->time = time;
    for (int i = 0; i < 4; i++) s->orientation[i] = d->qpos[3 + i];
    rs_quat_to_matrix(s->orientation, R);
    for (int i = 0; i < 3; i++) {
        s->position[i] = d->qpos[i];
        s->velocity[i] = d->qvel[i];
        body_rates[i] = d->qvel[3 + i];
    }
    rs_rotate(R, body_rates, s->angular_velocity);
}

/* MuJoCo carries on past a full contact list or a bad acceleration (it resets the state): a
 * run that met either is an error, not an outcome. */
static int check_warnings(const mjData *d, char *err, size_t errlen)
{
    static const struct { int warning; const char *what; } fatal[] = {
        {mjWARN_CONTACTFULL, "too many contacts"},
        {mjWARN_CNSTRFULL, "too many constraints"},
        {mjWARN_BADQACC, "a bad acceleration (the state was reset)"},
    };
    for (size_t i = 0; i < sizeof fatal / sizeof fatal[0]; i++)
        if (d->warning[fatal[i].warning].number > 0) {
            snprintf(err, errlen, "peer mujoco: MuJoCo warned of %s at t = %.3f s", fatal[i].what,
                     d->time);
            return -1;
        }
    return 0;
}

static int mujoco_simulate(void *model_data, rs_peer_outcome *outcome, char *err, size_t errlen)
{
    const mujoco_model *model = model_data;
    const rs_scenario *sc = model->scenario;
    rs_body_state state;
    if (rs_release_state(sc, &state, err, errlen) != 0) return -1;
    mjData *d = mj_makeData(model->model);
    if (!d) {
        snprintf(err, errlen, "peer mujoco: out of memory for mjData");
        return -1;
    }
    set_release(d, &state);
    get_state(d, 0.0, &state);
    rs_peer_tracker tracker;
    rs_peer_track_release(&tracker, &sc->settings, &state, outcome);
    double h = model->settings.step;
    rs_run_end end = RS_END_MAX_TIME;
    for (long step = 1; state.time < model->settings.max_time; step++) {
        rs_body_state before = state;
        mj_step(model->model, d);   /* its contacts: those found at the step's start */
        get_state(d, (double)step * h, &state);
        if (rs_peer_track_step(&tracker, &before, &state, d->ncon > 0, h)) {
            state = outcome->rest;
            end = RS_END_REST;
            break;
        }
    }
    int status = check_warnings(d, err, errlen);
    mj_deleteData(d);
    if (status != 0) return -1;
    rs_peer_track_finish(&tracker, &state, end);
    return 0;
}

/* The body's mass and its inertia tensor R diag(I) R^T, R from the principal frame MuJoCo found
 * (body_iquat) to the body's. */
static int mujoco_body_mass(void *model_data, rs_peer_mass *out, char *err, size_t errlen)
{
    const mujoco_model *model = model_data;
    const mjModel *m = model->model;
    int body = mj_name2id(m, mjOBJ_BODY, "vehicle");
    if (body < 0) {
        snprintf(err, errlen, "peer mujoco: the model has no body 'vehicle'");
        return -1;
    }
    double R[9];
    const double q[4] = {m->body_iquat[4 * body], m->body_iquat[4 * body + 1],
                         m->body_iquat[4 * body + 2], m->body_iquat[4 * body + 3]};
    rs_quat_to_matrix(q, R);
    out->mass = m->body_mass[body];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            out->inertia[i][j] = 0.0;
            for (int k = 0; k < 3; k++)
                out->inertia[i][j] += R[3 * i + k] * m->body_inertia[3 * body + k] * R[3 * j + k];
        }
    return 0;
}

const rs_peer_engine rs_peer_mujoco = {
    .name = "mujoco",
    .description = "MuJoCo 2.2: a free body from generated MJCF, the parts as box, mesh and "
                   "cylinder geoms, a plane, the default soft contacts and Newton solver, mj_step",
    .build = mujoco_build,
    .simulate = mujoco_simulate,
    .body_mass = mujoco_body_mass,
    .destroy = mujoco_destroy,
};
