/* test_loc_points.c - field points in localisation (loc_points.c) against the field's geometry
 * written out here by hand in double precision (the 2004 field: centre line, centre circle of
 * radius 300, goalie box lines 650 mm deep and 1300 wide, white walls at |y| = 1350 and at
 * |x| = 2100 beside the 600 mm goal mouths), a ray caster for what a robot sees, and
 * hand-built radial outputs. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>
#include <math.h>

#include "loc/loc.h"

#define PI 3.14159265358979323846
#define BAM_PER_RAD (65536.0 / (2.0 * PI))

static loc_t g_loc; /* large: keep it off the stack */
static loc_t g_copy;

typedef struct {
    double ax, ay, bx, by;
} seg_t;

/* The field by hand (field_2004.c's numbers, not its code). */
static const seg_t lines_ref[] = {
    {0, -1350, 0, 1350},    {-2100, 650, -1450, 650}, {-1450, 650, -1450, -650}, {-1450, -650, -2100, -650},
    {2100, 650, 1450, 650}, {1450, 650, 1450, -650},  {1450, -650, 2100, -650},
};
static const seg_t walls_ref[] = {
    {-2100, 1350, 2100, 1350}, {-2100, -1350, 2100, -1350}, {2100, 1350, 2100, 300},
    {2100, -300, 2100, -1350}, {-2100, 1350, -2100, 300},   {-2100, -300, -2100, -1350},
};
#define N_LINES (sizeof lines_ref / sizeof lines_ref[0])
#define N_WALLS (sizeof walls_ref / sizeof walls_ref[0])
#define CIRCLE_R 300.0

static double seg_dist(const seg_t *s, double x, double y)
{
    const double ux = s->bx - s->ax, uy = s->by - s->ay;
    double t = ((x - s->ax) * ux + (y - s->ay) * uy) / (ux * ux + uy * uy);
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    return hypot(x - (s->ax + t * ux), y - (s->ay + t * uy));
}

static double ref_dist(loc_point_kind_t kind, double x, double y)
{
    double d = 1e9;
    if (kind == LOC_PT_LINE) {
        for (size_t k = 0; k < N_LINES; k++) {
            d = fmin(d, seg_dist(&lines_ref[k], x, y));
        }
        d = fmin(d, fabs(hypot(x, y) - CIRCLE_R));
    } else {
        for (size_t k = 0; k < N_WALLS; k++) {
            d = fmin(d, seg_dist(&walls_ref[k], x, y));
        }
    }
    return d;
}

static void field_params(loc_params_t *prm)
{
    loc_default_params(prm);
    loc_landmarks_from_field(prm, &field_2004);
}

static uint32_t lcg(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8;
}

/* Every map entry is the distance of its cell's centre to the nearest line (wall), to the map's
 * 4 mm unit; any point in a cell is within half a cell's diagonal (22.6 mm) of that centre. */
static void test_map_matches_geometry(void **state)
{
    (void)state;
    loc_params_t prm;
    field_params(&prm);
    assert_int_equal(loc_init(&g_loc, &prm), LOC_OK);
    uint32_t seed = 7;
    for (int i = 0; i < 4000; i++) {
        const int32_t x = (int32_t)(lcg(&seed) % 5000) - 2500;
        const int32_t y = (int32_t)(lcg(&seed) % 3600) - 1800;
        for (int kind = 0; kind < LOC_PT_KINDS; kind++) {
            const double want = fmin(ref_dist((loc_point_kind_t)kind, x, y), 255.0 * LOC_MAP_UNIT_MM);
            const double got = loc_map_distance_mm(&g_loc, (loc_point_kind_t)kind, x, y);
            if (fabs(got - want) > 22.7 + LOC_MAP_UNIT_MM) {
                fail_msg("kind %d at (%d, %d): map %g mm, geometry %g mm", kind, x, y, got, want);
            }
        }
    }
    /* At cell centres: within the unit's rounding (and the integer square root's). */
    for (int32_t x = -2688 + 16; x < 2688; x += 32 * 7) {
        for (int32_t y = -1920 + 16; y < 1920; y += 32 * 5) {
            for (int kind = 0; kind < LOC_PT_KINDS; kind++) {
                const double want = fmin(ref_dist((loc_point_kind_t)kind, x, y), 255.0 * LOC_MAP_UNIT_MM);
                assert_true(fabs(loc_map_distance_mm(&g_loc, (loc_point_kind_t)kind, x, y) - want) <= 3.0);
            }
        }
    }
}

