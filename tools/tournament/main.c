/*
 * tournament - one full game of team play (issue 20) with each team's play and positioning
 * chosen on the command line, measured against the simulator's truth.
 *
 *   tournament [--scenario FILE] [--table FILE] [--seed N] [--duration S] [--radio-loss P]
 *              [--red roles|all_chase] [--blue roles|all_chase]
 *              [--red-pos constraint|potential] [--blue-pos constraint|potential]
 *              --csv GAME.csv [--positions POS.csv] [--every S]
 *              [--snapshot SHEET.csv] [--snapshot-s T] [--kicks KICKS.csv]
 *
 * Plays the scenario as cmpack-sim does (same parameters, seed and firmware; no telemetry),
 * with the overrides applied, and writes
 *   GAME.csv       one row: the configuration, each team's goals, own goals, kicks, and what
 *                  the issue measures, sampled at every camera frame (30 Hz, where the roles can
 *                  change): the ball's time in each team's own half, how often two or more of a
 *                  team are within 500 mm of the ball, the mean distance between its field
 *                  players, how often two or more of them attack at once (or none does), role
 *                  changes and attacker hand-overs, and field players' frames with the body
 *                  centre inside their own goalie box (with the deepest intrusion); with the
 *                  referee on (a match scenario, ended by its second half) only PLAYING frames
 *                  are sampled, and each team's penalties (all, and by kind: illegal defender,
 *                  ball holding, pushing, leaving the field) and seconds penalised are added;
 *   POS.csv        every --every seconds (default 0.5) each robot's true position (field and
 *                  its team's attack frame) with its role, mode and target: the heat maps;
 *   SHEET.csv      one moment for the field sheet: the first camera frame at or after
 *                  --snapshot-s (default 60) where every team that plays roles has exactly one
 *                  attacker, one supporter and one defender (a typical moment, not a hand-over),
 *                  else the last frame; each robot's truth, belief, role, mode and target;
 *   KICKS.csv      every kick the simulator made (its time, team and player, the kick, where
 *                  the ball lay, the direction and distance drawn, where the ball would stop on
 *                  an open field; the kicker's role), every goal (the scoring team, the player
 *                  who touched the ball last, own goals marked, that player's role, whether the
 *                  last touch was a kick or a contact, and the scoring team's last kick: its
 *                  time, place, kicker and the kicker's role) and every penalty (the robot, its
 *                  kind, where the robot stood, its role); places and directions in the attack
 *                  frame of the kicking (scoring, penalised) team.
 * Every file is written whole or not at all (common/afile).
 *
 * Who touched the ball last (for own goals): the robot whose body began a contact with the
 * ball (Box2D's begin events), or the robot whose kick the simulator made, whichever came last.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scenario.h"
#include "sim.h"
#include "tool_out.h"

#define CROWD_MM 500.0 /* "two teammates within 50 cm of the ball" */
#define WALL_MM 150.0  /* the ball "at a wall": its centre this close to one (its radius 42 mm) */
#define NO_ROBOT (-1)

static const char usage[] =
    "usage: tournament [--scenario FILE] [--table FILE] [--seed N] [--duration S] [--radio-loss P]\n"
    "                  [--red roles|all_chase] [--blue roles|all_chase]\n"
    "                  [--red-pos constraint|potential] [--blue-pos constraint|potential]\n"
    "                  --csv GAME.csv [--positions POS.csv] [--every S]\n"
    "                  [--snapshot SHEET.csv] [--snapshot-s T] [--kicks KICKS.csv]\n"
    "  plays one game (the scenario's, with these overrides) and writes its measured results\n"
    "  (--duration: the seconds of play; with the referee on, its two halves)\n"
    "  (GAME.csv, one row), sampled robot positions with roles (POS.csv, every S s, default 0.5)\n"
    "  and one typical moment for a field sheet (SHEET.csv, at or after T s, default 60)\n"
    "  and every kick and goal (KICKS.csv)\n";

