/*
 * test_radial.c - radial scan-line vision (firmware/vision/radial.c, team report 2.1).
 *
 * Class images are drawn with the double-precision reference camera (tests/ref/ref_camera.h):
 * each pixel's ray meets the ground at (x, y) and a "ring scene" (classes by the ground
 * distance from the origin) or a row pattern gives its class. Known answers:
 *   - rings: every scan line crosses a ring boundary at its true radius, so each object's
 *     distance is known (checked to 1 % or the reference's half-pixel ground footprint);
 *   - rows: the scan line at 0 deg is the image column 103.5 (camera on the x axis, pan 0), so
 *     it reads the rows from the bottom one by one, and pixel counts are exact (k = 5 rule,
 *     the white-versus-green rule, peek-ahead, run overflow).
 * Geometry of the lines (span of angles, end points, horizon) against the reference camera.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "localmodel/lm.h"
#include "ref/ref_camera.h"
#include "vision/radial.h"

#define W HAL_CAM_WIDTH
#define H HAL_CAM_HEIGHT
#define PI 3.14159265358979323846

static double deg(double d) { return d * PI / 180.0; }
static double bam_rad(int32_t b) { return (double)b * 2.0 * PI / 65536.0; }
static double q16d(int32_t q) { return (double)q / 65536.0; }

typedef struct {
    cam_t cam;
    ref_cam_t ref;
    rad_t rad;
    rad_out_t out;
    uint8_t img[W * H];
} fx_t;

static fx_t fx; /* big: static, reset by each test's setup */

static void pose(double tilt_deg, double pan_deg, double nod_deg, int32_t height_mm)
{
    cam_init(&fx.cam, NULL);
    cam_pose_t p = {
        {fix_deg_to_bam((int32_t)tilt_deg), fix_deg_to_bam((int32_t)pan_deg), fix_deg_to_bam((int32_t)nod_deg)},
        height_mm,
        0};
    cam_update(&fx.cam, &p);
    ref_cam_pose(&fx.ref, bam_rad(p.head.tilt_bam), bam_rad(p.head.pan_bam), bam_rad(p.head.nod_bam), (double)height_mm,
                 0.0);
}

static int setup(void **state)
{
    (void)state;
    memset(&fx, 0, sizeof fx);
    pose(-20, 0, 0, 110);
    assert_int_equal(rad_init(&fx.rad, NULL), RAD_OK);
    return 0;
}

/* Ground point of a pixel by the reference; false above the horizon. */
static bool ref_ground(double col, double row, double *x, double *y)
{
    double d[3];
    ref_cam_ray(&fx.ref, col, row, d);
    return ref_cam_ray_plane(&fx.ref, d, 0.0, x, y);
}

/* Rings: class of ground distance d; `sky` above the horizon. */
typedef struct {
    double from_mm, to_mm;
    uint8_t cls;
} ring_t;

static void draw_rings(const ring_t *rings, int n, uint8_t base, uint8_t sky)
{
    for (int r = 0; r < H; r++) {
        for (int c = 0; c < W; c++) {
            double x, y;
            uint8_t k = sky;
            if (ref_ground(c, r, &x, &y)) {
                double d = hypot(x, y);
                k = base;
                for (int i = 0; i < n; i++) {
                    if (d >= rings[i].from_mm && d < rings[i].to_mm) {
                        k = rings[i].cls;
                    }
                }
            }
            fx.img[r * W + c] = k;
        }
    }
}

/* Rows counted from the bottom: pattern[i] is the class of row H-1-i; rows past n get `rest`. */
static void draw_rows(const uint8_t *pattern, int n, uint8_t rest)
{
    for (int i = 0; i < H; i++) {
        memset(&fx.img[(H - 1 - i) * W], i < n ? pattern[i] : rest, W);
    }
}

/* Fill `cls` into rows [from, from + len) counted from the bottom. */
static int put(uint8_t *pat, int at, int len, uint8_t cls)
{
    for (int i = 0; i < len; i++) {
        pat[at + i] = cls;
    }
    return at + len;
}

static rad_in_t input(void)
{
    rad_in_t in = {&fx.cam, fx.img, W, H, NULL, NULL};
    return in;
}

static void run(void)
{
    rad_in_t in = input();
    assert_int_equal(rad_update(&fx.rad, &in, &fx.out), RAD_OK);
}

static const rad_line_t *line_at(int idx)
{
    for (int i = 0; i < fx.out.line_count; i++) {
        if (fx.out.lines[i].angle_idx == idx) {
            return &fx.out.lines[i];
        }
    }
    return NULL;
}

static const rad_object_t *find(const rad_line_t *l, rad_type_t t)
{
    for (int i = 0; i < l->object_count; i++) {
        if (l->objects[i].type == t) {
            return &l->objects[i];
        }
    }
    return NULL;
}

/* Ground footprint of one image row at distance d on the centre column (reference). */
static double row_footprint_mm(double d_mm)
{
    double best = 1e9, fp = 50.0;
    for (int r = 0; r < H - 1; r++) {
        double x0, y0, x1, y1;
        if (ref_ground(103.5, r, &x0, &y0) && ref_ground(103.5, r + 1, &x1, &y1)) {
            if (fabs(x0 - d_mm) < best) {
                best = fabs(x0 - d_mm);
                fp = fabs(x0 - x1);
            }
        }
    }
    return fp;
}

/* ------------------------------------------------------------------ types and angles */

