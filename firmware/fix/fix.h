/*
 * fix.h - the fixed-point core: Q16.16 arithmetic, rounding, saturation, safe shifts,
 * binary angles, roots and exponential decay. Includes fix_trig.h, fix_mat.h, fix_rng.h,
 * so `#include "fix/fix.h"` gives the whole library.
 *
 * Conventions (every function below follows them unless it says otherwise):
 * - q16_t is Q16.16 in an int32_t: value = raw / 65536, range [-32768, 32768).
 * - Rounding is to nearest, ties AWAY FROM ZERO, so f(-x) == -f(x): mirrored field
 *   situations give mirrored results. Error bounds are in units of the last place (LSB)
 *   of the result: "<= 0.5 LSB" means correctly rounded.
 * - Saturation: results that do not fit clamp to INT32_MIN / INT32_MAX (FIX_MIN / FIX_MAX);
 *   nothing wraps, nothing is undefined. Signed shifts go through fix_asr* / fix_shl_sat32 /
 *   fix_round_shift*, never through >> or << on a negative value (UBSan runs on the tests).
 * - Functions marked "64-bit" use int64_t intermediates; on the 32-bit MIPS target a 32x32->64
 *   multiply is one instruction, a 64-bit divide is a libgcc call (~100 cycles), so the
 *   hot paths (mul, shifts, sin/cos, isqrt32, hypot of small values, atan2 of values below
 *   65536) avoid 64-bit division.
 */
#ifndef CMPACK_FIX_H
#define CMPACK_FIX_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

typedef int32_t q16_t; /* Q16.16 */
typedef int32_t bam_t; /* binary angle: 65536 = one turn; any int32 is accepted, modulo 65536 */

#define FIX_SHIFT 16
#define FIX_ONE ((q16_t)65536)
#define FIX_HALF ((q16_t)32768)
#define FIX_MAX ((q16_t)INT32_MAX)
#define FIX_MIN ((q16_t)INT32_MIN)

#define FIX_BAM_TURN ((bam_t)65536)
#define FIX_BAM_HALF ((bam_t)32768)
#define FIX_BAM_QUARTER ((bam_t)16384)

/* ---------------------------------------------------------------- saturation, min/max */

/* Clamp a 64-bit value into int32. Exact. */
static inline int32_t fix_sat32(int64_t v)
{
    return v > INT32_MAX ? INT32_MAX : (v < INT32_MIN ? INT32_MIN : (int32_t)v);
}

static inline int32_t fix_min(int32_t a, int32_t b) { return a < b ? a : b; }
static inline int32_t fix_max(int32_t a, int32_t b) { return a > b ? a : b; }

/* min(max(v, lo), hi); requires lo <= hi (if not, returns hi). Exact. */
static inline int32_t fix_clamp(int32_t v, int32_t lo, int32_t hi) { return fix_min(fix_max(v, lo), hi); }

/* |v|, with |INT32_MIN| saturating to INT32_MAX. Exact. */
static inline int32_t fix_abs_sat(int32_t v) { return v >= 0 ? v : (v == INT32_MIN ? INT32_MAX : -v); }

/* a + b and a - b, saturating. Exact (for any int32 or q16 values). */
static inline int32_t fix_add_sat(int32_t a, int32_t b) { return fix_sat32((int64_t)a + b); }
static inline int32_t fix_sub_sat(int32_t a, int32_t b) { return fix_sat32((int64_t)a - b); }

/* ---------------------------------------------------------------- shifts */

/*
 * Arithmetic shift right, floor semantics (floor(v / 2^s)), for any v. s >= 31 (32) gives
 * 0 or -1. Written with ~ so no negative value is ever shifted; gcc emits a single sra.
 */
static inline int32_t fix_asr32(int32_t v, unsigned s)
{
    if (s > 31u) {
        s = 31u;
    }
    return v >= 0 ? (int32_t)((uint32_t)v >> s) : ~(int32_t)((uint32_t)~v >> s);
}

static inline int64_t fix_asr64(int64_t v, unsigned s)
{
    if (s > 63u) {
        s = 63u;
    }
    return v >= 0 ? (int64_t)((uint64_t)v >> s) : ~(int64_t)((uint64_t)~v >> s);
}