/* What one team did over the game; counts are camera-frame samples unless named otherwise. */
typedef struct {
    int goals, own_goals;
    uint64_t ball_own_half;  /* the ball's centre in this team's own half (attack frame x < 0) */
    double ball_x_sum_mm;    /* the ball's x in this team's attack frame, summed */
    uint64_t ball_wall_att;  /* the ball at a wall (WALL_MM) in the half this team attacks */
    uint64_t crowd;          /* two or more of the team within CROWD_MM of the ball */
    double mate_dist_sum_mm; /* mean pairwise distance of the field players, summed */
    uint64_t mate_dist_n;
    uint64_t multi_attack;   /* two or more field players attacking (ATTACKER, or FIELD) */
    uint64_t no_attack;      /* no field player attacking */
    uint32_t handovers;      /* the set of attacking field players changed */
    unsigned attack_set;     /* bit per robot index: attacking at the last sample */
    uint64_t box;            /* field-player samples with the body centre in its own box */
    uint64_t box_attacking;  /* ... of them while attacking */
    double box_depth_max_mm; /* the deepest a field player's centre got into its own box */
} team_stats_t;

/* A team's last kick, for where its goals come from (attack frame of the moment). */
typedef struct {
    bool valid;
    double t_s, x_mm, y_mm;
    int number;
    bhv_role_t role;
} last_kick_t;

typedef struct {
    team_stats_t t[SIM_TEAMS];
    uint64_t samples;
    int last_touch;       /* robot index or NO_ROBOT */
    bool last_touch_kick; /* ... by a kick (else a body contact) */
    bhv_role_t last_touch_role;
    last_kick_t last_kick[SIM_TEAMS];
    uint32_t pens_seen; /* the referee's penalties written to the kicks file */
} tour_game_t;

static const char *config_name(const sim_params_t *p, int team)
{
    return p->all_chase[team] ? "all_chase" : (p->potential[team] ? "roles-potential" : "roles-constraint");
}


static const char *role_name(bhv_role_t r)
{
    static const char *const names[BHV_ROLE_COUNT] = {"goalie", "field", "attacker", "supporter", "defender"};
    return (unsigned)r < BHV_ROLE_COUNT ? names[r] : "unknown";
}

static bool attacking(bhv_role_t r) { return r == BHV_ROLE_ATTACKER || r == BHV_ROLE_FIELD; }

/* How deep (mm) the point is inside the goalie box at the end x_sign * length/2: the distance to
 * the nearest of its field-side edges; <= 0 outside. */
static double box_depth_mm(const field_t *f, int x_sign, double x_mm, double y_mm)
{
    const double end = x_sign * f->length_mm / 2.0;
    const double into = x_sign < 0 ? x_mm - end : end - x_mm;
    if (into < 0) {
        return 0; /* behind the goal line: in the goal mouth, not the box */
    }
    const double front = f->goalie_box_depth_mm - into, side = f->goalie_box_half_width_mm - fabs(y_mm);
    return fmin(front, side);
}

