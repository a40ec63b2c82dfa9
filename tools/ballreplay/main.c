/*
 * ballreplay - replays recorded ball inputs (CSV) through the fixed-point filter bank and writes
 * the estimates (CSV). Formats: ballreplay.h.
 *
 *   ballreplay [--tau-ms N] [--accel N] [--gate-d2 X] [--init-vel N] [--prune-var N]
 *              [--odo-trans F] [--odo-rot F] [IN.csv [OUT.csv]]      (default stdin, stdout)
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afile.h"
#include "ballreplay.h"

static const char usage_text[] =
    "usage: ballreplay [--tau-ms N] [--accel MM_S2] [--gate-d2 X] [--init-vel MM_S]\n"
    "                  [--prune-var MM2] [--odo-trans F] [--odo-rot F] [IN [OUT]]\n"
    "  replays ball inputs (CSV, ballreplay.h) through the filter bank; IN default stdin,\n"
    "  OUT default stdout (written whole or not at all)\n"
    "  --help   this text\n";

static int usage(void)
{
    fputs(usage_text, stderr);
    return 2;
}

/* An option's value: finite and within +-1e6 (mht_params_valid checks the real ranges). */
static int parse_value(const char *opt, const char *text, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(text, &end);
    if (end == text || *end != '\0' || errno == ERANGE || !isfinite(*v) || fabs(*v) > 1e6) {
        fprintf(stderr, "ballreplay: %s '%s' is not a number in [-1e6, 1e6]\n", opt, text);
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    mht_params_t p;
    mht_params_default(&p);
    const char *files[2] = {NULL, NULL};
    int nfiles = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            fputs(usage_text, stdout);
            return 0;
        }
        if (a[0] == '-' && a[1] == '-' && i + 1 < argc) {
            double v;
            if (parse_value(a, argv[++i], &v) != 0) {
                return 2;
            }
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
    if (in == NULL) {
        fprintf(stderr, "ballreplay: cannot read %s: %s\n", files[0], strerror(errno));
        return 1;
    }
    char err[AFILE_PATH_MAX + 128];
    afile_t out;
    if (files[1] != NULL && afile_open(&out, files[1], err, sizeof err) != 0) {
        fprintf(stderr, "ballreplay: cannot write %s\n", err);
        fclose(in);
        return 1;
    }
    ballreplay_stats_t st;
    int rc = ballreplay_run(in, files[1] != NULL ? out.fp : stdout, &p, &st);
    fprintf(stderr, "ballreplay: %u rows, %u malformed, %u rejected by the bank\n", st.rows, st.bad_rows, st.rejected);
    if (in != stdin) {
        fclose(in);
    }
    if (files[1] != NULL && afile_commit(&out, err, sizeof err) != 0) {
        fprintf(stderr, "ballreplay: cannot write %s\n", err);
        return 1;
    }
    if (files[1] == NULL && (fflush(stdout) != 0 || ferror(stdout))) {
        fprintf(stderr, "ballreplay: cannot write standard output: %s\n", strerror(errno != 0 ? errno : EIO));
        return 1;
    }
    return rc == 0 && st.bad_rows == 0 ? 0 : 1;
}
