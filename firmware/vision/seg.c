/*
 * seg.c - table loading and the per-pixel classification loop (see seg.h).
 */
#include "vision/seg.h"

#include <string.h>

/* CRC-32, reflected polynomial 0xEDB88320, four bits per step (a 16-entry table keeps it
 * small; loading happens once, not per frame). */
static const uint32_t seg_crc_nibble[16] = {
    0x00000000u, 0x1DB71064u, 0x3B6E20C8u, 0x26D930ACu, 0x76DC4190u, 0x6B6B51F4u, 0x4DB26158u, 0x5005713Cu,
    0xEDB88320u, 0xF00F9344u, 0xD6D6A3E8u, 0xCB61B38Cu, 0x9B64C2B0u, 0x86D3D2D4u, 0xA00AE278u, 0xBDBDF21Cu,
};

uint32_t seg_crc32(uint32_t crc, const uint8_t *bytes, size_t len)
{
    crc = ~crc;
    for (size_t i = 0; i < len; i++) {
        crc ^= bytes[i];
        crc = (crc >> 4) ^ seg_crc_nibble[crc & 15u];
        crc = (crc >> 4) ^ seg_crc_nibble[crc & 15u];
    }
    return ~crc;
}

void seg_table_init(seg_table_t *table)
{
    if (table == NULL) {
        return;
    }
    memset(table, 0, sizeof *table);
    table->class_count = SEG_CLASS_COUNT;
}

/* The magic, compared by hand: the robot image may use no libc beyond memcpy/memset/memmove. */
static bool seg_is_magic(const uint8_t *p) { return p[0] == 'C' && p[1] == 'M' && p[2] == 'V' && p[3] == 'T'; }

static uint32_t seg_rd_u16(const uint8_t *p) { return (uint32_t)p[0] | (uint32_t)p[1] << 8; }
static uint32_t seg_rd_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

seg_status_t seg_table_load(seg_table_t *table, const uint8_t *bytes, size_t len)
{
    if (table == NULL || bytes == NULL) {
        return SEG_ERR_ARG;
    }
    if (len < SEG_FILE_HEADER_BYTES) {
        return len >= 4u && !seg_is_magic(bytes) ? SEG_ERR_MAGIC : SEG_ERR_TRUNCATED;
    }
    if (!seg_is_magic(bytes)) {
        return SEG_ERR_MAGIC;
    }
    if (seg_rd_u16(bytes + 4) != SEG_FILE_VERSION) {
        return SEG_ERR_VERSION;
    }
    unsigned n = bytes[9];
    if (bytes[6] != SEG_Y_BITS || bytes[7] != SEG_U_BITS || bytes[8] != SEG_V_BITS || n == 0u || n > SEG_MAX_CLASSES) {
        return SEG_ERR_DIMS;
    }
    size_t total = SEG_FILE_BYTES(n);
    if (len < total) {
        return SEG_ERR_TRUNCATED;
    }
    if (seg_crc32(0u, bytes, total - 4u) != seg_rd_u32(bytes + total - 4u)) {
        return SEG_ERR_CRC;
    }
    const uint8_t *names = bytes + SEG_FILE_HEADER_BYTES;
    const uint8_t *cells = names + SEG_NAME_LEN * (size_t)n;
    for (uint32_t i = 0; i < SEG_TABLE_CELLS; i++) {
        if (cells[i] >= n) {
            return SEG_ERR_CELL;
        }
    }
    /* Everything checked: now, and only now, change the table. */
    memcpy(table->cells, cells, SEG_TABLE_CELLS);
    memset(table->names, 0, sizeof table->names);
    for (unsigned c = 0; c < n; c++) {
        memcpy(table->names[c], names + SEG_NAME_LEN * c, SEG_NAME_LEN - 1u);
    }
    table->class_count = (uint8_t)n;
    table->loaded = true;
    return SEG_OK;
}

static void seg_row_bytes(const uint8_t *lut, const uint8_t *y, const uint8_t *u, const uint8_t *v, uint16_t w,
                          uint8_t *out)
{
    for (uint16_t c = 0; c < w; c++) {
        out[c] = lut[seg_index(y[c], u[c], v[c])];
    }
}

