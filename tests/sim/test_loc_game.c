/* test_loc_game.c - localisation in play (issue 17): the default 4-against-4 game, cameras on,
 * the real firmware, seeds 1 and 2, 60 s each; every robot's belief (robot_t.pose) against the
 * simulator's true pose every 100 ms, as tools/locgame samples it.
 *
 * Thresholds (the aims, except where noted):
 *   loc_game_field_median   field players' median position error <= 120 mm;
 *   loc_game_field_p90      their 90th percentile <= 300 mm;
 *   loc_game_field_far      more than 1 m off in at most 3 % of their poses (the aim is 1 %;
 *                           seeds 11-30 give 1.3 %, a third of it just after goals, when the
 *                           simulator puts every robot back unannounced);
 *   loc_game_goalie_median  goalies' median <= 70 mm (what they had before field points). */
#include <math.h>
#include <stdlib.h>

#include "simtest.h"

#define GAME_US 60000000
#define ROW_US 100000
#define MAX_ROWS (GAME_US / ROW_US * SIM_MAX_ROBOTS)

static double field_err[2 * MAX_ROWS], goalie_err[2 * MAX_ROWS];

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The q-quantile of the sorted v[0..n) by the nearest rank. */
static double quantile(const double *v, size_t n, double q)
{
    size_t k = (size_t)ceil(q * (double)n);
    return v[k > 0 ? k - 1 : 0];
}

int main(void)
{
    static uint8_t table[1 << 17];
    const size_t table_len = sim_read_file("data/tables/default.cmvt", table, sizeof table);
    size_t nf = 0, ng = 0;
    for (uint64_t seed = 1; seed <= 2; seed++) {
        static sim_t s;
        sim_params_t p;
        char err[256];
        simtest_game_params(&p, seed, table, table_len);
        if (table_len == 0 || sim_init(&s, &p, err, sizeof err) != 0) {
            SIM_CHECK("loc_game_setup", 0, "no colour table or sim_init failed");
            return 1;
        }
        int64_t next_us = ROW_US;
        while (s.t_us < GAME_US) {
            sim_step(&s);
            if (s.t_us < next_us) {
                continue;
            }
            next_us += ROW_US;
            for (int i = 0; i < s.p.robot_count; i++) {
                phys_pose_t truth;
                sim_robot_pose(&s, i, &truth);
                const loc_estimate_t *b = &s.robots[i].fw.pose;
                const double e = hypot(b->pose.x_mm - truth.x_mm, b->pose.y_mm - truth.y_mm);
                if (s.robots[i].number == 1) {
                    goalie_err[ng++] = e;
                } else {
                    field_err[nf++] = e;
                }
            }
        }
        sim_free(&s);
    }
    qsort(field_err, nf, sizeof field_err[0], cmp_double);
    qsort(goalie_err, ng, sizeof goalie_err[0], cmp_double);
    size_t far = 0;
    for (size_t k = 0; k < nf; k++) {
        far += field_err[k] > 1000.0;
    }
    const double med = quantile(field_err, nf, 0.5), p90 = quantile(field_err, nf, 0.9);
    const double far_pct = 100.0 * (double)far / (double)nf, gmed = quantile(goalie_err, ng, 0.5);
    printf("# field players: median %.0f mm, p90 %.0f mm, > 1 m %.2f %% (%zu poses); goalies: median %.0f mm\n", med,
           p90, far_pct, nf, gmed);
    SIM_CHECK("loc_game_field_median", med <= 120.0, "median %.0f mm > 120", med);
    SIM_CHECK("loc_game_field_p90", p90 <= 300.0, "p90 %.0f mm > 300", p90);
    SIM_CHECK("loc_game_field_far", far_pct <= 3.0, "%.2f %% of poses more than 1 m off > 3 %%", far_pct);
    SIM_CHECK("loc_game_goalie_median", gmed <= 70.0, "goalie median %.0f mm > 70", gmed);
    return simtest_failed ? 1 : 0;
}
