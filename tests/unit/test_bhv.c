/* test_bhv.c - the behaviour (roles over skills) against hand-worked situations, the view filled
 * by hand as bview.h describes it. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <string.h>

#include <cmocka.h>

#include "behavior/bhv.h"

#define DEG(d) ((int32_t)((d)*65536 / 360))

/* Nothing seen, known or detected at t_us: every input field zero but the time. */
static bview_t nothing_seen(int64_t t_us)
{
    bview_t in;
    memset(&in, 0, sizeof in);
    in.t_us = t_us;
    return in;
}

/* Only the ball seen, at one second. */
static bview_t ball_at(int32_t bearing_deg, int32_t dist_mm)
{
    bview_t in = nothing_seen(1000000);
    in.ball.source = BVIEW_BALL_SEEN;
    in.ball.bearing_bam = DEG(bearing_deg);
    in.ball.dist_mm = dist_mm;
    in.ball.x_mm = (int32_t)lround(dist_mm * cos(bearing_deg * M_PI / 180.0));
    in.ball.y_mm = (int32_t)lround(dist_mm * sin(bearing_deg * M_PI / 180.0));
    return in;
}

/* The ball not seen but known to the world model at an egocentric point. */
static void known_ball(bview_t *in, int32_t x_mm, int32_t y_mm)
{
    in->ball.source = BVIEW_BALL_OWN;
    in->ball.x_mm = x_mm;
    in->ball.y_mm = y_mm;
    in->ball.bearing_bam = (int32_t)lround(atan2(y_mm, x_mm) * 32768.0 / M_PI);
    in->ball.dist_mm = (int32_t)lround(hypot(x_mm, y_mm));
}

/* The opponent goal seen at a bearing. */
static void goal_seen(bview_t *in, int32_t bearing_bam)
{
    in->opp_goal.valid = true;
    in->opp_goal.seen = true;
    in->opp_goal.bearing_bam = bearing_bam;
}

/* A behaviour fresh from the role's default parameters, which stay in *p for the test to
 * read or alter. Returns bhv_init's status for the tests that check it. */
static bhv_status_t start_role(bhv_t *b, bhv_params_t *p, bhv_role_t role)
{
    bhv_default_params(p, role);
    return bhv_init(b, p);
}

static void test_chase_straight_ahead(void **state)
{
    (void)state;
    bhv_t b;
    bhv_params_t p;
    assert_int_equal(start_role(&b, &p, BHV_ROLE_FIELD), BHV_OK);
    bview_t in = ball_at(0, 1000);
    bhv_out_t out;
    assert_int_equal(bhv_update(&b, &in, &out), BHV_OK);
    assert_int_equal(out.mode, BHV_CHASE);
    assert_int_equal(out.walk.vx_mm_s, 400); /* full speed, no turn */
    assert_int_equal(out.walk.turn_bam_s, 0);
    assert_int_equal(out.kick, HAL_KICK_NONE);
    /* Head: pan 0, tilt -5 - (1500 - 1000) * 45 / 1350 = -21.7 deg (by hand). */
    assert_int_equal(out.head.pan_bam, 0);
    assert_true(out.head.tilt_bam < DEG(-21) && out.head.tilt_bam > DEG(-22.5));
}

static void test_chase_turns_to_side_ball(void **state)
{
    (void)state;
    bhv_t b;
    bhv_params_t p;
    start_role(&b, &p, BHV_ROLE_FIELD);
    bhv_out_t out;
    bview_t in = ball_at(90, 800);
    bhv_update(&b, &in, &out);
    assert_int_equal(out.walk.vx_mm_s, 0);           /* beyond 60 deg: turn first */
    assert_int_equal(out.walk.turn_bam_s, DEG(180)); /* saturated, counter-clockwise */
    in = ball_at(-30, 800);
    bhv_update(&b, &in, &out);
    /* 30 deg of 60 left: half speed; turn rate 180 * 30 / 45 = 120 deg/s clockwise. */
    assert_int_equal(out.walk.vx_mm_s, 200);
    assert_true(out.walk.turn_bam_s < DEG(-119) && out.walk.turn_bam_s > DEG(-121));
}

