/* test_sheet.c - what the PNG sheets show besides the poses (draw.h): each robot's believed ball
 * (its own filters', put on the field with its believed pose, and its teammates'), the ball's
 * path, the kicks, each robot's role target, and the legend band. The world model's answers, the path and a kick are set
 * by hand, and the pixels are looked up where the sheet's geometry puts them, computed here
 * from draw.h's description: the field view is 5000 x 3300 mm scaled to the sheet's width,
 * centred, x right and y up; the legend is the 46 px band under it. Team colours of beliefs and
 * kicks: red (255, 140, 140), blue (140, 166, 255); the ball (250, 120, 30). */
#include <stdlib.h>
#include <string.h>

#include "draw.h"
#include "simtest.h"

static int sheet_w, sheet_h;
static unsigned char *px;

static void pixel(int x, int y, int rgb[3])
{
    const uint32_t v = *(const uint32_t *)(const void *)(px + (size_t)y * (size_t)(4 * sheet_w) + 4 * (size_t)x);
    rgb[0] = (int)((v >> 16) & 255);
    rgb[1] = (int)((v >> 8) & 255);
    rgb[2] = (int)(v & 255);
}

/* Field mm -> sheet pixels. */
static void to_sheet(double x_mm, double y_mm, int *x, int *y)
{
    const double scale = sheet_w / 5000.0, fh = (int)(3300 * scale);
    *x = (int)(sheet_w / 2.0 + x_mm * scale + 0.5);
    *y = (int)(fh / 2.0 - y_mm * scale + 0.5);
}

/* Some pixel within r px of (x, y) has the colour c (each channel within tol). */
static bool near_colour(int x, int y, int r, const int c[3], int tol)
{
    for (int j = y - r; j <= y + r; j++) {
        for (int i = x - r; i <= x + r; i++) {
            int got[3];
            pixel(i, j, got);
            if (abs(got[0] - c[0]) <= tol && abs(got[1] - c[1]) <= tol && abs(got[2] - c[2]) <= tol) {
                return true;
            }
        }
    }
    return false;
}

