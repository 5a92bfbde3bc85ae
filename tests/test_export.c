/* Tests for rollsim export: the glTF 2.0 binary read back byte by byte (container, chunks,
 * accessors against their buffer views, the animation against the trajectory, the meshes against
 * the vehicle's parts) and the csv-anim file against trajectory.csv. One run of the default
 * scenario (`rollsim run --out DIR`, in-process) feeds every test. */
#include "tests/test_helpers.h"
#include "tests/read_file.h"
#include "tests/cli_run.h"
#include "tests/temp_dir.h"

#include <cjson/cJSON.h>
#include <dirent.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sim/scenario.h"
#include "tools/plot_internal.h"
#include "tools/run_output.h"

#define RUN_SCENARIO ROLLSIM_CONFIGS "/scenarios/j2114-ford-suv.yaml"
#define RUN_VEHICLE ROLLSIM_CONFIGS "/vehicles/ford-explorer-1998.yaml"

/* ---- the command line in-process --------------------------------------------------------- */

static void assert_succeeded(const cli_run *run)
{
    if (run->status != RS_EXIT_OK) fail_msg("exit status %d, stderr: %s", run->status, run->err);
}

/* Fails unless the run exited with `status` and said every needle on stderr. */
static void expect_failure(cli_run *run, int status, const char *const *needles)
{
    if (run->status != status)
        fail_msg("exit status %d, expected %d; stderr: %s", run->status, status, run->err);
    for (const char *const *n = needles; *n; n++) assert_contains(run->err, *n);
    free_run(run);
}


static char *read_text(const char *path)
{
    size_t size;
    return (char *)read_file(path, &size);
}

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

/* Removes the directory and everything in it. */
static void remove_tree(const char *path)
{
    DIR *dir = opendir(path);
    if (!dir) return;
    struct dirent *entry;
    while ((entry = readdir(dir))) {
        if (strcmp(entry->d_name, ".") == 0 || strcmp(entry->d_name, "..") == 0) continue;
        char child[512];
        snprintf(child, sizeof child, "%s/%s", path, entry->d_name);
        struct stat st;
        if (lstat(child, &st) == 0 && S_ISDIR(st.st_mode)) remove_tree(child);
        else unlink(child);
    }
    closedir(dir);
    rmdir(path);
}

/* ---- the run every test reads -------------------------------------------------------------- */

enum { COLUMNS = 11 };   /* t x y z roll pitch yaw qw qx qy qz */

typedef struct fixture {
    temp_dir *dir;
    char path[96];         /* the run's DIR */
    int rows;              /* trajectory samples */
    double (*row)[COLUMNS];
    rs_vehicle vehicle;
    double total_roll_deg;
} fixture;

static fixture the;

static const char *in_dir(const char *name)
{
    static char paths[4][160];
    static int next;
    char *path = paths[next++ % 4];
    snprintf(path, sizeof paths[0], "%s/%s", the.path, name);
    return path;
}

/* trajectory.csv's columns by name, into the.row (SI: the units row says s, m, deg). */
static void read_trajectory(void)
{
    char *text = read_text(in_dir("trajectory.csv"));
    static const char *const names[COLUMNS] = {"t", "x", "y", "z", "roll", "pitch",
                                               "yaw", "qw", "qx", "qy", "qz"};
    int index[COLUMNS];
    char *line = text, *end = strchr(line, '\n');
    assert_non_null(end);
    *end = '\0';
    for (int c = 0; c < COLUMNS; c++) {
        index[c] = -1;
        int field = 0;
        for (char *p = line; p; field++) {
            char *comma = strchr(p, ',');
            size_t length = comma ? (size_t)(comma - p) : strlen(p);
            if (length == strlen(names[c]) && strncmp(p, names[c], length) == 0) index[c] = field;
            p = comma ? comma + 1 : NULL;
        }
        if (index[c] < 0) fail_msg("trajectory.csv lacks %s: %s", names[c], line);
    }
    line = end + 1;
    end = strchr(line, '\n');
    assert_non_null(end);
    *end = '\0';
    assert_int_equal(strncmp(line, "s,m,m,m,deg,deg,deg,1,1,1,1,", 28), 0);
    int capacity = 0;
    for (line = end + 1; *line; line = end + 1) {
        end = strchr(line, '\n');
        assert_non_null(end);
        *end = '\0';
        if (the.rows == capacity) {
            capacity = capacity ? 2 * capacity : 4096;
            the.row = realloc(the.row, (size_t)capacity * sizeof *the.row);
            assert_non_null(the.row);
        }
        double values[64];
        int n = 0;
        for (char *p = line; p && n < 64; n++) {
            values[n] = strtod(p, NULL);
            char *comma = strchr(p, ',');
            p = comma ? comma + 1 : NULL;
        }
        for (int c = 0; c < COLUMNS; c++) the.row[the.rows][c] = values[index[c]];
        the.rows++;
    }
    free(text);
}

static int run_once(void **state)
{
    (void)state;
    void *dir;
    if (make_temp_dir(&dir) != 0) return -1;
    the.dir = dir;
    snprintf(the.path, sizeof the.path, "%s/run", the.dir->path);
    cli_run run = run_cli((const char *const[]){"run", RUN_SCENARIO, "--out", the.path, "--json",
                                                NULL});
    if (run.status != RS_EXIT_OK) {
        fprintf(stderr, "rollsim run failed: %s\n", run.err);
        free_run(&run);
        return -1;
    }
    cJSON *summary = cJSON_Parse(run.out);
    the.total_roll_deg = cJSON_GetObjectItem(summary, "total_roll_deg")->valuedouble;
    cJSON_Delete(summary);
    free_run(&run);
    read_trajectory();
    rs_scenario *scenario = malloc(sizeof *scenario);
    char message[1024];
    if (!scenario ||
        rs_scenario_load(RUN_SCENARIO, NULL, 0, scenario, message, sizeof message) != 0) {
        free(scenario);
        return -1;
    }
    the.vehicle = scenario->vehicle;
    free(scenario);
    return 0;
}

static int remove_run(void **state)
{
    (void)state;
    remove_tree(the.path);
    free(the.row);
    void *dir = the.dir;
    return remove_temp_dir(&dir);
}

/* ---- reading a .glb ------------------------------------------------------------------------ */

