/* btraj.c - straight-line weighted least-squares fits of the ball history; see btraj.h. */
#include "world/btraj.h"

#include <string.h>

#define BTRAJ_W_SHIFT 20  /* weights Q20 */
#define BTRAJ_Y_SHIFT 4   /* positions mm * 16 */
#define BTRAJ_T_PER_MS 16 /* time unit 1/16 ms */
#define BTRAJ_A_SHIFT 16  /* slope * 2^16 */

void btraj_params_default(btraj_params_t *params)
{
    params->min_hist_len = 10;
    params->max_hist_len = 25;
}

void btraj_params_goalie(btraj_params_t *params)
{
    params->min_hist_len = 5;
    params->max_hist_len = 25;
}

btraj_status_t btraj_init(btraj_t *bt, const btraj_params_t *params)
{
    btraj_params_t def;
    if (bt == NULL) {
        return BTRAJ_ERR_ARG;
    }
    if (params == NULL) {
        btraj_params_default(&def);
        params = &def;
    }
    if (params->min_hist_len < BTRAJ_MIN_FIT || params->max_hist_len < params->min_hist_len ||
        params->max_hist_len > BTRAJ_CAPACITY) {
        return BTRAJ_ERR_ARG;
    }
    memset(bt, 0, sizeof(*bt));
    bt->params = *params;
    return BTRAJ_OK;
}

void btraj_clear(btraj_t *bt)
{
    bt->head = 0;
    bt->count = 0;
}

static const btraj_entry_t *btraj_at(const btraj_t *bt, unsigned k_from_newest)
{
    unsigned idx = (bt->head + bt->count - 1u - k_from_newest) % BTRAJ_CAPACITY;
    return &bt->e[idx];
}

btraj_status_t btraj_add(btraj_t *bt, const btraj_entry_t *entry)
{
    if (bt == NULL || entry == NULL || entry->sigma_mm < 1 || entry->sigma_mm > BTRAJ_SIGMA_MAX_MM ||
        entry->x_mm < -BTRAJ_POS_LIMIT_MM || entry->x_mm > BTRAJ_POS_LIMIT_MM || entry->y_mm < -BTRAJ_POS_LIMIT_MM ||
        entry->y_mm > BTRAJ_POS_LIMIT_MM) {
        return BTRAJ_ERR_ARG;
    }
    if (bt->count > 0 && entry->t_us <= btraj_at(bt, 0)->t_us) {
        return BTRAJ_ERR_TIME;
    }
    if (bt->count == BTRAJ_CAPACITY) {
        bt->head = (uint8_t)((bt->head + 1u) % BTRAJ_CAPACITY);
        bt->count--;
    }
    btraj_entry_t *e = &bt->e[(bt->head + bt->count) % BTRAJ_CAPACITY];
    memset(e, 0, sizeof(*e)); /* padding too: same data, same bytes */
    e->t_us = entry->t_us;
    e->x_mm = entry->x_mm;
    e->y_mm = entry->y_mm;
    e->sigma_mm = entry->sigma_mm;
    bt->count++;
    return BTRAJ_OK;
}

/* Entries (from the newest) within the span. */
static unsigned btraj_usable(const btraj_t *bt)
{
    if (bt->count == 0) {
        return 0;
    }
    int64_t t0 = btraj_at(bt, 0)->t_us;
    unsigned n = 0;
    while (n < bt->count && t0 - btraj_at(bt, n)->t_us <= (int64_t)BTRAJ_MAX_SPAN_MS * 1000) {
        n++;
    }
    return n;
}

/* round(num * 2^16 / den), den > 0, both scaled down together while num * 2^16 would not fit;
 * den keeps >= 2^40 significance in every case the fit produces (|num| / den <= 2^30). */
static int64_t btraj_ratio_q16(int64_t num, int64_t den)
{
    uint64_t an = num < 0 ? 0u - (uint64_t)num : (uint64_t)num;
    unsigned sh = 0;
    while ((an >> sh) >= ((uint64_t)1 << 46)) {
        sh++;
    }
    int64_t n2 = fix_round_shift64(num, sh);
    int64_t d2 = fix_round_shift64(den, sh);
    if (d2 <= 0) {
        return num < 0 ? -((int64_t)1 << 46) : ((int64_t)1 << 46);
    }
    int64_t q = n2 * 65536;
    int64_t half = d2 / 2;
    return q >= 0 ? (q + half) / d2 : -((-q + half) / d2);
}

