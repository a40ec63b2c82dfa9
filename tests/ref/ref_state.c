/* ref_state.c - see ref_state.h. Two-pass: mean first, then centred sums (report 4.1 formula). */
#include "ref/ref_state.h"

#include <math.h>

void ref_st_features(const int32_t *a, size_t n, double var[3], double cor[3])
{
    double mean[3] = {0, 0, 0};
    for (size_t i = 0; i < n; i++) {
        for (int k = 0; k < 3; k++) {
            mean[k] += (double)a[3u * i + (size_t)k];
        }
    }
    for (int k = 0; k < 3; k++) {
        mean[k] /= (double)n;
    }
    double c[3][3] = {{0}};
    for (size_t i = 0; i < n; i++) {
        double d[3];
        for (int k = 0; k < 3; k++) {
            d[k] = (double)a[3u * i + (size_t)k] - mean[k];
        }
        for (int p = 0; p < 3; p++) {
            for (int q = 0; q < 3; q++) {
                c[p][q] += d[p] * d[q];
            }
        }
    }
    for (int k = 0; k < 3; k++) {
        var[k] = c[k][k] / (double)n;
    }
    static const int pa[3] = {0, 0, 1}, pb[3] = {1, 2, 2};
    for (int p = 0; p < 3; p++) {
        double den = sqrt(c[pa[p]][pa[p]] * c[pb[p]][pb[p]]);
        cor[p] = den > 0.0 ? c[pa[p]][pb[p]] / den : 0.0;
    }
}

void ref_st_extra(const int32_t *a, size_t n, const int *bins, size_t n_bins, double mean[3], double amp[][3],
                  double jerk[3], double abs_sum[3])
{
    const double two_pi = 6.283185307179586476925;
    for (int k = 0; k < 3; k++) {
        double s = 0.0, j = 0.0, ab = 0.0;
        for (size_t i = 0; i < n; i++) {
            const double v = (double)a[3u * i + (size_t)k];
            s += v;
            ab += fabs(v);
            if (i > 0) {
                const double d = v - (double)a[3u * (i - 1u) + (size_t)k];
                j += d * d;
            }
        }
        mean[k] = s / (double)n;
        jerk[k] = n > 1 ? j / (double)(n - 1u) : 0.0;
        abs_sum[k] = ab;
        for (size_t b = 0; b < n_bins; b++) {
            double re = 0.0, im = 0.0;
            for (size_t i = 0; i < n; i++) {
                const double ang = two_pi * (double)bins[b] * (double)i / (double)n;
                re += (double)a[3u * i + (size_t)k] * cos(ang);
                im -= (double)a[3u * i + (size_t)k] * sin(ang);
            }
            amp[b][k] = 2.0 * sqrt(re * re + im * im) / (double)n;
        }
    }
}
