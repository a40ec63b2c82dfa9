/*
 * test_fix_arith.c - saturation, shifts, rounding, mul/div/muldiv, binary angle conversions.
 * References are written independently of the library: truncating C division plus an
 * explicit remainder test for rounding, and libm/double where the values fit 53 bits.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>

#include "fix/fix.h"

static const int32_t edge32[] = {
    0,
    1,
    -1,
    2,
    -2,
    3,
    -3,
    32767,
    -32768,
    32768,
    -32769,
    65535,
    65536,
    -65536,
    65537,
    -65537,
    0x3FFFFFFF,
    -0x40000000,
    0x40000000,
    INT32_MAX,
    INT32_MIN,
    INT32_MAX - 1,
    INT32_MIN + 1,
    123456789,
    -987654321,
    0x7FFF8000,
    -0x7FFF8000,
};
#define N_EDGE (sizeof edge32 / sizeof edge32[0])

/* xorshift64* for test data (independent of fix_rng). */
static uint64_t tstate = 0x9E3779B97F4A7C15u;
static uint32_t trand(void)
{
    tstate ^= tstate >> 12;
    tstate ^= tstate << 25;
    tstate ^= tstate >> 27;
    return (uint32_t)((tstate * 2685821657736338717u) >> 32);
}
/* random int32 with random magnitude (log-uniform-ish) */
static int32_t trand_i32(void)
{
    uint32_t r = trand();
    unsigned sh = trand() % 32u;
    return (int32_t)(int64_t)((int64_t)(int32_t)r / ((int64_t)1 << sh));
}

static int64_t ref_sat(int64_t v) { return v > INT32_MAX ? INT32_MAX : (v < INT32_MIN ? INT32_MIN : v); }

/* round(n / d) ties away from zero, by truncating division and remainder; d != 0, no overflow */
static int64_t ref_div_round(int64_t n, int64_t d)
{
    int64_t q = n / d, r = n % d;
    uint64_t ar = r < 0 ? 0u - (uint64_t)r : (uint64_t)r;
    uint64_t ad = d < 0 ? 0u - (uint64_t)d : (uint64_t)d;
    if (2u * ar >= ad) {
        q += ((n < 0) != (d < 0)) ? -1 : 1;
    }
    return q;
}

/* floor(v / 2^s) by repeated halving with explicit floor (no shifts of negatives) */
static int64_t ref_floor_shift(int64_t v, unsigned s)
{
    for (unsigned i = 0; i < s; i++) {
        int64_t h = v / 2;
        if (v < 0 && h * 2 != v) {
            h -= 1;
        }
        v = h;
    }
    return v;
}

/* round(v / 2^s), ties away from zero, via magnitude division (s <= 63) */
static int64_t ref_round_shift(int64_t v, unsigned s)
{
    if (s == 0u) {
        return v;
    }
    uint64_t m = v < 0 ? 0u - (uint64_t)v : (uint64_t)v;
    uint64_t p = (uint64_t)1 << s;
    uint64_t q = m / p, r = m % p;
    if (r >= p / 2u) {
        q++;
    }
    return v < 0 ? -(int64_t)q : (int64_t)q;
}

