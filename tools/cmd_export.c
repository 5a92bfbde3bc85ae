/* rollsim export: what `rollsim run --out DIR` wrote, as an animation other tools play: a glTF 2.0
 * binary (.glb) of the vehicle's parts and the ground with the trajectory as its animation, or
 * the Time,X,Y,Z,Roll,Pitch,Yaw CSV that animation tools import. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include "sim/base/domain.h"
#include "sim/base/error.h"
#include "sim/base/input_file.h"
#include "sim/base/vec3.h"
#include "sim/scenario.h"
#include "tools/atomic_file.h"
#include "tools/cli.h"
#include "tools/csv_cells.h"
#include "tools/gltf.h"
#include "tools/run_dir.h"
#include "tools/run_output.h"

#define DEG (180.0 / M_PI)
#define FOOT 0.3048
#define CYLINDER_SEGMENTS 32

_Static_assert(RS_HULL_MAX_VERTICES <= RS_GLTF_HULL_MAX, "a part's hull fits the mesh builder");

static const rs_option_spec export_options[] = {
    {"format", RS_OPTION_TEXT, RS_DIM_NONE,
     "gltf (default): DIR/rollover.glb; csv-anim: DIR/animation.csv"},
    {"out", RS_OPTION_TEXT, RS_DIM_NONE, "write this file instead"},
    {"scenario", RS_OPTION_TEXT, RS_DIM_NONE,
     "gltf: the scenario of the vehicle and ground (default: summary.json's)"},
    {"vehicle", RS_OPTION_TEXT, RS_DIM_NONE,
     "gltf: the vehicle of this vehicle file, on flat ground"},
    {"set", RS_OPTION_LIST, RS_DIM_NONE,
     "gltf: a scenario override as for run, after those summary.json records; repeatable"},
    {"units", RS_OPTION_TEXT, RS_DIM_NONE, "csv-anim positions: si (m, default) or us (ft)"},
};
enum { EXPORT_OPTION_COUNT = sizeof export_options / sizeof export_options[0] };

void rs_help_export(FILE *out)
{
    fprintf(out,
            "usage: rollsim export DIR [--format gltf|csv-anim] [--out FILE] [--units si|us]\n"
            "                      [--scenario FILE | --vehicle FILE] [--set KEY=VALUE ...]\n\n"
            "Turns what 'rollsim run SCENARIO --out DIR' wrote (DIR/trajectory.csv, and the\n"
            "scenario_file of DIR/summary.json for the vehicle) into an animation.\n\n"
            "gltf: a glTF 2.0 binary, DIR/rollover.glb (--out FILE.gltf: the same as JSON text, its\n"
            "buffer embedded as base64), that plays the rollover in Blender or any\n"
            "glTF viewer. One mesh per vehicle part (boxes, wheels as 32-sided cylinders, convex\n"
            "hulls) with a material per kind of part, and one ground mesh. Nodes: a root holding\n"
            "the conversion from rollsim's Z-up world (x along the travel, y left, z up) to\n"
            "glTF's Y-up (a rotation of -90 deg about x: x stays, z becomes y, y becomes -z); under\n"
            "it the ground and the vehicle node, whose translation (the CG) and rotation\n"
            "(quaternion) are animated, LINEAR, at the trajectory's sample times; the parts are\n"
            "the vehicle node's children at their fixed places in the vehicle frame. Metres.\n\n"
            "csv-anim: DIR/animation.csv: the header Time,X,Y,Z,Roll,Pitch,Yaw, the same with\n"
            "--units us, over a row of units s,m,m,m,deg,deg,deg (ft with --units us; pandas:\n"
            "pd.read_csv(path, skiprows=[1])), and one row per trajectory sample. Time in s;\n"
            "X, Y, Z the CG in the world frame; Roll, Pitch, Yaw in deg: intrinsic z-y-x Euler\n"
            "angles (yaw about Z, then pitch about the new Y, then roll about the new X:\n"
            "R = Rz(Yaw) Ry(Pitch) Rx(Roll)), which is Blender's 'XYZ' Euler rotation mode; Roll\n"
            "and Yaw are unwrapped (continuous past +-180 deg). They are the orientation's Euler\n"
            "angles, from the qw..qz columns of trajectory.csv; roll of trajectory.csv is\n"
            "rollsim's accumulated roll, which matches Roll only while pitch stays small.\n\n");
    rs_option_value values[EXPORT_OPTION_COUNT];
    rs_option_set set = {"export", export_options, EXPORT_OPTION_COUNT, values, {0}, 0};
    rs_print_option_help(&set, out);
    static const char *const examples[] = {
        "rollsim run configs/scenarios/j2114-ford-suv.yaml --out out",
        "rollsim export out                               # out/rollover.glb",
        "rollsim export out --out rollover.gltf            # glTF JSON, buffer embedded",
        "rollsim export out --format csv-anim --units us   # out/animation.csv",
        NULL};
    rs_print_examples(out, examples);
}

/* ---- trajectory.csv ------------------------------------------------------------------------ */

typedef struct trajectory {
    int count, capacity;
    double *time;
    double (*position)[3];      /* CG, world, m */
    double (*orientation)[4];   /* w, x, y, z: vehicle to world */
    bool from_euler;            /* no qw..qz columns: composed from roll_deg, pitch_deg, yaw_deg */
} trajectory;

