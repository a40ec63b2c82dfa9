/*
 * pgm.h - labelled colour examples as PGM pairs (README.md beside this file).
 *
 *   NAME_yuv.pgm    binary PGM (P5), width W, height 3*H, maxval 255: the H rows of the Y
 *                   plane, then the H rows of U, then the H rows of V.
 *   NAME_label.pgm  P5, W x H, maxval 255: one class id per pixel (data/colors.txt);
 *                   255 (PGM_UNLABELLED) = not labelled, ignored by the trainer.
 * Comments (`#` to end of line) are allowed in the header, as in netpbm.
 */
#ifndef CMPACK_COLORTRAIN_PGM_H
#define CMPACK_COLORTRAIN_PGM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define PGM_UNLABELLED 255u
#define PGM_MAX_DIM 4096u

typedef struct {
    uint16_t width, height; /* of one plane */
    uint8_t *y, *u, *v;     /* width * height each (malloc'd, pgm_example_free) */
    uint8_t *label;         /* width * height */
} pgm_example_t;

/* Parse a P5 image from bytes; *pixels points into `bytes`. Returns false on a malformed
 * header, maxval other than 255 or truncation. */
bool pgm_parse(const uint8_t *bytes, size_t len, uint16_t *w, uint16_t *h, const uint8_t **pixels);

/* Read a whole file into a malloc'd buffer (NULL on failure). */
uint8_t *pgm_read_file(const char *path, size_t *len);

/* Write one example pair: `name` is the path prefix (NAME_yuv.pgm, NAME_label.pgm are written).
 * Planes are `stride` bytes per row; labels are w bytes per row. Returns false on I/O errors. */
bool pgm_write_yuv_example(const char *name, uint16_t w, uint16_t h, const uint8_t *y, const uint8_t *u,
                           const uint8_t *v, uint16_t stride, const uint8_t *labels);

/* Read a pair written as above; false if either file is missing or malformed or the sizes
 * disagree. */
bool pgm_read_yuv_example(const char *name, pgm_example_t *ex);
void pgm_example_free(pgm_example_t *ex);

#endif /* CMPACK_COLORTRAIN_PGM_H */
