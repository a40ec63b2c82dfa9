/*
 * test_fix_rng.c - PCG32 against its published vector and an independent implementation,
 * determinism, chi-squared uniformity of fix_rng_range, the normal generator's transform
 * against the exact inverse CDF, the ziggurat's layers against the paper's recurrence, and the
 * normal deviates' sample moments, quantiles and tails.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>

#include "fix/fix.h"

/*
 * Independent PCG32 reference, written differently from firmware/fix/fix_rng.c: the 64-bit
 * state is two 32-bit halves and the LCG multiply is done by 16-bit limbs (schoolbook), the
 * output rotate by a loop. From O'Neill's pcg32_srandom_r / pcg32_random_r description.
 */
typedef struct {
    uint32_t hi, lo, inc_hi, inc_lo;
} ref_pcg_t;

static void ref_mul64(uint32_t ah, uint32_t al, uint32_t bh, uint32_t bl, uint32_t *rh, uint32_t *rl)
{
    /* low 64 bits of (ah:al) * (bh:bl) using 16-bit limbs */
    uint32_t a[4] = {al & 0xFFFFu, al >> 16, ah & 0xFFFFu, ah >> 16};
    uint32_t b[4] = {bl & 0xFFFFu, bl >> 16, bh & 0xFFFFu, bh >> 16};
    uint32_t r[4] = {0, 0, 0, 0};
    for (int i = 0; i < 4; i++) {
        uint32_t carry = 0;
        for (int j = 0; i + j < 4; j++) {
            uint32_t t = a[i] * b[j]; /* < 2^32 */
            uint32_t lo = (t & 0xFFFFu) + r[i + j] + carry;
            r[i + j] = lo & 0xFFFFu;
            carry = (lo >> 16) + (t >> 16);
        }
    }
    *rl = r[0] | (r[1] << 16);
    *rh = r[2] | (r[3] << 16);
}

static void ref_add64(uint32_t *h, uint32_t *l, uint32_t bh, uint32_t bl)
{
    uint32_t nl = *l + bl;
    *h = *h + bh + (nl < bl ? 1u : 0u);
    *l = nl;
}

static void ref_step(ref_pcg_t *g)
{
    uint32_t h, l;
    ref_mul64(g->hi, g->lo, 0x5851F42Du, 0x4C957F2Du, &h, &l); /* 6364136223846793005 */
    ref_add64(&h, &l, g->inc_hi, g->inc_lo);
    g->hi = h;
    g->lo = l;
}

static void ref_seed(ref_pcg_t *g, uint64_t initstate, uint64_t initseq)
{
    g->hi = 0;
    g->lo = 0;
    uint64_t inc = (initseq << 1) | 1u;
    g->inc_hi = (uint32_t)(inc >> 32);
    g->inc_lo = (uint32_t)inc;
    ref_step(g);
    ref_add64(&g->hi, &g->lo, (uint32_t)(initstate >> 32), (uint32_t)initstate);
    ref_step(g);
}

static uint32_t ref_next(ref_pcg_t *g)
{
    uint32_t oh = g->hi, ol = g->lo;
    ref_step(g);
    /* xorshifted = ((old >> 18) ^ old) >> 27, low 32 bits */
    uint32_t sh = oh >> 18, sl = (ol >> 18) | (oh << 14);
    uint32_t xh = sh ^ oh, xl = sl ^ ol;
    uint32_t xs = (xl >> 27) | (xh << 5);
    unsigned rot = oh >> 27;
    for (unsigned i = 0; i < rot; i++) {
        xs = (xs >> 1) | (xs << 31);
    }
    return xs;
}

