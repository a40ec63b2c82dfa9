/*
 * lm_query.c - the local model's queries (report 2.2): oriented rectangle, obstacle, separator.
 *
 * Traversal: for each live tree whose root meets the rectangle's conservative bounding box,
 * first a stackless descent to the smallest node holding the whole box, then depth-first. A
 * child is tested against the bounding box before it is visited (the parent overlaps, so only
 * the split plane can cut a child off: one compare); the walk goes straight on into the low
 * child and pushes the high one only when both overlap. A leaf whose cell lies within the inner
 * box, an axis-aligned square inside the rectangle (lm_rect_prepare), holds only points inside,
 * which need no test. Other leaves test each point with the boxes (32-bit, held in locals)
 * and, in the band between them, the exact rule. The walk is specialised per query kind (rect,
 * obstacle, separator); the obstacle query's leaf loop is out of line (lm_leaf_obst_pts).
 *
 * Ages: a generation's points have dt_us in [0, lifetime), so with A = now - t_start (int32:
 * live generations started less than k lifetimes ago) a point's age is A - dt_us in 32 bits;
 * a generation with A <= horizon has every point within the horizon (no per-point test) and
 * one with A - lifetime + 1 > horizon has none (skipped whole).
 */
#include "localmodel/lm.h"

#include <string.h>

/* The walk and its leaf handlers are specialised per query kind (gcc's always_inline: plain
 * inline leaves the choice to the compiler, which keeps the leaf handler out of line). */
#define LM_INLINE static inline __attribute__((always_inline))

/* DFS stack: a push happens only on the way down, at most one per level of the current path,
 * so the stack never holds more than the depth: the deepest tree has 2 (LM_MAX_ROOT_LOG2 - 3)
 * + 1 levels (cells stop splitting at LM_MIN_CELL_MM = 2^4). */
#define LM_STACK 64
_Static_assert(LM_STACK >= 2 * (LM_MAX_ROOT_LOG2 - 3) + 2 && LM_MIN_CELL_MM == 16, "DFS stack bound");

lm_status_t lm_rect_prepare(const lm_t *lm, const lm_rect_t *r, lm_rect_geom_t *g)
{
    if (lm == NULL || r == NULL || g == NULL) {
        return LM_ERR_ARG;
    }
    if (r->width_mm <= 0 || r->height_mm <= 0 || r->width_mm > LM_RECT_MAX_MM || r->height_mm > LM_RECT_MAX_MM ||
        r->cx_mm < -LM_RECT_MAX_MM || r->cx_mm > LM_RECT_MAX_MM || r->cy_mm < -LM_RECT_MAX_MM ||
        r->cy_mm > LM_RECT_MAX_MM) {
        return LM_ERR_RECT;
    }
    int32_t rc = lm->pose_cos_q30, rs = lm->pose_sin_q30;
    g->rob_x_mm = lm->pose.x_mm;
    g->rob_y_mm = lm->pose.y_mm;
    g->rob_cos_q30 = rc;
    g->rob_sin_q30 = rs;
    int64_t ox = fix_round_shift64((int64_t)rc * r->cx_mm - (int64_t)rs * r->cy_mm, 30u);
    int64_t oy = fix_round_shift64((int64_t)rs * r->cx_mm + (int64_t)rc * r->cy_mm, 30u);
    g->c_x_mm = (int32_t)(lm->pose.x_mm + ox); /* |pose| <= 2^24, |offset| <= 2^15: fits */
    g->c_y_mm = (int32_t)(lm->pose.y_mm + oy);
    bam_t rh = fix_bam_wrap(r->heading_bam);
    if (rh == 0) { /* the usual case: rectangles along the robot */
        g->cos_q30 = rc;
        g->sin_q30 = rs;
    } else {
        fix_sincos_q30(fix_bam_wrap(lm->pose.heading_bam + rh), &g->sin_q30, &g->cos_q30);
    }
    g->half_w_q30x2 = (int64_t)r->width_mm << 30;
    g->half_h_q30x2 = (int64_t)r->height_mm << 30;
    /* Bounding box: half extents (|c| w + |s| h) / 2 and (|s| w + |c| h) / 2, rounded up,
     * plus 2 mm for the Q30 error; it only prunes, so it may be loose. */
    int64_t ac = g->cos_q30 < 0 ? -(int64_t)g->cos_q30 : g->cos_q30;
    int64_t as = g->sin_q30 < 0 ? -(int64_t)g->sin_q30 : g->sin_q30;
    int32_t ex = (int32_t)((ac * r->width_mm + as * r->height_mm) >> 31) + 2;
    int32_t ey = (int32_t)((as * r->width_mm + ac * r->height_mm) >> 31) + 2;
    g->cos_q15 = fix_round_shift32(g->cos_q30, 15u);
    g->sin_q15 = fix_round_shift32(g->sin_q30, 15u);
    g->half_w_q15 = r->width_mm << 14; /* <= 20000 * 2^14 < 2^29 */
    g->half_h_q15 = r->height_mm << 14;
    g->quick_margin_q15 = (ex + ey + 1) / 2;
    /* Inner box, half side p = floor(min(w, h) 2^13 / ceil((|c| + |s|) / 2^16)) <=
     * min(w, h) 2^29 / (|c| + |s|): every corner, so every point, of it meets the exact rule. */
    uint32_t cs = (uint32_t)((ac + as + 0xFFFF) >> 16); /* 2^14 .. 23171 */
    int32_t mn = r->width_mm < r->height_mm ? r->width_mm : r->height_mm;
    int32_t pin = (int32_t)(((uint32_t)mn << 13) / cs); /* <= 20000 * 2^13 < 2^28 */
    g->in_min_x_mm = g->c_x_mm - pin;
    g->in_max_x_mm = g->c_x_mm + pin;
    g->in_min_y_mm = g->c_y_mm - pin;
    g->in_max_y_mm = g->c_y_mm + pin;
    g->min_x_mm = g->c_x_mm - ex;
    g->max_x_mm = g->c_x_mm + ex;
    g->min_y_mm = g->c_y_mm - ey;
    g->max_y_mm = g->c_y_mm + ey;
    g->box_w_mm = (uint32_t)(2 * ex);
    g->box_h_mm = (uint32_t)(2 * ey);
    g->in_w_mm = (uint32_t)(2 * pin);
    return LM_OK;
}

