/*
 * test_fix_mat.c - 2x2 / 4x4 helpers against a double-precision reference: products, inverse,
 * Mahalanobis distance, Kalman gain, saturation and aliasing.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "fix/fix.h"

static uint64_t tstate = 0x13198A2E03707344u;
static uint32_t trand(void)
{
    tstate ^= tstate >> 12;
    tstate ^= tstate << 25;
    tstate ^= tstate >> 27;
    return (uint32_t)((tstate * 2685821657736338717u) >> 32);
}
/* uniform int in [-lim, lim] */
static int32_t trand_lim(int32_t lim) { return (int32_t)((int64_t)(trand() % (2u * (uint32_t)lim + 1u)) - lim); }
static double dsat(double v) { return v > 2147483647.0 ? 2147483647.0 : (v < -2147483648.0 ? -2147483648.0 : v); }

/* exact reference for one element: products < 2^48 keep every double sum exact */
static void ref_mul(const int32_t *a, const int32_t *b, unsigned n, unsigned frac, double *out)
{
    for (unsigned i = 0; i < n; i++) {
        for (unsigned j = 0; j < n; j++) {
            double s = 0.0;
            for (unsigned k = 0; k < n; k++) {
                s += (double)a[i * n + k] * (double)b[k * n + j];
            }
            out[i * n + j] = s / ldexp(1.0, (int)frac);
        }
    }
}

static void test_products(void **state)
{
    (void)state;
    double emax = 0.0;
    for (int it = 0; it < 20000; it++) {
        int32_t lim = (int32_t)(1u << (trand() % 23u + 1u));
        fix_m4_t a, b, c;
        for (int i = 0; i < 4; i++) {
            for (int j = 0; j < 4; j++) {
                a.m[i][j] = trand_lim(lim);
                b.m[i][j] = trand_lim(1 << 23);
            }
        }
        double ref[16];
        ref_mul(&a.m[0][0], &b.m[0][0], 4u, 16u, ref);
        fix_m4_mul(&a, &b, &c);
        for (int k = 0; k < 16; k++) {
            double e = fabs(c.m[k / 4][k % 4] - dsat(ref[k]));
            emax = fmax(emax, e);
            assert_true(e <= 0.5);
        }
        fix_m2_t a2 = {{{a.m[0][0], a.m[0][1]}, {a.m[1][0], a.m[1][1]}}};
        fix_m2_t b2 = {{{b.m[0][0], b.m[0][1]}, {b.m[1][0], b.m[1][1]}}};
        fix_m2_t c2;
        ref_mul(&a2.m[0][0], &b2.m[0][0], 2u, 16u, ref);
        fix_m2_mul(&a2, &b2, &c2);
        for (int k = 0; k < 4; k++) {
            assert_true(fabs(c2.m[k / 2][k % 2] - dsat(ref[k])) <= 0.5);
        }
        /* aliasing: out == a */
        fix_m2_mul(&a2, &b2, &a2);
        assert_memory_equal(&a2, &c2, sizeof c2);
        /* matrix * vector */
        fix_v4_t v = {{b.m[0][0], b.m[1][1], b.m[2][2], b.m[3][3]}}, w;
        fix_m4_mul_v(&a, &v, &w);
        for (int i = 0; i < 4; i++) {
            double s = 0.0;
            for (int k = 0; k < 4; k++) {
                s += (double)a.m[i][k] * v.v[k];
            }
            assert_true(fabs(w.v[i] - dsat(s / 65536.0)) <= 0.5);
        }
        fix_v2_t v2 = {{v.v[0], v.v[1]}}, w2;
        fix_m2_mul_v(&c2, &v2, &w2);
        for (int i = 0; i < 2; i++) {
            double s = (double)c2.m[i][0] * v2.v[0] + (double)c2.m[i][1] * v2.v[1];
            assert_true(fabs(w2.v[i] - dsat(s / 65536.0)) <= 0.5);
        }
        /* int flavour, frac 0 / 16 / 30, small enough to be exact in double */
        fix_m4i_t ai, bi, ci;
        for (int i = 0; i < 4; i++) {
            for (int j = 0; j < 4; j++) {
                ai.m[i][j] = trand_lim(1 << 20);
                bi.m[i][j] = trand_lim(1 << 20);
            }
        }
        unsigned frac = (unsigned[]){0u, 16u, 30u}[it % 3];
        fix_m4i_mul_q(&ai, &bi, frac, &ci);
        ref_mul(&ai.m[0][0], &bi.m[0][0], 4u, frac, ref);
        for (int k = 0; k < 16; k++) {
            assert_true(fabs(ci.m[k / 4][k % 4] - dsat(ref[k])) <= 0.5);
        }
        fix_v4i_t vi = {{bi.m[0][1], bi.m[1][2], bi.m[2][3], bi.m[3][0]}}, wi;
        fix_m4i_mul_v_q(&ai, &vi, frac, &wi);
        for (int i = 0; i < 4; i++) {
            double s = 0.0;
            for (int k = 0; k < 4; k++) {
                s += (double)ai.m[i][k] * vi.v[k];
            }
            assert_true(fabs(wi.v[i] - dsat(s / ldexp(1.0, (int)frac))) <= 0.5);
        }
        fix_m2i_t a2i = {{{ai.m[0][0], ai.m[0][1]}, {ai.m[1][0], ai.m[1][1]}}}, c2i;
        fix_m2i_t b2i = {{{bi.m[0][0], bi.m[0][1]}, {bi.m[1][0], bi.m[1][1]}}};
        fix_m2i_mul_q(&a2i, &b2i, frac, &c2i);
        ref_mul(&a2i.m[0][0], &b2i.m[0][0], 2u, frac, ref);
        for (int k = 0; k < 4; k++) {
            assert_true(fabs(c2i.m[k / 2][k % 2] - dsat(ref[k])) <= 0.5);
        }
        fix_v2i_t v2i = {{vi.v[0], vi.v[1]}}, w2i;
        fix_m2i_mul_v_q(&a2i, &v2i, frac, &w2i);
        for (int i = 0; i < 2; i++) {
            double s = (double)a2i.m[i][0] * v2i.v[0] + (double)a2i.m[i][1] * v2i.v[1];
            assert_true(fabs(w2i.v[i] - dsat(s / ldexp(1.0, (int)frac))) <= 0.5);
        }
    }
    print_message("m4/m2 product max |err| %.4f LSB (bound 0.5)\n", emax);
}

