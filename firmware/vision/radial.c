/*
 * radial.c - radial scan-line vision of radial.h (team report 2.1, Fig. 2).
 */
#include "vision/radial.h"

#include "rt/rt.h"

#include <string.h>

#define RAD_BIT(c) ((uint16_t)(1u << (c)))

/*
 * The ok/best table (report 2.1: "composed completely of color classes that are ok for the
 * object and which has k more pixels of the best color class"), the one place it lives.
 * Robot bodies are of unknown colour, so unknown pixels are ok for a robot seen by its
 * uniform; the ball, goals and walls admit only their own colour (a white wall next to the
 * unknown hall behind it must end where the white does). Stripe: from the wall rule.
 */
static const rad_rule_t rad_default_rules[RAD_OBJECT_TYPES] = {
    [RAD_WALL] = {RAD_BIT(SEG_WHITE), SEG_WHITE},
    [RAD_STRIPE] = {0, SEG_WHITE},
    [RAD_UNKNOWN_OBST] = {RAD_BIT(SEG_UNKNOWN), SEG_UNKNOWN},
    [RAD_RED_ROBOT] = {RAD_BIT(SEG_RED) | RAD_BIT(SEG_UNKNOWN), SEG_RED},
    [RAD_BLUE_ROBOT] = {RAD_BIT(SEG_BLUE) | RAD_BIT(SEG_UNKNOWN), SEG_BLUE},
    [RAD_BALL] = {RAD_BIT(SEG_ORANGE), SEG_ORANGE},
    [RAD_CYAN_GOAL] = {RAD_BIT(SEG_CYAN), SEG_CYAN},
    [RAD_YELLOW_GOAL] = {RAD_BIT(SEG_YELLOW), SEG_YELLOW},
};

void rad_default_params(rad_params_t *params)
{
    if (params == NULL) {
        return;
    }
    memset(params, 0, sizeof *params);
    params->min_range_mm = 0;
    params->max_range_mm = 4000;    /* beyond the field's diagonal from most places; 2.1: far = noisy */
    params->k = 5;                  /* report 2.1 */
    params->wall_min_width_mm = 50; /* report 2.1 (measured as a face: radial.h step 4) */
    params->uniform_min_px = 4;
    /* ERS-7: body 200 mm long, uniform on its back and sides 110..220 mm up (host_sim/render.c
     * draws them there); a robot standing at its near end reaches at most about 330 mm
     * (diagonal with the head) beyond it. */
    params->robot_depth_mm = 350;
    params->uniform_z_min_mm = 100;
    params->uniform_z_max_mm = 240;
    params->robot_join_mm = 200;
    params->ball_radius_mm = 42; /* RoboCup 2004 legged league ball, as obj.c */
    params->stop_at_wall = true;
    memcpy(params->rules, rad_default_rules, sizeof rad_default_rules);
}

static bool rad_params_ok(const rad_params_t *p)
{
    if (p->min_range_mm < 0 || p->max_range_mm <= p->min_range_mm || p->max_range_mm > 8000 ||
        p->wall_min_width_mm < 0 || p->robot_depth_mm < 0 || p->robot_depth_mm > 4000 ||
        p->uniform_z_min_mm > p->uniform_z_max_mm || p->robot_join_mm < 0 || p->robot_join_mm > 4000 ||
        p->ball_radius_mm < 0 || p->ball_radius_mm > 500) {
        return false;
    }
    for (int t = 0; t < RAD_OBJECT_TYPES; t++) {
        if (p->rules[t].best >= SEG_MAX_CLASSES) {
            return false;
        }
    }
    return true;
}

rad_status_t rad_init(rad_t *rad, const rad_params_t *params)
{
    if (rad == NULL) {
        return RAD_ERR_ARG;
    }
    memset(rad, 0, sizeof *rad);
    rad_default_params(&rad->params);
    if (params == NULL) {
        return RAD_OK;
    }
    if (!rad_params_ok(params)) {
        return RAD_ERR_PARAMS;
    }
    rad->params = *params;
    return RAD_OK;
}

bam_t rad_angle_bam(int32_t idx)
{
    int32_t i = ((idx % RAD_ANGLES) + RAD_ANGLES) % RAD_ANGLES;
    return fix_bam_wrap((i * 65536 + RAD_ANGLES / 2) / RAD_ANGLES);
}

/* Floor and ceiling of a / b for b > 0, quotient and remainder from one division (rt_divmod64:
 * C's truncating a / b and a % b; written as / and %, the robot's ABI makes two calls of the
 * same long division). */
static int64_t rad_floor_div(int64_t a, int64_t b)
{
    int64_t r;
    int64_t q = rt_divmod64(a, b, &r);
    return (r != 0 && a < 0) ? q - 1 : q;
}

static int64_t rad_ceil_div(int64_t a, int64_t b)
{
    int64_t r;
    int64_t q = rt_divmod64(a, b, &r);
    return (r != 0 && a > 0) ? q + 1 : q;
}

