/* test_loc.c - Sensor Resetting Localization against hand-computed cases and double-precision
 * references (motion model statistics, sensor likelihoods, resampling shares, resetting). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>
#include <math.h>

#include "loc/loc.h"

#define PI 3.14159265358979323846
#define BAM_PER_RAD (65536.0 / (2.0 * PI))

static loc_t g_loc; /* 40 KB: keep it off the stack */

static void params_four_beacons(loc_params_t *prm, uint16_t count)
{
    loc_default_params(prm);
    prm->particle_count = count;
    prm->landmark_count = 4;
    /* Beacon-like landmarks outside the field corners' lines (2004 layout is similar). */
    prm->landmarks[0] = (loc_landmark_t){-1350, 1550};
    prm->landmarks[1] = (loc_landmark_t){1350, 1550};
    prm->landmarks[2] = (loc_landmark_t){-1350, -1550};
    prm->landmarks[3] = (loc_landmark_t){1350, -1550};
}

/* The same with the particle count fixed (KLD-sampling off): the tests of SRL's shares and
 * resets count particles of a cloud of known size. */
static void params_fixed_count(loc_params_t *prm, uint16_t count)
{
    params_four_beacons(prm, count);
    prm->kld_min_particles = 0;
}

static double wrap_rad(double a)
{
    while (a > PI)
        a -= 2 * PI;
    while (a < -PI)
        a += 2 * PI;
    return a;
}

/* The true observation of landmark k from a pose, in double precision. */
static loc_obs_t true_obs(const loc_params_t *prm, double x, double y, double h_rad, uint8_t k, double noise_b,
                          double noise_d)
{
    double dx = prm->landmarks[k].x_mm - x, dy = prm->landmarks[k].y_mm - y;
    loc_obs_t o;
    o.landmark = k;
    o.has_distance = true;
    o.bearing_bam = (bam_t)lround(wrap_rad(atan2(dy, dx) - h_rad + noise_b) * BAM_PER_RAD);
    o.distance_mm = (int32_t)lround(hypot(dx, dy) + noise_d);
    o.sigma_bearing_bam = (bam_t)lround(0.05 * BAM_PER_RAD);
    o.sigma_distance_mm = (int32_t)lround(0.15 * hypot(dx, dy) + 50);
    return o;
}

static void test_motion_model_mean_and_spread(void **state)
{
    (void)state;
    loc_params_t prm;
    params_four_beacons(&prm, LOC_MAX_PARTICLES);
    assert_int_equal(loc_init(&g_loc, &prm), LOC_OK);
    double h0 = 30.0 * PI / 180.0;
    fix_pose_t start = {0, 0, (bam_t)lround(h0 * BAM_PER_RAD)};
    loc_set_pose(&g_loc, &start, 0, 0);
    fix_odo_t od = {100, 20, (bam_t)lround(10.0 * PI / 180.0 * BAM_PER_RAD)};
    loc_predict(&g_loc, &od);
    /* Reference: the mean displacement is the odometry rotated by the start heading; each body-
     * frame component has sigma_t, the heading sigma_r, from the documented formulas. */
    double d = hypot(100, 20);
    double sigma_t = prm.trans_fixed_mm + prm.trans_per_mm_q16 / 65536.0 * d;
    double sigma_r = prm.rot_fixed_bam + prm.rot_per_bam_q16 / 65536.0 * od.dheading_bam +
                     prm.rot_per_mm_q16 / 65536.0 * d;
    double mx = 100 * cos(h0) - 20 * sin(h0), my = 100 * sin(h0) + 20 * cos(h0);
    double sum_b[2] = {0, 0}, sq_b[2] = {0, 0}, sh = 0, sqh = 0;
    int n = prm.particle_count;
    for (int i = 0; i < n; i++) {
        double gx = g_loc.p.x_mm[i], gy = g_loc.p.y_mm[i];
        double bx = gx * cos(h0) + gy * sin(h0), by = -gx * sin(h0) + gy * cos(h0);
        sum_b[0] += bx;
        sum_b[1] += by;
        sq_b[0] += (bx - 100) * (bx - 100);
        sq_b[1] += (by - 20) * (by - 20);
        double dh = wrap_rad((g_loc.p.heading_bam[i] - start.heading_bam) / BAM_PER_RAD) * BAM_PER_RAD;
        sh += dh;
        sqh += (dh - od.dheading_bam) * (dh - od.dheading_bam);
    }
    double ex = 0, ey = 0;
    for (int i = 0; i < n; i++) {
        ex += g_loc.p.x_mm[i];
        ey += g_loc.p.y_mm[i];
    }
    /* Mean within 4 standard errors; spread within 15 percent (512 samples: ~3 percent s.e.). */
    assert_true(fabs(ex / n - mx) < 4 * sigma_t / sqrt(n) + 1.0);
    assert_true(fabs(ey / n - my) < 4 * sigma_t / sqrt(n) + 1.0);
    assert_true(fabs(sh / n - od.dheading_bam) < 4 * sigma_r / sqrt(n) + 1.0);
    for (int k = 0; k < 2; k++) {
        double s = sqrt(sq_b[k] / n);
        assert_true(fabs(s - sigma_t) < 0.15 * sigma_t);
    }
    assert_true(fabs(sqrt(sqh / n) - sigma_r) < 0.15 * sigma_r);
}

