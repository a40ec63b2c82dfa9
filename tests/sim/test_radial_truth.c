/* test_radial_truth.c - radial vision (rad_update on the frame's class image) against the scene's
 * geometry: facing the +y side wall from 0.5, 1.0 and 1.5 m, every scan line that finds a wall
 * is compared with the distance along its ray to the wall face (y = 1350, by hand: d / cos a for
 * a line at angle a from the wall's normal). Thresholds (tools/visioncheck: median 0.4 %, p90
 * under 2 % up to 2 m): median relative error under 5 %, every error under 1 m, at least 5 lines
 * with a wall per scene, and no wall on a line whose first white pixels are a field line. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "simtest.h"
#include "vision/radial.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

static simtest_vision_t sv;
static rad_t rad;
static rad_out_t rout;

static int cmp(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(void)
{
    rad_init(&rad, NULL);
    SIM_CHECK("radial_truth_table_loads", simtest_vision_init(&sv), "data/tables/default.cmvt missing or refused");
    static const double dists[] = {500, 1000, 1500};
    for (size_t i = 0; i < sizeof dists / sizeof dists[0]; i++) {
        const double d = dists[i], rx = -300, ry = 1350 - d;
        const double tilt = d < 800 ? -45 * DEG : -25 * DEG;
        const simcam_body_t b = {rx, ry, PI / 2, 160, 0, tilt, 0, 0};
        render_scene_t sc;
        memset(&sc, 0, sizeof sc);
        sc.ball_x_mm = -3000;
        sc.ball_y_mm = 3000;
        simtest_shoot(&sv, &b, &sc, 99);
        const rad_in_t in = {&sv.vis.cam, sv.vis.classes, RENDER_W, RENDER_H, NULL, NULL};
        rad_update(&rad, &in, &rout);
        double rel[RAD_MAX_LINES], worst = 0;
        int m = 0, line_walls = 0;
        for (int li = 0; li < rout.line_count; li++) {
            const rad_line_t *ln = &rout.lines[li];
            for (int k = 0; k < ln->object_count; k++) {
                const rad_object_t *ob = &ln->objects[k];
                if (ob->type != RAD_WALL || ob->clipped_near) {
                    continue;
                }
                if (sv.img.mat[ob->r0 * RENDER_W + ob->c0] == RMAT_LINE) {
                    line_walls++;
                }
                /* Egocentric angle a from the robot's heading (+y in the world): the wall face is
                 * d / cos a away along the ray. */
                const double a = sim_bam_to_rad(ln->angle_bam), truth = d / cos(a);
                rel[m++] = fabs(ob->distance_mm - truth) / truth;
                worst = fmax(worst, fabs(ob->distance_mm - truth));
            }
        }
        qsort(rel, (size_t)m, sizeof rel[0], cmp);
        const double med = m > 0 ? rel[(m - 1) / 2] : 1;
        char name[64];
        snprintf(name, sizeof name, "radial_wall_%.0fmm", d);
        SIM_CHECK(name, m >= 5 && med < 0.05 && worst < 1000,
                  "%d lines with a wall, median error %.1f %%, worst %.0f mm", m, 100 * med, worst);
        snprintf(name, sizeof name, "radial_no_line_wall_%.0fmm", d);
        SIM_CHECK(name, line_walls == 0, "%d walls start on a field line's pixel", line_walls);
    }
    return simtest_failed ? 1 : 0;
}
