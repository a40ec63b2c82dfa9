/* test_loc_truth.c - localisation (robot_t.pose) against the simulator's true pose, in the full
 * simulator with rendering: one robot walks a straight-and-turn route (robot_set_override) with
 * its head scanning; from 10 s to 16 s its head looks down at the carpet (no landmarks); at 20 s
 * the simulator moves it to the point reflected through the field centre, heading + 180 deg
 * (a kidnap).
 * Thresholds, with margin over what tools/loccheck measures on seeds 1-6 (build/check/loc.md:
 * route mean 40-55 mm, kidnap recovery under 2 s; issue 8 aims at 100 mm and 5 s):
 *   mean position error over 4..10 s under 150 mm, mean heading error under 10 deg;
 *   after the kidnap the error is under 200 mm for 1 s within 5 s;
 *   with the head down for 6 s the estimate's sigma_pos_mm grows and its confidence falls. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "simtest.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

static double wrap(double a)
{
    while (a > PI) {
        a -= 2 * PI;
    }
    while (a < -PI) {
        a += 2 * PI;
    }
    return a;
}

int main(void)
{
    static uint8_t table[1 << 18];
    const size_t n = sim_read_file("data/tables/default.cmvt", table, sizeof table);
    static sim_t s;
    sim_params_t p;
    sim_default_params(&p);
    p.robot_count = 1;
    p.start[0] = (sim_start_t){ROBOT_TEAM_RED, 2, -800, -500, 0};
    p.ball_x_mm = -1900;
    p.ball_y_mm = 1150;
    p.color_table = table;
    p.color_table_len = n;
    char err[256];
    if (n == 0 || sim_init(&s, &p, err, sizeof err) != 0) {
        SIM_CHECK("loc_truth_setup", 0, "no colour table or sim_init failed");
        return 1;
    }
    double sum_pos = 0, sum_head = 0;
    int cnt = 0;
    double under_since = -1, recovered_s = -1;
    double sigma_down0 = -1, conf_down0 = -1, sigma_down1 = -1, conf_down1 = -1;
    uint32_t frames = 0;
    while (s.t_us < 30000000) {
        const double t = (double)s.t_us * 1e-6;
        if (s.t_us == 20000000) {
            phys_pose_t pp;
            sim_robot_pose(&s, 0, &pp);
            sim_place_robot(&s, 0, -pp.x_mm, -pp.y_mm, wrap(pp.heading_rad + PI));
        }
        robot_override_t ov;
        memset(&ov, 0, sizeof ov);
        ov.walk_valid = true;
        const double tr = fmod(t, 10.0);
        ov.walk = tr < 8 ? (hal_walk_cmd_t){200, 0, 0} : (hal_walk_cmd_t){0, 0, 8192}; /* 8 s on, 90 deg */
        ov.head_valid = true;
        ov.head = (t >= 10 && t < 16) ? (hal_head_t){sim_deg_to_bam(-75), 0, sim_deg_to_bam(-15)}
                                      : (hal_head_t){sim_deg_to_bam(-5), sim_deg_to_bam(75 * sin(2 * PI * t / 3.0)), 0};
        robot_set_override(&s.robots[0].fw, &ov);
        sim_step(&s);
        const robot_t *fw = &s.robots[0].fw;
        if (fw->counters.camera_frames == frames) {
            continue;
        }
        frames = fw->counters.camera_frames;
        phys_pose_t pp;
        sim_robot_pose(&s, 0, &pp);
        const double e = hypot(fw->pose.pose.x_mm - pp.x_mm, fw->pose.pose.y_mm - pp.y_mm);
        const double h = fabs(wrap(sim_bam_to_rad(fw->pose.pose.heading_bam) - pp.heading_rad)) / DEG;
        if (t >= 4 && t < 10) {
            sum_pos += e;
            sum_head += h;
            cnt++;
        }
        if (t >= 20 && recovered_s < 0) {
            if (e < 200) {
                under_since = under_since < 0 ? t : under_since;
                if (t - under_since >= 1.0) {
                    recovered_s = under_since - 20;
                }
            } else {
                under_since = -1;
            }
        }
        if (sigma_down0 < 0 && t >= 10.2) {
            sigma_down0 = fw->pose.sigma_pos_mm;
            conf_down0 = fw->pose.confidence_q16 / 65536.0;
        }
        if (t >= 15.9 && t < 16) {
            sigma_down1 = fw->pose.sigma_pos_mm;
            conf_down1 = fw->pose.confidence_q16 / 65536.0;
        }
    }
    sim_free(&s);
    const double mp = cnt ? sum_pos / cnt : 1e9, mh = cnt ? sum_head / cnt : 1e9;
    printf("# loc: mean %.0f mm %.1f deg; kidnap recovered after %.2f s; head down sigma %.0f -> %.0f mm, "
           "confidence %.3f -> %.3f\n",
           mp, mh, recovered_s, sigma_down0, sigma_down1, conf_down0, conf_down1);
    SIM_CHECK("loc_route_mean_error", mp < 150 && mh < 10, "mean %.0f mm (< 150), %.1f deg (< 10)", mp, mh);
    SIM_CHECK("loc_kidnap_recovery", recovered_s >= 0 && recovered_s < 5,
              "under 200 mm for 1 s after %.2f s (-1: never; < 5)", recovered_s);
    SIM_CHECK("loc_no_landmarks_sigma_grows", sigma_down1 > sigma_down0 && conf_down1 < conf_down0,
              "sigma %.0f -> %.0f mm, confidence %.3f -> %.3f", sigma_down0, sigma_down1, conf_down0, conf_down1);
    return simtest_failed ? 1 : 0;
}