void lm_to_ego(const lm_rect_geom_t *g, int32_t x_mm, int32_t y_mm, int32_t *ex, int32_t *ey)
{
    int32_t dx = x_mm - g->rob_x_mm, dy = y_mm - g->rob_y_mm; /* |.| < 2^25 */
    *ex = (int32_t)fix_round_shift64((int64_t)g->rob_cos_q30 * dx + (int64_t)g->rob_sin_q30 * dy, 30u);
    *ey = (int32_t)fix_round_shift64((int64_t)g->rob_cos_q30 * dy - (int64_t)g->rob_sin_q30 * dx, 30u);
}

/* ---------------------------------------------------------------- traversal */

typedef enum { LM_WALK_RECT, LM_WALK_OBST, LM_WALK_SEP } lm_walk_kind_t;

/* A partial leaf's point test: lm_rect_contains with the two boxes held in locals (stores
 * through the handlers' context pointers would otherwise force reloads from the geometry). */
typedef struct {
    int32_t bx, by, ix, iy;
    uint32_t bw, bh, iw;
} lm_boxes_t;

static inline void lm_boxes_load(lm_boxes_t *b, const lm_rect_geom_t *g)
{
    b->bx = g->min_x_mm;
    b->by = g->min_y_mm;
    b->ix = g->in_min_x_mm;
    b->iy = g->in_min_y_mm;
    b->bw = g->box_w_mm;
    b->bh = g->box_h_mm;
    b->iw = g->in_w_mm;
}


typedef struct {
    lm_rect_geom_t g;
    lm_boxes_t b; /* from g, once per query (lm_walk) */
    lm_walk_kind_t kind;
    void *ctx;
    /* per generation, set by lm_walk */
    const lm_gen_t *gen;
    uint32_t age0_us; /* now - gen start */
    bool all_fresh;   /* every point of the generation is within the horizon */
    uint32_t horizon_us;
} lm_walk_t;

/* A pending cell: node | depth << 16, and the cell's origin. */
typedef struct {
    uint32_t key;
    int32_t x0, y0;
} lm_frame_t;

static inline bool lm_boxes_contain(const lm_boxes_t *b, const lm_rect_geom_t *g, int32_t x, int32_t y)
{
    if (!lm_in_span(x, b->bx, b->bw) || !lm_in_span(y, b->by, b->bh)) {
        return false;
    }
    return (lm_in_span(x, b->ix, b->iw) && lm_in_span(y, b->iy, b->iw)) || lm_rect_exact(g, x, y);
}

