/*
 * test_walk.c - the walk engine (firmware/motion/walk.c): foot-path timing against hand-computed
 * cases, the feet it commands (recovered from its 12 joint angles by the double leg model
 * tests/ref/ref_kin.c) against the gait definition, odometry against closed-form and double
 * integration, limits, bad input, determinism.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>

#include <cmocka.h>

#include "motion/walk.h"
#include "ref/ref_kin.h"

#define DT_US 8000

static double bam_to_rad(double b) { return b * (2.0 * M_PI / 65536.0); }

/* Foot-ball centre of hal leg `leg` in the ground-aligned body frame (mm, x fwd, y left, z up
 * from the ground), from the HAL joint angles alone, by the double model. */
static void foot_ground(const walk_params_t *p, const int32_t *hal, hal_leg_t leg, double body_h_mm, double g[3])
{
    bool hind = leg == HAL_LEG_LH || leg == HAL_LEG_RH;
    bool left = leg == HAL_LEG_LF || leg == HAL_LEG_LH;
    const kin_leg_params_t *kp = &p->kin[hind ? 1 : 0];
    ref_kin_leg_t r = {kp->upper_um / 1000.0, kp->lower_um / 1000.0, bam_to_rad(kp->knee_offset_bam)};
    const int32_t *j = &hal[leg * 3];
    double jr[3] = {bam_to_rad(hind ? -j[0] : j[0]), bam_to_rad(j[1]), bam_to_rad(j[2])};
    double f[3];
    ref_kin_fk(&r, jr, f);
    double bx = (hind ? -f[0] : f[0]) + (hind ? -65.0 : 65.0);
    double by = (left ? f[1] : -f[1]) + (left ? 62.5 : -62.5);
    double bz = f[2];
    double th = bam_to_rad(p->pitch_bam);
    g[0] = bx * cos(th) + bz * sin(th);
    g[1] = by;
    g[2] = -bx * sin(th) + bz * cos(th) + body_h_mm;
}

static void test_swing_progress_hand_cases(void **state)
{
    (void)state;
    walk_leg_params_t lp;
    memset(&lp, 0, sizeof lp);
    lp.lift_phase_q16 = 16384; /* lift at 1/4 */
    lp.down_phase_q16 = 49152; /* set down at 3/4: swing 1/2, stance 1/2 */
    q16_t s;
    assert_true(walk_swing_progress(&lp, 16384, &s));
    assert_int_equal(s, 0);
    assert_true(walk_swing_progress(&lp, 32768, &s));
    assert_int_equal(s, 32768);
    assert_true(walk_swing_progress(&lp, 49151, &s));
    assert_int_equal(s, 65534); /* (32767 / 32768) in Q16, floor */
    assert_false(walk_swing_progress(&lp, 49152, &s));
    assert_int_equal(s, 0);
    assert_false(walk_swing_progress(&lp, 0, &s)); /* 1/4 after set-down of a 1/2 stance */
    assert_int_equal(s, 32768);
    assert_false(walk_swing_progress(&lp, 16383, &s));
    assert_int_equal(s, 65534);
    /* lift 0.1, set down 0.4 (in Q16 6554, 26214): stance 0.7; at 0.9 the foot has been down
     * 0.5 of the period = 0.5 / 0.7 of the stance */
    lp.lift_phase_q16 = 6554;
    lp.down_phase_q16 = 26214;
    assert_false(walk_swing_progress(&lp, 58982, &s));
    assert_true(abs(s - (int32_t)(0.5 / 0.7 * 65536)) <= 2);
    assert_true(walk_swing_progress(&lp, 16384, &s)); /* 0.25: (0.25-0.1)/0.3 = 1/2 */
    assert_true(abs(s - 32768) <= 2);
}

static void test_trot_phases(void **state)
{
    (void)state;
    assert_int_equal(walk_leg_phase(0u, HAL_LEG_LF), 0);
    assert_int_equal(walk_leg_phase(0u, HAL_LEG_RH), 0);
    assert_int_equal(walk_leg_phase(0u, HAL_LEG_RF), 32768);
    assert_int_equal(walk_leg_phase(0u, HAL_LEG_LH), 32768);
    assert_int_equal(walk_leg_phase(0xC0000000u, HAL_LEG_RF), 16384);
}

/* 320 ms period = 40 ticks; lift 0.1, set-down 0.6: each foot 20 ticks in the air, 20 down,
 * diagonal pairs together, the two pairs alternating. */
