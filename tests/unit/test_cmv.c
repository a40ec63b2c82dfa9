/*
 * test_cmv.c - runs and regions (firmware/vision/cmv.c) against a flood-fill reference
 * (4-connected BFS over pixels, written here) on random and drawn class images, and the
 * overflow rules of cmv.h.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "vision/cmv.h"

#define W 208
#define H 160

static uint32_t rnd(uint32_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 17;
    *s ^= *s << 5;
    return *s;
}

typedef struct {
    uint8_t cls;
    uint32_t area;
    int x0, x1, y0, y1;
    double cx, cy;
    int first; /* raster index of its first pixel */
} ref_region_t;

static uint8_t img[W * H];
static int32_t seen[W * H];
static int queue[W * H];
static ref_region_t refs[W * H];
static cmv_t cmv;

/* Flood fill every 4-connected component of the classes in mask. */
static size_t flood(uint16_t w, uint16_t h, uint32_t mask)
{
    size_t n = 0;
    memset(seen, 0, sizeof seen);
    for (int i = 0; i < w * h; i++) {
        if (seen[i] || !((mask >> img[i]) & 1u)) {
            continue;
        }
        ref_region_t *r = &refs[n++];
        memset(r, 0, sizeof *r);
        r->cls = img[i];
        r->x0 = r->y0 = 1 << 30;
        r->x1 = r->y1 = -1;
        r->first = i;
        double sx = 0, sy = 0;
        int qh = 0, qt = 0;
        queue[qt++] = i;
        seen[i] = 1;
        while (qh < qt) {
            int p = queue[qh++], x = p % w, y = p / w;
            r->area++;
            sx += x;
            sy += y;
            r->x0 = x < r->x0 ? x : r->x0;
            r->x1 = x > r->x1 ? x : r->x1;
            r->y0 = y < r->y0 ? y : r->y0;
            r->y1 = y > r->y1 ? y : r->y1;
            int nb[4] = {x > 0 ? p - 1 : -1, x < w - 1 ? p + 1 : -1, y > 0 ? p - w : -1, y < h - 1 ? p + w : -1};
            for (int k = 0; k < 4; k++) {
                if (nb[k] >= 0 && !seen[nb[k]] && img[nb[k]] == r->cls) {
                    seen[nb[k]] = 1;
                    queue[qt++] = nb[k];
                }
            }
        }
        r->cx = sx / r->area;
        r->cy = sy / r->area;
    }
    return n;
}

static int ref_cmp(const void *a, const void *b)
{
    const ref_region_t *p = a, *q = b;
    if (p->cls != q->cls) {
        return p->cls < q->cls ? -1 : 1;
    }
    if (p->area != q->area) {
        return p->area > q->area ? -1 : 1;
    }
    return p->first < q->first ? -1 : (p->first > q->first);
}

static void compare(size_t nref)
{
    qsort(refs, nref, sizeof refs[0], ref_cmp);
    assert_int_equal(cmv.region_count, nref);
    for (size_t k = 0; k < nref; k++) {
        const cmv_region_t *g = &cmv.regions[k];
        const ref_region_t *r = &refs[k];
        assert_int_equal(g->cls, r->cls);
        assert_int_equal(g->area_px, r->area);
        assert_int_equal(g->x_min, r->x0);
        assert_int_equal(g->x_max, r->x1);
        assert_int_equal(g->y_min, r->y0);
        assert_int_equal(g->y_max, r->y1);
        assert_true(fabs(g->cen_x_q16 / 65536.0 - r->cx) <= 0.5 / 65536.0 + 1e-9);
        assert_true(fabs(g->cen_y_q16 / 65536.0 - r->cy) <= 0.5 / 65536.0 + 1e-9);
    }
}

/* n blocks of random size (up to max_w x max_h) and class over a floor background: many shapes,
 * touching. */
static void draw_blocks(uint32_t *s, int n, uint32_t max_w, uint32_t max_h)
{
    memset(img, SEG_FLOOR, sizeof img);
    for (int b = 0; b < n; b++) {
        int x = (int)(rnd(s) % W), y = (int)(rnd(s) % H);
        int bw = 1 + (int)(rnd(s) % max_w), bh = 1 + (int)(rnd(s) % max_h);
        uint8_t c = (uint8_t)(rnd(s) % SEG_CLASS_COUNT);
        for (int yy = y; yy < y + bh && yy < H; yy++) {
            for (int xx = x; xx < x + bw && xx < W; xx++) {
                img[yy * W + xx] = c;
            }
        }
    }
}

