/*
 * ref_lm.h - brute-force and double-precision references for the local model (lm_).
 *
 * - ref_lm_inside_exact: the documented integer inclusion rule, re-derived here in int64 from
 *   the Q30 sin/cos values the caller passes (taken from fix/, which has its own tests), so the
 *   tree traversal, pruning, growth and ageing are checked against a scan of a plain list.
 * - ref_lm_inside_double: the true rectangle in double with libm trig; answers -1 inside a
 *   band of band_mm around the boundary, where the integer rule is allowed to differ.
 * - ref_lm_obstacle: the report's obstacle query in double (exact 0.1^age_s weights) with the
 *   error bound the firmware documents (per point 1 LSB + 1e-4 relative), computed per query.
 * - ref_lm_separator: the separator over the same k directions in double.
 */
#ifndef REF_LM_H
#define REF_LM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

typedef struct {
    int32_t x_mm, y_mm; /* odometric */
    int64_t t_us;
    uint32_t frame_id;
    int type;
    uint32_t serial;
} ref_lm_pt_t;

typedef struct {
    int32_t x_mm, y_mm, heading_bam;
} ref_lm_pose_t;

typedef struct {
    int32_t cx_mm, cy_mm, width_mm, height_mm, heading_bam;
} ref_lm_rect_t;

/* Q30 cos/sin of the robot heading (rc, rs) and of robot + rect heading (c, s). */
typedef struct {
    int32_t rc, rs, c, s;
} ref_lm_trig_t;

bool ref_lm_inside_exact(const ref_lm_pose_t *pose, const ref_lm_rect_t *r, const ref_lm_trig_t *t, int32_t x_mm,
                         int32_t y_mm);
int ref_lm_inside_double(const ref_lm_pose_t *pose, const ref_lm_rect_t *r, int32_t x_mm, int32_t y_mm, double band_mm);
void ref_lm_ego(const ref_lm_pose_t *pose, double x, double y, double *ex, double *ey);

typedef struct {
    double type_w[16];
    double type_prob[16];
    double type_bound[16]; /* |firmware prob - type_prob| may reach this */
    double obstacle_prob, obstacle_bound;
    double total_w, total_bound;
    unsigned n_used, n_clear_ignored;
    bool untracked;
} ref_lm_obstacle_t;

/* pts: all points (the reference filters by rectangle, horizon and the clear rule itself).
 * The clear rule applies to frame ids f with (frame_newest - f) mod 2^32 < frame_window (the
 * firmware's documented window); points of other frames neither shadow nor are shadowed, and
 * out->untracked says such a clear or obstacle point was used. */
void ref_lm_obstacle(const ref_lm_pt_t *pts, size_t n, const ref_lm_pose_t *pose, const ref_lm_rect_t *r,
                     const ref_lm_trig_t *trig, int64_t now_us, int64_t horizon_us, const bool *is_obstacle,
                     int n_types, int clear_type, uint32_t frame_newest, uint32_t frame_window, ref_lm_obstacle_t *out);

typedef struct {
    bool found;
    unsigned best;
    double best_s, second_s; /* s_j of the best and the runner-up direction */
    double d[64];            /* min n_j . p per direction (mm) */
    double free_fraction;
    unsigned n_obstacles;
} ref_lm_sep_t;

void ref_lm_separator(const ref_lm_pt_t *pts, size_t n, const ref_lm_pose_t *pose, const ref_lm_rect_t *r,
                      const ref_lm_trig_t *trig, int64_t now_us, int64_t horizon_us, const bool *is_obstacle,
                      unsigned k, ref_lm_sep_t *out);

#endif /* REF_LM_H */
