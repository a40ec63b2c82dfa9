/* test_mht.c - the ball filter bank against a double-precision reference filter
 * (tests/ref/ref_kalman.c), closed-form motion, hand-placed gate cases and the bank's rules. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "ref/ref_kalman.h"
#include "world/mht.h"

#define PI 3.14159265358979323846

/* test-local noise: xorshift64* + Box-Muller, independent of the firmware RNG */
static uint64_t rng_s;
static double urand(void)
{
    rng_s ^= rng_s >> 12;
    rng_s ^= rng_s << 25;
    rng_s ^= rng_s >> 27;
    return (double)((rng_s * 2685821657736338717ull) >> 11) * (1.0 / 9007199254740992.0);
}
static double grand(void)
{
    double u = urand(), v = urand();
    if (u < 1e-300) {
        u = 1e-300;
    }
    return sqrt(-2.0 * log(u)) * cos(2.0 * PI * v);
}

static ref_kf_params_t ref_params(const mht_params_t *p)
{
    ref_kf_params_t r;
    r.tau_s = p->friction_tau_ms / 1000.0;
    r.accel_sigma = p->accel_sigma_mm_s2;
    r.odo_trans_frac = p->odo_trans_frac_q16 / 65536.0;
    r.odo_rot_frac = p->odo_rot_frac_q16 / 65536.0;
    r.init_vel_sigma = p->init_vel_sigma_mm_s;
    return r;
}

static void to_double_p(const mht_filter_t *f, double P[16])
{
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            P[i * 4 + j] = f->p_q4[i][j] / 16.0;
        }
    }
}

static void check_sym_pd(const mht_filter_t *f)
{
    double P[16];
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            assert_int_equal(f->p_q4[i][j], f->p_q4[j][i]);
        }
    }
    to_double_p(f, P);
    assert_true(ref_is_pd(P, 4));
}

static mht_reading_t reading(int32_t x, int32_t y, int32_t vxx, int32_t vxy, int32_t vyy)
{
    mht_reading_t z = {x, y, vxx, vxy, vyy};
    return z;
}

/* A filter with the default parameters (left in *p), started at time 0 from one reading at
 * (x_mm, y_mm) of variance 100 mm^2 (10 mm standard deviation) on each axis. */
static void start_filter(mht_params_t *p, mht_filter_t *f, int32_t x_mm, int32_t y_mm)
{
    mht_params_default(p);
    mht_reading_t z = reading(x_mm, y_mm, 100, 0, 100);
    mht_filter_start(f, p, &z, 0);
}

/* A bank with the default parameters and an all-zero input (time 0, no readings). */
static void start_bank(mht_t *m, mht_in_t *in)
{
    assert_int_equal(mht_init(m, NULL), MHT_OK);
    memset(in, 0, sizeof *in);
}

/* One step of the bank with z as the frame's only reading, at in's time; it must succeed. */
static void step_one_reading(mht_t *m, mht_in_t *in, mht_out_t *out, mht_reading_t z)
{
    in->reading_count = 1;
    in->readings[0] = z;
    assert_int_equal(mht_step(m, in, out), MHT_OK);
}

/* Long random run: thousands of 33 ms steps, a moving and turning robot, noisy readings with
 * range-dependent covariance, occlusions of up to 2 s, kicks. Fixed and double filters take
 * the same inputs; the fixed one stays within the documented bound. */
