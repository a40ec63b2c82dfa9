/* telem.c - LCM telemetry and event logs; see telem.h. */
#include "telem.h"

#include <errno.h>
#include <lcm/eventlog.h>
#include <lcm/lcm.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmpack_ball_t.h"
#include "cmpack_command_t.h"
#include "cmpack_game_state_t.h"
#include "cmpack_kick_t.h"
#include "cmpack_percepts_t.h"
#include "cmpack_robot_pose_t.h"
#include "cmpack_score_t.h"
#include "afile.h"
#include "sim.h"

struct telem {
    lcm_t *lcm;
    lcm_eventlog_t *log; /* &log_state when logging, else NULL */
    lcm_eventlog_t log_state;
    afile_t log_file; /* the log is written whole or not at all */
    int log_errno;    /* the first write error, 0 while all is well */
    int64_t next_event;
    uint64_t messages;
    uint8_t buf[1024];
};

telem_t *telem_open(const char *url, const char *log_path, char *err, size_t err_len)
{
    telem_t *t = calloc(1, sizeof *t);
    if (t == NULL) {
        snprintf(err, err_len, "out of memory");
        return NULL;
    }
    t->lcm = lcm_create(url != NULL ? url : "memq://");
    if (t->lcm == NULL) {
        snprintf(err, err_len, "cannot open LCM provider '%s'", url != NULL ? url : "memq://");
        free(t);
        return NULL;
    }
    if (log_path != NULL) {
        /* LCM's own writer on our temporary file: the format stays lcm-logplayer's. */
        char why[AFILE_PATH_MAX + 128];
        if (afile_open(&t->log_file, log_path, why, sizeof why) != 0) {
            snprintf(err, err_len, "cannot write LCM log %s", why);
            lcm_destroy(t->lcm);
            free(t);
            return NULL;
        }
        t->log_state.f = t->log_file.fp;
        t->log_state.eventcount = 0;
        t->log = &t->log_state;
    }
    return t;
}

int telem_error(const telem_t *t, char *err, size_t err_len)
{
    if (t == NULL || t->log_errno == 0) {
        return 0;
    }
    snprintf(err, err_len, "cannot write LCM log %s: %s", t->log_file.path, strerror(t->log_errno));
    return -1;
}

void telem_abort(telem_t *t)
{
    if (t != NULL && t->log != NULL) {
        afile_abort(&t->log_file);
        t->log = NULL;
    }
}

int telem_close(telem_t *t, char *err, size_t err_len)
{
    if (t == NULL) {
        return 0;
    }
    telem_pump(t);
    int rc = telem_error(t, err, err_len);
    if (t->log != NULL && rc != 0) {
        afile_abort(&t->log_file);
    } else if (t->log != NULL) {
        char why[AFILE_PATH_MAX + 128];
        rc = afile_commit(&t->log_file, why, sizeof why);
        if (rc != 0) {
            snprintf(err, err_len, "cannot write LCM log %s", why);
        }
    }
    lcm_destroy(t->lcm);
    free(t);
    return rc;
}

/* Publishes an encoded message and logs it with the simulation clock as its timestamp, so
 * the log depends only on the run, never on the wall clock. */
static void emit_bytes(telem_t *t, const char *channel, int64_t t_us, const uint8_t *data, int len)
{
    if (len <= 0) {
        return;
    }
    lcm_publish(t->lcm, channel, data, (unsigned int)len);
    t->messages++;
    if (t->log != NULL) {
        lcm_eventlog_event_t ev;
        memset(&ev, 0, sizeof ev);
        ev.eventnum = t->next_event++;
        ev.timestamp = t_us;
        ev.channellen = (int32_t)strlen(channel);
        ev.channel = (char *)(uintptr_t)channel;
        ev.datalen = len;
        ev.data = (void *)(uintptr_t)data;
        errno = 0;
        if (t->log_errno == 0 && lcm_eventlog_write_event(t->log, &ev) != 0) {
            t->log_errno = errno != 0 ? errno : EIO;
        }
    }
}

/* A message encoded into t->buf. */
static void emit(telem_t *t, const char *channel, int64_t t_us, int len) { emit_bytes(t, channel, t_us, t->buf, len); }

void telem_robot(telem_t *t, int64_t t_us, const struct sim_robot *r, const phys_pose_t *truth)
{
    cmpack_robot_pose_t m = {
        .t_us = t_us,
        .team = (int8_t)r->team,
        .number = (int8_t)r->number,
        .true_x_mm = truth->x_mm,
        .true_y_mm = truth->y_mm,
        .true_heading_rad = sim_wrap_pi(truth->heading_rad),
        /* The firmware's localisation (robot.h: robot_t.pose, field frame). */
        .belief_x_mm = r->fw.pose.pose.x_mm,
        .belief_y_mm = r->fw.pose.pose.y_mm,
        .belief_heading_rad = sim_bam_to_rad(r->fw.pose.pose.heading_bam),
        .belief_source = 2,
    };
    emit(t, "ROBOT_POSE", t_us, cmpack_robot_pose_t_encode(t->buf, 0, (int)sizeof t->buf, &m));
    /* The percepts the behaviour saw last frame (vision's, the goals by the attack side). */
    const obj_percept_t *pc = r->fw.vision_out.objects.percepts;
    const obj_percept_t *opp = &pc[r->fw.attack_sign > 0 ? OBJ_GOAL_YELLOW : OBJ_GOAL_CYAN];
    const obj_percept_t *own = &pc[r->fw.attack_sign > 0 ? OBJ_GOAL_CYAN : OBJ_GOAL_YELLOW];
    cmpack_percepts_t pcm = {
        .t_us = t_us,
        .team = (int8_t)r->team,
        .number = (int8_t)r->number,
        .ball_seen = pc[OBJ_BALL].visible,
        .ball_bearing_bam = pc[OBJ_BALL].bearing_bam,
        .ball_distance_mm = pc[OBJ_BALL].distance_mm,
        .own_goal_seen = own->visible,
        .own_goal_bearing_bam = own->bearing_bam,
        .opp_goal_seen = opp->visible,
        .opp_goal_bearing_bam = opp->bearing_bam,
    };
    emit(t, "PERCEPTS", t_us, cmpack_percepts_t_encode(t->buf, 0, (int)sizeof t->buf, &pcm));
}

