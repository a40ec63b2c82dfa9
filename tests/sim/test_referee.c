/* test_referee.c - the referee and the firmware's game states against the simulator's truth:
 * a short match (the states in order, the robots standing still when they must, walking to
 * legal kick-off positions in READY by themselves, every robot legal after SET's placement,
 * hands off the ball at the opponents' kick-off, the ends changed at half time, the kick-off
 * after a goal to the team that conceded, the belief put right on re-entry), then each penalty
 * provoked by scripted robots and the stuck ball. Legality is computed here from the field's
 * numbers, not by the referee's code. */
#include <math.h>
#include <string.h>

#include "simtest.h"

static sim_t s;

/* The rules' legal kick-off position, from field_2004's numbers: centre in its own half on the
 * carpet, a field player out of its own box (depth 650, |y| < 650), at the opponents' kick-off
 * out of the 300 mm circle. */
static bool legal(const sim_t *sm, int i)
{
    phys_pose_t rp;
    sim_robot_pose(sm, i, &rp);
    const int team = sm->robots[i].team;
    const int sg = team == 0 ? sm->p.red_attacks_x : -sm->p.red_attacks_x;
    const double ax = sg * rp.x_mm, ay = sg * rp.y_mm;
    if (ax > 0 || ax < -2100 || fabs(ay) > 1350) {
        return false;
    }
    if (sm->robots[i].number != 1 && ax < -2100 + 650 && fabs(ay) < 650) {
        return false;
    }
    return team == sm->ref.kickoff_team || hypot(ax, ay) >= 300;
}

static void load_table(sim_params_t *p)
{
    static uint8_t table[1 << 18];
    p->color_table_len = sim_read_file("data/tables/default.cmvt", table, sizeof table);
    p->color_table = table;
}

