/*
 * locgame - localisation in play (issue 17): every robot's belief against the simulator's truth
 * during a whole game, with what each robot was going through at the time.
 *
 *   locgame [--scenario host_sim/scenarios/default.yaml] [--seed N] [--duration S]
 *           [--table data/tables/default.cmvt] --csv FILE
 *
 * Plays the scenario exactly as cmpack-sim does (same parameters, seed and firmware; no
 * telemetry) and writes one CSV row per robot every 100 ms of game time (ROBOT_POSE's rate):
 * truth and belief (field frame, heading wrapped to [-pi, pi]), the position and heading error,
 * the estimate's own sigma and confidence, and the causes tools/locgame/locgame.py explains
 * errors with: camera frames since localisation last had a landmark, particles reset in the
 * last frame, the accelerometer model's situation (0 playing, 1 hooked, 2 wall: a contact),
 * whether a kick is running, goals (every robot is put back to its kick-off pose), and the worst
 * landmark percept since the last row against the truth (bearing and distance error, and
 * whether a beacon or a goal was badly off).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tool_out.h"
#include "scenario.h"
#include "sim.h"

#define PI 3.14159265358979323846
#define ROW_PERIOD_US 100000

static const char usage[] =
    "usage: locgame [--scenario FILE] [--seed N] [--duration S] [--table FILE] [--tilt FILE] --csv FILE\n"
    "  plays the scenario's game and writes every robot's true and believed pose every 100 ms\n"
    "  --tilt: every robot's tilt estimate at every camera frame against the body's true tilt (CSV)\n";

/* The worst landmark percept of each robot since its last row, against the truth: the largest
 * bearing error and distance error of the observations localisation was given (the same
 * loc_obs_from_percepts call as loc_update's), and which kinds were that bad (1 beacon, 2 goal;
 * bad: bearing off by more than BAD_BEARING_DEG or distance by more than BAD_DIST_SHARE). */
#define BAD_BEARING_DEG 10.0
#define BAD_DIST_SHARE 0.3

typedef struct {
    double bearing_deg, dist_mm;
    unsigned bad_kinds;
} percept_err_t;

static percept_err_t g_perr[SIM_MAX_ROBOTS];
static FILE *g_tilt; /* --tilt FILE */

static void check_percepts(const sim_t *s)
{
    for (int i = 0; i < s->p.robot_count; i++) {
        const robot_t *fw = &s->robots[i].fw;
        phys_pose_t pp;
        sim_robot_pose(s, i, &pp);
        loc_obs_t obs[LOC_MAX_OBS];
        const size_t n = loc_obs_from_percepts(&fw->loc.params, &fw->vision_out.objects, fw->vision.cam.params.width,
                                               fw->vision.cam.params.height, obs, LOC_MAX_OBS);
        for (size_t k = 0; k < n; k++) {
            const loc_landmark_t *lm = &fw->loc.params.landmarks[obs[k].landmark];
            const double dx = lm->x_mm - pp.x_mm, dy = lm->y_mm - pp.y_mm;
            const double eb = fabs(sim_wrap_pi(sim_bam_to_rad(obs[k].bearing_bam) - (atan2(dy, dx) - pp.heading_rad))) *
                              180.0 / PI;
            const double d = hypot(dx, dy);
            const double ed = obs[k].has_distance ? fabs(obs[k].distance_mm - d) : 0.0;
            percept_err_t *e = &g_perr[i];
            e->bearing_deg = fmax(e->bearing_deg, eb);
            e->dist_mm = fmax(e->dist_mm, ed);
            if (eb > BAD_BEARING_DEG || ed > BAD_DIST_SHARE * d) {
                /* beacons come first in the table, then the two goals (loc_landmarks_from_field) */
                e->bad_kinds |= obs[k].landmark + FIELD_GOAL_COUNT >= fw->loc.params.landmark_count ? 2u : 1u;
            }
        }
    }
}

