/* test_klab.c - the kick lab's procedures (behavior/klab.h, report 6.1 and 6.2) on made-up
 * views: every refusal of klab_params_ok, the state machine's edges frame by frame (the settle
 * count, the kick timeout, t_delay, localise, the look's counted frames, the find timeout), and
 * each discard (few_frames, no_motion, no_kick, lost_ball) against expectations computed by
 * hand in the comments: frame times are multiples of FRAME_US = 33333 us, so an interval of
 * D us is over at the first frame k with k * 33333 >= D (or > D where the code says so). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "behavior/klab.h"

#define PI 3.14159265358979323846
#define FRAME_US 33333
#define T0_US 1000000
#define BAM_PER_DEG (65536.0 / 360.0)

typedef struct {
    klab_t lab;
    bview_t v; /* the next frame's view; its t_us is the next frame's time */
    klab_out_t out;
} rig_t;

static rig_t rig;

static void rig_init(klab_mode_t mode, hal_kick_t kick)
{
    klab_params_t p;
    klab_default_params(&p, mode, kick);
    memset(&rig, 0, sizeof rig);
    assert_int_equal(klab_init(&rig.lab, &p), KLAB_OK);
    rig.v.t_us = T0_US;
}

static void step(void)
{
    assert_int_equal(klab_update(&rig.lab, &rig.v, &rig.out), KLAB_OK);
    rig.v.t_us += FRAME_US;
}

/* The ball seen at egocentric (x, y) mm. */
static void ball_at(double x, double y)
{
    rig.v.ball.source = BVIEW_BALL_SEEN;
    rig.v.ball.x_mm = (int32_t)lround(x);
    rig.v.ball.y_mm = (int32_t)lround(y);
    rig.v.ball.bearing_bam = (int32_t)lround(atan2(y, x) * 32768.0 / PI);
    rig.v.ball.dist_mm = (int32_t)lround(hypot(x, y));
}

static void ball_none(void) { rig.v.ball.source = BVIEW_BALL_NONE; }

static void pose(int32_t x, int32_t y, double heading_deg)
{
    rig.v.self.pose.x_mm = x;
    rig.v.self.pose.y_mm = y;
    rig.v.self.pose.heading_bam = (int32_t)lround(heading_deg * BAM_PER_DEG);
}

/* Frames until the lab requests its kick (the ball where it is), -1 after max. */
static int until_kick(int max)
{
    for (int k = 1; k <= max; k++) {
        step();
        if (rig.out.kick != HAL_KICK_NONE) {
            return k;
        }
    }
    return -1;
}

/* The platform runs the kick for n frames (the ball where it lies); the next frame is the first
 * with the kick over (ended_us = its time). */
static void run_kick(int n)
{
    rig.v.kick.kicks++;
    rig.v.kick.active = true;
    rig.v.kick.started_us = rig.v.t_us;
    for (int k = 0; k < n; k++) {
        step();
    }
    rig.v.kick.active = false;
    rig.v.kick.ended_us = rig.v.t_us;
}

/* After the kick: the ball rolls from (x0, y0) at a_deg (CCW), v0 mm/s, decelerating acc
 * mm/s^2 until it stops; frame k (0: the kick's end) at tau = k * FRAME_US; frames
 * hide_from..hide_from+hide_n-1 not seen. Returns the frame at which the lab left KLAB_KICKED
 * or ended the trial, -1 after max_k. */
static int roll(double x0, double y0, double a_deg, double v0, double acc, int hide_from, int hide_n, int max_k)
{
    const uint32_t n0 = rig.lab.results_n;
    const double a = a_deg * PI / 180.0;
    for (int k = 0; k <= max_k; k++) {
        const double tau = fmin(k * FRAME_US * 1e-6, acc > 0 ? v0 / acc : 1e9);
        const double s = v0 * tau - 0.5 * acc * tau * tau;
        if (k >= hide_from && k < hide_from + hide_n) {
            ball_none();
        } else {
            ball_at(x0 + s * cos(a), y0 + s * sin(a));
        }
        step();
        if (rig.lab.results_n != n0 || rig.out.phase != KLAB_KICKED) {
            return k;
        }
    }
    return -1;
}

