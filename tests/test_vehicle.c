/* The vehicle (vehicle/vehicle.h): part support functions against brute force, the parametric
 * template against its dimensions, validation of bad vehicles, and the YAML reader on the shipped
 * configs and on broken files. */
#include "vehicle/vehicle.h"

#include <dirent.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sim/base/config.h"
#include "sim/base/units.h"
#include "tests/test_helpers.h"

#define CONFIGS ROLLSIM_TEST_DATA "/../../configs/vehicles/"
#define DIRECTION_COUNT 600

/* ---- helpers ------------------------------------------------------------------------------- */

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* Directions all over the sphere (a Fibonacci lattice, not unit length on purpose) and the 26
 * directions of {-1, 0, 1}^3, which hit faces, edges and the cylinder's axis exactly. */
static int directions(double (*out)[3])
{
    int n = 0;
    for (int i = 0; i < DIRECTION_COUNT; i++, n++) {
        double z = 1.0 - (2.0 * i + 1.0) / DIRECTION_COUNT;
        double r = sqrt(1.0 - z * z), phi = i * M_PI * (3.0 - sqrt(5.0));
        double scale = 0.5 + (i % 7);
        out[n][0] = scale * r * cos(phi);
        out[n][1] = scale * r * sin(phi);
        out[n][2] = scale * z;
    }
    for (int a = -1; a <= 1; a++)
        for (int b = -1; b <= 1; b++)
            for (int c = -1; c <= 1; c++)
                if (a || b || c) {
                    out[n][0] = a;
                    out[n][1] = b;
                    out[n][2] = c;
                    n++;
                }
    return n;
}

static rs_part box_part(void)
{
    rs_part p;
    memset(&p, 0, sizeof p);
    snprintf(p.name, sizeof p.name, "box");
    p.kind = RS_PART_BODY;
    p.shape = RS_SHAPE_BOX;
    memcpy(p.center, (double[3]){0.3, -0.2, -0.1}, sizeof p.center);
    memcpy(p.half_extents, (double[3]){2.4, 0.9, 0.3}, sizeof p.half_extents);
    p.contact = rs_default_contact(p.kind);
    return p;
}

static rs_part cylinder_part(void)
{
    rs_part p;
    memset(&p, 0, sizeof p);
    snprintf(p.name, sizeof p.name, "wheel");
    p.kind = RS_PART_WHEEL;
    p.shape = RS_SHAPE_CYLINDER;
    memcpy(p.center, (double[3]){1.36, 0.74, -0.34}, sizeof p.center);
    p.radius = 0.36;
    p.half_width = 0.1175;
    p.contact = rs_default_contact(p.kind);
    return p;
}

/* An irregular convex hull: points on an ellipsoid, shifted. */
static rs_part hull_part(void)
{
    rs_part p;
    memset(&p, 0, sizeof p);
    snprintf(p.name, sizeof p.name, "hull");
    p.kind = RS_PART_GREENHOUSE;
    p.shape = RS_SHAPE_HULL;
    p.vertex_count = 40;
    for (int i = 0; i < p.vertex_count; i++) {
        double z = 1.0 - (2.0 * i + 1.0) / p.vertex_count;
        double r = sqrt(1.0 - z * z), phi = i * 2.399963;
        p.vertices[i][0] = -0.5 + 1.2 * r * cos(phi);
        p.vertices[i][1] = 0.1 + 0.7 * r * sin(phi);
        p.vertices[i][2] = 0.6 + 0.3 * z;
    }
    p.contact = rs_default_contact(p.kind);
    return p;
}

/* A box as a hull of its 8 corners. */
static rs_part box_hull(const double lo[3], const double hi[3])
{
    rs_part p;
    memset(&p, 0, sizeof p);
    snprintf(p.name, sizeof p.name, "block");
    p.kind = RS_PART_BODY;
    p.shape = RS_SHAPE_HULL;
    for (int c = 0; c < 8; c++, p.vertex_count++)
        for (int i = 0; i < 3; i++)
            p.vertices[c][i] = (c >> i) & 1 ? hi[i] : lo[i];
    p.contact = rs_default_contact(p.kind);
    return p;
}

/* Explorer-like dimensions (an SUV: no trunk). */
static rs_vehicle_dimensions suv_dims(void)
{
    return (rs_vehicle_dimensions){
        .track = 1.483, .wheelbase = 2.832, .tire_radius = 0.36, .tire_width = 0.235,
        .overall_length = 4.844, .overall_width = 1.783, .overall_height = 1.7145,
        .ground_clearance = 0.20, .beltline_height = 1.08, .roof_width = 1.40,
        .roof_length = 2.50, .roof_rail_radius = 0.10, .front_overhang = 0.80,
        .cg_height = 0.697, .cg_behind_front_axle = 1.36, .hood_height = 1.05,
    };
}

/* A sedan whose hood stands above its beltline: hood and trunk become parts of their own. */
static rs_vehicle_dimensions sedan_dims(void)
{
    return (rs_vehicle_dimensions){
        .track = 1.506, .wheelbase = 2.73, .tire_radius = 0.33, .tire_width = 0.225,
        .overall_length = 5.10, .overall_width = 1.84, .overall_height = 1.40,
        .ground_clearance = 0.14, .beltline_height = 0.86, .roof_width = 1.30,
        .roof_length = 1.55, .roof_rail_radius = 0.08, .front_overhang = 1.00,
        .cg_height = 0.561, .cg_behind_front_axle = 1.04, .hood_height = 0.92,
    };
}

static void build_ok(const rs_vehicle_dimensions *dims, rs_vehicle *v)
{
    char err[256] = "";
    memset(v, 0, sizeof *v);
    int status = rs_vehicle_build_template(dims, v, err, sizeof err);
    if (status != 0)
        print_error("%s\n", err);
    assert_int_equal(status, 0);
    /* Give it a plausible mass and inertia so it validates. */
    snprintf(v->name, sizeof v->name, "test");
    v->mass = 2000.0;
    v->inertia[0][0] = 850.0;
    v->inertia[1][1] = 3560.0;
    v->inertia[2][2] = 3680.0;
    if (rs_vehicle_validate(v, err, sizeof err) != 0) {
        print_error("%s\n", err);
        fail();
    }
}

static const rs_part *find_part(const rs_vehicle *v, const char *name)
{
    for (int i = 0; i < v->part_count; i++)
        if (strcmp(v->parts[i].name, name) == 0)
            return &v->parts[i];
    return NULL;
}

static double extent(const rs_part *part, int axis, double sign)
{
    double dir[3] = {0.0, 0.0, 0.0}, point[3];
    dir[axis] = sign;
    rs_part_support(part, dir, point);
    return point[axis];
}

/* The vehicle's extent along +-axis over all parts. */
static double vehicle_extent(const rs_vehicle *v, int axis, double sign)
{
    double best = -INFINITY;
    for (int i = 0; i < v->part_count; i++)
        best = fmax(best, sign * extent(&v->parts[i], axis, sign));
    return sign * best;
}

static void assert_contains(const char *text, const char *part)
{
    if (strstr(text, part) == NULL) {
        print_error("'%s' does not contain '%s'\n", text, part);
        fail();
    }
}

/* ---- kinds and defaults -------------------------------------------------------------------- */

static void test_kind_names(void **state)
{
    (void)state;
    const char *expected[RS_PART_KIND_COUNT] = {"wheel", "body", "hood", "trunk", "greenhouse",
                                                "roof"};
    for (int k = 0; k < RS_PART_KIND_COUNT; k++)
        assert_string_equal(rs_part_kind_name((rs_part_kind)k), expected[k]);
    assert_string_equal(rs_part_kind_name(RS_PART_KIND_COUNT), "unknown");
}

static void test_default_contact(void **state)
{
    (void)state;
    /* SAE 2008-01-0178 impact 1 (wheels): e 0.48, |mu| 0.421 (0.45 available), dt 0.225 s. */
    rs_contact_params wheel = rs_default_contact(RS_PART_WHEEL);
    assert_close(wheel.restitution, 0.48, 0.0);
    assert_close(wheel.friction, 0.45, 0.0);
    assert_true(wheel.friction >= 0.421);
    assert_close(wheel.duration, 0.225, 0.0);
    assert_close(wheel.sliding_friction, 0.7, 0.0);
    /* Impacts 2 and 3 (roof): e 0 and 0.17, |mu| 0.125 and 0.189, dt 0.165 and 0.170 s. */
    rs_part_kind tops[2] = {RS_PART_ROOF, RS_PART_GREENHOUSE};
    for (int i = 0; i < 2; i++) {
        rs_contact_params c = rs_default_contact(tops[i]);
        assert_close(c.restitution, 0.1, 0.0);
        assert_true(c.restitution >= 0.0 && c.restitution <= 0.17);
        assert_close(c.friction, 0.2, 0.0);
        assert_close(c.duration, 0.17, 0.0);
        assert_close(c.sliding_friction, 0.4, 0.0);
    }
    rs_part_kind sheet[3] = {RS_PART_BODY, RS_PART_HOOD, RS_PART_TRUNK};
    for (int i = 0; i < 3; i++) {
        rs_contact_params c = rs_default_contact(sheet[i]);
        assert_close(c.restitution, 0.2, 0.0);
        assert_close(c.friction, 0.35, 0.0);
        assert_close(c.duration, 0.15, 0.0);
        assert_close(c.sliding_friction, 0.4, 0.0);
        /* Between the wheel and roof values. */
        assert_true(c.restitution > 0.1 && c.restitution < wheel.restitution);
        assert_true(c.friction > 0.2 && c.friction < wheel.friction);
    }
}

