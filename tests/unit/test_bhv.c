/* test_bhv.c - the first behaviour against hand-worked situations. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "behavior/bhv.h"

#define DEG(d) ((int32_t)((d) * 65536 / 360))

static bhv_in_t ball_at(int32_t bearing_deg, int32_t dist_mm)
{
    bhv_in_t in;
    memset(&in, 0, sizeof in);
    in.ball_seen = true;
    in.ball_bearing_bam = DEG(bearing_deg);
    in.ball_distance_mm = dist_mm;
    in.t_us = 1000000;
    return in;
}

static void test_chase_straight_ahead(void **state)
{
    (void)state;
    bhv_t b;
    bhv_params_t p;
    bhv_default_params(&p, BHV_ROLE_FIELD);
    assert_int_equal(bhv_init(&b, &p), BHV_OK);
    bhv_in_t in = ball_at(0, 1000);
    bhv_out_t out;
    assert_int_equal(bhv_update(&b, &in, &out), BHV_OK);
    assert_int_equal(out.mode, BHV_CHASE);
    assert_int_equal(out.walk.vx_mm_s, 400); /* full speed, no turn */
    assert_int_equal(out.walk.turn_bam_s, 0);
    assert_int_equal(out.kick, HAL_KICK_NONE);
    /* Head: pan 0, tilt -5 - (1500 - 1000) * 45 / 1350 = -21.7 deg (by hand). */
    assert_int_equal(out.head.pan_bam, 0);
    assert_true(out.head.tilt_bam < DEG(-21) && out.head.tilt_bam > DEG(-22.5));
}

static void test_chase_turns_to_side_ball(void **state)
{
    (void)state;
    bhv_t b;
    bhv_params_t p;
    bhv_default_params(&p, BHV_ROLE_FIELD);
    bhv_init(&b, &p);
    bhv_out_t out;
    bhv_in_t in = ball_at(90, 800);
    bhv_update(&b, &in, &out);
    assert_int_equal(out.walk.vx_mm_s, 0);               /* beyond 60 deg: turn first */
    assert_int_equal(out.walk.turn_bam_s, DEG(180));     /* saturated, counter-clockwise */
    in = ball_at(-30, 800);
    bhv_update(&b, &in, &out);
    /* 30 deg of 60 left: half speed; turn rate 180 * 30 / 45 = 120 deg/s clockwise. */
    assert_int_equal(out.walk.vx_mm_s, 200);
    assert_true(out.walk.turn_bam_s < DEG(-119) && out.walk.turn_bam_s > DEG(-121));
}

static void test_kick_choice(void **state)
{
    (void)state;
    bhv_t b;
    bhv_params_t p;
    bhv_default_params(&p, BHV_ROLE_FIELD);
    bhv_init(&b, &p);
    bhv_out_t out;
    bhv_in_t in = ball_at(5, 150);
    bhv_update(&b, &in, &out);
    assert_int_equal(out.kick, HAL_KICK_FORWARD); /* goal unseen: forward */
    in.opp_goal_seen = true;
    in.opp_goal_bearing_bam = DEG(80); /* goal to the left: the head-left kick (-70 deg = left) */
    bhv_update(&b, &in, &out);
    assert_int_equal(out.kick, HAL_KICK_HEAD_LEFT);
    in.opp_goal_bearing_bam = DEG(-75);
    bhv_update(&b, &in, &out);
    assert_int_equal(out.kick, HAL_KICK_HEAD_RIGHT);
    in.opp_goal_bearing_bam = DEG(10);
    bhv_update(&b, &in, &out);
    assert_int_equal(out.kick, HAL_KICK_FORWARD);
    /* Close but outside the cone: no kick, turn. */
    in = ball_at(40, 150);
    bhv_update(&b, &in, &out);
    assert_int_equal(out.kick, HAL_KICK_NONE);
    assert_true(out.walk.turn_bam_s > 0);
    assert_int_equal(b.kicks, 4);
}

