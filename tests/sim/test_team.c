/* test_team.c - team play in whole games (issue 20), the real firmware loop (cameras on, the
 * default 4-against-4 line-up), checked against the simulator's truth and the firmware's own
 * parameters (team_default_params, position_default_params).
 *
 * 1. team_attacker_handover_*: once red's roles have settled (after 8 s of play one attacker,
 *    the same for 1 s, its time to the ball better than every other field player's by more
 *    than the hysteresis), the attacker leaves, and another red field player must report
 *    ATTACKER within 2 s (team.h: a teammate silent for 2 s is gone); seeds 1-3:
 *      _stopped  its walk is zeroed by the firmware's scripted override and its radio is
 *                silenced (sim_robot_t.radio_silent): a robot that broke down;
 *      _silent   it plays on, unheard: the others must not wait for it either.
 *    For information only: stopped but still talking (its packets still claim the ball).
 * 2. One 120 s game, red positions by constraints and blue by potential fields (both play
 *    roles), sampled at every camera frame:
 *      team_no_field_player_in_own_box        no field player gets its body centre more
 *                                             than BOX_TOL_MM into its own goalie box (truth)
 *                                             while its localisation is within the box
 *                                             margin of the truth (the firmware keeps out by
 *                                             its belief: a robot lost by a metre can walk
 *                                             in, issue 17; once its belief is right again it
 *                                             needs time to walk out, so a frame counts once
 *                                             the belief has been within the margin for
 *                                             KNOWN_S); of those, a defender going for the
 *                                             ball is also counted apart (printed);
 *      team_positions_keep_constraints        every supporter's and defender's target (bhv_out,
 *                                             attack frame) lies on the field within
 *                                             field_margin_mm and outside its own box by
 *                                             box_margin_mm, exactly (the firmware applies
 *                                             these last, so nothing may undo them);
 *      team_positions_keep_constraints_truth  a robot holding its position keeps clear of its
 *                                             teammates and of the ball's line to the goal,
 *                                             where they truly are (tolerances below).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "simtest.h"

/* The box: how far the body centre may be inside. The rule is about a robot standing in its
 * box, not a paw over the line: the hips are 65 mm ahead of and behind the centre (DESIGN.md,
 * ERS-7), so a robot facing the line with its centre up to 65 mm in has only its front legs
 * over it; deeper, all four feet are in. */
#define BOX_TOL_MM 65.0
/* How long the belief must have been right before a box frame counts against the rule: the
 * guard walks a robot out at 250 mm/s at least (position_guard_box), so in 1 s it brings one
 * from 315 mm deep to BOX_TOL_MM. A robot lost by a metre that walked deep in and then has its
 * belief corrected by a reset is on its way out, not breaking the rule. */
#define KNOWN_S 1.0

static uint8_t table[1 << 17];
static size_t table_len;

static int team_sign(const sim_t *s, int team)
{
    return team == ROBOT_TEAM_RED ? s->p.red_attacks_x : -s->p.red_attacks_x;
}

static bool field_player(const sim_t *s, int i, int team)
{
    return s->robots[i].team == team && s->robots[i].number != 1;
}

static int setup(sim_t *s, uint64_t seed, bool blue_potential)
{
    sim_params_t p;
    char err[256];
    simtest_game_params(&p, seed, table, table_len);
    p.potential[ROBOT_TEAM_BLUE] = blue_potential;
    if (sim_init(s, &p, err, sizeof err) != 0) {
        printf("# sim_init: %s\n", err);
        return -1;
    }
    return 0;
}

/* One camera frame later (the roles change only there). */
static void step_frame(sim_t *s)
{
    const uint32_t f = s->cam_frames;
    while (s->cam_frames == f) {
        sim_step(s);
    }
}

/* In play by then (the kick-off rush is over), and the attacker has held the role for 1 s. */
#define SETTLE_US 8000000
#define HANDOVER_SEEDS 3

/* The attacker is nowhere near a hand-over: its own time to the ball beats every other red
 * field player's own by more than the hysteresis (team_default_params), so whoever attacks
 * after it leaves does so because it left. */
