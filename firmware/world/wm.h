/*
 * wm.h - the composed world model (report section 3): own ball bank, teammates' ball bank,
 * ball trajectory, opponents, team messages.
 *
 * Needs:    per camera frame (wm_update_percepts): time, odometry since the last call, the
 *           global pose from localisation with its covariance, vision's ball percept and the
 *           radial robot points (egocentric), which wm_percepts.c turns into readings with their
 *           noise (wm_update takes readings directly); teammates' reports (wm_merge_report),
 *           which comm/link decodes from their packets.
 * Provides: the ball of least uncertainty (own or teammates', report 3.1) in the global and
 *           egocentric frames with its covariance; its trajectory fit (3.2); opponents in a
 *           rectangle (3.3); teammates' last reports (wm.mates); the report to send (wm_report).
 * Params:   wm_params_t: the two banks' mht_params_t, btraj_params_t and whether to fit the
 *           trajectory each update, the percepts' noise, our team.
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

#include "field/field.h"
#include "fix/fix.h"
#include "vision/obj.h"
#include "vision/radial.h"
#include "world/btraj.h"
#include "world/mht.h"
#include "world/opp.h"

#define WM_MAX_OPP_READINGS 4
#define WM_REPORT_OPPS 3 /* opponent sightings in a report, newest first */
/* Ranges the model accepts (a pose beyond them is refused; reports are clamped by the link). */
#define WM_POS_LIMIT_MM 5000     /* field 4.2 x 2.7 m: generous for global x, y */
#define WM_VAR_MAX_MM2 (1 << 26) /* (8.2 m)^2 */
#define WM_VAR_HEADING_MAX_BAM2 (1 << 30)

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
    fix_odo_t motion;
    wm_pose_t pose;
    uint8_t ball_count;
    mht_reading_t balls[MHT_MAX_READINGS]; /* egocentric */
    uint8_t opp_count;
    wm_opp_reading_t opps[WM_MAX_OPP_READINGS];
} wm_in_t;

typedef struct {
    wm_ball_source_t source;
    int32_t x_mm, y_mm;                         /* global */
    int32_t ego_x_mm, ego_y_mm;                 /* egocentric */
    int32_t vx_mm_s, vy_mm_s;                   /* global, from the chosen filter */
    int32_t var_xx_mm2, var_xy_mm2, var_yy_mm2; /* global */
    int64_t last_seen_us;
} wm_ball_t;

typedef struct {
    wm_ball_t ball;
    btraj_fit_t traj; /* valid when enough history */
    mht_out_t own;    /* the own bank's step */
    mht_out_t team;
} wm_out_t;

/* Readings from percepts (wm_percepts.c): ball sigma = ball_sigma0_mm + ball_sigma_pct % of
 * the distance; opponents are the radial robot points of the other team's uniform, points
 * closer than opp_merge_mm to a kept one being the same robot. */
typedef struct {
    int32_t ball_sigma0_mm;
    int32_t ball_sigma_pct;
    int32_t opp_merge_mm;
} wm_percept_params_t;

typedef struct {
    mht_params_t own;
    mht_params_t team;
    btraj_params_t traj;
    /* Fit the trajectory every update (wm_out_t.traj); when false the history is still kept
     * and the fit stays invalid. Its 16 fits are the world model's dearest step, and only the
     * goalie's behaviour reads the fit (role_goalie's block), so field players skip it. */
    bool fit_trajectory;
    wm_percept_params_t percept;
    uint8_t team_color; /* 0 red, 1 blue: opponents wear the other uniform */
} wm_params_t;

/* One camera frame from percepts. */
typedef struct {
    int64_t t_us;
    fix_odo_t motion;
    wm_pose_t pose;
    const obj_percept_t *ball; /* this frame's ball percept */
    const rad_out_t *radial;   /* this frame's radial vision */
} wm_percepts_in_t;

/* What a robot tells its teammates (report section 3), global frame, absolute times. */
typedef struct {
    int32_t x_mm, y_mm;
    int64_t t_us; /* when it was seen */
} wm_report_opp_t;

typedef struct {
    int64_t t_us;
    wm_pose_t pose;
    bool ball_valid;
    int32_t ball_x_mm, ball_y_mm;
    int32_t ball_vx_mm_s, ball_vy_mm_s;
    int32_t ball_var_xx_mm2, ball_var_xy_mm2, ball_var_yy_mm2;
    int64_t ball_seen_us; /* its last reading */
    uint8_t opp_count;
    wm_report_opp_t opp[WM_REPORT_OPPS];
} wm_report_t;

typedef struct {
    bool known;
    int64_t t_us;
    wm_pose_t pose;
    int64_t ball_seen_us;
} wm_mate_t;

typedef struct {
    wm_params_t params;
    mht_t own;
    mht_t team;
    btraj_t traj;
    opp_t opp;
    wm_pose_t pose;
    int64_t t_us;
    wm_mate_t mates[FIELD_TEAM_SIZE + 1]; /* by player number */
    wm_out_t last;
} wm_t;

/* Defaults for every part; the team colour must then be set by the caller. */
void wm_params_default(wm_params_t *params);
wm_status_t wm_init(wm_t *wm, const wm_params_t *params);
wm_status_t wm_update(wm_t *wm, const wm_in_t *in, wm_out_t *out);

/* The ball of least uncertainty at the last update (WM_BALL_NONE when neither bank has one). */
void wm_ball(const wm_t *wm, wm_ball_t *ball);

/* Opponents seen (own or teammates') in the last 4 s, unsorted, at most max; see opp_alive. */
size_t wm_opponents(const wm_t *wm, opp_sighting_t *out, size_t max);

/* Opponents seen (own or teammates') in the last 4 s inside rect; see opp_query_rect. */
size_t wm_opponents_in_rect(const wm_t *wm, const opp_rect_t *rect, opp_sighting_t *hits, size_t max_hits);

/* The frame's percepts as readings (wm_percepts.c), then wm_update. */
wm_status_t wm_update_percepts(wm_t *wm, const wm_percepts_in_t *in, wm_out_t *out);
/* The readings wm_update_percepts hands to wm_update (in's pointers must be set). */
void wm_readings_from_percepts(const wm_params_t *params, const wm_percepts_in_t *in, wm_in_t *out);
void wm_percept_params_default(wm_percept_params_t *params);

/* A teammate's report (sender 1..FIELD_TEAM_SIZE), received at now_us: its pose and ball are
 * kept in mates[sender]; its ball is merged into the team bank when it took a new reading since
 * its previous report, its opponents into the opponent tracker. */
wm_status_t wm_merge_report(wm_t *wm, uint8_t sender, const wm_report_t *report, int64_t now_us);

/* Our report for now_us: own pose, own most likely ball, the newest own opponent sightings. */
void wm_report(const wm_t *wm, int64_t now_us, wm_report_t *out);

#endif /* CMPACK_WM_H */