int main(void)
{
    static sim_t s;
    sim_params_t p;
    simtest_params(&p, 2); /* red 2 at (-1000, 0), blue 2 at (1000, 0); no cameras: no panels */
    char err[256];
    if (sim_init(&s, &p, err, sizeof err) != 0) {
        printf("FAIL sheet_init: %s\n", err);
        return 1;
    }
    static const int red[3] = {255, 140, 140}, blue[3] = {140, 166, 255}, ball[3] = {250, 120, 30};

    /* Red 2 believes itself at (0, -800) facing +y (a quarter turn) and its own filters hold a
     * ball 500 mm ahead of it: on the field at (0, -300). Its teammates' ball: (-1500, 900). */
    robot_t *fw = &s.robots[0].fw;
    fw->pose.pose.x_mm = 0;
    fw->pose.pose.y_mm = -800;
    fw->pose.pose.heading_bam = 16384;
    fw->pose.sigma_pos_mm = 5;
    memset(&fw->wm_out, 0, sizeof fw->wm_out);
    fw->wm_out.own.valid = true;
    fw->wm_out.own.x_mm = 500;
    fw->wm_out.own.y_mm = 0;
    fw->wm_out.team.valid = true;
    fw->wm_out.team.x_mm = -1500;
    fw->wm_out.team.y_mm = 900;
    memset(&s.robots[1].fw.wm_out, 0, sizeof s.robots[1].fw.wm_out);
    /* The ball's path: a straight run along y = 1000 mm from x = 500 to x = 1500, newest last. */
    s.trail_n = 0;
    for (int k = 0; k < 11; k++) {
        s.trail_xy[k][0] = 500 + 100.0 * k;
        s.trail_xy[k][1] = 1000;
        s.trail_n++;
    }
    /* A kick by blue 2, just now, from (1800, -400) towards (800, -1000). */
    s.t_us = 2000000;
    s.kicks[0] = (sim_kick_event_t){.t_us = 1900000,
                                    .robot = 1,
                                    .kick = HAL_KICK_FORWARD,
                                    .from_x = 1800,
                                    .from_y = -400,
                                    .stop_x = 800,
                                    .stop_y = -1000};
    s.kick_events = 1;

    /* Team play's intent (bhv_out_t, attack frame): red 2 supports, bound for (1000, 600); blue 2
     * defends, bound for (500, 200) of its attack frame, which is (-500, -200) on the field
     * (blue attacks -x: the attack frame is the field turned half a turn). */
    s.robots[0].fw.bhv_out.role = BHV_ROLE_SUPPORTER;
    s.robots[0].fw.bhv_out.target_valid = true;
    s.robots[0].fw.bhv_out.target_x_mm = 1000;
    s.robots[0].fw.bhv_out.target_y_mm = 600;
    s.robots[1].fw.bhv_out.role = BHV_ROLE_DEFENDER;
    s.robots[1].fw.bhv_out.target_valid = true;
    s.robots[1].fw.bhv_out.target_x_mm = 500;
    s.robots[1].fw.bhv_out.target_y_mm = 200;
    draw_sheet_size(&s, DRAW_CLASSES_FIRMWARE, &sheet_w, &sheet_h);
    px = malloc((size_t)sheet_w * (size_t)sheet_h * 4);
    const bool drew = px != NULL && draw_sheet_into(&s, DRAW_CLASSES_FIRMWARE, px, sheet_w, sheet_h, 4 * sheet_w) == 0;
    SIM_CHECK("sheet_drawn", drew, "draw_sheet_into failed");
    if (!drew) {
        free(px);
        sim_free(&s);
        return 1;
    }
    const double scale = sheet_w / 5000.0;
    const int ring = (int)(42 * 1.6 * scale + 0.5); /* the own-ball ring: 1.6 ball radii */
    int x, y;
    to_sheet(0, -300, &x, &y);
    SIM_CHECK("sheet_own_believed_ball_at_pose_plus_filter",
              near_colour(x + ring, y, 1, red, 12) && near_colour(x - ring, y, 1, red, 12) &&
                  near_colour(x, y - ring, 1, red, 12),
              "no red ring of %d px around (%d, %d)", ring, x, y);
    int c[3];
    pixel(x, y, c);
    SIM_CHECK("sheet_own_believed_ball_is_a_ring", !(abs(c[0] - red[0]) <= 12 && abs(c[1] - red[1]) <= 12),
              "its centre is filled (%d %d %d)", c[0], c[1], c[2]);
    to_sheet(-1500, 900, &x, &y);
    SIM_CHECK("sheet_team_believed_ball", near_colour(x, y, 1, red, 12), "no red cross at (%d, %d)", x, y);
    /* Nothing where the ego filter would land without the believed pose (500, 0 as global). */
    to_sheet(500, 0, &x, &y);
    SIM_CHECK("sheet_own_ball_not_egocentric", !near_colour(x + ring, y, 1, red, 12), "a ring at the ego position");

    /* The targets: a diamond (7 px to each corner) at each, in the team's colour. */
    to_sheet(1000, 600, &x, &y);
    SIM_CHECK("sheet_role_target_red", near_colour(x + 7, y, 1, red, 20) && near_colour(x, y - 7, 1, red, 20),
              "no red diamond at (%d, %d)", x, y);
    to_sheet(-500, -200, &x, &y);
    const bool blue_there = near_colour(x + 7, y, 1, blue, 20) && near_colour(x, y - 7, 1, blue, 20);
    to_sheet(500, 200, &x, &y);
    SIM_CHECK("sheet_role_target_in_the_field_frame", blue_there && !near_colour(x + 7, y, 1, blue, 20),
              "blue's target not at (-500, -200) mm%s", blue_there ? " (drawn in its attack frame)" : "");

    /* The path: its newest part nearly opaque ball colour, on the line y = 1000 mm. */
    to_sheet(1400, 1000, &x, &y);
    SIM_CHECK("sheet_ball_path", near_colour(x, y, 1, ball, 40), "no ball-coloured path at (%d, %d)", x, y);
    to_sheet(1000, 1150, &x, &y);
    SIM_CHECK("sheet_ball_path_only_there", !near_colour(x, y, 2, ball, 40), "ball colour off the path");

    /* The kick: blue along the line from (1800, -400) to (800, -1000); a filled head at the end. */
    int hits = 0;
    for (int k = 1; k < 20; k++) {
        to_sheet(1800 - 50.0 * k, -400 - 30.0 * k, &x, &y);
        hits += near_colour(x, y, 1, blue, 20);
    }
    to_sheet(800 + 10 * 1000 / 1166.0, -1000 + 10 * 600 / 1166.0, &x, &y); /* 10 mm back from the tip */
    SIM_CHECK("sheet_kick_arrow", hits >= 10 && near_colour(x, y, 1, blue, 20),
              "%d of 19 points on the kick's line in blue; head %s", hits,
              near_colour(x, y, 1, blue, 20) ? "found" : "missing");
    /* An old kick (more than 5 s ago) is not drawn. */
    s.t_us = 9000000;
    draw_sheet_into(&s, DRAW_CLASSES_FIRMWARE, px, sheet_w, sheet_h, 4 * sheet_w);
    hits = 0;
    for (int k = 1; k < 20; k++) {
        to_sheet(1800 - 50.0 * k, -400 - 30.0 * k, &x, &y);
        hits += near_colour(x, y, 1, blue, 20);
    }
    SIM_CHECK("sheet_old_kick_gone", hits == 0, "%d points of a 7.1 s old kick drawn", hits);

    /* The legend: a band of its own under the field, with white text in each of its rows. */
    const int fh = (int)(3300 * scale);
    int white[2] = {0, 0};
    for (int j = fh; j < fh + 46; j++) {
        for (int i = 0; i < sheet_w; i++) {
            pixel(i, j, c);
            white[(j - fh) / 23] += c[0] > 200 && c[1] > 200 && c[2] > 200;
        }
    }
    SIM_CHECK("sheet_legend_band", sheet_h == fh + 46 && white[0] > 300 && white[1] > 300,
              "sheet %d px high for a %d px field; white text pixels in the legend's rows %d, %d", sheet_h, fh,
              white[0], white[1]);
    free(px);
    sim_free(&s);
    return simtest_failed ? 1 : 0;
}