static void test_random_blocky_images(void **state)
{
    (void)state;
    cmv_params_t p;
    cmv_default_params(&p);
    uint32_t s = 31u;
    for (int t = 0; t < 6; t++) {
        draw_blocks(&s, 110, 20, 12);
        /* salt noise */
        for (int k = 0; k < 60; k++) {
            img[rnd(&s) % (W * H)] = (uint8_t)(rnd(&s) % SEG_CLASS_COUNT);
        }
        cmv_init(&cmv, &p);
        assert_int_equal(cmv_update(&cmv, img, W, H), CMV_OK);
        assert_false(cmv.runs_overflow);
        assert_false(cmv.regions_overflow);
        compare(flood(W, H, p.region_class_mask));
    }
}

/* The word-skipping paths of the encoder: speckled floor/unknown carpet (runs every few pixels,
 * never stored) with short region runs, at every row width mod 4 and every base alignment, with
 * class bytes the table never produces (9..31), and region masks that make the skip test
 * coarser (lowest region class 4: classes 0..3 skipped a word at a time), disable it (class 0
 * forms regions) or skip everything (no region class). All against the flood fill. */
static uint8_t shifted[W * H + 8] __attribute__((aligned(4)));

static void test_speckle_alignment_and_masks(void **state)
{
    (void)state;
    static const uint32_t masks[] = {0x1FCu, 0x1F0u, 0x1FFu, 0x3u, 0x0u, 0xFFFFu};
    static const uint16_t widths[] = {W, 207, 206, 205, 13, 5, 3, 2, 1};
    uint32_t s = 77u;
    for (size_t mi = 0; mi < sizeof masks / sizeof masks[0]; mi++) {
        for (size_t wi = 0; wi < sizeof widths / sizeof widths[0]; wi++) {
            /* floor or unknown as regions: the speckle makes a region every few pixels, so
             * fewer rows keep them under CMV_MAX_REGIONS */
            uint16_t w = widths[wi], h = (uint16_t)(w < 16 ? 9 : (masks[mi] & 3u) ? 2 : 24);
            for (int i = 0; i < w * h; i++) {
                uint32_t r = rnd(&s) % 1000u;
                /* 65 % floor, 32.5 % unknown, the rest region classes and odd bytes, and long
                 * spans of one class now and then */
                img[i] = r < 650u   ? SEG_FLOOR
                         : r < 975u ? SEG_UNKNOWN
                         : r < 995u ? (uint8_t)(2u + r % 7u)
                                    : (uint8_t)(9u + r % 23u);
            }
            for (int b = 0; b < 6; b++) {
                int y = (int)(rnd(&s) % h), x = (int)(rnd(&s) % w);
                int len = 1 + (int)(rnd(&s) % 40u);
                uint8_t c = (uint8_t)(rnd(&s) % 9u);
                for (int k = x; k < x + len && k < w; k++) {
                    img[y * w + k] = c;
                }
            }
            cmv_params_t p;
            cmv_default_params(&p);
            p.region_class_mask = masks[mi];
            size_t nref = flood(w, h, masks[mi]);
            for (size_t off = 0; off < 4; off++) {
                memcpy(shifted + off, img, (size_t)w * h);
                cmv_init(&cmv, &p);
                assert_int_equal(cmv_update(&cmv, shifted + off, w, h), CMV_OK);
                assert_false(cmv.runs_overflow);
                assert_false(cmv.regions_overflow);
                compare(nref);
                /* compare() sorted refs: flood again for the next offset's comparison */
                nref = flood(w, h, masks[mi]);
            }
        }
    }
}

static void test_drawn_shapes(void **state)
{
    (void)state;
    /* U shape (joins only at the bottom), a ring, a diagonal (not 4-connected), small image */
    static const char *pic[] = {
        "3.3..444..6.", "3.3..4.4...6", "333..444..6.", "..........66", "5.5.5.....6.",
    };
    uint16_t w = 12, h = 5;
    for (int r = 0; r < h; r++) {
        for (int c = 0; c < w; c++) {
            char ch = pic[r][c];
            img[r * w + c] = ch == '.' ? SEG_FLOOR : (uint8_t)(ch - '0');
        }
    }
    cmv_params_t p;
    cmv_default_params(&p);
    cmv_init(&cmv, &p);
    assert_int_equal(cmv_update(&cmv, img, w, h), CMV_OK);
    /* by hand: orange U = 1 region of 7, cyan ring = 8, yellow dots = 3 of 1, pink: column 10
     * rows 0,2,4 and (11,1), (10,3),(11,3): (10,2)-(10,3)-(11,3)-(10,4) join, others alone */
    const cmv_region_t *g = cmv_region(&cmv, SEG_ORANGE, 0);
    assert_non_null(g);
    assert_int_equal(g->area_px, 7);
    assert_null(cmv_region(&cmv, SEG_ORANGE, 1));
    assert_int_equal(cmv_region(&cmv, SEG_CYAN, 0)->area_px, 8);
    assert_int_equal(cmv.class_count[SEG_YELLOW], 3);
    assert_int_equal(cmv.class_count[SEG_PINK], 3);
    assert_int_equal(cmv_region(&cmv, SEG_PINK, 0)->area_px, 4);
    assert_int_equal(cmv_region(&cmv, SEG_PINK, 0)->y_min, 2);
    /* cyan ring centroid: (5+6+7+5+7+5+6+7)/8 = 6, rows (0*3+1*2+2*3)/8 = 1 */
    assert_int_equal(cmv_region(&cmv, SEG_CYAN, 0)->cen_x_q16, 6 * 65536);
    assert_int_equal(cmv_region(&cmv, SEG_CYAN, 0)->cen_y_q16, 65536);
    compare(flood(w, h, p.region_class_mask));
}

