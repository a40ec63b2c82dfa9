/*
 * test_obj.c - percepts (firmware/vision/obj.c) from class images rendered here by ray
 * casting the double-precision camera (tests/ref/ref_camera.c) against a sphere (ball),
 * stacked cylinders (beacons) and a vertical rectangle (goal): distances and bearings are
 * checked against the scene's ground truth; implausible regions must be rejected.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "ref/ref_camera.h"
#include "vision/vision.h"

#define W 208
#define H 160
#define PI 3.14159265358979323846

static uint8_t img[W * H];
static cmv_t cmv;

typedef struct {
    int kind; /* 0 none, 1 ball, 2 beacon, 3 goal */
    double x, y;
    uint8_t top, bottom; /* beacon colours, goal colour in top */
} scene_obj_t;

static void pose_both(cam_t *cam, ref_cam_t *ref, int tilt_deg, int pan_deg, int nod_deg)
{
    cam_pose_t p = {{fix_deg_to_bam(tilt_deg), fix_deg_to_bam(pan_deg), fix_deg_to_bam(nod_deg)}, 110, 0};
    cam_init(cam, NULL);
    cam_update(cam, &p);
    ref_cam_pose(ref, tilt_deg * PI / 180.0, pan_deg * PI / 180.0, nod_deg * PI / 180.0, 110.0, 0.0);
}

static void render(const ref_cam_t *ref, const scene_obj_t *o, size_t n)
{
    double c[3];
    ref_cam_position(ref, c);
    for (int r = 0; r < H; r++) {
        for (int col = 0; col < W; col++) {
            double d[3];
            ref_cam_ray(ref, col, r, d);
            double best = 1e30;
            uint8_t cls = d[2] < 0.0 ? SEG_FLOOR : SEG_UNKNOWN;
            for (size_t k = 0; k < n; k++) {
                if (o[k].kind == 1) { /* sphere radius 42 at height 42 */
                    double m[3] = {c[0] - o[k].x, c[1] - o[k].y, c[2] - 42.0};
                    double a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                    double b = 2 * (m[0] * d[0] + m[1] * d[1] + m[2] * d[2]);
                    double q = m[0] * m[0] + m[1] * m[1] + m[2] * m[2] - 42.0 * 42.0;
                    double disc = b * b - 4 * a * q;
                    if (disc >= 0) {
                        double t = (-b - sqrt(disc)) / (2 * a);
                        if (t > 0 && t < best) {
                            best = t;
                            cls = SEG_ORANGE;
                        }
                    }
                } else if (o[k].kind == 2) { /* cylinder r = 50, white 0..200, bands 200..400 */
                    double mx = c[0] - o[k].x, my = c[1] - o[k].y;
                    double a = d[0] * d[0] + d[1] * d[1], b = 2 * (mx * d[0] + my * d[1]);
                    double q = mx * mx + my * my - 50.0 * 50.0, disc = b * b - 4 * a * q;
                    if (disc >= 0) {
                        double t = (-b - sqrt(disc)) / (2 * a), z = c[2] + t * d[2];
                        if (t > 0 && t < best && z >= 0 && z <= 400) {
                            best = t;
                            cls = z > 300 ? o[k].top : (z > 200 ? o[k].bottom : SEG_WHITE);
                        }
                    }
                } else if (o[k].kind == 3) { /* goal mouth: plane x = o.x, |y - o.y| < 300, z < 300 */
                    double t = (o[k].x - c[0]) / d[0];
                    double y = c[1] + t * d[1], z = c[2] + t * d[2];
                    if (t > 0 && t < best && fabs(y - o[k].y) < 300 && z >= 0 && z < 300) {
                        best = t;
                        cls = o[k].top;
                    }
                }
            }
            img[r * W + col] = cls;
        }
    }
}

