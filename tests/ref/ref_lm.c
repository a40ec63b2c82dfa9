/*
 * ref_lm.c - references for the local model; see ref_lm.h. Plain loops over plain lists.
 */
#include "ref/ref_lm.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define REF_PI 3.14159265358979323846

/* round(v / 2^30), ties away from zero, written independently of fix/. */
static int64_t ref_round30(int64_t v)
{
    int64_t m = v < 0 ? -v : v;
    int64_t r = (m + ((int64_t)1 << 29)) / ((int64_t)1 << 30);
    return v < 0 ? -r : r;
}

static void ref_centre(const ref_lm_pose_t *p, const ref_lm_rect_t *r, const ref_lm_trig_t *t, int64_t *cx, int64_t *cy)
{
    *cx = p->x_mm + ref_round30((int64_t)t->rc * r->cx_mm - (int64_t)t->rs * r->cy_mm);
    *cy = p->y_mm + ref_round30((int64_t)t->rs * r->cx_mm + (int64_t)t->rc * r->cy_mm);
}

bool ref_lm_inside_exact(const ref_lm_pose_t *pose, const ref_lm_rect_t *r, const ref_lm_trig_t *t, int32_t x_mm,
                         int32_t y_mm)
{
    int64_t cx, cy;
    ref_centre(pose, r, t, &cx, &cy);
    int64_t dx = x_mm - cx, dy = y_mm - cy;
    int64_t u = (int64_t)t->c * dx + (int64_t)t->s * dy;
    int64_t v = -(int64_t)t->s * dx + (int64_t)t->c * dy;
    /* 2|u| <= w 2^30 and 2|v| <= h 2^30 */
    return llabs(u) * 2 <= (int64_t)r->width_mm * 1073741824LL && llabs(v) * 2 <= (int64_t)r->height_mm * 1073741824LL;
}

static double ref_rad(int32_t bam) { return (double)bam * (2.0 * REF_PI / 65536.0); }

int ref_lm_inside_double(const ref_lm_pose_t *pose, const ref_lm_rect_t *r, int32_t x_mm, int32_t y_mm, double band_mm)
{
    double h = ref_rad(pose->heading_bam), th = ref_rad(pose->heading_bam + r->heading_bam);
    double cx = pose->x_mm + cos(h) * r->cx_mm - sin(h) * r->cy_mm;
    double cy = pose->y_mm + sin(h) * r->cx_mm + cos(h) * r->cy_mm;
    double dx = x_mm - cx, dy = y_mm - cy;
    double u = cos(th) * dx + sin(th) * dy, v = -sin(th) * dx + cos(th) * dy;
    double mu = fabs(u) - 0.5 * r->width_mm, mv = fabs(v) - 0.5 * r->height_mm;
    double m = mu > mv ? mu : mv; /* signed distance-like margin: < 0 inside */
    if (fabs(m) <= band_mm) {
        return -1;
    }
    return m < 0.0;
}

void ref_lm_ego(const ref_lm_pose_t *pose, double x, double y, double *ex, double *ey)
{
    double h = ref_rad(pose->heading_bam);
    double dx = x - pose->x_mm, dy = y - pose->y_mm;
    *ex = cos(h) * dx + sin(h) * dy;
    *ey = -sin(h) * dx + cos(h) * dy;
}

