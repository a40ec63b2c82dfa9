/*
 * lm_query.c - the local model's queries (report 2.2): oriented rectangle, obstacle, separator.
 *
 * Traversal: each live tree is walked depth-first. A child is classified before it is pushed:
 * its cell (integer points x0..x1, y0..y1) against the rectangle's conservative bounding box
 * (cheap, 32-bit): disjoint cells are never pushed; cells inside the box whose four corners
 * satisfy the inclusion rule are inside entirely (the rule's region is convex: u and v are
 * exact linear functions), so their subtree's points need no test; the rest are partial and
 * their leaves test each point with lm_rect_contains (box, Q15 pre-test, exact rule). Leaves
 * go to one handler per query (rect, obstacle, separator) through a switch, not a pointer, so
 * the per-point work is inlined.
 *
 * Ages: a generation's points have dt_us in [0, lifetime), so with A = now - t_start (int32:
 * live generations started less than k lifetimes ago) a point's age is A - dt_us in 32 bits;
 * a generation with A <= horizon has every point within the horizon (no per-point test) and
 * one with A - lifetime + 1 > horizon has none (skipped whole).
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
    g->cos_q15 = fix_round_shift32(g->cos_q30, 15u);
    g->sin_q15 = fix_round_shift32(g->sin_q30, 15u);
    g->half_w_q15 = r->width_mm << 14; /* <= 20000 * 2^14 < 2^29 */
    g->half_h_q15 = r->height_mm << 14;
    g->quick_margin_q15 = (ex + ey + 1) / 2;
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

typedef enum { LM_WALK_RECT, LM_WALK_OBST, LM_WALK_SEP } lm_walk_kind_t;

typedef struct {
    lm_rect_geom_t g;
    lm_walk_kind_t kind;
    void *ctx;
    /* per generation, set by lm_walk */
    const lm_gen_t *gen;
    uint32_t age0_us;  /* now - gen start */
    bool all_fresh;    /* every point of the generation is within the horizon */
    uint32_t horizon_us;
} lm_walk_t;

/* A pending cell. side: which bounding-box sides the cell still crosses (LM_SIDE_*); 0 means
 * the cell lies within the box, and then its corners decide LM_SIDE_IN. */
typedef struct {
    uint16_t node;
    uint8_t depth;
    uint8_t side;
    int32_t x0, y0;
} lm_frame_t;

enum {
    LM_SIDE_XLO = 1, /* x0 < min_x */
    LM_SIDE_XHI = 2, /* x1 > max_x */
    LM_SIDE_YLO = 4,
    LM_SIDE_YHI = 8,
    LM_SIDE_IN = 16, /* every point of the cell satisfies the rule */
};

/* Cell x0..x1, y0..y1 lies within the box: inside the rectangle iff its four corners are. */
static unsigned lm_corners_in(const lm_rect_geom_t *g, int32_t x0, int32_t y0, int32_t x1, int32_t y1)
{
    return lm_rect_contains(g, x0, y0) && lm_rect_contains(g, x1, y0) && lm_rect_contains(g, x0, y1) &&
                   lm_rect_contains(g, x1, y1)
               ? LM_SIDE_IN
               : 0u;
}

static uint32_t lm_serial(const lm_gen_t *gen, uint16_t pi)
{
    return gen->pt_start + (((uint32_t)pi - gen->pt_start) & (LM_MAX_POINTS - 1u));
}

/* ---------------------------------------------------------------- obstacle accumulator */

/* round(0.1^(64 h / 1000) * 2^30), h = 0..80; beyond, every weight rounds to 0 in Q16.
 * Generated in double precision; test_lm.c checks lm_weight_q16 against libm for every ms. */
