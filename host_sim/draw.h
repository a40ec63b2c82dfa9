/*
 * draw.h - pictures with cairo: the top-down field (walls, goals, beacons, lines, robots with
 * headings, each robot's belief as an outline, the ball) above every robot's camera image
 * beside its colour-class image; and labelled training examples as PGM files.
 */
#ifndef HOST_SIM_DRAW_H
#define HOST_SIM_DRAW_H

#include "sim.h"

/* Writes one PNG sheet; returns 0 or -1. */
int draw_sheet_png(const sim_t *s, const char *path);

/* Training pair for robot i: NAME_yuv.pgm (P5, W x 3H: Y rows, then U, then V) and
 * NAME_label.pgm (P5, W x H colour-class ids, 255 = unlabelled). Returns 0 or -1. */
int draw_write_training(const sim_t *s, int i, const char *name);

#endif /* HOST_SIM_DRAW_H */
