/*
 * rt.h - the compiler runtime the robot image needs, written for the R7000 (MIPS IV).
 *
 * On a 32-bit ABI gcc turns 64-bit division into calls to __udivdi3, __divdi3, __umoddi3 and
 * __moddi3. Debian's cross libgcc is built for MIPS32r2 with abicalls: it does not link into a
 * non-PIC MIPS IV image, and its code may use instructions the R7000 lacks. So the firmware
 * carries its own, and the image links no libgcc at all: a new runtime need fails the link
 * loudly instead of pulling in code for another CPU. The mipsel unit tests link these too
 * (libfirmware comes before libgcc), so every 64-bit division in every test runs through them.
 *
 * rt_udivmod64: a 32-bit hardware divide when both operands fit in 32 bits (none when n < d); a
 * 32-bit divisor (the common case: int64 / int32 in fixed point) by long division in base 2^32
 * whose low digit comes from short division in base 2^16 for a divisor below 2^16 (two hardware
 * divides) or else Knuth's algorithm D in base 2^16 with each digit's estimate from a reciprocal
 * of the divisor's top half (a table and a Newton step, no divide); a divisor of 2^32 or more by
 * Hacker's Delight's divDU (one such 64/32 division of n / 2 by the divisor's top 32 bits, then
 * one multiply-subtract; the quotient has at most 32 bits). The common case is inlined into
 * __udivdi3 and __divdi3; the other entry points share one out-of-line copy.
 * Division by zero returns an all-ones quotient and the dividend as remainder (C leaves it
 * undefined; the firmware never divides by zero on purpose, and this must not trap on the robot).
 */
#ifndef CMPACK_RT_H
#define CMPACK_RT_H

#include <stdint.h>

uint64_t rt_udivmod64(uint64_t n, uint64_t d, uint64_t *rem);
int64_t rt_divmod64(int64_t n, int64_t d, int64_t *rem);

/* The libgcc entry points (names fixed by the compiler). */
uint64_t __udivdi3(uint64_t n, uint64_t d);
uint64_t __umoddi3(uint64_t n, uint64_t d);
int64_t __divdi3(int64_t n, int64_t d);
int64_t __moddi3(int64_t n, int64_t d);

#endif /* CMPACK_RT_H */
