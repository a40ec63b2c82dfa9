/*
 * lm.c - local model storage: generations, rings, tree insert and growth (report 2.2).
 * Queries are in lm_query.c.
 */
#include "localmodel/lm.h"

#include <string.h>

_Static_assert((LM_MAX_POINTS & (LM_MAX_POINTS - 1u)) == 0u && LM_MAX_POINTS <= 32768u,
               "point ring: power of two, 16-bit links");
_Static_assert((LM_MAX_NODES & (LM_MAX_NODES - 1u)) == 0u && LM_MAX_NODES <= 32768u,
               "node ring: power of two, 16-bit links");
_Static_assert(LM_NODE_RESERVE >= 2u * 2u * (LM_MAX_ROOT_LOG2 + 1u) + 2u,
               "reserve covers a full growth and a full split cascade");

bool lm_type_is_obstacle(lm_type_t type)
{
    return (unsigned)type < (unsigned)LM_TYPE_COUNT && ((LM_OBSTACLE_MASK >> type) & 1u) != 0u;
}

lm_params_t lm_params_default(void)
{
    lm_params_t p = {
        .gen_lifetime_us = 3000000 / LM_GENERATIONS, /* report: 3 s horizon over k = 4 trees */
        .horizon_us = 3000000,                       /* report: points older than 3 s ignored */
        .min_weight_q16 = FIX_ONE,                   /* one fresh observation's worth */
        .obstacle_threshold_q16 = FIX_HALF,
        .sep_dirs = 16u,
    };
    return p;
}

static bool lm_params_ok(const lm_params_t *p)
{
    return p->gen_lifetime_us > 0 && p->gen_lifetime_us <= 10000000 && p->horizon_us > 0 && p->horizon_us <= 10000000 &&
           p->min_weight_q16 >= 0 && p->obstacle_threshold_q16 >= 0 && p->obstacle_threshold_q16 <= FIX_ONE &&
           p->sep_dirs >= 1u && p->sep_dirs <= LM_MAX_DIRS;
}

/* The pose and its cached Q30 cosine and sine. */
static void lm_put_pose(lm_t *lm, const fix_pose_t *pose)
{
    lm->pose = *pose;
    fix_sincos_q30(pose->heading_bam, &lm->pose_sin_q30, &lm->pose_cos_q30);
}

lm_status_t lm_init(lm_t *lm, const lm_params_t *params)
{
    if (lm == NULL || params == NULL || !lm_params_ok(params)) {
        return LM_ERR_ARG;
    }
    lm->params = *params;
    const fix_pose_t origin = {0, 0, 0};
    lm_put_pose(lm, &origin);
    memset(&lm->g, 0, sizeof lm->g);
    /* The rings need no clearing: only spans inside live generations are ever read. */
    return LM_OK;
}

static lm_gen_t *lm_newest(lm_t *lm) { return &lm->g.gen[lm->g.newest]; }

static const lm_gen_t *lm_oldest_c(const lm_t *lm)
{
    uint32_t i = (lm->g.newest + LM_GENERATIONS - (lm->g.count - 1u)) % LM_GENERATIONS;
    return &lm->g.gen[i];
}

uint32_t lm_point_count(const lm_t *lm)
{
    if (lm->g.count == 0u) {
        return 0u;
    }
    return lm->g.gen[lm->g.newest].pt_end - lm_oldest_c(lm)->pt_start;
}

uint32_t lm_node_count(const lm_t *lm)
{
    if (lm->g.count == 0u) {
        return 0u;
    }
    return lm->g.gen[lm->g.newest].nd_end - lm_oldest_c(lm)->nd_start;
}

/* Start a generation at t_start_us; drop the oldest if all slots are live. O(1). */
static void lm_start_gen(lm_t *lm, int64_t t_start_us)
{
    uint32_t pt = 0u, nd = 0u;
    if (lm->g.count > 0u) {
        pt = lm_newest(lm)->pt_end;
        nd = lm_newest(lm)->nd_end;
        lm->g.newest = (lm->g.newest + 1u) % LM_GENERATIONS;
    }
    if (lm->g.count < LM_GENERATIONS) {
        lm->g.count++;
    } /* else: the slot reused is the oldest one, now forgotten */
    lm_gen_t *g = lm_newest(lm);
    g->pt_start = g->pt_end = pt;
    g->nd_start = g->nd_end = nd;
    g->t_start_us = t_start_us;
    g->root = (uint16_t)LM_NIL;
    g->root_log2 = 0u;
    g->root_x_mm = g->root_y_mm = 0;
}