/* ------------------------------------------------------------------ the image of a ground ray */

/* Camera-frame coordinates of P(r) = r (cos a, sin a, 0): c(r) = c0 + r c1, Q20 mm (r in mm).
 * The visible interval is found in Q8 mm (r_q8 = 256 r): near the robot, looking down, one
 * mm of r is most of a pixel. */
typedef struct {
    int64_t c0[3], c1[3];
} rad_affine_t;

static void rad_affine(const cam_t *cam, bam_t a, rad_affine_t *l)
{
    int32_t s, c;
    fix_sincos_q30(a, &s, &c);
    const int32_t(*m)[3] = cam->rot_q30.m;
    const q16_t *p = cam->pos_mm_q16;
    for (int i = 0; i < 3; i++) {
        /* R^T (P - pos): column i of R dotted with the vector. Q30 * Q16 = Q46 -> Q20. */
        int64_t d = (int64_t)m[0][i] * p[0] + (int64_t)m[1][i] * p[1] + (int64_t)m[2][i] * p[2];
        l->c0[i] = -fix_round_shift64(d, 26);
        int64_t e = (int64_t)m[0][i] * c + (int64_t)m[1][i] * s; /* Q60 */
        l->c1[i] = fix_round_shift64(e, 40);
    }
}

/* Intersect [*lo, *hi] (Q8 mm) with { r : a + b r >= 0 } (r in mm; |a| < 2^54). */
static void rad_clip(int64_t a, int64_t b, int64_t *lo, int64_t *hi)
{
    if (b == 0) {
        if (a < 0) {
            *lo = 1;
            *hi = 0;
        }
    } else if (b > 0) {
        int64_t r = rad_ceil_div(-a * 256, b);
        if (r > *lo) {
            *lo = r;
        }
    } else {
        int64_t r = rad_floor_div(a * 256, -b);
        if (r < *hi) {
            *hi = r;
        }
    }
}

/* Pixel of P(r), r in Q8 mm, in Q16 (c(r).x >= RAD_MIN_DEPTH_MM is the caller's guarantee). */
static void rad_pixel(const cam_params_t *cp, const rad_affine_t *l, int64_t r_q8, q16_t *col, q16_t *row)
{
    int64_t x = l->c0[0] + fix_asr64(r_q8 * l->c1[0], 8);
    int64_t y = l->c0[1] + fix_asr64(r_q8 * l->c1[1], 8);
    int64_t z = l->c0[2] + fix_asr64(r_q8 * l->c1[2], 8);
    int64_t ty = y * 65536 / x, tz = z * 65536 / x; /* Q16 tangents */
    *col = fix_sat32((int64_t)cp->cx_q16 - (cp->fx_q16 * ty) / 65536);
    *row = fix_sat32((int64_t)cp->cy_q16 - (cp->fy_q16 * tz) / 65536);
}

/* The visible r-interval of the ray (radial.h step 2), Q8 mm; false if empty. */
static bool rad_visible(const cam_t *cam, const rad_params_t *p, const rad_affine_t *l, int64_t *lo, int64_t *hi)
{
    const cam_params_t *cp = &cam->params;
    const int64_t *c0 = l->c0, *c1 = l->c1;
    int64_t w1 = (int64_t)(cp->width - 1) * 65536 - cp->cx_q16;  /* W-1 - cx, Q16 */
    int64_t h1 = (int64_t)(cp->height - 1) * 65536 - cp->cy_q16; /* H-1 - cy, Q16 */
    *lo = (int64_t)p->min_range_mm * 256;
    *hi = (int64_t)p->max_range_mm * 256;
    rad_clip(c0[0] - ((int64_t)RAD_MIN_DEPTH_MM << 20), c1[0], lo, hi);
    /* col = cx - fx y/x >= 0        <=>  cx x - fx y >= 0 (x > 0), etc. (Q16 * Q20) */
    rad_clip(cp->cx_q16 * c0[0] - cp->fx_q16 * c0[1], cp->cx_q16 * c1[0] - cp->fx_q16 * c1[1], lo, hi);
    rad_clip(w1 * c0[0] + cp->fx_q16 * c0[1], w1 * c1[0] + cp->fx_q16 * c1[1], lo, hi);
    rad_clip(cp->cy_q16 * c0[0] - cp->fy_q16 * c0[2], cp->cy_q16 * c1[0] - cp->fy_q16 * c1[2], lo, hi);
    rad_clip(h1 * c0[0] + cp->fy_q16 * c0[2], h1 * c1[0] + cp->fy_q16 * c1[2], lo, hi);
    return *lo <= *hi;
}

/* Walk of the segment: one sample per pixel of the major axis, minor coordinate exact. */
typedef struct {
    bool x_major;
    int32_t m0;          /* major pixel of sample 0 */
    int32_t step;        /* +1 or -1 */
    int32_t n;           /* samples */
    q16_t minor0_q16;    /* minor coordinate at sample 0 */
    q16_t slope_q16;     /* minor change per sample */
    q16_t end_q16[2][2]; /* exact end points (col, row): the boundaries at the line's ends */
} rad_walk_t;

