/*
 * klab.h - the kick lab: the robot learning what its kicks do, with its own vision and
 * localisation and no outside sensor (report section 6). Two procedures, one per lab mode,
 * each a loop of trials; a person (in the simulator: the lab tool) only puts the ball down.
 *
 *   KLAB_ANGLE (6.1, Table 2)     track the ball with the head; when it has lain within kicking
 *                                 range for settle_frames, kick; t_delay later (the kick's
 *                                 duration as the platform ran it + delay_us + head_extra_us of
 *                                 the kick) fit a line to the ball history (khist.h: the last 25
 *                                 vision frames, vision alone) -> the angle. Fewer than 20 of 25
 *                                 frames with the ball: discarded. The robot never walks.
 *   KLAB_DISTANCE (6.2, Table 3)  approach the ball and kick; stand and localise (localise_us,
 *                                 the head sweeping for landmarks): the robot's pose then is the
 *                                 initial position (it has not moved since the kick); find the
 *                                 ball, approach it until it is closer than near_mm (50 cm),
 *                                 stand and localise, look at the ball (look_us): its position
 *                                 from the pose and the mean percept is the final position.
 *                                 Displacement = final - initial (the report's vector, in the
 *                                 robot's frame at the kick); the kick's distance is the ball's
 *                                 travel, the displacement less where the ball lay at the kick
 *                                 (seen just before it, in the same frame): the library says
 *                                 how far a kick sends the ball from where it lies.
 *
 * Results go to a ring of KLAB_MAX_RESULTS (the oldest dropped; results_n counts all). Every
 * trial ends in a result, kept or with the reason it was discarded.
 *
 * Needs:    bview_t per camera frame (the ball percept, the pose, the kick state).
 * Provides: walk, head, kick commands; klab_t.results.
 */
#ifndef CMPACK_KLAB_H
#define CMPACK_KLAB_H

#include <stdbool.h>
#include <stdint.h>

#include "behavior/bview.h"
#include "behavior/khist.h"
#include "behavior/move.h"
#include "behavior/sk_attack.h"
#include "fix/fix_pose.h"
#include "hal.h"

#define KLAB_MAX_RESULTS 64

typedef enum { KLAB_OFF = 0, KLAB_ANGLE, KLAB_DISTANCE } klab_mode_t;

typedef enum {
    KLAB_OK = 0,
    KLAB_ERR_ARG, /* null pointer or a parameter out of range; state unchanged */
} klab_status_t;

typedef enum {
    KLAB_KEPT = 0,
    KLAB_FEW_FRAMES, /* angle: fewer than min_seen of the 25 frames with the ball */
    KLAB_NO_MOTION,  /* the ball did not move (the kick missed it): angle, slower than
                           hist.min_speed_mm_s; distance, travelled less than min_travel_mm */
    KLAB_NO_KICK,    /* the kick never ran (kick_timeout_us) */
    KLAB_LOST_BALL,  /* distance: the ball not found again (find_timeout_us), or not seen at the end */
    KLAB_VERDICT_COUNT
} klab_verdict_t;

typedef enum {
    KLAB_WAIT = 0,  /* angle: waiting for a ball within range */
    KLAB_APPROACH,  /* distance: walking to the ball to kick it */
    KLAB_KICKED,    /* the kick running, and t_delay (both procedures fit the angle then) */
    KLAB_LOCALISE1, /* distance: standing after the kick */
    KLAB_FIND,      /* distance: to the ball until closer than near_mm */
    KLAB_LOCALISE2, /* distance: standing by the ball */
    KLAB_LOOK,      /* distance: looking at the ball */
} klab_phase_t;

typedef struct {
    klab_mode_t mode;
    hal_kick_t kick;                       /* the kick under test */
    uint32_t settle_frames;                /* the ball within range this many frames running before a kick */
    int32_t delay_us;                      /* report: t_delay = t_kick + 1.0 s */
    int32_t head_extra_us[HAL_KICK_COUNT]; /* more for kicks with much head movement */
    int32_t kick_timeout_us;               /* a kick requested but not run by then: discarded */
    khist_params_t hist;
    sk_attack_params_t attack; /* kicking range and approach (no alignment, no avoiding) */
    move_limits_t move;
    int32_t localise_us;   /* stand and localise */
    int32_t look_us;       /* then look at the ball (distance, the end) */
    int32_t near_mm;       /* report: approach until closer than 50 cm */
    int32_t min_travel_mm; /* a shorter travel is a missed kick, not a weak one */
    int32_t find_timeout_us;
    int32_t search_turn_bam_s;
} klab_params_t;

typedef struct {
    uint32_t trial; /* counted from 0 */
    klab_mode_t mode;
    hal_kick_t kick;
    klab_verdict_t verdict;
    int64_t t_us; /* when it ended */
    /* the trajectory angle, measured in both procedures (a distance trial's robot watches its
     * kicked ball too): angle_verdict is KEPT when the fit passed; an angle trial's is its
     * verdict, a distance trial's the fit's (or the trial's, when it ended before the fit) */
    klab_verdict_t angle_verdict;
    uint32_t frames, seen; /* the window's frames, and those with the ball */
    int32_t angle_bam;     /* egocentric, CCW (angle_verdict KEPT) */
    int32_t speed_mm_s;
    /* distance (attack frame, as the robot believes it) */
    int32_t kick_ball_x_mm, kick_ball_y_mm; /* the ball at the kick, egocentric */
    fix_pose_t initial;                     /* the robot after localising, at the kick */
    q16_t initial_conf_q16, final_conf_q16;
    int32_t final_x_mm, final_y_mm; /* the ball at the end */
    int32_t disp_x_mm, disp_y_mm;   /* final - initial, in the robot's frame at the kick */
    int32_t dist_mm;                /* the ball's travel (KEPT) */
    int32_t travel_angle_bam;       /* its direction, egocentric at the kick, CCW */
} klab_result_t;

typedef struct {
    klab_params_t params;
    khist_t hist;
    sk_attack_t attack;
    head_scan_t scan;
    klab_phase_t phase;
    int64_t phase_us; /* when the phase began */
    int64_t last_t_us;
    uint32_t in_range;     /* frames running with the ball within range */
    uint32_t kicks_before; /* kick_state.kicks at the request */
    bool kick_started;
    hal_head_t head; /* the last head command (held while the ball is not seen) */
    bool ball_known; /* the last seen ball (egocentric; the robot stands) */
    int32_t ball_x_mm, ball_y_mm;
    int64_t look_sx, look_sy; /* the ball percepts summed while looking */
    int32_t look_n;
    klab_result_t cur;
    klab_result_t results[KLAB_MAX_RESULTS]; /* result k at results[k % KLAB_MAX_RESULTS] */
    uint32_t results_n;
} klab_t;

typedef struct {
    hal_walk_cmd_t walk;
    hal_head_t head;
    hal_kick_t kick;
    klab_phase_t phase;
} klab_out_t;

void klab_default_params(klab_params_t *p, klab_mode_t mode, hal_kick_t kick);
/* The parameters klab_init takes (mode ANGLE or DISTANCE, a HAL kick, times and ranges). */
bool klab_params_ok(const klab_params_t *p);
klab_status_t klab_init(klab_t *lab, const klab_params_t *p);
klab_status_t klab_update(klab_t *lab, const bview_t *v, klab_out_t *out);
/* Result k (counted from 0), NULL when not there (yet or any longer). */
const klab_result_t *klab_result(const klab_t *lab, uint32_t k);

#endif /* CMPACK_KLAB_H */
