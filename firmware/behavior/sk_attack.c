/* sk_attack.c - go to the ball and kick it towards the goal; see sk_attack.h. */
#include "behavior/sk_attack.h"

#include <string.h>

#include "fix/fix.h"

void sk_attack_default_params(sk_attack_params_t *p)
{
    /* The ball's centre cannot come closer than the head circle allows: 140 + 45 mm (head
     * centre and radius, sim body) + 42 mm (ball) = 227 mm from the body centre, and the
     * kicks touch it up to 290 mm (forward kick zone); 180 mm was never reached. */
    p->kick_dist_mm = 280;
    p->kick_cone_bam = MOVE_DEG(20);
    p->lost_kick_us = 400000;
    p->sidestep_mm_s = 200;
    p->avoid = true;
    p->remember_close = true;
    p->align_dist_mm = 600;
    p->align_tol_bam = MOVE_DEG(20);
    p->head_side_min_bam = MOVE_DEG(50);
    p->head_side_max_bam = MOVE_DEG(90);
    p->align_side_mm_s = 200;
    /* Forward and the two head kicks: the hard head kicks send the ball as far as a wall. */
    for (int k = 0; k < HAL_KICK_COUNT; k++) {
        p->kick_use[k] = k == HAL_KICK_FORWARD || k == HAL_KICK_HEAD_LEFT || k == HAL_KICK_HEAD_RIGHT;
    }
    p->model_select = false;
    ksel_default_params(&p->ksel);
    p->turn_done_bam = MOVE_DEG(8);
    p->turn_max_us = 8000000;
    p->dribble_cone_bam = MOVE_DEG(30);
    p->dribble_mm_s = 200;
    p->dribble_us = 1500000;
    p->max_skills = 3;
    p->circle_long_way = false;
    klib_t lib;
    klib_defaults(&lib);
    sk_attack_use_library(p, &lib);
}

void sk_attack_use_library(sk_attack_params_t *p, const klib_t *lib)
{
    for (int k = HAL_KICK_NONE + 1; k < HAL_KICK_COUNT; k++) {
        const klib_entry_t *e = klib_find(lib, (hal_kick_t)k);
        if (e != NULL) {
            p->kick_angle_bam[k] = klib_angle_bam(e);
        }
    }
    ksel_use_library(&p->ksel, lib);
    for (int k = 0; k < HAL_KICK_COUNT; k++) {
        p->ksel.kicks[k].use = p->ksel.kicks[k].use && p->kick_use[k];
    }
}

void sk_attack_init(sk_attack_t *s, const sk_attack_params_t *p)
{
    s->params = *p;
    s->close_ball_us = 0;
    s->close_goal_bearing_bam = 0;
    s->close_goal_known = false;
    s->kicks = 0;
    s->plan = KSEL_KICK;
    s->plan_heading_bam = 0;
    s->plan_until_us = 0;
    s->plan_kick = HAL_KICK_NONE;
    s->turns = 0;
    s->dribbles = 0;
    s->skills_since_kick = 0;
    /* Parameters the selector refuses leave it off (bhv_init checks them first). */
    if (!p->model_select || ksel_init(&s->ksel, &p->ksel) != KSEL_OK) {
        s->params.model_select = false;
        memset(&s->ksel, 0, sizeof s->ksel);
    }
}

