/* Overlap correction by position (settings.overlap_correction: position): the overlap of sustained
 * contact beyond settings.overlap_allowance is taken out by moving the body, not by giving it a
 * speed that it keeps (ODE's error reduction, `speed`). A part left deep by an impact's spread
 * impulse, or pressed in by a heavy landing, then comes out without lifting the vehicle: no
 * upward speed, no creeping out after the vehicle has stopped. This is the position pass of
 * Box2D's non-linear Gauss-Seidel (b2ContactSolver::SolvePositionConstraints) and Bullet's split
 * impulse, for one body: the least mass-weighted displacement (translation dx, rotation dtheta)
 * that lifts each contact point by its share of the excess,
 *
 *   minimise  m |dx|^2 + dtheta . I dtheta   subject to   n_i . (dx + dtheta x r_i) >= lift_i,
 *
 * solved in its impulse form: (dx, dtheta) = (J^T lambda / m, I^-1 (r x n) lambda), lambda >= 0,
 * K lambda >= lift with K = J M^-1 J^T, by projected Gauss-Seidel in the points' order (a fixed
 * order and count: deterministic). Velocities are not touched, so the ground budget and the
 * impacts' records stand; the potential energy it changes is booked apart
 * (rs_outcome.energy_overlap_correction). */
#include "sim/rollover_internal.h"

#include "sim/base/vec3.h"

/* Of the excess overlap, the share taken out in one contact step: a part left 20 cm deep comes
 * out over a few steps rather than in one jump. */
#define LIFT_SHARE 0.5
#define SWEEPS 16

/* I^-1 in the world frame, R I_body^-1 R^T (row-major). */
static void world_inverse_inertia(const run_context *c, const double R[9], double out[9])
{
    double body[9], tmp[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) body[3 * i + j] = c->free_body.inverse_inertia[4 * i + j];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            tmp[3 * i + j] = 0.0;
            for (int k = 0; k < 3; k++) tmp[3 * i + j] += R[3 * i + k] * body[3 * k + j];
        }
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            out[3 * i + j] = 0.0;
            for (int k = 0; k < 3; k++) out[3 * i + j] += tmp[3 * i + k] * R[3 * j + k];
        }
}

static void mat_vec(const double M[9], const double v[3], double out[3])
{
    for (int i = 0; i < 3; i++) out[i] = M[3 * i] * v[0] + M[3 * i + 1] * v[1] + M[3 * i + 2] * v[2];
}

/* Turns orientation q (w, x, y, z) by the small world-frame rotation dtheta. */
static void turn_by(double q[4], const double dtheta[3])
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    double a = dtheta[0], b = dtheta[1], g = dtheta[2];
    q[0] += 0.5 * (-a * x - b * y - g * z);
    q[1] += 0.5 * (a * w + b * z - g * y);
    q[2] += 0.5 * (-a * z + b * w + g * x);
    q[3] += 0.5 * (a * y - b * x + g * w);
    double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (int i = 0; i < 4; i++) q[i] /= n;
}

double seq_lift_out_of_overlap(run_context *c, rs_body_state *s, int count, double (*point)[3],
                               const double (*normal)[3], double *depth)
{
    if (c->set->overlap_correction != RS_OVERLAP_POSITION || count <= 0) return 0.0;
    double allowance = c->set->overlap_allowance, lift[MAX_CONTACTS];
    bool any = false;
    for (int i = 0; i < count; i++) {
        lift[i] = LIFT_SHARE * (depth[i] - allowance);
        any = any || lift[i] > 0.0;
    }
    if (!any) return 0.0;
    double R[9], Iinv[9];
    rs_quat_to_matrix(s->orientation, R);
    world_inverse_inertia(c, R, Iinv);
    double inv_mass = 1.0 / c->sc->vehicle.mass;
    double rn[MAX_CONTACTS][3], Irn[MAX_CONTACTS][3], lambda[MAX_CONTACTS] = {0};
    for (int i = 0; i < count; i++) {
        double arm[3];
        rs_sub(point[i], s->position, arm);
        rs_cross(arm, normal[i], rn[i]);
        mat_vec(Iinv, rn[i], Irn[i]);
    }
    double dx[3] = {0, 0, 0}, dtheta[3] = {0, 0, 0};
    for (int sweep = 0; sweep < SWEEPS; sweep++) {
        for (int i = 0; i < count; i++) {
            double k = inv_mass + rs_dot(rn[i], Irn[i]);
            double now = rs_dot(normal[i], dx) + rs_dot(rn[i], dtheta);
            double next = fmax(0.0, lambda[i] + (lift[i] - now) / k), step = next - lambda[i];
            if (step == 0.0) continue;
            lambda[i] = next;
            rs_scale_add(dx, step * inv_mass, normal[i], dx);
            rs_scale_add(dtheta, step, Irn[i], dtheta);
        }
    }
    double before = seq_mechanical_energy(c, s);
    for (int i = 0; i < count; i++) {   /* the points move with the body */
        double arm[3], moved[3];
        rs_sub(point[i], s->position, arm);
        rs_cross(dtheta, arm, moved);
        rs_scale_add(moved, 1.0, dx, moved);
        depth[i] -= rs_dot(normal[i], moved);
        rs_scale_add(point[i], 1.0, moved, point[i]);
    }
    for (int i = 0; i < 3; i++) s->position[i] += dx[i];
    turn_by(s->orientation, dtheta);
    return seq_mechanical_energy(c, s) - before;
}
