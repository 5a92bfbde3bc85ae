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
    rs_free_body_frame frame;   /* the world-frame inverse inertia, as the contact step's */
    rs_free_body_frame_of(&c->free_body, s->orientation, s->angular_velocity, 0.0, &frame);
    double inv_mass = 1.0 / c->sc->vehicle.mass;
    double rn[MAX_CONTACTS][3], Irn[MAX_CONTACTS][3], lambda[MAX_CONTACTS] = {0};
    for (int i = 0; i < count; i++) {
        double arm[3];
        rs_sub(point[i], s->position, arm);
        rs_cross(arm, normal[i], rn[i]);
        rs_padded_times(frame.inverse_inertia, rn[i], Irn[i]);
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
    rs_quat_turn(s->orientation, dtheta);
    return seq_mechanical_energy(c, s) - before;
}
