/*
 * loccheck - localisation (firmware/loc, composed in firmware/robot.c) against the simulator's
 * ground truth (issue 8).
 *
 *   loccheck [--table data/tables/default.cmvt] [--out build/check] [--seeds N]
 *
 * One robot in the full simulator (host_sim/sim: Box2D body, rendered camera at 30 Hz, the real
 * firmware: vision, walk engine odometry, SRL) walks a fixed route given to robot_set_override
 * (a rectangle with a sidestep leg), its head scanning left and right (pan 75 sin(2 pi t / 3 s),
 * tilt -5 deg). Every camera frame robot_t.pose is compared with sim_robot_pose:
 *   1. route: 60 s; position and heading error, mean and 90th percentile, after a 5 s warm-up
 *      (the filter starts uniform over the field) and over the whole run;
 *   2. kidnap: the same route, sim_place_robot moves the robot to the point reflected through
 *      the field centre, heading turned by 180 deg, at 15, 30 and 45 s; the time until the
 *      position error is under 200 mm, and until it stays there for 1 s;
 *   3. no landmarks: 10 s scanning, then 10 s with the head down at the carpet (tilt -75,
 *      nod -15): sigma_pos_mm and confidence every 2 s, from the estimate's own output.
 * Writes OUT/loc.md. Seeds 1..N (default 3) for each.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tool_out.h"
#include "sim.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define MAX_FRAMES 4000
#define MAX_KIDNAPS 4

typedef struct {
    double t_s, dur_s;
    hal_walk_cmd_t walk;
} seg_t;

/* The route: 1.6 x 1.0 m rectangle from (-800, -500) heading 0, left turns, one leg sideways. */
static const seg_t route[] = {
    {0, 8, {200, 0, 0}},   {8, 2, {0, 0, 8192}}, {10, 5, {200, 0, 0}},  {15, 2, {0, 0, 8192}}, {17, 8, {200, 0, 0}},
    {25, 2, {0, 0, 8192}}, {27, 1, {0, 0, 0}},   {28, 4, {0, -250, 0}}, {32, 2, {0, 0, 8192}},
};
#define ROUTE_S 34.0
#define ROUTE_N ((int)(sizeof route / sizeof route[0]))

static hal_walk_cmd_t route_at(double t)
{
    t = fmod(t, ROUTE_S);
    for (int i = 0; i < ROUTE_N; i++) {
        if (t >= route[i].t_s && t < route[i].t_s + route[i].dur_s) {
            return route[i].walk;
        }
    }
    return (hal_walk_cmd_t){0, 0, 0};
}

typedef struct {
    double t_s, pos_mm, head_deg, sigma_mm, conf;
    int obs, resets;
    double lik, ex, ey, tx, ty;
} sample_t;

typedef struct {
    uint64_t seed;
    double duration_s;
    int kidnaps;
    double kidnap_s[MAX_KIDNAPS];
    double head_down_s; /* < 0: never */
} run_cfg_t;

typedef struct {
    sample_t s[MAX_FRAMES];
    int n;
    double kidnap_s[MAX_KIDNAPS];
} run_out_t;