void lm_rotate(lm_t *lm)
{
    int64_t t = lm->g.now_us;
    lm_start_gen(lm, t);
    lm->g.started = true;
    lm->g.stats.rotations++;
}

/* Drop the oldest generation ahead of its time because a ring is full. */
static void lm_drop_early(lm_t *lm)
{
    if (lm->g.count <= 1u) {
        /* Everything is in the newest tree: begin a fresh one (same clock) and drop it. */
        int64_t t = lm_newest(lm)->t_start_us;
        lm_start_gen(lm, t);
    }
    lm->g.count--; /* the oldest is the slot count positions behind newest: just forget it */
    lm->g.stats.early_drops++;
}

static lm_status_t lm_advance_impl(lm_t *lm, int64_t t_us, uint32_t *rotations)
{
    if (lm->g.started && t_us < lm->g.now_us) {
        return LM_ERR_TIME;
    }
    if (!lm->g.started) {
        lm->g.started = true;
        lm->g.now_us = t_us;
        lm_start_gen(lm, t_us);
        return LM_OK;
    }
    lm->g.now_us = t_us;
    /* Generations start on a fixed cadence; after k rotations everything old is gone. */
    int64_t life = lm->params.gen_lifetime_us;
    uint32_t n = 0u;
    while (t_us - lm_newest(lm)->t_start_us >= life && n < LM_GENERATIONS) {
        lm_start_gen(lm, lm_newest(lm)->t_start_us + life);
        n++;
    }
    if (t_us - lm_newest(lm)->t_start_us >= life) {
        lm_newest(lm)->t_start_us = t_us; /* empty anyway: restart the cadence now */
    }
    lm->g.stats.rotations += n;
    if (rotations != NULL) {
        *rotations += n;
    }
    return LM_OK;
}

lm_status_t lm_advance(lm_t *lm, int64_t t_us)
{
    if (lm == NULL) {
        return LM_ERR_ARG;
    }
    return lm_advance_impl(lm, t_us, NULL);
}

/* ---------------------------------------------------------------- tree insert */

static uint16_t lm_node_alloc(lm_t *lm)
{
    lm_gen_t *g = lm_newest(lm);
    uint16_t i = (uint16_t)(g->nd_end & (LM_MAX_NODES - 1u));
    g->nd_end++;
    lm_node_t *n = &lm->nodes[i];
    n->child[0] = n->child[1] = (uint16_t)LM_NIL;
    n->head = (uint16_t)LM_NIL;
    n->count = 0u;
    return i;
}

/* Aligned origin of the 2^log2 cell holding v: floor(v / 2^log2) * 2^log2. */
static int32_t lm_align(int32_t v, unsigned log2) { return (int32_t)((uint32_t)v & ~((1u << log2) - 1u)); }

static bool lm_in_root(const lm_gen_t *g, int32_t x, int32_t y)
{
    int64_t size = (int64_t)1 << g->root_log2;
    return x >= g->root_x_mm && (int64_t)x < g->root_x_mm + size && y >= g->root_y_mm &&
           (int64_t)y < g->root_y_mm + size;
}

/*
 * Double the root until it holds (x, y): two new levels per doubling (x split, then y split,
 * so depth parity is kept). The new cell extends the old one towards the point (report: "growing
 * the tree up from the old root"); an aligned grid would not do, since no aligned cell holds
 * both -1 and 0. |coordinates| <= 2^24 bounds the root at 2^26.
 */
static void lm_grow(lm_t *lm, lm_gen_t *g, int32_t x, int32_t y)
{
    while (!lm_in_root(g, x, y) && g->root_log2 < LM_MAX_ROOT_LOG2) {
        int32_t size = 1 << g->root_log2;
        unsigned qx = x < g->root_x_mm; /* point to the left: old root becomes the right half */
        unsigned qy = y < g->root_y_mm;
        uint16_t top = lm_node_alloc(lm);
        uint16_t mid = lm_node_alloc(lm);
        lm->nodes[top].count = (uint16_t)LM_NIL;
        lm->nodes[mid].count = (uint16_t)LM_NIL;
        lm->nodes[top].child[qx] = mid;
        lm->nodes[mid].child[qy] = g->root;
        g->root = top;
        g->root_x_mm -= qx ? size : 0;
        g->root_y_mm -= qy ? size : 0;
        g->root_log2 = (uint8_t)(g->root_log2 + 1u);
        lm->g.stats.growths++;
    }
}

