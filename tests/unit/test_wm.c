/* test_wm.c - the composed world model: frames worked out by hand, the teammates' ball through
 * packets (with a lossy, delayed in-test channel), the least-uncertain choice, opponents. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "comm/link.h"
#include "world/wm.h"

/* Each robot's team link (comm/link.h), found by its world model. */
static struct {
    const wm_t *wm;
    link_t link;
} links[16]; /* every test's robots, a row each */

static link_t *link_of(const wm_t *wm)
{
    for (size_t i = 0; i < 16; i++) {
        if (links[i].wm == wm) {
            return &links[i].link;
        }
    }
    fail_msg("%s", "no link for this world model");
    return NULL;
}

static void init(wm_t *wm, uint8_t number)
{
    wm_params_t p;
    wm_params_default(&p);
    p.team_color = 1;
    assert_int_equal(wm_init(wm, &p), WM_OK);
    const comm_params_t cp = {.team = 1, .number = number};
    size_t i = 0;
    while (i < 15 && links[i].wm != NULL && links[i].wm != wm) {
        i++;
    }
    links[i].wm = wm;
    assert_int_equal(link_init(&links[i].link, &cp, 125000), COMM_OK);
}

static wm_in_t frame(int64_t t, int32_t px, int32_t py, bam_t h)
{
    wm_in_t in;
    memset(&in, 0, sizeof in);
    in.t_us = t;
    in.pose.x_mm = px;
    in.pose.y_mm = py;
    in.pose.heading_bam = h;
    in.pose.var_xx_mm2 = 400;
    in.pose.var_yy_mm2 = 400;
    in.pose.var_heading_bam2 = 0;
    return in;
}

/* frame(), seeing one ball: the egocentric reading z. */
static wm_in_t frame_with_ball(int64_t t, int32_t px, int32_t py, bam_t h, mht_reading_t z)
{
    wm_in_t in = frame(t, px, py, h);
    in.ball_count = 1;
    in.balls[0] = z;
    return in;
}

/* One frame of robot `wm`, then the packet it sends at that frame's time (the teammates' half of
 * the exchange); returns the packet's length. */
static size_t update_and_pack(wm_t *wm, const wm_in_t *in, uint8_t buf[COMM_MAX_BYTES])
{
    wm_out_t o;
    assert_int_equal(wm_update(wm, in, &o), WM_OK);
    size_t len;
    assert_int_equal(link_make_packet(link_of(wm), wm, NULL, in->t_us, buf, COMM_MAX_BYTES, &len), COMM_OK);
    return len;
}

/* Pose (1000, 500) facing +y (90 deg): a ball 300 mm ahead is at global (1000, 800); the
 * global covariance is the rotated own one (xx and yy swap) plus the pose's. */
static void test_own_ball_in_global_frame(void **state)
{
    (void)state;
    static wm_t wm;
    init(&wm, 2);
    mht_reading_t z = {300, 0, 100, 0, 2500};
    wm_in_t in = frame_with_ball(0, 1000, 500, 16384, z);
    wm_out_t out;
    assert_int_equal(wm_update(&wm, &in, &out), WM_OK);
    assert_int_equal(out.ball.source, WM_BALL_OWN);
    assert_true(abs(out.ball.x_mm - 1000) <= 1);
    assert_true(abs(out.ball.y_mm - 800) <= 1);
    assert_true(abs(out.ball.var_xx_mm2 - (2500 + 400)) <= 2);
    assert_true(abs(out.ball.var_yy_mm2 - (100 + 400)) <= 2);
    assert_int_equal(out.ball.ego_x_mm, 300);
}

/* Robot 2 sees the ball, robot 3 never does. Packets at 8 Hz over a channel that loses 30 % and
 * delays 200 ms: robot 3 knows where the ball is from its teammate. */
