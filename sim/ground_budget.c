/* Where the ground's impulse on the vehicle went (docs/sequence.md, "Where the deceleration comes
 * from"): every impulse an impact or a sustained contact gives is booked by its source and the
 * kind of part it acts on, as the weight it carried (along the normal), the speed it took (against
 * the horizontal velocity) and the roll rate it added in the rollover's direction. Booking changes
 * no state: the run is the same with it. */
#include "sim/rollover_internal.h"

#include "sim/base/vec3.h"

void seq_book_ground_impulse(run_context *c, rs_ground_source source, int part,
                             const rs_body_state *s, const double impulse[3],
                             const double normal[3], const double spin[3])
{
    rs_outcome *o = &c->run->outcome;
    rs_ground_budget *b = &o->ground_budget[source][c->sc->vehicle.parts[part].kind];
    b->normal += rs_dot(impulse, normal);
    double along[3] = {s->velocity[0], s->velocity[1], 0.0};
    if (rs_normalize(along) == 0) b->braking -= rs_dot(impulse, along);
    /* The roll is about the vehicle's x axis; the rollover's direction is that of the roll so
     * far (the platform's tilt before the trip). */
    double R[9];
    rs_quat_to_matrix(s->orientation, R);
    const double x_axis[3] = {R[0], R[3], R[6]};
    b->roll_rate += (c->roll < 0.0 ? -1.0 : 1.0) * rs_dot(spin, x_axis);
    for (int k = 0; k < 3; k++) o->ground_impulse[k] += impulse[k];
}

void seq_book_pulses(run_context *c, const rs_body_state *s)
{
    for (int i = 0; i < c->pulse_count; i++) {
        impact_pulse *p = &c->pulses[i];
        double until = fmin(p->end, s->time), span = until - p->booked;
        if (!(span > 0.0)) continue;
        double impulse[3], spin[3];
        for (int k = 0; k < 3; k++) {
            impulse[k] = c->sc->vehicle.mass * p->acceleration[k] * span;
            spin[k] = p->angular[k] * span;
        }
        const rs_impact_record *rec = &c->run->impacts[p->impact];
        seq_book_ground_impulse(c, RS_GROUND_IMPACTS, rec->part, s, impulse, rec->normal, spin);
        p->booked = until;
    }
}

/* x with I x = b for the symmetric 3x3 I (row-major), by Cramer's rule. */
static void solve_inertia(const double I[9], const double b[3], double x[3])
{
    double c0[3] = {I[0], I[3], I[6]}, c1[3] = {I[1], I[4], I[7]}, c2[3] = {I[2], I[5], I[8]};
    double c1xc2[3], c2xc0[3], c0xc1[3];
    rs_cross(c1, c2, c1xc2);
    rs_cross(c2, c0, c2xc0);
    rs_cross(c0, c1, c0xc1);
    double det = rs_dot(c0, c1xc2);
    x[0] = rs_dot(b, c1xc2) / det;
    x[1] = rs_dot(b, c2xc0) / det;
    x[2] = rs_dot(b, c0xc1) / det;
}

void seq_book_contact_force(run_context *c, int part, const rs_body_state *s,
                            const double normal[3], const double force[3],
                            const double torque[3], double h)
{
    double R[9], impulse[3], torque_body[3], spin_body[3], spin[3], moment[3];
    rs_quat_to_matrix(s->orientation, R);
    for (int k = 0; k < 3; k++) {
        impulse[k] = force[k] * h;
        moment[k] = torque[k] * h;
    }
    rs_rotate_transpose(R, moment, torque_body);
    solve_inertia(c->inertia, torque_body, spin_body);
    rs_rotate(R, spin_body, spin);
    seq_book_ground_impulse(c, c->pulse_count > 0 ? RS_GROUND_JOINING : RS_GROUND_CONTACT, part,
                            s, impulse, normal, spin);
}