static uint32_t lm_serial(const lm_gen_t *gen, uint16_t pi)
{
    return gen->pt_start + (((uint32_t)pi - gen->pt_start) & (LM_MAX_POINTS - 1u));
}

/* ---------------------------------------------------------------- obstacle accumulator */

/* The weight multiplier 0.1^(x / 1 s) in Q28 for -2^20 <= x_us: an epoch end may still lie
 * ahead (then 10^y = 10^n * 0.1^(n - y), n = 1 or 2 whole seconds); <= 11.2 * 2^28 < 2^32. */
static uint32_t lm_multiplier_q28(int64_t x_us)
{
    if (x_us >= 0) {
        return x_us > 0xFFFFFFFF ? 0u : (fix_pow_tenth_q30((uint32_t)x_us) + 2u) >> 2;
    }
    uint32_t y = (uint32_t)-x_us;
    uint64_t m = y <= 1000000u ? 10u * (uint64_t)fix_pow_tenth_q30(1000000u - y)
                               : 100u * (uint64_t)fix_pow_tenth_q30(2000000u - y);
    return (uint32_t)((m + 2u) >> 2);
}

/*
 * floor(w * 2^17 / total) for w <= total <= 2^30, total > 0, from R = floor(2^s / total),
 * s = bitlen(total) + 30 (R <= 2^31; total < 2^31): q' = floor(w R / 2^(s - 17)) undershoots the quotient by
 * w (2^s / total - R) / 2^(s - 17) < total / 2^(bitlen + 13) < 1, so q' is q or q - 1 and
 * one comparison of the remainder corrects it.
 */
typedef struct {
    uint32_t total, recip;
    unsigned shift;
} lm_recip_t;

static void lm_recip_init(lm_recip_t *r, uint32_t total)
{
    unsigned s = fix_bitlen32(total) + 30u;
    r->total = total;
    r->recip = (uint32_t)(((uint64_t)1 << s) / total); /* the query's one division */
    r->shift = s - 17u;
}

static q16_t lm_recip_ratio(const lm_recip_t *r, uint32_t w)
{
    uint32_t q = (uint32_t)(((uint64_t)w * r->recip) >> r->shift);
    uint64_t rem = ((uint64_t)w << 17) - (uint64_t)q * r->total;
    q += rem >= r->total ? 1u : 0u;
    return (q16_t)((q + 1u) >> 1); /* ties up, as fix_muldiv (odd totals: no ties) */
}

q16_t lm_ratio_q16(uint32_t w, uint32_t total)
{
    lm_recip_t r;
    lm_recip_init(&r, total);
    return lm_recip_ratio(&r, w);
}

void lm_obs_acc_init(lm_obs_acc_t *acc, const lm_t *lm)
{
    acc->now_us = lm->g.now_us;
    acc->horizon_us = (uint32_t)lm->params.horizon_us;
    acc->frame0 = lm->g.last_frame_id - (LM_OBS_FRAMES - 1u);
    for (unsigned i = 0u; i < LM_TYPE_COUNT; i++) {
        acc->type_w_q16[i] = 0u; /* a loop of stores: memset is a call for so few bytes */
    }
    acc->n_used = 0u;
    acc->overflow = false;
    acc->all_fresh = acc->one_epoch = false;
    acc->age0_us = UINT32_MAX; /* no generation yet: lm_obs_acc_add takes nothing */
    for (unsigned i = 0u; i < LM_OBS_FRAMES / 32u; i++) {
        acc->has_obst[i] = acc->has_clear[i] = 0u; /* clear_w, clear_n: set on first use */
    }
}

bool lm_obs_acc_gen(lm_obs_acc_t *acc, const lm_t *lm, const lm_gen_t *gen)
{
    int64_t age0 = acc->now_us - gen->t_start_us; /* < k lifetimes <= 40 s */
    int64_t life = lm->params.gen_lifetime_us;
    if (gen->root == LM_NIL || age0 - (life - 1) > (int64_t)acc->horizon_us) {
        return false; /* dt_us < lifetime, so its newest point is beyond the horizon */
    }
    acc->age0_us = (uint32_t)age0;
    acc->all_fresh = age0 <= (int64_t)acc->horizon_us;
    uint32_t n = (uint32_t)((life - 1) >> LM_EPOCH_LOG2) + 1u;
    acc->one_epoch = acc->all_fresh && n == 1u;
    for (uint32_t e = 0u; e < n; e++) {
        acc->m_q28[e] = lm_multiplier_q28(age0 - ((int64_t)(e + 1u) << LM_EPOCH_LOG2));
    }
    return true;
}

