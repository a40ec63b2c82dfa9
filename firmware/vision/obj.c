/*
 * obj.c - ball, goals and beacons from regions (see obj.h for the methods).
 */
#include "vision/obj.h"

#include <string.h>

#define OBJ_CANDIDATES 4 /* regions of one class tried per object */

void obj_default_params(obj_params_t *p)
{
    if (p == NULL) {
        return;
    }
    p->ball_radius_mm = 42;
    p->ground_max_mm = 1500;
    p->size_tolerance_q16 = 104858; /* 1.6 */
    p->ball_min_area_px = 4;
    p->goal_min_area_px = 40;
    p->beacon_min_area_px = 6;
    p->beacon_band_mm = 100;
    p->beacon_centre_mm = 300;
    p->beacon_height_tol_mm = 120;
    p->beacon_radius_mm = 50;
    p->goal_height_mm = 300;
    p->ball_radius_bias_q16 = 3277;       /* 0.05 px */
    p->tilt_ball_radius_sd_q16 = 13107;   /* 0.2 px */
    p->tilt_beacon_height_sd_q16 = 32768; /* 0.5 px */
    p->tilt_row_sd_q16 = 19661;           /* 0.3 px */
    p->tilt_goal_min_px = 8;
    p->tilt_goal_height_mm = 305;
    p->tilt_goal_foot_px = 4;
}

void obj_init(obj_t *obj, const obj_params_t *params)
{
    if (obj == NULL) {
        return;
    }
    if (params != NULL) {
        obj->params = *params;
    } else {
        obj_default_params(&obj->params);
    }
    obj->tilt_sd_q16 = 0;
}

/* bam -> Q16 rad: x 2 pi (411775 = 2 pi in Q16). */
static q16_t obj_bam_rad(bam_t a) { return fix_sat32(fix_round_shift64((int64_t)fix_bam_wrap(a) * 411775, 16)); }

/* A tilt observation (tilt.h) of an object at egocentric bearing psi whose expected elevation e_exp
 * moves by -dz_cam * k (k in Q16 per mm) when the camera's height moves by dz_cam. A body pitch p about
 * the body centre turns every ray at bearing psi down by p cos psi and lowers the camera by x_cam p; a
 * roll r turns it up by r sin psi and raises the camera by y_cam r. */
static void obj_tilt_obs(const cam_t *cam, bam_t e_meas, bam_t e_exp, bam_t psi, q16_t k_q16, int32_t sd_q16,
                         tilt_obs_t *o)
{
    o->resid_q16 = obj_bam_rad(e_meas - e_exp);
    q16_t sp, cp;
    fix_sincos(psi, &sp, &cp);
    const int32_t xc = fix_to_int_round(cam->pos_mm_q16[0]), yc = fix_to_int_round(cam->pos_mm_q16[1]);
    o->j_q16[0] = fix_sat32(-(int64_t)cp - (int64_t)xc * k_q16);
    o->j_q16[1] = fix_sat32((int64_t)sp + (int64_t)yc * k_q16);
    o->var_q32 = (int64_t)sd_q16 * sd_q16;
    o->estimate_only = false;
}

/* The tilt's part of an observation's residual variance, s^2 |J|^2 (Q32 rad^2). */
static int64_t obj_tilt_var(const obj_t *obj, const tilt_obs_t *o)
{
    const int64_t s2 = (int64_t)obj->tilt_sd_q16 * obj->tilt_sd_q16;
    const int64_t jj = fix_round_shift64((int64_t)o->j_q16[0] * o->j_q16[0] + (int64_t)o->j_q16[1] * o->j_q16[1], 16);
    return fix_round_shift64(s2 * jj, 16);
}

/* Within the gate of 3 SDs of the residual the tilt's prior and the measurement give; only when the
 * tilt's part is the larger (a camera that tilts): an untilted one keeps the checks it had, so an
 * ideal camera's percepts stay as they were (test_loc_game's seeds 1-2 lost their p90 otherwise). */
static bool obj_tilt_gate(const obj_t *obj, const tilt_obs_t *o)
{
    const int64_t t2 = obj_tilt_var(obj, o);
    return t2 > o->var_q32 && (int64_t)o->resid_q16 * o->resid_q16 <= 9 * (o->var_q32 + t2);
}