/* --tilt FILE, at every camera frame: each robot's tilt estimate of its last frame (vision/tilt.h, issue
 * 28) against the body's true tilt under that frame's picture less the nominal stance, deg. */
static void write_tilt(const sim_t *s)
{
    for (int i = 0; i < s->p.robot_count; i++) {
        const sim_robot_t *r = &s->robots[i];
        const tilt_est_t *te = &r->fw.vision_out.tilt;
        fprintf(g_tilt, "%.3f,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%d\n", (double)s->t_us * 1e-6, i,
                r->cam_tilt_true_rad[0] * 180.0 / PI, r->cam_tilt_true_rad[1] * 180.0 / PI,
                te->pitch_bam * 360.0 / 65536.0, te->roll_bam * 360.0 / 65536.0,
                te->prior_sd_q16 / 65536.0 * 180.0 / PI, te->observations);
    }
}

static void write_rows(FILE *f, const sim_t *s, int goals)
{
    for (int i = 0; i < s->p.robot_count; i++) {
        const sim_robot_t *r = &s->robots[i];
        const robot_t *fw = &r->fw;
        phys_pose_t pp;
        sim_robot_pose(s, i, &pp);
        const double th = sim_wrap_pi(pp.heading_rad);
        const double bx = fw->pose.pose.x_mm, by = fw->pose.pose.y_mm;
        const double bh = sim_bam_to_rad(fw->pose.pose.heading_bam);
        const double err = hypot(bx - pp.x_mm, by - pp.y_mm);
        /* The point-mirrored pose: the field seen from the other end (goal colours swapped). */
        const double mirror = hypot(bx + pp.x_mm, by + pp.y_mm);
        percept_err_t *pe = &g_perr[i];
        /* Penalised (the referee holds it off the field): its belief is no one's concern then. */
        const int penalised = s->p.referee.on && s->ref.robots[i].penalty != HAL_PENALTY_NONE;
        fprintf(
            f, "%.3f,%d,%d,%.1f,%.1f,%.4f,%.1f,%.1f,%.4f,%.1f,%.2f,%.1f,%d,%.3f,%u,%u,%u,%d,%d,%d,%.1f,%.0f,%u,%d\n",
            (double)s->t_us * 1e-6, r->team, r->number, pp.x_mm, pp.y_mm, th, bx, by, bh, err,
            fabs(sim_wrap_pi(bh - th)) * 180.0 / PI, mirror, fw->pose.sigma_pos_mm, fw->pose.confidence_q16 / 65536.0,
            fw->loc.frames_since_obs, fw->loc_report.obs_used, fw->loc_report.reset_count, (int)r->situation,
            s->t_us < r->kick_until_us, goals, pe->bearing_deg, pe->dist_mm, pe->bad_kinds, penalised);
        *pe = (percept_err_t){0, 0, 0};
    }
}