static int64_t btraj_div_round(int64_t num, int64_t den) /* den > 0 */
{
    return num >= 0 ? (num + den / 2) / den : -((-num + den / 2) / den);
}

/* The history prepared once per call, newest first: times u (1/16 ms relative to the newest),
 * positions in mm * 16, relative weight w (Q20) and 2^30 / sigma (both of the clamped sigma) (for chi2
 * without a division per entry). */
typedef struct {
    int32_t u[BTRAJ_CAPACITY];
    int32_t y[2][BTRAJ_CAPACITY];
    int32_t w[BTRAJ_CAPACITY];
    int32_t rsig[BTRAJ_CAPACITY];
} btraj_prep_t;

/* Prepare the newest m entries; the weight reference sigma_min is over all m of them. */
static void btraj_prepare(const btraj_t *bt, unsigned m, btraj_prep_t *pp)
{
    int64_t t0 = btraj_at(bt, 0)->t_us;
    int32_t smin = BTRAJ_SIGMA_MAX_MM;
    for (unsigned k = 0; k < m; k++) {
        smin = fix_min(smin, btraj_at(bt, k)->sigma_mm);
    }
    for (unsigned k = 0; k < m; k++) {
        const btraj_entry_t *e = btraj_at(bt, k);
        /* t in 1/16 ms: (t - t0) us * 16 / 1000, rounded half away from zero; t <= t0 and
         * the span is <= 4 s, so 16 (t0 - t) <= 6.4e7 and a 32-bit division does */
        uint32_t back = (uint32_t)(t0 - e->t_us) * BTRAJ_T_PER_MS;
        pp->u[k] = -(int32_t)((back + 500u) / 1000u);
        pp->y[0][k] = e->x_mm * (1 << BTRAJ_Y_SHIFT);
        pp->y[1][k] = e->y_mm * (1 << BTRAJ_Y_SHIFT);
        int32_t sig = fix_min(e->sigma_mm, 32 * smin);
        /* (smin / sigma)^2 in Q20, >= 1024 because sigma <= 32 smin (relative error of a
         * weight <= 5e-4, of the weights of a 13:1 sigma range <= 8e-5) */
        pp->w[k] = (int32_t)btraj_div_round((int64_t)smin * smin << BTRAJ_W_SHIFT, (int64_t)sig * sig);
        /* 2^30 / sigma rounded, >= 107374 (sigma <= 10000): relative error <= 4.7e-6 */
        pp->rsig[k] = (int32_t)((((uint32_t)1 << 30) + (uint32_t)sig / 2u) / (uint32_t)sig);
    }
}

/* Weighted sums over the newest entries, extended one entry at a time (shared by every window
 * length). u relative to the newest entry: |u| <= 2^16, |y| <= 2^18, w <= 2^20, n <= 2^5:
 * S <= 2^25, |Su| <= 2^41, Suu <= 2^57, |Sy| <= 2^43, |Suy| <= 2^59. */
typedef struct {
    int64_t S, Su, Suu, Sy[2], Suy[2];
} btraj_sums_t;

static void btraj_sums_add(btraj_sums_t *s, const btraj_prep_t *pp, unsigned k)
{
    int64_t w = pp->w[k], wu = w * pp->u[k];
    s->S += w;
    s->Su += wu;
    s->Suu += wu * pp->u[k];
    for (unsigned ax = 0; ax < 2; ax++) {
        s->Sy[ax] += w * pp->y[ax][k];
        s->Suy[ax] += wu * pp->y[ax][k];
    }
}

