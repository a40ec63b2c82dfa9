/*
 * ksel.h - model-based kick selection (report section 6.3): from the ball's place and the
 * robot's heading (localisation, attack frame) and the kick library's learned effects (mean and
 * spread of angle and distance, motion/klib.h), the kick whose effect best matches the desired
 * trajectory, or the skill that gets one (turn with the ball, dribble) when none does.
 *
 * The criterion (tests/ref/ref_ksel.c computes the same in double precision):
 *
 *   A kick k played at heading h (attack frame, +x at the goal we attack) sends the ball from
 *   B in direction phi ~ N(h + a_k, sa_k^2) a distance D ~ N(d_k, sd_k^2), independent.
 *
 *   P_goal(k, h) = integral over phi in the goal mouth [phi_lo, phi_hi] (seen from B: the posts
 *                  narrowed by the ball's radius) of N(phi) * P(D >= t(phi)) * U(phi) dphi,
 *                  t(phi) = (goal_x - B.x) / cos(phi) the travel to the goal line, U = 0 where an
 *                  opponent (within block_radius_mm of the line, before the goal line) is in
 *                  the way, else 1.
 *   progress(k, h) = E_phi[ c(B) - c(E(phi)) ], the cost of a place c(P) = |G - P| + wall_cost
 *                  max(0, wall_margin - its distance to the nearest wall) (across the mouth we
 *                  attack, the distance to the nearer post's end of the wall), G the goal's
 *                  centre, E(phi) where the ball
 *                  stops rolling d_k from B along u(phi): at the first opponent in the way, at
 *                  the goal line inside the mouth, or after wall_bounces bounces off the walls
 *                  (the field's rectangle less the ball's radius). A bounce reverses the speed
 *                  into the wall, v_n' = e v_n, and friction takes v_t' = v_t - min(mu (1 + e)
 *                  v_n, v_t / 3) along it (impulse on a disc, Coulomb friction, restitution e);
 *                  the roll left goes with the speed squared (a constant rolling deceleration).
 *                  Without the bounces a kick along a wall, which glances off and rolls on,
 *                  would be worth nothing. E_phi by 3-point Gauss-Hermite (phi = mean,
 *                  mean +- sqrt(3) sa, weights 2/3, 1/6, 1/6).
 *   key = P_goal when P_goal >= p_min (any such option ranks above every other), else progress.
 *
 *   Options: every kick in use at the current heading (kick now), and at the heading that points
 *   its mean line at the goal's centre (after turning with the ball), if the robot can stand
 *   there: turning round the ball at turn_radius_mm, its centre must stay within robot_wall_x/y
 *   (|x|, |y|) of the field and out of its own goalie box (x < own_box_x_mm, |y| <
 *   own_box_half_y_mm: a field player may not stand there); else the heading nearest it, in steps of 10 deg towards the current
 *   one, where it can (none: no such option). The best option by key:
 *   KICK now when the best kick at the current heading is within p_tol (scoring) or
 *   progress_tol_mm (else) of it, or the best heading is within heading_tol_bam of the current
 *   one; DRIBBLE (towards the goal's centre) when no option scores, none makes min_progress_mm
 *   and the robot can stand behind the ball facing the goal's centre; else TURN to its heading.
 *
 * Firmware evaluation: the mouth integral as ksel's KSEL_SUBINT sub-intervals of the mouth part
 * within 4 sigma of the mean (each the normal's exact mass between its ends from a table of the
 * normal CDF, times P(D >= t) and U at its midpoint).
 *
 * Needs:    ksel_in_t (attack frame): the ball, the robot's heading, the opponents.
 * Provides: ksel_out_t: the action, its kick and heading, the criterion's values.
 * Params:   ksel_params_t: the field's goal and walls, thresholds, the kicks' models.
 * State:    none across frames but a count (the decision is a function of the input).
 */
#ifndef CMPACK_KSEL_H
#define CMPACK_KSEL_H

#include <stdbool.h>
#include <stdint.h>

#include "fix/fix.h"
#include "hal.h"
#include "motion/klib.h"

#define KSEL_MAX_OPPS 8
#define KSEL_SUBINT 8 /* sub-intervals of the goal mouth's angle */
#define KSEL_MAX_BOUNCES 4

typedef enum {
    KSEL_OK = 0,
    KSEL_ERR_ARG, /* null pointer, parameters or input out of range; nothing changed */
} ksel_status_t;