static void test_teammate_ball_through_lossy_channel(void **state)
{
    (void)state;
    static wm_t a, b;
    init(&a, 2);
    init(&b, 3);
    uint64_t rng = 12345;
    struct {
        int64_t at;
        size_t len;
        uint8_t data[COMM_MAX_BYTES];
    } q[16];
    int qn = 0;
    int known = 0, checked = 0;
    double worst = 0;
    for (int k = 0; k < 300; k++) { /* 10 s at 30 Hz */
        int64_t t = (int64_t)k * 33333;
        double bx = 500 + 800 * sin(k * 0.01), by = -300 + 400 * cos(k * 0.007);
        mht_reading_t z = {(int32_t)lround(bx + 1000), (int32_t)lround(by), 900, 0, 900};
        wm_in_t ia = frame_with_ball(t, -1000, 0, 0, z); /* a at (-1000, 0) facing +x */
        wm_out_t oa, ob;
        assert_int_equal(wm_update(&a, &ia, &oa), WM_OK);
        if (k % 4 == 0) { /* 7.5 Hz with 33 ms frames: near the report's 8 Hz */
            rng = rng * 6364136223846793005ull + 1442695040888963407ull;
            uint8_t buf[COMM_MAX_BYTES];
            size_t len;
            assert_int_equal(link_make_packet(link_of(&a), &a, NULL, t, buf, sizeof buf, &len), COMM_OK);
            if ((rng >> 33) % 100 >= 30 && qn < 16) { /* 30 % loss */
                q[qn].at = t + 200000;
                q[qn].len = len;
                memcpy(q[qn].data, buf, len);
                qn++;
            }
        }
        for (int i = 0; i < qn;) { /* deliver what is due */
            if (q[i].at <= t) {
                assert_int_equal(link_on_packet(link_of(&b), &b, q[i].data, q[i].len, t), COMM_OK);
                q[i] = q[--qn];
            } else {
                i++;
            }
        }
        wm_in_t ib = frame(t, 1500, 500, 32768); /* b elsewhere, facing -x, no ball seen */
        assert_int_equal(wm_update(&b, &ib, &ob), WM_OK);
        if (k > 30) {
            checked++;
            if (ob.ball.source == WM_BALL_TEAM) {
                known++;
                /* the estimate lags the truth by the delay at most: ball speed <= 0.3 m/s */
                double err = hypot(ob.ball.x_mm - bx, ob.ball.y_mm - by);
                worst = fmax(worst, err);
                /* and in b's own frame (facing -x from (1500, 500)) */
                assert_true(abs(ob.ball.ego_x_mm - (1500 - ob.ball.x_mm)) <= 2);
            }
        }
    }
    print_message("teammate ball: known %d of %d frames, worst error %.0f mm\n", known, checked, worst);
    assert_int_equal(known, checked);
    assert_true(worst < 200);
}

/* Own estimate and a teammate's: the model answers with the less uncertain one. */
static void test_least_uncertain_wins(void **state)
{
    (void)state;
    static wm_t a, b;
    init(&a, 2);
    init(&b, 3);
    mht_reading_t za = {1000, 0, 100, 0, 100};
    wm_in_t ia = frame_with_ball(1000000, 0, 0, 0, za);
    uint8_t buf[COMM_MAX_BYTES];
    size_t len = update_and_pack(&a, &ia, buf);
    /* b sees the ball itself but poorly (std 300 mm) */
    mht_reading_t zb = {1100, 0, 90000, 0, 90000};
    wm_in_t ib = frame_with_ball(1000000, 0, 0, 0, zb);
    wm_out_t o;
    assert_int_equal(wm_update(&b, &ib, &o), WM_OK);
    assert_int_equal(o.ball.source, WM_BALL_OWN);
    assert_int_equal(link_on_packet(link_of(&b), &b, buf, len, 1010000), COMM_OK);
    wm_ball_t ball;
    wm_ball(&b, &ball);
    assert_int_equal(ball.source, WM_BALL_TEAM);
    assert_true(abs(ball.x_mm - 1000) <= 2);
    /* a re-sent estimate without a new sighting is not merged again */
    mht_filter_t before = b.team.filters[b.last.team.best];
    wm_in_t ia2 = frame(1125000, 0, 0, 0);
    len = update_and_pack(&a, &ia2, buf);
    uint32_t updates = b.team.counters.updates;
    assert_int_equal(link_on_packet(link_of(&b), &b, buf, len, 1130000), COMM_OK);
    assert_int_equal(b.team.counters.updates, updates);
    assert_int_equal(before.updates, b.team.filters[b.last.team.best].updates);
}