void ref_lm_obstacle(const ref_lm_pt_t *pts, size_t n, const ref_lm_pose_t *pose, const ref_lm_rect_t *r,
                     const ref_lm_trig_t *trig, int64_t now_us, int64_t horizon_us, const bool *is_obstacle,
                     int n_types, int clear_type, uint32_t frame_newest, uint32_t frame_window, ref_lm_obstacle_t *out)
{
    memset(out, 0, sizeof *out);
    double err[16] = {0};
    /* Pass 1: frames with an obstacle point in the rectangle and the horizon. */
    static uint32_t obst_frames[65536];
    size_t n_of = 0;
    for (size_t i = 0; i < n && n_of < 65536; i++) {
        const ref_lm_pt_t *q = &pts[i];
        int64_t qa = now_us - q->t_us;
        if (is_obstacle[q->type] && qa >= 0 && qa <= horizon_us &&
            ref_lm_inside_exact(pose, r, trig, q->x_mm, q->y_mm)) {
            if (frame_newest - q->frame_id < frame_window) {
                obst_frames[n_of++] = q->frame_id;
            } else {
                out->untracked = true;
            }
        }
    }
    for (size_t i = 0; i < n; i++) {
        const ref_lm_pt_t *p = &pts[i];
        int64_t age = now_us - p->t_us;
        if (age < 0 || age > horizon_us || !ref_lm_inside_exact(pose, r, trig, p->x_mm, p->y_mm)) {
            continue;
        }
        if (p->type == clear_type && frame_newest - p->frame_id >= frame_window) {
            out->untracked = true; /* counts */
        } else if (p->type == clear_type) {
            bool shadowed = false; /* an obstacle point of the same frame in the rectangle */
            for (size_t j = 0; j < n_of && !shadowed; j++) {
                shadowed = obst_frames[j] == p->frame_id;
            }
            if (shadowed) {
                out->n_clear_ignored++;
                continue;
            }
        }
        double w = pow(0.1, (double)age / 1e6);
        out->type_w[p->type] += w;
        /* firmware (lm.h): 1.01 LSB (truncation) + 1e-4 relative per point */
        err[p->type] += 1.01 / 65536.0 + 1.0e-4 * w;
        out->n_used++;
    }
    double e_tot = 0.0, e_obs = 0.0, w_obs = 0.0;
    for (int i = 0; i < n_types; i++) {
        out->total_w += out->type_w[i];
        e_tot += err[i];
        if (is_obstacle[i]) {
            w_obs += out->type_w[i];
            e_obs += err[i];
        }
    }
    out->total_bound = e_tot;
    if (out->total_w <= 0.0) {
        return;
    }
    double wlo = out->total_w - e_tot;
    for (int i = 0; i < n_types; i++) {
        out->type_prob[i] = out->type_w[i] / out->total_w;
        out->type_bound[i] = (err[i] + out->type_prob[i] * e_tot) / wlo + 0.5 / 65536.0;
    }
    out->obstacle_prob = w_obs / out->total_w;
    out->obstacle_bound = (e_obs + out->obstacle_prob * e_tot) / wlo + 0.5 / 65536.0;
}

void ref_lm_separator(const ref_lm_pt_t *pts, size_t n, const ref_lm_pose_t *pose, const ref_lm_rect_t *r,
                      const ref_lm_trig_t *trig, int64_t now_us, int64_t horizon_us, const bool *is_obstacle,
                      unsigned k, ref_lm_sep_t *out)
{
    memset(out, 0, sizeof *out);
    for (unsigned j = 0; j < k; j++) {
        out->d[j] = INFINITY;
    }
    for (size_t i = 0; i < n; i++) {
        const ref_lm_pt_t *p = &pts[i];
        int64_t age = now_us - p->t_us;
        if (!is_obstacle[p->type] || age < 0 || age > horizon_us ||
            !ref_lm_inside_exact(pose, r, trig, p->x_mm, p->y_mm)) {
            continue;
        }
        double ex, ey;
        ref_lm_ego(pose, p->x_mm, p->y_mm, &ex, &ey);
        for (unsigned j = 0; j < k; j++) {
            double a = ref_rad((int32_t)(j * 65536u / k));
            double d = cos(a) * ex + sin(a) * ey;
            if (d < out->d[j]) {
                out->d[j] = d;
            }
        }
        out->n_obstacles++;
    }
    if (out->n_obstacles == 0) {
        out->free_fraction = 1.0;
        return;
    }
    out->found = true;
    out->best_s = out->second_s = -INFINITY;
    for (unsigned j = 0; j < k; j++) {
        double a = ref_rad((int32_t)(j * 65536u / k));
        double s = out->d[j] - (cos(a) * r->cx_mm + sin(a) * r->cy_mm);
        if (s > out->best_s) {
            out->second_s = out->best_s;
            out->best_s = s;
            out->best = j;
        } else if (s > out->second_s) {
            out->second_s = s;
        }
    }
    double rad = sqrt((double)r->width_mm * r->height_mm / REF_PI);
    double t = out->best_s / rad;
    t = t > 1.0 ? 1.0 : (t < -1.0 ? -1.0 : t);
    out->free_fraction = 1.0 - acos(t) / REF_PI + t * sqrt(1.0 - t * t) / REF_PI;
}
