/* referee.c - the referee and its game controller; see referee.h. Geometry in doubles on the
 * simulator's truth; the legality of a position is decided here, independently of the
 * firmware's own reckoning (game_pose_legal). */
#include "referee.h"

#include <math.h>
#include <string.h>

#include "game/game.h"
#include "game/gc.h"
#include "sim.h"
#include "telem.h"

#define REF_PI 3.14159265358979323846
#define REF_DT_US 10000     /* the referee looks every 10 ms */
#define REF_TOUCH_MM 20.0   /* a gap this small touches */
#define REF_STILL_MM_S 30.0 /* READY: slower than this stands still */
#define REF_STUCK_MOVE_MM 50.0
#define REF_FREE_WALL_MM 300.0
#define REF_FREE_ROBOT_MM 400.0
#define REF_KICKOFF_WAIT_US 10000000

const char *ref_state_name(hal_game_state_t st)
{
    static const char *const n[] = {"initial", "ready", "set", "playing", "finished"};
    return st < HAL_GAME_STATE_COUNT ? n[st] : "?";
}

const char *ref_penalty_name(hal_penalty_t p)
{
    static const char *const n[] = {"none", "illegal defender", "ball holding", "pushing", "leaving the field"};
    return p < HAL_PENALTY_COUNT ? n[p] : "?";
}

bool ref_robot_off(const sim_t *s, int i) { return s->p.referee.on && s->ref.robots[i].penalty != HAL_PENALTY_NONE; }

int sim_attack_sign(const sim_t *s, int team)
{
    return team == ROBOT_TEAM_RED ? s->p.red_attacks_x : -s->p.red_attacks_x;
}

/* A pose of team t's attack frame in the field frame. */
static void ref_to_field(const sim_t *s, int team, const fix_pose_t *a, double *x, double *y, double *th)
{
    const int sg = sim_attack_sign(s, team);
    *x = sg * (double)a->x_mm;
    *y = sg * (double)a->y_mm;
    *th = sim_wrap_pi(sim_bam_to_rad(a->heading_bam) + (sg < 0 ? REF_PI : 0.0));
}

/* The point in robot i's frame (x forward, y left). */
static void ref_local(const phys_pose_t *rp, double x, double y, double *lx, double *ly)
{
    const double c = cos(rp->heading_rad), sn = sin(rp->heading_rad);
    *lx = c * (x - rp->x_mm) + sn * (y - rp->y_mm);
    *ly = -sn * (x - rp->x_mm) + c * (y - rp->y_mm);
}

/* The distance from a point to robot j's body box (0 inside). */
static double ref_box_dist(const sim_t *s, const phys_pose_t *rp, double x, double y)
{
    double lx, ly;
    ref_local(rp, x, y, &lx, &ly);
    const double ox = fmax(fabs(lx) - s->p.body.half_length_mm, 0), oy = fmax(fabs(ly) - s->p.body.half_width_mm, 0);
    return hypot(ox, oy);
}

static void ref_head(const sim_t *s, const phys_pose_t *rp, double *hx, double *hy)
{
    *hx = rp->x_mm + cos(rp->heading_rad) * s->p.body.head_x_mm;
    *hy = rp->y_mm + sin(rp->heading_rad) * s->p.body.head_x_mm;
}

/* The ball touches robot i's body or head. */
static bool ref_touches_ball(const sim_t *s, const phys_pose_t *rp, const phys_pose_t *bp)
{
    const double br = s->p.field->ball_radius_mm;
    double hx, hy;
    ref_head(s, rp, &hx, &hy);
    return ref_box_dist(s, rp, bp->x_mm, bp->y_mm) < br + REF_TOUCH_MM ||
           hypot(bp->x_mm - hx, bp->y_mm - hy) < s->p.body.head_radius_mm + br + REF_TOUCH_MM;
}

/* (x, y) in team t's own goalie box. */
static bool ref_in_own_box(const sim_t *s, int team, double x, double y)
{
    const field_t *f = s->p.field;
    const double own = -sim_attack_sign(s, team) * (f->length_mm / 2.0);
    return fabs(y) < f->goalie_box_half_width_mm && fabs(x - own) < f->goalie_box_depth_mm &&
           fabs(x) <= f->length_mm / 2.0;
}

static bool ref_on_carpet(const sim_t *s, double x, double y)
{
    return fabs(x) <= s->p.field->length_mm / 2.0 && fabs(y) <= s->p.field->width_mm / 2.0;
}

