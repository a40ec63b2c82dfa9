/*
 * cmv.c - runs, union-find and regions (see cmv.h for the algorithm and overflow rules).
 */
#include "vision/cmv.h"

#include <string.h>

void cmv_default_params(cmv_params_t *params)
{
    if (params == NULL) {
        return;
    }
    memset(params, 0, sizeof *params);
    for (unsigned c = SEG_WHITE; c < SEG_CLASS_COUNT; c++) {
        params->region_class_mask |= 1u << c;
    }
    for (unsigned c = 0; c < SEG_MAX_CLASSES; c++) {
        params->min_area_px[c] = 1u;
    }
}

void cmv_init(cmv_t *cmv, const cmv_params_t *params)
{
    if (cmv == NULL) {
        return;
    }
    memset(cmv, 0, sizeof *cmv);
    if (params != NULL) {
        cmv->params = *params;
    } else {
        cmv_default_params(&cmv->params);
    }
    cmv->params.region_class_mask &= (1u << SEG_MAX_CLASSES) - 1u;
}

/* Word reads of the class image: may_alias because the bytes are uint8_t objects; only done at
 * 4-byte-aligned addresses (the callers check), so each is one lw. */
typedef uint32_t cmv_word_t __attribute__((may_alias));

static inline uint32_t cmv_word(const uint8_t *p) { return *(const cmv_word_t *)(const void *)p; }

static inline bool cmv_aligned(const uint8_t *p) { return ((uintptr_t)p & 3u) == 0u; }

/*
 * The skip test. When classes 0 .. 2^j - 1 all form no regions (the default: unknown and
 * floor, j = 1), a word of four class bytes with (word & m) == 0, m = byte 0xFF << j
 * replicated, holds no pixel that can start or extend a stored run, and is skipped whole:
 * carpet costs about one instruction per pixel however speckled it is (floor/unknown noise
 * makes a run every few pixels, and those runs are never stored). Returns false (no skipping)
 * when class 0 forms regions.
 */
static bool cmv_skip_mask(uint32_t region_mask, uint32_t *m)
{
    if (region_mask == 0u) {
        *m = 0u; /* nothing is stored: every word is skipped */
        return true;
    }
    unsigned lowest = 0;
    while (((region_mask >> lowest) & 1u) == 0u) {
        lowest++;
    }
    unsigned j = 0;
    while ((2u << j) <= lowest) {
        j++;
    }
    *m = ((0xFFu << j) & 0xFFu) * 0x01010101u;
    return lowest != 0u;
}

/* First byte after p (p < end, *p == c) that is not c, or end. Equal spans go a word at a
 * time: XOR with c in every byte is zero exactly when the four bytes all equal c. */
static inline const uint8_t *cmv_run_end(const uint8_t *p, const uint8_t *end, const uint8_t *wlast, uint8_t c)
{
    const uint8_t *q = p + 1;
    while (q != end && !cmv_aligned(q)) {
        if (*q != c) {
            return q;
        }
        q++;
    }
    if (q == end) {
        return q;
    }
    /* q is aligned, so q <= wlast */
    uint32_t cw = (uint32_t)c * 0x01010101u;
    while (q != wlast) {
        if ((cmv_word(q) ^ cw) != 0u) {
            while (*q == c) { /* stops inside this word */
                q++;
            }
            return q;
        }
        q += 4;
    }
    while (q != end && *q == c) {
        q++;
    }
    return q;
}

/* First pixel at or after p whose class byte has a bit of m set (so may form a region), or
 * end. Skippable pixels go 16 and then 4 at a time over aligned words. */
static inline const uint8_t *cmv_skip(const uint8_t *p, const uint8_t *end, const uint8_t *wlast, uint32_t m)
{
    uint8_t mb = (uint8_t)m;
    while (p != end && !cmv_aligned(p)) {
        if ((*p & mb) != 0u) {
            return p;
        }
        p++;
    }
    if (p == end) {
        return p;
    }
    /* p is aligned, so p <= wlast */
    const uint8_t *bend = p + ((size_t)(wlast - p) & ~(size_t)15u);
    while (p != bend && ((cmv_word(p) | cmv_word(p + 4) | cmv_word(p + 8) | cmv_word(p + 12)) & m) == 0u) {
        p += 16;
    }
    while (p != wlast) {
        if ((cmv_word(p) & m) != 0u) {
            while ((*p & mb) == 0u) { /* stops inside this word */
                p++;
            }
            return p;
        }
        p += 4;
    }
    while (p != end && (*p & mb) == 0u) {
        p++;
    }
    return p;
}

