/* bhv.c - the behaviour; see bhv.h. */
#include "behavior/bhv.h"

#include "fix/fix.h"
#include "fix/fix_trig.h"

#define DEG(d) ((int32_t)((d) * 65536 / 360))

void bhv_default_params(bhv_params_t *p, bhv_role_t role)
{
    p->role = role;
    p->max_fwd_mm_s = 400;
    p->max_turn_bam_s = DEG(180);
    /* The ball's centre cannot come closer than the head circle allows: 140 + 45 mm (head
     * centre and radius, sim body) + 42 mm (ball) = 227 mm from the body centre, and the
     * kicks touch it up to 290 mm (forward kick zone); 180 mm was never reached. */
    p->kick_dist_mm = 280;
    p->kick_cone_bam = DEG(20);
    p->goalie_range_mm = 600;
    p->search_turn_bam_s = DEG(90);
    p->lost_kick_us = 400000;
    p->sidestep_mm_s = 200;
    p->backoff_us = 1000000;
    p->backoff_mm_s = 200;
    p->backoff_turn_bam_s = DEG(90);
    p->cooldown_us = 1500000;
    p->backoff_min_conf_q16 = FIX_ONE * 6 / 10;
    p->look_min_ball_mm = 700;
    look_default_params(&p->look);
}

bhv_status_t bhv_init(bhv_t *b, const bhv_params_t *p)
{
    if (b == 0 || p == 0 || (p->role != BHV_ROLE_GOALIE && p->role != BHV_ROLE_FIELD) || p->max_fwd_mm_s < 0 ||
        p->max_turn_bam_s < 0 || p->kick_dist_mm < 0 || p->kick_cone_bam < 0) {
        return BHV_ERR_ARG;
    }
    b->params = *p;
    b->last_t_us = 0;
    b->scan_phase_bam = 0;
    b->kicks = 0;
    b->backoff_until_us = 0;
    b->cooldown_until_us = 0;
    b->backoff_turn_sign = 1;
    b->backoffs = 0;
    b->close_ball_us = 0;
    b->close_ball_bearing_bam = 0;
    b->close_goal_bearing_bam = 0;
    b->close_goal_known = false;
    return look_init(&b->look, &p->look) == LOOK_OK ? BHV_OK : BHV_ERR_ARG;
}

/* Wraps a binary angle into [-32768, 32767]. */
static int32_t wrap(int32_t a)
{
    return (int32_t)(int16_t)(uint16_t)(uint32_t)a;
}

/* Turn rate proportional to the bearing (full rate at 45 deg), clamped. */
static int32_t turn_towards(const bhv_params_t *p, int32_t bearing_bam)
{
    const int64_t t = (int64_t)wrap(bearing_bam) * p->max_turn_bam_s / DEG(45);
    return fix_clamp(fix_sat32(t), -p->max_turn_bam_s, p->max_turn_bam_s);
}

/* Head: pan at the ball, tilt down more the closer it is (about -5 deg at 1.5 m, -50 near). */
static void look_at(int32_t bearing_bam, int32_t dist_mm, hal_head_t *h)
{
    h->pan_bam = fix_clamp(wrap(bearing_bam), -HAL_HEAD_PAN_MAX_BAM, HAL_HEAD_PAN_MAX_BAM);
    const int32_t d = fix_clamp(dist_mm, 150, 1500);
    h->tilt_bam = -DEG(5) - (int32_t)((int64_t)(1500 - d) * DEG(45) / 1350);
    h->nod_bam = 0;
}

hal_kick_t bhv_choose_kick(int32_t goal_bearing_bam)
{
    /* Fig. 4(b): forward 2.1 deg, head kicks -70.4 (left) and +72.6 (right) in the report's
     * convention (+ = to the robot's right). A goal more than 50 deg to the left (CCW,
     * positive bearing) is nearer the left head kick's 70 deg than the forward kick's 0. */
    const int32_t g = wrap(goal_bearing_bam);
    return g > DEG(50) ? HAL_KICK_HEAD_LEFT : (g < -DEG(50) ? HAL_KICK_HEAD_RIGHT : HAL_KICK_FORWARD);
}