static void test_stance_counts_over_a_period(void **state)
{
    (void)state;
    walk_params_t p;
    walk_default_params(&p);
    p.period_us = 320000;
    for (int k = 0; k < 2; k++) {
        p.leg[k].lift_phase_q16 = 6554;
        p.leg[k].down_phase_q16 = 39322;
    }
    static walk_t w;
    assert_int_equal(walk_init(&w, &p), WALK_OK);
    walk_in_t in = {{0, 0, 0}, DT_US};
    walk_out_t out;
    int down[4] = {0};
    for (int t = 0; t < 40; t++) {
        assert_int_equal(walk_update(&w, &in, &out), WALK_OK);
        for (int l = 0; l < 4; l++) {
            down[l] += (out.stance_mask >> l) & 1;
        }
        bool lf = (out.stance_mask >> HAL_LEG_LF) & 1, rh = (out.stance_mask >> HAL_LEG_RH) & 1;
        bool rf = (out.stance_mask >> HAL_LEG_RF) & 1, lh = (out.stance_mask >> HAL_LEG_LH) & 1;
        assert_int_equal(lf, rh);
        assert_int_equal(rf, lh);
    }
    for (int l = 0; l < 4; l++) {
        assert_true(abs(down[l] - 20) <= 1);
    }
}

/* With a constant forward command, a foot on the ground stays still on the ground: in the body
 * frame it moves back at exactly the executed speed, at foot-ball height, as the joint angles
 * alone say (double FK). */
static void test_stance_foot_moves_with_ground(void **state)
{
    (void)state;
    walk_params_t p;
    walk_default_params(&p);
    static walk_t w;
    assert_int_equal(walk_init(&w, &p), WALK_OK);
    walk_in_t in = {{250, 0, 0}, DT_US};
    walk_out_t out, prev;
    for (int t = 0; t < 100; t++) {
        walk_update(&w, &in, &out); /* reach 250 mm/s (2000 mm/s^2: 0.125 s) */
    }
    assert_int_equal(out.executed.vx_mm_s, 250);
    int checked = 0;
    for (int t = 0; t < 100; t++) {
        prev = out;
        walk_update(&w, &in, &out);
        assert_int_equal(out.clamp_mask, 0);
        for (int l = 0; l < 4; l++) {
            if (((prev.stance_mask & out.stance_mask) >> l & 1) == 0) {
                continue;
            }
            double a[3], b[3];
            foot_ground(&p, prev.leg_joint_bam, (hal_leg_t)l, p.height_mm, a);
            foot_ground(&p, out.leg_joint_bam, (hal_leg_t)l, p.height_mm, b);
            double vx = (b[0] - a[0]) / (DT_US * 1e-6);
            assert_true(fabs(vx - -250.0) < 8.0); /* 8 mm/s = 64 um per tick */
            assert_true(fabs(b[1] - a[1]) < 0.05);
            assert_true(fabs(b[2] - p.foot_radius_mm) < 0.05);
            checked++;
        }
    }
    assert_true(checked > 150);
}

/* Swing apex by hand: lift / set-down vertical velocities +-400 mm/s, swing 0.16 s (half of a
 * 320 ms period): the Hermite height at mid-swing is (h10 - h11)(1/2) * Ts * 400 =
 * 0.25 * 0.16 * 400 = 16 mm; horizontally, with lift and set-down x velocities both -100, the
 * foot is at the neutral point (0.125 Ts (vL - vD) = 0). */
static void test_swing_apex_by_hand(void **state)
{
    (void)state;
    walk_params_t p;
    walk_default_params(&p);
    p.period_us = 320000;
    p.leg[0].lift_vel_mm_s[0] = -100;
    p.leg[0].down_vel_mm_s[0] = -100;
    p.leg[0].lift_vel_mm_s[2] = 400;
    p.leg[0].down_vel_mm_s[2] = -400;
    static walk_t w;
    assert_int_equal(walk_init(&w, &p), WALK_OK);
    walk_in_t in = {{0, 0, 0}, DT_US};
    walk_out_t out;
    for (int t = 0; t < 10; t++) {
        walk_update(&w, &in, &out); /* phase 10/40 = 1/4: LF mid-swing */
    }
    assert_false((out.stance_mask >> HAL_LEG_LF) & 1);
    double g[3];
    foot_ground(&p, out.leg_joint_bam, HAL_LEG_LF, p.height_mm, g);
    assert_true(fabs(g[2] - (p.foot_radius_mm + 16.0)) < 0.1);
    assert_true(fabs(g[0] - (65.0 + p.leg[0].neutral_x_mm)) < 0.1);
    assert_true(fabs(g[1] - (62.5 + p.leg[0].neutral_y_mm)) < 0.1);
}

