/* rt.c - 64-bit division for the 32-bit robot ABI; see rt.h. No '/' or '%' on 64-bit values
 * appears here: gcc would turn it into a call to the very function being defined.
 *
 * The two entry points the frame calls most (__udivdi3, __divdi3: some 700 calls a frame) each
 * inline the common case, a divisor below 2^32 and a quotient of at most 32 bits (rt_udiv_fast),
 * so it costs no second call; the other entry points share one out-of-line copy of it
 * (rt_udiv_shared); everything else goes to one out-of-line function (rt_udiv_slow). More inline
 * copies cost more in instruction-cache misses than the calls they save. */
#include "rt/rt.h"

#include "fix/fix.h" /* fix_bitlen32, fix_bitlen8: header-only plus a table; no division */

#define RT_INLINE static inline __attribute__((always_inline))

/* Leading zeros of a non-zero 32-bit value: fix_bitlen32 (two compares and a byte table; MIPS
 * IV has no clz instruction). */
RT_INLINE unsigned rt_clz32(uint32_t v) { return 32u - fix_bitlen32(v); }

/* Leading zeros of v >= 2^16: one compare and the byte table. */
RT_INLINE unsigned rt_clz32_ge16(uint32_t v)
{
    return v >= 0x1000000u ? 8u - fix_bitlen8[v >> 24] : 16u - fix_bitlen8[v >> 16];
}

/*
 * One base-2^16 quotient digit of Knuth's algorithm D (TAOCP vol. 2, 4.3.1): (u * 2^16 + ul) / d
 * for d normalised (bit 31 set), u < d, ul < 2^16; the digit < 2^16 and *rem its remainder.
 * m = floor((2^32 - 1) / dn1) for dn1 = d >> 16, so q = floor(u m / 2^32) is floor(u / dn1) or
 * one less (u / dn1 - u m / 2^32 = u (1 / dn1 - m / 2^32) <= u / 2^32 < 1, as m >= (2^32 - dn1)
 * / dn1), made exact by one compare: the two digits share one hardware divide. That estimate is
 * at most 2 too large; the test q * dn0 > rhat * 2^16 + ul is exactly "the partial remainder
 * would be negative" and runs in 32 bits: it is evaluated only with q < 2^16 and rhat < 2^16 (as
 * in Hacker's Delight's divlu), so neither side wraps.
 */
RT_INLINE uint32_t rt_digit(uint32_t u, uint32_t ul, uint32_t d, uint32_t m, uint32_t *rem)
{
    const uint32_t b = 1u << 16;
    uint32_t dn1 = d >> 16, dn0 = d & 0xffffu;
    uint32_t q = (uint32_t)(((uint64_t)u * m) >> 32);
    uint32_t rhat = u - q * dn1;
    if (rhat >= dn1) {
        q++;
        rhat -= dn1;
    }
    while (q >= b || q * dn0 > ((rhat << 16) | ul)) {
        q--;
        rhat += dn1;
        if (rhat >= b) {
            break;
        }
    }
    *rem = (u << 16) + ul - q * d; /* exact modulo 2^32: the true value is < d */
    return q;
}

/* rt_recip_tab[i] + 2^16 = floor(2^32 / (64 (i + 513) - 1)): 2^32 / v to 10 bits for v >> 6 ==
 * i + 512, from below (the largest v of the interval). */
