/*
 * lm.h - the local model (team report section 2.2): recent point observations in an
 * odometric frame, indexed by k = 4 generational binary spatial trees, queried by oriented
 * rectangles given relative to the robot.
 *
 * Needs:    fix/ (Q30 sin/cos, 0.1^t decay table, isqrt, atan2, rounding shifts).
 * Provides: lm_init, lm_update (one camera frame: time, odometry, points), the low-level
 *           lm_insert / lm_advance / lm_move / lm_set_pose, and three queries:
 *           lm_query_rect (points inside + egocentric positions), lm_obstacle_query,
 *           lm_separator_query.
 * Params:   lm_params_t (generation lifetime, obstacle horizon, thresholds, separator k).
 *
 * Frames: egocentric (x forward, y left, mm) and odometric (the model's own frame; the robot's
 * pose in it follows odometry, so moving the robot is only an update of lm_t.pose).
 *
 * Storage (why it is O(1) to age): points live in one ring of LM_MAX_POINTS slots and tree
 * nodes in one ring of LM_MAX_NODES slots. Only the newest generation receives inserts, so
 * each generation owns one contiguous span [start, end) of each ring (free-running uint32
 * counters, index = counter mod capacity). Dropping the oldest generation forgets its spans:
 * a constant number of stores, whatever n is. Trees never point across generations.
 *
 * Trees: bucket PR-bintrees. A root cell is a square of 2^L mm (the first one 1024-aligned);
 * depth-even nodes halve x, depth-odd nodes halve y, so a node's cell follows from the path.
 * Leaves hold up to LM_LEAF_POINTS points in a singly linked list through the point ring and
 * split when one more arrives (unless the cell is already LM_MIN_CELL_MM on the split axis).
 * A point outside the root grows the tree up: a new root of twice the size (two levels,
 * x then y split, so parity is kept) whose cell extends the old one towards the point.
 *
 * Inclusion rule (exact integers, so a reference can reproduce it bit for bit):
 *   theta = robot.heading_bam + rect.heading_bam, c = fix_cos_q30(theta), s = fix_sin_q30(theta)
 *   C = robot + round(R(robot.heading) * (cx, cy)) with fix_cos_q30/fix_sin_q30 and
 *       fix_round_shift64(., 30) (ties away from zero)
 *   d = p - C (mm), u = c*dx + s*dy, v = -s*dx + c*dy (int64, Q30 mm)
 *   inside  <=>  2|u| <= width_mm * 2^30  and  2|v| <= height_mm * 2^30     (closed rectangle)
 * width is along the rectangle's own x axis (its heading), height along its y axis.
 * The centre is rounded to whole mm (<= 0.71 mm) and Q30 sin/cos err <= 2 LSB (2^-28 |d|,
 * < 0.01 mm for rectangles within LM_RECT_MAX_MM), so the rule differs from the true
 * rectangle only within 0.75 mm of its boundary (sub-mm: points themselves are whole mm).
 *
 * Egocentric positions of hits: e = round(R(-robot.heading) * (p - robot)) per axis, Q30
 * sin/cos, ties away from zero: within 0.5 mm + 2^-28 |p - robot| of the true value.
 */
#ifndef CMPACK_LM_H
#define CMPACK_LM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "fix/fix.h"

/* ---------------------------------------------------------------- capacities */

#define LM_GENERATIONS 4           /* k in the report */
#define LM_MAX_POINTS 16384u       /* power of two; <= 32768 (16-bit links) */
#define LM_MAX_NODES 8192u         /* power of two; <= 32768 */
#define LM_LEAF_POINTS 8u          /* bucket size before a leaf splits */
#define LM_MIN_CELL_MM 16          /* a leaf this narrow on its split axis never splits */
#define LM_ROOT_LOG2 10            /* first root of a tree: 1024 mm square */
#define LM_MAX_ROOT_LOG2 27        /* 134 km square: holds every legal coordinate */
#define LM_COORD_MAX_MM (1 << 24)  /* |x|, |y| of points and pose, odometric, in mm */
#define LM_RECT_MAX_MM 20000       /* width, height, |cx|, |cy| of a query rectangle */
#define LM_NODE_RESERVE 128u       /* free nodes one insert may need (growth + splits) */
#define LM_MAX_DIRS 64u            /* separator directions */
#define LM_OBS_FRAME_SLOTS 256u    /* frame table of one obstacle query (power of two) */
#define LM_OBS_FRAME_MAX 192u      /* frames it tracks: load <= 3/4 keeps probes short; the 3 s
                                    * horizon at 30 fps is 90 frames */
