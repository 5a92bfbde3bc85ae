/* The glTF 2.0 binary writer and convex mesh builder of tools/gltf.h. */
#include "tools/gltf.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim/base/error.h"
#include "tools/atomic_file.h"

/* ---- the document and its binary buffer -------------------------------------------------- */

int rs_glb_init(rs_glb *glb, const char *generator)
{
    memset(glb, 0, sizeof *glb);
    glb->json = cJSON_CreateObject();
    if (!glb->json) return -1;
    cJSON *asset = cJSON_AddObjectToObject(glb->json, "asset");
    if (!asset) return -1;
    cJSON_AddStringToObject(asset, "version", "2.0");
    cJSON_AddStringToObject(asset, "generator", generator);
    glb->accessors = rs_glb_array(glb, "accessors");
    glb->buffer_views = rs_glb_array(glb, "bufferViews");
    return glb->accessors && glb->buffer_views ? 0 : -1;
}

void rs_glb_free(rs_glb *glb)
{
    cJSON_Delete(glb->json);
    free(glb->bin);
    memset(glb, 0, sizeof *glb);
}

cJSON *rs_glb_array(rs_glb *glb, const char *name)
{
    cJSON *array = cJSON_GetObjectItemCaseSensitive(glb->json, name);
    if (!array) array = cJSON_AddArrayToObject(glb->json, name);
    if (!array) glb->failed = true;
    return array;
}

static int reserve_bin(rs_glb *glb, size_t more)
{
    if (glb->bin_size + more <= glb->bin_capacity) return 0;
    size_t capacity = glb->bin_capacity ? glb->bin_capacity : 65536;
    while (capacity < glb->bin_size + more) capacity *= 2;
    unsigned char *grown = realloc(glb->bin, capacity);
    if (!grown) {
        glb->failed = true;
        return -1;
    }
    glb->bin = grown;
    glb->bin_capacity = capacity;
    return 0;
}

static void put_u32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)(v & 0xFFu);
    p[1] = (unsigned char)((v >> 8) & 0xFFu);
    p[2] = (unsigned char)((v >> 16) & 0xFFu);
    p[3] = (unsigned char)((v >> 24) & 0xFFu);
}

static uint32_t float_bits(float f)
{
    uint32_t bits;
    memcpy(&bits, &f, sizeof bits);
    return bits;
}

/* Pads the buffer to 4 bytes and opens a buffer view of `size` bytes there; its offset, or -1. */
static long begin_view(rs_glb *glb, size_t size)
{
    size_t pad = (4 - glb->bin_size % 4) % 4;
    if (reserve_bin(glb, pad + size) != 0) return -1;
    memset(glb->bin + glb->bin_size, 0, pad);
    glb->bin_size += pad;
    return (long)glb->bin_size;
}

static int add_view(rs_glb *glb, size_t offset, size_t size, int target)
{
    cJSON *view = cJSON_CreateObject();
    if (!view || !cJSON_AddItemToArray(glb->buffer_views, view)) {
        cJSON_Delete(view);
        glb->failed = true;
        return -1;
    }
    cJSON_AddNumberToObject(view, "buffer", 0);
    cJSON_AddNumberToObject(view, "byteOffset", (double)offset);
    cJSON_AddNumberToObject(view, "byteLength", (double)size);
    if (target) cJSON_AddNumberToObject(view, "target", target);
    return cJSON_GetArraySize(glb->buffer_views) - 1;
}

static const char *element_type(int components)
{
    switch (components) {
    case 1: return "SCALAR";
    case 2: return "VEC2";
    case 3: return "VEC3";
    case 4: return "VEC4";
    default: return NULL;
    }
}

static int add_accessor(rs_glb *glb, int view, int component_type, int count, int components)
{
    cJSON *accessor = cJSON_CreateObject();
    if (!accessor || !cJSON_AddItemToArray(glb->accessors, accessor)) {
        cJSON_Delete(accessor);
        glb->failed = true;
        return -1;
    }
    cJSON_AddNumberToObject(accessor, "bufferView", view);
    cJSON_AddNumberToObject(accessor, "componentType", component_type);
    cJSON_AddNumberToObject(accessor, "count", count);
    cJSON_AddStringToObject(accessor, "type", element_type(components));
    return cJSON_GetArraySize(glb->accessors) - 1;
}

