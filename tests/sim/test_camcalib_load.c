/* test_camcalib_load.c - the simulator's camera.calib_file (issue 28): a scenario naming one
 * calibration file per robot and seed (the game's seed 3 here) gives each robot's firmware its own file's values (degrees to
 * binary angles at 65536 per turn, mm to Q16, as common/camcalib_file.h defines them); a corrupt
 * or missing file stops the set-up with a message naming the robot, the file and the key, and
 * nothing crashes; a scenario asking for the perfect calibration and a file at once is refused. */
#include <math.h>
#include <string.h>
#include <unistd.h>

#include "scenario.h"
#include "simtest.h"

static sim_t s;
static char dir[64];

static void write_robot(int i, const char *text)
{
    char path[128];
    snprintf(path, sizeof path, "%s/robot_%d_s3.txt", dir, i);
    FILE *fp = fopen(path, "w");
    if (fp != NULL) {
        fputs(text, fp);
        fclose(fp);
    }
}

/* Robot i's file: tilt offset 0.1 (i + 1) deg, mounting pitch -0.2 i deg, up -0.5 i mm. */
static void write_good(int i)
{
    char text[512];
    snprintf(text, sizeof text,
             "cmpack04-camcalib 1\ntilt_offset_deg %.1f\npan_offset_deg 0\nnod_offset_deg 0\n"
             "mount_roll_deg 0\nmount_pitch_deg %.1f\nmount_yaw_deg 0\nmount_fwd_mm 0\nmount_left_mm 0\n"
             "mount_up_mm %.1f\n",
             0.1 * (i + 1), -0.2 * i, -0.5 * i);
    write_robot(i, text);
}

static int setup(const char *yaml, const uint8_t *table, size_t tn, char *err, size_t err_len)
{
    sim_params_t p;
    scenario_out_t o;
    simtest_game_params(&p, 3, table, tn);
    if (scenario_load_text("test", yaml, strlen(yaml), &p, &o, err, err_len) != 0) {
        return -2;
    }
    memset(&s, 0, sizeof s);
    const int rc = sim_init(&s, &p, err, err_len);
    return rc;
}

int main(void)
{
    static uint8_t table[1 << 18];
    const size_t tn = sim_read_file("data/tables/default.cmvt", table, sizeof table);
    snprintf(dir, sizeof dir, "/tmp/test_camcalib_load_%d", (int)getpid());
    char cmd[128];
    snprintf(cmd, sizeof cmd, "mkdir -p %s", dir);
    if (system(cmd) != 0) {
        printf("FAIL camcalib_load_setup: cannot make %s\n", dir);
        return 1;
    }
    for (int i = 0; i < SIM_MAX_ROBOTS; i++) {
        write_good(i);
    }
    char yaml[256], err[512] = "";
    snprintf(yaml, sizeof yaml, "camera:\n  joint_offset_deg: 1.0\n  calib_file: %s/robot_{robot}_s{seed}.txt\n", dir);
    int rc = setup(yaml, table, tn, err, sizeof err);
    int bad = 0, robots = 0;
    if (rc == 0) {
        robots = s.p.robot_count;
        for (int i = 0; i < robots; i++) {
            const cam_calib_t *c = &s.robots[i].rp.cam_calib;
            bad += c->joint_offset_bam[0] != (bam_t)lround(0.1 * (i + 1) * 65536.0 / 360.0);
            bad += c->mount_bam[1] != (bam_t)lround(-0.2 * i * 65536.0 / 360.0);
            bad += c->mount_mm_q16[2] != (q16_t)lround(-0.5 * i * 65536.0);
            bad += c->joint_offset_bam[1] != 0 || c->mount_bam[0] != 0 || c->mount_mm_q16[0] != 0;
        }
        sim_free(&s);
    }
    SIM_CHECK("camcalib_load_per_robot", rc == 0 && robots == 8 && bad == 0, "rc %d (%s), %d robots, %d values off", rc,
              err, robots, bad);

    /* Robot 3's file corrupt: a value beyond the range, then a key missing, then no file. */
    write_robot(3, "cmpack04-camcalib 1\ntilt_offset_deg 12\n");
    err[0] = '\0';
    rc = setup(yaml, table, tn, err, sizeof err);
    if (rc == 0) {
        sim_free(&s);
    }
    SIM_CHECK("camcalib_load_range_refused",
              rc == -1 && strstr(err, "robot 3") != NULL && strstr(err, "robot_3_s3.txt") != NULL &&
                  strstr(err, "tilt_offset_deg") != NULL,
              "rc %d: %s", rc, err);
    printf("# %s\n", err);
    write_robot(3, "cmpack04-camcalib 1\ntilt_offset_deg 1\n");
    rc = setup(yaml, table, tn, err, sizeof err);
    if (rc == 0) {
        sim_free(&s);
    }
    SIM_CHECK("camcalib_load_missing_key_refused", rc == -1 && strstr(err, "missing") != NULL, "rc %d: %s", rc, err);
    char path[128];
    snprintf(path, sizeof path, "%s/robot_3_s3.txt", dir);
    unlink(path);
    rc = setup(yaml, table, tn, err, sizeof err);
    if (rc == 0) {
        sim_free(&s);
    }
    SIM_CHECK("camcalib_load_no_file_refused", rc == -1 && strstr(err, "cannot open") != NULL, "rc %d: %s", rc, err);

    /* The perfect calibration and a tool's at once: which would it be? */
    snprintf(yaml, sizeof yaml, "camera:\n  calibrated: true\n  calib_file: %s/robot_{robot}.txt\n", dir);
    rc = setup(yaml, table, tn, err, sizeof err);
    if (rc == 0) {
        sim_free(&s);
    }
    SIM_CHECK("camcalib_load_excludes_perfect", rc == -2 && strstr(err, "exclude") != NULL, "rc %d: %s", rc, err);

    for (int i = 0; i < SIM_MAX_ROBOTS; i++) {
        snprintf(path, sizeof path, "%s/robot_%d_s3.txt", dir, i);
        unlink(path);
    }
    rmdir(dir);
    return simtest_failed ? 1 : 0;
}
