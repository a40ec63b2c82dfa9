/* game.c - the robot's side of the game controller; see game.h. */
#include "game/game.h"

#include <string.h>

#include "fix/fix.h"

#define GAME_DEG(d) ((bam_t)((d)*65536 / 360))

void game_default_params(game_params_t *p, uint8_t team, uint8_t number)
{
    memset(p, 0, sizeof *p);
    p->team = team;
    p->number = number;
    p->kickoff_wait_us = 10000000; /* the league's 10 s */
    p->ball_played_mm = 300;
    p->stale_window = 1000;
}

game_status_t game_init(game_t *g, const game_params_t *p)
{
    if (g == NULL || p == NULL || p->team > 1 || p->number < 1 || p->number > FIELD_TEAM_SIZE ||
        p->kickoff_wait_us < 0 || p->ball_played_mm < 0) {
        return GAME_ERR_ARG;
    }
    memset(g, 0, sizeof *g);
    g->params = *p;
    return GAME_OK;
}

hal_penalty_t game_penalty(const game_t *g)
{
    return g->have_gc ? (hal_penalty_t)g->gc.teams[g->params.team].players[g->params.number - 1].penalty
                      : HAL_PENALTY_NONE;
}

game_status_t game_on_packet(game_t *g, const uint8_t *data, size_t len, int64_t now_us, game_events_t *ev)
{
    if (ev != NULL) {
        memset(ev, 0, sizeof *ev);
    }
    if (g == NULL || data == NULL) {
        return GAME_ERR_ARG;
    }
    gc_data_t d;
    if (gc_decode(data, len, &d) != GC_OK) {
        g->refused++;
        return GAME_ERR_PACKET;
    }
    /* UDP may deliver late or twice; a number far below the last is a restarted controller. */
    if (g->have_gc && d.packet_number <= g->gc.packet_number &&
        g->gc.packet_number - d.packet_number < g->params.stale_window) {
        g->stale++;
        return GAME_ERR_STALE;
    }
    const hal_penalty_t before = game_penalty(g);
    const bool had = g->have_gc;
    const uint8_t old_state = g->gc.state;
    const int32_t old_sign = g->attack_sign;
    g->gc = d;
    g->have_gc = true;
    g->accepted++;
    /* The goal the team defends: it attacks the other. */
    g->attack_sign = d.teams[g->params.team].goal == 0 ? 1 : -1;
    const hal_penalty_t now = game_penalty(g);
    if (!had || d.state != old_state) {
        g->state_since_us = now_us;
        if (d.state == HAL_GAME_PLAYING) {
            g->ball_played = false;
            g->anchor_valid = false;
        }
    }
    if (ev != NULL) {
        ev->state_changed = !had || d.state != old_state;
        ev->placed = d.state == HAL_GAME_SET && ev->state_changed;
        ev->reentered = before != HAL_PENALTY_NONE && now == HAL_PENALTY_NONE;
        ev->penalised = before == HAL_PENALTY_NONE && now != HAL_PENALTY_NONE;
        ev->sides_changed = old_sign != 0 && old_sign != g->attack_sign;
    }
    return GAME_OK;
}

