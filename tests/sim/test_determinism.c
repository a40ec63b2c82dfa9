/* test_determinism.c - the same scenario and seed give the same LCM log and the same camera
 * images, byte for byte; another seed changes the noise and the kick draws. */
#include <stdlib.h>
#include <string.h>

#include "simtest.h"
#include "telem.h"

/* FNV-1a over every byte of every camera image rendered during the run. */
static uint64_t run(uint64_t seed, const char *log_path)
{
    static sim_t s;
    sim_params_t p;
    sim_default_params(&p);
    p.seed = seed;
    char err[256];
    memset(&s, 0, sizeof s);
    s.telem = telem_open("memq://", log_path, err, sizeof err);
    if (s.telem == NULL || sim_init(&s, &p, err, sizeof err) != 0) {
        printf("# setup failed: %s\n", err);
        return 0;
    }
    /* Red 4 walks to the ball and kicks (scripted); red 2 walks into blue 3's path. */
    const hal_walk_cmd_t w4 = {300, 0, 0}, w2 = {400, 0, 4000};
    sim_script(&s, 3, &w4, HAL_KICK_NONE);
    sim_script(&s, 1, &w2, HAL_KICK_NONE);
    uint64_t h = 1469598103934665603ull;
    for (int k = 0; k < 2500; k++) {
        if (k == 1000) {
            const hal_walk_cmd_t stop = {0, 0, 0};
            sim_script(&s, 3, &stop, HAL_KICK_FORWARD);
        }
        const uint32_t frames = s.cam_frames;
        sim_step(&s);
        if (s.cam_frames != frames) {
            for (int i = 0; i < p.robot_count; i++) {
                const uint8_t *b = s.images[i].y;
                for (size_t n = 0; n < 3 * (size_t)RENDER_PIXELS; n++) {
                    h = (h ^ b[n]) * 1099511628211ull; /* y, u, v are contiguous */
                }
            }
        }
    }
    sim_free(&s);
    if (telem_close(s.telem, err, sizeof err) != 0) {
        printf("# %s\n", err);
        return 0;
    }
    return h;
}

int main(void)
{
    /* Run from the repository root (make test-sim); logs go under build/. */
    const char *a = "build/simtests-det-a.lcmlog", *b = "build/simtests-det-b.lcmlog",
               *c = "build/simtests-det-c.lcmlog";
    const uint64_t ha = run(7, a), hb = run(7, b), hc = run(8, c);
    unsigned char *da = NULL, *db = NULL, *dc = NULL;
    const long na = simtest_slurp(a, &da), nb = simtest_slurp(b, &db), nc = simtest_slurp(c, &dc);
    SIM_CHECK("same_seed_same_log", na > 1000 && na == nb && memcmp(da, db, (size_t)na) == 0,
              "logs of %ld and %ld bytes differ", na, nb);
    SIM_CHECK("same_seed_same_images", ha == hb && ha != 0, "image hashes %016llx %016llx", (unsigned long long)ha,
              (unsigned long long)hb);
    SIM_CHECK("other_seed_other_run", hc != ha && (nc != na || memcmp(da, dc, (size_t)na) != 0),
              "seed 8 gave the same images or log as seed 7");
    free(da);
    free(db);
    free(dc);
    remove(a);
    remove(b);
    remove(c);
    return simtest_failed ? 1 : 0;
}