static void obj_fill_image(obj_percept_t *p, const cmv_region_t *g)
{
    p->cen_x_q16 = g->cen_x_q16;
    p->cen_y_q16 = g->cen_y_q16;
    p->x_min = g->x_min;
    p->x_max = g->x_max;
    p->y_min = g->y_min;
    p->y_max = g->y_max;
    p->area_px = g->area_px;
}

static void obj_set_position(obj_percept_t *p, int32_t x_mm, int32_t y_mm, obj_dist_src_t src)
{
    p->x_mm = x_mm;
    p->y_mm = y_mm;
    p->distance_mm = fix_hypot(x_mm, y_mm);
    p->bearing_bam = fix_atan2(y_mm, x_mm);
    p->distance_source = src;
}

/* Camera centre plus d_mm along the ray (normalised here): egocentric x, y. */
static void obj_along_ray(const cam_t *cam, const cam_ray_t *ray, int32_t d_mm, int32_t *x, int32_t *y)
{
    int32_t n = fix_hypot(fix_hypot(ray->dir_q16[0], ray->dir_q16[1]), ray->dir_q16[2]);
    if (n == 0) {
        n = 1;
    }
    *x = fix_to_int_round(cam->pos_mm_q16[0]) + fix_muldiv(d_mm, ray->dir_q16[0], n);
    *y = fix_to_int_round(cam->pos_mm_q16[1]) + fix_muldiv(d_mm, ray->dir_q16[1], n);
}

/* Unit vector (Q16) of a pixel's ray. */
static void obj_unit_ray(const cam_t *cam, q16_t col_q16, q16_t row_q16, q16_t u[3])
{
    cam_ray_t r;
    cam_pixel_to_ray(cam, col_q16, row_q16, &r);
    int32_t n = fix_hypot(fix_hypot(r.dir_q16[0], r.dir_q16[1]), r.dir_q16[2]);
    for (int i = 0; i < 3; i++) {
        u[i] = fix_div(r.dir_q16[i], n > 0 ? n : 1);
    }
}

/* Angle between two unit vectors, bam: atan2(|a x b|, a.b) keeps small angles precise. */
static bam_t obj_angle(const q16_t a[3], const q16_t b[3])
{
    int32_t cx = fix_mul(a[1], b[2]) - fix_mul(a[2], b[1]);
    int32_t cy = fix_mul(a[2], b[0]) - fix_mul(a[0], b[2]);
    int32_t cz = fix_mul(a[0], b[1]) - fix_mul(a[1], b[0]);
    int32_t dot = fix_mul(a[0], b[0]) + fix_mul(a[1], b[1]) + fix_mul(a[2], b[2]);
    return fix_atan2(fix_hypot(fix_hypot(cx, cy), cz), dot);
}

/*
 * The ball. A sphere's image is not centred on the projection of its centre, so the centre's
 * ray is taken as the bisector of the rays to the two edges of the region's longer unclipped
 * extent (exact when those edges lie in a plane through the optical axis), and the angle
 * between those rays is the ball's angular diameter 2a: distance from the camera R / sin a.
 */