/* Constant vx and turn from rest (acceleration limits high enough to switch on in one tick):
 * the odometry follows the closed-form arc x = R sin(wt), y = R (1 - cos(wt)), R = v / w. */
static void test_odometry_arc_closed_form(void **state)
{
    (void)state;
    walk_params_t p;
    walk_default_params(&p);
    p.max_acc_mm_s2 = 100000;
    p.max_turn_acc_bam_s2 = 10000000;
    static walk_t w;
    assert_int_equal(walk_init(&w, &p), WALK_OK);
    const int32_t v = 200, turn = 5215; /* 0.49999 rad/s */
    walk_in_t in = {{v, 0, turn}, DT_US};
    walk_out_t out;
    const int ticks = 1000; /* 8 s: 4 rad, most of a circle */
    for (int t = 0; t < ticks; t++) {
        walk_update(&w, &in, &out);
    }
    double om = bam_to_rad(turn), tt = ticks * DT_US * 1e-6, r = v / om;
    double x = r * sin(om * tt), y = r * (1 - cos(om * tt));
    double h = om * tt * 65536.0 / (2 * M_PI);
    h = fmod(h + 32768.0, 65536.0) - 32768.0;
    print_message("odometry arc: (%d, %d) mm vs (%.2f, %.2f), heading %d vs %.1f bam\n", out.odom.x_mm, out.odom.y_mm,
                  x, y, out.odom.heading_bam, h);
    assert_true(fabs(out.odom.x_mm - x) <= 1.0);
    assert_true(fabs(out.odom.y_mm - y) <= 1.0);
    assert_true(fabs(out.odom.heading_bam - h) <= 1.0);
}

/* Slew-limited ramps in vx, vy and turn, integrated in double tick by tick (Euler on the
 * executed velocity, heading by the midpoint rule) from the limit rule alone. */
static void test_odometry_ramp_double_integration(void **state)
{
    (void)state;
    walk_params_t p;
    walk_default_params(&p);
    p.max_acc_mm_s2 = 500;         /* 4 mm/s per tick */
    p.max_turn_acc_bam_s2 = 12500; /* 100 bam/s per tick */
    static walk_t w;
    assert_int_equal(walk_init(&w, &p), WALK_OK);
    double x = 0, y = 0, hd = 0, vx = 0, vy = 0, om = 0;
    walk_out_t out;
    for (int t = 0; t < 900; t++) {
        hal_walk_cmd_t c = {t < 400 ? 300 : -100, t < 600 ? 80 : 0, t < 300 ? 9000 : -3000};
        walk_in_t in = {c, DT_US};
        walk_update(&w, &in, &out);
        double dv = 500 * DT_US * 1e-6, dw = 12500 * DT_US * 1e-6;
        vx += fmax(-dv, fmin(dv, c.vx_mm_s - vx));
        vy += fmax(-dv, fmin(dv, c.vy_mm_s - vy));
        om += fmax(-dw, fmin(dw, c.turn_bam_s - om));
        double dth = bam_to_rad(om) * DT_US * 1e-6, mid = hd + dth / 2;
        x += (vx * cos(mid) - vy * sin(mid)) * DT_US * 1e-6;
        y += (vx * sin(mid) + vy * cos(mid)) * DT_US * 1e-6;
        hd += dth;
        assert_int_equal(out.executed.vx_mm_s, (int32_t)lround(vx));
        assert_int_equal(out.executed.turn_bam_s, (int32_t)lround(om));
    }
    double h = fmod(hd * 65536.0 / (2 * M_PI) + 32768.0, 65536.0) - 32768.0;
    print_message("odometry ramp: (%d, %d) mm vs (%.2f, %.2f), heading %d vs %.1f bam\n", out.odom.x_mm, out.odom.y_mm,
                  x, y, out.odom.heading_bam, h);
    assert_true(fabs(out.odom.x_mm - x) <= 1.0);
    assert_true(fabs(out.odom.y_mm - y) <= 1.0);
    assert_true(fabs(out.odom.heading_bam - h) <= 1.0);
}

