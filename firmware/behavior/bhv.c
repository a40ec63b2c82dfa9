/* bhv.c - the behaviour's frame: a kick in progress, else the role; see bhv.h. */
#include "behavior/bhv.h"

#include <string.h>

#include "fix/fix.h"

void bhv_default_params(bhv_params_t *p, bhv_role_t role)
{
    memset(p, 0, sizeof *p); /* padding too: parameters are copied and compared bytewise */
    p->role = role;
    p->move.max_fwd_mm_s = 400;
    p->move.max_turn_bam_s = MOVE_DEG(180);
    sk_attack_default_params(&p->attack);
    if (role == BHV_ROLE_GOALIE) {
        /* The goalie kicks a ball that comes close, but does not chase a lost one nor step
         * round obstacles: it stays in its box. */
        p->attack.avoid = false;
        p->attack.remember_close = false;
        p->attack.align_dist_mm = 0; /* clear at once, whichever way */
    }
    sk_backoff_default_params(&p->backoff);
    look_default_params(&p->look);
    p->goalie_range_mm = 600;
    p->goalie_home_x_mm = -1950; /* 150 mm in front of the goal line, on the goal's axis */
    p->goalie_min_conf_q16 = FIX_ONE / 4;
    p->search_turn_bam_s = MOVE_DEG(90);
    p->look_min_ball_mm = 700;
    p->team_play = false;
    p->positioning = BHV_POS_CONSTRAINT;
    team_default_params(&p->team);
    position_default_params(&p->position);
    p->block_min_speed_mm_s = 200;
}

bhv_status_t bhv_init(bhv_t *b, const bhv_params_t *p)
{
    if (b == 0 || p == 0 || (p->role != BHV_ROLE_GOALIE && p->role != BHV_ROLE_FIELD) ||
        (p->positioning != BHV_POS_CONSTRAINT && p->positioning != BHV_POS_POTENTIAL) || p->move.max_fwd_mm_s < 0 ||
        p->move.max_turn_bam_s < 0 || p->attack.kick_dist_mm < 0 || p->attack.kick_cone_bam < 0 ||
        (p->lab.mode != KLAB_OFF && !klab_params_ok(&p->lab))) {
        return BHV_ERR_ARG;
    }
    ksel_t ks;
    if (p->attack.model_select && ksel_init(&ks, &p->attack.ksel) != KSEL_OK) {
        return BHV_ERR_ARG;
    }
    look_t look;
    memset(&look, 0, sizeof look);
    if (look_init(&look, &p->look) != LOOK_OK) {
        return BHV_ERR_ARG;
    }
    b->params = *p;
    b->last_t_us = 0;
    b->scan.phase_bam = 0;
    sk_attack_init(&b->attack, &p->attack);
    sk_backoff_init(&b->backoff, &p->backoff);
    b->look = look;
    b->look_beside_ball = false;
    b->placed = false;
    memset(&b->lab, 0, sizeof b->lab);
    if (p->lab.mode != KLAB_OFF) {
        (void)klab_init(&b->lab, &p->lab); /* its parameters were checked above */
    }
    team_init(&b->team, &p->team,
              p->role == BHV_ROLE_GOALIE ? BHV_ROLE_GOALIE : (p->team_play ? BHV_ROLE_ATTACKER : BHV_ROLE_FIELD));
    return BHV_OK;
}

/* A ball deep in our half (not in the goalie box): the defender goes for it as an attacker. */
static bool bhv_defender_engages(const position_params_t *p, const bview_t *v)
{
    return v->ball.source != BVIEW_BALL_NONE && v->ball.field_valid && v->ball.field_x_mm < p->defender_engage_x_mm &&
           !position_ball_in_own_box(p, v);
}

/* The supporter joins the attacker at a ball near it (contested, when asked). */
static bool bhv_supporter_engages(const position_params_t *p, const bview_t *v)
{
    if (p->support_engage_mm <= 0 || v->ball.source == BVIEW_BALL_NONE || v->ball.dist_mm > p->support_engage_mm ||
        position_ball_in_own_box(p, v)) {
        return false;
    }
    if (p->engage_contest_mm <= 0) {
        return true;
    }
    for (uint8_t i = 0; i < v->opp_count; i++) {
        if (fix_hypot(v->opps[i].x_mm - v->ball.field_x_mm, v->opps[i].y_mm - v->ball.field_y_mm) <
            p->engage_contest_mm) {
            return v->ball.field_valid;
        }
    }
    return false;
}

