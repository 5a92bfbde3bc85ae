/* rollsim's contact step for one body (sim/contact_solver.h) against the physics it must make and
 * against ODE 0.16.2's dWorldStep of the same body and contact joints, set up as sim/rollover.c
 * and sim/contact.c set up theirs (gravity, no surface layer, the maximum correcting velocity,
 * gyroscopic and finite rotation; dContactApprox1 with the soft ERP and CFM of the spring and
 * damper). A 2 t box, 4.6 x 1.8 x 1.0 m, on points at corners of its bottom face. */
#include "sim/contact_solver.h"

#include <stdbool.h>
#include <stdint.h>
#include <string.h>

#include "sim/base/vec3.h"
#include "sim/rollover.h"
#include "tests/scenario_helpers.h"
#include "tests/test_helpers.h"

#define MASS 2000.0
#define GRAVITY 9.80665
#define STEP 0.01
#define STIFFNESS 1.0e6   /* the default contact_stiffness and contact_damping (sim/scenario.c) */
#define DAMPING 4.5e4
#define CORRECTION_SPEED 0.1
#define HALF_HEIGHT 0.5

static const double box_inertia[3][3] = {{700.0, 0.0, -40.0}, {0.0, 3300.0, 0.0},
                                         {-40.0, 0.0, 3600.0}};

static int setup(void **state)
{
    (void)state;
    rs_sim_init();
    rs_sim_thread_init();
    return 0;
}

static void box_mass(dMass *m)
{
    const double (*I)[3] = box_inertia;
    dMassSetParameters(m, MASS, 0, 0, 0, I[0][0], I[1][1], I[2][2], I[0][1], I[0][2], I[1][2]);
}

/* The box as the run's body is made (sim/rollover.c create_world). */
static rs_free_body box_body(void)
{
    dMass mass;
    box_mass(&mass);
    rs_free_body body;
    rs_free_body_init(&body, &mass);
    return body;
}

/* A problem for the box and the points it holds. */
typedef struct box_case {
    rs_contact_problem p;
    rs_contact_solver_point points[8];
} box_case;

/* The box in state (x, q, v, w), no points yet, with the default soft contact. */
static void box_problem(box_case *b, const rs_free_body *body, const double x[3],
                        const double q[4], const double v[3], const double w[3])
{
    rs_contact_problem *p = &b->p;
    *p = rs_default_contact_problem();
    p->body = body;
    p->mass = MASS;
    p->gravity = GRAVITY;
    p->step = STEP;
    memcpy(p->state.position, x, sizeof p->state.position);
    memcpy(p->state.orientation, q, sizeof p->state.orientation);
    memcpy(p->state.velocity, v, sizeof p->state.velocity);
    memcpy(p->state.angular_velocity, w, sizeof p->state.angular_velocity);
    p->normal_erp = STEP * STIFFNESS / (STEP * STIFFNESS + DAMPING);
    p->normal_cfm = 1.0 / (STEP * STIFFNESS + DAMPING);
    p->max_correcting_speed = CORRECTION_SPEED;
    p->points = b->points;
}

/* A point of the level ground under the body-frame point `corner` of the problem's pose. */
static void add_ground_point(box_case *b, const double corner[3], double mu)
{
    rs_contact_problem *p = &b->p;
    double R[9], arm[3];
    rs_quat_to_matrix(p->state.orientation, R);
    rs_rotate(R, corner, arm);
    rs_contact_solver_point *cp = &b->points[p->point_count++];
    memset(cp, 0, sizeof *cp);
    rs_scale_add(p->state.position, 1.0, arm, cp->position);
    cp->normal[2] = 1.0;
    cp->depth = -cp->position[2];
    cp->friction = mu;
}

/* The four corners of the bottom face at x = front and -rear, y = +-0.9. */
static void add_corners(box_case *b, double front, double rear, double mu)
{
    const double corners[4][3] = {{front, 0.9, -HALF_HEIGHT}, {front, -0.9, -HALF_HEIGHT},
                                  {-rear, 0.9, -HALF_HEIGHT}, {-rear, -0.9, -HALF_HEIGHT}};
    for (int i = 0; i < 4; i++) add_ground_point(b, corners[i], mu);
}

