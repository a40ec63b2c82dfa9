/* render.c - the synthetic camera; see render.h for the structure of a frame. */
#include "render.h"

#include <assert.h>
#include <float.h>
#include <math.h>
#include <string.h>

const render_box_t render_robot_parts[RENDER_ROBOT_PARTS] = {
    {-100, 100, -60, 60, 110, 220},       /* body */
    {50, 80, 47.5, 77.5, 0, 120},         /* legs */
    {50, 80, -77.5, -47.5, 0, 120},
    {-80, -50, 47.5, 77.5, 0, 120},
    {-80, -50, -77.5, -47.5, 0, 120},
    {95, 165, -35, 35, 220, 300},         /* head */
};

/* Material colours in sRGB, converted once to YUV (BT.601, full range, U = Cb, V = Cr). */
static const uint8_t mat_rgb[RMAT_COUNT][3] = {
    [RMAT_NONE] = {110, 105, 100},    [RMAT_OUTSIDE] = {90, 90, 95},
    [RMAT_FLOOR] = {40, 125, 60},     [RMAT_LINE] = {235, 235, 235},
    [RMAT_WALL] = {225, 225, 225},    [RMAT_GOAL_CYAN] = {40, 170, 220},
    [RMAT_GOAL_YELLOW] = {235, 210, 40}, [RMAT_BALL] = {250, 120, 30},
    [RMAT_BEACON_WHITE] = {230, 230, 230}, [RMAT_PINK] = {240, 90, 170},
    [RMAT_BEACON_CYAN] = {40, 170, 220}, [RMAT_BEACON_YELLOW] = {235, 210, 40},
    [RMAT_ROBOT_BODY] = {55, 55, 60}, [RMAT_RED] = {200, 30, 40},
    [RMAT_BLUE] = {30, 50, 190},
};

static const uint8_t mat_cls[RMAT_COUNT] = {
    [RMAT_NONE] = FIELD_CLASS_UNKNOWN, [RMAT_OUTSIDE] = FIELD_CLASS_UNKNOWN,
    [RMAT_FLOOR] = FIELD_CLASS_FLOOR, [RMAT_LINE] = FIELD_CLASS_WHITE,
    [RMAT_WALL] = FIELD_CLASS_WHITE, [RMAT_GOAL_CYAN] = FIELD_CLASS_CYAN,
    [RMAT_GOAL_YELLOW] = FIELD_CLASS_YELLOW, [RMAT_BALL] = FIELD_CLASS_ORANGE,
    [RMAT_BEACON_WHITE] = FIELD_CLASS_WHITE, [RMAT_PINK] = FIELD_CLASS_PINK,
    [RMAT_BEACON_CYAN] = FIELD_CLASS_CYAN, [RMAT_BEACON_YELLOW] = FIELD_CLASS_YELLOW,
    [RMAT_ROBOT_BODY] = FIELD_CLASS_UNKNOWN, [RMAT_RED] = FIELD_CLASS_RED,
    [RMAT_BLUE] = FIELD_CLASS_BLUE,
};

uint8_t render_mat_class(render_mat_t m)
{
    return m < RMAT_COUNT ? mat_cls[m] : FIELD_CLASS_UNKNOWN;
}

void render_mat_rgb(render_mat_t m, uint8_t rgb[3])
{
    memcpy(rgb, mat_rgb[m < RMAT_COUNT ? m : RMAT_NONE], 3);
}

static uint8_t clamp_u8(double v)
{
    return v <= 0.0 ? 0 : (v >= 255.0 ? 255 : (uint8_t)(v + 0.5));
}

/* Distance from p to segment ab (mm). */
static double seg_dist(double px, double py, double ax, double ay, double bx, double by)
{
    const double ex = bx - ax, ey = by - ay;
    const double l2 = ex * ex + ey * ey;
    double s = l2 > 0 ? ((px - ax) * ex + (py - ay) * ey) / l2 : 0;
    s = s < 0 ? 0 : (s > 1 ? 1 : s);
    const double dx = px - ax - s * ex, dy = py - ay - s * ey;
    return sqrt(dx * dx + dy * dy);
}

/* The line test for a carpet point: bits 0..line_count-1 are the field lines, bit 31 the
 * centre circle. Lines are capsules of the field's line width around their centre lines.
 * Only pixels in "mixed" fine cells get here (a few per cent of the carpet). */
static int line_hit(const field_t *f, uint32_t mask, double x, double y)
{
    const double hw = f->line_width_mm / 2.0;
    if (mask & 0x80000000u) {
        const double r = sqrt(x * x + y * y);
        if (fabs(r - f->center_circle_radius_mm) <= hw) {
            return 1;
        }
    }
    for (int i = 0; i < f->line_count; i++) {
        if ((mask >> i) & 1u) {
            const field_line_t *l = &f->lines[i];
            if (seg_dist(x, y, l->a.x_mm, l->a.y_mm, l->b.x_mm, l->b.y_mm) <= hw) {
                return 1;
            }
        }
    }
    return 0;
}

/* Smallest distance from (x, y) to any line's centre line or the centre circle (mm). */
static double line_dist(const field_t *f, double x, double y)
{
    double d = fabs(sqrt(x * x + y * y) - f->center_circle_radius_mm);
    for (int i = 0; i < f->line_count; i++) {
        const field_line_t *l = &f->lines[i];
        d = fmin(d, seg_dist(x, y, l->a.x_mm, l->a.y_mm, l->b.x_mm, l->b.y_mm));
    }
    return d;
}