static inline uint16_t cmv_find(uint16_t *parent, uint16_t i)
{
    while (parent[i] != i) {
        parent[i] = parent[parent[i]]; /* path halving; parents always have lower indices */
        i = parent[i];
    }
    return i;
}

static inline void cmv_union(uint16_t *parent, uint16_t a, uint16_t b)
{
    uint16_t ra = cmv_find(parent, a), rb = cmv_find(parent, b);
    if (ra < rb) {
        parent[rb] = ra;
    } else if (rb < ra) {
        parent[ra] = rb;
    }
}

/* RLE of all rows with the union against the previous row. Only runs of region classes are
 * looked for: other pixels are skipped a word at a time where the skip test allows (see
 * cmv_skip_mask), a byte at a time elsewhere. */
static void cmv_encode(cmv_t *cmv, const uint8_t *classes, uint16_t w, uint16_t h)
{
    size_t n = 0, prev_start = 0, prev_end = 0;
    uint32_t mask = cmv->params.region_class_mask & ((1u << SEG_MAX_CLASSES) - 1u);
    uint32_t skip_m;
    bool skip_on = cmv_skip_mask(mask, &skip_m);
    cmv_run_t *runs = cmv->runs;
    uint16_t *parent = cmv->parent;
    for (uint16_t y = 0; y < h; y++) {
        const uint8_t *row = classes + (size_t)y * w, *end = row + w;
        /* last word boundary in the row: aligned words [p, p + 4) with p < wlast fit in it */
        size_t cut = (uintptr_t)end & 3u;
        /* cut > w: no aligned address in the row at all, and no word is ever read */
        const uint8_t *wlast = cut <= w ? end - cut : row;
        size_t cur_start = n;
        const uint8_t *p = row;
        while (p != end) {
            if (skip_on) {
                p = cmv_skip(p, end, wlast, skip_m);
                if (p == end) {
                    break;
                }
            }
            uint8_t c = *p;
            if (c >= SEG_MAX_CLASSES || ((mask >> c) & 1u) == 0u) {
                p++;
                continue;
            }
            const uint8_t *q = cmv_run_end(p, end, wlast, c);
            if (n < CMV_MAX_RUNS) {
                cmv_run_t *r = &runs[n];
                r->x0 = (uint16_t)(p - row);
                r->x1 = (uint16_t)(q - row - 1);
                r->y = y;
                r->cls = c;
                r->pad = 0;
                parent[n] = (uint16_t)n;
                n++;
            } else {
                cmv->runs_overflow = true;
                cmv->runs_dropped++;
            }
            p = q;
        }
        /* Join with the row above: two pointers over runs sorted by x. */
        size_t i = prev_start, j = cur_start;
        while (i < prev_end && j < n) {
            const cmv_run_t *a = &runs[i], *b = &runs[j];
            if (a->x1 < b->x0) {
                i++;
            } else if (b->x1 < a->x0) {
                j++;
            } else {
                if (a->cls == b->cls) {
                    if (parent[j] == j) {
                        /* j's first overlap: it joins i's tree (its root has a lower index) */
                        parent[j] = cmv_find(parent, (uint16_t)i);
                    } else {
                        cmv_union(parent, (uint16_t)i, (uint16_t)j);
                    }
                }
                if (a->x1 < b->x1) {
                    i++;
                } else {
                    j++;
                }
            }
        }
        prev_start = cur_start;
        prev_end = n;
    }
    cmv->run_count = n;
}

/* Region order: class ascending, area descending, first run ascending (deterministic). */
static bool cmv_before(const cmv_region_t *a, const cmv_region_t *b)
{
    if (a->cls != b->cls) {
        return a->cls < b->cls;
    }
    if (a->area_px != b->area_px) {
        return a->area_px > b->area_px;
    }
    return a->first_run < b->first_run;
}

