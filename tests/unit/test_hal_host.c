/* test_hal_host.c - the host platform's radio queue (fed only by the robot's answers), clock,
 * its calls into the robot (hal_host_deliver_*), and the robot's answers to it. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "host/hal_host.h"
#include "robot.h"

/* An answer carrying a 3-byte packet that starts with `tag`. */
static hal_commands_t answer_with_packet(uint8_t tag)
{
    hal_commands_t cmd;
    hal_commands_clear(&cmd);
    cmd.radio_valid = true;
    cmd.radio.len = 3;
    cmd.radio.data[0] = tag;
    cmd.radio.data[1] = 2;
    cmd.radio.data[2] = 3;
    return cmd;
}

static void test_radio_queue_fifo_and_full(void **state)
{
    (void)state;
    static hal_t hal;
    hal_host_init(&hal);
    for (int i = 0; i < HAL_HOST_RADIO_QUEUE; i++) {
        const hal_commands_t cmd = answer_with_packet((uint8_t)i);
        assert_int_equal(hal_host_apply_radio(&hal, &cmd), HAL_OK);
    }
    /* A full queue refuses, counts, and keeps what it holds. */
    const hal_commands_t one_more = answer_with_packet(0xee);
    assert_int_equal(hal_host_apply_radio(&hal, &one_more), HAL_ERR_FULL);
    assert_int_equal(hal.radio_refused, 1);
    hal_radio_packet_t p;
    for (int i = 0; i < HAL_HOST_RADIO_QUEUE; i++) {
        assert_true(hal_host_radio_pop(&hal, &p));
        assert_int_equal(p.len, 3);
        assert_int_equal(p.data[0], i); /* oldest first */
        assert_int_equal(p.data[2], 3);
    }
    assert_false(hal_host_radio_pop(&hal, &p));
    /* Emptied, it takes packets again, and the order holds across the wrap of its ring. */
    for (int i = 0; i < 3; i++) {
        const hal_commands_t cmd = answer_with_packet((uint8_t)(40 + i));
        assert_int_equal(hal_host_apply_radio(&hal, &cmd), HAL_OK);
    }
    for (int i = 0; i < 3; i++) {
        assert_true(hal_host_radio_pop(&hal, &p));
        assert_int_equal(p.data[0], 40 + i);
    }
    assert_false(hal_host_radio_pop(&hal, &p));
}

static void test_radio_rejects_bad_input(void **state)
{
    (void)state;
    static hal_t hal;
    hal_host_init(&hal);
    hal_commands_t cmd = answer_with_packet(1);
    cmd.radio.len = HAL_RADIO_MAX_BYTES + 1;
    assert_int_equal(hal_host_apply_radio(&hal, &cmd), HAL_ERR_TOO_LONG);
    assert_int_equal(hal_host_apply_radio(&hal, NULL), HAL_ERR_ARG);
    assert_int_equal(hal_host_apply_radio(NULL, &cmd), HAL_ERR_ARG);
    /* An answer without a packet queues nothing, whatever its radio bytes hold. */
    cmd = answer_with_packet(1);
    cmd.radio_valid = false;
    assert_int_equal(hal_host_apply_radio(&hal, &cmd), HAL_OK);
    assert_int_equal(hal.radio_count, 0);
    assert_int_equal(hal.radio_refused, 0);
    /* A packet of the largest length goes through whole. */
    cmd = answer_with_packet(7);
    cmd.radio.len = HAL_RADIO_MAX_BYTES;
    cmd.radio.data[HAL_RADIO_MAX_BYTES - 1] = 0x5a;
    assert_int_equal(hal_host_apply_radio(&hal, &cmd), HAL_OK);
    hal_radio_packet_t p;
    assert_true(hal_host_radio_pop(&hal, &p));
    assert_int_equal(p.len, HAL_RADIO_MAX_BYTES);
    assert_int_equal(p.data[0], 7);
    assert_int_equal(p.data[HAL_RADIO_MAX_BYTES - 1], 0x5a);
}

static void test_clock(void **state)
{
    (void)state;
    static hal_t hal;
    hal_host_init(&hal);
    assert_int_equal(hal_clock_us(&hal), 0);
    hal_host_set_time(&hal, 123456789);
    assert_int_equal(hal_clock_us(&hal), 123456789);
}

static void test_robot_init_rejects_bad_params(void **state)
{
    (void)state;
    static hal_t hal;
    robot_t robot;
    memset(&robot, 0xa5, sizeof robot);
    const robot_params_t bad_number = {.team = ROBOT_TEAM_RED, .number = 0};
    const robot_params_t bad_number_hi = {.team = ROBOT_TEAM_BLUE, .number = FIELD_TEAM_SIZE + 1};
    assert_int_equal(robot_init(&robot, &hal, &bad_number), ROBOT_ERR_ARG);
    assert_int_equal(robot_init(&robot, &hal, &bad_number_hi), ROBOT_ERR_ARG);
    assert_int_equal(robot_init(&robot, &hal, NULL), ROBOT_ERR_ARG);
    /* Refused parameters leave the state as it was. */
    assert_int_equal(((uint8_t *)&robot)[0], 0xa5);
    const robot_params_t ok = {.team = ROBOT_TEAM_BLUE, .number = 4};
    assert_int_equal(robot_init(&robot, &hal, &ok), ROBOT_OK);
    assert_int_equal(robot.params.number, 4);
}