/* Split leaf `ni` (cell origin x0, y0, depth) while it holds more than LM_LEAF_POINTS. */
static void lm_split(lm_t *lm, uint16_t ni, int32_t x0, int32_t y0, unsigned depth, unsigned l2)
{
    for (;;) {
        lm_node_t *n = &lm->nodes[ni];
        unsigned axis = depth & 1u;
        unsigned sz_l2 = l2 - (axis == 0u ? (depth + 1u) / 2u : depth / 2u); /* size on axis */
        if (n->count <= LM_LEAF_POINTS || (1 << sz_l2) <= LM_MIN_CELL_MM) {
            return;
        }
        int32_t mid = (axis == 0u ? x0 : y0) + (1 << (sz_l2 - 1u));
        uint16_t head[2] = {(uint16_t)LM_NIL, (uint16_t)LM_NIL};
        uint16_t cnt[2] = {0u, 0u};
        uint16_t p = n->head;
        while (p != LM_NIL) {
            lm_point_t *pt = &lm->points[p];
            uint16_t nx = pt->next;
            unsigned side = (axis == 0u ? pt->x_mm : pt->y_mm) >= mid;
            pt->next = head[side];
            head[side] = p;
            cnt[side]++;
            p = nx;
        }
        n->count = (uint16_t)LM_NIL;
        n->head = (uint16_t)LM_NIL;
        uint16_t next_split = (uint16_t)LM_NIL;
        for (unsigned s = 0u; s < 2u; s++) {
            if (cnt[s] == 0u) {
                continue;
            }
            uint16_t c = lm_node_alloc(lm);
            lm->nodes[c].head = head[s];
            lm->nodes[c].count = cnt[s];
            lm->nodes[ni].child[s] = c;
            if (cnt[s] > LM_LEAF_POINTS) {
                next_split = c;
                if (s == 1u) {
                    if (axis == 0u) {
                        x0 = mid;
                    } else {
                        y0 = mid;
                    }
                }
            }
        }
        if (next_split == LM_NIL) {
            return;
        }
        ni = next_split;
        depth++;
    }
}

static void lm_tree_insert(lm_t *lm, lm_gen_t *g, uint16_t pi)
{
    int32_t x = lm->points[pi].x_mm, y = lm->points[pi].y_mm;
    if (g->root == LM_NIL) {
        g->root_log2 = LM_ROOT_LOG2;
        g->root_x_mm = lm_align(x, LM_ROOT_LOG2);
        g->root_y_mm = lm_align(y, LM_ROOT_LOG2);
        g->root = lm_node_alloc(lm);
    } else {
        lm_grow(lm, g, x, y);
    }
    unsigned l2 = g->root_log2, depth = 0u;
    int32_t x0 = g->root_x_mm, y0 = g->root_y_mm;
    uint16_t ni = g->root;
    for (;;) {
        lm_node_t *n = &lm->nodes[ni];
        if (n->count != LM_NIL) { /* leaf */
            lm->points[pi].next = n->head;
            n->head = pi;
            n->count++;
            lm_split(lm, ni, x0, y0, depth, l2);
            return;
        }
        unsigned axis = depth & 1u;
        unsigned sz_l2 = l2 - (axis == 0u ? (depth + 1u) / 2u : depth / 2u);
        int32_t half = 1 << (sz_l2 - 1u);
        unsigned side;
        if (axis == 0u) {
            side = x >= x0 + half;
            x0 += side ? half : 0;
        } else {
            side = y >= y0 + half;
            y0 += side ? half : 0;
        }
        depth++;
        if (n->child[side] == LM_NIL) {
            uint16_t c = lm_node_alloc(lm);
            lm->nodes[ni].child[side] = c;
            lm->points[pi].next = (uint16_t)LM_NIL;
            lm->nodes[c].head = pi;
            lm->nodes[c].count = 1u;
            return;
        }
        ni = n->child[side];
    }
}

static bool lm_obs_ok(const lm_obs_t *o) { return (unsigned)o->type < (unsigned)LM_TYPE_COUNT; }