void lm_obs_acc_add(lm_obs_acc_t *acc, const lm_point_t *p) { lm_obs_acc_point(acc, p); }

void lm_obs_acc_clear(lm_obs_acc_t *acc, uint32_t frame_id, uint32_t w_q16)
{
    uint32_t f = frame_id - acc->frame0;
    if (f >= LM_OBS_FRAMES) {
        acc->overflow = true; /* untracked frame: counts */
    } else {
        uint32_t bit = 1u << (f & 31u);
        if ((acc->has_clear[f >> 5] & bit) == 0u) {
            acc->has_clear[f >> 5] |= bit;
            acc->clear_w[f] = 0u;
            acc->clear_n[f] = 0u;
        }
        acc->clear_w[f] += w_q16;
        acc->clear_n[f]++;
    }
    acc->type_w_q16[LM_TYPE_CLEAR] += w_q16;
    acc->n_used++;
}

void lm_obs_acc_finish(lm_obs_acc_t *acc, const lm_params_t *params, lm_obstacle_t *out)
{
    /* The clear rule: frames with both obstacle and clear points lose their clear points. */
    uint32_t n_ignored = 0u;
    for (unsigned i = 0u; i < LM_OBS_FRAMES / 32u; i++) {
        for (uint32_t both = acc->has_obst[i] & acc->has_clear[i]; both != 0u; both &= both - 1u) {
            unsigned f = i * 32u + fix_bitlen32(both & (0u - both)) - 1u; /* its lowest bit */
            acc->type_w_q16[LM_TYPE_CLEAR] -= acc->clear_w[f];
            n_ignored += acc->clear_n[f];
        }
    }
    acc->n_used -= n_ignored;
    const uint32_t *w = acc->type_w_q16;
    uint32_t total = 0u, obst = 0u;
    for (unsigned i = 0u; i < LM_TYPE_COUNT; i++) {
        total += w[i]; /* < 2^31 (see lm_obs_acc_add) */
        obst += ((LM_OBSTACLE_MASK >> i) & 1u) ? w[i] : 0u;
    }
    if (total == 0u) {
        memset(out->type_prob_q16, 0, sizeof out->type_prob_q16);
        out->obstacle_prob_q16 = 0;
    } else {
        lm_recip_t r;
        lm_recip_init(&r, total);
        for (unsigned i = 0u; i < LM_TYPE_COUNT; i++) {
            out->type_prob_q16[i] = lm_recip_ratio(&r, w[i]);
        }
        out->obstacle_prob_q16 = lm_recip_ratio(&r, obst);
    }
    out->total_weight_q16 = (q16_t)total;
    out->n_used = acc->n_used;
    out->n_clear_ignored = n_ignored;
    out->frames_overflow = acc->overflow;
    if (total == 0u || (q16_t)total < params->min_weight_q16) {
        out->verdict = LM_UNKNOWN;
    } else {
        out->verdict = out->obstacle_prob_q16 >= params->obstacle_threshold_q16 ? LM_OBSTACLE : LM_FREE;
    }
}

/* ---------------------------------------------------------------- leaf handlers */

typedef struct {
    lm_hit_t *hits;
    size_t max_hits, n;
} lm_rect_ctx_t;

typedef struct {
    uint32_t k;
    int32_t rx, ry;
    int32_t nc[LM_MAX_DIRS], ns[LM_MAX_DIRS]; /* normals in the odometric frame, Q30 */
    int64_t dmin[LM_MAX_DIRS];                /* min n.p, Q30 mm */
    uint32_t n;
} lm_sep_ctx_t;

LM_INLINE void lm_leaf_rect(const lm_t *lm, const lm_walk_t *w, uint16_t head, bool inside)
{
    lm_rect_ctx_t *c = w->ctx;
    const lm_boxes_t *b = &w->b;
    for (uint16_t pi = head; pi != LM_NIL; pi = lm->points[pi].next) {
        const lm_point_t *p = &lm->points[pi];
        if (!inside && !lm_boxes_contain(b, &w->g, p->x_mm, p->y_mm)) {
            continue;
        }
        if (c->n < c->max_hits) {
            lm_hit_t *h = &c->hits[c->n];
            lm_to_ego(&w->g, p->x_mm, p->y_mm, &h->ego_x_mm, &h->ego_y_mm);
            h->t_us = w->gen->t_start_us + lm_point_dt_us(p);
            h->frame_id = p->frame_id;
            h->serial = lm_serial(w->gen, pi);
            h->type = (lm_type_t)lm_point_type(p);
        }
        c->n++;
    }
}