/* Exact reference for one element at any magnitude: the products summed in 128-bit two's
 * complement (two uint64 words), rounded half away from zero by 2^frac, saturated to int32. */
static int32_t ref_dot128(const int32_t *a, size_t as, const int32_t *b, size_t bs, unsigned n, unsigned frac)
{
    uint64_t lo = 0, hi = 0;
    for (unsigned k = 0; k < n; k++) {
        const int64_t p = (int64_t)a[k * as] * b[k * bs];
        const uint64_t old = lo;
        lo += (uint64_t)p;
        hi += (lo < old ? 1u : 0u) + (p < 0 ? UINT64_MAX : 0u);
    }
    const bool neg = (hi >> 63) != 0u;
    if (neg) { /* magnitude: two's complement negation of (hi, lo) */
        lo = ~lo + 1u;
        hi = ~hi + (lo == 0u ? 1u : 0u);
    }
    if (frac > 0u) { /* + 2^(frac-1), then >> frac */
        const uint64_t add = (uint64_t)1 << (frac - 1u);
        const uint64_t old = lo;
        lo += add;
        hi += lo < old ? 1u : 0u;
        lo = (lo >> frac) | (hi << (64u - frac));
        hi >>= frac;
    }
    if (hi != 0u || lo > (neg ? 2147483648u : 2147483647u)) {
        return neg ? INT32_MIN : INT32_MAX;
    }
    return neg ? (int32_t)(0u - (uint32_t)lo) : (int32_t)lo;
}

/* The products' plain int64 path (every entry within 2^30) against the exact 128-bit
 * reference, at its edges (2^30 - 1 takes it, 2^30 does not) and at random magnitudes on both
 * sides of them, for the fractional shifts the filters use and the extremes. */