static void trajectory_free(trajectory *t)
{
    free(t->time);
    free(t->position);
    free(t->orientation);
    memset(t, 0, sizeof *t);
}

static int trajectory_grow(trajectory *t)
{
    if (t->count < t->capacity) return 0;
    int capacity = t->capacity ? 2 * t->capacity : 4096;
    double *time = realloc(t->time, (size_t)capacity * sizeof *time);
    if (time) t->time = time;
    double (*position)[3] = realloc(t->position, (size_t)capacity * sizeof *position);
    if (position) t->position = position;
    double (*orientation)[4] = realloc(t->orientation, (size_t)capacity * sizeof *orientation);
    if (orientation) t->orientation = orientation;
    if (!time || !position || !orientation) return -1;
    t->capacity = capacity;
    return 0;
}

/* The orientation R = Rz(yaw) Ry(pitch) Rx(roll) as a quaternion (w, x, y, z). */
static void quat_from_euler(double roll, double pitch, double yaw, double q[4])
{
    double cr = cos(0.5 * roll), sr = sin(0.5 * roll), cp = cos(0.5 * pitch), sp = sin(0.5 * pitch);
    double cy = cos(0.5 * yaw), sy = sin(0.5 * yaw);
    q[0] = cy * cp * cr + sy * sp * sr;
    q[1] = cy * cp * sr - sy * sp * cr;
    q[2] = cy * sp * cr + sy * cp * sr;
    q[3] = sy * cp * cr - cy * sp * sr;
}

typedef struct columns {
    int t, p[3], q[4], euler[3];
    double time_scale, length_scale[3], angle_scale[3];   /* to SI */
} columns;

/* trajectory.csv's columns, their units in its units row (or, older, in their names). */
static int locate_columns(const rs_csv_cells *cells, const char *path, columns *c, char *err,
                          size_t errlen)
{
    static const char *const axes[3] = {"x", "y", "z"};
    static const char *const q_names[4] = {"qw", "qx", "qy", "qz"};
    static const char *const euler_names[3] = {"roll", "pitch", "yaw"};
    c->t = rs_csv_unit_column(cells, "t", RS_DIM_TIME, &c->time_scale);
    bool position = c->t >= 0, quaternion = true, euler = true;
    for (int a = 0; a < 3; a++)
        position &= (c->p[a] = rs_csv_unit_column(cells, axes[a], RS_DIM_LENGTH,
                                                   &c->length_scale[a])) >= 0;
    if (!position)
        return rs_error(err, errlen, "%s: not a rollsim trajectory: the header lacks t, x, y, z "
                        "with their units (s, m or ft; older files: t_s, x_m, ...)", path);
    for (int i = 0; i < 4; i++) quaternion &= (c->q[i] = rs_csv_column(cells, q_names[i])) >= 0;
    for (int i = 0; i < 3; i++)
        euler &= (c->euler[i] = rs_csv_unit_column(cells, euler_names[i], RS_DIM_ANGLE,
                                                   &c->angle_scale[i])) >= 0;
    if (!quaternion) c->q[0] = -1;
    if (!quaternion && !euler)
        return rs_error(err, errlen, "%s: the header has neither qw, qx, qy, qz nor roll, "
                        "pitch, yaw: no orientation", path);
    return 0;
}

static int read_row(const rs_csv_cells *cells, int row, const columns *c, trajectory *t,
                    char *err, size_t errlen, const char *path)
{
    double time = 0.0, p[3] = {0, 0, 0}, q[4] = {1, 0, 0, 0};
    int status = rs_csv_number(cells, path, row, c->t, c->time_scale, &time, err, errlen);
    for (int a = 0; a < 3 && status == 0; a++)
        status = rs_csv_number(cells, path, row, c->p[a], c->length_scale[a], &p[a], err, errlen);
    if (c->q[0] >= 0) {
        for (int i = 0; i < 4 && status == 0; i++)
            status = rs_csv_number(cells, path, row, c->q[i], 1.0, &q[i], err, errlen);
    } else {
        double e[3];
        for (int i = 0; i < 3 && status == 0; i++)
            status = rs_csv_number(cells, path, row, c->euler[i], c->angle_scale[i], &e[i], err,
                                   errlen);
        if (status == 0) quat_from_euler(e[0], e[1], e[2], q);
    }
    if (status != 0) return -1;
    int line_number = rs_csv_line(cells, row);
    double norm = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (fabs(norm - 1.0) > 1e-3)
        return rs_error(err, errlen, "%s:%d: the orientation qw..qz is not a unit quaternion "
                        "(norm %.6g)", path, line_number, norm);
    if (t->count > 0 && time < t->time[t->count - 1])
        return rs_error(err, errlen, "%s:%d: t %.6f s goes back from %.6f s", path, line_number,
                        time, t->time[t->count - 1]);
    if (trajectory_grow(t) != 0) return rs_error(err, errlen, "%s: out of memory", path);
    t->time[t->count] = time;
    for (int a = 0; a < 3; a++) t->position[t->count][a] = p[a];
    for (int i = 0; i < 4; i++) t->orientation[t->count][i] = q[i] / norm;
    t->count++;
    return 0;
}

