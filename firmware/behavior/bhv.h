/*
 * bhv.h - the behaviour: a role picks skills, each skill a small state machine of its own,
 * all reading one view of the world (bview.h), never the simulator's truth.
 *
 *   roles     team.c         who plays what (team play): the goalie is player 1; the field
 *                            player soonest at the ball attacks, of the others the one nearer
 *                            our goal defends, the other supports (report section 7);
 *                            without team play every field player is a FIELD player (the
 *                            all-chase team, kept as the baseline);
 *             role_field.c   the attacker (and FIELD): chase the ball and kick it at the
 *                            opponent goal; back off when hooked or at a wall; go to the world
 *                            model's ball when not seen; search when nothing is known; glance at
 *                            landmarks on the way when localisation asks;
 *             role_support.c supporter and defender: walk to the positioning target facing
 *                            the ball (position.h: constraint-based or potential fields); a
 *                            supporter near the ball and a defender at a ball deep in our
 *                            half play it with role_field.c's skills;
 *             role_goalie.c  hold its spot facing the ball, step across to block a ball rolling
 *                            at the goal (the trajectory fit), clear a ball in the goalie box.
 *   skills    sk_attack      go to the seen ball and kick it towards the goal (chase, sidestep
 *                            obstacles, kick, the ball lost under the chin);
 *             sk_backoff     back off and turn away (hooked / wall), then a cooldown;
 *             look           glance at a landmark and give the head back: on the way to a
                            far ball when localisation asks, and beside the ball too when it
                            has had no landmark for 2 s (bview.h look_starved), never in a kick;
 *             move.h         walking and head motions they are made of (track, scan, sweep).
 *   game      bhv_game.c     the game controller's state over all of it (game.h): stand
 *                            still, walk to the kick-off pose, keep off the ball at the
 *                            opponents' kick-off;
 *   a kick    while the motion system kicks (view.kick.active) every role stands and
 *             follows the ball with its head.
 *   lab mode  (params.lab.mode) no role: the kick lab's procedure (klab.h, report section 6)
 *             has the robot, kicking and measuring.
 *
 * Needs:    bview_t once per camera frame.
 * Provides: bhv_out_t (walk command, head angles, kick request) in hal.h units, and the mode.
 * Params:   bhv_params_t (role, motion limits, each skill's parameters).
 */
#ifndef CMPACK_BHV_H
#define CMPACK_BHV_H

#include <stdbool.h>
#include <stdint.h>

#include "behavior/klab.h"
#include "behavior/look.h"
#include "behavior/move.h"
#include "behavior/position.h"
#include "behavior/sk_attack.h"
#include "behavior/sk_backoff.h"
#include "behavior/team.h"
#include "behavior/bview.h"
#include "fix/fix.h"
#include "game/game.h"
#include "hal.h"

typedef enum {
    BHV_OK = 0,
    BHV_ERR_ARG, /* null pointer or parameter out of range; state unchanged */
} bhv_status_t;

typedef enum {
    BHV_SEARCH = 0,
    BHV_CHASE,
    BHV_KICK,
    BHV_HOLD,
    BHV_GOTO_WM,
    BHV_AVOID,
    BHV_BACKOFF,
    BHV_POSITION, /* a supporter or defender walking to (or holding) its target */
    BHV_BLOCK,    /* the goalie stepping across to a rolling ball's line */
    BHV_ALIGN,    /* coming round the ball so the goal is behind it (or turning with it: ksel.h) */
    BHV_DRIBBLE,  /* walking the ball towards the goal (ksel.h: no kick makes progress) */
} bhv_mode_t;

typedef struct {
    bhv_role_t role; /* GOALIE or FIELD: the player's place; team play assigns the rest */
    bool team_play;  /* a field player plays attacker / supporter / defender */
    bhv_positioning_t positioning;
    team_params_t team;
    position_params_t position;
    move_limits_t move;
    sk_attack_params_t attack;
    sk_backoff_params_t backoff;
    look_params_t look;
    int32_t goalie_range_mm;      /* the goalie leaves its spot for balls closer than this */
    int32_t goalie_home_x_mm;     /* its spot (attack frame, on the goal's axis) */
    q16_t goalie_min_conf_q16;    /* below this localisation confidence it stands */
    int32_t search_turn_bam_s;    /* turning speed while searching (the goalie holds still) */
    int32_t look_min_ball_mm;     /* a field player glances at landmarks only with the ball this far */
    int32_t block_min_speed_mm_s; /* the goalie blocks a ball rolling at its goal this fast */
    klab_params_t lab;            /* the kick lab (mode KLAB_OFF in a game) */
} bhv_params_t;

typedef struct {
    hal_walk_cmd_t walk;
    hal_head_t head;
    hal_kick_t kick;
    bhv_mode_t mode;
    /* The intent the team hears (comm.h): role, time to the ball, where it goes. */
    bhv_role_t role;
    int32_t ttb_ms;
    bool target_valid;
    int32_t target_x_mm, target_y_mm; /* attack frame */
} bhv_out_t;

typedef struct {
    bhv_params_t params;
    int64_t last_t_us;
    head_scan_t scan; /* one head scan phase, shared by search and sweeps */
    sk_attack_t attack;
    sk_backoff_t backoff;
    look_t look;
    bool look_beside_ball; /* the current glance began beside the ball, starved of landmarks */
    bool placed;           /* at its kick-off pose (READY): it holds until well off it */
    team_t team;
    klab_t lab;
} bhv_t;

void bhv_default_params(bhv_params_t *p, bhv_role_t role);
bhv_status_t bhv_init(bhv_t *b, const bhv_params_t *p);
bhv_status_t bhv_update(bhv_t *b, const bview_t *v, bhv_out_t *out);
/* The game state's word over the roles (bhv_game.c, game.h): GAME_ACT_PLAY is bhv_update;
 * STAND keeps the legs still, the head on the ball or looking for it; POSITION walks to
 * g->target (attack frame; field players round their own box, facing the ball; the goalie
 * straight, then to the target's heading) and never kicks. Standing or positioning, the
 * robot tells its team it cannot reach the ball (COMM_TTB_MAX_MS). */
bhv_status_t bhv_update_game(bhv_t *b, const bview_t *v, const game_out_t *g, bhv_out_t *out);

/* The roles (role_field.c, role_goalie.c); bhv_update calls one of them. dt_us: time since
 * the previous frame (0 on the first). */
void role_field_update(bhv_t *b, const bview_t *v, int64_t dt_us, bhv_out_t *out);
void role_goalie_update(bhv_t *b, const bview_t *v, int64_t dt_us, bhv_out_t *out);
void role_support_update(bhv_t *b, const bview_t *v, int64_t dt_us, bhv_out_t *out);

#endif /* CMPACK_BHV_H */
