/*
 * robot.h - one robot's firmware: composes the modules into robot_t and answers the platform.
 *
 * Needs:    hal.h frames (camera 30 Hz, sensors 125 Hz, radio packets).
 * Provides: hal_commands_t answers (walk, kick, head, leg joints, radio).
 * Params:   robot_params_t (team colour, player number, role).
 *
 * All state lives in robot_t, which the caller owns: the host runs eight of them in one process.
 */
#ifndef ROBOT_H
#define ROBOT_H

#include "hal.h"

#define ROBOT_TEAM_SIZE 4

typedef enum { ROBOT_TEAM_RED = 0, ROBOT_TEAM_BLUE = 1 } robot_team_t;

typedef enum {
    ROBOT_OK = 0,
    ROBOT_ERR_ARG,     /* null pointer or parameter out of range: state unchanged */
    ROBOT_ERR_PACKET,  /* malformed radio packet: dropped and counted */
} robot_status_t;

typedef struct {
    robot_team_t team;
    uint8_t number; /* 1..ROBOT_TEAM_SIZE; 1 is the goalie */
} robot_params_t;

typedef struct {
    uint32_t camera_frames;
    uint32_t sensor_frames;
    uint32_t radio_received;
    uint32_t radio_dropped;
    uint32_t radio_sent;
} robot_counters_t;

typedef struct {
    hal_t *hal;
    robot_params_t params;
    robot_counters_t counters;
    int64_t last_camera_us;
    int64_t last_sensor_us;
    int64_t next_radio_us;
    hal_head_t head_target;
} robot_t;

robot_status_t robot_init(robot_t *robot, hal_t *hal, const robot_params_t *params);
void robot_on_camera(robot_t *robot, const hal_camera_frame_t *frame, hal_commands_t *out);
void robot_on_sensors(robot_t *robot, const hal_sensor_frame_t *frame, hal_commands_t *out);
robot_status_t robot_on_radio(robot_t *robot, const hal_radio_packet_t *packet);

#endif /* ROBOT_H */