static int read_trajectory(const char *path, trajectory *t, char *err, size_t errlen)
{
    memset(t, 0, sizeof *t);
    rs_csv_cells cells;
    if (rs_csv_read(path, &cells, err, errlen) != 0) return -1;
    columns c;
    int status = cells.rows > 0 ? locate_columns(&cells, path, &c, err, errlen)
                                : rs_error(err, errlen, "%s: empty: no header", path);
    for (int row = 1; status == 0 && row < cells.rows; row++)
        status = read_row(&cells, row, &c, t, err, errlen, path);
    rs_csv_free(&cells);
    if (status == 0 && t->count == 0) status = rs_error(err, errlen, "%s: no samples", path);
    if (status == 0) t->from_euler = c.q[0] < 0;
    if (status != 0) trajectory_free(t);
    return status;
}

/* ---- the vehicle and the ground -------------------------------------------------------------- */

typedef struct scene {
    rs_vehicle vehicle;
    rs_ground ground;
    char source[4200];   /* where they came from, for the messages and the file */
} scene;

static char *read_text_file(const char *path)
{
    FILE *f = rs_open_regular_file(path, RS_MAX_JSON_BYTES, "RS_MAX_JSON_BYTES", NULL, 0);
    if (!f) return NULL;
    char *text = NULL;
    size_t size = 0;
    FILE *buffer = open_memstream(&text, &size);
    if (buffer) {
        char chunk[8192];
        size_t n;
        while ((n = fread(chunk, 1, sizeof chunk, f)) > 0) fwrite(chunk, 1, n, buffer);
        fclose(buffer);
    }
    fclose(f);
    return text;
}

/* summary.json of the run, or NULL if DIR has none (or it does not parse). */
static cJSON *read_summary(const char *dir)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    char *text = read_text_file(path);
    if (!text) return NULL;
    cJSON *json = cJSON_Parse(text);
    free(text);
    return json;
}

static int load_scene(const char *dir, const rs_option_set *set, const cJSON *summary, scene *s,
                      FILE *err)
{
    char message[1024];
    if (rs_option_is_set(set, "vehicle")) {
        const char *path = rs_option(set, "vehicle")->text;
        if (rs_vehicle_load(path, &s->vehicle, message, sizeof message) != 0) {
            fprintf(err, "rollsim export: --vehicle: %s\n", message);
            return -1;
        }
        rs_ground_default(&s->ground);
        snprintf(s->source, sizeof s->source, "%s", path);
        return 0;
    }
    const char *path = NULL;
    if (rs_option_is_set(set, "scenario")) {
        path = rs_option(set, "scenario")->text;
    } else {
        const cJSON *file = cJSON_GetObjectItemCaseSensitive(summary, "scenario_file");
        if (!summary) {
            fprintf(err, "rollsim export: %s/summary.json: cannot read it, so the vehicle is not "
                    "known: give --scenario FILE or --vehicle FILE\n", dir);
            return -1;
        }
        if (!cJSON_IsString(file) || !file->valuestring[0]) {
            fprintf(err, "rollsim export: %s/summary.json records no scenario_file (a run by an "
                    "older rollsim): give --scenario FILE or --vehicle FILE\n", dir);
            return -1;
        }
        path = file->valuestring;
    }
    rs_scenario *scenario = malloc(sizeof *scenario);
    if (!scenario) {
        fprintf(err, "rollsim export: out of memory\n");
        return -1;
    }
    /* From summary.json: the run's own overrides first, then any given here. */
    const rs_option_value *sets = rs_option(set, "set");
    const char *assignments[2 * RS_OPTION_LIST_MAX];
    int count = 0;
    if (!rs_option_is_set(set, "scenario")) {
        count = rs_summary_overrides(summary, assignments, RS_OPTION_LIST_MAX);
        if (count < 0) {
            fprintf(err, "rollsim export: %s/summary.json: 'overrides': expected a list of at "
                    "most %d --set texts\n", dir, RS_OPTION_LIST_MAX);
            free(scenario);
            return -1;
        }
    }
    for (int i = 0; sets->set && i < sets->item_count; i++) assignments[count++] = sets->items[i];
    int status = rs_scenario_load(path, assignments, count, scenario, message, sizeof message);
    if (status != 0) {
        fprintf(err, "rollsim export: %s%s\n", message,
                rs_option_is_set(set, "scenario") ? "" : " (the scenario_file of summary.json)");
    } else {
        s->vehicle = scenario->vehicle;
        s->ground = scenario->ground;
        snprintf(s->source, sizeof s->source, "%s", path);
    }
    free(scenario);
    return status;
}

/* ---- glTF ------------------------------------------------------------------------------------ */

typedef struct material_def {
    const char *name;
    double color[4];   /* linear RGB, alpha */
    double roughness;
} material_def;

/* Per kind of part (rs_part_kind order), then the ground plane, then other ground pieces. */
static const material_def material_defs[RS_PART_KIND_COUNT + 2] = {
    {"wheel", {0.02, 0.02, 0.02, 1.0}, 0.9},
    {"body", {0.05, 0.18, 0.55, 1.0}, 0.4},
    {"hood", {0.10, 0.30, 0.75, 1.0}, 0.4},
    {"trunk", {0.03, 0.12, 0.40, 1.0}, 0.4},
    {"greenhouse", {0.45, 0.65, 0.80, 0.45}, 0.1},
    {"roof", {0.70, 0.08, 0.06, 1.0}, 0.4},
    {"ground", {0.25, 0.25, 0.23, 1.0}, 1.0},
    {"ground piece", {0.60, 0.60, 0.56, 1.0}, 0.9},
};
enum { MATERIAL_GROUND = RS_PART_KIND_COUNT, MATERIAL_GROUND_PIECE = RS_PART_KIND_COUNT + 1 };