static bool obj_ball(const obj_t *obj, const cmv_region_t *g, const cam_t *cam, obj_percept_t *p, tilt_obs_t *obs,
                     bool *has_obs)
{
    const obj_params_t *prm = &obj->params;
    *has_obs = false;
    if (g->area_px < prm->ball_min_area_px) {
        return false;
    }
    bool clip_v = g->y_min == 0 || g->y_max + 1 >= cam->params.height;
    bool clip_h = g->x_min == 0 || g->x_max + 1 >= cam->params.width;
    int32_t w = g->x_max - g->x_min + 1, h = g->y_max - g->y_min + 1;
    bool use_v = clip_h ? true : (clip_v ? false : h >= w);
    q16_t e1[3], e2[3];
    if (use_v) {
        obj_unit_ray(cam, g->cen_x_q16, g->y_min * 65536 - 32768, e1);
        obj_unit_ray(cam, g->cen_x_q16, g->y_max * 65536 + 32768, e2);
    } else {
        obj_unit_ray(cam, g->x_min * 65536 - 32768, g->cen_y_q16, e1);
        obj_unit_ray(cam, g->x_max * 65536 + 32768, g->cen_y_q16, e2);
    }
    bool clipped = clip_v || clip_h;
    cam_ray_t ray;
    if (clipped) {
        cam_pixel_to_ray(cam, g->cen_x_q16, g->cen_y_q16, &ray);
    } else {
        for (int i = 0; i < 3; i++) {
            ray.dir_q16[i] = e1[i] + e2[i];
        }
        ray.bearing_bam = fix_atan2(ray.dir_q16[1], ray.dir_q16[0]);
        ray.elevation_bam = fix_atan2(ray.dir_q16[2], fix_hypot(ray.dir_q16[0], ray.dir_q16[1]));
    }
    bam_t half = obj_angle(e1, e2) / 2;
    q16_t sin_half = fix_sin(half);
    int32_t d_size = sin_half > 0 ? fix_muldiv(prm->ball_radius_mm, FIX_ONE, sin_half) : INT32_MAX;
    int32_t gx, gy;
    /* The tilt observation: an unclipped, round region (a ball half hidden by a robot is neither), its
     * size-based distance D from the camera; its centre should be at elevation asin(-dz / D), dz the
     * camera's height above the ball's centre; d e_exp / d z_cam = -1 / (D cos e_exp) for a fixed D.
     * Measurement SD: D = f R / r_px moves by D^2 sd_r / (f R), which moves asin(-dz / D) by
     * dz sd_r / (f R cos e); the centre's row adds sd_row / f. */
    const int32_t zc = fix_to_int_round(cam->pos_mm_q16[2]), dzc = zc - prm->ball_radius_mm;
    const int32_t wmax = w > h ? w : h, wd = w > h ? w - h : h - w;
    bool gate = false;
    /* ... and it fills its circle: pi (wmax / 2)^2 * 0.6 <= area, i.e. area * 64 >= 30 wmax^2 */
    const bool full = (int64_t)g->area_px * 64 >= 30 * (int64_t)wmax * wmax;
    /* The region is a little larger than the ball's disc (edge pixels of the rim count as orange): the
     * observation takes its angular radius less ball_radius_bias px (in bam: px / fy rad x 65536 /
     * (2 pi)); the percept keeps the region's own, as before. */
    const q16_t sin_obs = fix_sin(half - (bam_t)fix_round_shift64((int64_t)prm->ball_radius_bias_q16 * 10430 /
                                                                      fix_to_int_round(cam->params.fy_q16),
                                                                  16));
    const int32_t d_obs = sin_obs > 0 ? fix_muldiv(prm->ball_radius_mm, FIX_ONE, sin_obs) : INT32_MAX;
    if (!clipped && full && wmax >= 4 && wd <= 1 + wmax / 8 && dzc > 0 && d_obs > dzc + 1 && d_obs < 8000) {
        const int32_t dh = (int32_t)fix_isqrt64((uint64_t)((int64_t)d_obs * d_obs - (int64_t)dzc * dzc));
        const bam_t e_exp = fix_atan2(-dzc, dh);
        const q16_t ce = fix_cos(e_exp);
        const int32_t f = fix_to_int_round(cam->params.fy_q16);
        const int64_t dce = fix_round_shift64((int64_t)d_obs * ce, 16); /* D cos e, mm */
        const q16_t k = (q16_t)(FIX_ONE / (dce > 1 ? dce : 1));
        const int32_t sd_size = fix_div(fix_muldiv(dzc, prm->tilt_ball_radius_sd_q16, f * prm->ball_radius_mm), ce);
        const int32_t sd_row = prm->tilt_row_sd_q16 / f;
        obj_tilt_obs(cam, ray.elevation_bam, e_exp, ray.bearing_bam, k, fix_hypot(sd_size, sd_row), obs);
        gate = obj_tilt_gate(obj, obs);
        *has_obs = true;
    }
    cam_status_t st = cam_ray_to_plane(cam, &ray, prm->ball_radius_mm, &gx, &gy);
    if (st == CAM_ERR_NO_HIT && !gate) {
        return false; /* the centre of a ball on the ground is below the camera */
    }
    obj_fill_image(p, g);
    p->elevation_bam = ray.elevation_bam;
    q16_t f = cam->params.fx_q16;
    q16_t expect_r_q16 = fix_muldiv(f, prm->ball_radius_mm, d_size > 1 ? d_size : 1);
    if (st == CAM_OK) {
        int32_t dx = gx - fix_to_int_round(cam->pos_mm_q16[0]);
        int32_t dy = gy - fix_to_int_round(cam->pos_mm_q16[1]);
        int32_t dz = prm->ball_radius_mm - fix_to_int_round(cam->pos_mm_q16[2]);
        int32_t dcam = fix_hypot(fix_hypot(dx, dy), dz);
        if (dcam > prm->ball_radius_mm) {
            /* seen size vs the size a ball has at this distance: sin a vs R / D */
            q16_t expect_sin = fix_muldiv(prm->ball_radius_mm, FIX_ONE, dcam);
            q16_t ratio = fix_div(sin_half, expect_sin);
            q16_t tol = prm->size_tolerance_q16;
            if (!gate && (ratio > tol || (!clipped && ratio < fix_div(FIX_ONE, tol)))) {
                *has_obs = false;
                return false;
            }
            expect_r_q16 = fix_muldiv(f, prm->ball_radius_mm, dcam);
        }
    }
    if (st == CAM_OK && fix_hypot(gx, gy) < prm->ground_max_mm) {
        obj_set_position(p, gx, gy, OBJ_DIST_GROUND);
    } else {
        int32_t x, y;
        obj_along_ray(cam, &ray, d_size, &x, &y);
        obj_set_position(p, x, y, OBJ_DIST_SIZE);
    }
    /* Confidence: how much of the disk of the expected radius the region fills. */
    int64_t disk = ((int64_t)expect_r_q16 * expect_r_q16 >> 16) * 205887 >> 16; /* pi r^2, Q16 */
    if (disk > INT32_MAX) {
        disk = INT32_MAX;
    }
    q16_t fill = disk > 0 ? fix_div(fix_from_int((int32_t)g->area_px), (q16_t)disk) : 0;
    p->confidence_q16 = fix_clamp(fill, 0, FIX_ONE);
    p->visible = true;
    return true;
}