static const uint32_t lm_tenth_hi_q30[81] = {
    1073741824, 926616160, 799649868, 690080682, 595524825, 513925148, 443506378, 382736490,
    330293380, 285036102, 245980041, 212275499, 183189202, 158088351, 136426856, 117733450,
    101601442, 87679864, 75665842, 65297999, 56350772, 48629507, 41966222, 36215949, 31253587,
    26971175, 23275546, 20086297, 17334043, 14958907, 12909216, 11140377, 9613906, 8296595,
    7159783, 6178739, 5332119, 4601505, 3971000, 3426888, 2957331, 2552113, 2202419, 1900640,
    1640212, 1415467, 1221518, 1054144, 909704, 785055, 677485, 584655, 504545, 435411, 375751,
    324265, 279834, 241490, 208401, 179846, 155203, 133937, 115585, 99747, 86080, 74285, 64106,
    55322, 47742, 41200, 35555, 30683, 26479, 22851, 19720, 17018, 14686, 12674, 10937, 9438,
    8145,
};

/* round(0.1^(l / 1000) * 2^30), l = 0..63. */
static const uint32_t lm_tenth_lo_q30[64] = {
    1073741824, 1071272286, 1068808428, 1066350237, 1063897700, 1061450803, 1059009534,
    1056573880, 1054143827, 1051719364, 1049300476, 1046887152, 1044479378, 1042077142,
    1039680432, 1037289233, 1034903534, 1032523322, 1030148584, 1027779308, 1025415481,
    1023057091, 1020704125, 1018356571, 1016014416, 1013677647, 1011346253, 1009020222,
    1006699539, 1004384195, 1002074175, 999769469, 997470063, 995175945, 992887104, 990603527,
    988325202, 986052117, 983784260, 981521619, 979264182, 977011937, 974764872, 972522975,
    970286234, 968054638, 965828174, 963606831, 961390597, 959179459, 956973408, 954772430,
    952576515, 950385649, 948199823, 946019024, 943843241, 941672461, 939506675, 937345869,
    935190034, 933039156, 930893226, 928752231,
};

uint32_t lm_weight_q16(uint32_t age_ms)
{
    uint32_t h = age_ms >> 6;
    if (h > 80u) {
        return 0u; /* 0.1^5.184 * 2^16 < 0.5 */
    }
    /* Q30 * Q30 = Q60 -> Q16: round by adding 2^43, i.e. 2^11 to the high word (no carry
     * can come from the low word), then >> 12 of the high word. Table error 2^-31 each:
     * the result is the correctly rounded value (max |error| 0.49985 LSB over 0..10 s). */
    uint64_t p = (uint64_t)lm_tenth_hi_q30[h] * lm_tenth_lo_q30[age_ms & 63u];
    return ((uint32_t)(p >> 32) + 2048u) >> 12;
}

/* lm_ratio_q16 with k = 32 - fix_bitlen32(total) given. */
static q16_t lm_ratio_k(uint32_t w, uint32_t total, unsigned k)
{
    /* floor(w * 2^17 / total) by long division, k bits a step: r < total < 2^(32 - k), so
     * r << k fits 32 bits (k >= 2 as total <= 2^30); then (q + 1) >> 1 rounds ties up, as
     * fix_muldiv does (for odd totals the two roundings agree: the remainder is an integer). */
    uint32_t q = w >= total ? 1u : 0u;
    uint32_t r = w - q * total;
    for (unsigned bits = 17u; bits > 0u;) {
        unsigned st = bits < k ? bits : k;
        r <<= st;
        uint32_t d = r / total;
        r -= d * total;
        q = (q << st) | d;
        bits -= st;
    }
    return (q16_t)((q + 1u) >> 1);
}

q16_t lm_ratio_q16(uint32_t w, uint32_t total)
{
    return lm_ratio_k(w, total, 32u - fix_bitlen32(total));
}