static void sample(const sim_t *s, tour_game_t *g)
{
    phys_pose_t bp;
    sim_ball(s, &bp);
    g->samples++;
    for (int team = 0; team < SIM_TEAMS; team++) {
        team_stats_t *t = &g->t[team];
        /* The ends change at half time: the attack frame is the one of this moment. */
        const int sign = sim_attack_sign(s, team);
        const double bx = sign * bp.x_mm;
        t->ball_own_half += bx < 0;
        t->ball_x_sum_mm += bx;
        const bool at_wall = s->p.field->length_mm / 2.0 - fabs(bp.x_mm) < WALL_MM ||
                             s->p.field->width_mm / 2.0 - fabs(bp.y_mm) < WALL_MM;
        t->ball_wall_att += at_wall && bx > 0;
        int near = 0, attackers = 0, fp = 0;
        unsigned set = 0;
        double fx[SIM_MAX_ROBOTS], fy[SIM_MAX_ROBOTS];
        for (int i = 0; i < s->p.robot_count; i++) {
            const sim_robot_t *r = &s->robots[i];
            if (r->team != team) {
                continue;
            }
            phys_pose_t pp;
            sim_robot_pose(s, i, &pp);
            near += hypot(pp.x_mm - bp.x_mm, pp.y_mm - bp.y_mm) < CROWD_MM;
            if (r->number == 1) {
                continue; /* the goalie: not a field player */
            }
            fx[fp] = pp.x_mm;
            fy[fp] = pp.y_mm;
            fp++;
            const bool att = attacking(r->fw.bhv_out.role);
            attackers += att;
            set |= att ? 1u << i : 0u;
            const double depth = box_depth_mm(s->p.field, -sign, pp.x_mm, pp.y_mm);
            if (depth > 0) {
                t->box++;
                t->box_attacking += att;
                t->box_depth_max_mm = fmax(t->box_depth_max_mm, depth);
            }
        }
        t->crowd += near >= 2;
        t->multi_attack += attackers >= 2;
        t->no_attack += attackers == 0;
        if (g->samples > 1 && set != t->attack_set) {
            t->handovers++;
        }
        t->attack_set = set;
        if (fp >= 2) {
            double sum = 0;
            int pairs = 0;
            for (int a = 0; a < fp; a++) {
                for (int b = a + 1; b < fp; b++) {
                    sum += hypot(fx[a] - fx[b], fy[a] - fy[b]);
                    pairs++;
                }
            }
            t->mate_dist_sum_mm += sum / pairs;
            t->mate_dist_n++;
        }
    }
}

/* +1 when the team attacks +x in the field frame, else -1. */
static void write_kick(FILE *f, const sim_t *s, const sim_kick_event_t *e)
{
    /* t_s,event,team,number,kick,x_mm,y_mm,dir_deg,dist_mm,stop_x_mm,stop_y_mm,role,touch,
     * kick_t_s,kick_x_mm,kick_y_mm,kick_number,kick_role */
    static const char *const kick_name[HAL_KICK_COUNT] = {"none",      "forward",         "head_right",
                                                          "head_left", "hard_head_right", "hard_head_left"};
    const sim_robot_t *r = &s->robots[e->robot];
    const double sg = sim_attack_sign(s, r->team);
    const double dir = sg > 0 ? e->angle_rad : e->angle_rad + M_PI;
    fprintf(f, "%.3f,kick,%s,%d,%s,%.0f,%.0f,%.1f,%.0f,%.0f,%.0f,%s,,,,,,\n", (double)e->t_us * 1e-6,
            r->team == 0 ? "red" : "blue", r->number,
            (unsigned)e->kick < HAL_KICK_COUNT ? kick_name[e->kick] : "unknown", sg * e->from_x, sg * e->from_y,
            atan2(sin(dir), cos(dir)) * 180.0 / M_PI, e->dist_mm, sg * e->stop_x, sg * e->stop_y,
            role_name(r->fw.bhv_out.role));
}

/* The referee's penalties given since the last look: one row each (where the robot stood when it
 * was penalised, in its team's attack frame, and its role at the moment). */
static void write_penalties(FILE *f, const sim_t *s, tour_game_t *g)
{
    static const char *const pen_name[HAL_PENALTY_COUNT] = {"none", "illegal_defender", "ball_holding", "pushing",
                                                            "leaving_field"};
    for (; g->pens_seen < s->ref.pen_count && g->pens_seen < REF_MAX_PENALTIES; g->pens_seen++) {
        const ref_penalty_t *pe = &s->ref.pens[g->pens_seen];
        const sim_robot_t *r = &s->robots[pe->robot];
        const double sg = sim_attack_sign(s, r->team);
        fprintf(f, "%.3f,penalty,%s,%d,%s,%.0f,%.0f,,,,,%s,,,,,,\n", (double)pe->t_us * 1e-6,
                r->team == 0 ? "red" : "blue", r->number,
                (unsigned)pe->kind < HAL_PENALTY_COUNT ? pen_name[pe->kind] : "unknown", sg * pe->x_mm, sg * pe->y_mm,
                role_name(r->fw.bhv_out.role));
    }
}

