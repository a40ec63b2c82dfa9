/*
 * test_kin.c - ERS-7 leg kinematics (firmware/motion/kin.c) against the double-precision model
 * tests/ref/ref_kin.c (explicit rotation matrices, libm acos/atan2) and hand-computed cases.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <math.h>
#include <stdlib.h>

#include <cmocka.h>

#include "motion/kin.h"
#include "ref/ref_kin.h"

static double bam_to_rad(int32_t b) { return (double)b * (2.0 * M_PI / 65536.0); }

static void joints_rad(const kin_joints_t *j, double r[3])
{
    for (int i = 0; i < 3; i++) {
        r[i] = bam_to_rad(j->j_bam[i]);
    }
}

static double dist_um(const double a_mm[3], const kin_vec_t *b)
{
    double dx = a_mm[0] * 1000.0 - b->x_um, dy = a_mm[1] * 1000.0 - b->y_um;
    double dz = a_mm[2] * 1000.0 - b->z_um;
    return sqrt(dx * dx + dy * dy + dz * dz);
}

static uint32_t rng_next(uint32_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 17;
    *s ^= *s << 5;
    return *s;
}

static int32_t rng_in(uint32_t *s, int32_t lo, int32_t hi)
{
    return lo + (int32_t)(rng_next(s) % (uint32_t)(hi - lo + 1));
}

static void assert_in_limits(const kin_leg_params_t *p, const kin_joints_t *j)
{
    for (int i = 0; i < 3; i++) {
        assert_true(j->j_bam[i] >= p->min_bam[i]);
        assert_true(j->j_bam[i] <= p->max_bam[i]);
    }
}

/* The firmware's default front or hind leg and the reference model of the same leg. The
 * reference would use the exact knee offset; it takes the firmware's, which is rounded to a
 * bam, so that both describe the same geometry and only the arithmetic differs. */
static void default_legs(bool hind, kin_leg_params_t *p, ref_kin_leg_t *r)
{
    kin_default_leg(p, hind);
    ref_kin_default_leg(r, hind);
    r->knee_offset_rad = bam_to_rad(p->knee_offset_bam);
}

/* Where the reference model puts the foot for the firmware's joint angles. */
static void ref_foot_of(const ref_kin_leg_t *r, const kin_joints_t *j, double foot_mm[3])
{
    double j_rad[3];
    joints_rad(j, j_rad);
    ref_kin_fk(r, j_rad, foot_mm);
}

/* What a flagged IK answer must still be: angles within the joint limits, and `reached` the
 * foot position those angles give (by the reference FK, left in foot_mm for further checks). */
static void assert_flagged_answer_usable(const kin_leg_params_t *p, const ref_kin_leg_t *r, const kin_joints_t *j,
                                         const kin_vec_t *reached, double foot_mm[3])
{
    assert_in_limits(p, j);
    ref_foot_of(r, j, foot_mm);
    assert_true(dist_um(foot_mm, reached) <= 3.0);
}

/* Hand case: all joints 0, the foot sits below the hip, displaced by the knee offset. */
static void test_fk_zero_pose_by_hand(void **state)
{
    (void)state;
    kin_leg_params_t p;
    kin_default_leg(&p, false);
    kin_joints_t j = {{0, 0, 0}};
    kin_vec_t f;
    kin_fk(&p, &j, &f);
    /* x = 65.434 sin 4.4088 deg = 5.0302 mm, z = -(69.5 + 65.434 cos 4.4088 deg) = -134.740 mm
     * (the knee offset rounds to 803 bam = 4.4110 deg, moving x by 2.5 um) */
    assert_true(abs(f.x_um - 5033) <= 3);
    assert_int_equal(f.y_um, 0);
    assert_true(abs(f.z_um - (-134740)) <= 3);
    /* J1 = +90 deg swings the stretched leg to point along +x */
    j.j_bam[0] = 16384;
    j.j_bam[2] = -p.knee_offset_bam;
    kin_fk(&p, &j, &f);
    assert_true(abs(f.x_um - (69500 + 65434)) <= 2);
    assert_true(abs(f.z_um) <= 2);
}

