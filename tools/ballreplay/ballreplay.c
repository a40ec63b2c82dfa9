/* ballreplay.c - CSV replay of the ball filter bank; see ballreplay.h. */
#include "ballreplay.h"

#include <ctype.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>

/* Next comma-separated integer from *p; returns 0 and advances past the comma on success. */
static int next_int(const char **p, long long *v)
{
    char *end;
    while (**p == ' ' || **p == '\t') {
        (*p)++;
    }
    errno = 0;
    *v = strtoll(*p, &end, 10);
    if (end == *p || errno != 0) {
        return -1;
    }
    *p = end;
    while (**p == ' ' || **p == '\t') {
        (*p)++;
    }
    if (**p == ',') {
        (*p)++;
    } else if (**p != '\0' && **p != '\n' && **p != '\r') {
        return -1;
    }
    return 0;
}

static int fits32(long long v) { return v >= INT32_MIN && v <= INT32_MAX; }

int ballreplay_parse(const char *line, mht_in_t *in)
{
    const char *p = line;
    while (*p == ' ' || *p == '\t') {
        p++;
    }
    if (*p == '\0' || *p == '\n' || *p == '\r' || *p == '#' || isalpha((unsigned char)*p)) {
        return 0;
    }
    memset(in, 0, sizeof(*in));
    long long v[5];
    for (int i = 0; i < 5; i++) {
        if (next_int(&p, &v[i]) != 0) {
            return -1;
        }
    }
    if (!fits32(v[1]) || !fits32(v[2]) || !fits32(v[3]) || v[4] < 0 || v[4] > MHT_MAX_READINGS) {
        return -1;
    }
    in->t_us = v[0];
    in->motion.dx_mm = (int32_t)v[1];
    in->motion.dy_mm = (int32_t)v[2];
    in->motion.dheading_bam = (int32_t)v[3];
    in->reading_count = (uint8_t)v[4];
    for (int r = 0; r < in->reading_count; r++) {
        long long z[5];
        for (int i = 0; i < 5; i++) {
            if (next_int(&p, &z[i]) != 0 || !fits32(z[i])) {
                return -1;
            }
        }
        in->readings[r] = (mht_reading_t){(int32_t)z[0], (int32_t)z[1], (int32_t)z[2], (int32_t)z[3], (int32_t)z[4]};
    }
    return 1;
}

int ballreplay_run(FILE *in, FILE *out, const mht_params_t *params, ballreplay_stats_t *stats)
{
    static char line[4096];
    mht_t bank; /* ~1 KB on the host stack */
    memset(stats, 0, sizeof(*stats));
    if (mht_init(&bank, params) != MHT_OK) {
        return -1;
    }
    fprintf(out, "t_us,status,filters,valid,x_mm,y_mm,vx_mm_s,vy_mm_s,var_xx_mm2,var_xy_mm2,"
                 "var_yy_mm2,assoc0,assoc1,assoc2,assoc3\n");
    while (fgets(line, sizeof line, in) != NULL) {
        mht_in_t step;
        int kind = ballreplay_parse(line, &step);
        if (kind == 0) {
            continue;
        }
        stats->rows++;
        if (kind < 0) {
            stats->bad_rows++;
            fprintf(out, "0,-1,0,0,0,0,0,0,0,0,0,-1,-1,-1,-1\n");
            continue;
        }
        mht_out_t o;
        mht_status_t st = mht_step(&bank, &step, &o);
        if (st != MHT_OK) {
            stats->rejected++;
        }
        fprintf(out, "%lld,%d,%u,%d,%d,%d,%d,%d,%d,%d,%d", (long long)step.t_us, (int)st, (unsigned)o.count,
                o.valid ? 1 : 0, (int)o.x_mm, (int)o.y_mm, (int)o.vx_mm_s, (int)o.vy_mm_s, (int)o.var_xx_mm2,
                (int)o.var_xy_mm2, (int)o.var_yy_mm2);
        for (int r = 0; r < MHT_MAX_READINGS; r++) {
            fprintf(out, ",%d", r < step.reading_count && st == MHT_OK ? (int)o.assoc[r] : -1);
        }
        fputc('\n', out);
    }
    return 0;
}
