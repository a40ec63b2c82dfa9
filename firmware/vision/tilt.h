/*
 * tilt.h - the body's tilt in this frame from objects of known size (issue 28).
 *
 * Needs:    observations from obj (obj.h): for the ball, each beacon and each goal wholly in view, the
 *           elevation of its ray as measured less the elevation its size-based distance implies, with the derivatives of that
 *           residual by a correction of the body's pitch and roll, and its measurement variance.
 * Provides: tilt_est_t: a correction of the body's pitch and roll for this frame (added to the walk's
 *           nominal stance in cam_pose_t), and the tilt's standard deviation as learnt.
 * Params:   tilt_params_t: the learnt SD's start, floor, ceiling and learning rate.
 *
 * Why: a trotting body pitches and rolls by a few degrees (3.7 deg RMS in the simulator's body model,
 *   README issue 28) and its accelerometer cannot follow it (the step impacts swamp gravity); a ground-
 *   plane distance moves by d/h per radian of tilt (tens of percent at 1 m). An object's size gives its
 *   distance independently of the tilt (the ball's angular diameter, a beacon's angular height), so the
 *   elevation it should have is known, and its measured elevation differs by the tilt.
 * Method: maximum a posteriori estimate of t = (pitch, roll) under a zero-mean isotropic Gaussian prior
 *   of variance s^2 per axis and linearised observations r_i + J_i t = noise of variance v_i:
 *       (I + sum_i (s^2/v_i) J_i J_i^T) t = -sum_i (s^2/v_i) J_i r_i        (a 2x2 solve)
 *   (the prior multiplied through by s^2). With no observation the correction is zero (the nominal
 *   stance). One ball straight ahead sees the pitch only (J's roll part is sin(bearing) plus the
 *   camera's lever): the roll then stays near zero, as the prior says. The prior's s^2 is learnt from
 *   the observations themselves: E[r_i^2] = s^2 |J_i|^2 + v_i, so each observation moves s^2 towards
 *   (r_i^2 - v_i) / |J_i|^2 by 1/2^rate_shift (an exponential mean, rounded; a sample is clipped to +-9
 *   times the current s^2 plus the floor, so one false ball cannot blow it up). An ideal camera thus
 *   learns s near zero and keeps its figures; a trotting one learns its wobble.
 * Numbers: angles in Q16 radians, variances in Q32 radians^2 (int64), weights and J in Q16.
 */
#ifndef CMPACK_VISION_TILT_H
#define CMPACK_VISION_TILT_H

#include <stdbool.h>
#include <stdint.h>

#include "fix/fix.h"

#define TILT_OBS_MAX 7 /* the ball, two goals and four beacons */

typedef struct {
    q16_t resid_q16;    /* measured elevation less the size-implied one, rad */
    q16_t j_q16[2];     /* d resid / d (pitch, roll) of the correction */
    int64_t var_q32;    /* the residual's measurement variance, rad^2 */
    bool estimate_only; /* used in this frame's estimate, not to learn the tilt's SD (a goal's: see obj.c) */
} tilt_obs_t;

typedef struct {
    q16_t sd_init_q16;   /* the learnt SD's start, rad */
    q16_t sd_min_q16;    /* its floor */
    q16_t sd_max_q16;    /* its ceiling; the correction is clipped to 3 times it */
    uint32_t rate_shift; /* each observation moves the variance by 1/2^rate_shift of the way */
} tilt_params_t;

typedef struct {
    tilt_params_t params;
    int64_t var_q32; /* the tilt's variance per axis, as learnt */
    uint32_t updates;
} tilt_t;

typedef struct {
    bool applied;         /* false: no correction (zero), the nominal stance */
    bam_t pitch_bam;      /* added to the nominal body pitch (nose down positive) */
    bam_t roll_bam;       /* body roll (left side up positive) */
    q16_t prior_sd_q16;   /* the SD used as prior in this frame */
    uint8_t observations; /* used in this frame */
} tilt_est_t;

typedef enum { TILT_OK = 0, TILT_ERR_ARG } tilt_status_t;

void tilt_default_params(tilt_params_t *params);
void tilt_init(tilt_t *tilt, const tilt_params_t *params);
/* The tilt's SD as learnt so far (Q16 rad). */
q16_t tilt_sd(const tilt_t *tilt);
/* Estimates this frame's correction from n observations (n <= TILT_OBS_MAX; more are refused with
 * TILT_ERR_ARG and nothing changes; n = 0: no correction), then learns the tilt's variance from them. */
tilt_status_t tilt_estimate(tilt_t *tilt, const tilt_obs_t *obs, int n, tilt_est_t *out);

#endif /* CMPACK_VISION_TILT_H */