/* After each step: the last robot to touch the ball (contacts begun, kicks made). */
static void track_touch(const sim_t *s, tour_game_t *g, uint32_t *ball_contacts, uint32_t *kick_events, FILE *kicks)
{
    for (int i = 0; i < s->p.robot_count; i++) {
        phys_contacts_t ct;
        phys_robot_contacts(s->phys, s->robots[i].body, &ct);
        if (ct.ball_contacts != ball_contacts[i]) {
            ball_contacts[i] = ct.ball_contacts;
            g->last_touch = i;
            g->last_touch_kick = false;
            g->last_touch_role = s->robots[i].fw.bhv_out.role;
        }
    }
    if (s->kick_events != *kick_events) {
        *kick_events = s->kick_events;
        if (kicks != NULL) {
            write_kick(kicks, s, &s->last_kick);
        }
        const sim_kick_event_t *e = &s->last_kick;
        const sim_robot_t *r = &s->robots[e->robot];
        const double sg = sim_attack_sign(s, r->team);
        g->last_kick[r->team] = (last_kick_t){true,      (double)e->t_us * 1e-6, sg * e->from_x, sg * e->from_y,
                                              r->number, r->fw.bhv_out.role};
        g->last_touch = e->robot;
        g->last_touch_kick = true;
        g->last_touch_role = r->fw.bhv_out.role;
    }
}

static void write_positions(FILE *f, const sim_t *s)
{
    phys_pose_t bp;
    sim_ball(s, &bp);
    for (int i = 0; i < s->p.robot_count; i++) {
        const sim_robot_t *r = &s->robots[i];
        const bhv_out_t *o = &r->fw.bhv_out;
        const int sign = sim_attack_sign(s, r->team);
        phys_pose_t pp;
        sim_robot_pose(s, i, &pp);
        fprintf(f, "%.3f,%u,%u,%s,%s,%d,%.0f,%.0f,%.0f,%.0f,%d,%d,%d,%.0f,%.0f\n", (double)s->t_us * 1e-6, r->team,
                r->number, config_name(&s->p, r->team), role_name(o->role), (int)o->mode, pp.x_mm, pp.y_mm,
                sign * pp.x_mm, sign * pp.y_mm, o->target_valid, o->target_valid ? o->target_x_mm : 0,
                o->target_valid ? o->target_y_mm : 0, sign * bp.x_mm, sign * bp.y_mm);
    }
}

/* A typical moment: every roles team has one attacker, one supporter, one defender. */
static bool typical(const sim_t *s)
{
    for (int team = 0; team < SIM_TEAMS; team++) {
        if (s->p.all_chase[team]) {
            continue;
        }
        int n[BHV_ROLE_COUNT] = {0};
        for (int i = 0; i < s->p.robot_count; i++) {
            if (s->robots[i].team == team && (unsigned)s->robots[i].fw.bhv_out.role < BHV_ROLE_COUNT) {
                n[s->robots[i].fw.bhv_out.role]++;
            }
        }
        if (n[BHV_ROLE_ATTACKER] != 1 || n[BHV_ROLE_SUPPORTER] != 1 || n[BHV_ROLE_DEFENDER] != 1) {
            return false;
        }
    }
    return true;
}

