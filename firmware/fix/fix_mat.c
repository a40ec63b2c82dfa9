/*
 * fix_mat.c - 2x2 / 4x4 products, inverse, Mahalanobis distance, Kalman gain.
 */
#include <string.h> /* memcpy */

#include "fix/fix.h"

/*
 * Exact dot-product accumulator: value = 4 * hi + lo. Each int32 product is <= 2^62 in
 * magnitude, so four of them can reach 2^64 and overflow int64; splitting off the low two
 * bits keeps hi within 2^62 while staying exact.
 */
typedef struct {
    int64_t hi;
    int64_t lo;
} acc_t;

static void acc_add(acc_t *acc, int32_t a, int32_t b)
{
    int64_t p = (int64_t)a * b;
    acc->hi += fix_asr64(p, 2);
    acc->lo += (int64_t)((uint64_t)p & 3u);
}

/* round(value / 2^frac), saturated. Exact for frac <= 30 (larger frac: ties may be off). */
static int32_t acc_result(const acc_t *acc, unsigned frac)
{
    int64_t hi = acc->hi + (acc->lo >> 2);
    int64_t lo = acc->lo & 3;
    const int64_t big = (int64_t)1 << 60;
    if (hi >= big || hi < -big) {
        /* |value| >= 2^62: saturated unless frac is large */
        if (frac <= 30u) {
            return hi > 0 ? INT32_MAX : INT32_MIN;
        }
        return fix_sat32(fix_round_shift64(hi, frac - 2u));
    }
    return fix_sat32(fix_round_shift64(hi * 4 + lo, frac));
}

/* ---------------------------------------------------------------- generic n x n kernels */

/* Every entry strictly within 2^30 in magnitude: each product is below 2^60 and a sum of up to
 * four below 2^62, so a plain int64 sum is exact and lies where acc_result takes its
 * unsaturated branch (hi below 2^60): its result is fix_sat32(fix_round_shift64(sum, frac)),
 * the same bits at a third of the accumulator's cost. */
static bool small30(const int32_t *m, unsigned cnt)
{
    uint32_t big = 0;
    for (unsigned i = 0; i < cnt; i++) {
        big |= (uint32_t)((uint32_t)m[i] + ((1u << 30) - 1u) >= 0x7FFFFFFFu);
    }
    return big == 0u;
}

/* The small-entry 4 x 4 product with the dot products written out: the same sums in the same
 * order as the loop in mul_nn, without its index arithmetic (the ball filters' F P F'). */
static void mul44_small(const int32_t *a, const int32_t *b, unsigned frac, int32_t *out)
{
    int32_t tmp[16];
    for (unsigned i = 0; i < 4u; i++) {
        const int32_t *r = a + 4u * i;
        for (unsigned j = 0; j < 4u; j++) {
            int64_t sum = (int64_t)r[0] * b[j] + (int64_t)r[1] * b[4u + j] + (int64_t)r[2] * b[8u + j] +
                          (int64_t)r[3] * b[12u + j];
            tmp[4u * i + j] = fix_sat32(fix_round_shift64(sum, frac));
        }
    }
    memcpy(out, tmp, sizeof tmp);
}

static void mul_nn(const int32_t *a, const int32_t *b, unsigned n, unsigned frac, int32_t *out)
{
    int32_t tmp[16];
    if (small30(a, n * n) && small30(b, n * n)) {
        if (n == 4u) {
            mul44_small(a, b, frac, out);
            return;
        }
        for (unsigned i = 0; i < n; i++) {
            for (unsigned j = 0; j < n; j++) {
                int64_t sum = 0;
                for (unsigned k = 0; k < n; k++) {
                    sum += (int64_t)a[i * n + k] * b[k * n + j];
                }
                tmp[i * n + j] = fix_sat32(fix_round_shift64(sum, frac));
            }
        }
        /* cppcheck-suppress uninitvar ; the loops above write tmp[0 .. n*n), all that is copied */
        memcpy(out, tmp, n * n * sizeof tmp[0]);
        return;
    }
    for (unsigned i = 0; i < n; i++) {
        for (unsigned j = 0; j < n; j++) {
            acc_t acc = {0, 0};
            for (unsigned k = 0; k < n; k++) {
                acc_add(&acc, a[i * n + k], b[k * n + j]);
            }
            tmp[i * n + j] = acc_result(&acc, frac);
        }
    }
    /* cppcheck-suppress uninitvar ; the loops above write tmp[0 .. n*n), all that is copied */
    memcpy(out, tmp, n * n * sizeof tmp[0]);
}

