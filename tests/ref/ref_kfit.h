/*
 * ref_kfit.h - double-precision reference of the kick lab's trajectory fit (behavior/khist.h):
 * x and y regressed on t over the seen entries; the direction atan2(cov(y, t), cov(x, t)) and
 * the speed |(cov(x, t), cov(y, t))| / var(t).
 */
#ifndef REF_KFIT_H
#define REF_KFIT_H

typedef struct {
    int seen;         /* entries with seen != 0 */
    double angle_rad; /* CCW from x */
    double speed;     /* position units per t unit */
} ref_kfit_t;

ref_kfit_t ref_kfit(const double *t, const double *x, const double *y, const int *seen, int n);

#endif /* REF_KFIT_H */
