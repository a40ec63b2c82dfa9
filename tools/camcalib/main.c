/*
 * camcalib - the calibration frames of a robot's camera (issue 28), in the simulator: the robot
 * stands still at known field poses with its head held at known joint angles, as teams calibrate
 * on the field before a game, and each frame's field-line features go to a text file that
 * tools/camcalib/camcalib.py fits (least squares, scipy) to the camera's mounting and head joint
 * offsets.
 *
 *   camcalib frames --scenario FILE [--seed N] --robot I [--table FILE] --out FEATURES
 *   camcalib truth  --scenario FILE [--seed N] --robot I      the hidden errors (for checks only)
 *   camcalib project --scenario FILE [--seed N] --robot I     reference projections (model check)
 *   camcalib seed --scenario FILE [--seed N]                   the seed the robots' errors are drawn from
 *   camcalib verify --scenario FILE [--seed N] --robot I --calib FILE
 *                                  the firmware's camera with the file's calibration against the
 *                                  true camera, at head angles the calibration did not use
 *
 * frames: every pose of the calibration set is rendered by host_sim/render from the robot's true
 * camera (host_sim/camerr: its hidden joint offsets and mounting, drawn from the scenario's seed
 * as the game draws them; standing, so the body does not move), and classified by the firmware's
 * own colour segmentation (vision/seg.c, the colour table). The features are the midpoints of
 * white runs along rows and along columns that carpet bounds on both sides and that are short
 * (chords across a field line, not along one; camcalib.py models a chord's midpoint between the
 * line's projected edges). With each frame go the robot's field pose (known: it was
 * placed there) and the head joints as the firmware reads them: the mean of CC_READINGS readings
 * (each reading is noisy, and the fit of the nearly degenerate pan offset and mounting yaw
 * magnifies a pose's reading error: README, "The camera as a robot has it"), rounded to binary
 * angles as the frame carries them.
 *
 * Output (FEATURES), text:
 *   F index x_mm y_mm heading_deg body_h_mm pitch_deg tilt_deg pan_deg nod_deg
 *   R col row             a feature of the frame above: the midpoint of a white run along a row
 *   C col row             the same along a column (firmware pixels: centres at whole numbers)
 * truth: the nine hidden values in the calibration file's keys (common/camcalib_file.h).
 * project: per pose an F line with the joints read without noise (true + offset), then
 *   Q x_mm y_mm z_mm col row   a field point where the simulator's true camera puts it.
 * verify: the file read by common/camcalib_file.c into the firmware's fixed-point camera
 *   (vision/cam.c), the joints read without noise; every ground point of a 100 mm grid that the
 *   true camera (host_sim's double chain with the hidden errors) sees at 0.3-3 m, from a 7 x 9 x
 *   6 grid of head angles, is projected by both; prints the median, 95th percentile and largest
 *   pixel distance, with the file's calibration and with none.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afile.h"
#include "camcalib_file.h"
#include "camerr.h"
#include "render.h"
#include "scenario.h"
#include "sim.h"
#include "vision/cam.h"
#include "vision/seg.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define CC_READINGS 250 /* joint readings averaged per pose: 2 s of standing still */
#define CC_RUN_MAX 40   /* a longer white run goes along a line, not across it */

/* The calibration set: where the robot stands and where its head looks. */
typedef struct {
    double x_mm, y_mm, heading_deg;
} cc_spot_t;

/* Three spots that see field lines at 0.3-2 m: behind the centre circle facing it, before the
 * yellow goalie box, and beside the centre circle facing across the field. */
static const cc_spot_t cc_spots[] = {{-700, 0, 0}, {900, 300, 0}, {-250, -750, 90}};

/* Head angles (tilt, pan, nod; deg): pans to both sides (a tilt offset then turns the picture
 * about another axis than the mounting's pitch does), and nods over the joint's range, -15 to 45
 * deg, with the tilt making up for it (a pan offset then turns the picture about another axis
 * than the mounting's yaw). Every one looks at the ground. */
