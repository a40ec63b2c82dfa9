/*
 * kicklab - the kick lab (issue 18; report sections 6.1, 6.2): one robot on an empty field
 * learning what its kicks do with its own vision and localisation (behavior/klab.h), the
 * simulator playing the report's human who puts the ball down in front of it.
 *
 *   kicklab jobs [--scenario FILE]
 *       the trials as job lines "KICK PROC TRIAL" (the scenario's lab.trials per kick and
 *       procedure), for GNU parallel (tools/kicklab/kicklab.mk)
 *   kicklab trial --kick NAME --proc angle|distance --trial N [--scenario FILE] [--table FILE]
 *       one trial, its own deterministic run (the seed from the scenario's, the kick, the
 *       procedure and N): one CSV row on stdout, what the robot measured and, apart, the
 *       simulator's hidden truth for the comparison (the robot never sees it)
 *   kicklab merge --lib OUT.txt --csv OUT.csv ROWS.csv...
 *       every trial row, sorted (kick, procedure, trial), into OUT.csv with a header; the kept
 *       trials into the library (the firmware's klib_acc / klib_format) OUT.txt: the angle from
 *       every trial whose angle fit was kept (both procedures), the distance from the distance
 *       trials
 *   kicklab defaults --lib OUT.txt
 *       the firmware's built-in library (the report's Fig. 4(b)) in the file format
 *   kicklab truth [--scenario FILE]
 *       the scenario's hidden kick effects as CSV, for the lab's tables (never the robot's)
 *
 * The human (report 6.1: "human assistance only in placing the ball in front of the robot"):
 * for each kick a set-up where its nominal path (forward: straight; head kicks: about 70 deg
 * aside; hard ones: 3 m) has the field's length or diagonal before it, so the ball stops in
 * open field; the ball 230 mm in front for an angle trial (within kicking range), 450 mm for a
 * distance trial (the robot approaches it), put down within +-15 mm.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "datapath.h"
#include "scenario.h"
#include "sim.h"
#include "tool_out.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define MAX_ROWS 20000
#define ROW_LEN 512

static const char usage[] =
    "usage: kicklab jobs [--scenario FILE]\n"
    "       kicklab trial --kick NAME --proc angle|distance --trial N [--scenario FILE] [--table FILE]\n"
    "       kicklab merge --lib OUT.txt --csv OUT.csv ROWS.csv...\n"
    "       kicklab defaults --lib OUT.txt\n"
    "       kicklab truth [--scenario FILE]\n"
    "  the kick lab (report 6.1, 6.2): trial lists, one trial's CSV row, the merged trials and\n"
    "  the learned kick library (motion/klib.h)\n";

static const char *const verdict_names[KLAB_VERDICT_COUNT] = {"kept", "few_frames", "no_motion", "no_kick",
                                                              "lost_ball"};

typedef struct {
    double ball_x, ball_y, heading_deg; /* where the ball is put down, the robot's heading */
} setup_t;

/* The human's set-up for a kick (see the header). */
static setup_t setup_of(hal_kick_t k)
{
    switch (k) {
    case HAL_KICK_HEAD_RIGHT:
        return (setup_t){-1000, -300, 70};
    case HAL_KICK_HEAD_LEFT:
        return (setup_t){-1000, 300, -70};
    case HAL_KICK_HARD_HEAD_RIGHT:
        return (setup_t){-1800, -700, 95};
    case HAL_KICK_HARD_HEAD_LEFT:
        return (setup_t){-1800, 700, -95};
    default:
        return (setup_t){-1500, 0, 0};
    }
}

static hal_kick_t kick_by_name(const char *n)
{
    for (int k = HAL_KICK_NONE + 1; k < HAL_KICK_COUNT; k++) {
        if (strcmp(n, klib_kick_name((hal_kick_t)k)) == 0) {
            return (hal_kick_t)k;
        }
    }
    return HAL_KICK_NONE;
}

static int load_scenario(const char *path, sim_params_t *p)
{
    scenario_out_t so;
    scenario_defaults(p, &so);
    char err[512];
    if (path != NULL && scenario_load(path, p, &so, err, sizeof err) != 0) {
        fprintf(stderr, "kicklab: %s\n", err);
        return -1;
    }
    if (p->lab_trials <= 0) {
        p->lab_trials = 40;
    }
    return 0;
}

