/*
 * wl_genes.h - the GA's genome: the forward-gait walk parameters as numbers in [0, 1], mapped
 * linearly onto ranges around the ERS-7's workspace. Left and right legs are mirrored (one gene
 * set per leg pair), the sideways velocity components are 0 (a forward gait), the neutral y and
 * the speed limits stay at the walk engine's defaults. Also reads and writes the text parameter
 * file (`key value` lines) that the simulator and `walklab-trial --params` read.
 */
#ifndef WL_GENES_H
#define WL_GENES_H

#include <stdio.h>

#include "motion/walk.h"

enum {
    WLG_PERIOD,
    WLG_HEIGHT,
    WLG_PITCH,
    WLG_HOP,
    WLG_VX,
    WLG_F_NX,
    WLG_F_LIFT,
    WLG_F_SWING,
    WLG_F_LVZ,
    WLG_F_DVZ,
    WLG_F_LVX,
    WLG_F_DVX,
    WLG_H_NX,
    WLG_H_LIFT,
    WLG_H_SWING,
    WLG_H_LVZ,
    WLG_H_DVZ,
    WLG_H_LVX,
    WLG_H_DVX,
    WLG_COUNT
};

typedef struct {
    const char *name;
    double lo, hi;
} wl_gene_range_t;

extern const wl_gene_range_t wl_gene_ranges[WLG_COUNT];

/* genes (each in [0, 1], clamped) -> walk params and the forward command. */
void wl_genes_to_params(const double *g, walk_params_t *p, int32_t *vx_cmd_mm_s);

/* The hand-tuned gait (walk_default_params commanded at 400 mm/s) as genes. */
void wl_hand_genes(double *g);

/* Writes / reads the parameter file: one `name value` line per gene, in physical units, plus
 * comment lines (#). Read returns 0, or -1 with a message on stderr. */
void wl_genes_write(FILE *f, const double *g);
int wl_genes_read(FILE *f, double *g);

#endif /* WL_GENES_H */