/* ---- support functions and points ---------------------------------------------------------- */

static void test_box_support(void **state)
{
    (void)state;
    rs_part box = box_part();
    double corners[8][3], dirs[DIRECTION_COUNT + 26][3];
    assert_int_equal(rs_part_points(&box, corners, 8), 8);
    int n = directions(dirs);
    for (int i = 0; i < n; i++) {
        double s[3], best = -INFINITY;
        rs_part_support(&box, dirs[i], s);
        for (int c = 0; c < 8; c++)
            best = fmax(best, dot3(corners[c], dirs[i]));
        assert_close(dot3(s, dirs[i]), best, 1e-12);
        for (int a = 0; a < 3; a++)   /* on the box */
            assert_true(fabs(s[a] - box.center[a]) <= box.half_extents[a] + 1e-12);
    }
}

static void test_cylinder_support(void **state)
{
    (void)state;
    rs_part wheel = cylinder_part();
    /* Dense samples of the surface: both rims, the tread between them and both end faces. A
     * linear function is largest on a rim, but sample everything. */
    enum { AROUND = 2000, ACROSS = 5, RINGS = 4 };
    static double samples[AROUND * (ACROSS + 2 * RINGS)][3];
    int count = 0;
    for (int k = 0; k < AROUND; k++) {
        double angle = 2.0 * M_PI * k / AROUND;
        for (int j = 0; j < ACROSS; j++, count++) {   /* tread, rims included */
            samples[count][0] = wheel.center[0] + wheel.radius * cos(angle);
            samples[count][1] = wheel.center[1] + wheel.half_width * (2.0 * j / (ACROSS - 1) - 1);
            samples[count][2] = wheel.center[2] + wheel.radius * sin(angle);
        }
        for (int side = 0; side < 2; side++)
            for (int ring = 0; ring < RINGS; ring++, count++) {   /* end faces */
                double r = wheel.radius * ring / RINGS;
                samples[count][0] = wheel.center[0] + r * cos(angle);
                samples[count][1] = wheel.center[1] + (side ? -1 : 1) * wheel.half_width;
                samples[count][2] = wheel.center[2] + r * sin(angle);
            }
    }
    double dirs[DIRECTION_COUNT + 26][3];
    int n = directions(dirs);
    /* The sampling misses the true rim maximum by at most r (1 - cos(pi / AROUND)) |d|. */
    double gap = wheel.radius * (1.0 - cos(M_PI / AROUND));
    for (int i = 0; i < n; i++) {
        double s[3], best = -INFINITY;
        rs_part_support(&wheel, dirs[i], s);
        for (int c = 0; c < count; c++)
            best = fmax(best, dot3(samples[c], dirs[i]));
        double length = sqrt(dot3(dirs[i], dirs[i]));
        double d = dot3(s, dirs[i]);
        assert_true(d >= best - 1e-12 * length);
        assert_true(d <= best + gap * length + 1e-12 * length);
        /* The point is on the cylinder: within the radius and between the end faces. */
        double radial = hypot(s[0] - wheel.center[0], s[2] - wheel.center[2]);
        assert_true(radial <= wheel.radius + 1e-12);
        assert_true(fabs(s[1] - wheel.center[1]) <= wheel.half_width + 1e-12);
    }
    /* Along the axis: the end face's centre. */
    double s[3];
    rs_part_support(&wheel, (double[3]){0.0, 2.0, 0.0}, s);
    assert_close(s[1], wheel.center[1] + wheel.half_width, 1e-15);
    assert_close(s[0], wheel.center[0], 0.0);
    assert_close(s[2], wheel.center[2], 0.0);
    rs_part_support(&wheel, (double[3]){0.0, -1.0, 0.0}, s);
    assert_close(s[1], wheel.center[1] - wheel.half_width, 1e-15);
    /* Straight down: the contact patch's middle, a radius below the centre. */
    rs_part_support(&wheel, (double[3]){0.0, 0.0, -1.0}, s);
    assert_close(s[2], wheel.center[2] - wheel.radius, 1e-15);
    assert_close(s[0], wheel.center[0], 0.0);
    assert_close(s[1], wheel.center[1], 0.0);
}

static void test_hull_support(void **state)
{
    (void)state;
    rs_part hull = hull_part();
    double dirs[DIRECTION_COUNT + 26][3];
    int n = directions(dirs);
    for (int i = 0; i < n; i++) {
        double s[3], best = -INFINITY;
        rs_part_support(&hull, dirs[i], s);
        for (int v = 0; v < hull.vertex_count; v++)
            best = fmax(best, dot3(hull.vertices[v], dirs[i]));
        assert_close(dot3(s, dirs[i]), best, 0.0);
    }
    /* A box and the hull of its corners have the same support value everywhere. */
    rs_part box = box_part();
    double lo[3], hi[3];
    for (int a = 0; a < 3; a++) {
        lo[a] = box.center[a] - box.half_extents[a];
        hi[a] = box.center[a] + box.half_extents[a];
    }
    rs_part block = box_hull(lo, hi);
    for (int i = 0; i < n; i++) {
        double s1[3], s2[3];
        rs_part_support(&box, dirs[i], s1);
        rs_part_support(&block, dirs[i], s2);
        assert_close(dot3(s1, dirs[i]), dot3(s2, dirs[i]), 1e-12);
    }
}

static void test_points(void **state)
{
    (void)state;
    double pts[2 * RS_CYLINDER_RIM_POINTS + 8][3];
    rs_part box = box_part();
    assert_int_equal(rs_part_points(&box, pts, 40), 8);
    for (int i = 0; i < 8; i++) {   /* every corner, each once */
        for (int a = 0; a < 3; a++)
            assert_close(fabs(pts[i][a] - box.center[a]), box.half_extents[a], 1e-15);
        for (int j = 0; j < i; j++)
            assert_true(pts[i][0] != pts[j][0] || pts[i][1] != pts[j][1] ||
                        pts[i][2] != pts[j][2]);
    }
    assert_int_equal(rs_part_points(&box, pts, 3), 3);   /* at most max */

    rs_part wheel = cylinder_part();
    assert_int_equal(rs_part_points(&wheel, pts, 40), 2 * RS_CYLINDER_RIM_POINTS);
    int left = 0;
    for (int i = 0; i < 2 * RS_CYLINDER_RIM_POINTS; i++) {
        assert_close(hypot(pts[i][0] - wheel.center[0], pts[i][2] - wheel.center[2]),
                     wheel.radius, 1e-14);
        assert_close(fabs(pts[i][1] - wheel.center[1]), wheel.half_width, 1e-15);
        left += pts[i][1] > wheel.center[1];
    }
    assert_int_equal(left, RS_CYLINDER_RIM_POINTS);
    /* The rim points include the lowest point of the wheel (a contact patch on flat ground). */
    double lowest = INFINITY;
    for (int i = 0; i < 2 * RS_CYLINDER_RIM_POINTS; i++)
        lowest = fmin(lowest, pts[i][2]);
    assert_close(lowest, wheel.center[2] - wheel.radius, 1e-14);

    rs_part hull = hull_part();
    double many[RS_HULL_MAX_VERTICES][3];
    assert_int_equal(rs_part_points(&hull, many, RS_HULL_MAX_VERTICES), hull.vertex_count);
    assert_memory_equal(many, hull.vertices, sizeof(double[3]) * (size_t)hull.vertex_count);
    assert_int_equal(rs_part_points(&hull, many, 5), 5);
}

/* bound_radius is the largest distance from the CG: no point beyond it, and some point at it. */
static void test_bound_radius(void **state)
{
    (void)state;
    rs_vehicle v;
    memset(&v, 0, sizeof v);
    v.part_count = 3;
    v.parts[0] = box_part();
    v.parts[1] = cylinder_part();
    v.parts[2] = hull_part();
    rs_vehicle_update_bounds(&v);
    double dirs[DIRECTION_COUNT + 26][3];
    int n = directions(dirs);
    for (int p = 0; p < v.part_count; p++) {
        const rs_part *part = &v.parts[p];
        double farthest = 0.0;
        for (int i = 0; i < n; i++) {
            double s[3];
            rs_part_support(part, dirs[i], s);
            farthest = fmax(farthest, sqrt(dot3(s, s)));
        }
        assert_true(part->bound_radius >= farthest - 1e-12);
        assert_true(part->bound_radius <= farthest * 1.01);
        assert_true(v.bound_radius >= part->bound_radius);
    }
    /* The box's farthest corner exactly. */
    assert_close(v.parts[0].bound_radius, sqrt(2.7 * 2.7 + 1.1 * 1.1 + 0.4 * 0.4), 1e-12);
}

/* ---- the template -------------------------------------------------------------------------- */

