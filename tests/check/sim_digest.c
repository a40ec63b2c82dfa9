/*
 * sim_digest.c - build/host/bin/sim-digest: a game's every camera image and accelerometer
 * sample as text, for proving that a speed-up changed nothing (tests/check/sim_same.sh diffs
 * the output of two builds; the first differing line names the frame or the sample).
 *
 *   sim-digest [--scenario FILE] [--seed N] [--duration S] [--threads N] [--jobs FILE]
 *
 * Per camera frame and robot: "cam T_US ROBOT HASH", HASH over all seven planes of its
 * render_image_t (YUV, material, object, class, depth). Per sensor frame: "acc T_US" and every
 * robot's three samples. Last: "end" with the score and the kicks made. The colour table is
 * data/tables/default.cmvt (run from the repository root).
 *
 * --jobs FILE also writes the camera parameters and every camera frame's renderer inputs (the
 * scene and each camera's sim_cam_job_t; raw structs, for this machine only) for render-replay
 * (render_replay.c), which renders the game's views again without the game.
 */
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scenario.h"
#include "sim.h"
#include "tool_out.h"
#include "check/sim_hash.h"

static const char usage[] =
    "usage: sim-digest [--scenario FILE] [--seed N] [--duration S] [--threads N] [--jobs FILE]\n";

int main(int argc, char **argv)
{
    if (tool_help(argc, argv, usage)) {
        return 0;
    }
    static sim_params_t p;
    sim_default_params(&p);
    double seed = -1, duration = -1, threads = 0;
    const char *scenario = NULL, *jobs_path = NULL;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (v == NULL) {
            fprintf(stderr, "sim-digest: %s needs a value\n%s", a, usage);
            return 2;
        }
        i++;
        if (strcmp(a, "--scenario") == 0) {
            scenario = v;
        } else if (strcmp(a, "--seed") == 0) {
            if (tool_num("sim-digest", a, v, 0, 1e15, 1, &seed) != 0) {
                return 2;
            }
        } else if (strcmp(a, "--duration") == 0) {
            if (tool_num("sim-digest", a, v, 0, 86400, 0, &duration) != 0) {
                return 2;
            }
        } else if (strcmp(a, "--jobs") == 0) {
            jobs_path = v;
        } else if (strcmp(a, "--threads") == 0) {
            if (tool_num("sim-digest", a, v, 1, SIMPOOL_MAX_THREADS, 1, &threads) != 0) {
                return 2;
            }
        } else {
            fprintf(stderr, "sim-digest: unknown option '%s'\n%s", a, usage);
            return 2;
        }
    }
    char err[512];
    scenario_out_t so;
    if (scenario != NULL && scenario_load(scenario, &p, &so, err, sizeof err) != 0) {
        fprintf(stderr, "sim-digest: %s\n", err);
        return 2;
    }
    if (seed >= 0) {
        p.seed = (uint64_t)seed;
    }
    if (duration >= 0) {
        p.duration_s = duration;
    }
    p.threads = threads > 0 ? (int)threads : 1;
    static uint8_t table[1 << 17];
    if (sim_load_table("data/tables/default.cmvt", table, sizeof table, &p.color_table_len, err, sizeof err) != 0) {
        fprintf(stderr, "sim-digest: %s\n", err);
        return 2;
    }
    p.color_table = table;
    static sim_t s;
    if (sim_init(&s, &p, err, sizeof err) != 0) {
        fprintf(stderr, "sim-digest: %s\n", err);
        return 2;
    }
    FILE *jobs = NULL;
    if (jobs_path != NULL && (jobs = fopen(jobs_path, "wb")) == NULL) {
        fprintf(stderr, "sim-digest: cannot write %s\n", jobs_path);
        sim_free(&s);
        return 1;
    }
    bool jobs_failed = jobs != NULL && fwrite(&p.cam, sizeof p.cam, 1, jobs) != 1;
    const int64_t end_us = (int64_t)(p.duration_s * 1e6 + 0.5);
    while (s.t_us < end_us) {
        const uint32_t frames = s.cam_frames;
        const int64_t sensor_due = s.next_sensor_us, t = s.t_us;
        sim_step(&s);
        if (t >= sensor_due) {
            printf("acc %lld", (long long)t);
            for (int i = 0; i < p.robot_count; i++) {
                const int32_t *a = s.robots[i].accel_mm_s2;
                printf(" %d %d %d", a[0], a[1], a[2]);
            }
            printf("\n");
        }
        if (s.cam_frames != frames && jobs != NULL && !jobs_failed) {
            jobs_failed = fwrite(&s.scene, sizeof s.scene, 1, jobs) != 1 ||
                          fwrite(&s.cam_njobs, sizeof s.cam_njobs, 1, jobs) != 1 ||
                          fwrite(s.cam_jobs, sizeof s.cam_jobs[0], (size_t)s.cam_njobs, jobs) != (size_t)s.cam_njobs;
        }
        if (s.cam_frames != frames && s.images != NULL) {
            for (int i = 0; i < p.robot_count; i++) {
                printf("cam %lld %d %016llx\n", (long long)t, i, (unsigned long long)sim_image_hash(&s.images[i]));
            }
        }
    }
    int kicks = 0;
    for (int i = 0; i < p.robot_count; i++) {
        kicks += (int)s.robots[i].stats.kicks_made;
    }
    printf("end %lld score %d %d kicks %d\n", (long long)s.t_us, s.score[0], s.score[1], kicks);
    sim_free(&s);
    if (jobs != NULL && (fclose(jobs) != 0 || jobs_failed)) {
        fprintf(stderr, "sim-digest: cannot write %s\n", jobs_path);
        return 1;
    }
    return fflush(stdout) == 0 ? 0 : 1;
}