static void test_products_fast_path_exact(void **state)
{
    (void)state;
    const int32_t edge[] = {(1 << 30) - 1, -((1 << 30) - 1), 1 << 30, -(1 << 30), (1 << 30) + 1,
                            INT32_MAX,     INT32_MIN,        0,       1,          -1};
    const unsigned fracs[] = {0u, 1u, 16u, 30u, 31u, 32u, 48u, 62u};
    for (int it = 0; it < 40000; it++) {
        fix_m4i_t a, b, c;
        fix_v4i_t v, w;
        const int mode = it % 4; /* 0: edge values, 1: within 2^30, 2: near 2^30, 3: anything */
        for (int i = 0; i < 4; i++) {
            for (int j = 0; j < 4; j++) {
                for (int m = 0; m < 2; m++) {
                    int32_t x;
                    if (mode == 0) {
                        x = edge[trand() % (sizeof edge / sizeof edge[0])];
                    } else if (mode == 1) {
                        x = trand_lim((1 << 30) - 1);
                    } else if (mode == 2) {
                        x = (int32_t)((1 << 30) - 4 + (int32_t)(trand() % 8u)) * ((trand() & 1u) ? -1 : 1);
                    } else {
                        x = (int32_t)trand();
                    }
                    if (m == 0) {
                        a.m[i][j] = x;
                    } else {
                        b.m[i][j] = x;
                    }
                }
            }
            v.v[i] = b.m[i][0];
        }
        unsigned frac = fracs[trand() % (sizeof fracs / sizeof fracs[0])];
        /* The accumulator's saturated branch (a sum of 2^62 or more) is exact only for frac <= 30
         * (fix_mat.c): with an entry of 2^30 or more, the shifts above 30 are not compared. */
        bool small = true;
        for (int i = 0; i < 16; i++) {
            small = small && a.m[i / 4][i % 4] > -(1 << 30) && a.m[i / 4][i % 4] < (1 << 30) &&
                    b.m[i / 4][i % 4] > -(1 << 30) && b.m[i / 4][i % 4] < (1 << 30);
        }
        if (!small && frac > 30u) {
            frac = 30u;
        }
        fix_m4i_mul_q(&a, &b, frac, &c);
        fix_m4i_mul_v_q(&a, &v, frac, &w);
        for (int i = 0; i < 4; i++) {
            for (int j = 0; j < 4; j++) {
                assert_int_equal(c.m[i][j], ref_dot128(&a.m[i][0], 1, &b.m[0][j], 4, 4u, frac));
            }
            assert_int_equal(w.v[i], ref_dot128(&a.m[i][0], 1, &v.v[0], 1, 4u, frac));
        }
        fix_m2i_t a2 = {{{a.m[0][0], a.m[0][1]}, {a.m[1][0], a.m[1][1]}}};
        fix_m2i_t b2 = {{{b.m[0][0], b.m[0][1]}, {b.m[1][0], b.m[1][1]}}}, c2;
        fix_m2i_mul_q(&a2, &b2, frac, &c2);
        for (int i = 0; i < 2; i++) {
            for (int j = 0; j < 2; j++) {
                assert_int_equal(c2.m[i][j], ref_dot128(&a2.m[i][0], 1, &b2.m[0][j], 2, 2u, frac));
            }
        }
    }
    /* Hand cases at the edge: 4 (2^30 - 1)^2 = 2^62 - 2^33 + 4, and 4 (2^30)^2 = 2^62. */
    fix_m4i_t a, c;
    for (int i = 0; i < 16; i++) {
        a.m[i / 4][i % 4] = (1 << 30) - 1;
    }
    fix_m4i_mul_q(&a, &a, 62u, &c);
    assert_int_equal(c.m[2][3], 1);
    fix_m4i_mul_q(&a, &a, 32u, &c);
    assert_int_equal(c.m[2][3], (1 << 30) - 2);
    fix_m4i_mul_q(&a, &a, 16u, &c);
    assert_int_equal(c.m[2][3], INT32_MAX);
    for (int i = 0; i < 16; i++) {
        a.m[i / 4][i % 4] = 1 << 30;
    }
    fix_m4i_mul_q(&a, &a, 32u, &c);
    assert_int_equal(c.m[0][0], 1 << 30);
}