static bool clear_winner(const sim_t *s, int att)
{
    team_params_t tp;
    team_default_params(&tp);
    for (int i = 0; i < s->p.robot_count; i++) {
        if (i != att && field_player(s, i, ROBOT_TEAM_RED) &&
            s->robots[att].fw.bhv_out.ttb_ms + tp.hysteresis_ms >= s->robots[i].fw.bhv_out.ttb_ms) {
            return false;
        }
    }
    return true;
}

typedef enum { LEAVE_STOP_SILENT, LEAVE_SILENT, LEAVE_STOP_TALKING } leave_t;

typedef struct {
    int leaver; /* robot index, -1: the roles never settled */
    double t_leave_s;
    double taken_after_s; /* another red field player said ATTACKER this long after; -1: never */
    double one_attacker;  /* of the frames 2.2-4 s after (the leaver gone to all), those with
                             exactly one of the others attacking */
} handover_t;

static handover_t handover(sim_t *s, leave_t how, uint64_t seed)
{
    handover_t h = {-1, 0, -1, 0};
    int frames = 0, one = 0;
    if (setup(s, seed, false) != 0) {
        return h;
    }
    int att = -1;
    int64_t since_us = 0;
    while (s->t_us < 30000000) {
        step_frame(s);
        int n = 0, who = -1;
        for (int i = 0; i < s->p.robot_count; i++) {
            if (field_player(s, i, ROBOT_TEAM_RED) && s->robots[i].fw.bhv_out.role == BHV_ROLE_ATTACKER) {
                n++;
                who = i;
            }
        }
        if (n != 1 || who != att) {
            att = n == 1 ? who : -1;
            since_us = s->t_us;
        } else if (s->t_us >= SETTLE_US && s->t_us - since_us >= 1000000 && clear_winner(s, att)) {
            break;
        }
    }
    if (att < 0 || s->t_us >= 30000000) {
        sim_free(s);
        return h;
    }
    h.leaver = att;
    h.t_leave_s = (double)s->t_us * 1e-6;
    if (how != LEAVE_SILENT) {
        robot_override_t ov;
        memset(&ov, 0, sizeof ov);
        ov.walk_valid = true; /* zero walk: it stands where it is, for good */
        robot_set_override(&s->robots[att].fw, &ov);
    }
    s->robots[att].radio_silent = how != LEAVE_STOP_TALKING;
    const int64_t t0 = s->t_us;
    while (s->t_us < t0 + 4000000) {
        step_frame(s);
        int n = 0;
        for (int i = 0; i < s->p.robot_count; i++) {
            n += i != att && field_player(s, i, ROBOT_TEAM_RED) && s->robots[i].fw.bhv_out.role == BHV_ROLE_ATTACKER;
        }
        if (n > 0 && h.taken_after_s < 0) {
            h.taken_after_s = (double)(s->t_us - t0) * 1e-6;
        }
        if (s->t_us - t0 >= 2200000) {
            frames++;
            one += n == 1;
        }
    }
    h.one_attacker = frames > 0 ? (double)one / frames : 0;
    sim_free(s);
    return h;
}

typedef struct {
    uint32_t frames;
    uint32_t box_frames[2]; /* field-player frames with the centre > BOX_TOL_MM in: attacking, positioned */
    double box_depth_mm[2];
    /* ... of those, attacking or positioning, with the belief within box_margin_mm of the truth for KNOWN_S */
    uint32_t box_frames_known;
    uint32_t box_frames_engaging;            /* ... a defender going for the ball, belief within the margin */
    double box_worst_err_mm;                 /* the largest belief error among the box frames */
    int64_t right_since_us[PHYS_MAX_ROBOTS]; /* belief within the margin since (-1: it is not) */
    uint32_t targets, target_off_field, target_in_box;
    uint32_t held;              /* frames of a positioned robot within arrive_mm + 100 mm of its target */
    uint32_t held_near_mate;    /* ... within mate_min_mm / 2 of a teammate (truth) */
    uint32_t held_on_kick_line; /* ... within kick_line_mm / 2 of the true ball's line to the goal */
} game_result_t;

static double box_depth_mm(const field_t *f, int x_sign, double x_mm, double y_mm)
{
    const double into = x_sign < 0 ? x_mm + f->length_mm / 2.0 : f->length_mm / 2.0 - x_mm;
    return into < 0 ? 0 : fmin(f->goalie_box_depth_mm - into, f->goalie_box_half_width_mm - fabs(y_mm));
}

