/* test_rt.c - the firmware's own 64-bit division (rt.h) against the compiler's: on x86-64 the
 * reference is the hardware divide (native 64-bit '/' and '%', independent of rt.c); under
 * qemu-mipsel, where '/' on 64 bits would call rt.c itself, the identity n == q * d + r with
 * 0 <= r < d (and C99's sign rules), checked exactly in 128-bit multiplication built from 32-bit
 * limbs (no division involved); everywhere the identity too, plus hand cases. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "rt/rt.h"

static uint64_t xs64(uint64_t *s)
{
    uint64_t x = *s;
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    *s = x;
    return x;
}

/* A value with a random bit length, so every alignment shift is exercised. */
static uint64_t rand_len(uint64_t *s)
{
    unsigned bits = (unsigned)(xs64(s) % 65u);
    uint64_t v = xs64(s);
    return bits == 64 ? v : (v & ((UINT64_C(1) << bits) - 1u));
}

/* Full 128-bit product in two 64-bit halves from 32-bit limbs (no division, no __int128, which
 * 32-bit MIPS lacks). */
static void mul_wide(uint64_t a, uint64_t b, uint64_t *hi, uint64_t *lo)
{
    uint64_t a0 = a & 0xffffffffu, a1 = a >> 32, b0 = b & 0xffffffffu, b1 = b >> 32;
    uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
    uint64_t mid = (p00 >> 32) + (p01 & 0xffffffffu) + (p10 & 0xffffffffu);
    *lo = (p00 & 0xffffffffu) | (mid << 32);
    *hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
}

/* n == q d + r exactly (no wrap), in 128 bits. */
static int exact_identity(uint64_t n, uint64_t q, uint64_t d, uint64_t r)
{
    uint64_t hi, lo;
    mul_wide(q, d, &hi, &lo);
    uint64_t sum = lo + r;
    hi += sum < lo;
    return hi == 0 && sum == n;
}

static void check_unsigned(uint64_t n, uint64_t d)
{
    uint64_t r;
    uint64_t q = rt_udivmod64(n, d, &r);
    /* Independent of any division: n = q d + r, r < d, and q d does not overflow. */
    assert_true(r < d);
    assert_true(exact_identity(n, q, d, r));
}

/* A 64-bit host has a native 64-bit divide: the independent reference. */
#if UINTPTR_MAX > 0xffffffffu
#define RT_NATIVE_REF 1
#else
#define RT_NATIVE_REF 0
#endif

/* Every unsigned entry point on (n, d), d != 0: against the native divide where there is one,
 * and the exact identity everywhere. */
static void check_u_all(uint64_t n, uint64_t d)
{
    uint64_t r;
    uint64_t q = rt_udivmod64(n, d, &r);
#if RT_NATIVE_REF
    assert_true(q == n / d);
    assert_true(r == n % d);
#endif
    assert_true(r < d);
    assert_true(exact_identity(n, q, d, r));
    assert_true(__udivdi3(n, d) == q);
    assert_true(__umoddi3(n, d) == r);
}

/* Every signed entry point on (n, d), d != 0, (n, d) != (INT64_MIN, -1): native where there is
 * one; everywhere |n| = |q| |d| + |r|, |r| < |d|, q's sign the product of the signs (or 0), r's
 * the dividend's (or 0). */
static void check_s_all(int64_t n, int64_t d)
{
    int64_t r;
    int64_t q = rt_divmod64(n, d, &r);
#if RT_NATIVE_REF
    assert_true(q == n / d);
    assert_true(r == n % d);
#endif
    uint64_t un = n < 0 ? 0u - (uint64_t)n : (uint64_t)n;
    uint64_t ud = d < 0 ? 0u - (uint64_t)d : (uint64_t)d;
    uint64_t uq = q < 0 ? 0u - (uint64_t)q : (uint64_t)q;
    uint64_t ur = r < 0 ? 0u - (uint64_t)r : (uint64_t)r;
    assert_true(ur < ud);
    assert_true(exact_identity(un, uq, ud, ur));
    assert_true(r == 0 || (r < 0) == (n < 0));
    assert_true(q == 0 || (q < 0) == ((n < 0) != (d < 0)));
    assert_true(__divdi3(n, d) == q);
    assert_true(__moddi3(n, d) == r);
}