/* v * 2^s, saturating (any s; s >= 32 saturates every v != 0). Exact. */
static inline int32_t fix_shl_sat32(int32_t v, unsigned s)
{
    if (v == 0 || s == 0u) {
        return v;
    }
    if (s >= 31u) {
        return (s == 31u && v == -1) ? INT32_MIN : (v > 0 ? INT32_MAX : INT32_MIN);
    }
    int32_t lim = INT32_MAX >> s; /* largest v that fits; -(lim + 1) is the smallest */
    if (v > lim) {
        return INT32_MAX;
    }
    if (v < -lim - 1) {
        return INT32_MIN;
    }
    return v * (int32_t)(1u << s); /* in range, so no overflow */
}

/*
 * round(v / 2^s), ties away from zero, s in [0, 31] (32-bit) / [0, 63] (64-bit); larger s
 * returns 0. Exact (correctly rounded), never overflows.
 */
static inline int32_t fix_round_shift32(int32_t v, unsigned s)
{
    if (s == 0u) {
        return v;
    }
    if (s > 31u) {
        return 0;
    }
    uint32_t m = v < 0 ? 0u - (uint32_t)v : (uint32_t)v; /* |v| <= 2^31 */
    uint32_t r = (m + (1u << (s - 1u))) >> s;            /* <= 2^30 + 1/2, fits */
    return v < 0 ? -(int32_t)r : (int32_t)r;
}

static inline int64_t fix_round_shift64(int64_t v, unsigned s)
{
    if (s == 0u) {
        return v;
    }
    if (s > 63u) {
        return 0;
    }
    uint64_t m = v < 0 ? 0u - (uint64_t)v : (uint64_t)v;
    uint64_t r = (m + ((uint64_t)1 << (s - 1u))) >> s;
    return v < 0 ? -(int64_t)r : (int64_t)r;
}

/* fix_bitlen8[i] = significant bits of i, i < 256 (fix.c). */
extern const uint8_t fix_bitlen8[256];

/* Number of significant bits of v (0 for 0, 32 for 2^31..): floor(log2 v) + 1. Exact. MIPS IV
 * has no count-leading-zeros instruction: two compares pick the byte, a table its length. */
static inline unsigned fix_bitlen32(uint32_t v)
{
    if (v >= 0x10000u) {
        return v >= 0x1000000u ? 24u + fix_bitlen8[v >> 24] : 16u + fix_bitlen8[v >> 16];
    }
    return v >= 0x100u ? 8u + fix_bitlen8[v >> 8] : fix_bitlen8[v];
}

static inline unsigned fix_bitlen64(uint64_t v)
{
    return v >> 32 != 0u ? 32u + fix_bitlen32((uint32_t)(v >> 32)) : fix_bitlen32((uint32_t)v);
}

/* ---------------------------------------------------------------- Q16 arithmetic */

/* n as Q16, saturating (|n| >= 32768 saturates). Exact. */
static inline q16_t fix_from_int(int32_t n) { return fix_shl_sat32(n, FIX_SHIFT); }

/* Q16 to the nearest integer, ties away from zero. Exact. */
static inline int32_t fix_to_int_round(q16_t x) { return fix_round_shift32(x, FIX_SHIFT); }

/* Q16 to integer, floor. Exact. */
static inline int32_t fix_to_int_floor(q16_t x) { return fix_asr32(x, FIX_SHIFT); }

/* a * b in Q16, 64-bit product, correctly rounded (<= 0.5 LSB), saturating. No division. */
static inline q16_t fix_mul(q16_t a, q16_t b) { return fix_sat32(fix_round_shift64((int64_t)a * b, FIX_SHIFT)); }

/*
 * a / b in Q16, correctly rounded (<= 0.5 LSB), saturating. b == 0: FIX_MAX if a > 0,
 * FIX_MIN if a < 0, 0 if a == 0. 64-bit divide.
 */
q16_t fix_div(q16_t a, q16_t b);

/* As fix_div, writes the same result to *out; returns false on b == 0 or saturation. */
bool fix_div_checked(q16_t a, q16_t b, q16_t *out);

/*
 * round(a * b / c) for plain int32 (any Q format: the caller keeps the scales), 64-bit
 * intermediate, correctly rounded, saturating. c == 0 saturates with the sign of a*b (0 if
 * a*b == 0). Use it for unit changes and ratios: fix_muldiv(x_mm, 65536, 1000) = x in m, Q16.
 */
int32_t fix_muldiv(int32_t a, int32_t b, int32_t c);

