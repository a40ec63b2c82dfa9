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
 * Points also carry what the obstacle query needs precomputed: a weight factor, their weight
 * epoch and type packed with dt_us (lm_point_t), so a query weighs a point with one multiply.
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
#include "fix/fix_pose.h"

/* ---------------------------------------------------------------- capacities */

#define LM_GENERATIONS 4          /* k in the report */
#define LM_MAX_POINTS 16384u      /* power of two; <= 32768 (16-bit links) */
#define LM_MAX_NODES 8192u        /* power of two; <= 32768 */
#define LM_LEAF_POINTS 8u         /* bucket size before a leaf splits */
#define LM_MIN_CELL_MM 16         /* a leaf this narrow on its split axis never splits */
#define LM_ROOT_LOG2 10           /* first root of a tree: 1024 mm square */
#define LM_MAX_ROOT_LOG2 27       /* 134 km square: holds every legal coordinate */
#define LM_COORD_MAX_MM (1 << 24) /* |x|, |y| of points and pose, odometric, in mm */
#define LM_RECT_MAX_MM 20000      /* width, height, |cx|, |cy| of a query rectangle */
#define LM_NODE_RESERVE 128u      /* free nodes one insert may need (growth + splits) */
#define LM_MAX_DIRS 64u           /* separator directions */
#define LM_OBS_FRAMES \
    128u /* frame ids the clear rule tracks (multiple of 32): the newest
                                    * 128 ids; the 3 s horizon at 30 fps is 90 frames */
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
    LM_TYPE_CLEAR, /* free carpet */
    LM_TYPE_COUNT
} lm_type_t;

/* The obstacle types (report 2.2: obstacles vs. what the robot may walk over or to) as a bit
 * mask over lm_type_t: wall, unknown obstacle, red and blue robots, both goals. */
#define LM_OBSTACLE_MASK                                                                                            \
    ((1u << LM_TYPE_WALL) | (1u << LM_TYPE_UNKNOWN_OBST) | (1u << LM_TYPE_RED_ROBOT) | (1u << LM_TYPE_BLUE_ROBOT) | \
     (1u << LM_TYPE_CYAN_GOAL) | (1u << LM_TYPE_YELLOW_GOAL))

typedef struct {
    int32_t gen_lifetime_us;      /* newest tree lives this long; default 3 s / 4 */
    int32_t horizon_us;           /* obstacle query ignores older points; default 3 s */
    q16_t min_weight_q16;         /* below this total weight a rectangle is unknown */
    q16_t obstacle_threshold_q16; /* obstacle probability >= this: obstacle */
    uint32_t sep_dirs;            /* separator directions, 1..LM_MAX_DIRS */
} lm_params_t;

/* One stored point (20 bytes). dt_code: bits 0..23 dt_us, the time after its generation's
 * start (< gen_lifetime_us <= 10 s < 2^24); bits 24..27 type; bits 28..31 its epoch
 * dt_us >> LM_EPOCH_LOG2 (<= 9). factor_q16: 0.1^(a / 1 s) in Q16 for a = time from the point
 * to its epoch's end ((epoch + 1) 2^20 - dt_us, 1..2^20 us), so a point's obstacle weight is
 * this factor times 0.1^(age of the epoch's end), one multiplier per epoch (lm_obs_acc_*). */
typedef struct {
    int32_t x_mm;
    int32_t y_mm;
    uint32_t frame_id;
    uint32_t dt_code;
    uint16_t next; /* next point in the same leaf, LM_NIL ends */
    uint16_t factor_q16;
} lm_point_t;

#define LM_EPOCH_LOG2 20  /* weight epochs of 2^20 us: factors stay >= 0.1^1.05 = 0.0895 */
#define LM_EPOCHS_MAX 10u /* 10 s lifetime / 2^20 us, rounded up */
#define LM_DT_MASK 0xFFFFFFu

static inline unsigned lm_point_type(const lm_point_t *p) { return (p->dt_code >> 24) & 15u; }
static inline uint32_t lm_point_dt_us(const lm_point_t *p) { return p->dt_code & LM_DT_MASK; }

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
    uint32_t rotations;   /* generations started by age */
    uint32_t early_drops; /* oldest generation dropped because a ring was full */
    uint32_t growths;     /* root doublings */
} lm_stats_t;