/* ---- ODE's step of the same problem ------------------------------------------------------ */

/* With one_row_when_sliding, a point sliding faster than 0.1 m/s gets one friction row along
 * its slip, as sim/contact.c's add_contact_joint gives it; else ODE's two-row pyramid. */
static void ode_step(const rs_contact_problem *p, bool one_row_when_sliding, rs_contact_solution *s)
{
    dWorldID world = dWorldCreate();
    dWorldSetGravity(world, 0, 0, -p->gravity);
    dWorldSetContactSurfaceLayer(world, 0.0);
    dWorldSetContactMaxCorrectingVel(world, p->max_correcting_speed);
    dBodyID body = dBodyCreate(world);
    dMass mass;
    box_mass(&mass);
    dBodySetMass(body, &mass);
    dBodySetGyroscopicMode(body, 1);
    dBodySetFiniteRotationMode(body, 1);
    dBodySetFiniteRotationAxis(body, 0, 0, 0);
    dBodySetAutoDisableFlag(body, 0);
    dBodySetDamping(body, 0, 0);
    const rs_body_state *from = &p->state;
    dQuaternion q = {from->orientation[0], from->orientation[1], from->orientation[2],
                     from->orientation[3]};
    dBodySetPosition(body, from->position[0], from->position[1], from->position[2]);
    dBodySetQuaternion(body, q);
    dBodySetLinearVel(body, from->velocity[0], from->velocity[1], from->velocity[2]);
    dBodySetAngularVel(body, from->angular_velocity[0], from->angular_velocity[1],
                       from->angular_velocity[2]);
    dJointGroupID joints = dJointGroupCreate(0);
    dJointFeedback feedback[RS_CONTACT_SOLVER_MAX_POINTS];
    for (int i = 0; i < p->point_count; i++) {
        const rs_contact_solver_point *cp = &p->points[i];
        dContact contact;
        memset(&contact, 0, sizeof contact);
        contact.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
        contact.surface.mu = cp->friction;
        contact.surface.soft_erp = p->normal_erp;
        contact.surface.soft_cfm = p->normal_cfm;
        double arm[3], spin[3], slip[3];
        rs_sub(cp->position, from->position, arm);
        rs_cross(from->angular_velocity, arm, spin);
        rs_scale_add(from->velocity, 1.0, spin, slip);
        rs_scale_add(slip, -rs_dot(slip, cp->normal), cp->normal, slip);
        if (one_row_when_sliding && rs_norm(slip) > 0.1 && rs_normalize(slip) == 0) {
            contact.surface.mode |= dContactMu2 | dContactFDir1;
            for (int k = 0; k < 3; k++) contact.fdir1[k] = slip[k];
        }
        for (int k = 0; k < 3; k++) {
            contact.geom.pos[k] = cp->position[k];
            contact.geom.normal[k] = cp->normal[k];
        }
        contact.geom.depth = cp->depth;
        dJointID joint = dJointCreateContact(world, joints, &contact);
        dJointAttach(joint, body, 0);
        dJointSetFeedback(joint, &feedback[i]);
    }
    assert_int_equal(dWorldStep(world, p->step), 1);
    rs_body_state *to = &s->state;
    to->time = from->time + p->step;
    memcpy(to->position, dBodyGetPosition(body), sizeof to->position);
    memcpy(to->orientation, dBodyGetQuaternion(body), sizeof to->orientation);
    memcpy(to->velocity, dBodyGetLinearVel(body), sizeof to->velocity);
    memcpy(to->angular_velocity, dBodyGetAngularVel(body), sizeof to->angular_velocity);
    for (int i = 0; i < p->point_count; i++) {
        memcpy(s->force[i], feedback[i].f1, sizeof s->force[i]);
        memcpy(s->torque[i], feedback[i].t1, sizeof s->torque[i]);
    }
    dJointGroupDestroy(joints);
    dWorldDestroy(world);
}

static void solve_ok(const rs_contact_problem *p, rs_contact_solution *s)
{
    assert_int_equal(rs_contact_solve(p, s), 0);
    if (!s->converged) fail_msg("not converged in %d sweeps (%g m/s)", s->sweeps, s->change);
}

