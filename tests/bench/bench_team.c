/* bench_team.c - team play's firmware cost (issue 20): the behaviour's frame for a supporter in a
 * busy view (three teammates heard, eight opponent sightings, the ball known): role assignment,
 * the positioning target of each mode with its constraints, and the walk there. The issue's
 * budget: at most 0.5 % of the frame for roles and positioning together. */
#include <string.h>

#include "behavior/bhv.h"
#include "bench/bench.h"

static bview_t view;
static bhv_t constraint_bhv, potential_bhv;

static void *setup(void)
{
    uint32_t s = 11u;
    memset(&view, 0, sizeof view);
    view.t_us = 20000000;
    view.number = 3;
    view.self.pose = (fix_pose_t){-600, 400, 3000};
    view.self.confidence_q16 = FIX_ONE;
    view.ball = (bview_ball_t){.source = BVIEW_BALL_OWN,
                               .x_mm = 1100,
                               .y_mm = -300,
                               .bearing_bam = -2900,
                               .dist_mm = 1140,
                               .field_valid = true,
                               .field_x_mm = 400,
                               .field_y_mm = 200};
    view.opp_goal = (bview_goal_t){true, false, -1500};
    for (uint8_t n = 1; n <= 4; n++) {
        view.mates[n] = (bview_mate_t){
            .known = true,
            .pose = {bench_rand_range(&s, -1500, 1500), bench_rand_range(&s, -1000, 1000), 0},
            .heard_us = view.t_us - 100000,
            .role = n == 1 ? BHV_ROLE_GOALIE : (n == 2 ? BHV_ROLE_ATTACKER : BHV_ROLE_DEFENDER),
            .ttb_ms = bench_rand_range(&s, 500, 5000)};
    }
    view.mates[3].pose = view.self.pose;
    view.opp_count = 8;
    for (uint8_t i = 0; i < 8; i++) {
        view.opps[i] = (bview_opp_t){bench_rand_range(&s, -1800, 1800), bench_rand_range(&s, -1200, 1200), view.t_us};
    }
    bhv_params_t p;
    bhv_default_params(&p, BHV_ROLE_FIELD);
    p.team_play = true;
    (void)bhv_init(&constraint_bhv, &p);
    p.positioning = BHV_POS_POTENTIAL;
    (void)bhv_init(&potential_bhv, &p);
    return NULL;
}

static void run_roles(uint32_t iters, void *ctx)
{
    (void)ctx;
    team_t t;
    team_params_t p;
    team_default_params(&p);
    team_init(&t, &p, BHV_ROLE_SUPPORTER);
    for (uint32_t i = 0; i < iters; i++) {
        bench_clobber(&view);
        const int32_t ttb = team_time_to_ball_ms(&constraint_bhv.params.move, &view);
        bench_sink_i32((int32_t)team_update(&t, &view, ttb));
    }
}

static void run_bhv(bhv_t *b, uint32_t iters)
{
    for (uint32_t i = 0; i < iters; i++) {
        bench_clobber(&view);
        bhv_out_t out;
        (void)bhv_update(b, &view, &out);
        bench_sink_i32(out.target_x_mm ^ out.walk.vy_mm_s ^ (int32_t)out.role);
    }
}

static void run_constraint(uint32_t iters, void *ctx)
{
    (void)ctx;
    run_bhv(&constraint_bhv, iters);
}

static void run_potential(uint32_t iters, void *ctx)
{
    (void)ctx;
    run_bhv(&potential_bhv, iters);
}

const bench_case_t bench_cases[] = {
    {"team_roles", "frame", run_roles, .setup = setup, .rate_hz = 30},
    {"bhv_support_constraint", "frame", run_constraint, .setup = setup, .rate_hz = 30},
    {"bhv_support_potential", "frame", run_potential, .setup = setup, .rate_hz = 30},
};
const size_t bench_case_count = sizeof bench_cases / sizeof bench_cases[0];
