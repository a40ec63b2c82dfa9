/*
 * tilt.c - the body's tilt from objects of known size (see tilt.h for the method).
 */
#include "vision/tilt.h"

#include <string.h>

#define TILT_W_MAX ((int64_t)256 << 16) /* p / v: beyond it the observation alone decides */

void tilt_default_params(tilt_params_t *p)
{
    if (p == NULL) {
        return;
    }
    /* Start near the floor, as an untilted camera: a trotting one's wobble (3.7 deg RMS in the body
     * model) is learnt within about 40 observations, as each may raise the variance by at most 9/32 of
     * itself plus the floor's; starting high made an ideal camera's games worse (README issue 28).
     * Floor 0.05 deg, ceiling 8 deg. */
    p->sd_init_q16 = 286; /* 0.25 deg = 0.0043633 rad */
    p->sd_min_q16 = 57;   /* 0.05 deg */
    p->sd_max_q16 = 9150; /* 8 deg */
    p->rate_shift = 5;    /* an exponential mean over about 32 observations */
}

void tilt_init(tilt_t *t, const tilt_params_t *params)
{
    if (t == NULL) {
        return;
    }
    memset(t, 0, sizeof *t);
    if (params != NULL) {
        t->params = *params;
    } else {
        tilt_default_params(&t->params);
    }
    if (t->params.sd_min_q16 < 1) {
        t->params.sd_min_q16 = 1;
    }
    if (t->params.sd_max_q16 < t->params.sd_min_q16) {
        t->params.sd_max_q16 = t->params.sd_min_q16;
    }
    t->params.rate_shift = t->params.rate_shift > 16 ? 16 : t->params.rate_shift;
    const int64_t s = fix_clamp(t->params.sd_init_q16, t->params.sd_min_q16, t->params.sd_max_q16);
    t->var_q32 = s * s;
}

q16_t tilt_sd(const tilt_t *t)
{
    if (t == NULL) {
        return 0;
    }
    return (q16_t)fix_isqrt64((uint64_t)t->var_q32);
}

static int64_t tilt_clip(int64_t v, int64_t lim) { return v > lim ? lim : (v < -lim ? -lim : v); }

tilt_status_t tilt_estimate(tilt_t *t, const tilt_obs_t *obs, int n, tilt_est_t *out)
{
    if (t == NULL || out == NULL || n < 0 || n > TILT_OBS_MAX || (n > 0 && obs == NULL)) {
        return TILT_ERR_ARG;
    }
    memset(out, 0, sizeof *out);
    out->prior_sd_q16 = tilt_sd(t);
    const int64_t p = t->var_q32 > 0 ? t->var_q32 : 1; /* the prior's variance per axis */
    /* The normal equations of tilt.h, multiplied through by p: A in Q16, b in Q16 rad. */
    int64_t a11 = FIX_ONE, a12 = 0, a22 = FIX_ONE, b1 = 0, b2 = 0;
    for (int i = 0; i < n; i++) {
        const int64_t v = obs[i].var_q32 > 0 ? obs[i].var_q32 : 1;
        int64_t w = p * 65536 / v; /* Q16 */
        if (w > TILT_W_MAX) {
            w = TILT_W_MAX;
        }
        const int64_t j1 = obs[i].j_q16[0], j2 = obs[i].j_q16[1], r = obs[i].resid_q16;
        a11 += fix_round_shift64(w * j1 * j1, 32);
        a12 += fix_round_shift64(w * j1 * j2, 32);
        a22 += fix_round_shift64(w * j2 * j2, 32);
        b1 -= fix_round_shift64(w * j1 * r, 32);
        b2 -= fix_round_shift64(w * j2 * r, 32);
    }
    /* A is symmetric positive definite (I plus a sum of outer products): det >= 1 (Q16 >= 2^16). */
    int64_t det = fix_asr64(a11 * a22 - a12 * a12, 16); /* Q16 */
    det = det > 0 ? det : 1;
    const int64_t lim = 3 * (int64_t)t->params.sd_max_q16;
    const int64_t tp = tilt_clip((a22 * b1 - a12 * b2) / det, lim); /* Q16 rad */
    const int64_t tr = tilt_clip((a11 * b2 - a12 * b1) / det, lim);
    /* rad Q16 -> bam: 65536 / (2 pi) bam per rad = 10430.378; (x * 10430) / 65536 is 4e-5 off. */
    out->pitch_bam = (bam_t)fix_round_shift64(tp * 10430, 16);
    out->roll_bam = (bam_t)fix_round_shift64(tr * 10430, 16);
    out->applied = out->pitch_bam != 0 || out->roll_bam != 0;
    out->observations = (uint8_t)n;
    /* Learn s^2: each sample (r^2 - v) / |J|^2, clipped to +-(9 s^2 + floor^2); negative samples are
     * kept (clipping them at 0 biased an untilted camera's SD up to 0.17 deg for 0.3 deg of noise,
     * test_tilt), the mean is held at the floor. */
    const int64_t floor2 = (int64_t)t->params.sd_min_q16 * t->params.sd_min_q16;
    const int64_t ceil2 = (int64_t)t->params.sd_max_q16 * t->params.sd_max_q16;
    for (int i = 0; i < n; i++) {
        const int64_t j1 = obs[i].j_q16[0], j2 = obs[i].j_q16[1];
        const int64_t jj = fix_round_shift64(j1 * j1 + j2 * j2, 16); /* Q16 */
        if (jj < FIX_ONE / 16 || obs[i].estimate_only) {
            continue; /* the observation hardly sees the tilt, or is not to teach it */
        }
        const int64_t r = obs[i].resid_q16;
        int64_t s = (r * r - obs[i].var_q32) * 65536 / jj; /* Q32 rad^2 */
        const int64_t hi = 9 * t->var_q32 + floor2;
        s = s < -hi ? -hi : (s > hi ? hi : s);
        t->var_q32 += fix_round_shift64(s - t->var_q32, t->params.rate_shift);
        t->var_q32 = t->var_q32 < floor2 ? floor2 : (t->var_q32 > ceil2 ? ceil2 : t->var_q32);
        t->updates++;
    }
    return TILT_OK;
}