int render_init(render_t *r, const field_t *f, const render_params_t *p)
{
    memset(r, 0, sizeof *r);
    r->field = f;
    r->params = *p;
    r->cells_x = (f->length_mm + RENDER_CELL_MM - 1) / RENDER_CELL_MM;
    r->cells_y = (f->width_mm + RENDER_CELL_MM - 1) / RENDER_CELL_MM;
    r->fine_x = (f->length_mm + RENDER_FINE_MM - 1) / RENDER_FINE_MM;
    r->fine_y = (f->width_mm + RENDER_FINE_MM - 1) / RENDER_FINE_MM;
    /* The shading's Q8 gain (1 + g x) vig stays in [0, 512] only for these (render.h). */
    if (!(p->illum_gradient >= -1.0 && p->illum_gradient <= 1.0 && p->vignette >= 0.0 && p->vignette <= 1.0)) {
        return -1;
    }
    if (r->cells_x * r->cells_y > RENDER_MAX_CELLS || r->fine_x * r->fine_y > RENDER_MAX_FINE_CELLS ||
        f->line_count > 31) {
        return -1;
    }
    /* A cell's mask holds every line that comes within half a line width (plus the cell's
     * half diagonal) of its centre: a conservative superset, exact tests follow per pixel. */
    const double hw = f->line_width_mm / 2.0;
    const double reach = hw + RENDER_CELL_MM * 0.7072;
    for (int cy = 0; cy < r->cells_y; cy++) {
        for (int cx = 0; cx < r->cells_x; cx++) {
            const double x = -f->length_mm / 2.0 + (cx + 0.5) * RENDER_CELL_MM;
            const double y = -f->width_mm / 2.0 + (cy + 0.5) * RENDER_CELL_MM;
            uint32_t m = 0;
            for (int i = 0; i < f->line_count; i++) {
                const field_line_t *l = &f->lines[i];
                if (seg_dist(x, y, l->a.x_mm, l->a.y_mm, l->b.x_mm, l->b.y_mm) <= reach) {
                    m |= 1u << i;
                }
            }
            if (fabs(sqrt(x * x + y * y) - f->center_circle_radius_mm) <= reach) {
                m |= 0x80000000u;
            }
            r->cell_mask[cy * r->cells_x + cx] = m;
        }
    }
    /* Fine cells: distance d from the centre to the nearest line is 1-Lipschitz, so every
     * point of the cell (within h of the centre) is on a line when d + h <= hw and off every
     * line when d - h > hw. h carries a margin for the rounding of the cell index. */
    const double h = RENDER_FINE_MM * 0.70711 + 0.01;
    for (int cy = 0; cy < r->fine_y; cy++) {
        for (int cx = 0; cx < r->fine_x; cx++) {
            const double x = -f->length_mm / 2.0 + (cx + 0.5) * RENDER_FINE_MM;
            const double y = -f->width_mm / 2.0 + (cy + 0.5) * RENDER_FINE_MM;
            const double d = line_dist(f, x, y);
            r->fine[cy * r->fine_x + cx] = d + h <= hw ? RENDER_FINE_LINE
                                         : (d - h > hw ? RENDER_FINE_NONE : RENDER_FINE_MIXED);
        }
    }
    for (int m = 0; m < RMAT_COUNT; m++) {
        const double R = mat_rgb[m][0], G = mat_rgb[m][1], B = mat_rgb[m][2];
        r->mat_yuv[m][0] = clamp_u8(0.299 * R + 0.587 * G + 0.114 * B);
        r->mat_yuv[m][1] = clamp_u8(128.0 - 0.168736 * R - 0.331264 * G + 0.5 * B);
        r->mat_yuv[m][2] = clamp_u8(128.0 + 0.5 * R - 0.418688 * G - 0.081312 * B);
        r->mat_class[m] = mat_cls[m];
    }
    /* Vignetting: cos^4-like fall-off approximated by 1 - k r^2 (r = 1 in the corners). */
    const double rmax2 = (RENDER_W / 2.0) * (RENDER_W / 2.0) + (RENDER_H / 2.0) * (RENDER_H / 2.0);
    for (int j = 0; j < RENDER_H; j++) {
        for (int i = 0; i < RENDER_W; i++) {
            const double du = i + 0.5 - RENDER_W / 2.0, dv = j + 0.5 - RENDER_H / 2.0;
            r->vignette_gain[j * RENDER_W + i] = (float)(1.0 - p->vignette * (du * du + dv * dv) / rmax2);
        }
    }
    /* A table of standard normal deviates x 16 (Box-Muller over a fixed LCG: reproducible). */
    uint64_t s = 0x9e3779b97f4a7c15ull;
    for (int i = 0; i < 4096; i += 2) {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        const double u1 = ((double)(s >> 11) + 0.5) / 9007199254740992.0;
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        const double u2 = (double)(s >> 11) / 9007199254740992.0;
        const double rad = sqrt(-2.0 * log(u1));
        const double a = 16.0 * rad * cos(2 * SIMCAM_PI * u2), b = 16.0 * rad * sin(2 * SIMCAM_PI * u2);
        r->gauss[i] = (int8_t)(a > 127 ? 127 : (a < -127 ? -127 : a));
        r->gauss[i + 1] = (int8_t)(b > 127 ? 127 : (b < -127 ? -127 : b));
    }
    /* The noise tables in Q8 (the gauss table holds 16 x N(0, 1), the sigma is taken x 16),
     * drawn from the gauss table by a second fixed stream. */
    const int yn = (int)lround(p->y_noise * 16.0), cn = (int)lround(p->uv_noise * 16.0);
    for (int i = 0; i < RENDER_NOISE_N + RENDER_W; i++) {
        if (i < RENDER_NOISE_N) {
            s = s * 6364136223846793005ull + 1442695040888963407ull;
            const int ny = yn * r->gauss[(s >> 20) & 4095], nc = cn * r->gauss[(s >> 40) & 4095];
            r->noise_y[i] = (int16_t)(ny > 32767 ? 32767 : (ny < -32767 ? -32767 : ny));
            r->noise_c[i] = (int16_t)(nc > 32767 ? 32767 : (nc < -32767 ? -32767 : nc));
        } else {
            r->noise_y[i] = r->noise_y[i - RENDER_NOISE_N];
            r->noise_c[i] = r->noise_c[i - RENDER_NOISE_N];
        }
    }
    return 0;
}

/* ---------------------------------------------------------------- per-frame geometry */

typedef struct {
    double d00[3], du[3], dv[3]; /* ray of pixel (i, j) = d00 + i du + j dv */
    double o[3];
} rays_t;

static void rays_setup(const simcam_pose_t *c, rays_t *rs)
{
    simcam_ray(c, 0.5, 0.5, rs->d00);
    for (int k = 0; k < 3; k++) {
        rs->du[k] = -c->left[k];
        rs->dv[k] = -c->up[k] * (c->f_px / c->fy_px);
        rs->o[k] = c->o[k];
    }
}