/* A leaf's points for the obstacle query. Out of line, so its loop has the registers to itself
 * (inlined into the walk, gcc spilled the boxes and reloaded them for every point). */
static __attribute__((noinline)) void lm_leaf_obst_pts(const lm_point_t *pts, uint16_t head, const lm_walk_t *w,
                                                       bool inside)
{
    lm_obs_acc_t *acc = w->ctx;
    const lm_boxes_t b = w->b;
    if (!acc->one_epoch) {
        for (uint16_t pi = head; pi != LM_NIL; pi = pts[pi].next) {
            const lm_point_t *p = &pts[pi];
            if (inside || lm_boxes_contain(&b, &w->g, p->x_mm, p->y_mm)) {
                lm_obs_acc_point(acc, p);
            }
        }
        return;
    }
    /* The usual case (default lifetime 0.75 s < 2^20 us): one multiplier for every point, and
     * a loop of its own for each case (one loop testing both costs 4 % at 4k points). */
    const uint32_t m = acc->m_q28[0];
    if (inside) {
        for (uint16_t pi = head; pi != LM_NIL; pi = pts[pi].next) {
            lm_obs_acc_weighed(acc, &pts[pi], pts[pi].dt_code, lm_obs_weight(m, &pts[pi]));
        }
        return;
    }
    for (uint16_t pi = head; pi != LM_NIL; pi = pts[pi].next) {
        const lm_point_t *p = &pts[pi];
        if (lm_boxes_contain(&b, &w->g, p->x_mm, p->y_mm)) {
            lm_obs_acc_weighed(acc, p, p->dt_code, lm_obs_weight(m, p));
        }
    }
}

LM_INLINE void lm_leaf_sep(const lm_t *lm, const lm_walk_t *w, uint16_t head, bool inside)
{
    lm_sep_ctx_t *c = w->ctx;
    const lm_boxes_t b = w->b;
    for (uint16_t pi = head; pi != LM_NIL; pi = lm->points[pi].next) {
        const lm_point_t *p = &lm->points[pi];
        if (((LM_OBSTACLE_MASK >> lm_point_type(p)) & 1u) == 0u ||
            (!inside && !lm_boxes_contain(&b, &w->g, p->x_mm, p->y_mm))) {
            continue;
        }
        if (!w->all_fresh && w->age0_us - lm_point_dt_us(p) > w->horizon_us) {
            continue;
        }
        int32_t dx = p->x_mm - c->rx, dy = p->y_mm - c->ry; /* |.| < 2^25 */
        for (uint32_t j = 0u; j < c->k; j++) {
            int64_t d = (int64_t)c->nc[j] * dx + (int64_t)c->ns[j] * dy;
            if (d < c->dmin[j]) {
                c->dmin[j] = d;
            }
        }
        c->n++;
    }
}

/* kind is a constant in each caller (lm_walk_gen_*), so the switch folds away. */
LM_INLINE void lm_leaf(const lm_t *lm, const lm_walk_t *w, lm_walk_kind_t kind, uint16_t head, bool inside)
{
    switch (kind) {
    case LM_WALK_RECT:
        lm_leaf_rect(lm, w, head, inside);
        break;
    case LM_WALK_OBST:
        lm_leaf_obst_pts(lm->points, head, w, inside);
        break;
    case LM_WALK_SEP:
        lm_leaf_sep(lm, w, head, inside);
        break;
    }
}

/* ---------------------------------------------------------------- walk */


static void lm_walk_sub_rect(const lm_t *lm, const lm_walk_t *w, unsigned l2, uint16_t ni, unsigned depth, int32_t x0,
                             int32_t y0);
static void lm_walk_sub_obst(const lm_t *lm, const lm_walk_t *w, unsigned l2, uint16_t ni, unsigned depth, int32_t x0,
                             int32_t y0);
static void lm_walk_sub_sep(const lm_t *lm, const lm_walk_t *w, unsigned l2, uint16_t ni, unsigned depth, int32_t x0,
                            int32_t y0);

