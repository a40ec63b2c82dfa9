/*
 * test_lm_query.c - local model queries (report 2.2) against tests/ref/ref_lm: result sets of
 * the tree query equal a brute-force scan with the same integer rule, the integer rule equals
 * the true rectangle outside the documented 0.75 mm band, egocentric positions equal double geometry,
 * obstacle probabilities equal a double recomputation within the documented bound, and the
 * separator matches a brute-force search over the same k directions.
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
#include "ref/ref_lm.h"

#define NPTS_MAX 20000
static lm_t lm;
static lm_hit_t hits[LM_MAX_POINTS];
static ref_lm_pt_t pts[NPTS_MAX];
static size_t npts;
static uint8_t in_tree[NPTS_MAX];
static bool obst_table[LM_TYPE_COUNT];

static int32_t rnd(fix_rng_t *r, int32_t lo, int32_t hi)
{
    return lo + (int32_t)fix_rng_range(r, (uint32_t)(hi - lo + 1));
}

static void setup_model(void)
{
    lm_params_t p = lm_params_default();
    assert_int_equal(lm_init(&lm, &p), LM_OK);
    npts = 0;
    for (int i = 0; i < LM_TYPE_COUNT; i++) {
        obst_table[i] = lm_type_is_obstacle((lm_type_t)i);
    }
}

static void add_point(int32_t x, int32_t y, lm_type_t type, int64_t t, uint32_t frame)
{
    lm_obs_t o = {x, y, type};
    assert_int_equal(lm_insert(&lm, &o, t, frame), LM_OK);
    pts[npts] = (ref_lm_pt_t){x, y, t, frame, (int)type, (uint32_t)npts};
    npts++;
}

static void ref_frame(const lm_rect_t *r, ref_lm_pose_t *rp, ref_lm_rect_t *rr, ref_lm_trig_t *tr)
{
    *rp = (ref_lm_pose_t){lm.pose.x_mm, lm.pose.y_mm, lm.pose.heading_bam};
    *rr = (ref_lm_rect_t){r->cx_mm, r->cy_mm, r->width_mm, r->height_mm, r->heading_bam};
    fix_sincos_q30(lm.pose.heading_bam, &tr->rs, &tr->rc);
    fix_sincos_q30(fix_bam_wrap(lm.pose.heading_bam + r->heading_bam), &tr->s, &tr->c);
}

/* The obstacle query on r against the double-precision reference over pts: counts exact,
 * weights and probabilities within the reference's documented bounds. */
static void check_obstacle_vs_ref(const lm_rect_t *r, int32_t horizon_us, lm_obstacle_t *ob, ref_lm_obstacle_t *ref)
{
    assert_int_equal(lm_obstacle_query(&lm, r, ob), LM_OK);
    ref_lm_pose_t rp;
    ref_lm_rect_t rr;
    ref_lm_trig_t tr;
    ref_frame(r, &rp, &rr, &tr);
    ref_lm_obstacle(pts, npts, &rp, &rr, &tr, lm.g.now_us, horizon_us, obst_table, LM_TYPE_COUNT, LM_TYPE_CLEAR,
                    lm.g.last_frame_id, LM_OBS_FRAMES, ref);
    assert_int_equal(ob->n_used, ref->n_used);
    assert_int_equal(ob->n_clear_ignored, ref->n_clear_ignored);
    assert_int_equal(ob->frames_overflow, ref->untracked);
    assert_true(fabs(ob->total_weight_q16 / 65536.0 - ref->total_w) <= ref->total_bound + 1e-9);
    if (ref->n_used == 0) {
        return;
    }
    for (int i = 0; i < LM_TYPE_COUNT; i++) {
        assert_true(fabs(ob->type_prob_q16[i] / 65536.0 - ref->type_prob[i]) <= ref->type_bound[i]);
    }
    assert_true(fabs(ob->obstacle_prob_q16 / 65536.0 - ref->obstacle_prob) <= ref->obstacle_bound);
}

/* Tree query == brute force (same integer rule), == the true rectangle outside the band,
 * egocentric positions within 0.5 mm (+ Q30 error) of double geometry. */
