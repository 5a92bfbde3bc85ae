/* A free rigid body turned over one step exactly as ODE's dWorldStep turns it (ODE 0.16.2,
 * double precision), for a body with no joints, no torque, gyroscopic mode on and finite rotation
 * with no axis: the orientation and angular velocity come out the same to the last bit.
 *
 * In flight the vehicle is such a body, and dWorldStep spends most of its time on what a
 * jointless body does not need (islands, memory arenas, the threading calls): this step is the
 * arithmetic of dWorldStep's path for it and nothing else. The operations and their order are
 * ODE's; where ODE exports the function (dNormalize4, dRfromQ, dQMultiply0, dInvertPDMatrix and
 * the inline matrix products of <ode/odemath.h>) it is called, so that it cannot drift from
 * ODE's. tests/test_free_body.c compares the two bit for bit. */
#ifndef ROLLSIM_SIM_FREE_BODY_H
#define ROLLSIM_SIM_FREE_BODY_H

#include <ode/ode.h>

#include "sim/base/vec3.h"

/* dMultiply0_331 with rollsim's vectors: out = M v for ODE's padded 3x4 M (a frame's inertia or
 * rotation below). dMultiply0_331's dot products (dCalcVectorDot3 of each padded row), written
 * straight to out, which must not be v: its result copied from a temporary was read back before
 * its stores were done, a stall each time. */
static inline void rs_padded_times(const dMatrix3 M, const double v[3], double out[3])
{
    for (int i = 0; i < 3; i++) out[i] = rs_dot(M + 4 * i, v);
}

struct rs_body_state;   /* sim/rollover.h */

/* The body's inertia as ODE holds it: body frame, ODE's padded 3x4 layout. */
typedef struct rs_free_body {
    dMatrix3 inertia;           /* dMass.I, kg m^2 */
    dMatrix3 inverse_inertia;   /* as dBodySetMass inverts it */
} rs_free_body;

/* The body of this mass (the dMass given to dBodySetMass). */
void rs_free_body_init(rs_free_body *body, const dMass *mass);

/* What stage 0 of dWorldStep makes of a body's state before any constraint is solved: the
 * orientation as dBodySetQuaternion normalises it, its rotation matrix, the world-frame inertia
 * and inverse inertia (R I R^T, ODE's padded layout) and the implicit gyroscopic torque of the
 * step (N m, world). A contact solver for this body (sim/contact_solver.h) starts from it. */
typedef struct rs_free_body_frame {
    dQuaternion orientation;
    dMatrix3 rotation;
    dMatrix3 inverse_inertia;   /* world, 1 / (kg m^2) */
    dMatrix3 inertia;           /* world, kg m^2 */
    double gyroscopic_torque[3];
} rs_free_body_frame;

void rs_free_body_frame_of(const rs_free_body *body, const double orientation[4],
                           const double angular_velocity[3], double h, rs_free_body_frame *frame);

/* dxStepBody's finite rotation: the (normalised) orientation turned by the exact rotation of the
 * step's new angular velocity over h, then normalised. The output may be the input. */
void rs_free_body_rotate(const double orientation[4], const double angular_velocity[3], double h,
                         double orientation_out[4]);

/* One step of h seconds from orientation (a quaternion w, x, y, z; normalised first, as
 * dBodySetQuaternion does) and angular velocity (world frame, rad/s). The outputs may be the
 * inputs. */
void rs_free_body_turn(const rs_free_body *body, const double orientation[4],
                       const double angular_velocity[3], double h, double orientation_out[4],
                       double angular_velocity_out[3]);

/* One step of h seconds of the free body falling with gravity g along -z: turned as by
 * rs_free_body_turn, its CG on the exact parabola x + v h - g h^2 / 2 z (v - g h z). The flight
 * step (sim/flight.c) and a contact step with no points (sim/contact_solver.c) are this. out may
 * be s. */
void rs_free_body_fall(const rs_free_body *body, const struct rs_body_state *s, double gravity,
                       double h, struct rs_body_state *out);

#endif