static void mul_nv(const int32_t *a, const int32_t *v, unsigned n, unsigned frac, int32_t *out)
{
    int32_t tmp[4];
    if (small30(a, n * n) && small30(v, n)) { /* as in mul_nn */
        for (unsigned i = 0; i < n; i++) {
            int64_t sum = 0;
            for (unsigned k = 0; k < n; k++) {
                sum += (int64_t)a[i * n + k] * v[k];
            }
            tmp[i] = fix_sat32(fix_round_shift64(sum, frac));
        }
        /* cppcheck-suppress uninitvar ; the loop above writes tmp[0 .. n), all that is copied */
        memcpy(out, tmp, n * sizeof tmp[0]);
        return;
    }
    for (unsigned i = 0; i < n; i++) {
        acc_t acc = {0, 0};
        for (unsigned k = 0; k < n; k++) {
            acc_add(&acc, a[i * n + k], v[k]);
        }
        tmp[i] = acc_result(&acc, frac);
    }
    /* cppcheck-suppress uninitvar ; the loop above writes tmp[0 .. n), all that is copied */
    memcpy(out, tmp, n * sizeof tmp[0]);
}

static void transpose_nn(const int32_t *a, unsigned n, int32_t *out)
{
    int32_t tmp[16];
    for (unsigned i = 0; i < n; i++) {
        for (unsigned j = 0; j < n; j++) {
            tmp[j * n + i] = a[i * n + j];
        }
    }
    /* cppcheck-suppress uninitvar ; the loops above write tmp[0 .. n*n), all that is copied */
    memcpy(out, tmp, n * n * sizeof tmp[0]);
}

static void addsub_nn(const int32_t *a, const int32_t *b, unsigned n, bool sub, int32_t *out)
{
    for (unsigned i = 0; i < n * n; i++) {
        out[i] = sub ? fix_sub_sat(a[i], b[i]) : fix_add_sat(a[i], b[i]);
    }
}

/* The structs are plain int32 arrays: address them flat through the first element. */
#define M2(p) (&(p)->m[0][0])
#define V2(p) (&(p)->v[0])

void fix_m2_mul(const fix_m2_t *a, const fix_m2_t *b, fix_m2_t *out) { mul_nn(M2(a), M2(b), 2u, 16u, M2(out)); }
void fix_m2_mul_v(const fix_m2_t *a, const fix_v2_t *v, fix_v2_t *out) { mul_nv(M2(a), V2(v), 2u, 16u, V2(out)); }
void fix_m2_transpose(const fix_m2_t *a, fix_m2_t *out) { transpose_nn(M2(a), 2u, M2(out)); }
void fix_m2_add(const fix_m2_t *a, const fix_m2_t *b, fix_m2_t *out) { addsub_nn(M2(a), M2(b), 2u, false, M2(out)); }
void fix_m2_sub(const fix_m2_t *a, const fix_m2_t *b, fix_m2_t *out) { addsub_nn(M2(a), M2(b), 2u, true, M2(out)); }

void fix_m4_mul(const fix_m4_t *a, const fix_m4_t *b, fix_m4_t *out) { mul_nn(M2(a), M2(b), 4u, 16u, M2(out)); }
void fix_m4_mul_v(const fix_m4_t *a, const fix_v4_t *v, fix_v4_t *out) { mul_nv(M2(a), V2(v), 4u, 16u, V2(out)); }
void fix_m4_transpose(const fix_m4_t *a, fix_m4_t *out) { transpose_nn(M2(a), 4u, M2(out)); }
void fix_m4_add(const fix_m4_t *a, const fix_m4_t *b, fix_m4_t *out) { addsub_nn(M2(a), M2(b), 4u, false, M2(out)); }
void fix_m4_sub(const fix_m4_t *a, const fix_m4_t *b, fix_m4_t *out) { addsub_nn(M2(a), M2(b), 4u, true, M2(out)); }

void fix_m2i_mul_q(const fix_m2i_t *a, const fix_m2i_t *b, unsigned frac, fix_m2i_t *out)
{
    mul_nn(M2(a), M2(b), 2u, frac, M2(out));
}
void fix_m2i_mul_v_q(const fix_m2i_t *a, const fix_v2i_t *v, unsigned frac, fix_v2i_t *out)
{
    mul_nv(M2(a), V2(v), 2u, frac, V2(out));
}
void fix_m2i_transpose(const fix_m2i_t *a, fix_m2i_t *out) { transpose_nn(M2(a), 2u, M2(out)); }
void fix_m2i_add(const fix_m2i_t *a, const fix_m2i_t *b, fix_m2i_t *out)
{
    addsub_nn(M2(a), M2(b), 2u, false, M2(out));
}
void fix_m2i_sub(const fix_m2i_t *a, const fix_m2i_t *b, fix_m2i_t *out) { addsub_nn(M2(a), M2(b), 2u, true, M2(out)); }

