/*
 * position.h - supporter positioning, both modes of the report's section 7, and the skill that
 * walks there.
 *
 * Constraint-based (what CMPack used at the competition): a target point by role, the robot
 * walks straight to it while facing the ball.
 *   defender   midway between the ball and the centre of the goal it defends;
 *   supporter  support_upfield_mm along the field from the ball (default 600 mm behind it:
 *              the report's "upfield" point, 700 mm ahead, stood out of play while three
 *              opponents won the ball, README "Team play"), on the other side of the ball from
 *              the attacker by support_side_mm (towards the field's middle when the attacker
 *              is level with the ball), x within support_min_x_mm..support_max_x_mm; a ball
 *              within support_engage_mm of the supporter it plays as a second attacker (only
 *              when an opponent is within engage_contest_mm of the ball, if that is set), the
 *              ball loose behind the attacker being the one it is there for.
 * Potential fields (the team's earlier method): from where the robot stands, steps down the
 * slope of a potential: attraction to the role's point above and to its distance from the
 * ball, repulsion from teammates, opponents, the walls, its own goalie box and the attacker's
 * kick line; the target is where the descent settles (potential_steps of potential_step_mm).
 * Either way the higher-priority constraints win (position_constrain, in this order): clear of
 * the attacker's kick line (ball to the opponent goal) by kick_line_mm; at least mate_min_mm
 * from every teammate; on the field by field_margin_mm; never in its own goalie box (only the
 * goalie may be there) by box_margin_mm.
 *
 * The walk (sk_position_walk): straight to the target (forward and sideways at once), turning
 * to face the ball (to face the target when the ball is unknown), standing within arrive_mm;
 * never across its own goalie box: from inside it walks out to the front, a line that would
 * cross it goes by the box's front corner on the robot's side.
 */
#ifndef CMPACK_POSITION_H
#define CMPACK_POSITION_H

#include <stdint.h>

#include "behavior/bview.h"
#include "behavior/move.h"
#include "behavior/team.h"
#include "hal.h"

typedef enum { BHV_POS_CONSTRAINT = 0, BHV_POS_POTENTIAL } bhv_positioning_t;

typedef struct {
    int32_t support_upfield_mm;
    int32_t support_side_mm;
    int32_t support_max_x_mm;
    int32_t support_min_x_mm;
    int32_t kick_line_mm;
    int32_t mate_min_mm;
    int32_t field_margin_mm;
    int32_t box_margin_mm;
    int32_t potential_steps;
    int32_t potential_step_mm;
    int32_t arrive_mm;
    int32_t side_max_mm_s;
    int32_t defender_engage_x_mm; /* a ball deeper in our half than this: the defender goes for it */
    int32_t support_engage_mm;    /* a ball this near: the supporter plays it too (0: never) */
    int32_t engage_contest_mm;    /* ... only when an opponent is this near the ball (0: always) */
    int32_t guard_mm;             /* position_guard_box: the box widened by this much */
    int32_t guard_ahead_ms;       /* and the walk looked ahead this long */
} position_params_t;

void position_default_params(position_params_t *p);
/* The role's target in the attack frame, constraints applied. */
void position_target(const position_params_t *p, bhv_positioning_t mode, bhv_role_t role, const bview_t *v,
                     int32_t *x_mm, int32_t *y_mm);
/* The higher-priority constraints on a point (attack frame), in place. */
void position_constrain(const position_params_t *p, const bview_t *v, int32_t *x_mm, int32_t *y_mm);
/* The ball lies in (or within box_margin_mm of) our goalie box: the goalie's, field players keep
 * out and wait at the box's front. */
bool position_ball_in_own_box(const position_params_t *p, const bview_t *v);
/* The rule's last word on a field player's walk (attacking too): when the walk would take the
 * body centre into our goalie box widened by guard_mm within guard_ahead_ms, the part of the
 * velocity that goes in (field frame) is taken out, so the robot slides along the box's front
 * or side; a robot already in it walks out to the nearer face. Turning is left alone. */
void position_guard_box(const position_params_t *p, const bview_t *v, hal_walk_cmd_t *walk);
/* Walk to the target facing the ball; returns the distance to it. */
int32_t sk_position_walk(const position_params_t *p, const move_limits_t *m, const bview_t *v, int32_t x_mm,
                         int32_t y_mm, hal_walk_cmd_t *walk);

#endif /* CMPACK_POSITION_H */