typedef struct materials {
    int index[RS_PART_KIND_COUNT + 2];   /* glTF material of each def, -1 until used */
} materials;

static int material(rs_glb *glb, materials *m, int def)
{
    if (m->index[def] >= 0) return m->index[def];
    const material_def *d = &material_defs[def];
    cJSON *array = rs_glb_array(glb, "materials"), *entry = cJSON_CreateObject();
    if (!array || !entry) {
        cJSON_Delete(entry);
        glb->failed = true;
        return -1;
    }
    cJSON_AddStringToObject(entry, "name", d->name);
    cJSON *pbr = cJSON_AddObjectToObject(entry, "pbrMetallicRoughness");
    cJSON_AddItemToObject(pbr, "baseColorFactor", cJSON_CreateDoubleArray(d->color, 4));
    cJSON_AddNumberToObject(pbr, "metallicFactor", 0.0);
    cJSON_AddNumberToObject(pbr, "roughnessFactor", d->roughness);
    if (d->color[3] < 1.0) {
        cJSON_AddStringToObject(entry, "alphaMode", "BLEND");
        cJSON_AddBoolToObject(entry, "doubleSided", true);
    }
    cJSON_AddItemToArray(array, entry);
    return m->index[def] = cJSON_GetArraySize(array) - 1;
}

/* The part's mesh about its node's origin, which is placed at `at` in the vehicle frame. */
static int part_mesh(const rs_part *part, rs_mesh *mesh, double at[3])
{
    switch (part->shape) {
    case RS_SHAPE_BOX:
        memcpy(at, part->center, 3 * sizeof *at);
        rs_mesh_add_box(mesh, part->half_extents);
        return 0;
    case RS_SHAPE_CYLINDER:
        memcpy(at, part->center, 3 * sizeof *at);
        rs_mesh_add_cylinder_y(mesh, part->radius, part->half_width, CYLINDER_SEGMENTS);
        return 0;
    case RS_SHAPE_HULL: {
        double local[RS_HULL_MAX_VERTICES][3];
        at[0] = at[1] = at[2] = 0.0;
        for (int i = 0; i < part->vertex_count; i++)
            for (int a = 0; a < 3; a++) at[a] += part->vertices[i][a] / part->vertex_count;
        for (int i = 0; i < part->vertex_count; i++)
            for (int a = 0; a < 3; a++) local[i][a] = part->vertices[i][a] - at[a];
        return rs_mesh_add_convex_hull(mesh, (const double (*)[3])local, part->vertex_count);
    }
    }
    return -1;
}

/* One ground piece in world coordinates; planes and long boxes (curbs) cut to the square of
 * half size `half` about `centre` that the trajectory lies in. */
static int ground_piece_mesh(const rs_ground_piece *piece, const double centre[3], double half,
                             rs_mesh *mesh)
{
    switch (piece->shape) {
    case RS_GROUND_PLANE: {
        const double *n = piece->normal;
        double e1[3] = {1, 0, 0}, e2[3], c[3], corners[4][3];
        if (fabs(n[0]) > 0.9) e1[0] = 0, e1[1] = 1;
        double along = rs_dot(e1, n);
        for (int a = 0; a < 3; a++) e1[a] -= along * n[a];
        double length = sqrt(rs_dot(e1, e1));
        for (int a = 0; a < 3; a++) e1[a] /= length;
        rs_cross(n, e1, e2);
        double lift = piece->offset - rs_dot(n, centre);
        for (int a = 0; a < 3; a++) c[a] = centre[a] + lift * n[a];
        for (int k = 0; k < 4; k++) {
            double u = (k == 1 || k == 2) ? half : -half, v = k >= 2 ? half : -half;
            for (int a = 0; a < 3; a++) corners[k][a] = c[a] + u * e1[a] + v * e2[a];
        }
        rs_mesh_add_polygon(mesh, (const double (*)[3])corners, 4, n);
        return 0;
    }
    case RS_GROUND_BOX: {
        double h[3] = {fmin(piece->half_extents[0], half), fmin(piece->half_extents[1], half),
                       piece->half_extents[2]};
        double corners[8][3], cy = cos(piece->yaw), sy = sin(piece->yaw);
        for (int i = 0; i < 8; i++) {
            double x = (i & 1) ? h[0] : -h[0], y = (i & 2) ? h[1] : -h[1];
            corners[i][0] = piece->center[0] + cy * x - sy * y;
            corners[i][1] = piece->center[1] + sy * x + cy * y;
            corners[i][2] = piece->center[2] + ((i & 4) ? h[2] : -h[2]);
        }
        return rs_mesh_add_convex_hull(mesh, (const double (*)[3])corners, 8);
    }
    case RS_GROUND_HULL:
        return rs_mesh_add_convex_hull(mesh, (const double (*)[3])piece->vertices,
                                       piece->vertex_count);
    }
    return -1;
}

static cJSON *number_array(const double *values, int n)
{
    return cJSON_CreateDoubleArray(values, n);
}

