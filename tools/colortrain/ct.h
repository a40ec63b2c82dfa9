/*
 * ct.h - the colour-table trainer (team report 2.1, "Segmentation"): labelled examples
 * spread through YUV space with geometric decay 0.5 per step of Manhattan distance in cells,
 * then each cell labelled with the class whose share of the cell's weight exceeds its
 * confidence threshold. Also the table file (firmware/vision/seg.h) and Tekkotsu's formats.
 *
 * The spread: the weight of class c in cell x is W_c(x) = sum over examples e of class c of
 * w_c * 0.5^(|dy| + |du| + |dv|). The kernel is a product over the three axes, so it is
 * three 1-D passes; along one axis g(i) = sum_j f(j) 0.5^|i-j| = a(i) + b(i) - f(i) with the
 * forward sweep a(i) = f(i) + 0.5 a(i-1) and the backward sweep b(i) = f(i) + 0.5 b(i+1).
 * After the fill stage (adding each example to its cell), six sweeps over the table give the
 * exact sums: cost O(cells x classes), independent of the number of examples.
 *
 * Colour file (data/colors.txt): Tekkotsu's syntax `id (r g b) "name" min_area merge` and two
 * extra columns of ours: example_weight confidence_threshold. `#` starts a comment.
 */
#ifndef CMPACK_COLORTRAIN_CT_H
#define CMPACK_COLORTRAIN_CT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "vision/seg.h"

#define CT_NY 16
#define CT_NU 64
#define CT_NV 64
#define CT_CELLS (CT_NY * CT_NU * CT_NV)

typedef struct {
    uint8_t id;
    uint8_t r, g, b;
    char name[SEG_NAME_LEN];
    int min_area;
    double merge;
    double weight;     /* example weight */
    double confidence; /* share of the cell's weight needed to label it */
} ct_color_t;

typedef struct {
    size_t count; /* ids are 0..count-1, every one present */
    ct_color_t colors[SEG_MAX_CLASSES];
} ct_colors_t;

/* Parse a colour file's text. Returns false (and a message in err) on a malformed line,
 * duplicate or missing ids, or too many classes. */
bool ct_colors_parse(const char *text, ct_colors_t *out, char *err, size_t err_len);
/* Write the colour file text into buf; returns the length (0 if it does not fit). */
size_t ct_colors_format(const ct_colors_t *c, char *buf, size_t cap);

typedef struct {
    size_t classes;
    double *w; /* classes * CT_CELLS, class-major: w[c * CT_CELLS + cell] */
} ct_trainer_t;

bool ct_trainer_init(ct_trainer_t *t, size_t classes);
void ct_trainer_free(ct_trainer_t *t);
/* Fill stage: add one example pixel (weight in the pixel's cell). Ignores cls >= classes. */
void ct_trainer_add(ct_trainer_t *t, uint8_t y, uint8_t u, uint8_t v, uint8_t cls, double weight);
/* Add every labelled pixel of an image (labels >= classes, e.g. 255, are skipped). */
void ct_trainer_add_image(ct_trainer_t *t, const ct_colors_t *colors, const uint8_t *y, const uint8_t *u,
                          const uint8_t *v, const uint8_t *labels, size_t n);
/* The six sweeps: afterwards w holds the decayed sums. */
void ct_trainer_spread(ct_trainer_t *t);
/* Label the cells: among the classes whose share of the cell's total weight exceeds their
 * confidence threshold, the one with the largest share; 0 (unknown) if none. */
void ct_trainer_label(const ct_trainer_t *t, const ct_colors_t *colors, uint8_t *cells);

/* The table file of seg.h; returns the byte count written (0 if cap is too small). */
size_t ct_table_write(const ct_colors_t *colors, const uint8_t *cells, uint8_t *buf, size_t cap);

/* Tekkotsu threshold map. The order of our cells is that of `YUV'8`. */
typedef enum { CT_TMAP_YUVP8 = 0 /* YUV'8 */, CT_TMAP_YUV8 = 1 /* YUV8, U and V swapped */ } ct_tmap_kind_t;
/* Parse a TMAP file as Tekkotsu's LoadThresholdFile does for a 16x64x64 map: magic line whose
 * first four characters are TMAP, a type line exactly "YUV'8" or "YUV8", a size line of three
 * integers (Y U V for YUV'8, Y V U for YUV8), then the cells (extra bytes ignored). The cells
 * come out in our order, raw (no class check; ct_tmap_to_classes does Tekkotsu's
 * CheckTMapColors). Returns false on any mismatch or a short file. */
bool ct_tmap_parse(const uint8_t *bytes, size_t len, uint8_t *cells, ct_tmap_kind_t *kind);
/* Write a TMAP file (buf needs CT_CELLS + 32 bytes); returns the length. */
size_t ct_tmap_write(const uint8_t *cells, ct_tmap_kind_t kind, uint8_t *buf, size_t cap);
/* Cells >= classes become default_id (Tekkotsu's CheckTMapColors); returns how many. */
size_t ct_tmap_to_classes(uint8_t *cells, size_t classes, uint8_t default_id);

#endif /* CMPACK_COLORTRAIN_CT_H */