static void test_sensor_model_hand_cases(void **state)
{
    (void)state;
    loc_params_t prm;
    params_four_beacons(&prm, 10);
    prm.landmarks[0] = (loc_landmark_t){1000, 0};
    fix_pose_t pose = {0, 0, 0};
    bam_t sb = 1000; /* sigma of the bearing */
    loc_obs_t o = {0, true, 0, 1000, sb, 100};
    /* Perfect observation: exponent 0. */
    assert_int_equal(loc_obs_exponent_q16(&prm, &pose, &o, 1), 0);
    /* One sigma of bearing: 1/2. One sigma of distance: 1/2. Both: 1. */
    o.bearing_bam = sb;
    assert_int_equal(loc_obs_exponent_q16(&prm, &pose, &o, 1), 32768);
    o.bearing_bam = 0;
    o.distance_mm = 1100;
    assert_int_equal(loc_obs_exponent_q16(&prm, &pose, &o, 1), 32768);
    o.bearing_bam = -sb;
    assert_int_equal(loc_obs_exponent_q16(&prm, &pose, &o, 1), 65536);
    /* Two sigma of distance, bearing only ignores it: 2 and 0. */
    o.bearing_bam = 0;
    o.distance_mm = 800;
    assert_int_equal(loc_obs_exponent_q16(&prm, &pose, &o, 1), 2 * 65536);
    o.has_distance = false;
    assert_int_equal(loc_obs_exponent_q16(&prm, &pose, &o, 1), 0);
    /* Heading matters: facing +90 deg, the landmark straight ahead in x is at bearing -90 deg. */
    pose.heading_bam = 16384;
    o.bearing_bam = -16384;
    assert_int_equal(loc_obs_exponent_q16(&prm, &pose, &o, 1), 0);
    /* A wildly wrong bearing is clamped at 16 sigma: 16^2/2 = 128, capped at LOC_EXP_MAX (64)
     * when the outlier floor is above both, at the floor by default (its own test below). */
    o.bearing_bam = 16384;
    o.sigma_bearing_bam = 100;
    prm.outlier_exp_q16 = 200 * 65536;
    assert_int_equal(loc_obs_exponent_q16(&prm, &pose, &o, 1), 64 * 65536);
    loc_default_params(&prm);
    prm.landmarks[0] = (loc_landmark_t){1000, 0};
    prm.landmark_count = 4;
    assert_int_equal(loc_obs_exponent_q16(&prm, &pose, &o, 1), prm.outlier_exp_q16);
}

/* The outlier floor: an observation no nearby pose explains costs at most outlier_exp_q16, and
 * observations below it are untouched (hand-computed: 1 sigma of bearing = 1/2, 5 sigma = 12.5). */
static void test_outlier_costs_at_most_the_floor(void **state)
{
    (void)state;
    loc_params_t prm;
    params_four_beacons(&prm, 10);
    prm.landmarks[0] = (loc_landmark_t){1000, 0};
    prm.outlier_exp_q16 = 8 * 65536;
    const fix_pose_t pose = {0, 0, 0};
    loc_obs_t o[2] = {{0, false, 1000, 1000, 1000, 100}, {0, false, 0, 0, 1000, 100}};
    assert_int_equal(loc_obs_exponent_q16(&prm, &pose, &o[0], 1), 32768);
    o[0].bearing_bam = 5000; /* 5 sigma: 12.5 > 8 */
    assert_int_equal(loc_obs_exponent_q16(&prm, &pose, &o[0], 1), 8 * 65536);
    /* Per observation: the outlier's floor plus the good one's 0 (not a floor on the sum). */
    assert_int_equal(loc_obs_exponent_q16(&prm, &pose, o, 2), 8 * 65536);
    o[1].bearing_bam = 2000; /* 2 sigma: 2 */
    assert_int_equal(loc_obs_exponent_q16(&prm, &pose, o, 2), 10 * 65536);
    /* A floor of zero or below is refused at init. */
    prm.outlier_exp_q16 = 0;
    assert_int_equal(loc_init(&g_loc, &prm), LOC_ERR_ARG);
}

