/* test_team.c - role assignment (behavior/team.h) and supporter positioning (behavior/position.h)
 * on views filled by hand: the time to the ball worked out from its rule, who attacks, defends
 * and supports (with hysteresis, silent teammates, the radio lost), the constraint-based targets
 * by hand, and every target of both modes keeping the constraints. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "behavior/position.h"
#include "behavior/team.h"

#define DEG(d) MOVE_DEG(d)

static const move_limits_t limits = {400, DEG(180)};

/* Player `number` at (x, y) facing +x at t = 10 s, nothing else known. */
static bview_t view_of(uint8_t number, int32_t x, int32_t y)
{
    bview_t v;
    memset(&v, 0, sizeof v);
    v.t_us = 10000000;
    v.number = number;
    v.self.pose = (fix_pose_t){x, y, 0};
    v.self.confidence_q16 = FIX_ONE;
    v.mates[number].known = true;
    v.mates[number].pose = v.self.pose;
    return v;
}

static void mate(bview_t *v, uint8_t n, int32_t x, int32_t y, uint8_t role, int32_t ttb_ms, int64_t age_us)
{
    bview_mate_t *m = &v->mates[n];
    m->known = true;
    m->pose = (fix_pose_t){x, y, 0};
    m->role = role;
    m->ttb_ms = ttb_ms;
    m->heard_us = v->t_us - age_us;
}

static void ball(bview_t *v, int32_t fx, int32_t fy)
{
    v->ball.source = BVIEW_BALL_OWN;
    v->ball.field_valid = true;
    v->ball.field_x_mm = fx;
    v->ball.field_y_mm = fy;
    const double dx = fx - v->self.pose.x_mm, dy = fy - v->self.pose.y_mm;
    v->ball.dist_mm = (int32_t)lround(hypot(dx, dy));
    v->ball.bearing_bam = (int32_t)lround(atan2(dy, dx) * 32768.0 / M_PI);
    v->ball.x_mm = (int32_t)lround(dx);
    v->ball.y_mm = (int32_t)lround(dy);
}

static void test_time_to_ball(void **state)
{
    (void)state;
    bview_t v = view_of(2, 0, 0);
    assert_int_equal(team_time_to_ball_ms(&limits, &v), COMM_TTB_MAX_MS); /* unknown ball */
    ball(&v, 1200, 0);                                                    /* 1.2 m ahead at 400 mm/s: 3 s */
    assert_int_equal(team_time_to_ball_ms(&limits, &v), 3000);
    ball(&v, 0, 800); /* 0.8 m to the left: 2 s walk + a quarter turn at 180 deg/s = 0.5 s */
    assert_in_range(team_time_to_ball_ms(&limits, &v), 2499, 2501);
    v.opp_goal.valid = true; /* the goal straight ahead: come round 90 deg more, 0.5 s */
    v.opp_goal.bearing_bam = 0;
    assert_in_range(team_time_to_ball_ms(&limits, &v), 2999, 3001);
    v.obstacle_ahead = true; /* an obstacle: a second more */
    assert_in_range(team_time_to_ball_ms(&limits, &v), 3999, 4001);
}

static void test_roles(void **state)
{
    (void)state;
    team_params_t p;
    team_default_params(&p);
    team_t t;
    team_init(&t, &p, BHV_ROLE_SUPPORTER);
    bview_t v = view_of(2, -1000, 0);
    mate(&v, 1, -1900, 0, BHV_ROLE_GOALIE, 100, 0); /* the goalie never counts */
    mate(&v, 3, 0, 300, BHV_ROLE_SUPPORTER, 3000, 0);
    mate(&v, 4, 500, -300, BHV_ROLE_SUPPORTER, 500, 0);
    /* 4 is fastest; of 2 and 3, 2 is nearer our goal: it defends. */
    assert_int_equal(team_update(&t, &v, 1000), BHV_ROLE_DEFENDER);
    /* Player 4 now attacks; 2 at 300 ms beats its 500 only by more than the hysteresis. */
    mate(&v, 4, 500, -300, BHV_ROLE_ATTACKER, 500, 0);
    assert_int_equal(team_update(&t, &v, 300), BHV_ROLE_DEFENDER);
    assert_int_equal(team_update(&t, &v, 500 - p.hysteresis_ms - 1), BHV_ROLE_ATTACKER);
    assert_int_equal(t.changes, 2);
    /* A report's age counts as time: 4's 500 ms sent 1.5 s ago is 2 s now. */
    mate(&v, 4, 500, -300, BHV_ROLE_SUPPORTER, 500, 1500000);
    mate(&v, 3, 0, 300, BHV_ROLE_SUPPORTER, 3000, 0);
    team_init(&t, &p, BHV_ROLE_SUPPORTER);
    assert_int_equal(team_update(&t, &v, 1900), BHV_ROLE_ATTACKER);
}