static void check_template(const rs_vehicle_dimensions *d, const rs_vehicle *v)
{
    const char *wheels[4] = {"wheel_fl", "wheel_fr", "wheel_rl", "wheel_rr"};
    double ground = -d->cg_height;
    for (int i = 0; i < 4; i++) {
        const rs_part *w = find_part(v, wheels[i]);
        assert_non_null(w);
        assert_int_equal(w->kind, RS_PART_WHEEL);
        assert_int_equal(w->shape, RS_SHAPE_CYLINDER);
        /* Each wheel touches the ground. */
        assert_close(extent(w, 2, -1.0), ground, 1e-12);
        assert_close(w->radius, d->tire_radius, 0.0);
        assert_close(2.0 * w->half_width, d->tire_width, 1e-15);
        assert_close(w->center[1], (i % 2 ? -0.5 : 0.5) * d->track, 1e-15);
        assert_close(w->center[0], d->cg_behind_front_axle - (i < 2 ? 0.0 : d->wheelbase), 1e-15);
    }
    /* Nothing else reaches below the ground clearance; the body reaches it. */
    for (int i = 0; i < v->part_count; i++)
        if (v->parts[i].kind != RS_PART_WHEEL)
            assert_true(extent(&v->parts[i], 2, -1.0) >= ground + d->ground_clearance - 1e-12);
    assert_close(extent(find_part(v, "body"), 2, -1.0), ground + d->ground_clearance, 1e-12);
    /* The roof is the highest part, at overall_height. */
    const rs_part *roof = find_part(v, "roof");
    assert_non_null(roof);
    assert_close(extent(roof, 2, 1.0), d->overall_height - d->cg_height, 1e-12);
    for (int i = 0; i < v->part_count; i++)
        if (&v->parts[i] != roof)
            assert_true(extent(&v->parts[i], 2, 1.0) < extent(roof, 2, 1.0));
    /* Overall width and length, the front at front_overhang ahead of the front axle. */
    assert_close(vehicle_extent(v, 1, 1.0) - vehicle_extent(v, 1, -1.0), d->overall_width, 1e-12);
    assert_close(vehicle_extent(v, 0, 1.0) - vehicle_extent(v, 0, -1.0), d->overall_length,
                 1e-12);
    assert_close(vehicle_extent(v, 0, 1.0), d->cg_behind_front_axle + d->front_overhang, 1e-12);
    assert_close(vehicle_extent(v, 2, -1.0), ground, 1e-12);
    /* The roof: roof_width wide and roof_length long. */
    assert_close(extent(roof, 1, 1.0) - extent(roof, 1, -1.0), d->roof_width, 1e-12);
    assert_close(extent(roof, 0, 1.0) - extent(roof, 0, -1.0), d->roof_length, 1e-12);
    /* The greenhouse spans the beltline to the roof's base, the body's width at the bottom. */
    const rs_part *greenhouse = find_part(v, "greenhouse");
    assert_non_null(greenhouse);
    assert_close(extent(greenhouse, 2, -1.0), d->beltline_height - d->cg_height, 1e-12);
    assert_close(extent(greenhouse, 2, 1.0), extent(roof, 2, -1.0), 1e-12);
    assert_close(extent(greenhouse, 1, 1.0), 0.5 * d->overall_width, 1e-12);
    /* Hulls within the vertex limit, names unique, cg_height recorded. */
    for (int i = 0; i < v->part_count; i++) {
        if (v->parts[i].shape == RS_SHAPE_HULL)
            assert_true(v->parts[i].vertex_count >= 4 &&
                        v->parts[i].vertex_count <= RS_HULL_MAX_VERTICES);
        for (int j = 0; j < i; j++)
            assert_string_not_equal(v->parts[i].name, v->parts[j].name);
    }
    assert_close(v->cg_height, d->cg_height, 0.0);
    assert_true(v->from_template);
}

static void test_template_suv(void **state)
{
    (void)state;
    rs_vehicle_dimensions d = suv_dims();
    rs_vehicle v;
    build_ok(&d, &v);
    check_template(&d, &v);
    /* An SUV's long roof leaves no rear deck, and its hood is below the beltline. */
    assert_null(find_part(&v, "trunk"));
    assert_null(find_part(&v, "hood"));
    assert_int_equal(v.part_count, 7);
    /* The greenhouse reaches the rear of the body. */
    assert_close(extent(find_part(&v, "greenhouse"), 0, -1.0), vehicle_extent(&v, 0, -1.0),
                 1e-12);
}

static void test_template_sedan(void **state)
{
    (void)state;
    rs_vehicle_dimensions d = sedan_dims();
    rs_vehicle v;
    build_ok(&d, &v);
    check_template(&d, &v);
    const rs_part *hood = find_part(&v, "hood"), *trunk = find_part(&v, "trunk");
    assert_non_null(hood);
    assert_non_null(trunk);
    assert_int_equal(hood->kind, RS_PART_HOOD);
    assert_int_equal(trunk->kind, RS_PART_TRUNK);
    assert_close(extent(hood, 2, 1.0), d.hood_height - d.cg_height, 1e-12);
    assert_close(extent(hood, 2, -1.0), d.beltline_height - d.cg_height, 1e-12);
    assert_close(extent(hood, 0, 1.0), d.cg_behind_front_axle + d.front_overhang, 1e-12);
    assert_close(extent(trunk, 0, -1.0), vehicle_extent(&v, 0, -1.0), 1e-12);
    /* The greenhouse sits between hood and trunk and ends before the rear. */
    const rs_part *greenhouse = find_part(&v, "greenhouse");
    assert_close(extent(greenhouse, 0, 1.0), extent(hood, 0, -1.0), 1e-12);
    assert_close(extent(greenhouse, 0, -1.0), extent(trunk, 0, 1.0), 1e-12);
    assert_true(extent(greenhouse, 0, -1.0) > vehicle_extent(&v, 0, -1.0) + 0.3);
    /* Same without a raised hood: no hood or trunk part, but the greenhouse still ends short of
     * the rear (a rear deck on the body). */
    d.hood_height = d.beltline_height;
    build_ok(&d, &v);
    check_template(&d, &v);
    assert_null(find_part(&v, "hood"));
    assert_null(find_part(&v, "trunk"));
    assert_true(extent(find_part(&v, "greenhouse"), 0, -1.0) > vehicle_extent(&v, 0, -1.0) + 0.3);
}

/* Sills (rocker_height): the body becomes a hull whose sides come in below rocker_height to the
 * tires' outer faces at ground_clearance, full width above, and nothing else moves; a
 * rocker_height outside (ground_clearance, beltline_height) is refused by name. */
static void test_template_sills(void **state)
{
    (void)state;
    rs_vehicle_dimensions d = sedan_dims();
    rs_vehicle box, sills;
    build_ok(&d, &box);
    d.rocker_height = 0.20;
    build_ok(&d, &sills);
    check_template(&d, &sills);
    const rs_part *body = find_part(&sills, "body");
    assert_int_equal(find_part(&box, "body")->shape, RS_SHAPE_BOX);
    assert_int_equal(body->shape, RS_SHAPE_HULL);
    double ground = -d.cg_height, half_sill = 0.5 * (d.track + d.tire_width);
    /* The body's half width at a height: its support along +y within a thin slice. */
    double widest_low = 0.0, widest_high = 0.0;
    for (int i = 0; i < body->vertex_count; i++) {
        const double *p = body->vertices[i];
        if (fabs(p[2] - (ground + d.ground_clearance)) < 1e-12) widest_low = fmax(widest_low, p[1]);
        if (fabs(p[2] - (ground + d.rocker_height)) < 1e-12) widest_high = fmax(widest_high, p[1]);
    }
    assert_close(widest_low, half_sill, 1e-12);
    assert_close(widest_high, 0.5 * d.overall_width, 1e-12);
    assert_close(extent(body, 2, 1.0), extent(find_part(&box, "body"), 2, 1.0), 1e-12);
    for (int i = 0; i < box.part_count; i++)
        if (strcmp(box.parts[i].name, "body") != 0)
            assert_memory_equal(&box.parts[i], find_part(&sills, box.parts[i].name),
                                sizeof(rs_part));
    char err[256];
    const double bad[2] = {0.10, 0.90};   /* below the clearance, above the beltline */
    for (int k = 0; k < 2; k++) {
        d.rocker_height = bad[k];
        assert_int_equal(rs_vehicle_build_template(&d, &sills, err, sizeof err), -1);
        assert_non_null(strstr(err, "rocker_height"));
    }
}

static void test_template_track_moves_wheels(void **state)
{
    (void)state;
    rs_vehicle_dimensions d = suv_dims();
    rs_vehicle a, b;
    build_ok(&d, &a);
    d.track += 0.1;
    build_ok(&d, &b);
    const char *wheels[4] = {"wheel_fl", "wheel_fr", "wheel_rl", "wheel_rr"};
    for (int i = 0; i < 4; i++) {
        const rs_part *wa = find_part(&a, wheels[i]), *wb = find_part(&b, wheels[i]);
        assert_close(fabs(wb->center[1]) - fabs(wa->center[1]), 0.05, 1e-12);
        assert_close(wb->center[0], wa->center[0], 0.0);
        assert_close(wb->center[2], wa->center[2], 0.0);
        assert_close(extent(wb, 2, -1.0), -d.cg_height, 1e-12);
    }
    /* The body does not change with the track. */
    assert_memory_equal(find_part(&a, "body"), find_part(&b, "body"), sizeof(rs_part));
    /* A track wider than the body less a tire is allowed: the tires stand out of the sides. */
    assert_true(d.track + d.tire_width > d.overall_width);
    assert_close(vehicle_extent(&b, 1, 1.0), 0.5 * (d.track + d.tire_width), 1e-12);
}

/* Every dimension moves some part when it changes (a sweep relies on it), and the build stays
 * consistent. */