static const double cc_heads[][3] = {
    {-10, 0, 0},   {-30, 0, 0},  {-50, 0, 0},    {-10, -40, 0}, {-10, 40, 0},   {-30, -45, 0},
    {-30, 45, 0},  {-45, 0, 30}, {-45, -40, 30}, {-45, 40, 30}, {-65, 0, 45},   {-65, -30, 45},
    {-65, 30, 45}, {0, 0, -15},  {0, -40, -15},  {0, 40, -15},  {-25, -20, 10}, {-25, 20, 10},
};

#define CC_SPOTS (int)(sizeof cc_spots / sizeof cc_spots[0])
#define CC_HEADS (int)(sizeof cc_heads / sizeof cc_heads[0])

#define CC_USAGE                                                                                             \
    "usage: camcalib frames|truth|project|seed|verify --scenario FILE [--seed N] --robot I [--table FILE]\n" \
    "                [--out FILE] [--calib FILE]\n"                                                          \
    "  frames: the calibration frames' features into --out; truth: the robot's hidden errors;\n"             \
    "  project: reference projections of field points; seed: the seed the errors are drawn from;\n"          \
    "  verify: the firmware's camera with --calib's calibration against the true camera\n"

static int usage(void)
{
    fputs(CC_USAGE, stderr);
    return 2;
}

/* An angle as the camera frame carries it: binary angles (render_hal_frame's rounding). */
static double bam_deg(double rad) { return (double)sim_deg_to_bam(rad / DEG) * (360.0 / 65536.0); }

static void body_at(const sim_params_t *sp, const cc_spot_t *s, const double head_deg[3], simcam_body_t *b)
{
    b->x_mm = s->x_mm;
    b->y_mm = s->y_mm;
    b->heading_rad = s->heading_deg * DEG;
    b->body_h_mm = sp->walk.body_h_mm;
    b->pitch_rad = sp->walk.pitch_deg * DEG;
    b->tilt_rad = head_deg[0] * DEG;
    b->pan_rad = head_deg[1] * DEG;
    b->nod_rad = head_deg[2] * DEG;
}

/* Calibration pose (spot s, head h): the nominal body, and the camera the robot really has there
 * (the simulator's double chain with its errors; standing, so no body motion). */
static void true_camera(const sim_params_t *sp, const camerr_robot_t *er, int s, int h, simcam_body_t *b,
                        simcam_pose_t *cam)
{
    simcam_body_t bt;
    simcam_errors_t e;
    body_at(sp, &cc_spots[s], cc_heads[h], b);
    camerr_true_body(er, &sp->camerr, NULL, b, &bt, &e);
    simcam_chain_err(&bt, &e, RENDER_W, RENDER_H, cam);
}

/* Midpoints of white runs bounded by carpet: `n` pixels from `cls` at start, `step` apart (a row
 * or a column); the other coordinate is `fixed`. */
static void runs(FILE *fp, const uint8_t *cls, int n, int step, int fixed, int along_rows)
{
    int k = 0;
    while (k < n) {
        if (cls[k * step] != FIELD_CLASS_WHITE) {
            k++;
            continue;
        }
        const int a = k;
        while (k < n && cls[k * step] == FIELD_CLASS_WHITE) {
            k++;
        }
        const int b = k - 1; /* the run is a..b */
        if (a > 0 && k < n && b - a + 1 <= CC_RUN_MAX && cls[(a - 1) * step] == FIELD_CLASS_FLOOR &&
            cls[k * step] == FIELD_CLASS_FLOOR) {
            const double mid = 0.5 * (a + b);
            if (along_rows) {
                fprintf(fp, "R %.1f %d\n", mid, fixed);
            } else {
                fprintf(fp, "C %d %.1f\n", fixed, mid);
            }
        }
    }
}