/*
 * A goal's tilt observation. With the camera below the walls' top, the goal's highest pixel is the top
 * of its nearest vertical edge (a front corner, or where the image's side border cuts the goal) and its
 * lowest pixel that edge's foot. The edge's column is the first run's (the highest pixel) or the last
 * run's (the lowest), whichever the goal covers over more rows; in that one column the goal's rows are
 * a vertical segment of height H at one horizontal distance d = H / (t_top - t_foot), from the slopes
 * of the rays through its top and bottom pixel edges, as a beacon's (obj.h); a camera's roll, which
 * moves the two corners' rows apart, does not enter it. The foot should then be at atan(-z_cam / d);
 * the measured elevation is that foot ray's. Measurement SD as a beacon's: z_cam sd_h / (f H) from the
 * size, sd_h / f from the foot's edge.
 * No observation (false) when the column's rows fall short of the region's by more than
 * tilt_goal_foot_px + 1/6 of its height (that edge's foot or top is hidden), the segment touches the
 * image's top or bottom border or is under tilt_goal_min_px rows, or a robot's uniform (red, blue)
 * lies in the goal's box or the two rows below it (a goalie before its goal hides the feet).
 */
static bool obj_goal_tilt_obs(const obj_params_t *prm, const cmv_t *cmv, const cmv_region_t *g, const cam_t *cam,
                              tilt_obs_t *obs)
{
    /* The nearest edge's column: the highest pixel's (the first run's) or the lowest's (the last run's),
     * whichever column the goal covers over more rows (a robot or the image border hides the other's
     * foot or top; with the camera rolled the two corners' columns both span the edge). */
    const cmv_run_t *ends[2] = {&cmv->runs[g->first_run], cmv_region_last_run(cmv, g)};
    uint16_t y_top = 0, y_foot = 0, col = 0;
    bool found = false;
    for (int e = 0; e < 2; e++) {
        uint16_t yt, yf;
        const uint16_t x = ends[e] != NULL ? (uint16_t)((ends[e]->x0 + ends[e]->x1) / 2u) : 0u;
        if (ends[e] != NULL && cmv_region_column(cmv, g, x, &yt, &yf) && (!found || yf - yt > y_foot - y_top)) {
            y_top = yt;
            y_foot = yf;
            col = x;
            found = true;
        }
    }
    const int32_t h_px = (int32_t)y_foot - (int32_t)y_top + 1;
    if (!found || y_top == 0u || y_foot + 1u >= cam->params.height || h_px < prm->tilt_goal_min_px ||
        (int32_t)(g->y_max - g->y_min + 1u) - h_px > prm->tilt_goal_foot_px + (int32_t)(g->y_max - g->y_min) / 6) {
        return false;
    }
    const uint16_t below = (uint16_t)(g->y_max + 2u < cam->params.height ? g->y_max + 2u : cam->params.height - 1u);
    if (cmv_box_has_class(cmv, 1u << SEG_RED | 1u << SEG_BLUE, g->x_min, g->x_max, g->y_min, below)) {
        return false;
    }
    const q16_t col_q16 = (q16_t)col * 65536;
    cam_ray_t top, foot;
    cam_pixel_to_ray(cam, col_q16, y_top * 65536 - 32768, &top);
    cam_pixel_to_ray(cam, col_q16, y_foot * 65536 + 32768, &foot);
    const q16_t tt = fix_div(top.dir_q16[2], fix_hypot(top.dir_q16[0], top.dir_q16[1]));
    const q16_t tb = fix_div(foot.dir_q16[2], fix_hypot(foot.dir_q16[0], foot.dir_q16[1]));
    if (tt <= tb) {
        return false;
    }
    const int32_t d = fix_muldiv(prm->tilt_goal_height_mm, FIX_ONE, tt - tb); /* horizontal, camera */
    const int32_t zcam = fix_to_int_round(cam->pos_mm_q16[2]);
    if (zcam <= 0 || zcam >= prm->tilt_goal_height_mm || d < 2 * zcam || d > 8000) {
        return false; /* the geometry above (camera below the top, far enough) does not hold */
    }
    const bam_t e_exp = fix_atan2(-zcam, d);
    const q16_t ce = fix_cos(e_exp);
    const q16_t k = (q16_t)(fix_round_shift64((int64_t)ce * ce, 16) / d);
    const int32_t f = fix_to_int_round(cam->params.fy_q16);
    const int32_t sd_size = fix_muldiv(zcam, prm->tilt_beacon_height_sd_q16, f * prm->tilt_goal_height_mm);
    obj_tilt_obs(cam, foot.elevation_bam, e_exp, foot.bearing_bam, k,
                 fix_hypot(sd_size, prm->tilt_beacon_height_sd_q16 / f), obs);
    /* A goal corrects the frame it is seen in but does not teach the tilt's SD: its residuals have a
     * longer tail than its noise model (visioncheck's ideal camera: MAD 0.07 deg, but 1 % over 1.8 deg),
     * and taught an untilted camera enough tilt to change its radial vision's tables. */
    obs->estimate_only = true;
    return true;
}

