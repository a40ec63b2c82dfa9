/* wm.c - the composed world model; see wm.h. */
#include "world/wm.h"

#include <string.h>

/* 65536 / (2 pi): bam per radian, for arc = range * sigma_bam / WM_BAM_PER_RAD. */
#define WM_BAM_PER_RAD 10430

void wm_params_default(wm_params_t *params)
{
    memset(params, 0, sizeof(*params));
    mht_params_default(&params->own);
    mht_params_default(&params->team);
    btraj_params_default(&params->traj);
    params->fit_trajectory = true;
    wm_percept_params_default(&params->percept);
    params->team_color = 0;
}

wm_status_t wm_init(wm_t *wm, const wm_params_t *params)
{
    if (wm == NULL || params == NULL) {
        return WM_ERR_ARG;
    }
    memset(wm, 0, sizeof(*wm));
    if (mht_init(&wm->own, &params->own) != MHT_OK || mht_init(&wm->team, &params->team) != MHT_OK ||
        btraj_init(&wm->traj, &params->traj) != BTRAJ_OK || params->team_color > 1) {
        memset(wm, 0, sizeof(*wm));
        return WM_ERR_ARG;
    }
    opp_init(&wm->opp);
    wm->params = *params;
    wm->pose.var_xx_mm2 = 1;
    wm->pose.var_yy_mm2 = 1;
    return WM_OK;
}

static bool wm_pose_valid(const wm_pose_t *p)
{
    return p->x_mm >= -WM_POS_LIMIT_MM && p->x_mm <= WM_POS_LIMIT_MM && p->y_mm >= -WM_POS_LIMIT_MM &&
           p->y_mm <= WM_POS_LIMIT_MM && p->var_xx_mm2 >= 1 && p->var_yy_mm2 >= 1 && p->var_xx_mm2 <= WM_VAR_MAX_MM2 &&
           p->var_yy_mm2 <= WM_VAR_MAX_MM2 &&
           (int64_t)p->var_xx_mm2 * p->var_yy_mm2 > (int64_t)p->var_xy_mm2 * p->var_xy_mm2 &&
           p->var_heading_bam2 >= 0 && p->var_heading_bam2 <= WM_VAR_HEADING_MAX_BAM2;
}

/* ego -> global point: pose + Rot(h) p; and back (fix_pose.h). */
static void wm_to_global(const wm_pose_t *pose, int32_t ex, int32_t ey, int32_t *gx, int32_t *gy)
{
    const fix_pose_t p = {pose->x_mm, pose->y_mm, pose->heading_bam};
    fix_pose_to_global(&p, ex, ey, gx, gy);
}

static void wm_to_ego(const wm_pose_t *pose, int32_t gx, int32_t gy, int32_t *ex, int32_t *ey)
{
    const fix_pose_t p = {pose->x_mm, pose->y_mm, pose->heading_bam};
    fix_pose_to_ego(&p, gx, gy, ex, ey);
}

/* The own best filter in the global frame (wm.h: covariance terms). */
static void wm_own_global(const wm_t *wm, const mht_out_t *o, wm_ball_t *b)
{
    const wm_pose_t *p = &wm->pose;
    memset(b, 0, sizeof(*b));
    b->source = WM_BALL_OWN;
    b->ego_x_mm = o->x_mm;
    b->ego_y_mm = o->y_mm;
    wm_to_global(p, o->x_mm, o->y_mm, &b->x_mm, &b->y_mm);
    q16_t s, c;
    fix_sincos(p->heading_bam, &s, &c);
    fix_rotate(p->heading_bam, o->vx_mm_s, o->vy_mm_s, &b->vx_mm_s, &b->vy_mm_s);
    fix_m2i_t rot = {{{c, -s}, {s, c}}};
    fix_m2i_t P = {{{o->var_xx_mm2, o->var_xy_mm2}, {o->var_xy_mm2, o->var_yy_mm2}}}, G;
    fix_m2i_sandwich_q(&rot, &P, 16, &G);
    int32_t range = fix_hypot(o->x_mm, o->y_mm);
    int32_t sig_h = (int32_t)fix_isqrt32((uint32_t)p->var_heading_bam2);
    int32_t arc = fix_muldiv(range, sig_h, WM_BAM_PER_RAD);
    int64_t arc2 = (int64_t)arc * arc;
    int32_t sym = (int32_t)fix_round_shift64((int64_t)G.m[0][1] + G.m[1][0], 1);
    b->var_xx_mm2 = fix_sat32((int64_t)G.m[0][0] + p->var_xx_mm2 + arc2);
    b->var_xy_mm2 = fix_sat32((int64_t)sym + p->var_xy_mm2);
    b->var_yy_mm2 = fix_sat32((int64_t)G.m[1][1] + p->var_yy_mm2 + arc2);
    b->last_seen_us = o->last_update_us;
}

