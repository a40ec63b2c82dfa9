/* comm.c - team message encode / validate / decode over the generated LCM code; see comm.h. */
#include "comm/comm.h"

#include <string.h>

#include "comm/cmpack_team_msg.h"

comm_status_t comm_init(comm_t *comm, const comm_params_t *params)
{
    if (comm == NULL || params == NULL || params->team > 1 || params->number < 1 || params->number > FIELD_TEAM_SIZE) {
        return COMM_ERR_ARG;
    }
    memset(comm, 0, sizeof(*comm));
    comm->params = *params;
    return COMM_OK;
}

size_t comm_msg_bytes(void)
{
    cmpack_team_msg m;
    memset(&m, 0, sizeof m);
    return (size_t)cmpack_team_msg_encoded_size(&m);
}

static bool comm_pos_ok(int32_t x, int32_t y)
{
    return x >= -COMM_POS_LIMIT_MM && x <= COMM_POS_LIMIT_MM && y >= -COMM_POS_LIMIT_MM && y <= COMM_POS_LIMIT_MM;
}

static bool comm_cov_ok(int32_t xx, int32_t xy, int32_t yy)
{
    if (xx < 1 || yy < 1 || xx > COMM_VAR_MAX_MM2 || yy > COMM_VAR_MAX_MM2) {
        return false;
    }
    return (int64_t)xx * yy - (int64_t)xy * xy > 0;
}

bool comm_msg_in_range(const comm_msg_t *m)
{
    const comm_pose_t *p = &m->pose;
    if (!comm_pos_ok(p->x_mm, p->y_mm) || !comm_cov_ok(p->var_xx_mm2, p->var_xy_mm2, p->var_yy_mm2) ||
        p->heading_bam < -32768 || p->heading_bam > 32767 || p->var_heading_bam2 < 0 ||
        p->var_heading_bam2 > COMM_VAR_HEADING_MAX_BAM2) {
        return false;
    }
    const comm_ball_t *b = &m->ball;
    if (b->valid &&
        (!comm_pos_ok(b->x_mm, b->y_mm) || !comm_cov_ok(b->var_xx_mm2, b->var_xy_mm2, b->var_yy_mm2) ||
         b->vx_mm_s < -COMM_VEL_LIMIT_MM_S || b->vx_mm_s > COMM_VEL_LIMIT_MM_S || b->vy_mm_s < -COMM_VEL_LIMIT_MM_S ||
         b->vy_mm_s > COMM_VEL_LIMIT_MM_S || b->age_ms < 0 || b->age_ms > COMM_BALL_AGE_MAX_MS)) {
        return false;
    }
    if (m->opp_count > COMM_OPP_COUNT || m->intent.role >= COMM_ROLE_COUNT || m->intent.action >= COMM_ACTION_COUNT ||
        m->intent.ttb_ms < 0 || m->intent.ttb_ms > COMM_TTB_MAX_MS ||
        !comm_pos_ok(m->intent.target_x_mm, m->intent.target_y_mm)) {
        return false;
    }
    for (uint8_t i = 0; i < m->opp_count; i++) {
        if (!comm_pos_ok(m->opp[i].x_mm, m->opp[i].y_mm) || m->opp[i].age_ms < 0 ||
            m->opp[i].age_ms > COMM_OPP_AGE_MAX_MS) {
            return false;
        }
    }
    return true;
}

comm_status_t comm_encode(comm_t *comm, const comm_msg_t *msg, uint8_t *buf, size_t cap, size_t *len)
{
    if (comm == NULL || msg == NULL || buf == NULL || len == NULL || !comm_msg_in_range(msg) ||
        cap < comm_msg_bytes()) {
        return COMM_ERR_ARG;
    }
    cmpack_team_msg m;
    memset(&m, 0, sizeof m);
    m.team = (int8_t)comm->params.team;
    m.sender = (int8_t)comm->params.number;
    m.seq = (int32_t)comm->next_seq;
    m.t_us = msg->t_us;
    m.pose_x_mm = (int16_t)msg->pose.x_mm;
    m.pose_y_mm = (int16_t)msg->pose.y_mm;
    m.pose_heading_bam = (int16_t)msg->pose.heading_bam;
    m.pose_var_mm2[0] = msg->pose.var_xx_mm2;
    m.pose_var_mm2[1] = msg->pose.var_xy_mm2;
    m.pose_var_mm2[2] = msg->pose.var_yy_mm2;
    m.pose_var_heading_bam2 = msg->pose.var_heading_bam2;
    if (msg->ball.valid) {
        m.ball_valid = 1;
        m.ball_x_mm = (int16_t)msg->ball.x_mm;
        m.ball_y_mm = (int16_t)msg->ball.y_mm;
        m.ball_vx_mm_s = (int16_t)msg->ball.vx_mm_s;
        m.ball_vy_mm_s = (int16_t)msg->ball.vy_mm_s;
        m.ball_var_mm2[0] = msg->ball.var_xx_mm2;
        m.ball_var_mm2[1] = msg->ball.var_xy_mm2;
        m.ball_var_mm2[2] = msg->ball.var_yy_mm2;
        m.ball_age_ms = msg->ball.age_ms;
    }
    m.opp_count = (int8_t)msg->opp_count;
    for (uint8_t i = 0; i < msg->opp_count; i++) {
        m.opp_x_mm[i] = (int16_t)msg->opp[i].x_mm;
        m.opp_y_mm[i] = (int16_t)msg->opp[i].y_mm;
        m.opp_age_ms[i] = msg->opp[i].age_ms;
    }
    m.role = (int8_t)msg->intent.role;
    m.action = (int8_t)msg->intent.action;
    m.ttb_ms = (int16_t)msg->intent.ttb_ms;
    m.target_x_mm = (int16_t)msg->intent.target_x_mm;
    m.target_y_mm = (int16_t)msg->intent.target_y_mm;
    int n = cmpack_team_msg_encode(buf, 0, (int)cap, &m);
    if (n < 0) {
        return COMM_ERR_ARG;
    }
    *len = (size_t)n;
    comm->next_seq++;
    comm->sent++;
    return COMM_OK;
}

