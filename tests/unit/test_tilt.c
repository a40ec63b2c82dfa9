/*
 * test_tilt.c - the tilt estimate (firmware/vision/tilt.c) against cases solved by hand, against a
 * double-precision solve of the same normal equations, and its learnt SD against the SD of the
 * residuals it is fed (drawn here from a known tilt variance); bad input refused, state untouched.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "vision/tilt.h"

#define PI 3.14159265358979323846
#define Q16(x) ((int32_t)lround((x)*65536.0))

static double bam_rad(int32_t b) { return b * 2.0 * PI / 65536.0; }

static tilt_obs_t obs_of(double r_rad, double j1, double j2, double sd_rad)
{
    tilt_obs_t o;
    o.resid_q16 = Q16(r_rad);
    o.j_q16[0] = Q16(j1);
    o.j_q16[1] = Q16(j2);
    o.var_q32 = (int64_t)llround(sd_rad * sd_rad * 4294967296.0);
    return o;
}

/* A tilt whose learnt variance is exactly sd_rad^2 (var_q32 set directly: the prior of the solve). */
static void tilt_with_sd(tilt_t *t, double sd_rad)
{
    tilt_init(t, NULL);
    t->var_q32 = (int64_t)llround(sd_rad * sd_rad * 4294967296.0);
}

/* By hand: one observation J = (-1, 0), r = 0.02 rad, measurement variance equal to the prior's
 * (weight 1): A = diag(2, 1), b = (0.02, 0): pitch 0.01 rad (573 mdeg), roll 0. */
static void test_one_observation_by_hand(void **state)
{
    (void)state;
    tilt_t t;
    tilt_with_sd(&t, 0.05);
    tilt_obs_t o = obs_of(0.02, -1.0, 0.0, 0.05);
    tilt_est_t e;
    assert_int_equal(tilt_estimate(&t, &o, 1, &e), TILT_OK);
    assert_true(e.applied);
    assert_int_equal(e.observations, 1);
    assert_true(fabs(bam_rad(e.pitch_bam) - 0.01) < 2e-4);
    assert_int_equal(e.roll_bam, 0);
}

/* By hand: precise observations at bearing 0 (J = (-1, 0)) and 90 deg (J = (0, 1)) with residuals
 * 0.02 and -0.01 rad: the tilt that zeroes both, pitch 0.02, roll 0.01 rad (the prior's pull is
 * 1/(1 + 256) with the weight at its ceiling). */
static void test_two_bearings_by_hand(void **state)
{
    (void)state;
    tilt_t t;
    tilt_with_sd(&t, 0.06);
    tilt_obs_t o[2] = {obs_of(0.02, -1.0, 0.0, 0.0005), obs_of(-0.01, 0.0, 1.0, 0.0005)};
    tilt_est_t e;
    assert_int_equal(tilt_estimate(&t, o, 2, &e), TILT_OK);
    assert_true(fabs(bam_rad(e.pitch_bam) - 0.02 * 256.0 / 257.0) < 2e-4);
    assert_true(fabs(bam_rad(e.roll_bam) - 0.01 * 256.0 / 257.0) < 2e-4);
}

/* Against a double solve of (I + sum w J J^T) t = -sum w J r, w = min(s^2 / v, 256), over random
 * sets of one to five observations. */
static void test_against_double_solve(void **state)
{
    (void)state;
    uint32_t seed = 12345u;
    double worst = 0;
    for (int trial = 0; trial < 2000; trial++) {
        const int n = 1 + trial % TILT_OBS_MAX;
        tilt_obs_t o[TILT_OBS_MAX];
        seed = seed * 1664525u + 1013904223u;
        const double s = 0.005 + 0.08 * (seed >> 8) / 16777216.0;
        tilt_t t;
        tilt_with_sd(&t, s);
        double a11 = 1, a12 = 0, a22 = 1, b1 = 0, b2 = 0;
        for (int i = 0; i < n; i++) {
            double u[4];
            for (int k = 0; k < 4; k++) {
                seed = seed * 1664525u + 1013904223u;
                u[k] = (seed >> 8) / 16777216.0;
            }
            o[i] = obs_of(0.2 * (u[0] - 0.5), 4.0 * (u[1] - 0.5), 4.0 * (u[2] - 0.5), 0.001 + 0.02 * u[3]);
            /* the double solve from the quantised inputs */
            const double r = o[i].resid_q16 / 65536.0, j1 = o[i].j_q16[0] / 65536.0, j2 = o[i].j_q16[1] / 65536.0;
            const double v = (double)o[i].var_q32 / 4294967296.0;
            double w = ((double)t.var_q32 / 4294967296.0) / v;
            w = w > 256.0 ? 256.0 : w;
            a11 += w * j1 * j1;
            a12 += w * j1 * j2;
            a22 += w * j2 * j2;
            b1 -= w * j1 * r;
            b2 -= w * j2 * r;
        }
        const double det = a11 * a22 - a12 * a12;
        const double tp = (a22 * b1 - a12 * b2) / det, tr = (a11 * b2 - a12 * b1) / det;
        tilt_est_t e;
        assert_int_equal(tilt_estimate(&t, o, n, &e), TILT_OK);
        const double lim = 3 * t.params.sd_max_q16 / 65536.0;
        const double ep = fabs(bam_rad(e.pitch_bam) - fmax(-lim, fmin(lim, tp)));
        const double er = fabs(bam_rad(e.roll_bam) - fmax(-lim, fmin(lim, tr)));
        worst = fmax(worst, fmax(ep, er));
    }
    print_message("worst difference from the double solve: %.2e rad\n", worst);
    assert_true(worst < 3e-4); /* 1.5 bam of rounding plus the Q16 sums */
}