/* The problem's state moved to the solution's, the points to follow (rebuilt by the caller). */
static void advance(box_case *b, const rs_contact_solution *s)
{
    b->p.state = s->state;
    b->p.point_count = 0;
}

/* |F_t| / (mu N) of point i of a solution, N its normal force. */
static double cone_ratio(const rs_contact_problem *p, const rs_contact_solution *s, int i,
                         double *normal)
{
    const double *n = p->points[i].normal, *f = s->force[i];
    double fn = rs_dot(f, n), ft[3];
    rs_scale_add(f, -fn, n, ft);
    *normal = fn;
    return rs_norm(ft) / (p->points[i].friction * fn);
}

/* Point i's slip after the step: its tangential velocity then, J_t v+ (the arm the step
 * started from). */
static void slip_after(const rs_contact_problem *p, const rs_contact_solution *s, int i,
                       double slip[3])
{
    const rs_contact_solver_point *cp = &p->points[i];
    double arm[3], spin[3];
    rs_sub(cp->position, p->state.position, arm);
    rs_cross(s->state.angular_velocity, arm, spin);
    rs_scale_add(s->state.velocity, 1.0, spin, slip);
    rs_scale_add(slip, -rs_dot(slip, cp->normal), cp->normal, slip);
}

/* The angle between point i's friction force and the opposite of its slip after the step, rad;
 * 0 where it holds (slips under 1 mm/s). */
static double against_the_slip(const rs_contact_problem *p, const rs_contact_solution *s, int i)
{
    const rs_contact_solver_point *cp = &p->points[i];
    double slip[3], ft[3];
    slip_after(p, s, i, slip);
    rs_scale_add(s->force[i], -rs_dot(s->force[i], cp->normal), cp->normal, ft);
    if (rs_norm(slip) < 1e-3) return 0.0;
    double cosine = -rs_dot(slip, ft) / (rs_norm(slip) * rs_norm(ft));
    return acos(fmin(1.0, cosine));
}

/* ---- the tests --------------------------------------------------------------------------- */

/* ODE's world CFM, which its friction rows keep, is what the solver's default says it is. */
static void test_friction_rows_keep_odes_world_cfm(void **state)
{
    (void)state;
    dWorldID world = dWorldCreate();
    assert_true(dWorldGetCFM(world) == RS_ODE_WORLD_CFM);
    assert_true(rs_default_contact_problem().friction_cfm == RS_ODE_WORLD_CFM);
    dWorldDestroy(world);
}

/* No points: the free body's step with gravity as sim/flight.c makes it (rs_free_body_turn and
 * the exact parabola), bit for bit, over tumbling states and steps of 1 to 20 ms. */
static void test_no_points_is_the_free_body_step(void **state)
{
    (void)state;
    rs_free_body body = box_body();
    for (int i = 0; i < 200; i++) {
        double a = 0.37 * i, h = 1e-3 * (1 + i % 20);
        double q[4] = {cos(a), sin(a) * 0.6, sin(a) * 0.48, sin(a) * 0.64};
        double x[3] = {0.1 * i, -2.0, 1.2}, v[3] = {13.0, -0.5 * i, 1.0 - 0.1 * i};
        double w[3] = {-4.0 + 0.05 * i, 1.5, 0.02 * i};
        box_case b;
        box_problem(&b, &body, x, q, v, w);
        b.p.step = h;
        rs_contact_solution s;
        solve_ok(&b.p, &s);
        double q_free[4], w_free[3], x_free[3], v_free[3];
        rs_free_body_turn(&body, q, w, h, q_free, w_free);
        for (int k = 0; k < 3; k++) {   /* sim/flight.c's step, as it was written there */
            x_free[k] = x[k] + v[k] * h;
            v_free[k] = v[k];
        }
        x_free[2] -= 0.5 * GRAVITY * h * h;
        v_free[2] -= GRAVITY * h;
        assert_memory_equal(s.state.orientation, q_free, sizeof q_free);
        assert_memory_equal(s.state.angular_velocity, w_free, sizeof w_free);
        assert_memory_equal(s.state.position, x_free, sizeof x_free);
        assert_memory_equal(s.state.velocity, v_free, sizeof v_free);
        rs_body_state fallen;   /* and sim/flight.c's step now */
        rs_free_body_fall(&body, &b.p.state, GRAVITY, h, &fallen);
        assert_memory_equal(&s.state, &fallen, sizeof fallen);
        assert_true(s.state.orientation[1] != q[1]);   /* it did turn */
    }
}