static void run_long(uint64_t seed, int steps, double *max_dp, double *max_dv, double *max_rel)
{
    mht_params_t p;
    mht_params_default(&p);
    ref_kf_params_t rp = ref_params(&p);
    rng_s = seed;
    double bx = 800, by = 200, bvx = 0, bvy = 0; /* truth, egocentric */
    mht_filter_t f;
    ref_kf_t r;
    mht_reading_t z0 = reading(800, 200, 900, 0, 900);
    mht_filter_start(&f, &p, &z0, 0);
    ref_kf_start(&r, &rp, 800, 200, 900, 0, 900);
    int occluded = 0;
    *max_dp = *max_dv = *max_rel = 0;
    const int32_t dt_us = 33333;
    const double dt = dt_us / 1e6;
    for (int k = 1; k <= steps; k++) {
        /* robot motion: random walk command, integer odometry as the firmware gets it */
        fix_odo_t m = {(int32_t)lround(grand() * 8.0), (int32_t)lround(grand() * 4.0), (bam_t)lround(grand() * 150.0)};
        double th = m.dheading_bam * 2.0 * PI / 65536.0;
        /* truth: friction, then expressed in the new robot frame */
        double fr = exp(-dt / rp.tau_s);
        bx += bvx * rp.tau_s * (1 - fr);
        by += bvy * rp.tau_s * (1 - fr);
        bvx *= fr;
        bvy *= fr;
        double c = cos(th), s = sin(th);
        double px = bx - m.dx_mm, py = by - m.dy_mm;
        bx = c * px + s * py;
        by = -s * px + c * py;
        double vx = c * bvx + s * bvy, vy = -s * bvx + c * bvy;
        bvx = vx;
        bvy = vy;
        if (urand() < 0.01) { /* kick */
            double ang = urand() * 2 * PI, sp = 500 + urand() * 1500;
            bvx = sp * cos(ang);
            bvy = sp * sin(ang);
        }
        if (hypot(bx, by) > 3000) { /* keep the ball on a field-sized patch */
            bx *= 0.5;
            by *= 0.5;
        }
        assert_int_equal(mht_filter_propagate(&f, &p, &m, dt_us), MHT_OK);
        ref_kf_propagate(&r, &rp, m.dx_mm, m.dy_mm, th, dt);
        if (occluded > 0) {
            occluded--;
        } else if (urand() < 0.005) {
            occluded = (int)(urand() * 60);
        } else {
            double range = hypot(bx, by);
            double sd = 15 + 0.05 * range;
            int32_t var = (int32_t)lround(sd * sd);
            int32_t zx = (int32_t)lround(bx + grand() * sd), zy = (int32_t)lround(by + grand() * sd);
            mht_reading_t z = reading(zx, zy, var, var / 10, var + var / 4);
            assert_int_equal(mht_filter_update(&f, &z, k), MHT_OK);
            ref_kf_update(&r, zx, zy, var, var / 10, var + var / 4);
        }
        check_sym_pd(&f);
        double dp = fmax(fabs(f.x_q8[0] / 256.0 - r.x[0]), fabs(f.x_q8[1] / 256.0 - r.x[1]));
        double dv = fmax(fabs(f.x_q8[2] / 256.0 - r.x[2]), fabs(f.x_q8[3] / 256.0 - r.x[3]));
        *max_dp = fmax(*max_dp, dp);
        *max_dv = fmax(*max_dv, dv);
        for (int i = 0; i < 4; i++) {
            double rel = fabs(f.p_q4[i][i] / 16.0 - r.P[i][i]) / r.P[i][i];
            *max_rel = fmax(*max_rel, rel);
        }
    }
}

static void test_long_runs_match_double_reference(void **state)
{
    (void)state;
    double worst_p = 0, worst_v = 0, worst_rel = 0;
    for (uint64_t seed = 1; seed <= 4; seed++) {
        double dp, dv, rel;
        run_long(seed * 0x9E3779B97F4A7C15ull, 3000, &dp, &dv, &rel);
        worst_p = fmax(worst_p, dp);
        worst_v = fmax(worst_v, dv);
        worst_rel = fmax(worst_rel, rel);
    }
    print_message("long runs (4 x 3000 steps): max |dpos| %.4f mm, |dvel| %.4f mm/s, "
                  "rel var %.2e\n",
                  worst_p, worst_v, worst_rel);
    assert_true(worst_p <= MHT_DOC_POS_ERR_MM);
    assert_true(worst_v <= MHT_DOC_VEL_ERR_MM_S);
    assert_true(worst_rel <= 0.01);
}