static const klab_result_t *last(void) { return klab_result(&rig.lab, rig.lab.results_n - 1); }

/* ---------------------------------------------------------------- parameters */

static void test_params_refused(void **state)
{
    (void)state;
    klab_params_t ok;
    klab_default_params(&ok, KLAB_ANGLE, HAL_KICK_FORWARD);
    assert_true(klab_params_ok(&ok));
    klab_default_params(&ok, KLAB_DISTANCE, HAL_KICK_HARD_HEAD_LEFT);
    assert_true(klab_params_ok(&ok));
    assert_false(klab_params_ok(NULL));
    /* The edges that are allowed: no delay, no localising, any travel, a robot that stands. */
    klab_params_t p = ok;
    p.delay_us = 0;
    p.localise_us = 0;
    p.min_travel_mm = 0;
    p.move.max_fwd_mm_s = 0;
    p.head_extra_us[HAL_KICK_HARD_HEAD_LEFT] = 0;
    assert_true(klab_params_ok(&p));
    /* Each refusal on its own, one past its edge. */
    for (int c = 0; c < 17 + HAL_KICK_COUNT; c++) {
        p = ok;
        switch (c) {
        case 0:
            p.mode = KLAB_OFF;
            break;
        case 1:
            p.mode = (klab_mode_t)3;
            break;
        case 2:
            p.kick = HAL_KICK_NONE;
            break;
        case 3:
            p.kick = HAL_KICK_COUNT;
            break;
        case 4:
            p.delay_us = -1;
            break;
        case 5:
            p.kick_timeout_us = 0;
            break;
        case 6:
            p.localise_us = -1;
            break;
        case 7:
            p.look_us = 0;
            break;
        case 8:
            p.near_mm = 0;
            break;
        case 9:
            p.find_timeout_us = 0;
            break;
        case 10:
            p.min_travel_mm = -1;
            break;
        case 11:
            p.attack.kick_dist_mm = 0;
            break;
        case 12:
            p.move.max_fwd_mm_s = -1;
            break;
        case 13:
            p.hist.min_seen = 1;
            break; /* khist: at least 2 */
        case 14:
            p.hist.min_seen = KHIST_FRAMES + 1;
            break; /* ... at most the window */
        case 15:
            p.hist.min_speed_mm_s = -1;
            break;
        case 16:
            p.kick = (hal_kick_t)-1;
            break;
        default:
            p.head_extra_us[c - 17] = -1;
            break;
        }
        assert_false(klab_params_ok(&p));
        /* klab_init refuses them too and leaves the lab as it was. */
        klab_t before;
        memset(&rig.lab, 0x5a, sizeof rig.lab);
        memcpy(&before, &rig.lab, sizeof before);
        assert_int_equal(klab_init(&rig.lab, &p), KLAB_ERR_ARG);
        assert_memory_equal(&before, &rig.lab, sizeof before);
    }
    assert_int_equal(klab_init(NULL, &ok), KLAB_ERR_ARG);
    assert_int_equal(klab_init(&rig.lab, NULL), KLAB_ERR_ARG);
}

static void test_update_refused(void **state)
{
    (void)state;
    rig_init(KLAB_ANGLE, HAL_KICK_FORWARD);
    assert_int_equal(klab_update(NULL, &rig.v, &rig.out), KLAB_ERR_ARG);
    assert_int_equal(klab_update(&rig.lab, NULL, &rig.out), KLAB_ERR_ARG);
    assert_int_equal(klab_update(&rig.lab, &rig.v, NULL), KLAB_ERR_ARG);
    /* A lab never initialised (all zero: mode OFF) runs nothing. */
    klab_t off;
    memset(&off, 0, sizeof off);
    assert_int_equal(klab_update(&off, &rig.v, &rig.out), KLAB_ERR_ARG);
    assert_null(klab_result(&rig.lab, 0));
}

/* ---------------------------------------------------------------- 6.1: angle trials */

