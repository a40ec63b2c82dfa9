/*
 * ballreplay.h - replays recorded ball-filter inputs through the fixed-point bank (mht_step).
 *
 * Input CSV, one row per step (a header line starting with '#' or a letter is skipped):
 *   t_us,odo_dx_mm,odo_dy_mm,odo_dtheta_bam,n,x1_mm,y1_mm,vxx1_mm2,vxy1_mm2,vyy1_mm2,...
 * with n in 0..MHT_MAX_READINGS readings (egocentric, covariance xx, xy, yy).
 * Output CSV, one row per input row:
 *   t_us,status,filters,valid,x_mm,y_mm,vx_mm_s,vy_mm_s,var_xx_mm2,var_xy_mm2,var_yy_mm2,assoc...
 * status is the mht_status_t of the step (0 ok); a malformed row gives status -1 and is not
 * stepped. Portable C11 + stdio (libtools is also built for mipsel).
 */
#ifndef BALLREPLAY_H
#define BALLREPLAY_H

#include <stdio.h>

#include "world/mht.h"

typedef struct {
    unsigned rows;
    unsigned bad_rows;
    unsigned rejected; /* steps mht_step refused */
} ballreplay_stats_t;

/* Parses one CSV line into *in. Returns 1 on a data row, 0 on a header/blank line, -1 on a
 * malformed row. */
int ballreplay_parse(const char *line, mht_in_t *in);

/* Runs every row of `in` through a bank with `params` and writes the estimates to `out`. */
int ballreplay_run(FILE *in, FILE *out, const mht_params_t *params, ballreplay_stats_t *stats);

#endif /* BALLREPLAY_H */