/*
 * One tree. First, without a stack, down to the smallest node whose cell holds the whole box
 * (a node's children are 2^(L - 1 - depth / 2) wide on its split axis, x at even depths);
 * then depth-first from there (lm_walk_sub, one copy per query kind).
 */
static void lm_walk_gen(const lm_t *lm, const lm_walk_t *w)
{
    const lm_gen_t *gen = w->gen;
    const unsigned l2 = gen->root_log2;
    const int32_t bx0 = w->g.min_x_mm, bx1 = w->g.max_x_mm, by0 = w->g.min_y_mm, by1 = w->g.max_y_mm;
    int32_t x0 = gen->root_x_mm, y0 = gen->root_y_mm;
    uint16_t ni = gen->root;
    unsigned depth = 0u;
    const lm_node_t *n = &lm->nodes[ni];
    while (n->count == LM_NIL) {
        bool on_x = (depth & 1u) == 0u; /* even depths split x */
        int32_t mid = (on_x ? x0 : y0) + (1 << (l2 - 1u - (depth >> 1)));
        unsigned side;
        if ((on_x ? bx0 : by0) >= mid) {
            side = 1u;
            x0 = on_x ? mid : x0;
            y0 = on_x ? y0 : mid;
        } else if ((on_x ? bx1 : by1) < mid) {
            side = 0u;
        } else {
            break; /* the box straddles the split: the walk starts here */
        }
        ni = n->child[side];
        if (ni == LM_NIL) {
            return;
        }
        n = &lm->nodes[ni];
        depth++;
    }
    /* a switch, not a function pointer: the image's stack check follows direct calls only */
    switch (w->kind) {
    case LM_WALK_RECT:
        lm_walk_sub_rect(lm, w, l2, ni, depth, x0, y0);
        break;
    case LM_WALK_OBST:
        lm_walk_sub_obst(lm, w, l2, ni, depth, x0, y0);
        break;
    case LM_WALK_SEP:
        lm_walk_sub_sep(lm, w, l2, ni, depth, x0, y0);
        break;
    }
}

/* Depth-first below node ni (depth, cell origin x0, y0), which overlaps the box. A child is
 * classified before it is pushed: the parent overlaps the box, so a child does too unless its
 * split plane cuts the box off it (one compare), and only the inner-box flag facing the split
 * plane can change. Leaves are handled as they are popped (one inlined copy of the handler). */
LM_INLINE void lm_walk_sub(const lm_t *lm, const lm_walk_t *w, lm_walk_kind_t kind, unsigned l2, uint16_t ni,
                           unsigned depth, int32_t x0, int32_t y0)
{
    const lm_rect_geom_t *g = &w->g; /* the bounds in locals: stores through the handlers'
                                      * context pointers would otherwise force reloads */
    const int32_t bx0 = g->min_x_mm, bx1 = g->max_x_mm, by0 = g->min_y_mm, by1 = g->max_y_mm;
    const int32_t ix0 = g->in_min_x_mm, ix1 = g->in_max_x_mm, iy0 = g->in_min_y_mm, iy1 = g->in_max_y_mm;
    lm_frame_t st[LM_STACK];
    unsigned sp = 0u;
    for (;;) {
        const lm_node_t *n = &lm->nodes[ni];
        if (n->count != LM_NIL) {
            int32_t sx = 1 << (l2 - ((depth + 1u) >> 1)), sy = 1 << (l2 - (depth >> 1));
            bool inside = x0 >= ix0 && x0 + (sx - 1) <= ix1 && y0 >= iy0 && y0 + (sy - 1) <= iy1;
            lm_leaf(lm, w, kind, n->head, inside);
        } else {
            /* The node overlaps the box, so a child misses it only across the split plane. The
             * low child is walked next without a push, the high one pushed if it overlaps too. */
            int32_t h = 1 << (l2 - 1u - (depth >> 1)); /* child size on the split axis */
            uint16_t c0 = n->child[0], c1 = n->child[1];
            bool on_x = (depth & 1u) == 0u;
            int32_t mid = (on_x ? x0 : y0) + h;
            bool t1 = c1 != LM_NIL && mid <= (on_x ? bx1 : by1);
            bool t0 = c0 != LM_NIL && mid - 1 >= (on_x ? bx0 : by0);
            depth++;
            if (t0) {
                if (t1) {
                    st[sp++] = (lm_frame_t){c1 | depth << 16, on_x ? mid : x0, on_x ? y0 : mid};
                }
                ni = c0;
                continue;
            }
            if (t1) {
                x0 = on_x ? mid : x0;
                y0 = on_x ? y0 : mid;
                ni = c1;
                continue;
            }
        }
        if (sp == 0u) {
            return;
        }
        const lm_frame_t f = st[--sp];
        ni = (uint16_t)(f.key & 0xFFFFu);
        depth = f.key >> 16;
        x0 = f.x0;
        y0 = f.y0;
    }
}