/* Screen rectangle of a world box (axis-aligned in a frame rotated by `heading` about z at
 * (px, py)); returns 0 when nothing of it can be on screen. The box is clipped at the near
 * plane x_cam = RENDER_NEAR_MM: the part in front projects inside the hull of the projected
 * front corners and of the points where the box's edges cross the near plane (a convex body
 * stays convex when clipped), so a box partly behind the camera covers only what it reaches. */
typedef struct {
    int i0, i1, j0, j1; /* inclusive pixel bounds */
} rect_t;

#define RENDER_NEAR_MM 1.0

static int screen_rect(const simcam_pose_t *c, double px, double py, double ch, double sh,
                       const render_box_t *b, rect_t *out)
{
    double q[8][3]; /* corners in camera coordinates: forward, left, up */
    int ahead = 0;
    for (int k = 0; k < 8; k++) {
        const double lx = (k & 1) ? b->x1 : b->x0, ly = (k & 2) ? b->y1 : b->y0;
        const double w[3] = {px + ch * lx - sh * ly - c->o[0], py + sh * lx + ch * ly - c->o[1],
                             ((k & 4) ? b->z1 : b->z0) - c->o[2]};
        q[k][0] = w[0] * c->fwd[0] + w[1] * c->fwd[1] + w[2] * c->fwd[2];
        q[k][1] = w[0] * c->left[0] + w[1] * c->left[1] + w[2] * c->left[2];
        q[k][2] = w[0] * c->up[0] + w[1] * c->up[1] + w[2] * c->up[2];
        ahead += q[k][0] > RENDER_NEAR_MM;
    }
    if (ahead == 0) {
        return 0;
    }
    double u0 = DBL_MAX, u1 = -DBL_MAX, v0 = DBL_MAX, v1 = -DBL_MAX;
    for (int k = 0; k < 8; k++) {
        if (q[k][0] > RENDER_NEAR_MM) {
            const double u = c->cx - c->f_px * q[k][1] / q[k][0], v = c->cy - c->fy_px * q[k][2] / q[k][0];
            u0 = fmin(u0, u); u1 = fmax(u1, u); v0 = fmin(v0, v); v1 = fmax(v1, v);
        }
        if (ahead == 8) {
            continue;
        }
        /* The three edges from corner k to the corners differing in one bit (each edge once). */
        for (int bit = 1; bit < 8; bit <<= 1) {
            const int m = k | bit;
            if (m == k) {
                continue;
            }
            const double a0 = q[k][0] - RENDER_NEAR_MM, a1 = q[m][0] - RENDER_NEAR_MM;
            if ((a0 > 0) == (a1 > 0)) {
                continue;
            }
            const double s = a0 / (a0 - a1);
            const double y = q[k][1] + s * (q[m][1] - q[k][1]), z = q[k][2] + s * (q[m][2] - q[k][2]);
            const double u = c->cx - c->f_px * y / RENDER_NEAR_MM, v = c->cy - c->fy_px * z / RENDER_NEAR_MM;
            u0 = fmin(u0, u); u1 = fmax(u1, u); v0 = fmin(v0, v); v1 = fmax(v1, v);
        }
    }
    /* Pixel centres at i + 0.5: the rectangle covers pixels whose centre lies inside it, plus
     * one pixel of margin against rounding. */
    if (u1 < -1.0 || u0 > RENDER_W + 1.0 || v1 < -1.0 || v0 > RENDER_H + 1.0) {
        return 0;
    }
    out->i0 = (int)fmax(0, floor(u0 - 1.0));
    out->i1 = (int)fmin(RENDER_W - 1, ceil(u1));
    out->j0 = (int)fmax(0, floor(v0 - 1.0));
    out->j1 = (int)fmin(RENDER_H - 1, ceil(v1));
    return out->i0 <= out->i1 && out->j0 <= out->j1;
}

/* Ray / box in the box's frame. Returns t of entry (> 0) or -1; *face: 0 x, 1 y, 2 z side. */
static double ray_box(const double o[3], const double d[3], const render_box_t *b, int *face)
{
    double tmin = 1e-9, tmax = DBL_MAX;
    const double lo[3] = {b->x0, b->y0, b->z0}, hi[3] = {b->x1, b->y1, b->z1};
    int f = -1;
    for (int k = 0; k < 3; k++) {
        if (fabs(d[k]) < 1e-12) {
            if (o[k] < lo[k] || o[k] > hi[k]) {
                return -1;
            }
            continue;
        }
        const double inv = 1.0 / d[k];
        double t0 = (lo[k] - o[k]) * inv, t1 = (hi[k] - o[k]) * inv;
        if (t0 > t1) {
            const double t = t0; t0 = t1; t1 = t;
        }
        if (t0 > tmin) {
            tmin = t0;
            f = k;
        }
        if (t1 < tmax) {
            tmax = t1;
        }
        if (tmin > tmax) {
            return -1;
        }
    }
    *face = f;
    return f < 0 ? -1 : tmin;
}

/* Writes one pixel's surface: depth, labels and the material's unshaded YUV (the shading pass
 * turns the YUV planes into the final image in place, so it never looks a material up). */
static void put(const render_t *r, render_image_t *out, int p, double t, uint8_t mat, uint8_t obj)
{
    out->depth[p] = (float)t;
    out->mat[p] = mat;
    out->obj[p] = obj;
    out->y[p] = r->mat_yuv[mat][0];
    out->u[p] = r->mat_yuv[mat][1];
    out->v[p] = r->mat_yuv[mat][2];
    out->cls[p] = r->mat_class[mat];
}

/* The same for a run of n pixels of one material (depth written by the caller). */
static void fill(const render_t *r, render_image_t *out, int p, int n, uint8_t mat, uint8_t obj)
{
    const size_t len = (size_t)n;
    memset(out->mat + p, mat, len);
    memset(out->obj + p, obj, len);
    memset(out->y + p, r->mat_yuv[mat][0], len);
    memset(out->u + p, r->mat_yuv[mat][1], len);
    memset(out->v + p, r->mat_yuv[mat][2], len);
    memset(out->cls + p, r->mat_class[mat], len);
}

