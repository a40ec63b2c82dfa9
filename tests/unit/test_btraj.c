/* test_btraj.c - trajectory fits against the double closed form (tests/ref/ref_fit.c) on exact
 * and noisy lines, the best-of-lengths choice, and the history's rules. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "ref/ref_fit.h"
#include "world/btraj.h"

static uint64_t rng_s = 99;
static double urand(void)
{
    rng_s = rng_s * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(rng_s >> 11) * (1.0 / 9007199254740992.0);
}
static double grand(void)
{
    double u = urand(), v = urand();
    return sqrt(-2.0 * log(u + 1e-300)) * cos(6.283185307179586 * v);
}

/* Compare btraj_fit_last over the last n with the reference on the same integer data. */
static void check_against_ref(const btraj_t *bt, uint8_t n)
{
    double t[BTRAJ_CAPACITY], x[BTRAJ_CAPACITY], y[BTRAJ_CAPACITY], s[BTRAJ_CAPACITY];
    int64_t t0 = 0;
    for (int k = 0; k < n; k++) {
        const btraj_entry_t *e = &bt->e[(bt->head + bt->count - n + k) % BTRAJ_CAPACITY];
        if (k == n - 1) {
            t0 = e->t_us;
        }
        t[k] = (double)e->t_us / 1e6;
        x[k] = e->x_mm;
        y[k] = e->y_mm;
        s[k] = e->sigma_mm;
    }
    for (int k = 0; k < n; k++) {
        t[k] -= (double)t0 / 1e6; /* seconds relative to the newest: intercept at t = 0 */
    }
    ref_fit_t fx = ref_fit_line(t, x, s, n), fy = ref_fit_line(t, y, s, n);
    btraj_fit_t f;
    assert_int_equal(btraj_fit_last(bt, n, &f), BTRAJ_OK);
    double vx = f.vx_mm_s_q4 / 16.0, vy = f.vy_mm_s_q4 / 16.0;
    assert_true(fabs(vx - fx.a) <= 0.05 + 1e-4 * fabs(fx.a));
    assert_true(fabs(vy - fy.a) <= 0.05 + 1e-4 * fabs(fy.a));
    if (fabs(f.x_mm_q4 / 16.0 - fx.b) > 0.1)
        print_message("n %u x0 %.4f ref %.4f vx %.3f ref %.3f\n", n, f.x_mm_q4 / 16.0, fx.b, vx, fx.a);
    assert_true(fabs(f.x_mm_q4 / 16.0 - fx.b) <= 0.1);
    assert_true(fabs(f.y_mm_q4 / 16.0 - fy.b) <= 0.1);
    double chi = fx.chi2 + fy.chi2;
    if (fabs(f.chi2_q16 / 65536.0 - chi) > 1e-3 * chi + 3.0 / 65536.0)
        print_message("n %u chi %.6f ref %.6f\n", n, f.chi2_q16 / 65536.0, chi);
    assert_true(fabs(f.chi2_q16 / 65536.0 - chi) <= 1e-3 * chi + 3.0 / 65536.0);
}

static void test_exact_line(void **state)
{
    (void)state;
    btraj_t bt;
    assert_int_equal(btraj_init(&bt, NULL), BTRAJ_OK);
    /* x = 100 + 1.2 mm/ms t, y = -50 - 0.4 mm/ms t, 32 ms apart: exactly representable */
    for (int k = 0; k < 25; k++) {
        btraj_entry_t e = {(int64_t)k * 32000, 100 + 12 * k * 32 / 10, -50 - 4 * k * 32 / 10, 20};
        assert_int_equal(btraj_add(&bt, &e), BTRAJ_OK);
    }
    btraj_fit_t f;
    assert_int_equal(btraj_fit_last(&bt, 25, &f), BTRAJ_OK);
    /* integer positions round 38.4 mm per step: slope 1200 mm/s within rounding of the data */
    check_against_ref(&bt, 25);
    assert_true(abs(f.vx_mm_s_q4 - 1200 * 16) <= 16 * 2);
    btraj_t b2;
    assert_int_equal(btraj_init(&b2, NULL), BTRAJ_OK);
    for (int k = 0; k < 25; k++) { /* 1 m/s = 33 mm per 33 ms: exactly integer */
        btraj_entry_t e = {(int64_t)k * 33000, 33 * k, 500, 10};
        assert_int_equal(btraj_add(&b2, &e), BTRAJ_OK);
    }
    assert_int_equal(btraj_estimate(&b2, &f), BTRAJ_OK);
    assert_int_equal(f.vx_mm_s_q4, 1000 * 16);
    assert_int_equal(f.vy_mm_s_q4, 0);
    assert_int_equal(f.x_mm_q4, 33 * 24 * 16);
    assert_int_equal(f.chi2_q16, 0);
    assert_int_equal(f.n, 25); /* ties go to the longest fit */
}