static void test_saturation_and_elementwise(void **state)
{
    (void)state;
    /* extreme values: four products of 2^62 would overflow a plain int64 sum */
    fix_m4i_t a, b, c;
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            a.m[i][j] = INT32_MIN;
            b.m[i][j] = (i + j) % 2 ? INT32_MIN : INT32_MAX;
        }
    }
    fix_m4i_mul_q(&a, &a, 0u, &c);
    assert_int_equal(c.m[0][0], INT32_MAX);
    fix_m4i_mul_q(&a, &b, 16u, &c);
    assert_int_equal(c.m[0][0], 65536); /* 2 (-2^62 + 2^31) + 2 * 2^62 = 2^32, exact */
    fix_m4i_mul_q(&a, &a, 62u, &c);
    assert_int_equal(c.m[1][2], 4); /* 4 * 2^62 / 2^62 */
    fix_m4i_mul_q(&a, &b, 62u, &c);
    assert_int_equal(c.m[1][2], 0); /* 2^62 - (2^62 - 2^31) * 2 + 2^62 ... near 0 */
    fix_m2_t m = {{{FIX_MAX, FIX_MIN}, {5, -5}}}, n = {{{1, -1}, {FIX_MAX, FIX_MIN}}}, o;
    fix_m2_add(&m, &n, &o);
    assert_int_equal(o.m[0][0], FIX_MAX);
    assert_int_equal(o.m[0][1], FIX_MIN);
    assert_int_equal(o.m[1][0], FIX_MAX);
    assert_int_equal(o.m[1][1], FIX_MIN);
    fix_m2_sub(&m, &n, &o);
    assert_int_equal(o.m[0][0], FIX_MAX - 1);
    assert_int_equal(o.m[0][1], FIX_MIN + 1);
    assert_int_equal(o.m[1][0], 5 - FIX_MAX);
    assert_int_equal(o.m[1][1], FIX_MAX - 4);
    fix_m2_sub(&n, &m, &o);
    assert_int_equal(o.m[1][0], FIX_MAX - 5);
    assert_int_equal(o.m[0][0], FIX_MIN + 2);
    fix_m2_transpose(&m, &m);
    assert_int_equal(m.m[0][1], 5);
    assert_int_equal(m.m[1][0], FIX_MIN);
    fix_m4_t p, q, r;
    for (int k = 0; k < 16; k++) {
        p.m[k / 4][k % 4] = k * 1000 - 7;
        q.m[k / 4][k % 4] = -k * 333;
    }
    fix_m4_add(&p, &q, &r);
    fix_m4_sub(&r, &q, &r);
    assert_memory_equal(&r, &p, sizeof p);
    fix_m4_transpose(&p, &r);
    for (int k = 0; k < 16; k++) {
        assert_int_equal(r.m[k % 4][k / 4], p.m[k / 4][k % 4]);
    }
    fix_m4i_t pi, ri;
    memcpy(&pi, &p, sizeof pi);
    fix_m4i_transpose(&pi, &pi);
    assert_memory_equal(&pi, &r, sizeof pi);
    fix_m4i_add(&pi, &pi, &ri);
    fix_m4i_sub(&ri, &pi, &ri);
    assert_memory_equal(&ri, &pi, sizeof pi);
    fix_m2i_t s = {{{1, 2}, {3, 4}}}, t;
    fix_m2i_transpose(&s, &t);
    assert_int_equal(t.m[0][1], 3);
    fix_m2i_add(&s, &t, &t);
    assert_int_equal(t.m[0][1], 5);
    fix_m2i_sub(&t, &s, &t);
    assert_int_equal(t.m[0][1], 3);
}