static double seg_dist(double px, double py, double ax, double ay, double bx, double by)
{
    const double ex = bx - ax, ey = by - ay;
    double t = ((px - ax) * ex + (py - ay) * ey) / (ex * ex + ey * ey);
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    return hypot(px - ax - t * ex, py - ay - t * ey);
}

static void game_frame(const sim_t *s, const position_params_t *pp, game_result_t *g)
{
    const field_t *f = s->p.field;
    const double half_l = f->length_mm / 2.0;
    phys_pose_t ball;
    sim_ball(s, &ball);
    g->frames++;
    for (int i = 0; i < s->p.robot_count; i++) {
        const sim_robot_t *r = &s->robots[i];
        if (r->number == 1) {
            continue;
        }
        const int sign = team_sign(s, r->team);
        const bhv_out_t *o = &r->fw.bhv_out;
        const bool positioned = o->role == BHV_ROLE_SUPPORTER || o->role == BHV_ROLE_DEFENDER;
        phys_pose_t me;
        sim_robot_pose(s, i, &me);
        const double depth = box_depth_mm(f, -sign, me.x_mm, me.y_mm);
        const double err = hypot(r->fw.pose.pose.x_mm - me.x_mm, r->fw.pose.pose.y_mm - me.y_mm);
        if (err > pp->box_margin_mm) {
            g->right_since_us[i] = -1;
        } else if (g->right_since_us[i] < 0) {
            g->right_since_us[i] = s->t_us;
        }
        const bool known = g->right_since_us[i] >= 0 && (double)(s->t_us - g->right_since_us[i]) >= KNOWN_S * 1e6;
        if (depth > BOX_TOL_MM) {
            g->box_frames[positioned]++;
            g->box_depth_mm[positioned] = fmax(g->box_depth_mm[positioned], depth);
            /* The rule the firmware keeps by its belief (position_guard_box, every field player
             * of a roles team whatever its skill): out of the box. A defender going for the
             * ball is counted apart as well, to show where the frames come from. */
            const bool engaging = o->role == BHV_ROLE_DEFENDER && o->mode != BHV_POSITION;
            g->box_frames_known += known;
            g->box_frames_engaging += engaging && known;
            g->box_worst_err_mm = fmax(g->box_worst_err_mm, err);
        }
        if (!positioned || !o->target_valid) {
            continue;
        }
        g->targets++;
        const int32_t tx = o->target_x_mm, ty = o->target_y_mm; /* attack frame */
        if (abs(tx) > f->length_mm / 2 - pp->field_margin_mm || abs(ty) > f->width_mm / 2 - pp->field_margin_mm) {
            g->target_off_field++;
        }
        if (tx < -f->length_mm / 2 + f->goalie_box_depth_mm + pp->box_margin_mm &&
            abs(ty) < f->goalie_box_half_width_mm + pp->box_margin_mm) {
            g->target_in_box++;
        }
        /* Held: standing at its target (truth within arrive + 100 mm), the constraints against
         * the truth: the other robots where they really are, the ball where it really is. */
        const double ax = sign * me.x_mm, ay = sign * me.y_mm;
        if (hypot(ax - tx, ay - ty) > pp->arrive_mm + 100) {
            continue;
        }
        g->held++;
        bool near = false;
        for (int k = 0; k < s->p.robot_count; k++) {
            phys_pose_t m;
            sim_robot_pose(s, k, &m);
            near |= k != i && s->robots[k].team == r->team &&
                    hypot(m.x_mm - me.x_mm, m.y_mm - me.y_mm) < pp->mate_min_mm / 2.0;
        }
        g->held_near_mate += near;
        g->held_on_kick_line += seg_dist(ax, ay, sign * ball.x_mm, sign * ball.y_mm, half_l, 0) <
                                pp->kick_line_mm / 2.0;
    }
}

static game_result_t game(sim_t *s, double seconds)
{
    game_result_t g;
    memset(&g, 0, sizeof g);
    for (int i = 0; i < PHYS_MAX_ROBOTS; i++) {
        g.right_since_us[i] = -1;
    }
    position_params_t pp;
    position_default_params(&pp);
    if (setup(s, 1, true) != 0) {
        return g;
    }
    const int64_t end_us = (int64_t)(seconds * 1e6);
    while (s->t_us < end_us) {
        step_frame(s);
        game_frame(s, &pp, &g);
    }
    printf("# game %.0f s (red constraint %d : %d blue potential), %u frames\n", seconds, s->score[0], s->score[1],
           g.frames);
    sim_free(s);
    return g;
}