void lm_obs_acc_init(lm_obs_acc_t *acc, const lm_t *lm)
{
    acc->now_us = lm->g.now_us;
    acc->horizon_us = lm->params.horizon_us;
    memset(acc->type_w_q16, 0, sizeof acc->type_w_q16);
    acc->clear_w_q16 = 0u;
    acc->n_used = acc->n_clear_ignored = 0u;
    acc->overflow = false;
    acc->slots_used = 0u;
    memset(acc->used, 0, sizeof acc->used); /* key, has_obst, clear_* are set on first use */
}

/* Slot of frame_id, created if absent; LM_OBS_FRAME_SLOTS when LM_OBS_FRAME_MAX frames are
 * already tracked. The load cap bounds every probe sequence well below the table size. */
static uint32_t lm_frame_slot(lm_obs_acc_t *acc, uint32_t frame_id)
{
    const uint32_t mask = LM_OBS_FRAME_SLOTS - 1u;
    uint32_t i = (frame_id * 2654435761u) >> 24; /* Knuth's multiplicative hash, 8 bits */
    _Static_assert(LM_OBS_FRAME_SLOTS == 256u && LM_OBS_FRAME_MAX < LM_OBS_FRAME_SLOTS, "hash");
    for (uint32_t n = 0u; n < LM_OBS_FRAME_SLOTS; n++, i = (i + 1u) & mask) {
        uint32_t bit = 1u << (i & 31u);
        if ((acc->used[i >> 5] & bit) == 0u) {
            if (acc->slots_used >= LM_OBS_FRAME_MAX) {
                break; /* holes remain, so probing always ends */
            }
            acc->used[i >> 5] |= bit;
            acc->has_obst[i >> 5] &= ~bit;
            acc->key[i] = frame_id;
            acc->clear_w[i] = 0u;
            acc->clear_n[i] = 0u;
            acc->slots_used++;
            return i;
        }
        if (acc->key[i] == frame_id) {
            return i;
        }
    }
    acc->overflow = true;
    return LM_OBS_FRAME_SLOTS;
}