typedef enum { KSEL_KICK = 0, KSEL_TURN, KSEL_DRIBBLE } ksel_action_t;

/* One kick's learned effect (from the library: ksel_use_library). */
typedef struct {
    bool use;
    int32_t angle_bam; /* mean direction from the robot's heading, CCW */
    int32_t angle_sd_bam;
    int32_t dist_mm;
    int32_t dist_sd_mm;
} ksel_kick_t;

typedef struct {
    int32_t goal_x_mm;    /* the goal line we attack (attack frame) */
    int32_t goal_half_mm; /* half the mouth the ball's centre can pass: posts less the ball */
    int32_t wall_x_mm;    /* the ball's centre stays within |x| <= wall_x, |y| <= wall_y */
    int32_t wall_y_mm;
    q16_t wall_restitution_q16;               /* a bounce keeps this share of the speed into the wall */
    q16_t wall_friction_q16;                  /* the ball's friction against a wall (the tangential loss) */
    int32_t wall_bounces;                     /* bounces a kick's ball is followed through, 0..KSEL_MAX_BOUNCES */
    int32_t wall_margin_mm;                   /* a ball this close to a wall is worth less ... */
    q16_t wall_cost_q16;                      /* ... by this many mm a mm inside the margin */
    int32_t block_radius_mm;                  /* an opponent stops a ball passing this close to its centre */
    q16_t p_min_q16;                          /* an option scores from this probability */
    q16_t p_tol_q16;                          /* kick now when this close to the best scoring option */
    int32_t progress_tol_mm;                  /* ... or this close to the best progress */
    int32_t min_progress_mm;                  /* no option makes this: dribble */
    int32_t heading_tol_bam;                  /* a turn smaller than this is not worth it */
    int32_t turn_radius_mm;                   /* the robot's centre from the ball while it turns */
    int32_t robot_wall_x_mm, robot_wall_y_mm; /* where the robot's centre can be */
    int32_t own_box_x_mm, own_box_half_y_mm;  /* ... and not: its own goalie box, a margin added */
    int32_t min_angle_sd_bam, min_dist_sd_mm; /* floors of the spreads (a library may say 0) */
    ksel_kick_t kicks[HAL_KICK_COUNT];
} ksel_params_t;

typedef struct {
    int32_t ball_x_mm, ball_y_mm; /* attack frame */
    int32_t heading_bam;          /* the robot's, attack frame */
    uint8_t opp_count;            /* <= KSEL_MAX_OPPS */
    int32_t opp_x_mm[KSEL_MAX_OPPS], opp_y_mm[KSEL_MAX_OPPS];
} ksel_in_t;

typedef struct {
    hal_kick_t kick;
    int32_t heading_bam;
    q16_t p_goal_q16;
    int32_t progress_mm;
    int64_t key; /* the ranking above */
} ksel_option_t;

typedef struct {
    ksel_action_t action;
    hal_kick_t kick;            /* KICK: now; TURN: after the turn; DRIBBLE: NONE */
    int32_t target_heading_bam; /* TURN: where to turn; DRIBBLE: the goal's centre */
    ksel_option_t now;          /* the best kick at the current heading */
    ksel_option_t best;         /* the best option */
} ksel_out_t;

typedef struct {
    ksel_params_t params;
    uint32_t updates;
} ksel_t;

/* The 2004 field (field.h), forward and the two head kicks in use, the built-in library. */
void ksel_default_params(ksel_params_t *p);
/* The kicks' effects from a kick library (those in use stay as they are; absent ones unused). */
void ksel_use_library(ksel_params_t *p, const klib_t *lib);
ksel_status_t ksel_init(ksel_t *s, const ksel_params_t *p);
ksel_status_t ksel_update(ksel_t *s, const ksel_in_t *in, ksel_out_t *out);
/* Can the robot stand turn_radius_mm behind the ball at heading_bam (within robot_wall_*)? */
bool ksel_standable(const ksel_params_t *p, const ksel_in_t *in, int32_t heading_bam);
/* One option's criterion (for the tests and the bench): kick k at heading_bam. */
ksel_status_t ksel_evaluate(const ksel_params_t *p, const ksel_in_t *in, hal_kick_t k, int32_t heading_bam,
                            ksel_option_t *out);

#endif /* CMPACK_KSEL_H */
