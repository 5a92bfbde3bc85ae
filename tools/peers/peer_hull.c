/* The faces of a convex hull from its vertices, by brute force: a plane through three vertices
 * is a face when no vertex lies outside it. A hull has at most 64 vertices and this runs once per
 * model, so O(n^4) is a few million multiply-adds, done before any timing. */
#include "tools/peers/peer_hull.h"

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "sim/base/vec3.h"

/* Points within this fraction of the hull's size of a plane lie on it. */
#define COPLANAR_FRACTION 1e-9

typedef struct hull_frame {
    const double (*vertices)[3];
    int count;
    double tolerance;   /* m */
    double centroid[3];
} hull_frame;

static double hull_size(const rs_part *part)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int i = 0; i < part->vertex_count; i++)
        for (int k = 0; k < 3; k++) {
            lo[k] = fmin(lo[k], part->vertices[i][k]);
            hi[k] = fmax(hi[k], part->vertices[i][k]);
        }
    double span[3];
    rs_sub(hi, lo, span);
    return rs_norm(span);
}

/* The plane through vertices a, b, c, its normal pointing away from the centroid; false when
 * they are (nearly) on one line. */
static bool plane_through(const hull_frame *f, int a, int b, int c, double plane[4])
{
    double ab[3], ac[3], n[3];
    rs_sub(f->vertices[b], f->vertices[a], ab);
    rs_sub(f->vertices[c], f->vertices[a], ac);
    rs_cross(ab, ac, n);
    if (rs_norm(n) <= f->tolerance * f->tolerance || rs_normalize(n) != 0) return false;
    double d = rs_dot(n, f->vertices[a]);
    if (rs_dot(n, f->centroid) > d) {
        for (int k = 0; k < 3; k++) n[k] = -n[k];
        d = -d;
    }
    memcpy(plane, n, sizeof n);
    plane[3] = d;
    return true;
}

static bool no_vertex_outside(const hull_frame *f, const double plane[4])
{
    for (int i = 0; i < f->count; i++)
        if (rs_dot(plane, f->vertices[i]) - plane[3] > f->tolerance) return false;
    return true;
}

/* Whether plane (about the origin) is one of the faces found (stored about the centre). */
static bool same_plane(const hull_frame *f, const double *planes, unsigned count,
                       const double plane[4])
{
    double d = plane[3] - rs_dot(plane, f->centroid);
    for (unsigned i = 0; i < count; i++) {
        const double *p = planes + 4 * i;
        if (rs_dot(p, plane) > 1.0 - 1e-12 && fabs(p[3] - d) <= f->tolerance) return true;
    }
    return false;
}

/* The vertices on a face, counter-clockwise about its outward normal: sorted by their angle
 * about the face's centre in the face's plane. Returns how many. */
static int face_polygon(const hull_frame *f, const double plane[4], unsigned *indices)
{
    int n = 0;
    double centre[3] = {0, 0, 0};
    for (int i = 0; i < f->count; i++) {
        if (fabs(rs_dot(plane, f->vertices[i]) - plane[3]) > f->tolerance) continue;
        indices[n++] = (unsigned)i;
        rs_scale_add(centre, 1.0, f->vertices[i], centre);
    }
    for (int k = 0; k < 3; k++) centre[k] /= n;
    double u[3], v[3];
    rs_sub(f->vertices[indices[0]], centre, u);
    rs_normalize(u);
    rs_cross(plane, u, v);   /* (u, v, normal) right-handed: angles grow counter-clockwise */
    double angle[RS_HULL_MAX_VERTICES];
    for (int i = 0; i < n; i++) {
        double r[3];
        rs_sub(f->vertices[indices[i]], centre, r);
        angle[i] = atan2(rs_dot(r, v), rs_dot(r, u));
    }
    for (int i = 1; i < n; i++)   /* insertion sort: a face has a handful of vertices */
        for (int j = i; j > 0 && angle[j - 1] > angle[j]; j--) {
            double a = angle[j];
            angle[j] = angle[j - 1];
            angle[j - 1] = a;
            unsigned t = indices[j];
            indices[j] = indices[j - 1];
            indices[j - 1] = t;
        }
    return n;
}

static int add_face(const hull_frame *f, const double plane[4], rs_peer_hull *hull, char *err,
                    size_t errlen)
{
    if (hull->face_count >= RS_PEER_HULL_MAX_FACES) {
        snprintf(err, errlen, "more than %d faces", RS_PEER_HULL_MAX_FACES);
        return -1;
    }
    unsigned indices[RS_HULL_MAX_VERTICES];
    int n = face_polygon(f, plane, indices);
    double *stored = hull->planes + 4 * hull->face_count++;
    memcpy(stored, plane, 4 * sizeof plane[0]);
    stored[3] = plane[3] - rs_dot(plane, f->centroid);   /* about the centre */
    hull->polygons[hull->polygon_entries++] = (unsigned)n;
    for (int i = 0; i < n; i++) hull->polygons[hull->polygon_entries++] = indices[i];
    return 0;
}

int rs_peer_hull_faces(const rs_part *part, rs_peer_hull *hull, char *err, size_t errlen)
{
    memset(hull, 0, sizeof *hull);
    hull_frame f = {part->vertices, part->vertex_count, COPLANAR_FRACTION * hull_size(part),
                    {0, 0, 0}};
    for (int i = 0; i < f.count; i++) rs_scale_add(f.centroid, 1.0 / f.count, f.vertices[i],
                                                   f.centroid);
    memcpy(hull->centre, f.centroid, sizeof hull->centre);
    for (int i = 0; i < f.count; i++)
        for (int k = 0; k < 3; k++) hull->points[3 * i + k] = f.vertices[i][k] - f.centroid[k];
    hull->point_count = (unsigned)f.count;
    char why[96] = "";
    for (int a = 0; a < f.count; a++)
        for (int b = a + 1; b < f.count; b++)
            for (int c = b + 1; c < f.count; c++) {
                double plane[4];
                if (!plane_through(&f, a, b, c, plane) || !no_vertex_outside(&f, plane) ||
                    same_plane(&f, hull->planes, hull->face_count, plane))
                    continue;
                if (add_face(&f, plane, hull, why, sizeof why) != 0) {
                    snprintf(err, errlen, "hull part '%s': %s", part->name, why);
                    return -1;
                }
            }
    if (hull->face_count < 4) {
        snprintf(err, errlen, "hull part '%s': its vertices span no volume", part->name);
        return -1;
    }
    return 0;
}
