/* test_robot.c - the composed firmware (robot.c) at its boundary: bad parameters and a corrupt
 * colour table get a status, arbitrary radio bytes are dropped and counted without harm, a
 * teammate's real packet is taken and the robot's own echo is not, team messages go out at 8 Hz,
 * the walk engine answers every sensor frame, and a robot whose camera is gone stands. Expectations come from the interface contract
 * (hal.h, robot.h) and from counting by hand, not from the code's own output. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "host/hal_host.h"
#include "robot.h"

static robot_t g_a, g_b; /* ~0.5 MB each: not on the stack */
static hal_t g_hal_a, g_hal_b;
static uint8_t g_plane[HAL_CAM_WIDTH * HAL_CAM_HEIGHT];

static uint32_t xs32(uint32_t *s)
{
    uint32_t x = *s;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    *s = x;
    return x;
}

static hal_camera_frame_t grey_frame(int64_t t_us)
{
    hal_camera_frame_t f;
    memset(&f, 0, sizeof f);
    f.y = f.u = f.v = g_plane;
    f.width = HAL_CAM_WIDTH;
    f.height = HAL_CAM_HEIGHT;
    f.stride = HAL_CAM_WIDTH;
    f.t_us = t_us;
    f.body_height_mm = 160;
    return f;
}

static void init_pair(void)
{
    const robot_params_t pa = {.team = ROBOT_TEAM_RED, .number = 2, .seed = 1};
    const robot_params_t pb = {.team = ROBOT_TEAM_RED, .number = 3, .seed = 1};
    hal_host_init(&g_hal_a);
    hal_host_init(&g_hal_b);
    assert_int_equal(robot_init(&g_a, &g_hal_a, &pa), ROBOT_OK);
    assert_int_equal(robot_init(&g_b, &g_hal_b, &pb), ROBOT_OK);
    memset(g_plane, 128, sizeof g_plane);
}

static void test_bad_params_and_corrupt_table(void **state)
{
    (void)state;
    robot_params_t p = {.team = ROBOT_TEAM_BLUE, .number = 2};
    p.max_fwd_mm_s = -1;
    assert_int_equal(robot_init(&g_a, &g_hal_a, &p), ROBOT_ERR_ARG);
    p.max_fwd_mm_s = 0;
    p.color_table = NULL;
    p.color_table_len = 10; /* a length without bytes */
    assert_int_equal(robot_init(&g_a, &g_hal_a, &p), ROBOT_ERR_ARG);
    /* A table file that is not one: refused, and the robot still plays (blind: it searches). */
    static uint8_t junk[70000];
    uint32_t s = 7;
    for (size_t i = 0; i < sizeof junk; i++) {
        junk[i] = (uint8_t)xs32(&s);
    }
    p.color_table = junk;
    p.color_table_len = sizeof junk;
    assert_int_equal(robot_init(&g_a, &g_hal_a, &p), ROBOT_ERR_TABLE);
    memset(g_plane, 128, sizeof g_plane);
    hal_camera_frame_t f = grey_frame(33333);
    hal_commands_t out;
    robot_on_camera(&g_a, &f, &out);
    assert_true(out.walk_valid && out.head_valid);
    assert_int_equal(out.kick, HAL_KICK_NONE);
    assert_int_equal(g_a.vision_out.objects.percepts[0].visible, false);
}

static void test_team_messages_at_8_hz(void **state)
{
    (void)state;
    init_pair();
    hal_commands_t out;
    unsigned sent = 0;
    /* 10 s of camera frames at 30 Hz: at 8 Hz that is 80 packets, give or take the first. */
    for (int k = 1; k <= 300; k++) {
        hal_camera_frame_t f = grey_frame((int64_t)k * HAL_CAM_PERIOD_US);
        robot_on_camera(&g_a, &f, &out);
        if (out.radio_valid) {
            assert_true(out.radio.len > 0 && out.radio.len <= HAL_RADIO_MAX_BYTES);
            sent++;
        }
    }
    assert_in_range(sent, 79, 81);
    assert_int_equal(g_a.counters.radio_sent, sent);
}