int main(int argc, char **argv)
{
    const char *scenario = "host_sim/scenarios/default.yaml", *table_path = "data/tables/default.cmvt";
    const char *csv = NULL, *tilt_csv = NULL;
    char err_tilt[512];
    double seed = -1, duration = -1;
    if (tool_help(argc, argv, usage)) {
        return 0;
    }
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (i + 1 >= argc) {
            fprintf(stderr, "locgame: unknown or incomplete option '%s'\n%s", a, usage);
            return 2;
        }
        const char *v = argv[++i];
        if (strcmp(a, "--scenario") == 0) {
            scenario = v;
        } else if (strcmp(a, "--table") == 0) {
            table_path = v;
        } else if (strcmp(a, "--csv") == 0) {
            csv = v;
        } else if (strcmp(a, "--tilt") == 0) {
            tilt_csv = v;
        } else if (strcmp(a, "--seed") == 0) {
            if (tool_num("locgame", a, v, 0, 4294967295.0, 1, &seed) != 0) {
                return 2;
            }
        } else if (strcmp(a, "--duration") == 0) {
            if (tool_num("locgame", a, v, 0.1, 3600, 0, &duration) != 0) {
                return 2;
            }
        } else {
            fprintf(stderr, "locgame: unknown or incomplete option '%s'\n%s", a, usage);
            return 2;
        }
    }
    if (csv == NULL) {
        fprintf(stderr, "locgame: --csv FILE is needed\n%s", usage);
        return 2;
    }
    static sim_params_t p;
    sim_default_params(&p);
    scenario_out_t so;
    char err[512];
    if (scenario_load(scenario, &p, &so, err, sizeof err) != 0) {
        fprintf(stderr, "locgame: %s\n", err);
        return 2;
    }
    if (seed >= 0) {
        p.seed = (uint64_t)seed;
    }
    if (duration > 0) {
        p.duration_s = duration;
    }
    static uint8_t table[1 << 17];
    const size_t table_len = sim_read_file(table_path, table, sizeof table);
    if (table_len == 0) {
        fprintf(stderr, "locgame: cannot read colour table %s\n", table_path);
        return 1;
    }
    p.color_table = table;
    p.color_table_len = table_len;
    static sim_t s;
    if (sim_init(&s, &p, err, sizeof err) != 0) {
        fprintf(stderr, "locgame: %s: %s\n", scenario, err);
        return 2;
    }
    afile_t out;
    if (afile_open(&out, csv, err, sizeof err) != 0) {
        fprintf(stderr, "locgame: cannot write %s\n", err);
        sim_free(&s);
        return 1;
    }
    FILE *f = out.fp;
    static afile_t tilt_out;
    if (tilt_csv != NULL) {
        if (afile_open(&tilt_out, tilt_csv, err_tilt, sizeof err_tilt) != 0) {
            fprintf(stderr, "locgame: cannot write %s\n", err_tilt);
            afile_abort(&out);
            sim_free(&s);
            return 1;
        }
        g_tilt = tilt_out.fp;
        fprintf(g_tilt, "t_s,robot,true_pitch_deg,true_roll_deg,est_pitch_deg,est_roll_deg,sd_deg,observations\n");
    }
    fputs("t_s,team,number,true_x_mm,true_y_mm,true_heading_rad,belief_x_mm,belief_y_mm,belief_heading_rad,"
          "err_mm,heading_err_deg,mirror_err_mm,sigma_mm,confidence,frames_since_landmark,landmarks,resets,"
          "situation,kicking,goals,percept_bearing_err_deg,percept_dist_err_mm,bad_percepts,penalised\n",
          f);
    const int64_t end_us = (int64_t)(p.duration_s * 1e6);
    int64_t next_row_us = ROW_PERIOD_US;
    uint32_t frames_seen = 0;
    while (s.t_us < end_us) {
        sim_step(&s);
        if (s.cam_frames != frames_seen) {
            frames_seen = s.cam_frames;
            check_percepts(&s);
            if (g_tilt != NULL) {
                write_tilt(&s);
            }
        }
        if (s.t_us >= next_row_us) {
            write_rows(f, &s, s.score[0] + s.score[1]);
            next_row_us += ROW_PERIOD_US;
        }
    }
    if (afile_commit(&out, err, sizeof err) != 0) {
        fprintf(stderr, "locgame: cannot write %s\n", err);
        if (g_tilt != NULL) {
            afile_abort(&tilt_out);
        }
        sim_free(&s);
        return 1;
    }
    if (g_tilt != NULL && afile_commit(&tilt_out, err_tilt, sizeof err_tilt) != 0) {
        fprintf(stderr, "locgame: cannot write %s\n", err_tilt);
        sim_free(&s);
        return 1;
    }
    printf("locgame: seed %llu, %.0f s, score %d:%d -> %s\n", (unsigned long long)p.seed, p.duration_s, s.score[0],
           s.score[1], csv);
    sim_free(&s);
    return 0;
}
