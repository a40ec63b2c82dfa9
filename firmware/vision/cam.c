/*
 * cam.c - the camera chain of cam.h in fixed point.
 */
#include "vision/cam.h"

#include <string.h>

void cam_default_params(cam_params_t *params)
{
    if (params == NULL) {
        return;
    }
    memset(params, 0, sizeof *params);
    params->width = HAL_CAM_WIDTH;
    params->height = HAL_CAM_HEIGHT;
    params->cx_q16 = (HAL_CAM_WIDTH - 1) * 32768; /* (W - 1) / 2 */
    params->cy_q16 = (HAL_CAM_HEIGHT - 1) * 32768;
    params->fx_q16 = CAM_FX_Q16;
    params->fy_q16 = CAM_FY_Q16;
    params->neck_mm_q16[0] = 4423680;   /* 67.5 */
    params->neck_mm_q16[2] = 1277952;   /* 19.5 */
    params->nod_mm_q16[2] = 5242880;    /* 80 */
    params->camera_mm_q16[0] = 5312348; /* 81.06 */
    params->camera_mm_q16[2] = -956826; /* -14.6 */
}

void cam_init(cam_t *cam, const cam_params_t *params)
{
    if (cam == NULL) {
        return;
    }
    memset(cam, 0, sizeof *cam);
    if (params != NULL) {
        cam->params = *params;
    } else {
        cam_default_params(&cam->params);
    }
    cam_pose_t level = {{0, 0, 0}, 0, 0};
    cam_update(cam, &level);
}

/* r = r * q, Q30. */
static void cam_mat_mul(cam_rot_t *rr, const cam_rot_t *qq)
{
    int32_t(*r)[3] = rr->m;
    const int32_t(*q)[3] = qq->m;
    int32_t out[3][3];
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            int64_t s = (int64_t)r[i][0] * q[0][j] + (int64_t)r[i][1] * q[1][j] + (int64_t)r[i][2] * q[2][j];
            out[i][j] = fix_sat32(fix_round_shift64(s, 30));
        }
    }
    memcpy(r, out, sizeof out);
}

static void cam_rot_y(cam_rot_t *q, bam_t a)
{
    int32_t s, c;
    fix_sincos_q30(a, &s, &c);
    int32_t m[3][3] = {{c, 0, s}, {0, FIX_Q30_ONE, 0}, {-s, 0, c}};
    memcpy(q->m, m, sizeof m);
}

static void cam_rot_z(cam_rot_t *q, bam_t a)
{
    int32_t s, c;
    fix_sincos_q30(a, &s, &c);
    int32_t m[3][3] = {{c, -s, 0}, {s, c, 0}, {0, 0, FIX_Q30_ONE}};
    memcpy(q->m, m, sizeof m);
}

static void cam_rot_x(cam_rot_t *q, bam_t a)
{
    int32_t s, c;
    fix_sincos_q30(a, &s, &c);
    int32_t m[3][3] = {{FIX_Q30_ONE, 0, 0}, {0, c, -s}, {0, s, c}};
    memcpy(q->m, m, sizeof m);
}

static bool cam_within(int32_t v, int32_t max) { return v >= -max && v <= max; }

bool cam_calib_valid(const cam_calib_t *calib)
{
    if (calib == NULL) {
        return false;
    }
    for (int i = 0; i < 3; i++) {
        if (!cam_within(calib->joint_offset_bam[i], CAM_CALIB_MAX_BAM) ||
            !cam_within(calib->mount_bam[i], CAM_CALIB_MAX_BAM) ||
            !cam_within(calib->mount_mm_q16[i], CAM_CALIB_MAX_MM * FIX_ONE)) {
            return false;
        }
    }
    return true;
}

/* out = r * v for Q30 r and Q16 v: Q16, rounded. */
static void cam_mul_v(const cam_rot_t *rr, const q16_t v[3], q16_t out[3])
{
    const int32_t(*r)[3] = rr->m;
    for (int i = 0; i < 3; i++) {
        int64_t s = (int64_t)r[i][0] * v[0] + (int64_t)r[i][1] * v[1] + (int64_t)r[i][2] * v[2];
        out[i] = fix_sat32(fix_round_shift64(s, 30));
    }
}

/* out = r^T * v. */
static void cam_mul_tv(const cam_rot_t *rr, const q16_t v[3], q16_t out[3])
{
    const int32_t(*r)[3] = rr->m;
    for (int i = 0; i < 3; i++) {
        int64_t s = (int64_t)r[0][i] * v[0] + (int64_t)r[1][i] * v[1] + (int64_t)r[2][i] * v[2];
        out[i] = fix_sat32(fix_round_shift64(s, 30));
    }
}

