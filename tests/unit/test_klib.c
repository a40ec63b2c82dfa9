/* test_klib.c - the kick library file (motion/klib.h): a hand-written file read back to the
 * numbers written in it, the writer's output read back, and every malformed case refused with
 * its status (and line) leaving the caller's library as it was; the trial statistics against
 * a double computation. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "motion/klib.h"
#include "vision/seg.h"

static const char body[] = "# a comment\n"
                           "klib 1\n"
                           "kick forward 210 800 40 2200 330 38\n"
                           "kick head_right 7260 1000 40 1640 250 40\n"
                           "# between lines too\n"
                           "kick head_left -7040 1000 40 1640 250 40\n"
                           "kick hard_head_right 7260 1000 0 3070 460 0\n"
                           "kick hard_head_left -7040 1000 0 3070 460 0\n";

/* body + extra lines, then the end line with the right count and CRC (or the given ones). */
static size_t make_file(char *out, size_t cap, const char *extra, int count, int bad_crc)
{
    int n = snprintf(out, cap, "%s%s", body, extra);
    const uint32_t crc = seg_crc32(0u, (const uint8_t *)out, (size_t)n) ^ (bad_crc ? 1u : 0u);
    n += snprintf(out + n, cap - (size_t)n, "end %d %08x\n", count, crc);
    return (size_t)n;
}

static klib_result_t parse(klib_t *lib, const char *text, size_t len)
{
    return klib_parse(lib, (const uint8_t *)text, len);
}

static void test_reads_the_numbers_written(void **state)
{
    (void)state;
    char f[2048];
    const size_t n = make_file(f, sizeof f, "kick chip_kick 100 200 3 400 50 3\n", 6, 0);
    klib_t lib;
    klib_defaults(&lib);
    const klib_result_t r = parse(&lib, f, n);
    assert_int_equal(r.status, KLIB_OK);
    assert_int_equal(lib.count, 6);
    const klib_entry_t *e = klib_find(&lib, HAL_KICK_FORWARD);
    assert_non_null(e);
    assert_int_equal(e->angle_right_cdeg, 210);
    assert_int_equal(e->angle_sd_cdeg, 800);
    assert_int_equal(e->angle_n, 40);
    assert_int_equal(e->dist_mm, 2200);
    assert_int_equal(e->dist_sd_mm, 330);
    assert_int_equal(e->dist_n, 38);
    e = klib_find(&lib, HAL_KICK_HEAD_LEFT);
    assert_int_equal(e->angle_right_cdeg, -7040);
    /* A kick this platform cannot run is kept, never found as a HAL kick. */
    assert_string_equal(lib.kicks[5].name, "chip_kick");
    assert_int_equal(lib.kicks[5].kick, HAL_KICK_NONE);
    assert_null(klib_find(&lib, HAL_KICK_NONE));
    /* 2.1 deg to the right = -2.1 deg CCW = -382.3 bam; 70.4 deg left = +12815.96 bam. */
    assert_int_equal(klib_angle_bam(klib_find(&lib, HAL_KICK_FORWARD)), -382);
    assert_int_equal(klib_angle_bam(klib_find(&lib, HAL_KICK_HEAD_LEFT)), 12816);
}

static void test_writer_round_trip(void **state)
{
    (void)state;
    klib_t a, b;
    klib_defaults(&a);
    a.kicks[0].angle_right_cdeg = -1234;
    a.kicks[0].angle_n = 40;
    char buf[KLIB_MAX_BYTES];
    size_t len = 0;
    assert_int_equal(klib_format(&a, "two lines\nof comment", buf, sizeof buf, &len), KLIB_OK);
    memset(&b, 0x55, sizeof b);
    assert_int_equal(klib_parse(&b, (const uint8_t *)buf, len).status, KLIB_OK);
    assert_memory_equal(&a, &b, sizeof a);
    assert_int_equal(klib_format(&a, NULL, buf, 100, &len), KLIB_ERR_SPACE);
    a.kicks[2].dist_mm = -1;
    assert_int_equal(klib_format(&a, NULL, buf, sizeof buf, &len), KLIB_ERR_RANGE);
    assert_int_equal(klib_format(NULL, NULL, buf, sizeof buf, &len), KLIB_ERR_ARG);
}

