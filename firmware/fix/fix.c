/*
 * fix.c - division, muldiv, angle unit conversions, integer roots.
 */
#include "fix/fix.h"

/* round(n / d) for d > 0, ties away from zero, 32-bit; |n| small enough that |n| + d/2 fits. */
static int32_t div_round_i32(int32_t n, int32_t d)
{
    return n >= 0 ? (n + d / 2) / d : -((-n + d / 2) / d);
}

/* Shared by fix_div and fix_div_checked; *ok is false on b == 0 or saturation. */
static q16_t div_core(q16_t a, q16_t b, bool *ok)
{
    if (b == 0) {
        *ok = false;
        return a > 0 ? FIX_MAX : (a < 0 ? FIX_MIN : 0);
    }
    bool neg = (a < 0) != (b < 0);
    uint32_t ma = a < 0 ? 0u - (uint32_t)a : (uint32_t)a;
    uint32_t mb = b < 0 ? 0u - (uint32_t)b : (uint32_t)b;
    uint64_t q;
    if (ma < 0x8000u) {
        /* |a| < 0.5: the shifted numerator and half divisor fit 32 bits -> native divide */
        q = ((ma << 16) + (mb >> 1)) / mb;
    } else {
        q = (((uint64_t)ma << 16) + (mb >> 1)) / mb;
    }
    uint64_t lim = neg ? 0x80000000u : 0x7FFFFFFFu;
    *ok = q <= lim;
    if (q > lim) {
        q = lim;
    }
    return neg ? (q16_t)(-(int64_t)q) : (q16_t)q;
}

q16_t fix_div(q16_t a, q16_t b)
{
    bool ok;
    return div_core(a, b, &ok);
}

bool fix_div_checked(q16_t a, q16_t b, q16_t *out)
{
    bool ok;
    *out = div_core(a, b, &ok);
    return ok;
}

int32_t fix_muldiv(int32_t a, int32_t b, int32_t c)
{
    int64_t p = (int64_t)a * b; /* |p| <= 2^62 */
    if (c == 0) {
        return p > 0 ? INT32_MAX : (p < 0 ? INT32_MIN : 0);
    }
    bool neg = (p < 0) != (c < 0);
    uint64_t mp = p < 0 ? 0u - (uint64_t)p : (uint64_t)p;
    uint64_t mc = c < 0 ? 0u - (uint32_t)c : (uint32_t)c; /* |c| <= 2^31 */
    uint64_t q = (mp + (mc >> 1)) / mc;
    if (neg) {
        return q >= 0x80000000u ? INT32_MIN : -(int32_t)q;
    }
    return q > 0x7FFFFFFFu ? INT32_MAX : (int32_t)q;
}

/* 65536 / 360 = 8192 / 45; reducing modulo 360 first keeps r * 8192 in 32 bits. No ties
 * occur (45 | r would make the quotient exact), so the result is the wrapped correct one. */
bam_t fix_deg_to_bam(int32_t deg)
{
    return fix_bam_wrap(div_round_i32((deg % 360) * 8192, 45));
}

/* 65536 / 360000 = 1024 / 5625. */
bam_t fix_mdeg_to_bam(int32_t millideg)
{
    return fix_bam_wrap(div_round_i32((millideg % 360000) * 1024, 5625));
}

int32_t fix_bam_to_deg(bam_t a)
{
    return div_round_i32(fix_bam_wrap(a) * 45, 8192);
}

int32_t fix_bam_to_mdeg(bam_t a)
{
    return div_round_i32(fix_bam_wrap(a) * 5625, 1024);
}

bool fix_divisor_init(fix_divisor_t *dv, uint32_t d)
{
    if (dv == NULL || d == 0u) {
        return false;
    }
    unsigned l = fix_bitlen32(d - 1u); /* ceil(log2 d); 0 for d = 1 */
    /* 2^l - d < d, so the quotient is below 2^32. 2^l - d in 32 bits (l = 32 wraps to 0 - d),
     * so no variable 64-bit shift (the robot image has no libgcc). */
    uint32_t excess = l >= 32u ? 0u - d : (1u << l) - d;
    uint64_t num = (uint64_t)excess << 32;
    dv->mul = (uint32_t)(num / d) + 1u;
    dv->sh1 = (uint8_t)(l < 1u ? l : 1u);
    dv->sh2 = (uint8_t)(l > 1u ? l - 1u : 0u);
    return true;
}

