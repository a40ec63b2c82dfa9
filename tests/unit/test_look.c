/* test_look.c - the active-localisation glance (behavior/look.h) against timelines worked out by
 * hand from its parameters: when a glance starts, what the head does, when it ends, the gaps. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "behavior/look.h"

#define FRAME_US 33333

static look_params_t params(void)
{
    const look_params_t p = {.dwell_us = 300000, .gap_us = 2000000, .gap_unsure_us = 1000000, .tilt_bam = -910};
    return p;
}

static look_in_t want(int64_t t_us, int32_t bearing_bam)
{
    const look_in_t in = {.t_us = t_us,
                          .wanted = true,
                          .unsure = false,
                          .allowed = true,
                          .target_valid = true,
                          .target_bearing_bam = bearing_bam};
    return in;
}

/* Runs frames from t0 to t1 (exclusive) and returns how many of them glanced. */
static int glancing_frames(look_t *l, look_in_t in, int64_t t0, int64_t t1)
{
    int n = 0;
    look_out_t out;
    for (int64_t t = t0; t < t1; t += FRAME_US) {
        in.t_us = t;
        assert_int_equal(look_update(l, &in, &out), LOOK_OK);
        n += out.glancing;
    }
    return n;
}

static void test_glance_timeline(void **state)
{
    (void)state;
    look_t l;
    const look_params_t p = params();
    assert_int_equal(look_init(&l, &p), LOOK_OK);
    look_out_t out;
    look_in_t in = want(1000000, 8000);
    assert_int_equal(look_update(&l, &in, &out), LOOK_OK);
    assert_true(out.glancing);
    assert_int_equal(out.head.pan_bam, 8000);
    assert_int_equal(out.head.tilt_bam, -910);
    /* The target moves (the robot turns): the glance keeps the bearing it started with. */
    in.t_us = 1100000;
    in.target_bearing_bam = 9000;
    assert_int_equal(look_update(&l, &in, &out), LOOK_OK);
    assert_int_equal(out.head.pan_bam, 8000);
    /* It ends at 1.3 s; the next may start at 1.3 + 2.0 = 3.3 s, not before. */
    in.t_us = 1300000;
    assert_int_equal(look_update(&l, &in, &out), LOOK_OK);
    assert_false(out.glancing);
    assert_int_equal(glancing_frames(&l, in, 1300000, 3300000), 0);
    in.t_us = 3300000;
    assert_int_equal(look_update(&l, &in, &out), LOOK_OK);
    assert_true(out.glancing);
    assert_int_equal(out.head.pan_bam, 9000);
    assert_int_equal(l.glances, 2u);
}

static void test_unsure_glances_more_often(void **state)
{
    (void)state;
    look_t sure, unsure;
    const look_params_t p = params();
    assert_int_equal(look_init(&sure, &p), LOOK_OK);
    assert_int_equal(look_init(&unsure, &p), LOOK_OK);
    look_in_t in = want(0, 1000);
    (void)glancing_frames(&sure, in, FRAME_US, 10000000);
    in.unsure = true;
    (void)glancing_frames(&unsure, in, FRAME_US, 10000000);
    /* 10 s: a glance every 0.3 + 2.0 s -> 5 (starts 0.03, 2.33, 4.63, 6.93, 9.23); every
     * 0.3 + 1.0 s -> 8 (0.03, 1.33, ..., 9.13), to frame rounding. */
    assert_int_equal(sure.glances, 5u);
    assert_int_equal(unsure.glances, 8u);
}

static void test_no_glance_unless_wanted_allowed_and_reachable(void **state)
{
    (void)state;
    look_t l;
    const look_params_t p = params();
    assert_int_equal(look_init(&l, &p), LOOK_OK);
    look_in_t in = want(FRAME_US, 0);
    in.wanted = false;
    assert_int_equal(glancing_frames(&l, in, FRAME_US, 3000000), 0);
    in.wanted = true;
    in.allowed = false;
    assert_int_equal(glancing_frames(&l, in, FRAME_US, 3000000), 0);
    in.allowed = true;
    in.target_valid = false;
    assert_int_equal(glancing_frames(&l, in, FRAME_US, 3000000), 0);
    assert_int_equal(l.glances, 0u);
}

/* The ball comes close in the middle of a glance: the head goes back to it in the same frame,
 * and the glance is over (it does not resume when the ball goes away again). */
static void test_close_ball_ends_the_glance(void **state)
{
    (void)state;
    look_t l;
    const look_params_t p = params();
    assert_int_equal(look_init(&l, &p), LOOK_OK);
    look_out_t out;
    look_in_t in = want(500000, -5000);
    assert_int_equal(look_update(&l, &in, &out), LOOK_OK);
    assert_true(out.glancing);
    in.t_us = 600000;
    in.allowed = false;
    assert_int_equal(look_update(&l, &in, &out), LOOK_OK);
    assert_false(out.glancing);
    in.t_us = 700000;
    in.allowed = true;
    assert_int_equal(look_update(&l, &in, &out), LOOK_OK);
    assert_false(out.glancing);
}

static void test_pan_clamped_and_bad_input(void **state)
{
    (void)state;
    look_t l;
    look_params_t p = params();
    assert_int_equal(look_init(&l, &p), LOOK_OK);
    look_out_t out;
    look_in_t in = want(FRAME_US, 20000); /* 110 deg: beyond the neck's 88 */
    assert_int_equal(look_update(&l, &in, &out), LOOK_OK);
    assert_int_equal(out.head.pan_bam, 16019);
    const look_t before = l;
    assert_int_equal(look_update(&l, NULL, &out), LOOK_ERR_ARG);
    assert_int_equal(look_update(&l, &in, NULL), LOOK_ERR_ARG);
    assert_memory_equal(&l, &before, sizeof l);
    p.dwell_us = 0;
    assert_int_equal(look_init(&l, &p), LOOK_ERR_ARG);
    assert_memory_equal(&l, &before, sizeof l);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_glance_timeline),
        cmocka_unit_test(test_unsure_glances_more_often),
        cmocka_unit_test(test_no_glance_unless_wanted_allowed_and_reachable),
        cmocka_unit_test(test_close_ball_ends_the_glance),
        cmocka_unit_test(test_pan_clamped_and_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