static void test_kick_choice(void **state)
{
    (void)state;
    bhv_t b;
    bhv_params_t p;
    start_role(&b, &p, BHV_ROLE_FIELD);
    bhv_out_t out;
    bview_t in = ball_at(5, 150);
    bhv_update(&b, &in, &out);
    assert_int_equal(out.kick, HAL_KICK_FORWARD); /* goal unseen: forward */
    goal_seen(&in, DEG(80));                      /* goal to the left: the head-left kick (-70 deg = left) */
    bhv_update(&b, &in, &out);
    assert_int_equal(out.kick, HAL_KICK_HEAD_LEFT);
    in.opp_goal.bearing_bam = DEG(-75);
    bhv_update(&b, &in, &out);
    assert_int_equal(out.kick, HAL_KICK_HEAD_RIGHT);
    in.opp_goal.bearing_bam = DEG(10);
    bhv_update(&b, &in, &out);
    assert_int_equal(out.kick, HAL_KICK_FORWARD);
    /* Close but outside the cone: no kick, turn. */
    in = ball_at(40, 150);
    bhv_update(&b, &in, &out);
    assert_int_equal(out.kick, HAL_KICK_NONE);
    assert_true(out.walk.turn_bam_s > 0);
    assert_int_equal(b.attack.kicks, 4);
}

static void test_search_scans_within_limits(void **state)
{
    (void)state;
    bhv_t b;
    bhv_params_t p;
    start_role(&b, &p, BHV_ROLE_FIELD);
    bview_t in = nothing_seen(0); /* the loop sets the time of each frame */
    bhv_out_t out;
    int32_t lo = 0, hi = 0;
    for (int k = 1; k <= 120; k++) { /* 4 s at 30 Hz */
        in.t_us = (int64_t)k * 33333;
        assert_int_equal(bhv_update(&b, &in, &out), BHV_OK);
        assert_int_equal(out.mode, BHV_SEARCH);
        assert_int_equal(out.walk.turn_bam_s, DEG(90));
        lo = out.head.pan_bam < lo ? out.head.pan_bam : lo;
        hi = out.head.pan_bam > hi ? out.head.pan_bam : hi;
    }
    /* The triangle wave reaches both ends (+-80 deg) and never the joint limit (88). */
    assert_true(hi >= DEG(78) && hi <= DEG(80));
    assert_true(lo <= DEG(-78) && lo >= DEG(-80));
}

static void test_goalie_holds_spot(void **state)
{
    (void)state;
    bhv_t b;
    bhv_params_t p;
    start_role(&b, &p, BHV_ROLE_GOALIE);
    bhv_out_t out;
    bview_t in = ball_at(0, 2000);
    /* Its spot is (-1950, 0) in the attack frame; it believes itself at (-1850, -50), facing
     * +x, sure of it: 100 mm ahead of the spot (walk back) and 50 mm right of it (step left),
     * at 2 mm/s per mm. */
    in.self.pose = (fix_pose_t){-1850, -50, 0};
    in.self.confidence_q16 = FIX_ONE / 2;
    bhv_update(&b, &in, &out);
    assert_int_equal(out.mode, BHV_HOLD);
    assert_int_equal(out.walk.vx_mm_s, -200);
    assert_int_equal(out.walk.vy_mm_s, 100);
    /* Facing left (90 deg): the spot 100 mm behind in x is 100 mm to the robot's right. */
    in.self.pose = (fix_pose_t){-1850, 0, DEG(90)};
    bhv_update(&b, &in, &out);
    assert_true(out.walk.vx_mm_s >= -1 && out.walk.vx_mm_s <= 1);
    assert_true(out.walk.vy_mm_s >= 199 && out.walk.vy_mm_s <= 200);
    /* Unsure where it is (confidence under a quarter): it stands, still facing the ball, and
     * the walk's dead reckoning (lost when the robot is carried) is not used. */
    in.self.confidence_q16 = FIX_ONE / 8;
    in.self.odo = (fix_pose_t){300, 300, 0};
    bhv_update(&b, &in, &out);
    assert_int_equal(out.mode, BHV_HOLD);
    assert_int_equal(out.walk.vx_mm_s, 0);
    assert_int_equal(out.walk.vy_mm_s, 0);
    /* Searching goalie does not turn away from its goal. */
    in.ball.source = BVIEW_BALL_NONE;
    bhv_update(&b, &in, &out);
    assert_int_equal(out.walk.turn_bam_s, 0);
    /* Near ball: the goalie clears it. */
    in = ball_at(0, 150);
    bhv_update(&b, &in, &out);
    assert_int_equal(out.kick, HAL_KICK_FORWARD);
}

