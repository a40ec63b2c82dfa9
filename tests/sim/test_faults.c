/* test_faults.c - the faults a scenario injects (sim.h: sim_fault_t), each in a game of its own
 * with the referee on: a firmware restart mid-game, camera frames dropped and frozen for a
 * while, the radio out for a period, a robot stopped for good. Checked against the truth:
 * nothing crashes, the game goes on (the clock runs, the ball is played), the faulty robot
 * recovers where it can and the others adapt. */
#include <math.h>
#include <string.h>

#include "simtest.h"

#define FAULT_FROM_S 20.0
#define FAULT_TO_S 30.0
#define GAME_S 45.0

static sim_t s;

typedef struct {
    uint32_t kicks_after;         /* kicks that touched the ball after the fault began */
    double walked_after_mm;       /* by the faulty robot after the fault ended */
    double ball_moved_mm;         /* the ball's path after the fault began */
    uint32_t frames_in_fault;     /* the faulty robot's firmware camera frames during the fault */
    int mates_attacking_in_fault; /* frames (of 30 Hz) a teammate of it was the attacker */
    double loc_err_end_mm;        /* its belief against the truth at the end */
} fault_run_t;

static int run(sim_fault_kind_t kind, int robot, double to_s, fault_run_t *r)
{
    sim_params_t p;
    sim_default_params(&p);
    static uint8_t table[1 << 18];
    p.color_table_len = sim_read_file("data/tables/default.cmvt", table, sizeof table);
    p.color_table = table;
    p.referee.on = true;
    p.referee.half_s = 600;
    p.seed = 2;
    p.fault_count = 1;
    p.faults[0] = (sim_fault_t){robot, kind, FAULT_FROM_S, to_s};
    char err[256];
    memset(r, 0, sizeof *r);
    if (sim_init(&s, &p, err, sizeof err) != 0) {
        printf("# setup: %s\n", err);
        return -1;
    }
    uint32_t kicks0 = 0, frames0 = 0;
    phys_pose_t last_b, last_r;
    sim_ball(&s, &last_b);
    sim_robot_pose(&s, robot, &last_r);
    uint32_t cam0 = s.cam_frames;
    while (s.t_us < (int64_t)(GAME_S * 1e6)) {
        sim_step(&s);
        const double t = (double)s.t_us * 1e-6;
        if (fabs(t - FAULT_FROM_S) < 5e-4) {
            kicks0 = s.kick_events;
            frames0 = s.robots[robot].fw.counters.camera_frames;
        }
        if (fabs(t - (to_s > 0 ? to_s : GAME_S - 0.001)) < 5e-4) {
            r->frames_in_fault = s.robots[robot].fw.counters.camera_frames - frames0;
        }
        phys_pose_t b, rp;
        sim_ball(&s, &b);
        sim_robot_pose(&s, robot, &rp);
        if (t > FAULT_FROM_S) {
            r->ball_moved_mm += hypot(b.x_mm - last_b.x_mm, b.y_mm - last_b.y_mm);
        }
        if (to_s > 0 && t > to_s + 2.0 && !ref_robot_off(&s, robot)) {
            r->walked_after_mm += hypot(rp.x_mm - last_r.x_mm, rp.y_mm - last_r.y_mm);
        }
        last_b = b;
        last_r = rp;
        if (s.cam_frames != cam0 && t > FAULT_FROM_S + 3.0 && t < (to_s > 0 ? to_s : GAME_S)) {
            for (int i = 0; i < s.p.robot_count; i++) {
                if (i != robot && s.robots[i].team == s.robots[robot].team &&
                    s.robots[i].fw.bhv_out.role == BHV_ROLE_ATTACKER) {
                    r->mates_attacking_in_fault++;
                    break;
                }
            }
        }
        cam0 = s.cam_frames;
    }
    r->kicks_after = s.kick_events - kicks0;
    phys_pose_t rp;
    sim_robot_pose(&s, robot, &rp);
    const fix_pose_t *bel = &s.robots[robot].fw.pose.pose;
    r->loc_err_end_mm = hypot(bel->x_mm - rp.x_mm, bel->y_mm - rp.y_mm);
    printf("# %d: kicks after %u, ball moved %.0f mm, robot walked %.0f mm after, %u frames in the fault, "
           "mates attacking %d frames, belief %.0f mm off at the end, clock %.1f s\n",
           kind, r->kicks_after, r->ball_moved_mm, r->walked_after_mm, r->frames_in_fault, r->mates_attacking_in_fault,
           r->loc_err_end_mm, s.ref.clock_s);
    return 0;
}