hal_kick_t sk_attack_choose_kick(const sk_attack_params_t *p, int32_t goal_bearing_bam)
{
    /* Report 6.3: the kick whose effect matches the desired trajectory; when none does, other
     * behaviours first (coming round the ball, sk_attack_seen). A kick that must go now: the
     * straightest kick in use, unless the goal lies on a side kick's line within align_tol or
     * beyond it (the widest such kick): a goal past the head kick's line is still nearer its
     * ball than the forward kick's. */
    const int32_t g = fix_bam_wrap(goal_bearing_bam);
    hal_kick_t straight = HAL_KICK_FORWARD, wide = HAL_KICK_NONE;
    int32_t straight_abs = INT32_MAX, wide_abs = -1;
    for (int k = HAL_KICK_NONE + 1; k < HAL_KICK_COUNT; k++) {
        const int32_t a = fix_bam_wrap(p->kick_angle_bam[k]), aa = fix_abs_sat(a);
        if (p->kick_use[k] && aa < straight_abs) {
            straight_abs = aa;
            straight = (hal_kick_t)k;
        }
    }
    for (int k = HAL_KICK_NONE + 1; k < HAL_KICK_COUNT; k++) {
        const int32_t a = fix_bam_wrap(p->kick_angle_bam[k]), aa = fix_abs_sat(a);
        const int32_t beyond = a >= 0 ? g - a : a - g; /* > 0: the goal past the line, outwards */
        if (p->kick_use[k] && (hal_kick_t)k != straight && aa > straight_abs && beyond >= -p->align_tol_bam &&
            (g >= 0) == (a >= 0) && aa > wide_abs) {
            wide_abs = aa;
            wide = (hal_kick_t)k;
        }
    }
    return wide != HAL_KICK_NONE ? wide : straight;
}

static void sk_attack_kick(sk_attack_t *s, bool goal_known, int32_t goal_bam, hal_kick_t *kick)
{
    *kick = s->params.model_select && s->plan_kick != HAL_KICK_NONE
                ? s->plan_kick
                : (goal_known ? sk_attack_choose_kick(&s->params, goal_bam) : HAL_KICK_FORWARD);
    s->kicks++;
    s->skills_since_kick = 0;
    s->close_ball_us = 0; /* one kick per close ball */
}

void sk_attack_forget(sk_attack_t *s)
{
    s->close_ball_us = 0;
    s->plan = KSEL_KICK;
    s->plan_kick = HAL_KICK_NONE;
}

/* Walk round the ball, facing it, so that the heading comes round by `turn_bam` (> 0: CCW);
 * hold about 350 mm off. Sideways to the right turns a robot facing the ball to the left. */
static void sk_attack_circle(const sk_attack_params_t *p, const move_limits_t *m, int32_t bearing, int32_t dist,
                             int32_t turn_bam, hal_walk_cmd_t *walk)
{
    walk->vy_mm_s = turn_bam > 0 ? -p->align_side_mm_s : p->align_side_mm_s;
    walk->turn_bam_s = move_turn_towards(m, bearing);
    walk->vx_mm_s = fix_clamp(2 * (dist - 350), -150, 150);
}

/* The selector's input from the view: the ball by this frame's percept through the pose. */
static void sk_attack_ksel_in(const bview_t *v, ksel_in_t *in)
{
    memset(in, 0, sizeof *in);
    fix_pose_to_global(&v->self.pose, v->ball.x_mm, v->ball.y_mm, &in->ball_x_mm, &in->ball_y_mm);
    in->ball_x_mm = fix_clamp(in->ball_x_mm, -10000, 10000);
    in->ball_y_mm = fix_clamp(in->ball_y_mm, -10000, 10000);
    in->heading_bam = v->self.pose.heading_bam;
    for (uint8_t i = 0; i < v->opp_count && in->opp_count < KSEL_MAX_OPPS; i++) {
        in->opp_x_mm[in->opp_count] = fix_clamp(v->opps[i].x_mm, -10000, 10000);
        in->opp_y_mm[in->opp_count] = fix_clamp(v->opps[i].y_mm, -10000, 10000);
        in->opp_count++;
    }
}