/* The field sheet's moment, field frame throughout (targets turned out of the attack frame). */
static void write_snapshot(FILE *f, const sim_t *s)
{
    phys_pose_t bp;
    sim_ball(s, &bp);
    fputs("t_s,team,number,config,role,mode,x_mm,y_mm,heading_rad,belief_x_mm,belief_y_mm,target_valid,"
          "target_x_mm,target_y_mm,ball_x_mm,ball_y_mm,red_goals,blue_goals\n",
          f);
    for (int i = 0; i < s->p.robot_count; i++) {
        const sim_robot_t *r = &s->robots[i];
        const bhv_out_t *o = &r->fw.bhv_out;
        const int sign = r->fw.attack_sign;
        phys_pose_t pp;
        sim_robot_pose(s, i, &pp);
        fprintf(f, "%.3f,%u,%u,%s,%s,%d,%.0f,%.0f,%.4f,%d,%d,%d,%d,%d,%.0f,%.0f,%d,%d\n", (double)s->t_us * 1e-6,
                r->team, r->number, config_name(&s->p, r->team), role_name(o->role), (int)o->mode, pp.x_mm, pp.y_mm,
                sim_wrap_pi(pp.heading_rad), r->fw.pose.pose.x_mm, r->fw.pose.pose.y_mm, o->target_valid,
                o->target_valid ? sign * o->target_x_mm : 0, o->target_valid ? sign * o->target_y_mm : 0, bp.x_mm,
                bp.y_mm, s->score[0], s->score[1]);
    }
}

static void write_game(FILE *f, const sim_t *s, const tour_game_t *g, double radio_loss)
{
    static const char *const team_name[SIM_TEAMS] = {"red", "blue"};
    fputs("seed,duration_s,radio_loss,red_config,blue_config,samples", f);
    for (int team = 0; team < SIM_TEAMS; team++) {
        const char *n = team_name[team];
        fprintf(
            f,
            ",%s_goals,%s_own_goals,%s_kicks,%s_ball_own_half,%s_ball_x_mm,%s_ball_wall_att,%s_crowd,"
            "%s_mate_dist_mm,%s_multi_attack,%s_no_attack,%s_role_changes,%s_handovers,%s_box_frames,%s_box_attacking,"
            "%s_box_depth_max_mm,%s_penalties,%s_penalised_s,%s_pen_defender,%s_pen_holding,%s_pen_pushing,"
            "%s_pen_leaving",
            n, n, n, n, n, n, n, n, n, n, n, n, n, n, n, n, n, n, n, n, n);
    }
    fputc('\n', f);
    const double n = g->samples > 0 ? (double)g->samples : 1.0;
    fprintf(f, "%llu,%.1f,%.3f,%s,%s,%llu", (unsigned long long)s->p.seed, (double)s->t_us * 1e-6, radio_loss,
            config_name(&s->p, 0), config_name(&s->p, 1), (unsigned long long)g->samples);
    for (int team = 0; team < SIM_TEAMS; team++) {
        const team_stats_t *t = &g->t[team];
        uint32_t changes = 0, kicks = 0, penalties = 0, by_kind[HAL_PENALTY_COUNT] = {0};
        double penalised_s = 0;
        for (int i = 0; i < s->p.robot_count; i++) {
            if (s->robots[i].team == team) {
                kicks += s->robots[i].stats.kicks_made;
                for (int k = 0; k < HAL_PENALTY_COUNT; k++) {
                    penalties += k != HAL_PENALTY_NONE ? s->ref.robots[i].count[k] : 0;
                    by_kind[k] += s->ref.robots[i].count[k];
                }
                penalised_s += s->ref.robots[i].off_s;
                changes += s->robots[i].number != 1 ? s->robots[i].fw.bhv.team.changes : 0;
            }
        }
        fprintf(f, ",%d,%d,%u,%.4f,%.0f,%.4f,%.4f,%.0f,%.4f,%.4f,%u,%u,%llu,%llu,%.0f,%u,%.1f", t->goals, t->own_goals,
                kicks, (double)t->ball_own_half / n, t->ball_x_sum_mm / n, (double)t->ball_wall_att / n,
                (double)t->crowd / n, t->mate_dist_n > 0 ? t->mate_dist_sum_mm / (double)t->mate_dist_n : 0.0,
                (double)t->multi_attack / n, (double)t->no_attack / n, changes, t->handovers,
                (unsigned long long)t->box, (unsigned long long)t->box_attacking, t->box_depth_max_mm, penalties,
                penalised_s);
        fprintf(f, ",%u,%u,%u,%u", by_kind[HAL_PENALTY_ILLEGAL_DEFENDER], by_kind[HAL_PENALTY_BALL_HOLDING],
                by_kind[HAL_PENALTY_PUSHING], by_kind[HAL_PENALTY_LEAVING_FIELD]);
    }
    fputc('\n', f);
}

