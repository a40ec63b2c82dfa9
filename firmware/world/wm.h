/*
 * wm.h - the composed world model (report section 3): own ball bank, teammates' ball bank,
 * ball trajectory, opponents, team messages.
 *
 * Needs:    per camera frame (wm_update): time, odometry since the last call, the global pose
 *           from localisation with its covariance, ball readings and opponent sightings
 *           (egocentric, from vision); per received packet (wm_on_packet): its bytes.
 * Provides: the ball of least uncertainty (own or teammates', report 3.1) in the global and
 *           egocentric frames with its covariance; its trajectory fit (3.2); opponents in a
 *           rectangle (3.3); the team packet to send (wm_make_packet, 8 Hz).
 * Params:   wm_params_t: the two banks' mht_params_t, btraj_params_t, team and number.
 *
 * Frames: the own bank is egocentric (odometry moves it, so it survives localisation jumps);
 * the teammate bank is global (teammates send global estimates; it gets zero motion).
 * Own estimate in global = pose + Rot(heading) p, covariance Rot P Rot' + pose position
 * covariance + (|p| sigma_heading)^2 I (heading error swinging the ball at its range).
 * "Least uncertainty" = the smaller trace of the global position covariance.
 * Teammate merge: the received mean is the reading and its covariance R (report 3.1); a
 * teammate's estimate is merged only when it took a new reading since its previous packet
 * (ball time = t - age changed), so re-sending one sighting at 8 Hz does not count as new
 * evidence. The trajectory history takes the global position of the own best filter each time
 * it takes a reading.
 */
#ifndef CMPACK_WM_H
#define CMPACK_WM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "comm/comm.h"
#include "world/btraj.h"
#include "world/mht.h"
#include "world/opp.h"

#define WM_MAX_OPP_READINGS 4

typedef enum { WM_OK = 0, WM_ERR_ARG, WM_ERR_TIME } wm_status_t;
typedef enum { WM_BALL_NONE = 0, WM_BALL_OWN, WM_BALL_TEAM } wm_ball_source_t;

typedef struct {
    int32_t x_mm, y_mm;
    bam_t heading_bam;
    int32_t var_xx_mm2, var_xy_mm2, var_yy_mm2;
    int32_t var_heading_bam2;
} wm_pose_t;

typedef struct {
    int32_t x_mm, y_mm; /* egocentric */
} wm_opp_reading_t;

typedef struct {
    int64_t t_us;
    mht_motion_t motion;
    wm_pose_t pose;
    uint8_t ball_count;
    mht_reading_t balls[MHT_MAX_READINGS]; /* egocentric */
    uint8_t opp_count;
    wm_opp_reading_t opps[WM_MAX_OPP_READINGS];
} wm_in_t;

typedef struct {
    wm_ball_source_t source;
    int32_t x_mm, y_mm;         /* global */
    int32_t ego_x_mm, ego_y_mm; /* egocentric */
    int32_t vx_mm_s, vy_mm_s;   /* global, from the chosen filter */
    int32_t var_xx_mm2, var_xy_mm2, var_yy_mm2; /* global */
    int64_t last_seen_us;
} wm_ball_t;

typedef struct {
    wm_ball_t ball;
    btraj_fit_t traj;  /* valid when enough history */
    mht_out_t own;     /* the own bank's step */
    mht_out_t team;
} wm_out_t;

typedef struct {
    mht_params_t own;
    mht_params_t team;
    btraj_params_t traj;
    comm_params_t comm;
} wm_params_t;

typedef struct {
    bool known;
    int64_t t_us;
    comm_pose_t pose;
    int64_t ball_seen_us;
} wm_mate_t;

typedef struct {
    wm_params_t params;
    mht_t own;
    mht_t team;
    btraj_t traj;
    opp_t opp;
    comm_t comm;
    wm_pose_t pose;
    int64_t t_us;
    wm_mate_t mates[COMM_TEAM_SIZE + 1];
    wm_out_t last;
} wm_t;

/* Defaults for every part; team and number must then be set by the caller. */
void wm_params_default(wm_params_t *params);
wm_status_t wm_init(wm_t *wm, const wm_params_t *params);
wm_status_t wm_update(wm_t *wm, const wm_in_t *in, wm_out_t *out);

/* The ball of least uncertainty at the last update (WM_BALL_NONE when neither bank has one). */
void wm_ball(const wm_t *wm, wm_ball_t *ball);

/* Opponents seen (own or teammates') in the last 4 s inside rect; see opp_query_rect. */
size_t wm_opponents_in_rect(const wm_t *wm, const opp_rect_t *rect, opp_sighting_t *hits,
                            size_t max_hits);

/* A teammate's packet: decoded, validated (see comm.h), merged. Returns the comm status. */
comm_status_t wm_on_packet(wm_t *wm, const uint8_t *buf, size_t len, int64_t now_us);

/* Our packet for now_us (own pose, own most likely ball, 3 newest own opponent sightings). */
comm_status_t wm_make_packet(wm_t *wm, int64_t now_us, uint8_t *buf, size_t cap, size_t *len);

#endif /* CMPACK_WM_H */