/* Model-based play of a near ball (sk_attack.h): true when it decided the walk (and kick). */
static bool sk_attack_model(sk_attack_t *s, const move_limits_t *m, const bview_t *v, bool in_range,
                            hal_walk_cmd_t *walk, hal_kick_t *kick, sk_attack_mode_t *mode)
{
    const sk_attack_params_t *p = &s->params;
    const int32_t bearing = fix_bam_wrap(v->ball.bearing_bam);
    const int32_t heading = v->self.pose.heading_bam;
    if (s->plan != KSEL_KICK && v->t_us >= s->plan_until_us) {
        s->plan = KSEL_KICK; /* the commitment ran out: decide again */
    }
    if (s->plan == KSEL_TURN && fix_abs_sat(fix_bam_wrap(s->plan_heading_bam - heading)) <= p->turn_done_bam) {
        s->plan = KSEL_KICK;
    }
    if (s->plan == KSEL_KICK) {
        ksel_in_t in;
        ksel_out_t o;
        sk_attack_ksel_in(v, &in);
        if (ksel_update(&s->ksel, &in, &o) != KSEL_OK) {
            return false;
        }
        s->plan_kick = o.kick;
        if (o.action != KSEL_KICK && s->skills_since_kick >= p->max_skills) {
            /* Turned or dribbled this often without a kick (a wall in the way, the belief
             * wandering while circling): kick the best kick for the heading it has. */
            o.action = KSEL_KICK;
            s->plan_kick = o.now.kick;
        }
        if (o.action == KSEL_TURN && !p->circle_long_way &&
            !ksel_standable(&p->ksel, &in, heading + fix_bam_wrap(o.target_heading_bam - heading) / 2)) {
            /* The short way round is blocked (a wall, the own box) and the long way takes many
             * seconds: kick what the heading gives. */
            o.action = KSEL_KICK;
            s->plan_kick = o.now.kick;
        }
        if (o.action != KSEL_KICK) {
            s->skills_since_kick++;
            s->plan = o.action;
            s->plan_heading_bam = o.target_heading_bam;
            s->plan_until_us = v->t_us + (o.action == KSEL_TURN ? p->turn_max_us : p->turn_max_us + p->dribble_us);
            s->turns += o.action == KSEL_TURN;
            s->dribbles += o.action == KSEL_DRIBBLE;
        }
    }
    int32_t to_go = fix_bam_wrap(s->plan_heading_bam - heading);
    if (s->plan == KSEL_TURN) {
        /* Round the ball the short way. The pose moves while circling: where the half-way point
         * has become blocked (a wall, the own box), the long way round (circle_long_way) or
         * give the turn up and play the ball as the heading gives. */
        ksel_in_t in;
        sk_attack_ksel_in(v, &in);
        if (!ksel_standable(&p->ksel, &in, heading + to_go / 2)) {
            if (p->circle_long_way) {
                to_go = to_go > 0 ? to_go - 65536 : to_go + 65536;
            } else {
                s->plan = KSEL_KICK;
                s->plan_kick = HAL_KICK_NONE; /* the kick by the goal's bearing (sk_attack_kick) */
            }
        }
    }
    if (s->plan == KSEL_TURN) {
        sk_attack_circle(p, m, bearing, v->ball.dist_mm, to_go, walk);
        *mode = SK_ATTACK_ALIGN;
        return true;
    }
    if (s->plan == KSEL_DRIBBLE) {
        if (fix_abs_sat(to_go) > p->dribble_cone_bam && s->plan_until_us - v->t_us > p->dribble_us) {
            sk_attack_circle(p, m, bearing, v->ball.dist_mm, to_go, walk);
            *mode = SK_ATTACK_ALIGN;
            return true;
        }
        if (s->plan_until_us - v->t_us > p->dribble_us) {
            s->plan_until_us = v->t_us + p->dribble_us; /* facing the goal: the push itself */
        }
        walk->turn_bam_s = move_turn_towards(m, bearing);
        walk->vx_mm_s = p->dribble_mm_s;
        *mode = SK_ATTACK_DRIBBLE;
        return true;
    }
    if (in_range) {
        sk_attack_kick(s, v->opp_goal.valid, v->opp_goal.bearing_bam, kick);
        *mode = SK_ATTACK_KICK;
        return true;
    }
    return false; /* KICK but not yet in range: approach as a chase does */
}

bool sk_attack_lost(sk_attack_t *s, const bview_t *v, hal_kick_t *kick)
{
    /* A ball lost while turning or dribbling with it is not a ball to kick blind. */
    if (s->close_ball_us == 0 || v->t_us - s->close_ball_us > s->params.lost_kick_us ||
        (s->params.model_select && s->plan != KSEL_KICK)) {
        return false;
    }
    const bool known = v->opp_goal.valid || s->close_goal_known;
    sk_attack_kick(s, known, v->opp_goal.valid ? v->opp_goal.bearing_bam : s->close_goal_bearing_bam, kick);
    return true;
}