static void test_min_area_filter(void **state)
{
    (void)state;
    memset(img, SEG_FLOOR, sizeof img);
    img[5] = SEG_ORANGE;                              /* 1 px */
    img[W * 10 + 10] = img[W * 10 + 11] = SEG_ORANGE; /* 2 px */
    cmv_params_t p;
    cmv_default_params(&p);
    p.min_area_px[SEG_ORANGE] = 2;
    cmv_init(&cmv, &p);
    cmv_update(&cmv, img, W, H);
    assert_int_equal(cmv.class_count[SEG_ORANGE], 1);
    assert_int_equal(cmv.small_dropped, 1);
    assert_int_equal(cmv_region(&cmv, SEG_ORANGE, 0)->area_px, 2);
}

static void test_runs_overflow(void **state)
{
    (void)state;
    /* white/orange alternate every column: 208 runs per row, 160 rows = 33280 > 8192 runs */
    for (int r = 0; r < H; r++) {
        for (int c = 0; c < W; c++) {
            img[r * W + c] = (c & 1) ? SEG_ORANGE : SEG_WHITE;
        }
    }
    cmv_params_t p;
    cmv_default_params(&p);
    cmv_init(&cmv, &p);
    assert_int_equal(cmv_update(&cmv, img, W, H), CMV_OK);
    assert_true(cmv.runs_overflow);
    assert_int_equal(cmv.run_count, CMV_MAX_RUNS);
    assert_int_equal(cmv.runs_dropped, W * H - CMV_MAX_RUNS);
    /* 8192 runs = 39 full rows + 80 runs of row 39: 208 vertical stripes, the first 80 of
     * which reach row 39 */
    assert_int_equal(cmv.region_count, W);
    const cmv_region_t *g = cmv_region(&cmv, SEG_WHITE, 0);
    assert_int_equal(g->area_px, 40);
    assert_int_equal(g->y_max, 39);
    assert_int_equal(cmv_region(&cmv, SEG_WHITE, 103)->area_px, 39);
    /* the next frame, without overflow, clears the flags */
    memset(img, SEG_FLOOR, sizeof img);
    cmv_update(&cmv, img, W, H);
    assert_false(cmv.runs_overflow);
    assert_int_equal(cmv.runs_dropped, 0);
    assert_int_equal(cmv.region_count, 0);
}

static void test_regions_overflow_keeps_largest(void **state)
{
    (void)state;
    /* 400 separate orange dots of sizes 1..4 pixels (horizontal), on a grid */
    memset(img, SEG_FLOOR, sizeof img);
    uint32_t s = 5u;
    int placed = 0;
    for (int r = 0; r < H; r += 4) {
        for (int c = 0; c + 5 < W && placed < 400; c += 6) {
            int len = 1 + (int)(rnd(&s) % 4u);
            for (int k = 0; k < len; k++) {
                img[r * W + c + k] = SEG_ORANGE;
            }
            placed++;
        }
    }
    cmv_params_t p;
    cmv_default_params(&p);
    cmv_init(&cmv, &p);
    assert_int_equal(cmv_update(&cmv, img, W, H), CMV_OK);
    assert_true(cmv.regions_overflow);
    assert_int_equal(cmv.regions_dropped, 400 - CMV_MAX_REGIONS);
    size_t nref = flood(W, H, p.region_class_mask);
    assert_int_equal(nref, 400);
    qsort(refs, nref, sizeof refs[0], ref_cmp);
    compare(CMV_MAX_REGIONS); /* exactly the 256 largest, ties to the earliest */
}

