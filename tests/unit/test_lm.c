/*
 * test_lm.c - local model storage (report 2.2): generations and O(1) ageing, growth beyond
 * the root, full rings, bad input. Contents are read back with a rectangle covering
 * everything and compared, as sets of serials, with what the test itself expects from the
 * generation arithmetic (start t0 + m * lifetime, k = 4 kept).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "localmodel/lm.h"

static lm_t lm, lm_copy;
static lm_hit_t hits[LM_MAX_POINTS];
static uint8_t expect_alive[1u << 17]; /* by serial */
static int64_t ins_t[1u << 17];

/* Every stored point, via a rectangle around the robot that holds all test coordinates. */
static size_t all_points(void)
{
    lm_rect_t r = {0, 0, LM_RECT_MAX_MM, LM_RECT_MAX_MM, 0};
    size_t n = 0;
    assert_int_equal(lm_query_rect(&lm, &r, hits, LM_MAX_POINTS, &n), LM_OK);
    return n;
}

/* The stored set equals expect_alive[0..n_ins) exactly. */
static void check_alive(uint32_t n_ins)
{
    static uint8_t seen[1u << 17];
    memset(seen, 0, n_ins);
    size_t n = all_points();
    assert_true(n <= LM_MAX_POINTS);
    for (size_t i = 0; i < n; i++) {
        assert_true(hits[i].serial < n_ins);
        assert_int_equal(seen[hits[i].serial], 0);
        seen[hits[i].serial] = 1;
        assert_int_equal(hits[i].t_us, ins_t[hits[i].serial]);
    }
    size_t want = 0;
    for (uint32_t s = 0; s < n_ins; s++) {
        assert_int_equal(seen[s], expect_alive[s]);
        want += expect_alive[s];
    }
    assert_int_equal(n, want);
    assert_int_equal(lm_point_count(&lm), want);
}

static void init_default(void)
{
    lm_params_t p = lm_params_default();
    assert_int_equal(lm_init(&lm, &p), LM_OK);
}

static void test_defaults_and_table(void **state)
{
    (void)state;
    lm_params_t p = lm_params_default();
    assert_int_equal(p.gen_lifetime_us, 750000); /* 3 s over 4 generations */
    assert_int_equal(p.horizon_us, 3000000);
    /* The obstacle table (report 2.2: obstacles vs. things the robot may walk over / to). */
    assert_true(lm_type_is_obstacle(LM_TYPE_WALL));
    assert_true(lm_type_is_obstacle(LM_TYPE_RED_ROBOT));
    assert_true(lm_type_is_obstacle(LM_TYPE_BLUE_ROBOT));
    assert_true(lm_type_is_obstacle(LM_TYPE_UNKNOWN_OBST));
    assert_false(lm_type_is_obstacle(LM_TYPE_CLEAR));
    assert_false(lm_type_is_obstacle(LM_TYPE_BALL));
    assert_false(lm_type_is_obstacle(LM_TYPE_STRIPE));
    assert_false(lm_type_is_obstacle(LM_TYPE_COUNT));
}

/* Ageing: points at 10 ms steps over 5 s; after every step the stored set is exactly the
 * points whose generation index floor((t - t0) / L) is within 3 of the newest. */
static void test_ageing_exact(void **state)
{
    (void)state;
    init_default();
    const int64_t t0 = 1234567, L = 750000;
    uint32_t n_ins = 0, rotations_seen = 0;
    fix_rng_t rng;
    fix_rng_seed(&rng, 7u);
    for (int step = 0; step < 500; step++) {
        int64_t t = t0 + (int64_t)step * 10000;
        for (int j = 0; j < 3; j++) {
            lm_obs_t o = {(int32_t)fix_rng_range(&rng, 4000u) - 2000, (int32_t)fix_rng_range(&rng, 4000u) - 2000,
                          (lm_type_t)fix_rng_range(&rng, LM_TYPE_COUNT)};
            assert_int_equal(lm_insert(&lm, &o, t, (uint32_t)step), LM_OK);
            ins_t[n_ins++] = t;
        }
        int64_t m_now = (t - t0) / L;
        for (uint32_t s = 0; s < n_ins; s++) {
            expect_alive[s] = (uint8_t)((ins_t[s] - t0) / L >= m_now - 3);
        }
        if (lm.g.stats.rotations != rotations_seen || step % 50 == 0) {
            rotations_seen = lm.g.stats.rotations;
            check_alive(n_ins);
        }
    }
    assert_int_equal(lm.g.stats.rotations, (500 * 10000 - 10000) / 750000); /* 6 */
    assert_int_equal(lm.g.stats.early_drops, 0);
    /* A jump of many lifetimes empties the model (k rotations at most, then a fresh cadence). */
    assert_int_equal(lm_advance(&lm, t0 + 100000000), LM_OK);
    assert_int_equal(all_points(), 0);
    assert_int_equal(lm_point_count(&lm), 0);
}