/* The scenario's hidden kick effects (for the lab's tables only; the robot never reads them). */
static int cmd_truth(const char *scenario)
{
    sim_params_t p;
    if (load_scenario(scenario, &p) != 0) {
        return 2;
    }
    printf("kick,angle_right_deg,angle_sigma_deg,dist_mm,dist_sigma_mm\n");
    for (int k = HAL_KICK_NONE + 1; k < HAL_KICK_COUNT; k++) {
        const sim_kick_t *t = &p.kicks[k];
        printf("%s,%g,%g,%g,%g\n", klib_kick_name((hal_kick_t)k), t->angle_deg, t->angle_sigma_deg, t->dist_mm,
               t->dist_sigma_mm);
    }
    return 0;
}

static int cmd_jobs(const char *scenario)
{
    sim_params_t p;
    if (load_scenario(scenario, &p) != 0) {
        return 2;
    }
    for (int k = HAL_KICK_NONE + 1; k < HAL_KICK_COUNT; k++) {
        for (int proc = 0; proc < 2; proc++) {
            for (int t = 0; t < p.lab_trials; t++) {
                printf("%s %s %d\n", klib_kick_name((hal_kick_t)k), proc == 0 ? "angle" : "distance", t);
            }
        }
    }
    return 0;
}

/* The report's convention: + = to the robot's right, degrees in (-180, 180]. */
static double right_deg_of_bam(int32_t bam) { return -(double)bam * 360.0 / 65536.0; }