static void rad_walk_init(rad_walk_t *w, const cam_params_t *cp, q16_t c0, q16_t r0, q16_t c1, q16_t r1)
{
    int64_t dc = (int64_t)c1 - c0, dr = (int64_t)r1 - r0;
    int64_t adc = dc < 0 ? -dc : dc, adr = dr < 0 ? -dr : dr;
    w->x_major = adc >= adr;
    q16_t a0 = w->x_major ? c0 : r0, a1 = w->x_major ? c1 : r1;
    q16_t b0 = w->x_major ? r0 : c0;
    int64_t da = w->x_major ? dc : dr, db = w->x_major ? dr : dc;
    int32_t lim = (w->x_major ? cp->width : cp->height) - 1;
    int32_t m0 = fix_clamp(fix_to_int_round(a0), 0, lim);
    int32_t m1 = fix_clamp(fix_to_int_round(a1), 0, lim);
    w->end_q16[0][0] = c0;
    w->end_q16[0][1] = r0;
    w->end_q16[1][0] = c1;
    w->end_q16[1][1] = r1;
    w->m0 = m0;
    w->step = m1 >= m0 ? 1 : -1;
    w->n = (m1 >= m0 ? m1 - m0 : m0 - m1) + 1;
    if (da == 0) {
        w->slope_q16 = 0;
        w->minor0_q16 = b0;
    } else {
        w->slope_q16 = fix_sat32(db * 65536 * w->step / da);
        w->minor0_q16 = fix_sat32(b0 + (((int64_t)m0 * 65536 - a0) * db) / da);
    }
}

/* Exact (Q16) position of sample i. */
static void rad_walk_pos(const rad_walk_t *w, int32_t i, q16_t *col, q16_t *row)
{
    q16_t major = fix_from_int(w->m0 + i * w->step);
    q16_t minor = fix_sat32((int64_t)w->minor0_q16 + (int64_t)w->slope_q16 * i);
    *col = w->x_major ? major : minor;
    *row = w->x_major ? minor : major;
}

/* Read the line into rad->runs; returns the samples read. */
static inline __attribute__((always_inline)) int32_t rad_read(rad_t *rad, const rad_walk_t *w, const rad_in_t *in,
                                                              bool lazy, uint16_t *run_count, bool *truncated)
{
    const uint16_t width = in->width, height = in->height;
    const uint8_t *cls_img = in->classes;
    const uint8_t *py = NULL, *pu = NULL, *pv = NULL, *cells = NULL;
    uint16_t stride = width;
    if (lazy) {
        py = in->frame->y;
        pu = in->frame->u;
        pv = in->frame->v;
        stride = in->frame->stride;
        cells = in->table->cells;
    }
    const int32_t mlim = (w->x_major ? width : height) - 1;
    const int32_t nlim = (w->x_major ? height : width) - 1;
    int32_t major = w->m0;
    int32_t minor_q = w->minor0_q16 + 32768; /* rounding offset folded in */
    rad_run_t *runs = rad->runs;
    uint16_t nr = 0;
    uint8_t cur = 0xFF;
    int32_t pc = 0, pr = 0;
    int32_t i;
    for (i = 0; i < w->n; i++) {
        int32_t minor = fix_clamp(fix_asr32(minor_q, 16), 0, nlim);
        int32_t m = fix_clamp(major, 0, mlim);
        int32_t col = w->x_major ? m : minor, row = w->x_major ? minor : m;
        uint8_t c;
        if (lazy) {
            size_t k = (size_t)row * stride + (size_t)col;
            c = cells[seg_index(py[k], pu[k], pv[k])];
        } else {
            c = cls_img[(size_t)row * width + (size_t)col];
        }
        if (c != cur) {
            if (nr > 0) {
                runs[nr - 1].len = (uint16_t)(i - runs[nr - 1].first);
                runs[nr - 1].c1 = (uint16_t)pc;
                runs[nr - 1].r1 = (uint16_t)pr;
            }
            if (nr == RAD_MAX_RUNS) {
                *truncated = true;
                break;
            }
            runs[nr].cls = c;
            runs[nr].first = (uint16_t)i;
            runs[nr].c0 = (uint16_t)col;
            runs[nr].r0 = (uint16_t)row;
            nr++;
            cur = c;
        }
        pc = col;
        pr = row;
        major += w->step;
        minor_q += w->slope_q16;
    }
    if (i == w->n && nr > 0) {
        runs[nr - 1].len = (uint16_t)(i - runs[nr - 1].first);
        runs[nr - 1].c1 = (uint16_t)pc;
        runs[nr - 1].r1 = (uint16_t)pr;
    }
    *run_count = nr;
    return i;
}

/* ------------------------------------------------------------------ distances */

/* The ray through an image position, cam.h's dir = R (1, -(c - cx)/fx, -(r - cy)/fy) (Q16),
 * built here without the bearing and elevation cam_pixel_to_ray adds (two atan2 and a hypot
 * this stage does not use). */