static void run(const cam_t *cam, obj_out_t *out)
{
    cmv_params_t p;
    cmv_default_params(&p);
    cmv_init(&cmv, &p);
    cmv_update(&cmv, img, W, H);
    obj_t obj;
    obj_init(&obj, NULL);
    obj_update(&obj, &cmv, cam, out);
}

static double bam_deg(int32_t b) { return b * 360.0 / 65536.0; }

static void check_ball(double bx, double by, int tilt, int pan, obj_dist_src_t want_src, double tol_rel)
{
    cam_t cam;
    ref_cam_t ref;
    pose_both(&cam, &ref, tilt, pan, 0);
    scene_obj_t s = {1, bx, by, 0, 0};
    render(&ref, &s, 1);
    obj_out_t out;
    run(&cam, &out);
    const obj_percept_t *p = &out.percepts[OBJ_BALL];
    assert_true(p->visible);
    double dist = hypot(bx, by), bear = atan2(by, bx) * 180.0 / PI;
    print_message("ball at %.0f mm %.1f deg: seen %d mm %.2f deg (source %d, conf %.2f)\n", dist, bear, p->distance_mm,
                  bam_deg(p->bearing_bam), p->distance_source, p->confidence_q16 / 65536.0);
    assert_int_equal(p->distance_source, want_src);
    assert_true(fabs(p->distance_mm - dist) < tol_rel * dist + 5.0);
    assert_true(fabs(bam_deg(p->bearing_bam) - bear) < 1.5);
    assert_true(p->confidence_q16 > FIX_HALF);
    assert_false(out.percepts[OBJ_GOAL_CYAN].visible);
}

static void test_ball_near_from_ground_plane(void **state)
{
    (void)state;
    check_ball(400, 0, -28, 0, OBJ_DIST_GROUND, 0.03);
    check_ball(600, 200, -25, 18, OBJ_DIST_GROUND, 0.03);
    check_ball(1000, -300, -15, -17, OBJ_DIST_GROUND, 0.04);
}

static void test_ball_far_from_size(void **state)
{
    (void)state;
    check_ball(2500, 0, -5, 0, OBJ_DIST_SIZE, 0.12);
}

static void test_beacons(void **state)
{
    (void)state;
    cam_t cam;
    ref_cam_t ref;
    pose_both(&cam, &ref, 0, 20, 10);
    scene_obj_t s[2] = {{
                            2,
                            1400,
                            500,
                            SEG_PINK,
                            SEG_CYAN,
                        },
                        {2, 1500, 300, SEG_YELLOW, SEG_PINK}};
    render(&ref, s, 2);
    obj_out_t out;
    run(&cam, &out);
    const obj_percept_t *a = &out.percepts[OBJ_BEACON_PINK_CYAN];
    const obj_percept_t *b = &out.percepts[OBJ_BEACON_YELLOW_PINK];
    assert_true(a->visible);
    assert_true(b->visible);
    assert_false(out.percepts[OBJ_BEACON_CYAN_PINK].visible);
    assert_false(out.percepts[OBJ_BEACON_PINK_YELLOW].visible);
    /* the size method sees the cylinder's front surface: 50 mm nearer than its axis */
    double da = hypot(1400, 500), db = hypot(1500, 300);
    print_message("beacons %.0f / %.0f mm: seen %d / %d mm, %.1f / %.1f deg\n", da, db, a->distance_mm, b->distance_mm,
                  bam_deg(a->bearing_bam), bam_deg(b->bearing_bam));
    assert_true(fabs(a->distance_mm - da) < 0.08 * da);
    assert_true(fabs(b->distance_mm - db) < 0.08 * db);
    assert_true(fabs(bam_deg(a->bearing_bam) - atan2(500, 1400) * 180 / PI) < 2.0);
    assert_true(fabs(bam_deg(b->bearing_bam) - atan2(300, 1500) * 180 / PI) < 2.0);
}

