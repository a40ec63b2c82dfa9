/*
 * bench_selftest.c - calibration cases for the counter itself (no firmware code): each has a
 * cache behaviour that can be worked out by hand, so the table's first rows are a sanity check.
 *
 *   empty      the bare loop: what one iteration of the harness costs (a few instructions)
 *   sum_33280  sum a 33280-byte buffer (one 208x160 Y plane) sequentially. 33280 B = 1040 lines
 *              > 16 KB L1D, < 256 KB L2: steady state, every line misses L1D (sequential over
 *              more than the cache with LRU) and hits L2: 1040 L1D misses, 0 L2 misses per frame,
 *              plus 1 L1D miss for bench_sink's line, which the sweep evicts: 1041.
 *   touch_512k one load per 32-byte line over 512 KB = 16384 lines > 256 KB L2: steady state
 *              16384 L1D misses and 16384 L2 misses per pass, +1 each for the sink: 16385.
 */
#include "bench/bench.h"

#define PLANE_BYTES 33280u
#define BIG_BYTES (512u * 1024u)

static uint8_t plane[PLANE_BYTES] __attribute__((aligned(32)));
static uint8_t big[BIG_BYTES] __attribute__((aligned(32)));

static void *setup_plane(void)
{
    bench_fill_u8(plane, sizeof plane, 12345u);
    return plane;
}

static void run_empty(uint32_t iters, void *ctx)
{
    (void)ctx;
    for (uint32_t i = 0; i < iters; i++) {
        bench_sink_u32(i);
    }
}

static void run_sum(uint32_t iters, void *ctx)
{
    const uint32_t *p = ctx;
    for (uint32_t i = 0; i < iters; i++) {
        uint32_t s = 0;
        bench_clobber(p);
        for (uint32_t k = 0; k < PLANE_BYTES / 4u; k++) {
            s += p[k];
        }
        bench_sink_u32(s);
    }
}

static void run_touch(uint32_t iters, void *ctx)
{
    (void)ctx;
    for (uint32_t i = 0; i < iters; i++) {
        uint32_t s = 0;
        bench_clobber(big);
        for (uint32_t k = 0; k < BIG_BYTES; k += 32u) {
            s += big[k];
        }
        bench_sink_u32(s);
    }
}

const bench_case_t bench_cases[] = {
    {"empty", "iter", run_empty},
    {"sum_33280", "frame", run_sum, .per = PLANE_BYTES, .setup = setup_plane, .per_unit = "byte", .rate_hz = 30},
    {"touch_512k", "pass", run_touch, .iters = 8},
};
const size_t bench_case_count = sizeof bench_cases / sizeof bench_cases[0];
