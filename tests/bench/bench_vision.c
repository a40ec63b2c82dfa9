/*
 * bench_vision.c - vision cycle counts on rendered game views (issue 3 targets: segmentation
 * <= 10 MIPS instructions per pixel; seg + runs + regions <= 0.6 x 22 = 13.2 per pixel; the
 * whole pipeline with percepts <= 6.4 ms / 4 = 1.6 ms = 922k estimated cycles per frame).
 *
 * Frames: bench_scene.h, the simulator's renderer with the game's camera parameters and seeded
 * noise, and the default colour table (data/tables/default.cmvt). Per view V (goal, ball,
 * robot, wall):
 *
 *   seg_V      seg_classify of one 208x160 frame
 *   segcmv_V   seg_classify + cmv_update (runs, union-find, regions)
 *   vision_V   vision_process: the above + camera pose + percepts
 *   vision_ball_notilt   vision_ball with the tilt correction (issue 28, vision/tilt.h) off: the
 *              difference is the correction's cost (the second camera pose and percepts)
 *   tilt_estimate_7      the tilt solve and learning for seven observations (the ball, two goals, four beacons)
 *
 * and the same over all four views in turn (seg_views, segcmv_views, vision_views: one
 * iteration = the four frames, so cycles / 4 is the per-frame average and the per-pixel
 * column is already the average). The four frames' planes (4 x 100 KB) do not fit the 256 KB
 * L2, so there each frame's YUV comes from memory as a freshly captured frame would, while a
 * single-view case keeps its planes in L2 from one iteration to the next.
 */
#include "bench/bench.h"

#include "bench/bench_scene.h"
#include "vision/vision.h"

#define BW HAL_CAM_WIDTH
#define BH HAL_CAM_HEIGHT
#define BN (BW * BH)

static vision_t vision;

typedef struct {
    vision_t *v;
    const hal_camera_frame_t *frame[BENCH_SCENE_VIEWS]; /* one view: frame[0] only */
    int count;
} bv_ctx_t;

static bv_ctx_t bv_ctx;

static void *setup_view(int view)
{
    bv_ctx.v = &vision;
    bv_ctx.frame[0] = bench_scene_setup(&vision, view);
    bv_ctx.count = 1;
    return &bv_ctx;
}

static void *setup_goal(void) { return setup_view(BENCH_SCENE_GOAL); }

static void *setup_ball(void) { return setup_view(BENCH_SCENE_BALL); }

static void *setup_robot(void) { return setup_view(BENCH_SCENE_ROBOT); }

static void *setup_wall(void) { return setup_view(BENCH_SCENE_WALL); }

/* The ball view with the tilt correction off (vision_ball less this: the correction's cost, issue 28). */
static void *setup_ball_notilt(void)
{
    void *c = setup_view(BENCH_SCENE_BALL);
    vision.tilt_enabled = false;
    return c;
}

static void *setup_all(void)
{
    bv_ctx.v = &vision;
    for (int k = 0; k < BENCH_SCENE_VIEWS; k++) {
        bv_ctx.frame[k] = bench_scene_setup(&vision, k);
    }
    bv_ctx.count = BENCH_SCENE_VIEWS;
    return &bv_ctx;
}

/* seg_classify of every frame and, with_cmv, cmv_update (runs, union-find, regions) on its class
 * image; the sink takes the last stage's result, so neither stage can be dropped. Always inlined
 * into run_seg and run_seg_cmv, which pass a constant: the test folds away and each measured loop
 * is the code it was as a function of its own (the same instructions, the same counts). */
static inline __attribute__((always_inline)) void run_seg_stages(uint32_t iters, const bv_ctx_t *c, bool with_cmv)
{
    vision_t *v = c->v;
    for (uint32_t i = 0; i < iters; i++) {
        for (int k = 0; k < c->count; k++) {
            const hal_camera_frame_t *f = c->frame[k];
            bench_clobber(f->y);
            seg_classify(&v->table, f->y, f->u, f->v, BW, BH, BW, v->classes);
            if (with_cmv) {
                cmv_update(&v->cmv, v->classes, BW, BH);
                bench_sink_u32((uint32_t)v->cmv.region_count);
            } else {
                bench_sink_u32(v->classes[(i * 4099u + (uint32_t)k) % BN]);
            }
        }
    }
}

