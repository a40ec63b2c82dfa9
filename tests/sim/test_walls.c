/* test_walls.c - robots cannot pass through walls or each other, the ball stays inside, and
 * odometry (the robot's own commands, integrated) drifts from the truth under collisions but
 * only by the acceleration lag in free space (v^2 / 2a, computed by hand). */
#include <math.h>
#include <string.h>

#include "simtest.h"

#define PI 3.14159265358979323846

/* Largest distance by which any corner of robot i's footprint lies outside the carpet. */
static double outside_mm(const sim_t *s, int i)
{
    phys_pose_t pp;
    sim_robot_pose(s, i, &pp);
    const double c = cos(pp.heading_rad), sn = sin(pp.heading_rad);
    const double hl = s->p.body.half_length_mm, hw = s->p.body.half_width_mm;
    double worst = -1e9;
    for (int k = 0; k < 4; k++) {
        const double lx = (k & 1) ? hl : -hl, ly = (k & 2) ? hw : -hw;
        const double x = pp.x_mm + c * lx - sn * ly, y = pp.y_mm + sn * lx + c * ly;
        const double ox = fabs(x) - 2100, oy = fabs(y) - 1350;
        /* Inside a goal box is allowed (the robot may walk into the goal). */
        const double o = (fabs(y) < 300 && fabs(x) <= 2400) ? fmax(fabs(x) - 2400, fabs(y) - 300) : fmax(ox, oy);
        worst = fmax(worst, o);
    }
    return worst;
}

/* Signed distance of (x, y) from the wall outline (positive inside): the carpet and both
 * goal boxes as hand-written rectangles, crossing test + distance to every edge. */
static double inside_depth(double x, double y)
{
    static const double v[12][2] = {{-2100, 1350}, {2100, 1350},  {2100, 300},   {2400, 300},
                                    {2400, -300},  {2100, -300},  {2100, -1350}, {-2100, -1350},
                                    {-2100, -300}, {-2400, -300}, {-2400, 300},  {-2100, 300}};
    int inside = 0;
    double dmin = 1e9;
    for (int i = 0; i < 12; i++) {
        const double *a = v[i], *b = v[(i + 1) % 12];
        if ((a[1] > y) != (b[1] > y) && x < a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1])) {
            inside = !inside;
        }
        const double ex = b[0] - a[0], ey = b[1] - a[1];
        double t = ((x - a[0]) * ex + (y - a[1]) * ey) / (ex * ex + ey * ey);
        t = t < 0 ? 0 : (t > 1 ? 1 : t);
        dmin = fmin(dmin, hypot(x - a[0] - t * ex, y - a[1] - t * ey));
    }
    return inside ? dmin : -dmin;
}

int main(void)
{
    static sim_t s;
    sim_params_t p;
    char err[256];

    /* 1. Full speed into the wall at many angles, 4 s each: never more than 5 mm through. */
    double worst = -1e9;
    for (int a = 0; a < 16; a++) {
        simtest_params(&p, 1);
        sim_init(&s, &p, err, sizeof err);
        const double h = a * PI / 8;
        sim_place_robot(&s, 0, 300 * cos(h), 300 * sin(h), h);
        const hal_walk_cmd_t w = {400, 0, 0};
        sim_script(&s, 0, &w, HAL_KICK_NONE);
        for (int k = 0; k < 4000; k++) {
            sim_step(&s);
            worst = fmax(worst, outside_mm(&s, 0));
        }
        sim_free(&s);
    }
    SIM_CHECK("robot_cannot_pass_wall", worst < 5.0, "a footprint corner got %.1f mm through a wall", worst);

    /* 2. Two robots walking head-on into each other for 4 s: the head circles (radius 45 at
     *    140 mm ahead of the centre) touch at a centre distance of 2 * (140 + 45) = 370 mm. */
    simtest_params(&p, 2);
    p.start[0] = (sim_start_t){ROBOT_TEAM_RED, 2, -600, 0, 0};
    p.start[1] = (sim_start_t){ROBOT_TEAM_BLUE, 2, 600, 0, 180};
    sim_init(&s, &p, err, sizeof err);
    sim_place_ball(&s, 0, 1000, 0, 0); /* out of the way */
    const hal_walk_cmd_t fwd = {400, 0, 0};
    sim_script(&s, 0, &fwd, HAL_KICK_NONE);
    sim_script(&s, 1, &fwd, HAL_KICK_NONE);
    double closest = 1e9;
    for (int k = 0; k < 4000; k++) {
        sim_step(&s);
        phys_pose_t a0, a1;
        sim_robot_pose(&s, 0, &a0);
        sim_robot_pose(&s, 1, &a1);
        closest = fmin(closest, hypot(a0.x_mm - a1.x_mm, a0.y_mm - a1.y_mm));
    }
    SIM_CHECK("robots_cannot_pass_each_other", closest > 370 - 8 && closest < 380,
              "centres came to %.1f mm (contact at 370)", closest);
    SIM_CHECK("robot_collisions_counted",
              s.robots[0].stats.robot_collisions >= 1 && s.robots[1].stats.robot_collisions >= 1, "contacts %u / %u",
              s.robots[0].stats.robot_collisions, s.robots[1].stats.robot_collisions);
    /* Odometry: each believes it walked 400 mm/s x 4 s = 1600 mm; truth: at most ~415 mm. */
    phys_pose_t t0;
    sim_robot_pose(&s, 0, &t0);
    const double drift_push = hypot(s.robots[0].odo[0] - t0.x_mm, s.robots[0].odo[1] - t0.y_mm);
    SIM_CHECK("odometry_drifts_under_collision", drift_push > 1000, "odometry off by only %.0f mm after a 3 s push",
              drift_push);
    sim_free(&s);

    /* 3. Free field, 1 s at 400 mm/s from rest: the body lags its commands by the ramp
     *    v^2 / (2 a) = 400^2 / (2 * 2000) = 40 mm (by hand); nothing else. */
    simtest_params(&p, 1);
    sim_init(&s, &p, err, sizeof err);
    sim_place_robot(&s, 0, -1000, 0, 0);
    sim_script(&s, 0, &fwd, HAL_KICK_NONE);
    for (int k = 0; k < 1000; k++) {
        sim_step(&s);
    }
    sim_robot_pose(&s, 0, &t0);
    const double drift_free = s.robots[0].odo[0] - t0.x_mm;
    SIM_CHECK("odometry_free_field_lag_only", fabs(drift_free - 40.0) < 3.0 && fabs(t0.y_mm) < 1.0,
              "drift %.2f mm (expected 40 +- 3), lateral %.2f mm", drift_free, t0.y_mm);
    sim_free(&s);

    /* 4. The ball shot at 6 m/s in 36 directions from the centre never leaves the field. */
    double ball_out = -1e9;
    for (int a = 0; a < 36; a++) {
        simtest_params(&p, 0);
        sim_init(&s, &p, err, sizeof err);
        const double h = a * PI / 18 + 0.01;
        sim_place_ball(&s, 0, 0, 6000 * cos(h), 6000 * sin(h));
        for (int k = 0; k < 6000; k++) {
            sim_step(&s);
            phys_pose_t b;
            sim_ball(&s, &b);
            if (s.score[0] + s.score[1] > 0) {
                break; /* a goal: the ball went through the mouth, legitimately */
            }
            ball_out = fmax(ball_out, 42.0 - inside_depth(b.x_mm, b.y_mm));
        }
        sim_free(&s);
    }
    SIM_CHECK("ball_stays_inside_walls", ball_out < 3.0, "the ball's edge got %.1f mm through a wall", ball_out);
    return simtest_failed ? 1 : 0;
}
