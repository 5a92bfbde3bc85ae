/* Flight: between contacts the vehicle is a free rigid body. It turns as ODE's dWorldStep would
 * turn it (gyroscopic term on), by rollsim's copy of that arithmetic (sim/free_body.h), while the
 * CG follows the exact parabola, so translation never drifts;
 * impacts in progress add their share of the step (sim/impact_sequence.c). The step grows where no
 * point of the vehicle can reach the ground in it, and a step that ends overlapping is bisected
 * to its touchdown (sim/touchdown.c), which is then resolved. */
#include "sim/rollover_internal.h"

#include "sim/base/vec3.h"

/* One flight step from s: the body turns as ODE would turn it (sim/free_body.h: dWorldStep's
 * arithmetic, bit for bit, without its cost), the CG moves on its exact parabola, impacts in
 * progress add their share. ODE's body is left as it is: a contact step sets it first. */
void seq_flight_step(run_context *c, const rs_body_state *s, double h, rs_body_state *out,
                     double work[MAX_PULSES])
{
    rs_free_body_fall(&c->free_body, s, c->gravity, h, out);
    seq_apply_pulses(c, s->time, h, out, work);
}

/* The least time in which any point of the vehicle could reach ground piece k from s, over a
 * step of up to `longest`: its clearance (a lower bound) over a bound on the closing speed. For
 * a level plane that speed is the CG's fall, the roll's reach and gravity's gain; for any other
 * piece, which may lie in any direction, the CG's whole speed instead of its fall. */
static double time_to_reach(run_context *c, const rs_body_state *s, int k, double longest)
{
    const rs_ground_piece *piece = &c->sc->ground.pieces[k];
    double reach = c->sc->vehicle.bound_radius * rs_norm(s->angular_velocity);
    bool level = piece->shape == RS_GROUND_PLANE && piece->normal[2] >= 1.0;
    double approach = level ? fmax(0.0, -s->velocity[2]) : rs_norm(s->velocity);
    double closing = approach + reach + c->gravity * longest;
    double clear = INFINITY;
    if (c->sc->ground.piece_count == 1) {
        clear = seq_min_clearance(c, s);
    } else {
        rs_part_pose pose;
        seq_pose_of(s, &pose);
        for (int i = 0; i < c->sc->vehicle.part_count; i++)
            clear = fmin(clear, rs_ground_piece_clearance(&c->sc->ground, k, &c->sc->vehicle.parts[i],
                                                          &pose));
    }
    return clear <= 0.0 ? 0.0 : clear / fmax(closing, 1e-9);
}

/* Far from the ground, longer steps cannot miss a touchdown: no point of the vehicle can close
 * its clearance to any piece in a step of up to four flight steps that its speed bound allows
 * (time_to_reach). Near it, the flight step, and the bisection finds the touch. A piece the
 * vehicle never comes near leaves the steps as they are without it. */
static double flight_step_size(run_context *c, const rs_body_state *s)
{
    double h = c->set->flight_step, longest = 4.0 * h, soonest = INFINITY;
    if (seq_min_clearance(c, s) <= 0.0) return h;
    for (int k = 0; k < c->sc->ground.piece_count && soonest > h; k++)
        soonest = fmin(soonest, time_to_reach(c, s, k, longest));
    return fmin(longest, fmax(h, soonest));
}

/* One flight step, or the part of it up to a touchdown, which is then resolved. */
void seq_advance_in_flight(run_context *c, rs_body_state *s)
{
    rs_body_state next, previous = *s;
    double energy = seq_mechanical_energy(c, s), roll = c->roll;
    rs_ground_contact touch;
    /* Overlapping already: a part that sank during a spread impulse, now free to touch. */
    int part = seq_deepest_overlap(c, s, &touch);
    bool touched = part >= 0;
    double work[MAX_PULSES] = {0};
    if (!touched) {
        seq_flight_step(c, s, flight_step_size(c, s), &next, work);
        part = seq_deepest_overlap(c, &next, &touch);
        touched = part >= 0;
        if (touched) part = seq_bisect_touchdown(c, s, &next, part, &touch, work);
        else *s = next;
    }
    c->run->outcome.energy_flight_drift +=
        seq_mechanical_energy(c, s) - energy - seq_total_work(c, work);
    c->run->outcome.steps++;
    seq_note_overlap(c, s);
    seq_track_roll(c, s);
    seq_record_between(c, &previous, s, roll, c->roll, true);
    seq_bottom_out(c, s);
    seq_accept_pulses(c, work, s);
    if (!touched) return;
    rs_body_state at_touch = *s;
    if (c->run->record_trajectory) seq_add_sample(c, s, c->roll, true);
    bool impact = seq_try_impact(c, part, s, &touch);
    seq_mark_trip(c, &at_touch, impact);
    if (!impact) seq_set_mode(c, MODE_CONTACT);
}