static void check_rect(const lm_rect_t *r, size_t *band_hits)
{
    ref_lm_pose_t rp;
    ref_lm_rect_t rr;
    ref_lm_trig_t tr;
    ref_frame(r, &rp, &rr, &tr);
    size_t n = 0;
    assert_int_equal(lm_query_rect(&lm, r, hits, LM_MAX_POINTS, &n), LM_OK);
    memset(in_tree, 0, npts);
    for (size_t i = 0; i < n; i++) {
        uint32_t s = hits[i].serial;
        assert_true(s < npts);
        assert_int_equal(in_tree[s], 0); /* no duplicates */
        in_tree[s] = 1;
        assert_int_equal(hits[i].type, pts[s].type);
        assert_int_equal(hits[i].frame_id, pts[s].frame_id);
        assert_int_equal(hits[i].t_us, pts[s].t_us);
        double ex, ey;
        ref_lm_ego(&rp, pts[s].x_mm, pts[s].y_mm, &ex, &ey);
        assert_true(fabs(hits[i].ego_x_mm - ex) <= 0.5 + 1e-3);
        assert_true(fabs(hits[i].ego_y_mm - ey) <= 0.5 + 1e-3);
    }
    size_t want = 0;
    for (size_t s = 0; s < npts; s++) {
        bool exact = ref_lm_inside_exact(&rp, &rr, &tr, pts[s].x_mm, pts[s].y_mm);
        assert_int_equal(in_tree[s], exact);
        want += exact;
        int d = ref_lm_inside_double(&rp, &rr, pts[s].x_mm, pts[s].y_mm, 0.75);
        if (d >= 0) {
            assert_int_equal(d, exact);
        } else {
            (*band_hits)++;
        }
    }
    assert_int_equal(n, want);
}

static void test_rect_random_clouds(void **state)
{
    (void)state;
    fix_rng_t rng;
    fix_rng_seed(&rng, 2004u);
    size_t band = 0, total_hits = 0;
    for (int cloud = 0; cloud < 6; cloud++) {
        setup_model();
        int n = cloud < 3 ? 2000 : 6000;
        for (int i = 0; i < n; i++) {
            int32_t x, y;
            if (i % 4 == 0) { /* clusters and exact duplicates */
                x = rnd(&rng, -20, 20) * 50;
                y = rnd(&rng, -20, 20) * 50;
            } else {
                x = rnd(&rng, -4000, 4000);
                y = rnd(&rng, -4000, 4000);
            }
            add_point(x, y, (lm_type_t)rnd(&rng, 0, LM_TYPE_COUNT - 1), 0, (uint32_t)i);
        }
        for (int q = 0; q < 30; q++) {
            fix_pose_t pose = {rnd(&rng, -2000, 2000), rnd(&rng, -2000, 2000), rnd(&rng, -32768, 32767)};
            lm_rect_t r = {rnd(&rng, -3000, 3000), rnd(&rng, -3000, 3000), rnd(&rng, 1, 4000), rnd(&rng, 1, 4000),
                           rnd(&rng, -32768, 32767)};
            if (q % 3 == 0) {
                /* Axis-aligned in the odometric frame with edges on the 50 mm grid: many
                 * points lie exactly on the boundary (closed rule: they are inside). */
                pose.heading_bam = 16384 * rnd(&rng, 0, 3);
                pose.x_mm = 50 * rnd(&rng, -10, 10);
                pose.y_mm = 50 * rnd(&rng, -10, 10);
                r.heading_bam = 16384 * rnd(&rng, 0, 3);
                r.cx_mm = 50 * rnd(&rng, -10, 10);
                r.cy_mm = 50 * rnd(&rng, -10, 10);
                r.width_mm = 100 * rnd(&rng, 1, 10);
                r.height_mm = 100 * rnd(&rng, 1, 10);
            }
            assert_int_equal(lm_set_pose(&lm, &pose), LM_OK);
            check_rect(&r, &band);
            size_t nn = 0;
            assert_int_equal(lm_query_rect(&lm, &r, NULL, 0, &nn), LM_OK);
            total_hits += nn;
        }
    }
    assert_true(total_hits > 5000); /* the rectangles did find points */
    assert_true(band > 0);          /* and boundary cases were exercised */
}

/* Truncated output: the count is the full count, the first max_hits hits are written. */
static void test_rect_truncation(void **state)
{
    (void)state;
    setup_model();
    for (int i = 0; i < 50; i++) {
        add_point(i * 10, 0, LM_TYPE_WALL, 0, 0u);
    }
    lm_rect_t r = {245, 0, 600, 10, 0};
    size_t n = 0;
    memset(hits, 0xA5, sizeof hits[0] * 12);
    assert_int_equal(lm_query_rect(&lm, &r, hits, 10, &n), LM_OK);
    assert_int_equal(n, 50);
    uint8_t pattern[sizeof hits[0]];
    memset(pattern, 0xA5, sizeof pattern);
    assert_memory_equal(&hits[10], pattern, sizeof pattern); /* nothing beyond max_hits */
}