/* lm_rotate changes only the bookkeeping (lm_gens_t), which is what makes it O(1): the rings
 * are byte-for-byte untouched, and the oldest generation's points are gone from queries. */
static void test_rotate_touches_only_bookkeeping(void **state)
{
    (void)state;
    init_default();
    uint32_t n_ins = 0;
    for (int g = 0; g < 4; g++) {
        for (int i = 0; i < 100; i++) {
            lm_obs_t o = {i * 10, g * 100, LM_TYPE_WALL};
            int64_t t = (int64_t)g * 750000 + i;
            assert_int_equal(lm_insert(&lm, &o, t, 0u), LM_OK);
            ins_t[n_ins++] = t;
        }
    }
    assert_int_equal(lm.g.count, 4);
    memcpy(&lm_copy, &lm, sizeof lm);
    lm_rotate(&lm);
    assert_memory_equal(lm.points, lm_copy.points, sizeof lm.points);
    assert_memory_equal(lm.nodes, lm_copy.nodes, sizeof lm.nodes);
    for (uint32_t s = 0; s < n_ins; s++) {
        expect_alive[s] = (uint8_t)(s >= 100);
    }
    check_alive(n_ins);
}

/* Growth: a root of 1024 mm at the first point must double towards far points, on both sides
 * of zero; every point stays findable. */
static void test_growth_beyond_root(void **state)
{
    (void)state;
    init_default();
    const int32_t xy[][2] = {{5, 5},        {-5, -5},      {1023, 0}, {1024, 0},  {-1, 1},
                             {9000, -9000}, {-9999, 9999}, {0, 0},    {17, -9999}};
    size_t n = sizeof xy / sizeof xy[0];
    for (size_t i = 0; i < n; i++) {
        lm_obs_t o = {xy[i][0], xy[i][1], LM_TYPE_BALL};
        assert_int_equal(lm_insert(&lm, &o, 0, 0u), LM_OK);
        ins_t[i] = 0;
        expect_alive[i] = 1;
    }
    /* By hand: first root [0,1024)^2 at (5,5). (-5,-5) doubles left/down: [-1024,1024)^2.
     * (1024,0) doubles right/up: [-1024,3072)^2. (9000,-9000) doubles right/down twice:
     * x [-1024,7168) y [-5120,3072), then x [-1024,15360) y [-13312,3072). (-9999,9999)
     * doubles left/up: x [-17408,15360) y [-13312,19456). Five doublings, root 2^15. */
    const lm_gen_t *g = &lm.g.gen[lm.g.newest];
    assert_int_equal(lm.g.stats.growths, 5u);
    assert_int_equal(g->root_log2, 15u);
    assert_int_equal(g->root_x_mm, -17408);
    assert_int_equal(g->root_y_mm, -13312);
    for (size_t i = 0; i < n; i++) {
        assert_true(xy[i][0] >= g->root_x_mm && xy[i][0] < g->root_x_mm + (1 << g->root_log2));
        assert_true(xy[i][1] >= g->root_y_mm && xy[i][1] < g->root_y_mm + (1 << g->root_log2));
    }
    check_alive((uint32_t)n);
    /* The extremes of the legal range, too. */
    lm_obs_t far1 = {LM_COORD_MAX_MM, -LM_COORD_MAX_MM, LM_TYPE_WALL};
    lm_obs_t far2 = {-LM_COORD_MAX_MM, LM_COORD_MAX_MM, LM_TYPE_WALL};
    assert_int_equal(lm_insert(&lm, &far1, 0, 0u), LM_OK);
    assert_int_equal(lm_insert(&lm, &far2, 0, 0u), LM_OK);
    assert_true(g->root_log2 <= LM_MAX_ROOT_LOG2);
    fix_pose_t pose = {LM_COORD_MAX_MM, -LM_COORD_MAX_MM, 0};
    assert_int_equal(lm_set_pose(&lm, &pose), LM_OK);
    lm_rect_t r = {0, 0, 100, 100, 0};
    size_t got = 0;
    assert_int_equal(lm_query_rect(&lm, &r, hits, 4, &got), LM_OK);
    assert_int_equal(got, 1);
    assert_int_equal(hits[0].ego_x_mm, 0);
    assert_int_equal(hits[0].serial, (uint32_t)n);
}