static void test_known_answer(void **state)
{
    (void)state;
    /* pcg32-demo (pcg-c-basic), pcg32_srandom_r(&rng, 42u, 54u), round 1 */
    static const uint32_t published[6] = {0xa15c02b7u, 0x7b47f409u, 0xba1d3330u, 0x83d2f293u, 0xbfa4784bu, 0xcbed606eu};
    fix_rng_t rng;
    ref_pcg_t ref;
    fix_rng_seed_stream(&rng, 42u, 54u);
    ref_seed(&ref, 42u, 54u);
    for (int i = 0; i < 6; i++) {
        uint32_t r = ref_next(&ref);
        assert_int_equal(r, published[i]);
        assert_int_equal(fix_rng_u32(&rng), published[i]);
    }
    /* longer streams and the default stream against the independent reference */
    const uint64_t seeds[] = {0u, 1u, 42u, 0xFFFFFFFFFFFFFFFFu, 0x0123456789ABCDEFu};
    for (size_t s = 0; s < sizeof seeds / sizeof seeds[0]; s++) {
        fix_rng_seed(&rng, seeds[s]);
        ref_seed(&ref, seeds[s], 0xda3e39cb94b95bdbu >> 1);
        for (int i = 0; i < 5000; i++) {
            assert_int_equal(fix_rng_u32(&rng), ref_next(&ref));
        }
        fix_rng_seed_stream(&rng, seeds[s], seeds[s] * 7u + 3u);
        ref_seed(&ref, seeds[s], seeds[s] * 7u + 3u);
        for (int i = 0; i < 5000; i++) {
            assert_int_equal(fix_rng_u32(&rng), ref_next(&ref));
        }
    }
}

static void test_determinism(void **state)
{
    (void)state;
    fix_rng_t a, b, c, d;
    fix_rng_seed(&a, 1234u);
    fix_rng_seed(&b, 1234u);
    fix_rng_seed(&c, 1235u);
    fix_rng_seed_stream(&d, 1234u, 1u);
    int same_c = 0, same_d = 0;
    for (int i = 0; i < 10000; i++) {
        uint32_t x = fix_rng_u32(&a);
        assert_int_equal(x, fix_rng_u32(&b));
        same_c += x == fix_rng_u32(&c);
        same_d += x == fix_rng_u32(&d);
    }
    assert_true(same_c <= 2);
    assert_true(same_d <= 2);
    assert_true(a.state == b.state && a.inc == b.inc);
    for (int i = 0; i < 1000; i++) {
        assert_int_equal(fix_rng_range(&a, 1000u), fix_rng_range(&b, 1000u));
        assert_int_equal(fix_rng_gauss_q16(&a), fix_rng_gauss_q16(&b));
        assert_int_equal(fix_rng_q16_unit(&a), fix_rng_q16_unit(&b));
    }
}

/* chi-squared statistic of counts against equal expectation */
static double chi2(const uint32_t *cnt, unsigned k, uint32_t n)
{
    double e = (double)n / k, s = 0.0;
    for (unsigned i = 0; i < k; i++) {
        s += (cnt[i] - e) * (cnt[i] - e) / e;
    }
    return s;
}

static void test_range_uniform(void **state)
{
    (void)state;
    fix_rng_t rng;
    fix_rng_seed(&rng, 20040704u);
    assert_int_equal(fix_rng_range(&rng, 0u), 0);
    assert_int_equal(fix_rng_range(&rng, 1u), 0);
    /* n = 10: 200000 draws, df 9; P(chi2 > 27.88) = 0.001 */
    uint32_t cnt[10] = {0};
    for (int i = 0; i < 200000; i++) {
        uint32_t r = fix_rng_range(&rng, 10u);
        assert_true(r < 10u);
        cnt[r]++;
    }
    double c10 = chi2(cnt, 10u, 200000u);
    assert_true(c10 < 27.88);
    /*
     * n = 3 * 2^30: a plain modulo would put twice the mass in the first third. Three
     * buckets, df 2; P(chi2 > 13.82) = 0.001.
     */
    uint32_t c3[3] = {0};
    for (int i = 0; i < 60000; i++) {
        uint32_t r = fix_rng_range(&rng, 0xC0000000u);
        assert_true(r < 0xC0000000u);
        c3[r >> 30]++;
    }
    double x3 = chi2(c3, 3u, 60000u);
    assert_true(x3 < 13.82);
    /* n = 2^31 + 1: rejection probability near 1/2, still in range and uniform by halves */
    uint32_t c2[2] = {0};
    for (int i = 0; i < 20000; i++) {
        uint32_t r = fix_rng_range(&rng, 0x80000001u);
        assert_true(r <= 0x80000000u);
        c2[r >= 0x40000000u]++;
    }
    assert_true(chi2(c2, 2u, 20000u) < 10.83); /* df 1, 0.001 */
    /* q16 unit: [0, 1), 16 buckets, df 15; P(chi2 > 37.70) = 0.001 */
    uint32_t c16[16] = {0};
    for (int i = 0; i < 160000; i++) {
        q16_t u = fix_rng_q16_unit(&rng);
        assert_true(u >= 0 && u < FIX_ONE);
        c16[u >> 12]++;
    }
    double x16 = chi2(c16, 16u, 160000u);
    assert_true(x16 < 37.70);
    print_message("chi2: range(10) %.2f (<27.88), range(3*2^30) %.2f (<13.82), q16 %.2f (<37.70)\n", c10, x3, x16);
}