/* Line code of a carpet point from the fine grid, the exact capsule test for mixed cells. */
static int carpet_line(const render_t *r, double gx, double gy)
{
    const field_t *f = r->field;
    const double L2 = f->length_mm / 2.0, W2 = f->width_mm / 2.0;
    int fx = (int)((gx + L2) * (1.0 / RENDER_FINE_MM)), fy = (int)((gy + W2) * (1.0 / RENDER_FINE_MM));
    fx = fx < 0 ? 0 : (fx >= r->fine_x ? r->fine_x - 1 : fx);
    fy = fy < 0 ? 0 : (fy >= r->fine_y ? r->fine_y - 1 : fy);
    const uint8_t code = r->fine[fy * r->fine_x + fx];
    if (code != RENDER_FINE_MIXED) {
        return code == RENDER_FINE_LINE;
    }
    int cx = (int)((gx + L2) * (1.0 / RENDER_CELL_MM)), cy = (int)((gy + W2) * (1.0 / RENDER_CELL_MM));
    cx = cx < 0 ? 0 : (cx >= r->cells_x ? r->cells_x - 1 : cx);
    cy = cy < 0 ? 0 : (cy >= r->cells_y ? r->cells_y - 1 : cy);
    const uint32_t m = r->cell_mask[cy * r->cells_x + cx];
    return m && line_hit(f, m, gx, gy);
}

/* How a background segment's depth is computed (see bg_class). */
enum { BG_CARPET, BG_GROUND, BG_XEXIT, BG_YEXIT, BG_HALL };

/* The background class of one ray: carpet (lines come later), goal floor through a goal mouth,
 * the wall rectangle (exit test, camera inside), the floor outside, the hall. */
static int bg_class(const render_t *r, const rays_t *rs, const double d[3], uint8_t *mat, uint8_t *obj)
{
    const field_t *f = r->field;
    const double L2 = f->length_mm / 2.0, W2 = f->width_mm / 2.0;
    const double ox = rs->o[0], oy = rs->o[1], oz = rs->o[2];
    double tg = -1, gx = 0, gy = 0;
    if (d[2] < 0) {
        tg = -oz / d[2];
        gx = ox + tg * d[0];
        gy = oy + tg * d[1];
        if (fabs(gx) <= L2 && fabs(gy) <= W2) {
            *mat = RMAT_FLOOR;
            *obj = ROBJ_FIELD;
            return BG_CARPET;
        }
    }
    const double tx = d[0] > 0 ? (L2 - ox) / d[0] : (d[0] < 0 ? (-L2 - ox) / d[0] : DBL_MAX);
    const double ty = d[1] > 0 ? (W2 - oy) / d[1] : (d[1] < 0 ? (-W2 - oy) / d[1] : DBL_MAX);
    const double te = tx < ty ? tx : ty;
    const double ze = oz + te * d[2];
    const int gi = d[0] > 0 ? 1 : 0;
    const double ye = oy + te * d[1];
    if (ze >= 0 && tx < ty && fabs(ye) < f->goals[gi].width_mm / 2.0) {
        /* Through a goal mouth: the goal's floor; its walls come in the object pass. */
        if (tg > 0) {
            const field_goal_t *g = &f->goals[gi];
            const double xin = fabs(gx) - L2;
            if (xin >= 0 && xin <= g->depth_mm && fabs(gy) <= g->width_mm / 2.0) {
                *mat = RMAT_FLOOR;
                *obj = (uint8_t)(ROBJ_GOAL0 + gi);
                return BG_GROUND;
            }
        }
    } else if (ze >= 0 && ze < f->wall_height_mm) {
        *mat = RMAT_WALL;
        *obj = ROBJ_WALL;
        return tx < ty ? BG_XEXIT : BG_YEXIT;
    }
    *mat = tg > 0 ? RMAT_OUTSIDE : RMAT_NONE;
    *obj = ROBJ_NONE;
    return tg > 0 ? BG_GROUND : BG_HALL;
}

/* Adds the column where a + b i changes sign, if it falls inside the row. */
static int add_root(double a, double b, double *roots, int n)
{
    if (b != 0) {
        const double x = -a / b;
        if (x > 0 && x < RENDER_W) {
            roots[n++] = x;
        }
    }
    return n;
}

#define BG_MAX_ROOTS 40

/* The columns where some background test can change its outcome along a row. The ray is
 * d(i) = d0 + i du, so each test of bg_class is the sign of a linear function of i once
 * multiplied by a quantity of constant sign between the roots of dx, dy, dz:
 * tx < ty: (X - ox) dy - (Y - oy) dx; exit height ze = z: (oz - z) dx + (X - ox) dz (and with
 * y); goal mouth ye = yb: (oy - yb) dx + (X - ox) dy; ground point gx = Xg: oz dx - (ox - Xg) dz
 * (and gy), for every wall X = +-L2, Y = +-W2, height 0 and wall_h, goal width and depth. Between
 * two roots the class is constant, so it is decided once per segment. */
static int bg_roots(const render_t *r, const rays_t *rs, const double d0[3], double *roots)
{
    const field_t *f = r->field;
    const double L2 = f->length_mm / 2.0, W2 = f->width_mm / 2.0, wh = f->wall_height_mm;
    const double ox = rs->o[0], oy = rs->o[1], oz = rs->o[2];
    const double *du = rs->du;
    int n = 0;
    for (int k = 0; k < 3; k++) {
        n = add_root(d0[k], du[k], roots, n);
    }
    for (int sx = -1; sx <= 1; sx += 2) {
        const double X = sx * L2, Y = sx * W2;
        const field_goal_t *g = &f->goals[sx > 0 ? 1 : 0];
        for (int sy = -1; sy <= 1; sy += 2) {
            const double Yw = sy * W2, yb = sy * g->width_mm / 2.0;
            n = add_root((X - ox) * d0[1] - (Yw - oy) * d0[0], (X - ox) * du[1] - (Yw - oy) * du[0], roots, n);
            n = add_root((oy - yb) * d0[0] + (X - ox) * d0[1], (oy - yb) * du[0] + (X - ox) * du[1], roots, n);
            const double Yg = sy * g->width_mm / 2.0;
            n = add_root(oz * d0[1] - (oy - Yg) * d0[2], oz * du[1] - (oy - Yg) * du[2], roots, n);
        }
        for (int h = 0; h < 2; h++) {
            const double z = h ? wh : 0.0;
            n = add_root((oz - z) * d0[0] + (X - ox) * d0[2], (oz - z) * du[0] + (X - ox) * du[2], roots, n);
            n = add_root((oz - z) * d0[1] + (Y - oy) * d0[2], (oz - z) * du[1] + (Y - oy) * du[2], roots, n);
        }
        const double Xg = sx * (L2 + g->depth_mm);
        n = add_root(oz * d0[0] - (ox - X) * d0[2], oz * du[0] - (ox - X) * du[2], roots, n);
        n = add_root(oz * d0[0] - (ox - Xg) * d0[2], oz * du[0] - (ox - Xg) * du[2], roots, n);
        n = add_root(oz * d0[1] - (oy - Y) * d0[2], oz * du[1] - (oy - Y) * du[2], roots, n);
    }
    for (int i = 1; i < n; i++) { /* insertion sort: a handful of roots per row */
        const double x = roots[i];
        int k = i;
        for (; k > 0 && roots[k - 1] > x; k--) {
            roots[k] = roots[k - 1];
        }
        roots[k] = x;
    }
    return n;
}

