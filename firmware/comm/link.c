/* link.c - the team link; see link.h. */
#include "comm/link.h"

#include <string.h>

/* The report fits the message, and what the world model accepts is what the wire carries. */
_Static_assert(WM_REPORT_OPPS == COMM_OPP_COUNT, "a report's opponents fill one message");
_Static_assert(WM_POS_LIMIT_MM == COMM_POS_LIMIT_MM && WM_VAR_MAX_MM2 == COMM_VAR_MAX_MM2 &&
                   WM_VAR_HEADING_MAX_BAM2 == COMM_VAR_HEADING_MAX_BAM2,
               "the world model's ranges are the wire's");

comm_status_t link_init(link_t *link, const comm_params_t *params, int64_t period_us)
{
    if (link == NULL || params == NULL || period_us <= 0) {
        return COMM_ERR_ARG;
    }
    memset(link, 0, sizeof *link);
    const comm_status_t st = comm_init(&link->comm, params);
    if (st != COMM_OK) {
        return st;
    }
    link->period_us = period_us;
    /* Stagger the teammates' packets over the period. */
    link->next_send_us = (int64_t)params->number * (period_us / FIELD_TEAM_SIZE);
    return COMM_OK;
}

bool link_due(link_t *link, int64_t t_us)
{
    if (t_us < link->next_send_us) {
        return false;
    }
    link->next_send_us += link->period_us;
    if (link->next_send_us <= t_us) {
        link->next_send_us = t_us + link->period_us;
    }
    return true;
}

static int32_t link_clamp_pos(int32_t v) { return fix_clamp(v, -COMM_POS_LIMIT_MM, COMM_POS_LIMIT_MM); }

static void link_clamp_cov(int32_t *xx, int32_t *xy, int32_t *yy)
{
    *xx = fix_clamp(*xx, 1, COMM_VAR_MAX_MM2);
    *yy = fix_clamp(*yy, 1, COMM_VAR_MAX_MM2);
    /* keep |xy| < sqrt(xx yy) after clamping (positive definite on the wire) */
    int32_t lim = (int32_t)fix_isqrt64((uint64_t)((int64_t)*xx * *yy)) - 1;
    *xy = fix_clamp(*xy, -fix_max(lim, 0), fix_max(lim, 0));
    if ((int64_t)*xx * *yy - (int64_t)*xy * *xy <= 0) {
        *xy = 0;
    }
}

static int32_t link_age_ms(int64_t now_us, int64_t then_us, int32_t max_ms)
{
    const int64_t age = (now_us - then_us) / 1000;
    return (int32_t)(age < 0 ? 0 : (age > max_ms ? max_ms : age));
}

