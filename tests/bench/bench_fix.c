/*
 * bench_fix.c - cycle benchmarks of the fixed-point library (one iteration = one call).
 * Inputs come from a fixed table of 64 pseudo-random values built once in setup, so every
 * iteration does the same kind of work and the runner's differencing cancels the setup.
 */
#include "bench/bench.h"
#include "fix/fix.h"

#define NIN 64u

typedef struct {
    int32_t a[NIN];  /* any int32, magnitudes spread over all bit lengths */
    int32_t mm[NIN]; /* field-scale values, -3000..3000 mm */
    uint32_t u[NIN];
    uint64_t w[NIN];
    fix_m2_t s[NIN];   /* SPD covariances, Q16 */
    fix_m2i_t si[NIN]; /* SPD covariances, mm^2 */
} bench_in_t;

static bench_in_t bench_in;

static void *setup(void)
{
    uint32_t st = 0x2545F491u;
    for (uint32_t i = 0; i < NIN; i++) {
        uint32_t r = bench_rand_u32(&st);
        bench_in.a[i] = (int32_t)(r >> (r & 31u)) - (int32_t)(r >> 31) * 1000;
        bench_in.mm[i] = bench_rand_range(&st, -3000, 3000);
        bench_in.u[i] = bench_rand_u32(&st);
        bench_in.w[i] = ((uint64_t)bench_rand_u32(&st) << 32) | bench_rand_u32(&st);
        int32_t v0 = bench_rand_range(&st, 1 << 16, 1 << 22), v1 = bench_rand_range(&st, 1 << 16, 1 << 22);
        int32_t c = bench_rand_range(&st, -(1 << 15), 1 << 15);
        bench_in.s[i] = (fix_m2_t){{{v0, c}, {c, v1}}};
        int32_t m0 = bench_rand_range(&st, 100, 9000000), m1 = bench_rand_range(&st, 100, 9000000);
        int32_t mc = bench_rand_range(&st, -50, 50);
        bench_in.si[i] = (fix_m2i_t){{{m0, mc}, {mc, m1}}};
    }
    return &bench_in;
}

static void run_sin(uint32_t iters, void *ctx)
{
    const bench_in_t *in = ctx;
    uint32_t acc = 0;
    for (uint32_t i = 0; i < iters; i++) {
        acc += (uint32_t)fix_sin(in->a[i % NIN]);
    }
    bench_sink_u32(acc);
}

static void run_sin_q30(uint32_t iters, void *ctx)
{
    const bench_in_t *in = ctx;
    uint32_t acc = 0;
    for (uint32_t i = 0; i < iters; i++) {
        acc += (uint32_t)fix_sin_q30(in->a[i % NIN]);
    }
    bench_sink_u32(acc);
}

static void run_atan2_mm(uint32_t iters, void *ctx)
{
    const bench_in_t *in = ctx;
    uint32_t acc = 0;
    for (uint32_t i = 0; i < iters; i++) {
        acc += (uint32_t)fix_atan2(in->mm[i % NIN], in->mm[(i + 17u) % NIN]);
    }
    bench_sink_u32(acc);
}

static void run_atan2_wide(uint32_t iters, void *ctx)
{
    const bench_in_t *in = ctx;
    uint32_t acc = 0;
    for (uint32_t i = 0; i < iters; i++) {
        acc += (uint32_t)fix_atan2(in->a[i % NIN], in->a[(i + 17u) % NIN]);
    }
    bench_sink_u32(acc);
}

static void run_isqrt32(uint32_t iters, void *ctx)
{
    const bench_in_t *in = ctx;
    uint32_t acc = 0;
    for (uint32_t i = 0; i < iters; i++) {
        acc += fix_isqrt32(in->u[i % NIN]);
    }
    bench_sink_u32(acc);
}

static void run_isqrt64(uint32_t iters, void *ctx)
{
    const bench_in_t *in = ctx;
    uint32_t acc = 0;
    for (uint32_t i = 0; i < iters; i++) {
        acc += fix_isqrt64(in->w[i % NIN]);
    }
    bench_sink_u32(acc);
}