static void test_types_match_local_model(void **state)
{
    (void)state;
    assert_int_equal(RAD_WALL, LM_TYPE_WALL);
    assert_int_equal(RAD_STRIPE, LM_TYPE_STRIPE);
    assert_int_equal(RAD_UNKNOWN_OBST, LM_TYPE_UNKNOWN_OBST);
    assert_int_equal(RAD_RED_ROBOT, LM_TYPE_RED_ROBOT);
    assert_int_equal(RAD_BLUE_ROBOT, LM_TYPE_BLUE_ROBOT);
    assert_int_equal(RAD_BALL, LM_TYPE_BALL);
    assert_int_equal(RAD_CYAN_GOAL, LM_TYPE_CYAN_GOAL);
    assert_int_equal(RAD_YELLOW_GOAL, LM_TYPE_YELLOW_GOAL);
    assert_int_equal(RAD_CLEAR, LM_TYPE_CLEAR);
    assert_int_equal(RAD_TYPE_COUNT, LM_TYPE_COUNT);
    /* 5 degrees: 65536 / 72 = 910.2 bam */
    assert_int_equal(rad_angle_bam(0), 0);
    assert_int_equal(rad_angle_bam(1), 910);
    assert_int_equal(rad_angle_bam(18), 16384);
    assert_int_equal(rad_angle_bam(36), -32768);
    assert_int_equal(rad_angle_bam(71), -910);
    assert_int_equal(rad_angle_bam(-1), -910);
}

/* Corner bearing by the reference with radial.h's clip rule. */
static double ref_corner_bearing(double col, double row, double max_mm)
{
    double d[3], x, y, p[3];
    ref_cam_ray(&fx.ref, col, row, d);
    if (ref_cam_ray_plane(&fx.ref, d, 0.0, &x, &y) && hypot(x, y) <= max_mm) {
        return atan2(y, x);
    }
    ref_cam_position(&fx.ref, p);
    double n = hypot(d[0], d[1]);
    return atan2(p[1] + d[1] / n * max_mm, p[0] + d[0] / n * max_mm);
}

static void check_span(double tilt, double pan, double nod, int32_t h)
{
    pose(tilt, pan, nod, h);
    memset(fx.img, SEG_FLOOR, sizeof fx.img);
    run();
    double axis = atan2(fx.ref.m[1][0], fx.ref.m[0][0]);
    double lo = 1e9, hi = -1e9;
    for (int k = 0; k < 4; k++) {
        double b = ref_corner_bearing(k & 1 ? W - 1 : 0, k & 2 ? H - 1 : 0, 4000.0);
        double rel = remainder(b - axis, 2 * PI);
        lo = fmin(lo, rel);
        hi = fmax(hi, rel);
    }
    double step = deg(5.0);
    int i_lo = (int)ceil((axis + lo) / step - 1e-3), i_hi = (int)floor((axis + hi) / step + 1e-3);
    /* near a snap boundary the two may differ by one: allow it only there */
    int n_ref = i_hi - i_lo + 1;
    assert_true(abs((int)fx.out.line_count - n_ref) <= 1);
    assert_true(fabs(bam_rad(fx.out.span_lo_bam) - (axis + lo)) < 2e-3);
    assert_true(fabs(bam_rad(fx.out.span_hi_bam) - (axis + hi)) < 2e-3);
    for (int i = 0; i < fx.out.line_count; i++) {
        const rad_line_t *l = &fx.out.lines[i];
        double a = bam_rad(l->angle_bam);
        double ra = remainder(a - axis, 2 * PI);
        assert_true(ra >= lo - 2e-3 && ra <= hi + 2e-3);
        assert_int_equal(l->angle_bam, rad_angle_bam(l->angle_idx));
        if (i > 0) {
            assert_int_equal((fx.out.lines[i - 1].angle_idx + 1) % RAD_ANGLES, l->angle_idx);
        }
    }
}

static void test_span_of_angles_vs_reference(void **state)
{
    (void)state;
    check_span(-20, 0, 0, 110);
    check_span(-40, 30, 10, 100);
    check_span(-10, -60, 0, 120);
    check_span(-30, 88, -10, 90);  /* looking left: angles around 90 deg */
    check_span(0, 0, 0, 110);      /* level: top corners clipped at max range */
    check_span(-60, -88, 20, 110); /* looking right and down, span across -90 */
}

/* Every line's end points and samples lie on its ground ray (reference), inside the image. */
static void check_lines_on_rays(void)
{
    int visible = 0;
    for (int i = 0; i < fx.out.line_count; i++) {
        const rad_line_t *l = &fx.out.lines[i];
        if (l->samples == 0) {
            continue;
        }
        visible++;
        double a = bam_rad(l->angle_bam);
        const q16_t ends[2][2] = {{l->c0_q16, l->r0_q16}, {l->c1_q16, l->r1_q16}};
        const int32_t want[2] = {l->near_mm, l->far_mm};
        for (int e = 0; e < 2; e++) {
            double c = q16d(ends[e][0]), r = q16d(ends[e][1]), x, y;
            assert_true(c >= -0.01 && c <= W - 1 + 0.01 && r >= -0.01 && r <= H - 1 + 0.01);
            assert_true(ref_ground(c, r, &x, &y));
            double d = hypot(x, y);
            assert_true(fabs(d - want[e]) <= 0.01 * want[e] + 2.0);
            /* on the ray: the ground point's offset across the ray */
            double across = -x * sin(a) + y * cos(a);
            assert_true(fabs(across) <= 0.005 * d + 1.0);
        }
        assert_true(l->near_mm <= l->far_mm && l->far_mm <= fx.rad.params.max_range_mm);
    }
    assert_true(visible > 0);
}

static void test_lines_lie_on_ground_rays(void **state)
{
    (void)state;
    const double poses[][4] = {
        {-20, 0, 0, 110}, {-40, 30, 10, 100}, {0, 0, 0, 110}, {-60, -70, 30, 120}, {-10, 45, -15, 90}};
    for (size_t k = 0; k < sizeof poses / sizeof poses[0]; k++) {
        pose(poses[k][0], poses[k][1], poses[k][2], (int32_t)poses[k][3]);
        memset(fx.img, SEG_FLOOR, sizeof fx.img);
        run();
        check_lines_on_rays();
    }
}

/* Level camera: the horizon crosses the image at row 79.5; every line ends at max range below
 * it, and the top corners were clipped (no line above the horizon). */