static int frames(const sim_params_t *sp, camerr_robot_t *er, const char *table_path, const char *out)
{
    static uint8_t table_bytes[1 << 18];
    static seg_table_t table;
    static render_t render;
    static render_image_t img;
    static uint8_t cls[RENDER_PIXELS];
    static uint8_t col[RENDER_H];
    char err[512];
    size_t tlen = 0;
    if (sim_load_table(table_path, table_bytes, sizeof table_bytes, &tlen, err, sizeof err) != 0) {
        fprintf(stderr, "camcalib: %s\n", err);
        return 1;
    }
    seg_table_init(&table);
    if (seg_table_load(&table, table_bytes, tlen) != SEG_OK) {
        fprintf(stderr, "camcalib: %s: the colour table is refused\n", table_path);
        return 1;
    }
    if (render_init(&render, &field_2004, &sp->cam) != 0) {
        fprintf(stderr, "camcalib: render_init refused the scenario's camera\n");
        return 1;
    }
    afile_t file;
    if (afile_open(&file, out, err, sizeof err) != 0) {
        fprintf(stderr, "camcalib: %s\n", err);
        return 1;
    }
    FILE *fp = file.fp;
    fprintf(fp,
            "# camcalib frames: seed %llu; F index x_mm y_mm heading_deg body_h_mm pitch_deg tilt_deg pan_deg "
            "nod_deg, then R|C col row\n",
            (unsigned long long)sp->seed);
    /* No ball or robot in the picture: the field is cleared for calibration. */
    render_scene_t scene;
    memset(&scene, 0, sizeof scene);
    scene.ball_x_mm = -5000;
    scene.ball_y_mm = -5000;
    int index = 0;
    for (int s = 0; s < CC_SPOTS; s++) {
        for (int h = 0; h < CC_HEADS; h++, index++) {
            simcam_body_t b;
            simcam_pose_t cam;
            true_camera(sp, er, s, h, &b, &cam);
            const double rate[2] = {0, 0};
            render_frame(&render, &scene, -1, &cam, rate, sp->seed * 7919u + (uint64_t)index, &img);
            if (seg_classify(&table, img.y, img.u, img.v, RENDER_W, RENDER_H, RENDER_W, cls) != SEG_OK) {
                afile_abort(&file);
                return 1;
            }
            const double head_true[3] = {b.tilt_rad, b.pan_rad, b.nod_rad};
            double mean[3] = {0, 0, 0};
            /* The head has come to rest before the readings count: the readings lag the joints
             * (camerr's latency), so the first ones after a move are of the previous pose. */
            for (int k = 0; k < CAMERR_LAG_MAX; k++) {
                double read[3];
                camerr_sense_head(er, &sp->camerr, head_true, read);
            }
            for (int k = 0; k < CC_READINGS; k++) {
                double read[3];
                camerr_sense_head(er, &sp->camerr, head_true, read);
                for (int j = 0; j < 3; j++) {
                    mean[j] += read[j] / CC_READINGS;
                }
            }
            fprintf(fp, "F %d %.1f %.1f %.3f %.3f %.4f %.6f %.6f %.6f\n", index, b.x_mm, b.y_mm,
                    cc_spots[s].heading_deg, b.body_h_mm, sp->walk.pitch_deg, bam_deg(mean[0]), bam_deg(mean[1]),
                    bam_deg(mean[2]));
            for (int r = 0; r < RENDER_H; r++) {
                runs(fp, cls + r * RENDER_W, RENDER_W, 1, r, 1);
            }
            for (int c = 0; c < RENDER_W; c++) {
                for (int r = 0; r < RENDER_H; r++) {
                    col[r] = cls[r * RENDER_W + c];
                }
                runs(fp, col, RENDER_H, 1, c, 0);
            }
        }
    }
    if (afile_commit(&file, err, sizeof err) != 0) {
        fprintf(stderr, "camcalib: %s\n", err);
        return 1;
    }
    return 0;
}

/* The hidden errors in the calibration file's keys (for the checks; a calibration never reads them). */
static void print_truth(const camerr_robot_t *er)
{
    static const char *const keys[9] = {"tilt_offset_deg", "pan_offset_deg",  "nod_offset_deg",
                                        "mount_roll_deg",  "mount_pitch_deg", "mount_yaw_deg",
                                        "mount_fwd_mm",    "mount_left_mm",   "mount_up_mm"};
    printf("%s %d\n", CAMCALIB_MAGIC, CAMCALIB_VERSION);
    for (int k = 0; k < 3; k++) {
        printf("%s %.9f\n", keys[k], er->joint_offset_rad[k] / DEG);
    }
    for (int k = 0; k < 3; k++) {
        printf("%s %.9f\n", keys[3 + k], er->mount_rot_rad[k] / DEG);
    }
    for (int k = 0; k < 3; k++) {
        printf("%s %.9f\n", keys[6 + k], er->mount_mm[k]);
    }
}

