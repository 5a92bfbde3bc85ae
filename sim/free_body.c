/* The free-body step of sim/free_body.h: dWorldStep's arithmetic for one jointless body, in ODE
 * 0.16.2's order (ode/src/step.cpp dxStepIsland_Stage0_Bodies and dxStepIsland_Stage4 with no
 * constraint rows, ode/src/util.cpp dxStepBody). Any change of order or grouping here changes
 * the last bits of the orientation, which the run's hash would show: tests/test_free_body.c
 * checks each step against dWorldStep. Built with -ffp-contract=off (CMakeLists.txt), as ODE's
 * x86-64 build is: a fused multiply-add would round differently. */
#include "sim/free_body.h"

#include <math.h>
#include <string.h>

#include "sim/rollover.h"

void rs_free_body_init(rs_free_body *body, const dMass *mass)
{
    memcpy(body->inertia, mass->I, sizeof body->inertia);
    /* dBodySetMass's inversion, which rollsim's vehicles (positive definite, checked) pass. */
    if (dInvertPDMatrix(mass->I, body->inverse_inertia, 3) == 0) {
        memset(body->inverse_inertia, 0, sizeof body->inverse_inertia);
        body->inverse_inertia[0] = body->inverse_inertia[5] = body->inverse_inertia[10] = 1.0;
    }
}

/* R M R^T: a body-frame tensor in the world frame, as step.cpp forms both I and invI. */
static void to_world_frame(const dMatrix3 R, const dMatrix3 body_frame, dMatrix3 world)
{
    dMatrix3 tmp;
    dMultiply2_333(tmp, body_frame, R);
    dMultiply0_333(world, R, tmp);
}

/* The implicit gyroscopic torque of step.cpp (Lacoursiere 2006): ((I Itild^-1) - 1) L / h with
 * Itild = I - h [L]x, L = I w; none when Itild is singular, as in ODE. */
static void gyroscopic_torque(const dMatrix3 inertia_world, const double w[3], double h,
                              double torque[3])
{
    dVector3 L;
    dMultiply0_331(L, inertia_world, w);
    dMatrix3 itild = {0};
    dSetCrossMatrixMinus(itild, L, 4);
    for (int i = 0; i < 12; i++) itild[i] = itild[i] * h + inertia_world[i];
    dScaleVector3(L, dRecip(h));
    torque[0] = torque[1] = torque[2] = 0.0;
    dMatrix3 itild_inverse;
    if (dInvertMatrix3(itild_inverse, itild) == 0) return;
    dMultiply0_333(itild, inertia_world, itild_inverse);
    itild[0] -= 1;
    itild[5] -= 1;
    itild[10] -= 1;
    dVector3 tau;
    dMultiply0_331(tau, itild, L);
    /* ODE adds it to the zeroed torque accumulator: 0 + tau, which turns a -0 into +0. */
    for (int i = 0; i < 3; i++) torque[i] = 0.0 + tau[i];
}

/* util.cpp's sinc: sin(x)/x, its two-term series near 0. */
static double sinc(double x)
{
    if (fabs(x) < 1.0e-4) return 1.0 - x * x * 0.166666666666666666667;
    return sin(x) / x;
}

/* dxStepBody's finite rotation (no axis): q turned by the exact rotation of w over h, then
 * normalised. */
static void finite_rotation(dQuaternion q, const double w[3], double h)
{
    double wlen = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    double half = h * 0.5;
    double theta = wlen * half;
    double s = sinc(theta) * half;
    dQuaternion turn = {cos(theta), w[0] * s, w[1] * s, w[2] * s};
    dQuaternion turned;
    dQMultiply0(turned, turn, q);
    memcpy(q, turned, sizeof turned);
    dNormalize4(q);
}

void rs_free_body_frame_of(const rs_free_body *body, const double orientation[4],
                           const double angular_velocity[3], double h, rs_free_body_frame *frame)
{
    /* What dBodySetQuaternion leaves in the body. */
    memcpy(frame->orientation, orientation, sizeof frame->orientation);
    dNormalize4(frame->orientation);
    dRfromQ(frame->rotation, frame->orientation);
    /* Stage 0: the world-frame tensors and the gyroscopic torque. */
    memset(frame->inverse_inertia, 0, sizeof frame->inverse_inertia);   /* padding: read, unused */
    memset(frame->inertia, 0, sizeof frame->inertia);
    to_world_frame(frame->rotation, body->inverse_inertia, frame->inverse_inertia);
    to_world_frame(frame->rotation, body->inertia, frame->inertia);
    gyroscopic_torque(frame->inertia, angular_velocity, h, frame->gyroscopic_torque);
}

void rs_free_body_rotate(const double orientation[4], const double angular_velocity[3], double h,
                         double orientation_out[4])
{
    dQuaternion q = {orientation[0], orientation[1], orientation[2], orientation[3]};
    finite_rotation(q, angular_velocity, h);
    memcpy(orientation_out, q, sizeof q);
}

void rs_free_body_turn(const rs_free_body *body, const double orientation[4],
                       const double angular_velocity[3], double h, double orientation_out[4],
                       double angular_velocity_out[3])
{
    rs_free_body_frame frame;
    rs_free_body_frame_of(body, orientation, angular_velocity, h, &frame);
    /* Stage 4, no constraint force: w += invI (tau h); then the rotation with the new w. */
    const double *torque = frame.gyroscopic_torque;
    dVector3 w = {angular_velocity[0], angular_velocity[1], angular_velocity[2]};
    dVector3 impulse = {torque[0] * h, torque[1] * h, torque[2] * h};
    dMultiplyAdd0_331(w, frame.inverse_inertia, impulse);
    rs_free_body_rotate(frame.orientation, w, h, orientation_out);
    memcpy(angular_velocity_out, w, 3 * sizeof(double));
}

void rs_free_body_fall(const rs_free_body *body, const rs_body_state *s, double gravity, double h,
                       rs_body_state *out)
{
    rs_body_state next;
    next.time = s->time + h;
    rs_free_body_turn(body, s->orientation, s->angular_velocity, h, next.orientation,
                      next.angular_velocity);
    for (int i = 0; i < 3; i++) {
        next.position[i] = s->position[i] + s->velocity[i] * h;
        next.velocity[i] = s->velocity[i];
    }
    next.position[2] -= 0.5 * gravity * h * h;
    next.velocity[2] -= gravity * h;
    *out = next;
}