/* A divisor from one of the classes whose boundaries the paths of rt.c turn on: below 2^16 (short
 * division), 2^16 and its neighbours (the first normalised divisor), [2^16, 2^32) (algorithm D,
 * every normalisation shift), 2^31 and 2^32 - 1 (no shift), a power of two or one off it, 2^32
 * and its neighbours, and >= 2^32 (the divDU path, every shift of its top word). Never 0. */
static uint64_t pick_divisor(uint64_t *s, unsigned cls)
{
    uint64_t x = xs64(s);
    unsigned k = (unsigned)(xs64(s) & 63u);
    switch (cls) {
    case 0:
        return 1u + (x & ((UINT64_C(1) << (1u + k % 16u)) - 1u)) % 0xffffu;
    case 1:
        return UINT64_C(0x10000) - 1u + (x % 3u);
    case 2:
        return (UINT64_C(1) << (16u + k % 16u)) | (x & ((UINT64_C(1) << (16u + k % 16u)) - 1u));
    case 3: {
        const uint64_t e[] = {UINT64_C(1) << 31, 0xffffffffu, 0xfffffffeu, (UINT64_C(1) << 31) + 1u,
                              (UINT64_C(1) << 31) - 1u};
        return e[x % 5u];
    }
    case 4: {
        uint64_t p = UINT64_C(1) << k;
        unsigned off = (unsigned)(x % 3u);
        return off == 0 ? p : off == 1 ? p + 1u : (p == 1u ? 1u : p - 1u);
    }
    case 5:
        return (UINT64_C(1) << 32) - 1u + (x % 3u);
    default: {
        unsigned bits = 33u + k % 32u; /* 33..64 */
        uint64_t top = UINT64_C(1) << (bits - 1u);
        return top | (x & (top - 1u));
    }
    }
}
#define RT_DIV_CLASSES 7u

/* A dividend for d from the boundaries too: n_hi == d - 1 (the largest quotient of 32 bits),
 * n_hi == d (the first with a high digit), a random high word below d, below 2^32, any value,
 * and q d + r for a random q and r in {0, 1, d - 1, d - 2, random} (the quotient edges where a
 * correction step decides). */
static uint64_t pick_dividend(uint64_t *s, uint64_t d)
{
    uint64_t x = xs64(s), y = xs64(s);
    switch (x % 8u) {
    case 0:
        if (d <= 0xffffffffu) {
            return ((d - 1u) << 32) | (y & 0xffffffffu);
        }
        return y;
    case 1:
        if (d <= 0xffffffffu) {
            return (d << 32) | (y & 0xffffffffu);
        }
        return ~(uint64_t)0 - (y & 0xffffu);
    case 2:
        return d <= 0xffffffffu ? ((uint64_t)((uint32_t)(y >> 32) % (uint32_t)d) << 32) | (y & 0xffffffffu) : y;
    case 3:
        return y & 0xffffffffu;
    case 4:
        return rand_len(s);
    default: {
        uint64_t q = rand_len(s), hi, lo, ry;
        mul_wide(y, d, &ry, &lo); /* ry = floor(y d / 2^64), uniform below d, no division */
        const uint64_t rs[] = {0u, 1u, d - 1u, d - 2u, ry};
        uint64_t r = rs[(x >> 8) % 5u];
        r = r >= d ? 0u : r;
        mul_wide(q, d, &hi, &lo);
        if (hi != 0 || lo + r < lo) {
            q = (x >> 16) & 0xffffu;
            mul_wide(q, d, &hi, &lo);
            if (hi != 0 || lo + r < lo) {
                return y;
            }
        }
        return lo + r;
    }
    }
}