static int add_node(rs_glb *glb, cJSON *node)
{
    cJSON *nodes = rs_glb_array(glb, "nodes");
    if (!node || !nodes) {
        cJSON_Delete(node);
        glb->failed = true;
        return -1;
    }
    cJSON_AddItemToArray(nodes, node);
    return cJSON_GetArraySize(nodes) - 1;
}

/* Times as floats, strictly increasing as glTF animation inputs must be (a repeated time, an
 * impact instant on a regular sample, moves up by one float step); how many moved. */
static int animation_times(const trajectory *t, float *times)
{
    int moved = 0;
    for (int i = 0; i < t->count; i++) {
        times[i] = (float)t->time[i];
        if (i > 0 && times[i] <= times[i - 1]) {
            times[i] = nextafterf(times[i - 1], INFINITY);
            moved++;
        }
    }
    return moved;
}

/* The animation: translation and rotation of node `vehicle_node`, LINEAR, at every sample. */
static int add_animation(rs_glb *glb, const trajectory *t, int vehicle_node, int *moved)
{
    float *times = malloc((size_t)t->count * sizeof *times);
    float *translation = malloc((size_t)t->count * 3 * sizeof *translation);
    float *rotation = malloc((size_t)t->count * 4 * sizeof *rotation);
    int status = -1;
    if (times && translation && rotation) {
        *moved = animation_times(t, times);
        double previous[4] = {1, 0, 0, 0};
        for (int i = 0; i < t->count; i++) {
            const double *q = t->orientation[i];
            double dot = 0.0;
            for (int k = 0; k < 4; k++) dot += q[k] * previous[k];
            double sign = i > 0 && dot < 0.0 ? -1.0 : 1.0;   /* no turn the long way round */
            for (int k = 0; k < 4; k++) previous[k] = sign * q[k];
            for (int a = 0; a < 3; a++) translation[3 * i + a] = (float)t->position[i][a];
            rotation[4 * i + 0] = (float)previous[1];   /* glTF: x, y, z, w */
            rotation[4 * i + 1] = (float)previous[2];
            rotation[4 * i + 2] = (float)previous[3];
            rotation[4 * i + 3] = (float)previous[0];
        }
        int input = rs_glb_add_floats(glb, times, t->count, 1, 0, true);
        int out_translation = rs_glb_add_floats(glb, translation, t->count, 3, 0, false);
        int out_rotation = rs_glb_add_floats(glb, rotation, t->count, 4, 0, false);
        cJSON *animations = rs_glb_array(glb, "animations"), *animation = cJSON_CreateObject();
        if (input >= 0 && out_translation >= 0 && out_rotation >= 0 && animations && animation) {
            cJSON_AddStringToObject(animation, "name", "rollover");
            cJSON *samplers = cJSON_AddArrayToObject(animation, "samplers");
            cJSON *channels = cJSON_AddArrayToObject(animation, "channels");
            const int outputs[2] = {out_translation, out_rotation};
            static const char *const paths[2] = {"translation", "rotation"};
            for (int k = 0; k < 2; k++) {
                cJSON *sampler = cJSON_CreateObject(), *channel = cJSON_CreateObject();
                cJSON_AddNumberToObject(sampler, "input", input);
                cJSON_AddNumberToObject(sampler, "output", outputs[k]);
                cJSON_AddStringToObject(sampler, "interpolation", "LINEAR");
                cJSON_AddItemToArray(samplers, sampler);
                cJSON_AddNumberToObject(channel, "sampler", k);
                cJSON *target = cJSON_AddObjectToObject(channel, "target");
                cJSON_AddNumberToObject(target, "node", vehicle_node);
                cJSON_AddStringToObject(target, "path", paths[k]);
                cJSON_AddItemToArray(channels, channel);
            }
            cJSON_AddItemToArray(animations, animation);
            animation = NULL;
            status = 0;
        }
        cJSON_Delete(animation);
    }
    free(times);
    free(translation);
    free(rotation);
    if (status != 0) glb->failed = true;
    return status;
}