/* The tilt observation (issue 28): the class image drawn by the reference camera with the body pitched
 * by `pitch_deg` (nose down) while the firmware's camera is told the nominal stance (no pitch). The ball's
 * or beacon's observation with a wide prior (tilt.h) gives back the pitch, and the camera posed again
 * with it puts the ball where it is; the nominal camera alone misreads its ground distance. */
static void check_tilt_recovered(const scene_obj_t *s, double pitch_deg, int tilt, int pan, double tol_deg)
{
    cam_t cam;
    ref_cam_t ref;
    pose_both(&cam, &ref, tilt, pan, 0);
    ref_cam_pose(&ref, tilt * PI / 180.0, pan * PI / 180.0, 0.0, 110.0, pitch_deg * PI / 180.0);
    render(&ref, s, 1);
    cmv_params_t cp;
    cmv_default_params(&cp);
    cmv_init(&cmv, &cp);
    cmv_update(&cmv, img, W, H);
    obj_t obj;
    obj_init(&obj, NULL);
    obj.tilt_sd_q16 = 4575; /* 4 deg: the checks allow for it */
    obj_out_t out;
    obj_update(&obj, &cmv, &cam, &out);
    assert_int_equal(out.tilt_obs_n, 1);
    tilt_t t;
    tilt_init(&t, NULL);
    t.var_q32 = (int64_t)4575 * 4575;
    tilt_est_t e;
    assert_int_equal(tilt_estimate(&t, out.tilt_obs, out.tilt_obs_n, &e), TILT_OK);
    print_message("true pitch %.2f deg: estimated %.2f deg, roll %.2f deg (residual %.2f deg)\n", pitch_deg,
                  bam_deg(e.pitch_bam), bam_deg(e.roll_bam), out.tilt_obs[0].resid_q16 / 65536.0 * 180.0 / PI);
    assert_true(fabs(bam_deg(e.pitch_bam) - pitch_deg) < tol_deg);
    if (s->kind == 1) {
        const double dist = hypot(s->x, s->y);
        const int32_t nominal_mm = out.percepts[OBJ_BALL].distance_mm;
        cam_pose_t p = {{fix_deg_to_bam(tilt), fix_deg_to_bam(pan), 0}, 110, e.pitch_bam};
        cam_update_rolled(&cam, &p, e.roll_bam);
        obj_update(&obj, &cmv, &cam, &out);
        assert_true(out.percepts[OBJ_BALL].visible);
        print_message("ball at %.0f mm: nominal camera %d mm, corrected %d mm\n", dist, nominal_mm,
                      out.percepts[OBJ_BALL].distance_mm);
        assert_true(fabs(nominal_mm - dist) > 0.1 * dist);
        assert_true(fabs(out.percepts[OBJ_BALL].distance_mm - dist) < 0.03 * dist);
    }
}

static void test_tilt_from_ball_and_beacon(void **state)
{
    (void)state;
    const scene_obj_t ball = {1, 800, 0, 0, 0};
    check_tilt_recovered(&ball, 3.0, -18, 0, 0.4);
    check_tilt_recovered(&ball, -2.5, -18, 0, 0.4);
    const scene_obj_t side = {1, 700, 250, 0, 0};
    check_tilt_recovered(&side, 2.0, -20, 20, 0.5);
    const scene_obj_t beacon = {2, 2000, 300, SEG_PINK, SEG_YELLOW};
    check_tilt_recovered(&beacon, 2.0, 0, 8, 0.3);
    /* a goal's edge: 300 mm tall here where the firmware assumes 305 (obj.h), 1.7 % of its distance,
     * a 0.1 deg bias at 2.5 m */
    const scene_obj_t goal = {3, 2500, 100, SEG_YELLOW, 0};
    check_tilt_recovered(&goal, 2.0, 0, 0, 0.3);
    check_tilt_recovered(&goal, -1.5, 0, 6, 0.3);
}