void fix_m4i_mul_q(const fix_m4i_t *a, const fix_m4i_t *b, unsigned frac, fix_m4i_t *out)
{
    mul_nn(M2(a), M2(b), 4u, frac, M2(out));
}
void fix_m4i_mul_v_q(const fix_m4i_t *a, const fix_v4i_t *v, unsigned frac, fix_v4i_t *out)
{
    mul_nv(M2(a), V2(v), 4u, frac, V2(out));
}
void fix_m4i_transpose(const fix_m4i_t *a, fix_m4i_t *out) { transpose_nn(M2(a), 4u, M2(out)); }
void fix_m4i_add(const fix_m4i_t *a, const fix_m4i_t *b, fix_m4i_t *out)
{
    addsub_nn(M2(a), M2(b), 4u, false, M2(out));
}
void fix_m4i_sub(const fix_m4i_t *a, const fix_m4i_t *b, fix_m4i_t *out) { addsub_nn(M2(a), M2(b), 4u, true, M2(out)); }

void fix_m2i_sandwich_q(const fix_m2i_t *a, const fix_m2i_t *p, unsigned frac, fix_m2i_t *out)
{
    fix_m2i_t ap, at;
    fix_m2i_mul_q(a, p, frac, &ap);
    fix_m2i_transpose(a, &at);
    fix_m2i_mul_q(&ap, &at, frac, out);
}

/* ---------------------------------------------------------------- division of wide values */

/*
 * round(n * 2^shift / d) for n >= 0, d > 0, any shift, clamped to 2^31 (callers test for
 * saturation). n is normalised to [2^62, 2^63) and d, if wider than 32 bits, rounded to 32
 * significant bits, so one 64/64 divide gives a 31+ bit quotient: relative error <= 2^-30
 * before the final rounding.
 */
static uint32_t div_wide(uint64_t n, uint64_t d, int shift)
{
    if (n == 0u) {
        return 0u;
    }
    int sn = 63 - (int)fix_bitlen64(n);
    n <<= sn;
    int sd = (int)fix_bitlen64(d) - 32;
    if (sd > 0) {
        d = (d + ((uint64_t)1 << (sd - 1))) >> sd;
    } else {
        sd = 0;
    }
    uint64_t q = n / d;      /* = (n/d) * 2^(sn + sd), >= 2^30 */
    int t = shift - sn - sd; /* result = q * 2^t */
    if (t >= 0) {
        return (t >= 32 || q > ((uint64_t)0x80000000u >> t)) ? 0x80000000u : (uint32_t)(q << t);
    }
    if (t < -63) {
        return 0u;
    }
    q = (q + ((uint64_t)1 << (-t - 1))) >> -t;
    return q > 0x80000000u ? 0x80000000u : (uint32_t)q;
}

/* Signed version for the inverse and the gain: round(num * 2^shift / d), *ok false on saturation. */
static int32_t div_wide_signed(int64_t num, uint64_t d, int shift, bool *ok)
{
    uint64_t m = num < 0 ? 0u - (uint64_t)num : (uint64_t)num;
    uint32_t q = div_wide(m, d, shift);
    if (q > 0x7FFFFFFFu) {
        *ok = false;
        return num < 0 ? INT32_MIN : INT32_MAX;
    }
    return num < 0 ? -(int32_t)q : (int32_t)q;
}

/* det of a symmetric 2x2, exact: a, c > 0 so a*c in [0, 2^62), b^2 in [0, 2^62]. */
static int64_t det_sym(int32_t a, int32_t b, int32_t c) { return (int64_t)a * c - (int64_t)b * b; }

bool fix_m2_inv_sym(const fix_m2_t *a, fix_m2_t *inv)
{
    int32_t s00 = a->m[0][0], s01 = a->m[0][1], s11 = a->m[1][1];
    if (s00 <= 0 || s11 <= 0) {
        return false;
    }
    int64_t det = det_sym(s00, s01, s11); /* Q32 */
    if (det <= 0) {
        return false;
    }
    /* inv = adj / det: Q16 / Q32 -> shift 32 gives Q16 */
    bool ok = true;
    uint64_t d = (uint64_t)det;
    int32_t i00 = div_wide_signed(s11, d, 32, &ok);
    int32_t i01 = div_wide_signed(-(int64_t)s01, d, 32, &ok);
    int32_t i11 = div_wide_signed(s00, d, 32, &ok);
    if (!ok) {
        return false;
    }
    inv->m[0][0] = i00;
    inv->m[0][1] = i01;
    inv->m[1][0] = i01;
    inv->m[1][1] = i11;
    return true;
}

