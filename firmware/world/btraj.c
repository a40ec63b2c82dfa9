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
        entry->x_mm < -BTRAJ_POS_LIMIT_MM || entry->x_mm > BTRAJ_POS_LIMIT_MM ||
        entry->y_mm < -BTRAJ_POS_LIMIT_MM || entry->y_mm > BTRAJ_POS_LIMIT_MM) {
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

/* One axis. u[k] time (1/16 ms, centred), y[k] mm*16, w[k] Q20. Outputs slope a16, intercept
 * at u = u0 (mm*16) and the chi2 sum in Q16 units of (res/sigma)^2 (int64, unsaturated).
 * The normal equations divided by S: a = (Suy - Su Sy / S) / (Suu - Su^2 / S), A = Sy/S - a Su/S
 * (same solution; the division keeps every product in 64 bits). */
static void btraj_axis(unsigned n, const int32_t *u, const int32_t *y, const int32_t *w,
                       const int32_t *sig, int32_t u0, int64_t *a16_out, int32_t *y0_out,
                       int64_t *chi2_out)
{
    /* Bounds: |u| <= 2^16 (4 s span), |y| <= 2^18, w <= 2^20, n <= 2^5:
     * S <= 2^25, Suu <= 2^57, Sy <= 2^43, Suy <= 2^59; after centring |Su| <= S/2. */
    int64_t S = 0, Su = 0, Suu = 0, Sy = 0, Suy = 0;
    for (unsigned k = 0; k < n; k++) {
        S += w[k];
        Su += (int64_t)w[k] * u[k];
        Suu += (int64_t)w[k] * u[k] * u[k];
        Sy += (int64_t)w[k] * y[k];
        Suy += (int64_t)w[k] * u[k] * y[k];
    }
    /* Su / S in Q16: |Su / S| <= 1/2 (centred to the nearest 1/16 ms), so <= 2^15 */
    int64_t frac = btraj_div_round(Su * 65536, S);
    int64_t num = Suy - fix_round_shift64(frac * Sy, 16);      /* frac Sy <= 2^58 */
    int64_t D = Suu - btraj_div_round(Su * Su, S);             /* Su^2 <= 2^50 */
    int64_t a16 = D > 0 ? btraj_ratio_q16(num, D) : 0;
    /* The line and the residuals carry 12 more fractional bits (mm * 2^16) so the chi2 of
     * small residuals is not dominated by rounding the fitted line to 1/16 mm. */
    int64_t A12 = btraj_div_round(Sy * 4096, S) - fix_round_shift64(a16 * frac, 20); /* <= 2^61 */
    const int64_t lim = (int64_t)1 << 28; /* res^2 <= 2^56; 32 of them <= 2^61 */
    int64_t chi = 0;
    for (unsigned k = 0; k < n; k++) {
        int64_t pred = A12 + fix_round_shift64(a16 * u[k], BTRAJ_A_SHIFT - 12);
        int64_t res = (int64_t)y[k] * 4096 - pred;
        /* a degenerate window (entries within 1/16 ms) can give a huge slope: clamp (chi2
         * saturates anyway) */
        res = res > lim ? lim : (res < -lim ? -lim : res);
        int64_t s2 = ((int64_t)sig[k] * sig[k]) << 16; /* sigma in mm * 2^16, squared / 2^16 */
        /* (res / 2^16 / sigma)^2 in Q16 = res^2 / (sigma^2 * 2^16) */
        chi += (res * res + s2 / 2) / s2;
    }
    *a16_out = a16;
    *y0_out = fix_sat32(fix_round_shift64(A12 + fix_round_shift64(a16 * u0, BTRAJ_A_SHIFT - 12), 12));
    *chi2_out = chi;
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
    int32_t u[BTRAJ_CAPACITY], x[BTRAJ_CAPACITY], y[BTRAJ_CAPACITY], w[BTRAJ_CAPACITY];
    int32_t sig[BTRAJ_CAPACITY];
    int64_t t0 = btraj_at(bt, 0)->t_us;
    int32_t smin = BTRAJ_SIGMA_MAX_MM;
    for (unsigned k = 0; k < n; k++) {
        smin = fix_min(smin, btraj_at(bt, k)->sigma_mm);
    }
    int64_t S = 0, Su = 0;
    for (unsigned k = 0; k < n; k++) {
        const btraj_entry_t *e = btraj_at(bt, k);
        /* t in 1/16 ms: (t - t0) us * 16 / 1000, rounded; span <= 4 s -> |u| <= 64000 */
        int64_t dt = e->t_us - t0;
        u[k] = (int32_t)(dt >= 0 ? (dt * BTRAJ_T_PER_MS + 500) / 1000
                                 : -((-dt * BTRAJ_T_PER_MS + 500) / 1000));
        x[k] = e->x_mm * (1 << BTRAJ_Y_SHIFT);
        y[k] = e->y_mm * (1 << BTRAJ_Y_SHIFT);
        sig[k] = fix_min(e->sigma_mm, 32 * smin);
        /* (smin / sigma)^2 in Q20, >= 1024 because sigma <= 32 smin (relative error of a
         * weight <= 5e-4, of the weights of a 13:1 sigma range <= 8e-5) */
        w[k] = (int32_t)btraj_div_round((int64_t)smin * smin << BTRAJ_W_SHIFT,
                                        (int64_t)sig[k] * sig[k]);
        S += w[k];
        Su += (int64_t)w[k] * u[k];
    }
    /* centre: t_c = round(Su / S) */
    int32_t tc = (int32_t)(Su >= 0 ? (Su + S / 2) / S : -((-Su + S / 2) / S));
    for (unsigned k = 0; k < n; k++) {
        u[k] -= tc;
    }
    int64_t ax, ay, cx, cy;
    int32_t x0, y0;
    btraj_axis(n, u, x, w, sig, -tc, &ax, &x0, &cx);
    btraj_axis(n, u, y, w, sig, -tc, &ay, &y0, &cy);
    /* w was relative to smin: chi2 is already in absolute (res / sigma)^2 via sig[] above.
     * Velocity mm/s * 16: a (mm*16 per 1/16 ms) * 16000 = mm*16 per s; a16 = a * 2^16. */
    fit->vx_mm_s_q4 = fix_sat32(fix_round_shift64(ax * 1000 * BTRAJ_T_PER_MS, BTRAJ_A_SHIFT));
    fit->vy_mm_s_q4 = fix_sat32(fix_round_shift64(ay * 1000 * BTRAJ_T_PER_MS, BTRAJ_A_SHIFT));
    fit->x_mm_q4 = x0;
    fit->y_mm_q4 = y0;
    int64_t chi = cx + cy;
    fit->chi2_q16 = fix_sat32(chi);
    int64_t dof = 2 * (int64_t)n - 4;
    fit->chi2_dof_q16 = dof > 0 ? fix_sat32((chi + dof / 2) / dof) : (chi == 0 ? 0 : FIX_MAX);
    fit->n = n;
    fit->t_us = t0;
    fit->valid = true;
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
    btraj_fit_t cur;
    for (unsigned i = lo; i <= hi; i++) {
        if (btraj_fit_last(bt, (uint8_t)i, &cur) != BTRAJ_OK) {
            continue;
        }
        /* <= : on equal chi2 per dof the longer fit wins */
        if (!fit->valid || cur.chi2_dof_q16 <= fit->chi2_dof_q16) {
            *fit = cur;
        }
    }
    return fit->valid ? BTRAJ_OK : BTRAJ_ERR_DATA;
}