/* roles | all_chase -> all_chase[team]; constraint | potential -> potential[team]. */
static int set_choice(const char *opt, const char *v, const char *a, const char *b, bool *out)
{
    if (strcmp(v, a) == 0) {
        *out = false;
    } else if (strcmp(v, b) == 0) {
        *out = true;
    } else {
        fprintf(stderr, "tournament: %s '%s': expected %s or %s\n", opt, v, a, b);
        return -1;
    }
    return 0;
}

typedef struct {
    const char *scenario, *table, *csv, *positions, *snapshot, *kicks;
    double seed, duration_s, radio_loss, every_s, snapshot_s;
    int play_set[SIM_TEAMS], pos_set[SIM_TEAMS];
    bool all_chase[SIM_TEAMS], potential[SIM_TEAMS];
} opts_t;

static int parse(int argc, char **argv, opts_t *o)
{
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (i + 1 >= argc) {
            fprintf(stderr, "tournament: unknown or incomplete option '%s'\n%s", a, usage);
            return -1;
        }
        const char *v = argv[++i];
        int rc = 0;
        if (strcmp(a, "--scenario") == 0) {
            o->scenario = v;
        } else if (strcmp(a, "--table") == 0) {
            o->table = v;
        } else if (strcmp(a, "--csv") == 0) {
            o->csv = v;
        } else if (strcmp(a, "--positions") == 0) {
            o->positions = v;
        } else if (strcmp(a, "--snapshot") == 0) {
            o->snapshot = v;
        } else if (strcmp(a, "--kicks") == 0) {
            o->kicks = v;
        } else if (strcmp(a, "--seed") == 0) {
            rc = tool_num("tournament", a, v, 0, 4294967295.0, 1, &o->seed);
        } else if (strcmp(a, "--duration") == 0) {
            rc = tool_num("tournament", a, v, 0.1, 3600, 0, &o->duration_s);
        } else if (strcmp(a, "--radio-loss") == 0) {
            rc = tool_num("tournament", a, v, 0, 1, 0, &o->radio_loss);
        } else if (strcmp(a, "--every") == 0) {
            rc = tool_num("tournament", a, v, 0.01, 3600, 0, &o->every_s);
        } else if (strcmp(a, "--snapshot-s") == 0) {
            rc = tool_num("tournament", a, v, 0, 3600, 0, &o->snapshot_s);
        } else if (strcmp(a, "--red") == 0 || strcmp(a, "--blue") == 0) {
            const int team = a[2] == 'r' ? 0 : 1;
            o->play_set[team] = 1;
            rc = set_choice(a, v, "roles", "all_chase", &o->all_chase[team]);
        } else if (strcmp(a, "--red-pos") == 0 || strcmp(a, "--blue-pos") == 0) {
            const int team = a[2] == 'r' ? 0 : 1;
            o->pos_set[team] = 1;
            rc = set_choice(a, v, "constraint", "potential", &o->potential[team]);
        } else {
            fprintf(stderr, "tournament: unknown option '%s'\n%s", a, usage);
            return -1;
        }
        if (rc != 0) {
            return -1;
        }
    }
    if (o->csv == NULL) {
        fprintf(stderr, "tournament: --csv GAME.csv is needed\n%s", usage);
        return -1;
    }
    return 0;
}