/* The opponent goal's bearing: seen, else from localisation; false if neither. */
static bool goal_bearing(const bhv_in_t *in, int32_t *g)
{
    if (in->opp_goal_seen) {
        *g = in->opp_goal_bearing_bam;
        return true;
    }
    if (in->loc_goal_valid) {
        *g = in->loc_goal_bearing_bam;
        return true;
    }
    return false;
}

static void kick(bhv_t *b, bool goal_known, int32_t goal_bam, bhv_out_t *out)
{
    out->kick = goal_known ? bhv_choose_kick(goal_bam) : HAL_KICK_FORWARD;
    b->kicks++;
    b->close_ball_us = 0; /* one kick per close ball */
    out->mode = BHV_KICK;
}

/* Walk to an egocentric point (the world model's ball): turn to it, walk when it is ahead. */
static void goto_point(const bhv_params_t *p, int32_t x_mm, int32_t y_mm, bhv_out_t *out)
{
    const int32_t bearing = fix_atan2(y_mm, x_mm);
    out->walk.turn_bam_s = turn_towards(p, bearing);
    const int32_t ab = fix_abs_sat(wrap(bearing));
    if (ab < DEG(60)) {
        out->walk.vx_mm_s = (int32_t)((int64_t)p->max_fwd_mm_s * (DEG(60) - ab) / DEG(60));
    }
}

