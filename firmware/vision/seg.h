/*
 * seg.h - colour segmentation: one table lookup per pixel (team report 2.1, "Segmentation";
 * CMVision's threshold map).
 *
 * Needs:    a trained colour table (bytes of a table file, tools/colortrain writes them) and a
 *           YUV frame (hal_camera_frame_t planes).
 * Provides: seg_table_t (the loaded 16 x 64 x 64 threshold map) and a class image, one class id
 *           per pixel, row-major, width == stride.
 * Params:   none beyond the table.
 *
 * Table index (report: "4 bits of Y and 6 bits of U and V make a 16 bit index"):
 *     index = (Y >> 4) << 12 | (U >> 2) << 6 | (V >> 2)        (Y slowest, V fastest)
 * which is the cell order of Tekkotsu's `YUV'8` threshold maps, so a TMAP cell array is a table.
 *
 * Table file (all integers little-endian; tools/colortrain/README.md has the same description):
 *     off  size
 *       0     4  magic "CMVT"
 *       4     2  format version, SEG_FILE_VERSION
 *       6     1  Y bits (4)    7  1  U bits (6)    8  1  V bits (6)
 *       9     1  class count n (1..SEG_MAX_CLASSES)
 *      10     2  reserved, 0
 *      12  16*n  class names, NUL-padded, at most 15 characters each
 *       .  65536 cells, one class id (< n) per cell, in index order above
 *       .     4  CRC-32 (IEEE 802.3, reflected, init and xorout 0xFFFFFFFF, as zlib's crc32())
 *                of every byte before it
 * seg_table_load() checks all of it; on any error the table is left exactly as it was.
 */
#ifndef CMPACK_VISION_SEG_H
#define CMPACK_VISION_SEG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* Colour classes (shared with data/colors.txt, the simulator and the trainer). */
typedef enum {
    SEG_UNKNOWN = 0, /* not floor, not any object colour: obstacles of unknown colour */
    SEG_FLOOR = 1,   /* green carpet */
    SEG_WHITE = 2,   /* lines, walls, beacon bases */
    SEG_ORANGE = 3,  /* ball */
    SEG_CYAN = 4,    /* sky-blue goal and beacon colour */
    SEG_YELLOW = 5,  /* yellow goal and beacon colour */
    SEG_PINK = 6,    /* beacon colour */
    SEG_RED = 7,     /* red uniform */
    SEG_BLUE = 8,    /* blue uniform */
    SEG_CLASS_COUNT = 9
} seg_class_t;

#define SEG_MAX_CLASSES 16 /* a table file may name up to this many classes */
#define SEG_NAME_LEN 16    /* bytes per class name in the file, NUL-padded */

#define SEG_Y_BITS 4
#define SEG_U_BITS 6
#define SEG_V_BITS 6
#define SEG_TABLE_CELLS 65536u /* 16 * 64 * 64 */

#define SEG_FILE_VERSION 1u
#define SEG_FILE_HEADER_BYTES 12u
#define SEG_FILE_BYTES(n) (SEG_FILE_HEADER_BYTES + SEG_NAME_LEN * (size_t)(n) + SEG_TABLE_CELLS + 4u)

/* Cell index of a YUV triple (see the header comment). */
static inline uint32_t seg_index(uint8_t y, uint8_t u, uint8_t v)
{
    return ((uint32_t)y >> 4) << 12 | ((uint32_t)u >> 2) << 6 | ((uint32_t)v >> 2);
}

typedef enum {
    SEG_OK = 0,
    SEG_ERR_ARG,       /* null pointer or bad size */
    SEG_ERR_MAGIC,     /* not a table file */
    SEG_ERR_VERSION,   /* a format version this firmware does not read */
    SEG_ERR_DIMS,      /* Y/U/V bits other than 4/6/6, or a class count out of range */
    SEG_ERR_TRUNCATED, /* fewer bytes than the header announces */
    SEG_ERR_CRC,       /* checksum mismatch */
    SEG_ERR_CELL,      /* a cell holds a class id >= class count */
} seg_status_t;

typedef struct {
    uint8_t cells[SEG_TABLE_CELLS]; /* class id per cell; 64 KB, first so it stays aligned */
    uint8_t class_count;
    char names[SEG_MAX_CLASSES][SEG_NAME_LEN];
    bool loaded;
} seg_table_t;

/* An empty table: every cell SEG_UNKNOWN, class_count SEG_CLASS_COUNT, loaded = false. */
void seg_table_init(seg_table_t *table);

/* Load a table file from bytes (len may exceed the file; the rest is ignored). */
seg_status_t seg_table_load(seg_table_t *table, const uint8_t *bytes, size_t len);

/* CRC-32 as used by the table file; `crc` is the running value, start with 0. */
uint32_t seg_crc32(uint32_t crc, const uint8_t *bytes, size_t len);

/*
 * Classify a w x h image: out[r * w + c] = cells[seg_index(y, u, v)] of that pixel. The planes
 * are `stride` bytes per row. When w is a multiple of 8, the planes, `out` and the stride are
 * 4-byte aligned (the camera frame always is), a word-at-a-time loop runs; otherwise a byte
 * loop does; both give identical output. Returns SEG_ERR_ARG (nothing written) on null
 * pointers, w or h of 0, or stride < w.
 */
seg_status_t seg_classify(const seg_table_t *table, const uint8_t *y, const uint8_t *u, const uint8_t *v, uint16_t w,
                          uint16_t h, uint16_t stride, uint8_t *out);

#endif /* CMPACK_VISION_SEG_H */