static void test_bad_input_leaves_state(void **state)
{
    (void)state;
    bhv_t b;
    memset(&b, 0, sizeof b); /* padding too: the comparison below is bytewise */
    bhv_params_t p;
    start_role(&b, &p, BHV_ROLE_FIELD);
    bhv_t copy = b;
    bhv_out_t out;
    bview_t in = ball_at(0, -5);
    assert_int_equal(bhv_update(&b, &in, &out), BHV_ERR_ARG);
    assert_int_equal(bhv_update(&b, NULL, &out), BHV_ERR_ARG);
    assert_memory_equal(&b, &copy, sizeof b);
    p.role = (bhv_role_t)7;
    assert_int_equal(bhv_init(&b, &p), BHV_ERR_ARG);
    assert_memory_equal(&b, &copy, sizeof b);
}

static void test_kick_reachable_distance(void **state)
{
    (void)state;
    bhv_t b;
    bhv_params_t p;
    start_role(&b, &p, BHV_ROLE_FIELD);
    /* By hand: the ball's centre touching the head circle is 140 + 45 + 42 = 227 mm from the
     * body centre; the behaviour must kick there (the old 180 mm could never be reached). */
    assert_true(p.attack.kick_dist_mm >= 227 && p.attack.kick_dist_mm <= 290); /* 290: forward kick zone end */
    bview_t in = ball_at(5, 240);
    bhv_out_t out;
    bhv_update(&b, &in, &out);
    assert_int_equal(out.mode, BHV_KICK);
    assert_int_equal(out.kick, HAL_KICK_FORWARD);
}

static void test_kick_side_convention(void **state)
{
    (void)state;
    /* Goal 80 deg to the left (CCW, positive): HEAD_LEFT, whose mean angle is -70.4 deg in
     * the report's convention (+ = right), i.e. 70.4 deg to the left. Mirror for the right. */
    sk_attack_params_t ap;
    sk_attack_default_params(&ap); /* the built-in library: the report's Fig. 4(b) */
    assert_int_equal(sk_attack_choose_kick(&ap, DEG(80)), HAL_KICK_HEAD_LEFT);
    assert_int_equal(sk_attack_choose_kick(&ap, DEG(-80)), HAL_KICK_HEAD_RIGHT);
    assert_int_equal(sk_attack_choose_kick(&ap, DEG(10)), HAL_KICK_FORWARD);
    /* A head kick from 20 deg (align_tol) short of its line outwards: 70.4 - 20 = 50.4 deg
     * left, 72.6 - 20 = 52.6 deg right; between, the forward kick; a goal behind the robot on
     * the left is still the left head kick's. */
    assert_int_equal(ap.align_tol_bam, DEG(20));
    assert_int_equal(sk_attack_choose_kick(&ap, DEG(50)), HAL_KICK_FORWARD);
    assert_int_equal(sk_attack_choose_kick(&ap, DEG(51)), HAL_KICK_HEAD_LEFT);
    assert_int_equal(sk_attack_choose_kick(&ap, DEG(-52)), HAL_KICK_FORWARD);
    assert_int_equal(sk_attack_choose_kick(&ap, DEG(-53)), HAL_KICK_HEAD_RIGHT);
    assert_int_equal(sk_attack_choose_kick(&ap, DEG(150)), HAL_KICK_HEAD_LEFT);
    /* The hard head kicks in use too: the same lines, the same choice order (wider first, then
     * the lower kick number): a tie keeps the first found. */
    ap.kick_use[HAL_KICK_HARD_HEAD_LEFT] = true;
    assert_int_equal(sk_attack_choose_kick(&ap, DEG(80)), HAL_KICK_HEAD_LEFT);
    ap.kick_use[HAL_KICK_HARD_HEAD_LEFT] = false;
    /* A library with the head left kick at 45 deg left: chosen from 25 deg on. */
    ap.kick_angle_bam[HAL_KICK_HEAD_LEFT] = DEG(45);
    assert_int_equal(sk_attack_choose_kick(&ap, DEG(24)), HAL_KICK_FORWARD);
    assert_int_equal(sk_attack_choose_kick(&ap, DEG(26)), HAL_KICK_HEAD_LEFT);
    /* No kick in use: forward. */
    memset(ap.kick_use, 0, sizeof ap.kick_use);
    assert_int_equal(sk_attack_choose_kick(&ap, DEG(80)), HAL_KICK_FORWARD);
    /* The goal from localisation is used when it is not seen. */
    bhv_t b;
    bhv_params_t p;
    start_role(&b, &p, BHV_ROLE_FIELD);
    bview_t in = ball_at(0, 240);
    in.opp_goal.valid = true; /* from the pose, not seen */
    in.opp_goal.bearing_bam = DEG(-75);
    bhv_out_t out;
    bhv_update(&b, &in, &out);
    assert_int_equal(out.kick, HAL_KICK_HEAD_RIGHT);
}