static int build_gltf(rs_glb *glb, const trajectory *t, const scene *s, const char *title,
                      int *moved, char *err, size_t errlen)
{
    materials m;
    for (int i = 0; i < RS_PART_KIND_COUNT + 2; i++) m.index[i] = -1;
    const rs_vehicle *v = &s->vehicle;
    double at[RS_VEHICLE_MAX_PARTS][3];
    for (int i = 0; i < v->part_count; i++) {   /* meshes 0 .. parts-1: the parts */
        rs_mesh mesh = {0};
        int status = part_mesh(&v->parts[i], &mesh, at[i]);
        if (status == 0)
            status = rs_glb_add_mesh(glb, v->parts[i].name, &mesh,
                                     material(glb, &m, v->parts[i].kind));
        rs_mesh_free(&mesh);
        if (status < 0)
            return rs_error(err, errlen, "part '%s': no mesh for its shape", v->parts[i].name);
    }

    /* The ground where the trajectory runs, with room for the vehicle around it. */
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (int i = 0; i < t->count; i++)
        for (int a = 0; a < 2; a++) {
            lo[a] = fmin(lo[a], t->position[i][a]);
            hi[a] = fmax(hi[a], t->position[i][a]);
        }
    double centre[3] = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.0};
    double half = 0.5 * fmax(hi[0] - lo[0], hi[1] - lo[1]) + v->bound_radius + 3.0;
    int ground_mesh = -1;
    for (int i = 0; i < s->ground.piece_count || (i == 0 && ground_mesh < 0); i++) {
        rs_ground_piece flat = {.shape = RS_GROUND_PLANE, .normal = {0, 0, 1}};
        const rs_ground_piece *piece = i < s->ground.piece_count ? &s->ground.pieces[i] : &flat;
        rs_mesh mesh = {0};
        int kind = piece->shape == RS_GROUND_PLANE ? MATERIAL_GROUND : MATERIAL_GROUND_PIECE;
        int status = ground_piece_mesh(piece, centre, half, &mesh);
        if (status == 0) {
            int mat = material(glb, &m, kind);
            if (ground_mesh < 0) status = ground_mesh = rs_glb_add_mesh(glb, "ground", &mesh, mat);
            else status = rs_glb_add_primitive(glb, ground_mesh, &mesh, mat);
        }
        rs_mesh_free(&mesh);
        if (status < 0) return rs_error(err, errlen, "ground piece '%s': no mesh", piece->name);
    }

    /* Nodes: 0 the root (Z up to Y up), 1 the ground, 2 the vehicle, 3.. its parts. */
    const double h = sqrt(0.5), z_up_to_y_up[4] = {-h, 0.0, 0.0, h};   /* -90 deg about x */
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "name", "rollsim world (Z up; rotated to glTF Y up)");
    cJSON_AddItemToObject(root, "rotation", number_array(z_up_to_y_up, 4));
    cJSON_AddItemToObject(root, "children", cJSON_CreateIntArray((const int[]){1, 2}, 2));
    cJSON *extras = cJSON_AddObjectToObject(root, "extras");
    cJSON_AddStringToObject(extras, "frame",
                            "children are in rollsim's world frame: x along the travel, y "
                            "left, z up, metres; this node's rotation (-90 deg about x) makes z "
                            "glTF's up");
    add_node(glb, root);
    cJSON *ground = cJSON_CreateObject();
    cJSON_AddStringToObject(ground, "name", "ground");
    cJSON_AddNumberToObject(ground, "mesh", ground_mesh);
    add_node(glb, ground);
    cJSON *vehicle = cJSON_CreateObject();
    const double *q0 = t->orientation[0];
    const double start[4] = {q0[1], q0[2], q0[3], q0[0]};
    cJSON_AddStringToObject(vehicle, "name", v->name);
    cJSON_AddItemToObject(vehicle, "translation", number_array(t->position[0], 3));
    cJSON_AddItemToObject(vehicle, "rotation", number_array(start, 4));
    cJSON *children = cJSON_AddArrayToObject(vehicle, "children");
    for (int i = 0; i < v->part_count; i++)
        cJSON_AddItemToArray(children, cJSON_CreateNumber(3 + i));
    int vehicle_node = add_node(glb, vehicle);
    for (int i = 0; i < v->part_count; i++) {
        cJSON *part = cJSON_CreateObject();
        cJSON_AddStringToObject(part, "name", v->parts[i].name);
        cJSON_AddNumberToObject(part, "mesh", i);
        if (at[i][0] != 0.0 || at[i][1] != 0.0 || at[i][2] != 0.0)
            cJSON_AddItemToObject(part, "translation", number_array(at[i], 3));
        cJSON *part_extras = cJSON_AddObjectToObject(part, "extras");
        cJSON_AddStringToObject(part_extras, "kind", rs_part_kind_name(v->parts[i].kind));
        add_node(glb, part);
    }
    cJSON *scenes = rs_glb_array(glb, "scenes"), *scene_entry = cJSON_CreateObject();
    cJSON_AddStringToObject(scene_entry, "name", title);
    cJSON_AddItemToObject(scene_entry, "nodes", cJSON_CreateIntArray((const int[]){0}, 1));
    cJSON_AddItemToArray(scenes, scene_entry);
    cJSON_AddNumberToObject(glb->json, "scene", 0);
    if (add_animation(glb, t, vehicle_node, moved) != 0 || glb->failed)
        return rs_error(err, errlen, "out of memory building the glTF");
    return 0;
}

static bool ends_with(const char *text, const char *end)
{
    size_t n = strlen(text), m = strlen(end);
    return n >= m && strcasecmp(text + n - m, end) == 0;
}

/* FILE.gltf: JSON with the buffer embedded; FILE.glb (or anything else check_out_name allows):
 * the binary. */
static bool gltf_is_json(const char *path) { return ends_with(path, ".gltf"); }

static int write_gltf(const char *path, const trajectory *t, const scene *s, const char *title,
                      int *moved, char *err, size_t errlen)
{
    rs_glb glb;
    int status = rs_glb_init(&glb, "rollsim " ROLLSIM_VERSION " export");
    if (status != 0) status = rs_error(err, errlen, "out of memory building the glTF");
    if (status == 0) {
        cJSON *extras = cJSON_AddObjectToObject(cJSON_GetObjectItem(glb.json, "asset"), "extras");
        cJSON_AddStringToObject(extras, "scenario", title);
        cJSON_AddStringToObject(extras, "vehicle_source", s->source);
        status = build_gltf(&glb, t, s, title, moved, err, errlen);
    }
    if (status == 0)
        status = gltf_is_json(path) ? rs_gltf_write(&glb, path, err, errlen)
                                    : rs_glb_write(&glb, path, err, errlen);
    rs_glb_free(&glb);
    return status;
}

