/* test_cam_fault.c - camera faults (sim.h: sim_cam_fault_t): a dropped frame never reaches the
 * firmware, a frozen one repeats the previous picture; the rates hold, the draws are seeded,
 * and a robot without faults is untouched by another robot's. */
#include <math.h>
#include <string.h>

#include "simtest.h"

#define FRAMES 300u

static sim_t s;

static uint64_t y_hash(const render_image_t *im)
{
    uint64_t h = 1469598103934665603ull;
    for (size_t n = 0; n < RENDER_PIXELS; n++) {
        h = (h ^ im->y[n]) * 1099511628211ull;
    }
    return h;
}

/* Runs FRAMES camera frames with robot 0's faults; robot 1 has none. Records robot i's
 * camera-frame counts (the firmware's own) and how often robot 0's picture changed. */
static int run(uint64_t seed, sim_cam_fault_t f0, uint32_t fw_frames[2], uint32_t *pic_changes)
{
    sim_params_t p;
    simtest_params(&p, 2);
    p.render = true;
    p.seed = seed;
    p.cam_fault[0] = f0;
    char err[256];
    memset(&s, 0, sizeof s);
    if (sim_init(&s, &p, err, sizeof err) != 0) {
        printf("# setup failed: %s\n", err);
        return -1;
    }
    *pic_changes = 0;
    uint64_t last = 0;
    while (s.cam_frames < FRAMES) {
        const uint32_t before = s.cam_frames;
        sim_step(&s);
        if (s.cam_frames != before) {
            const uint64_t h = y_hash(&s.images[0]);
            *pic_changes += s.cam_frames > 1 && h != last;
            last = h;
        }
    }
    fw_frames[0] = s.robots[0].fw.counters.camera_frames;
    fw_frames[1] = s.robots[1].fw.counters.camera_frames;
    sim_free(&s);
    return 0;
}

int main(void)
{
    uint32_t n[2], m[2], pics;
    /* No faults: both firmwares see every frame, and the noise makes every picture new. */
    run(1, (sim_cam_fault_t){0, 0}, n, &pics);
    SIM_CHECK("cam_fault_off_every_frame", n[0] == FRAMES && n[1] == FRAMES && pics == FRAMES - 1,
              "frames %u %u of %u, picture changed %u times", n[0], n[1], FRAMES, pics);

    /* Every frame dropped: robot 0's firmware gets none, robot 1's all. */
    run(1, (sim_cam_fault_t){1, 0}, n, &pics);
    SIM_CHECK("cam_fault_drop_all", n[0] == 0 && n[1] == FRAMES, "frames %u %u", n[0], n[1]);

    /* A quarter dropped: binomial(300, 0.75) delivered, mean 225, sigma 7.5; 4 sigma. */
    run(1, (sim_cam_fault_t){0.25, 0}, n, &pics);
    SIM_CHECK("cam_fault_drop_rate", fabs((double)n[0] - 225.0) <= 30.0 && n[1] == FRAMES,
              "delivered %u of %u (expected 225 +- 30)", n[0], FRAMES);

    /* Frozen always: every frame arrives, but the picture never changes after the first. */
    run(1, (sim_cam_fault_t){0, 1}, n, &pics);
    SIM_CHECK("cam_fault_freeze_all", n[0] == FRAMES && pics == 0, "frames %u, picture changed %u times", n[0], pics);

    /* Half frozen: the picture changes on about half the frames (mean 149.5, sigma 8.7). */
    run(1, (sim_cam_fault_t){0, 0.5}, n, &pics);
    SIM_CHECK("cam_fault_freeze_rate", fabs((double)pics - 149.5) <= 35.0, "picture changed %u times", pics);

    /* Seeded: the same seed drops the same frames, another seed others. */
    uint32_t a[2], b[2];
    run(7, (sim_cam_fault_t){0.5, 0}, a, &pics);
    run(7, (sim_cam_fault_t){0.5, 0}, m, &pics);
    run(8, (sim_cam_fault_t){0.5, 0}, b, &pics);
    SIM_CHECK("cam_fault_seeded", a[0] == m[0] && a[0] != b[0], "seed 7: %u and %u, seed 8: %u", a[0], m[0], b[0]);

    /* Out-of-range rates are refused. */
    sim_params_t p;
    simtest_params(&p, 1);
    p.cam_fault[0] = (sim_cam_fault_t){0.6, 0.6};
    char err[256];
    memset(&s, 0, sizeof s);
    const int rc = sim_init(&s, &p, err, sizeof err);
    SIM_CHECK("cam_fault_range_refused", rc != 0, "drop 0.6 + freeze 0.6 accepted");
    return simtest_failed != 0;
}
