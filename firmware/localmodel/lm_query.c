/*
 * lm_query.c - the local model's queries (report 2.2): oriented rectangle, obstacle, separator.
 *
 * Traversal: each live tree is walked depth-first. A node's cell (integer points x0..x1,
 * y0..y1) is first compared with the rectangle's conservative bounding box (cheap, 32-bit).
 * Cells within the box are then compared on the rectangle's own u and v axes (exact: the
 * extremes of u and v over a box are at its corners, and u, v are linear): cells outside are
 * skipped; cells whose four corners satisfy the inclusion rule are inside entirely (the
 * rectangle is convex), so their points need no test; the rest recurse and their leaves test
 * each point with lm_rect_contains (box reject first, then the exact rule).
 */
#include "localmodel/lm.h"

#include <string.h>

#define LM_STACK 64 /* > max depth 2 * (LM_MAX_ROOT_LOG2 - 3) + 1 */

lm_status_t lm_rect_prepare(const lm_t *lm, const lm_rect_t *r, lm_rect_geom_t *g)
{
    if (lm == NULL || r == NULL || g == NULL) {
        return LM_ERR_ARG;
    }
    if (r->width_mm <= 0 || r->height_mm <= 0 || r->width_mm > LM_RECT_MAX_MM ||
        r->height_mm > LM_RECT_MAX_MM || r->cx_mm < -LM_RECT_MAX_MM || r->cx_mm > LM_RECT_MAX_MM ||
        r->cy_mm < -LM_RECT_MAX_MM || r->cy_mm > LM_RECT_MAX_MM) {
        return LM_ERR_RECT;
    }
    int32_t rc, rs;
    fix_sincos_q30(lm->pose.heading_bam, &rs, &rc);
    g->rob_x_mm = lm->pose.x_mm;
    g->rob_y_mm = lm->pose.y_mm;
    g->rob_cos_q30 = rc;
    g->rob_sin_q30 = rs;
    int64_t ox = fix_round_shift64((int64_t)rc * r->cx_mm - (int64_t)rs * r->cy_mm, 30u);
    int64_t oy = fix_round_shift64((int64_t)rs * r->cx_mm + (int64_t)rc * r->cy_mm, 30u);
    g->c_x_mm = (int32_t)(lm->pose.x_mm + ox); /* |pose| <= 2^24, |offset| <= 2^15: fits */
    g->c_y_mm = (int32_t)(lm->pose.y_mm + oy);
    bam_t theta = fix_bam_wrap(lm->pose.heading_bam + fix_bam_wrap(r->heading_bam));
    fix_sincos_q30(theta, &g->sin_q30, &g->cos_q30);
    g->half_w_q30x2 = (int64_t)r->width_mm << 30;
    g->half_h_q30x2 = (int64_t)r->height_mm << 30;
    /* Bounding box: half extents (|c| w + |s| h) / 2 and (|s| w + |c| h) / 2, rounded up,
     * plus 2 mm for the Q30 error; it only prunes, so it may be loose. */
    int64_t ac = g->cos_q30 < 0 ? -(int64_t)g->cos_q30 : g->cos_q30;
    int64_t as = g->sin_q30 < 0 ? -(int64_t)g->sin_q30 : g->sin_q30;
    int32_t ex = (int32_t)((ac * r->width_mm + as * r->height_mm) >> 31) + 2;
    int32_t ey = (int32_t)((as * r->width_mm + ac * r->height_mm) >> 31) + 2;
    g->min_x_mm = g->c_x_mm - ex;
    g->max_x_mm = g->c_x_mm + ex;
    g->min_y_mm = g->c_y_mm - ey;
    g->max_y_mm = g->c_y_mm + ey;
    return LM_OK;
}

void lm_to_ego(const lm_rect_geom_t *g, int32_t x_mm, int32_t y_mm, int32_t *ex, int32_t *ey)
{
    int32_t dx = x_mm - g->rob_x_mm, dy = y_mm - g->rob_y_mm; /* |.| < 2^25 */
    *ex = (int32_t)fix_round_shift64((int64_t)g->rob_cos_q30 * dx + (int64_t)g->rob_sin_q30 * dy, 30u);
    *ey = (int32_t)fix_round_shift64((int64_t)g->rob_cos_q30 * dy - (int64_t)g->rob_sin_q30 * dx, 30u);
}

