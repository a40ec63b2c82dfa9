/* test_game_wall.c - state detection reacts (issue 9): a field player driven into the wall by
 * an override (head down at the carpet), with the accelerometer from host_sim/accel's body
 * model switched to WALL by the Box2D contact. Checks: the simulator's contact geometry calls
 * it a wall, the firmware's voted game state says WALL within 4 s, and once the override is
 * lifted the behaviour backs off (the distance of the head from the wall grows by 100 mm+). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "simtest.h"

int main(void)
{
    static sim_t s;
    sim_params_t p;
    char err[256];
    static uint8_t table[1 << 18];
    const size_t table_len = sim_read_file("data/tables/default.cmvt", table, sizeof table);
    sim_default_params(&p);
    p.robot_count = 1;
    p.start[0] = (sim_start_t){ROBOT_TEAM_RED, 3, 1700, 800, 0}; /* wall at x = 2100 ahead */
    p.ball_x_mm = -1500;
    p.ball_y_mm = -1000; /* far behind: nothing to chase into the wall */
    p.color_table = table_len > 0 ? table : NULL;
    p.color_table_len = table_len;
    if (sim_init(&s, &p, err, sizeof err) != 0) {
        SIM_CHECK("wall_setup", false, "%s", err);
        return 1;
    }
    robot_override_t ov;
    memset(&ov, 0, sizeof ov);
    ov.walk_valid = true;
    ov.walk = (hal_walk_cmd_t){300, 0, 0};
    ov.head_valid = true;
    ov.head = (hal_head_t){sim_deg_to_bam(-10), 0, 0};
    robot_set_override(&s.robots[0].fw, &ov);
    double t_wall = -1, t_contact = -1;
    int wall_votes = 0, frames = 0;
    for (int k = 0; k < 6000; k++) {
        sim_step(&s);
        const st_out_t *so = &s.robots[0].fw.state_out;
        if (t_contact < 0 && s.robots[0].situation == SIMACCEL_WALL) {
            t_contact = (double)s.t_us * 1e-6;
        }
        if (t_contact >= 0 && k % 8 == 0) {
            frames++;
            wall_votes += so->valid && so->game == ST_GAME_WALL;
        }
        if (t_wall < 0 && so->valid && so->game == ST_GAME_WALL && so->game_conf_q16 >= FIX_ONE * 6 / 10) {
            t_wall = (double)s.t_us * 1e-6;
            break;
        }
    }
    printf("# contact at %.2f s, firmware WALL (conf >= 0.6) at %.2f s; WALL in %d of %d frames in contact\n",
           t_contact, t_wall, wall_votes, frames);
    SIM_CHECK("wall_contact_detected_by_sim", t_contact >= 0 && t_contact < 2.0, "contact at %.2f s", t_contact);
    SIM_CHECK("wall_classified_within_4s", t_wall >= 0 && t_wall - t_contact <= 4.0,
              "the voted game state said WALL at %.2f s (contact at %.2f s)", t_wall, t_contact);
    /* Lift the override: the behaviour (no ball in view) should back off for about 1 s. */
    phys_pose_t a;
    sim_robot_pose(&s, 0, &a);
    const double d0 = 2100 - (a.x_mm + 185 * cos(a.heading_rad));
    robot_set_override(&s.robots[0].fw, NULL);
    int backoff_frames = 0;
    for (int k = 0; k < 1200; k++) {
        sim_step(&s);
        backoff_frames += k % 33 == 0 && s.robots[0].fw.bhv_out.mode == BHV_BACKOFF;
    }
    sim_robot_pose(&s, 0, &a);
    const double d1 = 2100 - (a.x_mm + 185 * cos(a.heading_rad));
    printf("# head-to-wall gap %.0f mm -> %.0f mm after 1.2 s; back-off in %d of 37 camera samples\n", d0, d1,
           backoff_frames);
    SIM_CHECK("wall_backs_off", t_wall >= 0 && d1 - d0 > 100, "gap %.0f -> %.0f mm", d0, d1);
    sim_free(&s);

    /* Free play for contrast: the same robot walking and turning in the open for 8 s (no
     * contact): how often does the voted state say HOOKED or WALL with confidence? */
    p.start[0] = (sim_start_t){ROBOT_TEAM_RED, 3, -600, 0, 0};
    sim_init(&s, &p, err, sizeof err);
    int false_frames = 0, valid_frames = 0, contact_frames = 0;
    for (int k = 0; k < 8000; k++) {
        ov.walk = (hal_walk_cmd_t){(k / 1000) % 2 ? 250 : 100, 0, sim_deg_to_bam((k / 500) % 3 == 0 ? 60 : -40)};
        robot_set_override(&s.robots[0].fw, &ov);
        sim_step(&s);
        const st_out_t *so = &s.robots[0].fw.state_out;
        if (k % 8 == 0 && so->valid) {
            valid_frames++;
            false_frames += so->game != ST_GAME_PLAYING && so->game_conf_q16 >= FIX_ONE * 6 / 10;
            contact_frames += s.robots[0].situation != SIMACCEL_PLAYING;
        }
    }
    printf("# free play: HOOKED/WALL (conf >= 0.6) in %d of %d sensor frames (%.1f %%), contact in %d\n", false_frames,
           valid_frames, 100.0 * false_frames / (valid_frames > 0 ? valid_frames : 1), contact_frames);
    /* The raw classifier is wrong in about half of these frames (printed above; its tree is
     * trained on tools/statexp's command mix); the behaviour must not back off anyway, because
     * it also asks the local model for an obstacle in front. */
    SIM_CHECK("free_play_no_backoff", contact_frames == 0 && s.robots[0].fw.bhv.backoff.backoffs == 0,
              "%u back-offs in free play (%d contact frames)", s.robots[0].fw.bhv.backoff.backoffs, contact_frames);
    sim_free(&s);
    return simtest_failed ? 1 : 0;
}