static void test_radio_garbage_dropped_teammate_taken_echo_refused(void **state)
{
    (void)state;
    init_pair();
    hal_commands_t out;
    hal_radio_packet_t own;
    memset(&own, 0, sizeof own);
    int64_t t = 0;
    /* Let both robots run a second so they have packets to send. */
    for (int k = 1; k <= 30; k++) {
        t = (int64_t)k * HAL_CAM_PERIOD_US;
        hal_camera_frame_t f = grey_frame(t);
        robot_on_camera(&g_a, &f, &out);
        if (out.radio_valid) {
            own = out.radio;
        }
        robot_on_camera(&g_b, &f, &out);
        if (out.radio_valid) {
            hal_host_set_time(&g_hal_a, t);
            assert_int_equal(robot_on_radio(&g_a, &out.radio), ROBOT_OK); /* a teammate's */
        }
    }
    const uint32_t taken = g_a.counters.radio_received;
    assert_true(taken >= 7); /* eight packets a second from b, at least seven in this second */
    assert_int_equal(g_a.counters.radio_dropped, 0);

    /* Its own packet coming back (an echo) is refused and counted. */
    assert_true(own.len > 0);
    assert_int_equal(robot_on_radio(&g_a, &own), ROBOT_ERR_PACKET);
    assert_int_equal(g_a.counters.radio_dropped, 1);

    /* Arbitrary bytes: every one refused and counted, nothing crashes, the robot goes on. */
    uint32_t s = 99;
    hal_radio_packet_t junk;
    for (int i = 0; i < 2000; i++) {
        junk.len = (uint16_t)(xs32(&s) % (HAL_RADIO_MAX_BYTES + 1));
        for (unsigned b = 0; b < junk.len; b++) {
            junk.data[b] = (uint8_t)xs32(&s);
        }
        assert_int_equal(robot_on_radio(&g_a, &junk), ROBOT_ERR_PACKET);
    }
    /* An over-long length field is refused before any byte is read. */
    junk.len = HAL_RADIO_MAX_BYTES + 1;
    assert_int_equal(robot_on_radio(&g_a, &junk), ROBOT_ERR_PACKET);
    assert_int_equal(robot_on_radio(&g_a, NULL), ROBOT_ERR_PACKET);
    assert_int_equal(g_a.counters.radio_dropped, 1u + 2000u + 2u);
    /* received counts what passed the length check (echo + junk), dropped everything refused */
    assert_int_equal(g_a.counters.radio_received, taken + 1u + 2000u);
    hal_camera_frame_t f = grey_frame(t + HAL_CAM_PERIOD_US);
    robot_on_camera(&g_a, &f, &out);
    assert_true(out.walk_valid);
}

static void test_walk_engine_answers_every_sensor_frame(void **state)
{
    (void)state;
    init_pair();
    hal_commands_t out;
    hal_sensor_frame_t sf;
    memset(&sf, 0, sizeof sf);
    sf.accel_mm_s2[2] = 9807;
    /* ERS-7 joint limits (motion/kin.h cites them): every angle within +-130 deg. */
    const int32_t lim = 130 * 65536 / 360 + 1;
    for (int k = 1; k <= 250; k++) {
        sf.t_us = (int64_t)k * HAL_SENSOR_PERIOD_US;
        if (k % 4 == 0) {
            hal_camera_frame_t f = grey_frame(sf.t_us);
            robot_on_camera(&g_a, &f, &out); /* the behaviour searches: it turns */
        }
        robot_on_sensors(&g_a, &sf, &out);
        assert_true(out.legs_valid);
        for (int j = 0; j < HAL_LEG_JOINT_COUNT; j++) {
            assert_in_range(out.leg_joint_bam[j] + lim, 0, 2 * lim);
        }
    }
    assert_int_equal(g_a.counters.sensor_frames, 250);
    /* A searching robot turns on the spot: the walk odometry's heading has moved. */
    assert_true(g_a.walk_out.odom.heading_bam != 0);
}

/* Robot a walks at 300 mm/s by the override for 0.8 s, a camera frame every fourth sensor frame;
 * the sensor path leaves the walk command to the camera path. Returns the next sensor frame's
 * number; *last_cam_us is the last camera frame's time. */
