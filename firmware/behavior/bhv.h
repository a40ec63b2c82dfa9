/*
 * bhv.h - the behaviour (issues 4, 6, 7, 9): the goalie holds its goal, the others chase the
 * ball and kick it towards the opponent goal. Uses only the firmware's own percepts, models
 * and odometry, never the simulator's truth.
 *
 *   ball seen          chase it, kick when it is within kick_dist_mm and kick_cone_bam; the
 *                      kick's side follows the opponent goal's bearing (seen, else from the
 *                      localisation pose): report Fig. 4(b), head kicks send the ball ~70 deg
 *                      aside (HEAD_LEFT to the robot's left = CCW, HEAD_RIGHT to its right).
 *   ball just lost     close and ahead less than lost_kick_us ago (it went under the chin,
 *   under the chin     below the camera's view): kick anyway.
 *   ball not seen      walk to the world model's ball (own or teammates', report 3.1), else
 *                      search (turn on the spot, head sweep).
 *   obstacle ahead     (local model, report 2.2) and the ball not right ahead: sidestep to the
 *                      freer side while walking on slowly.
 *   hooked / wall      (state detection, report 4; the voted game state with its confidence,
 *                      confirmed by an obstacle in front in the local model):
 *                      a field player backs off and turns away for backoff_us, then ignores
 *                      the state for cooldown_us (the 1 s window still holds the old samples).
 *
 * Needs:    bhv_in_t once per camera frame (see the struct; all egocentric).
 * Provides: bhv_out_t (walk command, head angles, kick request) in hal.h units.
 * Params:   bhv_params_t (role, speeds, gains, kick distance, back-off timing).
 */
#ifndef CMPACK_BHV_H
#define CMPACK_BHV_H

#include <stdbool.h>
#include <stdint.h>

#include "behavior/look.h"
#include "fix/fix.h"
#include "hal.h"

typedef enum { BHV_ROLE_GOALIE = 0, BHV_ROLE_FIELD = 1 } bhv_role_t;

typedef enum {
    BHV_OK = 0,
    BHV_ERR_ARG, /* null pointer or parameter out of range; state unchanged */
} bhv_status_t;

typedef enum { BHV_SEARCH = 0, BHV_CHASE, BHV_KICK, BHV_HOLD, BHV_GOTO_WM, BHV_AVOID, BHV_BACKOFF } bhv_mode_t;

/* Game states as st.h numbers them (st_game_t): kept here so bhv does not need st.h. */
#define BHV_GAME_PLAYING 0
#define BHV_GAME_HOOKED 1
#define BHV_GAME_WALL 2

typedef struct {
    bhv_role_t role;
    int32_t max_fwd_mm_s;        /* e.g. 400 */
    int32_t max_turn_bam_s;      /* e.g. 180 deg/s = 32768 */
    int32_t kick_dist_mm;        /* kick when the ball is this close (and ahead) */
    int32_t kick_cone_bam;       /* ... and within this bearing */
    int32_t goalie_range_mm;     /* the goalie leaves its spot for balls closer than this */
    int32_t search_turn_bam_s;   /* turning speed while searching */
    int32_t lost_kick_us;        /* kick a ball lost close and ahead this recently */
    int32_t sidestep_mm_s;       /* sideways speed around an obstacle */
    int32_t backoff_us;          /* backing off when hooked / at a wall: about a second */
    int32_t backoff_mm_s;        /* backwards speed then (positive number) */
    int32_t backoff_turn_bam_s;  /* turn rate then */
    int32_t cooldown_us;         /* state ignored this long after a back-off */
    q16_t backoff_min_conf_q16;  /* voted confidence needed to back off */
    int32_t look_min_ball_mm;    /* a field player glances at landmarks only with the ball this far */
    look_params_t look;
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
    /* World model (wm_ball): the ball of least uncertainty, own or teammates'. */
    bool wm_ball_valid;
    int32_t wm_ball_x_mm, wm_ball_y_mm;   /* egocentric */
    /* Opponent goal bearing from the localisation pose (when confident). */
    bool loc_goal_valid;
    int32_t loc_goal_bearing_bam;
    /* Local model: verdict of the rectangle in front, and which side is freer. */
    bool obstacle_ahead;
    int32_t free_side;                     /* +1 left freer, -1 right freer */
    /* State detection: voted game state (BHV_GAME_*) and its confidence. */
    bool state_valid;
    uint8_t game_state;
    q16_t game_conf_q16;
    /* Motion: a kick is being executed (hal_sensor_frame_t.kick_active). */
    bool kicking;
    /* Localisation's wish for a landmark (look.h) and the landmark to glance at. */
    bool look_wanted;
    bool look_unsure;
    bool look_target_valid;
    int32_t look_target_bearing_bam;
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
    int64_t backoff_until_us;    /* backing off until then */
    int64_t cooldown_until_us;
    int32_t backoff_turn_sign;   /* +1 CCW, -1 CW */
    uint32_t backoffs;
    int64_t close_ball_us;       /* last time the ball was seen close and ahead (0: never) */
    int32_t close_ball_bearing_bam;
    int32_t close_goal_bearing_bam;
    bool close_goal_known;
    look_t look;                 /* the active-localisation glance skill */
} bhv_t;

void bhv_default_params(bhv_params_t *p, bhv_role_t role);
bhv_status_t bhv_init(bhv_t *b, const bhv_params_t *p);
bhv_status_t bhv_update(bhv_t *b, const bhv_in_t *in, bhv_out_t *out);
/* The kick that sends the ball closest to a goal at goal_bearing_bam (egocentric, CCW). */
hal_kick_t bhv_choose_kick(int32_t goal_bearing_bam);

#endif /* CMPACK_BHV_H */
