/*
 * render_replay.c - build/host/bin/render-replay FILE: renders again the camera frames that
 * sim-digest --jobs FILE recorded from a game (the game's own views, without the game), and
 * prints one hash per picture over its seven planes: the renderer alone, for comparing a
 * change's pictures with the previous build's and for counting its instructions
 * (make render-bench). The field is the default (sim_default_params), the camera parameters the
 * recorded game's.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim.h"
#include "check/sim_hash.h"

int main(int argc, char **argv)
{
    if (argc != 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        fputs("usage: render-replay FILE (from sim-digest --jobs FILE)\n", argc == 2 ? stdout : stderr);
        return argc == 2 ? 0 : 2;
    }
    FILE *fp = fopen(argv[1], "rb");
    if (fp == NULL) {
        fprintf(stderr, "render-replay: cannot read %s\n", argv[1]);
        return 2;
    }
    sim_params_t p;
    sim_default_params(&p);
    /* Allocated as sim_init does, one image per robot: the renderer's instruction count
     * depends a little on where its planes lie (gcc's runtime alias checks). */
    render_t *r = malloc(sizeof *r);
    render_image_t *images = calloc(SIM_MAX_ROBOTS, sizeof *images);
    if (fread(&p.cam, sizeof p.cam, 1, fp) != 1) {
        fprintf(stderr, "render-replay: %s is empty\n", argv[1]);
        fclose(fp);
        free(r);
        free(images);
        return 2;
    }
    if (r == NULL || images == NULL || render_init(r, p.field, &p.cam) != 0) {
        fprintf(stderr, "render-replay: render_init refused the camera parameters\n");
        fclose(fp);
        free(r);
        free(images);
        return 2;
    }
    render_scene_t scene;
    long frames = 0;
    while (fread(&scene, sizeof scene, 1, fp) == 1) {
        int n = 0;
        sim_cam_job_t jobs[SIM_MAX_ROBOTS];
        if (fread(&n, sizeof n, 1, fp) != 1 || n < 0 || n > SIM_MAX_ROBOTS ||
            fread(jobs, sizeof jobs[0], (size_t)n, fp) != (size_t)n) {
            fprintf(stderr, "render-replay: %s is truncated\n", argv[1]);
            fclose(fp);
            free(r);
            free(images);
            return 2;
        }
        for (int k = 0; k < n; k++) {
            const sim_cam_job_t *j = &jobs[k];
            render_image_t *const im = &images[j->robot];
            render_frame(r, &scene, j->robot, &j->cam, j->rate, j->noise_seed, im);
            const uint64_t h = sim_image_hash(im);
            printf("%ld %d %016llx\n", frames, j->robot, (unsigned long long)h);
        }
        frames++;
    }
    fclose(fp);
    free(images);
    free(r);
    return 0;
}
