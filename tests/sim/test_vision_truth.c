/* test_vision_truth.c - the firmware's object percepts (vision_process) on rendered frames against
 * the scene's geometry: the ball at known distances straight ahead, a beacon from a known pose.
 * Truth is the scene itself (ball centre, beacon axis: field_2004), measured on the ground from
 * the egocentric origin under the body centre. Thresholds (tools/visioncheck measures the full
 * tables, build/check/vision.md; there the ball is within 3.5 % p90 up to 2 m):
 *   ball: detected, distance error under 10 % and under 1 m, bearing under 2 deg;
 *   beacon: detected, distance error under 150 mm (the beacon's radius is 50 mm: obj.c measures
 *   to its near surface), bearing under 2 deg. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "simtest.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

static simtest_vision_t sv;

static void shoot(double x, double y, double th, double tilt, double pan, const render_scene_t *sc)
{
    const simcam_body_t b = {x, y, th, 160, 0, tilt, pan, 0};
    simtest_shoot(&sv, &b, sc, 77);
}

/* The tilt that brings a ground-level point at distance d straight ahead nearest the image centre. */
static double tilt_for(double d, double z)
{
    double best = 1e9, bt = 0;
    for (int t = -75; t <= 0; t++) {
        const simcam_body_t b = {0, 0, 0, 160, 0, t * DEG, 0, 0};
        simcam_pose_t c;
        simcam_chain(&b, RENDER_W, RENDER_H, &c);
        const double p[3] = {d, 0, z};
        double u, v;
        if (simcam_project(&c, p, &u, &v) && fabs(v - c.cy) < best) {
            best = fabs(v - c.cy);
            bt = t * DEG;
        }
    }
    return bt;
}

int main(void)
{
    SIM_CHECK("vision_truth_table_loads", simtest_vision_init(&sv), "data/tables/default.cmvt missing or refused");

    static const double dists[] = {300, 500, 1000, 2000};
    for (size_t i = 0; i < sizeof dists / sizeof dists[0]; i++) {
        const double d = dists[i], rx = -1500, ry = 200;
        render_scene_t sc;
        memset(&sc, 0, sizeof sc);
        sc.ball_x_mm = rx + d;
        sc.ball_y_mm = ry;
        shoot(rx, ry, 0, tilt_for(d, 42), 0, &sc);
        const obj_percept_t *b = &sv.out.objects.percepts[OBJ_BALL];
        const double err = b->distance_mm - d, berr = sim_bam_to_rad(b->bearing_bam) / DEG;
        char name[64];
        snprintf(name, sizeof name, "ball_distance_%.0fmm", d);
        SIM_CHECK(name, b->visible && fabs(err) < 0.10 * d && fabs(err) < 1000 && fabs(berr) < 2,
                  "visible %d, distance %d mm (true %.0f), bearing %.2f deg (true 0)", b->visible, b->distance_mm, d,
                  berr);
    }

    /* Beacon field_2004.beacons[3] (pink over yellow, at (1350, -1500)) from (300, -300), turned
     * towards it: distance hypot(1050, 1200) = 1594.5 mm, bearing 0. */
    {
        const field_beacon_t *bc = &field_2004.beacons[3];
        const double rx = 300, ry = -300, dx = bc->pos.x_mm - rx, dy = bc->pos.y_mm - ry;
        render_scene_t sc;
        memset(&sc, 0, sizeof sc);
        sc.ball_x_mm = -3000;
        sc.ball_y_mm = 3000;
        shoot(rx, ry, atan2(dy, dx), -5 * DEG, 0, &sc);
        const obj_percept_t *b = &sv.out.objects.percepts[OBJ_BEACON_PINK_YELLOW];
        const double d = hypot(dx, dy), err = b->distance_mm - d, berr = sim_bam_to_rad(b->bearing_bam) / DEG;
        SIM_CHECK("beacon_distance_bearing", b->visible && fabs(err) < 150 && fabs(berr) < 2,
                  "visible %d, distance %d mm (true %.0f), bearing %.2f deg (true 0)", b->visible, b->distance_mm, d,
                  berr);
    }
    return simtest_failed ? 1 : 0;
}