/* Frictionless points: the normal rows alone, whose solution is unique, agree with ODE's LCP to
 * the solver's tolerance: the rows, their soft terms, the correction cap (one point 0.2 m deep)
 * and the update are ODE's. A tilted, spinning box. */
static void test_frictionless_step_is_odes(void **state)
{
    (void)state;
    rs_free_body body = box_body();
    double x[3] = {0.0, 0.0, 0.45}, q[4] = {0.995, 0.06, -0.08, 0.01};
    double v[3] = {2.0, -1.0, -0.8}, w[3] = {0.5, -0.9, 0.3};
    double length = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (int k = 0; k < 4; k++) q[k] /= length;
    box_case b;
    box_problem(&b, &body, x, q, v, w);
    const rs_contact_problem *p = &b.p;
    b.p.tolerance = 1e-13;
    add_corners(&b, 2.3, 2.3, 0.0);
    b.points[0].depth = 0.2;   /* past the cap: c = 0.1 m/s */
    rs_contact_solution ours, ode;
    solve_ok(p, &ours);
    ode_step(p, false, &ode);
    for (int k = 0; k < 3; k++) {
        assert_close(ours.state.velocity[k], ode.state.velocity[k], 1e-9);
        assert_close(ours.state.angular_velocity[k], ode.state.angular_velocity[k], 1e-9);
        assert_close(ours.state.position[k], ode.state.position[k], 1e-11);
    }
    for (int k = 0; k < 4; k++)
        assert_close(ours.state.orientation[k], ode.state.orientation[k], 1e-11);
    int pushing = 0;
    for (int i = 0; i < p->point_count; i++) {
        pushing += ode.force[i][2] > 1.0;
        for (int k = 0; k < 3; k++) {
            assert_close(ours.force[i][k], ode.force[i][k], 1e-6 * MASS * GRAVITY);
            assert_close(ours.torque[i][k], ode.torque[i][k], 1e-6 * MASS * GRAVITY);
        }
    }
    assert_true(pushing >= 2);   /* a problem with more than one active row */
}

/* A box resting on 4 points settles to what ODE's soft contact makes of a spring: at rest the
 * normal row's c / h = cfm / h N gives N = kp depth, so each point is m g / (4 kp) deep (4.90 mm),
 * and the normal forces carry the weight. ODE's steps of the same settle to the same depth. */
static void test_box_settles_to_the_spring_depth(void **state)
{
    (void)state;
    rs_free_body body = box_body();
    const double x0[3] = {0.0, 0.0, HALF_HEIGHT}, q0[4] = {1.0, 0.0, 0.0, 0.0}, zero[3] = {0};
    box_case ours, ode;
    box_problem(&ours, &body, x0, q0, zero, zero);
    box_problem(&ode, &body, x0, q0, zero, zero);
    rs_contact_solution s, o;
    for (int step = 0; step < 300; step++) {
        add_corners(&ours, 2.3, 2.3, 0.7);
        add_corners(&ode, 2.3, 2.3, 0.7);
        solve_ok(&ours.p, &s);
        ode_step(&ode.p, true, &o);
        if (step < 299) {
            advance(&ours, &s);
            advance(&ode, &o);
        }
    }
    double expected = MASS * GRAVITY / (4.0 * STIFFNESS), carried = 0.0;
    print_message("settled: depth %.6f mm (ODE %.6f, m g / 4 kp %.6f)\n",
                  1e3 * ours.points[0].depth, 1e3 * ode.points[0].depth, 1e3 * expected);
    for (int i = 0; i < 4; i++) {
        assert_close(ours.points[i].depth, expected, 1e-3 * expected);
        assert_close(ode.points[i].depth, expected, 1e-3 * expected);
        carried += s.force[i][2];
    }
    assert_close(carried, MASS * GRAVITY, 1e-4 * MASS * GRAVITY);
}