static void test_angle_settle_and_kept(void **state)
{
    (void)state;
    rig_init(KLAB_ANGLE, HAL_KICK_FORWARD);
    assert_int_equal(rig.lab.phase, KLAB_WAIT);
    /* No ball: waits, never walks. */
    ball_none();
    for (int k = 0; k < 30; k++) {
        step();
        assert_int_equal(rig.out.kick, HAL_KICK_NONE);
        assert_int_equal(rig.out.phase, KLAB_WAIT);
        assert_int_equal(rig.out.walk.vx_mm_s, 0);
        assert_int_equal(rig.out.walk.turn_bam_s, 0);
    }
    /* In range (230 mm <= 280, straight ahead) for 9 frames, then out of range (300 mm): the
     * count starts again. Then out of the 10 deg cone (230 mm at 11 deg): not in range either. */
    ball_at(230, 0);
    for (int k = 0; k < 9; k++) {
        step();
        assert_int_equal(rig.out.kick, HAL_KICK_NONE);
    }
    ball_at(300, 0);
    step();
    ball_at(230 * cos(11 * PI / 180), 230 * sin(11 * PI / 180));
    for (int k = 0; k < 20; k++) {
        step();
        assert_int_equal(rig.out.kick, HAL_KICK_NONE);
    }
    /* settle_frames = 10: the 10th frame running in range kicks. */
    ball_at(230, 0);
    assert_int_equal(until_kick(50), 10);
    assert_int_equal(rig.out.kick, HAL_KICK_FORWARD);
    assert_int_equal(rig.out.phase, KLAB_KICKED);
    run_kick(18);
    /* 30 deg left, 2000 mm/s, 800 mm/s^2. t_delay = 1.0 s (forward: no head extra): frame 30
     * (999990 us) waits, frame 31 (1033323 us) fits the window of frames 7..31. */
    assert_int_equal(roll(230, 0, 30, 2000, 800, 0, 0, 60), 31);
    assert_int_equal(rig.lab.results_n, 1);
    const klab_result_t *r = last();
    assert_int_equal(r->trial, 0);
    assert_int_equal(r->mode, KLAB_ANGLE);
    assert_int_equal(r->kick, HAL_KICK_FORWARD);
    assert_int_equal(r->verdict, KLAB_KEPT);
    assert_int_equal(r->angle_verdict, KLAB_KEPT);
    assert_int_equal(r->frames, 25);
    assert_int_equal(r->seen, 25);
    /* 30 deg = 5461.3 bam; positions rounded to the mm. */
    assert_true(fabs(r->angle_bam - 30 * BAM_PER_DEG) <= 18.0);
    /* A least-squares line through a uniformly decelerating roll has the speed at the window's
     * mean time: frames 7..31, tau = 19 * 33333 us: 2000 - 800 * 0.633327 = 1493.3 mm/s. */
    assert_true(fabs(r->speed_mm_s - 1493.3) <= 3.0);
    assert_int_equal(r->t_us, T0_US + (int64_t)(30 + 9 + 1 + 20 + 10 + 18 + 31) * FRAME_US);
    /* The next trial: waiting again, the settle count from zero. */
    assert_int_equal(rig.out.phase, KLAB_WAIT);
    ball_at(230, 0);
    assert_int_equal(until_kick(50), 10);
}

static void test_angle_head_kick_delay(void **state)
{
    (void)state;
    rig_init(KLAB_ANGLE, HAL_KICK_HEAD_RIGHT);
    ball_at(230, 0);
    assert_int_equal(until_kick(50), 10);
    assert_int_equal(rig.out.kick, HAL_KICK_HEAD_RIGHT);
    run_kick(15);
    /* Head kicks: t_delay 1.0 + 0.2 s: frame 36 (1199988 us) waits, 37 (1233321 us) fits.
     * 70 deg right = -70 deg CCW. */
    assert_int_equal(roll(230, 0, -70, 1800, 800, 0, 0, 60), 37);
    const klab_result_t *r = last();
    assert_int_equal(r->verdict, KLAB_KEPT);
    assert_true(fabs(r->angle_bam + 70 * BAM_PER_DEG) <= 18.0);
}