static uint32_t u32le(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static float f32le(const unsigned char *p)
{
    uint32_t bits = u32le(p);
    float f;
    memcpy(&f, &bits, sizeof f);
    return f;
}

typedef struct glb {
    unsigned char *bytes;
    size_t size;
    cJSON *json;
    const unsigned char *bin;
    uint32_t bin_length;
} glb;

static const cJSON *item(const cJSON *object, const char *key)
{
    const cJSON *found = cJSON_GetObjectItemCaseSensitive(object, key);
    if (!found) fail_msg("glTF: '%s' is missing", key);
    return found;
}

static int number(const cJSON *object, const char *key)
{
    const cJSON *found = item(object, key);
    assert_true(cJSON_IsNumber(found));
    return found->valueint;
}

static int optional_number(const cJSON *object, const char *key, int fallback)
{
    const cJSON *found = cJSON_GetObjectItemCaseSensitive(object, key);
    return cJSON_IsNumber(found) ? found->valueint : fallback;
}

static int components_of(const char *type)
{
    static const char *const types[] = {"SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4"};
    static const int counts[] = {1, 2, 3, 4, 4, 9, 16};
    for (int i = 0; i < 7; i++)
        if (strcmp(type, types[i]) == 0) return counts[i];
    fail_msg("accessor type %s", type);
    return 0;
}

static int component_size(int component_type)
{
    switch (component_type) {
    case 5120: case 5121: return 1;
    case 5122: case 5123: return 2;
    case 5125: case 5126: return 4;
    default: fail_msg("componentType %d", component_type);
    }
    return 0;
}

/* Reads and checks the container: magic, version, length, the two chunks and their padding,
 * the JSON, the buffer and every buffer view and accessor inside it. */
static glb load_glb(const char *path)
{
    glb g = {0};
    g.bytes = read_file(path, &g.size);
    const unsigned char *b = g.bytes;
    assert_true(g.size >= 12 + 8 + 8);
    assert_memory_equal(b, "glTF", 4);
    assert_int_equal(u32le(b), 0x46546C67u);
    assert_int_equal(u32le(b + 4), 2);
    assert_int_equal(u32le(b + 8), g.size);
    uint32_t json_length = u32le(b + 12);
    assert_int_equal(u32le(b + 16), 0x4E4F534Au);
    assert_int_equal(json_length % 4, 0);
    assert_true(20 + (size_t)json_length + 8 <= g.size);
    const unsigned char *bin_header = b + 20 + json_length;
    g.bin_length = u32le(bin_header);
    assert_int_equal(u32le(bin_header + 4), 0x004E4942u);
    assert_int_equal(g.bin_length % 4, 0);
    assert_int_equal(12 + 8 + (size_t)json_length + 8 + g.bin_length, g.size);
    g.bin = bin_header + 8;

    char *json_text = malloc(json_length + 1);
    assert_non_null(json_text);
    memcpy(json_text, b + 20, json_length);
    json_text[json_length] = '\0';
    g.json = cJSON_Parse(json_text);
    free(json_text);
    if (!g.json) fail_msg("%s: the JSON chunk does not parse", path);
    assert_string_equal(item(item(g.json, "asset"), "version")->valuestring, "2.0");

    const cJSON *buffers = item(g.json, "buffers");
    assert_int_equal(cJSON_GetArraySize(buffers), 1);
    const cJSON *buffer = cJSON_GetArrayItem(buffers, 0);
    assert_null(cJSON_GetObjectItem(buffer, "uri"));   /* the GLB-stored buffer */
    int buffer_length = number(buffer, "byteLength");
    assert_true(buffer_length <= (int)g.bin_length && buffer_length + 3 >= (int)g.bin_length);

    const cJSON *views = item(g.json, "bufferViews");
    const cJSON *view;
    cJSON_ArrayForEach(view, views) {
        assert_int_equal(number(view, "buffer"), 0);
        int offset = optional_number(view, "byteOffset", 0), length = number(view, "byteLength");
        assert_true(offset >= 0 && length > 0 && offset + length <= buffer_length);
    }
    const cJSON *accessor;
    cJSON_ArrayForEach(accessor, item(g.json, "accessors")) {
        const cJSON *v = cJSON_GetArrayItem(views, number(accessor, "bufferView"));
        assert_non_null(v);
        int size = component_size(number(accessor, "componentType"));
        int element = size * components_of(item(accessor, "type")->valuestring);
        int offset = optional_number(accessor, "byteOffset", 0), count = number(accessor, "count");
        assert_true(count > 0);
        if (offset + count * element > number(v, "byteLength"))
            fail_msg("accessor of %d x %d bytes at %d overruns its view of %d bytes", count,
                     element, offset, number(v, "byteLength"));
        assert_int_equal((optional_number(v, "byteOffset", 0) + offset) % size, 0);
    }
    return g;
}

static void free_glb(glb *g)
{
    cJSON_Delete(g->json);
    free(g->bytes);
}

static const cJSON *accessor_at(const glb *g, int index)
{
    const cJSON *accessor = cJSON_GetArrayItem(item(g->json, "accessors"), index);
    assert_non_null(accessor);
    return accessor;
}

/* The bytes of an accessor's first element. */
static const unsigned char *accessor_data(const glb *g, int index)
{
    const cJSON *accessor = accessor_at(g, index);
    const cJSON *view =
        cJSON_GetArrayItem(item(g->json, "bufferViews"), number(accessor, "bufferView"));
    return g->bin + optional_number(view, "byteOffset", 0) +
           optional_number(accessor, "byteOffset", 0);
}

static float float_at(const glb *g, int accessor, int i)
{
    assert_int_equal(number(accessor_at(g, accessor), "componentType"), 5126);
    return f32le(accessor_data(g, accessor) + 4 * i);
}

static uint32_t index_at(const glb *g, int accessor, int i)
{
    const unsigned char *p = accessor_data(g, accessor);
    int type = number(accessor_at(g, accessor), "componentType");
    if (type == 5123) return (uint32_t)p[2 * i] | (uint32_t)p[2 * i + 1] << 8;
    if (type == 5125) return u32le(p + 4 * i);
    fail_msg("index componentType %d", type);
    return 0;
}

static const cJSON *node_at(const glb *g, int index)
{
    const cJSON *node = cJSON_GetArrayItem(item(g->json, "nodes"), index);
    assert_non_null(node);
    return node;
}

static const char *string_of(const cJSON *object, const char *key)
{
    const cJSON *found = item(object, key);
    assert_true(cJSON_IsString(found));
    return found->valuestring;
}

/* The first primitive of mesh `index`. */
static const cJSON *primitive_of(const glb *g, int index)
{
    const cJSON *mesh = cJSON_GetArrayItem(item(g->json, "meshes"), index);
    assert_non_null(mesh);
    const cJSON *primitive = cJSON_GetArrayItem(item(mesh, "primitives"), 0);
    assert_non_null(primitive);
    return primitive;
}

/* The input (times) accessor of the animation's first sampler. */
static int animation_input(const glb *g)
{
    const cJSON *animation = cJSON_GetArrayItem(item(g->json, "animations"), 0);
    assert_non_null(animation);
    return number(cJSON_GetArrayItem(item(animation, "samplers"), 0), "input");
}

/* The vehicle node: the target of the animation's channels. */
static int animated_node(const glb *g)
{
    const cJSON *animation = cJSON_GetArrayItem(item(g->json, "animations"), 0);
    assert_non_null(animation);
    return number(item(cJSON_GetArrayItem(item(animation, "channels"), 0), "target"), "node");
}

/* ---- glTF -------------------------------------------------------------------------------- */

static void test_summary_records_the_scenario_file(void **state)
{
    (void)state;
    char *text = read_text(in_dir("summary.json"));
    cJSON *summary = cJSON_Parse(text);
    free(text);
    const char *file = string_of(summary, "scenario_file");
    char resolved[4096];
    assert_non_null(realpath(RUN_SCENARIO, resolved));
    assert_string_equal(file, resolved);
    cJSON_Delete(summary);
}

static void test_gltf_container_and_accessors(void **state)
{
    (void)state;
    cli_run run = run_cli((const char *const[]){"export", the.path, NULL});
    assert_succeeded(&run);
    assert_contains(run.out, "rollover.glb");
    free_run(&run);
    glb g = load_glb(in_dir("rollover.glb"));

    /* One mesh per part and the ground. */
    assert_int_equal(cJSON_GetArraySize(item(g.json, "meshes")), the.vehicle.part_count + 1);
    const cJSON *mesh;
    cJSON_ArrayForEach(mesh, item(g.json, "meshes")) {
        const cJSON *primitive;
        cJSON_ArrayForEach(primitive, item(mesh, "primitives")) {
            int position_index = number(item(primitive, "attributes"), "POSITION");
            const cJSON *position = accessor_at(&g, position_index);
            assert_true(cJSON_GetArraySize(item(position, "min")) == 3);
            assert_true(cJSON_GetArraySize(item(position, "max")) == 3);
            assert_true(number(primitive, "material") >= 0);
            assert_int_equal(number(accessor_at(&g, number(primitive, "indices")), "count") % 3, 0);
        }
    }

    /* The animation: one input of every sample's time, strictly increasing, with its bounds. */
    const cJSON *animations = item(g.json, "animations");
    assert_int_equal(cJSON_GetArraySize(animations), 1);
    const cJSON *animation = cJSON_GetArrayItem(animations, 0);
    const cJSON *samplers = item(animation, "samplers"), *sampler;
    assert_int_equal(cJSON_GetArraySize(samplers), 2);
    cJSON_ArrayForEach(sampler, samplers) {
        assert_string_equal(string_of(sampler, "interpolation"), "LINEAR");
        int input = number(sampler, "input"), output = number(sampler, "output");
        const cJSON *times = accessor_at(&g, input);
        assert_int_equal(number(times, "count"), the.rows);
        assert_int_equal(number(accessor_at(&g, output), "count"), the.rows);
        assert_close(cJSON_GetArrayItem(item(times, "min"), 0)->valuedouble, the.row[0][0], 1e-6);
        assert_close(cJSON_GetArrayItem(item(times, "max"), 0)->valuedouble,
                     the.row[the.rows - 1][0], 2e-6);
        for (int i = 1; i < the.rows; i++)
            if (!(float_at(&g, input, i) > float_at(&g, input, i - 1)))
                fail_msg("animation time %d does not increase", i);
    }
    int vehicle = animated_node(&g);
    const cJSON *channel;
    bool translation = false, rotation = false;
    cJSON_ArrayForEach(channel, item(animation, "channels")) {
        const cJSON *target = item(channel, "target");
        assert_int_equal(number(target, "node"), vehicle);
        const char *path = string_of(target, "path");
        int output = number(cJSON_GetArrayItem(samplers, number(channel, "sampler")), "output");
        if (strcmp(path, "translation") == 0) {
            translation = true;
            assert_string_equal(string_of(accessor_at(&g, output), "type"), "VEC3");
            for (int i = 0; i < the.rows; i += the.rows / 7)
                for (int a = 0; a < 3; a++)
                    assert_close(float_at(&g, output, 3 * i + a), the.row[i][1 + a], 1e-5);
        } else if (strcmp(path, "rotation") == 0) {
            rotation = true;
            assert_string_equal(string_of(accessor_at(&g, output), "type"), "VEC4");
            for (int i = 0; i < the.rows; i++) {
                double q[4], norm = 0.0, dot = 0.0;
                for (int k = 0; k < 4; k++) {
                    q[k] = float_at(&g, output, 4 * i + k);   /* x, y, z, w */
                    norm += q[k] * q[k];
                }
                assert_close(norm, 1.0, 1e-6);
                /* the trajectory's qw, qx, qy, qz, up to sign */
                dot = q[3] * the.row[i][7] + q[0] * the.row[i][8] + q[1] * the.row[i][9] +
                      q[2] * the.row[i][10];
                assert_close(fabs(dot), 1.0, 1e-6);
            }
        }
    }
    assert_true(translation && rotation);
    free_glb(&g);
}

static void test_gltf_nodes_root_vehicle_parts_ground(void **state)
{
    (void)state;
    cli_run run = run_cli((const char *const[]){"export", the.path, "--format", "gltf", NULL});
    assert_succeeded(&run);
    free_run(&run);
    glb g = load_glb(in_dir("rollover.glb"));
    const cJSON *scene = cJSON_GetArrayItem(item(g.json, "scenes"), number(g.json, "scene"));
    const cJSON *roots = item(scene, "nodes");
    assert_int_equal(cJSON_GetArraySize(roots), 1);
    const cJSON *root = node_at(&g, cJSON_GetArrayItem(roots, 0)->valueint);
    /* Z up to glTF's Y up: -90 deg about x, (x, y, z, w). */
    const cJSON *r = item(root, "rotation");
    const double h = sqrt(0.5), expected[4] = {-h, 0.0, 0.0, h};
    for (int k = 0; k < 4; k++)
        assert_close(cJSON_GetArrayItem(r, k)->valuedouble, expected[k], 1e-12);
    int vehicle = animated_node(&g), ground = -1;
    const cJSON *child;
    bool vehicle_under_root = false;
    cJSON_ArrayForEach(child, item(root, "children")) {
        if (child->valueint == vehicle) vehicle_under_root = true;
        else ground = child->valueint;
    }
    assert_true(vehicle_under_root);
    assert_true(ground >= 0);
    int meshes = cJSON_GetArraySize(item(g.json, "meshes"));
    const cJSON *ground_mesh =
        cJSON_GetArrayItem(item(g.json, "meshes"), number(node_at(&g, ground), "mesh"));
    assert_string_equal(string_of(ground_mesh, "name"), "ground");

    /* The parts: the vehicle node's children, each a mesh of its own, named as the part. */
    const cJSON *parts = item(node_at(&g, vehicle), "children");
    assert_int_equal(cJSON_GetArraySize(parts), the.vehicle.part_count);
    bool used[RS_VEHICLE_MAX_PARTS + 1] = {false};
    int i = 0;
    cJSON_ArrayForEach(child, parts) {
        const cJSON *part = node_at(&g, child->valueint);
        assert_string_equal(string_of(part, "name"), the.vehicle.parts[i].name);
        int mesh = number(part, "mesh");
        assert_true(mesh >= 0 && mesh < meshes && !used[mesh]);
        used[mesh] = true;
        assert_null(cJSON_GetObjectItem(part, "children"));
        i++;
    }

    /* A material per kind of part: parts of one kind share it, other kinds do not. */
    for (int a = 0; a < the.vehicle.part_count; a++)
        for (int b = 0; b < the.vehicle.part_count; b++) {
            int mesh_a = number(node_at(&g, cJSON_GetArrayItem(parts, a)->valueint), "mesh");
            int mesh_b = number(node_at(&g, cJSON_GetArrayItem(parts, b)->valueint), "mesh");
            int material_a = number(primitive_of(&g, mesh_a), "material");
            int material_b = number(primitive_of(&g, mesh_b), "material");
            assert_int_equal(material_a == material_b,
                             the.vehicle.parts[a].kind == the.vehicle.parts[b].kind);
        }
    free_glb(&g);
}

/* Every part's mesh, placed by its node in the vehicle frame, spans exactly the part (its
 * extremes along the axes are the part's support points) and is a closed surface wound
 * counter-clockwise from outside (positive signed volume; a box's is its volume). */
/* Part p's mesh placed by its node: its extremes along the vehicle's axes (every normal a unit
 * vector). Returns its primitive. */
static const cJSON *part_mesh_bounds(const glb *g, int p, double lo[3], double hi[3])
{
    const cJSON *parts = item(node_at(g, animated_node(g)), "children");
    const cJSON *node = node_at(g, cJSON_GetArrayItem(parts, p)->valueint);
    double at[3] = {0, 0, 0};
    const cJSON *translation = cJSON_GetObjectItem(node, "translation");
    for (int a = 0; a < 3 && translation; a++)
        at[a] = cJSON_GetArrayItem(translation, a)->valuedouble;
    const cJSON *primitive = primitive_of(g, number(node, "mesh"));
    int position = number(item(primitive, "attributes"), "POSITION");
    int normal = number(item(primitive, "attributes"), "NORMAL");
    int vertices = number(accessor_at(g, position), "count");
    for (int a = 0; a < 3; a++) {
        lo[a] = INFINITY;
        hi[a] = -INFINITY;
    }
    for (int v = 0; v < vertices; v++) {
        double n2 = 0.0;
        for (int a = 0; a < 3; a++) {
            double x = float_at(g, position, 3 * v + a) + at[a];
            lo[a] = fmin(lo[a], x);
            hi[a] = fmax(hi[a], x);
            double n = float_at(g, normal, 3 * v + a);
            n2 += n * n;
        }
        assert_close(n2, 1.0, 1e-5);
    }
    return primitive;
}

/* The mesh spans exactly the part: its extremes are the part's support points. */
static void expect_mesh_spans_part(const glb *g, int p, const rs_part *part)
{
    double lo[3], hi[3];
    part_mesh_bounds(g, p, lo, hi);
    for (int a = 0; a < 3; a++) {
        double dir[3] = {0, 0, 0}, far[3];
        dir[a] = 1.0;
        rs_part_support(part, dir, far);
        assert_close(hi[a], far[a], 1e-5);
        dir[a] = -1.0;
        rs_part_support(part, dir, far);
        assert_close(lo[a], far[a], 1e-5);
    }
}

static void test_gltf_meshes_are_the_parts(void **state)
{
    (void)state;
    cli_run run = run_cli((const char *const[]){"export", the.path, NULL});
    assert_succeeded(&run);
    free_run(&run);
    glb g = load_glb(in_dir("rollover.glb"));
    for (int p = 0; p < the.vehicle.part_count; p++) {
        const rs_part *part = &the.vehicle.parts[p];
        double lo[3], hi[3];
        const cJSON *primitive = part_mesh_bounds(&g, p, lo, hi);
        int position = number(item(primitive, "attributes"), "POSITION");
        int indices = number(primitive, "indices");
        int vertices = number(accessor_at(&g, position), "count");
        expect_mesh_spans_part(&g, p, part);
        double volume = 0.0;
        int count = number(accessor_at(&g, indices), "count");
        for (int t = 0; t < count; t += 3) {
            double v[3][3];
            for (int k = 0; k < 3; k++) {
                uint32_t index = index_at(&g, indices, t + k);
                assert_true(index < (uint32_t)vertices);
                for (int a = 0; a < 3; a++) v[k][a] = float_at(&g, position, 3 * (int)index + a);
            }
            volume += (v[0][0] * (v[1][1] * v[2][2] - v[1][2] * v[2][1]) -
                       v[0][1] * (v[1][0] * v[2][2] - v[1][2] * v[2][0]) +
                       v[0][2] * (v[1][0] * v[2][1] - v[1][1] * v[2][0])) / 6.0;
        }
        if (!(volume > 0.0)) fail_msg("part %s: signed volume %g", part->name, volume);
        const double *h = part->half_extents, r = part->radius;
        if (part->shape == RS_SHAPE_BOX) assert_close(volume, 8.0 * h[0] * h[1] * h[2], 1e-5);
        if (part->shape == RS_SHAPE_CYLINDER)   /* a 32-gon prism inside the cylinder */
            assert_close(volume, 2.0 * part->half_width * 16.0 * r * r * sin(2.0 * M_PI / 32.0),
                         1e-5);
    }
    free_glb(&g);
}

static void test_gltf_out_file_and_vehicle_file(void **state)
{
    (void)state;
    const char *file = in_dir("other.glb");
    cli_run run = run_cli((const char *const[]){"export", the.path, "--vehicle", RUN_VEHICLE,
                                                "--out", file, NULL});
    assert_succeeded(&run);
    assert_contains(run.out, file);
    assert_string_equal(run.err, "");
    free_run(&run);
    glb g = load_glb(file);
    assert_int_equal(cJSON_GetArraySize(item(g.json, "meshes")), the.vehicle.part_count + 1);
    assert_int_equal(number(accessor_at(&g, animation_input(&g)), "count"), the.rows);
    free_glb(&g);
}

static int base64_value(char c)
{
    const char *digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const char *at = strchr(digits, c);
    return c && at ? (int)(at - digits) : -1;
}

/* --out FILE.gltf: glTF JSON whose buffer is the .glb's BIN chunk, embedded as base64; a name
 * that is neither .glb nor .gltf is refused. */
static void test_gltf_json_with_embedded_buffer(void **state)
{
    (void)state;
    const char *binary = in_dir("same.glb"), *text_file = in_dir("same.gltf");
    cli_run run = run_cli((const char *const[]){"export", the.path, "--out", binary, NULL});
    assert_succeeded(&run);
    free_run(&run);
    run = run_cli((const char *const[]){"export", the.path, "--out", text_file, NULL});
    assert_succeeded(&run);
    assert_contains(run.out, "glTF 2.0 JSON (buffer embedded, base64)");
    free_run(&run);
    glb g = load_glb(binary);
    char *text = read_text(text_file);
    assert_true(text[0] == '{');
    cJSON *json = cJSON_Parse(text);
    free(text);
    assert_non_null(json);
    const cJSON *buffer = cJSON_GetArrayItem(item(json, "buffers"), 0);
    const char *uri = string_of(buffer, "uri");
    const char *prefix = "data:application/octet-stream;base64,";
    assert_true(strncmp(uri, prefix, strlen(prefix)) == 0);
    const char *digits = uri + strlen(prefix);
    size_t length = strlen(digits), decoded = 0;
    assert_int_equal(length % 4, 0);
    assert_int_equal(number(buffer, "byteLength"), (int)g.bin_length);
    for (size_t i = 0; i < length; i += 4) {
        int v[4];
        for (int k = 0; k < 4; k++) v[k] = digits[i + k] == '=' ? 0 : base64_value(digits[i + k]);
        for (int k = 0; k < 4; k++) assert_true(v[k] >= 0);
        unsigned char bytes[3] = {(unsigned char)(v[0] << 2 | v[1] >> 4),
                                  (unsigned char)(v[1] << 4 | v[2] >> 2),
                                  (unsigned char)(v[2] << 6 | v[3])};
        int count = digits[i + 2] == '=' ? 1 : digits[i + 3] == '=' ? 2 : 3;
        for (int k = 0; k < count; k++, decoded++)
            if (g.bin[decoded] != bytes[k]) fail_msg("buffer byte %zu differs", decoded);
    }
    assert_int_equal(decoded, g.bin_length);
    assert_int_equal(cJSON_GetArraySize(item(json, "meshes")),
                     cJSON_GetArraySize(item(g.json, "meshes")));
    cJSON_Delete(json);
    free_glb(&g);
    run = run_cli((const char *const[]){"export", the.path, "--out", in_dir("scene.obj"), NULL});
    expect_failure(&run, RS_EXIT_USAGE,
                   (const char *const[]){"--out", "scene.obj", "FILE.glb", "FILE.gltf", NULL});
}

/* A run with --set records it in summary.json, and export (and plot) rebuild that vehicle: a
 * wider track moves the wheels out in the .glb as in the scenario loaded with the same --set. */
static void test_export_uses_the_runs_overrides(void **state)
{
    (void)state;
    const char *dir = in_dir("wide");
    const char *set = "vehicle.template.track=1.80m";
    cli_run run = run_cli((const char *const[]){"run", RUN_SCENARIO, "--set", set, "--out", dir,
                                                NULL});
    assert_succeeded(&run);
    free_run(&run);
    char path[200];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    char *text = read_text(path);
    cJSON *summary = cJSON_Parse(text);
    free(text);
    const cJSON *overrides = item(summary, "overrides");
    assert_int_equal(cJSON_GetArraySize(overrides), 1);
    assert_string_equal(cJSON_GetArrayItem(overrides, 0)->valuestring, set);
    cJSON_Delete(summary);

    run = run_cli((const char *const[]){"export", dir, NULL});
    assert_succeeded(&run);
    free_run(&run);
    rs_scenario *wide = malloc(sizeof *wide);
    char message[1024];
    assert_non_null(wide);
    assert_int_equal(rs_scenario_load(RUN_SCENARIO, (const char *const[]){set}, 1, wide, message,
                                      sizeof message), 0);
    snprintf(path, sizeof path, "%s/rollover.glb", dir);
    glb g = load_glb(path);
    int wheel = -1;
    for (int p = 0; p < wide->vehicle.part_count; p++) {
        expect_mesh_spans_part(&g, p, &wide->vehicle.parts[p]);
        if (wide->vehicle.parts[p].kind == RS_PART_WHEEL) wheel = p;
    }
    assert_true(wheel >= 0);
    double lo[3], hi[3], left[3], right[3];
    part_mesh_bounds(&g, wheel, lo, hi);
    rs_part_support(&the.vehicle.parts[wheel], (const double[]){0, 1, 0}, left);
    rs_part_support(&the.vehicle.parts[wheel], (const double[]){0, -1, 0}, right);
    /* The wheel's outer face moves out by half the change of track. */
    double shift = fmax(fabs(lo[1]), fabs(hi[1])) - fmax(fabs(left[1]), fabs(right[1]));
    assert_close(shift, 0.5 * (1.80 - 1.483), 1e-4);   /* ford-explorer-1998.yaml: 1.483 m */
    free_glb(&g);
    free(wide);
}

/* ---- csv-anim ------------------------------------------------------------------------------ */

/* The lines of the file (modified in place); how many. */
static int split_lines(char *text, char **lines, int max)
{
    int n = 0;
    for (char *p = text; *p && n < max;) {
        char *end = strchr(p, '\n');
        lines[n++] = p;
        if (!end) break;
        *end = '\0';
        p = end + 1;
    }
    return n;
}

static void parse_row(const char *line, double values[7])
{
    const char *p = line;
    for (int i = 0; i < 7; i++) {
        char *end;
        values[i] = strtod(p, &end);
        assert_true(end != p);
        p = *end == ',' ? end + 1 : end;
    }
}

/* Yaw about z, then pitch about the new y, then roll about the new x: (w, x, y, z). */
static void compose(double roll, double pitch, double yaw, double q[4])
{
    double cr = cos(roll / 2), sr = sin(roll / 2), cp = cos(pitch / 2), sp = sin(pitch / 2);
    double cy = cos(yaw / 2), sy = sin(yaw / 2);
    q[0] = cy * cp * cr + sy * sp * sr;
    q[1] = cy * cp * sr - sy * sp * cr;
    q[2] = cy * sp * cr + sy * cp * sr;
    q[3] = sy * cp * cr - cy * sp * sr;
}

static void check_csv_anim(const char *file, double length_unit, const char *unit_name)
{
    char *text = read_text(file);
    int max = the.rows + 8;
    char **lines = malloc((size_t)max * sizeof *lines);
    assert_non_null(lines);
    int n = split_lines(text, lines, max);
    /* The names, the same in any unit system; the units under them (pandas: skiprows=[1]);
     * then a row per sample. */
    char units[96];
    snprintf(units, sizeof units, "s,%s,%s,%s,deg,deg,deg", unit_name, unit_name, unit_name);
    assert_string_equal(lines[0], "Time,X,Y,Z,Roll,Pitch,Yaw");
    assert_string_equal(lines[1], units);
    assert_int_equal(n - 2, the.rows);

    /* Rows against the trajectory: time and position; pitch and yaw (mod 360) as there; the
     * three angles composed in the stated order give the trajectory's quaternion. */
    const int picks[] = {0, the.rows / 3, the.rows / 2, 2 * the.rows / 3, the.rows - 1};
    for (int k = 0; k < 5; k++) {
        int i = picks[k];
        double v[7], q[4];
        parse_row(lines[2 + i], v);
        const double *row = the.row[i];
        assert_close(v[0], row[0], 1e-9);
        for (int a = 0; a < 3; a++) assert_close(v[1 + a], row[1 + a] / length_unit, 2e-6);
        assert_close(v[5], row[5], 2e-4);
        assert_close(remainder(v[6] - row[6], 360.0), 0.0, 2e-4);
        compose(v[4] * DEGREE, v[5] * DEGREE, v[6] * DEGREE, q);
        double dot = q[0] * row[7] + q[1] * row[8] + q[2] * row[9] + q[3] * row[10];
        assert_close(fabs(dot), 1.0, 1e-8);
    }
    /* Roll is unwrapped: at rest it is the whole roll, not an angle within +-180. */
    double last[7];
    parse_row(lines[n - 1], last);
    assert_true(fabs(the.total_roll_deg) > 180.0);
    assert_close(last[4], the.total_roll_deg, 1.0);
    free(lines);
    free(text);
}

/* "rollsim args" as JSON (the caller deletes it). */
static cJSON *run_json(const char *const *args)
{
    cli_run run = run_cli(args);
    assert_succeeded(&run);
    cJSON *json = cJSON_Parse(run.out);
    assert_non_null(json);
    free_run(&run);
    return json;
}

/* The title a reconstructionist's case file takes from a run of the J2114 scenario ("..., 31 mph")
 * at another speed: the run's own speed in the name's place, the --set in brackets. */
static void expected_title(const char *name, const char *from, const char *to,
                           const char *overrides, char *out, size_t size)
{
    const char *at = strstr(name, from);
    if (!at) fail_msg("the scenario's name '%s' has no '%s'", name, from);
    int n = snprintf(out, size, "%.*s%s%s (%s)", (int)(at - name), name, to, at + strlen(from),
                     overrides);
    assert_true(n > 0 && (size_t)n < size);
}

/* One title for a run with overrides: the scenario's name at the run's speed and the --set in
 * brackets, in the printed report, summary.json's "title" (its "scenario" the name at the run's
 * speed, "scenario_file_name" the file's own), the plot headings, the HTML report and the glTF
 * scene; none says 31 mph. */
static void test_run_title_names_the_overrides(void **state)
{
    (void)state;
    const char *dir = in_dir("faster");
    const char *set = "launch.speed=33.5mph";
    cli_run run = run_cli((const char *const[]){"run", RUN_SCENARIO, "--set", set, "--out", dir,
                                                NULL});
    assert_succeeded(&run);
    rs_scenario *sc = malloc(sizeof *sc);
    char message[1024], expected[RS_RUN_TITLE_MAX];
    assert_non_null(sc);
    assert_int_equal(rs_scenario_load(RUN_SCENARIO, NULL, 0, sc, message, sizeof message), 0);
    expected_title(sc->name, "31 mph", "33.5 mph", set, expected, sizeof expected);
    assert_null(strstr(expected, "31 mph"));
    assert_true(strncmp(run.out, expected, strlen(expected)) == 0);
    assert_int_equal(run.out[strlen(expected)], '\n');
    free_run(&run);

    char path[200];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    char *text = read_text(path);
    cJSON *summary = cJSON_Parse(text);
    free(text);
    char at_speed[RS_RUN_TITLE_MAX];
    expected_title(sc->name, "31 mph", "33.5 mph", "", at_speed, sizeof at_speed);
    at_speed[strlen(at_speed) - 3] = '\0';   /* no overrides: without " ()" */
    assert_string_equal(string_of(summary, "scenario"), at_speed);
    assert_string_equal(string_of(summary, "scenario_file_name"), sc->name);
    assert_string_equal(string_of(summary, "title"), expected);
    /* A summary of an older rollsim, without "title": the same title from its overrides. */
    char title[RS_RUN_TITLE_MAX];
    cJSON_DeleteItemFromObject(summary, "title");
    assert_string_equal(rs_summary_title(summary, title, sizeof title), expected);
    cJSON_Delete(summary);

    rs_plot_run plot;
    assert_int_equal(rs_plot_run_read(dir, &plot, message, sizeof message), 0);
    assert_string_equal(plot.title, expected);
    rs_plot_run_free(&plot);

    run = run_cli((const char *const[]){"export", dir, NULL});
    assert_succeeded(&run);
    free_run(&run);
    snprintf(path, sizeof path, "%s/rollover.glb", dir);
    glb g = load_glb(path);
    const cJSON *scene = cJSON_GetArrayItem(item(g.json, "scenes"), number(g.json, "scene"));
    assert_string_equal(string_of(scene, "name"), expected);
    free_glb(&g);

    char page[220];
    snprintf(page, sizeof page, "%s/report.html", dir);
    run = run_cli((const char *const[]){"report", dir, NULL});
    assert_succeeded(&run);
    free_run(&run);
    text = read_text(page);
    char heading[RS_RUN_TITLE_MAX + 64];
    snprintf(heading, sizeof heading, "<title>rollsim report: %s</title>", expected);
    char *apostrophe = strchr(heading, '\'');   /* "driver's": HTML-escaped in the page */
    if (apostrophe) *apostrophe = '\0';
    assert_contains(text, heading);
    assert_contains(text, "33.5 mph (launch.speed=33.5mph)</title>");
    assert_contains(text, "data-key=\"title\">SAE J2114");
    /* 31 mph only where the page gives the scenario's own name, so labelled. */
    char *own = strstr(text, "31 mph");
    assert_non_null(own);
    assert_null(strstr(own + 1, "31 mph"));
    *own = '\0';
    const char *cell = "<td data-key=\"scenario\">";
    assert_int_equal(strncmp(strrchr(text, '<'), cell, strlen(cell)), 0);
    free(text);

    /* An override that is not the speed leaves the name's speed as it is; a speed in other
     * units is said in the name's. */
    const char *friction = "vehicle.contact.roof.friction=0.2";
    cJSON *json = run_json((const char *const[]){"run", RUN_SCENARIO, "--set", friction,
                                                  "--json", NULL});
    snprintf(expected, sizeof expected, "%s (%s)", sc->name, friction);
    assert_string_equal(string_of(json, "title"), expected);
    cJSON_Delete(json);
    json = run_json((const char *const[]){"run", RUN_SCENARIO, "--set", "launch.speed=15m/s",
                                          "--json", NULL});
    snprintf(title, sizeof title, "%.2f mph", 15.0 / MPH);   /* 33.55 mph */
    expected_title(sc->name, "31 mph", title, "launch.speed=15m/s", expected, sizeof expected);
    assert_string_equal(string_of(json, "title"), expected);
    cJSON_Delete(json);
    free(sc);
}

/* A scenario of an initial state: initial.velocity sets its speed, the horizontal one. */
static void test_run_title_of_an_initial_state_says_its_speed(void **state)
{
    (void)state;
    const char *scenario = ROLLSIM_CONFIGS "/scenarios/curb-trip-sedan.yaml";
    const char *set = "initial.velocity=[0, 30 mph, 0]";
    rs_scenario *sc = malloc(sizeof *sc);
    char message[1024], expected[RS_RUN_TITLE_MAX];
    assert_non_null(sc);
    assert_int_equal(rs_scenario_load(scenario, NULL, 0, sc, message, sizeof message), 0);
    expected_title(sc->name, "25 mph", "30 mph", set, expected, sizeof expected);
    cJSON *json = run_json((const char *const[]){"run", scenario, "--set", set,
                                                  "--set", "settings.max_time=0.5s", "--json",
                                                  NULL});
    char with_time[RS_RUN_TITLE_MAX + 32];
    int n = snprintf(with_time, sizeof with_time, "%.*s, settings.max_time=0.5s)",
                     (int)strlen(expected) - 1, expected);
    assert_true(n > 0 && (size_t)n < sizeof with_time);
    assert_string_equal(string_of(json, "title"), with_time);
    cJSON_Delete(json);
    free(sc);
}

static void test_csv_anim_header_rows_and_values(void **state)
{
    (void)state;
    cli_run run = run_cli((const char *const[]){"export", the.path, "--format", "csv-anim", NULL});
    assert_succeeded(&run);
    assert_contains(run.out, "animation.csv");
    assert_string_equal(run.err, "");
    free_run(&run);
    check_csv_anim(in_dir("animation.csv"), 1.0, "m");
}

static void test_csv_anim_units_us_gives_feet(void **state)
{
    (void)state;
    const char *file = in_dir("animation-us.csv");
    cli_run run = run_cli((const char *const[]){"export", the.path, "--format", "csv-anim",
                                                "--units", "us", "--out", file, NULL});
    assert_succeeded(&run);
    free_run(&run);
    check_csv_anim(file, FOOT, "ft");
}

/* A trajectory.csv of an older rollsim (no qw..qz) in feet, with a repeated time: the Euler
 * angles are used, the glTF times still increase, and both say so. */
static void test_old_trajectory_without_quaternions(void **state)
{
    (void)state;
    const char *dir = in_dir("old");
    assert_int_equal(mkdir(dir, 0777), 0);
    char path[256];
    snprintf(path, sizeof path, "%s/trajectory.csv", dir);
    write_text(path, "t_s,x_ft,y_ft,z_ft,roll_deg,pitch_deg,yaw_deg,impact\n"
                     "0.000000,0.000000,0.000000,4.000000,0.0000,0.0000,0.0000,0\n"
                     "0.001000,1.000000,0.000000,4.000000,-90.0000,0.0000,0.0000,0\n"
                     "0.001000,1.000000,0.000000,4.000000,-90.0000,0.0000,0.0000,1\n"
                     "0.002000,2.000000,0.000000,4.000000,-200.0000,0.0000,10.0000,0\n");
    cli_run run = run_cli((const char *const[]){"export", dir, "--format", "csv-anim", NULL});
    assert_succeeded(&run);
    assert_contains(run.err, "no qw, qx, qy, qz");
    free_run(&run);
    snprintf(path, sizeof path, "%s/animation.csv", dir);
    char *text = read_text(path);
    char *lines[8];
    assert_int_equal(split_lines(text, lines, 8), 6);
    double v[7];
    parse_row(lines[5], v);
    const double expected[7] = {0.002, 2.0 * FOOT, 0.0, 4.0 * FOOT, -200.0, 0.0, 10.0};
    for (int i = 0; i < 7; i++) assert_close(v[i], expected[i], 2e-4);
    free(text);

    run = run_cli((const char *const[]){"export", dir, "--vehicle", RUN_VEHICLE, NULL});
    assert_succeeded(&run);
    assert_contains(run.out, "1 repeated sample time moved");
    free_run(&run);
    snprintf(path, sizeof path, "%s/rollover.glb", dir);
    glb g = load_glb(path);
    int input = animation_input(&g);
    assert_int_equal(number(accessor_at(&g, input), "count"), 4);
    for (int i = 1; i < 4; i++) assert_true(float_at(&g, input, i) > float_at(&g, input, i - 1));
    free_glb(&g);
}

/* ---- bad input ----------------------------------------------------------------------------- */

static void test_export_without_dir_is_a_usage_error(void **state)
{
    (void)state;
    cli_run run = run_cli((const char *const[]){"export", NULL});
    expect_failure(&run, RS_EXIT_USAGE, (const char *const[]){"give one directory", NULL});
}

static void test_export_missing_dir_is_named(void **state)
{
    (void)state;
    const char *dir = in_dir("absent");
    cli_run run = run_cli((const char *const[]){"export", dir, NULL});
    expect_failure(&run, RS_EXIT_FAILURE, (const char *const[]){dir, "No such file", NULL});
}

static void test_export_dir_without_trajectory_is_named(void **state)
{
    (void)state;
    const char *dir = in_dir("empty");
    assert_int_equal(mkdir(dir, 0777), 0);
    cli_run run = run_cli((const char *const[]){"export", dir, NULL});
    expect_failure(&run, RS_EXIT_FAILURE,
                   (const char *const[]){"trajectory.csv", "cannot open", NULL});
}

static void test_export_unknown_format_is_named(void **state)
{
    (void)state;
    cli_run run = run_cli((const char *const[]){"export", the.path, "--format", "obj", NULL});
    expect_failure(&run, RS_EXIT_USAGE,
                   (const char *const[]){"unknown format 'obj'", "gltf", "csv-anim", NULL});
}

static void test_export_gltf_without_a_vehicle_says_what_to_give(void **state)
{
    (void)state;
    const char *dir = in_dir("no-summary");
    assert_int_equal(mkdir(dir, 0777), 0);
    char path[256];
    snprintf(path, sizeof path, "%s/trajectory.csv", dir);
    char *text = read_text(in_dir("trajectory.csv"));
    write_text(path, text);
    free(text);
    cli_run run = run_cli((const char *const[]){"export", dir, NULL});
    expect_failure(&run, RS_EXIT_FAILURE,
                   (const char *const[]){"summary.json", "--scenario", NULL});
}

static void test_export_option_misuse_is_a_usage_error(void **state)
{
    (void)state;
    cli_run run = run_cli((const char *const[]){"export", the.path, "--units", "us", NULL});
    expect_failure(&run, RS_EXIT_USAGE, (const char *const[]){"--units", "metres", NULL});
    run = run_cli((const char *const[]){"export", the.path, "--vehicle", RUN_VEHICLE, "--scenario",
                                        RUN_SCENARIO, NULL});
    expect_failure(&run, RS_EXIT_USAGE, (const char *const[]){"--vehicle", NULL});
    run = run_cli((const char *const[]){"export", the.path, "--format", "csv-anim", "--units",
                                        "cubits", NULL});
    expect_failure(&run, RS_EXIT_USAGE, (const char *const[]){"--units", NULL});
}

static void test_help_export(void **state)
{
    (void)state;
    cli_run run = run_cli((const char *const[]){"help", "export", NULL});
    assert_succeeded(&run);
    assert_contains(run.out, "usage: rollsim export DIR");
    assert_contains(run.out, "--format");
    assert_contains(run.out, "csv-anim");
    assert_contains(run.out, "Y-up");
    free_run(&run);
    run = run_cli((const char *const[]){"help", NULL});
    assert_succeeded(&run);
    assert_contains(run.out, "export");
    free_run(&run);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_summary_records_the_scenario_file),
        cmocka_unit_test(test_gltf_container_and_accessors),
        cmocka_unit_test(test_gltf_nodes_root_vehicle_parts_ground),
        cmocka_unit_test(test_gltf_meshes_are_the_parts),
        cmocka_unit_test(test_gltf_out_file_and_vehicle_file),
        cmocka_unit_test(test_gltf_json_with_embedded_buffer),
        cmocka_unit_test(test_export_uses_the_runs_overrides),
        cmocka_unit_test(test_run_title_names_the_overrides),
        cmocka_unit_test(test_run_title_of_an_initial_state_says_its_speed),
        cmocka_unit_test(test_csv_anim_header_rows_and_values),
        cmocka_unit_test(test_csv_anim_units_us_gives_feet),
        cmocka_unit_test(test_old_trajectory_without_quaternions),
        cmocka_unit_test(test_export_without_dir_is_a_usage_error),
        cmocka_unit_test(test_export_missing_dir_is_named),
        cmocka_unit_test(test_export_dir_without_trajectory_is_named),
        cmocka_unit_test(test_export_unknown_format_is_named),
        cmocka_unit_test(test_export_gltf_without_a_vehicle_says_what_to_give),
        cmocka_unit_test(test_export_option_misuse_is_a_usage_error),
        cmocka_unit_test(test_help_export),
    };
    return cmocka_run_group_tests(tests, run_once, remove_run);
}