/* ---------------------------------------------------------------- traversal */

typedef void (*lm_visit_fn)(void *ctx, const lm_t *lm, const lm_gen_t *gen, uint16_t pi);

typedef struct {
    uint16_t node;
    uint8_t depth;
    uint8_t inside;
    int32_t x0, y0;
} lm_frame_t;

enum { LM_CELL_OUT, LM_CELL_PART, LM_CELL_IN };

static int lm_classify(const lm_rect_geom_t *g, int32_t x0, int32_t y0, int32_t sx, int32_t sy)
{
    int32_t x1 = x0 + (sx - 1), y1 = y0 + (sy - 1);
    if (x0 > g->max_x_mm || x1 < g->min_x_mm || y0 > g->max_y_mm || y1 < g->min_y_mm) {
        return LM_CELL_OUT;
    }
    if (x0 < g->min_x_mm || x1 > g->max_x_mm || y0 < g->min_y_mm || y1 > g->max_y_mm) {
        /* Sticks out of the bounding box, so not inside; the exact u/v reject would cost
         * more than it saves on these (mostly large) cells: leaves test points anyway. */
        return LM_CELL_PART;
    }
    /* int32 operands (|x0 - c| < 2^28 once the box test passed), so every product is one
     * 32x32->64 multiply on the 32-bit target. */
    int32_t dx = x0 - g->c_x_mm, dy = y0 - g->c_y_mm;
    int32_t c = g->cos_q30, s = g->sin_q30;
    int64_t u0 = (int64_t)c * dx + (int64_t)s * dy, v0 = (int64_t)c * dy - (int64_t)s * dx;
    int64_t ux = (int64_t)c * (sx - 1), uy = (int64_t)s * (sy - 1); /* steps along x, y */
    int64_t vx = -(int64_t)s * (sx - 1), vy = (int64_t)c * (sy - 1);
    int64_t umin = u0 + (ux < 0 ? ux : 0) + (uy < 0 ? uy : 0);
    int64_t umax = u0 + (ux > 0 ? ux : 0) + (uy > 0 ? uy : 0);
    int64_t vmin = v0 + (vx < 0 ? vx : 0) + (vy < 0 ? vy : 0);
    int64_t vmax = v0 + (vx > 0 ? vx : 0) + (vy > 0 ? vy : 0);
    int64_t W = g->half_w_q30x2, H = g->half_h_q30x2;
    if (2 * umin > W || 2 * umax < -W || 2 * vmin > H || 2 * vmax < -H) {
        return LM_CELL_OUT;
    }
    if (2 * umin >= -W && 2 * umax <= W && 2 * vmin >= -H && 2 * vmax <= H) {
        return LM_CELL_IN;
    }
    return LM_CELL_PART;
}

/* Visit every point of `gen` that satisfies the inclusion rule. */
static void lm_walk_gen(const lm_t *lm, const lm_gen_t *gen, const lm_rect_geom_t *g,
                        lm_visit_fn visit, void *ctx)
{
    lm_frame_t st[LM_STACK];
    unsigned sp = 0u;
    unsigned l2 = gen->root_log2;
    st[sp++] = (lm_frame_t){ gen->root, 0u, 0u, gen->root_x_mm, gen->root_y_mm };
    while (sp > 0u) {
        lm_frame_t f = st[--sp];
        const lm_node_t *n = &lm->nodes[f.node];
        int32_t sx = 1 << (l2 - (f.depth + 1u) / 2u), sy = 1 << (l2 - f.depth / 2u);
        bool inside = f.inside != 0u;
        if (!inside) {
            int cls = lm_classify(g, f.x0, f.y0, sx, sy);
            if (cls == LM_CELL_OUT) {
                continue;
            }
            inside = cls == LM_CELL_IN;
        }
        if (n->count != LM_NIL) {
            for (uint16_t p = n->head; p != LM_NIL; p = lm->points[p].next) {
                const lm_point_t *pt = &lm->points[p];
                if (inside || lm_rect_contains(g, pt->x_mm, pt->y_mm)) {
                    visit(ctx, lm, gen, p);
                }
            }
            continue;
        }
        bool xs = (f.depth & 1u) == 0u;
        for (unsigned s = 2u; s-- > 0u;) {
            if (n->child[s] == LM_NIL || sp >= LM_STACK) {
                continue; /* the stack bound exceeds the deepest possible tree */
            }
            int32_t off = (int32_t)s * (xs ? sx : sy) / 2;
            st[sp++] = (lm_frame_t){ n->child[s], (uint8_t)(f.depth + 1u), (uint8_t)inside,
                                     f.x0 + (xs ? off : 0), f.y0 + (xs ? 0 : off) };
        }
    }
}

