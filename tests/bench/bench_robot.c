/*
 * bench_robot.c - the whole firmware per camera frame: what has to fit the ERS-7's CPU.
 *
 * One iteration is one 33 ms frame as the platform drives it: four 8 ms sensor ticks
 * (robot_on_sensors: walk engine, state detection) and one camera frame (robot_on_camera:
 * vision, radial vision, local model update and queries, localisation, world model, behaviour,
 * radio message). A field player (number 3, red: alone, with no teammate heard, it attacks),
 * the default colour table. Set-up plays 120 frames (4 s) first, so the local model holds its
 * steady 3 s of points.
 *
 *   robot_frame        the goal view (bench_scene.h: the yellow goal and a beacon) every frame,
 *                      each time from another of four buffers, so the frame comes from memory
 *                      as a fresh camera frame does: a robot watching the field, localisation
 *                      settled on what it sees
 *   robot_frame_views  the four rendered views (goal, ball, robot, wall) in turn: localisation
 *                      keeps meeting views from four different poses and resets particles,
 *                      its worst case
 *   robot_frame_lab_distance  the four views in turn with the robot in the kick lab's distance
 *                      mode (behavior/klab.h) instead of a role: the lab's procedure in the
 *                      whole firmware's frame (compare robot_frame_views)
 *
 * Not included: teammates' radio packets (robot_on_radio, about one per frame).
 */
#include "bench/bench.h"

#include "bench/bench_scene.h"
#include "robot.h"

#include <string.h>

#define BR_N (HAL_CAM_WIDTH * HAL_CAM_HEIGHT)

static robot_t robot;
static hal_camera_frame_t frames[BENCH_SCENE_VIEWS];
static uint8_t planes[BENCH_SCENE_VIEWS][3][BR_N] __attribute__((aligned(32)));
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
        hal_sensor_frame_t s = {0};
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

static void *setup(bool four_views, klab_mode_t lab)
{
    size_t len = 0;
    const uint8_t *table = bench_scene_table(&len);
    robot_params_t p = {0};
    p.team = ROBOT_TEAM_RED;
    p.number = 3; /* alone number 2 defends (team.c) and its views reset little: not the worst case */
    p.color_table = table;
    p.color_table_len = len;
    p.seed = 1u;
    p.lab_mode = lab;
    p.lab_kick = lab != KLAB_OFF ? HAL_KICK_FORWARD : HAL_KICK_NONE;
    if (robot_init(&robot, NULL, &p) != ROBOT_OK) {
        __builtin_trap(); /* the default table is refused: nothing worth measuring */
    }
    for (int v = 0; v < BENCH_SCENE_VIEWS; v++) {
        const hal_camera_frame_t *src = bench_scene_frame(four_views ? v : BENCH_SCENE_GOAL);
        frames[v] = *src;
        memcpy(planes[v][0], src->y, BR_N);
        memcpy(planes[v][1], src->u, BR_N);
        memcpy(planes[v][2], src->v, BR_N);
        frames[v].y = planes[v][0];
        frames[v].u = planes[v][1];
        frames[v].v = planes[v][2];
    }
    t_us = 1000000;
    for (int i = 0; i < 120; i++) {
        one_frame();
    }
    return &robot;
}

static void *setup_goal(void) { return setup(false, KLAB_OFF); }
static void *setup_views(void) { return setup(true, KLAB_OFF); }
static void *setup_lab(void) { return setup(true, KLAB_DISTANCE); }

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
    {"robot_frame", "frame", run_frame, .iters = 64, .setup = setup_goal, .rate_hz = 30},
    {"robot_frame_views", "frame", run_frame, .iters = 64, .setup = setup_views, .rate_hz = 30},
    {"robot_frame_lab_distance", "frame", run_frame, .iters = 64, .setup = setup_lab, .rate_hz = 30},
};
const size_t bench_case_count = sizeof bench_cases / sizeof bench_cases[0];