static void rad_ray(const cam_t *cam, q16_t col, q16_t row, cam_ray_t *ray)
{
    const cam_params_t *p = &cam->params;
    const int32_t(*m)[3] = cam->rot_q30.m;
    const q16_t d[3] = {FIX_ONE, -fix_div(fix_sub_sat(col, p->cx_q16), p->fx_q16),
                        -fix_div(fix_sub_sat(row, p->cy_q16), p->fy_q16)};
    memset(ray, 0, sizeof *ray);
    for (int i = 0; i < 3; i++) {
        int64_t v = (int64_t)m[i][0] * d[0] + (int64_t)m[i][1] * d[1] + (int64_t)m[i][2] * d[2];
        ray->dir_q16[i] = fix_sat32(fix_round_shift64(v, 30));
    }
}

/* Ground point of the ray through an image position; false if it misses the ground
 * (cam_ray_to_plane reads only dir). */
static bool rad_ground(const cam_t *cam, q16_t col, q16_t row, int32_t *x, int32_t *y)
{
    cam_ray_t ray;
    rad_ray(cam, col, row, &ray);
    return cam_ray_to_plane(cam, &ray, 0, x, y) == CAM_OK;
}

/* Image position of the boundary before sample i (after == false) or after it: the midpoint
 * of the two samples, or the line's exact end point beyond its first or last sample. */
static void rad_boundary_pos(const rad_walk_t *w, int32_t i, bool after, q16_t *c, q16_t *r)
{
    int32_t j = after ? i + 1 : i - 1;
    if (j < 0 || j >= w->n) {
        const q16_t *e = w->end_q16[after ? 1 : 0];
        *c = e[0];
        *r = e[1];
        return;
    }
    q16_t c1, r1, c2, r2;
    rad_walk_pos(w, i, &c1, &r1);
    rad_walk_pos(w, j, &c2, &r2);
    *c = (q16_t)(((int64_t)c1 + c2) / 2);
    *r = (q16_t)(((int64_t)r1 + r2) / 2);
}

/* Ground point of the boundary before (or after) sample i (rad_boundary_pos). */
static bool rad_boundary(const cam_t *cam, const rad_walk_t *w, int32_t i, bool after, int32_t *x, int32_t *y)
{
    q16_t c, r;
    rad_boundary_pos(w, i, after, &c, &r);
    return rad_ground(cam, c, r, x, y);
}

static int32_t rad_boundary_dist(const cam_t *cam, const rad_walk_t *w, int32_t i, bool after)
{
    int32_t x, y;
    if (!rad_boundary(cam, w, i, after, &x, &y)) {
        return RAD_DIST_UNKNOWN;
    }
    return fix_hypot(x, y);
}

/* ------------------------------------------------------------------ IdentifyObjects */

static bool rad_ok(uint16_t mask, uint8_t cls) { return cls < 16u && (((unsigned)mask >> cls) & 1u) != 0u; }

typedef struct {
    rad_object_t obj[RAD_OBJECT_TYPES];
    bool have[RAD_OBJECT_TYPES];
} rad_found_t;

static void rad_keep(rad_found_t *f, const rad_object_t *o)
{
    int t = (int)o->type;
    if (!f->have[t] || o->first < f->obj[t].first) {
        f->obj[t] = *o;
        f->have[t] = true;
    }
}

/* Fill the image part and near/far distances of an object made of runs fb..lb. */
static void rad_make(const rad_t *rad, const cam_t *cam, const rad_walk_t *w, const rad_line_t *line, int fb, int lb,
                     uint16_t best, uint16_t other, rad_object_t *o)
{
    const rad_run_t *a = &rad->runs[fb], *b = &rad->runs[lb];
    memset(o, 0, sizeof *o);
    o->angle_bam = line->angle_bam;
    o->first = a->first;
    o->last = (uint16_t)(b->first + b->len - 1);
    o->c0 = a->c0;
    o->r0 = a->r0;
    o->c1 = b->c1;
    o->r1 = b->r1;
    o->best_px = best;
    o->other_px = other;
    o->clipped_near = o->first == 0;
    int32_t x, y;
    if (rad_boundary(cam, w, o->first, false, &x, &y)) {
        o->x_mm = x;
        o->y_mm = y;
        o->distance_mm = fix_hypot(x, y);
    } else {
        o->distance_mm = RAD_DIST_UNKNOWN;
    }
    o->far_mm = rad_boundary_dist(cam, w, o->last, true);
}

/* Horizontal distance of an egocentric ground point from the camera's foot. */
static int32_t rad_cam_dist(const cam_t *cam, int32_t x, int32_t y)
{
    int32_t px = fix_to_int_round(cam->pos_mm_q16[0]), py = fix_to_int_round(cam->pos_mm_q16[1]);
    return fix_hypot(fix_sat32((int64_t)x - px), fix_sat32((int64_t)y - py));
}