static void test_defender_hysteresis_and_alone(void **state)
{
    (void)state;
    team_params_t p;
    team_default_params(&p);
    team_t t;
    team_init(&t, &p, BHV_ROLE_DEFENDER);
    bview_t v = view_of(3, -500, 0);
    mate(&v, 2, 1000, 0, BHV_ROLE_ATTACKER, 100, 0);
    mate(&v, 4, -700, 0, BHV_ROLE_SUPPORTER, 5000, 0); /* 200 mm nearer our goal: not enough */
    assert_int_equal(team_update(&t, &v, 4000), BHV_ROLE_DEFENDER);
    mate(&v, 4, -801, 0, BHV_ROLE_SUPPORTER, 5000, 0); /* more than the 300 mm margin */
    assert_int_equal(team_update(&t, &v, 4000), BHV_ROLE_SUPPORTER);
    /* A teammate silent for longer than gone_after_us is off the field. */
    mate(&v, 4, -801, 0, BHV_ROLE_SUPPORTER, 5000, p.gone_after_us + 1);
    ball(&v, -200, 0); /* alone beside the attacker, the ball just in our half: still support */
    assert_int_equal(team_update(&t, &v, 4000), BHV_ROLE_SUPPORTER);
    ball(&v, -301, 0); /* in our half by more than the margin: defend */
    assert_int_equal(team_update(&t, &v, 4000), BHV_ROLE_DEFENDER);
    ball(&v, 400, 0); /* in their half by more than the margin: support */
    assert_int_equal(team_update(&t, &v, 4000), BHV_ROLE_SUPPORTER);
    /* The radio lost: every teammate gone. Player 3 attacks by its number; with the rule off,
     * every field player attacks. */
    mate(&v, 2, 1000, 0, BHV_ROLE_ATTACKER, 100, p.gone_after_us + 1);
    assert_int_equal(team_update(&t, &v, 4000), BHV_ROLE_ATTACKER);
    t.params.alone_engage_ms = 0;
    v.number = 2;
    assert_int_equal(team_update(&t, &v, 4000), BHV_ROLE_ATTACKER);
}

/* Alone (no teammate heard): each decides by its number, a ball within reach is attacked. */
static void test_alone_by_number(void **state)
{
    (void)state;
    team_params_t p;
    team_default_params(&p);
    team_t t;
    const bhv_role_t by_number[5] = {0, 0, BHV_ROLE_DEFENDER, BHV_ROLE_ATTACKER, BHV_ROLE_SUPPORTER};
    for (uint8_t n = 2; n <= 4; n++) {
        team_init(&t, &p, BHV_ROLE_SUPPORTER);
        bview_t v = view_of(n, 0, 0);
        mate(&v, 1, -1900, 0, BHV_ROLE_GOALIE, 100, 0); /* the goalie heard: not a field player */
        assert_int_equal(team_update(&t, &v, p.alone_engage_ms + 1), by_number[n]);
        assert_int_equal(team_update(&t, &v, p.alone_engage_ms), BHV_ROLE_ATTACKER);
        /* The attacker keeps the ball until its time is the hysteresis beyond the reach. */
        assert_int_equal(team_update(&t, &v, p.alone_engage_ms + p.hysteresis_ms), BHV_ROLE_ATTACKER);
        assert_int_equal(team_update(&t, &v, p.alone_engage_ms + p.hysteresis_ms + 1), by_number[n]);
    }
}

/* Every constraint of position.h on a target (attack frame). */
static void assert_constrained(const position_params_t *p, const bview_t *v, int32_t x, int32_t y)
{
    const int32_t hl = field_2004.length_mm / 2, hw = field_2004.width_mm / 2;
    assert_true(abs(x) <= hl - p->field_margin_mm && abs(y) <= hw - p->field_margin_mm);
    assert_false(x < -hl + field_2004.goalie_box_depth_mm + p->box_margin_mm &&
                 abs(y) < field_2004.goalie_box_half_width_mm + p->box_margin_mm);
    /* Apart from the teammates, unless a higher-priority constraint (the field's edge, the box's
     * front) put it there. */
    const bool edge = abs(x) >= hl - p->field_margin_mm || abs(y) >= hw - p->field_margin_mm ||
                      x == -hl + field_2004.goalie_box_depth_mm + p->box_margin_mm;
    for (uint8_t n = 1; n <= FIELD_TEAM_SIZE; n++) {
        if (n != v->number && v->mates[n].known && !edge) {
            /* 5 mm: the push's whole-mm rounding and fix_hypot's (a few mm at most) */
            assert_true(hypot(x - v->mates[n].pose.x_mm, y - v->mates[n].pose.y_mm) >= p->mate_min_mm - 5);
        }
    }
}