static void cam_translate(const cam_rot_t *r, q16_t t[3], const q16_t v[3])
{
    q16_t d[3];
    cam_mul_v(r, v, d);
    for (int i = 0; i < 3; i++) {
        t[i] = fix_add_sat(t[i], d[i]);
    }
}

void cam_update(cam_t *cam, const cam_pose_t *pose) { cam_update_rolled(cam, pose, 0); }

void cam_update_rolled(cam_t *cam, const cam_pose_t *pose, bam_t roll_bam)
{
    if (cam == NULL || pose == NULL) {
        return;
    }
    const cam_params_t *p = &cam->params;
    const cam_calib_t *k = &p->calib;
    cam_rot_t r, q;
    q16_t t[3] = {0, 0, fix_from_int(pose->body_height_mm)};
    cam_rot_y(&r, pose->body_pitch_bam);
    if (roll_bam != 0) { /* only when rolled: the level chain stays bit for bit */
        cam_rot_x(&q, roll_bam);
        cam_mat_mul(&r, &q);
    }
    cam_translate(&r, t, p->neck_mm_q16);
    cam_rot_y(&q, -(pose->head.tilt_bam - k->joint_offset_bam[0]));
    cam_mat_mul(&r, &q);
    cam_rot_z(&q, pose->head.pan_bam - k->joint_offset_bam[1]);
    cam_mat_mul(&r, &q);
    cam_translate(&r, t, p->nod_mm_q16);
    cam_rot_y(&q, -(pose->head.nod_bam - k->joint_offset_bam[2]));
    cam_mat_mul(&r, &q);
    cam_translate(&r, t, p->camera_mm_q16);
    /* The mounting only for a robot that has one: the nominal camera stays bit for bit. */
    if (k->mount_bam[0] != 0 || k->mount_bam[1] != 0 || k->mount_bam[2] != 0 || k->mount_mm_q16[0] != 0 ||
        k->mount_mm_q16[1] != 0 || k->mount_mm_q16[2] != 0) {
        cam_translate(&r, t, k->mount_mm_q16);
        cam_rot_z(&q, k->mount_bam[2]);
        cam_mat_mul(&r, &q);
        cam_rot_y(&q, k->mount_bam[1]);
        cam_mat_mul(&r, &q);
        cam_rot_x(&q, k->mount_bam[0]);
        cam_mat_mul(&r, &q);
    }
    cam->rot_q30 = r;
    memcpy(cam->pos_mm_q16, t, sizeof t);
}

/* Camera-frame ray (1, -(c-cx)/fx, -(r-cy)/fy) in Q16. */
static void cam_ray_cam(const cam_params_t *p, q16_t col_q16, q16_t row_q16, q16_t d[3])
{
    d[0] = FIX_ONE;
    d[1] = -fix_div(fix_sub_sat(col_q16, p->cx_q16), p->fx_q16);
    d[2] = -fix_div(fix_sub_sat(row_q16, p->cy_q16), p->fy_q16);
}

cam_status_t cam_pixel_to_ray(const cam_t *cam, q16_t col_q16, q16_t row_q16, cam_ray_t *ray)
{
    if (cam == NULL || ray == NULL) {
        return CAM_ERR_ARG;
    }
    q16_t d[3];
    cam_ray_cam(&cam->params, col_q16, row_q16, d);
    cam_mul_v(&cam->rot_q30, d, ray->dir_q16);
    ray->bearing_bam = fix_atan2(ray->dir_q16[1], ray->dir_q16[0]);
    ray->elevation_bam = fix_atan2(ray->dir_q16[2], fix_hypot(ray->dir_q16[0], ray->dir_q16[1]));
    return CAM_OK;
}