/* Point ring full: 3 generations of 6000 points; when the 16385th arrives, the oldest goes
 * early (counted), leaving exactly generations 1 and 2. */
static void test_point_ring_full(void **state)
{
    (void)state;
    init_default();
    fix_rng_t rng;
    fix_rng_seed(&rng, 99u);
    uint32_t n_ins = 0;
    for (int g = 0; g < 3; g++) {
        for (int i = 0; i < 6000; i++) {
            lm_obs_t o = {(int32_t)fix_rng_range(&rng, 6000u) - 3000, (int32_t)fix_rng_range(&rng, 6000u) - 3000,
                          LM_TYPE_WALL};
            int64_t t = (int64_t)g * 750000 + i;
            assert_int_equal(lm_insert(&lm, &o, t, 0u), LM_OK);
            ins_t[n_ins++] = t;
            assert_true(lm_point_count(&lm) <= LM_MAX_POINTS);
            assert_true(lm_node_count(&lm) <= LM_MAX_NODES);
        }
    }
    assert_int_equal(lm.g.stats.early_drops, 1);
    for (uint32_t s = 0; s < n_ins; s++) {
        expect_alive[s] = (uint8_t)(s >= 6000);
    }
    check_alive(n_ins);
    /* Everything in one generation: the newest itself is dropped and a fresh tree begins. */
    init_default();
    for (uint32_t i = 0; i < LM_MAX_POINTS + 5u; i++) {
        lm_obs_t o = {(int32_t)(i % 128u) * 20, (int32_t)(i / 128u) * 20, LM_TYPE_WALL};
        assert_int_equal(lm_insert(&lm, &o, 0, 0u), LM_OK);
        ins_t[i] = 0;
        expect_alive[i] = (uint8_t)(i >= LM_MAX_POINTS);
    }
    assert_int_equal(lm.g.stats.early_drops, 1);
    check_alive(LM_MAX_POINTS + 5u);
}

/* Node ring full before the point ring: tight clusters of 9 points, far apart, each forcing a
 * split chain down to LM_MIN_CELL_MM. */
static void test_node_ring_full(void **state)
{
    (void)state;
    init_default();
    uint32_t n_ins = 0;
    int cluster = 0;
    int64_t t = 0;
    while (lm.g.stats.early_drops == 0u) {
        if (n_ins % 3600u == 0u && n_ins > 0u) {
            t += 750000; /* a new generation every 400 clusters */
        }
        for (int i = 0; i < 9; i++) {
            lm_obs_t o = {(cluster % 40 - 20) * 450 + (i % 3), (cluster / 40 % 40 - 20) * 450 + i / 3, LM_TYPE_WALL};
            assert_int_equal(lm_insert(&lm, &o, t, 0u), LM_OK);
            ins_t[n_ins++] = t;
            if (lm.g.stats.early_drops != 0u) {
                break;
            }
        }
        cluster++;
        assert_true(n_ins < 100000u);
    }
    assert_true(lm_point_count(&lm) < LM_MAX_POINTS); /* it was the node ring */
    assert_true(lm_node_count(&lm) <= LM_MAX_NODES);
    /* Exactly the oldest generation went: serials from the second generation on survive. */
    for (uint32_t s = 0; s < n_ins; s++) {
        expect_alive[s] = (uint8_t)(ins_t[s] >= 750000);
    }
    check_alive(n_ins);
}