/* Height of the white between ground points near (xn, yn) and far (xf, yf) seen as a face
 * standing at the near one: the far boundary's ray, from the camera at height Hc, crosses the
 * horizontal distance Dn of the near point at height Hc (Df - Dn) / Df (similar triangles;
 * D from the camera's foot). A wall (100 mm) shows its full height at any range; a 25 mm
 * field line, flat, shows 25 Hc / (Df sin(incidence)), a few mm unless it is seen almost
 * along its length. */
static int32_t rad_face_mm(const cam_t *cam, int32_t xn, int32_t yn, int32_t xf, int32_t yf)
{
    int32_t dn = rad_cam_dist(cam, xn, yn), df = rad_cam_dist(cam, xf, yf);
    int32_t hc = fix_to_int_round(cam->pos_mm_q16[2]);
    if (df <= dn || df <= 0 || hc <= 0) {
        return 0;
    }
    return (int32_t)((int64_t)hc * (df - dn) / df);
}

/* Ball: the ray through the ball's nearest pixel is tangent to it and meets the ground short
 * of the contact point by R tan(b / 2), b its depression (the tangent passes R from the
 * centre: it crosses the centre's height R / sin b before it, then falls R / tan b). With
 * sin b = -dz / |d| and cos b = h / |d| (h = |(dx, dy)|): tan(b / 2) = -dz / (|d| + h).
 * Moves the ground point (x, y) that far along the ray's horizontal direction. */
static void rad_ball_contact(const cam_t *cam, const rad_walk_t *w, uint16_t first, int32_t r_mm, int32_t *x,
                             int32_t *y)
{
    q16_t c, r;
    rad_boundary_pos(w, first, false, &c, &r);
    cam_ray_t ray;
    rad_ray(cam, c, r, &ray);
    int32_t dx = ray.dir_q16[0], dy = ray.dir_q16[1], dz = ray.dir_q16[2];
    int32_t h = fix_hypot(dx, dy), n = fix_hypot(h, dz);
    if (dz >= 0 || h <= 0) {
        return;
    }
    int64_t corr = (int64_t)r_mm * -dz / ((int64_t)n + h); /* mm */
    *x = fix_sat32(*x + corr * dx / h);
    *y = fix_sat32(*y + corr * dy / h);
}

/* Peek ahead (report 2.1) for an unknown obstacle whose near end, the robot's foot, is the
 * ground point (nx, ny): red and blue pixels from run `from` on whose rays pass through the
 * robot's uniform volume, the band uniform_z_min..max mm up between 50 mm before and
 * robot_depth_mm beyond that foot (horizontal distance from the camera). One ray per run, at
 * its middle sample. So the window follows the robot's size at any range, and a uniform of a
 * robot further away (its ray is above the band there) is not counted. */
static void rad_peek(const rad_t *rad, const cam_t *cam, const rad_walk_t *w, uint16_t run_count, int from, int32_t nx,
                     int32_t ny, uint32_t *red, uint32_t *blue)
{
    const rad_params_t *p = &rad->params;
    *red = *blue = 0;
    int32_t sn = rad_cam_dist(cam, nx, ny);
    int64_t s0 = fix_max(sn - 50, 0), s1 = (int64_t)sn + p->robot_depth_mm;
    int64_t hc = fix_to_int_round(cam->pos_mm_q16[2]);
    for (int i = from; i < run_count; i++) {
        const rad_run_t *run = &rad->runs[i];
        if (run->cls != SEG_RED && run->cls != SEG_BLUE) {
            continue;
        }
        q16_t c, r;
        rad_walk_pos(w, run->first + run->len / 2, &c, &r);
        cam_ray_t ray;
        rad_ray(cam, c, r, &ray);
        int64_t h = fix_hypot(ray.dir_q16[0], ray.dir_q16[1]);
        if (h <= 0) {
            continue;
        }
        /* heights of the ray at horizontal distances s0 and s1 */
        int64_t z0 = hc + ray.dir_q16[2] * s0 / h, z1 = hc + ray.dir_q16[2] * s1 / h;
        int64_t zlo = z0 < z1 ? z0 : z1, zhi = z0 < z1 ? z1 : z0;
        if (zhi < p->uniform_z_min_mm || zlo > p->uniform_z_max_mm) {
            continue;
        }
        if (run->cls == SEG_RED) {
            *red += run->len;
        } else {
            *blue += run->len;
        }
    }
}