/* random SPD 2x2 with eigenvalues in [lo, lo * cond], rotated randomly */
static void rand_spd(double lo, double cond, double *a, double *b, double *c)
{
    double th = (trand() / 4294967296.0) * 6.283185307179586;
    double l1 = lo * (1.0 + (cond - 1.0) * (trand() / 4294967296.0));
    double l2 = lo * (1.0 + (cond - 1.0) * (trand() / 4294967296.0));
    double cs = cos(th), sn = sin(th);
    *a = l1 * cs * cs + l2 * sn * sn;
    *b = (l1 - l2) * cs * sn;
    *c = l1 * sn * sn + l2 * cs * cs;
}

static void test_inverse(void **state)
{
    (void)state;
    fix_m2_t inv = {{{7, 7}, {7, 7}}}, keep = inv;
    fix_m2_t bad1 = {{{0, 0}, {0, FIX_ONE}}};
    fix_m2_t bad2 = {{{FIX_ONE, FIX_ONE}, {FIX_ONE, FIX_ONE}}};         /* singular */
    fix_m2_t bad3 = {{{FIX_ONE, 2 * FIX_ONE}, {2 * FIX_ONE, FIX_ONE}}}; /* indefinite */
    fix_m2_t bad4 = {{{1, 0}, {0, 1}}};                                 /* inverse = 2^32 in Q16: saturates */
    assert_false(fix_m2_inv_sym(&bad1, &inv));
    assert_false(fix_m2_inv_sym(&bad2, &inv));
    assert_false(fix_m2_inv_sym(&bad3, &inv));
    assert_false(fix_m2_inv_sym(&bad4, &inv));
    assert_memory_equal(&inv, &keep, sizeof inv);
    fix_m2_t id = {{{FIX_ONE, 0}, {0, FIX_ONE}}};
    assert_true(fix_m2_inv_sym(&id, &inv));
    assert_memory_equal(&inv, &id, sizeof id);
    fix_m2_t big = {{{FIX_MAX, 0}, {0, FIX_MAX}}};
    assert_true(fix_m2_inv_sym(&big, &inv));
    assert_int_equal(inv.m[0][0], 2); /* 1/32768 = 2 LSB */
    double emax = 0.0, idmax = 0.0;
    for (int it = 0; it < 20000; it++) {
        double lo = ldexp(1.0, (int)(trand() % 20u) - 4); /* 1/16 .. 32768 units^2 / cond */
        double a, b, c;
        rand_spd(lo, 50.0, &a, &b, &c);
        fix_m2_t s = {{{(q16_t)dsat(a * 65536.0), (q16_t)dsat(b * 65536.0)},
                       {(q16_t)dsat(b * 65536.0), (q16_t)dsat(c * 65536.0)}}};
        double sa = s.m[0][0] / 65536.0, sb = s.m[0][1] / 65536.0, sc = s.m[1][1] / 65536.0;
        double det = sa * sc - sb * sb;
        double ref[3] = {sc / det * 65536.0, -sb / det * 65536.0, sa / det * 65536.0};
        bool fits = det > 0 && fabs(ref[0]) < 2147483647.0 && fabs(ref[1]) < 2147483647.0 &&
                    fabs(ref[2]) < 2147483647.0;
        bool ok = fix_m2_inv_sym(&s, &inv);
        if (!fits) {
            continue;
        }
        assert_true(ok);
        double got[3] = {inv.m[0][0], inv.m[0][1], inv.m[1][1]};
        for (int k = 0; k < 3; k++) {
            double e = fabs(got[k] - ref[k]);
            emax = fmax(emax, e - fabs(ref[k]) * ldexp(1.0, -29));
            assert_true(e <= 0.5 + fabs(ref[k]) * ldexp(1.0, -29) + 1e-6);
        }
        assert_int_equal(inv.m[1][0], inv.m[0][1]);
        /* inverse * matrix ~ identity, within the inverse's rounding times |S| */
        if (lo >= 1.0 / 16.0 && lo <= 64.0) {
            fix_m2_t prod;
            fix_m2_mul(&inv, &s, &prod);
            double tol = 0.5 * (fabs(sa) + fabs(sb) + fabs(sc)) + 1.0;
            for (int k = 0; k < 4; k++) {
                double e = fabs(prod.m[k / 2][k % 2] - ((k == 0 || k == 3) ? 65536.0 : 0.0));
                idmax = fmax(idmax, e / tol);
                assert_true(e <= tol);
            }
        }
    }
    print_message("inv_sym max |err| - 2^-29|x| = %.4f LSB (bound 0.5); inv*S vs I %.3f of tol\n", emax, idmax);
}