static int64_t wm_trace(const wm_ball_t *b) { return (int64_t)b->var_xx_mm2 + b->var_yy_mm2; }

static void wm_choose(const wm_t *wm, const mht_out_t *own, const mht_out_t *team, wm_ball_t *b)
{
    wm_ball_t o, t;
    memset(b, 0, sizeof(*b));
    bool have_o = own->valid, have_t = team->valid;
    if (have_o) {
        wm_own_global(wm, own, &o);
    }
    if (have_t) {
        memset(&t, 0, sizeof t);
        t.source = WM_BALL_TEAM;
        t.x_mm = team->x_mm;
        t.y_mm = team->y_mm;
        t.vx_mm_s = team->vx_mm_s;
        t.vy_mm_s = team->vy_mm_s;
        t.var_xx_mm2 = team->var_xx_mm2;
        t.var_xy_mm2 = team->var_xy_mm2;
        t.var_yy_mm2 = team->var_yy_mm2;
        t.last_seen_us = team->last_update_us;
        wm_to_ego(&wm->pose, t.x_mm, t.y_mm, &t.ego_x_mm, &t.ego_y_mm);
    }
    if (have_o && (!have_t || wm_trace(&o) <= wm_trace(&t))) {
        *b = o;
    } else if (have_t) {
        *b = t;
    }
}

wm_status_t wm_update(wm_t *wm, const wm_in_t *in, wm_out_t *out)
{
    if (wm == NULL || in == NULL || out == NULL || !wm_pose_valid(&in->pose) || in->opp_count > WM_MAX_OPP_READINGS) {
        return WM_ERR_ARG;
    }
    if (in->t_us < wm->t_us) {
        return WM_ERR_TIME;
    }
    mht_in_t own_in;
    memset(&own_in, 0, sizeof own_in);
    own_in.t_us = in->t_us;
    own_in.motion = in->motion;
    own_in.reading_count = in->ball_count;
    if (in->ball_count > MHT_MAX_READINGS) {
        return WM_ERR_ARG;
    }
    memcpy(own_in.readings, in->balls, sizeof own_in.readings);
    wm_out_t res;
    memset(&res, 0, sizeof res);
    mht_status_t st = mht_step(&wm->own, &own_in, &res.own);
    if (st != MHT_OK) {
        return st == MHT_ERR_TIME ? WM_ERR_TIME : WM_ERR_ARG;
    }
    mht_in_t team_in;
    memset(&team_in, 0, sizeof team_in);
    team_in.t_us = in->t_us > wm->team.t_us ? in->t_us : wm->team.t_us;
    (void)mht_step(&wm->team, &team_in, &res.team);
    wm->pose = in->pose;
    wm->t_us = in->t_us;

    for (uint8_t i = 0; i < in->opp_count; i++) {
        opp_sighting_t s;
        wm_to_global(&wm->pose, in->opps[i].x_mm, in->opps[i].y_mm, &s.x_mm, &s.y_mm);
        s.t_us = in->t_us;
        s.source = OPP_SOURCE_OWN;
        (void)opp_add(&wm->opp, &s, in->t_us);
    }
    opp_expire(&wm->opp, in->t_us);

    wm_choose(wm, &res.own, &res.team, &res.ball);
    if (res.own.valid && res.own.last_update_us == in->t_us && in->ball_count > 0) {
        wm_ball_t g;
        wm_own_global(wm, &res.own, &g);
        btraj_entry_t e = {in->t_us, g.x_mm, g.y_mm, fix_max(1, (int32_t)fix_isqrt64((uint64_t)(wm_trace(&g) / 2)))};
        if (e.sigma_mm > BTRAJ_SIGMA_MAX_MM) {
            e.sigma_mm = BTRAJ_SIGMA_MAX_MM;
        }
        (void)btraj_add(&wm->traj, &e);
    }
    if (wm->params.fit_trajectory) {
        (void)btraj_estimate(&wm->traj, &res.traj);
    }
    wm->last = res;
    *out = res;
    return WM_OK;
}