static void test_sat_minmax(void **state)
{
    (void)state;
    assert_int_equal(fix_sat32((int64_t)INT32_MAX + 1), INT32_MAX);
    assert_int_equal(fix_sat32((int64_t)INT32_MIN - 1), INT32_MIN);
    assert_int_equal(fix_sat32(INT64_MAX), INT32_MAX);
    assert_int_equal(fix_sat32(INT64_MIN), INT32_MIN);
    assert_int_equal(fix_sat32(-5), -5);
    assert_int_equal(fix_abs_sat(INT32_MIN), INT32_MAX);
    assert_int_equal(fix_abs_sat(-7), 7);
    assert_int_equal(fix_abs_sat(INT32_MAX), INT32_MAX);
    assert_int_equal(fix_clamp(5, -3, 3), 3);
    assert_int_equal(fix_clamp(-5, -3, 3), -3);
    assert_int_equal(fix_clamp(1, -3, 3), 1);
    assert_int_equal(fix_min(INT32_MIN, 0), INT32_MIN);
    assert_int_equal(fix_max(INT32_MIN, INT32_MAX), INT32_MAX);
    for (size_t i = 0; i < N_EDGE; i++) {
        for (size_t j = 0; j < N_EDGE; j++) {
            int32_t a = edge32[i], b = edge32[j];
            assert_int_equal(fix_add_sat(a, b), ref_sat((int64_t)a + b));
            assert_int_equal(fix_sub_sat(a, b), ref_sat((int64_t)a - b));
        }
    }
    for (int i = 0; i < 100000; i++) {
        int32_t a = (int32_t)trand(), b = (int32_t)trand();
        assert_int_equal(fix_add_sat(a, b), ref_sat((int64_t)a + b));
        assert_int_equal(fix_sub_sat(a, b), ref_sat((int64_t)a - b));
    }
}

static unsigned bits_by_shifting(uint32_t v)
{
    unsigned n = 0;
    for (; v != 0u; v >>= 1) {
        n++;
    }
    return n;
}

static void test_bitlen(void **state)
{
    (void)state;
    assert_int_equal(fix_bitlen32(0), 0);
    assert_int_equal(fix_bitlen64(0), 0);
    /* every 32-bit value whose length changes within its low 20 bits, then a stride over all,
     * against counting the bits one shift at a time */
    for (uint32_t v = 1; v < (1u << 20); v++) {
        assert_int_equal(fix_bitlen32(v), bits_by_shifting(v));
    }
    for (uint64_t v = 1; v <= 0xFFFFFFFFu; v += 65521u) {
        assert_int_equal(fix_bitlen32((uint32_t)v), bits_by_shifting((uint32_t)v));
    }
    for (unsigned k = 0; k < 64; k++) {
        uint64_t p = (uint64_t)1 << k;
        assert_int_equal(fix_bitlen64(p), k + 1u);
        assert_int_equal(fix_bitlen64(p | (p - 1u)), k + 1u);
        if (k < 32) {
            assert_int_equal(fix_bitlen32((uint32_t)p), k + 1u);
            assert_int_equal(fix_bitlen32((uint32_t)(p | (p - 1u))), k + 1u);
        }
    }
}

