/* A hull part's faces, as ODE's dCreateConvex wants them: the outward face planes (a, b, c, d
 * with a x + b y + c z = d, (a, b, c) unit), the points, and per face its vertex count followed
 * by its vertex indices, counter-clockwise seen from outside. In the frame of the hull's centre
 * (the mean of its vertices, in the vehicle frame), which ODE wants inside the hull: the geom is
 * offset on the body by `centre`. */
#ifndef ROLLSIM_TOOLS_PEERS_PEER_HULL_H
#define ROLLSIM_TOOLS_PEERS_PEER_HULL_H

#include <stddef.h>

#include "vehicle/vehicle.h"

/* A closed convex polyhedron with at most this many faces and face-vertex entries. */
#define RS_PEER_HULL_MAX_FACES 128
#define RS_PEER_HULL_MAX_POLYGON_ENTRIES (RS_PEER_HULL_MAX_FACES * (RS_HULL_MAX_VERTICES + 1))

typedef struct rs_peer_hull {
    double centre[3];              /* vehicle frame, m */
    unsigned face_count;
    double planes[4 * RS_PEER_HULL_MAX_FACES];
    unsigned point_count;
    double points[3 * RS_HULL_MAX_VERTICES];
    unsigned polygon_entries;
    unsigned polygons[RS_PEER_HULL_MAX_POLYGON_ENTRIES];
} rs_peer_hull;

/* The faces of a hull part's vertices (which rs_vehicle_validate found convex). 0, or -1 with
 * err when the vertices span no volume or have more faces than fit. */
int rs_peer_hull_faces(const rs_part *part, rs_peer_hull *hull, char *err, size_t errlen);

#endif