/* The box sliding sideways at 3 m/s on 4 points of unequal load (the CG 0.8 m from the rear
 * points, 1.6 m from the front ones; the slide's friction below the CG moves load to the
 * leading side): every point's friction is mu N to 1e-3, opposite its slip after the step to
 * 1 mrad; the slide is
 * v^2 / (2 mu g) to 1 % (Coulomb: the total is mu m g), as the step's semi-implicit Euler
 * integrates it. ODE's steps of the same (its friction
 * row along the slip, as sim/contact.c makes it) give each point about the same share of the
 * friction, whatever its load: far from mu N on some. */
static void slide(bool with_ode, double *distance, double *least_ratio, double *most_ratio)
{
    rs_free_body body = box_body();
    const double settled = MASS * GRAVITY / (4.0 * STIFFNESS);
    const double x0[3] = {0.0, 0.0, HALF_HEIGHT - settled}, q0[4] = {1.0, 0.0, 0.0, 0.0};
    const double v0[3] = {0.0, 3.0, 0.0}, zero[3] = {0};
    box_case b;
    box_problem(&b, &body, x0, q0, v0, zero);
    const rs_contact_problem *p = &b.p;
    rs_contact_solution s;
    *least_ratio = INFINITY;
    *most_ratio = 0.0;
    for (int step = 0; step < 200 && p->state.velocity[1] > 0.0; step++) {
        add_corners(&b, 1.6, 0.8, 0.7);
        if (with_ode) ode_step(p, true, &s);
        else solve_ok(p, &s);
        for (int i = 0; i < 4 && s.state.velocity[1] > 0.2; i++) {
            double normal, ratio = cone_ratio(p, &s, i, &normal);
            if (!(normal > 0.01 * MASS * GRAVITY)) continue;   /* lifted: no friction */
            *least_ratio = fmin(*least_ratio, ratio);
            *most_ratio = fmax(*most_ratio, ratio);
            assert_true(s.force[i][1] < 0.0);   /* against the slide */
            if (!with_ode) assert_true(against_the_slip(p, &s, i) < 1e-3);
        }
        advance(&b, &s);
    }
    *distance = p->state.position[1];
}

static void test_sliding_friction_is_coulombs_at_every_point(void **state)
{
    (void)state;
    double distance, least, most, ode_distance, ode_least, ode_most;
    slide(false, &distance, &least, &most);
    slide(true, &ode_distance, &ode_least, &ode_most);
    /* v^2 / (2 mu g) as semi-implicit Euler makes it: h times the sum of the velocities after
     * each step, v0 - k mu g h while positive (v0 h / 2 = 1.5 cm short of the parabola's). */
    double a = 0.7 * GRAVITY, expected = 0.0;
    for (int k = 1; 3.0 - k * a * STEP > 0.0; k++) expected += STEP * (3.0 - k * a * STEP);
    print_message("slide: rollsim %.4f m, |F_t| / mu N %.6f to %.6f; ODE %.4f m, %.3f to %.3f; "
                  "v^2 / 2 mu g stepped %.4f m (exact %.4f)\n", distance, least, most,
                  ode_distance, ode_least, ode_most, expected, 9.0 / (2.0 * a));
    assert_close(least, 1.0, 1e-3);
    assert_close(most, 1.0, 1e-3);
    assert_close(distance, expected, 0.01 * expected);
    assert_true(ode_least < 0.9 || ode_most > 1.1);   /* ODE's shares are not Coulomb's */
}

/* The box sliding and yawing (1 and 2 m/s, 1.5 rad/s about z): each corner slips its own way,
 * and each sliding one's friction is mu N exactly opposite its slip after the step (maximal
 * dissipation), to 1e-4 rad at a tolerance of 1e-10 m/s, a holding one's within its cone; over
 * 20 steps. */
