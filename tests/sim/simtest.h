/*
 * simtest.h - the scenario tests' few lines of harness: each check prints "ok NAME" or
 * "FAIL NAME: why"; run.sh counts the lines and prints "sim-tests: N passed, N failed".
 */
#ifndef SIMTEST_H
#define SIMTEST_H

#include <stdio.h>

#include "sim.h"

static int simtest_failed;

#define SIM_CHECK(name, cond, ...)                  \
    do {                                            \
        if (cond) {                                 \
            printf("ok %s\n", name);                \
        } else {                                    \
            printf("FAIL %s: ", name);              \
            printf(__VA_ARGS__);                    \
            printf("\n");                           \
            simtest_failed++;                       \
        }                                           \
        fflush(stdout);                             \
    } while (0)

/* A physics-only world: one or two robots, no cameras, no firmware driving (tests script). */
static inline void simtest_params(sim_params_t *p, int robots)
{
    sim_default_params(p);
    p->render = false;
    p->robot_count = robots;
    p->start[0] = (sim_start_t){ROBOT_TEAM_RED, 2, -1000, 0, 0};
    p->start[1] = (sim_start_t){ROBOT_TEAM_BLUE, 2, 1000, 0, 180};
}

#endif /* SIMTEST_H */