static void test_shifts(void **state)
{
    (void)state;
    for (size_t i = 0; i < N_EDGE; i++) {
        for (unsigned s = 0; s <= 40; s++) {
            int32_t v = edge32[i];
            unsigned sc = s > 31u ? 31u : s;
            assert_int_equal(fix_asr32(v, s), ref_floor_shift(v, sc));
            assert_int_equal(fix_asr64((int64_t)v * 4294967296, s + 32u), ref_floor_shift(v, s));
            assert_int_equal(fix_round_shift32(v, s), s > 31u ? 0 : ref_round_shift(v, s));
            int64_t ref;
            if (s >= 32u) {
                ref = v == 0 ? 0 : (v > 0 ? INT32_MAX : INT32_MIN);
            } else {
                ref = ref_sat((int64_t)v * ((int64_t)1 << s));
            }
            assert_int_equal(fix_shl_sat32(v, s), ref);
        }
    }
    assert_int_equal(fix_shl_sat32(-1, 31), INT32_MIN);
    assert_int_equal(fix_shl_sat32(1, 31), INT32_MAX);
    assert_int_equal(fix_shl_sat32(-65536, 15), INT32_MIN);
    assert_int_equal(fix_shl_sat32(-65537, 15), INT32_MIN);
    assert_int_equal(fix_shl_sat32(32767, 16), 32767 * 65536);
    assert_int_equal(fix_shl_sat32(32768, 16), INT32_MAX);
    assert_true(fix_asr64(INT64_MIN, 63) == -1);
    assert_true(fix_asr64(INT64_MIN, 100) == -1);
    assert_true(fix_asr64(INT64_MAX, 63) == 0);
    assert_true(fix_round_shift64(INT64_MIN, 63) == -1);
    assert_true(fix_round_shift64(INT64_MIN, 1) == INT64_MIN / 2);
    assert_true(fix_round_shift64(INT64_MAX, 1) == ((int64_t)1 << 62));
    assert_true(fix_round_shift64(INT64_MAX, 64) == 0);
    assert_int_equal(fix_round_shift32(-3, 1), -2); /* -1.5 -> -2: away from zero */
    assert_int_equal(fix_round_shift32(3, 1), 2);
    assert_int_equal(fix_round_shift32(-5, 2), -1); /* -1.25 */
    assert_int_equal(fix_round_shift32(INT32_MIN, 31), -1);
    assert_int_equal(fix_round_shift32(INT32_MAX, 31), 1);
    for (int i = 0; i < 200000; i++) {
        int32_t v = (int32_t)trand();
        unsigned s = trand() % 32u;
        int64_t w = (int64_t)(((uint64_t)trand() << 32) | trand());
        unsigned s6 = trand() % 64u;
        assert_int_equal(fix_asr32(v, s), ref_floor_shift(v, s));
        assert_int_equal(fix_round_shift32(v, s), ref_round_shift(v, s));
        assert_true(fix_round_shift64(w, s6) == ref_round_shift(w, s6));
        assert_true(fix_asr64(w, s6) == ref_floor_shift(w, s6));
    }
}

static void test_mul(void **state)
{
    (void)state;
    for (size_t i = 0; i < N_EDGE; i++) {
        for (size_t j = 0; j < N_EDGE; j++) {
            int32_t a = edge32[i], b = edge32[j];
            assert_int_equal(fix_mul(a, b), ref_sat(ref_round_shift((int64_t)a * b, 16)));
        }
    }
    double maxerr = 0.0;
    for (int i = 0; i < 300000; i++) {
        int32_t a = trand_i32(), b = trand_i32();
        int64_t ref = ref_sat(ref_round_shift((int64_t)a * b, 16));
        assert_int_equal(fix_mul(a, b), ref);
        double exact = (double)a * (double)b / 65536.0; /* 2^62 / 2^16 < 2^53: exact */
        if (fabs(exact) < 2147483647.0) {
            double e = fabs((double)fix_mul(a, b) - exact);
            maxerr = e > maxerr ? e : maxerr;
        }
    }
    assert_true(maxerr <= 0.5);
    assert_int_equal(fix_mul(FIX_ONE, FIX_ONE), FIX_ONE);
    assert_int_equal(fix_mul(-FIX_ONE, FIX_HALF), -FIX_HALF);
    assert_int_equal(fix_mul(1, 32768), 1); /* 0.5 LSB rounds away */
    assert_int_equal(fix_mul(-1, 32768), -1);
    assert_int_equal(fix_mul(INT32_MIN, INT32_MIN), INT32_MAX);
    print_message("fix_mul max |err| %.4f LSB (bound 0.5)\n", maxerr);
}

static int64_t ref_div_q16(int32_t a, int32_t b) { return ref_sat(ref_div_round((int64_t)a * 65536, b)); }