sk_attack_mode_t sk_attack_seen(sk_attack_t *s, const move_limits_t *m, const bview_t *v, hal_walk_cmd_t *walk,
                                hal_kick_t *kick)
{
    const sk_attack_params_t *p = &s->params;
    const int32_t bearing = fix_bam_wrap(v->ball.bearing_bam);
    const int32_t dist = v->ball.dist_mm;
    const bool ahead = fix_abs_sat(bearing) <= p->kick_cone_bam;
    if (p->remember_close && ahead && dist <= p->kick_dist_mm + 100) {
        s->close_ball_us = v->t_us;
        s->close_goal_known = v->opp_goal.valid;
        s->close_goal_bearing_bam = v->opp_goal.bearing_bam;
    } else {
        s->close_ball_us = 0;
    }
    if (p->model_select && dist < p->align_dist_mm) {
        sk_attack_mode_t mode;
        if (sk_attack_model(s, m, v, dist <= p->kick_dist_mm && ahead, walk, kick, &mode)) {
            return mode;
        }
    } else if (p->model_select) {
        s->plan = KSEL_KICK; /* a far ball: the plan is made again near it */
    }
    if (dist <= p->kick_dist_mm && ahead) {
        sk_attack_kick(s, v->opp_goal.valid, v->opp_goal.bearing_bam, kick);
        return SK_ATTACK_KICK;
    }
    /* Come round the ball: the goal neither behind it (within align_tol) nor on a head kick's
     * side (head_side_min..max, where the learned head-kick lines lie). Coming round until the
     * goal is within align_tol of a learned line instead (the lines +-20 deg: 53..93 deg here)
     * took more goals in 20 short games (5 -> 11, p = 0.11) but doubled the field players'
     * poses over 1 m off in play (24 seeds: 1.03 -> 1.62 %): issue 19's selection decides. */
    if (!p->model_select && p->align_dist_mm > 0 && v->opp_goal.valid && dist < p->align_dist_mm) {
        const int32_t off = fix_bam_wrap(v->opp_goal.bearing_bam - bearing);
        const int32_t aoff = fix_abs_sat(off);
        if (aoff > p->align_tol_bam && (aoff < p->head_side_min_bam || aoff > p->head_side_max_bam)) {
            /* Sideways away from the goal's side turns the robot round the ball (it keeps facing
             * the ball), so the goal comes round behind it; hold about 350 mm off. */
            walk->vy_mm_s = off > 0 ? -p->align_side_mm_s : p->align_side_mm_s;
            walk->turn_bam_s = move_turn_towards(m, bearing);
            walk->vx_mm_s = fix_clamp(2 * (dist - 350), -150, 150);
            return SK_ATTACK_ALIGN;
        }
    }
    /* Chase: turn to the ball, walk faster the better it is ahead (cos-like fall-off). */
    walk->turn_bam_s = move_turn_towards(m, bearing);
    const int32_t ab = fix_abs_sat(bearing);
    if (ab < MOVE_DEG(60)) {
        int32_t speed = (int32_t)((int64_t)m->max_fwd_mm_s * (MOVE_DEG(60) - ab) / MOVE_DEG(60));
        /* Slow down near the ball so it is not pushed away: 2 mm/s per mm within 200 mm. */
        speed = fix_min(speed, fix_max(100, 2 * (dist - 150)));
        walk->vx_mm_s = speed;
    }
    /* Something in front (local model) and the ball not right ahead and near: sidestep to
     * the freer side at reduced speed, so the robot goes round walls and robots. */
    if (p->avoid && v->obstacle_ahead && !(ahead && dist < 600)) {
        walk->vx_mm_s = fix_min(walk->vx_mm_s, m->max_fwd_mm_s / 4);
        walk->vy_mm_s = (v->free_side < 0 ? -1 : 1) * p->sidestep_mm_s;
        return SK_ATTACK_AVOID;
    }
    return SK_ATTACK_CHASE;
}