/* The scenario with the command line's overrides; 0, or -1 having said why. */
static int setup(const opts_t *o, sim_params_t *p)
{
    sim_default_params(p);
    scenario_out_t so;
    char err[512];
    if (scenario_load(o->scenario, p, &so, err, sizeof err) != 0) {
        fprintf(stderr, "tournament: %s\n", err);
        return -1;
    }
    if (o->seed >= 0) {
        p->seed = (uint64_t)o->seed;
    }
    if (o->duration_s > 0 && p->referee.on) {
        p->referee.half_s = o->duration_s / 2; /* seconds of play: two halves (duration_s the cap) */
    } else if (o->duration_s > 0) {
        p->duration_s = o->duration_s;
    }
    if (o->radio_loss >= 0) {
        p->radio.loss = o->radio_loss;
    }
    for (int team = 0; team < SIM_TEAMS; team++) {
        if (o->play_set[team]) {
            p->all_chase[team] = o->all_chase[team];
        }
        if (o->pos_set[team]) {
            p->potential[team] = o->potential[team];
        }
    }
    static uint8_t table[1 << 17];
    size_t len = 0;
    if (sim_load_table(o->table, table, sizeof table, &len, err, sizeof err) != 0) {
        fprintf(stderr, "tournament: %s\n", err);
        return -1;
    }
    p->color_table = table;
    p->color_table_len = len;
    return 0;
}

static int open_out(afile_t *f, const char *path)
{
    char err[AFILE_PATH_MAX + 128];
    if (afile_open(f, path, err, sizeof err) != 0) {
        fprintf(stderr, "tournament: cannot write %s\n", err);
        return -1;
    }
    return 0;
}