/*
 * The word loop. Per 4 pixels: three word loads, then the two 16-bit lanes of `ev` hold the
 * indices of pixels 0 and 2, the lanes of `od` those of pixels 1 and 3, built with shifts and
 * masks that act on both lanes at once (SIMD within a register):
 *   Y bits 4..7 of byte k go to bits 12..15 of the lane, U bits 2..7 to 6..11, V bits 2..7 to
 *   0..5. Little-endian byte order (mipsel, x86); other orders take the byte loop.
 * 15 ALU ops build 4 indices, then each pixel is lane extract + add + lbu + sb: ~9.5 instr
 * per pixel on mips4, which has no bit-field extract (measured: tests/bench/bench_vision.c).
 */
/* Word reads of byte planes: may_alias tells gcc these loads may read uint8_t objects. */
typedef uint32_t seg_word_t __attribute__((may_alias));

/* Four pixels from three words: see the comment above. */
#define SEG_QUAD(wy, wu, wv, o)                                                         \
    do {                                                                                \
        uint32_t ev_ = (((wy) << 8) & m_y) | (((wu) << 4) & m_u) | (((wv) >> 2) & m_v); \
        uint32_t od_ = ((wy)&m_y) | (((wu) >> 4) & m_u) | (((wv) >> 10) & m_v);         \
        (o)[0] = lut[ev_ & 0xFFFFu];                                                    \
        (o)[1] = lut[od_ & 0xFFFFu];                                                    \
        (o)[2] = lut[ev_ >> 16];                                                        \
        (o)[3] = lut[od_ >> 16];                                                        \
    } while (0)

/* n16 blocks of 16 pixels; pointer-bumping loop so the overhead is 4 adds and a branch per
 * 16 pixels (mips4 has no register+register addressing for integer loads). */
static void seg_run_words(const uint8_t *lut, const seg_word_t *y, const seg_word_t *u, const seg_word_t *v, size_t n16,
                          uint8_t *out)
{
    const uint32_t m_y = 0xF000F000u, m_u = 0x0FC00FC0u, m_v = 0x003F003Fu;
    const seg_word_t *end = y + 4u * n16;
    while (y != end) {
        SEG_QUAD(y[0], u[0], v[0], out);
        SEG_QUAD(y[1], u[1], v[1], out + 4);
        SEG_QUAD(y[2], u[2], v[2], out + 8);
        SEG_QUAD(y[3], u[3], v[3], out + 12);
        y += 4;
        u += 4;
        v += 4;
        out += 16;
    }
}

seg_status_t seg_classify(const seg_table_t *table, const uint8_t *y, const uint8_t *u, const uint8_t *v, uint16_t w,
                          uint16_t h, uint16_t stride, uint8_t *out)
{
    if (table == NULL || y == NULL || u == NULL || v == NULL || out == NULL || w == 0u || h == 0u || stride < w) {
        return SEG_ERR_ARG;
    }
    const uint8_t *lut = table->cells;
    bool words = false;
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    uintptr_t align = (uintptr_t)y | (uintptr_t)u | (uintptr_t)v | (uintptr_t)out | stride;
    words = (align & 3u) == 0u;
#endif
    size_t n = (size_t)w * h;
    if (words && stride == w && n % 16u == 0u) {
        /* Contiguous planes (the camera's case): the frame is one long row. */
        seg_run_words(lut, (const seg_word_t *)(const void *)y, (const seg_word_t *)(const void *)u,
                      (const seg_word_t *)(const void *)v, n / 16u, out);
        return SEG_OK;
    }
    for (uint16_t r = 0; r < h; r++) {
        size_t in_off = (size_t)r * stride;
        uint8_t *o = out + (size_t)r * w;
        size_t head = words && (w % 4u) == 0u ? (size_t)w / 16u : 0u;
        if (head != 0u) {
            /* Alignment was checked above: stride and w are multiples of 4. */
            seg_run_words(lut, (const seg_word_t *)(const void *)(y + in_off),
                          (const seg_word_t *)(const void *)(u + in_off),
                          (const seg_word_t *)(const void *)(v + in_off), head, o);
        }
        size_t done = head * 16u;
        seg_row_bytes(lut, y + in_off + done, u + in_off + done, v + in_off + done, (uint16_t)(w - done), o + done);
    }
    return SEG_OK;
}