static void test_horizon_inside_image(void **state)
{
    (void)state;
    pose(0, 0, 0, 110);
    memset(fx.img, SEG_FLOOR, sizeof fx.img);
    for (int r = 0; r < 80; r++) {
        memset(&fx.img[r * W], SEG_UNKNOWN, W); /* above the horizon: the hall */
    }
    run();
    assert_true(fx.out.line_count >= 9);
    for (int i = 0; i < fx.out.line_count; i++) {
        const rad_line_t *l = &fx.out.lines[i];
        assert_true(l->samples > 0);
        double hr;
        assert_true(ref_cam_horizon_row(&fx.ref, q16d(l->c1_q16), &hr));
        assert_true(fabs(hr - 79.5) < 0.5);
        assert_true(q16d(l->r1_q16) > hr); /* below the horizon */
        if (abs(l->angle_bam) < fix_deg_to_bam(20)) {
            assert_int_equal(l->far_mm, 4000); /* inside the image: ends at the range */
        }
        /* the whole line is floor: no object, all clear to its far end */
        assert_int_equal(l->object_count, 0);
        assert_true(l->clear_valid);
        assert_true(abs(l->clear_far_mm - l->far_mm) <= l->far_mm / 50 + 2);
    }
    check_lines_on_rays();
}

/* Lines that leave the image: with the camera looking ahead the ray at 25 deg enters the
 * image through column 0 (half the field of view is 28.45 deg, but the origin is 150 mm
 * behind the camera); with the camera panned 20 deg left and tilted 30 deg down, the ray at
 * 0 deg enters through the right edge and leaves through the top row at about 1 m. */
