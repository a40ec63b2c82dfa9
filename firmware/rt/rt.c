/* rt.c - 64-bit division for the 32-bit robot ABI; see rt.h. No '/' or '%' on 64-bit values
 * appears here: gcc would turn it into a call to the very function being defined.
 *
 * The entry points (__udivdi3 ... and rt_udivmod64 / rt_divmod64) each inline the common case,
 * a divisor below 2^32 and a quotient of at most 32 bits (rt_udiv_fast), so it costs no second
 * call; everything else goes to one out-of-line function (rt_udiv_slow). */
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

/* rt_recip_tab[i] + 2^16 = round(2^26 / (2 (i + 256) + 1)): 2^32 / dn1 to 9 bits for dn1 >> 7 ==
 * i + 256 (the midpoint of its interval). */
static const uint16_t rt_recip_tab[256] = {
    65280, 64772, 64268, 63768, 63272, 62779, 62290, 61805, 61324, 60846, 60372, 59901, 59434, 58970, 58510, 58053,
    57600, 57149, 56702, 56259, 55818, 55381, 54947, 54516, 54088, 53663, 53241, 52822, 52406, 51993, 51582, 51175,
    50771, 50369, 49970, 49574, 49180, 48789, 48401, 48015, 47632, 47252, 46874, 46499, 46126, 45756, 45388, 45022,
    44659, 44298, 43940, 43584, 43230, 42879, 42530, 42183, 41838, 41496, 41155, 40817, 40481, 40147, 39815, 39486,
    39158, 38832, 38509, 38187, 37867, 37550, 37234, 36920, 36608, 36298, 35990, 35684, 35380, 35077, 34776, 34477,
    34180, 33885, 33591, 33299, 33009, 32720, 32433, 32148, 31864, 31582, 31302, 31024, 30746, 30471, 30197, 29925,
    29654, 29385, 29117, 28851, 28586, 28323, 28061, 27800, 27541, 27284, 27028, 26773, 26520, 26268, 26018, 25769,
    25521, 25274, 25029, 24785, 24543, 24302, 24062, 23823, 23586, 23350, 23115, 22881, 22649, 22418, 22188, 21959,
    21732, 21505, 21280, 21056, 20833, 20611, 20391, 20171, 19953, 19736, 19520, 19305, 19091, 18878, 18666, 18455,
    18245, 18037, 17829, 17622, 17417, 17212, 17009, 16806, 16605, 16404, 16204, 16006, 15808, 15611, 15416, 15221,
    15027, 14834, 14642, 14451, 14261, 14071, 13883, 13695, 13509, 13323, 13138, 12954, 12771, 12588, 12407, 12226,
    12047, 11868, 11689, 11512, 11336, 11160, 10985, 10811, 10638, 10465, 10293, 10122, 9952,  9783,  9614,  9446,
    9279,  9112,  8947,  8782,  8617,  8454,  8291,  8129,  7968,  7807,  7647,  7488,  7329,  7171,  7014,  6858,
    6702,  6547,  6392,  6238,  6085,  5932,  5781,  5629,  5479,  5329,  5179,  5031,  4883,  4735,  4588,  4442,
    4296,  4151,  4007,  3863,  3720,  3577,  3435,  3294,  3153,  3012,  2873,  2733,  2595,  2457,  2319,  2182,
    2046,  1910,  1775,  1640,  1506,  1372,  1239,  1106,  974,   843,   712,   581,   451,   322,   193,   64,
};

/*
 * floor((2^32 - 1) / v) for 2^15 <= v < 2^16, without a divide: the table's r0 ~ 2^32 / v (relative
 * error below 2^-9), one Newton step r0 + floor(r0 e / 2^32) with e = 2^32 - r0 v (|e| < 2^31, so
 * its 32-bit wrap is exact), which is floor((2^32 - 1) / v) or one less for every such v (checked
 * for all 2^15 of them by test_rt), and one exact compare: m v <= 2^32 - 1 < (m + 1) v.
 */
RT_INLINE uint32_t rt_recip16(uint32_t v)
{
    uint32_t r0 = 0x10000u + rt_recip_tab[(v >> 7) - 256u];
    int32_t e = (int32_t)(0u - r0 * v);
    uint64_t t = (uint64_t)((int64_t)(int32_t)r0 * e); /* two's complement: the high word is */
    uint32_t m = r0 + (uint32_t)(t >> 32);             /* floor(r0 e / 2^32) modulo 2^32 */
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

/* The entry points the frame calls often inline the common case (__udivdi3, __divdi3,
 * rt_divmod64); the rest share one copy, so the image keeps fewer of them in the cache. */
static __attribute__((noinline)) uint64_t rt_udiv_shared(uint64_t n, uint64_t d, uint64_t *rem)
{
    return rt_udiv_fast(n, d, rem);
}

uint64_t rt_udivmod64(uint64_t n, uint64_t d, uint64_t *rem) { return rt_udiv_shared(n, d, rem); }

int64_t rt_divmod64(int64_t n, int64_t d, int64_t *rem) { return rt_sdiv_fast(n, d, rem); }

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