int rs_glb_add_floats(rs_glb *glb, const float *data, int count, int components, int target,
                      bool with_bounds)
{
    if (count <= 0 || !element_type(components)) return -1;
    size_t size = (size_t)count * (size_t)components * 4;
    long offset = begin_view(glb, size);
    if (offset < 0) return -1;
    for (size_t i = 0; i < (size_t)count * (size_t)components; i++)
        put_u32(glb->bin + glb->bin_size + 4 * i, float_bits(data[i]));
    glb->bin_size += size;
    int view = add_view(glb, (size_t)offset, size, target);
    if (view < 0) return -1;
    int index = add_accessor(glb, view, RS_GLTF_FLOAT, count, components);
    if (index < 0 || !with_bounds) return index;
    double lo[4], hi[4];
    for (int c = 0; c < components; c++) lo[c] = hi[c] = data[c];
    for (int i = 1; i < count; i++)
        for (int c = 0; c < components; c++) {
            double v = data[(size_t)i * (size_t)components + (size_t)c];
            lo[c] = fmin(lo[c], v);
            hi[c] = fmax(hi[c], v);
        }
    cJSON *accessor = cJSON_GetArrayItem(glb->accessors, index);
    cJSON *min = cJSON_CreateDoubleArray(lo, components);
    cJSON *max = cJSON_CreateDoubleArray(hi, components);
    if (!min || !max) glb->failed = true;
    cJSON_AddItemToObject(accessor, "min", min);
    cJSON_AddItemToObject(accessor, "max", max);
    return index;
}

int rs_glb_add_indices(rs_glb *glb, const uint32_t *indices, int count)
{
    if (count <= 0) return -1;
    uint32_t largest = 0;
    for (int i = 0; i < count; i++)
        if (indices[i] > largest) largest = indices[i];
    bool shorts = largest < 65535u;   /* 65535 is the restart value: not an index */
    size_t width = shorts ? 2 : 4, size = (size_t)count * width;
    long offset = begin_view(glb, size);
    if (offset < 0) return -1;
    unsigned char *p = glb->bin + glb->bin_size;
    for (int i = 0; i < count; i++) {
        if (shorts) {
            p[2 * i] = (unsigned char)(indices[i] & 0xFFu);
            p[2 * i + 1] = (unsigned char)((indices[i] >> 8) & 0xFFu);
        } else {
            put_u32(p + 4 * i, indices[i]);
        }
    }
    glb->bin_size += size;
    int view = add_view(glb, (size_t)offset, size, RS_GLTF_ELEMENT_ARRAY_BUFFER);
    if (view < 0) return -1;
    return add_accessor(glb, view, shorts ? RS_GLTF_UNSIGNED_SHORT : RS_GLTF_UNSIGNED_INT, count,
                        1);
}

int rs_glb_write(rs_glb *glb, const char *path, char *err, size_t errlen)
{
    size_t bin_padded = (glb->bin_size + 3) / 4 * 4;
    cJSON *buffers = rs_glb_array(glb, "buffers");
    if (buffers && cJSON_GetArraySize(buffers) == 0 && glb->bin_size > 0) {
        cJSON *buffer = cJSON_CreateObject();
        cJSON_AddNumberToObject(buffer, "byteLength", (double)glb->bin_size);
        cJSON_AddItemToArray(buffers, buffer);
    }
    if (glb->failed) return rs_error(err, errlen, "%s: out of memory building the glTF", path);
    char *text = cJSON_PrintUnformatted(glb->json);
    if (!text) return rs_error(err, errlen, "%s: out of memory building the glTF", path);
    size_t json_size = strlen(text), json_padded = (json_size + 3) / 4 * 4;
    size_t total = 12 + 8 + json_padded + (glb->bin_size > 0 ? 8 + bin_padded : 0);
    if (total > UINT32_MAX) {
        free(text);
        return rs_error(err, errlen, "%s: %zu bytes is too large for a .glb", path, total);
    }
    rs_atomic_file file;
    if (rs_atomic_open(&file, path, err, errlen) != 0) {
        free(text);
        return -1;
    }
    FILE *f = file.stream;
    unsigned char header[20];
    put_u32(header, RS_GLB_MAGIC);
    put_u32(header + 4, 2);
    put_u32(header + 8, (uint32_t)total);
    put_u32(header + 12, (uint32_t)json_padded);
    put_u32(header + 16, RS_GLB_CHUNK_JSON);
    fwrite(header, 1, sizeof header, f);
    fwrite(text, 1, json_size, f);
    for (size_t i = json_size; i < json_padded; i++) fputc(' ', f);
    free(text);
    if (glb->bin_size > 0) {
        put_u32(header, (uint32_t)bin_padded);
        put_u32(header + 4, RS_GLB_CHUNK_BIN);
        fwrite(header, 1, 8, f);
        fwrite(glb->bin, 1, glb->bin_size, f);
        for (size_t i = glb->bin_size; i < bin_padded; i++) fputc(0, f);
    }
    return rs_atomic_commit(&file, err, errlen);
}

