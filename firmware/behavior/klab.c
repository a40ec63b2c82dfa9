/* klab.c - the kick lab's two procedures (report 6.1 and 6.2); see klab.h. */
#include "behavior/klab.h"

#include <string.h>

#include "fix/fix.h"
#include "fix/fix_trig.h"

void klab_default_params(klab_params_t *p, klab_mode_t mode, hal_kick_t kick)
{
    memset(p, 0, sizeof *p);
    p->mode = mode;
    p->kick = kick;
    p->settle_frames = 10; /* a third of a second: the hand that put the ball down is gone */
    p->delay_us = 1000000; /* report 6.1: t_delay = t_kick + 1.0 s */
    /* "Slightly larger t_delay values are used for kicks with a lot of head movement": the head
     * kicks strike with the head, which then has to find the ball again. */
    p->head_extra_us[HAL_KICK_HEAD_RIGHT] = 200000;
    p->head_extra_us[HAL_KICK_HEAD_LEFT] = 200000;
    p->head_extra_us[HAL_KICK_HARD_HEAD_RIGHT] = 200000;
    p->head_extra_us[HAL_KICK_HARD_HEAD_LEFT] = 200000;
    p->kick_timeout_us = 3000000;
    khist_default_params(&p->hist);
    sk_attack_default_params(&p->attack);
    p->attack.avoid = false; /* an empty field */
    p->attack.remember_close = false;
    p->attack.align_dist_mm = 0; /* kick the way the robot faces: the trial is the kick's */
    p->move.max_fwd_mm_s = 300;  /* a slow approach puts the ball in the kick's zone */
    p->move.max_turn_bam_s = MOVE_DEG(120);
    p->localise_us = 6000000;
    p->look_us = 1000000;
    p->near_mm = 500;                       /* report 6.2: "closer than 50 cm" */
    p->min_travel_mm = 300;                 /* the weakest kick rolls the ball over a metre */
    p->attack.kick_cone_bam = MOVE_DEG(10); /* straight at it: the kick's zone is narrow */
    p->find_timeout_us = 30000000;
    p->search_turn_bam_s = MOVE_DEG(60);
}

bool klab_params_ok(const klab_params_t *p)
{
    if (p == NULL || (p->mode != KLAB_ANGLE && p->mode != KLAB_DISTANCE) || p->kick <= HAL_KICK_NONE ||
        p->kick >= HAL_KICK_COUNT || p->delay_us < 0 || p->kick_timeout_us <= 0 || p->localise_us < 0 ||
        p->look_us <= 0 || p->near_mm <= 0 || p->find_timeout_us <= 0 || p->min_travel_mm < 0 ||
        p->attack.kick_dist_mm <= 0 || p->move.max_fwd_mm_s < 0) {
        return false;
    }
    for (int k = 0; k < HAL_KICK_COUNT; k++) {
        if (p->head_extra_us[k] < 0) {
            return false;
        }
    }
    khist_t h;
    return khist_init(&h, &p->hist) == KHIST_OK;
}

klab_status_t klab_init(klab_t *lab, const klab_params_t *p)
{
    if (lab == NULL || !klab_params_ok(p)) {
        return KLAB_ERR_ARG;
    }
    khist_t h;
    (void)khist_init(&h, &p->hist);
    memset(lab, 0, sizeof *lab);
    lab->params = *p;
    lab->hist = h;
    sk_attack_init(&lab->attack, &p->attack);
    lab->phase = p->mode == KLAB_ANGLE ? KLAB_WAIT : KLAB_APPROACH;
    return KLAB_OK;
}

const klab_result_t *klab_result(const klab_t *lab, uint32_t k)
{
    if (k >= lab->results_n || lab->results_n - k > KLAB_MAX_RESULTS) {
        return NULL;
    }
    return &lab->results[k % KLAB_MAX_RESULTS];
}

static void klab_phase(klab_t *lab, klab_phase_t ph, int64_t t_us)
{
    lab->phase = ph;
    lab->phase_us = t_us;
}

