/* The free-body step (sim/free_body.h) against ODE's dWorldStep, bit for bit: the orientation and
 * angular velocity of a jointless body set up as rollsim's flight body is (sim/rollover.c
 * create_world), over random orientations, angular velocities up to 30 rad/s and steps from
 * 1 us to 50 ms, for the inertias of configs/vehicles/ and random valid ones. */
#include "sim/free_body.h"

#include <dirent.h>
#include <stdbool.h>
#include <stdint.h>
#include <string.h>

#include "sim/base/vec3.h"
#include "sim/rollover.h"
#include "vehicle/vehicle.h"
#include "tests/test_helpers.h"

#define VEHICLES ROLLSIM_CONFIGS "/vehicles/"
#define RANDOM_INERTIAS 40
#define STATES_PER_BODY 3000
#define CHAINED_STEPS 400
#define MAX_ANGULAR_SPEED 30.0

/* ---- a reproducible random stream (splitmix64) ------------------------------------------- */

static uint64_t next_random(uint64_t *seed)
{
    uint64_t z = (*seed += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

static double uniform(uint64_t *seed, double lo, double hi)
{
    return lo + (hi - lo) * (double)(next_random(seed) >> 11) * 0x1.0p-53;
}

/* A unit quaternion up to a rounding or two, sometimes off unit length by more, as a state's
 * orientation can be: dBodySetQuaternion normalises it, and so must the step. */
static void random_orientation(uint64_t *seed, double q[4])
{
    double n2;
    do {
        for (int i = 0; i < 4; i++) q[i] = uniform(seed, -1.0, 1.0);
        n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    } while (n2 < 1e-3 || n2 > 1.0);
    double scale = 1.0 / sqrt(n2);
    if (next_random(seed) % 4 == 0) scale *= 1.0 + uniform(seed, -1e-9, 1e-9);
    for (int i = 0; i < 4; i++) q[i] *= scale;
    if (next_random(seed) % 50 == 0) q[0] = 1.0, q[1] = q[2] = q[3] = 0.0;   /* upright */
}

/* Up to 30 rad/s in any direction; some exactly still, some slow enough for the series of sinc. */
static void random_angular_velocity(uint64_t *seed, double h, double w[3])
{
    double speed = MAX_ANGULAR_SPEED * uniform(seed, 0.0, 1.0);
    unsigned kind = (unsigned)(next_random(seed) % 20);
    if (kind == 0) speed = 0.0;
    else if (kind == 1) speed = uniform(seed, 0.0, 2e-4 / h);   /* |w| h / 2 about 1e-4 */
    double d[3], n;
    do {
        for (int i = 0; i < 3; i++) d[i] = uniform(seed, -1.0, 1.0);
        n = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    } while (n < 1e-3 || n > 1.0);
    for (int i = 0; i < 3; i++) w[i] = speed * d[i] / n;
}

/* Log-uniform in [1 us, 50 ms]. */
static double random_step(uint64_t *seed)
{
    return 1e-6 * pow(0.05 / 1e-6, uniform(seed, 0.0, 1.0));
}

/* ---- the ODE body, as sim/rollover.c sets up the vehicle's ------------------------------- */

typedef struct ode_body {
    dWorldID world;
    dBodyID body;
} ode_body;

static ode_body ode_body_create(const dMass *mass, int gyroscopic)
{
    ode_body o;
    o.world = dWorldCreate();
    dWorldSetGravity(o.world, 0, 0, 0);
    o.body = dBodyCreate(o.world);
    dBodySetMass(o.body, mass);
    dBodySetGyroscopicMode(o.body, gyroscopic);
    dBodySetFiniteRotationMode(o.body, 1);
    dBodySetFiniteRotationAxis(o.body, 0, 0, 0);
    dBodySetAutoDisableFlag(o.body, 0);
    dBodySetDamping(o.body, 0, 0);
    return o;
}

/* dWorldStep from (q, w): the body's new quaternion and angular velocity. */
static void ode_step(ode_body *o, const double q[4], const double w[3], double h, double q_out[4],
                     double w_out[3])
{
    dQuaternion quat = {q[0], q[1], q[2], q[3]};
    dBodySetPosition(o->body, 1.0, -2.0, 3.0);
    dBodySetLinearVel(o->body, 4.0, 0.5, -6.0);
    dBodySetQuaternion(o->body, quat);
    dBodySetAngularVel(o->body, w[0], w[1], w[2]);
    assert_int_equal(dWorldStep(o->world, h), 1);
    memcpy(q_out, dBodyGetQuaternion(o->body), 4 * sizeof(double));
    memcpy(w_out, dBodyGetAngularVel(o->body), 3 * sizeof(double));
}

/* ---- the comparison ---------------------------------------------------------------------- */

static bool same_bits(const double *a, const double *b, int n)
{
    return memcmp(a, b, (size_t)n * sizeof(double)) == 0;
}

/* One step both ways; on a difference, the case in full (hexadecimal floats) and a failure. */
static void assert_same_step(const char *what, const rs_free_body *fb, ode_body *o,
                             const double q[4], const double w[3], double h, double q_out[4],
                             double w_out[3])
{
    double q_ode[4], w_ode[3];
    ode_step(o, q, w, h, q_ode, w_ode);
    rs_free_body_turn(fb, q, w, h, q_out, w_out);
    if (same_bits(q_out, q_ode, 4) && same_bits(w_out, w_ode, 3)) return;
    print_error("%s: h = %a, q = (%a, %a, %a, %a), w = (%a, %a, %a)\n", what, h, q[0], q[1], q[2],
                q[3], w[0], w[1], w[2]);
    for (int i = 0; i < 4; i++) print_error("  q[%d]: %a, ODE %a\n", i, q_out[i], q_ode[i]);
    for (int i = 0; i < 3; i++) print_error("  w[%d]: %a, ODE %a\n", i, w_out[i], w_ode[i]);
    fail();
}

static void mass_of(double mass, const double I[3][3], dMass *m)
{
    dMassSetParameters(m, mass, 0, 0, 0, I[0][0], I[1][1], I[2][2], I[0][1], I[0][2], I[1][2]);
}

/* Random states, and a chain of steps each from the last (the flight's own sequence: each step's
 * quaternion goes through dBodySetQuaternion again). */
static void compare_body(const char *what, const dMass *mass, uint64_t seed)
{
    rs_free_body fb;
    rs_free_body_init(&fb, mass);
    ode_body o = ode_body_create(mass, 1);
    double q[4], w[3], q_out[4], w_out[3];
    for (int i = 0; i < STATES_PER_BODY; i++) {
        double h = random_step(&seed);
        random_orientation(&seed, q);
        random_angular_velocity(&seed, h, w);
        assert_same_step(what, &fb, &o, q, w, h, q_out, w_out);
    }
    random_orientation(&seed, q);
    random_angular_velocity(&seed, 0.01, w);
    for (int i = 0; i < CHAINED_STEPS; i++) {
        double h = random_step(&seed);
        assert_same_step(what, &fb, &o, q, w, h, q_out, w_out);
        memcpy(q, q_out, sizeof q);
        memcpy(w, w_out, sizeof w);
    }
    dWorldDestroy(o.world);
}

/* A valid inertia: principal moments obeying the triangle inequality, turned at random. */
static void random_inertia(uint64_t *seed, double I[3][3])
{
    double a = uniform(seed, 100.0, 6000.0), b = uniform(seed, 100.0, 6000.0);
    /* c strictly inside (|a - b|, a + b), kept 1 % of the span from either end. */
    double c = uniform(seed, fabs(a - b), a + b) * 0.98 + 0.01 * (fabs(a - b) + a + b);
    double q[4], R[9];
    random_orientation(seed, q);
    rs_quat_to_matrix(q, R);
    const double moments[3] = {a, b, c};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            I[i][j] = 0.0;
            for (int k = 0; k < 3; k++) I[i][j] += R[3 * i + k] * moments[k] * R[3 * j + k];
        }
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < i; j++) I[i][j] = I[j][i];
}