static void test_robot_counts_frames(void **state)
{
    (void)state;
    static hal_t hal;
    static robot_t robot;
    static uint8_t plane[HAL_CAM_WIDTH * HAL_CAM_HEIGHT];
    const robot_params_t ok = {.team = ROBOT_TEAM_RED, .number = 2};
    hal_host_init(&hal);
    assert_int_equal(robot_init(&robot, &hal, &ok), ROBOT_OK);
    hal_camera_frame_t frame = {.y = plane,
                                .u = plane,
                                .v = plane,
                                .width = HAL_CAM_WIDTH,
                                .height = HAL_CAM_HEIGHT,
                                .stride = HAL_CAM_WIDTH,
                                .t_us = 1000};
    hal_commands_t out;
    robot_on_camera(&robot, &frame, &out);
    assert_int_equal(robot.counters.camera_frames, 1);
    /* A frame without planes is ignored, not dereferenced. */
    frame.y = NULL;
    robot_on_camera(&robot, &frame, &out);
    assert_int_equal(robot.counters.camera_frames, 1);
    hal_sensor_frame_t sens = {.t_us = 8000};
    robot_on_sensors(&robot, &sens, &out);
    assert_int_equal(robot.counters.sensor_frames, 1);
}

/* The one way in: a delivered frame sets the clock to its time and reaches the robot, and the
 * team packet of the robot's answer lands in the queue, the same bytes; a teammate's packet
 * arrives at the time given. */
static void test_deliver_sets_clock_calls_robot_queues_its_packet(void **state)
{
    (void)state;
    static hal_t hal_a, hal_b;
    static robot_t a, b;
    static uint8_t plane[HAL_CAM_WIDTH * HAL_CAM_HEIGHT];
    memset(plane, 128, sizeof plane);
    const robot_params_t pa = {.team = ROBOT_TEAM_RED, .number = 2, .seed = 1};
    const robot_params_t pb = {.team = ROBOT_TEAM_RED, .number = 3, .seed = 1};
    hal_host_init(&hal_a);
    hal_host_init(&hal_b);
    assert_int_equal(robot_init(&a, &hal_a, &pa), ROBOT_OK);
    assert_int_equal(robot_init(&b, &hal_b, &pb), ROBOT_OK);
    hal_camera_frame_t frame = {.y = plane,
                                .u = plane,
                                .v = plane,
                                .width = HAL_CAM_WIDTH,
                                .height = HAL_CAM_HEIGHT,
                                .stride = HAL_CAM_WIDTH,
                                .body_height_mm = 160};
    hal_commands_t out;
    uint32_t packets = 0;
    /* One second of camera frames: the robot answers with a team packet at 8 Hz. */
    for (int k = 1; k <= 30; k++) {
        frame.t_us = (int64_t)k * HAL_CAM_PERIOD_US;
        memset(&out, 0xa5, sizeof out); /* the platform clears the answer before the call */
        assert_int_equal(hal_host_deliver_camera(&hal_a, &a, &frame, &out), HAL_OK);
        assert_int_equal(hal_clock_us(&hal_a), frame.t_us);
        assert_int_equal(a.counters.camera_frames, (uint32_t)k);
        hal_radio_packet_t p;
        if (out.radio_valid) {
            packets++;
            assert_true(hal_host_radio_pop(&hal_a, &p));
            assert_int_equal(p.len, out.radio.len);
            assert_memory_equal(p.data, out.radio.data, p.len);
            /* b takes it as a teammate's, at the time the radio hands it over */
            const int64_t arrival_us = frame.t_us + 200000;
            assert_int_equal(hal_host_deliver_radio(&hal_b, &b, arrival_us, &p), ROBOT_OK);
            assert_int_equal(hal_clock_us(&hal_b), arrival_us);
        } else {
            assert_int_equal(out.radio.len, 0);
        }
        assert_false(hal_host_radio_pop(&hal_a, &p)); /* nothing queued but the answer's packet */
    }
    assert_true(packets >= 7 && packets <= 9);
    assert_int_equal(b.counters.radio_received, packets);
    assert_int_equal(b.counters.radio_dropped, 0);

    hal_sensor_frame_t sens = {.t_us = 31 * HAL_CAM_PERIOD_US + HAL_SENSOR_PERIOD_US};
    assert_int_equal(hal_host_deliver_sensors(&hal_a, &a, &sens, &out), HAL_OK);
    assert_int_equal(hal_clock_us(&hal_a), sens.t_us);
    assert_int_equal(a.counters.sensor_frames, 1);
    assert_true(out.legs_valid); /* the walk engine answers every sensor frame */

    /* Null pointers: refused, the robot not called, the clock as it was. */
    assert_int_equal(hal_host_deliver_camera(&hal_a, NULL, &frame, &out), HAL_ERR_ARG);
    assert_int_equal(hal_host_deliver_camera(&hal_a, &a, NULL, &out), HAL_ERR_ARG);
    assert_int_equal(hal_host_deliver_sensors(NULL, &a, &sens, &out), HAL_ERR_ARG);
    assert_int_equal(hal_host_deliver_sensors(&hal_a, &a, &sens, NULL), HAL_ERR_ARG);
    assert_int_equal(hal_host_deliver_radio(&hal_b, NULL, 1, NULL), ROBOT_ERR_ARG);
    assert_int_equal(a.counters.camera_frames, 30);
    assert_int_equal(a.counters.sensor_frames, 1);
    assert_int_equal(hal_clock_us(&hal_a), sens.t_us);
    /* A null packet is the robot's to judge: dropped and counted. */
    assert_int_equal(hal_host_deliver_radio(&hal_b, &b, 5, NULL), ROBOT_ERR_PACKET);
    assert_int_equal(b.counters.radio_dropped, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_radio_queue_fifo_and_full),
        cmocka_unit_test(test_radio_rejects_bad_input),
        cmocka_unit_test(test_clock),
        cmocka_unit_test(test_robot_init_rejects_bad_params),
        cmocka_unit_test(test_robot_counts_frames),
        cmocka_unit_test(test_deliver_sets_clock_calls_robot_queues_its_packet),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