static void test_friction_opposes_each_points_own_slip(void **state)
{
    (void)state;
    rs_free_body body = box_body();
    const double x[3] = {0.0, 0.0, HALF_HEIGHT - MASS * GRAVITY / (4.0 * STIFFNESS)};
    const double q[4] = {1.0, 0.0, 0.0, 0.0}, v[3] = {1.0, 2.0, 0.0}, w[3] = {0.0, 0.0, 1.5};
    box_case b;
    box_problem(&b, &body, x, q, v, w);
    b.p.tolerance = 1e-10;
    double worst = 0.0;
    int sliding = 0, holding = 0;
    for (int step = 0; step < 20; step++) {
        add_corners(&b, 1.6, 0.8, 0.7);
        rs_contact_solution s;
        solve_ok(&b.p, &s);
        for (int i = 0; i < b.p.point_count; i++) {
            double normal, ratio = cone_ratio(&b.p, &s, i, &normal);
            if (!(normal > 0.01 * MASS * GRAVITY)) continue;
            double slip[3];
            slip_after(&b.p, &s, i, slip);
            if (rs_norm(slip) < 1e-3) {   /* holding: within its cone */
                assert_true(ratio <= 1.0 + 1e-9);
                holding++;
                continue;
            }
            assert_close(ratio, 1.0, 1e-9);
            sliding++;
            worst = fmax(worst, against_the_slip(&b.p, &s, i));
        }
        advance(&b, &s);
    }
    print_message("yawing slide: %d sliding, %d holding; the largest angle between a sliding "
                  "point's friction and its slip's opposite %.2e rad\n", sliding, holding, worst);
    assert_true(sliding > 40);
    assert_true(worst < 1e-4);
}

/* One point holding (slipping at 3.6 mm/s, stopped within its cone): the stick solution, which
 * is unique for one point, as ODE's LCP finds it with its two friction rows. */
static void test_a_holding_point_is_odes(void **state)
{
    (void)state;
    rs_free_body body = box_body();
    const double x[3] = {0.0, 0.0, 0.498}, q[4] = {1.0, 0.0, 0.0, 0.0};
    const double v[3] = {0.003, -0.002, -0.01}, w[3] = {0.0, 0.0, 0.0};
    box_case b;
    box_problem(&b, &body, x, q, v, w);
    b.p.tolerance = 1e-13;
    const double corner[3] = {0.3, 0.2, -HALF_HEIGHT};
    add_ground_point(&b, corner, 0.7);
    rs_contact_solution ours, ode;
    solve_ok(&b.p, &ours);
    ode_step(&b.p, true, &ode);
    double normal, ratio = cone_ratio(&b.p, &ours, 0, &normal);
    print_message("holding: |F_t| / mu N %.4f, N %.1f N\n", ratio, normal);
    assert_true(normal > 1000.0 && ratio < 0.9);   /* it holds, well inside its cone */
    for (int k = 0; k < 3; k++) {
        assert_close(ours.force[0][k], ode.force[0][k], 1e-6 * normal);
        assert_close(ours.torque[0][k], ode.torque[0][k], 1e-6 * normal);
        assert_close(ours.state.velocity[k], ode.state.velocity[k], 1e-9);
        assert_close(ours.state.angular_velocity[k], ode.state.angular_velocity[k], 1e-9);
    }
}

/* A free-rolling wheel's point: rolling_friction along its rolling direction, friction across.
 * Sliding both ways, its force lies on the ellipse (F1 / mu1)^2 + (F2 / mu2)^2 = N^2. */
static void test_a_rolling_point_has_an_elliptic_cone(void **state)
{
    (void)state;
    rs_free_body body = box_body();
    const double x[3] = {0.0, 0.0, 0.495}, q[4] = {1.0, 0.0, 0.0, 0.0};
    const double v[3] = {4.0, 3.0, 0.0}, w[3] = {0.0, 0.0, 0.0};
    box_case b;
    box_problem(&b, &body, x, q, v, w);
    add_corners(&b, 2.3, 2.3, 0.7);
    for (int i = 0; i < b.p.point_count; i++) {
        b.points[i].rolling[0] = 1.0;
        b.points[i].rolling_friction = 0.015;
    }
    rs_contact_solution s;
    solve_ok(&b.p, &s);
    for (int i = 0; i < b.p.point_count; i++) {
        double N = s.force[i][2], along = s.force[i][0] / 0.015, across = s.force[i][1] / 0.7;
        assert_true(N > 0.0 && s.force[i][0] < 0.0 && s.force[i][1] < 0.0);
        assert_close(sqrt(along * along + across * across), N, 1e-9 * N);
    }
}