static int setup(void **state)
{
    (void)state;
    rs_sim_init();
    rs_sim_thread_init();
    return 0;
}

static void test_shipped_vehicles_match_ode(void **state)
{
    (void)state;
    DIR *dir = opendir(VEHICLES);
    assert_non_null(dir);
    int count = 0;
    uint64_t seed = 0x5eed0f11647ull;
    for (struct dirent *e; (e = readdir(dir)) != NULL;) {
        size_t n = strlen(e->d_name);
        if (n < 6 || strcmp(e->d_name + n - 5, ".yaml") != 0) continue;
        char path[512], err[512] = "";
        snprintf(path, sizeof path, "%s%s", VEHICLES, e->d_name);
        rs_vehicle v;
        int status = rs_vehicle_load(path, &v, err, sizeof err);
        if (status != 0) print_error("%s: %s\n", path, err);
        assert_int_equal(status, 0);
        dMass mass;
        mass_of(v.mass, v.inertia, &mass);
        compare_body(e->d_name, &mass, seed + (uint64_t)count);
        count++;
    }
    closedir(dir);
    assert_true(count >= 7);
}

static void test_random_inertias_match_ode(void **state)
{
    (void)state;
    uint64_t seed = 0x1e47a5ull;
    for (int i = 0; i < RANDOM_INERTIAS; i++) {
        double I[3][3];
        random_inertia(&seed, I);
        dMass mass;
        mass_of(uniform(&seed, 500.0, 4000.0), I, &mass);
        char what[64];
        snprintf(what, sizeof what, "random inertia %d", i);
        compare_body(what, &mass, next_random(&seed));
    }
}