/* Bytes as base64 (RFC 4648) after prefix, NUL-terminated; NULL out of memory. */
static char *base64_with_prefix(const char *prefix, const unsigned char *bytes, size_t size)
{
    static const char digits[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    size_t prefix_length = strlen(prefix);
    char *text = malloc(prefix_length + 4 * ((size + 2) / 3) + 1);
    if (!text) return NULL;
    memcpy(text, prefix, prefix_length);
    char *o = text + prefix_length;
    for (size_t i = 0; i < size; i += 3) {
        uint32_t word = (uint32_t)bytes[i] << 16;
        if (i + 1 < size) word |= (uint32_t)bytes[i + 1] << 8;
        if (i + 2 < size) word |= bytes[i + 2];
        *o++ = digits[(word >> 18) & 63];
        *o++ = digits[(word >> 12) & 63];
        *o++ = i + 1 < size ? digits[(word >> 6) & 63] : '=';
        *o++ = i + 2 < size ? digits[word & 63] : '=';
    }
    *o = '\0';
    return text;
}

int rs_gltf_write(rs_glb *glb, const char *path, char *err, size_t errlen)
{
    cJSON *buffers = rs_glb_array(glb, "buffers");
    if (glb->failed || !buffers) return rs_error(err, errlen, "%s: out of memory building the glTF", path);
    if (glb->bin_size > 0) {
        char *uri = base64_with_prefix("data:application/octet-stream;base64,", glb->bin,
                                       glb->bin_size);
        cJSON *buffer = cJSON_CreateObject();
        if (!uri || !buffer) {
            free(uri);
            cJSON_Delete(buffer);
            return rs_error(err, errlen, "%s: out of memory building the glTF", path);
        }
        cJSON_AddNumberToObject(buffer, "byteLength", (double)glb->bin_size);
        cJSON_AddStringToObject(buffer, "uri", uri);
        free(uri);
        while (cJSON_GetArraySize(buffers) > 0) cJSON_DeleteItemFromArray(buffers, 0);
        cJSON_AddItemToArray(buffers, buffer);
    }
    char *text = cJSON_Print(glb->json);
    if (!text) return rs_error(err, errlen, "%s: out of memory building the glTF", path);
    rs_atomic_file file;
    if (rs_atomic_open(&file, path, err, errlen) != 0) {
        free(text);
        return -1;
    }
    fputs(text, file.stream);
    fputc('\n', file.stream);
    free(text);
    return rs_atomic_commit(&file, err, errlen);
}

/* ---- meshes ------------------------------------------------------------------------------- */

static void sub3(const double a[3], const double b[3], double out[3])
{
    for (int i = 0; i < 3; i++) out[i] = a[i] - b[i];
}

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

static double norm3(const double a[3]) { return sqrt(dot3(a, a)); }

void rs_mesh_free(rs_mesh *mesh)
{
    free(mesh->positions);
    free(mesh->normals);
    free(mesh->indices);
    memset(mesh, 0, sizeof *mesh);
}

static int add_vertex(rs_mesh *mesh, const double p[3], const double n[3])
{
    if (mesh->failed) return -1;
    if (mesh->vertex_count == mesh->vertex_capacity) {
        int capacity = mesh->vertex_capacity ? 2 * mesh->vertex_capacity : 64;
        float *positions = realloc(mesh->positions, (size_t)capacity * 3 * sizeof *positions);
        if (positions) mesh->positions = positions;
        float *normals = realloc(mesh->normals, (size_t)capacity * 3 * sizeof *normals);
        if (normals) mesh->normals = normals;
        if (!positions || !normals) {
            mesh->failed = true;
            return -1;
        }
        mesh->vertex_capacity = capacity;
    }
    double length = norm3(n);
    for (int i = 0; i < 3; i++) {
        mesh->positions[3 * mesh->vertex_count + i] = (float)p[i];
        mesh->normals[3 * mesh->vertex_count + i] = (float)(n[i] / length);
    }
    return mesh->vertex_count++;
}

/* The triangle (a, b, c) of existing vertices, turned to face `outward`. */
static void add_triangle(rs_mesh *mesh, int a, int b, int c, const double outward[3])
{
    if (mesh->failed || a < 0 || b < 0 || c < 0) return;
    if (mesh->index_count + 3 > mesh->index_capacity) {
        int capacity = mesh->index_capacity ? 2 * mesh->index_capacity : 192;
        uint32_t *grown = realloc(mesh->indices, (size_t)capacity * sizeof *grown);
        if (!grown) {
            mesh->failed = true;
            return;
        }
        mesh->indices = grown;
        mesh->index_capacity = capacity;
    }
    double pa[3], pb[3], pc[3], ab[3], ac[3], n[3];
    for (int i = 0; i < 3; i++) {
        pa[i] = mesh->positions[3 * a + i];
        pb[i] = mesh->positions[3 * b + i];
        pc[i] = mesh->positions[3 * c + i];
    }
    sub3(pb, pa, ab);
    sub3(pc, pa, ac);
    cross3(ab, ac, n);
    bool flip = dot3(n, outward) < 0.0;
    mesh->indices[mesh->index_count++] = (uint32_t)a;
    mesh->indices[mesh->index_count++] = (uint32_t)(flip ? c : b);
    mesh->indices[mesh->index_count++] = (uint32_t)(flip ? b : c);
}

void rs_mesh_add_polygon(rs_mesh *mesh, const double (*points)[3], int count,
                         const double outward[3])
{
    if (count < 3) return;
    int first = -1;
    for (int i = 0; i < count; i++) {
        int v = add_vertex(mesh, points[i], outward);
        if (i == 0) first = v;
    }
    if (first < 0) return;
    for (int i = 1; i + 1 < count; i++)
        add_triangle(mesh, first, first + i, first + i + 1, outward);
}

typedef struct hull_face {
    double normal[3], offset;
} hull_face;

/* The points on one face, in order around its outward normal, without points inside its edges. */
static int face_ring(const double (*p)[3], int n, const hull_face *face, double tol,
                     double (*ring)[3])
{
    double e1[3] = {0, 0, 0}, e2[3], centre[3] = {0, 0, 0}, angle[RS_GLTF_HULL_MAX];
    int least = fabs(face->normal[0]) <= fabs(face->normal[1]) &&
                        fabs(face->normal[0]) <= fabs(face->normal[2])
                    ? 0
                : fabs(face->normal[1]) <= fabs(face->normal[2]) ? 1
                                                                 : 2;
    e1[least] = 1.0;
    cross3(face->normal, e1, e2);
    double length = norm3(e2);
    for (int i = 0; i < 3; i++) e2[i] /= length;
    cross3(e2, face->normal, e1);   /* e1, e2, normal: right-handed */
    int m = 0;
    for (int i = 0; i < n; i++) {
        if (fabs(dot3(face->normal, p[i]) - face->offset) > tol) continue;
        bool repeat = false;
        for (int j = 0; j < m && !repeat; j++) {
            double d[3];
            sub3(p[i], ring[j], d);
            repeat = norm3(d) <= tol;
        }
        if (repeat) continue;
        memcpy(ring[m++], p[i], sizeof ring[0]);
    }
    for (int j = 0; j < m; j++)
        for (int i = 0; i < 3; i++) centre[i] += ring[j][i] / m;
    for (int j = 0; j < m; j++) {
        double d[3];
        sub3(ring[j], centre, d);
        angle[j] = atan2(dot3(d, e2), dot3(d, e1));
    }
    for (int i = 1; i < m; i++)   /* insertion sort by angle: counter-clockwise about normal */
        for (int j = i; j > 0 && angle[j] < angle[j - 1]; j--) {
            double a = angle[j], q[3];
            angle[j] = angle[j - 1];
            angle[j - 1] = a;
            memcpy(q, ring[j], sizeof q);
            memcpy(ring[j], ring[j - 1], sizeof q);
            memcpy(ring[j - 1], q, sizeof q);
        }
    for (bool removed = true; removed && m > 3;) {   /* drop points inside an edge */
        removed = false;
        for (int j = 0; j < m && m > 3; j++) {
            const double *a = ring[(j + m - 1) % m], *b = ring[j], *c = ring[(j + 1) % m];
            double ab[3], bc[3], x[3];
            sub3(b, a, ab);
            sub3(c, b, bc);
            cross3(ab, bc, x);
            if (dot3(x, face->normal) <= tol * fmax(norm3(ab), norm3(bc))) {
                memmove(ring[j], ring[j + 1], (size_t)(m - j - 1) * sizeof ring[0]);
                m--;
                removed = true;
            }
        }
    }
    return m;
}

int rs_mesh_add_convex_hull(rs_mesh *mesh, const double (*p)[3], int n)
{
    if (n < 4 || n > RS_GLTF_HULL_MAX) return -1;
    double lo[3], hi[3];
    memcpy(lo, p[0], sizeof lo);
    memcpy(hi, p[0], sizeof hi);
    for (int i = 1; i < n; i++)
        for (int a = 0; a < 3; a++) {
            lo[a] = fmin(lo[a], p[i][a]);
            hi[a] = fmax(hi[a], p[i][a]);
        }
    double diagonal[3];
    sub3(hi, lo, diagonal);
    double scale = norm3(diagonal), tol = 1e-6 * scale;
    if (scale <= 0.0) return -1;
    hull_face faces[2 * RS_GLTF_HULL_MAX];
    int face_count = 0;
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++)
            for (int k = j + 1; k < n; k++) {
                double e1[3], e2[3], normal[3];
                sub3(p[j], p[i], e1);
                sub3(p[k], p[i], e2);
                cross3(e1, e2, normal);
                double length = norm3(normal);
                if (length <= 1e-10 * scale * scale) continue;   /* (nearly) collinear */
                for (int a = 0; a < 3; a++) normal[a] /= length;
                double offset = dot3(normal, p[i]), below = 0.0, above = 0.0;
                for (int m = 0; m < n; m++) {
                    double s = dot3(normal, p[m]) - offset;
                    below = fmin(below, s);
                    above = fmax(above, s);
                }
                if (above > tol && below < -tol) continue;   /* points on both sides */
                if (above > tol) {   /* every point below the flipped plane: outward */
                    for (int a = 0; a < 3; a++) normal[a] = -normal[a];
                    offset = -offset;
                }
                bool known = false;
                for (int f = 0; f < face_count && !known; f++)
                    known = dot3(faces[f].normal, normal) > 1.0 - 1e-9 &&
                            fabs(faces[f].offset - offset) <= tol;
                if (known || face_count == 2 * RS_GLTF_HULL_MAX) continue;
                memcpy(faces[face_count].normal, normal, sizeof normal);
                faces[face_count++].offset = offset;
            }
    if (face_count < 4) return -1;
    for (int f = 0; f < face_count; f++) {
        double ring[RS_GLTF_HULL_MAX][3];
        int m = face_ring(p, n, &faces[f], tol, ring);
        rs_mesh_add_polygon(mesh, (const double (*)[3])ring, m, faces[f].normal);
    }
    return 0;
}