/* One point of age age_us (0 <= age <= horizon checked by the caller), type < LM_TYPE_COUNT. */
static inline void lm_acc_point(lm_obs_acc_t *acc, unsigned type, uint32_t age_us, uint32_t frame_id)
{
    uint32_t w = lm_weight_q16((age_us + 500u) / 1000u); /* age to the nearest ms */
    if (type == LM_TYPE_CLEAR) {
        uint32_t s = lm_frame_slot(acc, frame_id);
        if (s == LM_OBS_FRAME_SLOTS) {
            acc->type_w_q16[LM_TYPE_CLEAR] += w; /* untracked frame: counts */
            acc->n_used++;
        } else if ((acc->has_obst[s >> 5] >> (s & 31u)) & 1u) {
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
    if ((LM_OBSTACLE_MASK >> type) & 1u) {
        uint32_t s = lm_frame_slot(acc, frame_id);
        if (s != LM_OBS_FRAME_SLOTS && ((acc->has_obst[s >> 5] >> (s & 31u)) & 1u) == 0u) {
            /* This frame's clear points seen so far were in front of this obstacle. */
            acc->has_obst[s >> 5] |= 1u << (s & 31u);
            acc->clear_w_q16 -= acc->clear_w[s];
            acc->n_used -= acc->clear_n[s];
            acc->n_clear_ignored += acc->clear_n[s];
        }
    }
}

void lm_obs_acc_add(lm_obs_acc_t *acc, lm_type_t type, int64_t t_us, uint32_t frame_id)
{
    int64_t age_us = acc->now_us - t_us;
    if (age_us > acc->horizon_us || age_us < 0 || (unsigned)type >= (unsigned)LM_TYPE_COUNT) {
        return;
    }
    lm_acc_point(acc, (unsigned)type, (uint32_t)age_us, frame_id); /* age <= 10 s */
}

void lm_obs_acc_finish(const lm_obs_acc_t *acc, const lm_params_t *params, lm_obstacle_t *out)
{
    uint32_t w[LM_TYPE_COUNT];
    memcpy(w, acc->type_w_q16, sizeof w);
    w[LM_TYPE_CLEAR] += acc->clear_w_q16;
    uint32_t total = 0u, obst = 0u;
    for (unsigned i = 0u; i < LM_TYPE_COUNT; i++) {
        total += w[i]; /* <= LM_MAX_POINTS * 2^16 = 2^30: no overflow */
        obst += ((LM_OBSTACLE_MASK >> i) & 1u) ? w[i] : 0u;
    }
    unsigned k = 32u - fix_bitlen32(total);
    for (unsigned i = 0u; i < LM_TYPE_COUNT; i++) {
        out->type_prob_q16[i] = (w[i] == 0u || total == 0u) ? 0 : lm_ratio_k(w[i], total, k);
    }
    out->obstacle_prob_q16 = (obst == 0u || total == 0u) ? 0 : lm_ratio_k(obst, total, k);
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

static void lm_leaf_rect(const lm_t *lm, const lm_walk_t *w, uint16_t head, bool inside)
{
    lm_rect_ctx_t *c = w->ctx;
    for (uint16_t pi = head; pi != LM_NIL; pi = lm->points[pi].next) {
        const lm_point_t *p = &lm->points[pi];
        if (!inside && !lm_rect_contains(&w->g, p->x_mm, p->y_mm)) {
            continue;
        }
        if (c->n < c->max_hits) {
            lm_hit_t *h = &c->hits[c->n];
            lm_to_ego(&w->g, p->x_mm, p->y_mm, &h->ego_x_mm, &h->ego_y_mm);
            h->t_us = w->gen->t_start_us + p->dt_us;
            h->frame_id = p->frame_id;
            h->serial = lm_serial(w->gen, pi);
            h->type = (lm_type_t)p->type;
        }
        c->n++;
    }
}

static void lm_leaf_obst(const lm_t *lm, const lm_walk_t *w, uint16_t head, bool inside)
{
    lm_obs_acc_t *acc = w->ctx;
    for (uint16_t pi = head; pi != LM_NIL; pi = lm->points[pi].next) {
        const lm_point_t *p = &lm->points[pi];
        if (!inside && !lm_rect_contains(&w->g, p->x_mm, p->y_mm)) {
            continue;
        }
        uint32_t age = w->age0_us - p->dt_us; /* dt <= now - start: no wrap */
        if (!w->all_fresh && age > w->horizon_us) {
            continue;
        }
        lm_acc_point(acc, p->type, age, p->frame_id);
    }
}

static void lm_leaf_sep(const lm_t *lm, const lm_walk_t *w, uint16_t head, bool inside)
{
    lm_sep_ctx_t *c = w->ctx;
    for (uint16_t pi = head; pi != LM_NIL; pi = lm->points[pi].next) {
        const lm_point_t *p = &lm->points[pi];
        if (((LM_OBSTACLE_MASK >> p->type) & 1u) == 0u ||
            (!inside && !lm_rect_contains(&w->g, p->x_mm, p->y_mm))) {
            continue;
        }
        if (!w->all_fresh && w->age0_us - p->dt_us > w->horizon_us) {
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

static void lm_leaf(const lm_t *lm, const lm_walk_t *w, uint16_t head, bool inside)
{
    switch (w->kind) {
    case LM_WALK_RECT:
        lm_leaf_rect(lm, w, head, inside);
        break;
    case LM_WALK_OBST:
        lm_leaf_obst(lm, w, head, inside);
        break;
    case LM_WALK_SEP:
        lm_leaf_sep(lm, w, head, inside);
        break;
    }
}

/* ---------------------------------------------------------------- walk */

static void lm_walk_gen(const lm_t *lm, const lm_walk_t *w)
{
    const lm_gen_t *gen = w->gen;
    const lm_rect_geom_t *g = &w->g;
    lm_frame_t st[LM_STACK];
    unsigned sp = 0u;
    unsigned l2 = gen->root_log2;
    int32_t rx0 = gen->root_x_mm, ry0 = gen->root_y_mm, rsz = 1 << l2; /* x0 + 2^27 fits */
    int32_t rx1 = rx0 + (rsz - 1), ry1 = ry0 + (rsz - 1);
    if (rx0 > g->max_x_mm || rx1 < g->min_x_mm || ry0 > g->max_y_mm || ry1 < g->min_y_mm) {
        return;
    }
    unsigned side = (rx0 < g->min_x_mm ? LM_SIDE_XLO : 0u) | (rx1 > g->max_x_mm ? LM_SIDE_XHI : 0u) |
                    (ry0 < g->min_y_mm ? LM_SIDE_YLO : 0u) | (ry1 > g->max_y_mm ? LM_SIDE_YHI : 0u);
    if (side == 0u) {
        side = lm_corners_in(g, rx0, ry0, rx1, ry1);
    }
    st[sp++] = (lm_frame_t){ gen->root, 0u, (uint8_t)side, rx0, ry0 };
    while (sp > 0u) {
        lm_frame_t f = st[--sp];
        const lm_node_t *n = &lm->nodes[f.node];
        if (n->count != LM_NIL) {
            lm_leaf(lm, w, n->head, (f.side & LM_SIDE_IN) != 0u);
            continue;
        }
        /*
         * Children halve the cell on x (even depth) or y (odd depth). The parent overlaps the
         * box, so a child does too unless the split plane cuts the box off it: one compare.
         * Only the side facing the split plane can change.
         */
        unsigned d1 = f.depth + 1u;
        uint16_t c0 = n->child[0], c1 = n->child[1];
        if (sp + 2u > LM_STACK) {
            continue; /* cannot happen: the stack bound exceeds the deepest possible tree */
        }
        if ((f.depth & 1u) == 0u) {
            int32_t h = 1 << (l2 - (d1 + 1u) / 2u); /* child width */
            int32_t mid = f.x0 + h, y1 = f.y0 + ((1 << (l2 - d1 / 2u)) - 1);
            if (c1 != LM_NIL && mid <= g->max_x_mm) {
                unsigned sd = f.side;
                if (!(sd & LM_SIDE_IN)) {
                    sd &= ~(unsigned)LM_SIDE_XLO;
                    sd |= mid < g->min_x_mm ? LM_SIDE_XLO : 0u;
                    if (sd == 0u) {
                        sd = lm_corners_in(g, mid, f.y0, mid + (h - 1), y1);
                    }
                }
                st[sp++] = (lm_frame_t){ c1, (uint8_t)d1, (uint8_t)sd, mid, f.y0 };
            }
            if (c0 != LM_NIL && mid - 1 >= g->min_x_mm) {
                unsigned sd = f.side;
                if (!(sd & LM_SIDE_IN)) {
                    sd &= ~(unsigned)LM_SIDE_XHI;
                    sd |= mid - 1 > g->max_x_mm ? LM_SIDE_XHI : 0u;
                    if (sd == 0u) {
                        sd = lm_corners_in(g, f.x0, f.y0, mid - 1, y1);
                    }
                }
                st[sp++] = (lm_frame_t){ c0, (uint8_t)d1, (uint8_t)sd, f.x0, f.y0 };
            }
        } else {
            int32_t h = 1 << (l2 - d1 / 2u); /* child height */
            int32_t mid = f.y0 + h, x1 = f.x0 + ((1 << (l2 - (d1 + 1u) / 2u)) - 1);
            if (c1 != LM_NIL && mid <= g->max_y_mm) {
                unsigned sd = f.side;
                if (!(sd & LM_SIDE_IN)) {
                    sd &= ~(unsigned)LM_SIDE_YLO;
                    sd |= mid < g->min_y_mm ? LM_SIDE_YLO : 0u;
                    if (sd == 0u) {
                        sd = lm_corners_in(g, f.x0, mid, x1, mid + (h - 1));
                    }
                }
                st[sp++] = (lm_frame_t){ c1, (uint8_t)d1, (uint8_t)sd, f.x0, mid };
            }
            if (c0 != LM_NIL && mid - 1 >= g->min_y_mm) {
                unsigned sd = f.side;
                if (!(sd & LM_SIDE_IN)) {
                    sd &= ~(unsigned)LM_SIDE_YHI;
                    sd |= mid - 1 > g->max_y_mm ? LM_SIDE_YHI : 0u;
                    if (sd == 0u) {
                        sd = lm_corners_in(g, f.x0, f.y0, x1, mid - 1);
                    }
                }
                st[sp++] = (lm_frame_t){ c0, (uint8_t)d1, (uint8_t)sd, f.x0, f.y0 };
            }
        }
    }
}

/* Walk the live trees; skip those whose every point is older than the horizon (when asked). */
static void lm_walk(const lm_t *lm, lm_walk_t *w, bool use_horizon)
{
    int64_t horizon = use_horizon ? lm->params.horizon_us : INT64_MAX;
    w->horizon_us = use_horizon ? (uint32_t)lm->params.horizon_us : UINT32_MAX;
    for (uint32_t k = 0u; k < lm->g.count; k++) {
        const lm_gen_t *gen = &lm->g.gen[(lm->g.newest + LM_GENERATIONS - k) % LM_GENERATIONS];
        if (gen->root == LM_NIL) {
            continue;
        }
        int64_t age0 = lm->g.now_us - gen->t_start_us; /* < k lifetimes <= 40 s */
        if (age0 - (lm->params.gen_lifetime_us - 1) > horizon) {
            continue; /* dt_us < lifetime, so its newest point is beyond the horizon */
        }
        w->gen = gen;
        w->age0_us = (uint32_t)age0;
        w->all_fresh = age0 <= horizon;
        lm_walk_gen(lm, w);
    }
}

/* ---------------------------------------------------------------- rectangle query */

lm_status_t lm_query_rect(const lm_t *lm, const lm_rect_t *rect, lm_hit_t *hits, size_t max_hits,
                          size_t *n_total)
{
    if (lm == NULL || rect == NULL || (hits == NULL && max_hits > 0u)) {
        return LM_ERR_ARG;
    }
    lm_walk_t w;
    lm_status_t st = lm_rect_prepare(lm, rect, &w.g);
    if (st != LM_OK) {
        return st;
    }
    lm_rect_ctx_t c = { hits, max_hits, 0u };
    w.kind = LM_WALK_RECT;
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
    if (lm == NULL || rect == NULL || out == NULL) {
        return LM_ERR_ARG;
    }
    lm_walk_t w;
    lm_status_t st = lm_rect_prepare(lm, rect, &w.g);
    if (st != LM_OK) {
        return st;
    }
    lm_obs_acc_t acc;
    lm_obs_acc_init(&acc, lm);
    w.kind = LM_WALK_OBST;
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
    if (lm == NULL || rect == NULL || out == NULL) {
        return LM_ERR_ARG;
    }
    lm_walk_t w;
    lm_status_t st = lm_rect_prepare(lm, rect, &w.g);
    if (st != LM_OK) {
        return st;
    }
    lm_sep_ctx_t c;
    c.k = lm->params.sep_dirs;
    c.rx = lm->pose.x_mm;
    c.ry = lm->pose.y_mm;
    c.n = 0u;
    for (uint32_t j = 0u; j < c.k; j++) {
        bam_t a = (bam_t)(j * 65536u / c.k);
        fix_sincos_q30(lm->pose.heading_bam + a, &c.ns[j], &c.nc[j]);
        c.dmin[j] = INT64_MAX;
    }
    w.kind = LM_WALK_SEP;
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