static void test_kick_ball_lost_under_chin(void **state)
{
    (void)state;
    bhv_t b;
    bhv_params_t p;
    start_role(&b, &p, BHV_ROLE_FIELD);
    bview_t in = ball_at(0, 380); /* close, ahead, not yet in kick range: chase */
    bhv_out_t out;
    bhv_update(&b, &in, &out);
    assert_int_equal(out.mode, BHV_CHASE);
    in.ball.source = BVIEW_BALL_NONE; /* 0.2 s later it is below the camera */
    in.t_us += 200000;
    bhv_update(&b, &in, &out);
    assert_int_equal(out.mode, BHV_KICK);
    in.t_us += 100000; /* once only */
    bhv_update(&b, &in, &out);
    assert_int_not_equal(out.mode, BHV_KICK);
}

static void test_goto_world_model_ball(void **state)
{
    (void)state;
    bhv_t b;
    bhv_params_t p;
    start_role(&b, &p, BHV_ROLE_FIELD);
    bview_t in = nothing_seen(1000000);
    known_ball(&in, 0, 1000); /* 90 deg to the left: turn CCW at full rate, do not walk */
    bhv_out_t out;
    bhv_update(&b, &in, &out);
    assert_int_equal(out.mode, BHV_GOTO_WM);
    assert_int_equal(out.walk.turn_bam_s, p.move.max_turn_bam_s);
    assert_int_equal(out.walk.vx_mm_s, 0);
    known_ball(&in, 1500, 0); /* straight ahead: full speed */
    bhv_update(&b, &in, &out);
    assert_int_equal(out.walk.vx_mm_s, p.move.max_fwd_mm_s);
    in.ball.source = BVIEW_BALL_NONE; /* nothing known: search */
    bhv_update(&b, &in, &out);
    assert_int_equal(out.mode, BHV_SEARCH);
}

static void test_sidestep_obstacle(void **state)
{
    (void)state;
    bhv_t b;
    bhv_params_t p;
    start_role(&b, &p, BHV_ROLE_FIELD);
    bview_t in = ball_at(30, 1200);
    in.obstacle_ahead = true;
    in.free_side = -1;
    bhv_out_t out;
    bhv_update(&b, &in, &out);
    assert_int_equal(out.mode, BHV_AVOID);
    assert_int_equal(out.walk.vy_mm_s, -p.attack.sidestep_mm_s);
    assert_true(out.walk.vx_mm_s <= p.move.max_fwd_mm_s / 4);
    /* Ball right ahead and near: no sidestep (the obstacle may be the robot at the ball). */
    in = ball_at(0, 400);
    in.obstacle_ahead = true;
    in.free_side = 1;
    bhv_update(&b, &in, &out);
    assert_int_equal(out.mode, BHV_CHASE);
    assert_int_equal(out.walk.vy_mm_s, 0);
}

