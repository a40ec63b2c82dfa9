/*
 * bench_radial.c - radial scan-line vision (team report 2.1: "Most of the run time is spent
 * classifying the image which does one table lookup per pixel. Other parts of the processing
 * contribute negligible additional time"): its cost beside segmentation.
 *
 *   rad_frame       rad_update on the frame's class image (what vision_process would call
 *                   after seg_classify): corners, ~15 lines, runs, IdentifyObjects, distances
 *   rad_lazy_frame  rad_update classifying only the scanned pixels from YUV (no class image)
 *   seg_frame       seg_classify of the same frame (as in bench_vision), for the ratio
 *   seg_rad_frame   seg_classify + rad_update: the radial pipeline with a full class image
 *
 * The frames are rendered by the simulator's renderer (tests/bench/bench_scene.h) with the
 * default colour table: the wall view for every case, plus the goal and robot views for
 * rad_frame.
 */
#include "bench/bench.h"


#include "bench/bench_scene.h"
#include "vision/radial.h"
#include "vision/vision.h"

#define BW HAL_CAM_WIDTH
#define BH HAL_CAM_HEIGHT
#define BN (BW * BH)

static vision_t vision;
static rad_t rad;
static rad_out_t rad_out;
static hal_camera_frame_t frame;
static const uint8_t *plane_y, *plane_u, *plane_v;

/* One rendered view (tests/bench/bench_scene.h), posed and classified: what vision_process
 * leaves behind for the radial stage. */
static void *setup_view(int view)
{
    frame = *bench_scene_setup(&vision, view);
    plane_y = frame.y;
    plane_u = frame.u;
    plane_v = frame.v;
    cam_pose_t pose = {frame.head, frame.body_height_mm, frame.body_pitch_bam};
    cam_update(&vision.cam, &pose);
    seg_classify(&vision.table, plane_y, plane_u, plane_v, BW, BH, BW, vision.classes);
    rad_init(&rad, NULL);
    return &vision;
}

static void *setup(void) { return setup_view(BENCH_SCENE_WALL); }
static void *setup_goal(void) { return setup_view(BENCH_SCENE_GOAL); }
static void *setup_robot(void) { return setup_view(BENCH_SCENE_ROBOT); }

static void run_rad(uint32_t iters, void *ctx)
{
    vision_t *v = ctx;
    rad_in_t in = {&v->cam, v->classes, BW, BH, NULL, NULL};
    for (uint32_t i = 0; i < iters; i++) {
        bench_clobber(v->classes);
        rad_update(&rad, &in, &rad_out);
        bench_sink_u32(rad_out.samples + rad_out.lines[i % rad_out.line_count].object_count);
    }
}

static void run_rad_lazy(uint32_t iters, void *ctx)
{
    vision_t *v = ctx;
    rad_in_t in = {&v->cam, NULL, BW, BH, &frame, &v->table};
    for (uint32_t i = 0; i < iters; i++) {
        bench_clobber(plane_y);
        rad_update(&rad, &in, &rad_out);
        bench_sink_u32(rad_out.samples + rad_out.lines[i % rad_out.line_count].object_count);
    }
}

static void run_seg(uint32_t iters, void *ctx)
{
    vision_t *v = ctx;
    for (uint32_t i = 0; i < iters; i++) {
        bench_clobber(plane_y);
        seg_classify(&v->table, plane_y, plane_u, plane_v, BW, BH, BW, v->classes);
        bench_sink_u32(v->classes[i % BN]);
    }
}

static void run_seg_rad(uint32_t iters, void *ctx)
{
    vision_t *v = ctx;
    rad_in_t in = {&v->cam, v->classes, BW, BH, NULL, NULL};
    for (uint32_t i = 0; i < iters; i++) {
        bench_clobber(plane_y);
        seg_classify(&v->table, plane_y, plane_u, plane_v, BW, BH, BW, v->classes);
        rad_update(&rad, &in, &rad_out);
        bench_sink_u32(rad_out.samples);
    }
}

const bench_case_t bench_cases[] = {
    {"rad_frame", "frame", run_rad, .iters = 16, .setup = setup, .rate_hz = 30},
    {"rad_frame_goal", "frame", run_rad, .iters = 16, .setup = setup_goal, .rate_hz = 30},
    {"rad_frame_robot", "frame", run_rad, .iters = 16, .setup = setup_robot, .rate_hz = 30},
    {"rad_lazy_frame", "frame", run_rad_lazy, .iters = 16, .setup = setup, .rate_hz = 30},
    {"seg_frame", "frame", run_seg, .iters = 4, .per = BN, .setup = setup, .per_unit = "pixel", .rate_hz = 30},
    {"seg_rad_frame", "frame", run_seg_rad, .iters = 4, .per = BN, .setup = setup, .per_unit = "pixel", .rate_hz = 30},
};
const size_t bench_case_count = sizeof bench_cases / sizeof bench_cases[0];
