/*
 * bench_lm.c - local model costs as curves over stored points n = 1k, 4k, 16k (issue 6):
 *
 *   lm_insert_<n>      one point, steady state: n/4 points per generation lifetime, so the
 *                      model holds 3n/4..n points and rotates every n/4 inserts (amortised in)
 *   lm_rotate_<n>      one generation rotation on a full model (4 x n/4), then the bookkeeping
 *                      struct is put back (a fixed 200-byte copy, the same at every n) so each
 *                      iteration rotates the same model: rotation changes nothing else
 *   lm_rect_<n>        40 x 40 cm rectangle query 300 mm ahead, hits with egocentric positions
 *   lm_obst_<n>        obstacle query on the same rectangle
 *   lm_obst_empty_<n>  obstacle query on a 40 x 40 cm rectangle 5 m away (no point inside):
 *                      the fixed cost (rectangle set-up, accumulator, four root tests, result)
 *   lm_obst_cold_4k, lm_obst_brute_cold_4k  the same two after evicting both cache levels (the
 *                      robot's first query of a frame); subtract lm_evict_4k, the eviction alone
 *   lm_obst_oracle_box_4k, lm_obst_oracle_in_4k  floors of the obstacle query (below)
 *   *_brute_<n>        the same answer by a simple loop over every stored point, with the same
 *                      inclusion test (lm_rect_contains) and weight arithmetic (lm_obs_acc_*:
 *                      one call per generation, then per point: test, then add)
 *
 * Points: uniform over 3 m x 3 m around the robot (what 3 s of radial vision covers while
 * walking and turning), all types, 40 points per 33 ms camera frame.
 */
#include "bench/bench.h"
#include "localmodel/lm.h"

static lm_t lm;
static lm_gens_t saved;
static lm_hit_t hits[2048];
static uint32_t rng_state = 12345u;
static int64_t t_next;
static int64_t t_step;
static uint32_t n_in_frame;
static uint32_t frame_id;

static const lm_rect_t query = {300, 0, 400, 400, 0};
static const lm_rect_t far_query = {5000, 5000, 400, 400, 0};

static void add_one(void)
{
    lm_obs_t o = {bench_rand_range(&rng_state, -1500, 1500), bench_rand_range(&rng_state, -1500, 1500),
                  (lm_type_t)bench_rand_range(&rng_state, 0, LM_TYPE_COUNT - 1)};
    if (++n_in_frame == 40u) {
        n_in_frame = 0u;
        frame_id++;
    }
    (void)lm_insert(&lm, &o, t_next, frame_id);
    t_next += t_step;
}

/* n points over exactly 4 generations (n/4 each), time ends just before the next rotation. */
static void *fill(uint32_t n)
{
    lm_params_t p = lm_params_default();
    (void)lm_init(&lm, &p);
    t_step = (int64_t)p.gen_lifetime_us * 4 / n;
    t_next = 1000000;
    for (uint32_t i = 0; i < n; i++) {
        add_one();
    }
    fix_pose_t pose = {20, -30, 1000};
    (void)lm_set_pose(&lm, &pose);
    saved = lm.g;
    return &lm;
}

static void *fill_1k(void) { return fill(1000u); }
static void *fill_4k(void) { return fill(4000u); }
static void *fill_16k(void) { return fill(16000u); }

static void run_insert(uint32_t iters, void *ctx)
{
    (void)ctx;
    for (uint32_t i = 0; i < iters; i++) {
        add_one();
    }
    bench_sink_u32(lm_point_count(&lm));
}

static void run_rotate(uint32_t iters, void *ctx)
{
    (void)ctx;
    for (uint32_t i = 0; i < iters; i++) {
        lm_rotate(&lm);
        bench_sink_u32(lm.g.count);
        lm.g = saved;
        bench_clobber(&lm);
    }
}

static void run_rect(uint32_t iters, void *ctx)
{
    (void)ctx;
    for (uint32_t i = 0; i < iters; i++) {
        size_t n = 0;
        bench_clobber(&lm);
        (void)lm_query_rect(&lm, &query, hits, 2048u, &n);
        bench_sink_u32((uint32_t)n);
    }
}

