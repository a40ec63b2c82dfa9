/*
 * walk.h - the parametric trot of CMPack (team report section 5; Chernova & Veloso 2004, "An
 * evolutionary approach to gait learning for four-legged robots", whose GA tunes exactly these
 * parameters): walk command in, 12 leg joint angles out at 125 Hz, plus the odometry of what was
 * commanded.
 *
 * Needs:    hal_walk_cmd_t (vx, vy mm/s, turn bam/s) and the tick length dt_us, every sensor
 *           frame (8000 us).
 * Provides: walk_out_t: leg_joint_bam[12] in hal.h order, the planned foot positions, which feet
 *           are on the ground, IK clamp flags per leg, body height / pitch for the camera model,
 *           and the odometry (x, y mm, heading bam in the odometric frame) integrated from the
 *           rate-limited velocity the walk actually executed.
 * Params:   walk_params_t: per leg pair (front, hind; left and right mirrored) the neutral foot
 *           position, lift and set-down velocities, lift and set-down phases; for the body its
 *           height, pitch, hop and sway amplitudes and the period; speed and acceleration limits;
 *           the leg kinematics (kin.h). walk_default_params() is the hand-tuned gait.
 *
 * Gait (one period T, phase ph in [0, 1)): LF and RH use ph, RF and LH use ph + 1/2 (trot). A leg
 * is in the air for lift <= ph_leg < down and on the ground otherwise; the stance fraction is
 * beta = 1 - (down - lift). On the ground the foot moves linearly from N + D/2 (set-down) to
 * N - D/2 (lift), N the neutral point, D the distance the body covers over the foot during the
 * stance, D = (vx - w y_f, vy + w x_f) * beta * T, (x_f, y_f) the foot's neutral position from the
 * body centre, w the turn rate in rad/s. In the air it follows the cubic Hermite curve from the
 * lift point to the set-down point whose end velocities are the lift and set-down velocity
 * parameters (the swing of length Ts = (down - lift) T), height above the ground clamped at 0.
 * The body: hips at height `height` at the body centre, pitched `pitch` (nose down), plus
 * hop * sin(2 * 2 pi ph) up (two steps per period) and sway * sin(2 pi ph) to the left.
 *
 * All state is in walk_t (caller-owned, no heap, no globals); same inputs -> same outputs.
 */
#ifndef CMPACK_WALK_H
#define CMPACK_WALK_H

#include "fix/fix_pose.h"
#include "hal.h"
#include "motion/kin.h"

/* ERS-7 hip positions from the body centre (DESIGN.md). */
#define WALK_HIP_X_MM 65
#define WALK_HIP_Y_MM_X10 625 /* 62.5 mm */

enum { WALK_PAIR_FRONT = 0, WALK_PAIR_HIND = 1, WALK_PAIR_COUNT = 2 };

typedef struct {
    int32_t neutral_x_mm;     /* foot neutral point from the hip, forward positive */
    int32_t neutral_y_mm;     /* from the hip, outward positive */
    int32_t lift_vel_mm_s[3]; /* foot velocity vs the body at lift-off: x fwd, y out, z up */
    int32_t down_vel_mm_s[3]; /* at set-down */
    q16_t lift_phase_q16;     /* phase of lift-off, [0, 65536) */
    q16_t down_phase_q16;     /* phase of set-down, (lift, 65536] */
} walk_leg_params_t;

typedef struct {
    walk_leg_params_t leg[WALK_PAIR_COUNT];
    int32_t height_mm;      /* hip height above the ground at the body centre */
    bam_t pitch_bam;        /* body pitch, nose down positive */
    int32_t hop_mm;         /* vertical body oscillation amplitude */
    int32_t sway_mm;        /* lateral body oscillation amplitude */
    int32_t period_us;      /* one full gait cycle */
    int32_t foot_radius_mm; /* foot ball radius: the ball centre rides this high */
    /* limits on the executed velocity */
    int32_t max_vx_mm_s;
    int32_t max_vy_mm_s;
    int32_t max_turn_bam_s;
    int32_t max_acc_mm_s2;
    int32_t max_turn_acc_bam_s2;
    kin_leg_params_t kin[WALK_PAIR_COUNT];
} walk_params_t;

typedef struct {
    hal_walk_cmd_t cmd;
    int32_t dt_us; /* tick length, 1..100000 */
} walk_in_t;

typedef struct {
    int32_t leg_joint_bam[HAL_LEG_JOINT_COUNT];
    kin_vec_t foot_leg[HAL_LEG_COUNT]; /* planned foot-ball centre, leg frame (kin.h) */
    uint8_t stance_mask;               /* bit i set: leg i (hal_leg_t) on the ground */
    uint8_t clamp_mask;                /* bit i set: leg i's target was clamped by kin_ik */
    hal_walk_cmd_t executed;           /* the rate-limited velocity this tick */
    fix_pose_t odom;
    int32_t body_height_mm;
    bam_t body_pitch_bam;
} walk_out_t;

typedef enum {
    WALK_OK = 0,
    WALK_ERR_ARG,    /* null pointer or dt out of range: state unchanged */
    WALK_ERR_PARAMS, /* parameters invalid: state unchanged */
} walk_status_t;

typedef struct {
    walk_params_t params;
    uint32_t phase;     /* 2^32 = one period */
    hal_walk_cmd_t vel; /* executed (rate-limited) velocity */
    int64_t odom_x_nm;
    int64_t odom_y_nm;
    uint32_t odom_heading; /* 2^32 = one turn */
    uint32_t clamp_count;  /* ticks in which any leg was clamped */
} walk_t;

/* The hand-tuned starting gait (DESIGN.md geometry, ERS-7 kinematics). */
void walk_default_params(walk_params_t *p);

/* Parameter checks: phases ordered, period 80..2000 ms, limits positive, kinematics valid. */
bool walk_params_valid(const walk_params_t *p);

/* Starts at phase 0, standing velocity 0, odometry at the origin. */
walk_status_t walk_init(walk_t *w, const walk_params_t *params);

/* One tick: rate-limit the command, advance the phase, plan the feet, solve the legs, integrate
 * odometry. On WALK_ERR_ARG nothing changes and `out` is untouched. */
walk_status_t walk_update(walk_t *w, const walk_in_t *in, walk_out_t *out);

/* A kick took the legs over: the executed velocity is zero at once (the body stands while it
 * kicks), so odometry does not run on after the kick and the walk restarts from standing. */
void walk_halt(walk_t *w);

/* Resets the odometry to the origin (the local model may re-anchor it). */
void walk_reset_odom(walk_t *w);

/*
 * The pieces, exposed for tests and the walk lab.
 * walk_leg_phase: a leg's own phase (Q16) from the gait phase; walk_swing_progress: for a leg
 * phase returns true if in the air and writes the progress s (Q16, 0 at lift, 1 at set-down), or
 * false on the ground with u (Q16, 0 at set-down, 1 at lift).
 */
q16_t walk_leg_phase(uint32_t phase, hal_leg_t leg);
bool walk_swing_progress(const walk_leg_params_t *lp, q16_t leg_phase_q16, q16_t *progress_q16);

#endif /* CMPACK_WALK_H */