/* Pick the regions: every root passing the area filter, keeping the largest when full. */
static void cmv_select(cmv_t *cmv)
{
    size_t n = cmv->run_count, count = 0, min_i = 0;
    for (size_t i = 0; i < n; i++) {
        uint16_t p = cmv->parent[i];
        cmv->parent[i] = cmv->parent[p]; /* parent[p] is already a root: one pass compresses */
        cmv->area[i] = 0;
        cmv->label[i] = 0;
    }
    for (size_t i = 0; i < n; i++) {
        const cmv_run_t *r = &cmv->runs[i];
        cmv->area[cmv->parent[i]] += (uint32_t)(r->x1 - r->x0) + 1u;
    }
    for (size_t i = 0; i < n; i++) {
        if (cmv->parent[i] != i) {
            continue;
        }
        uint8_t c = cmv->runs[i].cls;
        uint32_t area = cmv->area[i];
        if (area < cmv->params.min_area_px[c]) {
            cmv->small_dropped++;
            continue;
        }
        size_t slot;
        if (count < CMV_MAX_REGIONS) {
            slot = count++;
        } else {
            cmv->regions_overflow = true;
            cmv->regions_dropped++;
            /* Full: replace the smallest (latest on ties) if this one is larger. */
            if (area <= cmv->regions[min_i].area_px) {
                continue;
            }
            slot = min_i;
            cmv->label[cmv->regions[slot].first_run] = 0;
        }
        cmv_region_t *g = &cmv->regions[slot];
        g->cls = c;
        g->area_px = area;
        g->first_run = (uint16_t)i;
        cmv->label[i] = (uint16_t)(slot + 1u);
        if (count == CMV_MAX_REGIONS) {
            min_i = 0;
            for (size_t k = 1; k < CMV_MAX_REGIONS; k++) {
                const cmv_region_t *m = &cmv->regions[min_i], *q = &cmv->regions[k];
                if (q->area_px < m->area_px || (q->area_px == m->area_px && q->first_run > m->first_run)) {
                    min_i = k;
                }
            }
        }
    }
    cmv->region_count = count;
}

/* round(sum * 2^sh / a) with 32-bit divisions only (the robot has no 64-bit divide):
 * sum = q a + r gives sum 2^sh / a = q 2^sh + r 2^sh / a exactly, and r 2^sh + a / 2 < 2^32
 * because r < a <= CMV_MAX_WIDTH * CMV_MAX_HEIGHT < 2^16 and sh <= 16. */
_Static_assert(CMV_MAX_WIDTH *CMV_MAX_HEIGHT < 65536, "cmv_mean_q needs areas below 2^16");

static uint32_t cmv_mean_q(uint32_t sum, uint32_t a, unsigned sh)
{
    uint32_t q = sum / a, r = sum % a;
    return (q << sh) + ((r << sh) + a / 2u) / a;
}

static void cmv_measure(cmv_t *cmv)
{
    size_t count = cmv->region_count;
    for (size_t k = 0; k < count; k++) {
        cmv_region_t *g = &cmv->regions[k];
        g->x_min = g->y_min = UINT16_MAX;
        g->x_max = g->y_max = 0;
        cmv->sum_x2[k] = 0;
        cmv->sum_y[k] = 0;
    }
    for (size_t i = 0; i < cmv->run_count; i++) {
        uint16_t l = cmv->label[cmv->parent[i]];
        if (l == 0u) {
            continue;
        }
        const cmv_run_t *r = &cmv->runs[i];
        size_t k = l - 1u;
        cmv_region_t *g = &cmv->regions[k];
        uint32_t len = (uint32_t)(r->x1 - r->x0) + 1u;
        cmv->sum_x2[k] += ((uint32_t)r->x0 + r->x1) * len; /* twice the sum of the columns */
        cmv->sum_y[k] += (uint32_t)r->y * len;
        if (r->x0 < g->x_min) {
            g->x_min = r->x0;
        }
        if (r->x1 > g->x_max) {
            g->x_max = r->x1;
        }
        if (r->y < g->y_min) {
            g->y_min = r->y;
        }
        if (r->y > g->y_max) {
            g->y_max = r->y;
        }
    }
    for (size_t k = 0; k < count; k++) {
        cmv_region_t *g = &cmv->regions[k];
        uint32_t a = g->area_px;
        /* mean = sum / area, rounded to nearest, Q16 (values are non-negative) */
        g->cen_x_q16 = (int32_t)cmv_mean_q(cmv->sum_x2[k], a, 15);
        g->cen_y_q16 = (int32_t)cmv_mean_q(cmv->sum_y[k], a, 16);
    }
    /* Insertion sort: at most CMV_MAX_REGIONS, usually a few dozen. */
    for (size_t k = 1; k < count; k++) {
        cmv_region_t t = cmv->regions[k];
        size_t j = k;
        while (j > 0u && cmv_before(&t, &cmv->regions[j - 1u])) {
            cmv->regions[j] = cmv->regions[j - 1u];
            j--;
        }
        cmv->regions[j] = t;
    }
    memset(cmv->class_first, 0, sizeof cmv->class_first);
    memset(cmv->class_count, 0, sizeof cmv->class_count);
    for (size_t k = count; k-- > 0u;) {
        uint8_t c = cmv->regions[k].cls;
        cmv->class_first[c] = (uint16_t)k;
        cmv->class_count[c]++;
    }
}