/* Every path's boundaries, unsigned: a million divisions per divisor class... spread over the
 * classes, against the native divide on the host and the identity everywhere. */
static void test_unsigned_paths(void **state)
{
    (void)state;
    uint64_t s = 0x6a09e667f3bcc908u;
    for (unsigned i = 0; i < 1400000u; i++) {
        uint64_t d = pick_divisor(&s, i % RT_DIV_CLASSES);
        check_u_all(pick_dividend(&s, d), d);
    }
    /* Quotient edges against every divisor shift: d = 2^k + j, n = (d << m) - 1 and d << m. */
    for (unsigned k = 0; k < 64u; k++) {
        for (uint64_t j = 0; j < 3u; j++) {
            uint64_t d = (UINT64_C(1) << k) + j - (k == 0 ? 0u : 1u);
            for (unsigned m = 0; m + k < 64u; m++) {
                check_u_all((d << m) - 1u, d);
                check_u_all(d << m, d);
                check_u_all(~(uint64_t)0, d);
                check_u_all(0, d);
            }
        }
    }
}

/* The same, signed: each sign combination of each class, the magnitudes' high words small (the
 * common case) or not, INT64_MIN as dividend and divisor. */
static void test_signed_paths(void **state)
{
    (void)state;
    uint64_t s = 0xbb67ae8584caa73bu;
    for (unsigned i = 0; i < 600000u; i++) {
        uint64_t ud = pick_divisor(&s, i % RT_DIV_CLASSES);
        uint64_t un = pick_dividend(&s, ud);
        uint64_t x = xs64(&s);
        int64_t d = (int64_t)((x & 1u) ? 0u - ud : ud);
        int64_t n = (int64_t)((x & 2u) ? 0u - un : un);
        if (d == 0 || (n == INT64_MIN && d == -1)) {
            continue;
        }
        check_s_all(n, d);
    }
    const int64_t e[] = {INT64_MIN,
                         INT64_MIN + 1,
                         INT64_MAX,
                         -1,
                         1,
                         2,
                         -2,
                         0x7fffffff,
                         -0x7fffffff - 1,
                         INT64_C(0x100000000),
                         -INT64_C(0x100000000),
                         INT64_C(-0xffffffff),
                         65535,
                         -65536};
    for (size_t i = 0; i < sizeof e / sizeof e[0]; i++) {
        for (size_t j = 0; j < sizeof e / sizeof e[0]; j++) {
            if (!(e[i] == INT64_MIN && e[j] == -1)) {
                check_s_all(e[i], e[j]);
            }
        }
        check_s_all(0, e[i]);
    }
    /* INT64_MIN / -1 overflows in C (undefined); the documented result is the wrapped quotient
     * INT64_MIN and remainder 0, no trap. */
    int64_t r;
    assert_true(rt_divmod64(INT64_MIN, -1, &r) == INT64_MIN && r == 0);
    assert_true(__divdi3(INT64_MIN, -1) == INT64_MIN);
    assert_true(__moddi3(INT64_MIN, -1) == 0);
}

/* Every top half dn1 of a normalised divisor (2^15 <= dn1 < 2^16: every entry of rt.c's
 * reciprocal table and every reciprocal floor((2^32 - 1) / dn1) its Newton step and compare must
 * produce), with partial dividends that are exact multiples of dn1 and one below (where an
 * estimate one too small or too large shows), for the low halves 0, 1 and 0xffff: a reciprocal
 * one off gives a remainder >= d or a wrong quotient. */
