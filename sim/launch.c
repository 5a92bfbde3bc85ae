/* How a rollover starts: the SAE J2114 dolly launch, or an explicit initial state.
 *
 * The dolly model (docs/launch.md): the vehicle stands on the platform, rolled by the platform
 * angle toward its leading side, its leading-side tires against the flange. The dolly runs at the
 * test speed V and stops at its deceleration a in T = V / a. During that pulse the flange and
 * platform drag the leading tires back with the tire friction force mu_trip m g (the platform
 * carries the weight): a horizontal impulse J = mu_trip m g T at the flange top, capped at m V.
 * It takes J / m of the vehicle's speed and, acting below the CG, gives it a roll rate toward
 * the leading side. The tires ride up the flange meanwhile: the vehicle is released at the end
 * of the pulse with its leading tires on the flange top, rolled further by half the roll it
 * gained in T. The dolly and flange are then out of the way. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sim/base/vec3.h"
#include "sim/rollover.h"

/* Vehicle-to-world rotation for travel along +x with the leading side first, rolled toward the
 * leading side by `roll`: the vehicle's left (driver's side, +y) points along +x when the driver's
 * side leads. */
static void platform_rotation(rs_leading_side side, double roll, double R[9])
{
    const double driver[9] = {0, 1, 0, -1, 0, 0, 0, 0, 1};     /* x_v = -y_w, y_v = +x_w */
    const double passenger[9] = {0, -1, 0, 1, 0, 0, 0, 0, 1};  /* x_v = +y_w, y_v = -x_w */
    const double *base = side == RS_LEADING_DRIVER ? driver : passenger;
    /* Leading side down: about +x_v that is a negative roll for the driver's side (+y_v). */
    double signed_roll = side == RS_LEADING_DRIVER ? -roll : roll;
    const double axis[3] = {1, 0, 0};
    double Rx[9];
    rs_axis_angle_matrix(axis, signed_roll, Rx);
    rs_matmul(base, Rx, R);
}

static bool is_leading_wheel(const rs_part *part, rs_leading_side side)
{
    if (part->kind != RS_PART_WHEEL) return false;
    return side == RS_LEADING_DRIVER ? part->center[1] > 0.0 : part->center[1] < 0.0;
}

/* The world inertia tensor R I R^T (row-major). */
static void world_inertia(const rs_vehicle *v, const double R[9], double out[9])
{
    double I[9], RI[9], Rt[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            I[3 * i + j] = v->inertia[i][j];
            Rt[3 * i + j] = R[3 * j + i];
        }
    rs_matmul(R, I, RI);
    rs_matmul(RI, Rt, out);
}

/* Solves the 3x3 system A x = b (Cramer's rule: A is a small, well-conditioned inertia). */
static void solve3(const double A[9], const double b[3], double x[3])
{
    double det = A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) +
                 A[2] * (A[3] * A[7] - A[4] * A[6]);
    for (int k = 0; k < 3; k++) {
        double M[9];
        memcpy(M, A, sizeof M);
        for (int i = 0; i < 3; i++) M[3 * i + k] = b[i];
        x[k] = (M[0] * (M[4] * M[8] - M[5] * M[7]) - M[1] * (M[3] * M[8] - M[5] * M[6]) +
                M[2] * (M[3] * M[7] - M[4] * M[6])) / det;
    }
}

static int dolly_release(const rs_scenario *sc, rs_body_state *state, char *err, size_t errlen)
{
    const rs_dolly_launch *d = &sc->dolly;
    const rs_vehicle *v = &sc->vehicle;
    double R[9];
    platform_rotation(d->leading_side, d->platform_angle, R);

    /* Place the CG so the leading wheels' lowest point is on the flange top and their outermost
     * point at the flange face, x = 0. */
    double lowest = INFINITY, foremost = -INFINITY;
    const double down[3] = {0, 0, -1}, ahead[3] = {1, 0, 0};
    int leading = 0;
    for (int i = 0; i < v->part_count; i++) {
        const rs_part *part = &v->parts[i];
        if (!is_leading_wheel(part, d->leading_side)) continue;
        double dir[3], p[3], w[3];
        rs_rotate_transpose(R, down, dir);
        rs_part_support(part, dir, p);
        rs_rotate(R, p, w);
        lowest = fmin(lowest, w[2]);
        rs_rotate_transpose(R, ahead, dir);
        rs_part_support(part, dir, p);
        rs_rotate(R, p, w);
        foremost = fmax(foremost, w[0]);
        leading++;
    }
    if (leading == 0) {
        snprintf(err, errlen, "dolly launch: the vehicle has no %s-side wheels to trip on",
                 d->leading_side == RS_LEADING_DRIVER ? "driver's" : "passenger's");
        return -1;
    }
    double position[3] = {-foremost, 0.0, d->flange_height - lowest};

    /* The trip impulse at the flange top, horizontal, against the travel. */
    double g = sc->gravity, m = v->mass;
    double pulse = d->speed / d->deceleration;
    double impulse = fmin(d->trip_friction * m * g * pulse, m * d->speed);
    const double flange_point[3] = {0.0, 0.0, d->flange_height};
    double arm[3], angular_impulse[3], I_world[9], omega[3];
    rs_sub(flange_point, position, arm);
    const double J[3] = {-impulse, 0.0, 0.0};
    rs_cross(arm, J, angular_impulse);
    world_inertia(v, R, I_world);
    solve3(I_world, angular_impulse, omega);

    /* Released at the end of the pulse, rolled by half the rotation gained in it. */
    double turn[9], axis[3] = {omega[0], omega[1], omega[2]};
    double rate = rs_norm(axis);
    if (rate > 0.0) {
        rs_normalize(axis);
        rs_axis_angle_matrix(axis, 0.5 * rate * pulse, turn);
        rs_matmul(turn, R, R);
    }
    *state = (rs_body_state){0};
    memcpy(state->position, position, sizeof position);
    rs_matrix_to_quat(R, state->orientation);
    state->velocity[0] = d->speed - impulse / m;
    memcpy(state->angular_velocity, omega, sizeof omega);
    return 0;
}

/* z-y-x: R = Rz(yaw) Ry(pitch) Rx(roll). */
static void euler_rotation(double roll, double pitch, double yaw, double R[9])
{
    const double ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0}, ez[3] = {0, 0, 1};
    double Rx[9], Ry[9], Rz[9], Rzy[9];
    rs_axis_angle_matrix(ex, roll, Rx);
    rs_axis_angle_matrix(ey, pitch, Ry);
    rs_axis_angle_matrix(ez, yaw, Rz);
    rs_matmul(Rz, Ry, Rzy);
    rs_matmul(Rzy, Rx, R);
}

static void initial_release(const rs_scenario *sc, rs_body_state *state)
{
    const rs_initial_state *in = &sc->initial;
    double R[9];
    euler_rotation(in->roll, in->pitch, in->yaw, R);
    *state = (rs_body_state){0};
    memcpy(state->position, in->position, sizeof in->position);
    rs_matrix_to_quat(R, state->orientation);
    memcpy(state->velocity, in->velocity, sizeof in->velocity);
    rs_rotate(R, in->body_rates, state->angular_velocity);
}

int rs_release_state(const rs_scenario *scenario, rs_body_state *state, char *err, size_t errlen)
{
    if (scenario->type == RS_LAUNCH_DOLLY) return dolly_release(scenario, state, err, errlen);
    initial_release(scenario, state);
    return 0;
}