static comm_status_t comm_drop(comm_t *comm, comm_status_t why, comm_msg_t *out)
{
    memset(out, 0, sizeof(*out));
    comm->dropped[why]++;
    return why;
}

comm_status_t comm_decode(comm_t *comm, const uint8_t *buf, size_t len, int64_t now_us, comm_msg_t *out)
{
    if (comm == NULL || out == NULL || (buf == NULL && len != 0)) {
        return COMM_ERR_ARG;
    }
    size_t want = comm_msg_bytes();
    if (len < 8) {
        return comm_drop(comm, COMM_DROP_LENGTH, out);
    }
    /* The fingerprint first: a foreign type of any length is "wrong type", not "truncated". */
    uint64_t fp = 0;
    for (int i = 0; i < 8; i++) {
        fp = (fp << 8) | buf[i];
    }
    if (fp != (uint64_t)__cmpack_team_msg_get_hash()) {
        return comm_drop(comm, COMM_DROP_FINGERPRINT, out);
    }
    cmpack_team_msg m;
    if (len != want || cmpack_team_msg_decode(buf, 0, (int)len, &m) != (int)want) {
        return comm_drop(comm, COMM_DROP_LENGTH, out);
    }
    if (m.team != (int8_t)comm->params.team) {
        return comm_drop(comm, COMM_DROP_TEAM, out);
    }
    if (m.sender < 1 || m.sender > FIELD_TEAM_SIZE) {
        return comm_drop(comm, COMM_DROP_SENDER, out);
    }
    if (m.sender == (int8_t)comm->params.number) {
        return comm_drop(comm, COMM_DROP_ECHO, out);
    }
    comm_msg_t d;
    memset(&d, 0, sizeof d);
    d.team = (uint8_t)m.team;
    d.sender = (uint8_t)m.sender;
    d.seq = (uint32_t)m.seq;
    d.t_us = m.t_us;
    d.pose.x_mm = m.pose_x_mm;
    d.pose.y_mm = m.pose_y_mm;
    d.pose.heading_bam = m.pose_heading_bam;
    d.pose.var_xx_mm2 = m.pose_var_mm2[0];
    d.pose.var_xy_mm2 = m.pose_var_mm2[1];
    d.pose.var_yy_mm2 = m.pose_var_mm2[2];
    d.pose.var_heading_bam2 = m.pose_var_heading_bam2;
    if (m.ball_valid != 0 && m.ball_valid != 1) {
        return comm_drop(comm, COMM_DROP_RANGE, out);
    }
    d.ball.valid = m.ball_valid == 1;
    d.ball.x_mm = m.ball_x_mm;
    d.ball.y_mm = m.ball_y_mm;
    d.ball.vx_mm_s = m.ball_vx_mm_s;
    d.ball.vy_mm_s = m.ball_vy_mm_s;
    d.ball.var_xx_mm2 = m.ball_var_mm2[0];
    d.ball.var_xy_mm2 = m.ball_var_mm2[1];
    d.ball.var_yy_mm2 = m.ball_var_mm2[2];
    d.ball.age_ms = m.ball_age_ms;
    if (m.opp_count < 0 || m.opp_count > COMM_OPP_COUNT) {
        return comm_drop(comm, COMM_DROP_RANGE, out);
    }
    d.opp_count = (uint8_t)m.opp_count;
    for (int i = 0; i < COMM_OPP_COUNT; i++) {
        d.opp[i].x_mm = m.opp_x_mm[i];
        d.opp[i].y_mm = m.opp_y_mm[i];
        d.opp[i].age_ms = m.opp_age_ms[i];
    }
    if (m.role < 0 || m.action < 0) {
        return comm_drop(comm, COMM_DROP_RANGE, out);
    }
    d.intent.role = (uint8_t)m.role;
    d.intent.action = (uint8_t)m.action;
    d.intent.ttb_ms = m.ttb_ms;
    d.intent.target_x_mm = m.target_x_mm;
    d.intent.target_y_mm = m.target_y_mm;
    if (!comm_msg_in_range(&d)) {
        return comm_drop(comm, COMM_DROP_RANGE, out);
    }
    /* |t - now| without overflow for any int64 t */
    if ((d.t_us > now_us && (uint64_t)d.t_us - (uint64_t)now_us > COMM_MAX_SKEW_US) ||
        (d.t_us < now_us && (uint64_t)now_us - (uint64_t)d.t_us > COMM_MAX_SKEW_US)) {
        return comm_drop(comm, COMM_DROP_TIME, out);
    }
    if (comm->heard[d.sender] && d.t_us <= comm->last_t_us[d.sender]) {
        return comm_drop(comm, COMM_DROP_STALE, out);
    }
    comm->heard[d.sender] = true;
    comm->last_t_us[d.sender] = d.t_us;
    comm->received++;
    *out = d;
    return COMM_OK;
}
