/* khist.c - the angle trials' ball history and its line fit; see khist.h. */
#include "behavior/khist.h"

#include <string.h>

#include "fix/fix.h"
#include "fix/fix_trig.h"

void khist_default_params(khist_params_t *p)
{
    p->min_seen = 20;        /* report 6.1: "a minimum of 20 out of the last 25 vision frames" */
    p->min_speed_mm_s = 100; /* a kicked ball rolls at over 1 m/s in the window */
}

khist_status_t khist_init(khist_t *h, const khist_params_t *p)
{
    if (h == NULL || p == NULL || p->min_seen < 2 || p->min_seen > KHIST_FRAMES || p->min_speed_mm_s < 0) {
        return KHIST_ERR_ARG;
    }
    memset(h, 0, sizeof *h);
    h->params = *p;
    return KHIST_OK;
}

void khist_clear(khist_t *h) { h->n = 0; }

khist_status_t khist_push(khist_t *h, int64_t t_us, bool seen, int32_t x_mm, int32_t y_mm)
{
    if (h == NULL || (h->n > 0 && t_us < h->e[(h->n - 1) % KHIST_FRAMES].t_us)) {
        return KHIST_ERR_ARG;
    }
    khist_entry_t *e = &h->e[h->n % KHIST_FRAMES];
    e->t_us = t_us;
    e->seen = seen;
    e->x_mm = seen ? fix_clamp(x_mm, -KHIST_MAX_ABS_MM, KHIST_MAX_ABS_MM) : 0;
    e->y_mm = seen ? fix_clamp(y_mm, -KHIST_MAX_ABS_MM, KHIST_MAX_ABS_MM) : 0;
    /* Wraps only after 2^32 frames (four years at 30 Hz); the ring index stays consistent. */
    h->n = h->n == UINT32_MAX ? KHIST_FRAMES : h->n + 1;
    return KHIST_OK;
}

/* Shifts a and b right together until both fit in 30 bits (their ratio kept). */
static void khist_scale(int64_t *a, int64_t *b)
{
    while (*a > (1 << 29) || *a < -(1 << 29) || *b > (1 << 29) || *b < -(1 << 29)) {
        *a /= 2;
        *b /= 2;
    }
}

khist_fit_t khist_fit(const khist_t *h)
{
    khist_fit_t f = {KHIST_TOO_FEW, 0, 0, 0, 0};
    if (h->n == 0) {
        return f;
    }
    f.frames = h->n < KHIST_FRAMES ? h->n : KHIST_FRAMES;
    const uint32_t first = h->n - f.frames;
    const int64_t t_new = h->e[(h->n - 1) % KHIST_FRAMES].t_us;
    /* Exact integer sums over the seen entries: t in us before the newest (< 2^24), x, y in mm
     * (< 2^14): n * sum(x t) < 2^48, sum(x) sum(t) < 2^48, n * sum(t^2) < 2^58. */
    int64_t st = 0, sx = 0, sy = 0, sxt = 0, syt = 0, stt = 0;
    int64_t n = 0;
    for (uint32_t k = first; k != h->n; k++) {
        const khist_entry_t *e = &h->e[k % KHIST_FRAMES];
        if (!e->seen) {
            continue;
        }
        const int64_t age = t_new - e->t_us;
        const int64_t t = KHIST_MAX_SPAN_US - (age < KHIST_MAX_SPAN_US ? age : KHIST_MAX_SPAN_US);
        n++;
        st += t;
        sx += e->x_mm;
        sy += e->y_mm;
        sxt += e->x_mm * t;
        syt += e->y_mm * t;
        stt += t * t;
    }
    f.seen = (uint32_t)n;
    if (f.seen < h->params.min_seen) {
        return f;
    }
    /* n^2 times the covariances: the 1/n^2 cancels in the direction and is kept for the speed. */
    int64_t cxt = n * sxt - sx * st, cyt = n * syt - sy * st;
    const int64_t ctt = n * stt - st * st;
    f.status = KHIST_NO_MOTION;
    if (ctt <= 0) {
        return f;
    }
    /* Speed = |(cxt, cyt)| / ctt in mm/us; with both scaled by 2^s: |.| * 2^s * 1e6 / ctt. */
    int64_t ax = cxt, ay = cyt;
    unsigned s = 0;
    while (ax > (1 << 29) || ax < -(1 << 29) || ay > (1 << 29) || ay < -(1 << 29)) {
        ax /= 2;
        ay /= 2;
        s++;
    }
    const int64_t len = fix_hypot((int32_t)ax, (int32_t)ay);
    /* len < 2^30; len * 1e6 < 2^50; shifting by s first would overflow, so divide first. */
    const int64_t den = s > 0 ? (ctt >> s) : ctt;
    f.speed_mm_s = den > 0 ? fix_sat32(len * 1000000 / den) : INT32_MAX;
    khist_scale(&cxt, &cyt);
    f.angle_bam = fix_atan2((int32_t)cyt, (int32_t)cxt);
    if (f.speed_mm_s >= h->params.min_speed_mm_s) {
        f.status = KHIST_OK;
    }
    return f;
}
