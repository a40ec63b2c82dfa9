/*
 * bench.h - the benchmark interface measured by `make cycles` (tools/cycles/, see README.md here).
 *
 * A bench program is tests/bench/bench_<name>.c. It defines
 *
 *     const bench_case_t bench_cases[] = {
 *         { "seg_frame", "frame", run_seg, .per = 33280, .per_unit = "pixel", .rate_hz = 30,
 *           .setup = seg_setup },
 *         { "fix_mul", "call", run_fix_mul },
 *     };
 *     const size_t bench_case_count = sizeof bench_cases / sizeof bench_cases[0];
 *
 * and is linked with bench_main.c and the firmware library for the ERS-7 target, then run
 * under qemu-mipsel with the counting plugin. run(iters, ctx) must do `iters` iterations of
 * the same work (one "unit": a frame, a call, a point); the runner differences runs of
 * different iters, so everything outside the loop (setup, start-up, exit) cancels.
 * Do the same work in every iteration (no data that grows with iters), and feed results
 * to bench_sink_u32() so the compiler cannot drop the work.
 */
#ifndef CMPACK_BENCH_H
#define CMPACK_BENCH_H

#include <stddef.h>
#include <stdint.h>

/*
 * The trailing fields of bench_case_t are optional and default to zero, so the short form
 * { "name", "unit", fn } stays valid; -Wextra would flag it as missing initialisers.
 */
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

typedef void (*bench_fn)(uint32_t iters, void *ctx);

typedef struct {
    const char *name; /* case name, no spaces */
    const char *unit; /* what one iteration is: "frame", "call", "point" */
    bench_fn run;     /* does `iters` iterations */
    /* optional, zero = default */
    uint32_t iters;       /* iterations the runner measures; 0 = runner picks (about 4 M insns) */
    uint32_t per;         /* items per iteration (e.g. 33280 pixels per frame); 0 = none */
    void *(*setup)(void); /* called once before run(), outside the measurement; returns ctx */
    const char *per_unit; /* name of one item when per != 0 ("pixel") */
    uint32_t rate_hz;     /* how often the robot does one unit: 30 (camera), 125 (sensor) */
} bench_case_t;

extern const bench_case_t bench_cases[];
extern const size_t bench_case_count;

/* Result sink (defined in bench_main.c): keeps computed values alive. */
extern volatile uint32_t bench_sink;

static inline void bench_sink_u32(uint32_t v) { bench_sink ^= v; }

static inline void bench_sink_i32(int32_t v) { bench_sink ^= (uint32_t)v; }

/* Tell the compiler the memory behind p may be read and changed here (keeps loops honest). */
static inline void bench_clobber(const void *p) { __asm__ volatile("" : : "r"(p) : "memory"); }

/* Deterministic pseudo-random numbers for bench data (xorshift32; state must not be 0). */
static inline uint32_t bench_rand_u32(uint32_t *state)
{
    uint32_t x = *state;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    *state = x;
    return x;
}

/* Uniform-ish value in [lo, hi] (hi >= lo), from the same generator. */
static inline int32_t bench_rand_range(uint32_t *state, int32_t lo, int32_t hi)
{
    uint32_t span = (uint32_t)hi - (uint32_t)lo + 1u;
    uint32_t r = bench_rand_u32(state);
    return (int32_t)((uint32_t)lo + (span != 0u ? r % span : r));
}

static inline void bench_fill_u8(uint8_t *buf, size_t n, uint32_t seed)
{
    uint32_t s = seed != 0u ? seed : 0x9e3779b9u;
    for (size_t i = 0; i < n; i++) {
        buf[i] = (uint8_t)(bench_rand_u32(&s) >> 24);
    }
}

#endif /* CMPACK_BENCH_H */