comm_status_t link_make_packet(link_t *link, const wm_t *wm, const comm_intent_t *intent, int64_t now_us, uint8_t *buf,
                               size_t cap, size_t *len)
{
    if (link == NULL || wm == NULL) {
        return COMM_ERR_ARG;
    }
    wm_report_t r;
    wm_report(wm, now_us, &r);
    comm_msg_t m;
    memset(&m, 0, sizeof m);
    m.t_us = now_us;
    m.pose.x_mm = link_clamp_pos(r.pose.x_mm);
    m.pose.y_mm = link_clamp_pos(r.pose.y_mm);
    m.pose.heading_bam = fix_bam_wrap(r.pose.heading_bam);
    m.pose.var_xx_mm2 = r.pose.var_xx_mm2;
    m.pose.var_xy_mm2 = r.pose.var_xy_mm2;
    m.pose.var_yy_mm2 = r.pose.var_yy_mm2;
    link_clamp_cov(&m.pose.var_xx_mm2, &m.pose.var_xy_mm2, &m.pose.var_yy_mm2);
    m.pose.var_heading_bam2 = fix_clamp(r.pose.var_heading_bam2, 0, COMM_VAR_HEADING_MAX_BAM2);
    if (r.ball_valid) {
        m.ball.valid = true;
        m.ball.x_mm = link_clamp_pos(r.ball_x_mm);
        m.ball.y_mm = link_clamp_pos(r.ball_y_mm);
        m.ball.vx_mm_s = fix_clamp(r.ball_vx_mm_s, -COMM_VEL_LIMIT_MM_S, COMM_VEL_LIMIT_MM_S);
        m.ball.vy_mm_s = fix_clamp(r.ball_vy_mm_s, -COMM_VEL_LIMIT_MM_S, COMM_VEL_LIMIT_MM_S);
        m.ball.var_xx_mm2 = r.ball_var_xx_mm2;
        m.ball.var_xy_mm2 = r.ball_var_xy_mm2;
        m.ball.var_yy_mm2 = r.ball_var_yy_mm2;
        link_clamp_cov(&m.ball.var_xx_mm2, &m.ball.var_xy_mm2, &m.ball.var_yy_mm2);
        m.ball.age_ms = link_age_ms(now_us, r.ball_seen_us, COMM_BALL_AGE_MAX_MS);
    }
    m.opp_count = r.opp_count;
    for (uint8_t i = 0; i < r.opp_count; i++) {
        m.opp[i].x_mm = link_clamp_pos(r.opp[i].x_mm);
        m.opp[i].y_mm = link_clamp_pos(r.opp[i].y_mm);
        m.opp[i].age_ms = link_age_ms(now_us, r.opp[i].t_us, COMM_OPP_AGE_MAX_MS);
    }
    if (intent != NULL) {
        m.intent.role = intent->role < COMM_ROLE_COUNT ? intent->role : COMM_ROLE_FIELD;
        m.intent.action = intent->action < COMM_ACTION_COUNT ? intent->action : COMM_ACTION_NONE;
        m.intent.ttb_ms = fix_clamp(intent->ttb_ms, 0, COMM_TTB_MAX_MS);
        m.intent.target_x_mm = link_clamp_pos(intent->target_x_mm);
        m.intent.target_y_mm = link_clamp_pos(intent->target_y_mm);
    }
    return comm_encode(&link->comm, &m, buf, cap, len);
}

comm_status_t link_on_packet(link_t *link, wm_t *wm, const uint8_t *buf, size_t len, int64_t now_us)
{
    if (link == NULL || wm == NULL) {
        return COMM_ERR_ARG;
    }
    comm_msg_t m;
    const comm_status_t st = comm_decode(&link->comm, buf, len, now_us, &m);
    if (st != COMM_OK) {
        return st;
    }
    /* comm_decode refuses a sender outside 1..FIELD_TEAM_SIZE and more than COMM_OPP_COUNT
     * sightings; said again where they index arrays (the static analyser sees one file). */
    if (m.sender < 1u || m.sender > FIELD_TEAM_SIZE || m.opp_count > WM_REPORT_OPPS) {
        return COMM_DROP_RANGE;
    }
    wm_report_t r;
    memset(&r, 0, sizeof r);
    r.t_us = m.t_us;
    r.pose = (wm_pose_t){m.pose.x_mm,       m.pose.y_mm,       m.pose.heading_bam,     m.pose.var_xx_mm2,
                         m.pose.var_xy_mm2, m.pose.var_yy_mm2, m.pose.var_heading_bam2};
    r.ball_valid = m.ball.valid;
    if (m.ball.valid) {
        r.ball_x_mm = m.ball.x_mm;
        r.ball_y_mm = m.ball.y_mm;
        r.ball_vx_mm_s = m.ball.vx_mm_s;
        r.ball_vy_mm_s = m.ball.vy_mm_s;
        r.ball_var_xx_mm2 = m.ball.var_xx_mm2;
        r.ball_var_xy_mm2 = m.ball.var_xy_mm2;
        r.ball_var_yy_mm2 = m.ball.var_yy_mm2;
        r.ball_seen_us = m.t_us - (int64_t)m.ball.age_ms * 1000;
    }
    r.opp_count = m.opp_count;
    for (uint8_t i = 0; i < m.opp_count; i++) {
        r.opp[i] = (wm_report_opp_t){m.opp[i].x_mm, m.opp[i].y_mm, m.t_us - (int64_t)m.opp[i].age_ms * 1000};
    }
    link->mates[m.sender] = (link_mate_t){true, m.t_us, m.intent};
    /* comm_decode checked the sender and the counts, so the merge cannot refuse it. */
    (void)wm_merge_report(wm, m.sender, &r, now_us);
    return COMM_OK;
}