/* Walk the live trees; skip those whose every point is older than min_t_us. */
static void lm_walk(const lm_t *lm, const lm_rect_geom_t *g, int64_t min_t_us, lm_visit_fn visit,
                    void *ctx)
{
    for (uint32_t k = 0u; k < lm->g.count; k++) {
        const lm_gen_t *gen = &lm->g.gen[(lm->g.newest + LM_GENERATIONS - k) % LM_GENERATIONS];
        if (gen->root == LM_NIL) {
            continue;
        }
        if (gen->t_start_us + lm->params.gen_lifetime_us - 1 < min_t_us) {
            continue; /* dt_us < lifetime, so its newest point is older than min_t_us */
        }
        lm_walk_gen(lm, gen, g, visit, ctx);
    }
}

static uint32_t lm_serial(const lm_gen_t *gen, uint16_t pi)
{
    return gen->pt_start + (((uint32_t)pi - gen->pt_start) & (LM_MAX_POINTS - 1u));
}

/* ---------------------------------------------------------------- rectangle query */

typedef struct {
    const lm_rect_geom_t *g;
    lm_hit_t *hits;
    size_t max_hits, n;
} lm_rect_ctx_t;

static void lm_visit_rect(void *vctx, const lm_t *lm, const lm_gen_t *gen, uint16_t pi)
{
    lm_rect_ctx_t *c = vctx;
    if (c->n < c->max_hits) {
        const lm_point_t *p = &lm->points[pi];
        lm_hit_t *h = &c->hits[c->n];
        lm_to_ego(c->g, p->x_mm, p->y_mm, &h->ego_x_mm, &h->ego_y_mm);
        h->t_us = gen->t_start_us + p->dt_us;
        h->frame_id = p->frame_id;
        h->serial = lm_serial(gen, pi);
        h->type = (lm_type_t)p->type;
    }
    c->n++;
}

lm_status_t lm_query_rect(const lm_t *lm, const lm_rect_t *rect, lm_hit_t *hits, size_t max_hits,
                          size_t *n_total)
{
    if (lm == NULL || rect == NULL || (hits == NULL && max_hits > 0u)) {
        return LM_ERR_ARG;
    }
    lm_rect_geom_t g;
    lm_status_t st = lm_rect_prepare(lm, rect, &g);
    if (st != LM_OK) {
        return st;
    }
    lm_rect_ctx_t c = { &g, hits, max_hits, 0u };
    lm_walk(lm, &g, INT64_MIN, lm_visit_rect, &c);
    if (n_total != NULL) {
        *n_total = c.n;
    }
    return LM_OK;
}

/* ---------------------------------------------------------------- obstacle query */

void lm_obs_acc_init(lm_obs_acc_t *acc, const lm_t *lm)
{
    acc->now_us = lm->g.now_us;
    acc->horizon_us = lm->params.horizon_us;
    memset(acc->type_w_q16, 0, sizeof acc->type_w_q16);
    acc->clear_w_q16 = 0u;
    acc->n_used = acc->n_clear_ignored = 0u;
    acc->overflow = false;
    acc->cache_t_us = INT64_MIN;
    acc->cache_w_q16 = 0u;
    acc->slots_used = 0u;
    memset(acc->used, 0, sizeof acc->used); /* key, has_obst, clear_* are set on first use */
}

