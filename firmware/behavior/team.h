/*
 * team.h - who plays which role (issue 20, the report's section 7 team): the goalie is player 1;
 * of the field players the one who can be at the ball soonest attacks, and of the others the one
 * nearer its own goal defends, the other supports the attack.
 *
 * Every robot runs the same rule on the same facts (its own time to the ball; each teammate's
 * time and role from its last packet, aged by how old that packet is), so they agree but for
 * the radio's delay:
 *   attacker   least time to the ball; the present attacker's time counts hysteresis_ms less
 *              (roles do not flicker when two are about as fast); ties: the lower number;
 *   defender   of the rest, the one nearer its own goal (attack frame x), the present defender
 *              keeping it unless the other is order_margin_mm nearer; one robot left: defender
 *              while the ball is in its own half (with order_margin_mm of hysteresis), else
 *              supporter;
 *   gone       a teammate not heard from for gone_after_us counts as off the field;
 *   alone      no teammate heard (the radio lost, or all gone): each robot decides from its own
 *              belief by its number, so that the three do not all attack: player 2 defends,
 *              4 supports, 3 attacks, and any of them attacks a ball it can reach within
 *              alone_engage_ms (the present attacker: plus the hysteresis); 0: alone, attack.
 *
 * Needs:    the view (teammates' intents and poses), this robot's own time to the ball.
 * Provides: the role; team_time_to_ball_ms (the estimate every robot sends).
 */
#ifndef CMPACK_TEAM_H
#define CMPACK_TEAM_H

#include <stdint.h>

#include "behavior/bview.h"
#include "behavior/move.h"

/* The roles; their numbers are the wire's (comm_role_t, checked in team.c). */
typedef enum {
    BHV_ROLE_GOALIE = 0,
    BHV_ROLE_FIELD, /* the all-chase field player: no team play */
    BHV_ROLE_ATTACKER,
    BHV_ROLE_SUPPORTER,
    BHV_ROLE_DEFENDER,
    BHV_ROLE_COUNT
} bhv_role_t;

typedef struct {
    int32_t hysteresis_ms;
    int64_t gone_after_us;
    int32_t order_margin_mm;
    int32_t alone_engage_ms;
} team_params_t;

typedef struct {
    team_params_t params;
    bhv_role_t role;
    int64_t since_us; /* when the present role began */
    uint32_t changes;
} team_t;

void team_default_params(team_params_t *p);
void team_init(team_t *t, const team_params_t *p, bhv_role_t first);
/* Time to reach the ball ready to kick: walk the distance, turn to it, come round it when the
 * goal is not behind it, slower past an obstacle; COMM_TTB_MAX_MS when the ball is unknown. */
int32_t team_time_to_ball_ms(const move_limits_t *m, const bview_t *v);
bhv_role_t team_update(team_t *t, const bview_t *v, int32_t own_ttb_ms);

#endif /* CMPACK_TEAM_H */