/* The carpet columns [a, b] of a row: filled with floor; depths and fine-grid cells come from a
 * loop without branches (single precision: the carpet is within a few metres, 1e-3 mm); only
 * the pixels in line or mixed cells take the exact test. */
static void carpet_run(const render_t *r, const rays_t *rs, const double d0[3], int row, int a, int b,
                       render_image_t *out)
{
    const field_t *f = r->field;
    const float L2 = (float)(f->length_mm / 2.0), W2 = (float)(f->width_mm / 2.0);
    const float ox = (float)rs->o[0], oy = (float)rs->o[1], noz = (float)-rs->o[2];
    const float inv_fine = 1.0f / RENDER_FINE_MM;
    const int fx_max = r->fine_x - 1, fy_max = r->fine_y - 1;
    fill(r, out, row + a, b - a + 1, RMAT_FLOOR, ROBJ_FIELD);
    const float x0 = (float)d0[0], y0 = (float)d0[1], z0 = (float)d0[2];
    const float xu = (float)rs->du[0], yu = (float)rs->du[1], zu = (float)rs->du[2];
    float *restrict dep = out->depth + row;
    int32_t cx[RENDER_W], cy[RENDER_W];
    for (int i = a; i <= b; i++) {
        const float fi = (float)i;
        const float tg = noz / (z0 + fi * zu);
        const float gx = ox + tg * (x0 + fi * xu), gy = oy + tg * (y0 + fi * yu);
        const int32_t fx = (int32_t)((gx + L2) * inv_fine), fy = (int32_t)((gy + W2) * inv_fine);
        cx[i] = fx < 0 ? 0 : (fx > fx_max ? fx_max : fx);
        cy[i] = fy < 0 ? 0 : (fy > fy_max ? fy_max : fy);
        dep[i] = tg;
    }
    for (int i = a; i <= b; i++) {
        const uint8_t code = r->fine[cy[i] * r->fine_x + cx[i]];
        if (code == RENDER_FINE_NONE) {
            continue;
        }
        int line = code == RENDER_FINE_LINE;
        if (!line) {
            const double dz = d0[2] + i * rs->du[2], tg = -rs->o[2] / dz;
            line = carpet_line(r, rs->o[0] + tg * (d0[0] + i * rs->du[0]), rs->o[1] + tg * (d0[1] + i * rs->du[1]));
        }
        if (line) {
            put(r, out, row + i, (double)dep[i], RMAT_LINE, ROBJ_FIELD);
        }
    }
}

/* Background: per row, the segments between bg_roots get their class from one ray each and
 * their depths from a loop of one formula (ground, exit through an end or a side wall). */
__attribute__((noinline)) static void background(const render_t *r, const rays_t *rs, render_image_t *out)
{
    const field_t *f = r->field;
    const double L2 = f->length_mm / 2.0, W2 = f->width_mm / 2.0;
    for (int j = 0; j < RENDER_H; j++) {
        const int row = j * RENDER_W;
        double d0[3];
        for (int k = 0; k < 3; k++) {
            d0[k] = rs->d00[k] + j * rs->dv[k];
        }
        double roots[BG_MAX_ROOTS];
        const int n = bg_roots(r, rs, d0, roots);
        int start = 0, carpet_start = -1, carpet_end = 0;
        for (int s = 0; s <= n && start < RENDER_W; s++) {
            int end = s < n ? (int)ceil(roots[s]) : RENDER_W;
            end = end > RENDER_W ? RENDER_W : end;
            if (end <= start) {
                continue;
            }
            const int mid = (start + end - 1) / 2;
            const double d[3] = {d0[0] + mid * rs->du[0], d0[1] + mid * rs->du[1], d0[2] + mid * rs->du[2]};
            uint8_t mat, obj;
            const int kind = bg_class(r, rs, d, &mat, &obj);
            float *restrict dep = out->depth + row;
            if (kind == BG_CARPET) {
                /* Carpet segments next to each other (split by roots of other tests) are one
                 * run: the carpet is convex, so the class holds up to the first other class. */
                carpet_end = end;
                if (carpet_start < 0) {
                    carpet_start = start;
                }
            } else {
                if (carpet_start >= 0) {
                    carpet_run(r, rs, d0, row, carpet_start, carpet_end - 1, out);
                    carpet_start = -1;
                }
                fill(r, out, row + start, end - start, mat, obj);
                /* depth = num / (c0 + i cu): the ground (-oz / dz) or a wall plane. */
                const int axis = kind == BG_GROUND ? 2 : (kind == BG_XEXIT ? 0 : 1);
                const double num = kind == BG_GROUND ? -rs->o[2]
                                 : kind == BG_XEXIT ? (d[0] > 0 ? L2 : -L2) - rs->o[0]
                                                    : (d[1] > 0 ? W2 : -W2) - rs->o[1];
                const double c0 = d0[axis], cu = rs->du[axis];
                if (kind == BG_HALL) {
                    for (int i = start; i < end; i++) {
                        dep[i] = FLT_MAX;
                    }
                } else {
                    for (int i = start; i < end; i++) {
                        dep[i] = (float)(num / (c0 + i * cu));
                    }
                }
            }
            start = end;
        }
        if (carpet_start >= 0) {
            carpet_run(r, rs, d0, row, carpet_start, carpet_end - 1, out);
        }
    }
}