static void test_resampling_keeps_the_weights_meaning(void **state)
{
    (void)state;
    loc_params_t prm;
    params_fixed_count(&prm, 400);
    prm.landmarks[0] = (loc_landmark_t){1000, 0};
    assert_int_equal(loc_init(&g_loc, &prm), LOC_OK);
    /* Half the particles at x=0, half at x=500, all facing the landmark. The clusters are
     * contiguous: systematic resampling's count is then within one of N * share; interleaved
     * weights alias with its evenly spaced pointers (right only in expectation over u0). */
    for (int i = 0; i < 400; i++) {
        g_loc.p.x_mm[i] = (i >= 200) ? 500 : 0;
        g_loc.p.y_mm[i] = 0;
        g_loc.p.heading_bam[i] = 0;
    }
    /* Distance 1000 +- 250: x=0 fits exactly (e = 0), x=500 is 2 sigma off (e = 2). */
    loc_obs_t o = {0, true, 0, 1000, 2000, 250};
    loc_sense_report_t rep;
    assert_int_equal(loc_sense(&g_loc, &o, 1, &rep), LOC_OK);
    assert_int_equal(rep.reset_count, 0);
    int far = 0;
    for (int i = 0; i < 400; i++) {
        far += g_loc.p.x_mm[i] == 500;
    }
    double share = exp(-2.0) / (1.0 + exp(-2.0)); /* 0.1192 */
    /* Systematic resampling: the count is within one of N * share. */
    assert_true(fabs(far - 400 * share) <= 1.0 + 400 * 1e-4);
    /* The mean per-observation likelihood: (1 + e^-2) / 2. */
    assert_true(fabs(rep.mean_likelihood_q16 / 65536.0 - (1 + exp(-2.0)) / 2) < 1e-3);
}

/* Reset poses come from the observations with a distance when there are any: with a ranged
 * beacon and a bearing-only one, every reset particle lies on the ranged beacon's circle
 * (within 4 sigma of the distance), none on the bearing-only one's 3.3 m ray. */
static void test_reset_draws_from_ranged_observations(void **state)
{
    (void)state;
    loc_params_t prm;
    params_fixed_count(&prm, 200);
    prm.max_reset_q16 = 65536; /* let the whole cloud reset */
    assert_int_equal(loc_init(&g_loc, &prm), LOC_OK);
    const fix_pose_t wrong = {1800, 1200, 0};
    loc_set_pose(&g_loc, &wrong, 0, 0);
    loc_obs_t o[2] = {true_obs(&prm, -600, -300, 1.0, 0, 0, 0), true_obs(&prm, -600, -300, 1.0, 3, 0, 0)};
    o[0].has_distance = false;
    const double d3 = o[1].distance_mm, sd3 = o[1].sigma_distance_mm;
    loc_sense_report_t rep = {0};
    for (int f = 0; f < 30 && rep.reset_count < 150; f++) {
        assert_int_equal(loc_sense(&g_loc, o, 2, &rep), LOC_OK);
    }
    assert_true(rep.reset_count >= 150);
    /* The reset particles fill the slots after the kept ones (loc_sense's order). */
    for (uint32_t i = 200u - rep.reset_count; i < 200u; i++) {
        const double r = hypot(g_loc.p.x_mm[i] - prm.landmarks[3].x_mm, g_loc.p.y_mm[i] - prm.landmarks[3].y_mm);
        const bool clamped = abs(g_loc.p.x_mm[i]) == prm.field_half_length_mm ||
                             abs(g_loc.p.y_mm[i]) == prm.field_half_width_mm;
        assert_true(clamped || fabs(r - d3) <= 4 * sd3);
    }
}

/* The mean exponent, under the frame's observations, of the particles a reset drew, after one
 * kidnapped frame with the given candidate budget (the same seed and frame every time). */
static double reset_quality(uint16_t budget, uint16_t *n_reset)
{
    loc_params_t prm;
    params_fixed_count(&prm, 200);
    prm.reset_candidate_budget = budget;
    assert_int_equal(loc_init(&g_loc, &prm), LOC_OK);
    const fix_pose_t wrong = {1800, 1200, 0};
    loc_set_pose(&g_loc, &wrong, 0, 0);
    loc_obs_t o[3] = {true_obs(&prm, -600, -300, 1.0, 0, 0, 0), true_obs(&prm, -600, -300, 1.0, 2, 0, 0),
                      true_obs(&prm, -600, -300, 1.0, 3, 0, 0)};
    loc_sense_report_t rep = {0};
    assert_int_equal(loc_sense(&g_loc, o, 3, &rep), LOC_OK);
    double sum = 0.0;
    for (uint32_t i = 200u - rep.reset_count; i < 200u; i++) {
        const fix_pose_t p = {g_loc.p.x_mm[i], g_loc.p.y_mm[i], g_loc.p.heading_bam[i]};
        sum += loc_obs_exponent_q16(&prm, &p, o, 3) / 65536.0;
    }
    *n_reset = rep.reset_count;
    return rep.reset_count > 0 ? sum / rep.reset_count : 0.0;
}

/* The candidate budget bounds a reset frame's work and keeps its point: with a budget of one
 * candidate per reset particle the resets are plain draws from the observations; with four
 * each (the most) every reset particle is the best of four, so the reset particles explain the
 * observations better on average (the minimum of four draws is stochastically smaller). A
 * budget of 0 is refused. */