/* No goal observation where a robot's uniform touches the goal's box (its feet may be hidden), nor
 * where the goal is cut by the image's top border; the goal percept itself stays. */
static void test_goal_tilt_needs_clear_view(void **state)
{
    (void)state;
    cam_t cam;
    ref_cam_t ref;
    pose_both(&cam, &ref, 0, 0, 0);
    const scene_obj_t goal = {3, 2500, 100, SEG_YELLOW, 0};
    obj_t obj;
    obj_init(&obj, NULL);
    obj.tilt_sd_q16 = 4575;
    obj_out_t out;
    for (int c = 0; c < 3; c++) {
        render(&ref, &goal, 1);
        int y_max = -1, x_mid = -1;
        for (int i = 0; i < W * H; i++) {
            if (img[i] == SEG_YELLOW) {
                y_max = i / W;
                x_mid = i % W;
            }
        }
        assert_true(y_max > 0 && y_max + 3 < H);
        assert_true(img[W / 2] != SEG_YELLOW);
        if (c == 1) { /* a red patch just below the foot */
            for (int x = x_mid - 3; x <= x_mid + 3; x++) {
                img[(y_max + 2) * W + x] = SEG_RED;
            }
        } else if (c == 2) { /* looking down: the image's top border cuts the goal */
            pose_both(&cam, &ref, -25, 0, 0);
            render(&ref, &goal, 1);
            assert_true(img[W / 2] == SEG_YELLOW);
        }
        cmv_params_t cp;
        cmv_default_params(&cp);
        cmv_init(&cmv, &cp);
        cmv_update(&cmv, img, W, H);
        obj_update(&obj, &cmv, &cam, &out);
        assert_true(out.percepts[OBJ_GOAL_YELLOW].visible);
        print_message("case %d: %u tilt observations\n", c, out.tilt_obs_n);
        assert_int_equal(out.tilt_obs_n, c == 0 ? 1 : 0);
    }
}

static void test_goal(void **state)
{
    (void)state;
    cam_t cam;
    ref_cam_t ref;
    pose_both(&cam, &ref, -5, 10, 0);
    scene_obj_t s = {3, 2000, 250, SEG_YELLOW, 0};
    render(&ref, &s, 1);
    obj_out_t out;
    run(&cam, &out);
    const obj_percept_t *g = &out.percepts[OBJ_GOAL_YELLOW];
    assert_true(g->visible);
    assert_int_equal(g->distance_source, OBJ_DIST_GROUND);
    /* the ray through the bottom centre meets the goal's foot line x = 2000 */
    print_message("goal: seen x %d y %d mm\n", g->x_mm, g->y_mm);
    assert_true(fabs(g->x_mm - 2000.0) < 0.05 * 2000.0);
    assert_false(out.percepts[OBJ_GOAL_CYAN].visible);
}

