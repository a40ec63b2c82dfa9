/*
 * fix_mat.h - small matrices for Kalman filters: 2x2 and 4x4, Q16 and plain int32.
 *
 * Scaling rule (why there are two flavours). A ball filter holds positions in mm up to
 * +-3000 and variances up to (3000 mm)^2 = 9e6 mm^2. In Q16 that is 5.9e11: it does not fit.
 * So:
 * - fix_m2_t / fix_m4_t (Q16) are for dimensionless or small quantities: rotation and
 *   transition matrices, Kalman gains, Jacobians, covariances in units where they stay below
 *   32768 (e.g. m^2, or cm^2 below 181 cm std).
 * - fix_m2i_t / fix_m4i_t hold plain int32 "scaled integers" whose units the caller picks per
 *   filter (mm, mm^2, mm/s ...). Their products take a `frac` argument: out = round(a*b /
 *   2^frac), so one call covers int x int (frac 0), Q16 x int (frac 16), Q16 x Q16 (frac 16).
 *   A ball filter keeps P in mm^2 (int32, up to 2.1e9 = (46 m)^2), F and K in Q16, and uses
 *   fix_m2i_mahalanobis_q16 and fix_m2i_gain_q16, which take any magnitudes without overflow.
 *
 * All products accumulate in int64 and round once per element (ties away from zero), then
 * saturate: |error| <= 0.5 LSB per element unless saturated. add/sub saturate per element
 * (exact otherwise). Every `out` may alias any input. Symmetric routines read m[0][1] and
 * ignore m[1][0].
 */
#ifndef CMPACK_FIX_MAT_H
#define CMPACK_FIX_MAT_H

#include "fix/fix.h"

typedef struct {
    q16_t v[2];
} fix_v2_t;
typedef struct {
    q16_t v[4];
} fix_v4_t;
typedef struct {
    q16_t m[2][2];
} fix_m2_t; /* m[row][col] */
typedef struct {
    q16_t m[4][4];
} fix_m4_t;

typedef struct {
    int32_t v[2];
} fix_v2i_t;
typedef struct {
    int32_t v[4];
} fix_v4i_t;
typedef struct {
    int32_t m[2][2];
} fix_m2i_t;
typedef struct {
    int32_t m[4][4];
} fix_m4i_t;

/* ---- Q16 2x2 */
void fix_m2_mul(const fix_m2_t *a, const fix_m2_t *b, fix_m2_t *out);   /* a*b, <= 0.5 LSB */
void fix_m2_mul_v(const fix_m2_t *a, const fix_v2_t *v, fix_v2_t *out); /* a*v, <= 0.5 LSB */
void fix_m2_transpose(const fix_m2_t *a, fix_m2_t *out);
void fix_m2_add(const fix_m2_t *a, const fix_m2_t *b, fix_m2_t *out);
void fix_m2_sub(const fix_m2_t *a, const fix_m2_t *b, fix_m2_t *out);

/*
 * Inverse of a symmetric 2x2 (Q16). Returns false, leaving *inv untouched, unless a00 > 0
 * and det = a00*a11 - a01^2 > 0 (positive definite) and no element of the inverse saturates.
 * Determinant exact in 64 bits; each element |error| <= 0.5 LSB + 2^-29 * |element|.
 */
bool fix_m2_inv_sym(const fix_m2_t *a, fix_m2_t *inv);

/*
 * r' S^-1 r in Q16 for r and S in Q16 (S symmetric). Via the adjugate and the exact 64-bit
 * determinant; no overflow for any inputs. |error| <= 0.5 LSB + 2^-29 * result, plus, only
 * when a residual component is longer than b = (60 - bitlen(max(s00, s11))) / 2 bits (b >= 14;
 * b = 20 for S ~ 16.0), the effect of rounding r to b bits: relative <= 2^(1-b) * sqrt(cond S).
 * Saturates at FIX_MAX. Not positive definite (s00 <= 0, s11 <= 0 or det <= 0): FIX_MAX
 * (an infinite distance fails any gate).
 */
q16_t fix_m2_mahalanobis(const fix_v2_t *r, const fix_m2_t *s);

/* ---- Q16 4x4 (same bounds as 2x2) */
void fix_m4_mul(const fix_m4_t *a, const fix_m4_t *b, fix_m4_t *out);
void fix_m4_mul_v(const fix_m4_t *a, const fix_v4_t *v, fix_v4_t *out);
void fix_m4_transpose(const fix_m4_t *a, fix_m4_t *out);
void fix_m4_add(const fix_m4_t *a, const fix_m4_t *b, fix_m4_t *out);
void fix_m4_sub(const fix_m4_t *a, const fix_m4_t *b, fix_m4_t *out);

/* ---- int32 2x2 (caller's units). out = round(a*b / 2^frac), exact for frac in [0, 30];
 * frac in [31, 62] may differ by 1 LSB when |a*b| >= 2^62 (only reachable with huge entries). */
void fix_m2i_mul_q(const fix_m2i_t *a, const fix_m2i_t *b, unsigned frac, fix_m2i_t *out);
void fix_m2i_mul_v_q(const fix_m2i_t *a, const fix_v2i_t *v, unsigned frac, fix_v2i_t *out);
void fix_m2i_transpose(const fix_m2i_t *a, fix_m2i_t *out);
void fix_m2i_add(const fix_m2i_t *a, const fix_m2i_t *b, fix_m2i_t *out);
void fix_m2i_sub(const fix_m2i_t *a, const fix_m2i_t *b, fix_m2i_t *out);

/*
 * A P A' for A in Q(frac) and P int (e.g. rotating an mm^2 covariance by a Q16 rotation):
 * computed as (A P) then (A P) A', each rounded to the units of P: <= 1 LSB + |A|*0.5 LSB.
 */
void fix_m2i_sandwich_q(const fix_m2i_t *a, const fix_m2i_t *p, unsigned frac, fix_m2i_t *out);

/*
 * r' S^-1 r in Q16 for r in any unit u and S in u^2 (e.g. mm and mm^2), any int32 values.
 * Same method and bounds as fix_m2_mahalanobis.
 */
q16_t fix_m2i_mahalanobis_q16(const fix_v2i_t *r, const fix_m2i_t *s);

/*
 * Kalman gain K = P S^-1 in Q16 for P (any 2x2, not necessarily symmetric) and S (symmetric
 * positive definite) in the same units, any int32 values. Returns false (leaving *k
 * untouched) if S is not positive definite or an element of K saturates. Elements of P and S
 * up to 2^30 are used exactly: |error| <= 0.5 LSB + 2^-29 * |K|. Larger ones are first
 * rounded to 30 bits, adding up to 2^-29 * cond(S) * max|K|.
 */
bool fix_m2i_gain_q16(const fix_m2i_t *p, const fix_m2i_t *s, fix_m2_t *k);

/* ---- int32 4x4 */
void fix_m4i_mul_q(const fix_m4i_t *a, const fix_m4i_t *b, unsigned frac, fix_m4i_t *out);
void fix_m4i_mul_v_q(const fix_m4i_t *a, const fix_v4i_t *v, unsigned frac, fix_v4i_t *out);
void fix_m4i_transpose(const fix_m4i_t *a, fix_m4i_t *out);
void fix_m4i_add(const fix_m4i_t *a, const fix_m4i_t *b, fix_m4i_t *out);
void fix_m4i_sub(const fix_m4i_t *a, const fix_m4i_t *b, fix_m4i_t *out);

#endif /* CMPACK_FIX_MAT_H */