/* The comparison is sharp enough to see what the step is made of: ODE without the gyroscopic
 * term differs from it in the last bits of nearly every fast step of an asymmetric body, and a
 * step one ulp longer changes the orientation's bits too. */
static void test_comparison_sees_the_last_bits(void **state)
{
    (void)state;
    const double I[3][3] = {{900.0, 0.0, 40.0}, {0.0, 3300.0, 0.0}, {40.0, 0.0, 3500.0}};
    dMass mass;
    mass_of(2000.0, I, &mass);
    rs_free_body fb;
    rs_free_body_init(&fb, &mass);
    ode_body plain = ode_body_create(&mass, 0);
    uint64_t seed = 42;
    int differ_gyroscopic = 0, differ_ulp = 0, cases = 200;
    for (int i = 0; i < cases; i++) {
        double q[4], w[3], q_out[4], w_out[3], q_ode[4], w_ode[3], q_ulp[4], w_ulp[3];
        double h = uniform(&seed, 0.005, 0.05);
        random_orientation(&seed, q);
        do random_angular_velocity(&seed, h, w);
        while (sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) < 5.0);
        rs_free_body_turn(&fb, q, w, h, q_out, w_out);
        ode_step(&plain, q, w, h, q_ode, w_ode);
        differ_gyroscopic += !same_bits(w_out, w_ode, 3);
        rs_free_body_turn(&fb, q, w, nextafter(h, 1.0), q_ulp, w_ulp);
        differ_ulp += !same_bits(q_out, q_ulp, 4);
    }
    dWorldDestroy(plain.world);
    assert_true(differ_gyroscopic >= cases * 9 / 10);
    assert_true(differ_ulp >= cases / 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shipped_vehicles_match_ode),
        cmocka_unit_test(test_random_inertias_match_ode),
        cmocka_unit_test(test_comparison_sees_the_last_bits),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