static void test_reset_candidate_budget(void **state)
{
    (void)state;
    uint16_t n1 = 0, n4 = 0;
    const double q1 = reset_quality(1, &n1); /* fewer than the resets: one each */
    const double q4 = reset_quality(1000, &n4);
    assert_true(n1 >= 90 && n1 == n4);
    print_message("reset particles' mean exponent: %.2f with one candidate, %.2f with four\n", q1, q4);
    assert_true(q4 < 0.9 * q1);
    loc_params_t prm;
    params_four_beacons(&prm, 200);
    prm.reset_candidate_budget = 0;
    assert_int_equal(loc_init(&g_loc, &prm), LOC_ERR_ARG);
}

static void test_reset_triggers_and_does_not(void **state)
{
    (void)state;
    loc_params_t prm;
    params_fixed_count(&prm, 200);
    assert_int_equal(loc_init(&g_loc, &prm), LOC_OK);
    fix_pose_t truth = {300, -200, 4000};
    loc_set_pose(&g_loc, &truth, 0, 0);
    loc_obs_t o[2] = {true_obs(&prm, 300, -200, 4000 / BAM_PER_RAD, 0, 0, 0),
                      true_obs(&prm, 300, -200, 4000 / BAM_PER_RAD, 1, 0, 0)};
    loc_sense_report_t rep;
    loc_obs_t far[2] = {true_obs(&prm, -1500, 900, -2.0, 2, 0, 0), true_obs(&prm, -1500, 900, -2.0, 3, 0, 0)};
    /* loc.h: the share reset is 1 - p_s / threshold (at most max_reset), p_s the mean
     * likelihood smoothed with gain 1/4 from 0 at init: the recurrence is followed here in
     * double precision and the reset counts compared with it. */
    const double thr = prm.reset_threshold_q16 / 65536.0, gain = 0.25;
    double ps = 0.0;
    for (int f = 0; f < 6; f++) {
        assert_int_equal(loc_sense(&g_loc, o, 2, &rep), LOC_OK);
        const double p = rep.mean_likelihood_q16 / 65536.0;
        assert_true(p > 0.9); /* particles at the truth explain the view */
        ps += gain * (p - ps);
        assert_int_equal(rep.reset_count, 0); /* p_s >= 0.25 from the first frame */
    }
    /* One frame of observations from across the field (an outlier): p ~ 0, but p_s stays far
     * above the threshold, so nothing is reset. */
    assert_int_equal(loc_sense(&g_loc, far, 2, &rep), LOC_OK);
    assert_true(rep.mean_likelihood_q16 < 66); /* under 0.001 */
    ps += gain * (0.0 - ps);
    assert_true(ps > thr);
    assert_int_equal(rep.reset_count, 0);
    /* Now the robot is kidnapped there: p ~ 0 frame after frame; the first reset comes on the
     * first frame where p_s < threshold, with the share the rule gives. */
    int first = -1;
    for (int f = 0; f < 20 && first < 0; f++) {
        assert_int_equal(loc_sense(&g_loc, far, 2, &rep), LOC_OK);
        assert_true(rep.mean_likelihood_q16 < 66);
        ps += gain * (0.0 - ps);
        assert_true(fabs(ps - thr) > 0.01 * thr); /* not on the edge: the frame is exact */
        if (ps >= thr) {
            assert_int_equal(rep.reset_count, 0);
        } else {
            const double share = fmin(0.5, 1.0 - ps / thr);
            assert_true(fabs(rep.reset_count - 200.0 * share) <= 2.0);
            first = f;
        }
    }
    assert_true(first > 0 && first < 10); /* several frames, not one, and not many */
    assert_true(rep.reset_count <= 100);  /* max_reset = 1/2 of 200 */
    /* Still there: the reset particles explain the view, the cloud follows them, the estimate
     * is at the kidnapped pose (within 200 mm and 10 deg) and the resets stop. */
    for (int f = 0; f < 15; f++) {
        assert_int_equal(loc_sense(&g_loc, far, 2, &rep), LOC_OK);
    }
    loc_estimate_t est;
    loc_estimate(&g_loc, &est);
    assert_true(hypot(est.pose.x_mm + 1500.0, est.pose.y_mm - 900.0) < 200.0);
    assert_true(fabs(remainder(est.pose.heading_bam / BAM_PER_RAD + 2.0, 2 * PI)) < 10.0 * PI / 180.0);
    assert_int_equal(rep.reset_count, 0);
}

static void test_bad_input_changes_nothing(void **state)
{
    (void)state;
    loc_params_t prm;
    params_four_beacons(&prm, 100);
    assert_int_equal(loc_init(&g_loc, &prm), LOC_OK);
    static loc_t before;
    memcpy(&before, &g_loc, sizeof before);
    loc_obs_t o = {7, true, 0, 1000, 500, 100}; /* landmark 7 does not exist */
    assert_int_equal(loc_sense(&g_loc, &o, 1, NULL), LOC_ERR_ARG);
    o.landmark = 0;
    o.sigma_bearing_bam = 0;
    assert_int_equal(loc_sense(&g_loc, &o, 1, NULL), LOC_ERR_ARG);
    o.sigma_bearing_bam = 500;
    o.sigma_distance_mm = -1;
    assert_int_equal(loc_sense(&g_loc, &o, 1, NULL), LOC_ERR_ARG);
    loc_obs_t many[LOC_MAX_OBS + 1];
    memset(many, 0, sizeof many);
    assert_int_equal(loc_sense(&g_loc, many, LOC_MAX_OBS + 1, NULL), LOC_ERR_ARG);
    assert_memory_equal(&before, &g_loc, sizeof before);
    prm.particle_count = LOC_MAX_PARTICLES + 1;
    assert_int_equal(loc_init(&g_loc, &prm), LOC_ERR_ARG);
    assert_memory_equal(&before, &g_loc, sizeof before);
}