static const uint16_t rt_recip_tab[512] = {
    65284, 65029, 64776, 64523, 64272, 64021, 63772, 63523, 63275, 63028, 62783, 62538, 62294, 62051, 61809, 61567,
    61327, 61088, 60849, 60612, 60375, 60139, 59904, 59670, 59437, 59205, 58973, 58743, 58513, 58284, 58056, 57829,
    57603, 57377, 57152, 56928, 56705, 56483, 56262, 56041, 55821, 55602, 55384, 55166, 54950, 54734, 54518, 54304,
    54090, 53878, 53666, 53454, 53244, 53034, 52825, 52616, 52409, 52202, 51995, 51790, 51585, 51381, 51178, 50975,
    50773, 50572, 50371, 50172, 49972, 49774, 49576, 49379, 49183, 48987, 48792, 48597, 48403, 48210, 48018, 47826,
    47635, 47444, 47254, 47065, 46877, 46689, 46501, 46315, 46128, 45943, 45758, 45574, 45390, 45207, 45025, 44843,
    44662, 44481, 44301, 44121, 43942, 43764, 43586, 43409, 43233, 43057, 42881, 42706, 42532, 42358, 42185, 42012,
    41840, 41669, 41498, 41327, 41158, 40988, 40819, 40651, 40483, 40316, 40149, 39983, 39818, 39652, 39488, 39324,
    39160, 38997, 38834, 38672, 38511, 38350, 38189, 38029, 37869, 37710, 37552, 37394, 37236, 37079, 36922, 36766,
    36610, 36455, 36300, 36146, 35992, 35839, 35686, 35533, 35381, 35230, 35079, 34928, 34778, 34628, 34479, 34330,
    34182, 34034, 33886, 33739, 33593, 33446, 33301, 33155, 33010, 32866, 32722, 32578, 32435, 32292, 32150, 32008,
    31866, 31725, 31584, 31444, 31304, 31164, 31025, 30886, 30748, 30610, 30473, 30335, 30199, 30062, 29926, 29791,
    29655, 29521, 29386, 29252, 29118, 28985, 28852, 28720, 28587, 28456, 28324, 28193, 28062, 27932, 27802, 27672,
    27543, 27414, 27286, 27157, 27029, 26902, 26775, 26648, 26522, 26395, 26270, 26144, 26019, 25894, 25770, 25646,
    25522, 25399, 25276, 25153, 25031, 24909, 24787, 24665, 24544, 24424, 24303, 24183, 24063, 23944, 23825, 23706,
    23587, 23469, 23351, 23234, 23116, 22999, 22883, 22766, 22650, 22535, 22419, 22304, 22189, 22075, 21961, 21847,
    21733, 21620, 21507, 21394, 21281, 21169, 21057, 20946, 20834, 20723, 20613, 20502, 20392, 20282, 20173, 20063,
    19954, 19845, 19737, 19629, 19521, 19413, 19306, 19199, 19092, 18985, 18879, 18773, 18667, 18561, 18456, 18351,
    18246, 18142, 18038, 17934, 17830, 17727, 17624, 17521, 17418, 17316, 17213, 17111, 17010, 16908, 16807, 16706,
    16606, 16505, 16405, 16305, 16205, 16106, 16007, 15908, 15809, 15711, 15612, 15514, 15417, 15319, 15222, 15125,
    15028, 14931, 14835, 14739, 14643, 14547, 14452, 14356, 14261, 14167, 14072, 13978, 13884, 13790, 13696, 13603,
    13510, 13417, 13324, 13231, 13139, 13047, 12955, 12863, 12772, 12680, 12589, 12498, 12408, 12317, 12227, 12137,
    12047, 11958, 11868, 11779, 11690, 11602, 11513, 11425, 11336, 11248, 11161, 11073, 10986, 10899, 10812, 10725,
    10638, 10552, 10466, 10380, 10294, 10208, 10123, 10038, 9953,  9868,  9783,  9699,  9615,  9531,  9447,  9363,
    9280,  9196,  9113,  9030,  8947,  8865,  8782,  8700,  8618,  8536,  8455,  8373,  8292,  8211,  8130,  8049,
    7968,  7888,  7808,  7728,  7648,  7568,  7489,  7409,  7330,  7251,  7172,  7093,  7015,  6936,  6858,  6780,
    6702,  6625,  6547,  6470,  6393,  6316,  6239,  6162,  6086,  6009,  5933,  5857,  5781,  5706,  5630,  5555,
    5479,  5404,  5329,  5255,  5180,  5106,  5031,  4957,  4883,  4809,  4736,  4662,  4589,  4516,  4443,  4370,
    4297,  4224,  4152,  4080,  4007,  3935,  3864,  3792,  3720,  3649,  3578,  3507,  3436,  3365,  3294,  3224,
    3153,  3083,  3013,  2943,  2873,  2804,  2734,  2665,  2595,  2526,  2457,  2389,  2320,  2251,  2183,  2115,
    2047,  1979,  1911,  1843,  1775,  1708,  1641,  1573,  1506,  1439,  1373,  1306,  1240,  1173,  1107,  1041,
    975,   909,   843,   778,   712,   647,   582,   517,   452,   387,   322,   258,   193,   129,   65,    1,
};

