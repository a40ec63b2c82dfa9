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

static inline uint32_t cmv_load32(const uint8_t *p)
{
    /* __builtin_memcpy: the robot build is -ffreestanding (no implicit builtins), and a
     * library call per word would cost more than the bytes it saves. Compiles to lw (or
     * lwl/lwr when unaligned). */
    uint32_t w;
    __builtin_memcpy(&w, p, 4);
    return w;
}

/* End (exclusive) of the run of class row[x] starting at x. Whole words are compared when
 * the position is word-aligned within the row: floor areas cost ~1 instruction per pixel. */
static inline unsigned cmv_run_end(const uint8_t *row, unsigned x, unsigned w)
{
    uint8_t c = row[x];
    uint32_t cw = (uint32_t)c * 0x01010101u;
    unsigned e = x + 1u;
    while (e < w && (e & 3u) != 0u && row[e] == c) {
        e++;
    }
    if ((e & 3u) == 0u) {
        while (e + 4u <= w && cmv_load32(row + e) == cw) {
            e += 4u;
        }
        while (e < w && row[e] == c) {
            e++;
        }
    }
    return e;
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

/* RLE of all rows with the union against the previous row. */
static void cmv_encode(cmv_t *cmv, const uint8_t *classes, uint16_t w, uint16_t h)
{
    size_t n = 0, prev_start = 0, prev_end = 0;
    uint32_t mask = cmv->params.region_class_mask;
    cmv_run_t *runs = cmv->runs;
    uint16_t *parent = cmv->parent;
    for (uint16_t y = 0; y < h; y++) {
        const uint8_t *row = classes + (size_t)y * w;
        size_t cur_start = n;
        unsigned x = 0;
        while (x < w) {
            uint8_t c = row[x];
            unsigned e = cmv_run_end(row, x, w);
            if (c < 32u && ((mask >> c) & 1u) != 0u) {
                if (n < CMV_MAX_RUNS) {
                    runs[n].x0 = (uint16_t)x;
                    runs[n].x1 = (uint16_t)(e - 1u);
                    runs[n].y = y;
                    runs[n].cls = c;
                    runs[n].pad = 0;
                    parent[n] = (uint16_t)n;
                    n++;
                } else {
                    cmv->runs_overflow = true;
                    cmv->runs_dropped++;
                }
            }
            x = e;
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
                    cmv_union(parent, (uint16_t)i, (uint16_t)j);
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
                if (q->area_px < m->area_px ||
                    (q->area_px == m->area_px && q->first_run > m->first_run)) {
                    min_i = k;
                }
            }
        }
    }
    cmv->region_count = count;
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
        if (r->x0 < g->x_min) { g->x_min = r->x0; }
        if (r->x1 > g->x_max) { g->x_max = r->x1; }
        if (r->y < g->y_min) { g->y_min = r->y; }
        if (r->y > g->y_max) { g->y_max = r->y; }
    }
    for (size_t k = 0; k < count; k++) {
        cmv_region_t *g = &cmv->regions[k];
        uint64_t a = g->area_px;
        /* mean = sum / area, rounded to nearest, Q16 (values are non-negative) */
        g->cen_x_q16 = (int32_t)((((uint64_t)cmv->sum_x2[k] << 15) + a / 2u) / a);
        g->cen_y_q16 = (int32_t)((((uint64_t)cmv->sum_y[k] << 16) + a / 2u) / a);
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
    if (cmv == NULL || classes == NULL || w == 0u || h == 0u || w > CMV_MAX_WIDTH ||
        h > CMV_MAX_HEIGHT) {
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