static void test_implausible_regions_rejected(void **state)
{
    (void)state;
    cam_t cam;
    ref_cam_t ref;
    pose_both(&cam, &ref, 0, 0, 0);
    /* an orange blob above the horizon (level head: rows < 79.5 look up) */
    memset(img, SEG_FLOOR, sizeof img);
    for (int r = 10; r < 20; r++) {
        for (int c = 100; c < 110; c++) {
            img[r * W + c] = SEG_ORANGE;
        }
    }
    obj_out_t out;
    run(&cam, &out);
    assert_false(out.percepts[OBJ_BALL].visible);
    assert_true(out.rejected >= 1u);
    /* an orange disk far too large for where it touches the ground (3x the expected radius) */
    pose_both(&cam, &ref, -20, 0, 0);
    scene_obj_t s = {1, 900, 0, 0, 0};
    render(&ref, &s, 1);
    run(&cam, &out);
    assert_true(out.percepts[OBJ_BALL].visible); /* the rendered ball itself is plausible */
    uint16_t bh = (uint16_t)(out.percepts[OBJ_BALL].y_max - out.percepts[OBJ_BALL].y_min + 1);
    memset(img, SEG_FLOOR, sizeof img);
    int cr = out.percepts[OBJ_BALL].cen_y_q16 >> 16, cc = out.percepts[OBJ_BALL].cen_x_q16 >> 16;
    int rad = 3 * bh / 2;
    for (int r = 0; r < H; r++) {
        for (int c = 0; c < W; c++) {
            if ((r - cr) * (r - cr) + (c - cc) * (c - cc) <= rad * rad) {
                img[r * W + c] = SEG_ORANGE;
            }
        }
    }
    run(&cam, &out);
    assert_false(out.percepts[OBJ_BALL].visible);
    assert_true(out.rejected >= 1u);
    /* a lone pink region is no beacon */
    memset(img, SEG_FLOOR, sizeof img);
    for (int r = 30; r < 50; r++) {
        for (int c = 30; c < 40; c++) {
            img[r * W + c] = SEG_PINK;
        }
    }
    run(&cam, &out);
    for (int t = OBJ_BEACON_PINK_CYAN; t < OBJ_COUNT; t++) {
        assert_false(out.percepts[t].visible);
    }
}

static void test_vision_pipeline_end_to_end(void **state)
{
    (void)state;
    static vision_t vision;
    vision_init(&vision, NULL);
    static uint8_t y[W * H], u[W * H], v[W * H];
    hal_camera_frame_t f = {y, u, v, W, H, W, 7, 0, {0, 0, 0}, 110, 0};
    vision_out_t out;
    assert_int_equal(vision_process(&vision, &f, &out), VISION_ERR_TABLE);
    /* a table: U > 160 is orange, everything else floor (built by the format in seg.h) */
    static uint8_t file[SEG_FILE_BYTES(SEG_CLASS_COUNT)];
    memset(file, 0, sizeof file);
    memcpy(file, "CMVT\x01\x00\x04\x06\x06\x09", 10);
    uint8_t *cells = file + 12 + 16 * SEG_CLASS_COUNT;
    for (uint32_t i = 0; i < 65536u; i++) {
        cells[i] = ((i >> 6) & 63u) >= 40u ? SEG_ORANGE : SEG_FLOOR;
    }
    uint32_t crc = seg_crc32(0, file, sizeof file - 4u);
    for (int k = 0; k < 4; k++) {
        file[sizeof file - 4u + (size_t)k] = (uint8_t)(crc >> (8 * k));
    }
    assert_int_equal(vision_load_table(&vision, file, sizeof file), SEG_OK);
    cam_t cam;
    ref_cam_t ref;
    pose_both(&cam, &ref, -30, 0, 0);
    f.head = (hal_head_t){fix_deg_to_bam(-30), 0, 0};
    scene_obj_t s = {1, 500, 0, 0, 0};
    render(&ref, &s, 1);
    for (int i = 0; i < W * H; i++) {
        y[i] = 120;
        u[i] = img[i] == SEG_ORANGE ? 200 : 100;
        v[i] = 128;
    }
    assert_int_equal(vision_process(&vision, &f, &out), VISION_OK);
    assert_true(out.objects.percepts[OBJ_BALL].visible);
    assert_true(fabs(out.objects.percepts[OBJ_BALL].distance_mm - 500.0) < 20.0);
    assert_int_equal(out.frame_index, 7);
    f.width = 100;
    assert_int_equal(vision_process(&vision, &f, &out), VISION_ERR_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ball_near_from_ground_plane),
        cmocka_unit_test(test_ball_far_from_size),
        cmocka_unit_test(test_beacons),
        cmocka_unit_test(test_tilt_from_ball_and_beacon),
        cmocka_unit_test(test_goal),
        cmocka_unit_test(test_goal_tilt_needs_clear_view),
        cmocka_unit_test(test_implausible_regions_rejected),
        cmocka_unit_test(test_vision_pipeline_end_to_end),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
