/*
 * bench_main.c - driver linked into every bench program (see bench.h, README.md).
 *
 *   bench_x list                  one line per case: name unit iters per per_unit rate_hz
 *   bench_x run <case> <iters>    setup, then run(iters, ctx); prints nothing, exit 0
 *
 * The runner gives <iters> zero-padded to a fixed width; the parser below does the same work
 * for every value of that width, so runs with different iters execute identical code outside
 * the measured loop (the difference method relies on it). No output on `run` for the same
 * reason.
 */
#include <stdio.h>
#include <string.h>

#include "bench/bench.h"

volatile uint32_t bench_sink;

/* Fixed-cost decimal parse: every character costs the same; returns -1 on a non-digit. */
static int parse_u32(const char *s, uint32_t *out)
{
    uint64_t v = 0;
    int bad = 0;
    size_t n = strlen(s);
    if (n == 0u || n > 10u) {
        return -1;
    }
    for (size_t i = 0; i < n; i++) {
        uint32_t d = (uint32_t)(unsigned char)s[i] - (uint32_t)'0';
        bad |= d > 9u;
        v = v * 10u + (d & 15u);
    }
    if (bad || v > 0xffffffffu) {
        return -1;
    }
    *out = (uint32_t)v;
    return 0;
}

static int usage(const char *argv0)
{
    fprintf(stderr, "usage: %s list | run <case> <iters>\n", argv0);
    return 2;
}

int main(int argc, char **argv)
{
    if (argc == 2 && strcmp(argv[1], "list") == 0) {
        for (size_t i = 0; i < bench_case_count; i++) {
            const bench_case_t *c = &bench_cases[i];
            printf("%s %s %u %u %s %u\n", c->name, c->unit ? c->unit : "iter", (unsigned)c->iters, (unsigned)c->per,
                   c->per_unit ? c->per_unit : "-", (unsigned)c->rate_hz);
        }
        return 0;
    }
    if (argc == 4 && strcmp(argv[1], "run") == 0) {
        uint32_t iters;
        if (parse_u32(argv[3], &iters) != 0) {
            return usage(argv[0]);
        }
        for (size_t i = 0; i < bench_case_count; i++) {
            const bench_case_t *c = &bench_cases[i];
            if (strcmp(c->name, argv[2]) == 0) {
                void *ctx = c->setup ? c->setup() : NULL;
                c->run(iters, ctx);
                return 0;
            }
        }
        fprintf(stderr, "%s: no case '%s'\n", argv[0], argv[2]);
        return 2;
    }
    return usage(argv[0]);
}