static void test_backoff_when_wall(void **state)
{
    (void)state;
    bhv_t b;
    bhv_params_t p;
    start_role(&b, &p, BHV_ROLE_FIELD);
    bview_t in = ball_at(0, 1000);
    in.body_valid = true;
    in.body_game = ST_GAME_WALL;
    in.body_conf_q16 = FIX_ONE / 2; /* below 0.6: ignored */
    in.obstacle_ahead = true;
    in.free_side = -1;
    bhv_out_t out;
    bhv_update(&b, &in, &out);
    assert_int_not_equal(out.mode, BHV_BACKOFF);
    in.body_conf_q16 = FIX_ONE * 8 / 10;
    in.obstacle_ahead = false; /* not confirmed by the local model: ignored */
    bhv_update(&b, &in, &out);
    assert_int_not_equal(out.mode, BHV_BACKOFF);
    in.obstacle_ahead = true;
    bhv_update(&b, &in, &out);
    assert_int_equal(out.mode, BHV_BACKOFF);
    assert_int_equal(out.walk.vx_mm_s, -p.backoff.back_mm_s);
    assert_int_equal(out.walk.turn_bam_s, -p.backoff.turn_bam_s); /* towards the freer right */
    const int64_t t0 = in.t_us;
    in.body_game = ST_GAME_PLAYING;
    in.t_us = t0 + p.backoff.duration_us - 1; /* still backing off, whatever the state says now */
    bhv_update(&b, &in, &out);
    assert_int_equal(out.mode, BHV_BACKOFF);
    in.t_us = t0 + p.backoff.duration_us; /* over: chase again */
    bhv_update(&b, &in, &out);
    assert_int_equal(out.mode, BHV_AVOID);
    in.body_game = ST_GAME_HOOKED; /* within the cooldown: no new back-off */
    in.t_us = t0 + p.backoff.duration_us + p.backoff.cooldown_us - 1;
    bhv_update(&b, &in, &out);
    assert_int_not_equal(out.mode, BHV_BACKOFF);
    in.t_us = t0 + p.backoff.duration_us + p.backoff.cooldown_us;
    bhv_update(&b, &in, &out);
    assert_int_equal(out.mode, BHV_BACKOFF);
    assert_int_equal(b.backoff.backoffs, 2);
    /* The goalie never backs off. */
    start_role(&b, &p, BHV_ROLE_GOALIE);
    bhv_update(&b, &in, &out);
    assert_int_not_equal(out.mode, BHV_BACKOFF);
}

/* While the motion system kicks, every role stands and follows the ball with its head. */
static void test_stands_while_kicking(void **state)
{
    (void)state;
    for (int role = BHV_ROLE_GOALIE; role <= BHV_ROLE_FIELD; role++) {
        bhv_t b;
        bhv_params_t p;
        start_role(&b, &p, (bhv_role_t)role);
        bview_t in = ball_at(30, 250); /* kickable, were it not kicking */
        in.kick.active = true;
        in.kick.kind = HAL_KICK_FORWARD;
        bhv_out_t out;
        assert_int_equal(bhv_update(&b, &in, &out), BHV_OK);
        assert_int_equal(out.mode, BHV_KICK);
        assert_int_equal(out.kick, HAL_KICK_NONE);
        assert_int_equal(out.walk.vx_mm_s, 0);
        assert_int_equal(out.walk.turn_bam_s, 0);
        assert_int_equal(out.head.pan_bam, DEG(30));
        assert_int_equal(b.attack.kicks, 0);
    }
}

/* Active localisation beside the ball (bhv.c): with the ball 400 mm ahead a field player keeps
 * its head on it while localisation only wants a landmark; starved of landmarks (bview.h) it
 * glances at the landmark for the glance's whole dwell (look.h: 0.45 s), even after the first
 * landmark ends the starvation, and never while a kick runs. */
