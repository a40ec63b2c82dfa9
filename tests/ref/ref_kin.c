/* ref_kin.c - double reference leg model; see ref_kin.h. */
#include "ref/ref_kin.h"

#include <math.h>

void ref_kin_default_leg(ref_kin_leg_t *leg, bool hind)
{
    leg->upper_mm = 69.5;
    leg->lower_mm = hind ? 67.647 : 65.434;
    leg->knee_offset_rad = (hind ? 11.537 : 4.4088) * M_PI / 180.0;
}

typedef double mat3[3][3];

static void rot_x(double a, mat3 r)
{
    double c = cos(a), s = sin(a);
    /* positive a moves -z toward +y: the abductor's outward sense */
    r[0][0] = 1;
    r[0][1] = 0;
    r[0][2] = 0;
    r[1][0] = 0;
    r[1][1] = c;
    r[1][2] = -s;
    r[2][0] = 0;
    r[2][1] = s;
    r[2][2] = c;
}

static void rot_y(double a, mat3 r)
{
    double c = cos(a), s = sin(a);
    /* positive a moves -z toward +x: the rotator's and the knee's sense */
    r[0][0] = c;
    r[0][1] = 0;
    r[0][2] = -s;
    r[1][0] = 0;
    r[1][1] = 1;
    r[1][2] = 0;
    r[2][0] = s;
    r[2][1] = 0;
    r[2][2] = c;
}

static void mul_v(mat3 r, const double v[3], double out[3])
{
    for (int i = 0; i < 3; i++) {
        out[i] = r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2];
    }
}

void ref_kin_fk(const ref_kin_leg_t *leg, const double j_rad[3], double foot_mm[3])
{
    /* chain: hip -> Ry(J1) -> Rx(J2) -> upper leg (0,0,-L1) -> Ry(J3 + offset) -> (0,0,-L2) */
    mat3 r1, r2, rk;
    rot_y(j_rad[0], r1);
    rot_x(j_rad[1], r2);
    rot_y(j_rad[2] + leg->knee_offset_rad, rk);
    double low[3] = {0, 0, -leg->lower_mm}, t[3];
    mul_v(rk, low, t);
    t[2] -= leg->upper_mm;
    double u[3];
    mul_v(r2, t, u);
    mul_v(r1, u, foot_mm);
}

bool ref_kin_ik(const ref_kin_leg_t *leg, const double foot_mm[3], double j_rad[3])
{
    double l1 = leg->upper_mm, l2 = leg->lower_mm;
    double d2 = foot_mm[0] * foot_mm[0] + foot_mm[1] * foot_mm[1] + foot_mm[2] * foot_mm[2];
    double cf = (d2 - l1 * l1 - l2 * l2) / (2 * l1 * l2);
    if (cf > 1 || cf < -1) {
        return false;
    }
    double f = acos(cf);
    double a = l2 * sin(f), c = l1 + l2 * cos(f);
    if (fabs(foot_mm[1]) > c) {
        return false;
    }
    double j2 = asin(foot_mm[1] / c);
    double q = -c * cos(j2);
    double j1 = atan2(foot_mm[2], foot_mm[0]) - atan2(q, a);
    j1 = atan2(sin(j1), cos(j1));
    j_rad[0] = j1;
    j_rad[1] = j2;
    j_rad[2] = f - leg->knee_offset_rad;
    return true;
}