/*
 * Division by an invariant divisor: n / d for many n, one d, without a divide per n
 * (Granlund and Montgomery, "Division by invariant integers using multiplication", PLDI 1994,
 * section 4: l = ceil(log2 d), m = floor(2^32 (2^l - d) / d) + 1, t = mulhi(m, n),
 * q = (t + ((n - t) >> min(l, 1))) >> max(l - 1, 0)). Exact for every uint32 n and d >= 1.
 * fix_divisor_init does one 64-bit divide; false (and *dv untouched) when d == 0.
 */
typedef struct {
    uint32_t mul;
    uint8_t sh1, sh2;
} fix_divisor_t;

bool fix_divisor_init(fix_divisor_t *dv, uint32_t d);

static inline uint32_t fix_divide(const fix_divisor_t *dv, uint32_t n)
{
    uint32_t t = (uint32_t)(((uint64_t)dv->mul * n) >> 32);
    return (t + ((n - t) >> dv->sh1)) >> dv->sh2;
}

/* ---------------------------------------------------------------- binary angles */

/* a modulo one turn, in [-32768, 32767]. Exact. */
static inline bam_t fix_bam_wrap(bam_t a) { return (int32_t)(((uint32_t)a + 32768u) & 0xFFFFu) - 32768; }

/*
 * Degree / millidegree conversions, rounded to nearest (ties away from zero). The input is
 * reduced modulo 360 deg (360000 mdeg) exactly first, so any int32 works and the result
 * is wrapped: bam in [-32768, 32767], degrees in [-180, 180], mdeg in [-180000, 180000].
 * Error <= 0.5 LSB of the result (bam 0.5 = 0.0027 deg).
 */
bam_t fix_deg_to_bam(int32_t deg);
bam_t fix_mdeg_to_bam(int32_t millideg);
int32_t fix_bam_to_deg(bam_t a);
int32_t fix_bam_to_mdeg(bam_t a);

/* ---------------------------------------------------------------- roots */

/* floor(sqrt(v)), exact, 32-bit only (a 256-entry table, then <= 12 multiplies; no divide). */
uint32_t fix_isqrt32(uint32_t v);

/* floor(sqrt(v)), exact, for any uint64 (result <= 2^32 - 1): fix_isqrt32 of the top bits,
 * then <= 16 32x32->64 multiplies; no divide. */
uint32_t fix_isqrt64(uint64_t v);

/* sqrt(x) in Q16, correctly rounded (<= 0.5 LSB). x <= 0 returns 0. */
q16_t fix_sqrt(q16_t x);

/*
 * sqrt(x^2 + y^2) rounded to nearest (<= 0.5 LSB), for any int32 x, y, no overflow;
 * saturates to INT32_MAX (only possible when the true value exceeds 2^31 - 1).
 * Units are the caller's (mm in, mm out; Q16 in, Q16 out). |x|,|y| < 32768 takes a 32-bit path.
 */
int32_t fix_hypot(int32_t x, int32_t y);

/* ---------------------------------------------------------------- exponential decay */

/*
 * e^-x in Q16 for x in Q16, x <= 0 returns FIX_ONE. Table + quadratic, error <= 0.51 LSB
 * (i.e. the correctly rounded value or its neighbour in rare ties). Result is 0 for x > 11.8.
 */
q16_t fix_exp_neg_q16(q16_t x);

/* 0.5^t in Q16 for t in Q16 (fractional exponents fine), t <= 0 returns FIX_ONE.
 * Error <= 0.51 LSB. The colour-table decay: weight = fix_pow_half_q16(steps << 16). */
q16_t fix_pow_half_q16(q16_t t);

/* 0.1^(t_ms / 1000) in Q16 for an age in milliseconds, t_ms <= 0 returns FIX_ONE; correctly
 * rounded (<= 0.5 LSB; 0 beyond 5.18 s): the product of two Q30 tables, 0.1^(64 h / 1000) and
 * 0.1^(l / 1000), t_ms = 64 h + l. The local model's point weight: 0.1^age_seconds. */
q16_t fix_pow_tenth_q16(int32_t t_ms);

/* 0.1^(x_us / 10^6) in Q30 (0 beyond 5.18 s): the two tables of fix_pow_tenth_q16 for whole
 * ms and 1 - z + z^2 / 2 (z = ln 10 * sub-ms part) for the rest; within 3e-6 relative + 1.5
 * LSB (the tables' rounding, which dominates only for small values). */
uint32_t fix_pow_tenth_q30(uint32_t x_us);

#include "fix/fix_trig.h"
#include "fix/fix_mat.h"
#include "fix/fix_rng.h"

#endif /* CMPACK_FIX_H */