/* The rules' legal kick-off position for robot i (referee.h). */
static bool ref_legal(const sim_t *s, int i, const phys_pose_t *rp)
{
    const sim_robot_t *r = &s->robots[i];
    const int sg = sim_attack_sign(s, r->team);
    if (!ref_on_carpet(s, rp->x_mm, rp->y_mm) || sg * rp->x_mm > 0) {
        return false;
    }
    if (r->number != 1 && ref_in_own_box(s, r->team, rp->x_mm, rp->y_mm)) {
        return false;
    }
    return r->team == s->ref.kickoff_team || hypot(rp->x_mm, rp->y_mm) >= s->p.field->center_circle_radius_mm;
}

/* ---------------------------------------------------------------- the game controller */

static void ref_packet(sim_t *s)
{
    ref_t *rf = &s->ref;
    gc_data_t d;
    memset(&d, 0, sizeof d);
    d.state = (uint8_t)rf->state;
    d.first_half = rf->half == 1;
    d.kickoff_team = (uint8_t)rf->kickoff_team;
    const double left = s->p.referee.half_s - rf->clock_s;
    d.secs_remaining = (uint16_t)fmin(GC_MAX_SECS_REMAINING, fmax(0.0, ceil(left)));
    d.packet_number = ++rf->packet_number;
    for (int t = 0; t < 2; t++) {
        d.teams[t].goal = sim_attack_sign(s, t) > 0 ? 0 : 1; /* attacks +x: defends cyan (0) */
        d.teams[t].score = (uint8_t)(s->score[t] > GC_MAX_SCORE ? GC_MAX_SCORE : s->score[t]);
    }
    for (int i = 0; i < s->p.robot_count; i++) {
        const ref_robot_t *q = &rf->robots[i];
        gc_player_t *pl = &d.teams[s->robots[i].team].players[s->robots[i].number - 1];
        pl->penalty = (uint8_t)q->penalty;
        const double secs = ceil((double)(q->until_us - s->t_us) * 1e-6);
        pl->secs_left = q->penalty == HAL_PENALTY_NONE ? 0 : (uint8_t)fmin(GC_MAX_PENALTY_SECS, fmax(0.0, secs));
    }
    hal_gc_packet_t pk;
    size_t n = 0;
    if (gc_encode(&d, pk.data, sizeof pk.data, &n) != GC_OK) {
        return; /* cannot happen: every value above is clamped into range */
    }
    pk.len = (uint16_t)n;
    rf->packets_sent++;
    for (int i = 0; i < s->p.robot_count; i++) {
        sim_robot_t *r = &s->robots[i];
        if (r->stopped || r->scripted || sim_fault_on(s, i, SIM_FAULT_RADIO_OUT)) {
            continue;
        }
        hal_commands_t out;
        if (hal_host_deliver_game(&r->hal, &r->fw, s->t_us, &pk, &out) != ROBOT_OK) {
            r->stats.game_refused++;
        }
        sim_apply(s, i, &out);
    }
    if (s->telem != NULL) {
        telem_game(s->telem, s);
    }
    rf->next_packet_us = s->t_us + (int64_t)llround(s->p.referee.packet_every_s * 1e6);
    rf->dirty = false;
}

static void ref_enter(sim_t *s, hal_game_state_t st)
{
    s->ref.state = st;
    s->ref.state_since_us = s->t_us;
    s->ref.legal_still_s = 0;
    s->ref.dirty = true;
}

/* ---------------------------------------------------------------- placing */

static void ref_ball_to_spot(sim_t *s)
{
    sim_place_ball(s, 0, 0, 0, 0);
    s->ref.anchor_x = s->ref.anchor_y = 0;
    s->ref.anchor_us = s->t_us;
    s->trail_n = 0;
}

/* Penalised robot i off the field: parked beyond the +y wall, each on its own spot. */
static void ref_take_off(sim_t *s, int i, hal_penalty_t kind)
{
    ref_t *rf = &s->ref;
    ref_robot_t *q = &rf->robots[i];
    q->penalty = kind;
    q->until_us = s->t_us + (int64_t)llround(s->p.referee.penalty_s * 1e6);
    q->box_s = q->hold_s = q->push_s = 0;
    q->count[kind]++;
    if (rf->pen_count < REF_MAX_PENALTIES) {
        phys_pose_t at;
        sim_robot_pose(s, i, &at);
        rf->pens[rf->pen_count++] = (ref_penalty_t){s->t_us, i, kind, rf->half, rf->clock_s, at.x_mm, at.y_mm};
    }
    sim_place_robot(s, i, -1750.0 + 500.0 * i, s->p.field->width_mm / 2.0 + 800.0, 0);
    s->robots[i].walk = (hal_walk_cmd_t){0, 0, 0};
    rf->dirty = true;
}