/* ---- csv-anim ------------------------------------------------------------------------------ */

/* a plus the whole turns that bring it nearest to previous. */
static double unwrap(double a, double previous)
{
    return a + 2.0 * M_PI * round((previous - a) / (2.0 * M_PI));
}

static int write_csv_anim(const char *path, const trajectory *t, rs_unit_system units, char *err,
                          size_t errlen)
{
    rs_atomic_file file;
    if (rs_atomic_open(&file, path, err, errlen) != 0) return -1;
    FILE *f = file.stream;
    bool feet = units == RS_UNITS_US;
    /* The names the same in any unit system, the units in the row under them (csv_cells.h);
     * the rotation order is fixed and stated in the help. */
    const char *length = feet ? "ft" : "m";
    const rs_csv_heading headings[] = {{"Time", "s"},     {"X", length},     {"Y", length},
                                       {"Z", length},     {"Roll", "deg"},   {"Pitch", "deg"},
                                       {"Yaw", "deg"}};
    rs_csv_write_headings(f, headings, sizeof headings / sizeof headings[0]);
    double roll = 0.0, yaw = 0.0;
    for (int i = 0; i < t->count; i++) {
        double R[9];
        rs_quat_to_matrix(t->orientation[i], R);
        double r = atan2(R[7], R[8]), y = atan2(R[3], R[0]);
        double pitch = asin(fmax(-1.0, fmin(1.0, -R[6])));
        roll = i == 0 ? r : unwrap(r, roll);
        yaw = i == 0 ? y : unwrap(y, yaw);
        const double *p = t->position[i];
        double scale = feet ? 1.0 / FOOT : 1.0;
        fprintf(f, "%.6f,%.6f,%.6f,%.6f,%.4f,%.4f,%.4f\n", t->time[i], p[0] * scale, p[1] * scale,
                p[2] * scale, roll * DEG, pitch * DEG, yaw * DEG);
    }
    return rs_atomic_commit(&file, err, errlen);
}

/* ---- the command ----------------------------------------------------------------------------- */

typedef enum export_format { FORMAT_GLTF = 0, FORMAT_CSV_ANIM } export_format;

static int check_usage(const rs_option_set *set, export_format *format, rs_unit_system *units,
                       FILE *err)
{
    if (set->positional_count != 1) {
        fprintf(err, "rollsim export: give one directory, the DIR of 'rollsim run SCENARIO --out "
                "DIR'; see 'rollsim help export'\n");
        return -1;
    }
    *format = FORMAT_GLTF;
    if (rs_option_is_set(set, "format")) {
        const char *name = rs_option(set, "format")->text;
        if (strcmp(name, "gltf") == 0 || strcmp(name, "glb") == 0) *format = FORMAT_GLTF;
        else if (strcmp(name, "csv-anim") == 0) *format = FORMAT_CSV_ANIM;
        else {
            fprintf(err, "rollsim export: --format: unknown format '%s'; expected gltf or "
                    "csv-anim\n", name);
            return -1;
        }
    }
    if (rs_read_unit_system(set, units, err) != 0) return -1;
    const char *file = rs_option_is_set(set, "out") ? rs_option(set, "out")->text : NULL;
    if (*format == FORMAT_GLTF && file && !ends_with(file, ".glb") && !ends_with(file, ".gltf")) {
        fprintf(err, "rollsim export: --out %s: a glTF file is named FILE.glb (binary) or "
                     "FILE.gltf (JSON, its buffer embedded as base64)\n", file);
        return -1;
    }
    if (*format == FORMAT_GLTF && rs_option_is_set(set, "units")) {
        fprintf(err, "rollsim export: --units is for csv-anim; glTF is always in metres\n");
        return -1;
    }
    if (rs_option_is_set(set, "vehicle") &&
        (rs_option_is_set(set, "scenario") || rs_option_is_set(set, "set"))) {
        fprintf(err, "rollsim export: --vehicle takes the vehicle file alone: give either it or "
                "--scenario (with --set)\n");
        return -1;
    }
    return 0;
}

/* A warning when the vehicle is not the one summary.json names (another file, other --set). */
static void check_vehicle_name(const cJSON *summary, const scene *s, const char *dir, FILE *err)
{
    const cJSON *name = cJSON_GetObjectItemCaseSensitive(summary, "vehicle");
    if (cJSON_IsString(name) && strcmp(name->valuestring, s->vehicle.name) != 0)
        fprintf(err, "rollsim export: warning: %s/summary.json ran vehicle '%s', %s has '%s'\n",
                dir, name->valuestring, s->source, s->vehicle.name);
}

/* The glTF of the run in dir into file: its vehicle and ground from the options or summary.json.
 * out: the "wrote" lines (NULL: silent). An exit status; errors printed to err. */