void telem_command(telem_t *t, int64_t t_us, const struct sim_robot *r)
{
    cmpack_command_t m = {
        .t_us = t_us,
        .team = (int8_t)r->team,
        .number = (int8_t)r->number,
        .vx_mm_s = r->walk.vx_mm_s,
        .vy_mm_s = r->walk.vy_mm_s,
        .turn_bam_s = r->walk.turn_bam_s,
        .head_tilt_bam = r->head_target.tilt_bam,
        .head_pan_bam = r->head_target.pan_bam,
        .head_nod_bam = r->head_target.nod_bam,
        .kicking = (int8_t)(t_us < r->kick_until_us),
    };
    emit(t, "COMMAND", t_us, cmpack_command_t_encode(t->buf, 0, (int)sizeof t->buf, &m));
}

void telem_ball(telem_t *t, int64_t t_us, const phys_pose_t *b)
{
    cmpack_ball_t m = {.t_us = t_us, .x_mm = b->x_mm, .y_mm = b->y_mm, .vx_mm_s = b->vx_mm_s, .vy_mm_s = b->vy_mm_s};
    emit(t, "BALL", t_us, cmpack_ball_t_encode(t->buf, 0, (int)sizeof t->buf, &m));
}

void telem_score(telem_t *t, int64_t t_us, int red, int blue)
{
    cmpack_score_t m = {.t_us = t_us, .red = red, .blue = blue};
    emit(t, "SCORE", t_us, cmpack_score_t_encode(t->buf, 0, (int)sizeof t->buf, &m));
}

void telem_kick(telem_t *t, int64_t t_us, int team, int number, int kick, double angle_rad, double dist_mm,
                double stop_x, double stop_y)
{
    cmpack_kick_t m = {.t_us = t_us,
                       .team = (int8_t)team,
                       .number = (int8_t)number,
                       .kick = (int8_t)kick,
                       .angle_rad = angle_rad,
                       .dist_mm = dist_mm,
                       .stop_x_mm = stop_x,
                       .stop_y_mm = stop_y};
    emit(t, "KICK", t_us, cmpack_kick_t_encode(t->buf, 0, (int)sizeof t->buf, &m));
}

void telem_team_msg(telem_t *t, int64_t t_us, const uint8_t *packet, size_t len)
{
    /* The packet as the firmware encoded it (comm.h: an LCM cmpack.team_msg, fingerprint
     * first), so an LCM client decodes it with the type generated from team_msg.lcm. */
    emit_bytes(t, "TEAM_MSG", t_us, packet, len <= (size_t)HAL_RADIO_MAX_BYTES ? (int)len : 0);
}

void telem_game(telem_t *t, const struct sim *s)
{
    cmpack_game_state_t m;
    memset(&m, 0, sizeof m);
    const ref_t *rf = &s->ref;
    m.t_us = s->t_us;
    m.state = (int8_t)rf->state;
    m.half = (int8_t)rf->half;
    m.kickoff_team = (int8_t)rf->kickoff_team;
    m.red_attacks_x = (int8_t)s->p.red_attacks_x;
    m.clock_s = rf->clock_s;
    m.half_s = s->p.referee.half_s;
    m.score_red = s->score[0];
    m.score_blue = s->score[1];
    m.robot_count = (int8_t)s->p.robot_count;
    for (int i = 0; i < s->p.robot_count && i < 8; i++) {
        m.robot_team[i] = (int8_t)s->robots[i].team;
        m.robot_number[i] = (int8_t)s->robots[i].number;
        m.penalty[i] = (int8_t)rf->robots[i].penalty;
        const double left = rf->robots[i].penalty != HAL_PENALTY_NONE
                                ? (double)(rf->robots[i].until_us - s->t_us) * 1e-6
                                : 0;
        m.penalty_secs[i] = (int16_t)(left > 0 ? left + 0.999 : 0);
    }
    emit(t, "GAME_STATE", s->t_us, cmpack_game_state_t_encode(t->buf, 0, (int)sizeof t->buf, &m));
}

void telem_pump(telem_t *t)
{
    /* memq queues every message until someone handles the instance; nobody in this process
     * subscribes, so handling just drops them. Other providers return at once. */
    while (lcm_handle_timeout(t->lcm, 0) > 0) {
    }
}

uint64_t telem_messages(const telem_t *t) { return t->messages; }
