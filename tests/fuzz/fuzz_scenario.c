/*
 * fuzz_scenario.c - libFuzzer on the scenario reader and what a scenario it accepts makes the
 * simulator do: scenario_load (libyaml, the pre-scan, every key's checks), then sim_init and
 * the first 40 ms of the game with its cameras on as the scenario says (two frames rendered for
 * every robot, the firmware segmenting them with the committed colour table), camera and radio
 * faults included. `make fuzz-scenario FUZZ_TIME=300`; seeds in tests/fuzz/corpus/scenario.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "scenario.h"
#include "sim.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static uint8_t table[1 << 17];
static size_t table_len;
static sim_t s;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (table_len == 0) {
        char err[256];
        if (sim_load_table("data/tables/default.cmvt", table, sizeof table, &table_len, err, sizeof err) != 0) {
            fprintf(stderr, "fuzz_scenario: %s (run from the repository root)\n", err);
            abort();
        }
    }
    char path[64];
    snprintf(path, sizeof path, "/tmp/fuzz_scenario_%ld.yaml", (long)getpid());
    FILE *f = fopen(path, "wb");
    if (f == NULL) {
        abort();
    }
    fwrite(data, 1, size, f);
    fclose(f);
    static sim_params_t p;
    sim_default_params(&p);
    scenario_out_t so = {5.0, 0.0};
    char err[512];
    if (scenario_load(path, &p, &so, err, sizeof err) == 0) {
        p.color_table = table;
        p.color_table_len = table_len;
        memset(&s, 0, sizeof s);
        if (sim_init(&s, &p, err, sizeof err) == 0) {
            while (s.t_us < 40000) {
                sim_step(&s);
            }
            sim_free(&s);
        }
    }
    unlink(path);
    return 0;
}