/* False when no goal observation can pass obj_goal's test s^2 |J|^2 > 4 v in this frame, so its runs need
 * not be read (an untilted camera's frames: its learnt SD under the edge's noise). A bound: v >= e^2,
 * e = the foot edge's SD (obj_goal_tilt_obs' second term), and |J| <= 1 + (|x| + |y|) k with
 * k <= 1 / d <= 1 / (2 z_cam) (obj_tilt_obs' J for a camera at x, y; obj_goal_tilt_obs needs
 * d >= 2 z_cam), with 1/8 to spare for the rounding of both. */
static bool obj_goal_tilt_possible(const obj_t *obj, const cam_t *cam)
{
    const int32_t zcam = fix_to_int_round(cam->pos_mm_q16[2]), f = fix_to_int_round(cam->params.fy_q16);
    if (zcam <= 0 || f <= 0) {
        return false;
    }
    const int64_t xy = (int64_t)fix_abs_sat(fix_to_int_round(cam->pos_mm_q16[0])) +
                       fix_abs_sat(fix_to_int_round(cam->pos_mm_q16[1]));
    const int64_t j_q16 = FIX_ONE + 2 + xy * FIX_ONE / (2 * zcam);
    const int64_t jj_q16 = fix_round_shift64(j_q16 * j_q16, 16);
    const int64_t s2 = (int64_t)obj->tilt_sd_q16 * obj->tilt_sd_q16;
    const int64_t t2_max = fix_round_shift64(s2 * jj_q16, 16) * 9 / 8 + 1;
    const int64_t e = obj->params.tilt_beacon_height_sd_q16 / f - 1;
    return t2_max > 4 * e * e;
}