/* The ray of pixel (i, j); along a row the next one is d + du. */
static void pixel_ray(const rays_t *rs, int i, int j, double d[3])
{
    for (int k = 0; k < 3; k++) {
        d[k] = rs->d00[k] + i * rs->du[k] + j * rs->dv[k];
    }
}

static void step_ray(const rays_t *rs, double d[3])
{
    d[0] += rs->du[0];
    d[1] += rs->du[1];
    d[2] += rs->du[2];
}

__attribute__((noinline)) static void draw_ball(const render_t *r, const render_scene_t *s, const simcam_pose_t *c,
                      const rays_t *rs, render_image_t *out)
{
    const double R = r->field->ball_radius_mm;
    const render_box_t bb = {-R, R, -R, R, 0, 2 * R};
    rect_t rc;
    if (!screen_rect(c, s->ball_x_mm, s->ball_y_mm, 1, 0, &bb, &rc)) {
        return;
    }
    const double q[3] = {rs->o[0] - s->ball_x_mm, rs->o[1] - s->ball_y_mm, rs->o[2] - R};
    const double qq = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] - R * R;
    for (int j = rc.j0; j <= rc.j1; j++) {
        double d[3];
        pixel_ray(rs, rc.i0, j, d);
        for (int i = rc.i0; i <= rc.i1; i++, step_ray(rs, d)) {
            const double a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            const double b = q[0] * d[0] + q[1] * d[1] + q[2] * d[2];
            const double disc = b * b - a * qq;
            if (disc < 0) {
                continue;
            }
            const double t = (-b - sqrt(disc)) / a;
            const int p = j * RENDER_W + i;
            if (t > 0 && t < (double)out->depth[p]) {
                put(r, out, p, t, RMAT_BALL, ROBJ_BALL);
            }
        }
    }
}

__attribute__((noinline)) static void draw_robot(const render_t *r, const simcam_pose_t *c, const rays_t *rs, const render_robot_t *rb, int idx,
                       render_image_t *out)
{
    const double ch = cos(rb->heading_rad), sh = sin(rb->heading_rad);
    const uint8_t uni = rb->team ? RMAT_BLUE : RMAT_RED;
    /* The ray in the robot's frame: o' = R^T (o - p), d' = R^T d; d' is linear in the pixel
     * (d'00 + i du' + j dv'), so it is stepped along a row instead of rotated per pixel. */
    const double ox = rs->o[0] - rb->x_mm, oy = rs->o[1] - rb->y_mm;
    const double o[3] = {ch * ox + sh * oy, -sh * ox + ch * oy, rs->o[2]};
    const double d00[3] = {ch * rs->d00[0] + sh * rs->d00[1], -sh * rs->d00[0] + ch * rs->d00[1], rs->d00[2]};
    const double du[3] = {ch * rs->du[0] + sh * rs->du[1], -sh * rs->du[0] + ch * rs->du[1], rs->du[2]};
    const double dv[3] = {ch * rs->dv[0] + sh * rs->dv[1], -sh * rs->dv[0] + ch * rs->dv[1], rs->dv[2]};
    for (int part = 0; part < RENDER_ROBOT_PARTS; part++) {
        const render_box_t *b = &render_robot_parts[part];
        rect_t rc;
        if (!screen_rect(c, rb->x_mm, rb->y_mm, ch, sh, b, &rc)) {
            continue;
        }
        for (int j = rc.j0; j <= rc.j1; j++) {
            double d[3];
            for (int k = 0; k < 3; k++) {
                d[k] = d00[k] + rc.i0 * du[k] + j * dv[k];
            }
            for (int i = rc.i0; i <= rc.i1; i++, d[0] += du[0], d[1] += du[1], d[2] += du[2]) {
                int face;
                const double t = ray_box(o, d, b, &face);
                const int p = j * RENDER_W + i;
                if (t <= 0 || t >= (double)out->depth[p]) {
                    continue;
                }
                uint8_t mat = RMAT_ROBOT_BODY;
                if (part == 0) {
                    /* Uniform: the back (top face) and a patch on each side (ERS-7 stickers). */
                    const double hx = o[0] + t * d[0], hz = o[2] + t * d[2];
                    if (face == 2 || (face == 1 && fabs(hx) < 60 && hz > 150)) {
                        mat = uni;
                    }
                }
                put(r, out, p, t, mat, (uint8_t)(ROBJ_ROBOT0 + idx));
            }
        }
    }
}

__attribute__((noinline)) static void draw_beacon(const render_t *r, const simcam_pose_t *c, const rays_t *rs, const field_beacon_t *b, int idx,
                        render_image_t *out)
{
    const double R = b->radius_mm, top = b->base_mm + 2.0 * b->band_mm;
    const render_box_t bb = {-R, R, -R, R, 0, top};
    rect_t rc;
    if (!screen_rect(c, b->pos.x_mm, b->pos.y_mm, 1, 0, &bb, &rc)) {
        return;
    }
    const double qx = rs->o[0] - b->pos.x_mm, qy = rs->o[1] - b->pos.y_mm;
    const double cq = qx * qx + qy * qy - R * R;
    for (int j = rc.j0; j <= rc.j1; j++) {
        double d[3];
        pixel_ray(rs, rc.i0, j, d);
        for (int i = rc.i0; i <= rc.i1; i++, step_ray(rs, d)) {
            const double a = d[0] * d[0] + d[1] * d[1];
            const double bq = qx * d[0] + qy * d[1];
            const double disc = bq * bq - a * cq;
            if (a <= 0 || disc < 0) {
                continue;
            }
            const double t = (-bq - sqrt(disc)) / a;
            const double z = rs->o[2] + t * d[2];
            const int p = j * RENDER_W + i;
            if (t <= 0 || z < 0 || z > top || t >= (double)out->depth[p]) {
                continue;
            }
            uint8_t cls = z < b->base_mm ? FIELD_CLASS_WHITE : (z < b->base_mm + b->band_mm ? b->lower : b->upper);
            uint8_t mat = cls == FIELD_CLASS_PINK ? RMAT_PINK
                        : cls == FIELD_CLASS_CYAN ? RMAT_BEACON_CYAN
                        : cls == FIELD_CLASS_YELLOW ? RMAT_BEACON_YELLOW : RMAT_BEACON_WHITE;
            put(r, out, p, t, mat, (uint8_t)(ROBJ_BEACON0 + idx));
        }
    }
}