static void run_rect_brute(uint32_t iters, void *ctx)
{
    (void)ctx;
    for (uint32_t i = 0; i < iters; i++) {
        lm_rect_geom_t g;
        size_t n = 0;
        bench_clobber(&lm);
        (void)lm_rect_prepare(&lm, &query, &g);
        for (uint32_t k = 0; k < lm.g.count; k++) {
            const lm_gen_t *gen = &lm.g.gen[(lm.g.newest + LM_GENERATIONS - k) % LM_GENERATIONS];
            for (uint32_t s = gen->pt_start; s != gen->pt_end; s++) {
                const lm_point_t *p = &lm.points[s & (LM_MAX_POINTS - 1u)];
                if (lm_rect_contains(&g, p->x_mm, p->y_mm) && n < 2048u) {
                    lm_to_ego(&g, p->x_mm, p->y_mm, &hits[n].ego_x_mm, &hits[n].ego_y_mm);
                    hits[n].t_us = gen->t_start_us + lm_point_dt_us(p);
                    hits[n].frame_id = p->frame_id;
                    hits[n].serial = s;
                    hits[n].type = (lm_type_t)lm_point_type(p);
                    n++;
                }
            }
        }
        bench_sink_u32((uint32_t)n);
    }
}

static void run_obst(uint32_t iters, void *ctx)
{
    (void)ctx;
    for (uint32_t i = 0; i < iters; i++) {
        lm_obstacle_t ob;
        bench_clobber(&lm);
        (void)lm_obstacle_query(&lm, &query, &ob);
        bench_sink_i32(ob.obstacle_prob_q16);
    }
}

static void run_obst_empty(uint32_t iters, void *ctx)
{
    (void)ctx;
    for (uint32_t i = 0; i < iters; i++) {
        lm_obstacle_t ob;
        bench_clobber(&lm);
        (void)lm_obstacle_query(&lm, &far_query, &ob);
        bench_sink_i32(ob.total_weight_q16);
    }
}

/* The obstacle query's answer by a scan, with the query's own set-up, per-generation start and
 * finish. SCAN_BRUTE: every stored point, the same inclusion test, the accumulator out of line
 * (lm_obs_acc_add: the loop stays lean). SCAN_ORACLE_BOX / SCAN_ORACLE_IN: only the points an
 * ideal index would hand over (oracle_idx, below), tested or not, accumulated inline as the
 * tree walk does. */
typedef enum { SCAN_BRUTE, SCAN_ORACLE_BOX, SCAN_ORACLE_IN } scan_t;

/* Floors: what the obstacle query would cost if an index handed it, at no cost, exactly the
 * points of the rectangle's bounding box (lm_obst_oracle_box: each is still tested with
 * lm_rect_contains) or exactly the points inside (lm_obst_oracle_in: no test). Both run the
 * query's own set-up, per-generation start, inlined per-point accumulator and finish; the lists
 * are made at set-up by a scan, outside the measurement. A tree walk can only add to these. */
#define ORACLE_MAX 1024u
static uint16_t oracle_idx[LM_GENERATIONS][ORACLE_MAX];
static uint32_t oracle_n[LM_GENERATIONS];

static void *fill_oracle(bool box_only)
{
    (void)fill(4000u);
    lm_rect_geom_t g;
    (void)lm_rect_prepare(&lm, &query, &g);
    for (uint32_t k = 0; k < lm.g.count; k++) {
        const lm_gen_t *gen = &lm.g.gen[(lm.g.newest + LM_GENERATIONS - k) % LM_GENERATIONS];
        oracle_n[k] = 0u;
        for (uint32_t s = gen->pt_start; s != gen->pt_end; s++) {
            const lm_point_t *p = &lm.points[s & (LM_MAX_POINTS - 1u)];
            bool take = box_only ? p->x_mm >= g.min_x_mm && p->x_mm <= g.max_x_mm && p->y_mm >= g.min_y_mm &&
                                       p->y_mm <= g.max_y_mm
                                 : lm_rect_contains(&g, p->x_mm, p->y_mm);
            if (take && oracle_n[k] < ORACLE_MAX) {
                oracle_idx[k][oracle_n[k]++] = (uint16_t)(s & (LM_MAX_POINTS - 1u));
            }
        }
    }
    return &lm;
}

static void *fill_oracle_box(void) { return fill_oracle(true); }
static void *fill_oracle_in(void) { return fill_oracle(false); }

static int32_t obst_scan(scan_t how)
{
    lm_rect_geom_t g;
    lm_obs_acc_t acc;
    lm_obstacle_t ob;
    (void)lm_rect_prepare(&lm, &query, &g);
    lm_obs_acc_init(&acc, &lm);
    for (uint32_t k = 0; k < lm.g.count; k++) {
        const lm_gen_t *gen = &lm.g.gen[(lm.g.newest + LM_GENERATIONS - k) % LM_GENERATIONS];
        if (!lm_obs_acc_gen(&acc, &lm, gen)) {
            continue;
        }
        if (how == SCAN_BRUTE) {
            for (uint32_t s = gen->pt_start; s != gen->pt_end; s++) {
                const lm_point_t *p = &lm.points[s & (LM_MAX_POINTS - 1u)];
                if (lm_rect_contains(&g, p->x_mm, p->y_mm)) {
                    lm_obs_acc_add(&acc, p);
                }
            }
            continue;
        }
        for (uint32_t j = 0; j < oracle_n[k]; j++) {
            const lm_point_t *p = &lm.points[oracle_idx[k][j]];
            if (how == SCAN_ORACLE_IN || lm_rect_contains(&g, p->x_mm, p->y_mm)) {
                lm_obs_acc_point(&acc, p);
            }
        }
    }
    lm_obs_acc_finish(&acc, &lm.params, &ob);
    return ob.obstacle_prob_q16;
}