void rs_mesh_add_box(rs_mesh *mesh, const double half[3])
{
    double corners[8][3];
    for (int i = 0; i < 8; i++) {
        corners[i][0] = (i & 1) ? half[0] : -half[0];
        corners[i][1] = (i & 2) ? half[1] : -half[1];
        corners[i][2] = (i & 4) ? half[2] : -half[2];
    }
    rs_mesh_add_convex_hull(mesh, (const double (*)[3])corners, 8);
}

void rs_mesh_add_cylinder_y(rs_mesh *mesh, double radius, double half_width, int segments)
{
    if (segments < 3 || segments > RS_GLTF_HULL_MAX) return;
    double ring[2][RS_GLTF_HULL_MAX][3];
    int first = mesh->vertex_count;
    for (int k = 0; k < segments; k++) {
        double angle = 2.0 * M_PI * k / segments, c = cos(angle), s = sin(angle);
        if (segments % 4 == 0 && k % (segments / 4) == 0) {
            c = round(c);   /* the quarter points exactly on the axes */
            s = round(s);
        }
        const double normal[3] = {c, 0.0, s};
        for (int side = 0; side < 2; side++) {
            double *p = ring[side][k];
            p[0] = radius * c;
            p[1] = side ? half_width : -half_width;
            p[2] = radius * s;
            add_vertex(mesh, p, normal);   /* vertex first + 2k + side */
        }
    }
    for (int k = 0; k < segments; k++) {
        int next = (k + 1) % segments;
        int b0 = first + 2 * k, t0 = b0 + 1, b1 = first + 2 * next, t1 = b1 + 1;
        double angle = 2.0 * M_PI * (k + 0.5) / segments;
        const double outward[3] = {cos(angle), 0.0, sin(angle)};
        add_triangle(mesh, b0, b1, t1, outward);
        add_triangle(mesh, b0, t1, t0, outward);
    }
    const double up[3] = {0, 1, 0}, down[3] = {0, -1, 0};
    rs_mesh_add_polygon(mesh, (const double (*)[3])ring[1], segments, up);
    rs_mesh_add_polygon(mesh, (const double (*)[3])ring[0], segments, down);
}