/* Robot motion: egocentric answers follow the geometry (computed by hand). */
static void test_motion_changes_ego(void **state)
{
    (void)state;
    setup_model();
    add_point(1000, 0, LM_TYPE_RED_ROBOT, 0, 0u);
    lm_rect_t ahead = {500, 0, 1000, 200, 0}; /* in front of the robot, 0..1000 mm */
    size_t n = 0;
    assert_int_equal(lm_query_rect(&lm, &ahead, hits, 4, &n), LM_OK);
    assert_int_equal(n, 1);
    assert_int_equal(hits[0].ego_x_mm, 1000);
    assert_int_equal(hits[0].ego_y_mm, 0);
    fix_odo_t fwd = {300, 0, 0};
    assert_int_equal(lm_move(&lm, &fwd), LM_OK);
    assert_int_equal(lm_query_rect(&lm, &ahead, hits, 4, &n), LM_OK);
    assert_int_equal(n, 1);
    assert_int_equal(hits[0].ego_x_mm, 700);
    fix_odo_t left = {0, 0, 16384}; /* turn left 90 deg: the point is now on the right */
    assert_int_equal(lm_move(&lm, &left), LM_OK);
    assert_int_equal(lm_query_rect(&lm, &ahead, hits, 4, &n), LM_OK);
    assert_int_equal(n, 0);
    lm_rect_t right = {0, -700, 100, 100, 0};
    assert_int_equal(lm_query_rect(&lm, &right, hits, 4, &n), LM_OK);
    assert_int_equal(n, 1);
    assert_int_equal(hits[0].ego_x_mm, 0);
    assert_int_equal(hits[0].ego_y_mm, -700);
    /* Forward 200 mm along the new heading (odometric +y): robot at (300, 200). */
    fix_odo_t fwd2 = {200, 0, 0};
    assert_int_equal(lm_move(&lm, &fwd2), LM_OK);
    assert_int_equal(lm.pose.x_mm, 300);
    assert_int_equal(lm.pose.y_mm, 200);
    lm_rect_t r2 = {-200, -700, 10, 10, 0};
    assert_int_equal(lm_query_rect(&lm, &r2, hits, 4, &n), LM_OK);
    assert_int_equal(n, 1);
    assert_int_equal(hits[0].ego_x_mm, -200);
    assert_int_equal(hits[0].ego_y_mm, -700);
    /* The same through lm_update: egocentric points go in where the robot now stands. */
    lm_obs_t seen = {100, 0, LM_TYPE_BALL};
    lm_in_t in = {10, {0, 0, 0}, 1u, &seen, 1};
    assert_int_equal(lm_update(&lm, &in, NULL), LM_OK);
    lm_rect_t r3 = {100, 0, 4, 4, 0};
    assert_int_equal(lm_query_rect(&lm, &r3, hits, 4, &n), LM_OK);
    assert_int_equal(n, 1);
    assert_int_equal(hits[0].type, LM_TYPE_BALL);
    assert_int_equal(lm.points[1].x_mm, 300); /* odometric: (300, 200) + R(90) (100, 0) */
    assert_int_equal(lm.points[1].y_mm, 300);
}

/* The reference keeps exactly what the model stores: generations start at t0 + m L (no gap
 * in the inserts), the newest is m_now, and 4 are kept; the model must hold that many. */
static void keep_stored(int64_t t0)
{
    int64_t L = lm.params.gen_lifetime_us, m_now = (lm.g.now_us - t0) / L;
    size_t k = 0;
    for (size_t i = 0; i < npts; i++) {
        if ((pts[i].t_us - t0) / L >= m_now - 3) {
            pts[k++] = pts[i];
        }
    }
    npts = k;
    assert_int_equal(lm_point_count(&lm), npts);
}

/* Points over 3.6 s, 30 frames a second, mixed types; the reference sees exactly the stored
 * ones (generation arithmetic: start t0 + m L, 4 kept). */
