/*
 * bench_klab.c - the kick lab's own work per camera frame (behavior/klab.h, khist.h): what the
 * procedures add to a frame in lab mode.
 *
 *   klab_angle_frame    klab_update in the angle procedure's t_delay, the ball seen: the
 *                       history push and head tracking of every frame
 *   khist_fit_25        the trajectory fit over a full 25-frame history (once per trial, at
 *                       t_delay: the procedure's most expensive frame adds this)
 *   klab_distance_frame klab_update walking to a seen ball (the distance procedure's FIND)
 */
#include "bench/bench.h"

#include <string.h>

#include "behavior/klab.h"

static klab_t lab;
static khist_t hist;
static bview_t view;

static void *setup_angle(void)
{
    klab_params_t p;
    klab_default_params(&p, KLAB_ANGLE, HAL_KICK_FORWARD);
    (void)klab_init(&lab, &p);
    lab.phase = KLAB_KICKED; /* a kick that never ends: t_delay forever */
    lab.kick_started = true;
    memset(&view, 0, sizeof view);
    view.ball.source = BVIEW_BALL_SEEN;
    view.ball.x_mm = 900;
    view.ball.y_mm = 120;
    view.ball.dist_mm = 908;
    view.ball.bearing_bam = 1380;
    view.kick.active = true;
    return &lab;
}

static void run_angle(uint32_t iters, void *ctx)
{
    (void)ctx;
    klab_out_t out;
    for (uint32_t i = 0; i < iters; i++) {
        view.t_us += 33333;
        view.ball.x_mm += 40;
        (void)klab_update(&lab, &view, &out);
        bench_sink_i32(out.head.pan_bam);
    }
}

static void *setup_fit(void)
{
    khist_params_t p;
    khist_default_params(&p);
    (void)khist_init(&hist, &p);
    for (int k = 0; k < KHIST_FRAMES; k++) {
        (void)khist_push(&hist, 1000000 + (int64_t)k * 33333, k % 7 != 3, 400 + 55 * k - k * k / 4, -12 * k);
    }
    return &hist;
}

static void run_fit(uint32_t iters, void *ctx)
{
    (void)ctx;
    for (uint32_t i = 0; i < iters; i++) {
        bench_clobber(&hist);
        const khist_fit_t f = khist_fit(&hist);
        bench_sink_i32(f.angle_bam);
    }
}

static void *setup_distance(void)
{
    klab_params_t p;
    klab_default_params(&p, KLAB_DISTANCE, HAL_KICK_HEAD_LEFT);
    p.find_timeout_us = 2000000000;
    (void)klab_init(&lab, &p);
    lab.phase = KLAB_FIND;
    memset(&view, 0, sizeof view);
    view.ball.source = BVIEW_BALL_SEEN;
    view.ball.x_mm = 1500;
    view.ball.y_mm = -300;
    view.ball.dist_mm = 1530;
    view.ball.bearing_bam = -2050;
    return &lab;
}

static void run_distance(uint32_t iters, void *ctx)
{
    (void)ctx;
    klab_out_t out;
    for (uint32_t i = 0; i < iters; i++) {
        view.t_us += 33333;
        (void)klab_update(&lab, &view, &out);
        bench_sink_i32(out.walk.vx_mm_s);
    }
}

const bench_case_t bench_cases[] = {
    {"klab_angle_frame", "frame", run_angle, .setup = setup_angle, .rate_hz = 30},
    {"khist_fit_25", "call", run_fit, .setup = setup_fit},
    {"klab_distance_frame", "frame", run_distance, .setup = setup_distance, .rate_hz = 30},
};
const size_t bench_case_count = sizeof bench_cases / sizeof bench_cases[0];