static void test_glance_beside_ball_when_starved(void **state)
{
    (void)state;
    bhv_t b;
    bhv_params_t p;
    start_role(&b, &p, BHV_ROLE_FIELD);
    bview_t in = ball_at(0, 400);
    in.look_wanted = true;
    in.look_target_valid = true;
    in.look_target_bearing_bam = DEG(40);
    bhv_out_t out;
    bhv_update(&b, &in, &out);
    assert_int_equal(out.head.pan_bam, 0); /* 400 mm < look_min_ball_mm: the ball keeps the head */
    assert_int_equal(b.look.glances, 0u);
    in.look_starved = true;
    in.t_us += 33333;
    bhv_update(&b, &in, &out);
    assert_int_equal(b.look.glances, 1u);
    assert_int_equal(out.head.pan_bam, DEG(40));
    assert_int_equal(out.head.tilt_bam, p.look.tilt_bam);
    const int64_t start_us = in.t_us;
    in.look_starved = false; /* a landmark seen */
    in.look_wanted = false;
    in.t_us = start_us + p.look.dwell_us - 1000;
    bhv_update(&b, &in, &out);
    assert_int_equal(out.head.pan_bam, DEG(40));
    in.t_us = start_us + p.look.dwell_us;
    bhv_update(&b, &in, &out);
    assert_int_equal(out.head.pan_bam, 0);
    /* Starved again during a kick: the head stays with the ball. */
    bhv_t k;
    start_role(&k, &p, BHV_ROLE_FIELD);
    bview_t kick = ball_at(30, 250);
    kick.kick.active = true;
    kick.kick.kind = HAL_KICK_FORWARD;
    kick.look_wanted = kick.look_starved = kick.look_target_valid = true;
    kick.look_target_bearing_bam = DEG(-60);
    bhv_update(&k, &kick, &out);
    assert_int_equal(k.look.glances, 0u);
    assert_int_equal(out.head.pan_bam, DEG(30));
}

/* Team play: an attacker leaves a ball in our goalie box to the goalie (waits at the box's
 * front), and a defender goes for a ball deep in our half but outside the box. */
static void test_team_box_and_defender(void **state)
{
    (void)state;
    bhv_t b;
    bhv_params_t p;
    bhv_default_params(&p, BHV_ROLE_FIELD);
    p.team_play = true;
    assert_int_equal(bhv_init(&b, &p), BHV_OK);
    bview_t in = ball_at(180, 800); /* behind it, 800 mm */
    in.number = 3;
    in.self.pose = (fix_pose_t){-1000, 0, 0};
    in.self.confidence_q16 = FIX_ONE;
    in.ball.field_valid = true;
    in.ball.field_x_mm = -1800; /* in our box (x < -1450, |y| < 650) */
    in.ball.field_y_mm = 100;
    bhv_out_t out;
    assert_int_equal(bhv_update(&b, &in, &out), BHV_OK);
    assert_int_equal(out.role, BHV_ROLE_ATTACKER); /* alone, player 3: attacks (team.h) */
    assert_int_equal(out.mode, BHV_POSITION);
    assert_true(out.target_valid);
    assert_int_equal(out.target_x_mm, -2100 + 650 + p.position.box_margin_mm);
    assert_int_equal(out.kick, HAL_KICK_NONE);
    /* Player 2 defends (3 attacks, 4 is further upfield); the ball at x = -1200 outside the
     * box: it goes for the ball (chase), still a defender. */
    in.number = 2;
    in.mates[3] = (bview_mate_t){
        .known = true, .pose = {-1100, 300, 0}, .heard_us = in.t_us, .role = BHV_ROLE_ATTACKER, .ttb_ms = 100};
    in.mates[4] = (bview_mate_t){
        .known = true, .pose = {500, 0, 0}, .heard_us = in.t_us, .role = BHV_ROLE_SUPPORTER, .ttb_ms = 9000};
    in.ball.field_x_mm = -1200;
    in.ball.field_y_mm = 900;
    assert_int_equal(bhv_update(&b, &in, &out), BHV_OK);
    assert_int_equal(out.role, BHV_ROLE_DEFENDER);
    assert_int_equal(out.mode, BHV_CHASE);
    in.ball.field_x_mm = 200; /* upfield: the defender positions */
    assert_int_equal(bhv_update(&b, &in, &out), BHV_OK);
    assert_int_equal(out.mode, BHV_POSITION);
}