static void match(void)
{
    sim_params_t p;
    sim_default_params(&p);
    load_table(&p);
    p.referee.on = true;
    p.referee.half_s = 40;
    p.seed = 3;
    char err[256];
    if (sim_init(&s, &p, err, sizeof err) != 0) {
        SIM_CHECK("referee_match_setup", false, "%s", err);
        return;
    }
    hal_game_state_t last = s.ref.state;
    int order_bad = 0, transitions = 0;
    double max_still_speed = 0; /* INITIAL, SET, FINISHED past 0.5 s: the fastest robot */
    int ready_legal_min = 8, ready_count = 0, set_illegal = 0;
    int forced_goal = 0, goal_kickoff_ok = -1;
    int first_half_sign = s.p.red_attacks_x, first_kick = s.ref.kickoff_team, second_kick = -1, second_sign = 0;
    int early_touch = 0, kickoffs = 0;
    int touch_team = -1;
    uint32_t kicks_seen = 0;
    uint32_t max_stand_cmd = 0; /* firmware's walk command while it must stand */
    while (!s.ref.over && s.t_us < 600000000) {
        const hal_game_state_t before = s.ref.state;
        int ready_legal = 0;
        if (before == HAL_GAME_READY) {
            for (int i = 0; i < s.p.robot_count; i++) {
                ready_legal += legal(&s, i);
            }
        }
        sim_step(&s);
        const hal_game_state_t now = s.ref.state;
        const double in_state = (double)(s.t_us - s.ref.state_since_us) * 1e-6;
        if (now != last) {
            transitions++;
            /* The league's order: INITIAL > READY > SET > PLAYING > (READY after a goal | FINISHED) > INITIAL */
            const bool ok = (last == HAL_GAME_INITIAL && now == HAL_GAME_READY) ||
                            (last == HAL_GAME_READY && now == HAL_GAME_SET) ||
                            (last == HAL_GAME_SET && now == HAL_GAME_PLAYING) ||
                            (last == HAL_GAME_PLAYING && (now == HAL_GAME_READY || now == HAL_GAME_FINISHED)) ||
                            (last == HAL_GAME_FINISHED && now == HAL_GAME_INITIAL);
            order_bad += !ok;
            if (now == HAL_GAME_SET) {
                /* The robots' own walking: legal just before the placement. */
                ready_legal_min = ready_legal < ready_legal_min ? ready_legal : ready_legal_min;
                ready_count++;
                for (int i = 0; i < s.p.robot_count; i++) {
                    set_illegal += !ref_robot_off(&s, i) && !legal(&s, i);
                }
            }
            if (now == HAL_GAME_PLAYING) {
                kickoffs++;
                touch_team = -1;
            }
            if (now == HAL_GAME_INITIAL && s.ref.half == 2) {
                second_kick = s.ref.kickoff_team;
                second_sign = s.p.red_attacks_x;
            }
            if (last == HAL_GAME_PLAYING && now == HAL_GAME_READY && forced_goal == 1) {
                forced_goal = 2;
            }
            last = now;
        }
        if ((now == HAL_GAME_SET || now == HAL_GAME_INITIAL || now == HAL_GAME_FINISHED) && in_state > 0.5) {
            for (int i = 0; i < s.p.robot_count; i++) {
                phys_pose_t rp;
                sim_robot_pose(&s, i, &rp);
                const double v = hypot(rp.vx_mm_s, rp.vy_mm_s);
                max_still_speed = v > max_still_speed ? v : max_still_speed;
                const hal_walk_cmd_t *w = &s.robots[i].fw.walk_cmd;
                const uint32_t c = (uint32_t)(abs(w->vx_mm_s) + abs(w->vy_mm_s));
                max_stand_cmd = c > max_stand_cmd ? c : max_stand_cmd;
            }
        }
        if (now == HAL_GAME_PLAYING && touch_team < 0 && s.kick_events != kicks_seen) {
            touch_team = s.robots[s.last_kick.robot].team; /* a kick that touched the ball */
            early_touch += touch_team != s.ref.kickoff_team && in_state < 10.0;
        }
        kicks_seen = s.kick_events;
        if (now == HAL_GAME_PLAYING && touch_team < 0) {
            phys_pose_t bp;
            sim_ball(&s, &bp);
            for (int i = 0; i < s.p.robot_count && touch_team < 0; i++) {
                phys_pose_t rp;
                sim_robot_pose(&s, i, &rp);
                const double hx = rp.x_mm + 140 * cos(rp.heading_rad), hy = rp.y_mm + 140 * sin(rp.heading_rad);
                if (hypot(bp.x_mm - hx, bp.y_mm - hy) < 45 + 42 + 20 ||
                    hypot(bp.x_mm - rp.x_mm, bp.y_mm - rp.y_mm) < 160) {
                    touch_team = s.robots[i].team;
                    early_touch += touch_team != s.ref.kickoff_team && in_state < 10.0;
                }
            }
        }
        /* A goal made by hand in the first half's playing time: the ball rolled into the goal
         * red attacks; blue conceded and must kick off. */
        if (forced_goal == 0 && now == HAL_GAME_PLAYING && s.ref.half == 1 && s.ref.clock_s > 20) {
            sim_place_ball(&s, s.p.red_attacks_x * 2000.0, 0, s.p.red_attacks_x * 800.0, 0);
            forced_goal = 1;
        }
        if (forced_goal == 2 && goal_kickoff_ok < 0) {
            goal_kickoff_ok = s.ref.kickoff_team == ROBOT_TEAM_BLUE && s.score[0] >= 1;
        }
    }
    SIM_CHECK("referee_states_in_order", order_bad == 0 && transitions >= 10 && s.ref.over,
              "%d of %d transitions out of order, over %d", order_bad, transitions, s.ref.over);
    SIM_CHECK("referee_stand_still", max_still_speed < 60 && max_stand_cmd == 0,
              "fastest robot %.0f mm/s, firmware walk command %u mm/s in INITIAL/SET/FINISHED", max_still_speed,
              max_stand_cmd);
    printf("# READY: at least %d of 8 robots reached a legal position by themselves (%d READYs), %u placed\n",
           ready_legal_min, ready_count, s.ref.placements);
    SIM_CHECK("referee_ready_walk_to_positions", ready_count >= 3 && ready_legal_min >= 6,
              "at least %d of 8 legal at the end of READY", ready_legal_min);
    SIM_CHECK("referee_set_all_legal", set_illegal == 0, "%d robots not legal after the placement", set_illegal);
    SIM_CHECK("referee_goal_kickoff_to_conceding", goal_kickoff_ok == 1, "forced goal %d, kick-off ok %d", forced_goal,
              goal_kickoff_ok);
    SIM_CHECK("referee_halves_change_ends", second_sign == -first_half_sign && second_kick == 1 - first_kick,
              "red attacks %+d then %+d, kick-off %d then %d", first_half_sign, second_sign, first_kick, second_kick);
    SIM_CHECK("referee_kickoff_hands_off", kickoffs >= 3 && early_touch == 0,
              "%d of %d kick-offs: the defending team at the ball first within 10 s", early_touch, kickoffs);
    int attack_ok = 0;
    for (int i = 0; i < s.p.robot_count; i++) {
        const int sg = s.robots[i].team == 0 ? s.p.red_attacks_x : -s.p.red_attacks_x;
        attack_ok += s.robots[i].fw.attack_sign == sg;
    }
    SIM_CHECK("referee_firmware_knows_side", attack_ok == s.p.robot_count, "%d of %d attack the right goal", attack_ok,
              s.p.robot_count);
    sim_free(&s);
}