/* The trial is over: its result into the ring, a fresh one begun, the next trial's phase. */
static void klab_finish(klab_t *lab, klab_verdict_t verdict, int64_t t_us)
{
    klab_result_t *r = &lab->cur;
    r->trial = lab->results_n;
    r->mode = lab->params.mode;
    r->kick = lab->params.kick;
    r->verdict = verdict;
    if (lab->params.mode == KLAB_ANGLE || lab->phase == KLAB_APPROACH || lab->phase == KLAB_KICKED) {
        r->angle_verdict = verdict; /* a distance trial that ended before its angle fit: the same reason */
    }
    r->t_us = t_us;
    lab->results[lab->results_n % KLAB_MAX_RESULTS] = *r;
    lab->results_n++;
    memset(r, 0, sizeof *r);
    lab->in_range = 0;
    lab->kick_started = false;
    klab_phase(lab, lab->params.mode == KLAB_ANGLE ? KLAB_WAIT : KLAB_APPROACH, t_us);
}

static bool klab_seen(const bview_t *v) { return v->ball.source == BVIEW_BALL_SEEN; }

/* Head on the ball when seen; else where it was last seen (the robot stands). */
static void klab_head_on_ball(klab_t *lab, const bview_t *v, klab_out_t *out)
{
    if (klab_seen(v)) {
        head_track(v->ball.bearing_bam, v->ball.dist_mm, &lab->head);
    }
    out->head = lab->head;
}

static void klab_kick(klab_t *lab, const bview_t *v, klab_out_t *out)
{
    out->kick = lab->params.kick;
    lab->kicks_before = v->kick.kicks;
    lab->kick_started = false;
    klab_phase(lab, KLAB_KICKED, v->t_us);
}

/* The kick running: true once it has run and ended (at *ended_us); a kick that never starts
 * ends the trial. */
static bool klab_kick_done(klab_t *lab, const bview_t *v, int64_t *ended_us)
{
    if (v->kick.kicks != lab->kicks_before) {
        lab->kick_started = true;
    }
    if (!lab->kick_started) {
        if (v->t_us - lab->phase_us > lab->params.kick_timeout_us) {
            klab_finish(lab, KLAB_NO_KICK, v->t_us);
        }
        return false;
    }
    *ended_us = v->kick.ended_us;
    return !v->kick.active && v->kick.ended_us >= lab->phase_us;
}

/* ---------------------------------------------------------------- 6.1: trajectory angle */

/* t_delay after the kick ended (at ended_us): the kick's duration + delay_us + head_extra_us. */
static bool klab_delay_over(const klab_t *lab, const bview_t *v, int64_t ended_us)
{
    const klab_params_t *p = &lab->params;
    return v->t_us - ended_us >= (int64_t)p->delay_us + p->head_extra_us[p->kick];
}

/* The line fitted to the ball history into the trial's result: its verdict on the angle (the
 * 20-of-25 rule, a ball that did not move). Both procedures: the distance trial's robot also
 * stands and watches the ball roll after its kick. */
static klab_verdict_t klab_fit_angle(klab_t *lab)
{
    const khist_fit_t f = khist_fit(&lab->hist);
    lab->cur.frames = f.frames;
    lab->cur.seen = f.seen;
    lab->cur.angle_bam = f.angle_bam;
    lab->cur.speed_mm_s = f.speed_mm_s;
    lab->cur.angle_verdict = f.status == KHIST_OK ? KLAB_KEPT
                                                  : (f.status == KHIST_NO_MOTION ? KLAB_NO_MOTION : KLAB_FEW_FRAMES);
    return lab->cur.angle_verdict;
}

