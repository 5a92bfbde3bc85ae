/* What the car is: mass, inertia and a geometry of convex parts, in the vehicle frame
 * (x forward, y left, z up, origin at the centre of gravity). SI units.
 *
 * A vehicle is built once (from YAML, or from a parametric template of the dimensions a
 * reconstructionist has) and never written by a run; many runs on many threads share it. */
#ifndef ROLLSIM_VEHICLE_VEHICLE_H
#define ROLLSIM_VEHICLE_VEHICLE_H

#include <stdbool.h>
#include <stddef.h>

#include "sim/base/config.h"

/* What a part is, which selects its default contact parameters. */
typedef enum rs_part_kind {
    RS_PART_WHEEL = 0,
    RS_PART_BODY,          /* lower body sides, sills, bumpers */
    RS_PART_HOOD,
    RS_PART_TRUNK,         /* rear deck or tailgate */
    RS_PART_GREENHOUSE,    /* pillars and windows, between beltline and roof */
    RS_PART_ROOF,          /* roof panel and rails */
    RS_PART_KIND_COUNT
} rs_part_kind;

const char *rs_part_kind_name(rs_part_kind kind);   /* "wheel", "body", ... */

typedef enum rs_shape_type {
    RS_SHAPE_BOX = 0,      /* centre, half extents along the vehicle axes */
    RS_SHAPE_CYLINDER,     /* centre, radius, half width; axis along vehicle y (a wheel) */
    RS_SHAPE_HULL          /* convex hull of vertices */
} rs_shape_type;

/* How a part meets the ground (scaled by the surface it lands on). */
typedef struct rs_contact_params {
    double restitution;        /* e of a touchdown impact, 0..1 */
    double friction;           /* impulse ratio available to a touchdown impact, >= 0 */
    double duration;           /* impact duration dt, s (> 0): the gravity impulse m g dt */
    double sliding_friction;   /* Coulomb coefficient while sliding in sustained contact, >= 0
                                  (a wheel rolls freely along its rolling direction) */
    double crush_depth;        /* m (> 0): how far the part gives during an impact (a wheel's
                                  tire and suspension, a panel's local crush) before it bottoms
                                  out and the ground's contact takes over (docs/sequence.md) */
} rs_contact_params;

#define RS_PART_NAME_MAX 32
#define RS_HULL_MAX_VERTICES 64
#define RS_CYLINDER_RIM_POINTS 16   /* points per rim edge in rs_part_points */

typedef struct rs_part {
    char name[RS_PART_NAME_MAX];   /* unique within the vehicle: "wheel_fl", "roof", ... */
    rs_part_kind kind;
    rs_shape_type shape;
    double center[3];              /* box and cylinder centre, vehicle frame, m */
    double half_extents[3];        /* box */
    double radius, half_width;     /* cylinder */
    int vertex_count;              /* hull */
    double vertices[RS_HULL_MAX_VERTICES][3];
    double bound_radius;           /* largest distance of any point of the part from the CG */
    rs_contact_params contact;
} rs_part;

#define RS_VEHICLE_MAX_PARTS 24

/* The dimensions a parametric vehicle is built from (all m; cg_* from the ground and the front
 * axle). Every field must be > 0 except where noted. */
typedef struct rs_vehicle_dimensions {
    double track, wheelbase;
    double tire_radius, tire_width;
    double overall_length, overall_width, overall_height;
    double ground_clearance;
    double beltline_height;            /* top of the lower body, from the ground */
    double roof_width, roof_length;    /* the flat of the roof */
    double roof_rail_radius;           /* rounding of the roof's side edges (>= 0) */
    double front_overhang;             /* front bumper ahead of the front axle */
    double cg_height;                  /* CG above the ground, at rest on its wheels */
    double cg_behind_front_axle;       /* CG behind the front axle */
    double hood_height;                /* top of the hood from the ground (<= beltline ok) */
    double rocker_height;              /* the body's sides come in below it to the tires' outer
                                        * faces (the sills); 0: straight down (optional) */
} rs_vehicle_dimensions;

