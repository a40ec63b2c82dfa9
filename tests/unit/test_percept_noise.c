/* test_percept_noise.c - the percept noise models that localisation (loc_percepts.c) and the
 * world model (wm_percepts.c) own, against values worked out by hand from the rules in loc.h
 * and wm.h: which percept is which landmark, when a distance is trusted, each sigma; the ball's
 * reading variance; opponents by the other team's uniform, near sightings merged. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <string.h>

#include <cmocka.h>

#include "field/field.h"
#include "loc/loc.h"
#include "world/wm.h"

#define W 208
#define H 160

static loc_params_t params(void)
{
    loc_params_t p;
    loc_default_params(&p);
    loc_landmarks_from_field(&p, &field_2004);
    return p;
}

/* A percept in the middle of the image, touching no edge. */
static obj_percept_t seen(int32_t dist_mm, bam_t bearing_bam)
{
    obj_percept_t o;
    memset(&o, 0, sizeof o);
    o.visible = true;
    o.distance_mm = dist_mm;
    o.bearing_bam = bearing_bam;
    o.distance_source = OBJ_DIST_SIZE;
    o.x_min = 90;
    o.x_max = 110;
    o.y_min = 40;
    o.y_max = 80;
    return o;
}

static int32_t deg_bam(double d) { return (int32_t)lround(d * 65536.0 / 360.0); }

/* The field's beacon with these colours, found here by scanning the field file. */
static uint8_t beacon_index(uint8_t upper, uint8_t lower)
{
    for (uint8_t i = 0; i < field_2004.beacon_count; i++) {
        if (field_2004.beacons[i].upper == upper && field_2004.beacons[i].lower == lower) {
            return i;
        }
    }
    fail_msg("%s", "beacon not in the field file");
    return 0;
}

static void test_landmark_table(void **state)
{
    (void)state;
    const loc_params_t p = params();
    assert_int_equal(p.landmark_count, field_2004.beacon_count + FIELD_GOAL_COUNT);
    for (uint8_t i = 0; i < field_2004.beacon_count; i++) {
        assert_int_equal(p.landmarks[i].x_mm, field_2004.beacons[i].pos.x_mm);
        assert_int_equal(p.landmarks[i].y_mm, field_2004.beacons[i].pos.y_mm);
    }
    for (uint8_t g = 0; g < FIELD_GOAL_COUNT; g++) {
        const uint8_t k = (uint8_t)(field_2004.beacon_count + g);
        assert_int_equal(p.landmarks[k].x_mm, field_2004.goals[g].end_x_mm);
        assert_int_equal(p.landmarks[k].y_mm, 0);
        const int obj = field_2004.goals[g].color == FIELD_CLASS_CYAN ? OBJ_GOAL_CYAN : OBJ_GOAL_YELLOW;
        assert_int_equal(p.percept.landmark_of_obj[obj], k);
    }
    assert_int_equal(p.percept.landmark_of_obj[OBJ_BALL], LOC_NO_LANDMARK);
    assert_int_equal(p.field_half_length_mm, field_2004.length_mm / 2);
}

static void test_beacon_noise(void **state)
{
    (void)state;
    const loc_params_t p = params();
    obj_out_t objs;
    memset(&objs, 0, sizeof objs);
    objs.percepts[OBJ_BEACON_PINK_CYAN] = seen(2000, 1000);
    loc_obs_t o[LOC_MAX_OBS];
    assert_int_equal(loc_obs_from_percepts(&p, &objs, W, H, o, LOC_MAX_OBS), 1);
    assert_int_equal(o[0].landmark, beacon_index(FIELD_CLASS_PINK, FIELD_CLASS_CYAN));
    assert_int_equal(o[0].bearing_bam, 1000);
    assert_true(o[0].has_distance);
    assert_int_equal(o[0].distance_mm, 2000);
    assert_int_equal(o[0].sigma_distance_mm, 40 + 2000 / 16);
    assert_int_equal(o[0].sigma_bearing_bam, deg_bam(1.5));
    /* Cut by the left edge: 5 deg; cut by the top: no distance (apparent height partial). */
    objs.percepts[OBJ_BEACON_PINK_CYAN].x_min = 0;
    objs.percepts[OBJ_BEACON_PINK_CYAN].y_min = 0;
    assert_int_equal(loc_obs_from_percepts(&p, &objs, W, H, o, LOC_MAX_OBS), 1);
    assert_int_equal(o[0].sigma_bearing_bam, deg_bam(5.0));
    assert_false(o[0].has_distance);
    /* Cut by the bottom edge: no distance either; a percept without a distance source neither. */
    objs.percepts[OBJ_BEACON_PINK_CYAN] = seen(2000, 1000);
    objs.percepts[OBJ_BEACON_PINK_CYAN].y_max = H - 1;
    assert_int_equal(loc_obs_from_percepts(&p, &objs, W, H, o, LOC_MAX_OBS), 1);
    assert_false(o[0].has_distance);
    objs.percepts[OBJ_BEACON_PINK_CYAN] = seen(2000, 1000);
    objs.percepts[OBJ_BEACON_PINK_CYAN].distance_source = OBJ_DIST_NONE;
    assert_int_equal(loc_obs_from_percepts(&p, &objs, W, H, o, LOC_MAX_OBS), 1);
    assert_false(o[0].has_distance);
}

