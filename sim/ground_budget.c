/* Where the ground's impulse on the vehicle went (docs/sequence.md, "Where the deceleration comes
 * from"): every impulse an impact or a sustained contact gives is booked by its source and the
 * kind of part it acts on, as the weight it carried (along the normal), the speed it took (against
 * the horizontal velocity) and the roll rate it added in the rollover's direction. Booking changes
 * no state: the run is the same with it. */
#include "sim/rollover_internal.h"

#include <string.h>

#include "sim/base/vec3.h"

void seq_booking_frame_of(const rs_body_state *s, seq_booking_frame *frame)
{
    frame->state = s;
    rs_quat_to_matrix(s->orientation, frame->rotation);
    double along[3] = {s->velocity[0], s->velocity[1], 0.0};
    frame->moving = rs_normalize(along) == 0;
    memcpy(frame->along, along, sizeof along);
}

void seq_book_ground_impulse(run_context *c, rs_ground_source source, int part,
                             const rs_body_state *s, const double impulse[3],
                             const double normal[3], const double spin[3])
{
    seq_booking_frame frame;
    seq_booking_frame_of(s, &frame);
    seq_book_ground_impulse_at(c, source, part, &frame, impulse, normal, spin);
}

void seq_book_ground_impulse_at(run_context *c, rs_ground_source source, int part,
                                const seq_booking_frame *frame, const double impulse[3],
                                const double normal[3], const double spin[3])
{
    rs_outcome *o = &c->run->outcome;
    rs_ground_budget *b = &o->ground_budget[source][c->sc->vehicle.parts[part].kind];
    b->normal += rs_dot(impulse, normal);
    if (frame->moving) b->braking -= rs_dot(impulse, frame->along);
    /* The roll is about the vehicle's x axis; the rollover's direction is that of the roll so
     * far (the platform's tilt before the trip). */
    const double *R = frame->rotation;
    const double x_axis[3] = {R[0], R[3], R[6]};
    b->roll_rate += (c->roll < 0.0 ? -1.0 : 1.0) * rs_dot(spin, x_axis);
    for (int k = 0; k < 3; k++) o->ground_impulse[k] += impulse[k];
}

void seq_book_pulses(run_context *c, const rs_body_state *s)
{
    seq_booking_frame frame;
    bool framed = false;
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
        if (!framed) seq_booking_frame_of(s, &frame);
        framed = true;
        seq_book_ground_impulse_at(c, RS_GROUND_IMPACTS, rec->part, &frame, impulse, rec->normal,
                                   spin);
        p->booked = until;
    }
}

void seq_set_inertia_cofactors(run_context *c)
{
    const double *I = c->inertia;
    double c0[3] = {I[0], I[3], I[6]}, c1[3] = {I[1], I[4], I[7]}, c2[3] = {I[2], I[5], I[8]};
    rs_cross(c1, c2, c->inertia_cofactors[0]);
    rs_cross(c2, c0, c->inertia_cofactors[1]);
    rs_cross(c0, c1, c->inertia_cofactors[2]);
    c->inertia_determinant = rs_dot(c0, c->inertia_cofactors[0]);
}

/* x with I x = b for the vehicle's symmetric 3x3 I, by Cramer's rule. */
static void solve_inertia(const run_context *c, const double b[3], double x[3])
{
    for (int i = 0; i < 3; i++) x[i] = rs_dot(b, c->inertia_cofactors[i]) / c->inertia_determinant;
}

void seq_book_contact_force(run_context *c, int part, const seq_booking_frame *frame,
                            const double normal[3], const double force[3],
                            const double torque[3], double h)
{
    double impulse[3], torque_body[3], spin_body[3], spin[3], moment[3];
    const double *R = frame->rotation;
    for (int k = 0; k < 3; k++) {
        impulse[k] = force[k] * h;
        moment[k] = torque[k] * h;
    }
    rs_rotate_transpose(R, moment, torque_body);
    solve_inertia(c, torque_body, spin_body);
    rs_rotate(R, spin_body, spin);
    seq_book_ground_impulse_at(c, c->pulse_count > 0 ? RS_GROUND_JOINING : RS_GROUND_CONTACT,
                               part, frame, impulse, normal, spin);
}