/* Standard normal deviates (Box-Muller over an LCG) for the learning tests. */
static double gauss(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    const double u1 = ((*s >> 8) + 0.5) / 16777216.0;
    *s = *s * 1664525u + 1013904223u;
    const double u2 = (*s >> 8) / 16777216.0;
    return sqrt(-2.0 * log(u1)) * cos(2.0 * PI * u2);
}

/* Residuals r = J t + noise with t drawn from N(0, s^2) per axis and noise N(0, v): the learnt SD
 * comes to s (E[r^2] = s^2 |J|^2 + v); with no tilt it stays near its floor. */
static double learn(double s_true, double v_sd, int count)
{
    tilt_t t;
    tilt_init(&t, NULL);
    uint32_t seed = 777u;
    for (int k = 0; k < count; k++) {
        const double tp = s_true * gauss(&seed), tr = s_true * gauss(&seed);
        const double psi = 2.0 * PI * k / 37.0;
        const double j1 = -cos(psi) - 0.15, j2 = sin(psi);
        const double r = -(j1 * tp + j2 * tr) + v_sd * gauss(&seed);
        tilt_obs_t o = obs_of(r, j1, j2, v_sd);
        tilt_est_t e;
        assert_int_equal(tilt_estimate(&t, &o, 1, &e), TILT_OK);
    }
    return tilt_sd(&t) / 65536.0;
}

static void test_learns_the_tilt_sd(void **state)
{
    (void)state;
    const double s = 3.0 * PI / 180.0, v = 0.3 * PI / 180.0;
    const double got = learn(s, v, 3000);
    print_message("true tilt SD 3.00 deg, learnt %.2f deg\n", got * 180.0 / PI);
    assert_true(fabs(got - s) < 0.2 * s);
    const double none = learn(0.0, v, 3000);
    print_message("no tilt (noise 0.30 deg): learnt %.3f deg\n", none * 180.0 / PI);
    assert_true(none < 0.1 * PI / 180.0);
}

/* A wild observation (a false ball) moves the variance by at most 9/32 of itself plus the floor's. */
static void test_one_outlier_bounded(void **state)
{
    (void)state;
    tilt_t t;
    tilt_with_sd(&t, 0.01);
    const int64_t before = t.var_q32;
    tilt_obs_t o = obs_of(0.5, -1.0, 0.0, 0.005);
    tilt_est_t e;
    assert_int_equal(tilt_estimate(&t, &o, 1, &e), TILT_OK);
    const int64_t floor2 = (int64_t)t.params.sd_min_q16 * t.params.sd_min_q16;
    assert_true(t.var_q32 <= before + (8 * before + floor2) / 32 + 1);
}

static void test_no_observation_no_correction(void **state)
{
    (void)state;
    tilt_t t;
    tilt_with_sd(&t, 0.05);
    tilt_est_t e;
    assert_int_equal(tilt_estimate(&t, NULL, 0, &e), TILT_OK);
    assert_false(e.applied);
    assert_int_equal(e.pitch_bam, 0);
    assert_int_equal(e.roll_bam, 0);
    assert_int_equal(e.observations, 0);
}

static void test_bad_input_refused(void **state)
{
    (void)state;
    tilt_t t;
    tilt_with_sd(&t, 0.05);
    tilt_t copy = t;
    tilt_obs_t o[TILT_OBS_MAX + 1];
    memset(o, 0, sizeof o);
    tilt_est_t e;
    assert_int_equal(tilt_estimate(&t, o, TILT_OBS_MAX + 1, &e), TILT_ERR_ARG);
    assert_int_equal(tilt_estimate(&t, o, -1, &e), TILT_ERR_ARG);
    assert_int_equal(tilt_estimate(&t, NULL, 1, &e), TILT_ERR_ARG);
    assert_int_equal(tilt_estimate(&t, o, 1, NULL), TILT_ERR_ARG);
    assert_int_equal(tilt_estimate(NULL, o, 1, &e), TILT_ERR_ARG);
    assert_memory_equal(&t, &copy, sizeof t);
    assert_int_equal(tilt_sd(NULL), 0);
}

/* Parameters out of range are brought into it (floor >= 1, ceiling >= floor, shift <= 16). */
static void test_params_sanitised(void **state)
{
    (void)state;
    tilt_params_t p;
    tilt_default_params(&p);
    p.sd_min_q16 = 0;
    p.sd_max_q16 = -5;
    p.rate_shift = 40;
    tilt_t t;
    tilt_init(&t, &p);
    assert_int_equal(t.params.sd_min_q16, 1);
    assert_int_equal(t.params.sd_max_q16, 1);
    assert_int_equal(t.params.rate_shift, 16);
    assert_true(t.var_q32 >= 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_observation_by_hand), cmocka_unit_test(test_two_bearings_by_hand),
        cmocka_unit_test(test_against_double_solve),    cmocka_unit_test(test_learns_the_tilt_sd),
        cmocka_unit_test(test_one_outlier_bounded),     cmocka_unit_test(test_no_observation_no_correction),
        cmocka_unit_test(test_bad_input_refused),       cmocka_unit_test(test_params_sanitised),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