static int cmd_trial(const char *scenario, const char *table, hal_kick_t kick, klab_mode_t mode, int trial)
{
    static sim_params_t p;
    if (load_scenario(scenario, &p) != 0) {
        return 2;
    }
    static uint8_t table_bytes[1 << 17];
    char path[AFILE_PATH_MAX], err[1024];
    if (table == NULL && sim_find_file(SIM_FILE_DATA, "tables/default.cmvt", path, sizeof path, err, sizeof err) != 0) {
        fprintf(stderr, "kicklab: no colour table; tried %s\n", err);
        return 2;
    }
    if (sim_load_table(table != NULL ? table : path, table_bytes, sizeof table_bytes, &p.color_table_len, err,
                       sizeof err) != 0) {
        fprintf(stderr, "kicklab: %s\n", err);
        return 2;
    }
    p.color_table = table_bytes;
    const uint64_t base = p.seed;
    /* One seed per trial: the same row whatever runs before or beside it. */
    p.seed = ((base * 16u + (uint64_t)kick) * 2u + (mode == KLAB_DISTANCE)) * 100000u + (uint64_t)trial;
    p.lab_mode = mode;
    p.lab_kick = kick;
    p.threads = 1;
    p.robot_count = 1;
    fix_rng_t hand;
    fix_rng_seed_stream(&hand, p.seed, 0x68616e64u);
    const setup_t su = setup_of(kick);
    const double jx = ((double)fix_rng_u32(&hand) / 4294967296.0 - 0.5) * 30.0;
    const double jy = ((double)fix_rng_u32(&hand) / 4294967296.0 - 0.5) * 30.0;
    const double h = su.heading_deg * DEG, c = cos(h), s = sin(h);
    const double ahead = mode == KLAB_ANGLE ? 230.0 : 450.0;
    p.ball_x_mm = su.ball_x + jx;
    p.ball_y_mm = su.ball_y + jy;
    p.start[0] = (sim_start_t){ROBOT_TEAM_RED, 2, su.ball_x - ahead * c, su.ball_y - ahead * s, su.heading_deg};
    p.cam_fault[0] = (sim_cam_fault_t){0, 0};
    static sim_t sim;
    if (sim_init(&sim, &p, err, sizeof err) != 0) {
        fprintf(stderr, "kicklab: %s\n", err);
        return 2;
    }
    const int64_t limit_us = mode == KLAB_ANGLE ? 20000000 : 120000000;
    const klab_t *lab = &sim.robots[0].fw.bhv.lab;
    uint32_t seen_kicks = 0;
    double kick_heading = 0, true_angle = (double)NAN, true_dist = (double)NAN, stop_x = (double)NAN,
           stop_y = (double)NAN;
    double kick_x = 0, kick_y = 0;
    while (lab->results_n == 0 && sim.t_us < limit_us) {
        sim_step(&sim);
        if (sim.kick_events != seen_kicks && seen_kicks == 0) {
            /* The simulator's hidden draw for the first kick (for the table, never the robot). */
            phys_pose_t rp;
            sim_robot_pose(&sim, 0, &rp);
            kick_heading = rp.heading_rad;
            kick_x = rp.x_mm;
            kick_y = rp.y_mm;
            true_angle = sim_wrap_pi(kick_heading - sim.kicks[0].angle_rad) / DEG;
            true_dist = sim.kicks[0].dist_mm;
            stop_x = sim.kicks[0].stop_x;
            stop_y = sim.kicks[0].stop_y;
        }
        seen_kicks = sim.kick_events;
    }
    const klab_result_t *r = klab_result(lab, 0);
    /* The error budget of a distance trial, from the truth: the ball's real travel (from where
     * it lay at the kick to where it rests now), and how far the robot's believed pose at the
     * kick and believed final ball were from the true ones (attack frame = field frame: red
     * attacks +x). */
    phys_pose_t bp;
    sim_ball(&sim, &bp);
    const double travel = seen_kicks > 0 ? hypot(bp.x_mm - sim.kicks[0].from_x, bp.y_mm - sim.kicks[0].from_y)
                                         : (double)NAN;
    const double init_err = r != NULL && mode == KLAB_DISTANCE && seen_kicks > 0
                                ? hypot(r->initial.x_mm - kick_x, r->initial.y_mm - kick_y)
                                : (double)NAN;
    const double final_err = r != NULL && mode == KLAB_DISTANCE && r->verdict == KLAB_KEPT
                                 ? hypot(r->final_x_mm - bp.x_mm, r->final_y_mm - bp.y_mm)
                                 : (double)NAN;
    if (getenv("KICKLAB_DEBUG") != NULL && r != NULL && seen_kicks > 0) {
        int32_t kx, ky;
        fix_pose_to_global(&r->initial, r->kick_ball_x_mm, r->kick_ball_y_mm, &kx, &ky);
        fprintf(stderr,
                "robot true %.0f %.0f %.1f believed %d %d %.1f | ball at kick true %.0f %.0f believed %d %d | final "
                "true %.0f %.0f believed %d %d\n",
                kick_x, kick_y, kick_heading / DEG, r->initial.x_mm, r->initial.y_mm,
                r->initial.heading_bam * 360.0 / 65536, sim.kicks[0].from_x, sim.kicks[0].from_y, kx, ky, bp.x_mm,
                bp.y_mm, r->final_x_mm, r->final_y_mm);
    }
    const char *verdict = r != NULL && r->verdict < KLAB_VERDICT_COUNT ? verdict_names[r->verdict] : "lab_timeout";
    const field_t *f = p.field;
    /* Where the truth's ball would stop: in open field, or against a wall (then the distance
     * the robot finds is short of the draw). */
    const int open = isfinite(stop_x) && fabs(stop_x) < f->length_mm / 2.0 - 100 &&
                     fabs(stop_y) < f->width_mm / 2.0 - 100;
    printf("%s,%s,%d,%llu,%s,%d", klib_kick_name(kick), mode == KLAB_ANGLE ? "angle" : "distance", trial,
           (unsigned long long)p.seed, verdict, r != NULL && r->verdict == KLAB_KEPT);
    if (r != NULL) {
        printf(",%.2f,%u,%u,%d,%d,%.2f,%d,%d,%d,%d,%.3f,%.3f",
               mode == KLAB_ANGLE || r->angle_verdict == KLAB_KEPT ? right_deg_of_bam(r->angle_bam) : (double)NAN,
               r->frames, r->seen, r->speed_mm_s, r->dist_mm,
               mode == KLAB_DISTANCE ? right_deg_of_bam(r->travel_angle_bam) : (double)NAN, r->disp_x_mm, r->disp_y_mm,
               r->kick_ball_x_mm, r->kick_ball_y_mm, r->initial_conf_q16 / 65536.0, r->final_conf_q16 / 65536.0);
    } else {
        printf(",nan,0,0,0,0,nan,0,0,0,0,0,0");
    }
    printf(",%.2f,%.0f,%d,%.0f,%.0f,%.0f,%u,%.1f", true_angle, true_dist, open, travel, init_err, final_err,
           sim.kick_events, (double)sim.t_us * 1e-6);
    /* The angle's own verdict: a distance trial measures the trajectory angle too. */
    printf(",%s,%d\n",
           r != NULL && r->angle_verdict < KLAB_VERDICT_COUNT ? verdict_names[r->angle_verdict] : "lab_timeout",
           r != NULL && r->angle_verdict == KLAB_KEPT);
    sim_free(&sim);
    return 0;
}

static const char header[] =
    "kick,proc,trial,seed,verdict,kept,angle_right_deg,frames,seen,speed_mm_s,dist_mm,travel_right_deg,"
    "disp_x_mm,disp_y_mm,kick_ball_x_mm,kick_ball_y_mm,initial_conf,final_conf,"
    "truth_angle_right_deg,truth_dist_mm,truth_open_field,truth_travel_mm,truth_initial_err_mm,truth_final_err_mm,"
    "kicks_made,sim_s,angle_verdict,angle_kept\n";

