/*
 * ref_camera.c - see ref_camera.h. Straightforward homogeneous-matrix chain in double.
 */
#include "ref/ref_camera.h"

#include <math.h>
#include <string.h>

static const double ref_pi = 3.14159265358979323846;

static void ref_mat_identity(double m[4][4])
{
    memset(m, 0, sizeof(double) * 16);
    for (int i = 0; i < 4; i++) {
        m[i][i] = 1.0;
    }
}

static void ref_mat_mul_into(double a[4][4], double b[4][4])
{
    double o[4][4];
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            double s = 0.0;
            for (int k = 0; k < 4; k++) {
                s += a[i][k] * b[k][j];
            }
            o[i][j] = s;
        }
    }
    memcpy(a, o, sizeof o);
}

static void ref_apply_trans(double m[4][4], double x, double y, double z)
{
    double t[4][4];
    ref_mat_identity(t);
    t[0][3] = x;
    t[1][3] = y;
    t[2][3] = z;
    ref_mat_mul_into(m, t);
}

/* Right-handed rotation about y: +x turns towards -z for positive a. */
static void ref_apply_roty(double m[4][4], double a)
{
    double t[4][4];
    ref_mat_identity(t);
    t[0][0] = cos(a);
    t[0][2] = sin(a);
    t[2][0] = -sin(a);
    t[2][2] = cos(a);
    ref_mat_mul_into(m, t);
}

static void ref_apply_rotz(double m[4][4], double a)
{
    double t[4][4];
    ref_mat_identity(t);
    t[0][0] = cos(a);
    t[0][1] = -sin(a);
    t[1][0] = sin(a);
    t[1][1] = cos(a);
    ref_mat_mul_into(m, t);
}

void ref_cam_pose(ref_cam_t *c, double tilt, double pan, double nod, double body_height_mm, double body_pitch)
{
    ref_mat_identity(c->m);
    ref_apply_trans(c->m, 0.0, 0.0, body_height_mm);
    ref_apply_roty(c->m, body_pitch);
    ref_apply_trans(c->m, 67.5, 0.0, 19.5);
    ref_apply_roty(c->m, -tilt);
    ref_apply_rotz(c->m, pan);
    ref_apply_trans(c->m, 0.0, 0.0, 80.0);
    ref_apply_roty(c->m, -nod);
    ref_apply_trans(c->m, 81.06, 0.0, -14.6);
    /* 208 x 160, 56.9 x 45.2 deg; edges of the image at -0.5 and W - 0.5. */
    c->fx = 104.0 / tan(56.9 / 2.0 * ref_pi / 180.0);
    c->fy = 80.0 / tan(45.2 / 2.0 * ref_pi / 180.0);
    c->cx = 103.5;
    c->cy = 79.5;
}

void ref_cam_position(const ref_cam_t *c, double p[3])
{
    for (int i = 0; i < 3; i++) {
        p[i] = c->m[i][3];
    }
}

void ref_cam_ray(const ref_cam_t *c, double col, double row, double d[3])
{
    double v[3] = {1.0, -(col - c->cx) / c->fx, -(row - c->cy) / c->fy};
    for (int i = 0; i < 3; i++) {
        d[i] = c->m[i][0] * v[0] + c->m[i][1] * v[1] + c->m[i][2] * v[2];
    }
}

bool ref_cam_ray_plane(const ref_cam_t *c, const double d[3], double plane_z, double *x, double *y)
{
    double t = (plane_z - c->m[2][3]) / d[2];
    if (!(t > 0.0) || !isfinite(t)) {
        return false;
    }
    *x = c->m[0][3] + t * d[0];
    *y = c->m[1][3] + t * d[1];
    return true;
}

bool ref_cam_project(const ref_cam_t *c, const double p[3], double *col, double *row)
{
    double v[3];
    for (int i = 0; i < 3; i++) {
        v[i] = p[i] - c->m[i][3];
    }
    double q[3];
    for (int j = 0; j < 3; j++) { /* R^T v */
        q[j] = c->m[0][j] * v[0] + c->m[1][j] * v[1] + c->m[2][j] * v[2];
    }
    if (q[0] <= 0.0) {
        return false;
    }
    *col = c->cx - c->fx * q[1] / q[0];
    *row = c->cy - c->fy * q[2] / q[0];
    return true;
}

bool ref_cam_horizon_row(const ref_cam_t *c, double col, double *row)
{
    /* Solve d_z(col, row) = 0 numerically by its linearity in row. */
    double d0[3], d1[3];
    ref_cam_ray(c, col, 0.0, d0);
    ref_cam_ray(c, col, 1.0, d1);
    double slope = d1[2] - d0[2];
    if (fabs(slope) < 1e-12) {
        return false;
    }
    *row = -d0[2] / slope;
    return true;
}