static void rad_identify(const rad_t *rad, const cam_t *cam, const rad_walk_t *w, int32_t n, uint16_t run_count,
                         rad_line_t *line)
{
    const rad_params_t *p = &rad->params;
    const rad_run_t *runs = rad->runs;
    rad_found_t f;
    memset(&f, 0, sizeof f);
    for (int t = 0; t < RAD_OBJECT_TYPES; t++) {
        const rad_rule_t *rule = &p->rules[t];
        if (t == RAD_STRIPE || rule->ok_mask == 0) {
            continue;
        }
        int i = 0;
        while (i < run_count) {
            if (!rad_ok(rule->ok_mask, runs[i].cls)) {
                i++;
                continue;
            }
            /* the maximal ok set starting at run i */
            uint32_t best = 0, other = 0;
            int fb = -1, lb = -1, j = i;
            for (; j < run_count; j++) {
                if (!rad_ok(rule->ok_mask, runs[j].cls)) {
                    /* White: a gap of up to RAD_WHITE_GAP_PX unknown pixels between white
                     * runs (noise, shading on a wall) does not end the set; it counts as
                     * other pixels. */
                    if (t == RAD_WALL && runs[j].cls == SEG_UNKNOWN && runs[j].len <= RAD_WHITE_GAP_PX &&
                        j + 1 < run_count && runs[j + 1].cls == SEG_WHITE && fb >= 0) {
                        other += runs[j].len;
                        continue;
                    }
                    break;
                }
                if (runs[j].cls == rule->best) {
                    best += runs[j].len;
                    fb = fb < 0 ? j : fb;
                    lb = j;
                } else {
                    other += runs[j].len;
                }
            }
            i = j;
            if (fb < 0 || best < other + p->k) {
                continue;
            }
            rad_object_t o;
            rad_make(rad, cam, w, line, fb, lb, (uint16_t)best, (uint16_t)other, &o);
            o.type = (rad_type_t)t;
            if (t == RAD_WALL) {
                /* report 2.1: >= 50 mm wide, and white >= green after it */
                uint32_t green = 0;
                for (int q = j; q < run_count; q++) {
                    green += runs[q].cls == SEG_FLOOR ? runs[q].len : 0u;
                }
                int32_t fx, fy;
                bool wide = true; /* far boundary above the horizon: the white reaches it */
                if (o.distance_mm != RAD_DIST_UNKNOWN && rad_boundary(cam, w, o.last, true, &fx, &fy)) {
                    o.face_mm = rad_face_mm(cam, o.x_mm, o.y_mm, fx, fy);
                    wide = o.face_mm >= p->wall_min_width_mm;
                }
                /* The far end off the carpet (radial.h step 4): the white meets the unknown
                 * hall with no carpet after it, or runs into the image edge (only part of a
                 * face seen: half the width suffices). */
                if (!wide && j < run_count && runs[j].cls == SEG_UNKNOWN && green < p->k) {
                    wide = true;
                    o.off_carpet = true;
                } else if (!wide && j == run_count && !line->truncated && line->far_mm < p->max_range_mm &&
                           o.face_mm >= p->wall_min_width_mm / 2) {
                    wide = true;
                    o.off_carpet = true;
                }
                o.type = (wide && best >= green) ? RAD_WALL : RAD_STRIPE;
                if (!f.have[o.type]) {
                    rad_keep(&f, &o);
                }
                if (o.type == RAD_WALL) {
                    break;
                }
                continue;
            }
            if (t == RAD_UNKNOWN_OBST && o.distance_mm != RAD_DIST_UNKNOWN) {
                uint32_t red, blue;
                rad_peek(rad, cam, w, run_count, fb, o.x_mm, o.y_mm, &red, &blue);
                if (red >= p->uniform_min_px && red > blue) {
                    o.type = RAD_RED_ROBOT;
                    o.relabelled = true;
                } else if (blue >= p->uniform_min_px && blue > red) {
                    o.type = RAD_BLUE_ROBOT;
                    o.relabelled = true;
                }
            }
            if (t == RAD_BALL && o.distance_mm != RAD_DIST_UNKNOWN && !o.clipped_near) {
                rad_ball_contact(cam, w, o.first, p->ball_radius_mm, &o.x_mm, &o.y_mm);
                o.distance_mm = fix_hypot(o.x_mm, o.y_mm);
            }
            rad_keep(&f, &o);
            break;
        }
    }
    /* Objects beyond the first wall are off the field. */
    uint16_t wall_end = UINT16_MAX;
    if (p->stop_at_wall && f.have[RAD_WALL]) {
        wall_end = f.obj[RAD_WALL].last;
    }
    line->object_count = 0;
    for (int t = 0; t < RAD_OBJECT_TYPES; t++) {
        if (!f.have[t] || f.obj[t].first > wall_end) {
            continue;
        }
        /* insertion by first sample (types in order for ties) */
        int k = line->object_count++;
        while (k > 0 && line->objects[k - 1].first > f.obj[t].first) {
            line->objects[k] = line->objects[k - 1];
            k--;
        }
        line->objects[k] = f.obj[t];
    }
    /* Clear: floor before the first object. */
    int32_t stop = line->object_count > 0 ? line->objects[0].first : n;
    int last_floor = -1;
    for (int i = 0; i < run_count && runs[i].first < stop; i++) {
        if (runs[i].cls == SEG_FLOOR) {
            last_floor = i;
        }
    }
    line->clear_valid = false;
    if (last_floor >= 0) {
        int32_t near = rad_boundary_dist(cam, w, 0, false);
        int32_t far = line->object_count > 0
                          ? line->objects[0].distance_mm
                          : rad_boundary_dist(cam, w, runs[last_floor].first + runs[last_floor].len - 1, true);
        if (near != RAD_DIST_UNKNOWN && far != RAD_DIST_UNKNOWN && far >= near) {
            line->clear_valid = true;
            line->clear_near_mm = near;
            line->clear_far_mm = far;
        }
    }
}

