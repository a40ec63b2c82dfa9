/*
 * sk_attack.h - skill: go to the seen ball and kick it towards a direction (the opponent goal).
 *
 *   ball close and ahead  (within kick_dist_mm and kick_cone_bam) kick: the side kick whose
 *                         learned line the goal reaches (within align_tol_bam), else the
 *                         straightest (sk_attack_choose_kick);
 *   ball near, the goal   come round the ball (walk sideways round it, facing it) until the
 *   on no kick's side     goal is within align_tol_bam behind it, or on a head kick's side
 *                         (head_side_min..max_bam from the ball's bearing, where the learned
 *                         head-kick lines of the kick library, motion/klib.h, lie);
 *   else                  chase: turn to the ball, walk faster the better it is ahead, slower
 *                         near it so it is not pushed away; with an obstacle ahead (and the
 *                         ball not right ahead and near) sidestep to the freer side;
 *   ball just lost close  (it went under the chin, below the camera) kick anyway, within
 *   and ahead             lost_kick_us (sk_attack_lost).
 *
 * With model_select (issue 19; report 6.3) a ball nearer than align_dist_mm is played by the
 * kick selection's word (ksel.h) instead of the goal's bearing alone: KICK with its kick once
 * the ball is in range; TURN: come round the ball (as above) until the heading is within
 * turn_done_bam of its target, committed for at most turn_max_us; DRIBBLE: come round until the
 * goal's centre is within dribble_cone_bam of the heading, then walk into the ball at
 * dribble_mm_s for dribble_us. It circles the short way round; where the robot could not stand
 * half-way (a wall, its own box: ksel_standable) it kicks now instead (circle_long_way: it goes
 * the long way round), and after max_skills turns or dribbles in a row without a
 * kick it kicks the best kick for the heading it has. The ball's place and the heading are localisation's (the ball
 * from this frame's percept through the pose), the opponents the world model's.
 *
 * State:  the last moment the ball was seen close and ahead, with the goal's bearing then.
 * Params: sk_attack_params_t.
 */
#ifndef CMPACK_SK_ATTACK_H
#define CMPACK_SK_ATTACK_H

#include <stdbool.h>
#include <stdint.h>

#include "behavior/move.h"
#include "behavior/bview.h"
#include "behavior/ksel.h"
#include "hal.h"
#include "motion/klib.h"

typedef struct {
    int32_t kick_dist_mm;                         /* kick when the ball is this close (and ahead) */
    int32_t kick_cone_bam;                        /* ... and within this bearing */
    int32_t lost_kick_us;                         /* kick a ball lost close and ahead this recently */
    int32_t sidestep_mm_s;                        /* sideways speed around an obstacle */
    bool avoid;                                   /* sidestep obstacles */
    bool remember_close;                          /* keep the close ball for sk_attack_lost */
    int32_t align_dist_mm;                        /* come round a ball nearer than this (0: never) */
    int32_t align_tol_bam;                        /* ... until the goal is this close behind it */
    int32_t head_side_min_bam, head_side_max_bam; /* ... or this far aside: a head kick's */
    int32_t align_side_mm_s;                      /* sideways speed while coming round */
    /* The kicks it chooses from and their mean directions (egocentric, CCW), from the kick
     * library the robot learned (motion/klib.h, sk_attack_use_library; report 6.3). */
    bool kick_use[HAL_KICK_COUNT];
    int32_t kick_angle_bam[HAL_KICK_COUNT];
    /* Model-based selection (ksel.h): off is the attacker of main before issue 19. */
    bool model_select;
    ksel_params_t ksel;
    int32_t turn_done_bam;    /* a turn with the ball is done this close to its target */
    int32_t turn_max_us;      /* ... or after this long */
    int32_t dribble_cone_bam; /* dribble once the goal is this close to the heading */
    int32_t dribble_mm_s;
    int32_t dribble_us;
    uint32_t max_skills;  /* turns / dribbles in a row without a kick, then kick anyway */
    bool circle_long_way; /* the short way round blocked: circle the long way (else kick now) */
} sk_attack_params_t;

typedef struct {
    sk_attack_params_t params;
    int64_t close_ball_us; /* last time the ball was seen close and ahead (0: never / spent) */
    int32_t close_goal_bearing_bam;
    bool close_goal_known;
    uint32_t kicks;
    /* Model-based selection: the selector, the skill it committed to and the kick it chose. */
    ksel_t ksel;
    ksel_action_t plan;       /* KICK: none committed */
    int32_t plan_heading_bam; /* TURN / DRIBBLE: the heading (attack frame) to reach */
    int64_t plan_until_us;    /* the commitment ends */
    hal_kick_t plan_kick;     /* the kick chosen last (for a ball lost close) */
    uint32_t turns, dribbles; /* skills sequenced */
    uint32_t skills_since_kick;
} sk_attack_t;

typedef enum {
    SK_ATTACK_CHASE = 0,
    SK_ATTACK_AVOID,
    SK_ATTACK_KICK,
    SK_ATTACK_ALIGN,
    SK_ATTACK_DRIBBLE
} sk_attack_mode_t;

void sk_attack_default_params(sk_attack_params_t *p);
void sk_attack_init(sk_attack_t *s, const sk_attack_params_t *p);
/* The ball is seen: chase, avoid or kick. Sets walk and kick (the head is the caller's). */
sk_attack_mode_t sk_attack_seen(sk_attack_t *s, const move_limits_t *m, const bview_t *v, hal_walk_cmd_t *walk,
                                hal_kick_t *kick);
/* The ball is not seen: true (and a kick) when it was lost close and ahead just now. */
bool sk_attack_lost(sk_attack_t *s, const bview_t *v, hal_kick_t *kick);
/* Forget the close ball (a kick is running). */
void sk_attack_forget(sk_attack_t *s);
/* The kick directions (and the selection's models) from a kick library (the kicks in use stay
 * as they are). */
void sk_attack_use_library(sk_attack_params_t *p, const klib_t *lib);
/* The kick for a goal at goal_bearing_bam (egocentric, CCW), from the kicks in use and their
 * learned directions: the widest side kick whose line the goal reaches within align_tol_bam (or
 * passes), else the straightest kick in use (FORWARD when none is in use). */
hal_kick_t sk_attack_choose_kick(const sk_attack_params_t *p, int32_t goal_bearing_bam);

#endif /* CMPACK_SK_ATTACK_H */
