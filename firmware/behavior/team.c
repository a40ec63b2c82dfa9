/* team.c - role assignment; see team.h. */
#include "behavior/team.h"

#include "fix/fix.h"

_Static_assert((int)BHV_ROLE_GOALIE == (int)COMM_ROLE_GOALIE && (int)BHV_ROLE_FIELD == (int)COMM_ROLE_FIELD &&
                   (int)BHV_ROLE_ATTACKER == (int)COMM_ROLE_ATTACKER &&
                   (int)BHV_ROLE_SUPPORTER == (int)COMM_ROLE_SUPPORTER &&
                   (int)BHV_ROLE_DEFENDER == (int)COMM_ROLE_DEFENDER && (int)BHV_ROLE_COUNT == (int)COMM_ROLE_COUNT,
               "the roles are the wire's");

void team_default_params(team_params_t *p)
{
    p->hysteresis_ms = 800;
    p->gone_after_us = 1000000; /* 8 packets lost in a row: at 30 % loss about once in 30 min */
    p->order_margin_mm = 300;
    p->alone_engage_ms = 2000;
}

void team_init(team_t *t, const team_params_t *p, bhv_role_t first)
{
    t->params = *p;
    t->role = first;
    t->since_us = 0;
    t->changes = 0;
}

int32_t team_time_to_ball_ms(const move_limits_t *m, const bview_t *v)
{
    if (v->ball.source == BVIEW_BALL_NONE || m->max_fwd_mm_s <= 0 || m->max_turn_bam_s <= 0) {
        return COMM_TTB_MAX_MS;
    }
    int64_t t_ms = (int64_t)v->ball.dist_mm * 1000 / m->max_fwd_mm_s;
    t_ms += (int64_t)fix_abs_sat(fix_bam_wrap(v->ball.bearing_bam)) * 1000 / m->max_turn_bam_s;
    if (v->opp_goal.valid) {
        /* Coming round the ball to face the goal costs about a turn of that angle. */
        t_ms += (int64_t)fix_abs_sat(fix_bam_wrap(v->opp_goal.bearing_bam - v->ball.bearing_bam)) * 1000 /
                m->max_turn_bam_s;
    }
    if (v->obstacle_ahead) {
        t_ms += 1000;
    }
    if (v->ball.source == BVIEW_BALL_TEAM) {
        t_ms += 500; /* a teammate's sighting: it may not be there */
    }
    return (int32_t)(t_ms > COMM_TTB_MAX_MS ? COMM_TTB_MAX_MS : t_ms);
}

typedef struct {
    uint8_t number;
    int32_t cost_ms;
    int32_t x_mm;
    uint8_t role;
} team_cand_t;

bhv_role_t team_update(team_t *t, const bview_t *v, int32_t own_ttb_ms)
{
    const team_params_t *p = &t->params;
    team_cand_t c[FIELD_TEAM_SIZE];
    uint8_t n = 0;
    for (uint8_t k = 2; k <= FIELD_TEAM_SIZE; k++) {
        const bview_mate_t *m = &v->mates[k];
        if (k == v->number) {
            c[n++] = (team_cand_t){k, own_ttb_ms, v->self.pose.x_mm, (uint8_t)t->role};
        } else if (m->known && m->role != BHV_ROLE_GOALIE && v->t_us - m->heard_us <= p->gone_after_us) {
            const int64_t age_ms = (v->t_us - m->heard_us) / 1000;
            const int64_t cost = (int64_t)m->ttb_ms + (age_ms > 0 ? age_ms : 0);
            c[n++] = (team_cand_t){k, (int32_t)(cost > COMM_TTB_MAX_MS ? COMM_TTB_MAX_MS : cost), m->pose.x_mm,
                                   m->role};
        }
    }
    /* The attacker: least cost, the present attacker's less by the hysteresis, ties: number. */
    uint8_t a = 0;
    int64_t best = INT64_MAX;
    for (uint8_t i = 0; i < n; i++) {
        const int64_t cost = (int64_t)c[i].cost_ms - (c[i].role == BHV_ROLE_ATTACKER ? p->hysteresis_ms : 0);
        if (cost < best) {
            best = cost;
            a = i;
        }
    }
    bhv_role_t role;
    if (n == 1 && p->alone_engage_ms > 0) {
        const bhv_role_t by_number = v->number == 2   ? BHV_ROLE_DEFENDER
                                     : v->number == 4 ? BHV_ROLE_SUPPORTER
                                                      : BHV_ROLE_ATTACKER;
        const int32_t keep_ms = t->role == BHV_ROLE_ATTACKER ? p->hysteresis_ms : 0;
        role = own_ttb_ms <= p->alone_engage_ms + keep_ms ? BHV_ROLE_ATTACKER : by_number;
    } else if (n == 0 || c[a].number == v->number) {
        role = BHV_ROLE_ATTACKER;
    } else {
        /* The nearest other robot to our goal (least x) among the rest defends. */
        uint8_t rest = 0;
        bool other_nearer = false;
        const bool me_defender = t->role == BHV_ROLE_DEFENDER;
        for (uint8_t i = 0; i < n; i++) {
            if (i == a || c[i].number == v->number) {
                continue;
            }
            rest++;
            const bool other_defender = c[i].role == BHV_ROLE_DEFENDER;
            const int32_t margin = me_defender ? p->order_margin_mm : (other_defender ? -p->order_margin_mm : 0);
            if (c[i].x_mm < v->self.pose.x_mm - margin ||
                (c[i].x_mm == v->self.pose.x_mm - margin && c[i].number < v->number)) {
                other_nearer = true;
            }
        }
        if (rest > 0) {
            role = other_nearer ? BHV_ROLE_SUPPORTER : BHV_ROLE_DEFENDER;
        } else {
            const int32_t half = t->role == BHV_ROLE_DEFENDER ? p->order_margin_mm : -p->order_margin_mm;
            const int32_t ball_x = v->ball.field_valid ? v->ball.field_x_mm : 0;
            role = ball_x < half ? BHV_ROLE_DEFENDER : BHV_ROLE_SUPPORTER;
        }
    }
    if (role != t->role) {
        t->role = role;
        t->since_us = v->t_us;
        t->changes++;
    }
    return role;
}
