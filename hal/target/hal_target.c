/*
 * hal_target.c - the ERS-7 platform stub: static buffers, no OS.
 *
 * On the real robot the OPEN-R system delivers camera and sensor frames; this stub stands in for
 * it with static buffers filled by the frame grabber (here: left as they are) so that the whole
 * firmware links, sizes and runs as a freestanding MIPS image. hal_mem.c provides the only libc
 * the firmware may use.
 */
#include "hal.h"
#include "robot.h"

#include <string.h>

#define HAL_TARGET_STACK_BYTES (64 * 1024)
#define HAL_TARGET_RADIO_QUEUE 4

struct hal {
    int64_t now_us;
    uint32_t radio_head;
    uint32_t radio_count;
    hal_radio_packet_t radio_queue[HAL_TARGET_RADIO_QUEUE];
};

/* The stub's world: one robot, its frames and its platform state. Statics are allowed here,
 * in the platform layer, never in firmware/. */
static uint8_t hal_target_stack[HAL_TARGET_STACK_BYTES] __attribute__((aligned(16)));
uint8_t *const hal_target_stack_top_ptr = hal_target_stack + HAL_TARGET_STACK_BYTES;
static uint8_t cam_y[HAL_CAM_HEIGHT][HAL_CAM_WIDTH];
static uint8_t cam_u[HAL_CAM_HEIGHT][HAL_CAM_WIDTH];
static uint8_t cam_v[HAL_CAM_HEIGHT][HAL_CAM_WIDTH];
static struct hal hal_target;
/* The wireless stack's last game-controller datagram (the referee's UDP broadcast), put here by
 * the network driver; len 0 when none has come since the robot took the last one. Not static:
 * the driver outside this file writes it. */
extern hal_gc_packet_t hal_target_gc_rx;
hal_gc_packet_t hal_target_gc_rx;
static robot_t robot_target;

int64_t hal_clock_us(const hal_t *hal) { return hal->now_us; }

/* The wireless stack's queue, fed only from the robot's answers (hal_target_apply). */
static hal_status_t radio_push(hal_t *hal, const hal_radio_packet_t *pkt)
{
    if (pkt->len > HAL_RADIO_MAX_BYTES) {
        return HAL_ERR_TOO_LONG;
    }
    if (hal->radio_count >= HAL_TARGET_RADIO_QUEUE) {
        return HAL_ERR_FULL;
    }
    uint32_t slot = (hal->radio_head + hal->radio_count) % HAL_TARGET_RADIO_QUEUE;
    hal->radio_queue[slot].len = pkt->len;
    memcpy(hal->radio_queue[slot].data, pkt->data, pkt->len);
    hal->radio_count++;
    return HAL_OK;
}

static void hal_target_apply(hal_t *hal, const hal_commands_t *cmd)
{
    /* The joint servos and the wireless stack sit here on the robot. */
    if (cmd->radio_valid) {
        (void)radio_push(hal, &cmd->radio);
    }
}

void hal_target_main(void);

void hal_target_main(void)
{
    const robot_params_t params = {.team = ROBOT_TEAM_RED, .number = 2};
    hal_commands_t cmd;
    hal_camera_frame_t cam = {0};
    hal_sensor_frame_t sens = {0};

    (void)robot_init(&robot_target, &hal_target, &params);
    cam.y = &cam_y[0][0];
    cam.u = &cam_u[0][0];
    cam.v = &cam_v[0][0];
    cam.width = HAL_CAM_WIDTH;
    cam.height = HAL_CAM_HEIGHT;
    cam.stride = HAL_CAM_WIDTH;
    for (;;) {
        /* One camera frame per four sensor frames (30 Hz against 125 Hz, close enough for the stub). */
        for (int i = 0; i < 4; i++) {
            hal_target.now_us += HAL_SENSOR_PERIOD_US;
            sens.t_us = hal_target.now_us;
            robot_on_sensors(&robot_target, &sens, &cmd);
            hal_target_apply(&hal_target, &cmd);
        }
        if (hal_target_gc_rx.len > 0) {
            (void)robot_on_game(&robot_target, &hal_target_gc_rx, &cmd);
            hal_target_apply(&hal_target, &cmd);
            hal_target_gc_rx.len = 0;
        }
        cam.t_us = hal_target.now_us;
        cam.frame_index++;
        robot_on_camera(&robot_target, &cam, &cmd);
        hal_target_apply(&hal_target, &cmd);
        if (hal_target.radio_count > 0) { /* the stub's radio: a packet is "sent" by dropping it */
            hal_target.radio_head = (hal_target.radio_head + 1u) % HAL_TARGET_RADIO_QUEUE;
            hal_target.radio_count--;
        }
    }
}