/* The exponent of a frame's points against the formula: sum of min(floor, d^2 / (2 sigma^2))
 * over the points, d the distance of the cell centre each lands in, times min(n, effective) / n. */
static void test_exponent_matches_formula(void **state)
{
    (void)state;
    loc_params_t prm;
    field_params(&prm);
    assert_int_equal(loc_init(&g_loc, &prm), LOC_OK);
    const loc_point_t pts[6] = {
        {1000, 0, LOC_PT_LINE, 80},   {800, 300, LOC_PT_LINE, 60},   {1200, -400, LOC_PT_WALL, 100},
        {600, -250, LOC_PT_WALL, 50}, {1500, 200, LOC_PT_LINE, 120}, {400, 500, LOC_PT_WALL, 70},
    };
    const fix_pose_t poses[3] = {{-1000, 600, 0}, {-1112, 592, 2000}, {500, -700, -20000}};
    for (size_t pi = 0; pi < 3; pi++) {
        const double h = poses[pi].heading_bam / BAM_PER_RAD;
        double sum = 0, lo = 0, hi = 0;
        for (size_t k = 0; k < 6; k++) {
            const double gx = poses[pi].x_mm + cos(h) * pts[k].x_mm - sin(h) * pts[k].y_mm;
            const double gy = poses[pi].y_mm + sin(h) * pts[k].x_mm + cos(h) * pts[k].y_mm;
            const double cx = floor((gx + 2688) / 32) * 32 + 16 - 2688, cy = floor((gy + 1920) / 32) * 32 + 16 - 1920;
            const double d = ref_dist((loc_point_kind_t)pts[k].kind, cx, cy),
                         s2 = 2.0 * pts[k].sigma_mm * pts[k].sigma_mm;
            const double fl = prm.points.floor_exp_q16 / 65536.0;
            sum += fmin(fl, d * d / s2);
            lo += fmin(fl, fmax(d - 3, 0) * fmax(d - 3, 0) / s2);
            hi += fmin(fl, (d + 3) * (d + 3) / s2);
        }
        const double scale = 4.0 / 6.0; /* effective 4 of 6 */
        const double got = loc_points_exponent_q16(&g_loc, &poses[pi], pts, 6) / 65536.0;
        if (got < lo * scale - 0.01 || got > hi * scale + 0.01) {
            fail_msg("pose %zu: exponent %g, formula %g (%g..%g)", pi, got, sum * scale, lo * scale, hi * scale);
        }
    }
}

/* The exponent bit for bit against its definition, evaluated here the plain way in 64 bits: a
 * point lands in the cell of pose + round((c x - s y) / 2^14, ...) with c, s the heading's Q14
 * cosine and sine (fix_rot's Q30 >> 16), floor division by the cell; its term is
 * min(floor, (m^2 gain) >> 8), m the map entry, gain = 2^27 / sigma^2; the sum is scaled by
 * min(n, effective) / n in Q16. Poses near the centre and beyond 2^14 mm (the two ways
 * loc_points_exponent_prepared computes the cell), points near and far (up to the 2^16 mm that
 * loc_points_valid admits), off the map on every side. */
