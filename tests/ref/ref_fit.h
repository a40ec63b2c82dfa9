/*
 * ref_fit.h - double-precision closed form of the weighted straight-line fit y = A + a t
 * (normal equations, uncentred: D = S Stt - St^2, a = (S Sty - St Sy) / D,
 * A = (Stt Sy - St Sty) / D, chi2 = sum ((y - A - a t) / sigma)^2), the reference for
 * firmware/world/btraj.c.
 */
#ifndef REF_FIT_H
#define REF_FIT_H

typedef struct {
    double a; /* slope, y units per t unit */
    double b; /* intercept at t = 0 */
    double chi2;
} ref_fit_t;

ref_fit_t ref_fit_line(const double *t, const double *y, const double *sigma, int n);

#endif /* REF_FIT_H */
