/*
 * bench_robot.c - the whole firmware per camera frame: what has to fit the ERS-7's CPU.
 *
 *   robot_frame   one 33 ms frame of the robot as the platform drives it: four 8 ms sensor
 *                 ticks (robot_on_sensors: walk engine, state detection) and one camera frame
 *                 (robot_on_camera: vision, radial vision, local model update and queries,
 *                 localisation, world model, behaviour, radio message)
 *
 * Frames: the four rendered game views of bench_scene.h in turn (goal, ball, robot, wall), the
 * default colour table, a field player (number 2, red). Set-up plays 120 frames (4 s) first so
 * the local model holds its steady 3 s of points and localisation has converged on what it
 * sees. The views jump between four poses, so localisation keeps correcting: if anything it
 * works harder than on a real robot. Not included: teammates' radio packets (robot_on_radio,
 * about one per frame; the world model's merge of them runs in robot_on_camera either way).
 */
#include "bench/bench.h"

#include "bench/bench_scene.h"
#include "robot.h"

static robot_t robot;
static hal_camera_frame_t frames[BENCH_SCENE_VIEWS];
static int64_t t_us;
static uint32_t frame_no;

/* The platform's clock, for the firmware's radio path (robot_init is given no hal_t here). */
int64_t hal_clock_us(const hal_t *hal)
{
    (void)hal;
    return t_us;
}

static void one_frame(void)
{
    hal_commands_t out;
    for (int k = 0; k < 4; k++) {
        hal_sensor_frame_t s = { 0 };
        t_us += 8000;
        s.t_us = t_us;
        s.accel_mm_s2[2] = 9807; /* at rest: state detection still runs its window */
        s.head = robot.bhv_out.head;
        robot_on_sensors(&robot, &s, &out);
    }
    t_us += 1333; /* 4 x 8 ms + 1.33 ms = 33.3 ms: the camera's 30 Hz */
    hal_camera_frame_t f = frames[frame_no % BENCH_SCENE_VIEWS];
    f.t_us = t_us;
    f.frame_index = frame_no++;
    robot_on_camera(&robot, &f, &out);
}

static void *setup(void)
{
    size_t len = 0;
    const uint8_t *table = bench_scene_table(&len);
    robot_params_t p = { 0 };
    p.team = ROBOT_TEAM_RED;
    p.number = 2;
    p.color_table = table;
    p.color_table_len = len;
    p.seed = 1u;
    if (robot_init(&robot, NULL, &p) != ROBOT_OK) {
        __builtin_trap(); /* the default table is refused: nothing worth measuring */
    }
    for (int v = 0; v < BENCH_SCENE_VIEWS; v++) {
        frames[v] = *bench_scene_frame(v);
    }
    t_us = 1000000;
    for (int i = 0; i < 120; i++) {
        one_frame();
    }
    return &robot;
}

static void run_frame(uint32_t iters, void *ctx)
{
    (void)ctx;
    for (uint32_t i = 0; i < iters; i++) {
        bench_clobber(&robot);
        one_frame();
        bench_sink_u32(robot.counters.camera_frames);
    }
}

const bench_case_t bench_cases[] = {
    { "robot_frame", "frame", run_frame, .iters = 64, .setup = setup, .rate_hz = 30 },
};
const size_t bench_case_count = sizeof bench_cases / sizeof bench_cases[0];