static void klab_angle(klab_t *lab, const bview_t *v, klab_out_t *out)
{
    const klab_params_t *p = &lab->params;
    (void)khist_push(&lab->hist, v->t_us, klab_seen(v), v->ball.x_mm, v->ball.y_mm);
    if (lab->phase == KLAB_WAIT) {
        const bool in_range = klab_seen(v) && v->ball.dist_mm <= p->attack.kick_dist_mm &&
                              fix_abs_sat(fix_bam_wrap(v->ball.bearing_bam)) <= p->attack.kick_cone_bam;
        lab->in_range = in_range ? lab->in_range + 1 : 0;
        if (!klab_seen(v)) {
            head_track(0, 300, &lab->head); /* where the ball will be put down */
        }
        klab_head_on_ball(lab, v, out);
        if (lab->in_range >= p->settle_frames) {
            klab_kick(lab, v, out);
        }
        return;
    }
    klab_head_on_ball(lab, v, out);
    int64_t ended_us = 0;
    if (!klab_kick_done(lab, v, &ended_us)) {
        return;
    }
    if (!klab_delay_over(lab, v, ended_us)) {
        return;
    }
    klab_finish(lab, klab_fit_angle(lab), v->t_us);
}

/* ---------------------------------------------------------------- 6.2: distance */

/* To the ball: seen, turn to it and walk (slower near it); known to the world model, walk
 * there looking about; else turn on the spot with the head scanning. */
static void klab_go_to_ball(klab_t *lab, const bview_t *v, int64_t dt_us, klab_out_t *out)
{
    const klab_params_t *p = &lab->params;
    if (klab_seen(v)) {
        move_walk_to(&p->move, v->ball.x_mm, v->ball.y_mm, &out->walk);
        out->walk.vx_mm_s = fix_min(out->walk.vx_mm_s, fix_max(80, v->ball.dist_mm - 250));
        klab_head_on_ball(lab, v, out);
    } else if (v->ball.source != BVIEW_BALL_NONE) {
        move_walk_to(&p->move, v->ball.x_mm, v->ball.y_mm, &out->walk);
        head_sweep_at(&lab->scan, dt_us, v->ball.bearing_bam, v->ball.dist_mm, &out->head);
    } else {
        out->walk.turn_bam_s = p->search_turn_bam_s;
        head_scan(&lab->scan, dt_us, &out->head);
    }
}

static void klab_approach(klab_t *lab, const bview_t *v, int64_t dt_us, klab_out_t *out)
{
    if (!klab_seen(v)) {
        klab_go_to_ball(lab, v, dt_us, out);
        if (v->t_us - lab->phase_us > lab->params.find_timeout_us) {
            klab_finish(lab, KLAB_LOST_BALL, v->t_us);
        }
        return;
    }
    klab_head_on_ball(lab, v, out);
    hal_kick_t k = HAL_KICK_NONE;
    if (sk_attack_seen(&lab->attack, &lab->params.move, v, &out->walk, &k) == SK_ATTACK_KICK) {
        out->walk = (hal_walk_cmd_t){0, 0, 0};
        lab->cur.kick_ball_x_mm = v->ball.x_mm;
        lab->cur.kick_ball_y_mm = v->ball.y_mm;
        klab_kick(lab, v, out);
    }
}

/* The ball's field position (attack frame) from a pose and an egocentric percept. */
static void klab_result_distance(klab_result_t *r)
{
    int32_t kx, ky;
    fix_pose_to_global(&r->initial, r->kick_ball_x_mm, r->kick_ball_y_mm, &kx, &ky);
    const int32_t tx = fix_sub_sat(r->final_x_mm, kx), ty = fix_sub_sat(r->final_y_mm, ky);
    r->dist_mm = fix_hypot(tx, ty);
    r->travel_angle_bam = fix_bam_wrap(fix_atan2(ty, tx) - r->initial.heading_bam);
    fix_pose_to_ego(&r->initial, r->final_x_mm, r->final_y_mm, &r->disp_x_mm, &r->disp_y_mm);
}

