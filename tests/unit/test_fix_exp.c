/*
 * test_fix_exp.c - e^-x, 0.5^t, 0.1^(t/1000 s) in Q16 against libm over dense inputs.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>

#include "fix/fix.h"

#define BOUND 0.51 /* documented: <= 0.51 LSB */

static void test_exp_neg(void **state)
{
    (void)state;
    assert_int_equal(fix_exp_neg_q16(0), FIX_ONE);
    assert_int_equal(fix_exp_neg_q16(-5), FIX_ONE);
    assert_int_equal(fix_exp_neg_q16(FIX_MIN), FIX_ONE);
    assert_int_equal(fix_exp_neg_q16(FIX_MAX), 0);
    assert_int_equal(fix_exp_neg_q16(FIX_ONE), 24109); /* e^-1 * 65536 = 24109.27 */
    double emax = 0.0;
    for (int32_t x = 0; x <= 13 * 65536; x += 3) {
        double exact = exp(-x / 65536.0) * 65536.0;
        double e = fabs(fix_exp_neg_q16(x) - exact);
        emax = fmax(emax, e);
    }
    for (int64_t x = 13 * 65536; x <= INT32_MAX; x += 1 + x / 64) {
        assert_int_equal(fix_exp_neg_q16((q16_t)x), 0);
    }
    assert_true(emax <= BOUND);
    print_message("fix_exp_neg_q16 max |err| %.4f LSB (bound %.2f)\n", emax, BOUND);
}

static void test_pow_half(void **state)
{
    (void)state;
    assert_int_equal(fix_pow_half_q16(0), FIX_ONE);
    assert_int_equal(fix_pow_half_q16(-FIX_ONE), FIX_ONE);
    assert_int_equal(fix_pow_half_q16(FIX_ONE), FIX_HALF);
    for (int32_t k = 0; k <= 16; k++) {
        assert_int_equal(fix_pow_half_q16(k * FIX_ONE), 65536 >> k); /* exact powers */
    }
    assert_int_equal(fix_pow_half_q16(17 * FIX_ONE), 1); /* 0.5 LSB rounds away */
    assert_int_equal(fix_pow_half_q16(18 * FIX_ONE), 0);
    assert_int_equal(fix_pow_half_q16(FIX_MAX), 0);
    double emax = 0.0;
    for (int32_t t = 0; t <= 18 * 65536; t += 3) {
        double exact = pow(0.5, t / 65536.0) * 65536.0;
        emax = fmax(emax, fabs(fix_pow_half_q16(t) - exact));
    }
    /* monotone non-increasing */
    q16_t prev = FIX_ONE;
    for (int32_t t = 0; t <= 18 * 65536; t += 1) {
        q16_t v = fix_pow_half_q16(t);
        assert_true(v <= prev);
        prev = v;
    }
    assert_true(emax <= BOUND);
    print_message("fix_pow_half_q16 max |err| %.4f LSB (bound %.2f)\n", emax, BOUND);
}

static void test_pow_tenth(void **state)
{
    (void)state;
    assert_int_equal(fix_pow_tenth_q16(0), FIX_ONE);
    assert_int_equal(fix_pow_tenth_q16(-100), FIX_ONE);
    assert_int_equal(fix_pow_tenth_q16(1000), 6554); /* 6553.6 */
    assert_int_equal(fix_pow_tenth_q16(2000), 655);  /* 655.36 */
    assert_int_equal(fix_pow_tenth_q16(INT32_MAX), 0);
    double emax = 0.0;
    for (int32_t t = 0; t <= 6000; t++) {
        double exact = pow(0.1, t / 1000.0) * 65536.0;
        emax = fmax(emax, fabs(fix_pow_tenth_q16(t) - exact));
    }
    for (int64_t t = 6000; t <= INT32_MAX; t += 1 + t / 16) {
        assert_int_equal(fix_pow_tenth_q16((int32_t)t), 0);
    }
    assert_true(emax <= BOUND);
    print_message("fix_pow_tenth_q16 max |err| %.4f LSB (bound %.2f)\n", emax, BOUND);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_exp_neg),
        cmocka_unit_test(test_pow_half),
        cmocka_unit_test(test_pow_tenth),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