static double ref_maha(double r0, double r1, double a, double b, double c)
{
    double det = a * c - b * b;
    return (c * r0 * r0 - 2.0 * b * r0 * r1 + a * r1 * r1) / det;
}

static void test_mahalanobis(void **state)
{
    (void)state;
    fix_v2_t r = {{FIX_ONE, 0}};
    fix_m2_t s = {{{FIX_ONE, 0}, {0, FIX_ONE}}};
    assert_int_equal(fix_m2_mahalanobis(&r, &s), FIX_ONE);
    r.v[1] = 2 * FIX_ONE;
    s.m[1][1] = 4 * FIX_ONE;
    assert_int_equal(fix_m2_mahalanobis(&r, &s), 2 * FIX_ONE);
    fix_m2_t sing = {{{FIX_ONE, FIX_ONE}, {FIX_ONE, FIX_ONE}}};
    assert_int_equal(fix_m2_mahalanobis(&r, &sing), FIX_MAX);
    fix_m2_t neg = {{{-FIX_ONE, 0}, {0, FIX_ONE}}};
    assert_int_equal(fix_m2_mahalanobis(&r, &neg), FIX_MAX);
    fix_v2_t z = {{0, 0}};
    assert_int_equal(fix_m2_mahalanobis(&z, &s), 0);
    fix_v2_t huge = {{FIX_MIN, FIX_MIN}};
    fix_m2_t tiny = {{{1, 0}, {0, 1}}};
    assert_int_equal(fix_m2_mahalanobis(&huge, &tiny), FIX_MAX);
    fix_m2_t maxs = {{{FIX_MAX, FIX_MAX - 1}, {FIX_MAX - 1, FIX_MAX}}};
    fix_v2_t rr = {{FIX_MIN, FIX_MAX}};
    (void)fix_m2_mahalanobis(&rr, &maxs); /* must not overflow (UBSan) */
    /* int flavour: ball 1 m off with sigma 100 mm in x: 100 (Q16) */
    fix_v2i_t ri = {{1000, 0}};
    fix_m2i_t si = {{{10000, 0}, {0, 10000}}};
    assert_int_equal(fix_m2i_mahalanobis_q16(&ri, &si), 100 * FIX_ONE);
    fix_v2i_t rmin = {{INT32_MIN, INT32_MIN}};
    fix_m2i_t smax = {{{INT32_MAX, INT32_MIN}, {INT32_MIN, INT32_MAX}}};
    assert_int_equal(fix_m2i_mahalanobis_q16(&rmin, &smax), FIX_MAX); /* not PD */
    double rel_q16 = 0.0, rel_int = 0.0, worst_q16 = 0.0;
    for (int it = 0; it < 50000; it++) {
        /* Q16: S eigenvalues 1/16 .. 1024 units^2, cond <= 100, r at about 0..5 sigma */
        double lo = ldexp(1.0, (int)(trand() % 11u) - 4);
        double a, b, c;
        rand_spd(lo, 100.0, &a, &b, &c);
        fix_m2_t sq = {{{(q16_t)(a * 65536.0), (q16_t)(b * 65536.0)}, {(q16_t)(b * 65536.0), (q16_t)(c * 65536.0)}}};
        double sig = sqrt(lo * 100.0);
        fix_v2_t rq = {
            {(q16_t)(trand_lim(5000) / 1000.0 * sig * 65536.0), (q16_t)(trand_lim(5000) / 1000.0 * sig * 65536.0)}};
        double ref = ref_maha(rq.v[0] / 65536.0, rq.v[1] / 65536.0, sq.m[0][0] / 65536.0, sq.m[0][1] / 65536.0,
                              sq.m[1][1] / 65536.0) *
                     65536.0;
        double got = fix_m2_mahalanobis(&rq, &sq);
        if (ref < 2147483647.0) {
            double e = fabs(got - ref) - 0.5;
            rel_q16 = fmax(rel_q16, e / ref);
            /* documented: 0.5 + 2^-29 ref + 2^(1-b) sqrt(cond) ref */
            int32_t sbig = sq.m[0][0] > sq.m[1][1] ? sq.m[0][0] : sq.m[1][1];
            int bb = (60 - (int)fix_bitlen32((uint32_t)sbig)) / 2;
            double bound = ref * (ldexp(1.0, -29) + ldexp(1.0, 1 - bb) * 10.0);
            worst_q16 = fmax(worst_q16, e / bound);
            if (!(e <= bound)) {
                print_message("maha q16 r=(%d,%d) S=(%d,%d,%d) got %.1f ref %.3f\n", rq.v[0], rq.v[1], sq.m[0][0],
                              sq.m[0][1], sq.m[1][1], got, ref);
            }
            assert_true(e <= bound);
        }
        /* int: mm and mm^2, variances 100 .. 2e9 */
        double lo2 = ldexp(100.0, (int)(trand() % 15u));
        rand_spd(lo2, 20.0, &a, &b, &c);
        fix_m2i_t sm = {{{(int32_t)dsat(a), (int32_t)dsat(b)}, {(int32_t)dsat(b), (int32_t)dsat(c)}}};
        double sg = sqrt(lo2 * 20.0);
        fix_v2i_t rm = {{(int32_t)dsat(trand_lim(4000) / 1000.0 * sg), (int32_t)dsat(trand_lim(4000) / 1000.0 * sg)}};
        double refi = ref_maha(rm.v[0], rm.v[1], sm.m[0][0], sm.m[0][1], sm.m[1][1]) * 65536.0;
        double goti = fix_m2i_mahalanobis_q16(&rm, &sm);
        if (sm.m[0][0] > 0 && (double)sm.m[0][0] * sm.m[1][1] > (double)sm.m[0][1] * sm.m[0][1] &&
            refi < 2147483647.0) {
            double e = fabs(goti - refi) - 0.5;
            rel_int = fmax(rel_int, e / refi);
            assert_true(e <= refi * (ldexp(1.0, -29) + ldexp(1.0, -13) * sqrt(20.0)));
        }
    }
    print_message("mahalanobis max rel err beyond 0.5 LSB: Q16 %.3g (%.2f of bound), int %.3g\n", rel_q16, worst_q16,
                  rel_int);
}