static void test_div(void **state)
{
    (void)state;
    q16_t out;
    assert_int_equal(fix_div(5, 0), FIX_MAX);
    assert_int_equal(fix_div(-5, 0), FIX_MIN);
    assert_int_equal(fix_div(0, 0), 0);
    assert_false(fix_div_checked(5, 0, &out));
    assert_int_equal(out, FIX_MAX);
    assert_false(fix_div_checked(INT32_MIN, 0, &out));
    assert_int_equal(out, FIX_MIN);
    assert_false(fix_div_checked(FIX_ONE * 30000, FIX_ONE / 2, &out)); /* 60000 saturates */
    assert_int_equal(out, FIX_MAX);
    assert_false(fix_div_checked(INT32_MIN, -1, &out));
    assert_int_equal(out, FIX_MAX);
    assert_true(fix_div_checked(INT32_MIN, FIX_ONE, &out));
    assert_int_equal(out, INT32_MIN);
    assert_true(fix_div_checked(-FIX_ONE * 3, FIX_ONE * 2, &out));
    assert_int_equal(out, -FIX_ONE * 3 / 2);
    assert_int_equal(fix_div(1, 3 * 65536), 0);
    assert_int_equal(fix_div(FIX_ONE, 3 * FIX_ONE), 21845);
    assert_int_equal(fix_div(-FIX_ONE, 3 * FIX_ONE), -21845);
    for (size_t i = 0; i < N_EDGE; i++) {
        for (size_t j = 0; j < N_EDGE; j++) {
            int32_t a = edge32[i], b = edge32[j];
            if (b != 0) {
                int64_t ref = ref_div_q16(a, b);
                assert_int_equal(fix_div(a, b), ref);
                bool sat = ref_div_round((int64_t)a * 65536, b) != ref;
                assert_true(fix_div_checked(a, b, &out) == !sat);
                assert_int_equal(out, ref);
            }
        }
    }
    double maxerr = 0.0;
    for (int i = 0; i < 300000; i++) {
        int32_t a = trand_i32(), b = trand_i32();
        if (b == 0) {
            continue;
        }
        assert_int_equal(fix_div(a, b), ref_div_q16(a, b));
        double exact = (double)a * 65536.0 / (double)b;
        if (fabs(exact) < 2147483647.0) {
            double e = fabs((double)fix_div(a, b) - exact);
            maxerr = e > maxerr ? e : maxerr;
        }
    }
    assert_true(maxerr <= 0.5 + 1e-9);
    print_message("fix_div max |err| %.4f LSB (bound 0.5)\n", maxerr);
}

static void test_muldiv(void **state)
{
    (void)state;
    assert_int_equal(fix_muldiv(3, 4, 0), INT32_MAX);
    assert_int_equal(fix_muldiv(-3, 4, 0), INT32_MIN);
    assert_int_equal(fix_muldiv(0, 4, 0), 0);
    assert_int_equal(fix_muldiv(INT32_MIN, INT32_MIN, INT32_MIN), INT32_MIN);
    assert_int_equal(fix_muldiv(INT32_MIN, INT32_MIN, INT32_MAX), INT32_MAX);
    assert_int_equal(fix_muldiv(INT32_MIN, -1, 1), INT32_MAX);
    assert_int_equal(fix_muldiv(INT32_MIN, 1, 1), INT32_MIN);
    assert_int_equal(fix_muldiv(1500, 65536, 1000), 98304); /* 1.5 m as Q16 */
    assert_int_equal(fix_muldiv(-1, 1, 2), -1);             /* -0.5 -> -1 */
    assert_int_equal(fix_muldiv(1, 1, -2), -1);
    assert_int_equal(fix_muldiv(-1, -1, -3), 0);
    for (size_t i = 0; i < N_EDGE; i++) {
        for (size_t j = 0; j < N_EDGE; j++) {
            for (size_t k = 0; k < N_EDGE; k++) {
                int32_t a = edge32[i], b = edge32[j], c = edge32[k];
                if (c != 0) {
                    assert_int_equal(fix_muldiv(a, b, c), ref_sat(ref_div_round((int64_t)a * b, c)));
                }
            }
        }
    }
    for (int i = 0; i < 300000; i++) {
        int32_t a = trand_i32(), b = trand_i32(), c = trand_i32();
        if (c != 0) {
            assert_int_equal(fix_muldiv(a, b, c), ref_sat(ref_div_round((int64_t)a * b, c)));
        }
    }
}

/* fix_divide against the hardware quotient: awkward divisors (powers of two and their
 * neighbours, the extremes) with edge numerators, then random pairs of random magnitude. */
