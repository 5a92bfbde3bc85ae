/* A small glTF 2.0 binary (.glb) writer for rollsim export: the JSON document (cJSON), one
 * binary buffer of little-endian data in 4-byte aligned buffer views, and triangle meshes with
 * flat or smooth normals built from convex shapes. */
#ifndef ROLLSIM_TOOLS_GLTF_H
#define ROLLSIM_TOOLS_GLTF_H

#include <cjson/cJSON.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* glTF constants (glTF 2.0 specification, section 5). */
enum {
    RS_GLTF_FLOAT = 5126,
    RS_GLTF_UNSIGNED_SHORT = 5123,
    RS_GLTF_UNSIGNED_INT = 5125,
    RS_GLTF_ARRAY_BUFFER = 34962,
    RS_GLTF_ELEMENT_ARRAY_BUFFER = 34963,
    RS_GLTF_TRIANGLES = 4
};
#define RS_GLTF_HULL_MAX 64             /* points of a convex hull, segments of a cylinder */
#define RS_GLB_MAGIC 0x46546C67u        /* "glTF" */
#define RS_GLB_CHUNK_JSON 0x4E4F534Au   /* "JSON" */
#define RS_GLB_CHUNK_BIN 0x004E4942u    /* "BIN\0" */

typedef struct rs_glb {
    cJSON *json;                         /* the document; arrays below belong to it */
    cJSON *accessors, *buffer_views;
    unsigned char *bin;                  /* the BIN chunk's data, little-endian */
    size_t bin_size, bin_capacity;
    bool failed;                         /* out of memory somewhere: rs_glb_write refuses */
} rs_glb;

/* An empty document with asset {version 2.0, generator}; 0, or -1 out of memory. */
int rs_glb_init(rs_glb *glb, const char *generator);
void rs_glb_free(rs_glb *glb);

/* The named top-level array of the document ("meshes", "nodes", ...), created when absent. */
cJSON *rs_glb_array(rs_glb *glb, const char *name);

/* An accessor of `count` elements of `components` floats each (1 SCALAR, 3 VEC3, 4 VEC4) in a
 * buffer view of its own; with_bounds adds min and max (required for POSITION and animation
 * inputs). target 0 for none (animation data). Returns the accessor index, or -1. */
int rs_glb_add_floats(rs_glb *glb, const float *data, int count, int components, int target,
                      bool with_bounds);
/* An index accessor (UNSIGNED_SHORT when every index fits, else UNSIGNED_INT). */
int rs_glb_add_indices(rs_glb *glb, const uint32_t *indices, int count);

/* Writes the .glb: 12-byte header, JSON chunk padded with spaces, BIN chunk padded with zeros,
 * both to 4 bytes. 0, or -1 with err naming the file. */
int rs_glb_write(rs_glb *glb, const char *path, char *err, size_t errlen);
/* Writes the same document as a .gltf: JSON text, the buffer embedded in it as a base64 data
 * URI ("data:application/octet-stream;base64,..."). 0, or -1 with err naming the file. */
int rs_gltf_write(rs_glb *glb, const char *path, char *err, size_t errlen);

/* A triangle mesh under construction: positions and normals per vertex, indices in threes,
 * counter-clockwise seen from outside (glTF's front face). */
typedef struct rs_mesh {
    float *positions, *normals;          /* 3 per vertex */
    int vertex_count, vertex_capacity;
    uint32_t *indices;
    int index_count, index_capacity;
    bool failed;
} rs_mesh;

void rs_mesh_free(rs_mesh *mesh);

/* A flat convex polygon (points in order around it, either way round) facing `outward`. */
void rs_mesh_add_polygon(rs_mesh *mesh, const double (*points)[3], int count,
                         const double outward[3]);
/* The convex hull of the points as flat faces (brute force over point triples: for the at most
 * RS_HULL_MAX_VERTICES points of a part). Points inside the hull or on its edges add nothing.
 * 0, or -1 if the points span no volume. */
int rs_mesh_add_convex_hull(rs_mesh *mesh, const double (*points)[3], int count);
/* A box of half extents h about the origin, axis-aligned. */
void rs_mesh_add_box(rs_mesh *mesh, const double half[3]);
/* A cylinder about the origin with its axis along y: smooth side, flat caps. segments % 4 == 0
 * keeps the extremes of x and z on vertices. */
void rs_mesh_add_cylinder_y(rs_mesh *mesh, double radius, double half_width, int segments);

/* The mesh as one primitive {POSITION, NORMAL, indices, material} appended to a new mesh named
 * `name` (material < 0: none). Returns the mesh index, or -1. */
int rs_glb_add_mesh(rs_glb *glb, const char *name, const rs_mesh *mesh, int material);
/* Appends the mesh as another primitive of mesh `mesh_index`; 0 or -1. */
int rs_glb_add_primitive(rs_glb *glb, int mesh_index, const rs_mesh *mesh, int material);

#endif