/* From a uniform prior, a robot standing still and seeing two beacons per frame (alternating
 * pairs, as a head scan would) is found within a few frames. */
static void run_convergence(uint64_t seed, double x, double y, double h, double *err_mm, double *err_deg, int *frames)
{
    loc_params_t prm;
    params_four_beacons(&prm, 200);
    prm.seed = seed;
    assert_int_equal(loc_init(&g_loc, &prm), LOC_OK);
    uint32_t noise = (uint32_t)seed * 2654435761u;
    loc_estimate_t est;
    *frames = -1;
    for (int f = 0; f < 60; f++) {
        fix_odo_t still = {0, 0, 0};
        loc_predict(&g_loc, &still);
        loc_obs_t o[2];
        for (int k = 0; k < 2; k++) {
            noise = noise * 1664525u + 1013904223u;
            double nb = ((noise >> 8) / 16777216.0 - 0.5) * 0.04; /* +-1.1 deg */
            double nd = ((noise & 0xff) / 256.0 - 0.5) * 60.0;    /* +-30 mm */
            o[k] = true_obs(&prm, x, y, h, (uint8_t)((f % 2) * 2 + k), nb, nd);
        }
        assert_int_equal(loc_sense(&g_loc, o, 2, NULL), LOC_OK);
        loc_estimate(&g_loc, &est);
        double e = hypot(est.pose.x_mm - x, est.pose.y_mm - y);
        if (e < 200 && *frames < 0) {
            *frames = f + 1;
        }
    }
    *err_mm = hypot(est.pose.x_mm - x, est.pose.y_mm - y);
    *err_deg = fabs(wrap_rad(est.pose.heading_bam / BAM_PER_RAD - h)) * 180 / PI;
}

static void test_global_localisation_converges(void **state)
{
    (void)state;
    const double poses[4][3] = {{0, 0, 0}, {1200, 800, 2.5}, {-1600, -900, -1.0}, {500, -300, 3.0}};
    for (int i = 0; i < 4; i++) {
        double e_mm, e_deg;
        int frames;
        run_convergence((uint64_t)i + 1, poses[i][0], poses[i][1], poses[i][2], &e_mm, &e_deg, &frames);
        print_message("pose %d: error %.0f mm %.1f deg after 60 frames; under 200 mm after %d frames\n", i, e_mm, e_deg,
                      frames);
        assert_true(e_mm < 100);
        assert_true(e_deg < 5);
        assert_true(frames > 0 && frames <= 30);
    }
}

/* The estimate of a cloud on a narrow field (its sums in 32-bit products) and on a wide one
 * (64-bit), each against the weighted mean and covariance in double precision: every particle
 * lies within the mean's radius of the mode, so the estimate is the whole cloud's mean; and
 * the cached rotations give what fresh ones give. */
