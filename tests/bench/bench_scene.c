/*
 * bench_scene.c - rendered benchmark frames (see bench_scene.h). Setup code: hosted C with
 * doubles, compiled with the mips hosted flags, never part of a measured loop.
 */
#include "bench/bench_scene.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "field/field.h"
#include "host_sim/camchain.h"
#include "host_sim/render.h"

/* The default colour table, embedded by the assembler (the path is relative to the repo root,
 * where make runs; cycles.mk makes the object depend on the file). */
__asm__(".section .rodata\n"
        ".balign 4\n"
        "bench_scene_cmvt:\n"
        ".incbin \"data/tables/default.cmvt\"\n"
        "bench_scene_cmvt_end:\n"
        ".previous\n");
extern const uint8_t bench_scene_cmvt[];
extern const uint8_t bench_scene_cmvt_end[];

#define BS_DEG (SIMCAM_PI / 180.0)

/* One view: the camera robot (scene robot 0), the ball, other robots, head joints. */
typedef struct {
    const char *name;
    double x_mm, y_mm, heading_deg;
    double tilt_deg, pan_deg, nod_deg;
    double ball_x_mm, ball_y_mm;
    int others; /* robots besides the camera's own */
    render_robot_t other[2];
} bs_view_t;

/* Body as the game runs it (sim.c defaults: body centre 160 mm up, pitch 0). Headings and
 * positions in the field frame of field.h (+x towards the yellow goal, +y left). */
#define BS_BODY_H_MM 160.0
#define BS_PITCH_DEG 0.0

static const bs_view_t bs_views[BENCH_SCENE_VIEWS] = {
    /* From (-300, 300), heading 15 deg, head 8 deg down: the yellow goal at about -22 deg,
     * 2.4 m, the pink-below-yellow beacon at (1350, 1500) at about +21 deg, the centre circle
     * and lines in front, the ball 1.5 m away. */
    [BENCH_SCENE_GOAL] = {"goal", -300, 300, 15, -8, 0, 0, 1200, 0, 0, {{0}}},
    /* A ball 450 mm in front of the body centre, head 30 deg down, the centre circle and
     * line beside it. */
    [BENCH_SCENE_BALL] = {"ball", -450, -150, 0, -30, 0, 0, 0, -140, 0, {{0}}},
    /* A blue opponent 850 mm ahead, turned so its side patch shows, the ball before it, a red
     * team mate ahead to the right (side on), the yellow goal behind them. */
    [BENCH_SCENE_ROBOT] =
        {"robot", 400, 0, 0, -12, 0, 0, 900, -180, 2, {{1250, 60, 2.0, 1, 1}, {1500, -550, 1.2, 0, 1}}},
    /* The +y side wall at about 40 deg incidence, head 15 deg down, a beacon near the right
     * edge. */
    [BENCH_SCENE_WALL] = {"wall", 700, 700, 50, -15, 0, 0, 900, 1000, 0, {{0}}},
};

/* Renderer state and outputs: static because they are large (render_t ~1 MB) and the bench
 * program is single-threaded setup code. */
static render_t bs_render;
static int bs_render_ready;
static render_image_t bs_image;
typedef struct {
    uint8_t y[RENDER_PIXELS] __attribute__((aligned(32)));
    uint8_t u[RENDER_PIXELS] __attribute__((aligned(32)));
    uint8_t v[RENDER_PIXELS] __attribute__((aligned(32)));
    uint8_t truth[RENDER_PIXELS];
    hal_camera_frame_t frame;
    int ready;
} bs_frame_t;
static bs_frame_t bs_frames[BENCH_SCENE_VIEWS];

_Static_assert(RENDER_W == HAL_CAM_WIDTH && RENDER_H == HAL_CAM_HEIGHT, "frame size");

static void bs_fail(const char *what)
{
    fprintf(stderr, "bench_scene: %s\n", what);
    abort();
}

const char *bench_scene_name(int view) { return view >= 0 && view < BENCH_SCENE_VIEWS ? bs_views[view].name : "?"; }

const uint8_t *bench_scene_table(size_t *len)
{
    *len = (size_t)(bench_scene_cmvt_end - bench_scene_cmvt);
    return bench_scene_cmvt;
}

const hal_camera_frame_t *bench_scene_frame(int view)
{
    if (view < 0 || view >= BENCH_SCENE_VIEWS) {
        return NULL;
    }
    bs_frame_t *f = &bs_frames[view];
    if (f->ready) {
        return &f->frame;
    }
    if (!bs_render_ready) {
        /* The game's camera parameters (sim.c sim_defaults): noise sigma 3 (Y) / 2 (UV) code
         * values, 8% illumination gradient, 30% vignetting. No motion blur: head at rest. */
        const render_params_t rp = {
            .y_noise = 3, .uv_noise = 2, .illum_gradient = 0.08, .vignette = 0.3, .exposure_s = 1.0 / 60};
        if (render_init(&bs_render, &field_2004, &rp) != 0) {
            bs_fail("render_init failed");
        }
        bs_render_ready = 1;
    }
    const bs_view_t *w = &bs_views[view];
    render_scene_t sc;
    memset(&sc, 0, sizeof sc);
    sc.ball_x_mm = w->ball_x_mm;
    sc.ball_y_mm = w->ball_y_mm;
    sc.robot_count = 1 + w->others;
    sc.robots[0] = (render_robot_t){w->x_mm, w->y_mm, w->heading_deg * BS_DEG, 0, 1};
    for (int i = 0; i < w->others; i++) {
        sc.robots[1 + i] = w->other[i];
    }
    const simcam_body_t body = {.x_mm = w->x_mm,
                                .y_mm = w->y_mm,
                                .heading_rad = w->heading_deg * BS_DEG,
                                .body_h_mm = BS_BODY_H_MM,
                                .pitch_rad = BS_PITCH_DEG * BS_DEG,
                                .tilt_rad = w->tilt_deg * BS_DEG,
                                .pan_rad = w->pan_deg * BS_DEG,
                                .nod_rad = w->nod_deg * BS_DEG};
    simcam_pose_t cp;
    simcam_chain(&body, RENDER_W, RENDER_H, &cp);
    const double rate[2] = {0.0, 0.0};
    /* Seed as sim.c forms it (seed * 1000003 + robot * 7919 + frame index), seed 1. */
    render_frame(&bs_render, &sc, 0, &cp, rate, 1000003u + (uint64_t)view, &bs_image);
    memcpy(f->y, bs_image.y, sizeof f->y);
    memcpy(f->u, bs_image.u, sizeof f->u);
    memcpy(f->v, bs_image.v, sizeof f->v);
    memcpy(f->truth, bs_image.cls, sizeof f->truth);
    render_hal_frame(&bs_image, &body, &f->frame);
    f->frame.y = f->y; /* the copies, aligned for the word loads */
    f->frame.u = f->u;
    f->frame.v = f->v;
    f->frame.frame_index = (uint32_t)view;
    f->ready = 1;
    return &f->frame;
}

const uint8_t *bench_scene_truth(int view) { return bench_scene_frame(view) != NULL ? bs_frames[view].truth : NULL; }

const hal_camera_frame_t *bench_scene_setup(vision_t *v, int view)
{
    size_t len;
    const uint8_t *t = bench_scene_table(&len);
    vision_init(v, NULL);
    if (vision_load_table(v, t, len) != SEG_OK) {
        bs_fail("data/tables/default.cmvt does not load");
    }
    const hal_camera_frame_t *f = bench_scene_frame(view);
    if (f == NULL) {
        bs_fail("bad view");
    }
    return f;
}