static void test_template_every_dimension_matters(void **state)
{
    (void)state;
    static const size_t offsets[] = {
        offsetof(rs_vehicle_dimensions, track), offsetof(rs_vehicle_dimensions, wheelbase),
        offsetof(rs_vehicle_dimensions, tire_radius), offsetof(rs_vehicle_dimensions, tire_width),
        offsetof(rs_vehicle_dimensions, overall_length),
        offsetof(rs_vehicle_dimensions, overall_width),
        offsetof(rs_vehicle_dimensions, overall_height),
        offsetof(rs_vehicle_dimensions, ground_clearance),
        offsetof(rs_vehicle_dimensions, beltline_height),
        offsetof(rs_vehicle_dimensions, roof_width), offsetof(rs_vehicle_dimensions, roof_length),
        offsetof(rs_vehicle_dimensions, roof_rail_radius),
        offsetof(rs_vehicle_dimensions, front_overhang),
        offsetof(rs_vehicle_dimensions, cg_height),
        offsetof(rs_vehicle_dimensions, cg_behind_front_axle),
        offsetof(rs_vehicle_dimensions, hood_height),
    };
    rs_vehicle_dimensions base = sedan_dims();
    rs_vehicle a, b;
    build_ok(&base, &a);
    for (size_t k = 0; k < sizeof offsets / sizeof *offsets; k++) {
        rs_vehicle_dimensions d = base;
        double *field = (double *)((char *)&d + offsets[k]);
        *field *= 0.99;
        build_ok(&d, &b);
        check_template(&d, &b);
        assert_int_equal(b.part_count, a.part_count);
        bool moved = false;
        for (int i = 0; i < a.part_count; i++)
            moved = moved || memcmp(&a.parts[i], &b.parts[i], sizeof(rs_part)) != 0;
        if (!moved)
            print_error("dimension %zu changed nothing\n", k);
        assert_true(moved);
    }
}

/* Sweeps across the template's rules (windshield pushed upright, trunk appearing, hood rising
 * through the beltline, rails up to half the roof): every build is valid, and the parts move
 * continuously (no jump of the roof or greenhouse between neighbouring steps). */
static void test_template_sweeps_stay_valid(void **state)
{
    (void)state;
    rs_vehicle_dimensions base = sedan_dims();
    double room = base.overall_length - base.front_overhang - base.tire_radius;
    enum { STEPS = 200 };
    rs_vehicle v, previous;
    for (int sweep = 0; sweep < 4; sweep++) {
        bool first = true;
        for (int i = 0; i <= STEPS; i++) {
            rs_vehicle_dimensions d = base;
            double t = (double)i / STEPS, step = 0.0;
            switch (sweep) {
            case 0:   /* roof from a coupe's to the whole body behind the windshield base */
                d.roof_length = i == STEPS ? room : 0.8 + t * (room - 0.8);
                step = (room - 0.8) / STEPS;
                break;
            case 1:   /* hood from below to above the beltline */
                d.hood_height = d.beltline_height - 0.05 + 0.1 * t;
                step = 0.1 / STEPS;
                break;
            case 2:   /* rails from square to a half-round roof (on a narrow roof) */
                d.roof_width = 0.8;
                d.roof_rail_radius = 0.4 * t;
                step = 0.4 / STEPS;
                break;
            case 3:   /* the roof from narrow to the body's full width */
                d.roof_width = i == STEPS ? d.overall_width : 0.6 + t * (d.overall_width - 0.6);
                step = (d.overall_width - 0.6) / STEPS;
                break;
            }
            build_ok(&d, &v);
            check_template(&d, &v);
            if (!first) {
                const char *names[2] = {"roof", "greenhouse"};
                for (int k = 0; k < 2; k++) {
                    const rs_part *a = find_part(&previous, names[k]), *b = find_part(&v, names[k]);
                    for (int axis = 0; axis < 3; axis++)
                        for (double sign = -1.0; sign <= 1.0; sign += 2.0) {
                            double jump = fabs(extent(a, axis, sign) - extent(b, axis, sign));
                            if (jump > 4.0 * step + 2e-4)
                                print_error("sweep %d step %d: %s moved %g m along %+g %c\n",
                                            sweep, i, names[k], jump, sign, "xyz"[axis]);
                            assert_true(jump <= 4.0 * step + 2e-4);   /* rates up to 2 tan(rake) */
                        }
                }
            }
            previous = v;
            first = false;
        }
    }
    /* Both ends of the roof-length sweep: a trunk at the short end, none at the long end. */
    rs_vehicle_dimensions d = base;
    d.roof_length = 0.8;
    build_ok(&d, &v);
    assert_non_null(find_part(&v, "trunk"));
    d.roof_length = room;
    build_ok(&d, &v);
    assert_null(find_part(&v, "trunk"));
    assert_close(extent(find_part(&v, "roof"), 0, -1.0), vehicle_extent(&v, 0, -1.0), 1e-12);
}

/* The rail radius rounds the roof's top side edges: the roof lies inside the square-edged box,
 * a rail radius below its corner along the diagonal. */
static void test_template_roof_rails(void **state)
{
    (void)state;
    rs_vehicle_dimensions d = suv_dims();
    rs_vehicle v;
    build_ok(&d, &v);
    const rs_part *roof = find_part(&v, "roof");
    double top = d.overall_height - d.cg_height, half = 0.5 * d.roof_width;
    for (int i = 0; i < roof->vertex_count; i++) {
        assert_true(fabs(roof->vertices[i][1]) <= half);
        assert_true(roof->vertices[i][2] <= top);
    }
    for (int side = -1; side <= 1; side += 2)
        for (int k = 1; k < 90; k++) {
            double angle = k * M_PI / 180.0;
            double dir[3] = {0.0, side * cos(angle), sin(angle)}, s[3];
            rs_part_support(roof, dir, s);
            double corner[3] = {0.0, side * half, top};
            assert_true(dot3(s, dir) < dot3(corner, dir));
        }
    /* Along the diagonal the exact arc is R (sqrt 2 - 1) inside the corner; the polygon a
     * little less. */
    double dir[3] = {0.0, M_SQRT1_2, M_SQRT1_2}, s[3];
    rs_part_support(roof, dir, s);
    double deficit = (half + top) * M_SQRT1_2 - dot3(s, dir);
    assert_true(deficit >= 0.4 * d.roof_rail_radius);
    assert_true(deficit <= (M_SQRT2 - 1.0) * d.roof_rail_radius * M_SQRT2);
    /* The top is flat over roof_width - 2 R. */
    rs_part_support(roof, (double[3]){0.0, 0.0, 1.0}, s);
    assert_close(s[2], top, 1e-12);
    /* Without rounding the corner is a vertex. */
    d.roof_rail_radius = 0.0;
    build_ok(&d, &v);
    roof = find_part(&v, "roof");
    rs_part_support(roof, dir, s);
    assert_close(dot3(s, dir), (half + top) * M_SQRT1_2, 1e-12);
    /* A bigger radius cuts more. */
    d.roof_rail_radius = 0.2;
    build_ok(&d, &v);
    rs_part_support(find_part(&v, "roof"), dir, s);
    assert_true((half + top) * M_SQRT1_2 - dot3(s, dir) >= 0.4 * 0.2);
}

static void expect_template_error(rs_vehicle_dimensions d, const char *first, const char *second)
{
    rs_vehicle v;
    char err[256] = "";
    memset(&v, 0, sizeof v);
    assert_int_equal(rs_vehicle_build_template(&d, &v, err, sizeof err), -1);
    assert_contains(err, first);
    if (second)
        assert_contains(err, second);
    assert_int_equal(v.part_count, 0);   /* untouched */
}

static void test_template_rejects_inconsistent(void **state)
{
    (void)state;
    rs_vehicle_dimensions d = suv_dims();
    d.beltline_height = 2.1;
    d.overall_height = 1.8;
    expect_template_error(d, "beltline_height 2.1 m is above overall_height 1.8 m", NULL);
    d = suv_dims();
    d.roof_width = 1.9;
    expect_template_error(d, "roof_width", "overall_width");
    d = suv_dims();
    d.track = 0.0;
    expect_template_error(d, "track 0 m must be > 0", NULL);
    d = suv_dims();
    d.wheelbase = -2.8;
    expect_template_error(d, "wheelbase", "> 0");
    d = suv_dims();
    d.tire_radius = NAN;
    expect_template_error(d, "tire_radius", NULL);
    d = suv_dims();
    d.roof_rail_radius = -0.1;
    expect_template_error(d, "roof_rail_radius", ">= 0");
    d = suv_dims();
    d.roof_rail_radius = 0.75;
    expect_template_error(d, "roof_rail_radius", "roof_width");
    d = suv_dims();
    d.roof_length = 4.0;
    expect_template_error(d, "roof_length", NULL);
    d = suv_dims();
    d.cg_behind_front_axle = 3.0;
    expect_template_error(d, "cg_behind_front_axle", "wheelbase");
    d = suv_dims();
    d.front_overhang = 0.2;
    expect_template_error(d, "front_overhang", "tire_radius");
    d = suv_dims();
    d.overall_length = 3.8;
    expect_template_error(d, "overall_length", "rear overhang");
    d = suv_dims();
    d.ground_clearance = 1.2;
    expect_template_error(d, "ground_clearance", "beltline_height");
    d = suv_dims();
    d.hood_height = 1.7;
    expect_template_error(d, "hood_height", "roof");
    d = suv_dims();
    d.tire_radius = 0.6;
    expect_template_error(d, "tire_radius", "beltline_height");
    d = suv_dims();
    d.cg_height = 1.9;
    expect_template_error(d, "cg_height", NULL);
    d = suv_dims();
    d.tire_width = 1.6;
    expect_template_error(d, "tire_width", "track");
}