static void lm_walk_sub_rect(const lm_t *lm, const lm_walk_t *w, unsigned l2, uint16_t ni, unsigned depth, int32_t x0,
                             int32_t y0)
{
    lm_walk_sub(lm, w, LM_WALK_RECT, l2, ni, depth, x0, y0);
}

static void lm_walk_sub_obst(const lm_t *lm, const lm_walk_t *w, unsigned l2, uint16_t ni, unsigned depth, int32_t x0,
                             int32_t y0)
{
    lm_walk_sub(lm, w, LM_WALK_OBST, l2, ni, depth, x0, y0);
}

static void lm_walk_sub_sep(const lm_t *lm, const lm_walk_t *w, unsigned l2, uint16_t ni, unsigned depth, int32_t x0,
                            int32_t y0)
{
    lm_walk_sub(lm, w, LM_WALK_SEP, l2, ni, depth, x0, y0);
}

/* Walk the live trees; skip those whose every point is older than the horizon (when asked)
 * and those whose root cell misses the box. */
static void lm_walk(const lm_t *lm, lm_walk_t *w, bool use_horizon)
{
    int64_t horizon = use_horizon ? lm->params.horizon_us : INT64_MAX;
    w->horizon_us = use_horizon ? (uint32_t)lm->params.horizon_us : UINT32_MAX;
    const lm_rect_geom_t *g = &w->g;
    lm_boxes_load(&w->b, g);
    for (uint32_t k = 0u; k < lm->g.count; k++) {
        const lm_gen_t *gen = &lm->g.gen[(lm->g.newest + LM_GENERATIONS - k) % LM_GENERATIONS];
        if (gen->root == LM_NIL) {
            continue;
        }
        int32_t x0 = gen->root_x_mm, y0 = gen->root_y_mm, last = (1 << gen->root_log2) - 1;
        if (x0 > g->max_x_mm || x0 + last < g->min_x_mm || y0 > g->max_y_mm || y0 + last < g->min_y_mm) {
            continue; /* x0 + 2^27 fits */
        }
        int64_t age0 = lm->g.now_us - gen->t_start_us; /* < k lifetimes <= 40 s */
        if (age0 - (lm->params.gen_lifetime_us - 1) > horizon) {
            continue; /* dt_us < lifetime, so its newest point is beyond the horizon */
        }
        if (w->kind == LM_WALK_OBST && !lm_obs_acc_gen(w->ctx, lm, gen)) {
            continue;
        }
        w->gen = gen;
        w->age0_us = (uint32_t)age0;
        w->all_fresh = age0 <= horizon;
        lm_walk_gen(lm, w);
    }
}

/* A query's start: its arguments (out_ok: the caller's own), then the rectangle. */
static lm_status_t lm_walk_start(const lm_t *lm, const lm_rect_t *rect, bool out_ok, lm_walk_kind_t kind, lm_walk_t *w)
{
    if (lm == NULL || rect == NULL || !out_ok) {
        return LM_ERR_ARG;
    }
    w->kind = kind;
    return lm_rect_prepare(lm, rect, &w->g);
}

/* ---------------------------------------------------------------- rectangle query */

lm_status_t lm_query_rect(const lm_t *lm, const lm_rect_t *rect, lm_hit_t *hits, size_t max_hits, size_t *n_total)
{
    lm_walk_t w;
    lm_status_t st = lm_walk_start(lm, rect, hits != NULL || max_hits == 0u, LM_WALK_RECT, &w);
    if (st != LM_OK) {
        return st;
    }
    lm_rect_ctx_t c = {hits, max_hits, 0u};
    w.ctx = &c;
    lm_walk(lm, &w, false);
    if (n_total != NULL) {
        *n_total = c.n;
    }
    return LM_OK;
}

/* ---------------------------------------------------------------- obstacle query */