/* The case must be refused with `want` (on `line` when non-zero), the library untouched. */
static void refused(const char *text, size_t len, klib_status_t want, uint32_t line)
{
    klib_t lib, before;
    klib_defaults(&lib);
    lib.kicks[0].dist_mm = 1234; /* a library that is not the file's */
    before = lib;
    const klib_result_t r = parse(&lib, text, len);
    if (r.status != want || (line != 0 && r.line != line)) {
        print_error("case %.60s...: status %d line %u, wanted %d line %u\n", text, r.status, r.line, want, line);
        fail();
    }
    assert_memory_equal(&lib, &before, sizeof lib);
}

static void test_every_malformed_case(void **state)
{
    (void)state;
    char f[8192];
    size_t n;
    refused("", 0, KLIB_ERR_ARG, 0);
    assert_int_equal(klib_parse(NULL, (const uint8_t *)"x", 1).status, KLIB_ERR_ARG);
    n = make_file(f, sizeof f, "", 5, 0);
    f[40] = (char)0xc3; /* a non-ASCII byte on line 3 */
    refused(f, n, KLIB_ERR_CHAR, 3);
    n = make_file(f, sizeof f, "", 5, 0);
    f[13] = '\r'; /* "klib 1\r\n" */
    refused(f, n, KLIB_ERR_CHAR, 2);
    refused("kick forward 1 1 1 1 1 1\n", 25, KLIB_ERR_HEADER, 1);
    refused("klib\n", 5, KLIB_ERR_HEADER, 1);
    refused("klib 2\nend 0 00000000\n", 22, KLIB_ERR_VERSION, 1);
    refused("# only comments\n", 16, KLIB_ERR_HEADER, 0);
    /* Syntax: an unknown keyword, a bad number, a missing and an extra field, two spaces, an
     * upper-case or too long name, an empty line. */
    const char *const syntax[] = {
        "kicks forward 1 1 1 1 1 1\n",
        "kick kick2 12a 1 1 1 1 1\n",
        "kick kick2 1 1 1 1 1\n",
        "kick kick2 1 1 1 1 1 1 1\n",
        "kick kick2  1 1 1 1 1 1\n",
        "kick Kick2 1 1 1 1 1 1\n",
        "kick a_name_of_sixteen 1 1 1 1 1 1\n",
        "\n",
        "kick kick2 - 1 1 1 1 1\n",
        "kick kick2 1 1 1 1 1 1 \n",
    };
    for (size_t i = 0; i < sizeof syntax / sizeof syntax[0]; i++) {
        n = make_file(f, sizeof f, syntax[i], 6, 0);
        refused(f, n, KLIB_ERR_SYNTAX, 9);
    }
    /* Ranges: each field one past its bound. */
    const char *const range[] = {
        "kick k 18001 1 1 1 1 1\n", "kick k -18001 1 1 1 1 1\n", "kick k 1 -1 1 1 1 1\n",
        "kick k 1 18001 1 1 1 1\n", "kick k 1 1 100001 1 1 1\n", "kick k 1 1 1 20001 1 1\n",
        "kick k 1 1 1 1 -1 1\n",    "kick k 1 1 1 1 1 -5\n",     "kick k 1 1 1 99999999999 1 1\n",
    };
    for (size_t i = 0; i < sizeof range / sizeof range[0]; i++) {
        n = make_file(f, sizeof f, range[i], 6, 0);
        refused(f, n, KLIB_ERR_RANGE, 9);
    }
    n = make_file(f, sizeof f, "kick head_left 1 1 1 1 1 1\n", 6, 0);
    refused(f, n, KLIB_ERR_DUPLICATE, 9);
    char extra[2048] = "";
    for (int k = 0; k < KLIB_MAX_KICKS - 5 + 1; k++) {
        char line[64];
        snprintf(line, sizeof line, "kick extra%d 1 1 1 1 1 1\n", k);
        strcat(extra, line);
    }
    n = make_file(f, sizeof f, extra, KLIB_MAX_KICKS + 1, 0);
    refused(f, n, KLIB_ERR_FULL, 9 + KLIB_MAX_KICKS - 5);
    /* Truncated: no end line, a count that is not the lines', every cut of a good file. */
    n = make_file(f, sizeof f, "", 5, 0);
    refused(f, strlen(body), KLIB_ERR_TRUNCATED, 0);
    n = make_file(f, sizeof f, "", 4, 0);
    refused(f, n, KLIB_ERR_TRUNCATED, 9);
    n = make_file(f, sizeof f, "", 5, 0);
    for (size_t cut = 1; cut < n; cut++) {
        klib_t lib, before;
        klib_defaults(&lib);
        before = lib;
        assert_int_not_equal(parse(&lib, f, cut).status, KLIB_OK);
        assert_memory_equal(&lib, &before, sizeof lib);
    }
    /* Corrupt: a CRC that does not match, one changed digit, a malformed CRC field. */
    n = make_file(f, sizeof f, "", 5, 1);
    refused(f, n, KLIB_ERR_CRC, 9);
    n = make_file(f, sizeof f, "", 5, 0);
    f[strlen("# a comment\nklib 1\nkick forward 2")] = '9';
    refused(f, n, KLIB_ERR_CRC, 9);
    n = make_file(f, sizeof f, "", 5, 0);
    f[n - 2] = 'G';
    refused(f, n, KLIB_ERR_SYNTAX, 9);
    /* Bytes after the end line; one of the HAL's kicks missing (with a CRC that holds). */
    n = make_file(f, sizeof f, "", 5, 0);
    memcpy(f + n, "# late\n", 8);
    refused(f, n + 7, KLIB_ERR_TRAILING, 10);
    {
        const char *cut = strstr(body, "kick hard_head_left");
        int m = (int)(cut - body);
        memcpy(f, body, (size_t)m);
        m += snprintf(f + m, sizeof f - (size_t)m, "end 4 %08x\n", seg_crc32(0u, (const uint8_t *)f, (size_t)m));
        refused(f, (size_t)m, KLIB_ERR_MISSING, 0);
    }
    /* Too large a file. */
    memset(f, '#', sizeof f);
    refused(f, KLIB_MAX_BYTES + 1, KLIB_ERR_ARG, 0);
}