static void fill_timed(fix_rng_t *rng, int64_t t0, int n_frames, int per_frame, int spread_mm)
{
    setup_model();
    for (int f = 0; f < n_frames; f++) {
        int64_t t = t0 + (int64_t)f * 33333;
        int32_t ox = rnd(rng, -spread_mm, spread_mm), oy = rnd(rng, -spread_mm, spread_mm);
        for (int i = 0; i < per_frame; i++) {
            /* a scan line: clear points, then maybe an obstacle behind them */
            lm_type_t ty = i < per_frame / 2 ? LM_TYPE_CLEAR : (lm_type_t)rnd(rng, 0, LM_TYPE_COUNT - 1);
            add_point(ox + rnd(rng, -300, 300), oy + rnd(rng, -300, 300), ty, t, (uint32_t)(1000 + f));
        }
    }
    keep_stored(t0);
}

static void test_obstacle_vs_double(void **state)
{
    (void)state;
    fix_rng_t rng;
    fix_rng_seed(&rng, 42u);
    unsigned n_ignored = 0, n_verdicts[3] = {0, 0, 0};
    for (int round = 0; round < 4; round++) {
        fill_timed(&rng, 5000000 + round * 777, 110, 12, 1500);
        for (int q = 0; q < 50; q++) {
            fix_pose_t pose = {rnd(&rng, -1000, 1000), rnd(&rng, -1000, 1000), rnd(&rng, -32768, 32767)};
            assert_int_equal(lm_set_pose(&lm, &pose), LM_OK);
            lm_rect_t r = {rnd(&rng, -1500, 1500), rnd(&rng, -1500, 1500), rnd(&rng, 50, 1500), rnd(&rng, 50, 1500),
                           rnd(&rng, -32768, 32767)};
            lm_obstacle_t ob;
            ref_lm_obstacle_t ref;
            check_obstacle_vs_ref(&r, lm.params.horizon_us, &ob, &ref);
            assert_false(ob.frames_overflow); /* 3 s at 30 fps: inside the window */
            n_ignored += ob.n_clear_ignored;
            if (ref.n_used == 0) {
                assert_int_equal(ob.verdict, LM_UNKNOWN);
                assert_int_equal(ob.total_weight_q16, 0);
                n_verdicts[0]++;
                continue;
            }
            /* The verdict follows the documented rule on the firmware's own numbers. */
            lm_verdict_t v = ob.total_weight_q16 < lm.params.min_weight_q16             ? LM_UNKNOWN
                             : ob.obstacle_prob_q16 >= lm.params.obstacle_threshold_q16 ? LM_OBSTACLE
                                                                                        : LM_FREE;
            assert_int_equal(ob.verdict, v);
            n_verdicts[v]++;
        }
    }
    assert_true(n_ignored > 0);
    assert_true(n_verdicts[0] > 0 && n_verdicts[1] > 0 && n_verdicts[2] > 0);
}

/* Long generations (9.5 s: ten weight epochs of 2^20 us) and the longest horizon (10 s):
 * multipliers of epochs whose end is still ahead (> 1), ages up to the horizon inside one
 * generation (per-point horizon test), weights near 0.1^10; against the double reference. */
static void test_obstacle_long_generations(void **state)
{
    (void)state;
    fix_rng_t rng;
    fix_rng_seed(&rng, 4242u);
    lm_params_t p = lm_params_default();
    p.gen_lifetime_us = 9500000;
    p.horizon_us = 10000000;
    unsigned checked = 0;
    for (int round = 0; round < 3; round++) {
        setup_model();
        assert_int_equal(lm_init(&lm, &p), LM_OK);
        int64_t t0 = 2000000 + round * 123457;
        for (int f = 0; f < 400; f++) { /* 400 frames over 13.3 s */
            int64_t t = t0 + (int64_t)f * 33333;
            for (int i = 0; i < 6; i++) {
                lm_type_t ty = i < 3 ? LM_TYPE_CLEAR : (lm_type_t)rnd(&rng, 0, LM_TYPE_COUNT - 1);
                add_point(rnd(&rng, -600, 600), rnd(&rng, -600, 600), ty, t, (uint32_t)(7 + f));
            }
        }
        keep_stored(t0);
        for (int q = 0; q < 40; q++) {
            lm_rect_t r = {rnd(&rng, -400, 400), rnd(&rng, -400, 400), rnd(&rng, 50, 1200), rnd(&rng, 50, 1200),
                           rnd(&rng, -32768, 32767)};
            lm_obstacle_t ob;
            ref_lm_obstacle_t ref;
            check_obstacle_vs_ref(&r, p.horizon_us, &ob, &ref);
            if (ref.n_used == 0) {
                continue;
            }
            checked++;
        }
    }
    assert_true(checked > 60);
}

