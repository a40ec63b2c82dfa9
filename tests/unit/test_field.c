/* test_field.c - the field data and its geometry helpers against hand-computed facts. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "field/field.h"

static void test_2004_facts(void **state)
{
    (void)state;
    const field_t *f = &field_2004;
    /* DESIGN.md: about 4.2 x 2.7 m, goals about 60 cm wide, lines 25 mm, circle 30 cm, ball 42 mm,
     * beacon tops at 40 cm, cyan and yellow goals at opposite ends. */
    assert_int_equal(f->length_mm, 4200);
    assert_int_equal(f->width_mm, 2700);
    assert_int_equal(f->goals[0].width_mm, 600);
    assert_int_equal(f->line_width_mm, 25);
    assert_int_equal(f->center_circle_radius_mm, 300);
    assert_int_equal(f->ball_radius_mm, 42);
    assert_true(f->goals[0].end_x_mm < 0 && f->goals[1].end_x_mm > 0);
    assert_int_equal(f->goals[0].color, FIELD_CLASS_CYAN);
    assert_int_equal(f->goals[1].color, FIELD_CLASS_YELLOW);
    assert_int_equal(f->beacon_count, 4);
    for (int i = 0; i < f->beacon_count; i++) {
        const field_beacon_t *b = &f->beacons[i];
        assert_int_equal(b->base_mm + 2 * b->band_mm, 400);
        /* Each beacon is pink plus one goal colour, and stands outside the side walls. */
        assert_true((b->upper == FIELD_CLASS_PINK) != (b->lower == FIELD_CLASS_PINK));
        assert_true(b->pos.y_mm > f->width_mm / 2 || b->pos.y_mm < -f->width_mm / 2);
        /* No two beacons look the same (localisation needs them unique). */
        for (int k = 0; k < i; k++) {
            assert_false(f->beacons[k].upper == b->upper && f->beacons[k].lower == b->lower);
        }
    }
    assert_true(f->line_count <= FIELD_MAX_LINES);
}

static void test_outline_clockwise_closed(void **state)
{
    (void)state;
    field_pt_t v[FIELD_MAX_OUTLINE];
    uint8_t c[FIELD_MAX_OUTLINE];
    size_t n = 0;
    assert_int_equal(field_wall_outline(&field_2004, v, c, FIELD_MAX_OUTLINE, &n), FIELD_OK);
    assert_int_equal(n, 12);
    /* Shoelace: clockwise means negative signed area; the area by hand is the carpet
     * 4200 x 2700 plus two goal boxes 300 x 600. */
    int64_t twice = 0;
    for (size_t i = 0; i < n; i++) {
        const field_pt_t a = v[i], b = v[(i + 1) % n];
        twice += (int64_t)a.x_mm * b.y_mm - (int64_t)b.x_mm * a.y_mm;
        /* Axis-aligned walls. */
        assert_true(a.x_mm == b.x_mm || a.y_mm == b.y_mm);
    }
    assert_true(twice < 0);
    assert_true(-twice / 2 == (int64_t)4200 * 2700 + 2 * 300 * 600);
    /* Goal walls carry the goal colour: 3 cyan, 3 yellow, 6 white. */
    int cyan = 0, yellow = 0, white = 0;
    for (size_t i = 0; i < n; i++) {
        cyan += c[i] == FIELD_CLASS_CYAN;
        yellow += c[i] == FIELD_CLASS_YELLOW;
        white += c[i] == FIELD_CLASS_WHITE;
    }
    assert_int_equal(cyan, 3);
    assert_int_equal(yellow, 3);
    assert_int_equal(white, 6);
}

static void test_outline_bad_input(void **state)
{
    (void)state;
    field_pt_t v[FIELD_MAX_OUTLINE];
    memset(v, 0x5a, sizeof v);
    size_t n = 99;
    assert_int_equal(field_wall_outline(&field_2004, v, NULL, FIELD_MAX_OUTLINE - 1, &n), FIELD_ERR_FULL);
    assert_int_equal(n, 99);
    assert_int_equal(((uint8_t *)v)[0], 0x5a);
    assert_int_equal(field_wall_outline(NULL, v, NULL, FIELD_MAX_OUTLINE, &n), FIELD_ERR_ARG);
    assert_int_equal(field_wall_outline(&field_2004, NULL, NULL, FIELD_MAX_OUTLINE, &n), FIELD_ERR_ARG);
}

static void test_point_inside(void **state)
{
    (void)state;
    const field_t *f = &field_2004;
    assert_true(field_point_inside(f, 0, 0));
    assert_true(field_point_inside(f, 2100, 1350)); /* corner, on the wall */
    assert_false(field_point_inside(f, 2101, 1350));
    assert_true(field_point_inside(f, 2350, 0));     /* inside the yellow goal */
    assert_true(field_point_inside(f, -2400, -300)); /* back corner of the cyan goal */
    assert_false(field_point_inside(f, -2401, 0));
    assert_false(field_point_inside(f, 2200, 400)); /* beside the goal, behind the end wall */
    assert_false(field_point_inside(NULL, 0, 0));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_2004_facts),
        cmocka_unit_test(test_outline_clockwise_closed),
        cmocka_unit_test(test_outline_bad_input),
        cmocka_unit_test(test_point_inside),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