/* Field points the true camera sees, from the simulator's double chain with the robot's errors. */
static void project(const sim_params_t *sp, const camerr_robot_t *er)
{
    int index = 0;
    for (int s = 0; s < CC_SPOTS; s++) {
        for (int h = 0; h < CC_HEADS; h++, index++) {
            simcam_body_t b;
            simcam_pose_t cam;
            true_camera(sp, er, s, h, &b, &cam);
            printf("F %d %.1f %.1f %.3f %.3f %.4f %.9f %.9f %.9f\n", index, b.x_mm, b.y_mm, cc_spots[s].heading_deg,
                   b.body_h_mm, sp->walk.pitch_deg, (b.tilt_rad + er->joint_offset_rad[0]) / DEG,
                   (b.pan_rad + er->joint_offset_rad[1]) / DEG, (b.nod_rad + er->joint_offset_rad[2]) / DEG);
            for (int gx = -2000; gx <= 2000; gx += 250) {
                for (int gy = -1250; gy <= 1250; gy += 250) {
                    for (int z = 0; z <= 200; z += 200) {
                        const double p[3] = {gx, gy, z};
                        double u, v;
                        if (simcam_project(&cam, p, &u, &v) && u >= 0 && u <= RENDER_W && v >= 0 && v <= RENDER_H) {
                            /* simcam's pixel centres are at +0.5, the firmware's at whole numbers. */
                            printf("Q %d %d %d %.9f %.9f\n", gx, gy, z, u - 0.5, v - 0.5);
                        }
                    }
                }
            }
        }
    }
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

#define CC_VERIFY_MAX 200000

/* Pixel distances between the firmware's camera with `calib` and the true camera, over the
 * verification poses: median, p95, max into out[3]; the count returned. */
static int verify_one(const sim_params_t *sp, const camerr_robot_t *er, const cam_calib_t *calib, double out[3])
{
    static double d[CC_VERIFY_MAX];
    int n = 0;
    cam_params_t cp;
    cam_default_params(&cp);
    cp.calib = *calib;
    cam_t cam;
    cam_init(&cam, &cp);
    const cc_spot_t spot = {0, 0, 0};
    for (int t = -70; t <= -10; t += 10) {
        for (int pan = -80; pan <= 80; pan += 20) {
            for (int nod = -10; nod <= 40; nod += 10) {
                const double head[3] = {t, pan, nod};
                simcam_body_t b, bt;
                simcam_errors_t e;
                body_at(sp, &spot, head, &b);
                camerr_true_body(er, &sp->camerr, NULL, &b, &bt, &e);
                simcam_pose_t truth;
                simcam_chain_err(&bt, &e, RENDER_W, RENDER_H, &truth);
                const cam_pose_t pose = {{sim_deg_to_bam((b.tilt_rad + er->joint_offset_rad[0]) / DEG),
                                          sim_deg_to_bam((b.pan_rad + er->joint_offset_rad[1]) / DEG),
                                          sim_deg_to_bam((b.nod_rad + er->joint_offset_rad[2]) / DEG)},
                                         (int32_t)lround(b.body_h_mm),
                                         sim_deg_to_bam(sp->walk.pitch_deg)};
                cam_update(&cam, &pose);
                for (int gx = -3000; gx <= 3000; gx += 100) {
                    for (int gy = -3000; gy <= 3000; gy += 100) {
                        const double r = hypot(gx, gy);
                        const double p[3] = {gx, gy, 0};
                        double u, v;
                        q16_t c, w;
                        if (r < 300 || r > 3000 || n >= CC_VERIFY_MAX || !simcam_project(&truth, p, &u, &v) || u < 0 ||
                            u > RENDER_W || v < 0 || v > RENDER_H ||
                            cam_point_to_pixel(&cam, gx, gy, 0, &c, &w) != CAM_OK) {
                            continue;
                        }
                        /* simcam's pixel centres are at +0.5, the firmware's at whole numbers. */
                        d[n++] = hypot(c / 65536.0 - (u - 0.5), w / 65536.0 - (v - 0.5));
                    }
                }
            }
        }
    }
    qsort(d, (size_t)n, sizeof d[0], cmp_double);
    out[0] = n > 0 ? d[(n - 1) / 2] : (double)NAN;
    out[1] = n > 0 ? d[(int)ceil(0.95 * n) - 1] : (double)NAN;
    out[2] = n > 0 ? d[n - 1] : (double)NAN;
    return n;
}

static int verify(const sim_params_t *sp, const camerr_robot_t *er, const char *path)
{
    cam_calib_t calib, none;
    char err[512];
    if (camcalib_load(path, &calib, err, sizeof err) != CAMCALIB_OK) {
        fprintf(stderr, "camcalib: %s\n", err);
        return 1;
    }
    memset(&none, 0, sizeof none);
    cam_calib_t perfect;
    camerr_perfect_calib(er, &perfect); /* the hidden errors in the firmware's units: the floor */
    double a[3], z[3], f[3];
    const int n = verify_one(sp, er, &calib, a);
    verify_one(sp, er, &none, z);
    verify_one(sp, er, &perfect, f);
    printf("verify %d points: calibrated median %.3f p95 %.3f max %.3f px; uncalibrated median %.3f p95 %.3f max "
           "%.3f px; perfect median %.3f p95 %.3f max %.3f px\n",
           n, a[0], a[1], a[2], z[0], z[1], z[2], f[0], f[1], f[2]);
    return n > 0 ? 0 : 1;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        return usage();
    }
    if (strcmp(argv[1], "--help") == 0) {
        fputs(CC_USAGE, stdout);
        return 0;
    }
    const char *cmd = argv[1], *scenario = NULL, *table = "data/tables/default.cmvt", *out = NULL, *calib = NULL;
    long long seed = -1, robot = -1;
    for (int i = 2; i < argc; i++) {
        if (i + 1 >= argc) {
            return usage();
        }
        char *end = NULL;
        if (strcmp(argv[i], "--scenario") == 0) {
            scenario = argv[++i];
        } else if (strcmp(argv[i], "--table") == 0) {
            table = argv[++i];
        } else if (strcmp(argv[i], "--out") == 0) {
            out = argv[++i];
        } else if (strcmp(argv[i], "--calib") == 0) {
            calib = argv[++i];
        } else if (strcmp(argv[i], "--seed") == 0) {
            const char *a = argv[++i];
            seed = strtoll(a, &end, 10);
            if (end == a || *end != '\0' || seed < 0) {
                return usage();
            }
        } else if (strcmp(argv[i], "--robot") == 0) {
            const char *a = argv[++i];
            robot = strtoll(a, &end, 10);
            if (end == a || *end != '\0' || robot < 0 || robot >= SIM_MAX_ROBOTS) {
                return usage();
            }
        } else {
            return usage();
        }
    }
    if (scenario == NULL || (robot < 0 && strcmp(cmd, "seed") != 0)) {
        return usage();
    }
    static sim_params_t sp;
    scenario_out_t so;
    char err[512];
    sim_default_params(&sp);
    if (scenario_load(scenario, &sp, &so, err, sizeof err) != 0) {
        fprintf(stderr, "camcalib: %s\n", err);
        return 2;
    }
    if (seed >= 0) {
        sp.seed = (uint64_t)seed;
    }
    if (strcmp(cmd, "seed") == 0) {
        printf("%llu\n", (unsigned long long)sp.seed);
        return 0;
    }
    camerr_robot_t er;
    camerr_robot_init(&er, &sp.camerr, sp.seed, (int)robot, NULL);
    if (strcmp(cmd, "frames") == 0 && out != NULL) {
        return frames(&sp, &er, table, out);
    }
    if (strcmp(cmd, "truth") == 0) {
        print_truth(&er);
        return 0;
    }
    if (strcmp(cmd, "project") == 0) {
        project(&sp, &er);
        return 0;
    }
    if (strcmp(cmd, "verify") == 0 && calib != NULL) {
        return verify(&sp, &er, calib);
    }
    return usage();
}