typedef struct rs_vehicle {
    char name[64];
    double mass;                       /* kg */
    double inertia[3][3];              /* about the CG, vehicle axes, kg m^2 (symmetric) */
    int part_count;
    rs_part parts[RS_VEHICLE_MAX_PARTS];
    double bound_radius;               /* max over parts */
    bool from_template;                /* parts built by rs_vehicle_build_template */
    rs_vehicle_dimensions dimensions;  /* when from_template */
    double cg_height;                  /* CG above the ground on its wheels (template or given) */
} rs_vehicle;

/* The farthest point of the part along direction dir (vehicle frame; need not be unit). */
void rs_part_support(const rs_part *part, const double dir[3], double out[3]);

/* A direction made ready for the supports of many parts along it: what rs_part_support works
 * out of the direction alone (each component's sign, the length of its x-z projection), once. */
typedef struct rs_support_direction {
    double dir[3];
    double sign[3];   /* of each component, 0 for 0 */
    double planar;    /* hypot(dir[0], dir[2]) */
} rs_support_direction;

void rs_support_direction_of(const double dir[3], rs_support_direction *d);
/* rs_part_support(part, d->dir, out), the same bits. */
void rs_part_support_along(const rs_part *part, const rs_support_direction *d, double out[3]);

/* Points that outline the part: a box's 8 corners, a hull's vertices, a cylinder's two rims
 * (2 x RS_CYLINDER_RIM_POINTS). Returns how many (at most max). For contact patches. */
int rs_part_points(const rs_part *part, double (*out)[3], int max);

/* Default contact parameters of each kind (documented in vehicle.c with their sources). */
rs_contact_params rs_default_contact(rs_part_kind kind);

/* Builds the parts from the dimensions: four wheels, lower body, hood, trunk, greenhouse, roof
 * with rounded rails. Contact parameters are the kind defaults. -1 and err if the dimensions
 * are inconsistent (e.g. beltline above overall height, roof wider than the body). */
int rs_vehicle_build_template(const rs_vehicle_dimensions *dims, rs_vehicle *vehicle,
                              char *err, size_t errlen);

/* Sets every part's bound_radius and the vehicle's from the parts' shapes: call it after placing
 * parts by hand (the template and the YAML reader call it themselves). */
void rs_vehicle_update_bounds(rs_vehicle *vehicle);

/* Checks a vehicle: mass > 0, inertia symmetric positive definite and satisfying the triangle
 * inequalities, every part with positive size, hulls convex with >= 4 non-coplanar vertices,
 * names unique, contact parameters in range. The hulls of a template vehicle (from_template)
 * that are exactly what the template builds from its dimensions are convex by construction and
 * skip the (costly) convexity check; a hull changed by hand gets it. */
int rs_vehicle_validate(const rs_vehicle *vehicle, char *err, size_t errlen);

/* For vehicle/ (the template builder and rs_vehicle_validate): one part's checks as in
 * rs_vehicle_validate but without the hull convexity check, for a part convex by construction
 * (the template's). Sizes, the hull's volume, contact ranges and bound_radius are checked. */
int rs_vehicle_check_built_part(const rs_part *part, char *err, size_t errlen);

/* Reads a vehicle map (the keys of configs/vehicles/ *.yaml); a scenario includes the vehicle
 * file with rs_config_include first. `vehicle_node` NULL means the document root. Errors go to
 * the reader; 0 or -1. */
int rs_vehicle_read(rs_config_reader *reader, const rs_config_node *vehicle_node,
                    rs_vehicle *vehicle);

/* Loads a vehicle YAML file on its own (the whole document is the vehicle). */
int rs_vehicle_load(const char *path, rs_vehicle *vehicle, char *err, size_t errlen);

#endif