/* ------------------------------------------------------------------ across lines */

static int rad_find(const rad_line_t *l, rad_type_t t)
{
    for (int k = 0; k < l->object_count; k++) {
        if (l->objects[k].type == t) {
            return k;
        }
    }
    return -1;
}

/* The robot (red or blue) of line l within robot_join_mm (ground) of the point, or -1. */
static int rad_robot_near(const rad_line_t *l, int32_t x, int32_t y, int32_t join_mm, bool *blue)
{
    for (int k = 0; k < l->object_count; k++) {
        const rad_object_t *o = &l->objects[k];
        if ((o->type == RAD_RED_ROBOT || o->type == RAD_BLUE_ROBOT) && o->distance_mm != RAD_DIST_UNKNOWN &&
            fix_hypot(fix_sat32((int64_t)o->x_mm - x), fix_sat32((int64_t)o->y_mm - y)) <= join_mm) {
            *blue = o->type == RAD_BLUE_ROBOT;
            return k;
        }
    }
    return -1;
}

/* Peek across (radial.h step 4): the uniform is on the robot's back and sides, so from the
 * front it often lies under a neighbouring scan line only. An unknown obstacle whose near
 * point is within robot_join_mm of a robot's on the next line (5 degrees over) takes that
 * robot's colour, unless the lines on both sides disagree or the line already has a robot
 * of that colour. One pass each way, so a colour spreads along a run of lines on one robot. */
static void rad_relabel_across(const rad_params_t *p, rad_out_t *out)
{
    for (int pass = 0; pass < 2; pass++) {
        for (int n = 0; n < out->line_count; n++) {
            int i = pass == 0 ? n : out->line_count - 1 - n;
            rad_line_t *l = &out->lines[i];
            int u = rad_find(l, RAD_UNKNOWN_OBST);
            if (u < 0 || l->objects[u].distance_mm == RAD_DIST_UNKNOWN) {
                continue;
            }
            const rad_object_t *o = &l->objects[u];
            int votes[2] = {0, 0};
            for (int d = -1; d <= 1; d += 2) {
                int j = i + d;
                bool blue = false;
                if (j >= 0 && j < out->line_count &&
                    rad_robot_near(&out->lines[j], o->x_mm, o->y_mm, p->robot_join_mm, &blue) >= 0) {
                    votes[blue ? 1 : 0]++;
                }
            }
            if ((votes[0] > 0) == (votes[1] > 0)) {
                continue; /* none, or both colours: leave it unknown */
            }
            rad_type_t t = votes[1] > 0 ? RAD_BLUE_ROBOT : RAD_RED_ROBOT;
            if (rad_find(l, t) >= 0) {
                continue;
            }
            l->objects[u].type = t;
            l->objects[u].relabelled = true;
            l->objects[u].across = true;
        }
    }
}

/* ------------------------------------------------------------------ the frame */

/* Bearing from the origin of a corner's ground point, clipped (radial.h step 1). */
static bool rad_corner(const cam_t *cam, int32_t max_range_mm, q16_t col, q16_t row, bam_t *a)
{
    cam_ray_t ray;
    if (cam_pixel_to_ray(cam, col, row, &ray) != CAM_OK) {
        return false;
    }
    int32_t x, y;
    if (cam_ray_to_plane(cam, &ray, 0, &x, &y) == CAM_OK &&
        (int64_t)x * x + (int64_t)y * y <= (int64_t)max_range_mm * max_range_mm) {
        *a = fix_atan2(y, x);
        return true;
    }
    int32_t n = fix_hypot(ray.dir_q16[0], ray.dir_q16[1]);
    if (n == 0) {
        return false;
    }
    int64_t px = cam->pos_mm_q16[0] + (int64_t)ray.dir_q16[0] * max_range_mm * 65536 / n;
    int64_t py = cam->pos_mm_q16[1] + (int64_t)ray.dir_q16[1] * max_range_mm * 65536 / n;
    *a = fix_atan2(fix_sat32(py), fix_sat32(px));
    return true;
}

static bool rad_in_ok(const rad_in_t *in)
{
    if (in->cam == NULL || in->width == 0 || in->height == 0 || in->width != in->cam->params.width ||
        in->height != in->cam->params.height) {
        return false;
    }
    if (in->classes != NULL) {
        return true;
    }
    const hal_camera_frame_t *f = in->frame;
    return f != NULL && in->table != NULL && f->y != NULL && f->u != NULL && f->v != NULL && f->width == in->width &&
           f->height == in->height && f->stride >= f->width;
}