static void test_every_divisor_top_half(void **state)
{
    (void)state;
    uint64_t s = 0x3c6ef372fe94f82bu;
    for (uint32_t dn1 = 0x8000u; dn1 < 0x10000u; dn1++) {
        const uint32_t lows[] = {0u, 1u, 0xffffu};
        for (size_t j = 0; j < 3u; j++) {
            uint64_t d = ((uint64_t)dn1 << 16) | lows[j];
            uint32_t k = 0xffffu - (uint32_t)(xs64(&s) & 0xffu);
            uint64_t hi = (uint64_t)k * dn1; /* < d */
            uint64_t lo = xs64(&s) & 0xffffffffu;
            check_u_all((hi << 32) | lo, d);
            check_u_all(((hi - 1u) << 32) | 0xffffffffu, d);
            check_u_all(((d - 1u) << 32) | lo, d);
            check_u_all((((uint64_t)dn1 * (xs64(&s) & 0xffffu)) << 32) | (lo & 0xffff0000u), d);
            check_u_all(((uint64_t)((d >> 1) - 1u) << 32) | lo, d >> 1); /* the same reciprocal, shift 1 */
        }
    }
}

/* Division by zero as rt.h documents it, through every entry point: an all-ones unsigned
 * quotient, the magnitude's all-ones quotient with the signs applied (-1 for n >= 0, 1 for
 * n < 0), the dividend as remainder. */
static void test_division_by_zero(void **state)
{
    (void)state;
    const uint64_t v[] = {0, 1, 12345, 0xffffffffu, 0x100000000u, UINT64_MAX, UINT64_C(1) << 63};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
        uint64_t r;
        assert_true(rt_udivmod64(v[i], 0, &r) == UINT64_MAX && r == v[i]);
        assert_true(__udivdi3(v[i], 0) == UINT64_MAX);
        assert_true(__umoddi3(v[i], 0) == v[i]);
        int64_t n = (int64_t)v[i], sr;
        int64_t want = n < 0 ? 1 : -1;
        assert_true(rt_divmod64(n, 0, &sr) == want && sr == n);
        assert_true(__divdi3(n, 0) == want);
        assert_true(__moddi3(n, 0) == n);
        int64_t m = (int64_t)(0u - v[i]); /* -n without signed overflow */
        assert_true(rt_divmod64(m, 0, &sr) == (m < 0 ? 1 : -1) && sr == m);
    }
}

static void test_unsigned_identity_random(void **state)
{
    (void)state;
    uint64_t s = 0x9e3779b97f4a7c15u;
    for (int i = 0; i < 200000; i++) {
        uint64_t n = rand_len(&s), d = rand_len(&s);
        if (d == 0) {
            d = 1;
        }
        check_unsigned(n, d);
    }
}

/* A 32-bit divisor and a 64-bit dividend whose high word is below it (a quotient of 32 bits,
 * no high digit): the case rt_udivmod64 skips the first divide for, and its boundary. */
static void test_unsigned_narrow_quotient(void **state)
{
    (void)state;
    uint64_t s = 0x243f6a8885a308d3u;
    for (int i = 0; i < 200000; i++) {
        uint32_t d = (uint32_t)rand_len(&s);
        d = d < 2u ? 2u : d;
        const uint32_t hi = (uint32_t)(xs64(&s) % d); /* < d */
        const uint64_t n = ((uint64_t)(hi == 0u ? 1u : hi) << 32) | (uint32_t)xs64(&s);
        check_unsigned(n, d);
        check_unsigned(((uint64_t)d << 32) - 1u, d); /* the largest high word below d */
        check_unsigned((uint64_t)d << 32, d);        /* the first with a high digit */
    }
}

/* Every divisor up to 2^16 with the largest dividend whose quotient fits 32 bits, the smallest
 * with a high word, and one between: the small divisors, where rt_div64by32 normalises most. */
static void test_unsigned_16bit_divisors(void **state)
{
    (void)state;
    for (uint64_t d = 1; d <= 0x10000u; d++) {
        check_unsigned((d << 32) - 1u, d);
        check_unsigned((uint64_t)1 << 32, d);
        check_unsigned(((d - 1u) << 32) | 0x89abcdefu, d);
    }
}

