/*
 * hal_host.h - the host platform: one hal_t per simulated robot, owned by the caller.
 *
 * The simulator (host_sim/) builds camera and sensor frames and hands them, and the teammates'
 * packets, to a robot through hal_host_deliver_*: the one way from the host into the robot
 * (hal.h's direction of calls), so the clock and the radio queue are kept in one place. It
 * drains the radio queue (hal_host_radio_pop) into its radio channel and applies the rest of
 * the answer itself. Nothing here is global, so any number of robots run side by side in one
 * process.
 *
 * This header is for the platform's side only: the firmware's include path does not reach it.
 */
#ifndef HAL_HOST_H
#define HAL_HOST_H

#include "hal.h"
#include "robot.h"

#define HAL_HOST_RADIO_QUEUE 8

struct hal {
    int64_t now_us;
    uint32_t radio_head;
    uint32_t radio_count;
    uint32_t radio_refused; /* packets refused because the queue was full */
    hal_radio_packet_t radio_queue[HAL_HOST_RADIO_QUEUE];
};

void hal_host_init(hal_t *hal);
void hal_host_set_time(hal_t *hal, int64_t now_us);
/* Takes the oldest queued packet; returns false when the queue is empty. */
bool hal_host_radio_pop(hal_t *hal, hal_radio_packet_t *out);
/* Applies the radio part of a command answer: queues its packet when radio_valid is set.
 * HAL_OK (also when there is no packet); HAL_ERR_FULL (counted in radio_refused) or
 * HAL_ERR_TOO_LONG with the queue as it was; HAL_ERR_ARG for a null pointer. */
hal_status_t hal_host_apply_radio(hal_t *hal, const hal_commands_t *cmd);

/* A frame for `robot` (initialised with this hal): the clock reads the frame's t_us, `out` is
 * cleared, the robot answers in it, and its radio part is queued (hal_host_apply_radio). The
 * return is that queueing's status; the rest of `out` is the caller's to apply. HAL_ERR_ARG,
 * robot not called, for a null pointer. */
hal_status_t hal_host_deliver_camera(hal_t *hal, robot_t *robot, const hal_camera_frame_t *frame, hal_commands_t *out);
hal_status_t hal_host_deliver_sensors(hal_t *hal, robot_t *robot, const hal_sensor_frame_t *frame, hal_commands_t *out);
/* A teammate's packet for `robot` at now_us (the clock is set first: the robot time-stamps
 * what it learns by it). The robot's verdict; ROBOT_ERR_ARG for a null hal or robot. */
robot_status_t hal_host_deliver_radio(hal_t *hal, robot_t *robot, int64_t now_us, const hal_radio_packet_t *packet);

/* A game-controller packet for `robot` at now_us (the clock is set first; on the robot it comes
 * over the network, here from the simulator's referee). `out` is cleared and holds the robot's
 * answer (a halted walk when it must stand), for the caller to apply. The robot's verdict;
 * ROBOT_ERR_ARG for a null hal, robot or out. */
robot_status_t hal_host_deliver_game(hal_t *hal, robot_t *robot, int64_t now_us, const hal_gc_packet_t *packet,
                                     hal_commands_t *out);

#endif /* HAL_HOST_H */
