/* bhv_game.c - the game state's word over the roles (game.h): stand, walk to the kick-off pose,
 * or play; see bhv.h. */
#include "behavior/bhv.h"

#include "comm/comm.h"
#include "fix/fix.h"
#include "fix/fix_pose.h"

/* The head while the legs wait: on the ball when it is seen, else looking for it (localisation
 * keeps its landmarks coming too). */
static void bhv_game_head(bhv_t *b, const bview_t *v, int64_t dt_us, hal_head_t *head)
{
    if (v->ball.source == BVIEW_BALL_SEEN) {
        head_track(v->ball.bearing_bam, v->ball.dist_mm, head);
    } else {
        head_scan(&b->scan, dt_us, head);
    }
}

#define PLACED_HOLD 2

/* To a pose in the attack frame: walk to it (turning towards it), then turn to its heading.
 * The goalie's way into its own box; field players use sk_position_walk. */
static void bhv_walk_to_pose(const bhv_params_t *p, const bview_t *v, const fix_pose_t *t, hal_walk_cmd_t *walk)
{
    int32_t ex, ey;
    fix_pose_to_ego(&v->self.pose, t->x_mm, t->y_mm, &ex, &ey);
    if (fix_hypot(ex, ey) > p->position.arrive_mm) {
        move_walk_to(&p->move, ex, ey, walk);
        walk->vy_mm_s = 0;
    } else {
        *walk = (hal_walk_cmd_t){0, 0, move_turn_towards(&p->move, (bam_t)(t->heading_bam - v->self.pose.heading_bam))};
    }
}

bhv_status_t bhv_update_game(bhv_t *b, const bview_t *v, const game_out_t *g, bhv_out_t *out)
{
    if (b == 0 || v == 0 || g == 0 || out == 0 || v->ball.dist_mm < 0) {
        return BHV_ERR_ARG;
    }
    if (g->act == GAME_ACT_PLAY) {
        b->placed = false;
        return bhv_update(b, v, out);
    }
    const int64_t dt_us = b->last_t_us > 0 && v->t_us > b->last_t_us ? v->t_us - b->last_t_us : 0;
    b->last_t_us = v->t_us;
    out->kick = HAL_KICK_NONE;
    out->walk = (hal_walk_cmd_t){0, 0, 0};
    /* Teammates hear it cannot reach the ball: it is not to be counted on as the attacker. */
    out->ttb_ms = COMM_TTB_MAX_MS;
    out->role = b->params.role == BHV_ROLE_GOALIE ? BHV_ROLE_GOALIE : b->team.role;
    out->target_valid = false;
    sk_attack_forget(&b->attack);
    bhv_game_head(b, v, dt_us, &out->head);
    if (g->act == GAME_ACT_STAND) {
        b->placed = false;
        out->mode = BHV_HOLD;
        return BHV_OK;
    }
    out->mode = BHV_POSITION;
    out->target_valid = true;
    out->target_x_mm = g->target.x_mm;
    out->target_y_mm = g->target.y_mm;
    if (b->params.role == BHV_ROLE_GOALIE) {
        bhv_walk_to_pose(&b->params, v, &g->target, &out->walk);
    } else {
        /* Round its own goalie box on the way, facing the ball (at the centre spot). Once there
         * it holds until its belief is PLACED_HOLD times the arrival radius off: with a single
         * radius a belief jittering across it walked the robot in pulses, and the referee, who
         * waits for every robot to stand still, let READY run to its end. */
        position_params_t pp = b->params.position;
        if (b->placed) {
            pp.arrive_mm = PLACED_HOLD * pp.arrive_mm;
        }
        const int32_t d = sk_position_walk(&pp, &b->params.move, v, g->target.x_mm, g->target.y_mm, &out->walk);
        b->placed = d <= pp.arrive_mm;
        position_guard_box(&b->params.position, v, &out->walk);
    }
    return BHV_OK;
}
