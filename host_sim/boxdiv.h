/*
 * boxdiv.h - the renderer's box-blur divisions as multiplies (render.c's blurs; the exact
 * whole ranges are checked by tests/sim/test_box_div.c).
 */
#ifndef SIM_BOXDIV_H
#define SIM_BOXDIV_H

#include <assert.h>
#include <stdint.h>

/* Box blur of length n along the rows (horizontal) or the columns, in place: pixel `at` takes
 * the mean of the n pixels ending at at + n/2 (fewer at the start of a line; the last n/2
 * pixels keep their values), rounded: (sum + n/2) / n.
 *
 * The division is a multiply: y = sum + n/2 < 40 x 255 + 20 < 2^14 and, with s = ceil(log2 n),
 * L = 14 + s and m = ceil(2^L / n) (<= 2^15: fits 16 bits), floor(y m / 2^L) = floor(y / n)
 * exactly, as m n - 2^L < n gives y (m n - 2^L) < 2^14 n <= 2^L (Granlund and Montgomery,
 * "Division by invariant integers using multiplication", 1994, section 4). In 16-bit lanes
 * it is the high half of (4 y) m (pmulhuw) shifted right by s (tests/sim/test_box_div.c
 * checks every n <= 40 against every window sum, and the head divisions likewise). */
typedef struct {
    uint16_t m, half;
    int shift, n;
} box_div_t;

/* (Made by the caller of the blurs: where gcc can see the range of m it widens the multiply
 * to 32 bits instead of taking its high half, pmulhuw, and the loop is twice as long.) */
static inline box_div_t box_div_init(int n)
{
    int s = 0;
    while ((1 << s) < n) {
        s++;
    }
    assert(n >= 2 && n <= 40);
    const uint32_t l2 = 1u << (14 + s);
    return (box_div_t){(uint16_t)((l2 + (uint32_t)n - 1u) / (uint32_t)n), (uint16_t)(n / 2), s, n};
}

/* floor(y / n): hi = floor(4 y m / 2^16), then hi >> s; s is passed as a constant where the
 * loops are (a shift by a variable count would widen the lanes to 32 bits). */
static inline uint8_t box_div(box_div_t dv, uint16_t sum, int s)
{
    const uint16_t y4 = (uint16_t)((uint16_t)(sum + dv.half) << 2);
    const uint16_t hi = (uint16_t)(((uint32_t)y4 * dv.m) >> 16);
    return (uint8_t)(hi >> s);
}

/* The first pixels of a row divide by their own counts c = at + n/2 + 1 < 40: in 32-bit lanes
 * with one L = 19 for all, m_c = ceil(2^19 / c): y < 255.5 c, so y (m_c c - 2^19) < 255.5 c^2
 * < 2^19 (exact, as above) and y m_c < 2^32. */
#define BLUR_HEAD_L 19
static inline uint32_t box_head_m(int c) { return ((1u << BLUR_HEAD_L) + (uint32_t)c - 1u) / (uint32_t)c; }

#endif /* SIM_BOXDIV_H */
