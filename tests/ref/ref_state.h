/*
 * ref_state.h - double-precision reference for the state-detection window features
 * (firmware/state/st.h): two-pass mean and deviations over the samples, no shared code.
 */
#ifndef CMPACK_REF_STATE_H
#define CMPACK_REF_STATE_H

#include <stddef.h>
#include <stdint.h>

/* Population variances (mm/s^2)^2 and correlation coefficients (xy, xz, yz; 0 when a variance
 * is 0) of n samples a[3 i + 0..2] (row-major). */
void ref_st_features(const int32_t *a, size_t n, double var[3], double cor[3]);

#endif
