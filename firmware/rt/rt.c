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

/* (hi * 2^32 + lo) / d for d normalised (bit 31 set) and hi < d: two digits. */
RT_INLINE uint32_t rt_div_norm(uint32_t hi, uint32_t lo, uint32_t d, uint32_t *rem)
{
    uint32_t m = 0xffffffffu / (d >> 16);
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
    uint32_t q = q1 >> (31u - s);
    if (q != 0u) {
        q--;
    }
    uint64_t rr = n - (uint64_t)q * d; /* q <= the true quotient: no wrap */
    if (rr >= d) {
        q++;
        rr -= d;
    }
    *rem = rr;
    return q;
}

/* The common case inline, a divisor below 2^32 and a quotient that fits 32 bits (n_hi < d):
 * the hardware divide when n fits 32 bits too, else rt_div64by32. */
RT_INLINE uint64_t rt_udiv_fast(uint64_t n, uint64_t d, uint64_t *rem)
{
    uint32_t n_hi = (uint32_t)(n >> 32), n_lo = (uint32_t)n;
    uint32_t d_hi = (uint32_t)(d >> 32), d_lo = (uint32_t)d;
    if (d_hi == 0u && n_hi < d_lo) {
        uint32_t q, r;
        if (n_hi == 0u) {
            q = n_lo / d_lo;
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

uint64_t rt_udivmod64(uint64_t n, uint64_t d, uint64_t *rem) { return rt_udiv_fast(n, d, rem); }

int64_t rt_divmod64(int64_t n, int64_t d, int64_t *rem) { return rt_sdiv_fast(n, d, rem); }

uint64_t __udivdi3(uint64_t n, uint64_t d)
{
    uint64_t r;
    return rt_udiv_fast(n, d, &r);
}

uint64_t __umoddi3(uint64_t n, uint64_t d)
{
    uint64_t r;
    (void)rt_udiv_fast(n, d, &r);
    return r;
}

int64_t __divdi3(int64_t n, int64_t d)
{
    int64_t r;
    return rt_sdiv_fast(n, d, &r);
}

int64_t __moddi3(int64_t n, int64_t d)
{
    int64_t r;
    (void)rt_sdiv_fast(n, d, &r);
    return r;
}