static void test_angle_few_frames_edge(void **state)
{
    (void)state;
    /* Window at the fit: frames 7..31. Five of them unseen (10..14): 20 of 25, kept; six
     * (10..15): 19 of 25, few_frames. */
    for (int hide = 5; hide <= 6; hide++) {
        rig_init(KLAB_ANGLE, HAL_KICK_FORWARD);
        ball_at(230, 0);
        assert_int_equal(until_kick(50), 10);
        run_kick(18);
        assert_int_equal(roll(230, 0, -15, 2000, 800, 10, hide, 60), 31);
        const klab_result_t *r = last();
        assert_int_equal(r->frames, 25);
        assert_int_equal(r->seen, 25 - (uint32_t)hide);
        assert_int_equal(r->verdict, hide == 5 ? KLAB_KEPT : KLAB_FEW_FRAMES);
        assert_int_equal(r->angle_verdict, r->verdict);
        if (hide == 5) {
            assert_true(fabs(r->angle_bam + 15 * BAM_PER_DEG) <= 18.0);
        }
    }
}

static void test_angle_no_motion(void **state)
{
    (void)state;
    /* The kick missed: the ball lies still (speed 0), or creeps at a constant 90 mm/s (below
     * min_speed 100): no_motion; at a constant 110 mm/s it is kept. */
    const double speeds[] = {0, 90, 110};
    for (int i = 0; i < 3; i++) {
        rig_init(KLAB_ANGLE, HAL_KICK_FORWARD);
        ball_at(230, 0);
        assert_int_equal(until_kick(50), 10);
        run_kick(18);
        assert_int_equal(roll(230, 0, 0, speeds[i], 0, 0, 0, 60), 31);
        const klab_result_t *r = last();
        assert_int_equal(r->verdict, i < 2 ? KLAB_NO_MOTION : KLAB_KEPT);
        assert_int_equal(r->angle_verdict, r->verdict);
        assert_true(fabs(r->speed_mm_s - speeds[i]) <= 2.0);
        assert_int_equal(r->seen, 25);
    }
}

static void test_angle_no_kick_timeout(void **state)
{
    (void)state;
    rig_init(KLAB_ANGLE, HAL_KICK_FORWARD);
    ball_at(230, 0);
    assert_int_equal(until_kick(50), 10);
    /* The platform never starts the kick: kick_timeout 3 s, "more than": frame 90 after the
     * request (2999970 us) still waits, frame 91 (3033303 us) ends the trial. */
    for (int k = 1; k <= 90; k++) {
        step();
        assert_int_equal(rig.lab.results_n, 0);
        assert_int_equal(rig.out.phase, KLAB_KICKED);
        assert_int_equal(rig.out.kick, HAL_KICK_NONE); /* requested once */
    }
    step();
    assert_int_equal(rig.lab.results_n, 1);
    assert_int_equal(last()->verdict, KLAB_NO_KICK);
    assert_int_equal(last()->angle_verdict, KLAB_NO_KICK);
    assert_int_equal(rig.out.phase, KLAB_WAIT);
    assert_int_equal(until_kick(50), 10);
}

static void test_angle_stale_kick_end(void **state)
{
    (void)state;
    /* A kick count that moved while the end time is still an older kick's: not over until the
     * platform reports an end at or after the request. */
    rig_init(KLAB_ANGLE, HAL_KICK_FORWARD);
    rig.v.kick.ended_us = 500000; /* a kick before the lab's */
    ball_at(230, 0);
    assert_int_equal(until_kick(50), 10);
    rig.v.kick.kicks++;
    for (int k = 0; k < 60; k++) { /* more than t_delay after the stale end */
        step();
        assert_int_equal(rig.out.phase, KLAB_KICKED);
    }
    rig.v.kick.ended_us = rig.v.t_us;
    assert_int_equal(roll(230, 0, 5, 2000, 800, 0, 0, 60), 31);
    assert_int_equal(last()->verdict, KLAB_KEPT);
}

static void test_result_ring(void **state)
{
    (void)state;
    /* 65 trials ending no_kick: result 0 drops out of the 64-slot ring, 1..64 stay. */
    rig_init(KLAB_ANGLE, HAL_KICK_FORWARD);
    ball_at(230, 0);
    for (uint32_t n = 0; n < KLAB_MAX_RESULTS + 1; n++) {
        assert_int_equal(until_kick(50), 10);
        for (int k = 0; k < 91; k++) {
            step();
        }
        assert_int_equal(rig.lab.results_n, n + 1);
    }
    assert_null(klab_result(&rig.lab, 0));
    assert_non_null(klab_result(&rig.lab, 1));
    assert_int_equal(klab_result(&rig.lab, 1)->trial, 1);
    assert_int_equal(klab_result(&rig.lab, 64)->trial, 64);
    assert_null(klab_result(&rig.lab, 65));
}