static void test_speed_limits_and_joint_limits(void **state)
{
    (void)state;
    walk_params_t p;
    walk_default_params(&p);
    static walk_t w;
    assert_int_equal(walk_init(&w, &p), WALK_OK);
    walk_in_t in = {{100000, -100000, INT32_MAX}, DT_US};
    walk_out_t out;
    kin_leg_params_t f, h;
    kin_default_leg(&f, false);
    kin_default_leg(&h, true);
    for (int t = 0; t < 300; t++) {
        walk_update(&w, &in, &out);
        assert_true(out.executed.vx_mm_s <= p.max_vx_mm_s);
        assert_true(out.executed.vy_mm_s >= -p.max_vy_mm_s);
        assert_true(out.executed.turn_bam_s <= p.max_turn_bam_s);
        for (int l = 0; l < 4; l++) {
            bool hind = l >= 2;
            const int32_t *j = &out.leg_joint_bam[l * 3];
            int32_t j1 = hind ? -j[0] : j[0];
            const kin_leg_params_t *k = hind ? &h : &f;
            assert_true(j1 >= k->min_bam[0] && j1 <= k->max_bam[0]);
            assert_true(j[1] >= k->min_bam[1] && j[1] <= k->max_bam[1]);
            assert_true(j[2] >= k->min_bam[2] && j[2] <= k->max_bam[2]);
        }
    }
    assert_int_equal(out.executed.vx_mm_s, p.max_vx_mm_s);
    /* a body too high for the legs: every foot clamped and reported, angles still in range */
    walk_default_params(&p);
    p.height_mm = 190;
    assert_int_equal(walk_init(&w, &p), WALK_OK);
    walk_in_t still = {{0, 0, 0}, DT_US};
    walk_update(&w, &still, &out);
    assert_int_equal(out.clamp_mask, 0x0F);
    assert_int_equal(w.clamp_count, 1);
}

static void test_bad_input_leaves_state(void **state)
{
    (void)state;
    walk_params_t p;
    walk_default_params(&p);
    static walk_t w, copy;
    assert_int_equal(walk_init(&w, &p), WALK_OK);
    walk_in_t in = {{100, 0, 0}, DT_US};
    walk_out_t out;
    walk_update(&w, &in, &out);
    copy = w;
    walk_in_t bad = {{100, 0, 0}, 0};
    assert_int_equal(walk_update(&w, &bad, &out), WALK_ERR_ARG);
    bad.dt_us = -5;
    assert_int_equal(walk_update(&w, &bad, &out), WALK_ERR_ARG);
    assert_int_equal(walk_update(&w, NULL, &out), WALK_ERR_ARG);
    assert_memory_equal(&w, &copy, sizeof w);
    walk_params_t badp = p;
    badp.leg[1].down_phase_q16 = badp.leg[1].lift_phase_q16;
    assert_int_equal(walk_init(&w, &badp), WALK_ERR_PARAMS);
    badp = p;
    badp.period_us = 10;
    assert_int_equal(walk_init(&w, &badp), WALK_ERR_PARAMS);
    assert_memory_equal(&w, &copy, sizeof w);
}

static void test_deterministic(void **state)
{
    (void)state;
    walk_params_t p;
    walk_default_params(&p);
    p.hop_mm = 5;
    p.sway_mm = 4;
    static walk_t a, b;
    walk_init(&a, &p);
    walk_init(&b, &p);
    uint32_t s = 99u;
    for (int t = 0; t < 500; t++) {
        s ^= s << 13;
        s ^= s >> 17;
        s ^= s << 5;
        walk_in_t in = {{(int32_t)(s % 600) - 300, (int32_t)(s >> 8) % 200 - 100, (int32_t)(s >> 12) % 40000 - 20000},
                        DT_US};
        walk_out_t oa, ob;
        memset(&oa, 0, sizeof oa);
        memset(&ob, 0, sizeof ob);
        walk_update(&a, &in, &oa);
        walk_update(&b, &in, &ob);
        assert_memory_equal(&oa, &ob, sizeof oa);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_swing_progress_hand_cases),
        cmocka_unit_test(test_trot_phases),
        cmocka_unit_test(test_stance_counts_over_a_period),
        cmocka_unit_test(test_stance_foot_moves_with_ground),
        cmocka_unit_test(test_swing_apex_by_hand),
        cmocka_unit_test(test_odometry_arc_closed_form),
        cmocka_unit_test(test_odometry_ramp_double_integration),
        cmocka_unit_test(test_speed_limits_and_joint_limits),
        cmocka_unit_test(test_bad_input_leaves_state),
        cmocka_unit_test(test_deterministic),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