/* Hand-computed case: one fresh wall point and one clear point 1 s old from another frame,
 * a clear point of the wall's frame (ignored), one 3.5 s old (beyond the horizon). */
static void test_obstacle_by_hand(void **state)
{
    (void)state;
    setup_model();
    lm_params_t p = lm_params_default();
    p.gen_lifetime_us = 5000000; /* keep everything stored; the horizon must do the ignoring */
    assert_int_equal(lm_init(&lm, &p), LM_OK);
    lm_obs_t old = {100, 0, LM_TYPE_WALL}, clr = {110, 0, LM_TYPE_CLEAR};
    lm_obs_t wall = {120, 0, LM_TYPE_WALL}, shadow = {90, 0, LM_TYPE_CLEAR};
    assert_int_equal(lm_insert(&lm, &old, 0, 1u), LM_OK);
    assert_int_equal(lm_insert(&lm, &clr, 2500000, 2u), LM_OK);
    assert_int_equal(lm_insert(&lm, &shadow, 3500000, 3u), LM_OK);
    assert_int_equal(lm_insert(&lm, &wall, 3500000, 3u), LM_OK);
    lm_rect_t r = {100, 0, 100, 100, 0};
    lm_obstacle_t ob;
    assert_int_equal(lm_obstacle_query(&lm, &r, &ob), LM_OK);
    /* weights 1 (wall) and 0.1 (clear, 1 s): obstacle 1/1.1 = 0.90909 */
    assert_int_equal(ob.n_used, 2);
    assert_int_equal(ob.n_clear_ignored, 1);
    assert_int_equal(ob.total_weight_q16, 65536 + 6554);
    assert_true(abs(ob.obstacle_prob_q16 - 59578) <= 1); /* 65536 / 1.1 */
    assert_int_equal(ob.obstacle_prob_q16, ob.type_prob_q16[LM_TYPE_WALL]);
    assert_int_equal(ob.verdict, LM_OBSTACLE);
    /* A bigger minimum weight makes it unknown. */
    lm.params.min_weight_q16 = 2 * FIX_ONE;
    assert_int_equal(lm_obstacle_query(&lm, &r, &ob), LM_OK);
    assert_int_equal(ob.verdict, LM_UNKNOWN);
    /* Empty rectangle: unknown, zero weight. */
    lm_rect_t empty = {-500, 0, 100, 100, 0};
    assert_int_equal(lm_obstacle_query(&lm, &empty, &ob), LM_OK);
    assert_int_equal(ob.total_weight_q16, 0);
    assert_int_equal(ob.verdict, LM_UNKNOWN);
}

/* Frame ids older than the LM_OBS_FRAMES window of the newest insert: flagged, their clear
 * points count and their obstacle points shadow nothing (documented), while a tracked frame's
 * obstacle still shadows its clear points; ids wrap modulo 2^32. */