/* ---------------------------------------------------------------- 6.2: distance trials */

/* A distance trial up to its angle fit: the robot at (100, -50) facing 90 deg (field y), the
 * ball 400 mm ahead (approach), then 250 mm ahead (kick); the kick 15 frames; the ball rolls
 * at -12.995 deg (egocentric: 1300 mm ahead, 300 mm right) 2000 mm/s, 1500 mm/s^2: it stops
 * 1333 mm on (its travel's 1334 mm, up to the mm); frames hide_from.. unseen. */
#define ROLL_DEG (-12.99462) /* atan2(-300, 1300) */
static void distance_to_fit(int hide_from, int hide_n)
{
    rig_init(KLAB_DISTANCE, HAL_KICK_FORWARD);
    assert_int_equal(rig.lab.phase, KLAB_APPROACH);
    pose(100, -50, 90);
    rig.v.self.confidence_q16 = 60000;
    ball_at(400, 0); /* 400 > 280: walk to it */
    step();
    assert_int_equal(rig.out.kick, HAL_KICK_NONE);
    assert_true(rig.out.walk.vx_mm_s > 0);
    ball_at(250, 0);
    step();
    assert_int_equal(rig.out.kick, HAL_KICK_FORWARD);
    assert_int_equal(rig.out.walk.vx_mm_s, 0);
    assert_int_equal(rig.out.phase, KLAB_KICKED);
    run_kick(15);
    /* t_delay 1.0 s after the kick's end, as in the angle trial: the fit at frame 31. */
    assert_int_equal(roll(250, 0, ROLL_DEG, 2000, 1500, hide_from, hide_n, 60), 31);
    assert_int_equal(rig.lab.results_n, 0);
    assert_int_equal(rig.out.phase, KLAB_LOCALISE1);
    assert_int_equal(rig.out.walk.vx_mm_s, 0);
}

/* Stand localise_us (6 s): frame 180 (5999940 us) still localises, 181 takes the pose. */
static void localise(klab_phase_t next)
{
    for (int k = 1; k <= 180; k++) {
        step();
        assert_int_equal(rig.out.walk.vx_mm_s, 0);
        assert_int_equal(rig.out.walk.turn_bam_s, 0);
        assert_true(rig.out.phase == KLAB_LOCALISE1 || rig.out.phase == KLAB_LOCALISE2);
    }
    step();
    assert_int_equal(rig.out.phase, next);
}

/* From the angle fit: localise (localisation wanders while the robot stands, at (0, 0) until
 * the last frame, which says (100, -50) facing 90 deg: the pose at the end is the initial
 * position); the ball far (600 mm); then the robot at (100, py) facing 90 deg with the ball
 * at (fx, fy) egocentric (closer than 500 mm): localise again, look. In the look (1 s) frames
 * k = 11..31 count (k * 33333 >= 333333 from k = 11; the look ends at k = 31 >= 1 s, counted
 * too); frames 1..10 see a ball elsewhere, which must not count, and the counted ones
 * alternate +-20 / +-10 mm about (fx, fy) with k = 31 on it: their mean is (fx, fy). */
static void find_and_look(int32_t py, double fx, double fy)
{
    pose(0, 0, 0);
    ball_none();
    for (int k = 1; k <= 180; k++) {
        step();
        assert_int_equal(rig.out.phase, KLAB_LOCALISE1);
    }
    pose(100, -50, 90);
    step();
    assert_int_equal(rig.out.phase, KLAB_FIND);
    ball_at(600, 0);
    step();
    assert_int_equal(rig.out.phase, KLAB_FIND);
    assert_true(rig.out.walk.vx_mm_s > 0);
    pose(100, py, 90);
    ball_at(fx, fy);
    step();
    assert_int_equal(rig.out.phase, KLAB_LOCALISE2);
    assert_int_equal(rig.out.walk.vx_mm_s, 0);
    localise(KLAB_LOOK);
    for (int k = 1; k <= 30; k++) {
        if (k <= 10) {
            ball_at(900, 900);
        } else {
            const double s = (k % 2 == 0) ? 1.0 : -1.0;
            ball_at(fx + 20 * s, fy + 10 * s);
        }
        step();
        assert_int_equal(rig.lab.results_n, 0);
        assert_int_equal(rig.out.phase, KLAB_LOOK);
    }
    ball_at(fx, fy);
    step();
    assert_int_equal(rig.lab.results_n, 1);
}

