/*
 * bhv.h - the first simple behaviour (issue 4): the goalie holds its goal, the others chase the
 * ball they see and kick it towards the opponent goal. Uses only the firmware's own percepts
 * and odometry, never the simulator's truth.
 *
 * Needs:    bhv_in_t once per camera frame (ball and goal percepts, egocentric; odometry pose
 *           since kick-off in the robot's start frame: x forward at kick-off, facing the
 *           opponent goal).
 * Provides: bhv_out_t (walk command, head angles, kick request) in hal.h units.
 * Params:   bhv_params_t (role, speeds, gains, kick distance).
 */
#ifndef CMPACK_BHV_H
#define CMPACK_BHV_H

#include <stdbool.h>
#include <stdint.h>

#include "hal.h"

typedef enum { BHV_ROLE_GOALIE = 0, BHV_ROLE_FIELD = 1 } bhv_role_t;

typedef enum {
    BHV_OK = 0,
    BHV_ERR_ARG, /* null pointer or parameter out of range; state unchanged */
} bhv_status_t;

typedef enum { BHV_SEARCH = 0, BHV_CHASE, BHV_KICK, BHV_HOLD } bhv_mode_t;

typedef struct {
    bhv_role_t role;
    int32_t max_fwd_mm_s;        /* e.g. 400 */
    int32_t max_turn_bam_s;      /* e.g. 180 deg/s = 32768 */
    int32_t kick_dist_mm;        /* kick when the ball is this close (and ahead) */
    int32_t kick_cone_bam;       /* ... and within this bearing */
    int32_t goalie_range_mm;     /* the goalie leaves its spot for balls closer than this */
    int32_t search_turn_bam_s;   /* turning speed while searching */
} bhv_params_t;

typedef struct {
    bool ball_seen;
    int32_t ball_bearing_bam;    /* CCW positive, egocentric */
    int32_t ball_distance_mm;
    bool opp_goal_seen;
    int32_t opp_goal_bearing_bam;
    bool own_goal_seen;
    int32_t own_goal_bearing_bam;
    int32_t odo_x_mm, odo_y_mm;  /* odometry pose since kick-off (start frame) */
    int32_t odo_heading_bam;
    int64_t t_us;
} bhv_in_t;

typedef struct {
    hal_walk_cmd_t walk;
    hal_head_t head;
    hal_kick_t kick;
    bhv_mode_t mode;
} bhv_out_t;

typedef struct {
    bhv_params_t params;
    int64_t last_t_us;
    int32_t scan_phase_bam;      /* head scan phase while searching */
    int32_t kicks;
} bhv_t;

void bhv_default_params(bhv_params_t *p, bhv_role_t role);
bhv_status_t bhv_init(bhv_t *b, const bhv_params_t *p);
bhv_status_t bhv_update(bhv_t *b, const bhv_in_t *in, bhv_out_t *out);

#endif /* CMPACK_BHV_H */
