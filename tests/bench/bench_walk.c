/*
 * bench_walk.c - one walk-engine tick (rate limit, odometry, foot paths and leg IK for four
 * legs), the work the robot does every 125 Hz sensor frame.
 */
#include "bench/bench.h"
#include "motion/walk.h"

static walk_t walk;

static void *setup_walk(void)
{
    walk_params_t p;
    walk_default_params(&p);
    walk_init(&walk, &p);
    return &walk;
}

static void run_walk(uint32_t iters, void *ctx)
{
    walk_t *w = ctx;
    walk_in_t in = {{250, 30, 3000}, HAL_SENSOR_PERIOD_US};
    walk_out_t out;
    for (uint32_t i = 0; i < iters; i++) {
        bench_clobber(w);
        walk_update(w, &in, &out);
        bench_sink_i32(out.leg_joint_bam[0] ^ out.leg_joint_bam[11]);
    }
}

static void run_ik(uint32_t iters, void *ctx)
{
    (void)ctx;
    kin_leg_params_t p;
    kin_default_leg(&p, false);
    kin_vec_t t = {20000, 8000, -90000};
    kin_joints_t j;
    for (uint32_t i = 0; i < iters; i++) {
        bench_clobber(&t);
        bench_sink_u32(kin_ik(&p, &t, &j, NULL));
        bench_sink_i32(j.j_bam[0]);
    }
}

const bench_case_t bench_cases[] = {
    {"walk_step", "tick", run_walk, .setup = setup_walk, .per = 4, .per_unit = "leg", .rate_hz = 125},
    {"kin_ik", "leg", run_ik},
};
const size_t bench_case_count = sizeof bench_cases / sizeof bench_cases[0];