/*
 * The fit over the newest n prepared entries from their sums. Centring at t_c (the weighted
 * mean time, rounded to 1/16 ms) is done on the sums by the exact shift identities
 *   Su' = Su - t_c S,  Suu' = Suu - 2 t_c Su + t_c^2 S,  Suy' = Suy - t_c Sy
 * (each term <= 2^59, so every intermediate fits int64): the same integers as summing the
 * centred times directly. Per axis, from the normal equations divided by S (every product
 * in 64 bits): a = (Suy' - Su' Sy / S) / (Suu' - Su'^2 / S), A = Sy / S - a Su' / S.
 * chi2 = sum ((y - A - a u) / sigma)^2 over the entries (a closed form from the sums, Syy -
 * ..., cancels catastrophically in 64 bits), each residual scaled by the precomputed
 * 2^31 / sigma: no division per entry.
 */
static void btraj_solve(const btraj_sums_t *s, const btraj_prep_t *pp, unsigned n, btraj_fit_t *fit)
{
    int64_t S = s->S;
    int32_t tc = (int32_t)btraj_div_round(s->Su, S);
    int64_t Su = s->Su - (int64_t)tc * S; /* |Su'| <= S / 2 */
    int64_t Suu = s->Suu - 2 * (int64_t)tc * s->Su + (int64_t)tc * tc * S;
    /* Su' / S in Q16: |Su' / S| <= 1/2, so <= 2^15 */
    int64_t frac = btraj_div_round(Su * 65536, S);
    int64_t D = Suu - btraj_div_round(Su * Su, S); /* Su'^2 <= 2^50 */
    int64_t a16[2], A12[2];
    for (unsigned ax = 0; ax < 2; ax++) {
        int64_t Sy = s->Sy[ax];
        int64_t Suy = s->Suy[ax] - (int64_t)tc * Sy;
        int64_t num = Suy - fix_round_shift64(frac * Sy, 16); /* frac Sy <= 2^58 */
        a16[ax] = D > 0 ? btraj_ratio_q16(num, D) : 0;
        /* The line and the residuals carry 12 more fractional bits (mm * 2^16) so the chi2 of
         * small residuals is not dominated by rounding the fitted line to 1/16 mm. */
        A12[ax] = btraj_div_round(Sy * 4096, S) - fix_round_shift64(a16[ax] * frac, 20);
    }
    /* Residuals in mm * 2^20, exact: y * 2^16 - A * 16 - a16 u (a16 u is mm * 2^20). Only
     * their squares matter, so the magnitude is used: clamped to 2^32 - 1 (4096 mm; a degenerate
     * window, entries within 1/16 ms, can give a huge slope, and chi2 saturates anyway), then
     * e = |res| / sigma in Q16 = |res| (2^30 / sigma) / 2^34, one 32 x 32 -> 64 bit product;
     * e clamped to 2^24 (e^2 / 2^16 = 2^32 saturates chi2 already), so the sum of 2 * 32
     * squares is <= 2^54. The slope times the time is one 32 x 32 product too unless the slope
     * is absurd (|a16| >= 2^31, over 2^15 mm/ms: a degenerate window). */
    const uint64_t lim = 0xFFFFFFFFu;
    const uint32_t elim = (uint32_t)1 << 24;
    uint64_t chi_sum = 0;
    for (unsigned ax = 0; ax < 2; ax++) {
        int64_t a = a16[ax], A20 = A12[ax] * 16;
        bool narrow = a >= INT32_MIN && a <= INT32_MAX;
        int32_t a32 = narrow ? (int32_t)a : 0;
        for (unsigned k = 0; k < n; k++) {
            int32_t uc = pp->u[k] - tc;
            int64_t au = narrow ? (int64_t)a32 * uc : a * uc;
            int64_t res = (int64_t)pp->y[ax][k] * 65536 - A20 - au;
            uint64_t m = res < 0 ? 0u - (uint64_t)res : (uint64_t)res;
            uint32_t m32 = (uint32_t)(m > lim ? lim : m);
            uint32_t e = (uint32_t)(((uint64_t)m32 * (uint32_t)pp->rsig[k] + ((uint64_t)1 << 33)) >> 34);
            e = e > elim ? elim : e;
            chi_sum += (uint64_t)e * e;
        }
    }
    int64_t chi = (int64_t)((chi_sum + 32768u) >> 16);
    /* Velocity mm/s * 16: a (mm*16 per 1/16 ms) * 16000 = mm*16 per s; a16 = a * 2^16. The
     * intercept: the line at the newest entry, u = -t_c. */
    fit->vx_mm_s_q4 = fix_sat32(fix_round_shift64(a16[0] * 1000 * BTRAJ_T_PER_MS, BTRAJ_A_SHIFT));
    fit->vy_mm_s_q4 = fix_sat32(fix_round_shift64(a16[1] * 1000 * BTRAJ_T_PER_MS, BTRAJ_A_SHIFT));
    fit->x_mm_q4 = fix_sat32(fix_round_shift64(A12[0] + fix_round_shift64(a16[0] * -tc, BTRAJ_A_SHIFT - 12), 12));
    fit->y_mm_q4 = fix_sat32(fix_round_shift64(A12[1] + fix_round_shift64(a16[1] * -tc, BTRAJ_A_SHIFT - 12), 12));
    fit->chi2_q16 = fix_sat32(chi);
    int64_t dof = 2 * (int64_t)n - 4;
    /* n >= BTRAJ_MIN_FIT: dof >= 2; a 32-bit division whenever the result can be unsaturated */
    fit->chi2_dof_q16 = chi < (int64_t)FIX_MAX ? (q16_t)(((uint32_t)chi + (uint32_t)dof / 2u) / (uint32_t)dof)
                                               : fix_sat32((chi + dof / 2) / dof);
    fit->n = (uint8_t)n;
    fit->valid = true;
}