/* exact upper-tail quantile z with 0.5 erfc(z / sqrt 2) = q, Newton on the log */
static double ref_z(double q)
{
    double z = sqrt(-2.0 * log(q));
    z -= (2.515517 + 0.802853 * z + 0.010328 * z * z) / (1.0 + 1.432788 * z + 0.189269 * z * z + 0.001308 * z * z * z);
    for (int i = 0; i < 8; i++) {
        double t = 0.5 * erfc(z / sqrt(2.0));
        double phi = exp(-0.5 * z * z) / sqrt(2.0 * 3.14159265358979323846);
        z += (log(t) - log(q)) * t / phi;
    }
    return z;
}

/* A power-of-two range 2^k is the draw's top k bits, with never a rejection (2^32 mod 2^k = 0):
 * the shortcut localisation takes for its uniform directions (fix_rng_range(rng, 65536) as
 * fix_rng_u32(rng) >> 16), checked draw for draw on two generators of one seed, the streams
 * staying in step. */
static void test_range_pow2_is_top_bits(void **state)
{
    (void)state;
    for (unsigned k = 1; k <= 31; k += 5) {
        fix_rng_t a, b;
        fix_rng_seed(&a, 1000u + k);
        fix_rng_seed(&b, 1000u + k);
        for (int i = 0; i < 200000; i++) {
            assert_int_equal(fix_rng_range(&a, 1u << k), fix_rng_u32(&b) >> (32u - k));
        }
        assert_true(a.state == b.state);
    }
    fix_rng_t a, b;
    fix_rng_seed(&a, 7u);
    fix_rng_seed(&b, 7u);
    for (int i = 0; i < 1000000; i++) {
        assert_int_equal(fix_rng_range(&a, 65536u), fix_rng_u32(&b) >> 16);
    }
    assert_true(a.state == b.state);
}