static bhv_status_t bhv_decide(bhv_t *b, const bhv_in_t *in, bhv_out_t *out)
{
    const bhv_params_t *p = &b->params;
    const int64_t dt_us = b->last_t_us > 0 && in->t_us > b->last_t_us ? in->t_us - b->last_t_us : 0;
    b->last_t_us = in->t_us;
    out->kick = HAL_KICK_NONE;
    out->walk.vx_mm_s = 0;
    out->walk.vy_mm_s = 0;
    out->walk.turn_bam_s = 0;

    if (in->kicking) {
        /* The kick owns the legs: stand, follow the ball with the head, ask for nothing else. */
        if (in->ball_seen) {
            look_at(in->ball_bearing_bam, in->ball_distance_mm, &out->head);
        } else {
            out->head.pan_bam = 0;
            out->head.tilt_bam = -DEG(20);
            out->head.nod_bam = 0;
        }
        b->close_ball_us = 0;
        out->mode = BHV_KICK;
        return BHV_OK;
    }

    /* Hooked or pushing a wall (report 4): back off and turn away for about a second. The
     * accelerometer's verdict alone is not trusted: in the simulator the tree (trained on
     * tools/statexp's command mix) says HOOKED/WALL in about half the frames of free walking,
     * so the local model must also see an obstacle (wall or robot) right in front. */
    if (p->role == BHV_ROLE_FIELD && in->t_us >= b->backoff_until_us && in->t_us >= b->cooldown_until_us &&
        in->state_valid && (in->game_state == BHV_GAME_HOOKED || in->game_state == BHV_GAME_WALL) &&
        in->game_conf_q16 >= p->backoff_min_conf_q16 && in->obstacle_ahead) {
        b->backoff_until_us = in->t_us + p->backoff_us;
        b->cooldown_until_us = b->backoff_until_us + p->cooldown_us;
        /* Turn towards the freer side (local model), else towards the ball, else CCW. */
        b->backoff_turn_sign = in->free_side != 0 ? (in->free_side > 0 ? 1 : -1)
                               : (in->ball_seen && wrap(in->ball_bearing_bam) < 0 ? -1 : 1);
        b->backoffs++;
    }
    if (in->t_us < b->backoff_until_us) {
        out->walk.vx_mm_s = -p->backoff_mm_s;
        out->walk.turn_bam_s = b->backoff_turn_sign * p->backoff_turn_bam_s;
        if (in->ball_seen) {
            look_at(in->ball_bearing_bam, in->ball_distance_mm, &out->head);
        } else {
            out->head.pan_bam = 0;
            out->head.tilt_bam = -DEG(10);
            out->head.nod_bam = 0;
        }
        out->mode = BHV_BACKOFF;
        return BHV_OK;
    }

    int32_t goal_bam = 0;
    const bool goal_known = goal_bearing(in, &goal_bam);
    if (!in->ball_seen && p->role == BHV_ROLE_FIELD && b->close_ball_us > 0 &&
        in->t_us - b->close_ball_us <= p->lost_kick_us) {
        /* The ball went under the chin: kick it (the kick zone reaches 290 mm). */
        out->head.pan_bam = 0;
        out->head.tilt_bam = -DEG(50);
        out->head.nod_bam = 0;
        kick(b, goal_known || b->close_goal_known, goal_known ? goal_bam : b->close_goal_bearing_bam, out);
        return BHV_OK;
    }

    if (!in->ball_seen && in->wm_ball_valid && p->role == BHV_ROLE_FIELD) {
        /* Not seen but the world model (own memory or teammates) knows where it is. */
        goto_point(p, in->wm_ball_x_mm, in->wm_ball_y_mm, out);
        const int32_t bearing = fix_atan2(in->wm_ball_y_mm, in->wm_ball_x_mm);
        const int32_t dist = fix_hypot(in->wm_ball_x_mm, in->wm_ball_y_mm);
        /* Look where it should be, sweeping a little so it is found when near. */
        b->scan_phase_bam = wrap(b->scan_phase_bam + (int32_t)(dt_us * FIX_BAM_HALF / 1000000));
        const int32_t tri = fix_abs_sat(b->scan_phase_bam) - FIX_BAM_QUARTER;
        look_at(bearing + (int32_t)((int64_t)tri * DEG(20) / FIX_BAM_QUARTER), dist, &out->head);
        out->mode = BHV_GOTO_WM;
        return BHV_OK;
    }

    if (!in->ball_seen) {
        /* Search: turn on the spot (goalie: hold still) and sweep the head +-80 deg at
         * 1/2 turn per second of phase (a triangle wave). */
        b->scan_phase_bam = wrap(b->scan_phase_bam + (int32_t)(dt_us * FIX_BAM_HALF / 1000000));
        const int32_t ph = b->scan_phase_bam; /* -32768..32767 */
        const int32_t tri = fix_abs_sat(ph) - FIX_BAM_QUARTER;  /* -16384..16384 */
        out->head.pan_bam = (int32_t)((int64_t)tri * DEG(80) / FIX_BAM_QUARTER);
        out->head.tilt_bam = -DEG(10);
        out->head.nod_bam = 0;
        out->walk.turn_bam_s = p->role == BHV_ROLE_GOALIE ? 0 : p->search_turn_bam_s;
        out->mode = BHV_SEARCH;
        return BHV_OK;
    }
    look_at(in->ball_bearing_bam, in->ball_distance_mm, &out->head);
    const int32_t bearing = wrap(in->ball_bearing_bam);

    if (p->role == BHV_ROLE_GOALIE && in->ball_distance_mm > p->goalie_range_mm) {
        /* Hold: face the ball, walk back to the kick-off spot by odometry (start frame). */
        out->walk.turn_bam_s = turn_towards(p, bearing);
        int32_t s, c;
        fix_sincos_q30(in->odo_heading_bam, &s, &c);
        /* Error to the origin in the egocentric frame: R(-heading) * (-odo). */
        const int64_t ex = -(int64_t)in->odo_x_mm, ey = -(int64_t)in->odo_y_mm;
        const int32_t lx = (int32_t)fix_asr64(ex * c + ey * s, 30);
        const int32_t ly = (int32_t)fix_asr64(-ex * s + ey * c, 30);
        out->walk.vx_mm_s = fix_clamp(2 * lx, -p->max_fwd_mm_s, p->max_fwd_mm_s);
        out->walk.vy_mm_s = fix_clamp(2 * ly, -p->max_fwd_mm_s / 2, p->max_fwd_mm_s / 2);
        out->mode = BHV_HOLD;
        return BHV_OK;
    }
    const bool ahead = fix_abs_sat(bearing) <= p->kick_cone_bam;
    if (p->role == BHV_ROLE_FIELD && ahead && in->ball_distance_mm <= p->kick_dist_mm + 100) {
        b->close_ball_us = in->t_us;
        b->close_ball_bearing_bam = bearing;
        b->close_goal_known = goal_known;
        b->close_goal_bearing_bam = goal_bam;
    } else {
        b->close_ball_us = 0;
    }
    if (in->ball_distance_mm <= p->kick_dist_mm && ahead) {
        /* Kick towards the opponent goal: head kicks when it is far to a side (the report's
         * Fig. 4(b): head kicks send the ball about 70 deg aside, the forward kick straight). */
        kick(b, goal_known, goal_bam, out);
        return BHV_OK;
    }
    /* Chase: turn to the ball, walk faster the better it is ahead (cos-like fall-off). */
    out->walk.turn_bam_s = turn_towards(p, bearing);
    const int32_t ab = fix_abs_sat(bearing);
    if (ab < DEG(60)) {
        const int32_t scale = DEG(60) - ab; /* 0..DEG(60) */
        int32_t v = (int32_t)((int64_t)p->max_fwd_mm_s * scale / DEG(60));
        /* Slow down near the ball so it is not pushed away: 2 mm/s per mm within 200 mm. */
        v = fix_min(v, fix_max(100, 2 * (in->ball_distance_mm - 150)));
        out->walk.vx_mm_s = v;
    }
    out->mode = BHV_CHASE;
    /* Something in front (local model) and the ball not right ahead and near: sidestep to
     * the freer side at reduced speed, so the robot goes round walls and robots. */
    if (p->role == BHV_ROLE_FIELD && in->obstacle_ahead && !(ahead && in->ball_distance_mm < 600)) {
        out->walk.vx_mm_s = fix_min(out->walk.vx_mm_s, p->max_fwd_mm_s / 4);
        out->walk.vy_mm_s = (in->free_side < 0 ? -1 : 1) * p->sidestep_mm_s;
        out->mode = BHV_AVOID;
    }
    return BHV_OK;
}