#define LM_NIL 0xFFFFu

/* ---------------------------------------------------------------- types */

typedef enum {
    LM_OK = 0,
    LM_ERR_ARG,   /* null pointer or a parameter out of range */
    LM_ERR_TYPE,  /* point type out of range */
    LM_ERR_RANGE, /* coordinate beyond LM_COORD_MAX_MM */
    LM_ERR_TIME,  /* time earlier than the model's current time */
    LM_ERR_RECT,  /* rectangle of negative, zero or absurd size, or centre too far */
} lm_status_t;

/* The radial-vision point types (report 2.1). Which are obstacles: lm_type_is_obstacle(). */
typedef enum {
    LM_TYPE_WALL = 0,
    LM_TYPE_STRIPE,       /* field line */
    LM_TYPE_UNKNOWN_OBST, /* unknown obstacle */
    LM_TYPE_RED_ROBOT,
    LM_TYPE_BLUE_ROBOT,
    LM_TYPE_BALL,
    LM_TYPE_CYAN_GOAL,
    LM_TYPE_YELLOW_GOAL,
    LM_TYPE_CLEAR,        /* free carpet */
    LM_TYPE_COUNT
} lm_type_t;

/* The obstacle types (report 2.2: obstacles vs. what the robot may walk over or to) as a bit
 * mask over lm_type_t: wall, unknown obstacle, red and blue robots, both goals. */
#define LM_OBSTACLE_MASK                                                                          \
    ((1u << LM_TYPE_WALL) | (1u << LM_TYPE_UNKNOWN_OBST) | (1u << LM_TYPE_RED_ROBOT) |          \
     (1u << LM_TYPE_BLUE_ROBOT) | (1u << LM_TYPE_CYAN_GOAL) | (1u << LM_TYPE_YELLOW_GOAL))

typedef struct {
    int32_t gen_lifetime_us;        /* newest tree lives this long; default 3 s / 4 */
    int32_t horizon_us;             /* obstacle query ignores older points; default 3 s */
    q16_t min_weight_q16;           /* below this total weight a rectangle is unknown */
    q16_t obstacle_threshold_q16;   /* obstacle probability >= this: obstacle */
    uint32_t sep_dirs;              /* separator directions, 1..LM_MAX_DIRS */
} lm_params_t;

typedef struct {
    int32_t x_mm;
    int32_t y_mm;
    bam_t heading_bam;
} lm_pose_t;

/* One stored point. dt_us is the time after its generation's start (< gen_lifetime_us). */
typedef struct {
    int32_t x_mm;
    int32_t y_mm;
    uint32_t frame_id;
    uint32_t dt_us;
    uint16_t next; /* next point in the same leaf, LM_NIL ends */
    uint8_t type;
    uint8_t pad;
} lm_point_t;

/* A tree node. Leaves: count = points, head = first point. Internal: count = LM_NIL. */
typedef struct {
    uint16_t child[2];
    uint16_t head;
    uint16_t count;
} lm_node_t;

typedef struct {
    uint32_t pt_start, pt_end; /* point ring span (free-running counters) */
    uint32_t nd_start, nd_end; /* node ring span */
    int64_t t_start_us;
    int32_t root_x_mm, root_y_mm; /* root cell origin (its minimum corner) */
    uint16_t root;                /* LM_NIL: empty tree */
    uint8_t root_log2;
    uint8_t pad;
} lm_gen_t;

typedef struct {
    uint32_t inserted;
    uint32_t rotations;       /* generations started by age */
    uint32_t early_drops;     /* oldest generation dropped because a ring was full */
    uint32_t growths;         /* root doublings */
} lm_stats_t;