/* Slot of frame_id, created if absent; LM_OBS_FRAME_SLOTS when the table is full. */
static uint32_t lm_frame_slot(lm_obs_acc_t *acc, uint32_t frame_id, bool *created)
{
    uint32_t i = (frame_id * 2654435761u) >> 24; /* Knuth's multiplicative hash, 8 bits */
    for (uint32_t n = 0u; n < LM_OBS_FRAME_SLOTS; n++, i = (i + 1u) & (LM_OBS_FRAME_SLOTS - 1u)) {
        if (!acc->used[i]) {
            if (acc->slots_used >= LM_OBS_FRAME_SLOTS - 1u) {
                break; /* keep one hole so probing always ends */
            }
            acc->used[i] = 1u;
            acc->key[i] = frame_id;
            acc->has_obst[i] = 0u;
            acc->clear_w[i] = 0u;
            acc->clear_n[i] = 0u;
            acc->slots_used++;
            *created = true;
            return i;
        }
        if (acc->key[i] == frame_id) {
            *created = false;
            return i;
        }
    }
    acc->overflow = true;
    return LM_OBS_FRAME_SLOTS;
}

void lm_obs_acc_add(lm_obs_acc_t *acc, lm_type_t type, int64_t t_us, uint32_t frame_id)
{
    int64_t age_us = acc->now_us - t_us;
    if (age_us > acc->horizon_us || age_us < 0 || (unsigned)type >= (unsigned)LM_TYPE_COUNT) {
        return;
    }
    uint32_t w;
    if (t_us == acc->cache_t_us) {
        w = acc->cache_w_q16;
    } else {
        /* age in ms rounded to nearest; age_us <= 10 s fits int32 */
        w = (uint32_t)fix_pow_tenth_q16(((int32_t)age_us + 500) / 1000);
        acc->cache_t_us = t_us;
        acc->cache_w_q16 = w;
    }
    bool created = false;
    if (type == LM_TYPE_CLEAR) {
        uint32_t s = lm_frame_slot(acc, frame_id, &created);
        if (s == LM_OBS_FRAME_SLOTS) {
            acc->type_w_q16[LM_TYPE_CLEAR] += w; /* untracked frame: counts */
            acc->n_used++;
        } else if (acc->has_obst[s]) {
            acc->n_clear_ignored++;
        } else {
            acc->clear_w[s] += w;
            acc->clear_n[s]++;
            acc->clear_w_q16 += w;
            acc->n_used++;
        }
        return;
    }
    acc->type_w_q16[type] += w;
    acc->n_used++;
    if (lm_type_is_obstacle(type)) {
        uint32_t s = lm_frame_slot(acc, frame_id, &created);
        if (s != LM_OBS_FRAME_SLOTS && !acc->has_obst[s]) {
            /* This frame's clear points seen so far were in front of this obstacle. */
            acc->has_obst[s] = 1u;
            acc->clear_w_q16 -= acc->clear_w[s];
            acc->n_used -= acc->clear_n[s];
            acc->n_clear_ignored += acc->clear_n[s];
        }
    }
}

void lm_obs_acc_finish(const lm_obs_acc_t *acc, const lm_params_t *params, lm_obstacle_t *out)
{
    uint32_t w[LM_TYPE_COUNT];
    memcpy(w, acc->type_w_q16, sizeof w);
    w[LM_TYPE_CLEAR] += acc->clear_w_q16;
    uint32_t total = 0u, obst = 0u;
    for (unsigned i = 0u; i < LM_TYPE_COUNT; i++) {
        total += w[i]; /* <= LM_MAX_POINTS * 2^16 = 2^30: no overflow */
        obst += lm_type_is_obstacle((lm_type_t)i) ? w[i] : 0u;
    }
    for (unsigned i = 0u; i < LM_TYPE_COUNT; i++) {
        out->type_prob_q16[i] =
            (w[i] == 0u || total == 0u) ? 0 : fix_muldiv((int32_t)w[i], FIX_ONE, (int32_t)total);
    }
    out->obstacle_prob_q16 =
        (obst == 0u || total == 0u) ? 0 : fix_muldiv((int32_t)obst, FIX_ONE, (int32_t)total);
    out->total_weight_q16 = (q16_t)total;
    out->n_used = acc->n_used;
    out->n_clear_ignored = acc->n_clear_ignored;
    out->frames_overflow = acc->overflow;
    if (total == 0u || (q16_t)total < params->min_weight_q16) {
        out->verdict = LM_UNKNOWN;
    } else {
        out->verdict = out->obstacle_prob_q16 >= params->obstacle_threshold_q16 ? LM_OBSTACLE : LM_FREE;
    }
}

