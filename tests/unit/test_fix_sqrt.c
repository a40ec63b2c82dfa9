/*
 * test_fix_sqrt.c - isqrt32/isqrt64 exact (checked by the defining inequality, in 64/128-bit
 * safe integer arithmetic), fix_sqrt and fix_hypot correctly rounded.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>

#include "fix/fix.h"

static uint64_t tstate = 0xB7E151628AED2A6Bu;
static uint64_t trand64(void)
{
    tstate ^= tstate >> 12;
    tstate ^= tstate << 25;
    tstate ^= tstate >> 27;
    return tstate * 2685821657736338717u;
}

/* r = floor(sqrt(v)) iff r^2 <= v < (r+1)^2; (r+1)^2 may be 2^64, so compare v - r^2 <= 2r */
static bool is_floor_sqrt(uint64_t v, uint64_t r)
{
    if (r > 0xFFFFFFFFu) {
        return false;
    }
    uint64_t r2 = r * r;
    return r2 <= v && v - r2 <= 2u * r;
}

/* rounded: |sqrt(v) - r| <= 1/2  <=>  r^2 - r < v <= r^2 + r (v integer, r > 0) */
static bool is_round_sqrt(uint64_t v, uint64_t r)
{
    if (r == 0u) {
        return v == 0u;
    }
    uint64_t r2 = r * r;
    return v > r2 - r && v <= r2 + r;
}

/* fix_isqrt32 for every v from `first` up to (excluding) `end`, modulo 2^32. */
static void check_isqrt32_from(uint32_t first, uint32_t end)
{
    uint32_t v = first;
    do {
        if (!is_floor_sqrt(v, fix_isqrt32(v))) {
            fail_msg("fix_isqrt32(%u) = %u", v, fix_isqrt32(v));
        }
        v++;
    } while (v != end);
}

static void test_isqrt32(void **state)
{
    (void)state;
    assert_int_equal(fix_isqrt32(0), 0);
    assert_int_equal(fix_isqrt32(1), 1);
    assert_int_equal(fix_isqrt32(3), 1);
    assert_int_equal(fix_isqrt32(4), 2);
    assert_int_equal(fix_isqrt32(UINT32_MAX), 65535);
    /* every perfect square and its neighbours */
    for (uint32_t r = 0; r <= 65535u; r++) {
        uint32_t sq = r * r;
        assert_int_equal(fix_isqrt32(sq), r);
        if (sq > 0u) {
            assert_int_equal(fix_isqrt32(sq - 1u), r - 1u);
        }
        assert_int_equal(fix_isqrt32(sq + 1u), r == 0u ? 1u : r);
        assert_int_equal(fix_isqrt32(sq + 2u * r), r); /* (r+1)^2 - 1 */
    }
    for (int i = 0; i < 500000; i++) {
        uint32_t v = (uint32_t)trand64() >> (trand64() % 32u);
        assert_true(is_floor_sqrt(v, fix_isqrt32(v)));
    }
    /* every v below 2^20 (each of the first octaves, where the normalising shift is largest),
     * and every v of the last interpolation interval, where r * r meets 2^32 */
    check_isqrt32_from(0u, 1u << 20);
    check_isqrt32_from(0xFF000000u, 0u); /* to the end: 0 is where v wraps */
}

static void test_isqrt64(void **state)
{
    (void)state;
    assert_int_equal(fix_isqrt64(0), 0);
    assert_int_equal(fix_isqrt64(UINT64_MAX), 0xFFFFFFFFu);
    assert_int_equal(fix_isqrt64((uint64_t)0xFFFFFFFFu * 0xFFFFFFFFu), 0xFFFFFFFFu);
    assert_int_equal(fix_isqrt64((uint64_t)0xFFFFFFFFu * 0xFFFFFFFFu - 1u), 0xFFFFFFFEu);
    assert_int_equal(fix_isqrt64((uint64_t)1 << 32), 65536);
    assert_int_equal(fix_isqrt64(((uint64_t)1 << 32) - 1u), 65535);
    for (int i = 0; i < 200000; i++) {
        uint64_t x = trand64();
        uint32_t r = (uint32_t)(x >> (x % 32u));
        uint64_t sq = (uint64_t)r * r;
        assert_int_equal(fix_isqrt64(sq), r);
        if (sq > 0u) {
            assert_int_equal(fix_isqrt64(sq - 1u), r - 1u);
        }
        assert_int_equal(fix_isqrt64(sq + 2u * (uint64_t)r), r);
        uint64_t v = trand64() >> (trand64() % 64u);
        assert_true(is_floor_sqrt(v, fix_isqrt64(v)));
    }
    for (unsigned k = 0; k < 64; k++) {
        uint64_t p = (uint64_t)1 << k;
        assert_true(is_floor_sqrt(p, fix_isqrt64(p)));
        assert_true(is_floor_sqrt(p - 1u, fix_isqrt64(p - 1u)));
        assert_true(is_floor_sqrt(p + 1u, fix_isqrt64(p + 1u)));
    }
}

