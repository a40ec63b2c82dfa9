/*
 * mht.h - the ball: a bank of Kalman filters (multiple-hypothesis tracking, report section 3.1).
 *
 * Needs:    per step the time, the robot's own motion since the last step (odometry) and up to
 *           MHT_MAX_READINGS ball readings (position + covariance) in the bank's frame.
 * Provides: the most likely ball (mean, velocity, position covariance) and what the step did
 *           with every reading (which filter took it, or which slot a new filter went to).
 * Params:   mht_params_t (friction, process and odometry noise, gate, initial velocity
 *           uncertainty, prune level); mht_params_default() gives the values below.
 *
 * One filter (report 3.1, "Kalman Filter"): state x = (px, py, vx, vy), position in the bank's
 * frame (the robot's egocentric frame for the own bank, the global frame for the teammate bank,
 * which simply gets zero motion).
 *   propagation  x' = F x + B u,  P' = F P F' + G Q G' + Q_odo
 *     F = [Rot  a Rot; 0  f Rot]: rolling friction as linear drag with time constant tau,
 *       f = exp(-dt/tau), a = tau (1 - f) (so x(t) = x0 + v0 tau (1 - e^-t/tau), v = v0 e^-t/tau);
 *       Rot = rotation by -dtheta (the robot turned by dtheta, the world turns back).
 *     B u = -Rot d, with d = (dx, dy) the robot's displacement in its previous frame.
 *     G Q G' = sigma_a^2 [dt^4/4 I, dt^3/2 I; dt^3/2 I, dt^2 I] (white acceleration noise).
 *     Q_odo = ((k_t |d|)^2 + (k_r |dtheta| |p|)^2) I on the position block (odometry error:
 *       a fraction of the translation, and the rotation error swinging the ball at range |p|).
 *   update  z = H x + noise, H = [I 0], r = z - H x, S = H P H' + R, K = P H' S^-1,
 *     x += K r, and P in Joseph form P = (I - K H) P (I - K H)' + K R K', which stays symmetric
 *     positive semi-definite under rounding of K (the report's P - P H' S^-1 H P does not),
 *     then mirrored to exact symmetry.
 * The bank (report 3.1, "Multiple Hypothesis Tracking"): propagate every filter; for each
 * reading the squared Mahalanobis distance d2 = r' S^-1 r to every filter; the nearest takes
 * the update if d2 < gate, otherwise a new filter starts from the reading (position = reading,
 * P_pos = R, velocity 0 with init_vel_sigma); filters whose position covariance trace exceeds
 * prune_var (it "covers the field") are removed. Likelihood order = position covariance trace
 * (smaller = more likely; the same "least uncertainty" rule the report uses between own and
 * teammates' estimates). A full bank evicts its least likely filter for the newcomer, unless
 * the newcomer itself is the least likely (then the reading is dropped, counted).
 *
 * Gate: the report writes "M_i < 3" for the distance r S^-1 r'. As a threshold on d2 that
 * accepts only 77.7 % of the tracked ball's own readings (chi-square, 2 dof: 1 - e^-1.5) and
 * spawns a duplicate hypothesis for the rest; we read 3 as the distance in standard deviations
 * (d2 < 9, 98.9 % of true readings). gate_d2_q16 = 3 << 16 gives the literal reading.
 *
 * Fixed-point scaling (why these scales: mm positions up to 8 km, sub-mm steps of a slow
 * ball in 8 ms, variances from 0.1 mm^2 to (11 m)^2 in int32 without overflow in products):
 *   x_q8[0..1]  position, mm   * 2^8  (MHT_POS_SHIFT): 1/256 mm; +-8388 m range.
 *   x_q8[2..3]  velocity, mm/s * 2^8: a 10 mm/s ball moves 0.08 mm = 20 LSB in 8 ms.
 *   p_q4[i][j]  covariance * 2^4 (MHT_COV_SHIFT): mm^2, mm^2/s, (mm/s)^2 for the pos-pos,
 *               pos-vel and vel-vel blocks. 1/16 mm^2 resolution (0.6 % of a (3 mm)^2
 *               variance, the smallest a tracked ball reaches with 10 mm readings), max
 *               1.3e8 mm^2 = (11.6 m)^2, above prune_var, so a live filter never saturates.
 *               Products take int64 accumulators (fix_mat.h), rounded once per element.
 *   F, K, I-KH  Q16 (dimensionless or 1/s, s); K_vel reaches ~30 1/s, far below 32768.
 *   residual    Mahalanobis and gain take r in mm * 2^2 with S in mm^2 * 2^4 (same unit^2).
 *   d2, gate    Q16.
 *   readings    mm and mm^2 (plain int32), validated on entry (see mht_reading_valid).
 * Accuracy against a double-precision filter on the same inputs: tests/unit/test_mht.c
 * (long random runs) holds |dx| <= MHT_DOC_POS_ERR_MM, |dv| <= MHT_DOC_VEL_ERR_MM_S and a
 * relative covariance error <= 1 %.
 */
#ifndef CMPACK_MHT_H
#define CMPACK_MHT_H

#include <stdbool.h>
#include <stdint.h>

#include "fix/fix.h"
#include "fix/fix_pose.h"

