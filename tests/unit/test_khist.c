/* test_khist.c - the kick lab's ball history and trajectory fit (behavior/khist.h) against the
 * double-precision reference (tests/ref/ref_kfit.h) on made-up histories: straight rolls at
 * many angles with deceleration and noise, unknown frames, the 20-of-25 rule, the window, a
 * ball that does not move, and bad input leaving the state as it was. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <string.h>

#include <cmocka.h>

#include "behavior/khist.h"
#include "ref/ref_kfit.h"

#define PI 3.14159265358979323846
#define FRAME_US 33333

static uint32_t lcg = 12345u;
static double noise_mm(double amp)
{
    lcg = lcg * 1664525u + 1013904223u;
    return amp * ((double)(lcg >> 8) / 16777216.0 - 0.5);
}

typedef struct {
    double t[40], x[40], y[40];
    int seen[40];
    int n;
} hist_t;

/* A ball rolling from (x0, y0) at angle a (deg, CCW), v0 mm/s, decelerating 800 mm/s^2,
 * n frames from t0; `unseen` marks frames (bit k: frame k) not seen; noise amplitude in mm. */
static void roll(hist_t *h, khist_t *kh, double a_deg, double v0, int n, uint64_t unseen, double amp)
{
    const double a = a_deg * PI / 180.0;
    h->n = n;
    for (int k = 0; k < n; k++) {
        const double tt = 0.7 + k * FRAME_US * 1e-6;
        const double s = v0 * tt - 400.0 * tt * tt;
        h->t[k] = (double)(1000000 + (int64_t)k * FRAME_US);
        h->x[k] = round(230 + s * cos(a) + noise_mm(amp));
        h->y[k] = round(s * sin(a) + noise_mm(amp));
        h->seen[k] = !((unseen >> k) & 1u);
        /* An unseen frame's coordinates are junk: the fit must not read them. */
        assert_int_equal(khist_push(kh, (int64_t)h->t[k], h->seen[k], h->seen[k] ? (int32_t)h->x[k] : 9999,
                                    h->seen[k] ? (int32_t)h->y[k] : -9999),
                         KHIST_OK);
    }
}

static khist_t fresh(void)
{
    khist_params_t p;
    khist_default_params(&p);
    khist_t h;
    assert_int_equal(khist_init(&h, &p), KHIST_OK);
    return h;
}

static double bam_to_deg(int32_t b) { return b * 360.0 / 65536.0; }

static void test_angles_against_reference(void **state)
{
    (void)state;
    const double angles[] = {0, 2.1, -15, 45, 72.6, -70.4, 89.5, 135, -170, 179.5};
    for (size_t i = 0; i < sizeof angles / sizeof angles[0]; i++) {
        for (int noisy = 0; noisy < 2; noisy++) {
            khist_t kh = fresh();
            hist_t h;
            roll(&h, &kh, angles[i], 1800, KHIST_FRAMES, 0, noisy ? 40 : 0);
            const ref_kfit_t r = ref_kfit(h.t, h.x, h.y, h.seen, h.n);
            const khist_fit_t f = khist_fit(&kh);
            assert_int_equal(f.status, KHIST_OK);
            assert_int_equal(f.frames, KHIST_FRAMES);
            assert_int_equal(f.seen, r.seen);
            double d = bam_to_deg(f.angle_bam) - r.angle_rad * 180.0 / PI;
            d = fmod(d + 540.0, 360.0) - 180.0;
            assert_true(fabs(d) < 0.02); /* atan2's 1 bam (0.0055 deg) and the scaling */
            assert_true(fabs(f.speed_mm_s - r.speed * 1e6) <= 1.0 + 1e-3 * r.speed * 1e6);
            if (!noisy) {
                /* Without noise the direction is the roll's own (positions rounded to the mm). */
                double e = bam_to_deg(f.angle_bam) - angles[i];
                e = fmod(e + 540.0, 360.0) - 180.0;
                assert_true(fabs(e) < 0.1);
            }
        }
    }
}

static void test_twenty_of_twenty_five(void **state)
{
    (void)state;
    /* Five unknown frames (spread out): kept, fitted on the 20 seen. */
    khist_t kh = fresh();
    hist_t h;
    roll(&h, &kh, 30, 1500, KHIST_FRAMES, (1u << 0) | (1u << 6) | (1u << 12) | (1u << 18) | (1u << 24), 20);
    khist_fit_t f = khist_fit(&kh);
    const ref_kfit_t r = ref_kfit(h.t, h.x, h.y, h.seen, h.n);
    assert_int_equal(f.status, KHIST_OK);
    assert_int_equal(f.seen, 20);
    assert_int_equal(r.seen, 20);
    assert_true(fabs(bam_to_deg(f.angle_bam) - r.angle_rad * 180.0 / PI) < 0.02);
    /* Six unknown frames: discarded. */
    kh = fresh();
    roll(&h, &kh, 30, 1500, KHIST_FRAMES, 0x3fu << 10, 20);
    f = khist_fit(&kh);
    assert_int_equal(f.status, KHIST_TOO_FEW);
    assert_int_equal(f.seen, 19);
    assert_int_equal(f.frames, KHIST_FRAMES);
}

