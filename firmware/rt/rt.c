/* rt.c - 64-bit division for the 32-bit robot ABI; see rt.h. No '/' or '%' on 64-bit values
 * appears here: gcc would turn it into a call to the very function being defined. */
#include "rt/rt.h"

/* Leading zeros of a non-zero 64-bit value by binary search (MIPS IV has no clz). */
static unsigned rt_clz64(uint64_t v)
{
    unsigned n = 0;
    if ((v >> 32) == 0) {
        n += 32;
        v <<= 32;
    }
    if ((v >> 48) == 0) {
        n += 16;
        v <<= 16;
    }
    if ((v >> 56) == 0) {
        n += 8;
        v <<= 8;
    }
    if ((v >> 60) == 0) {
        n += 4;
        v <<= 4;
    }
    if ((v >> 62) == 0) {
        n += 2;
        v <<= 2;
    }
    if ((v >> 63) == 0) {
        n += 1;
    }
    return n;
}

uint64_t rt_udivmod64(uint64_t n, uint64_t d, uint64_t *rem)
{
    if (d == 0) {
        *rem = n;
        return ~(uint64_t)0;
    }
    if (d > n) {
        *rem = n;
        return 0;
    }
    if ((n >> 32) == 0) {
        /* Both fit in 32 bits (d <= n): the hardware divide. */
        uint32_t q32 = (uint32_t)n / (uint32_t)d;
        *rem = (uint32_t)n - q32 * (uint32_t)d;
        return q32;
    }
    unsigned shift = rt_clz64(d) - rt_clz64(n);
    d <<= shift;
    uint64_t q = 0;
    for (unsigned i = 0; i <= shift; i++) {
        q <<= 1;
        if (n >= d) {
            n -= d;
            q |= 1;
        }
        d >>= 1;
    }
    *rem = n;
    return q;
}

int64_t rt_divmod64(int64_t n, int64_t d, int64_t *rem)
{
    /* Magnitudes as unsigned (well defined for INT64_MIN); C99 truncating semantics. */
    uint64_t un = n < 0 ? 0u - (uint64_t)n : (uint64_t)n;
    uint64_t ud = d < 0 ? 0u - (uint64_t)d : (uint64_t)d;
    uint64_t ur;
    uint64_t uq = rt_udivmod64(un, ud, &ur);
    uint64_t q = (n < 0) != (d < 0) ? 0u - uq : uq;
    uint64_t r = n < 0 ? 0u - ur : ur;
    *rem = (int64_t)r;
    return (int64_t)q;
}

uint64_t __udivdi3(uint64_t n, uint64_t d)
{
    uint64_t r;
    return rt_udivmod64(n, d, &r);
}

uint64_t __umoddi3(uint64_t n, uint64_t d)
{
    uint64_t r;
    (void)rt_udivmod64(n, d, &r);
    return r;
}

int64_t __divdi3(int64_t n, int64_t d)
{
    int64_t r;
    return rt_divmod64(n, d, &r);
}

int64_t __moddi3(int64_t n, int64_t d)
{
    int64_t r;
    (void)rt_divmod64(n, d, &r);
    return r;
}