lm_status_t lm_obstacle_query(const lm_t *lm, const lm_rect_t *rect, lm_obstacle_t *out)
{
    lm_walk_t w;
    lm_status_t st = lm_walk_start(lm, rect, out != NULL, LM_WALK_OBST, &w);
    if (st != LM_OK) {
        return st;
    }
    lm_obs_acc_t acc;
    lm_obs_acc_init(&acc, lm);
    w.ctx = &acc;
    lm_walk(lm, &w, true);
    lm_obs_acc_finish(&acc, &lm->params, out);
    return LM_OK;
}

/* ---------------------------------------------------------------- separator query */

/* Share of a circle on the side n.(q - c) < s, t = s / r in Q16 clamped to [-1, 1]:
 * f(t) = 1 - acos(t)/pi + t sqrt(1 - t^2)/pi (circular segment area / circle area). */
static q16_t lm_circle_share(q16_t t)
{
    t = fix_clamp(t, -FIX_ONE, FIX_ONE);
    q16_t sq = fix_sqrt(FIX_ONE - fix_mul(t, t));
    bam_t acos_bam = fix_atan2(sq, t); /* acos(t) / pi = bam / 32768 */
    if (acos_bam < 0) {
        acos_bam = FIX_BAM_HALF; /* atan2(0, -x) is reported as -180 deg; acos(-1) = +180 */
    }
    q16_t term = fix_mul(fix_mul(t, sq), 20861); /* 1/pi in Q16 = 20860.76 */
    return fix_clamp(FIX_ONE - 2 * acos_bam + term, 0, FIX_ONE);
}

lm_status_t lm_separator_query(const lm_t *lm, const lm_rect_t *rect, lm_sep_t *out)
{
    lm_walk_t w;
    lm_status_t st = lm_walk_start(lm, rect, out != NULL, LM_WALK_SEP, &w);
    if (st != LM_OK) {
        return st;
    }
    /* lm_init refuses sep_dirs outside 1..LM_MAX_DIRS; said again here, where the divisions
     * by it are (the static analyser sees one file at a time, and k, not c.k, after the walk,
     * which is handed c). */
    const uint32_t k = lm->params.sep_dirs;
    if (k == 0u || k > LM_MAX_DIRS) {
        return LM_ERR_ARG;
    }
    lm_sep_ctx_t c;
    c.k = k;
    c.rx = lm->pose.x_mm;
    c.ry = lm->pose.y_mm;
    c.n = 0u;
    for (uint32_t j = 0u; j < c.k; j++) {
        bam_t a = (bam_t)(j * 65536u / c.k);
        fix_sincos_q30(lm->pose.heading_bam + a, &c.ns[j], &c.nc[j]);
        c.dmin[j] = INT64_MAX;
    }
    w.ctx = &c;
    lm_walk(lm, &w, true);
    memset(out, 0, sizeof *out);
    out->n_obstacles = c.n;
    if (c.n == 0u) {
        out->found = false;
        out->dist_mm = INT32_MAX;
        out->free_fraction_q16 = FIX_ONE;
        return LM_OK;
    }
    /* s_j = d_j - n_j . c, with the egocentric normal and rectangle centre. */
    uint32_t best = 0u;
    int64_t best_s = INT64_MIN;
    for (uint32_t j = 0u; j < k; j++) {
        int32_t es, ec;
        fix_sincos_q30((bam_t)(j * 65536u / k), &es, &ec);
        int64_t s = c.dmin[j] - ((int64_t)ec * rect->cx_mm + (int64_t)es * rect->cy_mm);
        if (s > best_s) {
            best_s = s;
            best = j;
        }
    }
    out->found = true;
    out->dir_index = best;
    out->normal_bam = fix_bam_wrap((bam_t)(best * 65536u / k));
    out->dist_mm = (int32_t)fix_asr64(c.dmin[best], 30u) - 1;
    /* r in Q8 mm: r^2 = w h / pi, so (r * 2^8)^2 = w h * 2^16 / pi. */
    uint32_t r_q8 = fix_isqrt64((uint64_t)rect->width_mm * (uint64_t)rect->height_mm * 20861u);
    int64_t s_q8 = fix_asr64(best_s, 22u);
    int64_t t = r_q8 == 0u ? 0 : (s_q8 * 65536) / (int64_t)r_q8;
    t = t > FIX_ONE ? FIX_ONE : (t < -FIX_ONE ? -FIX_ONE : t);
    out->free_fraction_q16 = lm_circle_share((q16_t)t);
    return LM_OK;
}