void game_update(game_t *g, int64_t t_us, bool ball_valid, int32_t ball_x_mm, int32_t ball_y_mm, game_out_t *out)
{
    memset(out, 0, sizeof *out);
    out->act = GAME_ACT_PLAY;
    out->ball_allowed = true;
    out->state = HAL_GAME_PLAYING;
    if (!g->have_gc) {
        return; /* no referee: play */
    }
    const gc_data_t *d = &g->gc;
    out->state = (hal_game_state_t)d->state;
    out->penalty = game_penalty(g);
    out->our_kickoff = d->kickoff_team == g->params.team;
    game_kickoff_pose(g->params.number, out->our_kickoff, &out->target);
    if (out->penalty != HAL_PENALTY_NONE || d->state == HAL_GAME_INITIAL || d->state == HAL_GAME_SET ||
        d->state == HAL_GAME_FINISHED) {
        out->act = GAME_ACT_STAND;
        out->ball_allowed = false;
        return;
    }
    if (d->state == HAL_GAME_READY) {
        out->act = GAME_ACT_POSITION;
        out->ball_allowed = false;
        return;
    }
    /* PLAYING: at the opponents' kick-off, hands off until the ball is played or time is up.
     * Played: the believed ball has moved ball_played_mm from where it was first believed
     * after PLAYING began (a displacement, so a localisation offset common to both does not
     * count as a kick). */
    if (!out->our_kickoff && !g->ball_played) {
        if (ball_valid && !g->anchor_valid) {
            g->anchor_valid = true;
            g->anchor_x_mm = ball_x_mm;
            g->anchor_y_mm = ball_y_mm;
        }
        const int64_t dx = (int64_t)ball_x_mm - g->anchor_x_mm, dy = (int64_t)ball_y_mm - g->anchor_y_mm;
        const int64_t r2 = (int64_t)g->params.ball_played_mm * g->params.ball_played_mm;
        if ((ball_valid && g->anchor_valid && dx * dx + dy * dy > r2) ||
            t_us - g->state_since_us >= g->params.kickoff_wait_us) {
            g->ball_played = true;
        }
    }
    if (!out->our_kickoff && !g->ball_played) {
        out->act = GAME_ACT_POSITION;
        out->ball_allowed = false;
    }
}

/* Kick-off poses, attack frame, facing the opponent goal: the kicker's head behind the ball,
 * the defending team's nearest robot outside the centre circle (300 mm) by a body length. */
void game_kickoff_pose(uint8_t number, bool our_kickoff, fix_pose_t *pose)
{
    static const int32_t ours[FIELD_TEAM_SIZE][2] = {{-1950, 0}, {-800, 700}, {-800, -700}, {-230, 0}};
    static const int32_t theirs[FIELD_TEAM_SIZE][2] = {{-1950, 0}, {-1000, 650}, {-1000, -650}, {-650, 0}};
    const int k = number >= 1 && number <= FIELD_TEAM_SIZE ? number - 1 : 0;
    const int32_t(*t)[2] = our_kickoff ? ours : theirs;
    *pose = (fix_pose_t){t[k][0], t[k][1], 0};
}

/* Where the referee puts a robot that did not reach a legal position (the rules' fixed
 * places): well inside its own half, clear of the box and the circle. */
void game_placement_pose(uint8_t number, bool our_kickoff, fix_pose_t *pose)
{
    static const int32_t place[FIELD_TEAM_SIZE][2] = {{-1950, 0}, {-1100, 800}, {-1100, -800}, {-1100, 0}};
    const int k = number >= 1 && number <= FIELD_TEAM_SIZE ? number - 1 : 0;
    (void)our_kickoff; /* the same places for both teams: legal either way */
    *pose = (fix_pose_t){place[k][0], place[k][1], 0};
}

/* Put back at the half-way line on its own half's side, by the side line, facing across. */
void game_reentry_pose(int32_t side, fix_pose_t *pose)
{
    const int32_t s = side >= 0 ? 1 : -1;
    *pose = (fix_pose_t){-250, s * 1100, s > 0 ? GAME_DEG(-90) : GAME_DEG(90)};
}

bool game_pose_legal(uint8_t number, bool our_kickoff, int32_t x_mm, int32_t y_mm, int32_t margin_mm)
{
    const int32_t l2 = field_2004.length_mm / 2, w2 = field_2004.width_mm / 2;
    if (x_mm > -margin_mm || x_mm < -l2 + margin_mm || y_mm > w2 - margin_mm || y_mm < -w2 + margin_mm) {
        return false;
    }
    const int32_t bx = -l2 + field_2004.goalie_box_depth_mm + margin_mm;
    const int32_t by = field_2004.goalie_box_half_width_mm + margin_mm;
    if (number != 1 && x_mm < bx && y_mm < by && y_mm > -by) {
        return false;
    }
    if (!our_kickoff) {
        const int64_t r = field_2004.center_circle_radius_mm + margin_mm;
        if ((int64_t)x_mm * x_mm + (int64_t)y_mm * y_mm < r * r) {
            return false;
        }
    }
    return true;
}
