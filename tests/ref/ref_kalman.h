/*
 * ref_kalman.h - double-precision reference of one ball Kalman filter (the model of
 * firmware/world/mht.h, written independently: libm exp/sin/cos, the textbook update
 * P = P - K S K' with averaging symmetrisation instead of the Joseph form, plain doubles).
 * Valid for steps dt <= min(250 ms, tau / 4), where the firmware takes one substep.
 */
#ifndef REF_KALMAN_H
#define REF_KALMAN_H

#include <stdbool.h>

typedef struct {
    double tau_s;       /* rolling-friction time constant */
    double accel_sigma; /* mm/s^2 */
    double odo_trans_frac;
    double odo_rot_frac;
    double init_vel_sigma; /* mm/s */
} ref_kf_params_t;

typedef struct {
    double x[4];    /* mm, mm/s */
    double P[4][4]; /* mm^2 ... */
} ref_kf_t;

void ref_kf_start(ref_kf_t *kf, const ref_kf_params_t *p, double zx, double zy, double rxx, double rxy, double ryy);
/* robot moved (dx, dy) mm in its previous frame and turned dtheta rad; dt seconds */
void ref_kf_propagate(ref_kf_t *kf, const ref_kf_params_t *p, double dx, double dy, double dtheta, double dt);
double ref_kf_distance2(const ref_kf_t *kf, double zx, double zy, double rxx, double rxy, double ryy);
void ref_kf_update(ref_kf_t *kf, double zx, double zy, double rxx, double rxy, double ryy);
/* Cholesky succeeds: positive definite */
bool ref_is_pd(const double *m, int n);

#endif /* REF_KALMAN_H */