static void test_statistics_against_double(void **state)
{
    (void)state;
    const int32_t v[] = {2210, 1980, 2455, 1600, 2890, 2200, 2201, 1999, 2500, 1750, 3100, 2050};
    const int n = (int)(sizeof v / sizeof v[0]);
    klib_acc_t a;
    klib_acc_init(&a);
    int32_t mean, sd;
    assert_false(klib_acc_result(&a, &mean, &sd)); /* empty */
    double s = 0, ss = 0;
    for (int i = 0; i < n; i++) {
        assert_true(klib_acc_add(&a, v[i]));
        s += v[i];
    }
    const double m = s / n;
    for (int i = 0; i < n; i++) {
        ss += (v[i] - m) * (v[i] - m);
    }
    assert_true(klib_acc_result(&a, &mean, &sd));
    assert_true(fabs(mean - m) <= 0.5);
    assert_true(fabs(sd - sqrt(ss / (n - 1))) <= 0.5 + 1e-9);
    /* Negative angles in centidegrees. */
    klib_acc_init(&a);
    const int32_t w[] = {-7040, -6800, -7390, -7100};
    for (int i = 0; i < 4; i++) {
        klib_acc_add(&a, w[i]);
    }
    assert_true(klib_acc_result(&a, &mean, &sd));
    assert_int_equal(mean, -7083);        /* -7082.5 rounded away from zero */
    assert_true(fabs(sd - 242.54) < 0.6); /* sqrt(176475 / 3) by hand */
    /* One value: no spread. Out of range: refused, and the accumulator spent. */
    klib_acc_init(&a);
    klib_acc_add(&a, 5);
    assert_true(klib_acc_result(&a, &mean, &sd));
    assert_int_equal(sd, 0);
    assert_false(klib_acc_add(&a, KLIB_ACC_MAX_ABS + 1));
    assert_false(klib_acc_result(&a, &mean, &sd));
    klib_acc_init(&a);
    for (int i = 0; i < KLIB_ACC_MAX_N; i++) {
        assert_true(klib_acc_add(&a, i % 2 == 0 ? KLIB_ACC_MAX_ABS : -KLIB_ACC_MAX_ABS));
    }
    assert_true(klib_acc_result(&a, &mean, &sd));
    assert_int_equal(mean, 0);
    /* sd of +-A alternating over N: A sqrt(N / (N - 1)). */
    assert_true(fabs(sd - KLIB_ACC_MAX_ABS * sqrt((double)KLIB_ACC_MAX_N / (KLIB_ACC_MAX_N - 1))) <= 1.0);
    assert_false(klib_acc_add(&a, 0));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reads_the_numbers_written),
        cmocka_unit_test(test_writer_round_trip),
        cmocka_unit_test(test_every_malformed_case),
        cmocka_unit_test(test_statistics_against_double),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