static void klab_distance(klab_t *lab, const bview_t *v, int64_t dt_us, klab_out_t *out)
{
    const klab_params_t *p = &lab->params;
    const int64_t in_phase = v->t_us - lab->phase_us;
    (void)khist_push(&lab->hist, v->t_us, klab_seen(v), v->ball.x_mm, v->ball.y_mm);
    if (klab_seen(v)) {
        lab->ball_known = true;
        lab->ball_x_mm = v->ball.x_mm;
        lab->ball_y_mm = v->ball.y_mm;
    }
    int64_t ended_us = 0;
    switch (lab->phase) {
    case KLAB_APPROACH:
        klab_approach(lab, v, dt_us, out);
        break;
    case KLAB_KICKED:
        /* The kick, then t_delay watching the ball roll (the robot stands, as in 6.1): the
         * trajectory's angle from the same fit, then localise. */
        klab_head_on_ball(lab, v, out);
        if (klab_kick_done(lab, v, &ended_us) && klab_delay_over(lab, v, ended_us)) {
            (void)klab_fit_angle(lab);
            klab_phase(lab, KLAB_LOCALISE1, v->t_us);
        }
        break;
    case KLAB_LOCALISE1:
    case KLAB_LOCALISE2:
        head_scan(&lab->scan, dt_us, &out->head); /* landmarks all round */
        if (in_phase < p->localise_us) {
            break;
        }
        if (lab->phase == KLAB_LOCALISE1) {
            lab->cur.initial = v->self.pose; /* it has not moved since the kick */
            lab->cur.initial_conf_q16 = v->self.confidence_q16;
            lab->ball_known = false;
            klab_phase(lab, KLAB_FIND, v->t_us);
        } else {
            lab->look_sx = lab->look_sy = 0;
            lab->look_n = 0;
            klab_phase(lab, KLAB_LOOK, v->t_us);
        }
        break;
    case KLAB_FIND:
        klab_go_to_ball(lab, v, dt_us, out);
        if (klab_seen(v) && v->ball.dist_mm < p->near_mm) {
            out->walk = (hal_walk_cmd_t){0, 0, 0};
            klab_phase(lab, KLAB_LOCALISE2, v->t_us);
        } else if (in_phase > p->find_timeout_us) {
            klab_finish(lab, KLAB_LOST_BALL, v->t_us);
        }
        break;
    case KLAB_LOOK:
        if (lab->ball_known) {
            head_track(fix_atan2(lab->ball_y_mm, lab->ball_x_mm), fix_hypot(lab->ball_x_mm, lab->ball_y_mm),
                       &lab->head);
        }
        out->head = lab->head;
        /* The head reaches the ball in the first third; the percepts after it count. */
        if (klab_seen(v) && in_phase >= p->look_us / 3) {
            lab->look_sx += v->ball.x_mm;
            lab->look_sy += v->ball.y_mm;
            lab->look_n++;
        }
        if (in_phase < p->look_us) {
            break;
        }
        if (lab->look_n == 0) {
            klab_finish(lab, KLAB_LOST_BALL, v->t_us);
            break;
        }
        fix_pose_to_global(&v->self.pose, (int32_t)(lab->look_sx / lab->look_n), (int32_t)(lab->look_sy / lab->look_n),
                           &lab->cur.final_x_mm, &lab->cur.final_y_mm);
        lab->cur.final_conf_q16 = v->self.confidence_q16;
        klab_result_distance(&lab->cur);
        klab_finish(lab, lab->cur.dist_mm >= p->min_travel_mm ? KLAB_KEPT : KLAB_NO_MOTION, v->t_us);
        break;
    default:
        klab_finish(lab, KLAB_NO_KICK, v->t_us); /* cannot happen: a phase of the other mode */
        break;
    }
}

klab_status_t klab_update(klab_t *lab, const bview_t *v, klab_out_t *out)
{
    if (lab == NULL || v == NULL || out == NULL || lab->params.mode == KLAB_OFF) {
        return KLAB_ERR_ARG;
    }
    const int64_t dt_us = lab->last_t_us > 0 && v->t_us > lab->last_t_us ? v->t_us - lab->last_t_us : 0;
    lab->last_t_us = v->t_us;
    out->walk = (hal_walk_cmd_t){0, 0, 0};
    out->head = lab->head;
    out->kick = HAL_KICK_NONE;
    if (lab->params.mode == KLAB_ANGLE) {
        klab_angle(lab, v, out);
    } else {
        klab_distance(lab, v, dt_us, out);
    }
    out->phase = lab->phase;
    return KLAB_OK;
}
