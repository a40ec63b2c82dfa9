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
 * The frame is bench_vision.c's procedural one (same scene, noise and table), camera tilted
 * 15 deg down at 110 mm.
 */
#include "bench/bench.h"

#include <string.h>

#include "vision/radial.h"
#include "vision/vision.h"

#define BW HAL_CAM_WIDTH
#define BH HAL_CAM_HEIGHT
#define BN (BW * BH)

static uint8_t plane_y[BN] __attribute__((aligned(32)));
static uint8_t plane_u[BN] __attribute__((aligned(32)));
static uint8_t plane_v[BN] __attribute__((aligned(32)));
static uint8_t scene[BN];
static uint8_t file[SEG_FILE_BYTES(SEG_CLASS_COUNT)];
static vision_t vision;
static rad_t rad;
static rad_out_t rad_out;
static hal_camera_frame_t frame;

/* YUV prototypes per class (unknown = a grey-brown background). */
static const uint8_t proto[SEG_CLASS_COUNT][3] = {
    { 90, 120, 135 }, { 100, 105, 110 }, { 220, 128, 128 }, { 150, 80, 200 }, { 150, 180, 80 },
    { 190, 40, 150 }, { 170, 150, 190 }, { 90, 110, 190 }, { 60, 190, 115 },
};

static void fill_rect(int x0, int y0, int x1, int y1, uint8_t c)
{
    for (int r = y0 < 0 ? 0 : y0; r < y1 && r < BH; r++) {
        for (int x = x0 < 0 ? 0 : x0; x < x1 && x < BW; x++) {
            scene[r * BW + x] = c;
        }
    }
}

static void draw_scene(void)
{
    memset(scene, SEG_UNKNOWN, sizeof scene);
    fill_rect(0, 40, BW, BH, SEG_FLOOR);       /* carpet below a horizon at row 40 */
    fill_rect(0, 34, BW, 40, SEG_WHITE);       /* the wall */
    fill_rect(0, 95, BW, 98, SEG_WHITE);       /* a line across */
    for (int r = 60; r < BH; r++) {            /* a slanted line */
        int x = 20 + (r - 60) / 2;
        fill_rect(x, r, x + 3, r + 1, SEG_WHITE);
    }
    for (int r = 0; r < BH; r++) {             /* the ball, radius 11 at (120, 120) */
        for (int x = 0; x < BW; x++) {
            int dx = x - 120, dy = r - 120;
            if (dx * dx + dy * dy <= 121) {
                scene[r * BW + x] = SEG_ORANGE;
            }
        }
    }
    fill_rect(140, 18, 200, 40, SEG_YELLOW);   /* goal */
    fill_rect(30, 10, 40, 20, SEG_PINK);       /* beacon: pink over cyan over white */
    fill_rect(30, 20, 40, 30, SEG_CYAN);
    fill_rect(30, 30, 40, 48, SEG_WHITE);
    fill_rect(60, 50, 95, 75, SEG_RED);        /* a robot: red patches on a dark body */
    fill_rect(62, 60, 93, 80, SEG_UNKNOWN);
    fill_rect(70, 52, 80, 58, SEG_RED);
}

static void *setup(void)
{
    draw_scene();
    uint32_t s = 2024u;
    for (int i = 0; i < BN; i++) {
        const uint8_t *p = proto[scene[i]];
        plane_y[i] = (uint8_t)bench_rand_range(&s, p[0] - 12, p[0] + 12);
        plane_u[i] = (uint8_t)bench_rand_range(&s, p[1] - 12, p[1] + 12);
        plane_v[i] = (uint8_t)bench_rand_range(&s, p[2] - 12, p[2] + 12);
    }
    memcpy(file, "CMVT\x01\x00\x04\x06\x06\x09", 10);
    uint8_t *cells = file + SEG_FILE_HEADER_BYTES + SEG_NAME_LEN * SEG_CLASS_COUNT;
    for (uint32_t i = 0; i < SEG_TABLE_CELLS; i++) {
        int y = (int)(i >> 12) * 16 + 8, u = (int)((i >> 6) & 63u) * 4 + 2, v = (int)(i & 63u) * 4 + 2;
        int best = 1 << 30;
        uint8_t c = SEG_UNKNOWN;
        for (int k = 1; k < SEG_CLASS_COUNT; k++) {
            int dy = (y - proto[k][0]) / 2, du = u - proto[k][1], dv = v - proto[k][2];
            int d = dy * dy + du * du + dv * dv;
            if (d < best) {
                best = d;
                c = (uint8_t)k;
            }
        }
        cells[i] = best < 24 * 24 ? c : SEG_UNKNOWN;
    }
    uint32_t crc = seg_crc32(0u, file, sizeof file - 4u);
    for (int k = 0; k < 4; k++) {
        file[sizeof file - 4u + (size_t)k] = (uint8_t)(crc >> (8 * k));
    }
    vision_init(&vision, NULL);
    vision_load_table(&vision, file, sizeof file);
    frame.y = plane_y;
    frame.u = plane_u;
    frame.v = plane_v;
    frame.width = BW;
    frame.height = BH;
    frame.stride = BW;
    frame.head.tilt_bam = -2731; /* -15 deg */
    frame.body_height_mm = 110;
    cam_pose_t pose = { frame.head, frame.body_height_mm, frame.body_pitch_bam };
    cam_update(&vision.cam, &pose);
    seg_classify(&vision.table, plane_y, plane_u, plane_v, BW, BH, BW, vision.classes);
    rad_init(&rad, NULL);
    return &vision;
}

static void run_rad(uint32_t iters, void *ctx)
{
    vision_t *v = ctx;
    rad_in_t in = { &v->cam, v->classes, BW, BH, NULL, NULL };
    for (uint32_t i = 0; i < iters; i++) {
        bench_clobber(v->classes);
        rad_update(&rad, &in, &rad_out);
        bench_sink_u32(rad_out.samples + rad_out.lines[i % rad_out.line_count].object_count);
    }
}

static void run_rad_lazy(uint32_t iters, void *ctx)
{
    vision_t *v = ctx;
    rad_in_t in = { &v->cam, NULL, BW, BH, &frame, &v->table };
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
    rad_in_t in = { &v->cam, v->classes, BW, BH, NULL, NULL };
    for (uint32_t i = 0; i < iters; i++) {
        bench_clobber(plane_y);
        seg_classify(&v->table, plane_y, plane_u, plane_v, BW, BH, BW, v->classes);
        rad_update(&rad, &in, &rad_out);
        bench_sink_u32(rad_out.samples);
    }
}

const bench_case_t bench_cases[] = {
    { "rad_frame", "frame", run_rad, .iters = 16, .setup = setup, .rate_hz = 30 },
    { "rad_lazy_frame", "frame", run_rad_lazy, .iters = 16, .setup = setup, .rate_hz = 30 },
    { "seg_frame", "frame", run_seg, .iters = 4, .per = BN, .setup = setup, .per_unit = "pixel",
      .rate_hz = 30 },
    { "seg_rad_frame", "frame", run_seg_rad, .iters = 4, .per = BN, .setup = setup,
      .per_unit = "pixel", .rate_hz = 30 },
};
const size_t bench_case_count = sizeof bench_cases / sizeof bench_cases[0];