static void test_obstacle_frame_window(void **state)
{
    (void)state;
    const uint32_t base[] = {0u, 0xFFFFFF00u}; /* the second run crosses the 2^32 wrap */
    for (size_t run = 0; run < 2; run++) {
        setup_model();
        int nf = (int)LM_OBS_FRAMES + 40;
        for (int f = 0; f < nf; f++) {
            add_point(f % 50, f / 50, LM_TYPE_CLEAR, (int64_t)f * 1000, base[run] + (uint32_t)f);
        }
        /* An obstacle in the oldest frame (untracked) and one in the newest (tracked). */
        add_point(1, 0, LM_TYPE_WALL, (int64_t)nf * 1000, base[run]);
        add_point(2, 0, LM_TYPE_WALL, (int64_t)nf * 1000, base[run] + (uint32_t)nf - 1u);
        lm_rect_t r = {25, 5, 60, 20, 0};
        lm_obstacle_t ob;
        assert_int_equal(lm_obstacle_query(&lm, &r, &ob), LM_OK);
        assert_true(ob.frames_overflow);
        assert_int_equal(ob.n_clear_ignored, 1); /* the newest frame's one clear point */
        assert_int_equal(ob.n_used, nf - 1 + 2);
        ref_lm_pose_t rp;
        ref_lm_rect_t rr;
        ref_lm_trig_t tr;
        ref_frame(&r, &rp, &rr, &tr);
        ref_lm_obstacle_t ref;
        ref_lm_obstacle(pts, npts, &rp, &rr, &tr, lm.g.now_us, lm.params.horizon_us, obst_table, LM_TYPE_COUNT,
                        LM_TYPE_CLEAR, lm.g.last_frame_id, LM_OBS_FRAMES, &ref);
        assert_true(ref.untracked);
        assert_int_equal(ob.n_used, ref.n_used);
        assert_int_equal(ob.n_clear_ignored, ref.n_clear_ignored);
        for (int i = 0; i < LM_TYPE_COUNT; i++) {
            assert_true(fabs(ob.type_prob_q16[i] / 65536.0 - ref.type_prob[i]) <= ref.type_bound[i]);
        }
        /* Exactly the window: the frame LM_OBS_FRAMES - 1 below the newest is still tracked. */
        setup_model();
        add_point(0, 0, LM_TYPE_CLEAR, 0, base[run] + 5u);
        add_point(1, 0, LM_TYPE_WALL, 0, base[run] + 5u);
        add_point(2, 0, LM_TYPE_BALL, 1000, base[run] + 5u + LM_OBS_FRAMES - 1u);
        assert_int_equal(lm_obstacle_query(&lm, &r, &ob), LM_OK);
        assert_false(ob.frames_overflow);
        assert_int_equal(ob.n_clear_ignored, 1);
        add_point(3, 0, LM_TYPE_BALL, 2000, base[run] + 5u + LM_OBS_FRAMES); /* now it is not */
        assert_int_equal(lm_obstacle_query(&lm, &r, &ob), LM_OK);
        assert_true(ob.frames_overflow);
        assert_int_equal(ob.n_clear_ignored, 0);
        assert_int_equal(ob.n_used, 4);
    }
}

static void test_separator_vs_brute(void **state)
{
    (void)state;
    fix_rng_t rng;
    fix_rng_seed(&rng, 77u);
    unsigned found = 0;
    for (int round = 0; round < 3; round++) {
        fill_timed(&rng, 100000, 100, 8, 1200);
        for (int q = 0; q < 70; q++) {
            fix_pose_t pose = {rnd(&rng, -800, 800), rnd(&rng, -800, 800), rnd(&rng, -32768, 32767)};
            assert_int_equal(lm_set_pose(&lm, &pose), LM_OK);
            lm.params.sep_dirs = (uint32_t)rnd(&rng, 1, (int32_t)LM_MAX_DIRS);
            lm_rect_t r = {rnd(&rng, -1000, 1500), rnd(&rng, -1200, 1200), rnd(&rng, 100, 1500), rnd(&rng, 100, 1500),
                           rnd(&rng, -32768, 32767)};
            lm_sep_t sp;
            assert_int_equal(lm_separator_query(&lm, &r, &sp), LM_OK);
            ref_lm_pose_t rp;
            ref_lm_rect_t rr;
            ref_lm_trig_t tr;
            ref_frame(&r, &rp, &rr, &tr);
            ref_lm_sep_t ref;
            ref_lm_separator(pts, npts, &rp, &rr, &tr, lm.g.now_us, lm.params.horizon_us, obst_table,
                             lm.params.sep_dirs, &ref);
            assert_int_equal(sp.found, ref.found);
            assert_int_equal(sp.n_obstacles, ref.n_obstacles);
            if (!ref.found) {
                assert_int_equal(sp.free_fraction_q16, FIX_ONE);
                continue;
            }
            found++;
            unsigned j = sp.dir_index;
            double a = (double)sp.normal_bam * (2.0 * 3.14159265358979323846 / 65536.0);
            /* Every obstacle point of the rectangle is on the far side of the line. */
            for (size_t i = 0; i < npts; i++) {
                int64_t age = lm.g.now_us - pts[i].t_us;
                if (!obst_table[pts[i].type] || age > lm.params.horizon_us ||
                    !ref_lm_inside_exact(&rp, &rr, &tr, pts[i].x_mm, pts[i].y_mm)) {
                    continue;
                }
                double ex, ey;
                ref_lm_ego(&rp, pts[i].x_mm, pts[i].y_mm, &ex, &ey);
                assert_true(cos(a) * ex + sin(a) * ey >= sp.dist_mm);
            }
            /* Conservative by at most 2.13 mm; the same direction as the brute force unless
             * another is within 0.5 mm of the best free-side offset. */
            assert_true(sp.dist_mm <= ref.d[j] && sp.dist_mm >= ref.d[j] - 2.13);
            if (ref.best_s - ref.second_s > 0.5) {
                assert_int_equal(j, ref.best);
            } else {
                double sj = ref.d[j] - (cos(a) * r.cx_mm + sin(a) * r.cy_mm);
                assert_true(sj >= ref.best_s - 0.5);
            }
            assert_true(fabs(sp.free_fraction_q16 / 65536.0 - ref.free_fraction) <= 2e-3);
        }
    }
    assert_true(found > 50);
}

