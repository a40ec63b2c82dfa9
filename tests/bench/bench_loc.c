/* bench_loc.c - one full localisation update per camera frame (motion, sensor update with three
 * landmarks, resampling) at the particle counts a robot would use. */
#include "bench/bench.h"
#include "loc/loc.h"

static loc_t bench_loc;
static size_t bench_n_pts; /* field points a frame gives the filter: set by the setup */

static void *loc_setup(uint16_t particles)
{
    loc_params_t prm;
    loc_default_params(&prm);
    prm.particle_count = particles;
    prm.landmark_count = 4;
    prm.landmarks[0] = (loc_landmark_t){-1350, 1550};
    prm.landmarks[1] = (loc_landmark_t){1350, 1550};
    prm.landmarks[2] = (loc_landmark_t){-1350, -1550};
    prm.landmarks[3] = (loc_landmark_t){1350, -1550};
    (void)loc_init(&bench_loc, &prm);
    fix_pose_t p = {300, -200, 4000};
    loc_set_pose(&bench_loc, &p, 100, 500);
    return &bench_loc;
}

static void *setup_100(void) { return loc_setup(100); }
static void *setup_200(void) { return loc_setup(200); }
static void *setup_400(void) { return loc_setup(400); }

/* The same with the 2004 field's lines and walls (maps built once, outside the count). */
static void *setup_points_200(void)
{
    loc_params_t prm;
    loc_default_params(&prm);
    loc_landmarks_from_field(&prm, &field_2004);
    prm.particle_count = 200;
    (void)loc_init(&bench_loc, &prm);
    fix_pose_t p = {300, -200, 4000};
    loc_set_pose(&bench_loc, &p, 100, 500);
    bench_n_pts = LOC_MAX_POINTS;
    return &bench_loc;
}

/* Observations of three landmarks as seen from (300, -200) facing 22 deg (computed in double
 * precision), with beacon-like sigmas (bearing 3 deg, distance 15 percent): the particles explain
 * them, so this is the steady state without resets. */
static const loc_obs_t bench_obs[3] = {
    {1, true, 6747, 2041, 546, 306},
    {0, true, 20269, 2405, 546, 361},
    {3, true, -13489, 1710, 546, 257},
};

/* A full frame of points (LOC_MAX_POINTS, the most loc_update passes), lines and walls at
 * 0.5-3 m: the steady state's cost per particle and point. */
static const loc_point_t bench_pts[LOC_MAX_POINTS] = {
    {700, -300, LOC_PT_LINE, 75},   {800, -150, LOC_PT_LINE, 80},   {900, 0, LOC_PT_LINE, 85},
    {1000, 150, LOC_PT_LINE, 90},   {1100, 300, LOC_PT_LINE, 95},   {1300, 450, LOC_PT_LINE, 105},
    {1500, 600, LOC_PT_LINE, 115},  {1700, 750, LOC_PT_LINE, 125},  {2200, -900, LOC_PT_WALL, 150},
    {2300, -600, LOC_PT_WALL, 155}, {2400, -300, LOC_PT_WALL, 160}, {2500, 0, LOC_PT_WALL, 165},
    {2600, 300, LOC_PT_WALL, 170},  {2700, 600, LOC_PT_WALL, 175},  {2800, 900, LOC_PT_WALL, 180},
    {2900, 1200, LOC_PT_WALL, 185},
};

static void run_frame(uint32_t iters, void *ctx)
{
    loc_t *loc = ctx;
    fix_odo_t od = {12, 0, 30};
    loc_sense_report_t rep;
    loc_estimate_t est;
    for (uint32_t i = 0; i < iters; i++) {
        loc_predict(loc, &od);
        (void)loc_sense_points(loc, bench_obs, 3, bench_pts, bench_n_pts, &rep);
        loc_estimate(loc, &est);
        bench_sink_i32(est.pose.x_mm);
    }
}


static void run_points_only(uint32_t iters, void *ctx)
{
    loc_t *loc = ctx;
    loc_sense_report_t rep;
    for (uint32_t i = 0; i < iters; i++) {
        (void)loc_sense_points(loc, NULL, 0, bench_pts, LOC_MAX_POINTS, &rep);
        bench_sink_i32(rep.points_used);
    }
}

static void run_predict(uint32_t iters, void *ctx)
{
    loc_t *loc = ctx;
    fix_odo_t od = {12, 0, 30};
    for (uint32_t i = 0; i < iters; i++) {
        loc_predict(loc, &od);
        bench_sink_i32(loc->p.x_mm[0]);
    }
}

static void run_sense(uint32_t iters, void *ctx)
{
    loc_t *loc = ctx;
    loc_sense_report_t rep;
    for (uint32_t i = 0; i < iters; i++) {
        (void)loc_sense(loc, bench_obs, 3, &rep);
        bench_sink_i32(rep.mean_likelihood_q16);
    }
}

static void run_estimate(uint32_t iters, void *ctx)
{
    loc_t *loc = ctx;
    loc_estimate_t est;
    for (uint32_t i = 0; i < iters; i++) {
        loc_estimate(loc, &est);
        bench_sink_i32(est.pose.x_mm);
    }
}

/* The worst case: observations no particle explains (a kidnapped robot), so half the particles
 * are drawn again from the observations every frame. */
static const loc_obs_t bench_obs_far[3] = {
    {2, true, 6747, 2041, 546, 306},
    {3, true, 20269, 2405, 546, 361},
    {1, true, -13489, 1710, 546, 257},
};

static void run_kidnap(uint32_t iters, void *ctx)
{
    loc_t *loc = ctx;
    loc_sense_report_t rep;
    fix_pose_t p = {300, -200, 4000};
    for (uint32_t i = 0; i < iters; i++) {
        loc_set_pose(loc, &p, 100, 500);
        (void)loc_sense(loc, bench_obs_far, 3, &rep);
        bench_sink_i32(rep.reset_count);
    }
}

const bench_case_t bench_cases[] = {
    {"loc_predict_200", "frame", run_predict, .iters = 20, .setup = setup_200, .per = 200, .per_unit = "particle",
     .rate_hz = 30},
    {"loc_sense3_200", "frame", run_sense, .iters = 20, .setup = setup_200, .per = 200, .per_unit = "particle",
     .rate_hz = 30},
    {"loc_estimate_200", "frame", run_estimate, .iters = 20, .setup = setup_200, .per = 200, .per_unit = "particle",
     .rate_hz = 30},
    {"loc_frame_100", "frame", run_frame, .iters = 20, .setup = setup_100, .per = 100, .per_unit = "particle",
     .rate_hz = 30},
    {"loc_frame_200", "frame", run_frame, .iters = 20, .setup = setup_200, .per = 200, .per_unit = "particle",
     .rate_hz = 30},
    {"loc_frame_400", "frame", run_frame, .iters = 10, .setup = setup_400, .per = 400, .per_unit = "particle",
     .rate_hz = 30},
    {"loc_frame_points16_200", "frame", run_frame, .iters = 20, .setup = setup_points_200, .per = 200,
     .per_unit = "particle", .rate_hz = 30},
    {"loc_sense_points16_200", "frame", run_points_only, .iters = 20, .setup = setup_points_200, .per = 3200,
     .per_unit = "particle-point", .rate_hz = 30},
    {"loc_kidnap_200", "frame", run_kidnap, .iters = 20, .setup = setup_200, .per = 200, .per_unit = "particle",
     .rate_hz = 30},
};
const size_t bench_case_count = sizeof bench_cases / sizeof bench_cases[0];
