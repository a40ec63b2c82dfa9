/*
 * ballreplay - replays recorded ball inputs (CSV) through the fixed-point filter bank and writes
 * the estimates (CSV). Formats: ballreplay.h.
 *
 *   ballreplay [--tau-ms N] [--accel N] [--gate-d2 X] [--init-vel N] [--prune-var N]
 *              [--odo-trans F] [--odo-rot F] [IN.csv [OUT.csv]]      (default stdin, stdout)
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ballreplay.h"

static int usage(void)
{
    fprintf(stderr, "usage: ballreplay [--tau-ms N] [--accel MM_S2] [--gate-d2 X] [--init-vel MM_S]\n"
                    "                  [--prune-var MM2] [--odo-trans F] [--odo-rot F] [IN [OUT]]\n");
    return 2;
}

int main(int argc, char **argv)
{
    mht_params_t p;
    mht_params_default(&p);
    const char *files[2] = {NULL, NULL};
    int nfiles = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (a[0] == '-' && a[1] == '-' && i + 1 < argc) {
            double v = atof(argv[++i]);
            if (strcmp(a, "--tau-ms") == 0) {
                p.friction_tau_ms = (int32_t)v;
            } else if (strcmp(a, "--accel") == 0) {
                p.accel_sigma_mm_s2 = (int32_t)v;
            } else if (strcmp(a, "--gate-d2") == 0) {
                p.gate_d2_q16 = (q16_t)(v * 65536.0);
            } else if (strcmp(a, "--init-vel") == 0) {
                p.init_vel_sigma_mm_s = (int32_t)v;
            } else if (strcmp(a, "--prune-var") == 0) {
                p.prune_var_mm2 = (int32_t)v;
            } else if (strcmp(a, "--odo-trans") == 0) {
                p.odo_trans_frac_q16 = (q16_t)(v * 65536.0);
            } else if (strcmp(a, "--odo-rot") == 0) {
                p.odo_rot_frac_q16 = (q16_t)(v * 65536.0);
            } else {
                return usage();
            }
        } else if (a[0] != '-' && nfiles < 2) {
            files[nfiles++] = a;
        } else {
            return usage();
        }
    }
    if (!mht_params_valid(&p)) {
        fprintf(stderr, "ballreplay: parameters out of range\n");
        return 2;
    }
    FILE *in = files[0] != NULL ? fopen(files[0], "r") : stdin;
    FILE *out = files[1] != NULL ? fopen(files[1], "w") : stdout;
    if (in == NULL || out == NULL) {
        fprintf(stderr, "ballreplay: cannot open input or output\n");
        return 1;
    }
    ballreplay_stats_t st;
    int rc = ballreplay_run(in, out, &p, &st);
    fprintf(stderr, "ballreplay: %u rows, %u malformed, %u rejected by the bank\n", st.rows,
            st.bad_rows, st.rejected);
    if (in != stdin) {
        fclose(in);
    }
    if (out != stdout) {
        fclose(out);
    }
    return rc == 0 && st.bad_rows == 0 ? 0 : 1;
}
