/* ref_kalman.c - double reference ball filter; see ref_kalman.h. */
#include "ref/ref_kalman.h"

#include <math.h>
#include <string.h>

void ref_kf_start(ref_kf_t *kf, const ref_kf_params_t *p, double zx, double zy, double rxx, double rxy, double ryy)
{
    const double R[2][2] = {{rxx, rxy}, {rxy, ryy}};
    memset(kf, 0, sizeof(*kf));
    kf->x[0] = zx;
    kf->x[1] = zy;
    kf->P[0][0] = R[0][0];
    kf->P[0][1] = R[0][1];
    kf->P[1][0] = R[1][0];
    kf->P[1][1] = R[1][1];
    kf->P[2][2] = kf->P[3][3] = p->init_vel_sigma * p->init_vel_sigma;
}

void ref_kf_propagate(ref_kf_t *kf, const ref_kf_params_t *p, double dx, double dy, double dtheta, double dt)
{
    double f = exp(-dt / p->tau_s);
    double a = p->tau_s * (1.0 - f);
    double c = cos(dtheta), s = sin(dtheta);
    double Rm[2][2] = {{c, s}, {-s, c}}; /* rotation by -dtheta */
    double F[4][4] = {{0}};
    for (int i = 0; i < 2; i++) {
        for (int j = 0; j < 2; j++) {
            F[i][j] = Rm[i][j];
            F[i][2 + j] = a * Rm[i][j];
            F[2 + i][2 + j] = f * Rm[i][j];
        }
    }
    double xn[4] = {0};
    for (int i = 0; i < 4; i++) {
        for (int k = 0; k < 4; k++) {
            xn[i] += F[i][k] * kf->x[k];
        }
    }
    xn[0] -= Rm[0][0] * dx + Rm[0][1] * dy;
    xn[1] -= Rm[1][0] * dx + Rm[1][1] * dy;
    memcpy(kf->x, xn, sizeof xn);
    double FP[4][4] = {{0}}, Pn[4][4] = {{0}};
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            for (int k = 0; k < 4; k++) {
                FP[i][j] += F[i][k] * kf->P[k][j];
            }
        }
    }
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            for (int k = 0; k < 4; k++) {
                Pn[i][j] += FP[i][k] * F[j][k];
            }
        }
    }
    double q = p->accel_sigma * p->accel_sigma;
    double qpp = q * dt * dt * dt * dt / 4.0, qpv = q * dt * dt * dt / 2.0, qvv = q * dt * dt;
    double st = p->odo_trans_frac * hypot(dx, dy);
    double sr = p->odo_rot_frac * fabs(dtheta) * hypot(xn[0], xn[1]);
    for (int i = 0; i < 2; i++) {
        Pn[i][i] += qpp + st * st + sr * sr;
        Pn[i][2 + i] += qpv;
        Pn[2 + i][i] += qpv;
        Pn[2 + i][2 + i] += qvv;
    }
    memcpy(kf->P, Pn, sizeof Pn);
}

static void ref_s_inv(const ref_kf_t *kf, const double R[2][2], double Si[2][2])
{
    double s00 = kf->P[0][0] + R[0][0], s01 = kf->P[0][1] + R[0][1], s11 = kf->P[1][1] + R[1][1];
    double det = s00 * s11 - s01 * s01;
    Si[0][0] = s11 / det;
    Si[0][1] = Si[1][0] = -s01 / det;
    Si[1][1] = s00 / det;
}

double ref_kf_distance2(const ref_kf_t *kf, double zx, double zy, double rxx, double rxy, double ryy)
{
    const double R[2][2] = {{rxx, rxy}, {rxy, ryy}};
    double Si[2][2];
    ref_s_inv(kf, R, Si);
    double r0 = zx - kf->x[0], r1 = zy - kf->x[1];
    return r0 * (Si[0][0] * r0 + Si[0][1] * r1) + r1 * (Si[1][0] * r0 + Si[1][1] * r1);
}

void ref_kf_update(ref_kf_t *kf, double zx, double zy, double rxx, double rxy, double ryy)
{
    const double R[2][2] = {{rxx, rxy}, {rxy, ryy}};
    double Si[2][2];
    ref_s_inv(kf, R, Si);
    double K[4][2];
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 2; j++) {
            K[i][j] = kf->P[i][0] * Si[0][j] + kf->P[i][1] * Si[1][j];
        }
    }
    double r0 = zx - kf->x[0], r1 = zy - kf->x[1];
    for (int i = 0; i < 4; i++) {
        kf->x[i] += K[i][0] * r0 + K[i][1] * r1;
    }
    /* P -= K H P (H P = first two rows of P) */
    double Pn[4][4];
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            Pn[i][j] = kf->P[i][j] - (K[i][0] * kf->P[0][j] + K[i][1] * kf->P[1][j]);
        }
    }
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            kf->P[i][j] = 0.5 * (Pn[i][j] + Pn[j][i]);
        }
    }
}

bool ref_is_pd(const double *m, int n)
{
    double L[8][8] = {{0}};
    if (n > 8) {
        return false;
    }
    for (int i = 0; i < n; i++) {
        for (int j = 0; j <= i; j++) {
            double s = m[i * n + j];
            for (int k = 0; k < j; k++) {
                s -= L[i][k] * L[j][k];
            }
            if (i == j) {
                if (s <= 0.0) {
                    return false;
                }
                L[i][i] = sqrt(s);
            } else {
                L[i][j] = s / L[j][j];
            }
        }
    }
    return true;
}