/* The packed point record: dt_us up to the longest lifetime (10 s < 2^24 us), every type,
 * across all ten weight epochs; times, types and frame ids come back exactly, and the
 * generation keeps them all (one lifetime). */
static void test_point_packing(void **state)
{
    (void)state;
    lm_params_t p = lm_params_default();
    p.gen_lifetime_us = 10000000;
    p.horizon_us = 10000000;
    assert_int_equal(lm_init(&lm, &p), LM_OK);
    uint32_t n = 0;
    for (int64_t t = 0; t < 10000000; t += 104729) { /* a prime step: all epochs, odd us */
        lm_obs_t o = {(int32_t)(n % 97u) * 10, (int32_t)(n / 97u) * 10, (lm_type_t)(n % LM_TYPE_COUNT)};
        assert_int_equal(lm_insert(&lm, &o, 5000000 + t, 0xFFFFFFF0u + n), LM_OK);
        ins_t[n++] = 5000000 + t;
    }
    lm_obs_t last = {5, 5, LM_TYPE_CLEAR};
    assert_int_equal(lm_insert(&lm, &last, 5000000 + 9999999, 0xFFFFFFF0u + n), LM_OK);
    ins_t[n++] = 5000000 + 9999999;
    assert_int_equal(lm.g.stats.rotations, 0);
    size_t got = all_points();
    assert_int_equal(got, n);
    for (size_t i = 0; i < got; i++) {
        uint32_t s = hits[i].serial;
        assert_true(s < n);
        assert_int_equal(hits[i].t_us, ins_t[s]);
        assert_int_equal(lm_point_time(&lm, s), ins_t[s]);
        assert_int_equal(hits[i].frame_id, 0xFFFFFFF0u + s);
        assert_int_equal(hits[i].type, s + 1u == n ? LM_TYPE_CLEAR : (lm_type_t)(s % LM_TYPE_COUNT));
    }
}