/* ---- validation ---------------------------------------------------------------------------- */

static void valid_vehicle(rs_vehicle *v)
{
    rs_vehicle_dimensions d = suv_dims();
    build_ok(&d, v);
}

static void expect_invalid(const rs_vehicle *v, const char *first, const char *second)
{
    char err[512] = "";
    if (rs_vehicle_validate(v, err, sizeof err) != -1) {
        print_error("valid, expected an error with '%s'\n", first);
        fail();
    }
    assert_contains(err, first);
    if (second)
        assert_contains(err, second);
}

static void test_validate_hulls(void **state)
{
    (void)state;
    rs_vehicle v;
    valid_vehicle(&v);
    rs_part *greenhouse = (rs_part *)find_part(&v, "greenhouse");
    /* An L-shaped prism: its two inner-corner vertices lie inside the hull of the others. */
    rs_part *p = greenhouse;
    static const double l_shape[6][2] = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
    p->vertex_count = 12;
    for (int i = 0; i < 6; i++)
        for (int side = 0; side < 2; side++) {
            double *vertex = p->vertices[2 * i + side];
            vertex[0] = 0.2 * l_shape[i][0];
            vertex[1] = 0.2 * l_shape[i][1];
            vertex[2] = 0.3 + 0.4 * side;
        }
    rs_vehicle_update_bounds(&v);
    expect_invalid(&v, "greenhouse", "convex");
    expect_invalid(&v, "vertex 6", NULL);   /* (1, 1) at the bottom, the first inner corner */
    /* Convex again with the inner corners pushed out to (2, 2) and the two beside them moved
     * off the square's edges: passes. */
    for (int side = 0; side < 2; side++) {
        p->vertices[6 + side][0] = 0.4;
        p->vertices[6 + side][1] = 0.4;
        p->vertices[4 + side][0] = 0.45;   /* (2, 1) -> (2.25, 1) */
        p->vertices[8 + side][1] = 0.45;   /* (1, 2) -> (1, 2.25) */
    }
    char err[512] = "";
    rs_vehicle_update_bounds(&v);
    if (rs_vehicle_validate(&v, err, sizeof err) != 0)
        print_error("%s\n", err);
    assert_int_equal(rs_vehicle_validate(&v, err, sizeof err), 0);
    /* Back on the edge, (2, 1) is no corner: a redundant vertex, or a dent seen edge-on. */
    p->vertices[4][0] = 0.4;
    expect_invalid(&v, "vertex 4", "not at a corner");
    p->vertices[4][0] = 0.45;
    /* A vertex 1 mm inside a 0.4 m block is a dent. */
    rs_part block = box_hull((double[3]){0, 0, 0}, (double[3]){0.4, 0.4, 0.4});
    block.vertices[block.vertex_count][0] = 0.2;
    block.vertices[block.vertex_count][1] = 0.2;
    block.vertices[block.vertex_count][2] = 0.399;
    block.vertex_count++;
    snprintf(block.name, sizeof block.name, "greenhouse");
    *greenhouse = block;
    rs_vehicle_update_bounds(&v);
    expect_invalid(&v, "greenhouse", "inside");
    /* In the face (to within rounding) it is no corner either. */
    greenhouse->vertices[8][2] = 0.4 - 1e-12;
    expect_invalid(&v, "vertex 8", "not at a corner");
    /* 1 mm above the face it is a pyramid's apex: convex. */
    greenhouse->vertices[8][2] = 0.401;
    rs_vehicle_update_bounds(&v);
    assert_int_equal(rs_vehicle_validate(&v, err, sizeof err), 0);
    /* A repeated vertex. */
    memcpy(greenhouse->vertices[8], greenhouse->vertices[3], sizeof(double[3]));
    expect_invalid(&v, "vertex 8", "repeats vertex 3");
    /* Coplanar: a flat hexagon; collinear; too few. */
    p->vertex_count = 6;
    for (int i = 0; i < 6; i++) {
        p->vertices[i][0] = cos(i * M_PI / 3);
        p->vertices[i][1] = sin(i * M_PI / 3);
        p->vertices[i][2] = 0.5 + 0.1 * p->vertices[i][0];   /* a tilted plane */
    }
    rs_vehicle_update_bounds(&v);
    expect_invalid(&v, "greenhouse", "coplanar");
    for (int i = 0; i < 6; i++)
        p->vertices[i][1] = 0.0;
    expect_invalid(&v, "greenhouse", "collinear");
    p->vertex_count = 3;
    expect_invalid(&v, "greenhouse", "4 to 64 vertices");
}

static void test_validate_mass_and_inertia(void **state)
{
    (void)state;
    rs_vehicle v;
    valid_vehicle(&v);
    v.mass = -2000.0;
    expect_invalid(&v, "mass", "between 1 and 100000 kg");
    v.mass = NAN;
    expect_invalid(&v, "mass", NULL);
    valid_vehicle(&v);
    v.inertia[2][2] = -3680.0;   /* not positive definite */
    expect_invalid(&v, "positive definite", NULL);
    valid_vehicle(&v);
    v.inertia[0][2] = v.inertia[2][0] = 2000.0;   /* Ixz^2 > Ixx Izz: indefinite */
    expect_invalid(&v, "positive definite", NULL);
    valid_vehicle(&v);
    v.inertia[0][2] = 50.0;   /* not symmetric */
    expect_invalid(&v, "symmetric", NULL);
    valid_vehicle(&v);
    v.inertia[0][0] = 100.0;   /* 100 + 3560 < 3680: no body has these */
    expect_invalid(&v, "triangle", NULL);
    valid_vehicle(&v);
    v.inertia[0][2] = v.inertia[2][0] = 31.0;   /* a small product is fine */
    char err[256];
    assert_int_equal(rs_vehicle_validate(&v, err, sizeof err), 0);
    /* A thin rod's moments 0, 1, 1 break positive definiteness, a flat plate's 1, 1, 2 pass. */
    memset(v.inertia, 0, sizeof v.inertia);
    v.inertia[0][0] = 1.0;
    v.inertia[1][1] = 1.0;
    v.inertia[2][2] = 2.0;
    assert_int_equal(rs_vehicle_validate(&v, err, sizeof err), 0);
}

static void test_validate_parts(void **state)
{
    (void)state;
    rs_vehicle v;
    valid_vehicle(&v);
    snprintf(v.parts[5].name, sizeof v.parts[5].name, "%s", v.parts[1].name);
    expect_invalid(&v, "wheel_fr", "unique");
    valid_vehicle(&v);
    v.parts[6].contact.restitution = 1.5;
    expect_invalid(&v, "roof", "restitution");
    valid_vehicle(&v);
    v.parts[0].contact.duration = 0.0;
    expect_invalid(&v, "wheel_fl", "duration");
    valid_vehicle(&v);
    v.parts[2].contact.friction = -0.1;
    expect_invalid(&v, "wheel_rl", "friction");
    valid_vehicle(&v);
    v.parts[3].contact.sliding_friction = INFINITY;
    expect_invalid(&v, "wheel_rr", "sliding_friction");
    valid_vehicle(&v);
    v.parts[4].half_extents[1] = 0.0;
    expect_invalid(&v, "body", "half extent");
    valid_vehicle(&v);
    v.parts[0].radius = -0.3;
    expect_invalid(&v, "wheel_fl", "radius");
    valid_vehicle(&v);
    v.parts[4].center[0] += 1.0;   /* moved by hand without updating the bounds */
    expect_invalid(&v, "body", "bound_radius");
    rs_vehicle_update_bounds(&v);
    char err[256];
    assert_int_equal(rs_vehicle_validate(&v, err, sizeof err), 0);
    v.part_count = 0;
    expect_invalid(&v, "parts", NULL);
    valid_vehicle(&v);
    v.parts[2].name[0] = '\0';
    expect_invalid(&v, "name", NULL);
}

/* ---- YAML ---------------------------------------------------------------------------------- */

/* What rs_vehicle_load does, from text: parse, optional --set assignments, read, check. */
static int read_text(const char *name, const char *text, const char *const *sets,
                     rs_vehicle *v, char *err, size_t errlen)
{
    rs_config *config = NULL;
    if (rs_config_parse(name, text, &config, err, errlen) != 0)
        return -1;
    for (int i = 0; sets && sets[i]; i++)
        if (rs_config_set(config, sets[i], err, errlen) != 0) {
            rs_config_free(config);
            return -1;
        }
    rs_config_reader reader;
    memset(&reader, 0, sizeof reader);
    reader.config = config;
    int status = rs_vehicle_read(&reader, NULL, v);
    if (status == 0)
        status = rs_config_check_unused(&reader);
    if (status != 0)
        snprintf(err, errlen, "%s", reader.error);
    rs_config_free(config);
    return status;
}

static void read_ok(const char *text, const char *const *sets, rs_vehicle *v)
{
    char err[512] = "";
    int status = read_text("test.yaml", text, sets, v, err, sizeof err);
    if (status != 0)
        print_error("%s\n", err);
    assert_int_equal(status, 0);
}

static void read_fails(const char *text, const char *const *sets, const char *first,
                       const char *second)
{
    rs_vehicle v;
    char err[512] = "";
    assert_int_equal(read_text("test.yaml", text, sets, &v, err, sizeof err), -1);
    assert_contains(err, first);
    if (second)
        assert_contains(err, second);
}