/* The kick lab has the robot (klab.h): its commands, and a mode for the telemetry. */
static void bhv_lab(bhv_t *b, const bview_t *v, bhv_out_t *out)
{
    klab_out_t lo;
    (void)klab_update(&b->lab, v, &lo);
    out->walk = lo.walk;
    out->head = lo.head;
    out->kick = lo.kick;
    out->role = BHV_ROLE_FIELD;
    out->mode = lo.phase == KLAB_APPROACH || lo.phase == KLAB_FIND ? BHV_CHASE
                : lo.phase == KLAB_KICKED                          ? BHV_KICK
                                                                   : BHV_HOLD;
}

bhv_status_t bhv_update(bhv_t *b, const bview_t *v, bhv_out_t *out)
{
    if (b == 0 || v == 0 || out == 0 || v->ball.dist_mm < 0) {
        return BHV_ERR_ARG;
    }
    const int64_t dt_us = b->last_t_us > 0 && v->t_us > b->last_t_us ? v->t_us - b->last_t_us : 0;
    b->last_t_us = v->t_us;
    out->kick = HAL_KICK_NONE;
    out->walk = (hal_walk_cmd_t){0, 0, 0};
    /* The role: the goalie's and the all-chase player's are fixed, team play assigns the rest. */
    out->ttb_ms = team_time_to_ball_ms(&b->params.move, v);
    out->role = b->params.role == BHV_ROLE_GOALIE ? BHV_ROLE_GOALIE
                : b->params.team_play             ? team_update(&b->team, v, out->ttb_ms)
                                                  : BHV_ROLE_FIELD;
    out->target_valid = false;
    if (b->params.lab.mode != KLAB_OFF) {
        bhv_lab(b, v, out);
        return BHV_OK;
    }
    if (v->kick.active) {
        /* The kick owns the legs: stand, follow the ball with the head, ask for nothing else. */
        if (v->ball.source == BVIEW_BALL_SEEN) {
            head_track(v->ball.bearing_bam, v->ball.dist_mm, &out->head);
        } else {
            head_ahead(-MOVE_DEG(20), &out->head);
        }
        sk_attack_forget(&b->attack);
        out->mode = BHV_KICK;
    } else if (out->role == BHV_ROLE_GOALIE) {
        role_goalie_update(b, v, dt_us, out);
    } else if ((out->role == BHV_ROLE_SUPPORTER && !bhv_supporter_engages(&b->params.position, v)) ||
               (out->role == BHV_ROLE_DEFENDER && !bhv_defender_engages(&b->params.position, v))) {
        role_support_update(b, v, dt_us, out);
    } else {
        role_field_update(b, v, dt_us, out);
    }
    if (!v->kick.active &&
        (out->role == BHV_ROLE_ATTACKER || out->role == BHV_ROLE_SUPPORTER || out->role == BHV_ROLE_DEFENDER)) {
        /* Only the goalie may stand in our goalie box: whatever a field player's skill chose
         * (chasing, backing off, walking to its spot), the box has the last word. */
        position_guard_box(&b->params.position, v, &out->walk);
    }
    /* Head: a field player on its way to a far ball glances at a landmark when localisation
     * asks (look.h); the walk goes on towards the ball as decided. */
    const bool on_the_way = out->mode == BHV_CHASE || out->mode == BHV_GOTO_WM || out->mode == BHV_AVOID ||
                            out->mode == BHV_POSITION;
    /* Starved of landmarks, it glances beside the ball too, whatever it does with it but kick:
     * the next kick is chosen on the pose (ksel.h), and a wrong heading aims it at the own goal. */
    const bool at_the_ball = out->mode == BHV_CHASE || out->mode == BHV_ALIGN || out->mode == BHV_DRIBBLE ||
                             out->mode == BHV_HOLD || out->mode == BHV_BACKOFF || on_the_way;
    const int32_t d = v->ball.source != BVIEW_BALL_NONE ? v->ball.dist_mm : -1;
    const bool far_ball = on_the_way && d >= b->params.look_min_ball_mm;
    /* Such a glance runs its dwell out: the first landmark ends the starvation, not the need. */
    const bool glancing = v->t_us < b->look.until_us;
    const bool beside = at_the_ball && (v->look_starved || (glancing && b->look_beside_ball));
    const look_in_t li = {.t_us = v->t_us,
                          .wanted = v->look_wanted,
                          .unsure = v->look_unsure,
                          .allowed = out->role != BHV_ROLE_GOALIE && !v->kick.active && (far_ball || beside),
                          .target_valid = v->look_target_valid,
                          .target_bearing_bam = v->look_target_bearing_bam};
    look_out_t lo;
    const uint32_t glances = b->look.glances;
    (void)look_update(&b->look, &li, &lo);
    if (b->look.glances != glances) {
        b->look_beside_ball = !far_ball;
    }
    if (lo.glancing) {
        out->head = lo.head;
    }
    return BHV_OK;
}