static void test_noisy_lines_match_reference(void **state)
{
    (void)state;
    for (int run = 0; run < 200; run++) {
        btraj_t bt;
        assert_int_equal(btraj_init(&bt, NULL), BTRAJ_OK);
        double vx = (urand() - 0.5) * 4000, vy = (urand() - 0.5) * 4000;
        double x0 = (urand() - 0.5) * 4000, y0 = (urand() - 0.5) * 3000;
        int64_t t = 0;
        for (int k = 0; k < 25; k++) {
            t += 25000 + 125 * (int64_t)(urand() * 160); /* irregular, on the 62.5 us grid */
            int32_t sig = 5 + (int32_t)(urand() * 60);
            double ts = (double)t / 1e6;
            btraj_entry_t e = {t, (int32_t)lround(x0 + vx * ts + grand() * sig),
                               (int32_t)lround(y0 + vy * ts + grand() * sig), sig};
            assert_int_equal(btraj_add(&bt, &e), BTRAJ_OK);
        }
        for (uint8_t n = 3; n <= 25; n += 11) {
            check_against_ref(&bt, n);
        }
    }
}

/* A ball rolling towards the goalie, then deflected: the best fit uses only entries after the
 * deflection (a longer window straddles the corner and its chi2 per dof explodes). */
static void test_best_fit_after_deflection(void **state)
{
    (void)state;
    btraj_t bt;
    btraj_params_t p;
    btraj_params_goalie(&p);
    assert_int_equal(btraj_init(&bt, &p), BTRAJ_OK);
    int32_t x = 0, y = 0;
    for (int k = 0; k < 30; k++) {
        if (k < 22) {
            x += 40;
        } else {
            y -= 40;
        }
        btraj_entry_t e = {(int64_t)k * 33000, x, y, 10};
        assert_int_equal(btraj_add(&bt, &e), BTRAJ_OK);
    }
    btraj_fit_t f;
    assert_int_equal(btraj_estimate(&bt, &f), BTRAJ_OK);
    print_message("deflection: best n %u chi2/dof %.3f, vy %.1f mm/s\n", f.n, f.chi2_dof_q16 / 65536.0,
                  f.vy_mm_s_q4 / 16.0);
    assert_int_equal(f.n, 9); /* the corner point lies on the new line too */
    assert_true(abs(f.vx_mm_s_q4) <= 16);
    assert_true(abs(f.vy_mm_s_q4 + 16 * 40000 / 33) <= 16 * 2);
    /* the default parameters (min 10) cannot see only the new part: worse chi2 */
    btraj_t b2;
    assert_int_equal(btraj_init(&b2, NULL), BTRAJ_OK);
    memcpy(b2.e, bt.e, sizeof b2.e);
    b2.head = bt.head;
    b2.count = bt.count;
    btraj_fit_t g;
    assert_int_equal(btraj_estimate(&b2, &g), BTRAJ_OK);
    assert_true(g.n >= 10);
    assert_true(g.chi2_dof_q16 > f.chi2_dof_q16);
}

static void test_history_rules(void **state)
{
    (void)state;
    btraj_t bt;
    assert_int_equal(btraj_init(&bt, NULL), BTRAJ_OK);
    btraj_fit_t f;
    assert_int_equal(btraj_estimate(&bt, &f), BTRAJ_ERR_DATA);
    assert_false(f.valid);
    for (int k = 0; k < 40; k++) {
        btraj_entry_t e = {(int64_t)k * 33000, k, 0, 10};
        assert_int_equal(btraj_add(&bt, &e), BTRAJ_OK);
    }
    assert_int_equal(bt.count, BTRAJ_CAPACITY); /* oldest dropped */
    assert_int_equal(bt.e[bt.head].x_mm, 40 - BTRAJ_CAPACITY);
    btraj_t copy = bt;
    btraj_entry_t old = {39 * 33000, 0, 0, 10};
    assert_int_equal(btraj_add(&bt, &old), BTRAJ_ERR_TIME);
    btraj_entry_t bad = {50 * 33000, 0, 0, 0};
    assert_int_equal(btraj_add(&bt, &bad), BTRAJ_ERR_ARG);
    assert_memory_equal(&copy, &bt, sizeof bt);
    assert_int_equal(btraj_fit_last(&bt, 2, &f), BTRAJ_ERR_ARG);
    assert_int_equal(btraj_fit_last(&bt, BTRAJ_CAPACITY + 1, &f), BTRAJ_ERR_ARG);
    /* entries older than the span are not used */
    btraj_entry_t late = {39 * 33000 + 4100000, 0, 0, 10};
    assert_int_equal(btraj_add(&bt, &late), BTRAJ_OK);
    assert_int_equal(btraj_estimate(&bt, &f), BTRAJ_ERR_DATA);
    btraj_params_t p = {2, 25};
    assert_int_equal(btraj_init(&bt, &p), BTRAJ_ERR_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_exact_line),
        cmocka_unit_test(test_noisy_lines_match_reference),
        cmocka_unit_test(test_best_fit_after_deflection),
        cmocka_unit_test(test_history_rules),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