static void test_opponents_from_both(void **state)
{
    (void)state;
    static wm_t a, b;
    init(&a, 2);
    init(&b, 3);
    wm_in_t ia = frame(2000000, 0, 0, 16384); /* facing +y */
    ia.opp_count = 1;
    ia.opps[0].x_mm = 500; /* -> global (0, 500) */
    ia.opps[0].y_mm = 0;
    uint8_t buf[COMM_MAX_BYTES];
    const size_t len = update_and_pack(&a, &ia, buf);
    wm_in_t ib = frame(2000000, 1000, 0, 0);
    ib.opp_count = 1;
    ib.opps[0].x_mm = 200; /* -> global (1200, 0) */
    wm_out_t o;
    assert_int_equal(wm_update(&b, &ib, &o), WM_OK);
    assert_int_equal(link_on_packet(link_of(&b), &b, buf, len, 2050000), COMM_OK);
    opp_rect_t all = {-3000, -3000, 3000, 3000}, left = {-100, 400, 100, 600};
    opp_sighting_t hits[4];
    assert_int_equal(wm_opponents_in_rect(&b, &all, hits, 4), 2);
    assert_int_equal(wm_opponents_in_rect(&b, &left, hits, 4), 1);
    assert_int_equal(hits[0].source, 2);
    /* 4 s later both are gone */
    wm_in_t late = frame(6100000, 1000, 0, 0);
    assert_int_equal(wm_update(&b, &late, &o), WM_OK);
    assert_int_equal(wm_opponents_in_rect(&b, &all, hits, 4), 0);
}

static void test_bad_input(void **state)
{
    (void)state;
    static wm_t wm, copy;
    init(&wm, 2);
    wm_in_t in = frame(1000, 0, 0, 0);
    wm_out_t o;
    assert_int_equal(wm_update(&wm, &in, &o), WM_OK);
    copy = wm;
    in.pose.var_xx_mm2 = 0;
    assert_int_equal(wm_update(&wm, &in, &o), WM_ERR_ARG);
    in = frame(500, 0, 0, 0);
    assert_int_equal(wm_update(&wm, &in, &o), WM_ERR_TIME);
    in = frame(2000, 0, 0, 0);
    in.ball_count = 1; /* reading with zero covariance */
    assert_int_equal(wm_update(&wm, &in, &o), WM_ERR_ARG);
    copy.own.counters.rejected++;
    assert_memory_equal(&copy, &wm, sizeof wm);
}

/* A ball rolling at +600 mm/s along x, seen for 0.6 s by a world model that fits its trajectory
 * and one that does not (fit_trajectory false, as a field player's): the same balls frame by
 * frame, the fit only where asked, and there the hand-made line (x = 800 + 0.6 t_ms). */
static void test_fit_only_where_asked(void **state)
{
    (void)state;
    static wm_t fits, skips;
    wm_params_t p;
    wm_params_default(&p);
    assert_true(p.fit_trajectory);
    assert_int_equal(wm_init(&fits, &p), WM_OK);
    p.fit_trajectory = false;
    assert_int_equal(wm_init(&skips, &p), WM_OK);
    wm_out_t a, b;
    for (int k = 0; k <= 18; k++) {
        const int64_t t = 100000 + (int64_t)k * 33333;
        mht_reading_t z = {(int32_t)lround(800 + 0.6 * (double)k * 33.333), 0, 400, 0, 400};
        wm_in_t in = frame_with_ball(t, 0, 0, 0, z);
        assert_int_equal(wm_update(&fits, &in, &a), WM_OK);
        assert_int_equal(wm_update(&skips, &in, &b), WM_OK);
        assert_memory_equal(&a.ball, &b.ball, sizeof a.ball);
        assert_false(b.traj.valid);
    }
    assert_true(a.traj.valid);
    assert_true(abs(a.traj.vx_mm_s_q4 / 16 - 600) <= 30);
    assert_true(abs(a.traj.vy_mm_s_q4 / 16) <= 30);
    assert_true(abs(a.traj.x_mm_q4 / 16 - (800 + 360)) <= 20); /* the newest: 18 frames, 600 ms */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_own_ball_in_global_frame),
        cmocka_unit_test(test_teammate_ball_through_lossy_channel),
        cmocka_unit_test(test_least_uncertain_wins),
        cmocka_unit_test(test_opponents_from_both),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_fit_only_where_asked),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