static void test_search_scans_within_limits(void **state)
{
    (void)state;
    bhv_t b;
    bhv_params_t p;
    bhv_default_params(&p, BHV_ROLE_FIELD);
    bhv_init(&b, &p);
    bhv_in_t in;
    memset(&in, 0, sizeof in);
    bhv_out_t out;
    int32_t lo = 0, hi = 0;
    for (int k = 1; k <= 120; k++) { /* 4 s at 30 Hz */
        in.t_us = (int64_t)k * 33333;
        assert_int_equal(bhv_update(&b, &in, &out), BHV_OK);
        assert_int_equal(out.mode, BHV_SEARCH);
        assert_int_equal(out.walk.turn_bam_s, DEG(90));
        lo = out.head.pan_bam < lo ? out.head.pan_bam : lo;
        hi = out.head.pan_bam > hi ? out.head.pan_bam : hi;
    }
    /* The triangle wave reaches both ends (+-80 deg) and never the joint limit (88). */
    assert_true(hi >= DEG(78) && hi <= DEG(80));
    assert_true(lo <= DEG(-78) && lo >= DEG(-80));
}

static void test_goalie_holds_spot(void **state)
{
    (void)state;
    bhv_t b;
    bhv_params_t p;
    bhv_default_params(&p, BHV_ROLE_GOALIE);
    bhv_init(&b, &p);
    bhv_out_t out;
    bhv_in_t in = ball_at(0, 2000);
    in.odo_x_mm = 100;   /* 100 mm ahead of its spot, facing forward: walk back */
    in.odo_y_mm = -50;   /* 50 mm right of it: step left */
    bhv_update(&b, &in, &out);
    assert_int_equal(out.mode, BHV_HOLD);
    assert_int_equal(out.walk.vx_mm_s, -200);
    assert_int_equal(out.walk.vy_mm_s, 100);
    /* Facing left (90 deg): the spot 100 mm behind in x is 100 mm to the robot's right. */
    in.odo_heading_bam = DEG(90);
    in.odo_y_mm = 0;
    bhv_update(&b, &in, &out);
    assert_true(out.walk.vx_mm_s >= -1 && out.walk.vx_mm_s <= 1);
    assert_true(out.walk.vy_mm_s >= 199 && out.walk.vy_mm_s <= 200);
    /* Searching goalie does not turn away from its goal. */
    in.ball_seen = false;
    bhv_update(&b, &in, &out);
    assert_int_equal(out.walk.turn_bam_s, 0);
    /* Near ball: the goalie clears it. */
    in = ball_at(0, 150);
    bhv_update(&b, &in, &out);
    assert_int_equal(out.kick, HAL_KICK_FORWARD);
}

static void test_bad_input_leaves_state(void **state)
{
    (void)state;
    bhv_t b;
    memset(&b, 0, sizeof b); /* padding too: the comparison below is bytewise */
    bhv_params_t p;
    bhv_default_params(&p, BHV_ROLE_FIELD);
    bhv_init(&b, &p);
    bhv_t copy = b;
    bhv_out_t out;
    bhv_in_t in = ball_at(0, -5);
    assert_int_equal(bhv_update(&b, &in, &out), BHV_ERR_ARG);
    assert_int_equal(bhv_update(&b, NULL, &out), BHV_ERR_ARG);
    assert_memory_equal(&b, &copy, sizeof b);
    p.role = (bhv_role_t)7;
    assert_int_equal(bhv_init(&b, &p), BHV_ERR_ARG);
    assert_memory_equal(&b, &copy, sizeof b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_chase_straight_ahead),
        cmocka_unit_test(test_chase_turns_to_side_ball),
        cmocka_unit_test(test_kick_choice),
        cmocka_unit_test(test_search_scans_within_limits),
        cmocka_unit_test(test_goalie_holds_spot),
        cmocka_unit_test(test_bad_input_leaves_state),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