static void run_hypot_mm(uint32_t iters, void *ctx)
{
    const bench_in_t *in = ctx;
    uint32_t acc = 0;
    for (uint32_t i = 0; i < iters; i++) {
        acc += (uint32_t)fix_hypot(in->mm[i % NIN], in->mm[(i + 5u) % NIN]);
    }
    bench_sink_u32(acc);
}

static void run_hypot_wide(uint32_t iters, void *ctx)
{
    const bench_in_t *in = ctx;
    uint32_t acc = 0;
    for (uint32_t i = 0; i < iters; i++) {
        acc += (uint32_t)fix_hypot(in->a[i % NIN], in->a[(i + 5u) % NIN]);
    }
    bench_sink_u32(acc);
}

static void run_m2_inv(uint32_t iters, void *ctx)
{
    const bench_in_t *in = ctx;
    uint32_t acc = 0;
    for (uint32_t i = 0; i < iters; i++) {
        fix_m2_t inv;
        if (fix_m2_inv_sym(&in->s[i % NIN], &inv)) {
            acc += (uint32_t)inv.m[0][1];
        }
    }
    bench_sink_u32(acc);
}

static void run_mahalanobis(uint32_t iters, void *ctx)
{
    const bench_in_t *in = ctx;
    uint32_t acc = 0;
    for (uint32_t i = 0; i < iters; i++) {
        fix_v2i_t r = {{in->mm[i % NIN], in->mm[(i + 3u) % NIN]}};
        acc += (uint32_t)fix_m2i_mahalanobis_q16(&r, &in->si[i % NIN]);
    }
    bench_sink_u32(acc);
}

static void run_exp(uint32_t iters, void *ctx)
{
    const bench_in_t *in = ctx;
    uint32_t acc = 0;
    for (uint32_t i = 0; i < iters; i++) {
        acc += (uint32_t)fix_pow_tenth_q16(in->mm[i % NIN] + 3000);
    }
    bench_sink_u32(acc);
}

static void run_gauss(uint32_t iters, void *ctx)
{
    (void)ctx;
    fix_rng_t rng;
    fix_rng_seed(&rng, 1u);
    uint32_t acc = 0;
    for (uint32_t i = 0; i < iters; i++) {
        acc += (uint32_t)fix_rng_gauss_q16(&rng);
    }
    bench_sink_u32(acc);
}

/* The ziggurat, the same way (issue 22: measured against the inverse CDF above). */
static void run_gauss_zig(uint32_t iters, void *ctx)
{
    (void)ctx;
    fix_rng_t rng;
    fix_rng_seed(&rng, 1u);
    uint32_t acc = 0;
    for (uint32_t i = 0; i < iters; i++) {
        acc += (uint32_t)fix_rng_gauss_zig_q16(&rng);
    }
    bench_sink_u32(acc);
}

const bench_case_t bench_cases[] = {
    {"fix_sin", "call", run_sin, .setup = setup},
    {"fix_sin_q30", "call", run_sin_q30, .setup = setup},
    {"fix_atan2_mm", "call", run_atan2_mm, .setup = setup},
    {"fix_atan2_wide", "call", run_atan2_wide, .setup = setup},
    {"fix_isqrt32", "call", run_isqrt32, .setup = setup},
    {"fix_isqrt64", "call", run_isqrt64, .setup = setup},
    {"fix_hypot_mm", "call", run_hypot_mm, .setup = setup},
    {"fix_hypot_wide", "call", run_hypot_wide, .setup = setup},
    {"fix_m2_inv_sym", "call", run_m2_inv, .setup = setup},
    {"fix_m2i_mahalanobis", "call", run_mahalanobis, .setup = setup},
    {"fix_pow_tenth", "call", run_exp, .setup = setup},
    {"fix_rng_gauss", "call", run_gauss},
    {"fix_rng_gauss_zig", "call", run_gauss_zig},
};
const size_t bench_case_count = sizeof bench_cases / sizeof bench_cases[0];