static int64_t lm_abs64(int64_t v) { return v < 0 ? -v : v; }

static bool lm_coord_ok(int64_t x, int64_t y)
{
    return x >= -LM_COORD_MAX_MM && x <= LM_COORD_MAX_MM && y >= -LM_COORD_MAX_MM && y <= LM_COORD_MAX_MM;
}

/* 0.1^(a_us / 1 s) in Q16 for 1 <= a_us <= 2^20, rounded; 65535 at most (u16). */
static uint16_t lm_factor_q16(uint32_t a_us)
{
    uint32_t f = (fix_pow_tenth_q30(a_us) + (1u << 13)) >> 14;
    return (uint16_t)(f > 65535u ? 65535u : f);
}

/* What every point inserted at the model's current time shares: its age code in the newest
 * tree and its decay factor (the same for a whole frame's points, so 0.1^x is taken once). An
 * early drop inside the insert loop starts a tree on the same clock, so the stamp holds. */
typedef struct {
    uint32_t dt_code;
    uint16_t factor_q16;
} lm_stamp_t;

static lm_stamp_t lm_stamp(const lm_t *lm)
{
    uint32_t dt = (uint32_t)(lm->g.now_us - lm->g.gen[lm->g.newest].t_start_us); /* < lifetime <= 10 s */
    uint32_t epoch = dt >> LM_EPOCH_LOG2;
    lm_stamp_t st = {dt | epoch << 28, lm_factor_q16(((epoch + 1u) << LM_EPOCH_LOG2) - dt)};
    return st;
}

/* Insert a checked odometric point at the model's current time (stamp from lm_stamp). */
static inline __attribute__((always_inline)) void lm_insert_checked(lm_t *lm, int32_t x, int32_t y, lm_type_t type,
                                                                    uint32_t frame_id, const lm_stamp_t *st,
                                                                    uint32_t *early)
{
    for (;;) {
        uint32_t free_pts = LM_MAX_POINTS - lm_point_count(lm);
        uint32_t free_nd = LM_MAX_NODES - lm_node_count(lm);
        if (free_pts >= 1u && free_nd >= LM_NODE_RESERVE) {
            break;
        }
        lm_drop_early(lm);
        if (early != NULL) {
            (*early)++;
        }
    }
    lm_gen_t *g = lm_newest(lm);
    uint16_t pi = (uint16_t)(g->pt_end & (LM_MAX_POINTS - 1u));
    g->pt_end++;
    lm_point_t *p = &lm->points[pi];
    p->x_mm = x;
    p->y_mm = y;
    p->frame_id = frame_id;
    p->dt_code = st->dt_code | (uint32_t)type << 24;
    p->factor_q16 = st->factor_q16;
    lm->g.last_frame_id = frame_id;
    lm_tree_insert(lm, g, pi);
    lm->g.stats.inserted++;
}

lm_status_t lm_insert(lm_t *lm, const lm_obs_t *obs, int64_t t_us, uint32_t frame_id)
{
    if (lm == NULL || obs == NULL) {
        return LM_ERR_ARG;
    }
    if (!lm_obs_ok(obs)) {
        return LM_ERR_TYPE;
    }
    if (!lm_coord_ok(obs->x_mm, obs->y_mm)) {
        return LM_ERR_RANGE;
    }
    lm_status_t st = lm_advance_impl(lm, t_us, NULL);
    if (st != LM_OK) {
        return st;
    }
    const lm_stamp_t stamp = lm_stamp(lm);
    lm_insert_checked(lm, obs->x_mm, obs->y_mm, obs->type, frame_id, &stamp, NULL);
    return LM_OK;
}

lm_status_t lm_set_pose(lm_t *lm, const fix_pose_t *pose)
{
    if (lm == NULL || pose == NULL) {
        return LM_ERR_ARG;
    }
    if (!lm_coord_ok(pose->x_mm, pose->y_mm)) {
        return LM_ERR_RANGE;
    }
    fix_pose_t p = *pose;
    p.heading_bam = fix_bam_wrap(pose->heading_bam);
    lm_put_pose(lm, &p);
    return LM_OK;
}