static bool obj_goal(const obj_t *obj, const cmv_t *cmv, const cmv_region_t *g, const cam_t *cam, obj_percept_t *p,
                     tilt_obs_t *obs, bool *has_obs)
{
    const obj_params_t *prm = &obj->params;
    *has_obs = false;
    if (g->area_px < prm->goal_min_area_px) {
        return false;
    }
    cam_ray_t ray, bottom;
    cam_pixel_to_ray(cam, g->cen_x_q16, g->cen_y_q16, &ray);
    cam_pixel_to_ray(cam, g->cen_x_q16, g->y_max * 65536 + 32768, &bottom);
    int32_t x, y;
    cam_status_t st = cam_ray_to_plane(cam, &bottom, 0, &x, &y);
    if (st == CAM_ERR_NO_HIT) {
        return false; /* its foot is at or above the horizon: not on the field */
    }
    if (st == CAM_OK) {
        /* Apparent height at that distance: fy * H / D pixels (pinhole, level enough). */
        int32_t dist = fix_hypot(x - fix_to_int_round(cam->pos_mm_q16[0]), y - fix_to_int_round(cam->pos_mm_q16[1]));
        int32_t expect_px = dist > 0 ? fix_muldiv(fix_to_int_round(cam->params.fy_q16), prm->goal_height_mm, dist)
                                     : INT32_MAX / 4;
        int32_t h_px = (int32_t)g->y_max - (int32_t)g->y_min + 1;
        if (h_px > expect_px + expect_px / 2 + 4) {
            return false;
        }
    }
    obj_fill_image(p, g);
    p->elevation_bam = ray.elevation_bam;
    /* A goal observes the tilt only where the camera tilts clearly more than the observation's own
     * noise (s^2 |J|^2 > 4 v) and within 3 SDs (obj_tilt_gate, as a ball's size check): beyond, a foot
     * hidden by a robot or a mistaken edge is likelier than a tilt. With every goal observation used,
     * or with the ball's gate alone (s^2 |J|^2 > v), an untilted camera's games (make loc-game) were
     * worse: its learnt SD in play, from balls moving and half hidden, let in goals' outliers. */
    *has_obs = prm->tilt_goal_min_px > 0 && obj_goal_tilt_possible(obj, cam) &&
               obj_goal_tilt_obs(prm, cmv, g, cam, obs) && obj_tilt_var(obj, obs) > 4 * obs->var_q32 &&
               obj_tilt_gate(obj, obs);
    if (st == CAM_OK) {
        obj_set_position(p, x, y, OBJ_DIST_GROUND);
    } else {
        p->bearing_bam = ray.bearing_bam; /* bearing only */
        p->distance_source = OBJ_DIST_NONE;
    }
    /* A goal cut by the bottom edge has no visible foot: lower confidence. */
    p->confidence_q16 = g->y_max + 1 >= cam->params.height ? FIX_HALF : FIX_ONE;
    p->visible = true;
    return true;
}

