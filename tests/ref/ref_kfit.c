/* ref_kfit.c - see ref_kfit.h. */
#include "ref/ref_kfit.h"

#include <math.h>

ref_kfit_t ref_kfit(const double *t, const double *x, const double *y, const int *seen, int n)
{
    ref_kfit_t r = {0, 0.0, 0.0};
    double mt = 0, mx = 0, my = 0;
    for (int i = 0; i < n; i++) {
        if (seen[i]) {
            r.seen++;
            mt += t[i];
            mx += x[i];
            my += y[i];
        }
    }
    if (r.seen == 0) {
        return r;
    }
    mt /= r.seen;
    mx /= r.seen;
    my /= r.seen;
    double cxt = 0, cyt = 0, ctt = 0;
    for (int i = 0; i < n; i++) {
        if (seen[i]) {
            cxt += (x[i] - mx) * (t[i] - mt);
            cyt += (y[i] - my) * (t[i] - mt);
            ctt += (t[i] - mt) * (t[i] - mt);
        }
    }
    r.angle_rad = atan2(cyt, cxt);
    r.speed = ctt > 0 ? hypot(cxt, cyt) / ctt : 0;
    return r;
}
