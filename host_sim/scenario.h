/*
 * scenario.h - scenario files (YAML, parsed with libyaml's document loader): team line-ups,
 * start poses, ball, walk limits, physics, camera noise, kick tables, output cadence.
 * Every key is optional and starts from sim_default_params(); an unknown key, a value of the
 * wrong type or out of range is an error naming the file, the line and the key.
 * See host_sim/scenarios/default.yaml for every key with its default.
 */
#ifndef HOST_SIM_SCENARIO_H
#define HOST_SIM_SCENARIO_H

#include <stddef.h>

#include "sim.h"

typedef struct {
    double picture_every_s; /* 0: no pictures */
    double train_every_s;   /* 0: no training examples */
} scenario_out_t;

/* Returns 0, or -1 with "FILE:LINE: key 'K': what is wrong" in err. */
int scenario_load(const char *path, sim_params_t *p, scenario_out_t *o, char *err, size_t err_len);

#endif /* HOST_SIM_SCENARIO_H */