static int walk_300(hal_commands_t *out, hal_sensor_frame_t *sf, int64_t *last_cam_us)
{
    init_pair();
    const robot_override_t ov = {.walk_valid = true, .walk = {300, 0, 0}};
    robot_set_override(&g_a, &ov);
    memset(sf, 0, sizeof *sf);
    sf->accel_mm_s2[2] = 9807;
    int k = 1;
    for (; k <= 100; k++) {
        sf->t_us = (int64_t)k * HAL_SENSOR_PERIOD_US;
        if (k % 4 == 1) {
            hal_camera_frame_t f = grey_frame(sf->t_us);
            robot_on_camera(&g_a, &f, out);
            *last_cam_us = sf->t_us;
        }
        robot_on_sensors(&g_a, sf, out);
        assert_false(out->walk_valid);
    }
    assert_int_equal(g_a.walk_out.executed.vx_mm_s, 300);
    return k;
}

/* While the motion system kicks (hal_sensor_frame_t.kick_active) the body stands: the walk
 * engine gives no leg angles, its odometry stays where it was, and afterwards it restarts from
 * standing (a walk at full speed before the kick is not resumed at full speed). */
static void test_kick_stops_the_walk_and_its_odometry(void **state)
{
    (void)state;
    hal_commands_t out;
    hal_sensor_frame_t sf;
    int64_t last_cam_us;
    int k = walk_300(&out, &sf, &last_cam_us);
    const fix_pose_t before = g_a.walk_out.odom;
    assert_true(before.x_mm > 150);
    sf.kick_active = true;
    for (; k <= 175; k++) { /* a 0.6 s kick; the camera runs on */
        sf.t_us = (int64_t)k * HAL_SENSOR_PERIOD_US;
        if (k % 4 == 1) {
            hal_camera_frame_t f = grey_frame(sf.t_us);
            robot_on_camera(&g_a, &f, &out);
        }
        robot_on_sensors(&g_a, &sf, &out);
        assert_false(out.legs_valid);
    }
    assert_int_equal(g_a.walk_out.odom.x_mm, before.x_mm);
    assert_int_equal(g_a.walk_out.odom.y_mm, before.y_mm);
    assert_int_equal(g_a.walk.vel.vx_mm_s, 0);
    sf.kick_active = false;
    sf.t_us = (int64_t)k * HAL_SENSOR_PERIOD_US;
    robot_on_sensors(&g_a, &sf, &out);
    assert_true(out.legs_valid);
    /* One 8 ms tick of the default 2000 mm/s^2 limit: 16 mm/s, not 300. */
    assert_int_equal(g_a.walk_out.executed.vx_mm_s, 16);
}

/* The camera gone (no frame for more than eight 30 Hz periods): the sensor path tells the
 * platform to stand instead of walking on with the last frame's command; when frames come back,
 * the behaviour's walk is resumed. The limit is robot.c's ROBOT_CAMERA_STALE_US, 266 ms. */
static void test_camera_gone_stops_the_walk(void **state)
{
    (void)state;
    hal_commands_t out;
    hal_sensor_frame_t sf;
    int64_t last_cam_us;
    int k = walk_300(&out, &sf, &last_cam_us);
    for (; k <= 250; k++) { /* 1.2 s without a picture */
        sf.t_us = (int64_t)k * HAL_SENSOR_PERIOD_US;
        robot_on_sensors(&g_a, &sf, &out);
        const bool stale = sf.t_us - last_cam_us > 266000;
        assert_int_equal(out.walk_valid, stale);
        if (stale) {
            assert_int_equal(out.walk.vx_mm_s, 0);
            assert_int_equal(out.walk.vy_mm_s, 0);
            assert_int_equal(out.walk.turn_bam_s, 0);
        }
    }
    assert_int_equal(g_a.walk_out.executed.vx_mm_s, 0); /* 300 mm/s at 2000 mm/s^2: 0.15 s to stop */
    sf.t_us = (int64_t)k * HAL_SENSOR_PERIOD_US;
    hal_camera_frame_t f = grey_frame(sf.t_us);
    robot_on_camera(&g_a, &f, &out);
    assert_true(out.walk_valid);
    assert_int_equal(out.walk.vx_mm_s, 300);
    robot_on_sensors(&g_a, &sf, &out);
    assert_false(out.walk_valid);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bad_params_and_corrupt_table),
        cmocka_unit_test(test_team_messages_at_8_hz),
        cmocka_unit_test(test_radio_garbage_dropped_teammate_taken_echo_refused),
        cmocka_unit_test(test_walk_engine_answers_every_sensor_frame),
        cmocka_unit_test(test_kick_stops_the_walk_and_its_odometry),
        cmocka_unit_test(test_camera_gone_stops_the_walk),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