static void check_divisor(uint32_t d)
{
    fix_divisor_t dv;
    assert_true(fix_divisor_init(&dv, d));
    const uint32_t edge[] = {0u,
                             1u,
                             2u,
                             d - 1u,
                             d,
                             d + 1u,
                             2u * d - 1u,
                             2u * d,
                             UINT32_MAX,
                             UINT32_MAX - 1u,
                             UINT32_MAX / d * d,
                             UINT32_MAX / d * d - 1u,
                             0x80000000u};
    for (size_t k = 0; k < sizeof edge / sizeof edge[0]; k++) {
        assert_int_equal(fix_divide(&dv, edge[k]), edge[k] / d);
    }
    for (int i = 0; i < 200; i++) {
        uint32_t n = trand() >> (trand() % 32u);
        assert_int_equal(fix_divide(&dv, n), n / d);
    }
}

static void test_divisor(void **state)
{
    (void)state;
    for (unsigned l = 0; l < 32u; l++) {
        uint32_t p = 1u << l;
        check_divisor(p);
        check_divisor(p + 1u);
        if (p > 2u) {
            check_divisor(p - 1u);
        }
    }
    const uint32_t odd[] = {3u, 5u, 7u, 10u, 641u, 1000u, 6700417u, UINT32_MAX, UINT32_MAX - 1u};
    for (size_t k = 0; k < sizeof odd / sizeof odd[0]; k++) {
        check_divisor(odd[k]);
    }
    for (int i = 0; i < 2000; i++) {
        uint32_t d = trand() >> (trand() % 32u);
        check_divisor(d == 0u ? 1u : d);
    }
    fix_divisor_t dv = {7u, 1u, 2u};
    assert_false(fix_divisor_init(&dv, 0u)); /* refused, untouched */
    assert_int_equal(dv.mul, 7u);
    assert_int_equal(dv.sh1, 1u);
    assert_int_equal(dv.sh2, 2u);
    assert_false(fix_divisor_init(NULL, 3u));
}

static void test_int_conv(void **state)
{
    (void)state;
    assert_int_equal(fix_from_int(3), 3 * 65536);
    assert_int_equal(fix_from_int(-32768), INT32_MIN);
    assert_int_equal(fix_from_int(32767), 32767 * 65536);
    assert_int_equal(fix_from_int(32768), FIX_MAX);
    assert_int_equal(fix_from_int(-32769), FIX_MIN);
    assert_int_equal(fix_to_int_round(FIX_HALF), 1);
    assert_int_equal(fix_to_int_round(-FIX_HALF), -1);
    assert_int_equal(fix_to_int_round(FIX_HALF - 1), 0);
    assert_int_equal(fix_to_int_round(-3 * FIX_HALF), -2);
    assert_int_equal(fix_to_int_round(FIX_MAX), 32768);
    assert_int_equal(fix_to_int_round(FIX_MIN), -32768);
    assert_int_equal(fix_to_int_floor(-1), -1);
    assert_int_equal(fix_to_int_floor(FIX_MIN), -32768);
    for (int32_t v = -2000000; v <= 2000000; v += 13) {
        assert_int_equal(fix_to_int_round(v), ref_div_round(v, 65536));
        assert_int_equal(fix_to_int_floor(v), (int32_t)floor(v / 65536.0));
    }
}

static double ref_round_away(double x) { return x < 0 ? -floor(-x + 0.5) : floor(x + 0.5); }

static int32_t ref_wrap(int64_t a)
{
    int64_t r = ((a % 65536) + 65536) % 65536;
    return (int32_t)(r >= 32768 ? r - 65536 : r);
}