static int commit_out(afile_t *f)
{
    char err[AFILE_PATH_MAX + 128];
    if (afile_commit(f, err, sizeof err) != 0) {
        fprintf(stderr, "tournament: cannot write %s\n", err);
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (tool_help(argc, argv, usage)) {
        return 0;
    }
    opts_t o = {.scenario = "host_sim/scenarios/default.yaml",
                .table = "data/tables/default.cmvt",
                .seed = -1,
                .duration_s = -1,
                .radio_loss = -1,
                .every_s = 0.5,
                .snapshot_s = 60};
    if (parse(argc, argv, &o) != 0) {
        return 2;
    }
    static sim_params_t p;
    if (setup(&o, &p) != 0) {
        return 2;
    }
    static sim_t s;
    char err[512];
    if (sim_init(&s, &p, err, sizeof err) != 0) {
        fprintf(stderr, "tournament: %s: %s\n", o.scenario, err);
        return 2;
    }
    afile_t game_f, pos_f, snap_f, kick_f;
    int rc = 1;
    bool pos_open = false, snap_open = false, kick_open = false, snapped = false;
    if (open_out(&game_f, o.csv) != 0) {
        goto done;
    }
    if (o.positions != NULL) {
        if (open_out(&pos_f, o.positions) != 0) {
            afile_abort(&game_f);
            goto done;
        }
        pos_open = true;
        fputs("t_s,team,number,config,role,mode,x_mm,y_mm,attack_x_mm,attack_y_mm,target_valid,target_x_mm,"
              "target_y_mm,ball_attack_x_mm,ball_attack_y_mm\n",
              pos_f.fp);
    }
    if (o.snapshot != NULL) {
        if (open_out(&snap_f, o.snapshot) != 0) {
            afile_abort(&game_f);
            if (pos_open) {
                afile_abort(&pos_f);
            }
            goto done;
        }
        snap_open = true;
    }
    if (o.kicks != NULL) {
        if (open_out(&kick_f, o.kicks) != 0) {
            afile_abort(&game_f);
            if (pos_open) {
                afile_abort(&pos_f);
            }
            if (snap_open) {
                afile_abort(&snap_f);
            }
            goto done;
        }
        kick_open = true;
        fputs("t_s,event,team,number,kick,x_mm,y_mm,dir_deg,dist_mm,stop_x_mm,stop_y_mm,role,touch,kick_t_s,"
              "kick_x_mm,kick_y_mm,kick_number,kick_role\n",
              kick_f.fp);
    }
    static tour_game_t g;
    g.last_touch = NO_ROBOT;
    uint32_t ball_contacts[SIM_MAX_ROBOTS] = {0}, kick_events = 0, cam_frames = 0;
    int score[SIM_TEAMS] = {0, 0};
    const int64_t end_us = (int64_t)llround(p.duration_s * 1e6);
    const int64_t every_us = (int64_t)llround(o.every_s * 1e6);
    const int64_t snap_us = (int64_t)llround(o.snapshot_s * 1e6);
    int64_t next_pos_us = every_us;
    /* With the referee the game ends when its second half is finished (duration_s a cap). */
    while (s.t_us < end_us && !(p.referee.on && s.ref.over)) {
        sim_step(&s);
        /* Touches first: a contact in the step that scored came before the goal's reset. */
        track_touch(&s, &g, ball_contacts, &kick_events, kick_open ? kick_f.fp : NULL);
        if (kick_open) {
            write_penalties(kick_f.fp, &s, &g);
        }
        for (int team = 0; team < SIM_TEAMS; team++) {
            if (s.score[team] != score[team]) {
                /* A goal for `team`: an own goal when the other team touched the ball last. */
                score[team] = s.score[team];
                g.t[team].goals = score[team];
                const int conceding = 1 - team;
                const bool own = g.last_touch != NO_ROBOT && s.robots[g.last_touch].team == conceding;
                if (own) {
                    g.t[conceding].own_goals++;
                }
                if (kick_open) {
                    const bool touched = g.last_touch != NO_ROBOT;
                    fprintf(kick_f.fp, "%.3f,%s,%s,%d,,,,,,,,%s,%s", (double)s.t_us * 1e-6, own ? "own_goal" : "goal",
                            team == 0 ? "red" : "blue", touched ? (int)s.robots[g.last_touch].number : 0,
                            touched ? role_name(g.last_touch_role) : "",
                            touched ? (g.last_touch_kick ? "kick" : "contact") : "");
                    const last_kick_t *lk = &g.last_kick[team];
                    if (lk->valid) {
                        fprintf(kick_f.fp, ",%.3f,%.0f,%.0f,%d,%s\n", lk->t_s, lk->x_mm, lk->y_mm, lk->number,
                                role_name(lk->role));
                    } else {
                        fputs(",,,,,\n", kick_f.fp);
                    }
                }
                g.last_touch = NO_ROBOT;
            }
        }
        if (s.cam_frames != cam_frames) {
            cam_frames = s.cam_frames;
            /* With the referee only play counts: not the walks to kick-off, nor half time. */
            if (!p.referee.on || s.ref.state == HAL_GAME_PLAYING) {
                sample(&s, &g);
            }
            if (snap_open && !snapped && s.t_us >= snap_us && typical(&s)) {
                write_snapshot(snap_f.fp, &s);
                snapped = true;
            }
        }
        if (pos_open && s.t_us >= next_pos_us) {
            write_positions(pos_f.fp, &s);
            next_pos_us += every_us;
        }
    }
    if (snap_open && !snapped) {
        write_snapshot(snap_f.fp, &s); /* no typical moment after T: the last frame */
    }
    write_game(game_f.fp, &s, &g, p.radio.loss);
    /* The game's row last, and only when the rest is written: a game CSV means a whole job. */
    rc = 0;
    if (pos_open && commit_out(&pos_f) != 0) {
        rc = 1;
    }
    if (snap_open && commit_out(&snap_f) != 0) {
        rc = 1;
    }
    if (kick_open && commit_out(&kick_f) != 0) {
        rc = 1;
    }
    if (rc != 0) {
        afile_abort(&game_f);
    } else if (commit_out(&game_f) != 0) {
        rc = 1;
    }
    if (rc == 0) {
        printf("tournament: seed %llu, %.1f s, red %s %d : %d blue %s -> %s\n", (unsigned long long)p.seed,
               (double)s.t_us * 1e-6, config_name(&p, 0), s.score[0], s.score[1], config_name(&p, 1), o.csv);
    }
done:
    sim_free(&s);
    return rc;
}