static cJSON *primitive_json(rs_glb *glb, const rs_mesh *mesh, int material)
{
    if (mesh->failed || mesh->vertex_count == 0 || mesh->index_count == 0) {
        glb->failed = true;
        return NULL;
    }
    int position = rs_glb_add_floats(glb, mesh->positions, mesh->vertex_count, 3,
                                     RS_GLTF_ARRAY_BUFFER, true);
    int normal = rs_glb_add_floats(glb, mesh->normals, mesh->vertex_count, 3,
                                   RS_GLTF_ARRAY_BUFFER, false);
    int indices = rs_glb_add_indices(glb, mesh->indices, mesh->index_count);
    cJSON *primitive = cJSON_CreateObject();
    if (position < 0 || normal < 0 || indices < 0 || !primitive) {
        cJSON_Delete(primitive);
        glb->failed = true;
        return NULL;
    }
    cJSON *attributes = cJSON_AddObjectToObject(primitive, "attributes");
    cJSON_AddNumberToObject(attributes, "POSITION", position);
    cJSON_AddNumberToObject(attributes, "NORMAL", normal);
    cJSON_AddNumberToObject(primitive, "indices", indices);
    if (material >= 0) cJSON_AddNumberToObject(primitive, "material", material);
    cJSON_AddNumberToObject(primitive, "mode", RS_GLTF_TRIANGLES);
    return primitive;
}