static const char k_template_vehicle[] =
    "name: test SUV\n"
    "mass: 2000 kg\n"
    "gyration: {roll: 0.65 m, pitch: 1.33 m, yaw: 1.35 m}\n"
    "cg_height: 0.697 m\n"
    "cg_behind_front_axle: 1.36 m\n"
    "template:\n"
    "  track: 1.483 m\n"
    "  wheelbase: 2.832 m\n"
    "  tire_radius: 0.36 m\n"
    "  tire_width: 235 mm\n"
    "  overall_length: 4.844 m\n"
    "  overall_width: 1.783 m\n"
    "  overall_height: 1.7145 m\n"
    "  ground_clearance: 0.20 m\n"
    "  beltline_height: 1.08 m\n"   /* line 15 */
    "  roof_width: 1.40 m\n"
    "  roof_length: 2.50 m\n"
    "  roof_rail_radius: 0.10 m\n"
    "  front_overhang: 0.80 m\n"
    "  hood_height: 1.05 m\n";

static void test_yaml_explorer(void **state)
{
    (void)state;
    rs_vehicle v;
    char err[512] = "";
    int status = rs_vehicle_load(CONFIGS "ford-explorer-1998.yaml", &v, err, sizeof err);
    if (status != 0)
        print_error("%s\n", err);
    assert_int_equal(status, 0);
    double mass = 4494.0 * POUND;   /* the paper's 4494 lb test weight */
    assert_close(v.mass, mass, 1e-6);
    double k_roll = 2.12 * FOOT;
    assert_close(v.inertia[0][0], mass * k_roll * k_roll, 1e-9 * v.inertia[0][0]);
    /* NHTSA's Iyy and Izz radii of gyration with the paper's mass. */
    assert_close(v.inertia[1][1], mass * 3561.0 / 2018.0, 1e-3 * v.inertia[1][1]);
    assert_close(v.inertia[2][2], mass * 3682.0 / 2018.0, 1e-3 * v.inertia[2][2]);
    assert_close(v.inertia[0][2], 0.0, 0.0);
    assert_close(v.cg_height, 0.697, 1e-15);
    assert_true(v.from_template);
    assert_close(v.dimensions.track, 1.483, 1e-15);
    assert_close(v.dimensions.wheelbase, 111.5 * INCH, 1e-12);
    assert_close(v.dimensions.overall_height, 67.5 * INCH, 1e-12);
    assert_close(v.dimensions.cg_behind_front_axle, 53.5 * INCH, 1e-12);
    assert_close(find_part(&v, "wheel_fl")->center[1], 0.5 * 1.483, 1e-15);
    assert_close(extent(find_part(&v, "wheel_rr"), 2, -1.0), -0.697, 1e-12);
    assert_null(find_part(&v, "trunk"));
    check_template(&v.dimensions, &v);
    assert_close(find_part(&v, "roof")->contact.restitution, 0.1, 0.0);
    assert_close(find_part(&v, "wheel_fl")->contact.restitution, 0.48, 0.0);
    assert_int_equal(rs_vehicle_validate(&v, err, sizeof err), 0);
    assert_contains(v.name, "Explorer");
}

static void test_yaml_sedan(void **state)
{
    (void)state;
    rs_vehicle v;
    char err[512] = "";
    int status = rs_vehicle_load(CONFIGS "midsize-sedan.yaml", &v, err, sizeof err);
    if (status != 0)
        print_error("%s\n", err);
    assert_int_equal(status, 0);
    assert_close(v.mass, 1583.0, 0.0);
    assert_close(v.inertia[0][0], 588.0, 0.0);
    assert_close(v.inertia[1][1], 2699.0, 0.0);
    assert_close(v.inertia[2][2], 2952.0, 0.0);
    assert_close(v.inertia[0][2], 92.0, 0.0);
    assert_close(v.inertia[2][0], 92.0, 0.0);
    assert_close(v.inertia[0][1], 0.0, 0.0);
    assert_close(v.cg_height, 0.561, 1e-15);
    assert_close(v.dimensions.track, 1.506, 1e-15);
    assert_close(v.dimensions.wheelbase, 107.5 * INCH, 1e-12);
    assert_close(v.dimensions.overall_length, 200.9 * INCH, 1e-12);
    check_template(&v.dimensions, &v);
    /* A sedan: the greenhouse ends well ahead of the rear bumper. */
    assert_true(extent(find_part(&v, "greenhouse"), 0, -1.0) > vehicle_extent(&v, 0, -1.0) + 0.5);
}

static void test_yaml_set_override(void **state)
{
    (void)state;
    rs_vehicle a, b;
    read_ok(k_template_vehicle, NULL, &a);
    const char *const sets[] = {"template.track=1.60 m", "parts.roof.restitution=0.05",
                                "contact.wheel.friction=0.6", "parts.wheel_rr.friction=0.3",
                                NULL};
    read_ok(k_template_vehicle, sets, &b);
    assert_close(find_part(&a, "wheel_fl")->center[1], 0.7415, 1e-15);
    assert_close(find_part(&b, "wheel_fl")->center[1], 0.80, 1e-15);
    assert_close(find_part(&b, "wheel_fr")->center[1], -0.80, 1e-15);
    assert_close(find_part(&b, "roof")->contact.restitution, 0.05, 0.0);
    assert_close(find_part(&b, "greenhouse")->contact.restitution, 0.1, 0.0);
    assert_close(find_part(&b, "wheel_fl")->contact.friction, 0.6, 0.0);
    assert_close(find_part(&b, "wheel_rr")->contact.friction, 0.3, 0.0);
    assert_close(find_part(&b, "wheel_rr")->contact.restitution, 0.48, 0.0);
    /* A misspelled --set path is caught. */
    const char *const typo[] = {"parts.rooof.restitution=0.05", NULL};
    read_fails(k_template_vehicle, typo, "--set", "rooof");
    /* A part the template does not make (an SUV has no trunk) cannot be overridden. */
    const char *const trunk[] = {"parts.trunk.restitution=0.05", NULL};
    read_fails(k_template_vehicle, trunk, "parts.trunk", NULL);
    /* A --set value out of range names its path. */
    const char *const bad[] = {"parts.roof.restitution=1.5", NULL};
    read_fails(k_template_vehicle, bad, "--set parts.roof.restitution", "1.5");
}

/* Under a scenario, the vehicle is a map inside the document: paths start with vehicle. */
static void test_yaml_inside_scenario(void **state)
{
    (void)state;
    char text[2048] = "vehicle:\n";
    const char *line = k_template_vehicle;
    while (*line) {   /* indent every line by two */
        const char *end = strchr(line, '\n');
        strcat(text, "  ");
        strncat(text, line, (size_t)(end - line + 1));
        line = end + 1;
    }
    rs_config *config = NULL;
    char err[512];
    assert_int_equal(rs_config_parse("scenario.yaml", text, &config, err, sizeof err), 0);
    assert_int_equal(rs_config_set(config, "vehicle.parts.roof.restitution=0.1", err, sizeof err),
                     0);
    assert_int_equal(rs_config_set(config, "vehicle.template.track=1.5 m", err, sizeof err), 0);
    rs_config_reader reader;
    memset(&reader, 0, sizeof reader);
    reader.config = config;
    const rs_config_node *node = rs_config_get(&reader, NULL, "vehicle", RS_CONFIG_MAP, true);
    rs_vehicle v;
    assert_int_equal(rs_vehicle_read(&reader, node, &v), 0);
    assert_int_equal(rs_config_check_unused(&reader), 0);
    assert_close(find_part(&v, "wheel_fl")->center[1], 0.75, 1e-15);
    assert_close(find_part(&v, "roof")->contact.restitution, 0.1, 0.0);
    rs_config_free(config);
}

/* text with the first occurrence of `from` replaced by `to`, into out. */
static const char *substitute(char *out, size_t outlen, const char *text, const char *from,
                              const char *to)
{
    const char *at = strstr(text, from);
    assert_non_null(at);
    snprintf(out, outlen, "%.*s%s%s", (int)(at - text), text, to, at + strlen(from));
    return out;
}

static void test_yaml_mass_weight_inertia(void **state)
{
    (void)state;
    rs_vehicle v;
    char text[2048];
    /* weight is a force: mass = W / g. */
    read_ok(substitute(text, sizeof text, k_template_vehicle, "mass: 2000 kg", "weight: 4494 lb"),
            NULL, &v);
    assert_close(v.mass, 4494.0 * POUND, 1e-6);
    assert_close(v.inertia[0][0], v.mass * 0.65 * 0.65, 1e-12 * v.inertia[0][0]);
    read_ok(substitute(text, sizeof text, k_template_vehicle, "mass: 2000 kg", "mass: 4494 lb"),
            NULL, &v);
    assert_close(v.mass, 4494.0 * POUND, 1e-6);
    read_ok(substitute(text, sizeof text, k_template_vehicle, "mass: 2000 kg",
                       "weight: 9.80665 kN"), NULL, &v);
    assert_close(v.mass, 1000.0, 1e-9);
    read_fails(substitute(text, sizeof text, k_template_vehicle, "mass: 2000 kg",
                          "weight: 2000 kg"), NULL, "test.yaml:2: weight", "force");
    /* The tensor form, products in the tensor's symmetric off-diagonal places. */
    read_ok(substitute(text, sizeof text, k_template_vehicle,
                       "gyration: {roll: 0.65 m, pitch: 1.33 m, yaw: 1.35 m}",
                       "inertia: {ixx: 850, iyy: 3560, izz: 3680, ixy: 0, ixz: 31, iyz: 0}"),
            NULL, &v);
    assert_close(v.inertia[0][0], 850.0, 0.0);
    assert_close(v.inertia[1][1], 3560.0, 0.0);
    assert_close(v.inertia[2][2], 3680.0, 0.0);
    assert_close(v.inertia[0][2], 31.0, 0.0);
    assert_close(v.inertia[2][0], 31.0, 0.0);
    /* Both forms at once, and a gyration key missing. */
    char both[2048];
    snprintf(both, sizeof both, "%sinertia: {ixx: 850, iyy: 3560, izz: 3680}\n",
             k_template_vehicle);
    read_fails(both, NULL, "gyration or inertia", NULL);
    read_fails(substitute(text, sizeof text, k_template_vehicle, " yaw: 1.35 m", ""), NULL,
               "gyration", "yaw");
}