/* Scripted robots (no cameras) provoke each penalty; the referee's verdict and the truth. */
static int penalty_run(const char *name, hal_penalty_t want, double x0, double y0, double th0, hal_walk_cmd_t w,
                       double ball_x, double ball_y, bool with_other)
{
    sim_params_t p;
    sim_default_params(&p);
    p.render = false;
    p.referee.on = true;
    p.referee.initial_s = 0.1;
    p.referee.ready_s = 1; /* every robot standing legal by its start pose: straight on */
    p.referee.set_s = 0.1;
    char err[256];
    if (sim_init(&s, &p, err, sizeof err) != 0) {
        SIM_CHECK(name, false, "%s", err);
        return -1;
    }
    while (s.ref.state != HAL_GAME_PLAYING) {
        sim_step(&s);
    }
    for (int i = 0; i < s.p.robot_count; i++) {
        sim_script(&s, i, &(hal_walk_cmd_t){0, 0, 0}, HAL_KICK_NONE);
    }
    /* Red 2 (index 1) does the deed; the others stand far away. */
    sim_place_robot(&s, 1, x0, y0, th0);
    sim_script(&s, 1, &w, HAL_KICK_NONE);
    if (with_other) {
        sim_place_robot(&s, 5, x0 + 260, y0, 1.5707963); /* blue 2 across red 2's path */
    }
    sim_place_ball(&s, ball_x, ball_y, 0, 0);
    const int64_t t0 = s.t_us;
    while (s.ref.robots[1].penalty == HAL_PENALTY_NONE && s.t_us - t0 < 8000000) {
        sim_step(&s);
        if (want == HAL_PENALTY_BALL_HOLDING) {
            phys_pose_t rp;
            sim_robot_pose(&s, 1, &rp); /* the ball kept at its chin, as a robot holding it would */
            sim_place_ball(&s, rp.x_mm + 190 * cos(rp.heading_rad), rp.y_mm + 190 * sin(rp.heading_rad), 0, 0);
        }
    }
    const hal_penalty_t got = s.ref.robots[1].penalty;
    const double took = (double)(s.t_us - t0) * 1e-6;
    phys_pose_t off;
    sim_robot_pose(&s, 1, &off);
    SIM_CHECK(name, got == want && fabs(off.y_mm) > 1350, "penalty %s after %.2f s (wanted %s), parked at y %.0f",
              ref_penalty_name(got), took, ref_penalty_name(want), off.y_mm);
    return 0;
}

static void penalties(void)
{
    /* Illegal defender: red 2 walks into its own box (red defends -x): 1 s inside. */
    penalty_run("referee_penalty_illegal_defender", HAL_PENALTY_ILLEGAL_DEFENDER, -1300, 300, 3.14159,
                (hal_walk_cmd_t){200, 0, 0}, 0, 1000, false);
    /* Leaving the field: into the cyan goal's mouth past the goal line. */
    penalty_run("referee_penalty_leaving_field", HAL_PENALTY_LEAVING_FIELD, -2000, 0, 3.14159,
                (hal_walk_cmd_t){400, 0, 0}, 0, 1000, false);
    /* Pushing: red 2 walks into blue 2's side for 3 s. */
    penalty_run("referee_penalty_pushing", HAL_PENALTY_PUSHING, 0, -600, 0, (hal_walk_cmd_t){150, 0, 0}, 0, 1000, true);
    /* Ball holding: the ball at its chin for 3 s. */
    penalty_run("referee_penalty_ball_holding", HAL_PENALTY_BALL_HOLDING, 500, -600, 0, (hal_walk_cmd_t){0, 0, 0}, 690,
                -600, false);
    sim_free(&s);
}

/* A penalised firmware robot: stands (walk command 0) and is off the field 30 s, then back by
 * the half-way line in its own half, and its belief is told so (error checked). */
