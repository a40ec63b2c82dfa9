/*
 * scenario.h - scenario files (YAML, parsed with libyaml's document loader): team line-ups,
 * start poses, ball, walk limits, physics, camera noise, kick tables, output cadence.
 * Every key is optional and starts from the defaults; an unknown key, a value of the wrong
 * type or out of range is an error naming the file, the line and the key.
 *
 * One set of defaults: host_sim/scenarios/default.yaml, the game `make sim` plays, is compiled
 * into the program at build time (host_sim.mk: build/gen/sim/default_scenario.c) and read by
 * scenario_defaults() with the same reader as any scenario file; sim_default_params() is it
 * too. So cmpack-sim without --scenario plays that very game, and a key a scenario leaves out
 * takes the value default.yaml gives it.
 */
#ifndef HOST_SIM_SCENARIO_H
#define HOST_SIM_SCENARIO_H

#include <stddef.h>

#include "sim.h"

typedef struct {
    double picture_every_s; /* 0: no pictures */
    double train_every_s;   /* 0: no training examples */
} scenario_out_t;

/* Reads the scenario file at path over *p and *o (which hold the defaults, or a scenario read
 * before). Returns 0, or -1 with "FILE:LINE: key 'K': what is wrong" in err. */
int scenario_load(const char *path, sim_params_t *p, scenario_out_t *o, char *err, size_t err_len);
/* The same for a scenario held in memory (len bytes of YAML), named `name` in messages. */
int scenario_load_text(const char *name, const char *text, size_t len, sim_params_t *p, scenario_out_t *o, char *err,
                       size_t err_len);

/* The built-in defaults: sim_base_params() and then default.yaml's text as compiled in. */
void scenario_defaults(sim_params_t *p, scenario_out_t *o);

/* default.yaml's bytes, from the generated source (not NUL-terminated), and its name. */
#define SCENARIO_DEFAULT_NAME "host_sim/scenarios/default.yaml (built in)"
extern const char scenario_default_yaml[];
extern const size_t scenario_default_yaml_len;
/* data/kicks/kicks.txt's bytes (the learned kick library, motion/klib.h), from the same file. */
extern const uint8_t scenario_default_kicks[];
extern const size_t scenario_default_kicks_len;

#endif /* HOST_SIM_SCENARIO_H */
