/* hal_host_robot.c - the host platform's calls into the robot; see hal_host.h.
 *
 * An object of its own, so that a program using only the clock and the radio queue links
 * without the robot (libhal_host comes after libfirmware on the link lines). */
#include "hal_host.h"

#include <stddef.h>

hal_status_t hal_host_deliver_camera(hal_t *hal, robot_t *robot, const hal_camera_frame_t *frame, hal_commands_t *out)
{
    if (hal == NULL || robot == NULL || frame == NULL || out == NULL) {
        return HAL_ERR_ARG;
    }
    hal_host_set_time(hal, frame->t_us);
    hal_commands_clear(out);
    robot_on_camera(robot, frame, out);
    return hal_host_apply_radio(hal, out);
}

hal_status_t hal_host_deliver_sensors(hal_t *hal, robot_t *robot, const hal_sensor_frame_t *frame, hal_commands_t *out)
{
    if (hal == NULL || robot == NULL || frame == NULL || out == NULL) {
        return HAL_ERR_ARG;
    }
    hal_host_set_time(hal, frame->t_us);
    hal_commands_clear(out);
    robot_on_sensors(robot, frame, out);
    return hal_host_apply_radio(hal, out);
}

robot_status_t hal_host_deliver_radio(hal_t *hal, robot_t *robot, int64_t now_us, const hal_radio_packet_t *packet)
{
    if (hal == NULL || robot == NULL) {
        return ROBOT_ERR_ARG;
    }
    hal_host_set_time(hal, now_us);
    return robot_on_radio(robot, packet);
}

robot_status_t hal_host_deliver_game(hal_t *hal, robot_t *robot, int64_t now_us, const hal_gc_packet_t *packet,
                                     hal_commands_t *out)
{
    if (hal == NULL || robot == NULL || out == NULL) {
        return ROBOT_ERR_ARG;
    }
    hal_host_set_time(hal, now_us);
    hal_commands_clear(out);
    return robot_on_game(robot, packet, out);
}