static void test_distance_kept(void **state)
{
    (void)state;
    distance_to_fit(0, 0);
    find_and_look(1150, 300, -300);
    const klab_result_t *r = last();
    assert_int_equal(r->mode, KLAB_DISTANCE);
    assert_int_equal(r->verdict, KLAB_KEPT);
    /* The angle, fitted after the kick as in 6.1: -12.995 deg = -2365.6 bam. */
    assert_int_equal(r->angle_verdict, KLAB_KEPT);
    assert_int_equal(r->seen, 25);
    assert_true(fabs(r->angle_bam - ROLL_DEG * BAM_PER_DEG) <= 18.0);
    /* The ball at the kick: (250, 0) egocentric from (100, -50) facing +y = (100, 200). The
     * final: (300, -300) egocentric from (100, 1150) facing +y = (400, 1450). Travel (300,
     * 1250): 1285.5 mm at atan2(1250, 300) - 90 deg = -13.496 deg. Displacement from the
     * initial position (100, -50), in its frame: field (300, 1500) -> (1500, -300). */
    assert_int_equal(r->kick_ball_x_mm, 250);
    assert_int_equal(r->kick_ball_y_mm, 0);
    assert_int_equal(r->initial.x_mm, 100);
    assert_int_equal(r->initial.y_mm, -50);
    assert_int_equal(r->initial_conf_q16, 60000);
    assert_true(abs(r->final_x_mm - 400) <= 1 && abs(r->final_y_mm - 1450) <= 1);
    assert_true(abs(r->dist_mm - 1286) <= 1);
    assert_true(fabs(r->travel_angle_bam + 13.496 * BAM_PER_DEG) <= 6.0);
    assert_true(abs(r->disp_x_mm - 1500) <= 1 && abs(r->disp_y_mm + 300) <= 1);
    assert_int_equal(rig.out.phase, KLAB_APPROACH);
}

static void test_distance_angle_discards(void **state)
{
    (void)state;
    /* Six of the fit's 25 frames unseen: the angle is few_frames, the distance trial goes on
     * (kept: its own measurement). */
    distance_to_fit(10, 6);
    find_and_look(1150, 300, -300);
    const klab_result_t *r = last();
    assert_int_equal(r->verdict, KLAB_KEPT);
    assert_int_equal(r->angle_verdict, KLAB_FEW_FRAMES);
    assert_int_equal(r->seen, 19);
}

static void test_distance_no_motion(void **state)
{
    (void)state;
    /* The final ball 299 mm from where it lay at the kick (min_travel 300): no_motion. The ball
     * at the kick in the field: (100, 200); the final robot at (100, 150) facing +y sees it at
     * egocentric (349, 0): field (100, 499). */
    distance_to_fit(0, 0);
    find_and_look(150, 349, 0);
    const klab_result_t *r = last();
    assert_int_equal(r->verdict, KLAB_NO_MOTION);
    assert_int_equal(r->angle_verdict, KLAB_KEPT);
    assert_true(abs(r->dist_mm - 299) <= 1);
}

static void test_distance_lost_in_look(void **state)
{
    (void)state;
    distance_to_fit(0, 0);
    pose(100, -50, 90);
    ball_none();
    localise(KLAB_FIND);
    ball_at(400, 0);
    step();
    assert_int_equal(rig.out.phase, KLAB_LOCALISE2);
    localise(KLAB_LOOK);
    /* The ball seen in the look's first third only (k <= 10): nothing counted, lost_ball at
     * k = 31; the angle measured before stays kept. */
    for (int k = 1; k <= 31; k++) {
        if (k <= 10) {
            ball_at(400, 0);
        } else {
            ball_none();
        }
        step();
    }
    assert_int_equal(rig.lab.results_n, 1);
    assert_int_equal(last()->verdict, KLAB_LOST_BALL);
    assert_int_equal(last()->angle_verdict, KLAB_KEPT);
}