/* The ball's distance as the behaviour knows it: seen, else the world model's; -1 if neither. */
static int32_t ball_dist(const bhv_in_t *in)
{
    if (in->ball_seen) {
        return in->ball_distance_mm;
    }
    return in->wm_ball_valid ? fix_hypot(in->wm_ball_x_mm, in->wm_ball_y_mm) : -1;
}

bhv_status_t bhv_update(bhv_t *b, const bhv_in_t *in, bhv_out_t *out)
{
    if (b == 0 || in == 0 || out == 0 || in->ball_distance_mm < 0) {
        return BHV_ERR_ARG;
    }
    (void)bhv_decide(b, in, out);
    /* Head: a field player on its way to a far ball glances at a landmark when localisation
     * asks (look.h); the walk goes on towards the ball as decided. */
    const bool on_the_way = out->mode == BHV_CHASE || out->mode == BHV_GOTO_WM || out->mode == BHV_AVOID;
    const int32_t d = ball_dist(in);
    const look_in_t li = {.t_us = in->t_us,
                          .wanted = in->look_wanted,
                          .unsure = in->look_unsure,
                          .allowed = b->params.role == BHV_ROLE_FIELD && on_the_way && d >= b->params.look_min_ball_mm,
                          .target_valid = in->look_target_valid,
                          .target_bearing_bam = in->look_target_bearing_bam};
    look_out_t lo;
    (void)look_update(&b->look, &li, &lo);
    if (lo.glancing) {
        out->head = lo.head;
    }
    return BHV_OK;
}
