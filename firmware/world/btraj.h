/*
 * btraj.h - ball velocity by regression over the ball's recent positions (report section 3.2).
 *
 * Needs:    ball positions with times and their standard deviations (btraj_add), newest last.
 * Provides: btraj_fit_last (the report's fit(): one straight-line fit per axis over the last n
 *           entries, velocity, intercept, chi-squared) and btraj_estimate (fits over the last i
 *           entries for i in [min_hist_len, max_hist_len], the best by chi-squared).
 * Params:   btraj_params_t: min_hist_len, max_hist_len (report: 10 and 25; goalie 5 and 25).
 *
 * The fit (weighted least squares, written from the normal equations): per axis, minimise
 *   chi2 = sum_k ((y_k - A - a u_k) / sigma_k)^2,  u_k = t_k - t_c,
 * with weights w_k = 1 / sigma_k^2: with S = sum w, Su = sum w u, Suu = sum w u^2, Sy = sum w y,
 * Suy = sum w u y and D = S Suu - Su^2:  a = (S Suy - Su Sy) / D,  A = (Sy - a Su) / S.
 * t_c is the weighted mean time rounded to 1/16 ms, so Su is nearly 0 and the products stay in
 * 64 bits; the formulas are exact for any t_c. Velocity = a, intercept = the line at the
 * newest entry's time, chi2 = both axes' sums (2n - 4 degrees of freedom).
 * Choosing between lengths: raw chi2 always favours the shortest fit, so the best fit is the
 * one with the smallest chi2 per degree of freedom (ties: the longer fit, more data).
 *
 * Cost (issue 7): the fits over i = min..max entries share their sums: S, Su, Suu, Sy, Suy
 * are accumulated once from the newest entry backwards and centred per fit by exact integer
 * shift identities, so a fit costs 7 divisions; chi2 sums the residuals (a closed form from
 * the sums cancels catastrophically in 64 bits) scaled by a precomputed 2^30 / sigma. So that
 * the windows share weights, btraj_estimate takes sigma_min (the weight reference and the
 * 32 sigma_min clamp) over the last min(max_hist_len, usable) entries; btraj_fit_last(n) over
 * its n entries, so a fit of estimate can differ from btraj_fit_last of the same length in
 * weight rounding, and in the clamp when sigmas in the longer window span more than 32:1.
 * Scaling: times in 1/16 ms (62.5 us) relative to the newest entry (span <= BTRAJ_MAX_SPAN_MS), positions
 * in mm * 16, weights (sigma_min / sigma_k)^2 in Q20 (sigma clamped to [1, 32 sigma_min] mm of
 * the window), slope in (mm*16)/(ms*4) * 2^16. Every sum and product fits int64 (bounds at
 * each step in btraj.c). Accuracy against a double closed form (tests/ref/ref_fit.c):
 * velocity within 0.05 mm/s + 1e-4 relative, intercept within 0.1 mm, chi2 within 1e-3
 * relative + 2 LSB of Q16 (test_btraj.c).
 */
#ifndef CMPACK_BTRAJ_H
#define CMPACK_BTRAJ_H

#include <stdbool.h>
#include <stdint.h>

#include "fix/fix.h"

#define BTRAJ_CAPACITY 32
#define BTRAJ_MIN_FIT 3        /* a line with chi2 needs 2n - 4 > 0 */
#define BTRAJ_MAX_SPAN_MS 4000 /* entries older than this (from the newest) are not used */
#define BTRAJ_POS_LIMIT_MM 16000
#define BTRAJ_SIGMA_MAX_MM 10000

typedef enum { BTRAJ_OK = 0, BTRAJ_ERR_ARG, BTRAJ_ERR_TIME, BTRAJ_ERR_DATA } btraj_status_t;

typedef struct {
    uint8_t min_hist_len;
    uint8_t max_hist_len;
} btraj_params_t;

typedef struct {
    int64_t t_us;
    int32_t x_mm;
    int32_t y_mm;
    int32_t sigma_mm; /* standard deviation of the position, >= 1 */
} btraj_entry_t;

typedef struct {
    bool valid;
    uint8_t n;          /* entries used */
    int64_t t_us;       /* time of the newest entry: where the intercept is */
    int32_t vx_mm_s_q4; /* velocity, mm/s * 16 */
    int32_t vy_mm_s_q4;
    int32_t x_mm_q4; /* fitted position at t_us, mm * 16 */
    int32_t y_mm_q4;
    q16_t chi2_q16;     /* both axes, saturating at FIX_MAX */
    q16_t chi2_dof_q16; /* chi2 / (2n - 4) */
} btraj_fit_t;

typedef struct {
    btraj_params_t params;
    btraj_entry_t e[BTRAJ_CAPACITY]; /* ring, oldest at head */
    uint8_t head;
    uint8_t count;
} btraj_t;

void btraj_params_default(btraj_params_t *params);                    /* 10, 25 */
void btraj_params_goalie(btraj_params_t *params);                     /* 5, 25 */
btraj_status_t btraj_init(btraj_t *bt, const btraj_params_t *params); /* NULL: default */
void btraj_clear(btraj_t *bt);

/* Appends (a full history drops its oldest). Time must increase strictly (BTRAJ_ERR_TIME). */
btraj_status_t btraj_add(btraj_t *bt, const btraj_entry_t *entry);

/* The fit over the last n entries (BTRAJ_MIN_FIT <= n <= count, all within the span). */
btraj_status_t btraj_fit_last(const btraj_t *bt, uint8_t n, btraj_fit_t *fit);

/* Best fit over i in [min_hist_len, min(max_hist_len, usable entries)]. BTRAJ_ERR_DATA (fit
 * invalid) when fewer than min_hist_len usable entries. */
btraj_status_t btraj_estimate(const btraj_t *bt, btraj_fit_t *fit);

#endif /* CMPACK_BTRAJ_H */