static void test_sqrt_q16(void **state)
{
    (void)state;
    assert_int_equal(fix_sqrt(0), 0);
    assert_int_equal(fix_sqrt(-5), 0);
    assert_int_equal(fix_sqrt(FIX_MIN), 0);
    assert_int_equal(fix_sqrt(FIX_ONE), FIX_ONE);
    assert_int_equal(fix_sqrt(4 * FIX_ONE), 2 * FIX_ONE);
    assert_int_equal(fix_sqrt(FIX_ONE / 4), FIX_ONE / 2);
    double emax = 0.0;
    for (int64_t x = 1; x <= INT32_MAX; x += 1 + x / 4096) {
        q16_t r = fix_sqrt((q16_t)x);
        assert_true(is_round_sqrt((uint64_t)x << 16, (uint64_t)r));
        emax = fmax(emax, fabs(r - sqrt((double)x * 65536.0)));
    }
    q16_t rmax = fix_sqrt(FIX_MAX);
    assert_true(is_round_sqrt((uint64_t)INT32_MAX << 16, (uint64_t)rmax));
    assert_true(emax <= 0.5);
    print_message("fix_sqrt max |err| %.4f LSB (bound 0.5)\n", emax);
}

static void test_hypot(void **state)
{
    (void)state;
    assert_int_equal(fix_hypot(0, 0), 0);
    assert_int_equal(fix_hypot(3, 4), 5);
    assert_int_equal(fix_hypot(-3, -4), 5);
    assert_int_equal(fix_hypot(INT32_MIN, 0), INT32_MAX);
    assert_int_equal(fix_hypot(INT32_MAX, 0), INT32_MAX);
    assert_int_equal(fix_hypot(INT32_MIN, INT32_MIN), INT32_MAX);
    assert_int_equal(fix_hypot(0, -INT32_MAX), INT32_MAX);
    assert_int_equal(fix_hypot(1518500249, 1518500249), 2147483647); /* 2147483646.3 */
    assert_int_equal(fix_hypot(32767, 32767), 46340);                /* 46339.54 */
    assert_int_equal(fix_hypot(32768, 0), 32768);
    assert_int_equal(fix_hypot(1, 1), 1);
    assert_int_equal(fix_hypot(1, 2), 2); /* 2.236 */
    double emax = 0.0;
    for (int32_t y = -40000; y <= 40000; y += 97) {
        for (int32_t x = -40000; x <= 40000; x += 89) {
            int32_t h = fix_hypot(x, y);
            uint64_t s = (uint64_t)((int64_t)x * x) + (uint64_t)((int64_t)y * y);
            assert_true(is_round_sqrt(s, (uint64_t)h));
            emax = fmax(emax, fabs(h - sqrt((double)s)));
        }
    }
    for (int i = 0; i < 200000; i++) {
        uint64_t r = trand64();
        int32_t x = (int32_t)(uint32_t)r, y = (int32_t)(uint32_t)(r >> 32);
        x /= (int32_t)(1u << (trand64() % 31u));
        y /= (int32_t)(1u << (trand64() % 31u));
        int32_t h = fix_hypot(x, y);
        uint64_t s = (uint64_t)((int64_t)x * x) + (uint64_t)((int64_t)y * y);
        double exact = sqrt((double)s);
        if (exact < 2147483647.0) {
            assert_true(is_round_sqrt(s, (uint64_t)h));
            emax = fmax(emax, fabs(h - exact));
        } else {
            assert_int_equal(h, INT32_MAX);
        }
    }
    assert_true(emax <= 0.5 + 1e-6);
    print_message("fix_hypot max |err| %.4f (bound 0.5)\n", emax);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_isqrt32),
        cmocka_unit_test(test_isqrt64),
        cmocka_unit_test(test_sqrt_q16),
        cmocka_unit_test(test_hypot),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
