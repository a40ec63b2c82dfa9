/* test_kick.c - a kicked ball stops where its drawn effect says, and the drawn effects follow
 * the report's Fig. 4(b) means (independent numbers: the paper's table). */
#include <math.h>
#include <string.h>

#include "simtest.h"

#define PI 3.14159265358979323846

/* Kicks robot 0 (placed so the expected direction is along +x in open field), runs until the
 * ball rests; returns the distance between rest point and the drawn stop point. */
static double kick_once(hal_kick_t kick, uint64_t seed, sim_kick_event_t *ev, double *moved)
{
    static sim_t s;
    sim_params_t p;
    simtest_params(&p, 1);
    p.seed = seed;
    char err[256];
    if (sim_init(&s, &p, err, sizeof err) != 0) {
        return 1e9;
    }
    /* Face so the kick's mean direction points along +x (hard kicks: along the diagonal, the
     * longest free path): heading = path + angle (report: + = right). */
    const int hard = p.kicks[kick].dist_mm > 2500;
    const double path = hard ? atan2(2700.0, 4200.0) : 0.0;
    const double heading = path + p.kicks[kick].angle_deg * PI / 180.0;
    const double x0 = hard ? -1850 : (kick == HAL_KICK_FORWARD ? -1500 : -1000), y0 = hard ? -1150 : 0;
    sim_place_robot(&s, 0, x0, y0, heading);
    const double bx = x0 + 230 * cos(heading), by = y0 + 230 * sin(heading);
    sim_place_ball(&s, bx, by, 0, 0);
    const hal_walk_cmd_t stand = {0, 0, 0};
    sim_script(&s, 0, &stand, kick);
    sim_step(&s);
    sim_script(&s, 0, &stand, HAL_KICK_NONE);
    for (int k = 0; k < 15000; k++) {
        sim_step(&s);
        phys_pose_t b;
        sim_ball(&s, &b);
        if (k > 10 && b.vx_mm_s == 0 && b.vy_mm_s == 0) {
            break;
        }
    }
    phys_pose_t b;
    sim_ball(&s, &b);
    *ev = s.last_kick;
    *moved = hypot(b.x_mm - bx, b.y_mm - by);
    double err_mm = s.kick_events == 1 ? hypot(b.x_mm - ev->stop_x, b.y_mm - ev->stop_y) : 1e9;
    /* A draw that reaches a wall is not an open-field case: report it as such (-1). */
    if (s.kick_events == 1 && (fabs(ev->stop_x) > 2100 - 100 || fabs(ev->stop_y) > 1350 - 100)) {
        err_mm = -1;
    }
    sim_free(&s);
    return err_mm;
}

int main(void)
{
    static const char *const names[HAL_KICK_COUNT] = {"",          "forward",         "head_right",
                                                      "head_left", "hard_head_right", "hard_head_left"};
    /* Report Fig. 4(b): angle (deg, + = right) and distance (m). */
    static const double fig4b[HAL_KICK_COUNT][2] = {{0, 0},        {2.1, 2.2},   {72.6, 1.64},
                                                    {-70.4, 1.64}, {72.6, 3.07}, {-70.4, 3.07}};
    for (int kick = HAL_KICK_FORWARD; kick < HAL_KICK_COUNT; kick++) {
        double worst = 0, sum_ang = 0, sum_dist = 0;
        int n = 0, open = 0;
        const int trials = 24;
        for (int t = 0; t < trials; t++) {
            sim_kick_event_t ev;
            memset(&ev, 0, sizeof ev);
            double moved;
            const double e = kick_once((hal_kick_t)kick, 100 + (uint64_t)t, &ev, &moved);
            worst = e > worst ? e : worst;
            open += e >= 0;
            /* Robot-relative angle in the report's convention: heading was +mean (CW turned). */
            const double heading = (kick >= HAL_KICK_HARD_HEAD_RIGHT ? atan2(2700.0, 4200.0) : 0.0) +
                                   fig4b[kick][0] * PI / 180.0;
            double rel = heading - ev.angle_rad;
            rel = atan2(sin(rel), cos(rel));
            sum_ang += rel * 180.0 / PI;
            sum_dist += ev.dist_mm;
            n++;
        }
        char name[64];
        snprintf(name, sizeof name, "kick_stops_at_drawn_effect_%s", names[kick]);
        SIM_CHECK(name, worst < 15.0 && open >= trials / 2,
                  "worst rest point %.1f mm from the drawn stop point (limit 15), %d of %d in open field", worst, open,
                  trials);
        /* 24 draws: the mean's standard error is sigma/sqrt(24) ~ 2 deg / 6%: allow 3 sigma. */
        const double mean_ang = sum_ang / n, mean_dist = sum_dist / n / 1000.0;
        snprintf(name, sizeof name, "kick_effect_matches_fig4b_%s", names[kick]);
        SIM_CHECK(
            name, fabs(mean_ang - fig4b[kick][0]) < 6.5 && fabs(mean_dist - fig4b[kick][1]) < 0.2 * fig4b[kick][1],
            "mean %.1f deg / %.2f m, report %.1f deg / %.2f m", mean_ang, mean_dist, fig4b[kick][0], fig4b[kick][1]);
    }
    /* A kick with the ball outside its zone does nothing to the ball. */
    static sim_t s;
    sim_params_t p;
    simtest_params(&p, 1);
    char err[256];
    sim_init(&s, &p, err, sizeof err);
    sim_place_robot(&s, 0, 0, 0, 0);
    sim_place_ball(&s, 600, 0, 0, 0);
    const hal_walk_cmd_t stand = {0, 0, 0};
    sim_script(&s, 0, &stand, HAL_KICK_FORWARD);
    for (int k = 0; k < 500; k++) {
        sim_step(&s);
    }
    phys_pose_t b;
    sim_ball(&s, &b);
    SIM_CHECK("kick_outside_zone_misses",
              s.kick_events == 0 && fabs(b.x_mm - 600) < 1e-3 && s.robots[0].stats.kicks_requested == 1,
              "events %u, ball at %.1f", s.kick_events, b.x_mm);
    sim_free(&s);
    return simtest_failed ? 1 : 0;
}