int main(void)
{
    static sim_t s;
    table_len = sim_read_file("data/tables/default.cmvt", table, sizeof table);
    if (table_len == 0) {
        SIM_CHECK("team_colour_table", false, "data/tables/default.cmvt not found (run from the repo root)");
        return 1;
    }
    static const char *const how_name[] = {"stopped + silent", "silent only", "stopped, still talking"};
    for (int how = LEAVE_STOP_SILENT; how <= LEAVE_STOP_TALKING; how++) {
        double worst_s = 0;
        int settled = 0, taken = 0;
        for (uint64_t seed = 1; seed <= HANDOVER_SEEDS; seed++) {
            const handover_t h = handover(&s, (leave_t)how, seed);
            printf("# %s, seed %llu: red robot index %d leaves at %.2f s; another attacks after %.2f s; exactly one "
                   "of the others attacks in %.0f %% of the frames 2.2-4 s after\n",
                   how_name[how], (unsigned long long)seed, h.leaver, h.t_leave_s, h.taken_after_s,
                   100 * h.one_attacker);
            settled += h.leaver >= 0;
            taken += h.leaver >= 0 && h.taken_after_s >= 0;
            worst_s = fmax(worst_s, h.taken_after_s);
        }
        if (how == LEAVE_STOP_TALKING) {
            continue; /* information: a stuck robot that still claims the ball is not "gone" */
        }
        char name[64];
        snprintf(name, sizeof name, "team_attacker_handover_%s", how == LEAVE_STOP_SILENT ? "stopped" : "silent");
        SIM_CHECK(name, settled == HANDOVER_SEEDS && taken == HANDOVER_SEEDS && worst_s <= 2.0,
                  "%s: roles settled in %d of %d games, taken over in %d, the slowest after %.2f s (limit 2 s)",
                  how_name[how], settled, HANDOVER_SEEDS, taken, worst_s);
    }

    const game_result_t g = game(&s, 120);
    printf("# own box (centre > %.0f mm in): attacking %u frames (deepest %.0f mm), positioned %u (deepest %.0f mm); "
           "%u of them with the belief within the box margin for %.1f s, %u of those a defender going for "
           "the ball (largest belief error %.0f mm)\n",
           BOX_TOL_MM, g.box_frames[0], g.box_depth_mm[0], g.box_frames[1], g.box_depth_mm[1], g.box_frames_known,
           KNOWN_S, g.box_frames_engaging, g.box_worst_err_mm);
    printf("# targets %u: off the field %u, in the own box %u; held %u frames: near a teammate %u, on the kick "
           "line %u\n",
           g.targets, g.target_off_field, g.target_in_box, g.held, g.held_near_mate, g.held_on_kick_line);
    SIM_CHECK(
        "team_no_field_player_in_own_box", g.frames > 3000 && g.box_frames_known == 0,
        "%u frames of a field player with the centre more than %.0f mm inside its own "
        "goalie box while its belief had been within the box margin for %.1f s (%u attacking, %u positioned in all)",
        g.box_frames_known, BOX_TOL_MM, KNOWN_S, g.box_frames[0], g.box_frames[1]);
    SIM_CHECK("team_positions_keep_constraints", g.targets > 1000 && g.target_off_field + g.target_in_box == 0,
              "%u targets: %u off the field, %u in the own box", g.targets, g.target_off_field, g.target_in_box);
    /* Against the truth the constraints hold only as well as the beliefs they were computed
     * from (localisation errs by a few hundred mm, a teammate's pose is up to 125 ms old plus
     * its own error), so the check is on half the distances and on most held frames; measured
     * at the time of writing: 6 % near a teammate, 3 % on the kick line. */
    SIM_CHECK("team_positions_keep_constraints_truth",
              g.held > 500 && g.held_near_mate <= g.held * 15 / 100 && g.held_on_kick_line <= g.held * 15 / 100,
              "of %u frames holding a position, %u within mate_min/2 of a teammate and %u within kick_line/2 of "
              "the ball's line to the goal (limit 15 %% each)",
              g.held, g.held_near_mate, g.held_on_kick_line);
    return simtest_failed ? 1 : 0;
}