cmv_status_t cmv_update(cmv_t *cmv, const uint8_t *classes, uint16_t w, uint16_t h)
{
    if (cmv == NULL || classes == NULL || w == 0u || h == 0u || w > CMV_MAX_WIDTH || h > CMV_MAX_HEIGHT) {
        return CMV_ERR_ARG;
    }
    cmv->runs_overflow = cmv->regions_overflow = false;
    cmv->runs_dropped = cmv->regions_dropped = cmv->small_dropped = 0;
    cmv_encode(cmv, classes, w, h);
    cmv_select(cmv);
    cmv_measure(cmv);
    return CMV_OK;
}

const cmv_region_t *cmv_region(const cmv_t *cmv, uint8_t cls, size_t i)
{
    if (cmv == NULL || cls >= SEG_MAX_CLASSES || i >= cmv->class_count[cls]) {
        return NULL;
    }
    return &cmv->regions[cmv->class_first[cls] + i];
}

bool cmv_region_column(const cmv_t *cmv, const cmv_region_t *g, uint16_t x, uint16_t *y_first, uint16_t *y_last)
{
    if (cmv == NULL || g == NULL || y_first == NULL || y_last == NULL) {
        return false;
    }
    /* Every run's parent is its root after cmv_select, and a region's root is its first run. */
    bool any = false;
    for (size_t k = g->first_run; k < cmv->run_count && cmv->runs[k].y <= g->y_max; k++) {
        const cmv_run_t *r = &cmv->runs[k];
        if (cmv->parent[k] != g->first_run || x < r->x0 || x > r->x1) {
            continue;
        }
        if (!any) {
            *y_first = r->y;
            any = true;
        }
        *y_last = r->y;
    }
    return any;
}

const cmv_run_t *cmv_region_last_run(const cmv_t *cmv, const cmv_region_t *g)
{
    if (cmv == NULL || g == NULL) {
        return NULL;
    }
    const cmv_run_t *last = NULL;
    for (size_t k = g->first_run; k < cmv->run_count && cmv->runs[k].y <= g->y_max; k++) {
        if (cmv->parent[k] == g->first_run) {
            last = &cmv->runs[k];
        }
    }
    return last;
}

bool cmv_box_has_class(const cmv_t *cmv, uint32_t class_mask, uint16_t x0, uint16_t x1, uint16_t y0, uint16_t y1)
{
    if (cmv == NULL) {
        return false;
    }
    size_t lo = 0, hi = cmv->run_count; /* the first run with y >= y0: runs are in raster order */
    while (lo < hi) {
        const size_t mid = lo + (hi - lo) / 2u;
        if (cmv->runs[mid].y < y0) {
            lo = mid + 1u;
        } else {
            hi = mid;
        }
    }
    for (size_t k = lo; k < cmv->run_count && cmv->runs[k].y <= y1; k++) {
        const cmv_run_t *r = &cmv->runs[k];
        if (((class_mask >> r->cls) & 1u) != 0u && r->x0 <= x1 && r->x1 >= x0) {
            return true;
        }
    }
    return false;
}
