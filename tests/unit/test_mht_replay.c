/* test_mht_replay.c - the replay tool (tools/ballreplay): CSV rows parsed by hand-written
 * expectations, and the replayed estimates equal to mht_step fed the same structs directly. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "../../tools/ballreplay/ballreplay.h"

static void test_parse(void **state)
{
    (void)state;
    mht_in_t in;
    assert_int_equal(ballreplay_parse("t_us,dx,dy,dth,n\n", &in), 0);
    assert_int_equal(ballreplay_parse("# comment\n", &in), 0);
    assert_int_equal(ballreplay_parse("\n", &in), 0);
    assert_int_equal(ballreplay_parse("33333, 10,-2,-40,2,1000,5,900,10,950,-20,300,400,0,500\n", &in), 1);
    assert_int_equal(in.t_us, 33333);
    assert_int_equal(in.motion.dx_mm, 10);
    assert_int_equal(in.motion.dy_mm, -2);
    assert_int_equal(in.motion.dheading_bam, -40);
    assert_int_equal(in.reading_count, 2);
    assert_int_equal(in.readings[0].var_xy_mm2, 10);
    assert_int_equal(in.readings[1].x_mm, -20);
    assert_int_equal(in.readings[1].var_yy_mm2, 500);
    assert_int_equal(ballreplay_parse("0,0,0,0,5\n", &in), -1);           /* n > 4 */
    assert_int_equal(ballreplay_parse("0,0,0,0,1,1,2,3\n", &in), -1);     /* short reading */
    assert_int_equal(ballreplay_parse("0,0,0x,0,0\n", &in), -1);          /* not a number */
    assert_int_equal(ballreplay_parse("0,99999999999,0,0,0\n", &in), -1); /* beyond int32 */
}

static void test_replay_matches_direct_steps(void **state)
{
    (void)state;
    const char *csv = "t_us,dx,dy,dth,n\n"
                      "0,0,0,0,1,1000,0,900,0,900\n"
                      "33333,10,0,100,2,995,3,900,0,900,-1500,800,2500,0,2500\n"
                      "66666,0,0,0,0\n"
                      "50000,0,0,0,0\n"; /* time backwards: status 2, not stepped */
    FILE *in = tmpfile(), *out = tmpfile();
    assert_non_null(in);
    assert_non_null(out);
    fputs(csv, in);
    rewind(in);
    mht_params_t p;
    mht_params_default(&p);
    ballreplay_stats_t st;
    assert_int_equal(ballreplay_run(in, out, &p, &st), 0);
    assert_int_equal(st.rows, 4);
    assert_int_equal(st.rejected, 1);
    rewind(out);
    char line[512];
    assert_non_null(fgets(line, sizeof line, out)); /* header */
    mht_t bank;
    assert_int_equal(mht_init(&bank, &p), MHT_OK);
    const mht_in_t steps[3] = {
        {0, {0, 0, 0}, 1, {{1000, 0, 900, 0, 900}}},
        {33333, {10, 0, 100}, 2, {{995, 3, 900, 0, 900}, {-1500, 800, 2500, 0, 2500}}},
        {66666, {0, 0, 0}, 0, {{0}}},
    };
    for (int k = 0; k < 3; k++) {
        mht_out_t o;
        assert_int_equal(mht_step(&bank, &steps[k], &o), MHT_OK);
        char want[512];
        snprintf(want, sizeof want, "%lld,0,%u,%d,%d,%d,%d,%d,%d,%d,%d", (long long)steps[k].t_us, (unsigned)o.count,
                 o.valid ? 1 : 0, (int)o.x_mm, (int)o.y_mm, (int)o.vx_mm_s, (int)o.vy_mm_s, (int)o.var_xx_mm2,
                 (int)o.var_xy_mm2, (int)o.var_yy_mm2);
        assert_non_null(fgets(line, sizeof line, out));
        assert_memory_equal(line, want, strlen(want));
    }
    assert_non_null(fgets(line, sizeof line, out));
    assert_memory_equal(line, "50000,2,", 8);
    fclose(in);
    fclose(out);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parse),
        cmocka_unit_test(test_replay_matches_direct_steps),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