/* Robot i back on the field by the half-way line, own half. */
static void ref_put_back(sim_t *s, int i)
{
    const int team = s->robots[i].team;
    /* Always the side line on the left of its attack direction (the attack frame's +y): a
     * rule the robot knows, so its localisation can be told exactly where it stands. */
    const int side = 1;
    fix_pose_t a;
    game_reentry_pose(side, &a);
    double x, y, th;
    ref_to_field(s, team, &a, &x, &y, &th);
    sim_place_robot(s, i, x, y, th);
    s->ref.robots[i].penalty = HAL_PENALTY_NONE;
    s->ref.dirty = true;
}

/* SET: every robot not in a legal position to its placement pose; the ball on the spot. */
static void ref_place_for_kickoff(sim_t *s)
{
    for (int i = 0; i < s->p.robot_count; i++) {
        phys_pose_t rp;
        sim_robot_pose(s, i, &rp);
        if (ref_robot_off(s, i) || ref_legal(s, i, &rp)) {
            continue;
        }
        const sim_robot_t *r = &s->robots[i];
        fix_pose_t a;
        game_placement_pose(r->number, r->team == s->ref.kickoff_team, &a);
        double x, y, th;
        ref_to_field(s, r->team, &a, &x, &y, &th);
        sim_place_robot(s, i, x, y, th);
        s->ref.robots[i].placed++;
        s->ref.placements++;
    }
    ref_ball_to_spot(s);
}

/* Half time: the teams change ends (every robot carried to the mirrored place), penalties end. */
static void ref_change_ends(sim_t *s)
{
    s->p.red_attacks_x = -s->p.red_attacks_x;
    for (int i = 0; i < s->p.robot_count; i++) {
        s->ref.robots[i].penalty = HAL_PENALTY_NONE;
        const sim_start_t *st = &s->p.start[i];
        sim_place_robot(s, i, -st->x_mm, -st->y_mm, sim_wrap_pi(st->heading_deg * REF_PI / 180.0 + REF_PI));
    }
    ref_ball_to_spot(s);
}

/* ---------------------------------------------------------------- the referee's eyes */

/* The nearest free spot to (x, y) on a 100 mm grid (referee.h); false when there is none. */
static bool ref_free_spot(const sim_t *s, double x, double y, double *fx, double *fy)
{
    const double l2 = s->p.field->length_mm / 2.0 - REF_FREE_WALL_MM,
                 w2 = s->p.field->width_mm / 2.0 - REF_FREE_WALL_MM;
    double best = 1e18;
    const int nx = (int)floor(l2 / 100), ny = (int)floor(w2 / 100);
    for (int ix = -nx; ix <= nx; ix++) {
        const double gx = ix * 100.0;
        for (int iy = -ny; iy <= ny; iy++) {
            const double gy = iy * 100.0;
            const double d = hypot(gx - x, gy - y);
            if (d >= best || ref_in_own_box(s, 0, gx, gy) || ref_in_own_box(s, 1, gx, gy)) {
                continue;
            }
            bool free = true;
            for (int i = 0; i < s->p.robot_count && free; i++) {
                phys_pose_t rp;
                sim_robot_pose(s, i, &rp);
                free = ref_robot_off(s, i) || hypot(rp.x_mm - gx, rp.y_mm - gy) >= REF_FREE_ROBOT_MM;
            }
            if (free) {
                best = d;
                *fx = gx;
                *fy = gy;
            }
        }
    }
    return best < 1e18;
}