/* A rolling ball, no readings, robot still: x(t) = x0 + v0 tau (1 - e^-t/tau). */
static void test_friction_closed_form(void **state)
{
    (void)state;
    mht_params_t p;
    mht_filter_t f;
    start_filter(&p, &f, 0, 0);
    f.x_q8[2] = 1000 * 256; /* 1 m/s along x */
    fix_odo_t still = {0, 0, 0};
    for (int k = 0; k < 60; k++) {
        assert_int_equal(mht_filter_propagate(&f, &p, &still, 33333), MHT_OK);
    }
    double t = 60 * 0.033333, tau = 1.3;
    double want_x = 1000.0 * tau * (1 - exp(-t / tau)), want_v = 1000.0 * exp(-t / tau);
    assert_true(fabs(f.x_q8[0] / 256.0 - want_x) < 0.5);
    assert_true(fabs(f.x_q8[2] / 256.0 - want_v) < 0.5);
    assert_int_equal(f.x_q8[1], 0);
}

/* The robot turns +90 deg: a ball straight ahead at 1 m is now 1 m to the right (y = -1000);
 * then it walks 300 mm forward (x) and 200 mm left: the ball moves to (-300, -1200). */
static void test_odometry_moves_ball(void **state)
{
    (void)state;
    mht_params_t p;
    mht_filter_t f;
    start_filter(&p, &f, 1000, 0);
    fix_odo_t turn = {0, 0, 16384};
    assert_int_equal(mht_filter_propagate(&f, &p, &turn, 0), MHT_OK);
    assert_true(abs(f.x_q8[0]) <= 2);
    assert_true(abs(f.x_q8[1] + 1000 * 256) <= 2);
    /* the variance gained the rotation error: (0.1 * pi/2 * 1000)^2 = 24674 mm^2 */
    assert_true(fabs(f.p_q4[0][0] / 16.0 - (100 + 24674.0)) < 30);
    fix_odo_t walk = {300, 200, 0};
    assert_int_equal(mht_filter_propagate(&f, &p, &walk, 0), MHT_OK);
    assert_true(abs(f.x_q8[0] + 300 * 256) <= 3);
    assert_true(abs(f.x_q8[1] + 1200 * 256) <= 3);
    check_sym_pd(&f);
}

static void test_distance_matches_reference(void **state)
{
    (void)state;
    mht_params_t p;
    mht_params_default(&p);
    ref_kf_params_t rp = ref_params(&p);
    rng_s = 77;
    for (int k = 0; k < 200; k++) {
        int32_t v = 50 + (int32_t)(urand() * 20000);
        mht_reading_t z0 = reading((int32_t)(urand() * 4000 - 2000), (int32_t)(urand() * 4000 - 2000), v, v / 3, v * 2);
        mht_filter_t f;
        ref_kf_t r;
        mht_filter_start(&f, &p, &z0, 0);
        ref_kf_start(&r, &rp, z0.x_mm, z0.y_mm, v, v / 3, v * 2);
        mht_reading_t z = reading(z0.x_mm + (int32_t)(grand() * 300), z0.y_mm + (int32_t)(grand() * 300), v / 2, 0,
                                  v / 2);
        double want = ref_kf_distance2(&r, z.x_mm, z.y_mm, v / 2, 0, v / 2);
        double got = mht_filter_distance(&f, &z) / 65536.0;
        assert_true(fabs(got - want) <= 1e-3 * want + 1e-4);
    }
}

/* Readings placed by hand at d2 = 8.5 and 9.5 from a fresh filter: d2 for a reading at offset
 * (dx, 0) with P = R = s^2 I is dx^2 / (2 s^2). s = 40 mm: dx = sqrt(8.5 * 3200) = 164.9. */