void wm_ball(const wm_t *wm, wm_ball_t *ball) { *ball = wm->last.ball; }

size_t wm_opponents(const wm_t *wm, opp_sighting_t *out, size_t max) { return opp_alive(&wm->opp, wm->t_us, out, max); }

size_t wm_opponents_in_rect(const wm_t *wm, const opp_rect_t *rect, opp_sighting_t *hits, size_t max_hits)
{
    return opp_query_rect(&wm->opp, rect, wm->t_us, hits, max_hits);
}

wm_status_t wm_merge_report(wm_t *wm, uint8_t sender, const wm_report_t *r, int64_t now_us)
{
    if (wm == NULL || r == NULL || sender < 1 || sender > FIELD_TEAM_SIZE || r->opp_count > WM_REPORT_OPPS) {
        return WM_ERR_ARG;
    }
    wm_mate_t *mate = &wm->mates[sender];
    bool fresh = r->ball_valid && (!mate->known || r->ball_seen_us != mate->ball_seen_us);
    mate->known = true;
    mate->t_us = r->t_us;
    mate->pose = r->pose;
    if (r->ball_valid) {
        mate->ball_seen_us = r->ball_seen_us;
    }
    if (fresh) {
        mht_in_t in;
        memset(&in, 0, sizeof in);
        in.t_us = now_us > wm->team.t_us ? now_us : wm->team.t_us;
        in.reading_count = 1;
        in.readings[0].x_mm = r->ball_x_mm;
        in.readings[0].y_mm = r->ball_y_mm;
        in.readings[0].var_xx_mm2 = r->ball_var_xx_mm2;
        in.readings[0].var_xy_mm2 = r->ball_var_xy_mm2;
        in.readings[0].var_yy_mm2 = r->ball_var_yy_mm2;
        mht_out_t o;
        (void)mht_step(&wm->team, &in, &o);
        wm->last.team = o;
        wm_choose(wm, &wm->last.own, &o, &wm->last.ball);
    }
    int64_t t_ref = now_us > wm->t_us ? now_us : wm->t_us;
    for (uint8_t i = 0; i < r->opp_count; i++) {
        opp_sighting_t s;
        s.x_mm = r->opp[i].x_mm;
        s.y_mm = r->opp[i].y_mm;
        s.t_us = r->opp[i].t_us;
        if (s.t_us > t_ref) {
            s.t_us = t_ref; /* a clock slightly ahead of ours: seen "now" */
        }
        s.source = sender;
        (void)opp_add(&wm->opp, &s, t_ref);
    }
    return WM_OK;
}

void wm_report(const wm_t *wm, int64_t now_us, wm_report_t *out)
{
    memset(out, 0, sizeof *out);
    out->t_us = now_us;
    out->pose = wm->pose;
    mht_out_t own;
    mht_best(&wm->own, &own);
    if (own.valid) {
        wm_ball_t g;
        wm_own_global(wm, &own, &g);
        out->ball_valid = true;
        out->ball_x_mm = g.x_mm;
        out->ball_y_mm = g.y_mm;
        out->ball_vx_mm_s = g.vx_mm_s;
        out->ball_vy_mm_s = g.vy_mm_s;
        out->ball_var_xx_mm2 = g.var_xx_mm2;
        out->ball_var_xy_mm2 = g.var_xy_mm2;
        out->ball_var_yy_mm2 = g.var_yy_mm2;
        out->ball_seen_us = own.last_update_us;
    }
    opp_sighting_t recent[WM_REPORT_OPPS];
    size_t n = opp_recent(&wm->opp, OPP_SOURCE_OWN, now_us, recent, WM_REPORT_OPPS);
    if (n > WM_REPORT_OPPS) { /* opp_recent returns at most max: said for scan-build */
        n = WM_REPORT_OPPS;
    }
    out->opp_count = (uint8_t)n;
    for (size_t i = 0; i < n; i++) {
        out->opp[i] = (wm_report_opp_t){recent[i].x_mm, recent[i].y_mm, recent[i].t_us};
    }
}