/* Separator by hand: obstacles at ego (500, -100) and (600, 100), k = 4, square ahead. */
static void test_separator_by_hand(void **state)
{
    (void)state;
    setup_model();
    lm.params.sep_dirs = 4u;
    add_point(500, -100, LM_TYPE_BLUE_ROBOT, 0, 0u);
    add_point(600, 100, LM_TYPE_WALL, 0, 0u);
    add_point(300, 0, LM_TYPE_BALL, 0, 0u); /* not an obstacle */
    lm_rect_t r = {500, 0, 600, 600, 0};
    lm_sep_t sp;
    assert_int_equal(lm_separator_query(&lm, &r, &sp), LM_OK);
    /* normals: +x: d = 500, s = 500 - 500 = 0; +y: d = -100, s = -100; -x: d = -600,
     * s = -600 + 500 = -100; -y: d = -100, s = -100. Best: +x at 500 (minus 1 conservative),
     * half the circle free (t = 0). */
    assert_true(sp.found);
    assert_int_equal(sp.dir_index, 0);
    assert_int_equal(sp.normal_bam, 0);
    assert_int_equal(sp.dist_mm, 499);
    assert_true(abs(sp.free_fraction_q16 - 32768) <= 40);
    assert_int_equal(sp.n_obstacles, 2);
}

/* Dense boundary check: every integer point of a grid straddling a corner and two edges of
 * rotated rectangles (small and the largest allowed) against the exact rule re-derived in
 * tests/ref; exercises the Q15 pre-test's accept/reject margins and its exact fallback. */
static void test_rect_boundary_dense(void **state)
{
    (void)state;
    fix_rng_t rng;
    fix_rng_seed(&rng, 31u);
    size_t total = 0;
    for (int round = 0; round < 6; round++) {
        setup_model();
        fix_pose_t pose = {rnd(&rng, -500, 500), rnd(&rng, -500, 500), rnd(&rng, -32768, 32767)};
        int big = round >= 4;
        lm_rect_t r = {big ? 0 : rnd(&rng, -300, 300), big ? 0 : rnd(&rng, -300, 300),
                       big ? LM_RECT_MAX_MM : rnd(&rng, 50, 600), big ? LM_RECT_MAX_MM - 7 : rnd(&rng, 50, 600),
                       round == 5 ? 8192 : rnd(&rng, -32768, 32767)};
        assert_int_equal(lm_set_pose(&lm, &pose), LM_OK);
        /* the rectangle's corner (+w/2, +h/2) in the odometric frame, then a 120 x 120 grid */
        ref_lm_pose_t rp;
        ref_lm_rect_t rr;
        ref_lm_trig_t tr;
        ref_frame(&r, &rp, &rr, &tr);
        double th = (pose.heading_bam + r.heading_bam) * (2.0 * 3.14159265358979323846 / 65536.0);
        double h = pose.heading_bam * (2.0 * 3.14159265358979323846 / 65536.0);
        double cx = pose.x_mm + cos(h) * r.cx_mm - sin(h) * r.cy_mm;
        double cy = pose.y_mm + sin(h) * r.cx_mm + cos(h) * r.cy_mm;
        double kx = cx + cos(th) * r.width_mm / 2 - sin(th) * r.height_mm / 2;
        double ky = cy + sin(th) * r.width_mm / 2 + cos(th) * r.height_mm / 2;
        for (int i = 0; i < 120 * 120; i++) {
            add_point((int32_t)lround(kx) - 60 + i % 120, (int32_t)lround(ky) - 60 + i / 120, LM_TYPE_WALL, 0, 0u);
        }
        size_t band = 0;
        check_rect(&r, &band);
        size_t n = 0;
        assert_int_equal(lm_query_rect(&lm, &r, NULL, 0, &n), LM_OK);
        assert_true(n > 0 && n < 120u * 120u); /* the corner is inside the grid */
        total += n;
    }
    assert_true(total > 1000);
}