static void test_yaml_errors(void **state)
{
    (void)state;
    char text[2048];
    /* Negative mass, with file and line. */
    snprintf(text, sizeof text, "%s", k_template_vehicle);
    memcpy(strstr(text, "2000 kg"), "-200 kg", 7);
    read_fails(text, NULL, "test.yaml:2: mass", "between 1 kg and 100000 kg");
    /* An unknown key names its file and line. */
    snprintf(text, sizeof text, "%scolour: red\n", k_template_vehicle);
    read_fails(text, NULL, "test.yaml:21: unknown key 'colour'", NULL);
    snprintf(text, sizeof text, "%s", k_template_vehicle);
    memcpy(strstr(text, "  tire_width"), "  tyre_width", 12);
    read_fails(text, NULL, "tire_width", NULL);   /* missing, or unknown tyre_width */
    /* Zero track, NaN, a unit of another dimension. */
    snprintf(text, sizeof text, "%s", k_template_vehicle);
    memcpy(strstr(text, "1.483 m"), "0.000 m", 7);
    read_fails(text, NULL, "test.yaml:7: template.track", NULL);
    snprintf(text, sizeof text, "%s", k_template_vehicle);
    memcpy(strstr(text, "1.483 m"), "nan    ", 7);
    read_fails(text, NULL, "template.track", NULL);
    snprintf(text, sizeof text, "%s", k_template_vehicle);
    memcpy(strstr(text, "1.483 m"), "1.4 mph", 7);
    read_fails(text, NULL, "template.track", "length");
    /* Inconsistent dimensions point at the dimension's line. */
    snprintf(text, sizeof text, "%s", k_template_vehicle);
    memcpy(strstr(text, "1.08 m"), "2.10 m", 6);
    read_fails(text, NULL, "test.yaml:15: template.beltline_height", "overall_height");
    /* Gyration that no body has. */
    snprintf(text, sizeof text, "%s", k_template_vehicle);
    memcpy(strstr(text, "0.65 m"), "0.10 m", 6);
    read_fails(text, NULL, "gyration", "triangle");
    /* Both mass and weight; neither. */
    snprintf(text, sizeof text, "weight: 4494 lb\n%s", k_template_vehicle);
    read_fails(text, NULL, "mass or weight", NULL);
    read_fails(substitute(text, sizeof text, k_template_vehicle, "mass: 2000 kg\n", ""), NULL,
               "missing key 'mass' (or 'weight'", NULL);
    /* A tensor that is not positive definite. */
    read_fails("name: x\nmass: 1000 kg\ninertia: {ixx: 500, iyy: 2000, izz: 2200, ixz: 1200}\n"
               "cg_height: 0.5 m\nparts: [{name: b, kind: body, shape: box, center: [0, 0, 0],"
               " half_extents: [2 m, 0.8 m, 0.4 m]}]\n",
               NULL, "test.yaml:3: inertia", "positive definite");
    /* A parts list with a template; a map of overrides without one. */
    snprintf(text, sizeof text, "%sparts: [{name: b}]\n", k_template_vehicle);
    read_fails(text, NULL, "parts", "map from part name");
    read_fails("name: x\nmass: 1000 kg\ngyration: {roll: 0.6 m, pitch: 1.3 m, yaw: 1.3 m}\n"
               "parts: {roof: {restitution: 0.1}}\n",
               NULL, "parts", "list of parts");
    read_fails("name: x\nmass: 1000 kg\ngyration: {roll: 0.6 m, pitch: 1.3 m, yaw: 1.3 m}\n", NULL,
               "template", "parts");
    /* Not a map at all; empty. */
    read_fails("- 1\n- 2\n", NULL, "map", NULL);
}

static const char k_explicit_vehicle[] =
    "name: blocks\n"
    "mass: 1500 kg\n"
    "inertia: {ixx: 500, iyy: 2000, izz: 2200, ixz: 40}\n"
    "contact: {wheel: {restitution: 0.3}}\n"
    "parts:\n"
    "  - {name: body, kind: body, shape: box, center: [0, 0, 0.1 m],"
    " half_extents: [2.2 m, 0.85 m, 0.35 m]}\n"
    "  - {name: lf, kind: wheel, shape: cylinder, center: [1.3 m, 0.75 m, -0.25 m], radius: 12 in,"
    " half_width: 0.1 m, friction: 0.5}\n"
    "  - {name: rf, kind: wheel, shape: cylinder, center: [1.3 m, -0.75 m, -0.25 m], radius: 12 in,"
    " half_width: 0.1 m}\n"
    "  - name: cabin\n"   /* line 9 */
    "    kind: greenhouse\n"
    "    shape: hull\n"
    "    center: [-0.2 m, 0, 0.45 m]\n"
    "    vertices: [[1 m, 0.8 m, 0], [1 m, -0.8 m, 0], [-1 m, 0.8 m, 0], [-1 m, -0.8 m, 0],\n"
    "               [0.5 m, 0.6 m, 0.5 m], [0.5 m, -0.6 m, 0.5 m], [-0.8 m, 0.6 m, 0.5 m],"
    "               [-0.8 m, -0.6 m, 0.5 m]]\n"
    "    restitution: 0.05\n";

static void test_yaml_explicit_parts(void **state)
{
    (void)state;
    rs_vehicle v;
    read_ok(k_explicit_vehicle, NULL, &v);
    assert_false(v.from_template);
    assert_int_equal(v.part_count, 4);
    assert_close(v.inertia[0][2], 40.0, 0.0);
    const rs_part *lf = find_part(&v, "lf"), *rf = find_part(&v, "rf");
    assert_close(lf->radius, 12 * INCH, 1e-15);
    assert_close(lf->contact.friction, 0.5, 0.0);
    assert_close(lf->contact.restitution, 0.3, 0.0);   /* contact.wheel */
    assert_close(rf->contact.friction, 0.45, 0.0);     /* the wheel default */
    const rs_part *cabin = find_part(&v, "cabin");
    assert_int_equal(cabin->vertex_count, 8);
    assert_close(cabin->vertices[4][2], 0.95, 1e-15);   /* centre added */
    assert_close(cabin->vertices[0][0], 0.8, 1e-15);
    assert_close(cabin->contact.restitution, 0.05, 0.0);
    assert_close(cabin->contact.friction, 0.2, 0.0);
    assert_true(cabin->bound_radius > 0.0 && v.bound_radius >= cabin->bound_radius);
    /* Without cg_height the vehicle rests on its lowest point: the wheels, 0.25 + 0.3048 down. */
    assert_close(v.cg_height, 0.25 + 12 * INCH, 1e-12);
    char text[2048];
    snprintf(text, sizeof text, "cg_height: 0.6 m\n%s", k_explicit_vehicle);
    read_ok(text, NULL, &v);
    assert_close(v.cg_height, 0.6, 0.0);
    /* cg_behind_front_axle means nothing without a template. */
    snprintf(text, sizeof text, "cg_behind_front_axle: 1.2 m\n%s", k_explicit_vehicle);
    read_fails(text, NULL, "unknown key 'cg_behind_front_axle'", NULL);
    /* A box given a radius instead of half extents. */
    snprintf(text, sizeof text, "%s", k_explicit_vehicle);
    memcpy(strstr(text, "half_extents: [2.2 m, 0.85 m, 0.35 m]}"),
           "radius: 2.2 m}                        ", 38);
    read_fails(text, NULL, "half_extents", NULL);
}