static void check_estimate_against_double(int32_t half_length_mm, int32_t half_width_mm, int32_t cx, int32_t cy)
{
    loc_params_t prm;
    params_four_beacons(&prm, 300);
    prm.field_half_length_mm = half_length_mm;
    prm.field_half_width_mm = half_width_mm;
    assert_int_equal(loc_init(&g_loc, &prm), LOC_OK);
    const fix_pose_t p0 = {cx, cy, 3000};
    loc_set_pose(&g_loc, &p0, 60, 400);
    double sw = 0, sx = 0, sy = 0, sc = 0, ss = 0;
    for (uint32_t i = 0; i < 300; i++) {
        g_loc.p.weight_q16[i] = (q16_t)(20000 + (int32_t)((i * 7919u) % 45537u)); /* up to 2^16 */
        const double w = g_loc.p.weight_q16[i], h = g_loc.p.heading_bam[i] / BAM_PER_RAD;
        sw += w;
        sx += w * g_loc.p.x_mm[i];
        sy += w * g_loc.p.y_mm[i];
        sc += w * cos(h);
        ss += w * sin(h);
    }
    const double mx = sx / sw, my = sy / sw, mh = atan2(ss, sc);
    double cxx = 0, cxy = 0, cyy = 0;
    for (uint32_t i = 0; i < 300; i++) {
        const double w = g_loc.p.weight_q16[i], dx = g_loc.p.x_mm[i] - mx, dy = g_loc.p.y_mm[i] - my;
        cxx += w * dx * dx;
        cxy += w * dx * dy;
        cyy += w * dy * dy;
    }
    loc_estimate_t est;
    loc_estimate(&g_loc, &est); /* rotations computed afresh (no motion update yet) */
    assert_true(fabs(est.pose.x_mm - mx) <= 1.0 && fabs(est.pose.y_mm - my) <= 1.0);
    assert_true(fabs(wrap_rad(est.pose.heading_bam / BAM_PER_RAD - mh)) * BAM_PER_RAD <= 2.0);
    /* the estimate centres on its own (rounded) mean: a 1 mm shift changes cov by < 1 mm * 2 * 60 */
    assert_true(fabs((double)est.cov_xx_mm2 - cxx / sw) <= 130.0 && fabs((double)est.cov_yy_mm2 - cyy / sw) <= 130.0);
    assert_true(fabs((double)est.cov_xy_mm2 - cxy / sw) <= 130.0);
    /* a motion update of zero caches every particle's rotation: the same estimate */
    const fix_odo_t still = {0, 0, 0};
    g_loc.params.trans_fixed_mm = 0;
    g_loc.params.rot_fixed_bam = 0;
    loc_predict(&g_loc, &still);
    loc_estimate_t est2;
    loc_estimate(&g_loc, &est2);
    assert_int_equal(est.pose.x_mm, est2.pose.x_mm);
    assert_int_equal(est.pose.y_mm, est2.pose.y_mm);
    assert_int_equal(est.pose.heading_bam, est2.pose.heading_bam);
    assert_true(est.cov_xx_mm2 == est2.cov_xx_mm2 && est.cov_xy_mm2 == est2.cov_xy_mm2 &&
                est.cov_yy_mm2 == est2.cov_yy_mm2 && est.var_heading_bam2 == est2.var_heading_bam2);
    assert_int_equal(est.sigma_pos_mm, est2.sigma_pos_mm);
}

static void test_estimate_narrow_and_wide_fields(void **state)
{
    (void)state;
    check_estimate_against_double(2100, 1350, 300, -200);   /* the 2004 field: 32-bit sums */
    check_estimate_against_double(2100, 1350, -2000, 1300); /* at a corner */
    check_estimate_against_double(9000, 6000, 8500, -5500); /* a wide field: 64-bit sums */
}

static void test_covariance_grows_without_landmarks(void **state)
{
    (void)state;
    loc_params_t prm;
    params_four_beacons(&prm, 300);
    assert_int_equal(loc_init(&g_loc, &prm), LOC_OK);
    fix_pose_t p0 = {0, 0, 0};
    loc_set_pose(&g_loc, &p0, 20, 100);
    g_loc.last_likelihood_q16 = prm.reset_threshold_q16; /* as after good observations */
    loc_estimate_t est;
    loc_estimate(&g_loc, &est);
    int32_t sigma_prev = est.sigma_pos_mm;
    q16_t conf_prev = est.confidence_q16;
    fix_odo_t walk = {10, 0, 0}; /* walking forward, nothing in view */
    for (int step = 0; step < 4; step++) {
        for (int f = 0; f < 30; f++) {
            loc_predict(&g_loc, &walk);
        }
        loc_estimate(&g_loc, &est);
        assert_true(est.sigma_pos_mm > sigma_prev);
        assert_true(est.confidence_q16 < conf_prev);
        sigma_prev = est.sigma_pos_mm;
        conf_prev = est.confidence_q16;
    }
}

static void test_same_seed_same_particles(void **state)
{
    (void)state;
    loc_params_t prm;
    params_four_beacons(&prm, 100);
    static loc_t a, b;
    assert_int_equal(loc_init(&a, &prm), LOC_OK);
    assert_int_equal(loc_init(&b, &prm), LOC_OK);
    fix_odo_t od = {30, 5, 200};
    loc_obs_t o = true_obs(&prm, 0, 0, 0, 1, 0, 0);
    for (int i = 0; i < 10; i++) {
        loc_predict(&a, &od);
        loc_predict(&b, &od);
        assert_int_equal(loc_sense(&a, &o, 1, NULL), LOC_OK);
        assert_int_equal(loc_sense(&b, &o, 1, NULL), LOC_OK);
    }
    assert_memory_equal(&a.p, &b.p, sizeof a.p);
}

/* KLD-sampling's bound (Fox 2003, eq. 12 with the Wilson-Hilferty quantile) in double
 * precision: n = (k-1) / (2 eps) (1 - 2/(9(k-1)) + sqrt(2/(9(k-1))) z)^3, z the normal's 0.99
 * quantile, clamped to [min, max]; the firmware's table rounds chi2/2 up to 1/256, so its n may
 * exceed this one's ceiling by at most 1/(256 eps) + 1. */
static double kld_ref(uint32_t k, double eps)
{
    if (k < 2) {
        return 0.0;
    }
    const double z = 2.3263478740408408, a = 2.0 / (9.0 * (k - 1));
    const double c = 1.0 - a + sqrt(a) * z;
    return (k - 1) / (2.0 * eps) * c * c * c;
}