static void test_gate(void **state)
{
    (void)state;
    mht_t m;
    mht_in_t in;
    mht_out_t out;
    start_bank(&m, &in);
    step_one_reading(&m, &in, &out, reading(1000, 0, 1600, 0, 1600));
    assert_int_equal(out.count, 1);
    assert_int_equal(out.spawned_mask, 1);
    mht_t copy = m;
    step_one_reading(&m, &in, &out, reading(1165, 0, 1600, 0, 1600)); /* d2 = 165^2/3200 = 8.51 */
    assert_int_equal(out.count, 1);
    assert_int_equal(out.spawned_mask, 0);
    assert_int_equal(out.assoc[0], 0);
    m = copy;
    step_one_reading(&m, &in, &out, reading(1175, 0, 1600, 0, 1600)); /* d2 = 175^2/3200 = 9.57 */
    assert_int_equal(out.count, 2);
    assert_int_equal(out.spawned_mask, 1);
}

static void test_prune_when_covering_field(void **state)
{
    (void)state;
    mht_t m;
    mht_in_t in;
    mht_out_t out;
    start_bank(&m, &in);
    step_one_reading(&m, &in, &out, reading(500, 0, 400, 0, 400));
    in.reading_count = 0;
    int pruned_at = -1;
    for (int k = 1; k < 400 && pruned_at < 0; k++) {
        in.t_us = k * 33333;
        assert_int_equal(mht_step(&m, &in, &out), MHT_OK);
        if (!out.valid) {
            pruned_at = k;
            assert_int_equal(out.pruned_mask, 1);
        }
    }
    /* velocity std 1500 mm/s spreads the position: var_xx + var_yy > 2 * 1500^2 after
     * t with 2 * (1500 tau (1 - e^-t/tau))^2 > 4.5e6, i.e. t > 1.36 s (41 steps), a little
     * later with friction shrinking the spread; check the order of magnitude by hand. */
    assert_true(pruned_at >= 35 && pruned_at <= 80);
    assert_int_equal(m.counters.pruned, 1);
}

static void test_full_bank_evicts_least_likely(void **state)
{
    (void)state;
    mht_t m;
    mht_in_t in;
    mht_out_t out;
    start_bank(&m, &in);
    /* 8 filters 1 m apart; slot 3 gets the largest variance */
    for (int i = 0; i < MHT_CAPACITY; i++) {
        int32_t v = i == 3 ? 90000 : 400 + i;
        step_one_reading(&m, &in, &out, reading(-3500 + 1000 * i, 0, v, 0, v));
    }
    assert_int_equal(out.count, MHT_CAPACITY);
    step_one_reading(&m, &in, &out, reading(0, 2500, 400, 0, 400));
    assert_int_equal(out.assoc[0], 3);
    assert_int_equal(out.spawned_mask, 1);
    assert_int_equal(m.counters.evicted, 1);
    assert_int_equal(m.filters[3].x_q8[1], 2500 * 256);
    /* a newcomer less likely than every filter is dropped, the bank unchanged */
    mht_filter_t before[MHT_CAPACITY];
    memcpy(before, m.filters, sizeof before);
    step_one_reading(&m, &in, &out, reading(0, -19000, 1 << 22, 0, 1 << 22)); /* d2 ~ 86: no gate */
    assert_int_equal(out.assoc[0], -1);
    assert_int_equal(m.counters.dropped, 1);
    assert_memory_equal(before, m.filters, sizeof before);
}

