/* Small 3-vector and rotation helpers (row-major 3x3 matrices; quaternions w, x, y, z as ODE
 * stores them). Inline: they sit on the hot path of every step. */
#ifndef ROLLSIM_SIM_BASE_VEC3_H
#define ROLLSIM_SIM_BASE_VEC3_H

#include <math.h>

/* min and max for the hot paths: libm's fmin/fmax are calls (NaN rules); these are not. */
static inline double rs_min(double a, double b) { return a < b ? a : b; }
static inline double rs_max(double a, double b) { return a > b ? a : b; }

static inline double rs_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline void rs_cross(const double a[3], const double b[3], double out[3])
{
    double x = a[1] * b[2] - a[2] * b[1];
    double y = a[2] * b[0] - a[0] * b[2];
    double z = a[0] * b[1] - a[1] * b[0];
    out[0] = x;
    out[1] = y;
    out[2] = z;
}

static inline double rs_norm(const double a[3]) { return sqrt(rs_dot(a, a)); }

static inline void rs_scale_add(const double a[3], double s, const double b[3], double out[3])
{
    for (int i = 0; i < 3; i++) out[i] = a[i] + s * b[i];
}

static inline void rs_sub(const double a[3], const double b[3], double out[3])
{
    for (int i = 0; i < 3; i++) out[i] = a[i] - b[i];
}

static inline int rs_normalize(double a[3])
{
    double n = rs_norm(a);
    if (!(n > 0.0)) return -1;
    for (int i = 0; i < 3; i++) a[i] /= n;
    return 0;
}

/* out = R v and out = R^T v for a row-major R. */
static inline void rs_rotate(const double R[9], const double v[3], double out[3])
{
    double x = R[0] * v[0] + R[1] * v[1] + R[2] * v[2];
    double y = R[3] * v[0] + R[4] * v[1] + R[5] * v[2];
    double z = R[6] * v[0] + R[7] * v[1] + R[8] * v[2];
    out[0] = x;
    out[1] = y;
    out[2] = z;
}

static inline void rs_rotate_transpose(const double R[9], const double v[3], double out[3])
{
    double x = R[0] * v[0] + R[3] * v[1] + R[6] * v[2];
    double y = R[1] * v[0] + R[4] * v[1] + R[7] * v[2];
    double z = R[2] * v[0] + R[5] * v[1] + R[8] * v[2];
    out[0] = x;
    out[1] = y;
    out[2] = z;
}

/* The rotation of a unit quaternion q = (w, x, y, z). */
static inline void rs_quat_to_matrix(const double q[4], double R[9])
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    R[0] = 1 - 2 * (y * y + z * z); R[1] = 2 * (x * y - w * z);     R[2] = 2 * (x * z + w * y);
    R[3] = 2 * (x * y + w * z);     R[4] = 1 - 2 * (x * x + z * z); R[5] = 2 * (y * z - w * x);
    R[6] = 2 * (x * z - w * y);     R[7] = 2 * (y * z + w * x);     R[8] = 1 - 2 * (x * x + y * y);
}

/* q turned by the rotation vector `turn` (world frame, its length the angle): exp(turn/2) q. */
static inline void rs_quat_turn(double q[4], const double turn[3])
{
    double angle = sqrt(turn[0] * turn[0] + turn[1] * turn[1] + turn[2] * turn[2]);
    if (!(angle > 0.0)) return;
    double c = cos(0.5 * angle), s = sin(0.5 * angle) / angle;
    double d[4] = {c, s * turn[0], s * turn[1], s * turn[2]}, r[4];
    r[0] = d[0] * q[0] - d[1] * q[1] - d[2] * q[2] - d[3] * q[3];
    r[1] = d[0] * q[1] + d[1] * q[0] + d[2] * q[3] - d[3] * q[2];
    r[2] = d[0] * q[2] - d[1] * q[3] + d[2] * q[0] + d[3] * q[1];
    r[3] = d[0] * q[3] + d[1] * q[2] - d[2] * q[1] + d[3] * q[0];
    double n = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
    for (int i = 0; i < 4; i++) q[i] = r[i] / n;
}

/* The unit quaternion of a rotation matrix (Shepperd's method). */
static inline void rs_matrix_to_quat(const double R[9], double q[4])
{
    double trace = R[0] + R[4] + R[8];
    if (trace > 0) {
        double s = 2.0 * sqrt(1.0 + trace);
        q[0] = 0.25 * s;
        q[1] = (R[7] - R[5]) / s;
        q[2] = (R[2] - R[6]) / s;
        q[3] = (R[3] - R[1]) / s;
    } else if (R[0] > R[4] && R[0] > R[8]) {
        double s = 2.0 * sqrt(1.0 + R[0] - R[4] - R[8]);
        q[0] = (R[7] - R[5]) / s;
        q[1] = 0.25 * s;
        q[2] = (R[1] + R[3]) / s;
        q[3] = (R[2] + R[6]) / s;
    } else if (R[4] > R[8]) {
        double s = 2.0 * sqrt(1.0 + R[4] - R[0] - R[8]);
        q[0] = (R[2] - R[6]) / s;
        q[1] = (R[1] + R[3]) / s;
        q[2] = 0.25 * s;
        q[3] = (R[5] + R[7]) / s;
    } else {
        double s = 2.0 * sqrt(1.0 + R[8] - R[0] - R[4]);
        q[0] = (R[3] - R[1]) / s;
        q[1] = (R[2] + R[6]) / s;
        q[2] = (R[5] + R[7]) / s;
        q[3] = 0.25 * s;
    }
}

/* Rotation about a unit axis by angle (right hand), as a row-major matrix. */
static inline void rs_axis_angle_matrix(const double axis[3], double angle, double R[9])
{
    double c = cos(angle), s = sin(angle), t = 1.0 - c;
    double x = axis[0], y = axis[1], z = axis[2];
    R[0] = t * x * x + c;     R[1] = t * x * y - s * z; R[2] = t * x * z + s * y;
    R[3] = t * x * y + s * z; R[4] = t * y * y + c;     R[5] = t * y * z - s * x;
    R[6] = t * x * z - s * y; R[7] = t * y * z + s * x; R[8] = t * z * z + c;
}

/* C = A B for row-major 3x3. */
static inline void rs_matmul(const double A[9], const double B[9], double C[9])
{
    double out[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            out[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
    for (int k = 0; k < 9; k++) C[k] = out[k];
}

#endif