static void test_window_is_the_last_25(void **state)
{
    (void)state;
    khist_t kh = fresh();
    /* Ten frames of a ball going the other way first: they leave the window. */
    for (int k = 0; k < 10; k++) {
        assert_int_equal(khist_push(&kh, k * FRAME_US, true, 230 - 50 * k, 80 * k), KHIST_OK);
    }
    hist_t h;
    khist_t probe = fresh();
    for (int k = 0; k < KHIST_FRAMES; k++) {
        /* The same roll into both, later in time in kh. */
        const double tt = 0.7 + k * FRAME_US * 1e-6, s = 1800 * tt - 400 * tt * tt;
        h.t[k] = (double)(1000000 + (int64_t)k * FRAME_US);
        h.x[k] = round(230 + s * cos(0.3));
        h.y[k] = round(s * sin(0.3));
        h.seen[k] = 1;
        assert_int_equal(khist_push(&kh, (int64_t)h.t[k], true, (int32_t)h.x[k], (int32_t)h.y[k]), KHIST_OK);
        assert_int_equal(khist_push(&probe, (int64_t)h.t[k], true, (int32_t)h.x[k], (int32_t)h.y[k]), KHIST_OK);
    }
    const khist_fit_t a = khist_fit(&kh), b = khist_fit(&probe);
    assert_int_equal(a.status, KHIST_OK);
    assert_int_equal(a.angle_bam, b.angle_bam);
    assert_int_equal(a.speed_mm_s, b.speed_mm_s);
    assert_int_equal(a.seen, 25);
}

static void test_short_history_and_no_motion(void **state)
{
    (void)state;
    khist_t kh = fresh();
    khist_fit_t f = khist_fit(&kh);
    assert_int_equal(f.status, KHIST_TOO_FEW);
    assert_int_equal(f.frames, 0);
    /* 21 frames only, all seen: enough. */
    hist_t h;
    roll(&h, &kh, -45, 1500, 21, 0, 0);
    f = khist_fit(&kh);
    assert_int_equal(f.status, KHIST_OK);
    assert_int_equal(f.frames, 21);
    /* A ball lying still (the kick missed it), seen every frame with 3 mm of jitter. */
    kh = fresh();
    for (int k = 0; k < KHIST_FRAMES; k++) {
        assert_int_equal(khist_push(&kh, (int64_t)k * FRAME_US, true, 230 + (k % 3) - 1, (k % 2) * 2), KHIST_OK);
    }
    f = khist_fit(&kh);
    assert_int_equal(f.status, KHIST_NO_MOTION);
    assert_true(f.speed_mm_s < 100);
    /* All frames at one time: no line at all. */
    kh = fresh();
    for (int k = 0; k < KHIST_FRAMES; k++) {
        assert_int_equal(khist_push(&kh, 5000, true, 230 + k, 0), KHIST_OK);
    }
    assert_int_equal(khist_fit(&kh).status, KHIST_NO_MOTION);
}

static void test_bad_input_leaves_state(void **state)
{
    (void)state;
    khist_params_t p;
    khist_default_params(&p);
    khist_t kh;
    p.min_seen = 26;
    assert_int_equal(khist_init(&kh, &p), KHIST_ERR_ARG);
    p.min_seen = 1;
    assert_int_equal(khist_init(&kh, &p), KHIST_ERR_ARG);
    assert_int_equal(khist_init(NULL, &p), KHIST_ERR_ARG);
    kh = fresh();
    assert_int_equal(khist_push(&kh, 100000, true, 10, 20), KHIST_OK);
    khist_t copy = kh;
    assert_int_equal(khist_push(&kh, 99999, true, 10, 20), KHIST_ERR_ARG); /* time backwards */
    assert_memory_equal(&kh, &copy, sizeof kh);
    assert_int_equal(khist_push(NULL, 0, true, 0, 0), KHIST_ERR_ARG);
    /* Positions beyond the clamp are held at it, not wrapped. */
    assert_int_equal(khist_push(&kh, 200000, true, INT32_MAX, INT32_MIN), KHIST_OK);
    assert_int_equal(kh.e[1].x_mm, KHIST_MAX_ABS_MM);
    assert_int_equal(kh.e[1].y_mm, -KHIST_MAX_ABS_MM);
    khist_clear(&kh);
    assert_int_equal(khist_fit(&kh).frames, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_angles_against_reference), cmocka_unit_test(test_twenty_of_twenty_five),
        cmocka_unit_test(test_window_is_the_last_25),    cmocka_unit_test(test_short_history_and_no_motion),
        cmocka_unit_test(test_bad_input_leaves_state),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
