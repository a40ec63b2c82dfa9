/* robot.c - composition of the firmware modules; see robot.h. */
#include "robot.h"

#include <string.h>

robot_status_t robot_init(robot_t *robot, hal_t *hal, const robot_params_t *params)
{
    if (robot == NULL || params == NULL) {
        return ROBOT_ERR_ARG;
    }
    if (params->number < 1 || params->number > ROBOT_TEAM_SIZE ||
        (params->team != ROBOT_TEAM_RED && params->team != ROBOT_TEAM_BLUE)) {
        return ROBOT_ERR_ARG;
    }
    memset(robot, 0, sizeof(*robot));
    robot->hal = hal;
    robot->params = *params;
    return ROBOT_OK;
}

void robot_on_camera(robot_t *robot, const hal_camera_frame_t *frame, hal_commands_t *out)
{
    hal_commands_clear(out);
    if (frame == NULL || frame->y == NULL || frame->u == NULL || frame->v == NULL) {
        return;
    }
    robot->counters.camera_frames++;
    robot->last_camera_us = frame->t_us;
    out->head_valid = true;
    out->head = robot->head_target;
}

void robot_on_sensors(robot_t *robot, const hal_sensor_frame_t *frame, hal_commands_t *out)
{
    hal_commands_clear(out);
    if (frame == NULL) {
        return;
    }
    robot->counters.sensor_frames++;
    robot->last_sensor_us = frame->t_us;
}

robot_status_t robot_on_radio(robot_t *robot, const hal_radio_packet_t *packet)
{
    if (packet == NULL || packet->len > HAL_RADIO_MAX_BYTES) {
        robot->counters.radio_dropped++;
        return ROBOT_ERR_PACKET;
    }
    robot->counters.radio_received++;
    return ROBOT_OK;
}
