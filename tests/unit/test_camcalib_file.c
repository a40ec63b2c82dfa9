/*
 * test_camcalib_file.c - the camera calibration file (common/camcalib_file.c, issue 28): a good
 * file against values converted by hand (65536 binary angles per turn, Q16 mm), and every kind
 * of corrupt file refused with its status and a message naming the key, the caller's
 * calibration left as it was; the file pattern's {robot} and {seed}.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "camcalib_file.h"

static const char good[] = "# a robot's camera\n"
                           "\n"
                           "cmpack04-camcalib 1\n"
                           "tilt_offset_deg 1.0\n"
                           "pan_offset_deg\t-0.5\n"
                           "nod_offset_deg 0.25\r\n"
                           "  mount_roll_deg   2\n"
                           "mount_pitch_deg -1.5\n"
                           "# a comment between\n"
                           "mount_yaw_deg 0\n"
                           "mount_fwd_mm 1.5\n"
                           "mount_left_mm -2.25\n"
                           "mount_up_mm 0.1\n"
                           "residual_px 0.38\n"
                           "frames 43\n";

/* By hand: 1 deg = 65536 / 360 = 182.04 bam; -0.5 deg = -91.02; 0.25 deg = 45.51; 2 deg =
 * 364.09; -1.5 deg = -273.07; 1.5 mm = 98304 (Q16); -2.25 mm = -147456; 0.1 mm = 6553.6. */
static void test_good_file(void **state)
{
    (void)state;
    cam_calib_t c;
    memset(&c, 0, sizeof c);
    char err[256] = "";
    assert_int_equal(camcalib_parse(good, strlen(good), "good", &c, err, sizeof err), CAMCALIB_OK);
    assert_int_equal(c.joint_offset_bam[0], 182);
    assert_int_equal(c.joint_offset_bam[1], -91);
    assert_int_equal(c.joint_offset_bam[2], 46);
    assert_int_equal(c.mount_bam[0], 364);
    assert_int_equal(c.mount_bam[1], -273);
    assert_int_equal(c.mount_bam[2], 0);
    assert_int_equal(c.mount_mm_q16[0], 98304);
    assert_int_equal(c.mount_mm_q16[1], -147456);
    assert_int_equal(c.mount_mm_q16[2], 6554);
}

/* good with the line starting `key` replaced by `line` (NULL: removed), into out. */
static void variant(const char *key, const char *line, char *out, size_t cap)
{
    out[0] = '\0';
    const char *p = good;
    while (*p != '\0') {
        const char *e = strchr(p, '\n');
        const size_t n = (size_t)(e - p) + 1;
        if (strncmp(p + strspn(p, " \t"), key, strlen(key)) == 0) {
            if (line != NULL) {
                strncat(out, line, cap - strlen(out) - 1);
            }
        } else {
            strncat(out, p, n < cap - strlen(out) - 1 ? n : cap - strlen(out) - 1);
        }
        p += n;
    }
}

/* Refused with `want` and a message holding `says`; the calibration untouched. */
static void refused(const char *text, size_t len, camcalib_status_t want, const char *says)
{
    cam_calib_t c, before;
    memset(&c, 0x5a, sizeof c);
    before = c;
    char err[256] = "";
    const camcalib_status_t st = camcalib_parse(text, len, "bad.txt", &c, err, sizeof err);
    if (st != want || strstr(err, says) == NULL || strstr(err, "bad.txt") == NULL) {
        fail_msg("status %d (want %d), message '%s' (want it to name '%s')", st, want, err, says);
    }
    assert_memory_equal(&c, &before, sizeof c);
}

