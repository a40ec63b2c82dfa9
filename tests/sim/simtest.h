/*
 * simtest.h - the scenario tests' few lines of harness: each check prints "ok NAME" or
 * "FAIL NAME: why"; run.sh counts the lines and prints "sim-tests: N passed, N failed".
 */
#ifndef SIMTEST_H
#define SIMTEST_H

#include <stdio.h>
#include <stdlib.h>

#include "sim.h"

static int simtest_failed;

#define SIM_CHECK(name, cond, ...)     \
    do {                               \
        if (cond) {                    \
            printf("ok %s\n", name);   \
        } else {                       \
            printf("FAIL %s: ", name); \
            printf(__VA_ARGS__);       \
            printf("\n");              \
            simtest_failed++;          \
        }                              \
        fflush(stdout);                \
    } while (0)

/* The whole file at path in a new buffer (*out, one byte longer, for the caller to free): its
 * length, or -1 when it cannot be read whole. */
static inline long simtest_slurp(const char *path, unsigned char **out)
{
    FILE *fp = fopen(path, "rb");
    if (fp == NULL) {
        return -1;
    }
    fseek(fp, 0, SEEK_END);
    const long n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    *out = n >= 0 ? malloc((size_t)n + 1) : NULL;
    const size_t got = *out != NULL ? fread(*out, 1, (size_t)n, fp) : 0;
    fclose(fp);
    return *out != NULL && (long)got == n ? n : -1;
}

/* The default game (4 against 4, cameras on, the real firmware) with this seed and colour table. */
static inline void simtest_game_params(sim_params_t *p, uint64_t seed, const uint8_t *table, size_t table_len)
{
    sim_default_params(p);
    p->seed = seed;
    p->color_table = table;
    p->color_table_len = table_len;
}

/* A physics-only world: one or two robots, no cameras, no firmware driving (tests script). */
static inline void simtest_params(sim_params_t *p, int robots)
{
    sim_default_params(p);
    p->render = false;
    p->robot_count = robots;
    p->start[0] = (sim_start_t){ROBOT_TEAM_RED, 2, -1000, 0, 0};
    p->start[1] = (sim_start_t){ROBOT_TEAM_BLUE, 2, 1000, 0, 180};
}

/* The vision scenario tests' camera: the renderer for field_2004 with the game's camera
 * parameters, the firmware's vision with the committed colour table, the last frame and what
 * vision made of it. */
typedef struct {
    render_t render;
    render_image_t img;
    vision_t vis;
    vision_out_t out;
} simtest_vision_t;

/* Sets up `sv` with data/tables/default.cmvt; false if the table is missing or refused. */
static inline bool simtest_vision_init(simtest_vision_t *sv)
{
    sim_params_t p;
    sim_default_params(&p);
    static uint8_t table[1 << 18];
    const size_t n = sim_read_file("data/tables/default.cmvt", table, sizeof table);
    render_init(&sv->render, &field_2004, &p.cam);
    vision_init(&sv->vis, NULL);
    return n > 0 && vision_load_table(&sv->vis, table, n) == SEG_OK;
}

/* Renders `sc` from the body pose `b` (head at rest: no motion blur; noise from `seed`) into
 * sv->img and runs vision_process on the frame into sv->out. */
static inline void simtest_shoot(simtest_vision_t *sv, const simcam_body_t *b, const render_scene_t *sc, uint64_t seed)
{
    simcam_pose_t cam;
    simcam_chain(b, RENDER_W, RENDER_H, &cam);
    const double rate[2] = {0, 0};
    render_frame(&sv->render, sc, -1, &cam, rate, seed, &sv->img);
    hal_camera_frame_t f;
    render_hal_frame(&sv->img, b, &f);
    vision_process(&sv->vis, &f, &sv->out);
}

#endif /* SIMTEST_H */
