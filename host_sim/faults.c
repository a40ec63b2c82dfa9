/* faults.c - the faults a scenario injects (sim.h: sim_fault_t): which is on, and the one-off
 * ones (a firmware restart, a robot stopped for good) when they fall due. */
#include <string.h>

#include "sim.h"

bool sim_fault_on(const sim_t *s, int i, sim_fault_kind_t kind)
{
    const double t = (double)s->t_us * 1e-6;
    for (int k = 0; k < s->p.fault_count; k++) {
        const sim_fault_t *f = &s->p.faults[k];
        if (f->robot == i && f->kind == kind && t >= f->from_s && (f->to_s <= 0 || t < f->to_s)) {
            return true;
        }
    }
    return false;
}

void sim_faults_step(sim_t *s)
{
    const double t = (double)s->t_us * 1e-6;
    for (int k = 0; k < s->p.fault_count; k++) {
        const sim_fault_t *f = &s->p.faults[k];
        if (s->fault_done[k] || t < f->from_s || (f->kind != SIM_FAULT_RESTART && f->kind != SIM_FAULT_STOP)) {
            continue;
        }
        s->fault_done[k] = true;
        sim_robot_t *r = &s->robots[f->robot];
        r->walk = (hal_walk_cmd_t){0, 0, 0};
        if (f->kind == SIM_FAULT_STOP) {
            r->stopped = true;
            continue;
        }
        /* A restart: the platform's queue and the firmware's every state from scratch, as a
         * robot rebooting in the middle of the game (its parameters and table are its own). */
        hal_host_init(&r->hal);
        hal_host_set_time(&r->hal, s->t_us);
        (void)robot_init(&r->fw, &r->hal, &r->rp);
        r->stats.restarts++;
    }
}