/* fix_pow_tenth_q16 against libm for every ms up to the 10 s horizon limit: correctly rounded. */
static void test_weight_vs_libm(void **state)
{
    (void)state;
    double worst = 0.0;
    for (uint32_t ms = 0; ms <= 10000u; ms++) {
        double exact = 65536.0 * pow(0.1, ms / 1000.0);
        double e = fabs((double)fix_pow_tenth_q16((int32_t)ms) - exact);
        worst = e > worst ? e : worst;
    }
    assert_true(worst <= 0.5 + 1e-6);
    assert_int_equal(fix_pow_tenth_q16(0), 65536);
    assert_int_equal(fix_pow_tenth_q16(1000), 6554); /* 6553.6 */
    assert_int_equal(fix_pow_tenth_q16(INT32_MAX), 0);
}

/* fix_pow_tenth_q30 (the weight factors and multipliers) against libm: 3e-6 relative + 1.5 LSB,
 * every 997 us over 0..6 s and densely over the first ms and around the table steps. */
static void test_pow_tenth_vs_libm(void **state)
{
    (void)state;
    double worst = 0.0;
    for (uint32_t x = 0; x <= 6000000u; x += (x < 3000u || x % 64000u < 2000u) ? 1u : 997u) {
        double exact = 1073741824.0 * pow(0.1, x / 1e6);
        double got = (double)fix_pow_tenth_q30(x);
        double e = fabs(got - exact);
        if (x >= 5184000u) { /* documented 0 from 5.184 s on (< 7.1e3 LSB) */
            assert_true(got == 0.0);
            assert_true(exact < 7.1e3 || got > 0.0);
            continue;
        }
        assert_true(e <= 3e-6 * exact + 1.5);
        worst = e / exact > worst ? e / exact : worst;
    }
    assert_true(worst > 0.0);
    assert_int_equal(fix_pow_tenth_q30(0), 1u << 30);
}

/* lm_ratio_q16 == fix_muldiv(w, 2^16, total) (fix/ has its own tests against exact division). */
static void test_ratio_vs_muldiv(void **state)
{
    (void)state;
    fix_rng_t rng;
    fix_rng_seed(&rng, 5u);
    const uint32_t edge[][2] = {{0, 1},
                                {1, 1},
                                {1, 2},
                                {1, 3},
                                {2, 3},
                                {1, 131072},
                                {1, 131071},
                                {1u << 30, 1u << 30},
                                {1, 1u << 30},
                                {(1u << 30) - 1u, 1u << 30},
                                {3, 7},
                                {65535, 65536},
                                {0x7FFFFFFFu, 0x7FFFFFFFu},
                                {1, 0x7FFFFFFFu},
                                {0x40000001u, 0x7FFFFFFFu}};
    for (size_t i = 0; i < sizeof edge / sizeof edge[0]; i++) {
        assert_int_equal(lm_ratio_q16(edge[i][0], edge[i][1]),
                         fix_muldiv((int32_t)edge[i][0], FIX_ONE, (int32_t)edge[i][1]));
    }
    for (int i = 0; i < 200000; i++) {
        uint32_t t = 1u + fix_rng_range(&rng, (1u << (1 + i % 31)) - 1u); /* up to 2^31 - 1 */
        uint32_t w = fix_rng_range(&rng, t + 1u);
        assert_int_equal(lm_ratio_q16(w, t), fix_muldiv((int32_t)w, FIX_ONE, (int32_t)t));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rect_random_clouds),
        cmocka_unit_test(test_rect_truncation),
        cmocka_unit_test(test_motion_changes_ego),
        cmocka_unit_test(test_obstacle_vs_double),
        cmocka_unit_test(test_obstacle_long_generations),
        cmocka_unit_test(test_obstacle_by_hand),
        cmocka_unit_test(test_obstacle_frame_window),
        cmocka_unit_test(test_separator_vs_brute),
        cmocka_unit_test(test_separator_by_hand),
        cmocka_unit_test(test_rect_boundary_dense),
        cmocka_unit_test(test_weight_vs_libm),
        cmocka_unit_test(test_pow_tenth_vs_libm),
        cmocka_unit_test(test_ratio_vs_muldiv),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