/* The pixels of the 4-connected component of img holding pixel `first` (a BFS of its own). */
static uint8_t comp[W * H];
static void component(int first)
{
    memset(comp, 0, sizeof comp);
    int qh = 0, qt = 0;
    queue[qt++] = first;
    comp[first] = 1;
    while (qh < qt) {
        int p = queue[qh++], x = p % W, y = p / W;
        int nb[4] = {x > 0 ? p - 1 : -1, x < W - 1 ? p + 1 : -1, y > 0 ? p - W : -1, y < H - 1 ? p + W : -1};
        for (int k = 0; k < 4; k++) {
            if (nb[k] >= 0 && !comp[nb[k]] && img[nb[k]] == img[first]) {
                comp[nb[k]] = 1;
                queue[qt++] = nb[k];
            }
        }
    }
}

/* cmv_region_column, cmv_region_last_run and cmv_box_has_class against the pixels themselves, on the
 * random blocky images: for every region its rows in each column of its box and one beyond, its
 * last pixel in raster order, and random boxes and class masks. */
static void test_region_queries(void **state)
{
    (void)state;
    cmv_params_t p;
    cmv_default_params(&p);
    uint32_t s = 77u;
    for (int t = 0; t < 4; t++) {
        draw_blocks(&s, 90, 24, 16);
        cmv_init(&cmv, &p);
        assert_int_equal(cmv_update(&cmv, img, W, H), CMV_OK);
        size_t nref = flood(W, H, p.region_class_mask);
        qsort(refs, nref, sizeof refs[0], ref_cmp);
        assert_int_equal(cmv.region_count, nref);
        for (size_t k = 0; k < nref; k++) {
            const cmv_region_t *g = &cmv.regions[k];
            component(refs[k].first);
            for (int x = g->x_min > 0 ? g->x_min - 1 : 0; x <= g->x_max + 1 && x < W; x++) {
                int lo = -1, hi = -1;
                for (int y = 0; y < H; y++) {
                    if (comp[y * W + x]) {
                        lo = lo < 0 ? y : lo;
                        hi = y;
                    }
                }
                uint16_t y0 = 9999, y1 = 9999;
                const bool any = cmv_region_column(&cmv, g, (uint16_t)x, &y0, &y1);
                assert_int_equal(any, lo >= 0);
                if (any) {
                    assert_int_equal(y0, lo);
                    assert_int_equal(y1, hi);
                }
            }
            int last = -1;
            for (int i = 0; i < W * H; i++) {
                last = comp[i] ? i : last;
            }
            const cmv_run_t *r = cmv_region_last_run(&cmv, g);
            assert_non_null(r);
            assert_int_equal(r->y, last / W);
            assert_int_equal(r->x1, last % W);
        }
        for (int q = 0; q < 300; q++) {
            uint16_t x0 = (uint16_t)(rnd(&s) % W), y0 = (uint16_t)(rnd(&s) % H);
            uint16_t x1 = (uint16_t)(x0 + rnd(&s) % 30u), y1 = (uint16_t)(y0 + rnd(&s) % 10u);
            x1 = x1 < W ? x1 : W - 1;
            y1 = y1 < H ? y1 : H - 1;
            const uint32_t mask = (1u << (rnd(&s) % SEG_CLASS_COUNT)) | (1u << (rnd(&s) % SEG_CLASS_COUNT));
            bool want = false;
            for (int y = y0; y <= y1; y++) {
                for (int x = x0; x <= x1; x++) {
                    const uint8_t c = img[y * W + x];
                    want |= ((mask & p.region_class_mask) >> c) & 1u;
                }
            }
            assert_int_equal(cmv_box_has_class(&cmv, mask, x0, x1, y0, y1), want);
        }
    }
    uint16_t a, b;
    assert_false(cmv_region_column(NULL, &cmv.regions[0], 0, &a, &b));
    assert_null(cmv_region_last_run(&cmv, NULL));
    assert_false(cmv_box_has_class(NULL, ~0u, 0, W - 1, 0, H - 1));
}

static void test_bad_args(void **state)
{
    (void)state;
    cmv_init(&cmv, NULL);
    assert_int_equal(cmv_update(&cmv, NULL, W, H), CMV_ERR_ARG);
    assert_int_equal(cmv_update(&cmv, img, 0, H), CMV_ERR_ARG);
    assert_int_equal(cmv_update(&cmv, img, W + 1, H), CMV_ERR_ARG);
    assert_int_equal(cmv_update(&cmv, img, W, H + 1), CMV_ERR_ARG);
    assert_null(cmv_region(&cmv, 200, 0));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_blocky_images), cmocka_unit_test(test_speckle_alignment_and_masks),
        cmocka_unit_test(test_drawn_shapes),         cmocka_unit_test(test_min_area_filter),
        cmocka_unit_test(test_runs_overflow),        cmocka_unit_test(test_regions_overflow_keeps_largest),
        cmocka_unit_test(test_region_queries),       cmocka_unit_test(test_bad_args),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