#define ANGLE_KEPT_COL 27 /* the header's angle_kept, 0-based */

typedef struct {
    int kick, proc, trial;
    char text[ROW_LEN];
} row_t;

static int row_cmp(const void *a, const void *b)
{
    const row_t *x = a, *y = b;
    return x->kick != y->kick ? x->kick - y->kick : (x->proc != y->proc ? x->proc - y->proc : x->trial - y->trial);
}

/* Field `i` (0-based) of a CSV row, into buf. */
static const char *field_of(const char *row, int i, char *buf, size_t cap)
{
    const char *p = row;
    for (int k = 0; k < i && p != NULL; k++) {
        p = strchr(p, ',');
        p = p != NULL ? p + 1 : NULL;
    }
    size_t n = 0;
    while (p != NULL && p[n] != '\0' && p[n] != ',' && p[n] != '\n' && n + 1 < cap) {
        n++;
    }
    memcpy(buf, p != NULL ? p : "", n);
    buf[n] = '\0';
    return buf;
}

static int write_lib(const char *path, const klib_t *lib, const char *comment)
{
    char buf[KLIB_MAX_BYTES], err[AFILE_PATH_MAX + 128];
    size_t len = 0;
    if (klib_format(lib, comment, buf, sizeof buf, &len) != KLIB_OK) {
        fprintf(stderr, "kicklab: the library does not fit the file format\n");
        return 1;
    }
    if (afile_write_whole(path, buf, len, err, sizeof err) != 0) {
        fprintf(stderr, "kicklab: cannot write %s\n", err);
        return 1;
    }
    return 0;
}

static int cmd_merge(const char *lib_path, const char *csv_path, int nfiles, char **files)
{
    static row_t rows[MAX_ROWS];
    int n = 0;
    for (int i = 0; i < nfiles; i++) {
        FILE *fp = fopen(files[i], "r");
        if (fp == NULL) {
            fprintf(stderr, "kicklab: cannot read %s\n", files[i]);
            return 1;
        }
        char line[ROW_LEN], b[64];
        while (fgets(line, sizeof line, fp) != NULL) {
            if (strncmp(line, "kick,", 5) == 0 || line[0] == '\n') {
                continue;
            }
            if (n >= MAX_ROWS) {
                fprintf(stderr, "kicklab: more than %d rows\n", MAX_ROWS);
                fclose(fp);
                return 1;
            }
            row_t *r = &rows[n];
            r->kick = kick_by_name(field_of(line, 0, b, sizeof b));
            r->proc = strcmp(field_of(line, 1, b, sizeof b), "distance") == 0;
            r->trial = atoi(field_of(line, 2, b, sizeof b));
            if (r->kick == HAL_KICK_NONE) {
                fprintf(stderr, "kicklab: %s: a row of no kick: %s", files[i], line);
                fclose(fp);
                return 1;
            }
            snprintf(r->text, sizeof r->text, "%s", line);
            n++;
        }
        fclose(fp);
    }
    qsort(rows, (size_t)n, sizeof rows[0], row_cmp);
    /* The library: the firmware's own statistics over the kept trials, in trial order. */
    klib_t lib;
    klib_defaults(&lib);
    klib_acc_t ang[HAL_KICK_COUNT], dist[HAL_KICK_COUNT];
    for (int k = 0; k < HAL_KICK_COUNT; k++) {
        klib_acc_init(&ang[k]);
        klib_acc_init(&dist[k]);
    }
    /* The angle from every trial whose fit was kept (angle and distance trials: both watch the
     * kicked ball roll), the distance from the kept distance trials. */
    for (int i = 0; i < n; i++) {
        char b[64];
        if (atoi(field_of(rows[i].text, ANGLE_KEPT_COL, b, sizeof b)) == 1) {
            (void)klib_acc_add(&ang[rows[i].kick],
                               (int32_t)lround(100.0 * atof(field_of(rows[i].text, 6, b, sizeof b))));
        }
        if (rows[i].proc == 1 && atoi(field_of(rows[i].text, 5, b, sizeof b)) == 1) {
            (void)klib_acc_add(&dist[rows[i].kick], atoi(field_of(rows[i].text, 10, b, sizeof b)));
        }
    }
    for (int k = HAL_KICK_NONE + 1; k < HAL_KICK_COUNT; k++) {
        klib_entry_t *e = (klib_entry_t *)(uintptr_t)klib_find(&lib, (hal_kick_t)k);
        int32_t mean, sd;
        if (klib_acc_result(&ang[k], &mean, &sd)) {
            e->angle_right_cdeg = mean;
            e->angle_sd_cdeg = sd;
            e->angle_n = ang[k].n;
        }
        if (klib_acc_result(&dist[k], &mean, &sd)) {
            e->dist_mm = mean;
            e->dist_sd_mm = sd;
            e->dist_n = dist[k].n;
        }
    }
    afile_t af;
    char err[AFILE_PATH_MAX + 128];
    if (afile_open(&af, csv_path, err, sizeof err) != 0) {
        fprintf(stderr, "kicklab: cannot write %s\n", err);
        return 1;
    }
    fputs(header, af.fp);
    for (int i = 0; i < n; i++) {
        fputs(rows[i].text, af.fp);
    }
    if (afile_commit(&af, err, sizeof err) != 0) {
        fprintf(stderr, "kicklab: cannot write %s\n", err);
        return 1;
    }
    return write_lib(lib_path, &lib,
                     "cmpack04 kick library (report 6.3: the motion library), learned by the robot in the kick lab\n"
                     "(make kick-lab: report 6.1 trajectory angle, 6.2 distance; tools/kicklab). One kick a line;\n"
                     "angles in centidegrees, + = to the robot's right; dist = the ball's travel from where it lay.\n"
                     "Read by firmware/motion/klib.h; *_n = kept trials (0: the built-in value, not measured).");
}