static void test_corrupt_files(void **state)
{
    (void)state;
    char t[1024];
    refused("", 0, CAMCALIB_ERR_FORMAT, "empty");
    refused("# only a comment\n", 17, CAMCALIB_ERR_FORMAT, "empty");
    variant("cmpack04", "cmpack05-camcalib 1\n", t, sizeof t);
    refused(t, strlen(t), CAMCALIB_ERR_FORMAT, "not a camera calibration file");
    variant("cmpack04", "cmpack04-camcalib 2\n", t, sizeof t);
    refused(t, strlen(t), CAMCALIB_ERR_FORMAT, "version");
    variant("mount_pitch_deg", NULL, t, sizeof t);
    refused(t, strlen(t), CAMCALIB_ERR_MISSING, "mount_pitch_deg");
    variant("mount_up_mm", "mount_up_mm 0.1\nmount_up_mm 0.2\n", t, sizeof t);
    refused(t, strlen(t), CAMCALIB_ERR_FORMAT, "given twice");
    variant("mount_yaw_deg", "mount_yaw 0\n", t, sizeof t);
    refused(t, strlen(t), CAMCALIB_ERR_FORMAT, "unknown key");
    variant("tilt_offset_deg", "tilt_offset_deg 1.0x\n", t, sizeof t);
    refused(t, strlen(t), CAMCALIB_ERR_FORMAT, "tilt_offset_deg");
    variant("tilt_offset_deg", "tilt_offset_deg nan\n", t, sizeof t);
    refused(t, strlen(t), CAMCALIB_ERR_FORMAT, "not a number");
    variant("tilt_offset_deg", "tilt_offset_deg 1e999\n", t, sizeof t);
    refused(t, strlen(t), CAMCALIB_ERR_FORMAT, "not a number");
    variant("tilt_offset_deg", "tilt_offset_deg\n", t, sizeof t);
    refused(t, strlen(t), CAMCALIB_ERR_FORMAT, "KEY VALUE");
    variant("pan_offset_deg", "pan_offset_deg 1 2\n", t, sizeof t);
    refused(t, strlen(t), CAMCALIB_ERR_FORMAT, "KEY VALUE");
    /* cam_calib_valid's range: CAM_CALIB_MAX_BAM = 1820 bam, 10.0 deg rounds to it; 10.01 deg to 1822. */
    variant("mount_roll_deg", "mount_roll_deg 10.01\n", t, sizeof t);
    refused(t, strlen(t), CAMCALIB_ERR_RANGE, "mount_roll_deg");
    variant("nod_offset_deg", "nod_offset_deg -1e30\n", t, sizeof t);
    refused(t, strlen(t), CAMCALIB_ERR_RANGE, "nod_offset_deg");
    variant("mount_left_mm", "mount_left_mm 20.001\n", t, sizeof t);
    refused(t, strlen(t), CAMCALIB_ERR_RANGE, "mount_left_mm");
    variant("residual_px", "residual_px lots\n", t, sizeof t);
    refused(t, strlen(t), CAMCALIB_ERR_FORMAT, "residual_px");
    /* A NUL inside, a line far too long, more than a file may hold. */
    memcpy(t, good, sizeof good);
    t[40] = '\0';
    refused(t, sizeof good - 1, CAMCALIB_ERR_FORMAT, "NUL");
    char longline[300];
    memset(longline, 'x', sizeof longline - 2);
    longline[sizeof longline - 2] = '\n';
    longline[sizeof longline - 1] = '\0';
    variant("mount_fwd_mm", longline, t, sizeof t);
    refused(t, strlen(t), CAMCALIB_ERR_FORMAT, "longer than");
    static char big[CAMCALIB_MAX_BYTES + 2];
    memset(big, '#', sizeof big);
    refused(big, sizeof big, CAMCALIB_ERR_IO, "more than");
    /* At the edge of the range: accepted (1820 bam = 9.99756 deg). */
    variant("mount_roll_deg", "mount_roll_deg -9.997\n", t, sizeof t);
    cam_calib_t c;
    assert_int_equal(camcalib_parse(t, strlen(t), "edge", &c, NULL, 0), CAMCALIB_OK);
    assert_int_equal(c.mount_bam[0], -1820);
    assert_int_equal(camcalib_parse(NULL, 0, "x", &c, NULL, 0), CAMCALIB_ERR_ARG);
    assert_int_equal(camcalib_parse(good, strlen(good), "x", NULL, NULL, 0), CAMCALIB_ERR_ARG);
}

static void test_load_and_path(void **state)
{
    (void)state;
    char path[64] = "/tmp/test_camcalib_XXXXXX";
    const int fd = mkstemp(path);
    assert_true(fd >= 0);
    assert_int_equal(write(fd, good, strlen(good)), (ssize_t)strlen(good));
    close(fd);
    cam_calib_t c;
    memset(&c, 0, sizeof c);
    char err[256] = "";
    assert_int_equal(camcalib_load(path, &c, err, sizeof err), CAMCALIB_OK);
    assert_int_equal(c.mount_bam[1], -273);
    unlink(path);
    memset(&c, 0x11, sizeof c);
    const cam_calib_t before = c;
    assert_int_equal(camcalib_load(path, &c, err, sizeof err), CAMCALIB_ERR_IO);
    assert_non_null(strstr(err, "cannot open"));
    assert_memory_equal(&c, &before, sizeof c);

    char out[32];
    assert_int_equal(camcalib_path("cal/robot_{robot}.txt", 7, 1, out, sizeof out), 0);
    assert_string_equal(out, "cal/robot_7.txt");
    assert_int_equal(camcalib_path("{robot}/r{robot}", 12, 1, out, sizeof out), 0);
    assert_string_equal(out, "12/r12");
    assert_int_equal(camcalib_path("s{seed}/r{robot}{x}", 3, 18446744073709551615ull, out, sizeof out), 0);
    assert_string_equal(out, "s18446744073709551615/r3{x}");
    assert_int_equal(camcalib_path("one.txt", 3, 5, out, sizeof out), 0);
    assert_string_equal(out, "one.txt");
    assert_int_equal(camcalib_path("a_rather_long_name_{robot}.txt", 3, 1, out, 16), -1);
    assert_string_equal(out, "");
    assert_int_equal(camcalib_path(NULL, 0, 0, out, sizeof out), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_good_file),
        cmocka_unit_test(test_corrupt_files),
        cmocka_unit_test(test_load_and_path),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