static int32_t obst_brute_once(void) { return obst_scan(SCAN_BRUTE); }

static void run_obst_oracle(uint32_t iters, scan_t how)
{
    for (uint32_t i = 0; i < iters; i++) {
        bench_clobber(&lm);
        bench_sink_i32(obst_scan(how));
    }
}

static void run_obst_brute(uint32_t iters, void *ctx)
{
    (void)ctx;
    for (uint32_t i = 0; i < iters; i++) {
        bench_clobber(&lm);
        bench_sink_i32(obst_brute_once());
    }
}

static void run_obst_oracle_box(uint32_t iters, void *ctx)
{
    (void)ctx;
    run_obst_oracle(iters, SCAN_ORACLE_BOX);
}

static void run_obst_oracle_in(uint32_t iters, void *ctx)
{
    (void)ctx;
    run_obst_oracle(iters, SCAN_ORACLE_IN);
}

/* Cold caches: on the robot the first query of a frame comes after vision has streamed the
 * camera planes, the class image and its tables (~250 KB) through the 256 KB L2. One read per
 * 32-byte line of a 512 KB buffer evicts both levels; lm_evict is that alone, so a query's
 * cold cost is its case minus lm_evict_4k. */
static uint32_t evict_buf[(512u * 1024u) / sizeof(uint32_t)];

static void evict_caches(void)
{
    uint32_t sum = 0u;
    for (size_t i = 0; i < sizeof evict_buf / sizeof evict_buf[0]; i += 32u / sizeof(uint32_t)) {
        sum += evict_buf[i];
    }
    bench_sink_u32(sum);
}

static void run_evict(uint32_t iters, void *ctx)
{
    (void)ctx;
    for (uint32_t i = 0; i < iters; i++) {
        bench_clobber(evict_buf);
        evict_caches();
    }
}

static void run_obst_cold(uint32_t iters, void *ctx)
{
    (void)ctx;
    for (uint32_t i = 0; i < iters; i++) {
        lm_obstacle_t ob;
        bench_clobber(evict_buf);
        evict_caches();
        bench_clobber(&lm);
        (void)lm_obstacle_query(&lm, &query, &ob);
        bench_sink_i32(ob.obstacle_prob_q16);
    }
}

static void run_obst_brute_cold(uint32_t iters, void *ctx)
{
    (void)ctx;
    for (uint32_t i = 0; i < iters; i++) {
        bench_clobber(evict_buf);
        evict_caches();
        bench_clobber(&lm);
        bench_sink_i32(obst_brute_once());
    }
}

#define LM_CASES(N, SETUP)                                                                                           \
    {"lm_insert_" N, "point", run_insert, .iters = 2048, .setup = SETUP, .rate_hz = 1200},                           \
        {"lm_rotate_" N, "rotation", run_rotate, .setup = SETUP}, {"lm_rect_" N, "query", run_rect, .setup = SETUP}, \
        {"lm_rect_brute_" N, "query", run_rect_brute, .setup = SETUP},                                               \
        {"lm_obst_" N, "query", run_obst, .setup = SETUP},                                                           \
        {"lm_obst_empty_" N, "query", run_obst_empty, .setup = SETUP},                                               \
    {                                                                                                                \
        "lm_obst_brute_" N, "query", run_obst_brute, .setup = SETUP                                                  \
    }

const bench_case_t bench_cases[] = {
    LM_CASES("1k", fill_1k),
    LM_CASES("4k", fill_4k),
    {"lm_obst_oracle_box_4k", "query", run_obst_oracle_box, .setup = fill_oracle_box},
    {"lm_obst_oracle_in_4k", "query", run_obst_oracle_in, .setup = fill_oracle_in},
    {"lm_evict_4k", "pass", run_evict, .iters = 8, .setup = fill_4k},
    {"lm_obst_cold_4k", "query", run_obst_cold, .iters = 8, .setup = fill_4k},
    {"lm_obst_brute_cold_4k", "query", run_obst_brute_cold, .iters = 8, .setup = fill_4k},
    LM_CASES("16k", fill_16k),
};
const size_t bench_case_count = sizeof bench_cases / sizeof bench_cases[0];