/* Robot i's penalties, one look (dt_s since the last). */
static void ref_watch_robot(sim_t *s, int i, const phys_pose_t *rp, const phys_pose_t *bp, double dt_s)
{
    const ref_params_t *p = &s->p.referee;
    sim_robot_t *r = &s->robots[i];
    ref_robot_t *q = &s->ref.robots[i];
    /* Off the field: more than half the body (by its centre) past a goal line, into a goal
     * (the walls keep it in elsewhere); a goalie backing onto its line is not. */
    const double l2 = s->p.field->length_mm / 2.0 + s->p.body.half_length_mm;
    if (fabs(rp->x_mm) > l2 || fabs(rp->y_mm) > s->p.field->width_mm / 2.0) {
        ref_take_off(s, i, HAL_PENALTY_LEAVING_FIELD);
        return;
    }
    q->box_s = r->number != 1 && ref_in_own_box(s, r->team, rp->x_mm, rp->y_mm) ? q->box_s + dt_s : 0;
    if (q->box_s >= p->defender_s) {
        ref_take_off(s, i, HAL_PENALTY_ILLEGAL_DEFENDER);
        return;
    }
    double hx, hy;
    ref_head(s, rp, &hx, &hy);
    const double br = s->p.field->ball_radius_mm;
    double lx, ly;
    ref_local(rp, bp->x_mm, bp->y_mm, &lx, &ly);
    /* The ball at the head, or against the chest between the front legs. */
    const bool holding = hypot(bp->x_mm - hx, bp->y_mm - hy) < s->p.body.head_radius_mm + br + REF_TOUCH_MM ||
                         (lx > 0 && lx < s->p.body.half_length_mm + br + REF_TOUCH_MM &&
                          fabs(ly) < s->p.body.half_width_mm);
    q->hold_s = holding ? q->hold_s + dt_s : 0;
    if (q->hold_s >= p->holding_s) {
        ref_take_off(s, i, HAL_PENALTY_BALL_HOLDING);
        return;
    }
    bool pushing = false;
    for (int j = 0; j < s->p.robot_count && !pushing; j++) {
        if (j == i || ref_robot_off(s, j)) {
            continue;
        }
        phys_pose_t op;
        sim_robot_pose(s, j, &op);
        pushing = r->walk.vx_mm_s > 0 && ref_box_dist(s, &op, hx, hy) < s->p.body.head_radius_mm + REF_TOUCH_MM;
    }
    q->push_s = pushing ? q->push_s + dt_s : 0;
    if (q->push_s >= p->pushing_s) {
        ref_take_off(s, i, HAL_PENALTY_PUSHING);
    }
}

/* PLAYING: touches (and the kick-off's), penalties, the stuck ball. */
static void ref_watch_play(sim_t *s, double dt_s)
{
    ref_t *rf = &s->ref;
    phys_pose_t bp;
    sim_ball(s, &bp);
    bool touched = false;
    /* A kick that touched the ball touches it, from wherever in the kick's zone. */
    if (s->kick_events != rf->kicks_seen) {
        rf->kicks_seen = s->kick_events;
        const int k = s->last_kick.robot;
        rf->robots[k].touches++;
        touched = true;
        if (rf->first_touch_team < 0) {
            rf->first_touch_team = s->robots[k].team;
            rf->first_touch_us = s->t_us;
        }
    }
    for (int i = 0; i < s->p.robot_count; i++) {
        if (ref_robot_off(s, i)) {
            continue;
        }
        phys_pose_t rp;
        sim_robot_pose(s, i, &rp);
        ref_robot_t *q = &rf->robots[i];
        const bool t = ref_touches_ball(s, &rp, &bp);
        q->touches += t && !q->touching;
        q->touching = t;
        touched = touched || t;
        if (t && rf->first_touch_team < 0) {
            rf->first_touch_team = s->robots[i].team;
            rf->first_touch_us = s->t_us;
            if (s->robots[i].team != rf->kickoff_team && s->t_us - rf->state_since_us < REF_KICKOFF_WAIT_US) {
                rf->kickoff_violations++;
            }
        }
        if (s->p.referee.penalties && !s->robots[i].stopped) {
            ref_watch_robot(s, i, &rp, &bp, dt_s);
        }
    }
    if (touched || hypot(bp.x_mm - rf->anchor_x, bp.y_mm - rf->anchor_y) > REF_STUCK_MOVE_MM) {
        rf->anchor_x = bp.x_mm;
        rf->anchor_y = bp.y_mm;
        rf->anchor_us = s->t_us;
    } else if ((double)(s->t_us - rf->anchor_us) * 1e-6 >= s->p.referee.stuck_s) {
        double fx = bp.x_mm, fy = bp.y_mm;
        if (ref_free_spot(s, bp.x_mm, bp.y_mm, &fx, &fy)) {
            sim_place_ball(s, fx, fy, 0, 0);
            rf->stuck_moves++;
        }
        rf->anchor_x = fx;
        rf->anchor_y = fy;
        rf->anchor_us = s->t_us;
    }
}