static void test_kld_bound_against_double(void **state)
{
    (void)state;
    loc_params_t prm;
    params_four_beacons(&prm, LOC_MAX_PARTICLES);
    const q16_t eps_q16[] = {FIX_ONE / 100, FIX_ONE * 15 / 100, FIX_ONE / 2, FIX_ONE};
    for (size_t e = 0; e < sizeof eps_q16 / sizeof eps_q16[0]; e++) {
        prm.kld_epsilon_q16 = eps_q16[e];
        prm.kld_min_particles = 1;
        const double eps = eps_q16[e] / 65536.0;
        for (uint32_t k = 1; k <= LOC_KLD_KMAX + 5; k++) {
            const uint32_t n = loc_kld_bound(&prm, k);
            if (k > LOC_KLD_KMAX) {
                assert_int_equal(n, LOC_MAX_PARTICLES);
                continue;
            }
            double ref = ceil(kld_ref(k, eps));
            ref = ref < 1 ? 1 : (ref > LOC_MAX_PARTICLES ? LOC_MAX_PARTICLES : ref);
            assert_true(n >= ref);
            assert_true(n <= ref + 1.0 / (256.0 * eps) + 1.0);
        }
    }
    /* The clamps, and KLD off. */
    prm.kld_epsilon_q16 = FIX_ONE * 15 / 100;
    prm.kld_min_particles = 100;
    assert_int_equal(loc_kld_bound(&prm, 1), 100);
    assert_int_equal(loc_kld_bound(&prm, 0), 100);
    assert_int_equal(loc_kld_bound(&prm, LOC_KLD_KMAX + 1), LOC_MAX_PARTICLES);
    prm.kld_min_particles = 0;
    assert_int_equal(loc_kld_bound(&prm, 2), LOC_MAX_PARTICLES);
    prm.kld_min_particles = 10;
    prm.kld_epsilon_q16 = 0;
    assert_int_equal(loc_kld_bound(&prm, 2), LOC_MAX_PARTICLES);
    assert_int_equal(loc_init(&g_loc, &prm), LOC_ERR_ARG);
}

/* The bin of a pose as the firmware defines it, in double precision. */
static int kld_bin_ref(const loc_params_t *prm, double x, double y, double h_bam)
{
    int bx = (int)floor((x + prm->field_half_length_mm) / LOC_KLD_BIN_MM);
    int by = (int)floor((y + prm->field_half_width_mm) / LOC_KLD_BIN_MM);
    bx = bx < 0 ? 0 : (bx > LOC_KLD_NX - 1 ? LOC_KLD_NX - 1 : bx);
    by = by < 0 ? 0 : (by > LOC_KLD_NY - 1 ? LOC_KLD_NY - 1 : by);
    double hw = fmod(h_bam, 65536.0);
    hw = hw < 0 ? hw + 65536.0 : hw;
    return (by * LOC_KLD_NX + bx) * LOC_KLD_NH + (int)floor(hw / (65536.0 / LOC_KLD_NH));
}

/* A cloud of m clusters of equal weight, each in its own bin, keeps loc_kld_bound(m) particles
 * (counted by brute force over the clusters' bins); every cluster outweighs a resampling
 * stride, so every one is copied and counted. The clusters sit on a circle around the landmark,
 * each facing it at the observed distance: every particle explains the observation equally. */
static void kld_clusters(uint32_t m, uint32_t *count, uint32_t *expected)
{
    loc_params_t prm;
    params_four_beacons(&prm, 240);
    prm.landmarks[0] = (loc_landmark_t){0, 0};
    prm.reset_threshold_q16 = 1; /* no resets: the count alone is tested */
    assert_int_equal(loc_init(&g_loc, &prm), LOC_OK);
    int bins[64];
    uint32_t distinct = 0;
    for (uint32_t i = 0; i < prm.particle_count; i++) {
        const uint32_t c = i % m;
        const double a = 2.0 * PI * (c + 0.5) / m;
        const double x = 1000.0 * cos(a), y = 1000.0 * sin(a);
        const double h = wrap_rad(a + PI) * BAM_PER_RAD; /* facing the landmark */
        g_loc.p.x_mm[i] = (int32_t)lround(x);
        g_loc.p.y_mm[i] = (int32_t)lround(y);
        g_loc.p.heading_bam[i] = (bam_t)lround(h);
        if (i < m) {
            const int b = kld_bin_ref(&prm, g_loc.p.x_mm[i], g_loc.p.y_mm[i], g_loc.p.heading_bam[i]);
            bool seen = false;
            for (uint32_t j = 0; j < distinct; j++) {
                seen = seen || bins[j] == b;
            }
            if (!seen) {
                bins[distinct++] = b;
            }
        }
    }
    g_loc.trig_valid = false;
    loc_obs_t o = {0, true, 0, 1000, 2000, 500}; /* ahead at 1 m, loosely */
    loc_sense_report_t rep;
    assert_int_equal(loc_sense(&g_loc, &o, 1, &rep), LOC_OK);
    assert_int_equal(rep.reset_count, 0);
    assert_int_equal(rep.particle_count, g_loc.count);
    *count = g_loc.count;
    *expected = loc_kld_bound(&prm, distinct);
}