/* All bookkeeping (everything but the two rings): a rotation changes only this. */
typedef struct {
    lm_gen_t gen[LM_GENERATIONS];
    uint32_t newest; /* slot of the newest generation */
    uint32_t count;  /* live generations, 0..LM_GENERATIONS (0 = nothing inserted yet) */
    int64_t now_us;
    uint32_t last_frame_id; /* frame id of the newest insert: the clear rule's window ends here */
    bool started;
    lm_stats_t stats;
} lm_gens_t;

typedef struct {
    lm_params_t params;
    fix_pose_t pose;                    /* robot in the odometric frame */
    int32_t pose_cos_q30, pose_sin_q30; /* of pose.heading_bam: each query needs them */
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

/* One camera frame's worth of input (radial vision points are egocentric). */
typedef struct {
    int64_t t_us;
    fix_odo_t odo;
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
 * Obstacle query result. Weight of a point of age a: 0.1^(a / 1 s), as its stored factor f
 * (0.1^(time from the point to its weight epoch's end), Q16, rounded at insert) times the
 * epoch's multiplier m (0.1^(age of the epoch's end), Q28, once per generation and epoch and
 * query), w = m f / 2^28 truncated to Q16 (the high word of one 32x32 multiply); sums of w
 * are exact. Each point's weight is within 1.01 LSB + 1e-4 relative of the exact 0.1^a:
 * truncation < 1 LSB; f's rounding <= 8.6e-5 relative (factors are >= 0.1^1.05 = 0.0895);
 * both 0.1^x evaluations within 3e-6 relative (fix_pow_tenth_q30); m's Q28 rounding and its
 * tables' error < 0.01 LSB after the product. (The former per-point ms table lookup had
 * 1.2e-3 relative.) prob = round(W_type * 2^16 / W_total), correctly rounded from the sums
 * with one reciprocal of W_total per query (lm_ratio_q16); obstacle_prob is rounded from the
 * obstacle sum itself.
 *
 * Clear rule: clear points from the same frame as an obstacle point (both in the rectangle and
 * the horizon) are ignored, for the frame ids within LM_OBS_FRAMES of the newest insert's
 * (id in (last - LM_OBS_FRAMES, last], modulo 2^32). Points of older ids neither shadow nor
 * are shadowed: their clear points count, and frames_overflow says this happened.
 */
typedef struct {
    q16_t type_prob_q16[LM_TYPE_COUNT];
    q16_t obstacle_prob_q16;
    q16_t total_weight_q16;
    uint32_t n_used;          /* points that carry weight */
    uint32_t n_clear_ignored; /* clear points dropped for sharing a frame with an obstacle */
    bool frames_overflow;     /* a clear or obstacle point of an untracked frame id was used */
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
    bool found; /* false: no obstacle point in the rectangle */
    uint32_t dir_index;
    bam_t normal_bam;        /* egocentric */
    int32_t dist_mm;         /* signed distance of the line from the robot along the normal */
    q16_t free_fraction_q16; /* circle area on the robot's side, Q16 (approx, <= 2e-3) */
    uint32_t n_obstacles;
} lm_sep_t;

/* Precomputed rectangle in the odometric frame (the inclusion rule above). */
typedef struct {
    int32_t c_x_mm, c_y_mm;   /* centre */
    int32_t cos_q30, sin_q30; /* of theta */
    int64_t half_w_q30x2;     /* width_mm * 2^30 (compared with 2|u|) */
    int64_t half_h_q30x2;
    int32_t cos_q15, sin_q15;                       /* round(cos_q30 / 2^15): the quick pre-test (lm_rect_contains) */
    int32_t half_w_q15, half_h_q15;                 /* width_mm * 2^14, height_mm * 2^14 */
    int32_t quick_margin_q15;                       /* bound on the Q15 pre-test's error inside the box */
    int32_t min_x_mm, max_x_mm, min_y_mm, max_y_mm; /* conservative bounding box */
    int32_t in_min_x_mm, in_max_x_mm, in_min_y_mm, in_max_y_mm; /* inner box: inside the rule */
    uint32_t box_w_mm, box_h_mm, in_w_mm;                       /* max - min of the boxes (the inner one is square) */
    int32_t rob_x_mm, rob_y_mm, rob_cos_q30, rob_sin_q30;       /* for egocentric output */
} lm_rect_geom_t;

/* Obstacle-query accumulator (exposed so a brute-force scan shares the arithmetic): per
 * generation lm_obs_acc_gen, then lm_obs_acc_add for each point inside the rectangle, then
 * lm_obs_acc_finish. Frames: direct-indexed by frame_id - frame0 (the LM_OBS_FRAMES window).
 * Every tracked clear point is summed at once and per frame (clear_w, clear_n: written on a
 * frame's first clear point, has_clear); obstacle points only set their frame's has_obst bit.
 * lm_obs_acc_finish takes back the frames that have both: the clear rule, in one pass over
 * the few such frames instead of a test on every point. */
typedef struct {
    int64_t now_us;
    uint32_t horizon_us;
    uint32_t frame0;                    /* oldest tracked frame id */
    uint32_t type_w_q16[LM_TYPE_COUNT]; /* clear: every clear point's weight (see above) */
    uint32_t n_used;                    /* points with weight (clear ones included until finish) */
    bool overflow;
    /* the current generation */
    bool all_fresh;                          /* every point of the generation is within the horizon */
    bool one_epoch;                          /* all_fresh and a single weight epoch: m_q28[0] weighs every point */
    uint32_t age0_us;                        /* now - generation start */
    uint32_t m_q28[LM_EPOCHS_MAX];           /* 0.1^(age of each epoch's end) */
    uint32_t has_obst[LM_OBS_FRAMES / 32u];  /* the frame has an obstacle point */
    uint32_t has_clear[LM_OBS_FRAMES / 32u]; /* clear_w/clear_n of the frame are set */
    uint32_t clear_w[LM_OBS_FRAMES];
    uint16_t clear_n[LM_OBS_FRAMES]; /* <= LM_MAX_POINTS <= 32768: fits */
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

lm_status_t lm_set_pose(lm_t *lm, const fix_pose_t *pose);
/* Pose += R(heading) * (dx, dy) rounded to mm, heading += dheading. */
lm_status_t lm_move(lm_t *lm, const fix_odo_t *odo);

/* Points currently stored. */
uint32_t lm_point_count(const lm_t *lm);
uint32_t lm_node_count(const lm_t *lm);

/* The rectangle in the odometric frame; LM_ERR_RECT on bad sizes. */
lm_status_t lm_rect_prepare(const lm_t *lm, const lm_rect_t *rect, lm_rect_geom_t *geom);

/*
 * The inclusion rule, exactly. Four stages, all giving the documented rule's answer:
 * 1. the bounding box (holds the whole rectangle): 32-bit reject;
 * 1b. the inner box |dx|, |dy| <= p with p (|c| + |s|) <= min(w, h) 2^29 (Q30 c, s; see
 *    lm_rect_prepare): then |u|, |v| <= (|c| + |s|) p, inside: 32-bit accept;
 * 2. inside the box |dx| <= ex, |dy| <= ey (< 2^14), so u, v in Q15 with Q15 sin/cos fit
 *    32 bits; Q15 rounding moves u by at most 2^14 (|dx| + |dy|) in Q30, i.e. by
 *    quick_margin_q15 = ceil((ex + ey) / 2) in Q15: outside that band the Q15 answer is the
 *    Q30 answer (a band of (ex + ey) / 2^16 mm, 0.007 mm for a 40 cm square);
 * 3. inside the band, the exact Q30 rule in int64.
 */
/* Stages 2 and 3 of the rule, for a point inside the bounding box. */
static inline bool lm_rect_exact(const lm_rect_geom_t *g, int32_t x_mm, int32_t y_mm)
{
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

/* Range tests as one unsigned compare: x - lo wraps above span when x < lo (|x - lo| < 2^26). */
static inline bool lm_in_span(int32_t x, int32_t lo, uint32_t span) { return (uint32_t)(x - lo) <= span; }

static inline bool lm_rect_contains(const lm_rect_geom_t *g, int32_t x_mm, int32_t y_mm)
{
    /* The bounding box holds the whole rectangle: a cheap 32-bit reject first. */
    if (x_mm < g->min_x_mm || x_mm > g->max_x_mm || y_mm < g->min_y_mm || y_mm > g->max_y_mm) {
        return false;
    }
    if (x_mm >= g->in_min_x_mm && x_mm <= g->in_max_x_mm && y_mm >= g->in_min_y_mm && y_mm <= g->in_max_y_mm) {
        return true;
    }
    return lm_rect_exact(g, x_mm, y_mm);
}

/* Egocentric position of an odometric point. */
void lm_to_ego(const lm_rect_geom_t *g, int32_t x_mm, int32_t y_mm, int32_t *ex, int32_t *ey);

/* Every point inside: writes min(total, max_hits) hits (tree order), *n_total = all inside. */
lm_status_t lm_query_rect(const lm_t *lm, const lm_rect_t *rect, lm_hit_t *hits, size_t max_hits, size_t *n_total);

lm_status_t lm_obstacle_query(const lm_t *lm, const lm_rect_t *rect, lm_obstacle_t *out);
lm_status_t lm_separator_query(const lm_t *lm, const lm_rect_t *rect, lm_sep_t *out);

/* The accumulator behind lm_obstacle_query (for brute-force scans in benchmarks and tests). */
void lm_obs_acc_init(lm_obs_acc_t *acc, const lm_t *lm);
/* Start generation gen (its epoch multipliers, its horizon test); false: none of its points is
 * within the horizon (then add nothing of it). */
bool lm_obs_acc_gen(lm_obs_acc_t *acc, const lm_t *lm, const lm_gen_t *gen);
void lm_obs_acc_finish(lm_obs_acc_t *acc, const lm_params_t *params, lm_obstacle_t *out);

/* A clear point of weight w_q16 (lm_obs_acc_add's slow path). */
void lm_obs_acc_clear(lm_obs_acc_t *acc, uint32_t frame_id, uint32_t w_q16);

/* One stored point of the current generation, inside the rectangle (out of line: a scan's
 * loop stays lean; the tree walk inlines lm_obs_acc_point, the same arithmetic). */
void lm_obs_acc_add(lm_obs_acc_t *acc, const lm_point_t *p);

/* A point's weight: the high word of m_q28 * 16 factor_q16, i.e. m f / 2^28 truncated
 * (< 1 LSB); <= 2^16 (1 + 1e-4) as the exact weight is <= 1, so sums stay < 2^31. */
static inline uint32_t lm_obs_weight(uint32_t m_q28, const lm_point_t *p)
{
    return (uint32_t)(((uint64_t)m_q28 * ((uint32_t)p->factor_q16 << 4)) >> 32);
}

/* A point of weight w and type (code >> 24) & 15 (dt_code): its type's sum, its frame. */
static inline void lm_obs_acc_weighed(lm_obs_acc_t *acc, const lm_point_t *p, uint32_t code, uint32_t w)
{
    unsigned type = (code >> 24) & 15u;
    if (type == LM_TYPE_CLEAR) {
        lm_obs_acc_clear(acc, p->frame_id, w);
        return;
    }
    acc->type_w_q16[type] += w;
    acc->n_used++;
    if (((LM_OBSTACLE_MASK >> type) & 1u) != 0u) {
        uint32_t f = p->frame_id - acc->frame0;
        if (f < LM_OBS_FRAMES) {
            acc->has_obst[f >> 5] |= 1u << (f & 31u);
        } else {
            acc->overflow = true;
        }
    }
}

/* lm_obs_acc_add's body: the horizon test, the point's epoch multiplier, then the above. */
static inline void lm_obs_acc_point(lm_obs_acc_t *acc, const lm_point_t *p)
{
    uint32_t code = p->dt_code;
    if (!acc->all_fresh && acc->age0_us - (code & LM_DT_MASK) > acc->horizon_us) {
        return; /* dt <= now - start: no wrap */
    }
    lm_obs_acc_weighed(acc, p, code, lm_obs_weight(acc->m_q28[code >> 28], p));
}

/* The point weights 0.1^age are fix_pow_tenth_q16 / fix_pow_tenth_q30 (fix/fix.h). */

/* round(w * 2^16 / total), ties up, for 0 <= w <= total <= 2^30, total > 0: equal to
 * fix_muldiv(w, FIX_ONE, total), from a 32-bit reciprocal of total and one exact correction. */
q16_t lm_ratio_q16(uint32_t w, uint32_t total);

/* Absolute time of a stored point (generation start + dt). */
int64_t lm_point_time(const lm_t *lm, uint32_t serial);

#endif /* CMPACK_LM_H */