int main(void)
{
    fault_run_t r;
    /* Red 4 (index 3), a field player, in each. */
    int rc = run(SIM_FAULT_RESTART, 3, 0, &r);
    SIM_CHECK("fault_restart",
              rc == 0 && s.robots[3].stats.restarts == 1 && r.kicks_after > 0 &&
                  s.robots[3].fw.counters.camera_frames < s.cam_frames - 300 &&
                  s.robots[3].fw.counters.game_packets > 0 && r.ball_moved_mm > 2000,
              "restarts %u, its frames %u of %u, kicks after %u, ball moved %.0f mm", s.robots[3].stats.restarts,
              s.robots[3].fw.counters.camera_frames, s.cam_frames, r.kicks_after, r.ball_moved_mm);
    sim_free(&s);

    rc = run(SIM_FAULT_CAM_DROP, 3, FAULT_TO_S, &r);
    SIM_CHECK("fault_camera_drop", rc == 0 && r.frames_in_fault == 0 && r.walked_after_mm > 300 && r.kicks_after > 0,
              "frames in the fault %u, walked after %.0f mm, kicks %u", r.frames_in_fault, r.walked_after_mm,
              r.kicks_after);
    sim_free(&s);

    rc = run(SIM_FAULT_CAM_FREEZE, 3, FAULT_TO_S, &r);
    SIM_CHECK("fault_camera_freeze",
              rc == 0 && r.frames_in_fault >= 290 && s.robots[3].stats.cam_frozen >= 290 && r.walked_after_mm > 300 &&
                  r.kicks_after > 0,
              "frames %u, frozen %u, walked after %.0f mm, kicks %u", r.frames_in_fault, s.robots[3].stats.cam_frozen,
              r.walked_after_mm, r.kicks_after);
    sim_free(&s);

    rc = run(SIM_FAULT_RADIO_OUT, 3, FAULT_TO_S, &r);
    /* Its teammates hear nothing from it: one of them attacks (team.h: gone after a while). */
    SIM_CHECK("fault_radio_out",
              rc == 0 && r.mates_attacking_in_fault > 30 && r.kicks_after > 0 &&
                  s.robots[3].fw.counters.game_packets > 0,
              "mates attacking %d frames, kicks %u", r.mates_attacking_in_fault, r.kicks_after);
    sim_free(&s);

    rc = run(SIM_FAULT_STOP, 3, 0, &r);
    phys_pose_t a;
    sim_robot_pose(&s, 3, &a);
    /* The game goes on: the clock ran, or a goal was scored (whose READY and SET stop the clock
     * for some 15 s, so a goal in the 45 s can leave it under 20 s). */
    const int goals = s.score[0] + s.score[1];
    SIM_CHECK("fault_stop",
              rc == 0 && s.robots[3].stopped && r.mates_attacking_in_fault > 100 && r.kicks_after > 0 &&
                  (s.ref.clock_s > 20 || goals > 0),
              "stopped %d, mates attacking %d frames, kicks %u, clock %.1f s, goals %d", s.robots[3].stopped,
              r.mates_attacking_in_fault, r.kicks_after, s.ref.clock_s, goals);
    sim_free(&s);
    return simtest_failed != 0;
}