/* All bookkeeping (everything but the two rings): a rotation changes only this. */
typedef struct {
    lm_gen_t gen[LM_GENERATIONS];
    uint32_t newest; /* slot of the newest generation */
    uint32_t count;  /* live generations, 0..LM_GENERATIONS (0 = nothing inserted yet) */
    int64_t now_us;
    bool started;
    lm_stats_t stats;
} lm_gens_t;

typedef struct {
    lm_params_t params;
    lm_pose_t pose; /* robot in the odometric frame */
    lm_gens_t g;
    lm_point_t points[LM_MAX_POINTS];
    lm_node_t nodes[LM_MAX_NODES];
} lm_t;

/* An observation in the odometric frame (lm_insert) or egocentric (lm_update). */
typedef struct {
    int32_t x_mm;
    int32_t y_mm;
    lm_type_t type;
} lm_obs_t;

/* Odometry since the previous update, in the robot's previous egocentric frame. */
typedef struct {
    int32_t dx_mm;
    int32_t dy_mm;
    bam_t dheading_bam;
} lm_odo_t;

/* One camera frame's worth of input (radial vision points are egocentric). */
typedef struct {
    int64_t t_us;
    lm_odo_t odo;
    uint32_t frame_id;
    const lm_obs_t *obs; /* egocentric */
    size_t n_obs;
} lm_in_t;

typedef struct {
    uint32_t inserted;
    uint32_t rotations;   /* rotations this update caused */
    uint32_t early_drops; /* early drops this update caused */
} lm_out_t;

/* Query rectangle relative to the robot (egocentric centre and orientation). */
typedef struct {
    int32_t cx_mm;
    int32_t cy_mm;
    int32_t width_mm;  /* along the rectangle's heading */
    int32_t height_mm; /* across it */
    bam_t heading_bam;
} lm_rect_t;

typedef struct {
    int32_t ego_x_mm;
    int32_t ego_y_mm;
    int64_t t_us;
    uint32_t frame_id;
    uint32_t serial; /* insertion number (the point ring counter): unique while stored */
    lm_type_t type;
} lm_hit_t;

typedef enum { LM_UNKNOWN = 0, LM_FREE, LM_OBSTACLE } lm_verdict_t;

/*
 * Obstacle query result. Weight of a point of age a (s): 0.1^a, age rounded to the nearest
 * ms, by lm_weight_q16 (<= 0.5 LSB); so each weight is within 0.5 LSB + 1.2e-3 relative
 * of the exact 0.1^a (ln 10 * 0.5 ms). Sums are exact. prob = round(W_type * 2^16 / W_total),
 * correctly rounded from the sums (lm_ratio_q16); obstacle_prob is rounded from the obstacle
 * sum itself.
 */
typedef struct {
    q16_t type_prob_q16[LM_TYPE_COUNT];
    q16_t obstacle_prob_q16;
    q16_t total_weight_q16;
    uint32_t n_used;          /* points that carry weight */
    uint32_t n_clear_ignored; /* clear points dropped for sharing a frame with an obstacle */
    bool frames_overflow;     /* > LM_OBS_FRAME_MAX frames: extra frames' clear points count */
    lm_verdict_t verdict;
} lm_obstacle_t;

/*
 * Separator result. Over sep_dirs egocentric normals n_j at angle j*65536/k bam (integer
 * division), d_j = min over obstacle points p in the rectangle (age <= horizon) of n_j . p;
 * the line {q : n_j . q = d_j} keeps every obstacle on its far side. The chosen j maximises
 * the free-side area of the rectangle's equal-area circle (centre c, r = sqrt(w h / pi)),
 * which is monotone in s_j = d_j - n_j . c, so the largest s_j wins (ties: lowest j).
 * dist_mm = floor(d_j) - 1: conservative (<= true d_j) by at most 2.13 mm.
 */
typedef struct {
    bool found;             /* false: no obstacle point in the rectangle */
    uint32_t dir_index;
    bam_t normal_bam;       /* egocentric */
    int32_t dist_mm;        /* signed distance of the line from the robot along the normal */
    q16_t free_fraction_q16; /* circle area on the robot's side, Q16 (approx, <= 2e-3) */
    uint32_t n_obstacles;
} lm_sep_t;

