/*
 * bench_state.c - state detection per sensor frame (125 Hz): one window update (newest in,
 * oldest out), the six features, both trees (the committed default tables) and the votes.
 * Input: a fixed 125-frame accelerometer-like sequence (xorshift), cycled; the window is full
 * after setup, so every iteration does the steady-state work.
 */
#include "bench/bench.h"
#include "state/st.h"

#define BENCH_FRAMES 125u

static st_t st;
static hal_sensor_frame_t frames[BENCH_FRAMES];
static uint32_t next_frame;

static void *setup(void)
{
    uint32_t s = 2024u;
    for (uint32_t i = 0; i < BENCH_FRAMES; i++) {
        frames[i].accel_mm_s2[0] = bench_rand_range(&s, -4000, 2000);
        frames[i].accel_mm_s2[1] = bench_rand_range(&s, -4000, 4000);
        frames[i].accel_mm_s2[2] = bench_rand_range(&s, 5000, 15000);
    }
    st_params_t p;
    st_params_default(&p);
    st_init(&st, &p);
    st_out_t out;
    for (uint32_t i = 0; i < BENCH_FRAMES; i++) {
        st_update(&st, &frames[i], &out);
    }
    return &st;
}

static void run_frame(uint32_t iters, void *ctx)
{
    st_t *s = ctx;
    st_out_t out;
    for (uint32_t i = 0; i < iters; i++) {
        bench_clobber(frames);
        st_update(s, &frames[next_frame], &out);
        next_frame = next_frame + 1u == BENCH_FRAMES ? 0u : next_frame + 1u;
        bench_sink_u32((uint32_t)out.surface ^ ((uint32_t)out.game << 8) ^ (uint32_t)out.feat.f[3]);
    }
}

static void run_push(uint32_t iters, void *ctx)
{
    st_t *s = ctx;
    for (uint32_t i = 0; i < iters; i++) {
        bench_clobber(frames);
        st_window_push(&s->win, frames[next_frame].accel_mm_s2);
        next_frame = next_frame + 1u == BENCH_FRAMES ? 0u : next_frame + 1u;
        bench_sink_i32(s->win.sums.s[0]);
    }
}

static void run_features(uint32_t iters, void *ctx)
{
    st_t *s = ctx;
    st_features_t f;
    for (uint32_t i = 0; i < iters; i++) {
        bench_clobber(&s->win);
        st_features_from_sums(&s->win.sums, ST_WINDOW, &f);
        bench_sink_i32(f.f[0] ^ f.f[5]);
    }
}

const bench_case_t bench_cases[] = {
    {"st_frame", "frame", run_frame, .setup = setup, .rate_hz = 125},
    {"st_push", "call", run_push, .setup = setup, .rate_hz = 125},
    {"st_features", "call", run_features, .setup = setup, .rate_hz = 125},
};
const size_t bench_case_count = sizeof bench_cases / sizeof bench_cases[0];