static bool obj_beacon(const obj_t *obj, const cmv_region_t *top, const cmv_region_t *bot, const cam_t *cam,
                       obj_percept_t *p, tilt_obs_t *obs)
{
    const obj_params_t *prm = &obj->params;
    if (top->area_px < prm->beacon_min_area_px || bot->area_px < prm->beacon_min_area_px) {
        return false;
    }
    /* Stacked: columns overlap, centroids within the other's box, vertical gap small. */
    if (top->x_max < bot->x_min || bot->x_max < top->x_min) {
        return false;
    }
    int32_t h_top = top->y_max - top->y_min + 1, h_bot = bot->y_max - bot->y_min + 1;
    int32_t gap = (int32_t)bot->y_min - (int32_t)top->y_max - 1;
    int32_t gap_max = (h_top > h_bot ? h_top : h_bot) / 2 + 2;
    if (gap < -2 || gap > gap_max) {
        return false;
    }
    uint32_t a = top->area_px, b = bot->area_px;
    if (a > 4u * b || b > 4u * a) {
        return false;
    }
    q16_t cx = (q16_t)(((int64_t)top->cen_x_q16 * a + (int64_t)bot->cen_x_q16 * b) / (a + b));
    cam_ray_t rt, rb, rc;
    cam_pixel_to_ray(cam, cx, top->y_min * 65536 - 32768, &rt);
    cam_pixel_to_ray(cam, cx, bot->y_max * 65536 + 32768, &rb);
    cam_pixel_to_ray(cam, cx, (top->y_max + 1) * 65536, &rc); /* the band boundary */
    /* slopes dz / horizontal, Q16 */
    q16_t tt = fix_div(rt.dir_q16[2], fix_hypot(rt.dir_q16[0], rt.dir_q16[1]));
    q16_t tb = fix_div(rb.dir_q16[2], fix_hypot(rb.dir_q16[0], rb.dir_q16[1]));
    q16_t tc = fix_div(rc.dir_q16[2], fix_hypot(rc.dir_q16[0], rc.dir_q16[1]));
    if (tt <= tb) {
        return false;
    }
    int32_t d = fix_muldiv(2 * prm->beacon_band_mm, FIX_ONE, tt - tb); /* horizontal, camera */
    int32_t zc = fix_to_int_round(cam->pos_mm_q16[2]) +
                 fix_to_int_round(fix_mul(tc, fix_from_int(d > 32767 ? 32767 : d)));
    /* A tilt of t moves the implied centre height by about d t: allowed up to 3 SDs of the tilt. */
    const int32_t tol = prm->beacon_height_tol_mm +
                        3 * (int32_t)fix_round_shift64((int64_t)obj->tilt_sd_q16 * (d > 32767 ? 32767 : d), 16);
    if (zc - prm->beacon_centre_mm > tol || prm->beacon_centre_mm - zc > tol) {
        return false;
    }
    int32_t hn = fix_hypot(rc.dir_q16[0], rc.dir_q16[1]);
    /* The size method measures to the cylinder's near surface; the landmark is its axis. */
    int32_t d_axis = fix_add_sat(d, prm->beacon_radius_mm);
    int32_t x = fix_to_int_round(cam->pos_mm_q16[0]) + fix_muldiv(d_axis, rc.dir_q16[0], hn);
    int32_t y = fix_to_int_round(cam->pos_mm_q16[1]) + fix_muldiv(d_axis, rc.dir_q16[1], hn);
    memset(p, 0, sizeof *p);
    p->cen_x_q16 = cx;
    p->cen_y_q16 = (top->y_max + 1) * 65536;
    p->x_min = top->x_min < bot->x_min ? top->x_min : bot->x_min;
    p->x_max = top->x_max > bot->x_max ? top->x_max : bot->x_max;
    p->y_min = top->y_min;
    p->y_max = bot->y_max;
    p->area_px = a + b;
    p->elevation_bam = rc.elevation_bam;
    obj_set_position(p, x, y, OBJ_DIST_SIZE);
    /* The tilt observation: the band boundary (the beacon's centre height, at the near surface d away)
     * should be at atan((centre - z_cam) / d); d e_exp / d z_cam = -cos^2 e / d. Measurement SD: d =
     * 2 band / (t_top - t_bottom) moves by d^2 sd_h / (f 2 band), which moves the elevation by
     * |centre - z_cam| sd_h / (f 2 band) (cos^2 e taken as 1, a bound); the boundary's row adds sd_h / f. */
    {
        /* The boundary between the top band's last row and the next is at y_max + 1/2 (pixel centres at
         * integers; rc's y_max + 1 is half a pixel low, a 0.15 deg bias of these observations). */
        cam_ray_t rm;
        cam_pixel_to_ray(cam, cx, top->y_max * 65536 + 32768, &rm);
        const int32_t zcam = fix_to_int_round(cam->pos_mm_q16[2]);
        const int32_t dzb = prm->beacon_centre_mm - zcam, dd = d > 1 ? d : 1;
        const bam_t e_exp = fix_atan2(dzb, dd);
        const q16_t ce = fix_cos(e_exp);
        const q16_t k = (q16_t)(fix_round_shift64((int64_t)ce * ce, 16) / dd);
        const int32_t f = fix_to_int_round(cam->params.fy_q16);
        const int32_t sd_size = fix_muldiv(dzb < 0 ? -dzb : dzb, prm->tilt_beacon_height_sd_q16,
                                           f * 2 * prm->beacon_band_mm);
        /* the boundary row: its mixed pixels go to either band, as noisy as an edge (sd_h, not sd_row:
         * visioncheck's ideal camera, residuals 0.15 deg SD) */
        obj_tilt_obs(cam, rm.elevation_bam, e_exp, p->bearing_bam, k,
                     fix_hypot(sd_size, prm->tilt_beacon_height_sd_q16 / f), obs);
    }
    /* Confidence: balance of the two bands' areas (1 when equal). */
    p->confidence_q16 = fix_div(fix_from_int((int32_t)(a < b ? a : b)), fix_from_int((int32_t)(a > b ? a : b)));
    p->visible = true;
    return true;
}