static int export_gltf(const char *dir, const rs_option_set *set, const trajectory *t,
                       const char *file, FILE *out, FILE *err)
{
    cJSON *summary = read_summary(dir);
    scene *s = calloc(1, sizeof *s);
    char message[8600];
    int status = RS_EXIT_OK;
    if (!s) {
        fprintf(err, "rollsim export: out of memory\n");
        status = RS_EXIT_FAILURE;
    } else if (load_scene(dir, set, summary, s, err) != 0) {
        status = RS_EXIT_FAILURE;
    } else {
        check_vehicle_name(summary, s, dir, err);
        char run_title[RS_RUN_TITLE_MAX];
        const char *title = rs_summary_title(summary, run_title, sizeof run_title);
        if (!title) title = s->vehicle.name;
        int moved = 0;
        double span = t->time[t->count - 1] - t->time[0];
        if (write_gltf(file, t, s, title, &moved, message, sizeof message) != 0) {
            fprintf(err, "rollsim export: %s\n", message);
            status = RS_EXIT_FAILURE;
        } else if (out) {
            fprintf(out, "wrote %s: glTF 2.0 %s, %d parts and the ground, animation of %d "
                    "samples over %.3f s\n", file,
                    gltf_is_json(file) ? "JSON (buffer embedded, base64)" : "binary", s->vehicle.part_count, t->count, span);
            if (moved > 0)
                fprintf(out, "  %d repeated sample time%s moved up by one float step (glTF "
                        "animation times increase strictly)\n", moved, moved == 1 ? "" : "s");
        }
    }
    free(s);
    cJSON_Delete(summary);
    return status;
}

int rs_export_run_gltf(const char *dir, const char *file, FILE *err)
{
    rs_option_value values[EXPORT_OPTION_COUNT];
    rs_option_set set = {"export", export_options, EXPORT_OPTION_COUNT, values, {0}, 0};
    if (rs_parse_options(&set, 0, NULL, err) != 0) return RS_EXIT_USAGE;
    char path[4200], message[8600];
    snprintf(path, sizeof path, "%s/trajectory.csv", dir);
    trajectory t;
    if (read_trajectory(path, &t, message, sizeof message) != 0) {
        fprintf(err, "rollsim export: %s\n", message);
        return RS_EXIT_FAILURE;
    }
    int status = export_gltf(dir, &set, &t, file, NULL, err);
    trajectory_free(&t);
    return status;
}

int rs_cmd_export(int argc, char **argv, FILE *out, FILE *err)
{
    rs_option_value values[EXPORT_OPTION_COUNT];
    rs_option_set set = {"export", export_options, EXPORT_OPTION_COUNT, values, {0}, 0};
    export_format format;
    rs_unit_system units;
    if (rs_parse_options(&set, argc, argv, err) != 0) return RS_EXIT_USAGE;
    if (check_usage(&set, &format, &units, err) != 0) return RS_EXIT_USAGE;
    const char *dir = set.positional[0];
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        bool exists = stat(dir, &st) == 0;
        fprintf(err, "rollsim export: %s: %s; give the DIR of 'rollsim run SCENARIO --out DIR'\n",
                dir, exists ? "not a directory" : strerror(errno));
        return RS_EXIT_FAILURE;
    }
    char path[4200], message[8600];
    snprintf(path, sizeof path, "%s/trajectory.csv", dir);
    trajectory t;
    if (read_trajectory(path, &t, message, sizeof message) != 0) {
        fprintf(err, "rollsim export: %s\n", message);
        return RS_EXIT_FAILURE;
    }
    if (t.from_euler)
        fprintf(err, "rollsim export: warning: %s has no qw, qx, qy, qz columns (an older "
                "rollsim): the orientation is composed from roll_deg, pitch_deg, yaw_deg, and "
                "roll_deg is the accumulated roll, exact only while pitch is small\n", path);
    const char *file = rs_option_is_set(&set, "out") ? rs_option(&set, "out")->text : NULL;
    char default_file[4200];
    snprintf(default_file, sizeof default_file, "%s/%s", dir,
             format == FORMAT_GLTF ? "rollover.glb" : "animation.csv");
    /* Written into the run directory, the animation is the run's: locked while written, and in
     * its manifest, so that the next run there removes it. */
    rs_run_dir run_dir;
    bool into_run_dir = !file;
    if (!file) file = default_file;
    if (into_run_dir && rs_run_dir_open(&run_dir, dir, "export", err) != 0) {
        trajectory_free(&t);
        return RS_EXIT_FAILURE;
    }
    double span = t.time[t.count - 1] - t.time[0];

    int status = RS_EXIT_OK;
    if (format == FORMAT_CSV_ANIM) {
        if (write_csv_anim(file, &t, units, message, sizeof message) != 0) status = RS_EXIT_FAILURE;
        else
            fprintf(out, "wrote %s: %d samples over %.3f s (Time in s, X, Y, Z in %s, Roll, Pitch, "
                    "Yaw in deg: intrinsic z-y-x, Blender's 'XYZ')\n", file, t.count, span,
                    units == RS_UNITS_US ? "ft" : "m");
    } else {
        status = export_gltf(dir, &set, &t, file, out, err);
        message[0] = '\0';
    }
    if (status != RS_EXIT_OK && message[0]) fprintf(err, "rollsim export: %s\n", message);
    if (into_run_dir) {
        if (status == RS_EXIT_OK) rs_run_dir_wrote(&run_dir, file);
        if (rs_run_dir_close(&run_dir, false, "export", err) != 0) status = RS_EXIT_FAILURE;
    }
    trajectory_free(&t);
    return status;
}