static void test_gain_and_sandwich(void **state)
{
    (void)state;
    fix_m2i_t p = {{{100, 0}, {0, 100}}}, s = {{{200, 0}, {0, 400}}};
    fix_m2_t k = {{{9, 9}, {9, 9}}}, keep = k;
    assert_true(fix_m2i_gain_q16(&p, &s, &k));
    assert_int_equal(k.m[0][0], FIX_HALF);
    assert_int_equal(k.m[1][1], FIX_ONE / 4);
    assert_int_equal(k.m[0][1], 0);
    k = keep;
    fix_m2i_t bad = {{{100, 100}, {100, 100}}};
    assert_false(fix_m2i_gain_q16(&p, &bad, &k));
    fix_m2i_t big = {{{INT32_MAX, 0}, {0, INT32_MAX}}}, small = {{{1, 0}, {0, 1}}};
    assert_false(fix_m2i_gain_q16(&big, &small, &k)); /* 2^31 * Q16: saturates */
    assert_memory_equal(&k, &keep, sizeof k);
    double emax = 0.0;
    for (int it = 0; it < 50000; it++) {
        double lo = ldexp(10.0, (int)(trand() % 27u));
        double a, b, c, pa, pb, pc;
        rand_spd(lo, 30.0, &a, &b, &c);
        rand_spd(lo * 0.5, 30.0, &pa, &pb, &pc);
        fix_m2i_t ss = {{{(int32_t)dsat(a), (int32_t)dsat(b)}, {(int32_t)dsat(b), (int32_t)dsat(c)}}};
        fix_m2i_t pp = {{{(int32_t)dsat(pa), (int32_t)dsat(pb)}, {(int32_t)dsat(pb * 0.7), (int32_t)dsat(pc)}}};
        double sa = ss.m[0][0], sb = ss.m[0][1], sc = ss.m[1][1];
        double det = sa * sc - sb * sb;
        if (!(sa > 0 && det > 0)) {
            continue;
        }
        double ref[4], kmax = 0.0;
        for (int i = 0; i < 2; i++) {
            ref[i * 2 + 0] = ((double)pp.m[i][0] * sc - (double)pp.m[i][1] * sb) / det * 65536.0;
            ref[i * 2 + 1] = (-(double)pp.m[i][0] * sb + pp.m[i][1] * sa) / det * 65536.0;
        }
        for (int q = 0; q < 4; q++) {
            kmax = fmax(kmax, fabs(ref[q]));
        }
        if (kmax >= 2147483647.0) {
            continue;
        }
        assert_true(fix_m2i_gain_q16(&pp, &ss, &k));
        double tr = sa + sc, disc = sqrt(fmax(tr * tr / 4.0 - det, 0.0));
        double cond = (tr / 2.0 + disc) / (tr / 2.0 - disc);
        bool wide = false;
        for (int q = 0; q < 4; q++) {
            wide = wide || fabs((double)pp.m[q / 2][q % 2]) >= ldexp(1.0, 30);
        }
        wide = wide || sa >= ldexp(1.0, 30) || sc >= ldexp(1.0, 30) || fabs(sb) >= ldexp(1.0, 30);
        double tol_rel = wide ? ldexp(1.0, -29) * cond : 0.0;
        for (int q = 0; q < 4; q++) {
            double e = fabs(k.m[q / 2][q % 2] - ref[q]) - 0.5 - fabs(ref[q]) * ldexp(1.0, -29);
            emax = fmax(emax, e);
            if (!(e <= tol_rel * kmax + 1e-6)) {
                print_message("gain P=(%d,%d,%d,%d) S=(%d,%d,%d) q=%d got %d ref %.3f\n", pp.m[0][0], pp.m[0][1],
                              pp.m[1][0], pp.m[1][1], ss.m[0][0], ss.m[0][1], ss.m[1][1], q, k.m[q / 2][q % 2], ref[q]);
            }
            assert_true(e <= tol_rel * kmax + 1e-6);
        }
        /* sandwich: rotate the covariance by a Q16 rotation */
        bam_t th = (bam_t)(trand() & 0xFFFFu);
        fix_m2i_t rot = {{{fix_cos(th), -fix_sin(th)}, {fix_sin(th), fix_cos(th)}}}, out;
        fix_m2i_t pc2 = {{{pp.m[0][0] / 4, pp.m[0][1] / 4}, {pp.m[0][1] / 4, pp.m[1][1] / 4}}};
        fix_m2i_sandwich_q(&rot, &pc2, 16u, &out);
        for (int i = 0; i < 2; i++) {
            for (int j = 0; j < 2; j++) {
                double v = 0.0;
                for (int u = 0; u < 2; u++) {
                    for (int w = 0; w < 2; w++) {
                        v += rot.m[i][u] / 65536.0 * pc2.m[u][w] * rot.m[j][w] / 65536.0;
                    }
                }
                assert_true(fabs(out.m[i][j] - v) <= 0.5 + 0.5 * 2.0 + 1e-3);
            }
        }
    }
    print_message("gain max |err| beyond 0.5 + 2^-29|K|: %.4f LSB\n", emax);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_products),
        cmocka_unit_test(test_products_fast_path_exact),
        cmocka_unit_test(test_saturation_and_elementwise),
        cmocka_unit_test(test_inverse),
        cmocka_unit_test(test_mahalanobis),
        cmocka_unit_test(test_gain_and_sandwich),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