static void test_goal_noise(void **state)
{
    (void)state;
    const loc_params_t p = params();
    obj_out_t objs;
    memset(&objs, 0, sizeof objs);
    objs.percepts[OBJ_GOAL_YELLOW] = seen(1000, -500);
    loc_obs_t o[LOC_MAX_OBS];
    assert_int_equal(loc_obs_from_percepts(&p, &objs, W, H, o, LOC_MAX_OBS), 1);
    assert_int_equal(o[0].landmark, p.percept.landmark_of_obj[OBJ_GOAL_YELLOW]);
    assert_true(o[0].has_distance);
    assert_int_equal(o[0].sigma_distance_mm, 100 + 1000 / 8);
    /* 2 deg + atan(150 / 1000) = 2 + 8.531 deg */
    assert_in_range(o[0].sigma_bearing_bam, deg_bam(10.531) - 3, deg_bam(10.531) + 3);
    /* Cut at the right edge: half the width, 2 + atan(300 / 1000) = 2 + 16.699 deg. */
    objs.percepts[OBJ_GOAL_YELLOW].x_max = W - 1;
    (void)loc_obs_from_percepts(&p, &objs, W, H, o, LOC_MAX_OBS);
    assert_in_range(o[0].sigma_bearing_bam, deg_bam(18.699) - 3, deg_bam(18.699) + 3);
    /* Close by the offset's angle is taken at 300 mm: 2 + atan(150 / 300) = 2 + 26.565 deg. */
    objs.percepts[OBJ_GOAL_YELLOW] = seen(100, 0);
    (void)loc_obs_from_percepts(&p, &objs, W, H, o, LOC_MAX_OBS);
    assert_in_range(o[0].sigma_bearing_bam, deg_bam(28.565) - 3, deg_bam(28.565) + 3);
    /* The foot cut off by the image bottom: bearing only. */
    objs.percepts[OBJ_GOAL_YELLOW] = seen(1000, 0);
    objs.percepts[OBJ_GOAL_YELLOW].y_max = H - 1;
    (void)loc_obs_from_percepts(&p, &objs, W, H, o, LOC_MAX_OBS);
    assert_false(o[0].has_distance);
}

static void test_order_and_capacity(void **state)
{
    (void)state;
    const loc_params_t p = params();
    obj_out_t objs;
    memset(&objs, 0, sizeof objs);
    objs.percepts[OBJ_GOAL_CYAN] = seen(1500, 0);
    objs.percepts[OBJ_BEACON_YELLOW_PINK] = seen(1500, 0);
    objs.percepts[OBJ_BALL] = seen(500, 0); /* not a landmark */
    loc_obs_t o[LOC_MAX_OBS];
    assert_int_equal(loc_obs_from_percepts(&p, &objs, W, H, o, LOC_MAX_OBS), 2);
    assert_int_equal(o[0].landmark, beacon_index(FIELD_CLASS_YELLOW, FIELD_CLASS_PINK)); /* beacons first */
    assert_int_equal(o[1].landmark, p.percept.landmark_of_obj[OBJ_GOAL_CYAN]);
    assert_int_equal(loc_obs_from_percepts(&p, &objs, W, H, o, 1), 1); /* a full buffer stops */
    assert_int_equal(o[0].landmark, beacon_index(FIELD_CLASS_YELLOW, FIELD_CLASS_PINK));
}

static rad_out_t radial_with(const rad_type_t *types, const int32_t (*xy)[2], int n)
{
    rad_out_t r;
    memset(&r, 0, sizeof r);
    r.line_count = 1;
    for (int i = 0; i < n; i++) {
        rad_object_t *o = &r.lines[0].objects[r.lines[0].object_count++];
        o->type = types[i];
        o->x_mm = xy[i][0];
        o->y_mm = xy[i][1];
    }
    return r;
}

static void test_world_readings(void **state)
{
    (void)state;
    wm_params_t p;
    wm_params_default(&p);
    p.team_color = 0; /* red: opponents wear blue */
    obj_percept_t ball = seen(1000, 0);
    ball.x_mm = 1000;
    const rad_type_t types[] = {RAD_BLUE_ROBOT, RAD_RED_ROBOT, RAD_BLUE_ROBOT, RAD_BLUE_ROBOT};
    const int32_t xy[][2] = {{800, 0}, {500, 500}, {900, 100}, {800, 700}};
    const rad_out_t rad = radial_with(types, xy, 4);
    const wm_percepts_in_t in = {.t_us = 5, .ball = &ball, .radial = &rad};
    wm_in_t out;
    wm_readings_from_percepts(&p, &in, &out);
    assert_int_equal(out.ball_count, 1);
    assert_int_equal(out.balls[0].x_mm, 1000);
    assert_int_equal(out.balls[0].var_xx_mm2, (30 + 120) * (30 + 120)); /* 30 mm + 12 % of 1 m */
    assert_int_equal(out.balls[0].var_yy_mm2, 150 * 150);
    /* Blue robots only; (900, 100) is 141 mm from (800, 0): the same robot. */
    assert_int_equal(out.opp_count, 2);
    assert_int_equal(out.opps[0].x_mm, 800);
    assert_int_equal(out.opps[1].y_mm, 700);
    /* The blue team sees the red robot; a ball without a distance is no reading. */
    p.team_color = 1;
    ball.distance_source = OBJ_DIST_NONE;
    wm_readings_from_percepts(&p, &in, &out);
    assert_int_equal(out.ball_count, 0);
    assert_int_equal(out.opp_count, 1);
    assert_int_equal(out.opps[0].x_mm, 500);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_landmark_table), cmocka_unit_test(test_beacon_noise),
        cmocka_unit_test(test_goal_noise),     cmocka_unit_test(test_order_and_capacity),
        cmocka_unit_test(test_world_readings),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
