/*
 * klib.h - the kick library (report section 6.3, "a motion library where each kicking motion is
 * classified by its effects on the ball, mainly in terms of the mean angle and distance"): per
 * kick the mean and spread of the ball's direction and travel, as the robot measured them in
 * the kick lab (behavior/klab.h: section 6.1 angle, 6.2 distance).
 *
 * File (text, one kick a line; data/kicks/kicks.txt is the learned one):
 *
 *     # comment lines anywhere before `end`
 *     klib 1
 *     kick NAME ANGLE_CDEG ANGLE_SD_CDEG ANGLE_N DIST_MM DIST_SD_MM DIST_N
 *     ...
 *     end COUNT CRC
 *
 *   NAME         [a-z0-9_], 1..KLIB_NAME_MAX-1 chars; the HAL's five are forward, head_right,
 *                head_left, hard_head_right, hard_head_left (all five must be there); any other
 *                name is a kick this platform cannot run (kept, never chosen: hal_kick NONE)
 *   ANGLE_CDEG   the ball's direction from the robot's heading, centidegrees, + = to the
 *                robot's RIGHT (the report's convention, Fig. 4(b)); -18000..18000
 *   *_SD_*       sample standard deviations; *_N the trials they are from (0: not measured)
 *   DIST_MM      the ball's travel from where it lay at the kick to where it stopped
 *   COUNT        the number of kick lines (a truncated file is refused)
 *   CRC          CRC-32 (seg_crc32, zlib's) of every byte before the `end` line, 8 hex digits
 * Lines end with '\n' (also the last); only printable ASCII and single spaces between fields.
 *
 * Bad input is refused whole with a status and the line it was found on; the library the caller
 * holds is left as it was (the robot keeps its built-in defaults, klib_defaults: the report's
 * Fig. 4(b) means, spreads assumed).
 *
 * klib_acc_* turn trial values into a library entry (integer mean and sample deviation), and
 * klib_format writes a library in the file format: the kick lab's merge step runs them.
 */
#ifndef CMPACK_KLIB_H
#define CMPACK_KLIB_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "hal.h"

#define KLIB_VERSION 1
#define KLIB_MAX_KICKS 16
#define KLIB_NAME_MAX 16    /* bytes with the terminating 0 */
#define KLIB_MAX_BYTES 4096 /* a larger file is refused */
#define KLIB_MAX_DIST_MM 20000
#define KLIB_MAX_N 100000        /* trials a file may claim per value */
#define KLIB_ACC_MAX_N 4096      /* values an accumulator takes */
#define KLIB_ACC_MAX_ABS 1048576 /* |value| an accumulator takes (2^20: 1 km, or any angle) */

typedef enum {
    KLIB_OK = 0,
    KLIB_ERR_ARG,       /* null pointer, empty or longer than KLIB_MAX_BYTES */
    KLIB_ERR_CHAR,      /* a byte other than printable ASCII or '\n' */
    KLIB_ERR_HEADER,    /* the first line that is not a comment is not `klib N` */
    KLIB_ERR_VERSION,   /* `klib N` with N != KLIB_VERSION */
    KLIB_ERR_SYNTAX,    /* a line that is none of comment / kick / end, or a malformed field */
    KLIB_ERR_RANGE,     /* a number out of its range */
    KLIB_ERR_DUPLICATE, /* the same kick name twice */
    KLIB_ERR_FULL,      /* more than KLIB_MAX_KICKS kicks */
    KLIB_ERR_TRUNCATED, /* no `end` line, or COUNT differs from the kick lines read */
    KLIB_ERR_CRC,       /* CRC mismatch: corrupt */
    KLIB_ERR_TRAILING,  /* bytes after the `end` line */
    KLIB_ERR_MISSING,   /* one of the HAL's kicks is not in the file */
    KLIB_ERR_SPACE,     /* klib_format: the buffer is too small */
} klib_status_t;

typedef struct {
    char name[KLIB_NAME_MAX];
    hal_kick_t kick;          /* the HAL kick of that name, HAL_KICK_NONE for others */
    int32_t angle_right_cdeg; /* file units: + = to the robot's right */
    int32_t angle_sd_cdeg;
    int32_t angle_n;
    int32_t dist_mm;
    int32_t dist_sd_mm;
    int32_t dist_n;
} klib_entry_t;

typedef struct {
    uint32_t count;
    klib_entry_t kicks[KLIB_MAX_KICKS];
} klib_t;

/* Where a refusal was found: the 1-based line (0: the file as a whole). */
typedef struct {
    klib_status_t status;
    uint32_t line;
} klib_result_t;

/* The built-in library: the report's Fig. 4(b) means; spreads assumed (8 / 10 deg, 15 %). */
void klib_defaults(klib_t *lib);
/* Parses a library file into *lib; on any refusal *lib is untouched. */
klib_result_t klib_parse(klib_t *lib, const uint8_t *bytes, size_t len);
/* The entry of a HAL kick (NULL when absent). */
const klib_entry_t *klib_find(const klib_t *lib, hal_kick_t kick);
/* The entry's mean direction as a firmware angle: bam, counter-clockwise positive. */
int32_t klib_angle_bam(const klib_entry_t *e);
/* The HAL's name of a kick ("forward" ...), NULL for NONE or out of range. */
const char *klib_kick_name(hal_kick_t kick);

/* Mean and sample deviation of integer trial values (mm or centidegrees), exact sums. */
typedef struct {
    int32_t n;
    int64_t sum;
    int64_t sum_d;   /* of value - first value (keeps the squares small) */
    uint64_t sum_sq; /* of (value - first value)^2: < 2^42 each, < 2^54 in all */
    int32_t first;
    bool overflow; /* a value was refused: more than KLIB_ACC_MAX_N, or |v| > KLIB_ACC_MAX_ABS */
} klib_acc_t;

void klib_acc_init(klib_acc_t *a);
/* Adds one value; false (and the accumulator unchanged, overflow set) past its capacity. */
bool klib_acc_add(klib_acc_t *a, int32_t v);
/* Rounded mean and sample deviation (n - 1; 0 for n < 2). false when empty or overflowed. */
bool klib_acc_result(const klib_acc_t *a, int32_t *mean, int32_t *sd);

/* Writes the library in the file format (with its CRC) into buf: KLIB_OK and *len, or
 * KLIB_ERR_SPACE / KLIB_ERR_ARG / KLIB_ERR_RANGE (a value the parser would refuse). */
klib_status_t klib_format(const klib_t *lib, const char *comment, char *buf, size_t cap, size_t *len);

#endif /* CMPACK_KLIB_H */