static int run(const run_cfg_t *cfg, const uint8_t *table, size_t table_len, run_out_t *out)
{
    static sim_t s;
    sim_params_t p;
    sim_default_params(&p);
    p.seed = cfg->seed;
    p.robot_count = 1;
    p.start[0] = (sim_start_t){ROBOT_TEAM_RED, 2, -800, -500, 0};
    p.ball_x_mm = -1900; /* in a corner, off the route */
    p.ball_y_mm = 1150;
    p.color_table = table;
    p.color_table_len = table_len;
    p.duration_s = cfg->duration_s;
    char err[256];
    if (sim_init(&s, &p, err, sizeof err) != 0) {
        fprintf(stderr, "loccheck: %s\n", err);
        return -1;
    }
    out->n = 0;
    int next_kidnap = 0;
    uint32_t frames = 0;
    const int64_t end_us = (int64_t)(cfg->duration_s * 1e6);
    while (s.t_us < end_us) {
        const double t = (double)s.t_us * 1e-6;
        if (next_kidnap < cfg->kidnaps && t >= cfg->kidnap_s[next_kidnap]) {
            phys_pose_t pp;
            sim_robot_pose(&s, 0, &pp);
            sim_place_robot(&s, 0, -pp.x_mm, -pp.y_mm, sim_wrap_pi(pp.heading_rad + PI));
            out->kidnap_s[next_kidnap++] = t;
        }
        robot_override_t ov;
        memset(&ov, 0, sizeof ov);
        ov.walk_valid = true;
        ov.walk = route_at(t);
        ov.head_valid = true;
        if (cfg->head_down_s >= 0 && t >= cfg->head_down_s) {
            ov.head = (hal_head_t){sim_deg_to_bam(-75), 0, sim_deg_to_bam(-15)};
        } else {
            ov.head = (hal_head_t){sim_deg_to_bam(-5), sim_deg_to_bam(75 * sin(2 * PI * t / 3.0)), 0};
        }
        robot_set_override(&s.robots[0].fw, &ov);
        sim_step(&s);
        const robot_t *fw = &s.robots[0].fw;
        if (fw->counters.camera_frames != frames && out->n < MAX_FRAMES) {
            frames = fw->counters.camera_frames;
            phys_pose_t pp;
            sim_robot_pose(&s, 0, &pp);
            sample_t *sm = &out->s[out->n++];
            sm->t_s = (double)s.t_us * 1e-6;
            sm->pos_mm = hypot(fw->pose.pose.x_mm - pp.x_mm, fw->pose.pose.y_mm - pp.y_mm);
            sm->head_deg = fabs(sim_wrap_pi(sim_bam_to_rad(fw->pose.pose.heading_bam) - pp.heading_rad)) / DEG;
            sm->sigma_mm = fw->pose.sigma_pos_mm;
            sm->conf = fw->pose.confidence_q16 / 65536.0;
            sm->obs = fw->loc_report.obs_used;
            sm->resets = fw->loc_report.reset_count;
            sm->lik = fw->loc_report.mean_likelihood_q16 / 65536.0;
            sm->ex = fw->pose.pose.x_mm;
            sm->ey = fw->pose.pose.y_mm;
            sm->tx = pp.x_mm;
            sm->ty = pp.y_mm;
            if (getenv("LOCCHECK_TRACE") != NULL) {
                printf(
                    "%.3f err %.0f hd %.1f sig %.0f conf %.2f obs %d reset %d lik %.3f est %.0f %.0f true %.0f %.0f\n",
                    sm->t_s, sm->pos_mm, sm->head_deg, sm->sigma_mm, sm->conf, sm->obs, sm->resets, sm->lik, sm->ex,
                    sm->ey, sm->tx, sm->ty);
                for (int k = 1; k < OBJ_COUNT; k++) {
                    const obj_percept_t *pc = &fw->vision_out.objects.percepts[k];
                    if (pc->visible) {
                        printf("    obj %d d %d b %.1f area %u box %u-%u %u-%u\n", k, pc->distance_mm,
                               sim_bam_to_rad(pc->bearing_bam) / DEG, pc->area_px, pc->x_min, pc->x_max, pc->y_min,
                               pc->y_max);
                    }
                }
            }
        }
    }
    sim_free(&s);
    return 0;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Mean and nearest-rank 90th percentile of field k (0 pos, 1 heading) over t in [t0, t1). */
static void stats(const run_out_t *r, int k, double t0, double t1, double *mean, double *p90)
{
    static double v[MAX_FRAMES];
    int n = 0;
    double sum = 0;
    for (int i = 0; i < r->n; i++) {
        if (r->s[i].t_s >= t0 && r->s[i].t_s < t1) {
            v[n] = k == 0 ? r->s[i].pos_mm : r->s[i].head_deg;
            sum += v[n++];
        }
    }
    if (n == 0) {
        *mean = *p90 = (double)NAN;
        return;
    }
    qsort(v, (size_t)n, sizeof v[0], cmp_double);
    *mean = sum / n;
    int q = (int)ceil(0.9 * n) - 1;
    *p90 = v[q < 0 ? 0 : q];
}

/* Seconds from t0 until the position error is first under lim_mm, and until it stays under it
 * for hold_s (before t_end); -1 when never. */
static void recovery(const run_out_t *r, double t0, double t_end, double lim_mm, double hold_s, double *first,
                     double *stable)
{
    *first = *stable = -1;
    double under_since = -1;
    for (int i = 0; i < r->n; i++) {
        const sample_t *s = &r->s[i];
        if (s->t_s < t0 || s->t_s >= t_end) {
            continue;
        }
        if (s->pos_mm < lim_mm) {
            if (*first < 0) {
                *first = s->t_s - t0;
            }
            if (under_since < 0) {
                under_since = s->t_s;
            }
            if (*stable < 0 && s->t_s - under_since >= hold_s) {
                *stable = under_since - t0;
            }
        } else {
            under_since = -1;
        }
    }
}


static const char loccheck_usage[] =
    "usage: loccheck [--table FILE] [--out DIR] [--seeds N]\n"
    "  localisation against the simulator's truth: a route, kidnapping, no landmarks;\n"
    "  report DIR/loc.md (default build/check), N seeds of the route (1..100, default 3)\n";

int main(int argc, char **argv)
{
    const char *table_path = "data/tables/default.cmvt", *out_dir = "build/check";
    int seeds = 3;
    if (tool_help(argc, argv, loccheck_usage)) {
        return 0;
    }
    if (argc % 2 == 0) {
        fputs(loccheck_usage, stderr);
        return 2;
    }
    for (int i = 1; i + 1 < argc; i += 2) {
        if (strcmp(argv[i], "--table") == 0) {
            table_path = argv[i + 1];
        } else if (strcmp(argv[i], "--out") == 0) {
            out_dir = argv[i + 1];
        } else if (strcmp(argv[i], "--seeds") == 0) {
            double v;
            if (tool_num("loccheck", "--seeds", argv[i + 1], 1, 100, 1, &v) != 0) {
                return 2;
            }
            seeds = (int)v;
        } else {
            fputs(loccheck_usage, stderr);
            return 2;
        }
    }
    static uint8_t table[1 << 18];
    const size_t tlen = sim_read_file(table_path, table, sizeof table);
    if (tlen == 0) {
        fprintf(stderr, "loccheck: cannot read %s\n", table_path);
        return 1;
    }
    afile_t md_file;
    FILE *md = tool_out_open("loccheck", out_dir, "loc.md", &md_file);
    if (md == NULL) {
        return 1;
    }
    static run_out_t r;
    fprintf(md, "# Localisation against the simulator's ground truth\n\n");
    fprintf(md, "Generated by `make loc-check` (tools/loccheck/main.c, the method in its header): one robot in "
                "the full simulator with rendering, the real firmware (vision, walk odometry, SRL), "
                "route and head given by robot_set_override, error of robot_t.pose against "
                "sim_robot_pose at every camera frame.\n");

    fprintf(md, "\n## 1. Route, 60 s, head scanning\n\n");
    fprintf(md, "| seed | pos mean mm (5-60 s) | pos p90 mm | heading mean deg | heading p90 deg | "
                "pos mean mm (0-60 s) | heading mean deg (0-60 s) |\n|---|---|---|---|---|---|---|\n");
    double all_pm = 0, all_hm = 0;
    for (int sd = 1; sd <= seeds; sd++) {
        const run_cfg_t cfg = {(uint64_t)sd, 60, 0, {0}, -1};
        if (run(&cfg, table, tlen, &r) != 0) {
            return 1;
        }
        double pm, p9, hm, h9, pa, p9a, ha, h9a;
        stats(&r, 0, 5, 1e9, &pm, &p9);
        stats(&r, 1, 5, 1e9, &hm, &h9);
        stats(&r, 0, 0, 1e9, &pa, &p9a);
        stats(&r, 1, 0, 1e9, &ha, &h9a);
        all_pm += pm / seeds;
        all_hm += hm / seeds;
        fprintf(md, "| %d | %.0f | %.0f | %.1f | %.1f | %.0f | %.1f |\n", sd, pm, p9, hm, h9, pa, ha);
    }
    fprintf(md, "\nMean over seeds (5-60 s): position %.0f mm, heading %.1f deg (aim: under 100 mm and 10 deg).\n",
            all_pm, all_hm);

    fprintf(md, "\n## 2. Kidnapping (reflected through the field centre, heading + 180 deg)\n\n");
    fprintf(md,
            "| seed | kidnap at s | error just after mm | under 200 mm after s | stays under 200 mm (1 s) after s |\n"
            "|---|---|---|---|---|\n");
    int kid_n = 0, kid_ok = 0;
    double kid_worst = 0;
    for (int sd = 1; sd <= seeds; sd++) {
        const run_cfg_t cfg = {(uint64_t)sd, 60, 3, {15, 30, 45}, -1};
        if (run(&cfg, table, tlen, &r) != 0) {
            return 1;
        }
        for (int k = 0; k < 3; k++) {
            const double t0 = r.kidnap_s[k], t_end = k < 2 ? r.kidnap_s[k + 1] : 1e9;
            double first, stable, after = -1;
            recovery(&r, t0, t_end, 200, 1.0, &first, &stable);
            for (int i = 0; i < r.n; i++) {
                if (r.s[i].t_s >= t0) {
                    after = r.s[i].pos_mm;
                    break;
                }
            }
            kid_n++;
            kid_ok += stable >= 0 && stable < 5;
            kid_worst = fmax(kid_worst, stable < 0 ? 1e9 : stable);
            fprintf(md, "| %d | %.2f | %.0f | %.2f | %.2f |\n", sd, t0, after, first, stable);
        }
    }
    fprintf(md,
            "\nRecovered (under 200 mm for at least 1 s) within 5 s: %d of %d kidnaps; slowest %.2f s (-1: never "
            "within 15 s). "
            "The first time under 200 mm is no measure: the estimate sweeps through the truth while it jumps.\n",
            kid_ok, kid_n, kid_worst >= 1e9 ? -1.0 : kid_worst);

    fprintf(md, "\n## 3. No landmarks: head down at the carpet from 10 s\n\n");
    fprintf(md, "| seed | t s | pos error mm | sigma_pos_mm (estimate) | confidence |\n|---|---|---|---|---|\n");
    for (int sd = 1; sd <= seeds; sd++) {
        const run_cfg_t cfg = {(uint64_t)sd, 20, 0, {0}, 10};
        if (run(&cfg, table, tlen, &r) != 0) {
            return 1;
        }
        double next = 8;
        for (int i = 0; i < r.n; i++) {
            if (r.s[i].t_s >= next) {
                fprintf(md, "| %d | %.1f | %.0f | %.0f | %.3f |\n", sd, r.s[i].t_s, r.s[i].pos_mm, r.s[i].sigma_mm,
                        r.s[i].conf);
                next += 2;
            }
        }
    }
    if (tool_out_close("loccheck", &md_file) != 0) {
        return 1;
    }
    printf("loccheck: tables in %s\n", md_file.path);
    return 0;
}