static void test_constraint_targets(void **state)
{
    (void)state;
    position_params_t p;
    position_default_params(&p);
    bview_t v = view_of(3, -800, 500);
    ball(&v, 300, 600);
    mate(&v, 2, 100, 700, BHV_ROLE_ATTACKER, 200, 0); /* the attacker left of the ball */
    int32_t x, y;
    /* Defender: midway between the ball and our goal centre (-2100, 0): (-900, 300). */
    position_target(&p, BHV_POS_CONSTRAINT, BHV_ROLE_DEFENDER, &v, &x, &y);
    assert_int_equal(x, -900);
    assert_int_equal(y, 300);
    /* Supporter: 600 behind the ball, 500 to the other side of it from the attacker (its
     * right): (-300, 100); 781 mm from the ball, 721 from the attacker: no constraint moves it. */
    position_target(&p, BHV_POS_CONSTRAINT, BHV_ROLE_SUPPORTER, &v, &x, &y);
    assert_int_equal(x, -300);
    assert_int_equal(y, 100);
    /* The upfield supporter (700 ahead, 800 aside): (1000, -200). */
    position_params_t up = p;
    up.support_upfield_mm = 700;
    up.support_side_mm = 800;
    position_target(&up, BHV_POS_CONSTRAINT, BHV_ROLE_SUPPORTER, &v, &x, &y);
    assert_int_equal(x, 1000);
    assert_int_equal(y, -200);
    /* Deep in our half: 600 behind a ball at x -1200 is -1800, support_min_x_mm makes it -1400,
     * y 600 - 500 = 100 lies before the goal, inside the box and its margin: the box's front
     * (-2100 + 650 + 250) has the last word. */
    ball(&v, -1200, 600);
    position_target(&p, BHV_POS_CONSTRAINT, BHV_ROLE_SUPPORTER, &v, &x, &y);
    assert_int_equal(x, -2100 + 650 + p.box_margin_mm);
    assert_int_equal(y, 100);
    assert_constrained(&p, &v, x, y);
    /* A ball at our goal: the defender's point lies in the box; it stops in front of the box. */
    ball(&v, -2000, 100);
    position_target(&p, BHV_POS_CONSTRAINT, BHV_ROLE_DEFENDER, &v, &x, &y);
    assert_int_equal(x, -2100 + 650 + p.box_margin_mm);
    assert_constrained(&p, &v, x, y);
}

static void test_constraints_hold_everywhere(void **state)
{
    (void)state;
    position_params_t p;
    position_default_params(&p);
    uint64_t rng = 12345;
    for (int k = 0; k < 3000; k++) {
        int32_t r[8];
        for (int i = 0; i < 8; i++) {
            rng = rng * 6364136223846793005ull + 1442695040888963407ull;
            r[i] = (int32_t)((rng >> 33) % 4000) - 2000;
        }
        bview_t v = view_of(4, r[0], r[1] * 2 / 3);
        ball(&v, r[2], r[3] * 2 / 3);
        mate(&v, 2, r[4], r[5] * 2 / 3, BHV_ROLE_ATTACKER, 100, 0);
        (void)r[6]; /* one teammate: two can leave no point apart from both */
        (void)r[7];
        for (int mode = 0; mode < 2; mode++) {
            for (int role = BHV_ROLE_SUPPORTER; role <= BHV_ROLE_DEFENDER; role++) {
                int32_t x, y;
                position_target(&p, (bhv_positioning_t)mode, (bhv_role_t)role, &v, &x, &y);
                assert_constrained(&p, &v, x, y);
            }
        }
    }
}

static void test_walk_to_target(void **state)
{
    (void)state;
    position_params_t p;
    position_default_params(&p);
    bview_t v = view_of(3, 0, 0);
    ball(&v, 0, 1000); /* the ball to the left: turn to face it while walking */
    hal_walk_cmd_t w = {0, 0, 0};
    assert_int_equal(sk_position_walk(&p, &limits, &v, 1000, 0, &w), 1000);
    assert_int_equal(w.vx_mm_s, 400);
    assert_int_equal(w.vy_mm_s, 0);
    assert_int_equal(w.turn_bam_s, DEG(180));
    w = (hal_walk_cmd_t){0, 0, 0};
    (void)sk_position_walk(&p, &limits, &v, 0, -150, &w); /* 150 mm to its right: sideways */
    assert_int_equal(w.vx_mm_s, 0);
    assert_int_equal(w.vy_mm_s, -250);
    w = (hal_walk_cmd_t){1, 1, 0};
    (void)sk_position_walk(&p, &limits, &v, 50, 50, &w); /* arrived: stand */
    assert_int_equal(w.vx_mm_s, 0);
    assert_int_equal(w.vy_mm_s, 0);
}