/*
 * r' S^-1 r * 2^e, rounded, Q16 result = raw value (the caller picks e for its units).
 * N = c x^2 - 2 b x y + a y^2 = det * x' S^-1 x is computed exactly in int64, which needs
 * (sqrt(c)|x| + sqrt(a)|y|)^2 < 2^62: with a, c < 2^bs that holds for |x|, |y| <= 2^bx,
 * bx = (60 - bs) / 2 (>= 14). Residuals longer than bx bits are rounded to bx bits (x = r /
 * 2^kr), which is the only approximation besides the final division.
 */
static q16_t maha_core(int32_t r0, int32_t r1, int32_t a, int32_t b, int32_t c, int e)
{
    if (a <= 0 || c <= 0) {
        return FIX_MAX;
    }
    int64_t det = det_sym(a, b, c);
    if (det <= 0) {
        return FIX_MAX;
    }
    unsigned bs = fix_bitlen32((uint32_t)(a > c ? a : c));
    unsigned bx = (60u - bs) / 2u;
    uint32_t m0 = (uint32_t)fix_abs_sat(r0), m1 = (uint32_t)fix_abs_sat(r1);
    unsigned bits = fix_bitlen32(m0 > m1 ? m0 : m1);
    unsigned kr = bits > bx ? bits - bx : 0u;
    int64_t x = fix_round_shift32(r0, kr), y = fix_round_shift32(r1, kr);
    int64_t n = c * (x * x) - 2 * (b * (x * y)) + a * (y * y); /* |b| < max(a, c) as det > 0 */
    if (n <= 0) {
        return 0;
    }
    uint32_t q = div_wide((uint64_t)n, (uint64_t)det, (int)(2u * kr) + e);
    return q > 0x7FFFFFFFu ? FIX_MAX : (q16_t)q;
}

q16_t fix_m2_mahalanobis(const fix_v2_t *r, const fix_m2_t *s)
{
    return maha_core(r->v[0], r->v[1], s->m[0][0], s->m[0][1], s->m[1][1], 0);
}

q16_t fix_m2i_mahalanobis_q16(const fix_v2i_t *r, const fix_m2i_t *s)
{
    return maha_core(r->v[0], r->v[1], s->m[0][0], s->m[0][1], s->m[1][1], 16);
}

/* Shift needed to bring max |element| below 2^30. */
static unsigned norm30(const int32_t *v, unsigned n)
{
    uint32_t m = 0u;
    for (unsigned i = 0; i < n; i++) {
        uint32_t x = (uint32_t)fix_abs_sat(v[i]);
        m = x > m ? x : m;
    }
    unsigned bits = fix_bitlen32(m);
    return bits > 30u ? bits - 30u : 0u;
}

bool fix_m2i_gain_q16(const fix_m2i_t *p, const fix_m2i_t *s, fix_m2_t *k)
{
    int32_t a = s->m[0][0], b = s->m[0][1], c = s->m[1][1];
    if (a <= 0 || c <= 0 || det_sym(a, b, c) <= 0) {
        return false;
    }
    int32_t sv[3] = {a, b, c};
    unsigned ks = norm30(sv, 3u), kp = norm30(M2(p), 4u);
    a = fix_round_shift32(a, ks);
    b = fix_round_shift32(b, ks);
    c = fix_round_shift32(c, ks);
    int64_t det = det_sym(a, b, c); /* of the normalised S, < 2^60 */
    if (det <= 0) {
        return false; /* so ill-conditioned that 30 bits lose it */
    }
    int32_t adj[2][2] = {{c, -b}, {-b, a}};
    int shift = 16 + (int)kp - (int)ks;
    bool ok = true;
    int32_t out[2][2];
    for (unsigned i = 0; i < 2u; i++) {
        int32_t p0 = fix_round_shift32(p->m[i][0], kp), p1 = fix_round_shift32(p->m[i][1], kp);
        for (unsigned j = 0; j < 2u; j++) {
            int64_t num = (int64_t)p0 * adj[0][j] + (int64_t)p1 * adj[1][j]; /* < 2^61 */
            out[i][j] = div_wide_signed(num, (uint64_t)det, shift, &ok);
        }
    }
    if (!ok) {
        return false;
    }
    memcpy(k->m, out, sizeof out);
    return true;
}
