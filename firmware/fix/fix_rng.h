/*
 * fix_rng.h - seeded deterministic random numbers: PCG32 (O'Neill 2014, "PCG XSH RR 64/32":
 * 64-bit LCG state, multiplier 6364136223846793005, xorshift-high + random rotation output).
 * State lives in the caller's struct, so eight simulated robots never share a stream.
 * Checked against the published pcg32 demo vector (initstate 42, initseq 54).
 */
#ifndef CMPACK_FIX_RNG_H
#define CMPACK_FIX_RNG_H

#include "fix/fix.h"

typedef struct {
    uint64_t state;
    uint64_t inc; /* stream selector, always odd */
} fix_rng_t;

/* Seed with the default stream (pcg's default increment). Same seed -> same sequence. */
void fix_rng_seed(fix_rng_t *rng, uint64_t seed);

/* pcg32_srandom_r(initstate = seed, initseq = stream): independent streams per robot. */
void fix_rng_seed_stream(fix_rng_t *rng, uint64_t seed, uint64_t stream);

/* Next 32 uniform bits. */
uint32_t fix_rng_u32(fix_rng_t *rng);

/* Uniform in [0, n), exactly unbiased (Lemire's multiply with rejection). n == 0 returns 0. */
uint32_t fix_rng_range(fix_rng_t *rng, uint32_t n);

/* Uniform in [0, 1) as Q16: the top 16 bits of one draw, each of 65536 values equally likely. */
q16_t fix_rng_q16_unit(fix_rng_t *rng);

/*
 * Standard normal in Q16: the inverse normal CDF of one 32-bit draw, by a table with 16
 * linear segments per octave of tail probability (513 entries, 2 KB). |z - Phi^-1(u)| <=
 * 2.5e-4 (16 LSB; measured 2.0e-4) at the represented u = (2k+1)/2^33; tails reach
 * |z| = 6.34. So the variance is within 0.05% of 1 and P(|z| > t), t = 1..4, within 0.1%
 * relative of the normal's (tested exactly, by bisection on the monotone transform).
 */
q16_t fix_rng_gauss_q16(fix_rng_t *rng);

/*
 * Standard normal in Q16 by the ziggurat (Marsaglia and Tsang 2000; fix_rng.c: 128 layers, one
 * draw and one multiply in 98.8 % of calls, wedges by rejection, the tail beyond 3.44 by the
 * inverse CDF of fix_rng_gauss_q16). Tested by its layers against the paper's recurrence and
 * by its sample quantiles against the normal's (test_fix_rng.c). Cheaper than
 * fix_rng_gauss_q16 on the robot (README, issue 22), but another stream of deviates: not yet
 * what localisation draws (twice measured, its games had more poses over 1 m off).
 */
q16_t fix_rng_gauss_zig_q16(fix_rng_t *rng);

/* The ziggurat's fast path, exposed for tests: true and *z when draw u falls inside its layer's
 * inner rectangle (layer u & 127, sign bit 7, position u >> 8 of 2^24), false otherwise. */
bool fix_gauss_zig_fast(uint32_t u, q16_t *z);

/* The transform behind fix_rng_gauss_q16 and the ziggurat's tail, exposed for tests: top bit =
 * sign, low 31 bits k give tail mass (2k+1)/2^33, result = -sign * Phi^-1(tail mass). */
q16_t fix_gauss_icdf_u32(uint32_t u);

#endif /* CMPACK_FIX_RNG_H */