/* A goal's three walls: vertical rectangles seen from both sides. */
__attribute__((noinline)) static void draw_goal(const render_t *r, const simcam_pose_t *c, const rays_t *rs, int gi,
                      render_image_t *out)
{
    const field_goal_t *g = &r->field->goals[gi];
    const double sx = g->end_x_mm > 0 ? 1.0 : -1.0;
    const double x0 = g->end_x_mm, x1 = g->end_x_mm + sx * g->depth_mm, hw = g->width_mm / 2.0;
    const double segs[3][4] = {{x0, hw, x1, hw}, {x1, hw, x1, -hw}, {x1, -hw, x0, -hw}};
    const uint8_t mat = g->color == FIELD_CLASS_CYAN ? RMAT_GOAL_CYAN : RMAT_GOAL_YELLOW;
    for (int k = 0; k < 3; k++) {
        const double ax = segs[k][0], ay = segs[k][1], bx = segs[k][2], by = segs[k][3];
        const render_box_t bb = {fmin(ax, bx), fmax(ax, bx), fmin(ay, by), fmax(ay, by), 0, g->height_mm};
        rect_t rc;
        if (!screen_rect(c, 0, 0, 1, 0, &bb, &rc)) {
            continue;
        }
        const double ex = bx - ax, ey = by - ay;
        const double wx = rs->o[0] - ax, wy = rs->o[1] - ay;
        for (int j = rc.j0; j <= rc.j1; j++) {
            double d[3];
            pixel_ray(rs, rc.i0, j, d);
            for (int i = rc.i0; i <= rc.i1; i++, step_ray(rs, d)) {
                /* o + t d = a + s e (2-D): Cramer's rule. */
                const double den = d[0] * (-ey) - d[1] * (-ex);
                if (fabs(den) < 1e-12) {
                    continue;
                }
                const double t = (-wx * (-ey) + wy * (-ex)) / den;
                const double sp = (d[0] * (-wy) - d[1] * (-wx)) / den;
                const double z = rs->o[2] + t * d[2];
                const int p = j * RENDER_W + i;
                if (t <= 0 || sp < 0 || sp > 1 || z < 0 || z > g->height_mm || t >= (double)out->depth[p]) {
                    continue;
                }
                put(r, out, p, t, mat, (uint8_t)(ROBJ_GOAL0 + gi));
            }
        }
    }
}

/* Box blur of length n along the rows (horizontal) or the columns, in place, with prefix
 * sums: pixel `at` takes the mean of the n pixels ending at at + n/2 (fewer at the start
 * of a line; the last n/2 pixels keep their values). (sum + n/2) / n is a multiply:
 * inv = ceil(2^24 / n) errs by less than num / 2^24 < 1/n for num < 2^14 (n <= 40), so the
 * floor is exact. */
static uint8_t box_mean(uint32_t sum, uint32_t cnt)
{
    return (uint8_t)((sum + cnt / 2) / cnt);
}

__attribute__((noinline)) static void blur_rows(uint8_t *plane, int n)
{
    const uint32_t inv = ((1u << 24) + (uint32_t)n - 1) / (uint32_t)n, half = (uint32_t)n / 2;
    const int h = n / 2;
    for (int l = 0; l < RENDER_H; l++) {
        uint8_t *px = plane + l * RENDER_W;
        uint16_t ps[RENDER_W + 1]; /* ps[k] = px[0] + .. + px[k - 1] <= 208 x 255 */
        ps[0] = 0;
        for (int k = 0; k < RENDER_W; k++) {
            ps[k + 1] = (uint16_t)(ps[k] + px[k]);
        }
        for (int at = 0; at < n - 1 - h && at < RENDER_W - h; at++) {
            px[at] = box_mean(ps[at + h + 1], (uint32_t)(at + h + 1));
        }
        const uint16_t *hi = ps + h + 1, *lo = ps + h + 1 - n;
        for (int at = n - 1 - h; at < RENDER_W - h; at++) {
            px[at] = (uint8_t)((((uint32_t)hi[at] - lo[at] + half) * inv) >> 24);
        }
    }
}

/* The same down the columns, all columns of a row at once (prefix sums per row of columns). */
__attribute__((noinline)) static void blur_cols(uint8_t *plane, int n)
{
    const uint32_t inv = ((1u << 24) + (uint32_t)n - 1) / (uint32_t)n, half = (uint32_t)n / 2;
    const int h = n / 2;
    static_assert(RENDER_H * 255 <= 65535, "column prefix sums fit 16 bits");
    uint16_t ps[RENDER_H + 1][RENDER_W];
    memset(ps[0], 0, sizeof ps[0]);
    for (int k = 0; k < RENDER_H; k++) {
        const uint8_t *px = plane + k * RENDER_W;
        for (int c = 0; c < RENDER_W; c++) {
            ps[k + 1][c] = (uint16_t)(ps[k][c] + px[c]);
        }
    }
    for (int at = 0; at < n - 1 - h && at < RENDER_H - h; at++) {
        uint8_t *px = plane + at * RENDER_W;
        for (int c = 0; c < RENDER_W; c++) {
            px[c] = box_mean(ps[at + h + 1][c], (uint32_t)(at + h + 1));
        }
    }
    for (int at = n - 1 - h; at < RENDER_H - h; at++) {
        uint8_t *px = plane + at * RENDER_W;
        const uint16_t *hi = ps[at + h + 1], *lo = ps[at + h + 1 - n];
        for (int c = 0; c < RENDER_W; c++) {
            px[c] = (uint8_t)((((uint32_t)hi[c] - lo[c] + half) * inv) >> 24);
        }
    }
}

static int32_t clamp_i32(int32_t v, int32_t lo, int32_t hi)
{
    return v < lo ? lo : (v > hi ? hi : v);
}

static uint32_t f2u(float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return u;
}

