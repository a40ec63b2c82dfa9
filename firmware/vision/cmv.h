/*
 * cmv.h - run-length encoding and connected regions of a class image (CMVision: Bruce, Balch,
 * Veloso, "Fast and inexpensive color image segmentation for interactive robots", IROS 2000;
 * team report 2, "low level vision").
 *
 * Needs:    a class image (seg.h ids, row-major, width == stride) of at most CMV_MAX_WIDTH x
 *           CMV_MAX_HEIGHT.
 * Provides: runs (maximal horizontal segments of one class), regions per class (4-connected
 *           unions of runs: runs on adjacent rows that share a column), each with area, bounding
 *           box and centroid, sorted by class, then by area (largest first).
 * Params:   cmv_params_t: which classes form regions (the rest are skipped: floor and unknown
 *           by default, their runs are never stored) and a minimum area per class (smaller
 *           regions are noise, dropped and counted, CMVision's min_area).
 *
 * Capacities and overflow (defined behaviour, tested):
 * - Runs: at most CMV_MAX_RUNS. When full, the rest of the frame's runs are not stored
 *   (regions are built from the runs stored so far: the image's top part), runs_overflow is set
 *   and runs_dropped counts the runs that did not fit.
 * - Regions: at most CMV_MAX_REGIONS. When more regions pass the area filter, the largest ones
 *   are kept (ties: the one whose first run comes first in raster order), regions_overflow is
 *   set and regions_dropped counts the others.
 * Algorithm: RLE per row, looking only for runs of region classes: when the non-region classes
 * include 0 .. 2^j - 1 (default: unknown and floor), words of 4 class bytes with no bit >= j
 * set are skipped whole, and equal spans of a run are crossed a word at a time (XOR with the
 * byte-replicated class); any base alignment and width work (bytes up to the next word);
 * union-find over runs (union by lower index, path compression), each
 * run merged with the overlapping same-class runs of the row above by a two-pointer sweep;
 * then per-root area, region selection, and one pass accumulating box and centroid sums.
 */
#ifndef CMPACK_VISION_CMV_H
#define CMPACK_VISION_CMV_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "vision/seg.h"

#define CMV_MAX_WIDTH 208
#define CMV_MAX_HEIGHT 160
#define CMV_MAX_RUNS 8192
#define CMV_MAX_REGIONS 256

typedef enum {
    CMV_OK = 0,
    CMV_ERR_ARG, /* null pointer, zero or too large dimensions: state unchanged */
} cmv_status_t;

typedef struct {
    uint16_t x0, x1; /* first and last column, inclusive */
    uint16_t y;
    uint8_t cls;
    uint8_t pad;
} cmv_run_t;

typedef struct {
    uint8_t cls;
    uint32_t area_px;
    uint16_t x_min, x_max, y_min, y_max; /* inclusive bounding box, pixel indices */
    int32_t cen_x_q16, cen_y_q16;        /* mean column / row index of its pixels, Q16 */
    uint16_t first_run;                  /* index of its first run in raster order */
} cmv_region_t;

typedef struct {
    uint32_t region_class_mask; /* bit c set: class c forms regions */
    uint32_t min_area_px[SEG_MAX_CLASSES];
} cmv_params_t;

typedef struct {
    cmv_params_t params;
    cmv_run_t runs[CMV_MAX_RUNS];
    uint16_t parent[CMV_MAX_RUNS];
    uint32_t area[CMV_MAX_RUNS];                              /* per root run: area of its region, pixels */
    uint16_t label[CMV_MAX_RUNS];                             /* per root run: region index + 1, 0 = none */
    uint32_t sum_x2[CMV_MAX_REGIONS], sum_y[CMV_MAX_REGIONS]; /* centroid sums */
    size_t run_count;
    cmv_region_t regions[CMV_MAX_REGIONS];
    size_t region_count;
    uint16_t class_first[SEG_MAX_CLASSES]; /* regions of class c: [first, first + count) */
    uint16_t class_count[SEG_MAX_CLASSES];
    bool runs_overflow, regions_overflow;
    uint32_t runs_dropped, regions_dropped, small_dropped;
} cmv_t;

/* Defaults: regions for classes 2..8 (white to blue), min area 1 pixel for all. */
void cmv_default_params(cmv_params_t *params);
void cmv_init(cmv_t *cmv, const cmv_params_t *params);

/* Runs and regions of one class image; replaces the previous frame's results. */
cmv_status_t cmv_update(cmv_t *cmv, const uint8_t *classes, uint16_t w, uint16_t h);

/* The i-th largest region of class c, or NULL. */
const cmv_region_t *cmv_region(const cmv_t *cmv, uint8_t cls, size_t i);

/* The first and last row region g (one of this frame's, from cmv_region) covers in column x: true
 * when it covers any. Its runs are read from its first one to its last row, so the cost is that of
 * the runs of every class in those rows. */
bool cmv_region_column(const cmv_t *cmv, const cmv_region_t *g, uint16_t x, uint16_t *y_first, uint16_t *y_last);

/* True when a run of a class in class_mask (bit c: class c; only classes that form runs, see
 * region_class_mask) covers a pixel of the box x0..x1, y0..y1 (inclusive). Binary search for the
 * first row, then the runs of the box's rows. */
bool cmv_box_has_class(const cmv_t *cmv, uint32_t class_mask, uint16_t x0, uint16_t x1, uint16_t y0, uint16_t y1);

/* Region g's last run in raster order (the last run of its lowest row), at the same cost. */
const cmv_run_t *cmv_region_last_run(const cmv_t *cmv, const cmv_region_t *g);

#endif /* CMPACK_VISION_CMV_H */