#define MHT_CAPACITY 8         /* filters in one bank */
#define MHT_MAX_READINGS 4     /* readings per step */
#define MHT_POS_SHIFT 8        /* x_q8: mm and mm/s * 2^8 */
#define MHT_COV_SHIFT 4        /* p_q4: mm^2 (and mm^2/s, mm^2/s^2) * 2^4 */
#define MHT_POS_LIMIT_MM 20000 /* readings and states beyond +-20 m are invalid / pruned */
#define MHT_R_MIN_MM2 1        /* reading variance limits, mm^2 */
#define MHT_R_MAX_MM2 (1 << 26)
#define MHT_MAX_SUBSTEP_US 250000      /* a longer dt is propagated in steps of at most this */
#define MHT_MAX_GAP_US 10000000        /* a gap longer than this clears the bank */
#define MHT_VAR_MAX_Q4 (INT32_MAX / 2) /* diagonal clamp: defined behaviour if ever reached */

/* Documented bounds of the fixed-point filter against the double reference (test_mht.c). */
#define MHT_DOC_POS_ERR_MM 1
#define MHT_DOC_VEL_ERR_MM_S 2

typedef enum {
    MHT_OK = 0,
    MHT_ERR_ARG,     /* null pointer, bad parameter or invalid reading: nothing changed */
    MHT_ERR_TIME,    /* time went backwards: nothing changed */
    MHT_ERR_NUMERIC, /* S not positive definite or the gain saturated: filter unchanged */
} mht_status_t;

typedef struct {
    int32_t friction_tau_ms;     /* rolling-friction time constant (> 0) */
    int32_t accel_sigma_mm_s2;   /* process noise: white acceleration, mm/s^2 */
    q16_t odo_trans_frac_q16;    /* odometry translation error, fraction of |d| */
    q16_t odo_rot_frac_q16;      /* odometry rotation error, fraction of |dtheta| */
    q16_t gate_d2_q16;           /* squared Mahalanobis gate */
    int32_t init_vel_sigma_mm_s; /* velocity std of a new filter */
    int32_t prune_var_mm2;       /* prune when var_xx + var_yy exceeds this */
} mht_params_t;

/* A ball reading: position and its covariance (symmetric positive definite), mm and mm^2. */
typedef struct {
    int32_t x_mm;
    int32_t y_mm;
    int32_t var_xx_mm2;
    int32_t var_xy_mm2;
    int32_t var_yy_mm2;
} mht_reading_t;

typedef struct {
    int32_t x_q8[4];    /* px, py (mm * 2^8), vx, vy (mm/s * 2^8) */
    int32_t p_q4[4][4]; /* covariance * 2^4, exactly symmetric */
    int64_t last_update_us;
    uint32_t updates;
    bool active;
} mht_filter_t;

typedef struct {
    int64_t t_us;
    fix_odo_t motion;
    uint8_t reading_count;
    mht_reading_t readings[MHT_MAX_READINGS];
} mht_in_t;

/* The answer of one step. assoc[i]: slot that took reading i (updated or newly started),
 * -1 if the reading was dropped (bank full of more likely filters). */
typedef struct {
    bool valid;    /* at least one filter */
    uint8_t best;  /* slot of the most likely filter */
    uint8_t count; /* active filters */
    int8_t assoc[MHT_MAX_READINGS];
    uint8_t spawned_mask; /* bit i: reading i started a new filter */
    uint8_t pruned_mask;  /* bit s: slot s was pruned or evicted in this step */
    int32_t x_mm, y_mm, vx_mm_s, vy_mm_s;
    int32_t var_xx_mm2, var_xy_mm2, var_yy_mm2;
    int64_t last_update_us;
} mht_out_t;

typedef struct {
    uint32_t steps;
    uint32_t updates;
    uint32_t spawned;
    uint32_t pruned;
    uint32_t evicted;
    uint32_t dropped;  /* readings refused because the bank was full of likelier filters */
    uint32_t rejected; /* steps refused (bad input) */
    uint32_t numeric;  /* updates refused by mht_filter_update (numeric guard) */
} mht_counters_t;

typedef struct {
    mht_params_t params;
    mht_filter_t filters[MHT_CAPACITY];
    int64_t t_us;
    bool started;
    mht_counters_t counters;
} mht_t;

void mht_params_default(mht_params_t *params);
bool mht_params_valid(const mht_params_t *params);

/* NULL params: the defaults. Returns MHT_ERR_ARG (mht untouched) on invalid params. */
mht_status_t mht_init(mht_t *mht, const mht_params_t *params);

/* One step: propagate to in->t_us, take the readings, prune, answer. Bad input: status, no
 * change (out->valid false). */
mht_status_t mht_step(mht_t *mht, const mht_in_t *in, mht_out_t *out);

/* The most likely filter, as mht_step reports it, without stepping. */
void mht_best(const mht_t *mht, mht_out_t *out);

/* Drops every filter (robot picked up, kidnapped). */
void mht_clear(mht_t *mht);

/* ---- one filter (used by the bank; public for tests, benchmarks and the replay tool) */
bool mht_reading_valid(const mht_reading_t *z);
void mht_filter_start(mht_filter_t *f, const mht_params_t *params, const mht_reading_t *z, int64_t t_us);
/* dt_us in [0, MHT_MAX_SUBSTEP_US]. */
mht_status_t mht_filter_propagate(mht_filter_t *f, const mht_params_t *params, const fix_odo_t *motion, int32_t dt_us);
/* Squared Mahalanobis distance of z, Q16 (FIX_MAX if S is not positive definite). */
q16_t mht_filter_distance(const mht_filter_t *f, const mht_reading_t *z);
mht_status_t mht_filter_update(mht_filter_t *f, const mht_reading_t *z, int64_t t_us);
/* var_xx + var_yy in mm^2 * 2^4 (the likelihood order: smaller is likelier). */
int64_t mht_filter_trace_q4(const mht_filter_t *f);

#endif /* CMPACK_MHT_H */