static int64_t floor_div(int64_t a, int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

static int32_t ref_exponent(const loc_t *loc, const fix_pose_t *pose, const loc_point_t *pts, size_t n)
{
    const fix_rot_t rot = fix_rot(pose->heading_bam);
    const int64_t c = rot.cos_q30 / 65536 - (rot.cos_q30 % 65536 < 0 ? 1 : 0); /* floor, as >> 16 */
    const int64_t s = rot.sin_q30 / 65536 - (rot.sin_q30 % 65536 < 0 ? 1 : 0);
    const int64_t fl = loc->params.points.floor_exp_q16;
    int64_t sum = 0;
    for (size_t k = 0; k < n; k++) {
        const int64_t gx = pose->x_mm + floor_div(c * pts[k].x_mm - s * pts[k].y_mm + 8192, 16384);
        const int64_t gy = pose->y_mm + floor_div(s * pts[k].x_mm + c * pts[k].y_mm + 8192, 16384);
        const int64_t ix = llabs(gx) > 100000 ? (gx < 0 ? -1 : 1000) : floor_div(gx + 2688, 32);
        const int64_t iy = llabs(gy) > 100000 ? (gy < 0 ? -1 : 1000) : floor_div(gy + 1920, 32);
        const int32_t cx = (int32_t)((ix < 0 ? 0 : (ix > 167 ? 167 : ix)) * 32 + 16 - 2688);
        const int32_t cy = (int32_t)((iy < 0 ? 0 : (iy > 119 ? 119 : iy)) * 32 + 16 - 1920);
        const int64_t m = loc_map_distance_mm(loc, (loc_point_kind_t)pts[k].kind, cx, cy) / LOC_MAP_UNIT_MM;
        const int64_t gain = (INT64_C(1) << 27) / ((int64_t)pts[k].sigma_mm * pts[k].sigma_mm);
        const int64_t term = (m * m * gain) >> 8;
        sum += term < fl ? term : fl;
    }
    const int64_t eff = loc->params.points.effective;
    const int64_t scale = (int64_t)n <= eff ? 65536 : (eff << 16) / (int64_t)n;
    return (int32_t)((sum * scale) >> 16);
}

static void test_exponent_bit_exact(void **state)
{
    (void)state;
    loc_params_t prm;
    field_params(&prm);
    assert_int_equal(loc_init(&g_loc, &prm), LOC_OK);
    uint32_t seed = 2022;
    static const int32_t edge[] = {-16385, -16384, 16384, 16385, 0, -2688, 2687, -1920, 1919, 40000, -40000};
    for (int i = 0; i < 20000; i++) {
        loc_point_t pts[LOC_MAX_POINTS];
        const size_t n = 1u + lcg(&seed) % LOC_MAX_POINTS;
        const bool far = (i & 3) == 0;
        for (size_t k = 0; k < n; k++) {
            const uint32_t r = far ? (1u << 17) + 1u : 7001u;
            pts[k].x_mm = (int32_t)(lcg(&seed) % r) - (int32_t)(r / 2u);
            pts[k].y_mm = (int32_t)(lcg(&seed) % r) - (int32_t)(r / 2u);
            pts[k].kind = (uint8_t)(lcg(&seed) % LOC_PT_KINDS);
            pts[k].sigma_mm = 1 + (int32_t)(lcg(&seed) % (i % 5 == 0 ? (1u << 13) : 200u));
        }
        fix_pose_t pose;
        if (i % 7 == 0) {
            pose.x_mm = edge[lcg(&seed) % (sizeof edge / sizeof edge[0])];
            pose.y_mm = edge[lcg(&seed) % (sizeof edge / sizeof edge[0])];
        } else {
            pose.x_mm = (int32_t)(lcg(&seed) % 50001u) - 25000;
            pose.y_mm = (int32_t)(lcg(&seed) % 50001u) - 25000;
            if (i % 2 == 0) {
                pose.x_mm /= 8;
                pose.y_mm /= 8;
            }
        }
        pose.heading_bam = (bam_t)(int32_t)(lcg(&seed) % 65536u - 32768);
        const q16_t got = loc_points_exponent_q16(&g_loc, &pose, pts, n);
        const int32_t want = ref_exponent(&g_loc, &pose, pts, n);
        if (got != want) {
            fail_msg("case %d: pose (%d, %d, %d), %zu points: exponent %d, definition %d", i, pose.x_mm, pose.y_mm,
                     pose.heading_bam, n, got, want);
        }
    }
}

/* What a robot at (x, y, h) sees along a ground ray at egocentric angle a: the first crossing of
 * a line or the circle, and of a wall, within 3.5 m (-1: none). */
static double ray_hit(const seg_t *segs, size_t n, bool circle, double x, double y, double dir)
{
    const double dx = cos(dir), dy = sin(dir);
    double best = -1;
    for (size_t k = 0; k < n; k++) {
        const double ux = segs[k].bx - segs[k].ax, uy = segs[k].by - segs[k].ay;
        const double den = dx * uy - dy * ux;
        if (fabs(den) < 1e-9) {
            continue;
        }
        const double wx = segs[k].ax - x, wy = segs[k].ay - y;
        const double t = (wx * uy - wy * ux) / den, u = (wx * dy - wy * dx) / den;
        if (t > 100 && t < 3500 && u >= 0 && u <= 1 && (best < 0 || t < best)) {
            best = t;
        }
    }
    if (circle) {
        /* |p + t d| = R: t^2 + 2 (p.d) t + |p|^2 - R^2 = 0 */
        const double b = x * dx + y * dy, c = x * x + y * y - CIRCLE_R * CIRCLE_R, disc = b * b - c;
        if (disc >= 0) {
            for (int sgn = -1; sgn <= 1; sgn += 2) {
                const double t = -b + sgn * sqrt(disc);
                if (t > 100 && t < 3500 && (best < 0 || t < best)) {
                    best = t;
                }
            }
        }
    }
    return best;
}

static size_t seen_points(double x, double y, double h, loc_point_t *pts, size_t max)
{
    size_t n = 0;
    for (int deg = -40; deg <= 40 && n + 1 < max; deg += 10) {
        const double a = deg * PI / 180.0;
        const double tl = ray_hit(lines_ref, N_LINES, true, x, y, h + a);
        const double tw = ray_hit(walls_ref, N_WALLS, false, x, y, h + a);
        if (tl > 0 && (tw < 0 || tl < tw)) {
            pts[n++] = (loc_point_t){(int32_t)lround(tl * cos(a)), (int32_t)lround(tl * sin(a)), LOC_PT_LINE,
                                     (int32_t)lround(40 + tl / 20)};
        }
        if (tw > 0) {
            pts[n++] = (loc_point_t){(int32_t)lround(tw * cos(a)), (int32_t)lround(tw * sin(a)), LOC_PT_WALL,
                                     (int32_t)lround(40 + tw / 20)};
        }
    }
    return n;
}

/* A cloud 300 mm and 15 deg off round the truth, points only, the robot standing: no particle
 * is reset (points never reset), and the estimate comes within 60 mm and 3 deg of the truth in
 * the median of fifteen seeds, every one within 200 mm and 8 deg. One seed is a lottery: the truth
 * lies 2 sigma from the cloud's centre, and one run in four (of 300, with either normal deviate
 * localisation has drawn) ends more than 60 mm or 3 deg off, so the median is what is held. */
static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

#define PULL_SEEDS 15
static void test_points_pull_the_cloud_to_the_truth(void **state)
{
    (void)state;
    static const double truth[3][3] = {{-800, 300, 0.35}, {600, -900, 2.4}, {1200, 400, -1.2}};
    for (int c = 0; c < 3; c++) {
        double errs[PULL_SEEDS], dhs[PULL_SEEDS];
        for (int k = 0; k < PULL_SEEDS; k++) {
            loc_params_t prm;
            field_params(&prm);
            prm.seed = (uint64_t)(11 + c + 3 * k);
            assert_int_equal(loc_init(&g_loc, &prm), LOC_OK);
            const fix_pose_t start = {(int32_t)truth[c][0] + 200, (int32_t)truth[c][1] - 150,
                                      (bam_t)lround((truth[c][2] + 0.15) * BAM_PER_RAD)};
            loc_set_pose(&g_loc, &start, 150, (bam_t)lround(0.2 * BAM_PER_RAD));
            loc_point_t pts[LOC_MAX_POINTS];
            const size_t n = seen_points(truth[c][0], truth[c][1], truth[c][2], pts, LOC_MAX_POINTS);
            assert_true(n >= 6);
            const uint32_t age = g_loc.frames_since_obs;
            loc_sense_report_t rep;
            const fix_odo_t still = {0, 0, 0};
            for (int f = 0; f < 40; f++) {
                loc_predict(&g_loc, &still);
                assert_int_equal(loc_sense_points(&g_loc, NULL, 0, pts, n, &rep), LOC_OK);
                assert_int_equal(rep.reset_count, 0);
                assert_int_equal(rep.points_used, n);
            }
            assert_int_equal(g_loc.frames_since_obs, age + 40); /* points are no landmark */
            loc_estimate_t est;
            loc_estimate(&g_loc, &est);
            errs[k] = hypot(est.pose.x_mm - truth[c][0], est.pose.y_mm - truth[c][1]);
            const double dh = est.pose.heading_bam / BAM_PER_RAD - truth[c][2];
            dhs[k] = fabs(atan2(sin(dh), cos(dh))) * 180 / PI;
            if (errs[k] > 200 || dhs[k] > 8) {
                fail_msg("case %d seed %d (%zu points): %g mm, %g deg off", c, k, n, errs[k], dhs[k]);
            }
        }
        qsort(errs, PULL_SEEDS, sizeof errs[0], cmp_double);
        qsort(dhs, PULL_SEEDS, sizeof dhs[0], cmp_double);
        if (errs[PULL_SEEDS / 2] > 60 || dhs[PULL_SEEDS / 2] > 3) {
            fail_msg("case %d: median %g mm, %g deg off", c, errs[PULL_SEEDS / 2], dhs[PULL_SEEDS / 2]);
        }
    }
}

/* A cloud set by loc_set_pose has no rotations cached (trig_valid false): the first points
 * update computes them, and weighs as a cloud whose cache was filled by hand with
 * fix_sincos_q30 does, byte for byte. No report asked for: the same update. Nothing to sense:
 * the cloud is left as it was. */
static void test_points_without_a_motion_update(void **state)
{
    (void)state;
    loc_params_t prm;
    field_params(&prm);
    prm.seed = 5;
    assert_int_equal(loc_init(&g_loc, &prm), LOC_OK);
    const fix_pose_t start = {-600, 250, (bam_t)lround(0.4 * BAM_PER_RAD)};
    loc_set_pose(&g_loc, &start, 200, (bam_t)lround(0.2 * BAM_PER_RAD));
    assert_false(g_loc.trig_valid);
    memcpy(&g_copy, &g_loc, sizeof g_loc);
    for (uint32_t i = 0; i < g_copy.params.particle_count; i++) {
        fix_sincos_q30(g_copy.p.heading_bam[i], &g_copy.p.sin_q30[i], &g_copy.p.cos_q30[i]);
    }
    g_copy.trig_valid = true;
    loc_point_t pts[LOC_MAX_POINTS];
    const size_t n = seen_points(-700, 300, 0.35, pts, LOC_MAX_POINTS);
    assert_true(n >= 6);
    assert_int_equal(loc_sense_points(&g_loc, NULL, 0, pts, n, NULL), LOC_OK);
    loc_sense_report_t rep;
    assert_int_equal(loc_sense_points(&g_copy, NULL, 0, pts, n, &rep), LOC_OK);
    assert_int_equal(rep.points_used, n);
    assert_true(g_loc.trig_valid);
    assert_memory_equal(&g_loc.p, &g_copy.p, sizeof g_loc.p);
    assert_memory_equal(&g_loc.rng, &g_copy.rng, sizeof g_loc.rng);
    memcpy(&g_copy, &g_loc, sizeof g_loc);
    assert_int_equal(loc_sense_points(&g_loc, NULL, 0, NULL, 0, NULL), LOC_OK);
    assert_memory_equal(&g_copy, &g_loc, sizeof g_loc);
}

/* Radial vision's objects as points: a stripe's middle, a wall's foot, the range, the noise. */
static void test_points_from_radial(void **state)
{
    (void)state;
    loc_params_t prm;
    field_params(&prm);
    static rad_out_t rad;
    memset(&rad, 0, sizeof rad);
    rad.line_count = 2;
    rad.lines[0].object_count = 2;
    rad.lines[0].objects[0] = (rad_object_t){
        .type = RAD_STRIPE, .distance_mm = 1000, .x_mm = 600, .y_mm = 800, .far_mm = 1100};
    rad.lines[0].objects[1] = (rad_object_t){.type = RAD_WALL, .distance_mm = 3600, .x_mm = 0, .y_mm = 3600};
    rad.lines[1].object_count = 2;
    rad.lines[1].objects[0] = (rad_object_t){.type = RAD_RED_ROBOT, .distance_mm = 300, .x_mm = 300, .y_mm = 0};
    rad.lines[1].objects[1] = (rad_object_t){.type = RAD_WALL, .distance_mm = 500, .x_mm = 400, .y_mm = -300};
    loc_point_t pts[LOC_MAX_POINTS];
    const size_t n = loc_points_from_radial(&prm.points, &rad, pts, LOC_MAX_POINTS);
    assert_int_equal(n, 2); /* the wall at 3.6 m is beyond max_range_mm (3.5 m), the robot no point */
    /* The stripe's white spans 1000..1100 mm along the ray: its middle at 1050 mm. */
    assert_int_equal(pts[0].kind, LOC_PT_LINE);
    assert_int_equal(pts[0].x_mm, 630);
    assert_int_equal(pts[0].y_mm, 840);
    /* sigma = sigma0 + distance * per_mm (loc.h), to the mm */
    const double per_mm = prm.points.sigma_per_mm_q16 / 65536.0;
    assert_true(fabs(pts[0].sigma_mm - (prm.points.sigma0_mm + 1000 * per_mm)) <= 1.0);
    assert_int_equal(pts[1].kind, LOC_PT_WALL);
    assert_int_equal(pts[1].x_mm, 400);
    assert_int_equal(pts[1].y_mm, -300);
    assert_true(fabs(pts[1].sigma_mm - (prm.points.sigma0_mm + 500 * per_mm)) <= 1.0);
    /* 30 lines with a stripe each: 16 points, evenly over them, first and in order. */
    rad.line_count = 30;
    for (int l = 0; l < 30; l++) {
        rad.lines[l].object_count = 1;
        rad.lines[l].objects[0] = (rad_object_t){
            .type = RAD_STRIPE, .distance_mm = 500 + l, .x_mm = 500 + l, .far_mm = -1};
    }
    const size_t m = loc_points_from_radial(&prm.points, &rad, pts, LOC_MAX_POINTS);
    assert_int_equal(m, LOC_MAX_POINTS);
    assert_int_equal(pts[0].x_mm, 500);
    for (size_t k = 1; k < m; k++) {
        assert_true(pts[k].x_mm > pts[k - 1].x_mm && pts[k].x_mm - pts[k - 1].x_mm <= 2);
    }
    assert_true(pts[m - 1].x_mm >= 500 + 27);
    assert_int_equal(loc_points_from_radial(&prm.points, NULL, pts, LOC_MAX_POINTS), 0);
}

/* Bad points are refused whole: nothing in the filter changes. */
static void test_bad_points_change_nothing(void **state)
{
    (void)state;
    loc_params_t prm;
    field_params(&prm);
    assert_int_equal(loc_init(&g_loc, &prm), LOC_OK);
    memcpy(&g_copy, &g_loc, sizeof g_loc);
    loc_point_t pts[LOC_MAX_POINTS + 1];
    for (size_t k = 0; k <= LOC_MAX_POINTS; k++) {
        pts[k] = (loc_point_t){1000, 0, LOC_PT_LINE, 50};
    }
    loc_sense_report_t rep;
    assert_int_equal(loc_sense_points(&g_loc, NULL, 0, pts, LOC_MAX_POINTS + 1, &rep), LOC_ERR_ARG);
    assert_int_equal(loc_sense_points(&g_loc, NULL, 0, NULL, 3, &rep), LOC_ERR_ARG);
    pts[2].kind = LOC_PT_KINDS;
    assert_int_equal(loc_sense_points(&g_loc, NULL, 0, pts, 4, &rep), LOC_ERR_ARG);
    pts[2].kind = LOC_PT_WALL;
    pts[3].sigma_mm = 0;
    assert_int_equal(loc_sense_points(&g_loc, NULL, 0, pts, 4, &rep), LOC_ERR_ARG);
    pts[3].sigma_mm = 50;
    pts[1].x_mm = 1 << 20;
    assert_int_equal(loc_sense_points(&g_loc, NULL, 0, pts, 4, &rep), LOC_ERR_ARG);
    assert_memory_equal(&g_copy, &g_loc, sizeof g_loc);
    /* Parameters that cannot work are refused by loc_init. */
    prm.points.floor_exp_q16 = 0;
    assert_int_equal(loc_init(&g_loc, &prm), LOC_ERR_ARG);
    field_params(&prm);
    prm.field_half_length_mm = 2600; /* the field would not fit the maps */
    assert_int_equal(loc_init(&g_loc, &prm), LOC_ERR_ARG);
}

/* Contact adds contact_trans_mm to the translation sigma and contact_rot_bam to the turn's
 * (loc.h): the particles' spread after one still frame, against those sums. */
static void test_contact_widens_the_motion(void **state)
{
    (void)state;
    loc_params_t prm;
    loc_default_params(&prm);
    prm.particle_count = LOC_MAX_PARTICLES;
    prm.landmark_count = 1;
    assert_int_equal(loc_init(&g_loc, &prm), LOC_OK);
    const fix_pose_t at = {0, 0, 0};
    const fix_odo_t still = {0, 0, 0};
    for (int contact = 0; contact <= 1; contact++) {
        loc_set_pose(&g_loc, &at, 0, 0);
        loc_predict_contact(&g_loc, &still, contact != 0);
        double sx = 0, sh = 0;
        for (int i = 0; i < LOC_MAX_PARTICLES; i++) {
            sx += (double)g_loc.p.x_mm[i] * g_loc.p.x_mm[i];
            sh += (double)g_loc.p.heading_bam[i] * g_loc.p.heading_bam[i];
        }
        const double want_t = prm.trans_fixed_mm + (contact ? prm.contact_trans_mm : 0);
        const double want_r = prm.rot_fixed_bam + (contact ? prm.contact_rot_bam : 0);
        const double st = sqrt(sx / LOC_MAX_PARTICLES), sr = sqrt(sh / LOC_MAX_PARTICLES);
        /* 512 samples: the sample sigma is within 15 % (over 4 standard errors); the fixed
         * 2 mm sigma also carries up to 0.5 mm of rounding. */
        assert_true(fabs(st - want_t) <= 0.15 * want_t + 0.5);
        assert_true(fabs(sr - want_r) <= 0.15 * want_r);
    }
}

/* Every parameter out of its range is refused by loc_init, one at a time (loc.h's ranges), and
 * a field with no lines, no circle and no walls gives maps of "far" (255 units) everywhere. */
static void test_params_out_of_range_refused(void **state)
{
    (void)state;
    loc_params_t good;
    field_params(&good);
    assert_int_equal(loc_init(&g_loc, &good), LOC_OK);
    for (int c = 0; c < 21; c++) {
        loc_params_t q = good;
        switch (c) {
        case 0:
            q.particle_count = 0;
            break;
        case 1:
            q.particle_count = LOC_MAX_PARTICLES + 1;
            break;
        case 2:
            q.landmark_count = 0;
            break;
        case 3:
            q.landmark_count = LOC_MAX_LANDMARKS + 1;
            break;
        case 4:
            q.field_half_length_mm = 0;
            break;
        case 5:
            q.field_half_width_mm = 0;
            break;
        case 6:
            q.reset_threshold_q16 = 0;
            break;
        case 7:
            q.distance_outlier_exp_q16 = 0;
            break;
        case 8:
            q.weak_gain_q16 = 0;
            break;
        case 9:
            q.weak_gain_q16 = 65537;
            break;
        case 10:
            q.max_reset_q16 = -1;
            break;
        case 11:
            q.max_reset_q16 = 65537;
            break;
        case 12:
            q.points.line_count = LOC_MAX_SEGMENTS + 1;
            break;
        case 13:
            q.points.wall_count = LOC_MAX_SEGMENTS + 1;
            break;
        case 14:
            q.points.sigma0_mm = 0;
            break;
        case 15:
            q.points.sigma_per_mm_q16 = -1;
            break;
        case 16:
            q.points.floor_exp_q16 = 65 * 65536;
            break;
        case 17:
            q.points.min_range_mm = -1;
            break;
        case 18:
            q.points.max_range_mm = q.points.min_range_mm - 1;
            break;
        case 19:
            q.field_half_width_mm = 1920;
            break; /* wider than the maps */
        default:
            q.outlier_exp_q16 = 0;
            break;
        }
        if (loc_init(&g_loc, &q) != LOC_ERR_ARG) {
            fail_msg("case %d accepted", c);
        }
    }
    /* Out-of-range points, one field at a time. */
    assert_int_equal(loc_init(&g_loc, &good), LOC_OK);
    loc_sense_report_t rep;
    const loc_point_t ok = {800, 100, LOC_PT_LINE, 50};
    for (int c = 0; c < 6; c++) {
        loc_point_t b = ok;
        switch (c) {
        case 0:
            b.sigma_mm = (1 << 13) + 1;
            break;
        case 1:
            b.x_mm = -(1 << 16) - 1;
            break;
        case 2:
            b.y_mm = (1 << 16) + 1;
            break;
        case 3:
            b.y_mm = -(1 << 16) - 1;
            break;
        case 4:
            b.sigma_mm = -5;
            break;
        default:
            b.kind = 200;
            break;
        }
        if (loc_sense_points(&g_loc, NULL, 0, &b, 1, &rep) != LOC_ERR_ARG) {
            fail_msg("point case %d accepted", c);
        }
    }
    /* Points off (effective 0): a frame of points changes nothing and reports none used. */
    loc_params_t off = good;
    off.points.effective = 0;
    assert_int_equal(loc_init(&g_loc, &off), LOC_OK);
    memcpy(&g_copy, &g_loc, sizeof g_loc);
    assert_int_equal(loc_sense_points(&g_loc, NULL, 0, &ok, 1, &rep), LOC_OK);
    assert_int_equal(rep.points_used, 0);
    assert_memory_equal(&g_copy, &g_loc, sizeof g_loc);
    /* An empty field: nothing to be near. */
    static field_t empty;
    memcpy(&empty, &field_2004, sizeof empty);
    empty.line_count = 0;
    empty.center_circle_radius_mm = 0;
    loc_params_t e = good;
    loc_points_from_field(&e.points, &empty);
    e.points.wall_count = 0;
    assert_int_equal(loc_init(&g_loc, &e), LOC_OK);
    assert_int_equal(loc_map_distance_mm(&g_loc, LOC_PT_LINE, 0, 0), 255 * LOC_MAP_UNIT_MM);
    assert_int_equal(loc_map_distance_mm(&g_loc, LOC_PT_WALL, 2100, 1350), 255 * LOC_MAP_UNIT_MM);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_map_matches_geometry),
        cmocka_unit_test(test_exponent_matches_formula),
        cmocka_unit_test(test_exponent_bit_exact),
        cmocka_unit_test(test_points_pull_the_cloud_to_the_truth),
        cmocka_unit_test(test_points_without_a_motion_update),
        cmocka_unit_test(test_points_from_radial),
        cmocka_unit_test(test_bad_points_change_nothing),
        cmocka_unit_test(test_contact_widens_the_motion),
        cmocka_unit_test(test_params_out_of_range_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
