/* bhv.c - the first simple behaviour; see bhv.h. */
#include "behavior/bhv.h"

#include "fix/fix.h"

#define DEG(d) ((int32_t)((d) * 65536 / 360))

void bhv_default_params(bhv_params_t *p, bhv_role_t role)
{
    p->role = role;
    p->max_fwd_mm_s = 400;
    p->max_turn_bam_s = DEG(180);
    p->kick_dist_mm = 180;
    p->kick_cone_bam = DEG(15);
    p->goalie_range_mm = 600;
    p->search_turn_bam_s = DEG(90);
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
    return BHV_OK;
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
    h->pan_bam = fix_clamp(wrap(bearing_bam), DEG(-88), DEG(88));
    const int32_t d = fix_clamp(dist_mm, 150, 1500);
    h->tilt_bam = -DEG(5) - (int32_t)((int64_t)(1500 - d) * DEG(45) / 1350);
    h->nod_bam = 0;
}

bhv_status_t bhv_update(bhv_t *b, const bhv_in_t *in, bhv_out_t *out)
{
    if (b == 0 || in == 0 || out == 0 || in->ball_distance_mm < 0) {
        return BHV_ERR_ARG;
    }
    const bhv_params_t *p = &b->params;
    const int64_t dt_us = b->last_t_us > 0 && in->t_us > b->last_t_us ? in->t_us - b->last_t_us : 0;
    b->last_t_us = in->t_us;
    out->kick = HAL_KICK_NONE;
    out->walk.vx_mm_s = 0;
    out->walk.vy_mm_s = 0;
    out->walk.turn_bam_s = 0;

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
    if (in->ball_distance_mm <= p->kick_dist_mm && fix_abs_sat(bearing) <= p->kick_cone_bam) {
        /* Kick towards the opponent goal: head kicks when it is far to a side (the report's
         * Fig. 4(b): head kicks send the ball about 70 deg aside, the forward kick straight). */
        out->kick = HAL_KICK_FORWARD;
        if (in->opp_goal_seen) {
            const int32_t g = wrap(in->opp_goal_bearing_bam);
            out->kick = g > DEG(50) ? HAL_KICK_HEAD_LEFT : (g < -DEG(50) ? HAL_KICK_HEAD_RIGHT : HAL_KICK_FORWARD);
        }
        b->kicks++;
        out->mode = BHV_KICK;
        return BHV_OK;
    }
    /* Chase: turn to the ball, walk faster the better it is ahead (cos-like fall-off). */
    out->walk.turn_bam_s = turn_towards(p, bearing);
    const int32_t ab = fix_abs_sat(bearing);
    if (ab < DEG(60)) {
        const int32_t scale = DEG(60) - ab; /* 0..DEG(60) */
        int32_t v = (int32_t)((int64_t)p->max_fwd_mm_s * scale / DEG(60));
        /* Slow down near the ball so it is not pushed away: 2 mm/s per mm within 200 mm. */
        v = fix_min(v, fix_max(100, 2 * in->ball_distance_mm));
        out->walk.vx_mm_s = v;
    }
    out->mode = BHV_CHASE;
    return BHV_OK;
}