static void lm_visit_obs(void *vctx, const lm_t *lm, const lm_gen_t *gen, uint16_t pi)
{
    const lm_point_t *p = &lm->points[pi];
    lm_obs_acc_add(vctx, (lm_type_t)p->type, gen->t_start_us + p->dt_us, p->frame_id);
}

lm_status_t lm_obstacle_query(const lm_t *lm, const lm_rect_t *rect, lm_obstacle_t *out)
{
    if (lm == NULL || rect == NULL || out == NULL) {
        return LM_ERR_ARG;
    }
    lm_rect_geom_t g;
    lm_status_t st = lm_rect_prepare(lm, rect, &g);
    if (st != LM_OK) {
        return st;
    }
    lm_obs_acc_t acc;
    lm_obs_acc_init(&acc, lm);
    lm_walk(lm, &g, lm->g.now_us - lm->params.horizon_us, lm_visit_obs, &acc);
    lm_obs_acc_finish(&acc, &lm->params, out);
    return LM_OK;
}

/* ---------------------------------------------------------------- separator query */

typedef struct {
    uint32_t k;
    int64_t min_t_us;
    int32_t rx, ry;
    int32_t nc[LM_MAX_DIRS], ns[LM_MAX_DIRS]; /* normals in the odometric frame, Q30 */
    int64_t dmin[LM_MAX_DIRS];                /* min n.p, Q30 mm */
    uint32_t n;
} lm_sep_ctx_t;

static void lm_visit_sep(void *vctx, const lm_t *lm, const lm_gen_t *gen, uint16_t pi)
{
    lm_sep_ctx_t *c = vctx;
    const lm_point_t *p = &lm->points[pi];
    if (!lm_type_is_obstacle((lm_type_t)p->type) || gen->t_start_us + p->dt_us < c->min_t_us) {
        return;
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
    if (lm == NULL || rect == NULL || out == NULL) {
        return LM_ERR_ARG;
    }
    lm_rect_geom_t g;
    lm_status_t st = lm_rect_prepare(lm, rect, &g);
    if (st != LM_OK) {
        return st;
    }
    lm_sep_ctx_t c;
    c.k = lm->params.sep_dirs;
    c.min_t_us = lm->g.now_us - lm->params.horizon_us;
    c.rx = lm->pose.x_mm;
    c.ry = lm->pose.y_mm;
    c.n = 0u;
    for (uint32_t j = 0u; j < c.k; j++) {
        bam_t a = (bam_t)(j * 65536u / c.k);
        fix_sincos_q30(lm->pose.heading_bam + a, &c.ns[j], &c.nc[j]);
        c.dmin[j] = INT64_MAX;
    }
    lm_walk(lm, &g, c.min_t_us, lm_visit_sep, &c);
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
    for (uint32_t j = 0u; j < c.k; j++) {
        int32_t es, ec;
        fix_sincos_q30((bam_t)(j * 65536u / c.k), &es, &ec);
        int64_t s = c.dmin[j] - ((int64_t)ec * rect->cx_mm + (int64_t)es * rect->cy_mm);
        if (s > best_s) {
            best_s = s;
            best = j;
        }
    }
    out->found = true;
    out->dir_index = best;
    out->normal_bam = fix_bam_wrap((bam_t)(best * 65536u / c.k));
    out->dist_mm = (int32_t)fix_asr64(c.dmin[best], 30u) - 1;
    /* r in Q8 mm: r^2 = w h / pi, so (r * 2^8)^2 = w h * 2^16 / pi. */
    uint32_t r_q8 = fix_isqrt64((uint64_t)rect->width_mm * (uint64_t)rect->height_mm * 20861u);
    int64_t s_q8 = fix_asr64(best_s, 22u);
    int64_t t = r_q8 == 0u ? 0 : (s_q8 * 65536) / (int64_t)r_q8;
    t = t > FIX_ONE ? FIX_ONE : (t < -FIX_ONE ? -FIX_ONE : t);
    out->free_fraction_q16 = lm_circle_share((q16_t)t);
    return LM_OK;
}