static void test_bam(void **state)
{
    (void)state;
    assert_int_equal(fix_bam_wrap(32768), -32768);
    assert_int_equal(fix_bam_wrap(32767), 32767);
    assert_int_equal(fix_bam_wrap(-32769), 32767);
    assert_int_equal(fix_bam_wrap(INT32_MIN), 0);
    assert_int_equal(fix_bam_wrap(INT32_MAX), -1);
    assert_int_equal(fix_deg_to_bam(90), FIX_BAM_QUARTER);
    assert_int_equal(fix_deg_to_bam(-90), -FIX_BAM_QUARTER);
    assert_int_equal(fix_deg_to_bam(180), -FIX_BAM_HALF);
    assert_int_equal(fix_deg_to_bam(360), 0);
    assert_int_equal(fix_mdeg_to_bam(45000), 8192);
    assert_int_equal(fix_bam_to_deg(FIX_BAM_QUARTER), 90);
    assert_int_equal(fix_bam_to_deg(FIX_BAM_HALF), -180);
    assert_int_equal(fix_bam_to_mdeg(-FIX_BAM_QUARTER), -90000);
    for (int64_t a = -200000; a <= 200000; a += 3) {
        assert_int_equal(fix_bam_wrap((int32_t)a), ref_wrap(a));
    }
    const int32_t big[] = {INT32_MIN, INT32_MAX, INT32_MIN + 1, INT32_MAX - 1, 1 << 30, -(1 << 30)};
    for (size_t i = 0; i < sizeof big / sizeof big[0]; i++) {
        assert_int_equal(fix_bam_wrap(big[i]), ref_wrap(big[i]));
        int32_t d = fix_deg_to_bam(big[i]);
        int64_t rd = (int64_t)ref_round_away((double)(big[i] % 360) * 65536.0 / 360.0);
        assert_int_equal(d, ref_wrap(rd));
        int32_t md = fix_mdeg_to_bam(big[i]);
        assert_int_equal(md, ref_wrap((int64_t)ref_round_away((double)(big[i] % 360000) * 65536.0 / 360000.0)));
        assert_int_equal(fix_bam_to_deg(big[i]), fix_bam_to_deg(ref_wrap(big[i])));
    }
    /* deg -> bam within 0.5 bam, modulo a turn */
    for (int32_t deg = -100000; deg <= 100000; deg++) {
        double exact = (double)deg * 65536.0 / 360.0;
        double diff = fmod((double)fix_deg_to_bam(deg) - exact, 65536.0);
        diff = diff > 32768 ? diff - 65536 : (diff < -32768 ? diff + 65536 : diff);
        assert_true(fabs(diff) <= 0.5);
        int32_t b = fix_deg_to_bam(deg);
        assert_true(b >= -32768 && b <= 32767);
    }
    for (int32_t md = -1000000; md <= 1000000; md += 7) {
        double exact = (double)md * 65536.0 / 360000.0;
        double diff = fmod((double)fix_mdeg_to_bam(md) - exact, 65536.0);
        diff = diff > 32768 ? diff - 65536 : (diff < -32768 ? diff + 65536 : diff);
        assert_true(fabs(diff) <= 0.5);
    }
    /* bam -> deg / mdeg: exhaustive over a turn, correctly rounded on the wrapped angle */
    for (int32_t b = -32768; b < 32768; b++) {
        assert_int_equal(fix_bam_to_deg(b), (int32_t)ref_round_away(b * 360.0 / 65536.0));
        assert_int_equal(fix_bam_to_mdeg(b), (int32_t)ref_round_away(b * 360000.0 / 65536.0));
        assert_int_equal(fix_bam_to_deg(b + 65536 * 5), fix_bam_to_deg(b));
        /* round trip mdeg -> bam is exact (1 mdeg < 1 bam) */
        assert_int_equal(fix_mdeg_to_bam(fix_bam_to_mdeg(b)), b);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sat_minmax), cmocka_unit_test(test_bitlen),   cmocka_unit_test(test_shifts),
        cmocka_unit_test(test_mul),        cmocka_unit_test(test_div),      cmocka_unit_test(test_muldiv),
        cmocka_unit_test(test_divisor),    cmocka_unit_test(test_int_conv), cmocka_unit_test(test_bam),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