static void test_bad_input_leaves_state(void **state)
{
    (void)state;
    mht_t m;
    mht_in_t in;
    mht_out_t out;
    start_bank(&m, &in);
    in.t_us = 1000000;
    step_one_reading(&m, &in, &out, reading(500, 0, 400, 0, 400));
    mht_t copy = m;
    const mht_reading_t bad[] = {
        {500, 0, 0, 0, 400},     /* zero variance */
        {500, 0, 400, 400, 400}, /* singular */
        {500, 0, 400, 500, 400}, /* indefinite */
        {500, 0, -5, 0, 400},    /* negative */
        {30000, 0, 400, 0, 400}, /* out of range */
        {0, 0, MHT_R_MAX_MM2 + 1, 0, 400},
    };
    in.t_us = 2000000;
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        in.readings[1] = bad[i];
        in.reading_count = 2;
        assert_int_equal(mht_step(&m, &in, &out), MHT_ERR_ARG);
        copy.counters.rejected++;
        assert_memory_equal(&copy, &m, sizeof m);
    }
    in.reading_count = MHT_MAX_READINGS + 1;
    assert_int_equal(mht_step(&m, &in, &out), MHT_ERR_ARG);
    copy.counters.rejected++;
    in.reading_count = 1;
    in.t_us = 999999; /* backwards */
    assert_int_equal(mht_step(&m, &in, &out), MHT_ERR_TIME);
    copy.counters.rejected++;
    assert_memory_equal(&copy, &m, sizeof m);
    mht_params_t p;
    mht_params_default(&p);
    p.friction_tau_ms = 0;
    assert_int_equal(mht_init(&m, &p), MHT_ERR_ARG);
    assert_memory_equal(&copy, &m, sizeof m);
}

/* The bank with clutter: a true ball seen most frames, false readings anywhere 20 % of frames.
 * Invariants every step, the best estimate near the truth, and determinism. */
static void bank_run(mht_t *m, uint64_t seed, int *near, int *seen)
{
    rng_s = seed;
    assert_int_equal(mht_init(m, NULL), MHT_OK);
    double bx = 1000, by = 0;
    *near = *seen = 0;
    for (int k = 0; k < 2000; k++) {
        mht_in_t in;
        memset(&in, 0, sizeof in);
        in.t_us = (int64_t)k * 33333;
        bx = 1000 + 600 * sin(k * 0.01);
        by = 400 * cos(k * 0.013);
        if (urand() < 0.85) {
            in.readings[in.reading_count++] = reading((int32_t)lround(bx + grand() * 30),
                                                      (int32_t)lround(by + grand() * 30), 900, 0, 900);
        }
        if (urand() < 0.2) {
            in.readings[in.reading_count++] = reading((int32_t)(urand() * 4000 - 2000),
                                                      (int32_t)(urand() * 4000 - 2000), 2500, 0, 2500);
        }
        mht_out_t out;
        assert_int_equal(mht_step(m, &in, &out), MHT_OK);
        assert_true(out.count <= MHT_CAPACITY);
        for (int i = 0; i < MHT_CAPACITY; i++) {
            if (m->filters[i].active) {
                check_sym_pd(&m->filters[i]);
            }
        }
        if (k > 30 && out.valid) {
            (*seen)++;
            if (hypot(out.x_mm - bx, out.y_mm - by) < 150) {
                (*near)++;
            }
        }
    }
}

static void test_bank_with_clutter(void **state)
{
    (void)state;
    static mht_t a, b;
    int near, seen, near2, seen2;
    bank_run(&a, 5, &near, &seen);
    bank_run(&b, 5, &near2, &seen2);
    assert_memory_equal(&a, &b, sizeof a); /* same seed, same bytes */
    print_message("bank with clutter: best within 150 mm in %d of %d steps, spawned %u "
                  "evicted %u pruned %u\n",
                  near, seen, a.counters.spawned, a.counters.evicted, a.counters.pruned);
    assert_true(near >= seen * 9 / 10);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_long_runs_match_double_reference),
        cmocka_unit_test(test_friction_closed_form),
        cmocka_unit_test(test_odometry_moves_ball),
        cmocka_unit_test(test_distance_matches_reference),
        cmocka_unit_test(test_gate),
        cmocka_unit_test(test_prune_when_covering_field),
        cmocka_unit_test(test_full_bank_evicts_least_likely),
        cmocka_unit_test(test_bad_input_leaves_state),
        cmocka_unit_test(test_bank_with_clutter),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
