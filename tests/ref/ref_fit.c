/* ref_fit.c - weighted least-squares line in double; see ref_fit.h. */
#include "ref/ref_fit.h"

ref_fit_t ref_fit_line(const double *t, const double *y, const double *sigma, int n)
{
    double S = 0, St = 0, Stt = 0, Sy = 0, Sty = 0;
    for (int k = 0; k < n; k++) {
        double w = 1.0 / (sigma[k] * sigma[k]);
        S += w;
        St += w * t[k];
        Stt += w * t[k] * t[k];
        Sy += w * y[k];
        Sty += w * t[k] * y[k];
    }
    double D = S * Stt - St * St;
    ref_fit_t f;
    f.a = (S * Sty - St * Sy) / D;
    f.b = (Stt * Sy - St * Sty) / D;
    f.chi2 = 0;
    for (int k = 0; k < n; k++) {
        double r = (y[k] - f.b - f.a * t[k]) / sigma[k];
        f.chi2 += r * r;
    }
    return f;
}