/* READY: every robot on the field legal and standing still. */
static bool ref_all_ready(const sim_t *s)
{
    for (int i = 0; i < s->p.robot_count; i++) {
        if (ref_robot_off(s, i)) {
            continue;
        }
        phys_pose_t rp;
        sim_robot_pose(s, i, &rp);
        if (!ref_legal(s, i, &rp) || hypot(rp.vx_mm_s, rp.vy_mm_s) > REF_STILL_MM_S) {
            return false;
        }
    }
    return true;
}

/* ---------------------------------------------------------------- the game */

void ref_init(sim_t *s)
{
    ref_t *rf = &s->ref;
    memset(rf, 0, sizeof *rf);
    fix_rng_t coin;
    fix_rng_seed_stream(&coin, s->p.seed, 0x636f696eu); /* "coin" */
    rf->first_kickoff_team = (int)(fix_rng_u32(&coin) & 1u);
    rf->kickoff_team = rf->first_kickoff_team;
    rf->half = 1;
    rf->first_touch_team = -1;
    rf->last_look_us = s->t_us;
    rf->next_look_us = s->t_us + REF_DT_US;
    ref_ball_to_spot(s);
    ref_enter(s, HAL_GAME_INITIAL);
    ref_packet(s);
}

void ref_goal(sim_t *s, int scorer)
{
    ref_t *rf = &s->ref;
    if (rf->state != HAL_GAME_PLAYING) {
        ref_ball_to_spot(s); /* not in play: no goal, the ball back */
        return;
    }
    s->score[scorer]++;
    if (rf->goal_count < REF_MAX_GOALS) {
        rf->goals[rf->goal_count++] = (ref_goal_t){s->t_us, scorer, rf->half, rf->clock_s};
    }
    if (s->telem != NULL) {
        telem_score(s->telem, s->t_us, s->score[0], s->score[1]);
    }
    rf->kickoff_team = 1 - scorer; /* the team that conceded */
    ref_ball_to_spot(s);
    ref_enter(s, HAL_GAME_READY);
}

void ref_step(sim_t *s)
{
    ref_t *rf = &s->ref;
    const ref_params_t *p = &s->p.referee;
    if (s->t_us < rf->next_look_us || rf->over) {
        return;
    }
    const double dt = (double)(s->t_us - rf->last_look_us) * 1e-6;
    rf->last_look_us = s->t_us;
    rf->next_look_us = s->t_us + REF_DT_US;
    const double in_state = (double)(s->t_us - rf->state_since_us) * 1e-6;
    for (int i = 0; i < s->p.robot_count; i++) {
        ref_robot_t *q = &rf->robots[i];
        if (q->penalty != HAL_PENALTY_NONE) {
            q->off_s += dt;
            if (s->t_us >= q->until_us) {
                ref_put_back(s, i);
            }
        }
    }
    switch (rf->state) {
    case HAL_GAME_INITIAL:
        if (in_state >= p->initial_s) {
            ref_enter(s, HAL_GAME_READY);
        }
        break;
    case HAL_GAME_READY:
        rf->legal_still_s = ref_all_ready(s) ? rf->legal_still_s + dt : 0;
        if (in_state >= p->ready_s || (in_state >= 3.0 && rf->legal_still_s >= 1.0)) {
            ref_place_for_kickoff(s);
            ref_enter(s, HAL_GAME_SET);
        }
        break;
    case HAL_GAME_SET:
        if (in_state >= p->set_s) {
            ref_enter(s, HAL_GAME_PLAYING);
            rf->first_touch_team = -1;
            rf->kicks_seen = s->kick_events;
            rf->kickoff_count++;
            rf->anchor_us = s->t_us;
        }
        break;
    case HAL_GAME_PLAYING:
        rf->clock_s += dt;
        ref_watch_play(s, dt);
        if (rf->clock_s >= p->half_s - 1e-9) {
            ref_enter(s, HAL_GAME_FINISHED);
            rf->over = rf->half == 2;
        }
        break;
    case HAL_GAME_FINISHED:
        if (rf->half == 1 && in_state >= p->break_s) {
            rf->half = 2;
            rf->clock_s = 0;
            rf->kickoff_team = 1 - rf->first_kickoff_team;
            ref_change_ends(s);
            ref_enter(s, HAL_GAME_INITIAL);
        }
        break;
    default:
        break;
    }
    if (rf->dirty || s->t_us >= rf->next_packet_us) {
        ref_packet(s);
    }
}