/* Precomputed rectangle in the odometric frame (the inclusion rule above). */
typedef struct {
    int32_t c_x_mm, c_y_mm;  /* centre */
    int32_t cos_q30, sin_q30; /* of theta */
    int64_t half_w_q30x2;    /* width_mm * 2^30 (compared with 2|u|) */
    int64_t half_h_q30x2;
    int32_t cos_q15, sin_q15; /* round(cos_q30 / 2^15): the quick pre-test (lm_rect_contains) */
    int32_t half_w_q15, half_h_q15; /* width_mm * 2^14, height_mm * 2^14 */
    int32_t quick_margin_q15;       /* bound on the Q15 pre-test's error inside the box */
    int32_t min_x_mm, max_x_mm, min_y_mm, max_y_mm; /* conservative bounding box */
    int32_t rob_x_mm, rob_y_mm, rob_cos_q30, rob_sin_q30; /* for egocentric output */
} lm_rect_geom_t;

/* Obstacle-query accumulator (exposed so a brute-force scan can share the arithmetic).
 * Frame table: open addressing on a Fibonacci hash of frame_id; only the two bitmaps are
 * cleared per query (16 words), the slot arrays are written on first use. 2.6 KB. */
typedef struct {
    int64_t now_us;
    int32_t horizon_us;
    uint32_t type_w_q16[LM_TYPE_COUNT];
    uint32_t clear_w_q16;    /* clear weight of frames without an obstacle (so far) */
    uint32_t n_used, n_clear_ignored;
    bool overflow;
    uint32_t slots_used;
    uint32_t used[LM_OBS_FRAME_SLOTS / 32u];     /* bitmap: slot holds a frame */
    uint32_t has_obst[LM_OBS_FRAME_SLOTS / 32u]; /* bitmap: that frame has an obstacle point */
    uint32_t key[LM_OBS_FRAME_SLOTS];
    uint32_t clear_w[LM_OBS_FRAME_SLOTS];
    uint16_t clear_n[LM_OBS_FRAME_SLOTS];        /* <= LM_MAX_POINTS <= 32768: fits */
} lm_obs_acc_t;

/* ---------------------------------------------------------------- functions */

lm_params_t lm_params_default(void);
bool lm_type_is_obstacle(lm_type_t type);

/* Resets the model (pose at the origin, no points). LM_ERR_ARG on bad params (lm untouched). */
lm_status_t lm_init(lm_t *lm, const lm_params_t *params);

/* One camera frame: advance time (rotate), apply odometry, insert the egocentric points.
 * All input is checked first; on any error nothing changes. out may be NULL. */
lm_status_t lm_update(lm_t *lm, const lm_in_t *in, lm_out_t *out);

/* Advance the model's time to t_us, rotating generations as their lifetime passes. */
lm_status_t lm_advance(lm_t *lm, int64_t t_us);

/* Insert one point given in the odometric frame (advances time to t_us first). */
lm_status_t lm_insert(lm_t *lm, const lm_obs_t *obs_odo, int64_t t_us, uint32_t frame_id);

/* Start a new generation now, dropping the oldest if all k are live. O(1). */
void lm_rotate(lm_t *lm);

lm_status_t lm_set_pose(lm_t *lm, const lm_pose_t *pose);
/* Pose += R(heading) * (dx, dy) rounded to mm, heading += dheading. */
lm_status_t lm_move(lm_t *lm, const lm_odo_t *odo);

/* Points currently stored. */
uint32_t lm_point_count(const lm_t *lm);
uint32_t lm_node_count(const lm_t *lm);

/* The rectangle in the odometric frame; LM_ERR_RECT on bad sizes. */
lm_status_t lm_rect_prepare(const lm_t *lm, const lm_rect_t *rect, lm_rect_geom_t *geom);