int rs_glb_add_mesh(rs_glb *glb, const char *name, const rs_mesh *mesh, int material)
{
    cJSON *meshes = rs_glb_array(glb, "meshes");
    cJSON *primitive = primitive_json(glb, mesh, material);
    cJSON *entry = cJSON_CreateObject();
    if (!meshes || !primitive || !entry) {
        cJSON_Delete(primitive);
        cJSON_Delete(entry);
        glb->failed = true;
        return -1;
    }
    cJSON_AddStringToObject(entry, "name", name);
    cJSON *primitives = cJSON_AddArrayToObject(entry, "primitives");
    cJSON_AddItemToArray(primitives, primitive);
    cJSON_AddItemToArray(meshes, entry);
    return cJSON_GetArraySize(meshes) - 1;
}

int rs_glb_add_primitive(rs_glb *glb, int mesh_index, const rs_mesh *mesh, int material)
{
    cJSON *entry = cJSON_GetArrayItem(rs_glb_array(glb, "meshes"), mesh_index);
    cJSON *primitives = cJSON_GetObjectItemCaseSensitive(entry, "primitives");
    if (!primitives) {
        glb->failed = true;
        return -1;
    }
    cJSON *primitive = primitive_json(glb, mesh, material);
    if (!primitive) return -1;
    cJSON_AddItemToArray(primitives, primitive);
    return 0;
}
