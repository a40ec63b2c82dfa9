/* test_fix_pose.c - the one pose type's compose / delta / to-egocentric / to-global against a
 * double-precision reference on seeded random cases, and by hand on a quarter turn. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdlib.h>

#include <cmocka.h>

#include "fix/fix_pose.h"

#define TAU 6.283185307179586

static double rad_of(bam_t a) { return a * TAU / 65536.0; }

static uint64_t rng = 0x9e3779b97f4a7c15ull;
static int32_t uniform(int32_t lo, int32_t hi)
{
    rng = rng * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (int32_t)((rng >> 33) % (uint64_t)(hi - lo + 1));
}

static void test_quarter_turn_by_hand(void **state)
{
    (void)state;
    const fix_pose_t p = {1000, 500, 16384}; /* facing +y */
    int32_t gx, gy, ex, ey;
    fix_pose_to_global(&p, 300, 0, &gx, &gy); /* 300 mm ahead is (1000, 800) */
    assert_int_equal(gx, 1000);
    assert_int_equal(gy, 800);
    fix_pose_to_ego(&p, 1000, 800, &ex, &ey);
    assert_int_equal(ex, 300);
    assert_int_equal(ey, 0);
    fix_pose_to_ego(&p, 900, 500, &ex, &ey); /* 100 mm to -x is to its right */
    assert_int_equal(ex, 0);
    assert_int_equal(ey, 100);
    const fix_odo_t d = {200, 0, -16384};
    const fix_pose_t q = fix_pose_compose(&p, &d);
    assert_int_equal(q.x_mm, 1000);
    assert_int_equal(q.y_mm, 700);
    assert_int_equal(q.heading_bam, 0);
}

static void test_against_double(void **state)
{
    (void)state;
    for (int k = 0; k < 2000; k++) {
        const fix_pose_t p = {uniform(-3000, 3000), uniform(-3000, 3000), (bam_t)uniform(-32768, 32767)};
        const fix_odo_t d = {uniform(-500, 500), uniform(-500, 500), (bam_t)uniform(-8000, 8000)};
        const double h = rad_of(p.heading_bam);
        const fix_pose_t q = fix_pose_compose(&p, &d);
        assert_true(fabs(q.x_mm - (p.x_mm + cos(h) * d.dx_mm - sin(h) * d.dy_mm)) <= 1.0);
        assert_true(fabs(q.y_mm - (p.y_mm + sin(h) * d.dx_mm + cos(h) * d.dy_mm)) <= 1.0);
        assert_int_equal(q.heading_bam, (bam_t)(int16_t)(uint16_t)(p.heading_bam + d.dheading_bam));
        /* delta undoes compose to the rounding of both */
        const fix_odo_t back = fix_pose_delta(&p, &q);
        assert_true(abs(back.dx_mm - d.dx_mm) <= 2 && abs(back.dy_mm - d.dy_mm) <= 2);
        assert_int_equal(back.dheading_bam, d.dheading_bam);
        /* a global point to the pose's frame, against the double rotation by -h */
        const int32_t gx = uniform(-3000, 3000), gy = uniform(-3000, 3000);
        int32_t ex, ey, rx, ry;
        fix_pose_to_ego(&p, gx, gy, &ex, &ey);
        assert_true(fabs(ex - (cos(h) * (gx - p.x_mm) + sin(h) * (gy - p.y_mm))) <= 1.0);
        assert_true(fabs(ey - (-sin(h) * (gx - p.x_mm) + cos(h) * (gy - p.y_mm))) <= 1.0);
        fix_pose_to_global(&p, ex, ey, &rx, &ry);
        assert_true(abs(rx - gx) <= 2 && abs(ry - gy) <= 2);
    }
}

static void test_saturates(void **state)
{
    (void)state;
    const fix_pose_t p = {INT32_MAX - 10, 0, 0};
    const fix_odo_t d = {1000, 0, 0};
    assert_int_equal(fix_pose_compose(&p, &d).x_mm, INT32_MAX); /* saturates, never wraps */
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_quarter_turn_by_hand),
                                       cmocka_unit_test(test_against_double), cmocka_unit_test(test_saturates)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