void obj_update(obj_t *obj, const cmv_t *cmv, const cam_t *cam, obj_out_t *out)
{
    if (obj == NULL || cmv == NULL || cam == NULL || out == NULL) {
        return;
    }
    memset(out, 0, sizeof *out);
    tilt_obs_t obs[OBJ_COUNT];
    bool has_obs[OBJ_COUNT] = {false};
    for (size_t i = 0; i < OBJ_CANDIDATES; i++) {
        const cmv_region_t *g = cmv_region(cmv, SEG_ORANGE, i);
        if (g == NULL) {
            break;
        }
        if (obj_ball(obj, g, cam, &out->percepts[OBJ_BALL], &obs[OBJ_BALL], &has_obs[OBJ_BALL])) {
            break;
        }
        has_obs[OBJ_BALL] = false;
        memset(&out->percepts[OBJ_BALL], 0, sizeof out->percepts[OBJ_BALL]);
        out->rejected++;
    }
    const uint8_t goal_cls[2] = {SEG_CYAN, SEG_YELLOW};
    uint32_t band_used[2] = {0, 0}; /* goal-colour regions that are bands of accepted beacons */
    /* Beacons: every pink candidate with every goal-colour candidate, both stackings; the
     * largest accepted pair per type wins. */
    for (int k = 0; k < 2; k++) {
        for (size_t i = 0; i < OBJ_CANDIDATES; i++) {
            const cmv_region_t *pk = cmv_region(cmv, SEG_PINK, i);
            if (pk == NULL) {
                break;
            }
            for (size_t j = 0; j < OBJ_CANDIDATES; j++) {
                const cmv_region_t *gc = cmv_region(cmv, goal_cls[k], j);
                if (gc == NULL) {
                    break;
                }
                obj_percept_t cand;
                obj_type_t over = k == 0 ? OBJ_BEACON_PINK_CYAN : OBJ_BEACON_PINK_YELLOW;
                obj_type_t under = k == 0 ? OBJ_BEACON_CYAN_PINK : OBJ_BEACON_YELLOW_PINK;
                tilt_obs_t cand_obs;
                if (obj_beacon(obj, pk, gc, cam, &cand, &cand_obs)) {
                    band_used[k] |= 1u << j;
                    if (cand.area_px > out->percepts[over].area_px) {
                        out->percepts[over] = cand;
                        obs[over] = cand_obs;
                        has_obs[over] = true;
                    }
                } else if (obj_beacon(obj, gc, pk, cam, &cand, &cand_obs)) {
                    band_used[k] |= 1u << j;
                    if (cand.area_px > out->percepts[under].area_px) {
                        out->percepts[under] = cand;
                        obs[under] = cand_obs;
                        has_obs[under] = true;
                    }
                }
            }
        }
    }
    for (int k = 0; k < 2; k++) {
        obj_percept_t *p = &out->percepts[OBJ_GOAL_CYAN + k];
        for (size_t i = 0; i < OBJ_CANDIDATES; i++) {
            const cmv_region_t *g = cmv_region(cmv, goal_cls[k], i);
            if (g == NULL) {
                break;
            }
            if ((band_used[k] >> i) & 1u) {
                continue; /* a beacon's band */
            }
            if (obj_goal(obj, cmv, g, cam, p, &obs[OBJ_GOAL_CYAN + k], &has_obs[OBJ_GOAL_CYAN + k])) {
                break;
            }
            has_obs[OBJ_GOAL_CYAN + k] = false;
            memset(p, 0, sizeof *p);
            out->rejected++;
        }
    }
    for (int t = 0; t < OBJ_COUNT; t++) {
        if (has_obs[t] && out->tilt_obs_n < TILT_OBS_MAX) {
            out->tilt_obs[out->tilt_obs_n++] = obs[t];
        }
    }
}