static float u2f(uint32_t u)
{
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

void render_frame(const render_t *r, const render_scene_t *s, int self, const simcam_pose_t *cam,
                  const double head_rate[2], uint64_t noise_seed, render_image_t *out)
{
    rays_t rs;
    rays_setup(cam, &rs);
    background(r, &rs, out);
    for (int g = 0; g < FIELD_GOAL_COUNT; g++) {
        draw_goal(r, cam, &rs, g, out);
    }
    for (int b = 0; b < r->field->beacon_count; b++) {
        draw_beacon(r, cam, &rs, &r->field->beacons[b], b, out);
    }
    for (int k = 0; k < s->robot_count; k++) {
        if (k != self && s->robots[k].visible) {
            draw_robot(r, cam, &rs, &s->robots[k], k, out);
        }
    }
    draw_ball(r, s, cam, &rs, out);

    /* Shading: the planes hold each pixel's material YUV; it becomes colour x illumination
     * (brighter towards +x, the lamps' side) x vignetting, plus noise: each row reads the Q8
     * noise tables from three offsets drawn from a xorshift stream seeded per frame (so the
     * noise depends on the seed alone). Both loops are branch-free and vectorise. */
    uint64_t x = noise_seed * 0x9e3779b97f4a7c15ull + 0x632be59bd9b4e019ull;
    x = x == 0 ? 1 : x;
    const float L2 = (float)(r->field->length_mm / 2.0);
    const float g = (float)(r->params.illum_gradient / (r->field->length_mm / 2.0));
    const float ox = (float)rs.o[0], dux = (float)rs.du[0];
    /* As signed integers the bit patterns order like the floats: x < FLT_MAX for x negative too. */
    const uint32_t l2_bits = f2u(L2);
    const int32_t fmax_bits = (int32_t)f2u(FLT_MAX);
    float fi[RENDER_W];
    for (int i = 0; i < RENDER_W; i++) {
        fi[i] = (float)i;
    }
    for (int j = 0; j < RENDER_H; j++) {
        const int row = j * RENDER_W;
        const float dx0 = (float)(rs.d00[0] + j * rs.dv[0]);
        x ^= x << 13; x ^= x >> 7; x ^= x << 17;
        const int16_t *restrict ny = r->noise_y + (x & (RENDER_NOISE_N - 1));
        const int16_t *restrict nu = r->noise_c + ((x >> 16) & (RENDER_NOISE_N - 1));
        const int16_t *restrict nv = r->noise_c + ((x >> 32) & (RENDER_NOISE_N - 1));
        const float *restrict vig = r->vignette_gain + row;
        const float *restrict dep = out->depth + row;
        int16_t gq[RENDER_W]; /* 16 bits: the products below are 16 x 16 -> 32 (pmullw / pmulhw) */
        for (int i = 0; i < RENDER_W; i++) {
            /* hx = clamp(hit x, -L2, L2), 0 for the hall (depth FLT_MAX), on the bit patterns
             * (floats here are never NaN; non-negative floats order as their bits): integer
             * selects vectorise where float ones would not (-ftrapping-math). */
            const uint32_t hit = f2u(ox + dep[i] * (dx0 + fi[i] * dux));
            const uint32_t mag = hit & 0x7fffffffu;
            const uint32_t keep = (uint32_t)-(int32_t)((int32_t)f2u(dep[i]) < fmax_bits);
            const uint32_t hx = ((hit & 0x80000000u) | (mag < l2_bits ? mag : l2_bits)) & keep;
            /* Q8 gain (1 + g hx) vig: in [0, 512] as render_init bounds the parameters. */
            gq[i] = (int16_t)clamp_i32((int32_t)((1.0f + g * u2f(hx)) * vig[i] * 256.0f), 0, 512);
        }
        uint8_t *restrict py = out->y + row, *restrict pu = out->u + row, *restrict pv = out->v + row;
        for (int i = 0; i < RENDER_W; i++) {
            const int16_t cq = (int16_t)(128 + (gq[i] >> 1)); /* chroma keeps half (gq >= 0) */
            const int32_t yv = ((int32_t)(int16_t)py[i] * gq[i] + ny[i] + 128) >> 8;
            const int32_t uv = 128 + (((int32_t)(int16_t)(pu[i] - 128) * cq + nu[i] + 128) >> 8);
            const int32_t vv = 128 + (((int32_t)(int16_t)(pv[i] - 128) * cq + nv[i] + 128) >> 8);
            py[i] = (uint8_t)clamp_i32(yv, 0, 255);
            pu[i] = (uint8_t)clamp_i32(uv, 0, 255);
            pv[i] = (uint8_t)clamp_i32(vv, 0, 255);
        }
    }
    /* Motion blur: the image moves f * rate * exposure pixels during one exposure. */
    if (head_rate != NULL) {
        const int nx = (int)(fabs(head_rate[0]) * r->params.exposure_s * cam->f_px);
        const int ny = (int)(fabs(head_rate[1]) * r->params.exposure_s * cam->f_px);
        uint8_t *planes[3] = {out->y, out->u, out->v};
        for (int k = 0; k < 3; k++) {
            if (nx >= 2) {
                blur_rows(planes[k], nx > 40 ? 40 : nx);
            }
            if (ny >= 2) {
                blur_cols(planes[k], ny > 40 ? 40 : ny);
            }
        }
    }
}

static int32_t render_rad_to_bam(double rad)
{
    return (int32_t)lround(rad * (180.0 / 3.14159265358979323846) * 65536.0 / 360.0);
}

void render_hal_frame(const render_image_t *img, const simcam_body_t *b, hal_camera_frame_t *f)
{
    memset(f, 0, sizeof *f);
    f->y = img->y;
    f->u = img->u;
    f->v = img->v;
    f->width = RENDER_W;
    f->height = RENDER_H;
    f->stride = RENDER_W;
    f->head.tilt_bam = render_rad_to_bam(b->tilt_rad);
    f->head.pan_bam = render_rad_to_bam(b->pan_rad);
    f->head.nod_bam = render_rad_to_bam(b->nod_rad);
    f->body_height_mm = (int32_t)lround(b->body_h_mm);
    f->body_pitch_bam = render_rad_to_bam(b->pitch_rad);
}