/* floor(sqrt(i)) for i < 256: the first digits of every root below. */
static const uint8_t fix_sqrt_u8[256] = {
    0,  1,  1,  1,  2,  2,  2,  2,  2,  3,  3,  3,  3,  3,  3,  3,
    4,  4,  4,  4,  4,  4,  4,  4,  4,  5,  5,  5,  5,  5,  5,  5,
    5,  5,  5,  5,  6,  6,  6,  6,  6,  6,  6,  6,  6,  6,  6,  6,
    6,  7,  7,  7,  7,  7,  7,  7,  7,  7,  7,  7,  7,  7,  7,  7,
    8,  8,  8,  8,  8,  8,  8,  8,  8,  8,  8,  8,  8,  8,  8,  8,
    8,  9,  9,  9,  9,  9,  9,  9,  9,  9,  9,  9,  9,  9,  9,  9,
    9,  9,  9,  9, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10,
    10, 10, 10, 10, 10, 10, 10, 10, 10, 11, 11, 11, 11, 11, 11, 11,
    11, 11, 11, 11, 11, 11, 11, 11, 11, 11, 11, 11, 11, 11, 11, 11,
    12, 12, 12, 12, 12, 12, 12, 12, 12, 12, 12, 12, 12, 12, 12, 12,
    12, 12, 12, 12, 12, 12, 12, 12, 12, 13, 13, 13, 13, 13, 13, 13,
    13, 13, 13, 13, 13, 13, 13, 13, 13, 13, 13, 13, 13, 13, 13, 13,
    13, 13, 13, 13, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14,
    14, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14,
    14, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15,
    15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15,
};

/*
 * Square roots by leading digits, then one result bit per step. With v' = v >> 2k and
 * r' = floor(sqrt(v')): (r' 2^k)^2 <= v < ((r' + 1) 2^k)^2, so floor(sqrt(v)) is r' 2^k plus
 * its k low bits, each decided greedily by squaring (t -> t^2 is monotone). The square of a
 * candidate never overflows: t < 2^16 (32-bit v) or t < 2^32 with a 64-bit product.
 */
uint32_t fix_isqrt32(uint32_t v)
{
    unsigned len = fix_bitlen32(v);
    unsigned k = len > 8u ? (len - 7u) / 2u : 0u; /* v >> 2k < 256 */
    uint32_t res = (uint32_t)fix_sqrt_u8[v >> (2u * k)] << k;
    for (uint32_t bit = k > 0u ? 1u << (k - 1u) : 0u; bit != 0u; bit >>= 1) {
        uint32_t t = res | bit;
        if (t * t <= v) {
            res = t;
        }
    }
    return res;
}

uint32_t fix_isqrt64(uint64_t v)
{
    if (v <= 0xFFFFFFFFu) {
        return fix_isqrt32((uint32_t)v);
    }
    unsigned k = (fix_bitlen64(v) - 31u) / 2u; /* 1..16: v >> 2k < 2^32 */
    uint32_t res = fix_isqrt32((uint32_t)(v >> (2u * k))) << k;
    for (uint32_t bit = 1u << (k - 1u); bit != 0u; bit >>= 1) {
        uint32_t t = res | bit;
        if ((uint64_t)t * t <= v) {
            res = t;
        }
    }
    return res;
}

/* floor root f of n, plus one if n > f^2 + f, i.e. sqrt(n) >= f + 1/2 (n is an integer). */
static uint64_t isqrt64_round(uint64_t n)
{
    uint64_t f = fix_isqrt64(n);
    return n - f * f > f ? f + 1u : f;
}

q16_t fix_sqrt(q16_t x)
{
    if (x <= 0) {
        return 0;
    }
    return (q16_t)isqrt64_round((uint64_t)x << 16); /* <= sqrt(2^47) < 2^24 */
}

int32_t fix_hypot(int32_t x, int32_t y)
{
    uint32_t ax = x < 0 ? 0u - (uint32_t)x : (uint32_t)x;
    uint32_t ay = y < 0 ? 0u - (uint32_t)y : (uint32_t)y;
    if (ax < 0x8000u && ay < 0x8000u) {
        uint32_t n = ax * ax + ay * ay; /* < 2^31 */
        uint32_t f = fix_isqrt32(n);
        return (int32_t)(n - f * f > f ? f + 1u : f);
    }
    uint64_t r = isqrt64_round((uint64_t)ax * ax + (uint64_t)ay * ay); /* sum <= 2^63 */
    return r > 0x7FFFFFFFu ? INT32_MAX : (int32_t)r;
}
