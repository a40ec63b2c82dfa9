/* role_goalie.c - the goalie's role: hold the spot facing the ball, step across to block a ball
 * rolling at the goal, clear a ball that comes close or lies in the goalie box; see bhv.h. */
#include "behavior/bhv.h"

#include "fix/fix.h"
#include "fix/fix_pose.h"

/* Hold: face the ball, walk back to the spot in front of the goal by localisation; an unsure
 * goalie stands. (It used to walk back to its kick-off spot by the walk's dead reckoning, which
 * is lost once the robot is carried: placed at SET, or to the other end at half time, the
 * referee's goalies walked into their own goal, 8 of 12 penalties in a match.) */
static void goalie_hold(const bhv_params_t *p, const bview_t *v, hal_walk_cmd_t *walk)
{
    walk->turn_bam_s = move_turn_towards(&p->move, v->ball.bearing_bam);
    if (v->self.confidence_q16 < p->goalie_min_conf_q16) {
        walk->vx_mm_s = 0;
        walk->vy_mm_s = 0;
        return;
    }
    int32_t lx, ly; /* the spot in the egocentric frame */
    fix_pose_to_ego(&v->self.pose, p->goalie_home_x_mm, 0, &lx, &ly);
    walk->vx_mm_s = fix_clamp(2 * lx, -p->move.max_fwd_mm_s, p->move.max_fwd_mm_s);
    walk->vy_mm_s = fix_clamp(2 * ly, -p->move.max_fwd_mm_s / 2, p->move.max_fwd_mm_s / 2);
}

/* A ball rolling at our goal (the trajectory fit, attack frame: towards -x) faster than the
 * block speed: where it crosses the goalie's x, clamped to the goal mouth and a ball beyond. */
static bool goalie_block_y(const bhv_params_t *p, const bview_t *v, int32_t *y_mm)
{
    const bview_ball_t *b = &v->ball;
    if (!b->fit_valid || b->fit_vx_mm_s > -p->block_min_speed_mm_s || b->fit_x_mm <= v->self.pose.x_mm ||
        v->self.confidence_q16 < FIX_ONE / 4) {
        return false;
    }
    const int64_t dx = (int64_t)v->self.pose.x_mm - b->fit_x_mm; /* < 0 */
    const int64_t y = b->fit_y_mm + dx * b->fit_vy_mm_s / b->fit_vx_mm_s;
    const int32_t reach = field_2004.goals[0].width_mm / 2 + field_2004.ball_radius_mm;
    *y_mm = (int32_t)(y < -reach ? -reach : (y > reach ? reach : y));
    return true;
}

void role_goalie_update(bhv_t *b, const bview_t *v, int64_t dt_us, bhv_out_t *out)
{
    const bhv_params_t *p = &b->params;
    if (v->ball.source != BVIEW_BALL_SEEN) {
        head_scan(&b->scan, dt_us, &out->head); /* search without leaving the spot */
        out->mode = BHV_SEARCH;
        return;
    }
    head_track(v->ball.bearing_bam, v->ball.dist_mm, &out->head);
    const bool in_box = v->ball.field_valid &&
                        field_in_goalie_box(&field_2004, -1, v->ball.field_x_mm, v->ball.field_y_mm);
    if (v->ball.dist_mm > p->goalie_range_mm && !in_box) {
        int32_t y;
        if (goalie_block_y(p, v, &y)) {
            /* Step across to the ball's line, facing it. */
            int32_t ex, ey;
            fix_pose_to_ego(&v->self.pose, v->self.pose.x_mm, y, &ex, &ey);
            out->walk.turn_bam_s = move_turn_towards(&p->move, v->ball.bearing_bam);
            out->walk.vx_mm_s = fix_clamp(3 * ex, -p->move.max_fwd_mm_s / 2, p->move.max_fwd_mm_s / 2);
            out->walk.vy_mm_s = fix_clamp(3 * ey, -p->move.max_fwd_mm_s, p->move.max_fwd_mm_s);
            out->mode = BHV_BLOCK;
            return;
        }
        goalie_hold(p, v, &out->walk);
        out->mode = BHV_HOLD;
        return;
    }
    const sk_attack_mode_t m = sk_attack_seen(&b->attack, &p->move, v, &out->walk, &out->kick);
    out->mode = m == SK_ATTACK_KICK ? BHV_KICK : (m == SK_ATTACK_ALIGN ? BHV_ALIGN : BHV_CHASE);
}