rad_status_t rad_update(rad_t *rad, const rad_in_t *in, rad_out_t *out)
{
    if (rad == NULL || in == NULL || out == NULL || !rad_in_ok(in)) {
        return RAD_ERR_ARG;
    }
    const rad_params_t *p = &rad->params;
    const cam_t *cam = in->cam;
    const cam_params_t *cp = &cam->params;
    out->line_count = 0;
    out->samples = 0;
    out->truncated_lines = 0;
    out->span_lo_bam = 0;
    out->span_hi_bam = 0;
    rad->frames++;

    /* 1. corners */
    const q16_t cc[2] = {0, fix_from_int(cp->width - 1)};
    const q16_t rr[2] = {0, fix_from_int(cp->height - 1)};
    const int32_t(*m)[3] = cam->rot_q30.m;
    bam_t axis = fix_atan2(m[1][0], m[0][0]);
    int32_t lo = INT32_MAX, hi = INT32_MIN;
    for (int k = 0; k < 4; k++) {
        bam_t a;
        if (rad_corner(cam, p->max_range_mm, cc[k & 1], rr[k >> 1], &a)) {
            int32_t rel = fix_bam_wrap(a - axis);
            lo = fix_min(lo, rel);
            hi = fix_max(hi, rel);
        }
    }
    if (lo > hi) {
        return RAD_OK; /* no corner has a bearing: nothing to scan */
    }
    out->span_lo_bam = axis + lo;
    out->span_hi_bam = axis + hi;
    int64_t i_lo = rad_ceil_div((int64_t)out->span_lo_bam * RAD_ANGLES, 65536);
    int64_t i_hi = rad_floor_div((int64_t)out->span_hi_bam * RAD_ANGLES, 65536);
    if (i_hi - i_lo + 1 > RAD_MAX_LINES) {
        i_hi = i_lo + RAD_MAX_LINES - 1;
    }

    for (int64_t idx = i_lo; idx <= i_hi; idx++) {
        rad_line_t *line = &out->lines[out->line_count++];
        memset(line, 0, sizeof *line);
        line->angle_idx = (uint8_t)(((idx % RAD_ANGLES) + RAD_ANGLES) % RAD_ANGLES);
        line->angle_bam = rad_angle_bam(line->angle_idx);
        /* 2. the segment */
        rad_affine_t aff;
        rad_affine(cam, line->angle_bam, &aff);
        int64_t r_lo, r_hi;
        if (!rad_visible(cam, p, &aff, &r_lo, &r_hi)) {
            continue;
        }
        line->near_mm = (int32_t)((r_lo + 128) >> 8);
        line->far_mm = (int32_t)((r_hi + 128) >> 8);
        rad_pixel(cp, &aff, r_lo, &line->c0_q16, &line->r0_q16);
        rad_pixel(cp, &aff, r_hi, &line->c1_q16, &line->r1_q16);
        rad_walk_t w;
        rad_walk_init(&w, cp, line->c0_q16, line->r0_q16, line->c1_q16, line->r1_q16);
        /* 3. runs */
        uint16_t nr = 0;
        int32_t n = in->classes != NULL ? rad_read(rad, &w, in, false, &nr, &line->truncated)
                                        : rad_read(rad, &w, in, true, &nr, &line->truncated);
        line->samples = (uint16_t)n;
        line->run_count = nr;
        out->samples += (uint32_t)n;
        out->truncated_lines += line->truncated ? 1u : 0u;
        /* 4, 5. objects, distances, clear */
        rad_identify(rad, cam, &w, n, nr, line);
    }
    rad_relabel_across(p, out);
    return RAD_OK;
}

size_t rad_points(const rad_out_t *out, int32_t clear_step_mm, rad_point_t *points, size_t max_points)
{
    if (out == NULL || points == NULL || clear_step_mm <= 0) {
        return 0;
    }
    size_t n = 0;
    for (int i = 0; i < out->line_count; i++) {
        const rad_line_t *l = &out->lines[i];
        for (int k = 0; k < l->object_count && n < max_points; k++) {
            const rad_object_t *o = &l->objects[k];
            if (o->distance_mm != RAD_DIST_UNKNOWN) {
                points[n].x_mm = o->x_mm;
                points[n].y_mm = o->y_mm;
                points[n].type = o->type;
                n++;
            }
        }
    }
    for (int i = 0; i < out->line_count; i++) {
        const rad_line_t *l = &out->lines[i];
        if (!l->clear_valid) {
            continue;
        }
        int32_t s, c;
        fix_sincos_q30(l->angle_bam, &s, &c);
        for (int32_t d = l->clear_near_mm;; d += clear_step_mm) {
            if (d > l->clear_far_mm) {
                d = l->clear_far_mm;
            }
            if (n >= max_points) {
                return n;
            }
            points[n].x_mm = (int32_t)fix_round_shift64((int64_t)c * d, 30);
            points[n].y_mm = (int32_t)fix_round_shift64((int64_t)s * d, 30);
            points[n].type = RAD_CLEAR;
            n++;
            if (d == l->clear_far_mm) {
                break;
            }
        }
    }
    return n;
}