static void test_distance_find_timeout(void **state)
{
    (void)state;
    distance_to_fit(0, 0);
    ball_none();
    localise(KLAB_FIND);
    /* find_timeout 30 s, "more than": frame 900 of FIND (29999700 us) searches (turning at
     * search_turn 60 deg/s), 901 (30033033 us) gives up. */
    for (int k = 1; k <= 900; k++) {
        step();
        assert_int_equal(rig.out.phase, KLAB_FIND);
        assert_int_equal(rig.out.walk.turn_bam_s, MOVE_DEG(60));
    }
    step();
    assert_int_equal(rig.lab.results_n, 1);
    assert_int_equal(last()->verdict, KLAB_LOST_BALL);
    assert_int_equal(last()->angle_verdict, KLAB_KEPT);
}

static void test_distance_approach_lost_and_no_kick(void **state)
{
    (void)state;
    /* Approach with no ball (neither seen nor known): turns to search; frame 901 gives up. */
    rig_init(KLAB_DISTANCE, HAL_KICK_HEAD_LEFT);
    ball_none();
    for (int k = 1; k <= 900; k++) {
        step();
        assert_int_equal(rig.out.phase, KLAB_APPROACH);
        assert_int_equal(rig.out.walk.turn_bam_s, MOVE_DEG(60));
    }
    step();
    assert_int_equal(last()->verdict, KLAB_LOST_BALL);
    assert_int_equal(last()->angle_verdict, KLAB_LOST_BALL);
    assert_int_equal(rig.out.phase, KLAB_APPROACH);
    /* The world model's ball (not seen this frame) 800 mm ahead: walks to it. */
    rig.v.ball.source = BVIEW_BALL_OWN;
    rig.v.ball.x_mm = 800;
    rig.v.ball.y_mm = 0;
    rig.v.ball.bearing_bam = 0;
    rig.v.ball.dist_mm = 800;
    step();
    assert_true(rig.out.walk.vx_mm_s > 0);
    /* Seen in range: the kick requested; the platform never runs it: no_kick (frame 91). */
    ball_at(250, 0);
    step();
    assert_int_equal(rig.out.kick, HAL_KICK_HEAD_LEFT);
    for (int k = 1; k <= 90; k++) {
        step();
        assert_int_equal(rig.lab.results_n, 1);
    }
    step();
    assert_int_equal(rig.lab.results_n, 2);
    assert_int_equal(last()->verdict, KLAB_NO_KICK);
    assert_int_equal(last()->angle_verdict, KLAB_NO_KICK);
}

static void test_distance_foreign_phase(void **state)
{
    (void)state;
    /* A distance lab found in a phase of the angle procedure (only a caller writing its state
     * could do that): the trial ends (no_kick) and the next one starts at the approach. */
    rig_init(KLAB_DISTANCE, HAL_KICK_FORWARD);
    rig.lab.phase = KLAB_WAIT;
    ball_none();
    step();
    assert_int_equal(rig.lab.results_n, 1);
    assert_int_equal(last()->verdict, KLAB_NO_KICK);
    assert_int_equal(rig.out.phase, KLAB_APPROACH);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_params_refused),
        cmocka_unit_test(test_update_refused),
        cmocka_unit_test(test_angle_settle_and_kept),
        cmocka_unit_test(test_angle_head_kick_delay),
        cmocka_unit_test(test_angle_few_frames_edge),
        cmocka_unit_test(test_angle_no_motion),
        cmocka_unit_test(test_angle_no_kick_timeout),
        cmocka_unit_test(test_angle_stale_kick_end),
        cmocka_unit_test(test_result_ring),
        cmocka_unit_test(test_distance_kept),
        cmocka_unit_test(test_distance_angle_discards),
        cmocka_unit_test(test_distance_no_motion),
        cmocka_unit_test(test_distance_lost_in_look),
        cmocka_unit_test(test_distance_find_timeout),
        cmocka_unit_test(test_distance_approach_lost_and_no_kick),
        cmocka_unit_test(test_distance_foreign_phase),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