static void test_fk_matches_reference(void **state)
{
    (void)state;
    uint32_t s = 12345u;
    for (int hind = 0; hind < 2; hind++) {
        kin_leg_params_t p;
        ref_kin_leg_t r;
        default_legs(hind != 0, &p, &r);
        double worst = 0;
        for (int n = 0; n < 20000; n++) {
            kin_joints_t j;
            for (int i = 0; i < 3; i++) {
                j.j_bam[i] = rng_in(&s, -32768, 32767);
            }
            kin_vec_t f;
            kin_fk(&p, &j, &f);
            double fr[3];
            ref_foot_of(&r, &j, fr);
            double e = dist_um(fr, &f);
            worst = e > worst ? e : worst;
        }
        print_message("kin fk %s: worst %.2f um vs double\n", hind ? "hind" : "front", worst);
        assert_true(worst <= 3.0);
    }
}

/* IK then FK returns the target within KIN_IK_BOUND_UM for reachable targets in the limits. */
static void test_ik_roundtrip_within_bound(void **state)
{
    (void)state;
    uint32_t s = 777u;
    for (int hind = 0; hind < 2; hind++) {
        kin_leg_params_t p;
        ref_kin_leg_t r;
        default_legs(hind != 0, &p, &r);
        int tested = 0;
        double worst = 0;
        for (int n = 0; n < 40000 && tested < 10000; n++) {
            /* targets made by the reference FK from random angles inside the limits */
            double jr[3], fr[3];
            for (int i = 0; i < 3; i++) {
                jr[i] = bam_to_rad(rng_in(&s, p.min_bam[i] + 20, p.max_bam[i] - 20));
            }
            if (jr[2] + r.knee_offset_rad < 0.02) {
                continue; /* nearly stretched: inside the reach margin */
            }
            ref_kin_fk(&r, jr, fr);
            kin_vec_t t = {(int32_t)lround(fr[0] * 1000), (int32_t)lround(fr[1] * 1000), (int32_t)lround(fr[2] * 1000)};
            double d = sqrt(fr[0] * fr[0] + fr[1] * fr[1] + fr[2] * fr[2]);
            if (d > r.upper_mm + r.lower_mm - 1.0) {
                continue;
            }
            kin_joints_t j;
            kin_vec_t reached;
            unsigned fl = kin_ik(&p, &t, &j, &reached);
            assert_int_equal(fl, KIN_OK);
            double fo[3];
            ref_foot_of(&r, &j, fo);
            double e = dist_um(fo, &t);
            worst = e > worst ? e : worst;
            /* the same solution branch as the reference's (cos J2 >= 0, unique J1) */
            double jo[3], ji[3];
            joints_rad(&j, jo);
            assert_true(ref_kin_ik(&r, fr, ji));
            for (int i = 0; i < 3; i++) {
                assert_true(fabs(jo[i] - ji[i]) < 0.01);
            }
            tested++;
        }
        assert_true(tested > 5000);
        print_message("kin ik->fk %s: worst %.1f um over %d targets (bound %d um)\n", hind ? "hind" : "front", worst,
                      tested, KIN_IK_BOUND_UM);
        assert_true(worst <= KIN_IK_BOUND_UM);
    }
}

/* Too far: pulled back along the hip-foot line to the reach shell, flagged. */
static void test_unreachable_far_is_clamped(void **state)
{
    (void)state;
    kin_leg_params_t p;
    ref_kin_leg_t r;
    default_legs(false, &p, &r);
    const kin_vec_t far[] = {{0, 0, -300000}, {120000, 30000, -200000}, {-90000, 10000, -150000}, {0, 0, -134800}};
    for (size_t k = 0; k < sizeof far / sizeof far[0]; k++) {
        kin_joints_t j;
        kin_vec_t got;
        unsigned fl = kin_ik(&p, &far[k], &j, &got);
        assert_true((fl & KIN_CLAMPED_REACH) != 0u);
        double fo[3];
        assert_flagged_answer_usable(&p, &r, &j, &got, fo);
        double d = sqrt(fo[0] * fo[0] + fo[1] * fo[1] + fo[2] * fo[2]);
        double shell = r.upper_mm + r.lower_mm - p.reach_margin_um / 1000.0;
        if ((fl & KIN_CLAMPED_JOINT) == 0u) {
            assert_true(fabs(d - shell) < 0.1);
            /* same direction as the target */
            double tn = sqrt((double)far[k].x_um * far[k].x_um + (double)far[k].y_um * far[k].y_um +
                             (double)far[k].z_um * far[k].z_um) /
                        1000.0;
            double dot = (fo[0] * far[k].x_um + fo[1] * far[k].y_um + fo[2] * far[k].z_um) / 1000.0 / (tn * d);
            assert_true(dot > 0.99999);
        }
    }
}