static void test_yaml_explicit_errors(void **state)
{
    (void)state;
    char text[2048];
    /* A non-convex hull: pull a top vertex inside, the error at the part's line. */
    snprintf(text, sizeof text, "%s", k_explicit_vehicle);
    memcpy(strstr(text, "[0.5 m, 0.6 m, 0.5 m]"), "[0.0 m, 0.0 m, 0.1 m]", 21);
    read_fails(text, NULL, "test.yaml:9: parts.3", "'cabin'");
    read_fails(text, NULL, "convex", NULL);
    /* Coplanar. */
    snprintf(text, sizeof text, "%s", k_explicit_vehicle);
    for (char *p = strstr(text, "vertices"); (p = strstr(p, ", 0.5 m]")) != NULL;)
        memcpy(p, ", 0.0 m]", 8);
    read_fails(text, NULL, "cabin", "coplanar");
    /* Duplicate names. */
    snprintf(text, sizeof text, "%s", k_explicit_vehicle);
    memcpy(strstr(text, "name: rf"), "name: lf", 8);
    read_fails(text, NULL, "test.yaml:8: parts.2.name", "unique");
    /* Bad shape, kind, vector, negative size. */
    snprintf(text, sizeof text, "%s", k_explicit_vehicle);
    memcpy(strstr(text, "shape: box"), "shape: bx ", 10);
    read_fails(text, NULL, "parts.0.shape", "box, cylinder, hull");
    snprintf(text, sizeof text, "%s", k_explicit_vehicle);
    memcpy(strstr(text, "kind: body"), "kind: bdy ", 10);
    read_fails(text, NULL, "parts.0.kind", "greenhouse");
    snprintf(text, sizeof text, "%s", k_explicit_vehicle);
    memcpy(strstr(text, "[2.2 m, 0.85 m, 0.35 m]"), "[2.2 m, 0.85 m]        ", 23);
    read_fails(text, NULL, "parts.0.half_extents", "[x, y, z]");
    snprintf(text, sizeof text, "%s", k_explicit_vehicle);
    memcpy(strstr(text, "[2.2 m, 0.85 m, 0.35 m]"), "[2.2 m, -0.8 m, 0.35 m]", 23);
    read_fails(text, NULL, "parts.0.half_extents.1", "> 0");
    snprintf(text, sizeof text, "%s", k_explicit_vehicle);
    memcpy(strstr(text, "radius: 12 in"), "radius: -1 in", 13);
    read_fails(text, NULL, "parts.1.radius", NULL);
    snprintf(text, sizeof text, "%s", k_explicit_vehicle);
    memcpy(strstr(text, "restitution: 0.05"), "restitution: 1.05", 17);
    read_fails(text, NULL, "parts.3.restitution", NULL);
    snprintf(text, sizeof text, "%s", k_explicit_vehicle);
    memcpy(strstr(text, "{restitution: 0.3}"), "{duration: -3 ms }", 18);
    read_fails(text, NULL, "contact.wheel.duration", NULL);
}

/* rs_vehicle_load on files: a malformed one and an unknown key name the file and line. */
static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void test_yaml_load_files(void **state)
{
    (void)state;
    char dir[] = "/tmp/rollsim-vehicle-XXXXXX";
    assert_non_null(mkdtemp(dir));
    char path[256], err[512];
    rs_vehicle v;
    snprintf(path, sizeof path, "%s/broken.yaml", dir);
    write_file(path, "name: x\nmass: [1, 2\ngyration: {roll: 1\n");
    assert_int_equal(rs_vehicle_load(path, &v, err, sizeof err), -1);
    assert_contains(err, "broken.yaml");
    char text[2048];
    snprintf(text, sizeof text, "%s  colour: red\n", k_template_vehicle);
    snprintf(path, sizeof path, "%s/unknown.yaml", dir);
    write_file(path, text);
    assert_int_equal(rs_vehicle_load(path, &v, err, sizeof err), -1);
    assert_contains(err, "unknown.yaml:21: unknown key 'template.colour'");
    snprintf(path, sizeof path, "%s/missing.yaml", dir);
    assert_int_equal(rs_vehicle_load(path, &v, err, sizeof err), -1);
    assert_contains(err, "missing.yaml");
    snprintf(path, sizeof path, "%s/ok.yaml", dir);
    write_file(path, k_template_vehicle);
    assert_int_equal(rs_vehicle_load(path, &v, err, sizeof err), 0);
    unlink(path);
    unlink(strcat(strcpy(path, dir), "/broken.yaml"));
    unlink(strcat(strcpy(path, dir), "/unknown.yaml"));
    rmdir(dir);
}

/* ---- the shipped vehicles ------------------------------------------------------------------ */

/* The principal moments of a symmetric tensor, ascending: the trigonometric solution of its
 * characteristic cubic (independent of vehicle/validate.c's). */
static void principal_moments(const double m[3][3], double out[3])
{
    double off = m[0][1] * m[0][1] + m[0][2] * m[0][2] + m[1][2] * m[1][2];
    double q = (m[0][0] + m[1][1] + m[2][2]) / 3.0;
    if (off == 0.0) {
        for (int i = 0; i < 3; i++)
            out[i] = m[i][i];
    } else {
        double p = sqrt(((m[0][0] - q) * (m[0][0] - q) + (m[1][1] - q) * (m[1][1] - q) +
                         (m[2][2] - q) * (m[2][2] - q) + 2.0 * off) / 6.0);
        double b[3][3];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                b[i][j] = (m[i][j] - (i == j ? q : 0.0)) / p;
        double r = 0.5 * (b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1]) -
                          b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0]) +
                          b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0]));
        double phi = acos(fmax(-1.0, fmin(1.0, r))) / 3.0;
        out[2] = q + 2.0 * p * cos(phi);
        out[0] = q + 2.0 * p * cos(phi + 2.0 * M_PI / 3.0);
        out[1] = 3.0 * q - out[0] - out[2];
    }
    for (int i = 0; i < 2; i++)   /* ascending */
        for (int j = 0; j < 2 - i; j++)
            if (out[j] > out[j + 1]) {
                double t = out[j];
                out[j] = out[j + 1];
                out[j + 1] = t;
            }
}

static bool is_yaml_file(const char *name)
{
    size_t n = strlen(name);
    return n > 5 && strcmp(name + n - 5, ".yaml") == 0;
}

/* value in [lo, hi], naming the file and quantity on failure. */
static void assert_between(const char *file, const char *what, double value, double lo,
                            double hi)
{
    if (!(value >= lo && value <= hi)) {
        print_error("%s: %s %.4g is outside [%g, %g]\n", file, what, value, lo, hi);
        fail();
    }
}

/* Every file in configs/vehicles (listed at run time, so a new one is checked without editing
 * this test) reads and is a plausible light vehicle. */
static void test_yaml_every_shipped_vehicle(void **state)
{
    (void)state;
    DIR *dir = opendir(CONFIGS);
    if (dir == NULL)
        print_error("cannot list %s\n", CONFIGS);
    assert_non_null(dir);
    int count = 0;
    const struct dirent *entry;
    while ((entry = readdir(dir)) != NULL) {
        if (!is_yaml_file(entry->d_name))
            continue;
        char path[1024], err[512] = "";
        snprintf(path, sizeof path, "%s%s", CONFIGS, entry->d_name);
        rs_vehicle v;
        int status = rs_vehicle_load(path, &v, err, sizeof err);
        if (status != 0)
            print_error("%s\n", err);
        assert_int_equal(status, 0);
        const char *file = entry->d_name;
        /* From a small car to a full-size SUV or pickup. */
        assert_between(file, "mass [kg]", v.mass, 700.0, 4000.0);
        double moment[3];
        principal_moments((const double(*)[3])v.inertia, moment);
        if (!(moment[0] > 0.0 && moment[0] + moment[1] >= moment[2])) {
            print_error("%s: principal moments %g, %g, %g kg m^2 are not positive or break the "
                        "triangle inequality\n", file, moment[0], moment[1], moment[2]);
            fail();
        }
        assert_between(file, "cg_height [m]", v.cg_height, 0.4, 1.0);
        /* The static stability factor needs the track: every shipped vehicle is a template. */
        if (!v.from_template)
            print_error("%s: not a template vehicle, so no track for its SSF\n", file);
        assert_true(v.from_template);
        /* NHTSA's published SSF ratings of light vehicles span about 1.0 (tall SUVs and pickups)
         * to 1.5 (low cars); 0.95 to 1.6 leaves a margin on both sides. */
        assert_between(file, "SSF track / (2 cg_height)",
                        v.dimensions.track / (2.0 * v.cg_height), 0.95, 1.6);
        count++;
    }
    closedir(dir);
    /* SUVs, pickups and cars: at least the seven of README.md. */
    if (count < 7)
        print_error("%d vehicle files in %s, expected at least 7\n", count, CONFIGS);
    assert_true(count >= 7);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_kind_names),
        cmocka_unit_test(test_default_contact),
        cmocka_unit_test(test_box_support),
        cmocka_unit_test(test_cylinder_support),
        cmocka_unit_test(test_hull_support),
        cmocka_unit_test(test_points),
        cmocka_unit_test(test_bound_radius),
        cmocka_unit_test(test_template_suv),
        cmocka_unit_test(test_template_sedan),
        cmocka_unit_test(test_template_sills),
        cmocka_unit_test(test_template_track_moves_wheels),
        cmocka_unit_test(test_template_every_dimension_matters),
        cmocka_unit_test(test_template_sweeps_stay_valid),
        cmocka_unit_test(test_template_roof_rails),
        cmocka_unit_test(test_template_rejects_inconsistent),
        cmocka_unit_test(test_validate_hulls),
        cmocka_unit_test(test_validate_mass_and_inertia),
        cmocka_unit_test(test_validate_parts),
        cmocka_unit_test(test_yaml_explorer),
        cmocka_unit_test(test_yaml_sedan),
        cmocka_unit_test(test_yaml_set_override),
        cmocka_unit_test(test_yaml_inside_scenario),
        cmocka_unit_test(test_yaml_mass_weight_inertia),
        cmocka_unit_test(test_yaml_errors),
        cmocka_unit_test(test_yaml_explicit_parts),
        cmocka_unit_test(test_yaml_explicit_errors),
        cmocka_unit_test(test_yaml_load_files),
        cmocka_unit_test(test_yaml_every_shipped_vehicle),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