static void test_kld_count_follows_the_bins(void **state)
{
    (void)state;
    const uint32_t ms[] = {1, 3, 8, 16, 24, 40};
    for (size_t i = 0; i < sizeof ms / sizeof ms[0]; i++) {
        uint32_t count, expected;
        kld_clusters(ms[i], &count, &expected);
        print_message("KLD: %u clusters keep %u particles\n", ms[i], count);
        assert_int_equal(count, expected);
    }
}

/* A settled cloud shrinks to the minimum, a set pose or a uniform spread restores the maximum,
 * and a kidnapped robot's resets grow the cloud back within a few frames. */
static void test_kld_shrinks_and_grows(void **state)
{
    (void)state;
    loc_params_t prm;
    params_four_beacons(&prm, 200);
    assert_true(prm.kld_min_particles > 0 && prm.kld_min_particles < 200);
    assert_int_equal(loc_init(&g_loc, &prm), LOC_OK);
    assert_int_equal(g_loc.count, 200);
    const double x = 300, y = -200, h = 0.5;
    fix_pose_t truth = {300, -200, (bam_t)lround(h * BAM_PER_RAD)};
    loc_set_pose(&g_loc, &truth, 20, 100);
    loc_obs_t o[2] = {true_obs(&prm, x, y, h, 0, 0, 0), true_obs(&prm, x, y, h, 1, 0, 0)};
    loc_sense_report_t rep;
    fix_odo_t still = {0, 0, 0};
    loc_predict(&g_loc, &still);
    assert_int_equal(loc_sense(&g_loc, o, 2, &rep), LOC_OK);
    assert_int_equal(g_loc.count, prm.kld_min_particles);
    assert_int_equal(rep.particle_count, prm.kld_min_particles);
    /* The smaller cloud still tracks the robot. */
    loc_estimate_t est;
    for (int f = 0; f < 10; f++) {
        loc_predict(&g_loc, &still);
        assert_int_equal(loc_sense(&g_loc, o, 2, &rep), LOC_OK);
    }
    loc_estimate(&g_loc, &est);
    assert_true(hypot(est.pose.x_mm - x, est.pose.y_mm - y) < 60);
    /* Kidnapped to the mirror pose: resets spread the cloud over many bins and it grows. */
    const double kx = -x, ky = -y, kh = wrap_rad(h + PI);
    loc_obs_t k[2] = {true_obs(&prm, kx, ky, kh, 2, 0, 0), true_obs(&prm, kx, ky, kh, 3, 0, 0)};
    uint32_t most = 0;
    int back = -1;
    for (int f = 0; f < 60; f++) {
        loc_predict(&g_loc, &still);
        assert_int_equal(loc_sense(&g_loc, k, 2, &rep), LOC_OK);
        most = g_loc.count > most ? g_loc.count : most;
        loc_estimate(&g_loc, &est);
        if (back < 0 && hypot(est.pose.x_mm - kx, est.pose.y_mm - ky) < 200) {
            back = f + 1;
        }
    }
    print_message("KLD kidnap: back under 200 mm after %d frames, at most %u particles\n", back, most);
    assert_true(most > prm.kld_min_particles);
    assert_true(back > 0 && back <= 30);
    /* A set pose and a uniform spread start from the maximum. */
    loc_set_pose(&g_loc, &truth, 20, 100);
    assert_int_equal(g_loc.count, 200);
    loc_predict(&g_loc, &still);
    assert_int_equal(loc_sense(&g_loc, o, 2, &rep), LOC_OK);
    loc_spread_uniform(&g_loc);
    assert_int_equal(g_loc.count, 200);
    /* KLD off: the count stays. */
    prm.kld_min_particles = 0;
    assert_int_equal(loc_init(&g_loc, &prm), LOC_OK);
    loc_set_pose(&g_loc, &truth, 20, 100);
    loc_predict(&g_loc, &still);
    assert_int_equal(loc_sense(&g_loc, o, 2, &rep), LOC_OK);
    assert_int_equal(g_loc.count, 200);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_motion_model_mean_and_spread),
        cmocka_unit_test(test_sensor_model_hand_cases),
        cmocka_unit_test(test_outlier_costs_at_most_the_floor),
        cmocka_unit_test(test_resampling_keeps_the_weights_meaning),
        cmocka_unit_test(test_reset_triggers_and_does_not),
        cmocka_unit_test(test_reset_draws_from_ranged_observations),
        cmocka_unit_test(test_reset_candidate_budget),
        cmocka_unit_test(test_bad_input_changes_nothing),
        cmocka_unit_test(test_global_localisation_converges),
        cmocka_unit_test(test_covariance_grows_without_landmarks),
        cmocka_unit_test(test_estimate_narrow_and_wide_fields),
        cmocka_unit_test(test_same_seed_same_particles),
        cmocka_unit_test(test_kld_bound_against_double),
        cmocka_unit_test(test_kld_count_follows_the_bins),
        cmocka_unit_test(test_kld_shrinks_and_grows),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