static void reentry(void)
{
    sim_params_t p;
    sim_default_params(&p);
    load_table(&p);
    p.referee.on = true;
    p.referee.ready_s = 15;
    p.seed = 5;
    char err[256];
    if (sim_init(&s, &p, err, sizeof err) != 0) {
        SIM_CHECK("referee_reentry_setup", false, "%s", err);
        return;
    }
    while (s.ref.state != HAL_GAME_PLAYING) {
        sim_step(&s);
    }
    const int64_t t_play = s.t_us;
    while (s.t_us - t_play < 3000000) {
        sim_step(&s);
    }
    /* Red 3 (index 2) carried into its own box by hand: the referee penalises it in 1 s. */
    sim_place_robot(&s, 2, -1800, 300, 0);
    const int64_t t0 = s.t_us;
    int max_cmd = 0;
    while (s.ref.robots[2].penalty == HAL_PENALTY_NONE && s.t_us - t0 < 3000000) {
        sim_step(&s);
    }
    const bool penalised = s.ref.robots[2].penalty == HAL_PENALTY_ILLEGAL_DEFENDER;
    const int64_t t_pen = s.t_us;
    while (s.ref.robots[2].penalty != HAL_PENALTY_NONE && s.t_us - t_pen < 40000000) {
        sim_step(&s);
        const hal_walk_cmd_t *w = &s.robots[2].fw.walk_cmd;
        const int c = abs(w->vx_mm_s) + abs(w->vy_mm_s) + abs(w->turn_bam_s);
        max_cmd = c > max_cmd ? c : max_cmd;
    }
    const double off_s = (double)(s.t_us - t_pen) * 1e-6;
    phys_pose_t rp;
    sim_robot_pose(&s, 2, &rp);
    const int sg = s.p.red_attacks_x;
    SIM_CHECK("referee_penalty_off_30s_and_back",
              penalised && fabs(off_s - 30.0) < 0.05 && sg * rp.x_mm < 0 && sg * rp.x_mm > -400 && fabs(rp.y_mm) > 900,
              "penalised %d, off %.2f s, back at (%.0f, %.0f)", penalised, off_s, rp.x_mm, rp.y_mm);
    SIM_CHECK("referee_penalised_firmware_stands", max_cmd == 0, "walk command up to %d while penalised", max_cmd);
    /* One camera frame later the belief is at the re-entry pose (the side by the ball). */
    for (int k = 0; k < 40; k++) {
        sim_step(&s);
    }
    const fix_pose_t *b = &s.robots[2].fw.pose.pose;
    const double e = hypot(b->x_mm - rp.x_mm, b->y_mm - rp.y_mm);
    phys_pose_t bp;
    sim_ball(&s, &bp);
    printf("# re-entry: truth (%.0f, %.0f), belief (%d, %d) 40 ms after; ball (%.0f, %.0f)\n", rp.x_mm, rp.y_mm,
           b->x_mm, b->y_mm, bp.x_mm, bp.y_mm);
    SIM_CHECK("referee_reentry_prior", e < 600 && s.robots[2].fw.counters.loc_priors >= 1,
              "belief %.0f mm off at re-entry, %u priors", e, s.robots[2].fw.counters.loc_priors);
    sim_free(&s);
}

/* The stuck ball: in a corner, nobody near, moved after 10 s to a free spot. */
static void stuck(void)
{
    sim_params_t p;
    sim_default_params(&p);
    p.render = false;
    p.referee.on = true;
    p.referee.initial_s = 0.1;
    p.referee.ready_s = 1;
    p.referee.set_s = 0.1;
    char err[256];
    sim_init(&s, &p, err, sizeof err);
    while (s.ref.state != HAL_GAME_PLAYING) {
        sim_step(&s);
    }
    for (int i = 0; i < s.p.robot_count; i++) {
        sim_script(&s, i, &(hal_walk_cmd_t){0, 0, 0}, HAL_KICK_NONE);
    }
    sim_place_ball(&s, 2000, 1250, 0, 0);
    const int64_t t0 = s.t_us;
    while (s.ref.stuck_moves == 0 && s.t_us - t0 < 12000000) {
        sim_step(&s);
    }
    phys_pose_t bp;
    sim_ball(&s, &bp);
    double nearest = 1e9;
    for (int i = 0; i < s.p.robot_count; i++) {
        phys_pose_t rp;
        sim_robot_pose(&s, i, &rp);
        nearest = fmin(nearest, hypot(rp.x_mm - bp.x_mm, rp.y_mm - bp.y_mm));
    }
    const double took = (double)(s.t_us - t0) * 1e-6;
    SIM_CHECK("referee_stuck_ball_moved",
              s.ref.stuck_moves == 1 && fabs(took - 10.0) < 0.1 && fabs(bp.x_mm) <= 1800 && fabs(bp.y_mm) <= 1050 &&
                  nearest >= 400 && hypot(bp.x_mm - 1800, bp.y_mm - 1050) < 150,
              "moved %u times after %.2f s to (%.0f, %.0f), nearest robot %.0f mm", s.ref.stuck_moves, took, bp.x_mm,
              bp.y_mm, nearest);
    sim_free(&s);
}

int main(void)
{
    match();
    penalties();
    reentry();
    stuck();
    return simtest_failed != 0;
}