/*
 * floor((2^32 - 1) / v) for 2^15 <= v < 2^16, without a divide: the table's r0 <= 2^32 / v
 * (relative error below 2^-9), one Newton step r0 + floor(r0 e / 2^32) with e = 2^32 - r0 v
 * (0 <= e < 2^32), which is floor((2^32 - 1) / v) or one less for every such v (checked for all
 * 2^15 of them when the table was made; test_rt divides by every top half at the quotient edges
 * where a reciprocal two too small shows), and one exact compare: m v <= 2^32 - 1 < (m + 1) v.
 */
RT_INLINE uint32_t rt_recip16(uint32_t v)
{
    uint32_t r0 = 0x10000u + rt_recip_tab[(v >> 6) - 512u];
    uint32_t e = 0u - r0 * v;
    uint32_t m = r0 + (uint32_t)(((uint64_t)r0 * e) >> 32);
    if (~(m * v) >= v) {
        m++;
    }
    return m;
}

/* (hi * 2^32 + lo) / d for d normalised (bit 31 set) and hi < d: two digits. */
RT_INLINE uint32_t rt_div_norm(uint32_t hi, uint32_t lo, uint32_t d, uint32_t *rem)
{
    uint32_t m = rt_recip16(d >> 16);
    uint32_t r1;
    uint32_t q1 = rt_digit(hi, lo >> 16, d, m, &r1);
    uint32_t q0 = rt_digit(r1, lo & 0xffffu, d, m, rem);
    return (q1 << 16) | q0;
}

/*
 * (hi * 2^32 + lo) / d for hi < d (so the quotient fits 32 bits), d != 0. A divisor below 2^16
 * by short division (hi < d < 2^16 keeps both partial dividends below d * 2^16 <= 2^32); a wider
 * one normalised by s < 16 so its top bit is set (which bounds Knuth's corrections), then two
 * digits of algorithm D.
 */
RT_INLINE uint32_t rt_div64by32(uint32_t hi, uint32_t lo, uint32_t d, uint32_t *rem)
{
    if (d < 0x10000u) {
        uint32_t u1 = (hi << 16) | (lo >> 16);
        uint32_t q1 = u1 / d;
        uint32_t u0 = ((u1 - q1 * d) << 16) | (lo & 0xffffu);
        uint32_t q0 = u0 / d;
        *rem = u0 - q0 * d;
        return (q1 << 16) | q0;
    }
    unsigned s = rt_clz32_ge16(d);
    uint32_t r;
    /* (lo >> 1) >> (31 - s) is lo >> (32 - s), and 0 for s == 0 (no shift by 32) */
    uint32_t q = rt_div_norm((hi << s) | ((lo >> 1) >> (31u - s)), lo << s, d << s, &r);
    *rem = r >> s;
    return q;
}

/*
 * Everything but the common case: division by zero (an all-ones quotient and the dividend as
 * remainder: C leaves it undefined, the firmware never divides by zero on purpose, and this must
 * not trap on the robot); a 32-bit divisor with a quotient over 32 bits (two-digit long division
 * in base 2^32, the high digit by the hardware divide); a divisor of 2^32 or more (Hacker's
 * Delight's divDU: the quotient has at most 32 bits; a 64/32 division of n / 2 by the divisor's
 * top 32 bits, normalised, gives it or one more after a shift and a decrement, and one
 * multiply-subtract fixes it).
 */
static __attribute__((noinline)) uint64_t rt_udiv_slow(uint64_t n, uint64_t d, uint64_t *rem)
{
    uint32_t n_hi = (uint32_t)(n >> 32), n_lo = (uint32_t)n;
    uint32_t d_hi = (uint32_t)(d >> 32), d_lo = (uint32_t)d;
    if (d_hi == 0u) {
        if (d_lo == 0u) {
            *rem = n;
            return ~(uint64_t)0;
        }
        /* n_hi >= d_lo here */
        uint32_t q_hi = n_hi / d_lo;
        uint32_t r32;
        uint32_t q_lo = rt_div64by32(n_hi - q_hi * d_lo, n_lo, d_lo, &r32);
        *rem = r32;
        return ((uint64_t)q_hi << 32) | q_lo;
    }
    if (n < d) {
        *rem = n;
        return 0;
    }
    unsigned s = rt_clz32(d_hi);                           /* 0..31 */
    uint32_t v = (d_hi << s) | ((d_lo >> 1) >> (31u - s)); /* d's top 32 bits, bit 31 set */
    uint32_t r;
    uint32_t q1 = rt_div_norm(n_hi >> 1, (n_hi << 31) | (n_lo >> 1), v, &r); /* n_hi/2 < 2^31 <= v */
    uint32_t q = (q1 >> (31u - s)) - 1u; /* >= 0: the estimate is >= the quotient >= 1 (n >= d) */
    uint64_t rr = n - (uint64_t)q * d;   /* q <= the true quotient: no wrap */
    if (rr >= d) {
        q++;
        rr -= d;
    }
    *rem = rr;
    return q;
}