static lm_status_t lm_moved_pose(const lm_t *lm, const fix_odo_t *odo, fix_pose_t *out)
{
    if (odo->dx_mm < -LM_COORD_MAX_MM || odo->dx_mm > LM_COORD_MAX_MM || odo->dy_mm < -LM_COORD_MAX_MM ||
        odo->dy_mm > LM_COORD_MAX_MM) {
        return LM_ERR_RANGE;
    }
    int32_t dx, dy; /* |odo| <= LM_COORD_MAX_MM < 2^25: no saturation */
    fix_rotate(lm->pose.heading_bam, odo->dx_mm, odo->dy_mm, &dx, &dy);
    int64_t x = (int64_t)lm->pose.x_mm + dx, y = (int64_t)lm->pose.y_mm + dy;
    if (!lm_coord_ok(x, y)) {
        return LM_ERR_RANGE;
    }
    out->x_mm = (int32_t)x;
    out->y_mm = (int32_t)y;
    out->heading_bam = fix_bam_wrap(lm->pose.heading_bam + fix_bam_wrap(odo->dheading_bam));
    return LM_OK;
}

lm_status_t lm_move(lm_t *lm, const fix_odo_t *odo)
{
    if (lm == NULL || odo == NULL) {
        return LM_ERR_ARG;
    }
    fix_pose_t p;
    lm_status_t st = lm_moved_pose(lm, odo, &p);
    if (st == LM_OK) {
        lm_put_pose(lm, &p);
    }
    return st;
}

lm_status_t lm_update(lm_t *lm, const lm_in_t *in, lm_out_t *out)
{
    if (lm == NULL || in == NULL || (in->obs == NULL && in->n_obs > 0u)) {
        return LM_ERR_ARG;
    }
    if (lm->g.started && in->t_us < lm->g.now_us) {
        return LM_ERR_TIME;
    }
    fix_pose_t pose;
    lm_status_t st = lm_moved_pose(lm, &in->odo, &pose);
    if (st != LM_OK) {
        return st;
    }
    /* Check every point before changing anything. */
    const fix_rot_t rot = fix_rot(pose.heading_bam); /* points within LM_COORD_MAX_MM: no saturation */
    for (size_t i = 0; i < in->n_obs; i++) {
        const lm_obs_t *o = &in->obs[i];
        if (!lm_obs_ok(o)) {
            return LM_ERR_TYPE;
        }
        if (!lm_coord_ok(o->x_mm, o->y_mm)) {
            return LM_ERR_RANGE;
        }
        /* Each coordinate of the rotated point is at most |x| + |y| (|sin|, |cos| <= 1, and the
         * rounding cannot pass that bound): within the range from a pose so far inside it, the
         * point needs no rotation here (the insert loop rotates it). */
        const int64_t l1 = lm_abs64(o->x_mm) + lm_abs64(o->y_mm);
        if (lm_abs64(pose.x_mm) + l1 > LM_COORD_MAX_MM || lm_abs64(pose.y_mm) + l1 > LM_COORD_MAX_MM) {
            int32_t dx, dy;
            fix_rot_apply(&rot, o->x_mm, o->y_mm, &dx, &dy);
            if (!lm_coord_ok((int64_t)pose.x_mm + dx, (int64_t)pose.y_mm + dy)) {
                return LM_ERR_RANGE;
            }
        }
    }
    lm_out_t local = {0u, 0u, 0u};
    (void)lm_advance_impl(lm, in->t_us, &local.rotations); /* time checked above */
    lm_put_pose(lm, &pose);
    const lm_stamp_t stamp = lm_stamp(lm);
    for (size_t i = 0; i < in->n_obs; i++) {
        const lm_obs_t *o = &in->obs[i];
        int32_t dx, dy;
        fix_rot_apply(&rot, o->x_mm, o->y_mm, &dx, &dy);
        lm_insert_checked(lm, pose.x_mm + dx, pose.y_mm + dy, o->type, in->frame_id, &stamp, &local.early_drops);
        local.inserted++;
    }
    if (out != NULL) {
        *out = local;
    }
    return LM_OK;
}

int64_t lm_point_time(const lm_t *lm, uint32_t serial)
{
    for (uint32_t k = 0u; k < lm->g.count; k++) {
        const lm_gen_t *g = &lm->g.gen[(lm->g.newest + LM_GENERATIONS - k) % LM_GENERATIONS];
        if (serial - g->pt_start < g->pt_end - g->pt_start) {
            return g->t_start_us + lm_point_dt_us(&lm->points[serial & (LM_MAX_POINTS - 1u)]);
        }
    }
    return INT64_MIN;
}
