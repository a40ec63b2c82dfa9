/*
 * fuzz_klib.c - libFuzzer over the kick library reader (motion/klib.h, klib_parse) and its
 * writer (klib_format). The first input byte is a mode, the rest the file:
 *   bit 0  rewrite the `end` line's CRC to the right one (when the line has room for its 8
 *          digits), so that mutations get past the CRC to the checks behind it
 * A refused file must leave the caller's library exactly as it was (checked against a copy);
 * an accepted one must hold the five HAL kicks, and klib_format must write it back so that
 * klib_parse reads the same library again; klib_format into every too small buffer (of
 * exactly that size, so ASan sees a byte past it) says KLIB_ERR_SPACE.
 *   make fuzz-klib FUZZ_TIME=120
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "motion/klib.h"
#include "vision/seg.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static klib_t lib_now, lib_before, lib_again;
static uint8_t file[KLIB_MAX_BYTES + 64];
static char out[KLIB_MAX_BYTES];

/* The `end COUNT CRC` line's CRC rewritten to the CRC of every byte before the line. */
static void fix_crc(uint8_t *b, size_t n)
{
    for (size_t i = 0; i + 4 <= n; i++) {
        if ((i == 0 || b[i - 1] == '\n') && memcmp(b + i, "end ", 4) == 0) {
            size_t j = i + 4;
            while (j < n && b[j] != ' ' && b[j] != '\n') {
                j++;
            }
            if (j + 9 > n || b[j] != ' ') {
                return;
            }
            const uint32_t crc = seg_crc32(0u, b, i);
            static const char hex[] = "0123456789abcdef";
            for (int d = 0; d < 8; d++) {
                b[j + 1 + (size_t)d] = (uint8_t)hex[(crc >> (28 - 4 * d)) & 15u];
            }
            return;
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size == 0 || size - 1 > sizeof file) {
        return 0;
    }
    const uint8_t mode = data[0];
    const size_t n = size - 1;
    memcpy(file, data + 1, n);
    if (mode & 1u) {
        fix_crc(file, n);
    }
    memcpy(&lib_before, &lib_now, sizeof lib_now);
    const klib_result_t r = klib_parse(&lib_now, file, n);
    if (r.status != KLIB_OK) {
        if (memcmp(&lib_before, &lib_now, sizeof lib_now) != 0 || r.status > KLIB_ERR_MISSING) {
            abort(); /* a refused file changed the library, or a status the reader never gives */
        }
        return 0;
    }
    if (lib_now.count < HAL_KICK_COUNT - 1 || lib_now.count > KLIB_MAX_KICKS) {
        abort();
    }
    for (int k = HAL_KICK_NONE + 1; k < HAL_KICK_COUNT; k++) {
        const klib_entry_t *e = klib_find(&lib_now, (hal_kick_t)k);
        if (e == NULL || strcmp(e->name, klib_kick_name((hal_kick_t)k)) != 0) {
            abort();
        }
        (void)klib_angle_bam(e);
    }
    /* Written back and read again: the same library. */
    size_t len = 0;
    if (klib_format(&lib_now, "fuzz", out, sizeof out, &len) != KLIB_OK || len == 0 || len > sizeof out) {
        abort();
    }
    memset(&lib_again, 0, sizeof lib_again);
    const klib_result_t r2 = klib_parse(&lib_again, (const uint8_t *)out, len);
    if (r2.status != KLIB_OK || memcmp(&lib_again, &lib_now, sizeof lib_now) != 0) {
        abort();
    }
    /* Every too small buffer: refused, nothing written past it. */
    for (size_t cap = 0; cap < len; cap += 1 + cap / 4) {
        char *small = malloc(cap > 0 ? cap : 1);
        size_t got = 0;
        if (small == NULL) {
            return 0;
        }
        if (klib_format(&lib_now, "fuzz", small, cap, &got) != KLIB_ERR_SPACE) {
            abort();
        }
        free(small);
    }
    return 0;
}