/* The common case inline, a divisor below 2^32 and a quotient that fits 32 bits (n_hi < d):
 * the hardware divide when n fits 32 bits too (none when n < d), else rt_div64by32. */
RT_INLINE uint64_t rt_udiv_fast(uint64_t n, uint64_t d, uint64_t *rem)
{
    uint32_t n_hi = (uint32_t)(n >> 32), n_lo = (uint32_t)n;
    uint32_t d_hi = (uint32_t)(d >> 32), d_lo = (uint32_t)d;
    if (d_hi == 0u && n_hi < d_lo) {
        uint32_t q, r;
        if (n_hi == 0u) {
            /* n < d needs no divide (35 cycles): 0 and n */
            q = n_lo < d_lo ? 0u : n_lo / d_lo;
            r = n_lo - q * d_lo;
        } else {
            q = rt_div64by32(n_hi, n_lo, d_lo, &r);
        }
        *rem = r;
        return q;
    }
    return rt_udiv_slow(n, d, rem);
}

/* Signed, C99 truncating semantics: magnitudes as unsigned (well defined for INT64_MIN), the
 * quotient negative when the signs differ, the remainder with the dividend's sign. */
RT_INLINE int64_t rt_sdiv_fast(int64_t n, int64_t d, int64_t *rem)
{
    uint64_t un = n < 0 ? 0u - (uint64_t)n : (uint64_t)n;
    uint64_t ud = d < 0 ? 0u - (uint64_t)d : (uint64_t)d;
    uint64_t ur;
    uint64_t uq = rt_udiv_fast(un, ud, &ur);
    uint64_t q = (n < 0) != (d < 0) ? 0u - uq : uq;
    uint64_t r = n < 0 ? 0u - ur : ur;
    *rem = (int64_t)r;
    return (int64_t)q;
}

/* __udivdi3 and __divdi3 inline the common case; the rest share this copy, so the image keeps
 * fewer of them in the cache. */
static __attribute__((noinline)) uint64_t rt_udiv_shared(uint64_t n, uint64_t d, uint64_t *rem)
{
    return rt_udiv_fast(n, d, rem);
}

uint64_t rt_udivmod64(uint64_t n, uint64_t d, uint64_t *rem) { return rt_udiv_shared(n, d, rem); }

int64_t rt_divmod64(int64_t n, int64_t d, int64_t *rem)
{
    uint64_t un = n < 0 ? 0u - (uint64_t)n : (uint64_t)n;
    uint64_t ud = d < 0 ? 0u - (uint64_t)d : (uint64_t)d;
    uint64_t ur;
    uint64_t uq = rt_udiv_shared(un, ud, &ur);
    *rem = (int64_t)(n < 0 ? 0u - ur : ur);
    return (int64_t)((n < 0) != (d < 0) ? 0u - uq : uq);
}

uint64_t __udivdi3(uint64_t n, uint64_t d)
{
    uint64_t r;
    return rt_udiv_fast(n, d, &r);
}

uint64_t __umoddi3(uint64_t n, uint64_t d)
{
    uint64_t r;
    (void)rt_udiv_shared(n, d, &r);
    return r;
}

int64_t __divdi3(int64_t n, int64_t d)
{
    int64_t r;
    return rt_sdiv_fast(n, d, &r);
}

int64_t __moddi3(int64_t n, int64_t d)
{
    /* the signs around the shared unsigned copy, as rt_sdiv_fast */
    uint64_t un = n < 0 ? 0u - (uint64_t)n : (uint64_t)n;
    uint64_t ud = d < 0 ? 0u - (uint64_t)d : (uint64_t)d;
    uint64_t ur;
    (void)rt_udiv_shared(un, ud, &ur);
    return (int64_t)(n < 0 ? 0u - ur : ur);
}