/*
 * The inclusion rule, exactly. Three stages, all giving the documented rule's answer:
 * 1. the bounding box (holds the whole rectangle): 32-bit reject;
 * 2. inside the box |dx| <= ex, |dy| <= ey (< 2^14), so u, v in Q15 with Q15 sin/cos fit
 *    32 bits; Q15 rounding moves u by at most 2^14 (|dx| + |dy|) in Q30, i.e. by
 *    quick_margin_q15 = ceil((ex + ey) / 2) in Q15: outside that band the Q15 answer is the
 *    Q30 answer (a band of (ex + ey) / 2^16 mm, 0.007 mm for a 40 cm square);
 * 3. inside the band, the exact Q30 rule in int64.
 */
static inline bool lm_rect_contains(const lm_rect_geom_t *g, int32_t x_mm, int32_t y_mm)
{
    /* The bounding box holds the whole rectangle: a cheap 32-bit reject first. */
    if (x_mm < g->min_x_mm || x_mm > g->max_x_mm || y_mm < g->min_y_mm || y_mm > g->max_y_mm) {
        return false;
    }
    /* 32-bit differences (|x|, |c| < 2^25) so each product is one 32x32->64 multiply. */
    int32_t dx = x_mm - g->c_x_mm;
    int32_t dy = y_mm - g->c_y_mm;
    int32_t uq = g->cos_q15 * dx + g->sin_q15 * dy; /* |.| <= 2^15 * 2 * 2^14 */
    int32_t vq = g->cos_q15 * dy - g->sin_q15 * dx;
    uq = uq < 0 ? -uq : uq;
    vq = vq < 0 ? -vq : vq;
    int32_t m = g->quick_margin_q15;
    if (uq > g->half_w_q15 + m || vq > g->half_h_q15 + m) {
        return false;
    }
    if (uq <= g->half_w_q15 - m && vq <= g->half_h_q15 - m) {
        return true;
    }
    int64_t u = (int64_t)g->cos_q30 * dx + (int64_t)g->sin_q30 * dy;
    int64_t v = (int64_t)g->cos_q30 * dy - (int64_t)g->sin_q30 * dx;
    u = u < 0 ? -u : u;
    v = v < 0 ? -v : v;
    return 2 * u <= g->half_w_q30x2 && 2 * v <= g->half_h_q30x2;
}

/* Egocentric position of an odometric point. */
void lm_to_ego(const lm_rect_geom_t *g, int32_t x_mm, int32_t y_mm, int32_t *ex, int32_t *ey);

/* Every point inside: writes min(total, max_hits) hits (tree order), *n_total = all inside. */
lm_status_t lm_query_rect(const lm_t *lm, const lm_rect_t *rect, lm_hit_t *hits, size_t max_hits,
                          size_t *n_total);

lm_status_t lm_obstacle_query(const lm_t *lm, const lm_rect_t *rect, lm_obstacle_t *out);
lm_status_t lm_separator_query(const lm_t *lm, const lm_rect_t *rect, lm_sep_t *out);

/* The accumulator behind lm_obstacle_query (for brute-force scans in benchmarks and tests). */
void lm_obs_acc_init(lm_obs_acc_t *acc, const lm_t *lm);
void lm_obs_acc_add(lm_obs_acc_t *acc, lm_type_t type, int64_t t_us, uint32_t frame_id);
void lm_obs_acc_finish(const lm_obs_acc_t *acc, const lm_params_t *params, lm_obstacle_t *out);

/* 0.1^(age_ms / 1000) in Q16, correctly rounded (<= 0.5 LSB; 0 beyond 5.18 s): the product
 * of two Q30 tables, 0.1^(64 h / 1000) and 0.1^(l / 1000), age_ms = 64 h + l. */
uint32_t lm_weight_q16(uint32_t age_ms);

/* round(w * 2^16 / total), ties up, for 0 <= w <= total <= 2^30, total > 0: equal to
 * fix_muldiv(w, FIX_ONE, total), by long division with 32-bit divides. */
q16_t lm_ratio_q16(uint32_t w, uint32_t total);

/* Absolute time of a stored point (generation start + dt). */
int64_t lm_point_time(const lm_t *lm, uint32_t serial);

#endif /* CMPACK_LM_H */