static double ref_edge_distance(double a, int axis, double value, double lo, double hi)
{
    double p[3] = {lo * cos(a), lo * sin(a), 0.0}, px[2];
    assert_true(ref_cam_project(&fx.ref, p, &px[0], &px[1]));
    bool lo_below = px[axis] < value;
    for (int it = 0; it < 60; it++) { /* bisect where the projection crosses the edge */
        double mid = 0.5 * (lo + hi);
        p[0] = mid * cos(a);
        p[1] = mid * sin(a);
        assert_true(ref_cam_project(&fx.ref, p, &px[0], &px[1]));
        if ((px[axis] < value) == lo_below) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return 0.5 * (lo + hi);
}

static void test_line_leaving_the_image(void **state)
{
    (void)state;
    memset(fx.img, SEG_FLOOR, sizeof fx.img);
    run();
    const rad_line_t *l = line_at(5); /* 25 deg */
    assert_non_null(l);
    assert_true(l->samples > 0);
    assert_true(q16d(l->c0_q16) < 0.5); /* enters through column 0 */
    assert_true(l->near_mm > 500);
    assert_true(fabs(l->near_mm - ref_edge_distance(deg(25.0), 0, 0.0, 400.0, 3000.0)) <= 2.0);
    assert_true(l->clear_valid);
    assert_true(abs(l->clear_near_mm - l->near_mm) <= l->near_mm / 100 + 2);
    check_lines_on_rays();
    pose(-30, 20, 0, 110);
    run();
    l = line_at(0);
    assert_non_null(l);
    assert_true(l->samples > 0);
    assert_true(q16d(l->c0_q16) > W - 1.5); /* enters through the right edge */
    assert_true(q16d(l->r1_q16) < 0.5);     /* leaves through the top */
    assert_true(l->far_mm < 2000);
    assert_true(fabs(l->near_mm - ref_edge_distance(0.0, 0, W - 1, 150.0, 600.0)) <= 2.0);
    assert_true(fabs(l->far_mm - ref_edge_distance(0.0, 1, 0.0, 400.0, 3000.0)) <= 2.0);
    assert_true(l->clear_valid);
    assert_true(abs(l->clear_far_mm - l->far_mm) <= l->far_mm / 100 + 2);
    check_lines_on_rays();
}

/* ------------------------------------------------------------------ distances */

static void check_ring_distance(rad_type_t type, uint8_t cls, double d_mm)
{
    ring_t rings[1] = {{d_mm, 1e9, cls}};
    draw_rings(rings, 1, SEG_FLOOR, cls);
    run();
    int checked = 0;
    for (int i = 0; i < fx.out.line_count; i++) {
        const rad_line_t *l = &fx.out.lines[i];
        if (l->samples < 12 || l->far_mm < d_mm + 60 || l->near_mm > d_mm - 60) {
            continue; /* the ring boundary is not well inside this segment */
        }
        const rad_object_t *o = find(l, type);
        assert_non_null(o);
        assert_ptr_equal(o, &l->objects[0]);
        double tol = fmax(0.01 * d_mm, 0.5 * row_footprint_mm(d_mm) + 1.0);
        assert_true(fabs(o->distance_mm - d_mm) <= tol);
        assert_true(fabs(hypot(o->x_mm, o->y_mm) - o->distance_mm) <= 1.0);
        assert_true(fabs(atan2(o->y_mm, o->x_mm) - bam_rad(l->angle_bam)) < 0.01);
        assert_false(o->clipped_near);
        /* clear from the line's start up to the object */
        assert_true(l->clear_valid);
        assert_int_equal(l->clear_far_mm, o->distance_mm);
        assert_true(abs(l->clear_near_mm - l->near_mm) <= l->near_mm / 50 + 2);
        checked++;
    }
    assert_true(checked >= 3);
}

static void test_distances_vs_reference_camera(void **state)
{
    (void)state;
    const double d[] = {450, 600, 800, 1000, 1300, 1700};
    for (size_t i = 0; i < sizeof d / sizeof d[0]; i++) {
        check_ring_distance(RAD_UNKNOWN_OBST, SEG_UNKNOWN, d[i]);
        check_ring_distance(RAD_CYAN_GOAL, SEG_CYAN, d[i]);
    }
    pose(-50, 20, 5, 100); /* looking down: the near field */
    const double dn[] = {300, 340, 380, 420};
    for (size_t i = 0; i < sizeof dn / sizeof dn[0]; i++) {
        check_ring_distance(RAD_YELLOW_GOAL, SEG_YELLOW, dn[i]);
    }
}

/* ------------------------------------------------------------------ the rules */

static const rad_line_t *centre(void)
{
    const rad_line_t *l = line_at(0);
    assert_non_null(l);
    /* the 0 deg line is the column 103.5 walked upwards from the bottom row */
    assert_true(fabs(q16d(l->c0_q16) - 103.5) < 0.01 && fabs(q16d(l->c1_q16) - 103.5) < 0.01);
    assert_int_equal(fix_to_int_round(l->r0_q16), H - 1);
    return l;
}

/* k = 5: best minus all others over the ok set. */
static void test_k_rule(void **state)
{
    (void)state;
    uint8_t pat[H];
    int at;
    /* 5 orange pixels: a ball; 4: not */
    for (int n = 3; n <= 7; n++) {
        at = put(pat, 0, 20, SEG_FLOOR);
        at = put(pat, at, n, SEG_ORANGE);
        draw_rows(pat, at, SEG_FLOOR);
        run();
        const rad_object_t *o = find(centre(), RAD_BALL);
        if (n >= 5) {
            assert_non_null(o);
            assert_int_equal(o->first, 20);
            assert_int_equal(o->last, 20 + n - 1);
            assert_int_equal(o->best_px, n);
            assert_int_equal(o->r0, H - 1 - 20);
        } else {
            assert_null(o);
        }
    }
    /* red robot rule (ok: red, unknown; best: red): 3 unknown + 8 red passes (8 - 3 = 5),
     * 4 unknown + 8 red fails (4 < k, so no unknown obstacle either) */
    for (int u = 3; u <= 4; u++) {
        at = put(pat, 0, 20, SEG_FLOOR);
        at = put(pat, at, u, SEG_UNKNOWN);
        at = put(pat, at, 8, SEG_RED);
        draw_rows(pat, at, SEG_FLOOR);
        run();
        const rad_line_t *l = centre();
        const rad_object_t *o = find(l, RAD_RED_ROBOT);
        if (u == 3) {
            assert_non_null(o);
            assert_false(o->relabelled);
            assert_int_equal(o->first, 20 + u); /* near end: the first red pixel */
            assert_int_equal(o->best_px, 8);
            assert_int_equal(o->other_px, 3);
        } else {
            assert_null(o);
        }
        assert_null(find(l, RAD_UNKNOWN_OBST));
    }
    /* the first set decides: an orange set of 4 before one of 6: the ball is the second */
    at = put(pat, 0, 20, SEG_FLOOR);
    at = put(pat, at, 4, SEG_ORANGE);
    at = put(pat, at, 3, SEG_FLOOR);
    at = put(pat, at, 6, SEG_ORANGE);
    draw_rows(pat, at, SEG_FLOOR);
    run();
    const rad_object_t *o = find(centre(), RAD_BALL);
    assert_non_null(o);
    assert_int_equal(o->first, 27);
    /* k is a parameter: k = 7 refuses 6 */
    rad_params_t p;
    rad_default_params(&p);
    p.k = 7;
    assert_int_equal(rad_init(&fx.rad, &p), RAD_OK);
    run();
    assert_null(find(centre(), RAD_BALL));
}

/* A vertical white face x = wall_x_mm, height_mm tall, standing on the floor (egocentric x
 * forward): each pixel's reference ray is followed to the face or the ground, whichever it
 * meets first; above the face the unknown hall. */
static void draw_face_behind(double wall_x_mm, double height_mm, double carpet_to_mm);

static void draw_face(double wall_x_mm, double height_mm) { draw_face_behind(wall_x_mm, height_mm, 0); }

/* The same with carpet behind the face up to x = carpet_to_mm (a low kerb on the field). */
static void draw_face_behind(double wall_x_mm, double height_mm, double carpet_to_mm)
{
    double p[3];
    ref_cam_position(&fx.ref, p);
    for (int r = 0; r < H; r++) {
        for (int c = 0; c < W; c++) {
            double d[3], x, y;
            ref_cam_ray(&fx.ref, c, r, d);
            uint8_t k = SEG_UNKNOWN;
            if (d[0] > 0) {
                double t = (wall_x_mm - p[0]) / d[0], z = p[2] + t * d[2];
                bool ground = ref_cam_ray_plane(&fx.ref, d, 0.0, &x, &y);
                if (ground && x < wall_x_mm) {
                    k = SEG_FLOOR;
                } else if (z >= 0 && z <= height_mm) {
                    k = SEG_WHITE;
                } else if (ground && x < carpet_to_mm) {
                    k = SEG_FLOOR; /* over the face, onto the carpet behind it */
                }
            }
            fx.img[r * W + c] = k;
        }
    }
}

/* Horizontal distance from the reference camera's foot to ground point (x, 0). */
static double cam_foot_dist(double x)
{
    double p[3];
    ref_cam_position(&fx.ref, p);
    return hypot(x - p[0], p[1]);
}

/* Wall or stripe: >= 50 mm wide measured as a face at the near end (radial.h step 4). */
static void test_wall_width_rule(void **state)
{
    (void)state;
    double p[3];
    /* vertical faces at 500 mm on the 0 deg line (perpendicular to the camera's sight line
     * there, so the face formula is exact): 100 and 60 mm tall are walls, 40 mm a stripe;
     * the measured face within a row's height at the face (fy = 192 px: d / 192 mm) */
    pose(-25, 0, 0, 110);
    ref_cam_position(&fx.ref, p);
    const struct {
        double h;
        rad_type_t want;
        double carpet_to;
    } faces[] = {{100, RAD_WALL, 0}, {60, RAD_WALL, 0}, {40, RAD_STRIPE, 800}};
    /* the 40 mm face has carpet behind it (to 800 mm, the ray over its top meets the
     * ground at 500 Hc / (Hc - 40) = 650 mm: about 10 rows, at least k, fewer than its ~15
     * white rows): its far end is on the carpet, the width decides */
    for (size_t i = 0; i < 3; i++) {
        draw_face_behind(500, faces[i].h, faces[i].carpet_to);
        run();
        const rad_line_t *l = centre();
        const rad_object_t *o = find(l, faces[i].want);
        assert_non_null(o);
        assert_null(find(l, faces[i].want == RAD_WALL ? RAD_STRIPE : RAD_WALL));
        assert_true(o->last + 1 < l->samples); /* its top is in the image */
        double row_mm = 2.0 * cam_foot_dist(500) / 192.0;
        assert_true(fabs(o->face_mm - faces[i].h) <= row_mm + 2.0);
        assert_true(fabs(o->distance_mm - 500.0) <= row_footprint_mm(500) + 2.0);
        assert_false(o->off_carpet);
    }
    /* the same 40 mm face with the unknown hall right above it: its far end is off the
     * carpet, so it cannot lie on the field: a wall (off_carpet), whatever its face */
    draw_face(500, 40);
    run();
    {
        const rad_object_t *o = find(centre(), RAD_WALL);
        assert_non_null(o);
        assert_true(o->off_carpet);
        assert_true(o->face_mm < 50);
        assert_null(find(centre(), RAD_STRIPE));
    }
    /* flat white on the floor at 700 mm, 60 mm (a field line crossed at 25 deg) and 150 mm long on the ray
     * (a line crossed at 10 deg: 25 / sin 10 = 144 mm), carpet beyond: the ground width
     * (150 mm) passed the old rule; as a face it is Hc (Df - Dn) / Df, by hand from the
     * reference camera: a stripe */
    const double len[2] = {60, 150};
    for (int i = 0; i < 2; i++) {
        /* carpet after the line (its far end on the field): 6.5 rows of it, at least k and
         * fewer than the line's own rows, so the white-versus-green rule passes and the width
         * decides; then the unknown hall */
        double band = 6.5 * row_footprint_mm(700 + len[i]);
        ring_t rings[2] = {{700, 700 + len[i], SEG_WHITE}, {700 + len[i] + band, 1e9, SEG_UNKNOWN}};
        draw_rings(rings, 2, SEG_FLOOR, SEG_UNKNOWN);
        run();
        const rad_line_t *l = centre();
        double dn = cam_foot_dist(700), df = cam_foot_dist(700 + len[i]);
        double face = p[2] * (df - dn) / df;
        assert_true(face < 45.0); /* the hand computation: well under 50 */
        const rad_object_t *o = find(l, RAD_STRIPE);
        assert_non_null(o);
        assert_null(find(l, RAD_WALL));
        assert_true(fabs(o->face_mm - face) <= 0.5 * face + 3.0); /* a row at each end */
    }
    /* the rule's threshold is the parameter: at 110 mm even the 100 mm face is a stripe */
    rad_params_t prm;
    rad_default_params(&prm);
    prm.wall_min_width_mm = 110;
    assert_int_equal(rad_init(&fx.rad, &prm), RAD_OK);
    /* (carpet behind it to 2 m, so its far end is on the field and the width decides) */
    draw_face_behind(500, 100, 2000);
    run();
    assert_non_null(find(centre(), RAD_STRIPE));
    assert_null(find(centre(), RAD_WALL));
}

/* White sets bridge up to RAD_WHITE_GAP_PX unknown pixels (rows on the 0 deg line). */
static void test_white_gap_bridged(void **state)
{
    (void)state;
    uint8_t pat[H];
    for (int gap = 1; gap <= RAD_WHITE_GAP_PX + 1; gap++) {
        int at = put(pat, 0, 10, SEG_FLOOR);
        at = put(pat, at, 4, SEG_WHITE); /* 4 < k alone */
        at = put(pat, at, gap, SEG_UNKNOWN);
        at = put(pat, at, 30, SEG_WHITE);
        draw_rows(pat, at, SEG_UNKNOWN);
        run();
        const rad_line_t *l = centre();
        const rad_object_t *o = find(l, RAD_WALL) != NULL ? find(l, RAD_WALL) : find(l, RAD_STRIPE);
        assert_non_null(o);
        if (gap <= RAD_WHITE_GAP_PX) { /* one set: 34 white, gap other, from row 10 */
            assert_int_equal(o->first, 10);
            assert_int_equal(o->best_px, 34);
            assert_int_equal(o->other_px, gap);
        } else { /* the 4 rows alone fail k: the object is the 30 */
            assert_int_equal(o->first, 10 + 4 + gap);
            assert_int_equal(o->best_px, 30);
        }
    }
}

static void test_white_versus_green_rule(void **state)
{
    (void)state;
    uint8_t pat[H];
    /* the green rule alone (the width rule off): 30 white rows then g floor rows then
     * unknown: a wall while 30 >= g */
    rad_params_t prm;
    rad_default_params(&prm);
    prm.wall_min_width_mm = 0;
    assert_int_equal(rad_init(&fx.rad, &prm), RAD_OK);
    for (int g = 28; g <= 32; g++) {
        int at = put(pat, 0, 10, SEG_FLOOR);
        at = put(pat, at, 30, SEG_WHITE);
        at = put(pat, at, g, SEG_FLOOR);
        draw_rows(pat, at, SEG_UNKNOWN);
        run();
        const rad_line_t *l = centre();
        assert_true(l->samples >= 10 + 30 + 32 + 2);
        const rad_object_t *o = find(l, g <= 30 ? RAD_WALL : RAD_STRIPE);
        assert_non_null(o);
        assert_int_equal(o->first, 10);
        assert_int_equal(o->best_px, 30);
        assert_null(find(l, g <= 30 ? RAD_STRIPE : RAD_WALL));
    }
    /* a stripe, then a wall further on: both reported, the stripe first; the unknown hall
     * beyond the wall is not reported (stop_at_wall) */
    int at = put(pat, 0, 10, SEG_FLOOR);
    at = put(pat, at, 2, SEG_WHITE);
    at = put(pat, at, 2, SEG_FLOOR);
    at = put(pat, at, 8, SEG_WHITE); /* 8 >= 5 pixels, narrow, green after: a stripe */
    at = put(pat, at, 20, SEG_FLOOR);
    at = put(pat, at, 25, SEG_WHITE);
    at = put(pat, at, 3, SEG_FLOOR);
    draw_rows(pat, at, SEG_UNKNOWN);
    run();
    const rad_line_t *l = centre();
    assert_int_equal(l->object_count, 2);
    assert_int_equal(l->objects[0].type, RAD_STRIPE);
    assert_int_equal(l->objects[0].first, 14);
    assert_int_equal(l->objects[1].type, RAD_WALL);
    assert_int_equal(l->objects[1].first, 42);
    assert_true(l->clear_valid);
    assert_int_equal(l->clear_far_mm, l->objects[0].distance_mm);
}

/* Height (reference) of the ray of row `row` on the 0 deg line at horizontal distance s
 * from the camera's foot. */
static double row_height_at(double row, double s)
{
    double p[3], d[3];
    ref_cam_position(&fx.ref, p);
    ref_cam_ray(&fx.ref, 103.5, row, d);
    return p[2] + d[2] * s / hypot(d[0], d[1]);
}

/* Peek ahead: the uniform counts when its ray passes through the robot's uniform volume
 * (100..240 mm up, from 50 mm before to 350 mm beyond the foot); placed by the reference. */
static void test_peek_ahead_relabels_robots(void **state)
{
    (void)state;
    uint8_t pat[H];
    /* the foot: boundary between rows 14 and 15 from the bottom (image row H - 15.5) */
    double gx, gy;
    assert_true(ref_ground(103.5, H - 15.5, &gx, &gy));
    double sn = cam_foot_dist(gx);
    /* rows (from the bottom) whose ray is inside the band over the whole run: inside; rows
     * whose ray is above 240 mm even 350 mm beyond the foot: outside (a robot further away) */
    /* The rays descend from the camera (about 160 mm up, under the band's top): a row's ray
     * is highest at sn - 50. Inside: the first row from 27 up whose ray is above 105 mm there
     * (so it crosses the band within the window; 5 mm margin for the firmware's middle-sample
     * ray); outside: rows 27..34, whose rays stay under 95 mm all through the window (red low
     * on the robot or on the floor before it is not its uniform). */
    int in_row = -1, out_row = 27;
    for (int i = 27; i < H - 12 && in_row < 0; i++) {
        if (row_height_at(H - 1 - i, sn - 50) > 105) {
            in_row = i;
        }
    }
    assert_true(in_row > 35);
    assert_true(row_height_at(H - 1 - (out_row + 7), sn - 50) < 95);
    const struct {
        uint8_t uniform;
        int at, len;
        rad_type_t want;
    } cases[] = {
        {SEG_RED, in_row, 6, RAD_RED_ROBOT},
        {SEG_BLUE, in_row, 6, RAD_BLUE_ROBOT},
        {SEG_RED, in_row, 3, RAD_UNKNOWN_OBST},   /* 3 < uniform_min_px */
        {SEG_BLUE, out_row, 8, RAD_UNKNOWN_OBST}, /* under the band: not its uniform */
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        int at = put(pat, 0, 15, SEG_FLOOR);
        at = put(pat, at, 10, SEG_UNKNOWN);
        at = put(pat, at, cases[i].at - at, SEG_FLOOR);
        at = put(pat, at, cases[i].len, cases[i].uniform);
        draw_rows(pat, at, SEG_FLOOR);
        run();
        const rad_line_t *l = centre();
        assert_true(l->object_count >= 1);
        const rad_object_t *o = &l->objects[0];
        assert_int_equal(o->type, cases[i].want);
        assert_int_equal(o->first, 15);
        assert_int_equal(o->best_px, 10);
        assert_int_equal(o->relabelled, cases[i].want != RAD_UNKNOWN_OBST);
        for (int k = 1; k < l->object_count; k++) {
            assert_int_not_equal(l->objects[k].type, o->type);
        }
    }
    /* the uniform half and half: neither wins, unknown */
    int at = put(pat, 0, 15, SEG_FLOOR);
    at = put(pat, at, 10, SEG_UNKNOWN);
    at = put(pat, at, in_row - at, SEG_FLOOR);
    at = put(pat, at, 5, SEG_RED);
    at = put(pat, at, 5, SEG_BLUE);
    draw_rows(pat, at, SEG_FLOOR);
    run();
    assert_int_equal(centre()->objects[0].type, RAD_UNKNOWN_OBST);
}

/* Peek across: a robot's unknown body at 500 mm on every line, its red uniform (on the
 * ground far beyond, where the 0 deg ray is in the uniform band) only within 2 deg of 0:
 * the 0 deg line is relabelled by the peek-ahead, its neighbours (near points 500 sin 5 deg
 * = 44 mm apart < 200) across; where the body steps back to 1000 mm (|angle| > 12 deg) the
 * chain stops. */
static void test_peek_across_lines(void **state)
{
    (void)state;
    double gx, gy;
    for (int r = 0; r < H; r++) {
        for (int c = 0; c < W; c++) {
            uint8_t k = SEG_UNKNOWN;
            if (ref_ground(c, r, &gx, &gy)) {
                double d = hypot(gx, gy), a = fabs(atan2(gy, gx)) * 180.0 / PI;
                double body = a > 12 ? 1000 : 500;
                k = d < body ? SEG_FLOOR : SEG_UNKNOWN;
                if (a < 2 && d > 1500 && d < 1700) {
                    k = SEG_RED;
                }
            }
            fx.img[r * W + c] = k;
        }
    }
    run();
    for (int idx = -3; idx <= 3; idx++) {
        const rad_line_t *l = line_at((idx + RAD_ANGLES) % RAD_ANGLES);
        assert_non_null(l);
        const rad_object_t *o = &l->objects[0];
        if (abs(idx) <= 2) { /* 0, +-5, +-10 deg: one robot */
            assert_int_equal(o->type, RAD_RED_ROBOT);
            assert_true(o->relabelled);
            assert_int_equal(o->across, idx != 0);
        } else { /* 15 deg: a different obstacle at 1000 mm */
            assert_int_equal(o->type, RAD_UNKNOWN_OBST);
            assert_false(o->relabelled);
        }
    }
}

/* Several objects on one line, near to far; objects behind a wall are dropped. */
static void test_order_and_stop_at_wall(void **state)
{
    (void)state;
    ring_t rings[5] = {{400, 442, SEG_ORANGE},
                       {500, 700, SEG_YELLOW},
                       {800, 1200, SEG_WHITE},
                       {1250, 1800, SEG_CYAN},
                       {1800, 1e9, SEG_UNKNOWN}}; /* white: cyan after, not the hall */
    draw_rings(rings, 5, SEG_FLOOR, SEG_UNKNOWN);
    run();
    const rad_line_t *l = centre();
    /* the white as a face, by hand: Hc (Df - Dn) / Df from the reference camera, over 50 */
    double pc[3];
    ref_cam_position(&fx.ref, pc);
    double face = pc[2] * (cam_foot_dist(1200) - cam_foot_dist(800)) / cam_foot_dist(1200);
    assert_true(face > 60.0);
    assert_int_equal(l->object_count, 3);
    assert_int_equal(l->objects[0].type, RAD_BALL);
    assert_false(l->objects[2].off_carpet);
    assert_int_equal(l->objects[1].type, RAD_YELLOW_GOAL);
    assert_int_equal(l->objects[2].type, RAD_WALL); /* cyan beyond it: dropped */
    assert_true(l->objects[0].distance_mm < l->objects[1].distance_mm);
    assert_true(l->objects[1].distance_mm < l->objects[2].distance_mm);
    rad_params_t p;
    rad_default_params(&p);
    p.stop_at_wall = false;
    assert_int_equal(rad_init(&fx.rad, &p), RAD_OK);
    run();
    l = centre();
    assert_true(l->object_count >= 4); /* + the cyan ring (and the hall if in view) */
    assert_int_equal(l->objects[3].type, RAD_CYAN_GOAL);
}

/* No floor at all: obstacles at the first pixel, nothing clear. */
static void test_image_without_floor(void **state)
{
    (void)state;
    const uint8_t fills[2] = {SEG_UNKNOWN, SEG_WHITE};
    for (int f = 0; f < 2; f++) {
        memset(fx.img, fills[f], sizeof fx.img);
        run();
        assert_true(fx.out.line_count > 0);
        for (int i = 0; i < fx.out.line_count; i++) {
            const rad_line_t *l = &fx.out.lines[i];
            assert_false(l->clear_valid);
            if (l->samples >= 5) {
                assert_true(l->object_count >= 1);
                assert_int_equal(l->objects[0].type, f == 0 ? RAD_UNKNOWN_OBST : RAD_WALL);
                assert_true(l->objects[0].clipped_near);
                assert_int_equal(l->objects[0].first, 0);
                assert_true(abs(l->objects[0].distance_mm - l->near_mm) <= l->near_mm / 50 + 2);
            }
        }
    }
}

/* More runs than RAD_MAX_RUNS: the line stops at the 64th run, marked truncated. */
static void test_run_overflow_truncates(void **state)
{
    (void)state;
    uint8_t pat[H];
    for (int i = 0; i < H; i++) {
        pat[i] = (i & 1) ? SEG_PINK : SEG_FLOOR;
    }
    draw_rows(pat, H, SEG_FLOOR);
    run();
    const rad_line_t *l = centre();
    assert_true(l->truncated);
    assert_int_equal(l->run_count, RAD_MAX_RUNS);
    assert_int_equal(l->samples, RAD_MAX_RUNS); /* one pixel per run */
    assert_true(fx.out.truncated_lines >= 1);
    assert_int_equal(l->object_count, 0);
    assert_true(l->clear_valid);
    /* a line with fewer runs is complete */
    memset(fx.img, SEG_FLOOR, sizeof fx.img);
    run();
    assert_false(centre()->truncated);
    assert_int_equal(fx.out.truncated_lines, 0);
}

/* ------------------------------------------------------------------ lazy classification */

static hal_camera_frame_t frame;
static uint8_t py[W * H], pu[W * H], pv[W * H];
static seg_table_t table;

static void test_lazy_classification_equals_class_image(void **state)
{
    (void)state;
    uint32_t s = 12345u;
    for (size_t i = 0; i < SEG_TABLE_CELLS; i++) {
        s = s * 1664525u + 1013904223u;
        uint32_t r = s >> 24;
        table.cells[i] = (uint8_t)(r < 150u ? SEG_FLOOR : r % SEG_CLASS_COUNT);
    }
    table.class_count = SEG_CLASS_COUNT;
    table.loaded = true;
    for (size_t i = 0; i < W * H; i += 8) { /* blobs of 8 x 8 pixels of one colour */
        size_t r = i / W, c = i % W, src = (r / 8 * 8) * W + c;
        if (src == i) {
            s = s * 1664525u + 1013904223u;
        }
        for (size_t k = 0; k < 8; k++) {
            py[i + k] = src == i ? (uint8_t)(s >> 24) : py[src + k];
            pu[i + k] = src == i ? (uint8_t)(s >> 16) : pu[src + k];
            pv[i + k] = src == i ? (uint8_t)(s >> 8) : pv[src + k];
        }
    }
    frame.y = py;
    frame.u = pu;
    frame.v = pv;
    frame.width = W;
    frame.height = H;
    frame.stride = W;
    assert_int_equal(seg_classify(&table, py, pu, pv, W, H, W, fx.img), SEG_OK);
    static rad_out_t full, lazy;
    rad_in_t in = input();
    assert_int_equal(rad_update(&fx.rad, &in, &full), RAD_OK);
    in.classes = NULL;
    in.frame = &frame;
    in.table = &table;
    assert_int_equal(rad_update(&fx.rad, &in, &lazy), RAD_OK);
    assert_int_equal(full.line_count, lazy.line_count);
    assert_int_equal(full.samples, lazy.samples);
    uint32_t objects = 0;
    for (int i = 0; i < full.line_count; i++) {
        assert_memory_equal(&full.lines[i], &lazy.lines[i], sizeof full.lines[i]);
        objects += full.lines[i].object_count;
    }
    assert_true(full.samples > 500 && objects > 0);
}

/* ------------------------------------------------------------------ contract */

static void test_bad_input_leaves_state(void **state)
{
    (void)state;
    memset(fx.img, SEG_FLOOR, sizeof fx.img);
    run();
    static rad_out_t before;
    static rad_t rbefore;
    before = fx.out;
    rbefore = fx.rad;
    rad_in_t in = input();
    assert_int_equal(rad_update(NULL, &in, &fx.out), RAD_ERR_ARG);
    assert_int_equal(rad_update(&fx.rad, NULL, &fx.out), RAD_ERR_ARG);
    assert_int_equal(rad_update(&fx.rad, &in, NULL), RAD_ERR_ARG);
    in.width = 104;
    assert_int_equal(rad_update(&fx.rad, &in, &fx.out), RAD_ERR_ARG);
    in = input();
    in.cam = NULL;
    assert_int_equal(rad_update(&fx.rad, &in, &fx.out), RAD_ERR_ARG);
    in = input();
    in.classes = NULL; /* and no frame */
    assert_int_equal(rad_update(&fx.rad, &in, &fx.out), RAD_ERR_ARG);
    in.frame = &frame;
    in.table = NULL;
    assert_int_equal(rad_update(&fx.rad, &in, &fx.out), RAD_ERR_ARG);
    assert_memory_equal(&before, &fx.out, sizeof before);
    assert_memory_equal(&rbefore, &fx.rad, sizeof rbefore);
    /* bad parameters: refused, defaults used */
    rad_params_t p, def;
    rad_default_params(&def);
    p = def;
    p.max_range_mm = p.min_range_mm;
    assert_int_equal(rad_init(&fx.rad, &p), RAD_ERR_PARAMS);
    assert_memory_equal(&fx.rad.params, &def, sizeof def);
    p = def;
    p.rules[RAD_BALL].best = 16;
    assert_int_equal(rad_init(&fx.rad, &p), RAD_ERR_PARAMS);
    p = def;
    p.max_range_mm = 9000;
    assert_int_equal(rad_init(&fx.rad, &p), RAD_ERR_PARAMS);
    assert_int_equal(rad_init(NULL, NULL), RAD_ERR_ARG);
    /* class ids beyond the table's classes are never ok for anything */
    memset(fx.img, 200, sizeof fx.img);
    assert_int_equal(rad_init(&fx.rad, NULL), RAD_OK);
    run();
    for (int i = 0; i < fx.out.line_count; i++) {
        assert_int_equal(fx.out.lines[i].object_count, 0);
        assert_false(fx.out.lines[i].clear_valid);
    }
}

static void test_deterministic(void **state)
{
    (void)state;
    ring_t rings[3] = {{500, 560, SEG_UNKNOWN}, {560, 600, SEG_RED}, {900, 1000, SEG_WHITE}};
    pose(-30, 15, 5, 105);
    draw_rings(rings, 3, SEG_FLOOR, SEG_UNKNOWN);
    static rad_out_t a, b;
    rad_in_t in = input();
    assert_int_equal(rad_update(&fx.rad, &in, &a), RAD_OK);
    rad_t other;
    assert_int_equal(rad_init(&other, NULL), RAD_OK);
    assert_int_equal(rad_update(&other, &in, &b), RAD_OK);
    assert_int_equal(a.line_count, b.line_count);
    for (int i = 0; i < a.line_count; i++) {
        assert_memory_equal(&a.lines[i], &b.lines[i], sizeof a.lines[i]);
    }
}

/* Points for the local model: objects first, then clear points every step to the far end. */
static void test_points_for_local_model(void **state)
{
    (void)state;
    ring_t rings[1] = {{1000, 1e9, SEG_UNKNOWN}};
    draw_rings(rings, 1, SEG_FLOOR, SEG_UNKNOWN);
    run();
    static rad_point_t pts[1024];
    size_t n = rad_points(&fx.out, 200, pts, 1024);
    size_t objects = 0, clears = 0;
    for (int i = 0; i < fx.out.line_count; i++) {
        const rad_line_t *l = &fx.out.lines[i];
        objects += l->object_count;
        if (l->clear_valid) {
            clears += (size_t)((l->clear_far_mm - l->clear_near_mm + 199) / 200) + 1u;
        }
    }
    assert_int_equal(n, objects + clears);
    for (size_t i = 0; i < objects; i++) {
        assert_int_equal(pts[i].type, RAD_UNKNOWN_OBST);
        double d = hypot(pts[i].x_mm, pts[i].y_mm); /* nothing nearer than the ring */
        assert_true(d >= 1000.0 - 0.5 * row_footprint_mm(1000) - 2.0);
    }
    for (size_t i = objects; i < n; i++) {
        assert_int_equal(pts[i].type, RAD_CLEAR);
        assert_true(hypot(pts[i].x_mm, pts[i].y_mm) <= 1000.0 + 0.5 * row_footprint_mm(1000) + 2);
    }
    /* a short buffer keeps the objects */
    assert_int_equal(rad_points(&fx.out, 200, pts, objects), objects);
    assert_int_equal(pts[objects - 1].type, RAD_UNKNOWN_OBST);
    assert_int_equal(rad_points(&fx.out, 0, pts, 1024), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_types_match_local_model, setup),
        cmocka_unit_test_setup(test_span_of_angles_vs_reference, setup),
        cmocka_unit_test_setup(test_lines_lie_on_ground_rays, setup),
        cmocka_unit_test_setup(test_horizon_inside_image, setup),
        cmocka_unit_test_setup(test_line_leaving_the_image, setup),
        cmocka_unit_test_setup(test_distances_vs_reference_camera, setup),
        cmocka_unit_test_setup(test_k_rule, setup),
        cmocka_unit_test_setup(test_wall_width_rule, setup),
        cmocka_unit_test_setup(test_white_gap_bridged, setup),
        cmocka_unit_test_setup(test_white_versus_green_rule, setup),
        cmocka_unit_test_setup(test_peek_ahead_relabels_robots, setup),
        cmocka_unit_test_setup(test_peek_across_lines, setup),
        cmocka_unit_test_setup(test_order_and_stop_at_wall, setup),
        cmocka_unit_test_setup(test_image_without_floor, setup),
        cmocka_unit_test_setup(test_run_overflow_truncates, setup),
        cmocka_unit_test_setup(test_lazy_classification_equals_class_image, setup),
        cmocka_unit_test_setup(test_bad_input_leaves_state, setup),
        cmocka_unit_test_setup(test_deterministic, setup),
        cmocka_unit_test_setup(test_points_for_local_model, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