int main(int argc, char **argv)
{
    if (argc < 2 || tool_help(argc, argv, usage)) {
        if (argc < 2) {
            fputs(usage, stderr);
        }
        return argc < 2 ? 2 : 0;
    }
    const char *cmd = argv[1], *scenario = NULL, *table = NULL, *lib = NULL, *csv = NULL;
    hal_kick_t kick = HAL_KICK_NONE;
    klab_mode_t mode = KLAB_OFF;
    double trial = -1;
    int i = 2;
    for (; i < argc && strncmp(argv[i], "--", 2) == 0; i++) {
        const char *a = argv[i];
        if (i + 1 >= argc) {
            fprintf(stderr, "kicklab: %s needs a value\n%s", a, usage);
            return 2;
        }
        const char *v = argv[++i];
        if (strcmp(a, "--scenario") == 0) {
            scenario = v;
        } else if (strcmp(a, "--table") == 0) {
            table = v;
        } else if (strcmp(a, "--lib") == 0) {
            lib = v;
        } else if (strcmp(a, "--csv") == 0) {
            csv = v;
        } else if (strcmp(a, "--kick") == 0) {
            kick = kick_by_name(v);
            if (kick == HAL_KICK_NONE) {
                fprintf(stderr,
                        "kicklab: --kick '%s': forward, head_right, head_left, hard_head_right, hard_head_left\n", v);
                return 2;
            }
        } else if (strcmp(a, "--proc") == 0) {
            mode = strcmp(v, "angle") == 0 ? KLAB_ANGLE : (strcmp(v, "distance") == 0 ? KLAB_DISTANCE : KLAB_OFF);
            if (mode == KLAB_OFF) {
                fprintf(stderr, "kicklab: --proc '%s': angle or distance\n", v);
                return 2;
            }
        } else if (strcmp(a, "--trial") == 0) {
            if (tool_num("kicklab", a, v, 0, 9999, 1, &trial) != 0) {
                return 2;
            }
        } else {
            fprintf(stderr, "kicklab: unknown option '%s'\n%s", a, usage);
            return 2;
        }
    }
    if (strcmp(cmd, "truth") == 0 && i == argc) {
        return cmd_truth(scenario);
    }
    if (strcmp(cmd, "jobs") == 0 && i == argc) {
        return cmd_jobs(scenario);
    }
    if (strcmp(cmd, "trial") == 0 && i == argc && kick != HAL_KICK_NONE && mode != KLAB_OFF && trial >= 0) {
        return cmd_trial(scenario, table, kick, mode, (int)trial);
    }
    if (strcmp(cmd, "merge") == 0 && lib != NULL && csv != NULL && i < argc) {
        return cmd_merge(lib, csv, argc - i, argv + i);
    }
    if (strcmp(cmd, "defaults") == 0 && lib != NULL && i == argc) {
        klib_t l;
        klib_defaults(&l);
        return write_lib(lib, &l, "cmpack04 kick library: the firmware's built-in one (report Fig. 4(b)), not learned");
    }
    fprintf(stderr, "kicklab: bad command line\n%s", usage);
    return 2;
}