/* Team play: the supporter walks to its point, but plays a ball within support_engage_mm (and,
 * when engage_contest_mm is set, only one an opponent is near). */
static void test_supporter_engages(void **state)
{
    (void)state;
    bhv_t b;
    bhv_params_t p;
    bhv_default_params(&p, BHV_ROLE_FIELD);
    p.team_play = true;
    assert_int_equal(bhv_init(&b, &p), BHV_OK);
    bview_t in = ball_at(0, p.position.support_engage_mm + 50); /* straight ahead, just too far */
    in.number = 4;
    in.self.pose = (fix_pose_t){0, 0, 0};
    in.self.confidence_q16 = FIX_ONE;
    in.ball.field_valid = true;
    in.ball.field_x_mm = in.ball.dist_mm;
    in.ball.field_y_mm = 0;
    /* 3 attacks (it is at the ball), 2 is nearer our goal: 4 supports. */
    in.mates[3] = (bview_mate_t){.known = true,
                                 .pose = {in.ball.dist_mm - 200, 100, 0},
                                 .heard_us = in.t_us,
                                 .role = BHV_ROLE_ATTACKER,
                                 .ttb_ms = 100};
    in.mates[2] = (bview_mate_t){
        .known = true, .pose = {-1500, 0, 0}, .heard_us = in.t_us, .role = BHV_ROLE_DEFENDER, .ttb_ms = 9000};
    bhv_out_t out;
    assert_int_equal(bhv_update(&b, &in, &out), BHV_OK);
    assert_int_equal(out.role, BHV_ROLE_SUPPORTER);
    assert_int_equal(out.mode, BHV_POSITION);
    in.ball.dist_mm = p.position.support_engage_mm; /* within reach: it chases too */
    in.ball.x_mm = in.ball.dist_mm;
    in.ball.field_x_mm = in.ball.dist_mm;
    assert_int_equal(bhv_update(&b, &in, &out), BHV_OK);
    assert_int_equal(out.role, BHV_ROLE_SUPPORTER);
    assert_int_equal(out.mode, BHV_CHASE);
    assert_true(out.walk.vx_mm_s > 0);
    /* Contested only: no opponent near the ball, it keeps its point; one 300 mm off, it plays. */
    b.params.position.engage_contest_mm = 400;
    assert_int_equal(bhv_update(&b, &in, &out), BHV_OK);
    assert_int_equal(out.mode, BHV_POSITION);
    in.opp_count = 1;
    in.opps[0] = (bview_opp_t){in.ball.field_x_mm + 300, 0, in.t_us};
    assert_int_equal(bhv_update(&b, &in, &out), BHV_OK);
    assert_int_equal(out.mode, BHV_CHASE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_chase_straight_ahead),
        cmocka_unit_test(test_chase_turns_to_side_ball),
        cmocka_unit_test(test_kick_choice),
        cmocka_unit_test(test_search_scans_within_limits),
        cmocka_unit_test(test_goalie_holds_spot),
        cmocka_unit_test(test_bad_input_leaves_state),
        cmocka_unit_test(test_kick_reachable_distance),
        cmocka_unit_test(test_kick_side_convention),
        cmocka_unit_test(test_kick_ball_lost_under_chin),
        cmocka_unit_test(test_goto_world_model_ball),
        cmocka_unit_test(test_sidestep_obstacle),
        cmocka_unit_test(test_backoff_when_wall),
        cmocka_unit_test(test_stands_while_kicking),
        cmocka_unit_test(test_glance_beside_ball_when_starved),
        cmocka_unit_test(test_team_box_and_defender),
        cmocka_unit_test(test_supporter_engages),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