static void test_bad_input(void **state)
{
    (void)state;
    lm_params_t p = lm_params_default();
    init_default();
    lm_obs_t o = {10, 10, LM_TYPE_WALL};
    assert_int_equal(lm_insert(&lm, &o, 1000, 1u), LM_OK);
    memcpy(&lm_copy, &lm, sizeof lm);

    lm_params_t bad = p;
    bad.gen_lifetime_us = 0;
    assert_int_equal(lm_init(&lm, &bad), LM_ERR_ARG);
    bad = p;
    bad.sep_dirs = LM_MAX_DIRS + 1u;
    assert_int_equal(lm_init(&lm, &bad), LM_ERR_ARG);
    bad = p;
    bad.obstacle_threshold_q16 = FIX_ONE + 1;
    assert_int_equal(lm_init(&lm, &bad), LM_ERR_ARG);
    assert_int_equal(lm_init(NULL, &p), LM_ERR_ARG);

    lm_obs_t bt = {0, 0, LM_TYPE_COUNT};
    assert_int_equal(lm_insert(&lm, &bt, 2000, 1u), LM_ERR_TYPE);
    bt.type = (lm_type_t)-1;
    assert_int_equal(lm_insert(&lm, &bt, 2000, 1u), LM_ERR_TYPE);
    lm_obs_t far = {LM_COORD_MAX_MM + 1, 0, LM_TYPE_WALL};
    assert_int_equal(lm_insert(&lm, &far, 2000, 1u), LM_ERR_RANGE);
    assert_int_equal(lm_insert(&lm, &o, 999, 1u), LM_ERR_TIME);
    assert_int_equal(lm_insert(&lm, NULL, 2000, 1u), LM_ERR_ARG);

    /* lm_update checks everything first: one bad point among good ones changes nothing. */
    lm_obs_t frame[3] = {{100, 0, LM_TYPE_CLEAR}, {200, 0, LM_TYPE_WALL}, {0, 0, LM_TYPE_COUNT}};
    lm_in_t in = {5000, {50, 0, 1000}, 2u, frame, 3};
    assert_int_equal(lm_update(&lm, &in, NULL), LM_ERR_TYPE);
    frame[2].x_mm = LM_COORD_MAX_MM; /* ego in range, odometric beyond after the turn */
    frame[2].y_mm = LM_COORD_MAX_MM;
    frame[2].type = LM_TYPE_BALL;
    assert_int_equal(lm_update(&lm, &in, NULL), LM_ERR_RANGE);
    in.t_us = 10;
    frame[2].x_mm = 0;
    frame[2].y_mm = 0;
    assert_int_equal(lm_update(&lm, &in, NULL), LM_ERR_TIME);
    fix_odo_t odo = {LM_COORD_MAX_MM + 1, 0, 0};
    assert_int_equal(lm_move(&lm, &odo), LM_ERR_RANGE);
    fix_pose_t pose = {0, -LM_COORD_MAX_MM - 1, 0};
    assert_int_equal(lm_set_pose(&lm, &pose), LM_ERR_RANGE);

    /* Rectangles: negative, zero, absurd size, centre too far. */
    lm_rect_t rects[] = {{0, 0, -10, 10, 0},
                         {0, 0, 10, 0, 0},
                         {0, 0, LM_RECT_MAX_MM + 1, 10, 0},
                         {0, 0, 10, INT32_MAX, 0},
                         {LM_RECT_MAX_MM + 1, 0, 10, 10, 0},
                         {0, INT32_MIN, 10, 10, 0}};
    for (size_t i = 0; i < sizeof rects / sizeof rects[0]; i++) {
        size_t n = 7;
        lm_obstacle_t ob;
        lm_sep_t sp;
        assert_int_equal(lm_query_rect(&lm, &rects[i], hits, 10, &n), LM_ERR_RECT);
        assert_int_equal(n, 7);
        assert_int_equal(lm_obstacle_query(&lm, &rects[i], &ob), LM_ERR_RECT);
        assert_int_equal(lm_separator_query(&lm, &rects[i], &sp), LM_ERR_RECT);
    }
    assert_memory_equal(&lm, &lm_copy, sizeof lm);

    /* And the good frame goes in whole. */
    frame[2].type = LM_TYPE_BALL;
    in.t_us = 5000;
    lm_out_t out;
    assert_int_equal(lm_update(&lm, &in, &out), LM_OK);
    assert_int_equal(out.inserted, 3);
    assert_int_equal(lm_point_count(&lm), 4);
}

/* Near the odometric frame's edge the range check rotates the point (cases worked by hand): from
 * a pose 1000 mm inside the edge, facing 45 deg, (1000, 1000) lands at (0, 1414) from it, inside;
 * (1000, -1000) lands at (1414, 0), 414 mm past the edge, and the whole update is refused. */
static void test_range_near_the_edge(void **state)
{
    (void)state;
    init_default();
    const fix_pose_t pose = {LM_COORD_MAX_MM - 1000, 0, 8192};
    assert_int_equal(lm_set_pose(&lm, &pose), LM_OK);
    lm_obs_t pts[2] = {{1000, 1000, LM_TYPE_WALL}, {1000, -1000, LM_TYPE_WALL}};
    lm_in_t in = {1000, {0, 0, 0}, 1u, pts, 1};
    lm_out_t out;
    assert_int_equal(lm_update(&lm, &in, &out), LM_OK);
    assert_int_equal(out.inserted, 1u);
    in.t_us = 2000;
    in.frame_id = 2u;
    in.n_obs = 2;
    assert_int_equal(lm_update(&lm, &in, &out), LM_ERR_RANGE);
    assert_int_equal(lm_point_count(&lm), 1u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_and_table),
        cmocka_unit_test(test_ageing_exact),
        cmocka_unit_test(test_rotate_touches_only_bookkeeping),
        cmocka_unit_test(test_growth_beyond_root),
        cmocka_unit_test(test_point_ring_full),
        cmocka_unit_test(test_node_ring_full),
        cmocka_unit_test(test_point_packing),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_range_near_the_edge),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