/* The default rollover with settings.contact_solver: rollsim: still 4 quarter-turns to rest on
 * its wheels, with the roll distance of ODE's coulomb (21.51 m, docs/sequence.md) to 3 %; every
 * sliding point at Coulomb's mu N and none past it (friction_cone_max_ratio, 1 within the
 * roundings; ODE's coulomb reaches 1.02 by design, ode several times); the same bits twice. */
static void test_default_rollover_with_the_rollsim_solver(void **state)
{
    (void)state;
    const char *sets[] = {"settings.contact_solver=rollsim"};
    rs_run runs[2];
    for (int k = 0; k < 2; k++) {
        char err[512] = "";
        rs_scenario *sc = load_scenario(DEFAULT_SCENARIO, sets, 1, err, sizeof err);
        if (!sc) fail_msg("%s", err);
        memset(&runs[k], 0, sizeof runs[k]);
        assert_int_equal(rs_simulate(sc, &runs[k]), 0);
        free(sc);
    }
    const rs_outcome *o = &runs[0].outcome;
    print_message("rollsim solver: %d quarter-turns, rest %s, roll distance %.2f m, travel "
                  "%.2f m, largest |F_t| / mu N %.6f, hash %016llx\n", o->quarter_turns,
                  rs_rest_orientation_name(o->rest_orientation), o->roll_distance,
                  o->travel_distance, o->friction_cone_max_ratio,
                  (unsigned long long)o->state_hash);
    assert_int_equal(o->end, RS_END_REST);
    assert_int_equal(o->quarter_turns, 4);
    assert_int_equal(o->rest_orientation, RS_REST_WHEELS);
    assert_close(o->roll_distance, 21.51, 0.03 * 21.51);
    assert_true(o->friction_cone_max_ratio <= 1.0 + 1e-9);
    assert_true(o->state_hash == runs[1].outcome.state_hash);
    assert_memory_equal(&o->rest, &runs[1].outcome.rest, sizeof o->rest);
    for (int k = 0; k < 2; k++) rs_run_free(&runs[k]);
}

/* settings.overlap_correction: position with the rollsim solver: the contact spring's push is
 * uncapped, as the ODE world's is then (sim/rollover.c, seq_max_correcting_speed), so no part
 * rests 2 cm deep (with the cap of `speed` left on, the default rested 3 cm deep on its wheels). */
static void test_overlap_correction_by_position_with_the_rollsim_solver(void **state)
{
    (void)state;
    const char *sets[] = {"settings.contact_solver=rollsim",
                          "settings.overlap_correction=position"};
    char err[512] = "";
    rs_scenario *sc = load_scenario(DEFAULT_SCENARIO, sets, 2, err, sizeof err);
    if (!sc) fail_msg("%s", err);
    rs_run run;
    memset(&run, 0, sizeof run);
    assert_int_equal(rs_simulate(sc, &run), 0);
    print_message("rollsim solver, overlap_correction position: rest %.4f m deep\n",
                  run.outcome.rest_penetration);
    assert_true(run.outcome.energy_overlap_correction > 0.0);   /* the lift acted */
    assert_true(run.outcome.rest_penetration < 0.02);
    rs_run_free(&run);
    free(sc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_friction_rows_keep_odes_world_cfm),
        cmocka_unit_test(test_no_points_is_the_free_body_step),
        cmocka_unit_test(test_frictionless_step_is_odes),
        cmocka_unit_test(test_box_settles_to_the_spring_depth),
        cmocka_unit_test(test_sliding_friction_is_coulombs_at_every_point),
        cmocka_unit_test(test_friction_opposes_each_points_own_slip),
        cmocka_unit_test(test_a_holding_point_is_odes),
        cmocka_unit_test(test_a_rolling_point_has_an_elliptic_cone),
        cmocka_unit_test(test_default_rollover_with_the_rollsim_solver),
        cmocka_unit_test(test_overlap_correction_by_position_with_the_rollsim_solver),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