/* The way to a target goes round our goalie box: level with the box (200 mm behind the front
 * line of box and margin), beside it, going across to the other side, the straight line would
 * cross the box, so the robot heads for the front corner on its own side first; from inside the
 * box it walks out to the front. */
static void test_walk_round_box(void **state)
{
    (void)state;
    position_params_t p;
    position_default_params(&p);
    const int32_t front = -2100 + 650 + p.box_margin_mm;
    const int32_t side = 650 + p.box_margin_mm + 100;
    bview_t v = view_of(3, front - 200, side);
    v.self.pose.heading_bam = -16384; /* facing -y, towards the target */
    hal_walk_cmd_t w = {0, 0, 0};
    (void)sk_position_walk(&p, &limits, &v, front - 200, -side, &w);
    /* the corner (front + 100, side): +x of a robot facing -y is to its left: vy > 0 */
    assert_true(w.vy_mm_s > 0);
    v = view_of(3, -1900, 100); /* inside: out to the front, +x ahead */
    w = (hal_walk_cmd_t){0, 0, 0};
    (void)sk_position_walk(&p, &limits, &v, -1900, -500, &w);
    assert_true(w.vx_mm_s > 0);
    assert_true(abs(w.vy_mm_s) < w.vx_mm_s);
}

/* The box's last word on a walk (hand cases; the box is x < -1450, |y| < 650, widened by
 * guard_mm, the walk looked ahead guard_ahead_ms):
 *   far from it, or walking away: unchanged;
 *   in front, facing our goal and walking at it: the forward part (towards the goal line) goes,
 *   the sideways part stays;
 *   beside it, walking inwards: the inward part goes;
 *   inside: out by the nearer face. */
static void test_guard_box(void **state)
{
    (void)state;
    position_params_t p;
    position_default_params(&p);
    const int32_t front = -2100 + 650 + p.guard_mm, side = 650 + p.guard_mm;
    bview_t v = view_of(3, 0, 0);
    hal_walk_cmd_t w = {300, 100, 77};
    position_guard_box(&p, &v, &w);
    assert_int_equal(w.vx_mm_s, 300);
    assert_int_equal(w.vy_mm_s, 100);
    assert_int_equal(w.turn_bam_s, 77);
    /* 50 mm in front of the widened box, facing -x (our goal): 300 mm/s ahead would reach 120 mm
     * into it within 0.4 s; 100 mm/s to its left is -y in the field and stays. */
    v = view_of(3, front + 50, 0);
    v.self.pose.heading_bam = 32768;
    w = (hal_walk_cmd_t){300, 100, 77};
    position_guard_box(&p, &v, &w);
    assert_true(abs(w.vx_mm_s) <= 1);
    assert_true(abs(w.vy_mm_s - 100) <= 1);
    assert_int_equal(w.turn_bam_s, 77);
    /* The same robot walking backwards (away from the goal): unchanged. */
    w = (hal_walk_cmd_t){-300, 0, 0};
    position_guard_box(&p, &v, &w);
    assert_int_equal(w.vx_mm_s, -300);
    /* Beside the box on the +y side, facing -y (towards the box's side) at 250 mm/s: stopped. */
    v = view_of(3, -1800, side + 40);
    v.self.pose.heading_bam = -16384;
    w = (hal_walk_cmd_t){250, 0, 0};
    position_guard_box(&p, &v, &w);
    assert_true(abs(w.vx_mm_s) <= 1 && abs(w.vy_mm_s) <= 1);
    /* Inside, nearer the front (x -1500) than the side: out along +x at 250 mm/s at least; a
     * robot facing +x walks forward. */
    v = view_of(3, -1500, 100);
    w = (hal_walk_cmd_t){0, 0, 0};
    position_guard_box(&p, &v, &w);
    assert_true(w.vx_mm_s >= 249 && abs(w.vy_mm_s) <= 1);
    /* Inside, nearer the -y side: out along -y (to the robot's right when it faces +x). */
    v = view_of(3, -2000, -600);
    w = (hal_walk_cmd_t){0, 0, 0};
    position_guard_box(&p, &v, &w);
    assert_true(w.vy_mm_s <= -249 && abs(w.vx_mm_s) <= 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_time_to_ball),
        cmocka_unit_test(test_roles),
        cmocka_unit_test(test_defender_hysteresis_and_alone),
        cmocka_unit_test(test_alone_by_number),
        cmocka_unit_test(test_constraint_targets),
        cmocka_unit_test(test_constraints_hold_everywhere),
        cmocka_unit_test(test_walk_to_target),
        cmocka_unit_test(test_walk_round_box),
        cmocka_unit_test(test_guard_box),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
