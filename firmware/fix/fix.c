/*
 * fix.c - division, muldiv, angle unit conversions, integer roots.
 */
#include "fix/fix.h"

/* round(n / d) for d > 0, ties away from zero, 32-bit; |n| small enough that |n| + d/2 fits. */
static int32_t div_round_i32(int32_t n, int32_t d) { return n >= 0 ? (n + d / 2) / d : -((-n + d / 2) / d); }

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
bam_t fix_deg_to_bam(int32_t deg) { return fix_bam_wrap(div_round_i32((deg % 360) * 8192, 45)); }

/* 65536 / 360000 = 1024 / 5625. */
bam_t fix_mdeg_to_bam(int32_t millideg) { return fix_bam_wrap(div_round_i32((millideg % 360000) * 1024, 5625)); }

int32_t fix_bam_to_deg(bam_t a) { return div_round_i32(fix_bam_wrap(a) * 45, 8192); }

int32_t fix_bam_to_mdeg(bam_t a) { return div_round_i32(fix_bam_wrap(a) * 5625, 1024); }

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

const uint8_t fix_bitlen8[256] = {
    0, 1, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 6, 6, 6, 6, 6,
    6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7,
    7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7,
    7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8,
    8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8,
    8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8,
    8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8, 8,
};

/* floor(sqrt(i 2^24)) for i = 64..256: sqrt at the knots of 192 intervals of [2^30, 2^32]
 * (exact integers, generated with Python's math.isqrt). */
static const uint32_t fix_sqrt_knot[193] = {
    32768, 33023, 33276, 33527, 33776, 34023, 34269, 34513, 34755, 34996, 35235, 35472, 35708, 35942, 36174,
    36406, 36635, 36864, 37090, 37316, 37540, 37763, 37984, 38204, 38423, 38641, 38858, 39073, 39287, 39500,
    39712, 39922, 40132, 40340, 40548, 40754, 40960, 41164, 41367, 41569, 41771, 41971, 42170, 42369, 42566,
    42763, 42959, 43154, 43347, 43541, 43733, 43924, 44115, 44305, 44493, 44682, 44869, 45056, 45241, 45426,
    45611, 45794, 45977, 46159, 46340, 46521, 46701, 46880, 47059, 47237, 47414, 47591, 47767, 47942, 48117,
    48291, 48464, 48637, 48809, 48981, 49152, 49322, 49492, 49661, 49829, 49998, 50165, 50332, 50498, 50664,
    50830, 50994, 51159, 51322, 51485, 51648, 51810, 51972, 52133, 52294, 52454, 52614, 52773, 52931, 53090,
    53248, 53405, 53562, 53718, 53874, 54029, 54184, 54339, 54493, 54647, 54800, 54953, 55106, 55258, 55409,
    55560, 55711, 55861, 56011, 56161, 56310, 56459, 56607, 56755, 56903, 57050, 57197, 57344, 57490, 57635,
    57781, 57926, 58070, 58215, 58359, 58502, 58645, 58788, 58931, 59073, 59215, 59356, 59497, 59638, 59779,
    59919, 60059, 60198, 60337, 60476, 60615, 60753, 60891, 61029, 61166, 61303, 61440, 61576, 61712, 61848,
    61983, 62118, 62253, 62388, 62522, 62656, 62790, 62923, 63057, 63190, 63322, 63454, 63587, 63718, 63850,
    63981, 64112, 64243, 64373, 64503, 64633, 64763, 64892, 65021, 65150, 65279, 65407, 65536,
};

/*
 * Normalise v = m / 4^z with m in [2^30, 2^32), interpolate sqrt(m) linearly between the two
 * knots around it (the chord of a concave curve, below it by at most 2^48 / 8 * sqrt(m)'' =
 * 1/4 at m = 2^30, plus the knots' flooring: the estimate is within 1.25 of sqrt(m) = 2^z
 * sqrt(v)), scale back by 2^z, then settle on the floor root by squaring: at most a step or
 * two, so the result is exact whatever the estimate's error. About 40 MIPS instructions where
 * digit-by-digit took 140 (it is in every fix_hypot: localisation takes ~500 a frame).
 */
uint32_t fix_isqrt32(uint32_t v)
{
    if (v == 0u) {
        return 0u;
    }
    unsigned z = (32u - fix_bitlen32(v)) >> 1;
    uint32_t m = v << (2u * z); /* [2^30, 2^32) */
    uint32_t i = (m >> 24) - 64u, frac = m & 0xFFFFFFu;
    uint32_t lo = fix_sqrt_knot[i], step = fix_sqrt_knot[i + 1u] - lo; /* step <= 254 */
    uint32_t r = (lo + ((step * frac) >> 24)) >> z;
    if (r > 65535u) {
        r = 65535u; /* floor(sqrt(2^32 - 1)); r * r below must not wrap */
    }
    while (r * r > v) {
        r--;
    }
    while (r < 65535u && (r + 1u) * (r + 1u) <= v) {
        r++;
    }
    return r;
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