static void test_unsigned_edges(void **state)
{
    (void)state;
    const uint64_t v[] = {1,
                          2,
                          3,
                          7,
                          0xffffffffu,
                          0x100000000u,
                          0x100000001u,
                          UINT64_MAX,
                          UINT64_MAX - 1,
                          UINT64_C(1) << 63,
                          (UINT64_C(1) << 63) + 1,
                          1000000007u};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
        for (size_t j = 0; j < sizeof v / sizeof v[0]; j++) {
            check_unsigned(v[i], v[j]);
        }
        check_unsigned(0, v[i]);
    }
    uint64_t r;
    assert_true(rt_udivmod64(UINT64_MAX, 1, &r) == UINT64_MAX && r == 0);
    assert_true(rt_udivmod64(UINT64_C(1) << 63, 3, &r) == UINT64_C(3074457345618258602) && r == 2);
    /* Division by zero: all ones and the dividend back, no trap. */
    assert_true(rt_udivmod64(12345, 0, &r) == UINT64_MAX && r == 12345);
}

static void test_signed_truncates_like_c(void **state)
{
    (void)state;
    /* Hand cases of C99's truncation toward zero, remainder with the dividend's sign. */
    int64_t r;
    assert_true(rt_divmod64(7, 2, &r) == 3 && r == 1);
    assert_true(rt_divmod64(-7, 2, &r) == -3 && r == -1);
    assert_true(rt_divmod64(7, -2, &r) == -3 && r == 1);
    assert_true(rt_divmod64(-7, -2, &r) == 3 && r == -1);
    assert_true(rt_divmod64(INT64_MIN, 1, &r) == INT64_MIN && r == 0);
    assert_true(rt_divmod64(INT64_MIN, 2, &r) == INT64_MIN / 2 && r == 0);
    assert_true(rt_divmod64(INT64_MAX, INT64_MIN, &r) == 0 && r == INT64_MAX);
    uint64_t s = 12345;
    for (int i = 0; i < 100000; i++) {
        int64_t n = (int64_t)rand_len(&s) * ((xs64(&s) & 1) ? -1 : 1);
        int64_t d = (int64_t)(rand_len(&s) >> 1) * ((xs64(&s) & 1) ? -1 : 1);
        if (d == 0) {
            d = -3;
        }
        int64_t q = rt_divmod64(n, d, &r);
        /* |n| = |q| |d| + |r| with |r| < |d|, signs as C99 says. */
        uint64_t un = n < 0 ? 0u - (uint64_t)n : (uint64_t)n;
        uint64_t ud = d < 0 ? 0u - (uint64_t)d : (uint64_t)d;
        uint64_t uq = q < 0 ? 0u - (uint64_t)q : (uint64_t)q;
        uint64_t ur = r < 0 ? 0u - (uint64_t)r : (uint64_t)r;
        assert_true(exact_identity(un, uq, ud, ur));
        assert_true(ur < ud);
        assert_true(r == 0 || (r < 0) == (n < 0));
        assert_true(q == 0 || (q < 0) == ((n < 0) != (d < 0)));
    }
}

static void test_entry_points_agree(void **state)
{
    (void)state;
    uint64_t s = 777;
    for (int i = 0; i < 20000; i++) {
        uint64_t n = rand_len(&s), d = rand_len(&s) | 1u;
        uint64_t r;
        uint64_t q = rt_udivmod64(n, d, &r);
        assert_true(__udivdi3(n, d) == q);
        assert_true(__umoddi3(n, d) == r);
        int64_t sn = (int64_t)n, sd = -(int64_t)(d >> 1) - 1;
        int64_t sr;
        int64_t sq = rt_divmod64(sn, sd, &sr);
        assert_true(__divdi3(sn, sd) == sq);
        assert_true(__moddi3(sn, sd) == sr);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_unsigned_identity_random), cmocka_unit_test(test_unsigned_narrow_quotient),
        cmocka_unit_test(test_unsigned_16bit_divisors),  cmocka_unit_test(test_unsigned_edges),
        cmocka_unit_test(test_signed_truncates_like_c),  cmocka_unit_test(test_entry_points_agree),
        cmocka_unit_test(test_unsigned_paths),           cmocka_unit_test(test_signed_paths),
        cmocka_unit_test(test_division_by_zero),         cmocka_unit_test(test_every_divisor_top_half),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