static void test_gauss_transform(void **state)
{
    (void)state;
    double emax = 0.0;
    uint64_t ts = 0x452821E638D01377u;
    for (int i = 0; i < 40000; i++) {
        uint32_t k;
        if (i < 8192) {
            /* every octave of the tail mass, 256 points each */
            unsigned e = (unsigned)(i / 256) % 31u;
            uint32_t m = (uint32_t)(i % 256);
            k = (1u << e) + (e >= 8u ? (m << (e - 8u)) : (m >> (8u - e)));
        } else {
            ts ^= ts >> 12;
            ts ^= ts << 25;
            ts ^= ts >> 27;
            k = (uint32_t)((ts * 2685821657736338717u) >> 33) >> ((ts >> 40) % 31u);
        }
        k &= 0x7FFFFFFFu;
        double q = (2.0 * k + 1.0) / 8589934592.0;
        double z = ref_z(q);
        q16_t got = fix_gauss_icdf_u32(k);
        q16_t neg = fix_gauss_icdf_u32(k | 0x80000000u);
        assert_int_equal(neg, -got);
        double e = fabs(got / 65536.0 - z);
        emax = fmax(emax, e);
        assert_true(e <= 2.5e-4);
    }
    q16_t zmax = fix_gauss_icdf_u32(0u);
    assert_true(fabs(zmax / 65536.0 - ref_z(1.0 / 8589934592.0)) <= 2.5e-4);
    assert_int_equal(fix_gauss_icdf_u32(0x7FFFFFFFu), fix_gauss_icdf_u32(0x7FFFFFFFu));
    assert_true(fix_gauss_icdf_u32(0x7FFFFFFFu) >= 0 && fix_gauss_icdf_u32(0x7FFFFFFFu) < 10);
    /* monotone in k */
    q16_t prev = zmax;
    for (uint32_t k = 1; k < 0x80000000u && k != 0u; k += 1u + k / 1024u) {
        q16_t z = fix_gauss_icdf_u32(k);
        assert_true(z <= prev);
        prev = z;
    }
    /* the generator's exact tail fractions P(|z| > t): find the crossing k by bisection */
    for (int t = 1; t <= 4; t++) {
        q16_t thr = t * FIX_ONE;
        uint32_t lo = 0u, hi = 0x7FFFFFFFu; /* z(lo) > thr >= z(hi) */
        while (hi - lo > 1u) {
            uint32_t mid = lo + (hi - lo) / 2u;
            if (fix_gauss_icdf_u32(mid) > thr) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        double frac = (lo + 1.0) / 2147483648.0; /* fraction of draws with |z| > t */
        double exact = erfc(t / sqrt(2.0));
        assert_true(fabs(frac / exact - 1.0) < 0.01);
        print_message("P(|z|>%d): generator %.6g, normal %.6g\n", t, frac, exact);
    }
    print_message("gauss icdf max |err| %.3g (bound 2.5e-4), max z %.4f\n", emax, zmax / 65536.0);
}

static void test_gauss_samples(void **state)
{
    (void)state;
    fix_rng_t rng;
    fix_rng_seed(&rng, 777u);
    const int n = 200000;
    double s1 = 0.0, s2 = 0.0;
    int t1 = 0, t2 = 0, t3 = 0;
    for (int i = 0; i < n; i++) {
        double z = fix_rng_gauss_q16(&rng) / 65536.0;
        s1 += z;
        s2 += z * z;
        t1 += fabs(z) > 1.0;
        t2 += fabs(z) > 2.0;
        t3 += fabs(z) > 3.0;
    }
    double mean = s1 / n, var = s2 / n - mean * mean;
    print_message("gauss n=%d mean %.5f var %.5f tails %.5f %.5f %.6f\n", n, mean, var, (double)t1 / n, (double)t2 / n,
                  (double)t3 / n);
    /* sampling limits at about 4.5 standard errors (fixed seed: deterministic) */
    assert_true(fabs(mean) < 4.5 / sqrt(n));
    assert_true(fabs(var - 1.0) < 0.01);
    assert_true(fabs((double)t1 / n - 0.317311) < 4.5 * sqrt(0.317311 * 0.682689 / n));
    assert_true(fabs((double)t2 / n - 0.0455003) < 4.5 * sqrt(0.0455 * 0.9545 / n));
    assert_true(fabs((double)t3 / n - 0.0026998) < 4.5 * sqrt(0.0027 * 0.9973 / n));
}

/* The ziggurat's layers from the paper's constants (Marsaglia and Tsang 2000: r, v for 128
 * layers), recomputed here in double: x[127] = r, x[i-1] = f^-1(f(x[i]) + v / x[i]); the base
 * layer's pseudo-width is v / f(r). */
static void ref_zig_edges(double x[128], double *base_w)
{
    const double r = 3.442619855899, v = 9.91256303526217e-3;
    x[0] = 0.0;
    x[127] = r;
    for (int i = 127; i > 1; i--) {
        x[i - 1] = sqrt(-2.0 * log(v / x[i] + exp(-0.5 * x[i] * x[i])));
    }
    *base_w = v / exp(-0.5 * r * r);
}

static void test_gauss_zig_layers(void **state)
{
    (void)state;
    double x[128], base_w;
    ref_zig_edges(x, &base_w);
    /* the top layer's area closes the recurrence: x1 (1 - f(x1)) = v */
    assert_true(fabs(x[1] * (1.0 - exp(-0.5 * x[1] * x[1])) - 9.91256303526217e-3) < 1e-9);
    for (uint32_t i = 0; i < 128; i++) {
        const double w = i == 0 ? base_w : x[i];
        const double inner = i == 0 ? x[127] : x[i - 1]; /* the inner rectangle's edge */
        uint32_t first_slow = 1u << 24;
        for (uint32_t m = 0; m < (1u << 24); m += (m < 64u || m > (1u << 24) - 64u) ? 1u : 997u) {
            q16_t z, zn;
            const bool fast = fix_gauss_zig_fast((m << 8) | i, &z);
            assert_int_equal(fast, fix_gauss_zig_fast((m << 8) | 128u | i, &zn));
            if (fast) {
                assert_int_equal(zn, -z);
                /* x = m / 2^24 of the layer's width, truncated to Q16 (plus the table's rounding) */
                const double want = m / 16777216.0 * w;
                assert_true(z / 65536.0 <= want + 1e-7 && z / 65536.0 > want - 1.0 / 65536.0 - 1e-6);
                assert_true(want <= inner + 1e-7);     /* under the curve for sure */
                assert_true(first_slow == (1u << 24)); /* the fast part is one interval from 0 */
            } else if (first_slow == (1u << 24)) {
                first_slow = m;
            }
        }
        /* and the interval is all of the inner rectangle (to the sweep's step) */
        if (i != 1u) {
            assert_true(first_slow / 16777216.0 * w >= inner - 998.0 / 16777216.0 * w);
        } else {
            assert_int_equal(first_slow, 0); /* the top layer is all wedge */
        }
    }
}

/* The ziggurat's sample quantiles against the normal's (1M draws, fixed seed): the fraction below
 * Phi^-1(p) within 4.5 standard errors, in the body and both tails (the tail beyond the
 * ziggurat's r = 3.44 comes from the inverse CDF). */
static void test_gauss_quantiles(void **state)
{
    (void)state;
    static const double p[] = {1e-4, 1e-3, 0.01, 0.05, 0.1,  0.2,  0.3,   0.4,   0.5,
                               0.6,  0.7,  0.8,  0.9,  0.95, 0.99, 0.999, 0.9999};
    enum { NQ = sizeof p / sizeof p[0] };
    double zq[NQ];
    for (int k = 0; k < NQ; k++) {
        zq[k] = p[k] < 0.5 ? -ref_z(p[k]) : (p[k] > 0.5 ? ref_z(1.0 - p[k]) : 0.0);
    }
    int below[NQ] = {0};
    fix_rng_t rng;
    fix_rng_seed(&rng, 2024u);
    const int n = 1000000;
    q16_t zmax = 0;
    for (int j = 0; j < n; j++) {
        const q16_t z = fix_rng_gauss_zig_q16(&rng);
        zmax = z > zmax ? z : (-z > zmax ? -z : zmax);
        for (int k = 0; k < NQ; k++) {
            below[k] += z / 65536.0 < zq[k];
        }
    }
    for (int k = 0; k < NQ; k++) {
        const double f = (double)below[k] / n, se = sqrt(p[k] * (1.0 - p[k]) / n);
        print_message("P(z < %+.4f): %.6f, normal %.6f (%.1f se)\n", zq[k], f, p[k], (f - p[k]) / se);
        assert_true(fabs(f - p[k]) < 4.5 * se);
    }
    assert_true(zmax / 65536.0 > 3.9 && zmax / 65536.0 < 6.4); /* the tail is reached, and bounded */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_known_answer),     cmocka_unit_test(test_determinism),
        cmocka_unit_test(test_range_uniform),    cmocka_unit_test(test_range_pow2_is_top_bits),
        cmocka_unit_test(test_gauss_transform),  cmocka_unit_test(test_gauss_samples),
        cmocka_unit_test(test_gauss_zig_layers), cmocka_unit_test(test_gauss_quantiles),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