/* Too near (inside full fold), sideways beyond the leg plane, behind the joint limits, absurd
 * values: always flagged, always within the limits, `reached` consistent with the angles. */
static void test_unreachable_other_cases(void **state)
{
    (void)state;
    kin_leg_params_t p;
    ref_kin_leg_t r;
    default_legs(true, &p, &r);
    const kin_vec_t bad[] = {
        {0, 0, 0},                         /* at the hip */
        {1000, 0, -5000},                  /* far inside the full fold */
        {0, 120000, -20000},               /* far sideways: reach and abductor */
        {0, -90000, -60000},               /* inward: below the abductor's -10 deg */
        {-20000, 0, 110000},               /* above the hip, behind: J1 beyond its limit */
        {INT32_MAX, INT32_MIN, INT32_MAX}, /* absurd */
        {INT32_MIN, INT32_MIN, INT32_MIN},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        kin_joints_t j;
        kin_vec_t got;
        unsigned fl = kin_ik(&p, &bad[k], &j, &got);
        assert_true(fl != KIN_OK);
        assert_true((fl & KIN_ERR_ARG) == 0u);
        double fo[3];
        assert_flagged_answer_usable(&p, &r, &j, &got, fo);
    }
}

static void test_bad_arguments_leave_output(void **state)
{
    (void)state;
    kin_leg_params_t p;
    kin_default_leg(&p, false);
    kin_vec_t t = {0, 0, -100000};
    kin_joints_t j = {{11, 22, 33}};
    kin_leg_params_t badp = p;
    badp.lower_um = 0;
    assert_int_equal(kin_ik(&badp, &t, &j, NULL), KIN_ERR_ARG);
    badp = p;
    badp.min_bam[2] = badp.max_bam[2];
    assert_int_equal(kin_ik(&badp, &t, &j, NULL), KIN_ERR_ARG);
    assert_int_equal(kin_ik(NULL, &t, &j, NULL), KIN_ERR_ARG);
    assert_int_equal(kin_ik(&p, NULL, &j, NULL), KIN_ERR_ARG);
    assert_int_equal(kin_ik(&p, &t, NULL, NULL), KIN_ERR_ARG);
    assert_int_equal(j.j_bam[0], 11);
    assert_int_equal(j.j_bam[1], 22);
    assert_int_equal(j.j_bam[2], 33);
}

/* HAL order and mirror: hind J1 flips sign so J1 is forward-positive for all legs; the
 * Tekkotsu ranges follow: front -115..130, hind -130..115 deg. */
static void test_hal_mapping(void **state)
{
    (void)state;
    kin_joints_t j = {{1000, 200, 3000}};
    int32_t h[3];
    kin_leg_to_hal(&j, false, h);
    assert_int_equal(h[0], 1000);
    assert_int_equal(h[1], 200);
    assert_int_equal(h[2], 3000);
    kin_leg_to_hal(&j, true, h);
    assert_int_equal(h[0], -1000);
    assert_int_equal(h[1], 200);
    assert_int_equal(h[2], 3000);
    kin_leg_params_t p;
    kin_default_leg(&p, true);
    kin_joints_t lim = {{p.max_bam[0], 0, 0}};
    kin_leg_to_hal(&lim, true, h);
    assert_int_equal(h[0], -fix_deg_to_bam(130));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fk_zero_pose_by_hand),
        cmocka_unit_test(test_fk_matches_reference),
        cmocka_unit_test(test_ik_roundtrip_within_bound),
        cmocka_unit_test(test_unreachable_far_is_clamped),
        cmocka_unit_test(test_unreachable_other_cases),
        cmocka_unit_test(test_bad_arguments_leave_output),
        cmocka_unit_test(test_hal_mapping),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
