/*
 * fix_rng.h - seeded deterministic random numbers: xoshiro128** (Blackman and Vigna 2021,
 * "Scrambled linear pseudorandom number generators", ACM Trans. Math. Softw. 47(4), art. 36):
 * 128 bits of state in four 32-bit words, period 2^128 - 1, all of its arithmetic 32-bit
 * (shifts, xors, rotations, multiplies by 5 and 9), where PCG32 needed a 64-bit multiply that
 * the robot's o32 code builds from three 32-bit ones. Seeded by SplitMix64 (Steele, Lea and
 * Flood 2014, "Fast splittable pseudorandom number generators", OOPSLA), as the authors advise.
 * State lives in the caller's struct, so eight simulated robots never share a stream.
 * Checked against the authors' reference code (test_fix_rng.c).
 */
#ifndef CMPACK_FIX_RNG_H
#define CMPACK_FIX_RNG_H

#include "fix/fix.h"

typedef struct {
    uint32_t s[4]; /* never all zero */
} fix_rng_t;

/* Seed with the default stream (0). Same seed -> same sequence. */
void fix_rng_seed(fix_rng_t *rng, uint64_t seed);

/* Independent streams per robot: the state is (a, b ^ m(a)) with a = m(seed + g) and
 * b = m(stream + 2 g), m SplitMix64's output mix and g its increment 0x9e3779b97f4a7c15; so
 * distinct (seed, stream) pairs give distinct states (m is a bijection), far apart in the
 * period. */
void fix_rng_seed_stream(fix_rng_t *rng, uint64_t seed, uint64_t stream);

/* The state as the reference code's s[0..3] (for tests against it). */
void fix_rng_set_state(fix_rng_t *rng, const uint32_t s[4]);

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