static void run_seg(uint32_t iters, void *ctx) { run_seg_stages(iters, ctx, false); }

static void run_seg_cmv(uint32_t iters, void *ctx) { run_seg_stages(iters, ctx, true); }

/* tilt_estimate of seven observations (the ball, two goals and four beacons; tilt.h), its learning included. */
static tilt_t bt_tilt;
static tilt_obs_t bt_obs[TILT_OBS_MAX];

static void *setup_tilt(void)
{
    tilt_init(&bt_tilt, NULL);
    for (int i = 0; i < TILT_OBS_MAX; i++) {
        bt_obs[i].resid_q16 = 1000 * (i - 2) + 300;
        bt_obs[i].j_q16[0] = -60000 + 5000 * i;
        bt_obs[i].j_q16[1] = 20000 * (i - 2);
        bt_obs[i].var_q32 = 80000 + 10000 * i;
    }
    return &bt_tilt;
}

static void run_tilt(uint32_t iters, void *ctx)
{
    tilt_t *t = ctx;
    tilt_est_t e;
    for (uint32_t i = 0; i < iters; i++) {
        bench_clobber(bt_obs);
        tilt_estimate(t, bt_obs, TILT_OBS_MAX, &e);
        bench_sink_i32(e.pitch_bam);
    }
}

static void run_vision(uint32_t iters, void *ctx)
{
    const bv_ctx_t *c = ctx;
    vision_t *v = c->v;
    vision_out_t out;
    for (uint32_t i = 0; i < iters; i++) {
        for (int k = 0; k < c->count; k++) {
            bench_clobber(c->frame[k]->y);
            vision_process(v, c->frame[k], &out);
            bench_sink_i32(out.objects.percepts[OBJ_BALL].distance_mm);
            bench_sink_i32(out.objects.percepts[OBJ_GOAL_YELLOW].bearing_bam);
        }
    }
}

#define BV_VIEW_CASES(V)                                                                                          \
    {"seg_" #V, "frame", run_seg, .iters = 4, .per = BN, .setup = setup_##V, .per_unit = "pixel", .rate_hz = 30}, \
        {"segcmv_" #V,        "frame",      run_seg_cmv, .iters = 4, .per = BN, .setup = setup_##V,               \
         .per_unit = "pixel", .rate_hz = 30},                                                                     \
    {                                                                                                             \
        "vision_" #V, "frame", run_vision, .iters = 4, .per = BN, .setup = setup_##V, .per_unit = "pixel",        \
                                           .rate_hz = 30                                                          \
    }

const bench_case_t bench_cases[] = {
    BV_VIEW_CASES(goal),
    BV_VIEW_CASES(ball),
    BV_VIEW_CASES(robot),
    BV_VIEW_CASES(wall),
    {"vision_ball_notilt", "frame", run_vision, .iters = 4, .per = BN, .setup = setup_ball_notilt, .per_unit = "pixel",
     .rate_hz = 30},
    {"tilt_estimate_7", "call", run_tilt, .iters = 16, .per = 1, .setup = setup_tilt},
    {"seg_views", "4frames", run_seg, .iters = 2, .per = 4 * BN, .setup = setup_all, .per_unit = "pixel"},
    {"segcmv_views", "4frames", run_seg_cmv, .iters = 2, .per = 4 * BN, .setup = setup_all, .per_unit = "pixel"},
    {"vision_views", "4frames", run_vision, .iters = 2, .per = 4 * BN, .setup = setup_all, .per_unit = "pixel"},
};
const size_t bench_case_count = sizeof bench_cases / sizeof bench_cases[0];