/* Fits over the newest i entries for i in [lo, hi] (BTRAJ_MIN_FIT <= lo <= hi <= usable);
 * keeps the smallest chi2 per dof, the longer fit on ties. */
static void btraj_best(const btraj_t *bt, unsigned lo, unsigned hi, btraj_fit_t *fit)
{
    /* Only prepared entries are read: 1 <= lo <= hi <= BTRAJ_CAPACITY (the callers' bounds,
     * said again here for scan-build; a fit left invalid otherwise). */
    if (lo < 1u || lo > hi || hi > BTRAJ_CAPACITY) {
        return;
    }
    btraj_prep_t pp;
#ifdef __clang_analyzer__
    /* scan-build: its constraints do not relate two unknowns (lo <= hi), so it reads entries
     * lo - 1 < hi as possibly unprepared; for it alone the whole table starts at zero. */
    memset(&pp, 0, sizeof pp);
#endif
    btraj_sums_t sums;
    memset(&sums, 0, sizeof sums);
    btraj_prepare(bt, hi, &pp);
    for (unsigned k = 0; k + 1u < lo; k++) {
        btraj_sums_add(&sums, &pp, k);
    }
    btraj_fit_t cur;
    for (unsigned i = lo; i <= hi; i++) {
        btraj_sums_add(&sums, &pp, i - 1u);
        btraj_solve(&sums, &pp, i, &cur);
        /* <= : on equal chi2 per dof the longer fit wins */
        if (!fit->valid || cur.chi2_dof_q16 <= fit->chi2_dof_q16) {
            *fit = cur;
        }
    }
    fit->t_us = btraj_at(bt, 0)->t_us;
}

btraj_status_t btraj_fit_last(const btraj_t *bt, uint8_t n, btraj_fit_t *fit)
{
    if (fit != NULL) {
        memset(fit, 0, sizeof(*fit));
    }
    if (bt == NULL || fit == NULL || n < BTRAJ_MIN_FIT || n > bt->count) {
        return BTRAJ_ERR_ARG;
    }
    if (n > btraj_usable(bt)) {
        return BTRAJ_ERR_DATA;
    }
    btraj_best(bt, n, n, fit);
    return BTRAJ_OK;
}

btraj_status_t btraj_estimate(const btraj_t *bt, btraj_fit_t *fit)
{
    if (fit != NULL) {
        memset(fit, 0, sizeof(*fit));
    }
    if (bt == NULL || fit == NULL) {
        return BTRAJ_ERR_ARG;
    }
    unsigned usable = btraj_usable(bt);
    unsigned lo = bt->params.min_hist_len;
    unsigned hi = bt->params.max_hist_len < usable ? bt->params.max_hist_len : usable;
    if (usable < lo) {
        return BTRAJ_ERR_DATA;
    }
    btraj_best(bt, lo, hi, fit);
    return fit->valid ? BTRAJ_OK : BTRAJ_ERR_DATA;
}