cam_status_t cam_ray_to_plane(const cam_t *cam, const cam_ray_t *ray, int32_t plane_z_mm, int32_t *x_mm, int32_t *y_mm)
{
    if (cam == NULL || ray == NULL || x_mm == NULL || y_mm == NULL) {
        return CAM_ERR_ARG;
    }
    int64_t dz = ray->dir_q16[2];
    int64_t h = (int64_t)plane_z_mm * 65536 - cam->pos_mm_q16[2]; /* plane minus camera, Q16 */
    /* t = h / dz must be positive: the ray goes towards the plane. */
    if (dz == 0 || (h < 0) != (dz < 0) || h == 0) {
        return CAM_ERR_NO_HIT;
    }
    int64_t adz = dz < 0 ? -dz : dz, ah = h < 0 ? -h : h;
    int64_t dmax = ray->dir_q16[0] < 0 ? -(int64_t)ray->dir_q16[0] : ray->dir_q16[0];
    int64_t ady = ray->dir_q16[1] < 0 ? -(int64_t)ray->dir_q16[1] : ray->dir_q16[1];
    if (ady > dmax) {
        dmax = ady;
    }
    /* |h * d / dz| > range  <=>  |h| * |d| > range * |dz| (all Q16, no overflow: < 2^62). */
    if (ah * dmax > (int64_t)CAM_MAX_RANGE_MM * 65536 * adz) {
        return CAM_ERR_FAR;
    }
    int64_t px = cam->pos_mm_q16[0] * 65536LL + h * ray->dir_q16[0] * 65536 / dz;
    int64_t py = cam->pos_mm_q16[1] * 65536LL + h * ray->dir_q16[1] * 65536 / dz;
    /* px, py are Q32 mm here; round to mm. */
    *x_mm = (int32_t)fix_round_shift64(px, 32);
    *y_mm = (int32_t)fix_round_shift64(py, 32);
    return CAM_OK;
}

cam_status_t cam_point_to_pixel(const cam_t *cam, int32_t x_mm, int32_t y_mm, int32_t z_mm, q16_t *col_q16,
                                q16_t *row_q16)
{
    if (cam == NULL || col_q16 == NULL || row_q16 == NULL) {
        return CAM_ERR_ARG;
    }
    q16_t v[3] = {fix_sub_sat(fix_from_int(x_mm), cam->pos_mm_q16[0]),
                  fix_sub_sat(fix_from_int(y_mm), cam->pos_mm_q16[1]),
                  fix_sub_sat(fix_from_int(z_mm), cam->pos_mm_q16[2])};
    q16_t c[3];
    cam_mul_tv(&cam->rot_q30, v, c);
    if (c[0] <= 0) {
        return CAM_ERR_BEHIND;
    }
    const cam_params_t *p = &cam->params;
    int64_t du = -((int64_t)p->fx_q16 * c[1]) / c[0];
    int64_t dv = -((int64_t)p->fy_q16 * c[2]) / c[0];
    *col_q16 = fix_sat32((int64_t)p->cx_q16 + du);
    *row_q16 = fix_sat32((int64_t)p->cy_q16 + dv);
    return CAM_OK;
}

void cam_horizon(const cam_t *cam, cam_horizon_t *hz)
{
    if (cam == NULL || hz == NULL) {
        return;
    }
    memset(hz, 0, sizeof *hz);
    const cam_params_t *p = &cam->params;
    /* dir_z = R20 - R21 (c - cx)/fx - R22 (r - cy)/fy = 0
     *  => r = cy + fy (R20 - R21 (c - cx)/fx) / R22. */
    int64_t r20 = cam->rot_q30.m[2][0], r21 = cam->rot_q30.m[2][1], r22 = cam->rot_q30.m[2][2];
    if (r22 > -(1 << 14) && r22 < (1 << 14)) { /* |R22| < 1.5e-5: the line is at infinity */
        return;
    }
    /* slope = -fy R21 / (fx R22): Q46 / Q30 = Q16; row0 = cy + fy (R20 + R21 cx / fx) / R22 */
    int64_t slope = -((int64_t)p->fy_q16 * r21) / (((int64_t)p->fx_q16 * r22) / 65536);
    int64_t a = r20 + r21 * p->cx_q16 / p->fx_q16; /* Q30 */
    int64_t row0 = (int64_t)p->cy_q16 + (int64_t)p->fy_q16 * a / r22;
    hz->valid = true;
    hz->slope_q16 = fix_sat32(slope);
    hz->row_at_col0_q16 = fix_sat32(row0);
    /* Moving up one row adds R22/fy to dir_z: above = smaller rows when R22 > 0. */
    hz->up_is_row_minus = r22 > 0;
}

bool cam_above_horizon(const cam_t *cam, q16_t col_q16, q16_t row_q16)
{
    if (cam == NULL) {
        return false;
    }
    q16_t d[3], e[3];
    cam_ray_cam(&cam->params, col_q16, row_q16, d);
    cam_mul_v(&cam->rot_q30, d, e);
    return e[2] > 0;
}
