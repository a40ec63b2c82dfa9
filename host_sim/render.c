/* render.c - the synthetic camera; see render.h for the structure of a frame. */
#include "render.h"
#include "boxdiv.h"

#include <assert.h>
#include <float.h>
#include <math.h>
#include <string.h>

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#include <immintrin.h> /* the AVX2 passes (box_run_avx2, ball_row_avx2, shade_avx2), each picked at run time */
#endif

/* The per-pixel passes (RENDER_HOT): on x86-64 gcc compiles each twice, for AVX2 and for the
 * baseline (SSE2), and the program takes the one its processor runs when it loads (an ifunc).
 * Both are the same C: integers are exact and the float operations are the same IEEE
 * operations in the same order (the AVX2 clone has no FMA to contract them into), so a
 * picture is the same byte for byte on any x86-64 (tests/sim/test_render_isa.c compares this
 * file built for the baseline alone, RENDER_NO_CLONES and RENDER_NO_SSSE3, with the build the
 * machine runs). */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(RENDER_NO_CLONES)
#define RENDER_HOT __attribute__((noinline, target_clones("avx2", "default")))
#else
#define RENDER_HOT __attribute__((noinline))
#endif

const render_box_t render_robot_parts[RENDER_ROBOT_PARTS] = {
    {-100, 100, -60, 60, 110, 220}, /* body */
    {50, 80, 47.5, 77.5, 0, 120},   /* legs */
    {50, 80, -77.5, -47.5, 0, 120},   {-80, -50, 47.5, 77.5, 0, 120},
    {-80, -50, -77.5, -47.5, 0, 120}, {95, 165, -35, 35, 220, 300}, /* head */
};

/* Material colours in sRGB, converted once to YUV (BT.601, full range, U = Cb, V = Cr). */
static const uint8_t mat_rgb[RMAT_COUNT][3] = {
    [RMAT_NONE] = {110, 105, 100},       [RMAT_OUTSIDE] = {90, 90, 95},       [RMAT_FLOOR] = {40, 125, 60},
    [RMAT_LINE] = {235, 235, 235},       [RMAT_WALL] = {225, 225, 225},       [RMAT_GOAL_CYAN] = {40, 170, 220},
    [RMAT_GOAL_YELLOW] = {235, 210, 40}, [RMAT_BALL] = {250, 120, 30},        [RMAT_BEACON_WHITE] = {230, 230, 230},
    [RMAT_PINK] = {240, 90, 170},        [RMAT_BEACON_CYAN] = {40, 170, 220}, [RMAT_BEACON_YELLOW] = {235, 210, 40},
    [RMAT_ROBOT_BODY] = {55, 55, 60},    [RMAT_RED] = {200, 30, 40},          [RMAT_BLUE] = {30, 50, 190},
};

static const uint8_t mat_cls[RMAT_COUNT] = {
    [RMAT_NONE] = FIELD_CLASS_UNKNOWN,       [RMAT_OUTSIDE] = FIELD_CLASS_UNKNOWN,
    [RMAT_FLOOR] = FIELD_CLASS_FLOOR,        [RMAT_LINE] = FIELD_CLASS_WHITE,
    [RMAT_WALL] = FIELD_CLASS_WHITE,         [RMAT_GOAL_CYAN] = FIELD_CLASS_CYAN,
    [RMAT_GOAL_YELLOW] = FIELD_CLASS_YELLOW, [RMAT_BALL] = FIELD_CLASS_ORANGE,
    [RMAT_BEACON_WHITE] = FIELD_CLASS_WHITE, [RMAT_PINK] = FIELD_CLASS_PINK,
    [RMAT_BEACON_CYAN] = FIELD_CLASS_CYAN,   [RMAT_BEACON_YELLOW] = FIELD_CLASS_YELLOW,
    [RMAT_ROBOT_BODY] = FIELD_CLASS_UNKNOWN, [RMAT_RED] = FIELD_CLASS_RED,
    [RMAT_BLUE] = FIELD_CLASS_BLUE,
};

uint8_t render_mat_class(render_mat_t m) { return m < RMAT_COUNT ? mat_cls[m] : FIELD_CLASS_UNKNOWN; }

void render_mat_rgb(render_mat_t m, uint8_t rgb[3]) { memcpy(rgb, mat_rgb[m < RMAT_COUNT ? m : RMAT_NONE], 3); }

/* Bound of the Q8 noise tables: 125 code values. The tables reach 127 / 16 sigma (the gauss
 * table's bound), so this bites only for sigma > 15.7; the shading's 16-bit sums need the
 * headroom below 2^15. */
#define RENDER_NOISE_MAX 32000

static uint8_t clamp_u8(double v) { return v <= 0.0 ? 0 : (v >= 255.0 ? 255 : (uint8_t)(v + 0.5)); }

/* floor and ceil for |x| < 2^31. */
static int ifloor(double x) { return (int)floor(x); }

static int iceil(double x) { return (int)ceil(x); }

int render_init(render_t *r, const field_t *f, const render_params_t *p)
{
    memset(r, 0, sizeof *r);
    r->field = f;
    r->params = *p;
    /* The shading's Q8 gain (1 + g x) vig stays in [0, 512] only for these (render.h). */
    if (!(p->illum_gradient >= -1.0 && p->illum_gradient <= 1.0 && p->vignette >= 0.0 && p->vignette <= 1.0)) {
        return -1;
    }
    for (int m = 0; m < RMAT_COUNT; m++) {
        const double R = mat_rgb[m][0], G = mat_rgb[m][1], B = mat_rgb[m][2];
        r->mat_yuv[m][0] = clamp_u8(0.299 * R + 0.587 * G + 0.114 * B);
        r->mat_yuv[m][1] = clamp_u8(128.0 - 0.168736 * R - 0.331264 * G + 0.5 * B);
        r->mat_yuv[m][2] = clamp_u8(128.0 + 0.5 * R - 0.418688 * G - 0.081312 * B);
        r->mat_class[m] = mat_cls[m];
        for (int k = 0; k < 3; k++) {
            r->mat_lut[k][m] = r->mat_yuv[m][k];
        }
        r->mat_lut[3][m] = r->mat_class[m];
    }
    /* Vignetting: cos^4-like fall-off approximated by 1 - k r^2 (r = 1 in the corners). */
    const double rmax2 = (RENDER_W / 2.0) * (RENDER_W / 2.0) + (RENDER_H / 2.0) * (RENDER_H / 2.0);
    for (int j = 0; j < RENDER_H; j++) {
        for (int i = 0; i < RENDER_W; i++) {
            const double du = i + 0.5 - RENDER_W / 2.0, dv = j + 0.5 - RENDER_H / 2.0;
            /* x 256 (exact in float): the shading's Q8 gain then needs no extra multiply. */
            r->vignette_gain[j * RENDER_W + i] = (float)(1.0 - p->vignette * (du * du + dv * dv) / rmax2) * 256.0f;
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
     * drawn from the gauss table by a second fixed stream; bounded by RENDER_NOISE_MAX, plus
     * the shading's rounding term 128 (added once here instead of per pixel); the chroma's
     * also plus 32768, which is the 128 added to U and V after the shift (see shade_row). */
    const int yn = (int)lround(p->y_noise * 16.0), cn = (int)lround(p->uv_noise * 16.0);
    for (int i = 0; i < RENDER_NOISE_N + RENDER_W; i++) {
        if (i < RENDER_NOISE_N) {
            s = s * 6364136223846793005ull + 1442695040888963407ull;
            const int ny = yn * r->gauss[(s >> 20) & 4095], nc = cn * r->gauss[(s >> 40) & 4095];
            r->noise_y[i] = (int16_t)(128 + (ny > RENDER_NOISE_MAX
                                                 ? RENDER_NOISE_MAX
                                                 : (ny < -RENDER_NOISE_MAX ? -RENDER_NOISE_MAX : ny)));
            r->noise_c[i] = (uint16_t)(32768 + 128 +
                                       (nc > RENDER_NOISE_MAX ? RENDER_NOISE_MAX
                                                              : (nc < -RENDER_NOISE_MAX ? -RENDER_NOISE_MAX : nc)));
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

#define BOX_MAX_PTS 20 /* 8 corners + at most 12 edge crossings */

/* The points whose hull is the box's outline on screen, in continuous pixel coordinates
 * (u, v) (pixel centres at i + 0.5): the corners in front of the near plane and the points
 * where edges cross it. Returns how many (0: all of the box behind the near plane). */
static inline __attribute__((always_inline)) int box_outline(const simcam_pose_t *c, double px, double py, double ch,
                                                             double sh, const render_box_t *b,
                                                             double uv[BOX_MAX_PTS][2])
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
    int n = 0;
    for (int k = 0; k < 8; k++) {
        if (q[k][0] > RENDER_NEAR_MM) {
            uv[n][0] = c->cx - c->f_px * q[k][1] / q[k][0];
            uv[n][1] = c->cy - c->fy_px * q[k][2] / q[k][0];
            n++;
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
            uv[n][0] = c->cx - c->f_px * y / RENDER_NEAR_MM;
            uv[n][1] = c->cy - c->fy_px * z / RENDER_NEAR_MM;
            n++;
        }
    }
    return n;
}

static int screen_rect(const simcam_pose_t *c, double px, double py, double ch, double sh, const render_box_t *b,
                       rect_t *out)
{
    double uv[BOX_MAX_PTS][2];
    const int n = box_outline(c, px, py, ch, sh, b, uv);
    if (n == 0) {
        return 0;
    }
    double u0 = DBL_MAX, u1 = -DBL_MAX, v0 = DBL_MAX, v1 = -DBL_MAX;
    for (int k = 0; k < n; k++) {
        u0 = uv[k][0] < u0 ? uv[k][0] : u0;
        u1 = uv[k][0] > u1 ? uv[k][0] : u1;
        v0 = uv[k][1] < v0 ? uv[k][1] : v0;
        v1 = uv[k][1] > v1 ? uv[k][1] : v1;
    }
    /* Pixel centres at i + 0.5: the rectangle covers pixels whose centre lies inside it, plus
     * one pixel of margin against rounding. */
    if (u1 < -1.0 || u0 > RENDER_W + 1.0 || v1 < -1.0 || v0 > RENDER_H + 1.0) {
        return 0;
    }
    /* (u0, v0 > -1 and u1, v1 < W + 1, H + 1 here: the conversions are in range.) */
    out->i0 = u0 - 1.0 > 0 ? ifloor(u0 - 1.0) : 0;
    out->i1 = u1 < RENDER_W - 1 ? iceil(u1) : RENDER_W - 1;
    out->j0 = v0 - 1.0 > 0 ? ifloor(v0 - 1.0) : 0;
    out->j1 = v1 < RENDER_H - 1 ? iceil(v1) : RENDER_H - 1;
    return out->i0 <= out->i1 && out->j0 <= out->j1;
}

/* Cross product of (b - a) and (c - a): > 0 when a, b, c turn counter-clockwise. */
static double turn(const double a[2], const double b[2], const double c[2])
{
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

/* Convex hull of n points (Andrew's monotone chain: sort by u then v, lower and upper chains);
 * writes the hull's vertices in order to h, returns how many. pts is reordered. */
static inline __attribute__((always_inline)) int hull(double pts[][2], int n, double h[][2])
{
    for (int i = 1; i < n; i++) { /* insertion sort: at most 20 points */
        const double u = pts[i][0], v = pts[i][1];
        int k = i;
        for (; k > 0 && (pts[k - 1][0] > u || (pts[k - 1][0] == u && pts[k - 1][1] > v)); k--) {
            pts[k][0] = pts[k - 1][0];
            pts[k][1] = pts[k - 1][1];
        }
        pts[k][0] = u;
        pts[k][1] = v;
    }
    int m = 0;
    for (int i = 0; i < n; i++) {
        while (m >= 2 && turn(h[m - 2], h[m - 1], pts[i]) <= 0) {
            m--;
        }
        h[m][0] = pts[i][0];
        h[m][1] = pts[i][1];
        m++;
    }
    for (int i = n - 2, lower = m + 1; i >= 0; i--) {
        while (m >= lower && turn(h[m - 2], h[m - 1], pts[i]) <= 0) {
            m--;
        }
        h[m][0] = pts[i][0];
        h[m][1] = pts[i][1];
        m++;
    }
    return m > 1 ? m - 1 : m; /* the last point repeats the first */
}

/* Writes one pixel's surface: depth, material and object (mat_planes gives it the material's
 * YUV and class afterwards). */
static void put(render_image_t *out, int p, double t, uint8_t mat, uint8_t obj)
{
    out->depth[p] = (float)t;
    out->mat[p] = mat;
    out->obj[p] = obj;
}

/* A run of n pixels of one material and object (depth written by the caller): the two byte
 * planes in overlapping stores, 32-byte vectors (two 16-byte stores where there is no AVX2),
 * the last one ending at the run's end, then 16, 8, 4 bytes or single bytes for short runs.
 * (memset, which gcc expands in line as `rep stos` for runs as short as these, costs more than
 * the whole run.) */
typedef uint8_t fill_v32_t __attribute__((vector_size(32)));

static inline void fill(render_image_t *out, int p, int n, uint8_t mat, uint8_t obj)
{
    if (n <= 0) {
        return;
    }
    uint8_t *const pm = out->mat + p, *const po = out->obj + p;
    if (n >= 32) {
        fill_v32_t bm, bo;
        memset(&bm, mat, sizeof bm);
        memset(&bo, obj, sizeof bo);
        for (int i = 0; i < n - 32; i += 32) {
            memcpy(pm + i, &bm, 32);
            memcpy(po + i, &bo, 32);
        }
        memcpy(pm + n - 32, &bm, 32);
        memcpy(po + n - 32, &bo, 32);
    } else if (n >= 16) {
        uint8_t bm[16], bo[16];
        memset(bm, mat, sizeof bm);
        memset(bo, obj, sizeof bo);
        memcpy(pm, bm, 16);
        memcpy(pm + n - 16, bm, 16);
        memcpy(po, bo, 16);
        memcpy(po + n - 16, bo, 16);
    } else if (n >= 4) {
        const uint64_t bm = 0x0101010101010101ull * mat, bo = 0x0101010101010101ull * obj;
        const int w = n >= 8 ? 8 : 4;
        memcpy(pm, &bm, (size_t)w);
        memcpy(pm + n - w, &bm, (size_t)w);
        memcpy(po, &bo, (size_t)w);
        memcpy(po + n - w, &bo, (size_t)w);
    } else {
        pm[0] = pm[n / 2] = pm[n - 1] = mat;
        po[0] = po[n / 2] = po[n - 1] = obj;
    }
}

/* How a background segment's depth is computed (see bg_class). */
enum { BG_CARPET, BG_GROUND, BG_XEXIT, BG_YEXIT, BG_HALL };

/* The frame's constants of bg_class (the same values it would compute per ray). */
typedef struct {
    double L2, W2, wh, ox, oy, oz, noz;
    double xw[2], yw[2];  /* -L2 - ox, L2 - ox; -W2 - oy, W2 - oy */
    double gw2[2], gd[2]; /* goal half widths and depths */
} bg_k_t;

static void bg_k_init(const render_t *r, const rays_t *rs, bg_k_t *k)
{
    const field_t *f = r->field;
    k->L2 = f->length_mm / 2.0;
    k->W2 = f->width_mm / 2.0;
    k->wh = f->wall_height_mm;
    k->ox = rs->o[0];
    k->oy = rs->o[1];
    k->oz = rs->o[2];
    k->noz = -rs->o[2];
    k->xw[0] = -k->L2 - k->ox;
    k->xw[1] = k->L2 - k->ox;
    k->yw[0] = -k->W2 - k->oy;
    k->yw[1] = k->W2 - k->oy;
    for (int g = 0; g < 2; g++) {
        k->gw2[g] = f->goals[g].width_mm / 2.0;
        k->gd[g] = f->goals[g].depth_mm;
    }
}

/* The background class of one ray: carpet (lines come later), goal floor through a goal mouth,
 * the wall rectangle (exit test, camera inside), the floor outside, the hall. */
static inline __attribute__((always_inline)) int bg_class(const bg_k_t *k, const double d[3], uint8_t *mat,
                                                          uint8_t *obj)
{
    const double L2 = k->L2, W2 = k->W2;
    const double ox = k->ox, oy = k->oy, oz = k->oz;
    double tg = -1, gx = 0, gy = 0;
    if (d[2] < 0) {
        tg = k->noz / d[2];
        gx = ox + tg * d[0];
        gy = oy + tg * d[1];
        if (fabs(gx) <= L2 && fabs(gy) <= W2) {
            *mat = RMAT_FLOOR;
            *obj = ROBJ_FIELD;
            return BG_CARPET;
        }
    }
    const double tx = d[0] > 0 ? k->xw[1] / d[0] : (d[0] < 0 ? k->xw[0] / d[0] : DBL_MAX);
    const double ty = d[1] > 0 ? k->yw[1] / d[1] : (d[1] < 0 ? k->yw[0] / d[1] : DBL_MAX);
    const double te = tx < ty ? tx : ty;
    const double ze = oz + te * d[2];
    const int gi = d[0] > 0 ? 1 : 0;
    const double ye = oy + te * d[1];
    if (ze >= 0 && tx < ty && fabs(ye) < k->gw2[gi]) {
        /* Through a goal mouth: the goal's floor; its walls come in the object pass. */
        if (tg > 0) {
            const double xin = fabs(gx) - L2;
            if (xin >= 0 && xin <= k->gd[gi] && fabs(gy) <= k->gw2[gi]) {
                *mat = RMAT_FLOOR;
                *obj = (uint8_t)(ROBJ_GOAL0 + gi);
                return BG_GROUND;
            }
        }
    } else if (ze >= 0 && ze < k->wh) {
        *mat = RMAT_WALL;
        *obj = ROBJ_WALL;
        return tx < ty ? BG_XEXIT : BG_YEXIT;
    }
    *mat = tg > 0 ? RMAT_OUTSIDE : RMAT_NONE;
    *obj = ROBJ_NONE;
    return tg > 0 ? BG_GROUND : BG_HALL;
}

#define BG_CANDS 29 /* 3 + 2 (2 x 3 + 2 x 2 + 3): every test's root, see bg_cands */

/* One background test along a row: the sign of a(i) = a0 + b i, a0 = p d0[m1] + q d0[m2] for
 * the row's first ray d0, b = p du[m1] + q du[m2] (the same for every row); its root -a0 / b. */
typedef struct {
    double p, q, b;
    int m1, m2;
    int j0, j1; /* the rows where the root can fall inside (0, W) */
} bg_cand_t;

static bg_cand_t bg_cand(double p, int m1, double q, int m2, const double du[3])
{
    return (bg_cand_t){p, q, p * du[m1] + q * du[m2], m1, m2, 0, RENDER_H - 1};
}

/* The columns where some background test can change its outcome along a row. The ray is
 * d(i) = d0 + i du, so each test of bg_class is the sign of a linear function of i once
 * multiplied by a quantity of constant sign between the roots of dx, dy, dz:
 * tx < ty: (X - ox) dy - (Y - oy) dx; exit height ze = z: (oz - z) dx + (X - ox) dz (and with
 * y); goal mouth ye = yb: (oy - yb) dx + (X - ox) dy; ground point gx = Xg: oz dx - (ox - Xg) dz
 * (and gy), for every wall X = +-L2, Y = +-W2, height 0 and wall_h, goal width and depth. Between
 * two roots the class is constant, so it is decided once per segment.
 *
 * Per frame, bg_cands lists these tests with their coefficients (a difference u - v written as
 * u + (-v), which IEEE arithmetic computes exactly alike) and drops those whose root lies
 * outside the row (0, W) in every row of the frame: a0 is affine in the row j (d0 = d00 + j dv),
 * so its root is affine in j up to rounding, and a test whose roots at the first and the last
 * row lie on the same side, beyond a bound of the rounding, never counts in any row; of the
 * others it keeps the rows where the root can fall inside (the line through the two ends'
 * roots, widened by the bound and a row). */
static int bg_cands(const render_t *r, const rays_t *rs, bg_cand_t *c)
{
    const field_t *f = r->field;
    const double L2 = f->length_mm / 2.0, W2 = f->width_mm / 2.0, wh = f->wall_height_mm;
    const double ox = rs->o[0], oy = rs->o[1], oz = rs->o[2];
    const double *du = rs->du;
    bg_cand_t all[BG_CANDS];
    int n = 0;
    for (int k = 0; k < 3; k++) {
        all[n++] = bg_cand(1.0, k, 0.0, k, du); /* 1 d + 0 d = d exactly, signed zeros too */
    }
    for (int sx = -1; sx <= 1; sx += 2) {
        const double X = sx * L2, Y = sx * W2;
        const field_goal_t *g = &f->goals[sx > 0 ? 1 : 0];
        for (int sy = -1; sy <= 1; sy += 2) {
            const double Yw = sy * W2, yb = sy * g->width_mm / 2.0;
            all[n++] = bg_cand(X - ox, 1, -(Yw - oy), 0, du);
            all[n++] = bg_cand(oy - yb, 0, X - ox, 1, du);
            const double Yg = sy * g->width_mm / 2.0;
            all[n++] = bg_cand(oz, 1, -(oy - Yg), 2, du);
        }
        for (int h = 0; h < 2; h++) {
            const double z = h ? wh : 0.0;
            all[n++] = bg_cand(oz - z, 0, X - ox, 2, du);
            all[n++] = bg_cand(oz - z, 1, Y - oy, 2, du);
        }
        const double Xg = sx * (L2 + g->depth_mm);
        all[n++] = bg_cand(oz, 0, -(ox - X), 2, du);
        all[n++] = bg_cand(oz, 0, -(ox - Xg), 2, du);
        all[n++] = bg_cand(oz, 1, -(oy - Y), 2, du);
    }
    static_assert(BG_CANDS == 3 + 2 * (2 * 3 + 2 * 2 + 3), "bg_cands lists every test");
    int kept = 0;
    for (int k = 0; k < n; k++) {
        const bg_cand_t *a = &all[k];
        if (!(a->b != 0.0)) {
            continue; /* root +-inf or NaN in every row: never inside */
        }
        /* The same test twice (the exit through a wall at height 0 is the ground point on its
         * line: oz d + (X - ox) dz either way, and Y - oy is -(oy - Y) exactly) has the same
         * roots: the second would only split nothing (an empty segment). */
        int twice = 0;
        for (int e = 0; e < kept; e++) {
            twice |= c[e].m1 == a->m1 && c[e].m2 == a->m2 && c[e].p == a->p && c[e].q == a->q;
        }
        if (twice) {
            continue;
        }
        double x[2], size = 0.0;
        for (int e = 0; e < 2; e++) {
            const int j = e ? RENDER_H - 1 : 0;
            const double d1 = rs->d00[a->m1] + j * rs->dv[a->m1], d2 = rs->d00[a->m2] + j * rs->dv[a->m2];
            x[e] = -(a->p * d1 + a->q * d2) / a->b;
            const double m = fabs(a->p * d1) + fabs(a->q * d2);
            size = m > size ? m : size;
        }
        /* The rounding of a0 in any row is within a few ulp of size (the terms' magnitudes),
         * that of the roots at the ends within a few ulp of them; 1e-9 is far beyond both. */
        const double slack = 1e-9 * (size / fabs(a->b) + fabs(x[0]) + fabs(x[1]) + 1.0);
        if ((x[0] < -slack && x[1] < -slack) || (x[0] > RENDER_W + slack && x[1] > RENDER_W + slack)) {
            continue;
        }
        bg_cand_t k2 = *a;
        if (x[1] != x[0]) {
            /* The rows j where x0 + (x1 - x0) j / (H - 1) lies within (-2 slack, W + 2 slack). */
            const double s0 = (-2.0 * slack - x[0]) / (x[1] - x[0]) * (RENDER_H - 1);
            const double s1 = (RENDER_W + 2.0 * slack - x[0]) / (x[1] - x[0]) * (RENDER_H - 1);
            const double jl = (s0 < s1 ? s0 : s1) - 1.0, jh = (s0 < s1 ? s1 : s0) + 1.0;
            k2.j0 = jl > 0 ? (jl < RENDER_H ? ifloor(jl) : RENDER_H) : 0;
            k2.j1 = jh < RENDER_H - 1 ? (jh > -1 ? iceil(jh) : -1) : RENDER_H - 1;
        }
        c[kept++] = k2;
    }
    return kept;
}

/* The frame's tests by columns (padded to a whole number of vectors with tests that never
 * count): per row the roots of several at once, the same operations on the same values as one
 * at a time (d0[m] = d00[m] + j dv[m], then -(p d0[m1] + q d0[m2]) / b), so the same roots. Four
 * lanes where there is AVX2, two elsewhere (gcc lowers the four-lane comparisons to scalar code
 * without AVX); test_render_isa compares the two. */
#define BG_PAD 32 /* >= BG_CANDS, a multiple of 4 */
static_assert(BG_PAD >= BG_CANDS && BG_PAD % 4 == 0, "whole vectors");
typedef struct {
    double p[BG_PAD], q[BG_PAD], b[BG_PAD], a1[BG_PAD], v1[BG_PAD], a2[BG_PAD], v2[BG_PAD], j0[BG_PAD], j1[BG_PAD];
} bg_lanes_t;

/* Returns the number of columns used (a multiple of 4). */
static int bg_lanes(const bg_cand_t *c, int nc, const rays_t *rs, bg_lanes_t *l)
{
    const int n = (nc + 3) / 4 * 4;
    for (int k = 0; k < n; k++) {
        if (k < nc) {
            l->p[k] = c[k].p;
            l->q[k] = c[k].q;
            l->b[k] = c[k].b;
            l->a1[k] = rs->d00[c[k].m1];
            l->v1[k] = rs->dv[c[k].m1];
            l->a2[k] = rs->d00[c[k].m2];
            l->v2[k] = rs->dv[c[k].m2];
            l->j0[k] = c[k].j0;
            l->j1[k] = c[k].j1;
        } else {
            l->p[k] = l->q[k] = l->a1[k] = l->v1[k] = l->a2[k] = l->v2[k] = 0.0;
            l->b[k] = 1.0;
            l->j0[k] = RENDER_H; /* no row */
            l->j1[k] = -1;
        }
    }
    return n;
}

/* The roots in (0, W) of row j's tests, in the tests' order (W lanes at a time); returns how many. */
#define BG_ROOTS_BODY(W)                                                                  \
    typedef double v_t __attribute__((vector_size(8 * (W))));                             \
    typedef long long m_t __attribute__((vector_size(8 * (W))));                          \
    const double jd = j;                                                                  \
    int n = 0;                                                                            \
    for (int k = 0; k < nc; k += (W)) {                                                   \
        v_t p, q, b, a1, v1, a2, v2, j0, j1;                                              \
        memcpy(&p, l->p + k, sizeof p);                                                   \
        memcpy(&q, l->q + k, sizeof q);                                                   \
        memcpy(&b, l->b + k, sizeof b);                                                   \
        memcpy(&a1, l->a1 + k, sizeof a1);                                                \
        memcpy(&v1, l->v1 + k, sizeof v1);                                                \
        memcpy(&a2, l->a2 + k, sizeof a2);                                                \
        memcpy(&v2, l->v2 + k, sizeof v2);                                                \
        memcpy(&j0, l->j0 + k, sizeof j0);                                                \
        memcpy(&j1, l->j1 + k, sizeof j1);                                                \
        const v_t d1 = a1 + jd * v1, d2 = a2 + jd * v2;                                   \
        const v_t x = -(p * d1 + q * d2) / b;                                             \
        const m_t in = (jd >= j0) & (jd <= j1) & (x > 0.0) & (x < (double)RENDER_W);      \
        for (int e = 0; e < (W); e++) { /* branch-free: the lanes that count, in order */ \
            roots[n] = x[e];                                                              \
            n -= (int)in[e];                                                              \
        }                                                                                 \
    }                                                                                     \
    return n;

static inline __attribute__((always_inline)) int bg_roots2(const bg_lanes_t *l, int nc, int j, double *roots)
{
    BG_ROOTS_BODY(2)
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(RENDER_NO_CLONES)
#define BG_ROOTS_AVX2 1
/* bg_sort's network of eight in two vectors, a layer of compare-exchanges at a time (minimum and
 * maximum per lane, the lanes moved between layers by permutations): a, b hold elements 0-3 and
 * 4-7, sorted on return. */
__attribute__((target("avx2"))) static inline void bg_sort8v(__m256d *a, __m256d *b)
{
    /* (0, 2) (1, 3) (4, 6) (5, 7): l, h hold positions 0 1 4 5 and 2 3 6 7. */
    __m256d x = _mm256_permute2f128_pd(*a, *b, 0x20), y = _mm256_permute2f128_pd(*a, *b, 0x31);
    const __m256d l = _mm256_min_pd(x, y), h = _mm256_max_pd(x, y);
    /* (0, 4) (1, 5) (2, 6) (3, 7): back to 0 1 2 3 and 4 5 6 7. */
    x = _mm256_permute2f128_pd(l, h, 0x20);
    y = _mm256_permute2f128_pd(l, h, 0x31);
    const __m256d a1 = _mm256_min_pd(x, y), b1 = _mm256_max_pd(x, y);
    /* (0, 1) (2, 3) (4, 5) (6, 7): p, q hold 0 4 2 6 and 1 5 3 7 from here on. */
    x = _mm256_unpacklo_pd(a1, b1);
    y = _mm256_unpackhi_pd(a1, b1);
    __m256d p = _mm256_min_pd(x, y), q = _mm256_max_pd(x, y);
    /* (2, 4) in p's lanes 2, 1 and (3, 5) in q's. */
    __m256d s = _mm256_permute4x64_pd(p, _MM_SHUFFLE(3, 1, 2, 0));
    p = _mm256_blend_pd(_mm256_min_pd(p, s), _mm256_max_pd(p, s), 0x2);
    s = _mm256_permute4x64_pd(q, _MM_SHUFFLE(3, 1, 2, 0));
    q = _mm256_blend_pd(_mm256_min_pd(q, s), _mm256_max_pd(q, s), 0x2);
    /* (1, 4) (3, 6): q's lanes 0, 2 against p's 1, 3. */
    s = _mm256_permute4x64_pd(p, _MM_SHUFFLE(2, 3, 0, 1));
    __m256d mn = _mm256_min_pd(q, s), mx = _mm256_max_pd(q, s);
    q = _mm256_blend_pd(q, mn, 0x5);
    p = _mm256_blend_pd(p, _mm256_permute4x64_pd(mx, _MM_SHUFFLE(2, 3, 0, 1)), 0xa);
    /* (1, 2) (3, 4) (5, 6): q's lanes 0, 2, 1 against p's 2, 1, 3. */
    s = _mm256_permute4x64_pd(p, _MM_SHUFFLE(0, 1, 3, 2));
    mn = _mm256_min_pd(q, s);
    mx = _mm256_max_pd(q, s);
    q = _mm256_blend_pd(q, mn, 0x7);
    p = _mm256_blend_pd(p, _mm256_permute4x64_pd(mx, _MM_SHUFFLE(1, 0, 2, 3)), 0xe);
    *a = _mm256_unpacklo_pd(p, q);
    *b = _mm256_unpackhi_pd(p, q);
}

/* Sorts a bitonic sequence of eight (lo: 0-3, hi: 4-7) by half-cleaners at distances 4, 2, 1. */
__attribute__((target("avx2"))) static inline void bg_bitonic8v(__m256d *lo, __m256d *hi)
{
    const __m256d l = _mm256_min_pd(*lo, *hi), h = _mm256_max_pd(*lo, *hi);
    __m256d x = _mm256_permute2f128_pd(l, h, 0x20), y = _mm256_permute2f128_pd(l, h, 0x31);
    const __m256d p = _mm256_min_pd(x, y), q = _mm256_max_pd(x, y); /* 0 1 4 5, 2 3 6 7 */
    x = _mm256_unpacklo_pd(p, q);                                   /* 0 2 4 6 */
    y = _mm256_unpackhi_pd(p, q);                                   /* 1 3 5 7 */
    const __m256d m = _mm256_min_pd(x, y), n = _mm256_max_pd(x, y);
    x = _mm256_unpacklo_pd(m, n); /* 0 1 4 5 */
    y = _mm256_unpackhi_pd(m, n); /* 2 3 6 7 */
    *lo = _mm256_permute2f128_pd(x, y, 0x20);
    *hi = _mm256_permute2f128_pd(x, y, 0x31);
}

/* The same array as bg_sort for n <= 16, as the roots are in (0, W), so neither zeros nor NaNs,
 * and equal roots are equal values: roots padded with DBL_MAX to 8 or 16, eight sorted by the
 * network, or two eights sorted and merged (the second reversed, so the sixteen are bitonic: a
 * half-cleaner, then each half sorted as bitonic). roots has room for sixteen. */
static_assert(BG_PAD >= 16, "bg_sort16_avx2 reads and writes sixteen roots");
__attribute__((target("avx2"))) static inline void bg_sort16_avx2(double *roots, int n)
{
    const __m256d big = _mm256_set1_pd(DBL_MAX);
    const __m256i nv = _mm256_set1_epi64x(n);
#define BG_LOAD4(K)                                     \
    _mm256_blendv_pd(big, _mm256_loadu_pd(roots + (K)), \
                     _mm256_castsi256_pd(_mm256_cmpgt_epi64(nv, _mm256_set_epi64x((K) + 3, (K) + 2, (K) + 1, (K)))))
    __m256d a = BG_LOAD4(0), b = BG_LOAD4(4);
    bg_sort8v(&a, &b);
    if (n > 8) {
        __m256d c = BG_LOAD4(8), d = BG_LOAD4(12);
        bg_sort8v(&c, &d);
        const __m256d rc = _mm256_permute4x64_pd(d, _MM_SHUFFLE(0, 1, 2, 3)); /* 15 14 13 12 */
        const __m256d rd = _mm256_permute4x64_pd(c, _MM_SHUFFLE(0, 1, 2, 3)); /* 11 10 9 8 */
        __m256d l0 = _mm256_min_pd(a, rc), l1 = _mm256_min_pd(b, rd);
        __m256d h0 = _mm256_max_pd(a, rc), h1 = _mm256_max_pd(b, rd);
        bg_bitonic8v(&l0, &l1);
        bg_bitonic8v(&h0, &h1);
        _mm256_storeu_pd(roots + 8, h0);
        _mm256_storeu_pd(roots + 12, h1);
        a = l0;
        b = l1;
    }
#undef BG_LOAD4
    _mm256_storeu_pd(roots, a);
    _mm256_storeu_pd(roots + 4, b);
}

/* The same, the lanes that count moved to the front of each vector by one permutation (from the
 * comparisons' four bits) and stored whole; roots[] has room for a vector past the last. */
__attribute__((noinline, target("avx2"))) static int bg_roots4(const bg_lanes_t *l, int nc, int j, double *roots)
{
    typedef double v_t __attribute__((vector_size(32)));
    typedef long long m_t __attribute__((vector_size(32)));
    static const int32_t pack[16][8] __attribute__((aligned(32))) = {
        {0, 1, 2, 3, 4, 5, 6, 7}, {0, 1, 2, 3, 4, 5, 6, 7}, {2, 3, 0, 1, 4, 5, 6, 7}, {0, 1, 2, 3, 4, 5, 6, 7},
        {4, 5, 0, 1, 2, 3, 6, 7}, {0, 1, 4, 5, 2, 3, 6, 7}, {2, 3, 4, 5, 0, 1, 6, 7}, {0, 1, 2, 3, 4, 5, 6, 7},
        {6, 7, 0, 1, 2, 3, 4, 5}, {0, 1, 6, 7, 2, 3, 4, 5}, {2, 3, 6, 7, 0, 1, 4, 5}, {0, 1, 2, 3, 6, 7, 4, 5},
        {4, 5, 6, 7, 0, 1, 2, 3}, {0, 1, 4, 5, 6, 7, 2, 3}, {2, 3, 4, 5, 6, 7, 0, 1}, {0, 1, 2, 3, 4, 5, 6, 7}};
    const double jd = j;
    int n = 0;
    for (int k = 0; k < nc; k += 4) {
        v_t p, q, b, a1, v1, a2, v2, j0, j1;
        memcpy(&p, l->p + k, sizeof p);
        memcpy(&q, l->q + k, sizeof q);
        memcpy(&b, l->b + k, sizeof b);
        memcpy(&a1, l->a1 + k, sizeof a1);
        memcpy(&v1, l->v1 + k, sizeof v1);
        memcpy(&a2, l->a2 + k, sizeof a2);
        memcpy(&v2, l->v2 + k, sizeof v2);
        memcpy(&j0, l->j0 + k, sizeof j0);
        memcpy(&j1, l->j1 + k, sizeof j1);
        const v_t d1 = a1 + jd * v1, d2 = a2 + jd * v2;
        const v_t x = -(p * d1 + q * d2) / b;
        const m_t in = (jd >= j0) & (jd <= j1) & (x > 0.0) & (x < (double)RENDER_W);
        const int bits = _mm256_movemask_pd((__m256d)in);
        const __m256i perm = _mm256_load_si256((const __m256i *)(const void *)pack[bits]);
        _mm256_storeu_ps((float *)(void *)(roots + n), _mm256_permutevar8x32_ps((__m256)x, perm));
        n += __builtin_popcount((unsigned)bits);
    }
    if (n <= 16) {
        bg_sort16_avx2(roots, n); /* nearly all rows; background sorts the others */
    }
    return n;
}
#endif
#undef BG_ROOTS_BODY

/* Sorts roots[0 .. n - 1] (insertion sort: a handful of roots per row). */
static inline __attribute__((always_inline)) void bg_sort(double *roots, int n)
{
    if (n <= 8) {
        /* Most rows: a sorting network of eight (19 compare-exchanges as minimum and maximum,
         * no branches), the rest padded with DBL_MAX, which stays behind the roots (all < W).
         * Equal roots are equal values, so any sort gives the same array. */
        double v0 = n > 0 ? roots[0] : DBL_MAX, v1 = n > 1 ? roots[1] : DBL_MAX, v2 = n > 2 ? roots[2] : DBL_MAX,
               v3 = n > 3 ? roots[3] : DBL_MAX, v4 = n > 4 ? roots[4] : DBL_MAX, v5 = n > 5 ? roots[5] : DBL_MAX,
               v6 = n > 6 ? roots[6] : DBL_MAX, v7 = n > 7 ? roots[7] : DBL_MAX;
#define BG_CX(A, B)                      \
    do {                                 \
        const double lo = A < B ? A : B; \
        B = A < B ? B : A;               \
        A = lo;                          \
    } while (0)
        BG_CX(v0, v2);
        BG_CX(v1, v3);
        BG_CX(v4, v6);
        BG_CX(v5, v7);
        BG_CX(v0, v4);
        BG_CX(v1, v5);
        BG_CX(v2, v6);
        BG_CX(v3, v7);
        BG_CX(v0, v1);
        BG_CX(v2, v3);
        BG_CX(v4, v5);
        BG_CX(v6, v7);
        BG_CX(v2, v4);
        BG_CX(v3, v5);
        BG_CX(v1, v4);
        BG_CX(v3, v6);
        BG_CX(v1, v2);
        BG_CX(v3, v4);
        BG_CX(v5, v6);
#undef BG_CX
        const double v[8] = {v0, v1, v2, v3, v4, v5, v6, v7};
        memcpy(roots, v, sizeof v);
        return;
    }
    for (int i = 1; i < n; i++) {
        const double x = roots[i];
        int k = i;
        for (; k > 0 && roots[k - 1] > x; k--) {
            roots[k] = roots[k - 1];
        }
        roots[k] = x;
    }
}

/* ------------------------------------------------------------- field lines per row
 *
 * Along a row the ray is d(i) = d0 + i du, and on the carpet it meets the ground (dz(i) < 0) at
 * g(i) = o + (-oz / dz(i)) d(i), so for any ground point a
 *     g(i) - a = N(i) / dz(i),   N(i) = (o_xy - a) dz(i) - oz d_xy(i),
 * with N linear in i. A line is a capsule (points within hw of a segment a-b): the union of
 * the rectangle |n.(g - a)| <= hw, 0 <= t.(g - a) <= len (t the unit tangent, n the normal)
 * and the discs |g - a| <= hw, |g - b| <= hw. Multiplied by dz (negative, so the inequalities
 * turn) the rectangle's four conditions are linear in i, and multiplied by dz^2 the discs are
 * quadratic in i; the centre circle's ring R - hw <= |g| <= R + hw is two quadratics. So every
 * line covers at most a few intervals of columns, found in closed form per row; the carpet
 * between them is floor. This is the same capsule test as per point, at the pixel centres. */

typedef struct {
    double a, b; /* columns a <= i <= b */
} span_t;

/* Intersects [*lo, *hi] with the columns where c0 + c1 i <= 0. */
static inline __attribute__((always_inline)) void lin_le0(double c0, double c1, double *lo, double *hi)
{
    if (c1 > 0) {
        const double x = -c0 / c1;
        *hi = x < *hi ? x : *hi;
    } else if (c1 < 0) {
        const double x = -c0 / c1;
        *lo = x > *lo ? x : *lo;
    } else if (c0 > 0) {
        *hi = -DBL_MAX;
    }
}

/* Appends [a, b] to sp when it is not empty. */
static inline __attribute__((always_inline)) int span_add(double a, double b, span_t *sp, int n)
{
    if (a <= b) {
        sp[n].a = a;
        sp[n].b = b;
        n++;
    }
    return n;
}

/* The columns in [lo, hi] where A i^2 + B i + C <= 0: at most two spans (a negative A leaves
 * the outside of the roots). Roots by the cancellation-free form (q = -(B + sgn(B) sqrt(disc)) / 2,
 * roots q / A and C / q), which stays accurate when A is tiny against B. */
static inline __attribute__((always_inline)) int quad_le0(double A, double B, double C, double lo, double hi,
                                                          span_t *sp, int n)
{
    if (A == 0.0) {
        lin_le0(C, B, &lo, &hi);
        return span_add(lo, hi, sp, n);
    }
    const double disc = B * B - 4.0 * A * C;
    if (disc <= 0.0) {
        /* One sign all along (but for one point): all when negative. */
        return A < 0.0 ? span_add(lo, hi, sp, n) : n;
    }
    const double sq = sqrt(disc);
    const double q = -0.5 * (B >= 0.0 ? B + sq : B - sq);
    double r1 = q / A, r2 = C / q;
    if (r1 > r2) {
        const double t = r1;
        r1 = r2;
        r2 = t;
    }
    if (A > 0.0) {
        return span_add(r1 > lo ? r1 : lo, r2 < hi ? r2 : hi, sp, n);
    }
    n = span_add(lo, r1 < hi ? r1 : hi, sp, n);
    return span_add(r2 > lo ? r2 : lo, hi, sp, n);
}

/* One row's ray and its ground line: dz(i) = z0 + zu i, and N(i) for the origin. */
typedef struct {
    double z0, zu;             /* dz(i) */
    double nx0, nxu, ny0, nyu; /* N(i) = o_xy dz(i) - oz d_xy(i), the ground point times dz */
    double lo, hi;             /* the carpet columns */
} ground_row_t;

/* The spans of a disc of radius rad around (ax, ay): |N(i) - a dz(i)|^2 <= rad^2 dz(i)^2, or
 * (outside != 0) its outside, >= (the ring's inner edge). */
static inline __attribute__((always_inline)) int disc_spans(const ground_row_t *g, double ax, double ay, double rad,
                                                            int outside, span_t *sp, int n)
{
    const double x0 = g->nx0 - ax * g->z0, xu = g->nxu - ax * g->zu;
    const double y0 = g->ny0 - ay * g->z0, yu = g->nyu - ay * g->zu;
    const double r2 = rad * rad, s = outside ? -1.0 : 1.0;
    const double A = xu * xu + yu * yu - r2 * g->zu * g->zu;
    const double B = 2.0 * (x0 * xu + y0 * yu - r2 * g->z0 * g->zu);
    const double C = x0 * x0 + y0 * y0 - r2 * g->z0 * g->z0;
    return quad_le0(s * A, s * B, s * C, g->lo, g->hi, sp, n);
}

/* The spans of line l's capsule (half width hw). */
static inline __attribute__((always_inline)) int capsule_spans(const ground_row_t *g, const field_line_t *l, double hw,
                                                               span_t *sp, int n)
{
    const double ax = l->a.x_mm, ay = l->a.y_mm, bx = l->b.x_mm, by = l->b.y_mm;
    const double len = sqrt((bx - ax) * (bx - ax) + (by - ay) * (by - ay));
    if (len > 0) {
        const double tx = (bx - ax) / len, ty = (by - ay) / len;
        /* N - a dz, the ground point relative to a times dz, on the tangent and the normal. */
        const double x0 = g->nx0 - ax * g->z0, xu = g->nxu - ax * g->zu;
        const double y0 = g->ny0 - ay * g->z0, yu = g->nyu - ay * g->zu;
        const double t0 = tx * x0 + ty * y0, tu = tx * xu + ty * yu;
        const double n0 = tx * y0 - ty * x0, nu = tx * yu - ty * xu;
        double lo = g->lo, hi = g->hi;
        lin_le0(n0 + hw * g->z0, nu + hw * g->zu, &lo, &hi);   /* n.(g - a) >= -hw */
        lin_le0(-n0 + hw * g->z0, -nu + hw * g->zu, &lo, &hi); /* n.(g - a) <= hw */
        lin_le0(t0, tu, &lo, &hi);                             /* t.(g - a) >= 0 */
        lin_le0(len * g->z0 - t0, len * g->zu - tu, &lo, &hi); /* t.(g - a) <= len */
        n = span_add(lo, hi, sp, n);
    }
    n = disc_spans(g, ax, ay, hw, 0, sp, n);
    return disc_spans(g, bx, by, hw, 0, sp, n);
}

/* Whether the box [x0, x1] x [y0, y1] comes within m of the segment's box. */
static int boxes_meet(double x0, double x1, double y0, double y1, double ax, double ay, double bx, double by, double m)
{
    return (ax < bx ? ax : bx) - m <= x1 && (ax > bx ? ax : bx) + m >= x0 && (ay < by ? ay : by) - m <= y1 &&
           (ay > by ? ay : by) + m >= y0;
}

/* Per line the rectangle's span and up to two per end disc; the ring up to four. */
#define LINE_MAX_SPANS (5 * FIELD_MAX_LINES + 4)

/* The line spans of the carpet columns [a, b] of a row (ray d0 + i du). Lines whose box misses
 * the box of the row's ground segment g(a)..g(b) (all of the row's carpet points lie on it)
 * are skipped, and so is the ring when the segment lies inside its hole. */
/* The rows where each field line (and, last, the centre circle) can show: the screen rectangle
 * of the box that boxes_meet tests against (the segment's box widened by hw + 1 mm, flat on
 * the carpet), whose one-pixel margin is far beyond the rounding of the spans; -1 .. -2 for
 * none. A line outside its rows covers no pixel centre there, so skipping it changes nothing. */
typedef struct {
    int j0[FIELD_MAX_LINES + 1], j1[FIELD_MAX_LINES + 1];
} line_rows_t;

static void line_rows(const render_t *r, const simcam_pose_t *c, line_rows_t *lr)
{
    const field_t *f = r->field;
    const double m = f->line_width_mm / 2.0 + 1.0, R = f->center_circle_radius_mm;
    for (int k = 0; k <= f->line_count; k++) {
        render_box_t b = {-R - m, R + m, -R - m, R + m, 0, 0};
        if (k < f->line_count) {
            const field_line_t *l = &f->lines[k];
            b = (render_box_t){fmin(l->a.x_mm, l->b.x_mm) - m,
                               fmax(l->a.x_mm, l->b.x_mm) + m,
                               fmin(l->a.y_mm, l->b.y_mm) - m,
                               fmax(l->a.y_mm, l->b.y_mm) + m,
                               0,
                               0};
        }
        rect_t rc;
        const int on = (k < f->line_count || R > 0) && screen_rect(c, 0, 0, 1, 0, &b, &rc);
        lr->j0[k] = on ? rc.j0 : -1;
        lr->j1[k] = on ? rc.j1 : -2;
    }
}

static inline __attribute__((always_inline)) int line_spans(const render_t *r, const line_rows_t *lr, int j,
                                                            const rays_t *rs, const double d0[3], int a, int b,
                                                            span_t *sp)
{
    const field_t *f = r->field;
    const double hw = f->line_width_mm / 2.0, R = f->center_circle_radius_mm;
    const double ox = rs->o[0], oy = rs->o[1], oz = rs->o[2];
    ground_row_t g;
    g.z0 = d0[2];
    g.zu = rs->du[2];
    g.nx0 = ox * d0[2] - oz * d0[0];
    g.nxu = ox * rs->du[2] - oz * rs->du[0];
    g.ny0 = oy * d0[2] - oz * d0[1];
    g.nyu = oy * rs->du[2] - oz * rs->du[1];
    g.lo = a;
    g.hi = b;
    const double za = g.z0 + a * g.zu, zb = g.z0 + b * g.zu;
    const double pax = (g.nx0 + a * g.nxu) / za, pay = (g.ny0 + a * g.nyu) / za;
    const double pbx = (g.nx0 + b * g.nxu) / zb, pby = (g.ny0 + b * g.nyu) / zb;
    const double x0 = pax < pbx ? pax : pbx, x1 = pax > pbx ? pax : pbx;
    const double y0 = pay < pby ? pay : pby, y1 = pay > pby ? pay : pby;
    int n = 0;
    for (int k = 0; k < f->line_count; k++) {
        const field_line_t *l = &f->lines[k];
        if (j >= lr->j0[k] && j <= lr->j1[k] &&
            boxes_meet(x0, x1, y0, y1, l->a.x_mm, l->a.y_mm, l->b.x_mm, l->b.y_mm, hw + 1.0)) {
            n = capsule_spans(&g, l, hw, sp, n);
        }
    }
    const double ri = R - hw - 1.0;
    const int in_hole = ri > 0 && pax * pax + pay * pay < ri * ri && pbx * pbx + pby * pby < ri * ri;
    const int lc = f->line_count;
    if (R > 0 && j >= lr->j0[lc] && j <= lr->j1[lc] && !in_hole && boxes_meet(x0, x1, y0, y1, -R, -R, R, R, hw + 1.0)) {
        /* The ring: inside the outer disc and outside the inner one, span by span. */
        span_t outer[2], inner[2];
        const int no = disc_spans(&g, 0, 0, R + hw, 0, outer, 0);
        const int ni = R > hw ? disc_spans(&g, 0, 0, R - hw, 1, inner, 0) : span_add(g.lo, g.hi, inner, 0);
        for (int p = 0; p < no; p++) {
            for (int q = 0; q < ni; q++) {
                n = span_add(outer[p].a > inner[q].a ? outer[p].a : inner[q].a,
                             outer[p].b < inner[q].b ? outer[p].b : inner[q].b, sp, n);
            }
        }
    }
    return n;
}

/* The carpet columns [a, b] of a row: floor, then the line spans over it; the depths come
 * from a loop without branches (single precision: the carpet is within a few metres, 1e-3 mm). */
/* dep[i] = FLT_MAX for i in [a, b] (the hall): 32-byte stores, the last ending at b and
 * overlapping the one before; runs shorter than eight one pixel at a time. (gcc's loop spends
 * more on its scalar ends than on the stores.) */
typedef float dep_v8f_t __attribute__((vector_size(32)));
static inline __attribute__((always_inline)) void dep_far(float *dep, int a, int b)
{
    if (b - a + 1 < 8) {
        for (int i = a; i <= b; i++) {
            dep[i] = FLT_MAX;
        }
        return;
    }
    const dep_v8f_t v = {FLT_MAX, FLT_MAX, FLT_MAX, FLT_MAX, FLT_MAX, FLT_MAX, FLT_MAX, FLT_MAX};
    for (int i = a; i < b - 7; i += 8) {
        memcpy(dep + i, &v, sizeof v);
    }
    memcpy(dep + b - 7, &v, sizeof v);
}

/* The columns' steps i du, the same in every row, taken once per frame (the same products). */
typedef struct {
    float fz[RENDER_W];    /* (float) i x (float) du[2], for the carpet */
    double d[3][RENDER_W]; /* i x du[axis] */
} col_steps_t;

static inline __attribute__((always_inline)) void carpet_run(const render_t *r, const line_rows_t *lr, const rays_t *rs,
                                                             const col_steps_t *cs, const double d0[3], int row, int a,
                                                             int b, render_image_t *out)
{
    const float noz = (float)-rs->o[2], z0 = (float)d0[2];
    float *restrict dep = out->depth + row;
    const float *restrict fz = cs->fz;
    for (int i = a; i <= b; i++) {
        dep[i] = noz / (z0 + fz[i]);
    }
    fill(out, row + a, b - a + 1, RMAT_FLOOR, ROBJ_FIELD);
    span_t sp[LINE_MAX_SPANS];
    const int n = line_spans(r, lr, row / RENDER_W, rs, d0, a, b, sp);
    for (int k = 0; k < n; k++) {
        /* Pixel i is on the line when its centre ray (column i) is: ceil(a) .. floor(b). */
        const int i0 = iceil(sp[k].a), i1 = ifloor(sp[k].b); /* spans lie in [a, b] */
        if (i0 <= i1) {
            fill(out, row + i0, i1 - i0 + 1, RMAT_LINE, ROBJ_FIELD);
        }
    }
}

/* Background: per row, the segments between bg_roots get their class from one ray each and
 * their depths from a loop of one formula (ground, exit through an end or a side wall). */
RENDER_HOT static void background(const render_t *r, const simcam_pose_t *c, const rays_t *rs, render_image_t *out)
{
    line_rows_t lr;
    line_rows(r, c, &lr);
    col_steps_t cs;
    const float zu = (float)rs->du[2];
    for (int i = 0; i < RENDER_W; i++) {
        cs.fz[i] = (float)i * zu;
        for (int k = 0; k < 3; k++) {
            cs.d[k][i] = i * rs->du[k];
        }
    }
    bg_k_t bk;
    bg_k_init(r, rs, &bk);
    bg_cand_t cands[BG_CANDS];
    bg_lanes_t lanes;
    const int nl = bg_lanes(cands, bg_cands(r, rs, cands), rs, &lanes);
#ifdef BG_ROOTS_AVX2
    const int wide = __builtin_cpu_supports("avx2");
#endif
    for (int j = 0; j < RENDER_H; j++) {
        const int row = j * RENDER_W;
        double d0[3];
        for (int k = 0; k < 3; k++) {
            d0[k] = rs->d00[k] + j * rs->dv[k];
        }
        double roots[BG_PAD + 4];
#ifdef BG_ROOTS_AVX2
        const int n = wide ? bg_roots4(&lanes, nl, j, roots) : bg_roots2(&lanes, nl, j, roots);
        if (!wide || n > 16) { /* bg_roots4 sorts up to sixteen */
            bg_sort(roots, n);
        }
#else
        const int n = bg_roots2(&lanes, nl, j, roots);
        bg_sort(roots, n);
#endif
        /* Segments next to each other with the same class (split by roots of other tests) are
         * one run: the same material, object and depth formula; for the carpet, which is
         * convex, the class holds up to the first other class. A run is written when the next
         * class differs. */
        float *restrict dep = out->depth + row;
        int start = 0, run_start = 0, run_kind = -1;
        uint8_t run_mat = 0, run_obj = 0;
        double run_num = 0.0;
#define BG_FLUSH(END)                                                                        \
    do {                                                                                     \
        if (run_kind == BG_CARPET) {                                                         \
            carpet_run(r, &lr, rs, &cs, d0, row, run_start, (END)-1, out);                   \
        } else if (run_kind >= 0) {                                                          \
            fill(out, row + run_start, (END)-run_start, run_mat, run_obj);                   \
            if (run_kind == BG_HALL) {                                                       \
                dep_far(dep, run_start, (END)-1);                                            \
            } else {                                                                         \
                /* depth = num / (c0 + i cu): the ground (-oz / dz) or a wall plane. */      \
                const int axis = run_kind == BG_GROUND ? 2 : (run_kind == BG_XEXIT ? 0 : 1); \
                const double c0 = d0[axis];                                                  \
                const double *restrict iu = cs.d[axis];                                      \
                for (int i = run_start; i < (END); i++) {                                    \
                    dep[i] = (float)(run_num / (c0 + iu[i]));                                \
                }                                                                            \
            }                                                                                \
        }                                                                                    \
    } while (0)
        /* The roots lie in (0, W) (bg_roots' test), so each segment ends at iceil(root) <= W;
         * W past the last ends the last (roots[] has room for it). */
        roots[n] = RENDER_W;
        int run_key = -1; /* kind, material and object in one int (kind -1: no run yet) */
        for (int s = 0; s <= n; s++) {
            const int end = iceil(roots[s]);
            if (end <= start) {
                continue;
            }
            const int mid = (start + end - 1) / 2;
            const double d[3] = {d0[0] + cs.d[0][mid], d0[1] + cs.d[1][mid], d0[2] + cs.d[2][mid]};
            uint8_t mat, obj;
            const int kind = bg_class(&bk, d, &mat, &obj);
            const double num = kind == BG_GROUND  ? bk.noz
                               : kind == BG_XEXIT ? bk.xw[d[0] > 0]
                               : kind == BG_YEXIT ? bk.yw[d[1] > 0]
                                                  : 0.0;
            const int key = kind | mat << 8 | obj << 16;
            if (key != run_key || num != run_num) {
                BG_FLUSH(start);
                run_key = key;
                run_start = start;
                run_kind = kind;
                run_mat = mat;
                run_obj = obj;
                run_num = num;
            }
            start = end;
        }
        BG_FLUSH(start);
#undef BG_FLUSH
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

/* The columns [*lo, *hi] of a row (first ray d0) where a sphere seen from q (the optical centre
 * relative to the sphere's centre, qq = |q|^2 - R^2 > 0: the camera outside) can be hit, from
 * disc(i) = (q.d(i))^2 - |d(i)|^2 qq, a quadratic in i (concave when the camera is outside),
 * widened by two columns. Outside them disc is negative by far more than the rounding of the
 * per-pixel test (checked at the two columns beyond), so those pixels draw nothing. Returns 0
 * when no column can be hit; [i0, i1] unchanged when the bound is not clear enough to use. */
static int ball_cols(const double q[3], double qq, const double d0[3], const double du[3], int *lo, int *hi)
{
    const double qd = q[0] * d0[0] + q[1] * d0[1] + q[2] * d0[2], qu = q[0] * du[0] + q[1] * du[1] + q[2] * du[2];
    const double dd = d0[0] * d0[0] + d0[1] * d0[1] + d0[2] * d0[2];
    const double du2 = du[0] * du[0] + du[1] * du[1] + du[2] * du[2],
                 dud = d0[0] * du[0] + d0[1] * du[1] + d0[2] * du[2];
    const double A = qu * qu - qq * du2, B = 2.0 * (qd * qu - qq * dud), C = qd * qd - qq * dd;
    if (!(qq > 0 && A < -1e-6 * (qu * qu + qq * du2))) {
        return 1; /* the camera in the ball, or too little curvature to bound by: every column */
    }
    const double i0 = *lo, i1 = *hi;
    /* disc at column x, and the scale of its rounding (the terms' magnitudes). */
#define BALL_DISC(x) (A * (x) * (x) + B * (x) + C)
#define BALL_TOL(x)                                                              \
    (1e-9 * ((fabs(qd) + fabs(x) * fabs(qu)) * (fabs(qd) + fabs(x) * fabs(qu)) + \
             qq * (dd + 2.0 * fabs(x) * fabs(dud) + (x) * (x)*du2)))
    const double disc = B * B - 4.0 * A * C;
    if (!(disc > 0)) {
        /* Negative everywhere: no column, if clearly so at the row's ends and the vertex. */
        const double xv = fmin(fmax(-B / (2.0 * A), i0), i1);
        return !(BALL_DISC(xv) < -BALL_TOL(xv) && BALL_DISC(i0) < -BALL_TOL(i0) && BALL_DISC(i1) < -BALL_TOL(i1));
    }
    const double sq = sqrt(disc), r1 = (-B + sq) / (2.0 * A), r2 = (-B - sq) / (2.0 * A); /* A < 0: r1 < r2 */
    const double a = floor(r1) - 2.0, b = ceil(r2) + 2.0;
    if (!(a > -1e9 && b < 1e9)) {
        return 1;
    }
    if ((a >= i0 && !(BALL_DISC(a) < -BALL_TOL(a))) || (b <= i1 && !(BALL_DISC(b) < -BALL_TOL(b)))) {
        return 1; /* not clearly outside at the bound: every column */
    }
#undef BALL_DISC
#undef BALL_TOL
    if (b < i0 || a > i1) {
        return 0;
    }
    *lo = a > i0 ? (int)a : *lo;
    *hi = b < i1 ? (int)b : *hi;
    return 1;
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(RENDER_NO_CLONES)
#define BALL_ROW_AVX2 1
/* Four columns' rays, as the plain loops make them: one column at a time (d += du), so the
 * same sums. The ray is one vector (x, y, z, 0) and a step one vector add (three lanes' adds the
 * same IEEE operations as step_ray's); the four columns are then turned into x, y and z lanes.
 * *r is left at the ray four columns on. */
__attribute__((target("avx2"))) static inline void rays4(__m256d *r, __m256d du, __m256d *x, __m256d *y, __m256d *z)
{
    const __m256d r0 = *r, r1 = _mm256_add_pd(r0, du), r2 = _mm256_add_pd(r1, du), r3 = _mm256_add_pd(r2, du);
    *r = _mm256_add_pd(r3, du);
    const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1); /* x0 x1 z0 z1, y0 y1 0 0 */
    const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
    *x = _mm256_permute2f128_pd(t0, t2, 0x20);
    *y = _mm256_permute2f128_pd(t1, t3, 0x20);
    *z = _mm256_permute2f128_pd(t0, t2, 0x31);
}

/* A ray and the step between columns as rays4's vectors. */
__attribute__((target("avx2"))) static inline __m256d ray_vec(const double d[3])
{
    return _mm256_set_pd(0.0, d[2], d[1], d[0]);
}

/* draw_ball's columns lo..hi of row j four at a time, where there is AVX2. The rays are the same
 * sums as one column at a time (d += du, from the ray d of the rectangle's column i0), made one
 * by one (rays4) and put in lanes; then per lane the same IEEE operations in the same order (a, b, disc, t =
 * (-b - sqrt(disc)) / a, the test t > 0 && t < depth, (float) t), so the same bits (test_render_isa
 * compares it with the plain loop). A lane where disc < 0 gets a NaN root, which fails the test
 * as the plain loop's `continue` does. Columns past hi are masked off (loads too: the last row's
 * last columns end the image). */
__attribute__((noinline, target("avx2"))) static void ball_row_avx2(const rays_t *rs, const double q[3], double qq,
                                                                    const double d[3], int j, int i0, int lo, int hi,
                                                                    render_image_t *out)
{
    const __m256d q0 = _mm256_set1_pd(q[0]), q1 = _mm256_set1_pd(q[1]), q2 = _mm256_set1_pd(q[2]);
    const __m256d vqq = _mm256_set1_pd(qq), zero = _mm256_setzero_pd(), sign = _mm256_set1_pd(-0.0);
    float *dep = out->depth + j * RENDER_W;
    uint8_t *pm = out->mat + j * RENDER_W, *po = out->obj + j * RENDER_W;
    const uint32_t vm = 0x01010101u * RMAT_BALL, vo = 0x01010101u * ROBJ_BALL;
    const __m256d du = ray_vec(rs->du);
    __m256d r = ray_vec(d); /* column i0's: stepped to lo, a vector add per column */
    for (int i = i0; i < lo; i++) {
        r = _mm256_add_pd(r, du);
    }
    /* Four columns from i: full, all four in the row (plain loads), else the last one to three. */
#define BALL_GROUP(FULL)                                                                                               \
    do {                                                                                                               \
        __m256d x, y, z;                                                                                               \
        rays4(&r, du, &x, &y, &z);                                                                                     \
        const int n = (FULL) ? 4 : hi - i + 1;                                                                         \
        const __m256d a = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(x, x), _mm256_mul_pd(y, y)), _mm256_mul_pd(z, z)); \
        const __m256d b = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(q0, x), _mm256_mul_pd(q1, y)),                     \
                                        _mm256_mul_pd(q2, z));                                                         \
        const __m256d disc = _mm256_sub_pd(_mm256_mul_pd(b, b), _mm256_mul_pd(a, vqq));                                \
        const __m256d t = _mm256_div_pd(_mm256_sub_pd(_mm256_xor_pd(b, sign), _mm256_sqrt_pd(disc)), a);               \
        const __m128 df = (FULL) ? _mm_loadu_ps(dep + i)                                                               \
                                 : _mm_maskload_ps(dep + i,                                                            \
                                                   _mm_cmplt_epi32(_mm_set_epi32(3, 2, 1, 0), _mm_set1_epi32(n)));     \
        const int bits = ((1 << n) - 1) &                                                                              \
                         _mm256_movemask_pd(_mm256_and_pd(_mm256_cmp_pd(t, zero, _CMP_GT_OQ),                          \
                                                          _mm256_cmp_pd(t, _mm256_cvtps_pd(df), _CMP_LT_OQ)));         \
        if (bits == 15) {                                                                                              \
            _mm_storeu_ps(dep + i, _mm256_cvtpd_ps(t));                                                                \
            memcpy(pm + i, &vm, sizeof vm);                                                                            \
            memcpy(po + i, &vo, sizeof vo);                                                                            \
        } else if (bits != 0) {                                                                                        \
            float tf[4];                                                                                               \
            _mm_storeu_ps(tf, _mm256_cvtpd_ps(t));                                                                     \
            for (int k = 0; k < 4; k++) {                                                                              \
                if (bits & (1 << k)) {                                                                                 \
                    dep[i + k] = tf[k];                                                                                \
                    pm[i + k] = RMAT_BALL;                                                                             \
                    po[i + k] = ROBJ_BALL;                                                                             \
                }                                                                                                      \
            }                                                                                                          \
        }                                                                                                              \
    } while (0)
    int i = lo;
    for (; i + 3 <= hi; i += 4) {
        BALL_GROUP(1);
    }
    if (i <= hi) {
        BALL_GROUP(0);
    }
#undef BALL_GROUP
}
#endif

RENDER_HOT static void draw_ball(const render_t *r, const render_scene_t *s, const simcam_pose_t *c, const rays_t *rs,
                                 render_image_t *out)
{
    const double R = r->field->ball_radius_mm;
    const render_box_t bb = {-R, R, -R, R, 0, 2 * R};
    rect_t rc;
    if (!screen_rect(c, s->ball_x_mm, s->ball_y_mm, 1, 0, &bb, &rc)) {
        return;
    }
    const double q[3] = {rs->o[0] - s->ball_x_mm, rs->o[1] - s->ball_y_mm, rs->o[2] - R};
    const double qq = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] - R * R;
#ifdef BALL_ROW_AVX2
    const int wide = __builtin_cpu_supports("avx2");
#endif
    for (int j = rc.j0; j <= rc.j1; j++) {
        double d[3], d0[3];
        pixel_ray(rs, 0, j, d0);
        int lo = rc.i0, hi = rc.i1;
        if (!ball_cols(q, qq, d0, rs->du, &lo, &hi)) {
            continue;
        }
        /* The rays step from the rectangle's first column, as always (the same sums). */
        pixel_ray(rs, rc.i0, j, d);
#ifdef BALL_ROW_AVX2
        if (wide) {
            ball_row_avx2(rs, q, qq, d, j, rc.i0, lo, hi, out);
            continue;
        }
#endif
        for (int i = rc.i0; i < lo; i++) {
            step_ray(rs, d);
        }
        for (int i = lo; i <= hi; i++, step_ray(rs, d)) {
            const double a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            const double b = q[0] * d[0] + q[1] * d[1] + q[2] * d[2];
            const double disc = b * b - a * qq;
            if (disc < 0) {
                continue;
            }
            const double t = (-b - sqrt(disc)) / a;
            const int p = j * RENDER_W + i;
            if (t > 0 && t < (double)out->depth[p]) {
                put(out, p, t, RMAT_BALL, ROBJ_BALL);
            }
        }
    }
}

/* A robot's rays in its own frame: o' = R^T (o - p), d' = R^T d, and d' is linear in the pixel
 * (d'00 + i du' + j dv'), like d. */
typedef struct {
    double o[3], d00[3], du[3], dv[3];
    double x_mm, y_mm, ch, sh; /* the robot's pose (cos, sin of its heading) */
    int wide;                  /* long runs four pixels at a time (box_run_avx2) */
} robot_rays_t;

/* The non-horizontal edges of a convex polygon, for crossing them row by row. */
typedef struct {
    double v0, v1;    /* v range, v0 < v1 */
    double ua, slope; /* u at v = 0 along the edge's line, du / dv */
} hull_edge_t;

static inline __attribute__((always_inline)) int hull_edges(double h[][2], int m, hull_edge_t *e)
{
    int n = 0;
    for (int k = 0; k < m; k++) {
        const double *p = h[k], *q = h[k + 1 < m ? k + 1 : 0];
        if (p[1] != q[1]) {
            const double slope = (q[0] - p[0]) / (q[1] - p[1]);
            e[n++] = (hull_edge_t){p[1] < q[1] ? p[1] : q[1], p[1] < q[1] ? q[1] : p[1], p[0] - p[1] * slope, slope};
        }
    }
    return n;
}

/* One row's run [i0, i1] of a box: per pixel t = num / (e0 + i eu) (one front face), the depth
 * test, and the body's uniform patches: the back (top face) and a patch on each side
 * (ERS-7 stickers) where |x| < 60 and z > 150 in the robot's frame. */
typedef struct {
    double num, e0, eu; /* the face: t(i) = num / (e0 + i eu) */
    int axis;           /* 0 x, 1 y, 2 z side */
} box_face_t;

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(RENDER_NO_CLONES)
#define BOX_RUN_AVX2 1
#define BOX_RUN_VEC_MIN 10 /* shorter runs one pixel at a time (box_run) */
/* box_run's loops four pixels at a time, where there is AVX2, for runs of BOX_RUN_VEC_MIN pixels
 * or more: the same IEEE operations on the same values (t = num / (e0 + i eu), the test
 * t > 0 && t < depth in double, (float) t rounded to nearest, the patch test), so the same
 * bits (test_render_isa compares it with the plain loops). The last four end at the run's end
 * and overlap the four before: a pixel done twice ends as after the first time (its second
 * test meets its own depth, and either way the planes hold what it would write). Out of line
 * so that the row loop around it keeps its registers. */
__attribute__((noinline, target("avx2"))) static void box_run_avx2(const robot_rays_t *rr, const double d0[3],
                                                                   const box_face_t *fc, int row, int i0, int i1,
                                                                   int body, uint8_t uni, uint8_t obj,
                                                                   render_image_t *out)
{
    /* Byte k all ones where bit k is set (the four pixels' bytes), and the same as 32-bit lanes. */
    static const uint32_t byte_mask[16] = {0x00000000u, 0x000000ffu, 0x0000ff00u, 0x0000ffffu, 0x00ff0000u, 0x00ff00ffu,
                                           0x00ffff00u, 0x00ffffffu, 0xff000000u, 0xff0000ffu, 0xff00ff00u, 0xff00ffffu,
                                           0xffff0000u, 0xffff00ffu, 0xffffff00u, 0xffffffffu};
    const uint8_t m0 = body && fc->axis == 2 ? uni : (uint8_t)RMAT_ROBOT_BODY;
    const int patches = body && fc->axis == 1;
    float *dep = out->depth + row;
    uint8_t *pm = out->mat + row, *po = out->obj + row;
    const __m256d num = _mm256_set1_pd(fc->num), e0 = _mm256_set1_pd(fc->e0), eu = _mm256_set1_pd(fc->eu);
    const __m256d zero = _mm256_setzero_pd(), step = _mm256_set_pd(3.0, 2.0, 1.0, 0.0);
    const uint32_t vm0 = 0x01010101u * m0, vu = 0x01010101u * uni, vob = 0x01010101u * obj;
    /* Four pixels from column at: the depths where the test holds (all four: plain stores). */
#define BOX_RUN4(MAT)                                                                                \
    do {                                                                                             \
        const uint32_t hb = byte_mask[bits];                                                         \
        const uint32_t mv = (MAT);                                                                   \
        if (bits == 15) {                                                                            \
            _mm_storeu_ps(dep + at, _mm256_cvtpd_ps(t));                                             \
            memcpy(pm + at, &mv, sizeof mv);                                                         \
            memcpy(po + at, &vob, sizeof vob);                                                       \
        } else {                                                                                     \
            const __m128i lanes = _mm_cvtepi8_epi32(_mm_cvtsi32_si128((int)hb));                     \
            _mm_storeu_ps(dep + at, _mm_blendv_ps(df, _mm256_cvtpd_ps(t), _mm_castsi128_ps(lanes))); \
            uint32_t om, oo;                                                                         \
            memcpy(&om, pm + at, sizeof om);                                                         \
            memcpy(&oo, po + at, sizeof oo);                                                         \
            om = (mv & hb) | (om & ~hb);                                                             \
            oo = (vob & hb) | (oo & ~hb);                                                            \
            memcpy(pm + at, &om, sizeof om);                                                         \
            memcpy(po + at, &oo, sizeof oo);                                                         \
        }                                                                                            \
    } while (0)
/* Four pixels from column at (iv: at .. at + 3 as doubles): t, the depths and which pass. */
#define BOX_RUN_T                                                                   \
    const __m256d t = _mm256_div_pd(num, _mm256_add_pd(e0, _mm256_mul_pd(iv, eu))); \
    const __m128 df = _mm_loadu_ps(dep + at);                                       \
    const int bits = _mm256_movemask_pd(                                            \
        _mm256_and_pd(_mm256_cmp_pd(t, zero, _CMP_GT_OQ), _mm256_cmp_pd(t, _mm256_cvtps_pd(df), _CMP_LT_OQ)))
#define BOX_RUN_PATCH4                                                                                        \
    do {                                                                                                      \
        BOX_RUN_T;                                                                                            \
        if (bits != 0) {                                                                                      \
            /* hx = ox + t (dx + i ux), hz likewise: the patch where |hx| < 60 and hz > 150. */               \
            const __m256d hx = _mm256_add_pd(ox, _mm256_mul_pd(t, _mm256_add_pd(dx, _mm256_mul_pd(iv, ux)))); \
            const __m256d hz = _mm256_add_pd(oz, _mm256_mul_pd(t, _mm256_add_pd(dz, _mm256_mul_pd(iv, uz)))); \
            const __m256d un = _mm256_and_pd(_mm256_cmp_pd(_mm256_andnot_pd(sign, hx), sixty, _CMP_LT_OQ),    \
                                             _mm256_cmp_pd(hz, h150, _CMP_GT_OQ));                            \
            const uint32_t ub = byte_mask[_mm256_movemask_pd(un)];                                            \
            BOX_RUN4((vu & ub) | (vm0 & ~ub));                                                                \
        }                                                                                                     \
    } while (0)
    /* The groups of four from i0 while they fit (the columns as doubles stepped by 4, exact),
     * then the four ending at i1 if a column is left (runs have four or more). */
    const __m256d four = _mm256_set1_pd(4.0);
    const __m256d last = _mm256_add_pd(_mm256_set1_pd((double)(i1 - 3)), step);
    __m256d iv = _mm256_add_pd(_mm256_set1_pd((double)i0), step);
    int at = i0;
    if (!patches) {
        for (; at + 3 <= i1; at += 4, iv = _mm256_add_pd(iv, four)) {
            BOX_RUN_T;
            if (bits != 0) {
                BOX_RUN4(vm0);
            }
        }
        if (at <= i1) {
            at = i1 - 3;
            iv = last;
            BOX_RUN_T;
            if (bits != 0) {
                BOX_RUN4(vm0);
            }
        }
        return;
    }
    const __m256d ox = _mm256_set1_pd(rr->o[0]), oz = _mm256_set1_pd(rr->o[2]), dx = _mm256_set1_pd(d0[0]),
                  dz = _mm256_set1_pd(d0[2]), ux = _mm256_set1_pd(rr->du[0]), uz = _mm256_set1_pd(rr->du[2]);
    const __m256d sixty = _mm256_set1_pd(60.0), h150 = _mm256_set1_pd(150.0), sign = _mm256_set1_pd(-0.0);
    for (; at + 3 <= i1; at += 4, iv = _mm256_add_pd(iv, four)) {
        BOX_RUN_PATCH4;
    }
    if (at <= i1) {
        at = i1 - 3;
        iv = last;
        BOX_RUN_PATCH4;
    }
#undef BOX_RUN4
#undef BOX_RUN_T
#undef BOX_RUN_PATCH4
}
#endif

/* Without branches on the pixel's outcome (unpredictable at a silhouette): every pixel's t,
 * test and patch are computed (the same values as for the pixels that take them) and the
 * planes keep their old values where the test fails; a face the camera is behind (t <= 0) or
 * a NaN fails it. */
static inline __attribute__((always_inline)) void box_run(const robot_rays_t *rr, const double d0[3],
                                                          const box_face_t *fc, int row, int i0, int i1, int body,
                                                          uint8_t uni, uint8_t obj, render_image_t *out)
{
#ifdef BOX_RUN_AVX2
    if (rr->wide && i1 - i0 + 1 >= BOX_RUN_VEC_MIN) {
        box_run_avx2(rr, d0, fc, row, i0, i1, body, uni, obj, out);
        return;
    }
#endif
    /* The two materials a run can show: the face's and the uniform (the patches). */
    const uint8_t m0 = body && fc->axis == 2 ? uni : (uint8_t)RMAT_ROBOT_BODY;
    const double num = fc->num, e0 = fc->e0, eu = fc->eu;
    float *restrict dep = out->depth + row;
    uint8_t *restrict pm = out->mat + row, *restrict po = out->obj + row;
    if (body && fc->axis == 1) {
        const double ox = rr->o[0], oz = rr->o[2], dx = d0[0], dz = d0[2], ux = rr->du[0], uz = rr->du[2];
        for (int i = i0; i <= i1; i++) {
            const double t = num / (e0 + i * eu);
            const int hit = t > 0 && t < (double)dep[i];
            const double hx = ox + t * (dx + i * ux), hz = oz + t * (dz + i * uz);
            const uint8_t m = fabs(hx) < 60 && hz > 150 ? uni : m0;
            dep[i] = hit ? (float)t : dep[i];
            pm[i] = hit ? m : pm[i];
            po[i] = hit ? obj : po[i];
        }
    } else {
        for (int i = i0; i <= i1; i++) {
            const double t = num / (e0 + i * eu);
            const int hit = t > 0 && t < (double)dep[i];
            dep[i] = hit ? (float)t : dep[i];
            pm[i] = hit ? m0 : pm[i];
            po[i] = hit ? obj : po[i];
        }
    }
}

/* draw_box's rows j0..j1: each row's run [rlo, rhi] split where the entering face changes,
 * each piece drawn with its face (box_run); nf faces (1..3) face the camera. */
static inline __attribute__((always_inline)) void box_rows(const robot_rays_t *rr, const double *rlo, const double *rhi,
                                                           int j0, int j1, const int nf, const int ax[3],
                                                           const double num[3], const double sgn[3], const double eu[3],
                                                           double c1[3][3], int body, uint8_t uni, uint8_t obj,
                                                           render_image_t *out)
{
    /* The callers pass 1, 2 or 3 (a constant each); said for the static analyser, which also
     * looks at this function alone and then bounds fc[] and the faces' arrays by nothing. */
    if (nf < 1 || nf > 3) {
        return;
    }
    for (int j = j0; j <= j1; j++) {
        const double u0 = rlo[j], u1 = rhi[j];
        if (!(u0 <= u1) || u1 - 0.5 < 0 || u0 - 0.5 > RENDER_W - 1) {
            continue;
        }
        const int i0 = u0 - 0.5 > 0 ? iceil(u0 - 0.5) : 0;
        const int i1 = u1 - 0.5 < RENDER_W - 1 ? ifloor(u1 - 0.5) : RENDER_W - 1;
        double d0[3];
        for (int k = 0; k < 3; k++) {
            d0[k] = rr->d00[k] + j * rr->dv[k];
        }
        /* The faces' e0 this row, held as values (the chosen face's go to box_run). */
        double e0[3];
        for (int q = 0; q < nf; q++) {
            e0[q] = sgn[q] * d0[ax[q]];
        }
        double cut[4]; /* and i1 + 1 past the last, which ends the last piece at i1 */
        int nc = 0;
        for (int a = 0; a < nf; a++) {
            for (int bq = a + 1; bq < nf; bq++) {
                const double c0 = num[a] * e0[bq] - num[bq] * e0[a];
                /* c1 = 0 (which of the two faces' t is larger does not change along the row)
                 * gives an infinite x or a NaN, which the test turns down: no cut, as wanted. */
                const double x = -c0 / c1[a][bq];
                if (x > i0 && x < i1) {
                    int k = nc++;
                    for (; k > 0 && cut[k - 1] > x; k--) {
                        cut[k] = cut[k - 1];
                    }
                    cut[k] = x;
                }
            }
        }
        cut[nc] = i1 + 1;
        for (int s = 0, start = i0; s <= nc; s++) {
            const int end = iceil(cut[s]) - 1; /* the piece [start, end]; cuts in (i0, i1) */
            if (end < start) {
                continue;
            }
            /* The face of the piece: the largest t_k at its middle. */
            const double mid = 0.5 * (start + end);
            int bax = ax[0];
            double bnum = num[0], be0 = e0[0], beu = eu[0]; /* the best's, held as values */
            for (int q = 1; q < nf; q++) {
                if (num[q] * (be0 + mid * beu) > bnum * (e0[q] + mid * eu[q])) {
                    bax = ax[q];
                    bnum = num[q];
                    be0 = e0[q];
                    beu = eu[q];
                }
            }
            const box_face_t fc = {bnum, be0, beu, bax};
            box_run(rr, d0, &fc, j * RENDER_W, start, end, body, uni, obj, out);
            start = end + 1;
        }
    }
}

/* One box of a robot. Its silhouette is the hull of box_outline's points, so each row's hits
 * are one run of columns, taken from the hull's edges instead of a ray-box test per pixel of
 * the bounding rectangle. A ray that hits enters through a face whose plane faces the camera
 * (the camera outside that slab; none: the camera is inside the box, which then is not drawn,
 * as before), the one crossed last: t = max over those axes of t_k = num_k / e_k, with num_k
 * the distance to the plane and e_k = e0_k + i eu_k the ray's speed towards it (> 0 for a hit).
 * t_a > t_b is num_a e_b > num_b e_a, linear in i, so along a row the entering face changes
 * only at the roots of these (at most three): the run splits there, and each piece has one
 * face and one division per pixel. */
static inline __attribute__((always_inline)) void draw_box(const simcam_pose_t *c, const robot_rays_t *rr,
                                                           const render_box_t *b, int body, uint8_t uni, uint8_t obj,
                                                           render_image_t *out)
{
    const double lo[3] = {b->x0, b->y0, b->z0}, hi[3] = {b->x1, b->y1, b->z1};
    int ax[3], nf = 0;
    double num[3], sgn[3];
    for (int k = 0; k < 3; k++) {
        if (rr->o[k] < lo[k] || rr->o[k] > hi[k]) {
            ax[nf] = k;
            num[nf] = rr->o[k] < lo[k] ? lo[k] - rr->o[k] : rr->o[k] - hi[k]; /* |plane - o| */
            sgn[nf] = rr->o[k] < lo[k] ? 1.0 : -1.0; /* the direction that approaches the plane */
            nf++;
        }
    }
    double pts[BOX_MAX_PTS][2], h[2 * BOX_MAX_PTS][2];
    const int n = nf > 0 ? box_outline(c, rr->x_mm, rr->y_mm, rr->ch, rr->sh, b, pts) : 0;
    const int m = n >= 3 ? hull(pts, n, h) : 0;
    if (m < 3) {
        return;
    }
    double v0 = DBL_MAX, v1 = -DBL_MAX;
    for (int k = 0; k < m; k++) {
        v0 = h[k][1] < v0 ? h[k][1] : v0;
        v1 = h[k][1] > v1 ? h[k][1] : v1;
    }
    /* Rows whose centre v = j + 0.5 lies in [v0, v1]. */
    if (v1 - 0.5 < 0 || v0 - 0.5 > RENDER_H - 1) {
        return;
    }
    /* Within 0..H-1 by the test above; clamped in ints too, for scan-build, which does not
     * follow the doubles. */
    const int j0 = v0 - 0.5 > 0 ? (iceil(v0 - 0.5) < RENDER_H ? iceil(v0 - 0.5) : RENDER_H - 1) : 0;
    const int j1 = v1 - 0.5 < RENDER_H - 1 ? (ifloor(v1 - 0.5) > 0 ? ifloor(v1 - 0.5) : 0) : RENDER_H - 1;
    hull_edge_t edges[2 * BOX_MAX_PTS];
    const int ne = hull_edges(h, m, edges);
    /* The columns of each row (pixel centre v = j + 0.5) inside the polygon: the extremes of the
     * crossings of the edges whose v range holds v, taken edge by edge over the rows each spans
     * (a row meets about two edges, not all of them; min and max give the same values in any
     * order). */
    double rlo[RENDER_H], rhi[RENDER_H];
#ifdef __clang_analyzer__
    /* scan-build loses track of which rows the loop below sets (j0..j1, the only rows read) and
     * reports rlo[] read uninitialised: for it alone, every row is set first. */
    for (int j = 0; j < RENDER_H; j++) {
        rlo[j] = DBL_MAX;
        rhi[j] = -DBL_MAX;
    }
#endif
    for (int j = j0; j <= j1; j++) {
        rlo[j] = DBL_MAX;
        rhi[j] = -DBL_MAX;
    }
    for (int k = 0; k < ne; k++) {
        const hull_edge_t *e = &edges[k];
        /* Its rows, one wider each way than v0 <= j + 0.5 <= v1 suggests; the test decides. */
        const int a = e->v0 - 1.5 > j0 ? (e->v0 - 1.5 < j1 ? ifloor(e->v0 - 1.5) : j1 + 1) : j0;
        const int z = e->v1 + 0.5 < j1 ? (e->v1 + 0.5 > j0 ? iceil(e->v1 + 0.5) : j0 - 1) : j1;
        /* j0 <= a and z <= j1 by construction (from doubles, which the static analyser does not
         * follow): the loop says so once per edge, so only rows of rlo[] and rhi[] set above. */
        int ja = a < j0 ? j0 : a, jz = z > j1 ? j1 : z;
        /* The rows that pass the test are one interval (j + 0.5 is exact and the test monotone
         * at either end): trimmed to it by the test itself, then no test per row. */
        while (ja <= jz && !(ja + 0.5 >= e->v0 && ja + 0.5 <= e->v1)) {
            ja++;
        }
        while (jz >= ja && !(jz + 0.5 >= e->v0 && jz + 0.5 <= e->v1)) {
            jz--;
        }
        for (int j = ja; j <= jz; j++) {
            const double u = e->ua + (j + 0.5) * e->slope;
            rlo[j] = u < rlo[j] ? u : rlo[j];
            rhi[j] = u > rhi[j] ? u : rhi[j];
        }
    }
    /* The faces' row-independent parts: t_q = num_q / (e0_q + i eu_q), eu_q fixed, and the
     * slopes of the cuts num_a e_b - num_b e_a between them. */
    double eu[3], c1[3][3];
    for (int q = 0; q < nf; q++) {
        eu[q] = sgn[q] * rr->du[ax[q]];
    }
    for (int a = 0; a < nf; a++) {
        for (int bq = a + 1; bq < nf; bq++) {
            c1[a][bq] = num[a] * eu[bq] - num[bq] * eu[a];
        }
    }
    /* The row loop once for each count of faces, so that its loops over the faces unroll and
     * the faces stay in registers (the same expressions in the same order: the same values). */
    if (nf == 1) {
        box_rows(rr, rlo, rhi, j0, j1, 1, ax, num, sgn, eu, c1, body, uni, obj, out);
    } else if (nf == 2) {
        box_rows(rr, rlo, rhi, j0, j1, 2, ax, num, sgn, eu, c1, body, uni, obj, out);
    } else {
        box_rows(rr, rlo, rhi, j0, j1, 3, ax, num, sgn, eu, c1, body, uni, obj, out);
    }
}

/* Whether any part of robot rb can be on screen: the sphere around all its parts against the
 * pyramid from the optical centre through the image's border (which holds every pixel
 * centre's ray) and the near plane. A robot outside draws nothing, so skipping it changes no
 * pixel; the sphere's margin (1 mm) is far beyond the rounding of the silhouettes. */
static int robot_in_view(const simcam_pose_t *c, const render_robot_t *rb)
{
    double lo[3] = {DBL_MAX, DBL_MAX, DBL_MAX}, hi[3] = {-DBL_MAX, -DBL_MAX, -DBL_MAX};
    for (int k = 0; k < RENDER_ROBOT_PARTS; k++) {
        const render_box_t *b = &render_robot_parts[k];
        const double bl[3] = {b->x0, b->y0, b->z0}, bh[3] = {b->x1, b->y1, b->z1};
        for (int a = 0; a < 3; a++) {
            lo[a] = bl[a] < lo[a] ? bl[a] : lo[a];
            hi[a] = bh[a] > hi[a] ? bh[a] : hi[a];
        }
    }
    const double mx = 0.5 * (lo[0] + hi[0]), my = 0.5 * (lo[1] + hi[1]);
    const double rad = 0.5 * sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                  (hi[2] - lo[2]) * (hi[2] - lo[2])) +
                       1.0;
    const double ch = cos(rb->heading_rad), sh = sin(rb->heading_rad);
    const double q[3] = {rb->x_mm + ch * mx - sh * my - c->o[0], rb->y_mm + sh * mx + ch * my - c->o[1],
                         0.5 * (lo[2] + hi[2]) - c->o[2]};
    const double xc = q[0] * c->fwd[0] + q[1] * c->fwd[1] + q[2] * c->fwd[2];
    const double yc = q[0] * c->left[0] + q[1] * c->left[1] + q[2] * c->left[2];
    const double zc = q[0] * c->up[0] + q[1] * c->up[1] + q[2] * c->up[2];
    const double kx = c->cx / c->f_px, ky = c->cy / c->fy_px;
    /* Distances to the pyramid's four side planes (outward normals, unit length). */
    const double sx = sqrt(1.0 + kx * kx), sy = sqrt(1.0 + ky * ky);
    return xc + rad > RENDER_NEAR_MM && (fabs(yc) - kx * xc) / sx <= rad && (fabs(zc) - ky * xc) / sy <= rad;
}

RENDER_HOT static void draw_robot(const simcam_pose_t *c, const rays_t *rs, const render_robot_t *rb, int idx,
                                  render_image_t *out)
{
    robot_rays_t rr;
    rr.x_mm = rb->x_mm;
    rr.y_mm = rb->y_mm;
    rr.ch = cos(rb->heading_rad);
    rr.sh = sin(rb->heading_rad);
#ifdef BOX_RUN_AVX2
    rr.wide = __builtin_cpu_supports("avx2");
#else
    rr.wide = 0;
#endif
    const double ch = rr.ch, sh = rr.sh;
    const double ox = rs->o[0] - rb->x_mm, oy = rs->o[1] - rb->y_mm;
    const double o[3] = {ch * ox + sh * oy, -sh * ox + ch * oy, rs->o[2]};
    const double *src[3] = {rs->d00, rs->du, rs->dv};
    double *dst[3] = {rr.d00, rr.du, rr.dv};
    for (int k = 0; k < 3; k++) {
        rr.o[k] = o[k];
        dst[k][0] = ch * src[k][0] + sh * src[k][1];
        dst[k][1] = -sh * src[k][0] + ch * src[k][1];
        dst[k][2] = src[k][2];
    }
    const uint8_t uni = rb->team ? RMAT_BLUE : RMAT_RED;
    for (int part = 0; part < RENDER_ROBOT_PARTS; part++) {
        draw_box(c, &rr, &render_robot_parts[part], part == 0, uni, (uint8_t)(ROBJ_ROBOT0 + idx), out);
    }
}

#ifdef BALL_ROW_AVX2
/* The pixels i..i+3 of a row whose bits are set get depth (float) t, material byte k of mv and
 * object obj: plain stores when all four do, else one by one (the row's last columns may end
 * the image, so nothing past a lane not set is touched). */
__attribute__((target("avx2"))) static inline void put4(render_image_t *out, int p, int bits, __m256d t, uint32_t mv,
                                                        uint8_t obj)
{
    if (bits == 15) {
        const uint32_t vo = 0x01010101u * obj;
        _mm_storeu_ps(out->depth + p, _mm256_cvtpd_ps(t));
        memcpy(out->mat + p, &mv, sizeof mv);
        memcpy(out->obj + p, &vo, sizeof vo);
    } else if (bits != 0) {
        float tf[4];
        _mm_storeu_ps(tf, _mm256_cvtpd_ps(t));
        for (int k = 0; k < 4; k++) {
            if (bits & (1 << k)) {
                out->depth[p + k] = tf[k];
                out->mat[p + k] = (uint8_t)(mv >> (8 * k));
                out->obj[p + k] = obj;
            }
        }
    }
}

/* The depths of pixels p..p+n-1 (n <= 4) in double lanes, and the valid lanes' bits. */
__attribute__((target("avx2"))) static inline __m256d depth4(const render_image_t *out, int p, int n, int *valid)
{
    const __m128i lanes = _mm_cmplt_epi32(_mm_set_epi32(3, 2, 1, 0), _mm_set1_epi32(n));
    *valid = (1 << n) - 1;
    return _mm256_cvtps_pd(_mm_maskload_ps(out->depth + p, lanes));
}

/* draw_beacon's row j, columns i0..i1, four at a time where there is AVX2: per lane the plain
 * loop's IEEE operations in its order (a, bq, disc, t = (-bq - sqrt(disc)) / a, z), its tests
 * as the same ordered comparisons (a lane with a NaN fails the same ones as the plain loop),
 * and its bands (z against base and base + band), so the same bits (test_render_isa). */
__attribute__((noinline, target("avx2"))) static void
beacon_row_avx2(const rays_t *rs, double d[3], int j, int i0, int i1, double qx, double qy, double cq, double base,
                double top, double band_top, const uint8_t mats[3], uint8_t obj, render_image_t *out)
{
    /* Byte k all ones where bit k is set. */
    static const uint32_t byte_mask[16] = {0x00000000u, 0x000000ffu, 0x0000ff00u, 0x0000ffffu, 0x00ff0000u, 0x00ff00ffu,
                                           0x00ffff00u, 0x00ffffffu, 0xff000000u, 0xff0000ffu, 0xff00ff00u, 0xff00ffffu,
                                           0xffff0000u, 0xffff00ffu, 0xffffff00u, 0xffffffffu};
    const __m256d vqx = _mm256_set1_pd(qx), vqy = _mm256_set1_pd(qy), vcq = _mm256_set1_pd(cq);
    const __m256d zero = _mm256_setzero_pd(), sign = _mm256_set1_pd(-0.0), oz = _mm256_set1_pd(rs->o[2]);
    const __m256d vbase = _mm256_set1_pd(base), vtop = _mm256_set1_pd(top), vband = _mm256_set1_pd(band_top);
    const uint32_t white = 0x01010101u * mats[0], lower = 0x01010101u * mats[1], upper = 0x01010101u * mats[2];
    const __m256d du = ray_vec(rs->du);
    __m256d r = ray_vec(d);
    /* Four columns from i: full, all four in the row (a plain load), else the last one to three. */
#define BEACON_GROUP(FULL)                                                                                             \
    do {                                                                                                               \
        __m256d x, y, z;                                                                                               \
        rays4(&r, du, &x, &y, &z);                                                                                     \
        const int p = j * RENDER_W + i;                                                                                \
        int valid = 15;                                                                                                \
        const __m256d df = (FULL) ? _mm256_cvtps_pd(_mm_loadu_ps(out->depth + p))                                      \
                                  : depth4(out, p, i1 - i + 1, &valid);                                                \
        const __m256d a = _mm256_add_pd(_mm256_mul_pd(x, x), _mm256_mul_pd(y, y));                                     \
        const __m256d bq = _mm256_add_pd(_mm256_mul_pd(vqx, x), _mm256_mul_pd(vqy, y));                                \
        const __m256d disc = _mm256_sub_pd(_mm256_mul_pd(bq, bq), _mm256_mul_pd(a, vcq));                              \
        const __m256d t = _mm256_div_pd(_mm256_sub_pd(_mm256_xor_pd(bq, sign), _mm256_sqrt_pd(disc)), a);              \
        const __m256d h = _mm256_add_pd(oz, _mm256_mul_pd(t, z));                                                      \
        __m256d skip = _mm256_or_pd(_mm256_cmp_pd(a, zero, _CMP_LE_OQ), _mm256_cmp_pd(disc, zero, _CMP_LT_OQ));        \
        skip = _mm256_or_pd(skip,                                                                                      \
                            _mm256_or_pd(_mm256_cmp_pd(t, zero, _CMP_LE_OQ), _mm256_cmp_pd(h, zero, _CMP_LT_OQ)));     \
        skip = _mm256_or_pd(skip, _mm256_or_pd(_mm256_cmp_pd(h, vtop, _CMP_GT_OQ), _mm256_cmp_pd(t, df, _CMP_GE_OQ))); \
        const int bits = valid & ~_mm256_movemask_pd(skip);                                                            \
        if (bits != 0) {                                                                                               \
            const uint32_t w = byte_mask[_mm256_movemask_pd(_mm256_cmp_pd(h, vbase, _CMP_LT_OQ))];                     \
            const uint32_t l = byte_mask[_mm256_movemask_pd(_mm256_cmp_pd(h, vband, _CMP_LT_OQ))];                     \
            put4(out, p, bits, t, (white & w) | (lower & l & ~w) | (upper & ~l & ~w), obj);                            \
        }                                                                                                              \
    } while (0)
    int i = i0;
    for (; i + 3 <= i1; i += 4) {
        BEACON_GROUP(1);
    }
    if (i <= i1) {
        BEACON_GROUP(0);
    }
#undef BEACON_GROUP
}

/* draw_goal's wall row j, columns i0..i1, four at a time where there is AVX2: per lane the plain
 * loop's operations (den, t = tn / den, sp, z) and its tests as the same ordered comparisons. */
__attribute__((noinline, target("avx2"))) static void goal_row_avx2(const rays_t *rs, double d[3], int j, int i0,
                                                                    int i1, double ex, double ey, double wx, double wy,
                                                                    double height, uint8_t mat, uint8_t obj,
                                                                    render_image_t *out)
{
    const __m256d nex = _mm256_set1_pd(-ex), ney = _mm256_set1_pd(-ey), nwx = _mm256_set1_pd(-wx),
                  nwy = _mm256_set1_pd(-wy);
    const __m256d tn = _mm256_set1_pd(-wx * (-ey) + wy * (-ex)), oz = _mm256_set1_pd(rs->o[2]);
    const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0), tiny = _mm256_set1_pd(1e-12);
    const __m256d vh = _mm256_set1_pd(height), sign = _mm256_set1_pd(-0.0);
    const uint32_t mv = 0x01010101u * mat;
    const __m256d du = ray_vec(rs->du);
    __m256d r = ray_vec(d);
    /* Four columns from i: full, all four in the row (a plain load), else the last one to three. */
#define GOAL_GROUP(FULL)                                                                                             \
    do {                                                                                                             \
        __m256d x, y, z;                                                                                             \
        rays4(&r, du, &x, &y, &z);                                                                                   \
        const int p = j * RENDER_W + i;                                                                              \
        int valid = 15;                                                                                              \
        const __m256d df = (FULL) ? _mm256_cvtps_pd(_mm_loadu_ps(out->depth + p))                                    \
                                  : depth4(out, p, i1 - i + 1, &valid);                                              \
        const __m256d den = _mm256_sub_pd(_mm256_mul_pd(x, ney), _mm256_mul_pd(y, nex));                             \
        const __m256d t = _mm256_div_pd(tn, den);                                                                    \
        const __m256d sp = _mm256_div_pd(_mm256_sub_pd(_mm256_mul_pd(x, nwy), _mm256_mul_pd(y, nwx)), den);          \
        const __m256d h = _mm256_add_pd(oz, _mm256_mul_pd(t, z));                                                    \
        __m256d skip = _mm256_cmp_pd(_mm256_andnot_pd(sign, den), tiny, _CMP_LT_OQ);                                 \
        skip = _mm256_or_pd(skip,                                                                                    \
                            _mm256_or_pd(_mm256_cmp_pd(t, zero, _CMP_LE_OQ), _mm256_cmp_pd(sp, zero, _CMP_LT_OQ)));  \
        skip = _mm256_or_pd(skip,                                                                                    \
                            _mm256_or_pd(_mm256_cmp_pd(sp, one, _CMP_GT_OQ), _mm256_cmp_pd(h, zero, _CMP_LT_OQ)));   \
        skip = _mm256_or_pd(skip, _mm256_or_pd(_mm256_cmp_pd(h, vh, _CMP_GT_OQ), _mm256_cmp_pd(t, df, _CMP_GE_OQ))); \
        put4(out, p, valid & ~_mm256_movemask_pd(skip), t, mv, obj);                                                 \
    } while (0)
    int i = i0;
    for (; i + 3 <= i1; i += 4) {
        GOAL_GROUP(1);
    }
    if (i <= i1) {
        GOAL_GROUP(0);
    }
#undef GOAL_GROUP
}
#endif

/* A beacon band's material. */
static uint8_t beacon_mat(uint8_t cls)
{
    return cls == FIELD_CLASS_PINK     ? RMAT_PINK
           : cls == FIELD_CLASS_CYAN   ? RMAT_BEACON_CYAN
           : cls == FIELD_CLASS_YELLOW ? RMAT_BEACON_YELLOW
                                       : RMAT_BEACON_WHITE;
}

RENDER_HOT static void draw_beacon(const simcam_pose_t *c, const rays_t *rs, const field_beacon_t *b, int idx,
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
    const uint8_t mats[3] = {RMAT_BEACON_WHITE, beacon_mat(b->lower), beacon_mat(b->upper)};
#ifdef BALL_ROW_AVX2
    const int wide = __builtin_cpu_supports("avx2");
#endif
    for (int j = rc.j0; j <= rc.j1; j++) {
        double d[3];
        pixel_ray(rs, rc.i0, j, d);
#ifdef BALL_ROW_AVX2
        if (wide) {
            beacon_row_avx2(rs, d, j, rc.i0, rc.i1, qx, qy, cq, b->base_mm, top, b->base_mm + b->band_mm, mats,
                            (uint8_t)(ROBJ_BEACON0 + idx), out);
            continue;
        }
#endif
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
            const uint8_t mat = z < b->base_mm ? mats[0] : (z < b->base_mm + b->band_mm ? mats[1] : mats[2]);
            put(out, p, t, mat, (uint8_t)(ROBJ_BEACON0 + idx));
        }
    }
}

/* A goal's three walls: vertical rectangles seen from both sides. */
RENDER_HOT static void draw_goal(const render_t *r, const simcam_pose_t *c, const rays_t *rs, int gi,
                                 render_image_t *out)
{
    const field_goal_t *g = &r->field->goals[gi];
    const double sx = g->end_x_mm > 0 ? 1.0 : -1.0;
    const double x0 = g->end_x_mm, x1 = g->end_x_mm + sx * g->depth_mm, hw = g->width_mm / 2.0;
    const double segs[3][4] = {{x0, hw, x1, hw}, {x1, hw, x1, -hw}, {x1, -hw, x0, -hw}};
    const uint8_t mat = g->color == FIELD_CLASS_CYAN ? RMAT_GOAL_CYAN : RMAT_GOAL_YELLOW;
#ifdef BALL_ROW_AVX2
    const int wide = __builtin_cpu_supports("avx2");
#endif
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
#ifdef BALL_ROW_AVX2
            if (wide) {
                goal_row_avx2(rs, d, j, rc.i0, rc.i1, ex, ey, wx, wy, g->height_mm, mat, (uint8_t)(ROBJ_GOAL0 + gi),
                              out);
                continue;
            }
#endif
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
                put(out, p, t, mat, (uint8_t)(ROBJ_GOAL0 + gi));
            }
        }
    }
}

#define BLUR_PS_LEN (RENDER_W + 8)
#if defined(__clang__)
/* clang (the fuzz build, tools/check/fuzz_files.mk) has no __builtin_shuffle: the same
 * prefix sums, one pixel at a time (integers, so the same values). */
static void blur_prefix(const uint8_t *px, uint16_t *ps)
{
    uint16_t sum = 0;
    ps[7] = 0;
    for (int c = 0; c < RENDER_W; c++) {
        sum = (uint16_t)(sum + px[c]);
        ps[8 + c] = sum;
    }
}
#else
/* Eight 16-bit lanes (GCC vector extensions: exact integer lanes, lowered to SSE2 on x86 and
 * to scalar code where there are no vectors). */
typedef uint16_t blur_v8_t __attribute__((vector_size(16)));
typedef int16_t blur_m8_t __attribute__((vector_size(16)));
typedef uint8_t blur_b16_t __attribute__((vector_size(16)));
typedef int8_t blur_mb16_t __attribute__((vector_size(16)));

/* Bytes 0-7 (lo) or 8-15 of b widened to 16-bit lanes: interleaved with zero bytes (punpcklbw,
 * punpckhbw), the zero byte on the side that makes each pair the byte's value in this byte
 * order. */
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
#define BLUR_WIDEN_LO                                          \
    {                                                          \
        16, 0, 17, 1, 18, 2, 19, 3, 20, 4, 21, 5, 22, 6, 23, 7 \
    }
#define BLUR_WIDEN_HI                                                \
    {                                                                \
        24, 8, 25, 9, 26, 10, 27, 11, 28, 12, 29, 13, 30, 14, 31, 15 \
    }
#else
#define BLUR_WIDEN_LO                                          \
    {                                                          \
        0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23 \
    }
#define BLUR_WIDEN_HI                                                \
    {                                                                \
        8, 24, 9, 25, 10, 26, 11, 27, 12, 28, 13, 29, 14, 30, 15, 31 \
    }
#endif

static blur_v8_t blur_widen(blur_b16_t b, blur_mb16_t mask)
{
    const blur_b16_t z = {0};
    const blur_b16_t w = __builtin_shuffle(b, z, mask);
    blur_v8_t v;
    memcpy(&v, &w, sizeof v);
    return v;
}

/* Prefix sums of eight lanes within the register: three shifted adds (pslldq). */
static blur_v8_t blur_scan8(blur_v8_t v)
{
    const blur_v8_t z = {0};
    v += __builtin_shuffle(z, v, (blur_m8_t){0, 8, 9, 10, 11, 12, 13, 14});
    v += __builtin_shuffle(z, v, (blur_m8_t){0, 0, 8, 9, 10, 11, 12, 13});
    v += __builtin_shuffle(z, v, (blur_m8_t){0, 0, 0, 0, 8, 9, 10, 11});
    return v;
}

/* Inclusive prefix sums of a row, ps[8 + k] = px[0] + ... + px[k] (< 2^16: W x 255), ps[7] = 0:
 * per eight pixels a scan in the register plus the carry of the previous eight (the serial
 * chain is one add and one broadcast per eight pixels). */
static void blur_prefix(const uint8_t *px, uint16_t *ps)
{
    static_assert(RENDER_W % 16 == 0, "whole vectors");
    const blur_m8_t last = {7, 7, 7, 7, 7, 7, 7, 7};
    blur_v8_t carry = {0};
    ps[7] = 0;
    for (int c = 0; c < RENDER_W; c += 16) {
        blur_b16_t b;
        memcpy(&b, px + c, sizeof b);
        blur_v8_t lo = blur_scan8(blur_widen(b, (blur_mb16_t)BLUR_WIDEN_LO));
        blur_v8_t hi = blur_scan8(blur_widen(b, (blur_mb16_t)BLUR_WIDEN_HI));
        lo += carry;
        hi += __builtin_shuffle(lo, last);
        carry = __builtin_shuffle(hi, last);
        memcpy(ps + 8 + c, &lo, sizeof lo);
        memcpy(ps + 16 + c, &hi, sizeof hi);
    }
}

#endif

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(RENDER_NO_CLONES)
#define BLUR_PREFIX_AVX2 1
/* The same prefix sums sixteen lanes at a time where there is AVX2: the scan within each 128-bit
 * half, then the low half's total added to the high half, then the carry (integers mod 2^16
 * that never wrap: the same values in any order). */
__attribute__((target("avx2"))) static inline void blur_prefix_avx2(const uint8_t *px, uint16_t *ps)
{
    const __m256i w7 = _mm256_set1_epi16(0x0f0e); /* bytes 14, 15: each half's lane 7 */
    __m256i carry = _mm256_setzero_si256();
    ps[7] = 0;
    for (int c = 0; c < RENDER_W; c += 16) {
        __m256i v = _mm256_cvtepu8_epi16(_mm_loadu_si128((const __m128i *)(const void *)(px + c)));
        v = _mm256_add_epi16(v, _mm256_slli_si256(v, 2));
        v = _mm256_add_epi16(v, _mm256_slli_si256(v, 4));
        v = _mm256_add_epi16(v, _mm256_slli_si256(v, 8));
        const __m256i low_total = _mm256_permute2x128_si256(_mm256_shuffle_epi8(v, w7), v, 0x08); /* 0 | low's */
        v = _mm256_add_epi16(v, _mm256_add_epi16(low_total, carry));
        carry = _mm256_permute4x64_epi64(_mm256_shuffle_epi8(v, w7), 0xff);
        _mm256_storeu_si256((__m256i *)(void *)(ps + 8 + c), v);
    }
}
#endif

/* px[k] = (hi[k] - lo[k] + n/2) / n for k < len: window sums are differences of prefix sums. */
static inline __attribute__((always_inline)) void blur_div(uint8_t *restrict px, const uint16_t *restrict hi,
                                                           const uint16_t *restrict lo, int len, box_div_t dv, int s)
{
    for (int k = 0; k < len; k++) {
        px[k] = box_div(dv, (uint16_t)(hi[k] - lo[k]), s);
    }
}

/* The same with the shift as a constant in each call (gcc specialises blur_div per s). */
#ifdef BLUR_PREFIX_AVX2
/* blur_div 32 pixels a step where there is AVX2, the last step ending at len and overlapping the
 * one before (len >= 32; a pixel written twice gets the same value, as the sums are read from hi
 * and lo, not px): per 16-bit lane box_div's operations (the sum plus half and the shift by 2
 * mod 2^16, the high half of the product, the shift by s), then the low bytes. */
__attribute__((target("avx2"))) static inline __m256i blur_div16(const uint16_t *hi, const uint16_t *lo, __m256i half,
                                                                 __m256i m, __m128i s, __m256i low8)
{
    const __m256i sum = _mm256_sub_epi16(_mm256_loadu_si256((const __m256i *)(const void *)hi),
                                         _mm256_loadu_si256((const __m256i *)(const void *)lo));
    const __m256i y4 = _mm256_slli_epi16(_mm256_add_epi16(sum, half), 2);
    return _mm256_and_si256(_mm256_srl_epi16(_mm256_mulhi_epu16(y4, m), s), low8);
}

__attribute__((target("avx2"))) static inline void blur_div_avx2(uint8_t *px, const uint16_t *hi, const uint16_t *lo,
                                                                 int len, box_div_t dv)
{
    const __m256i half = _mm256_set1_epi16((short)dv.half), m = _mm256_set1_epi16((short)dv.m);
    const __m256i low8 = _mm256_set1_epi16(0xff);
    const __m128i s = _mm_cvtsi32_si128(dv.shift);
    for (int k = 0;; k += 32) {
        const int at = k + 32 <= len ? k : len - 32;
        const __m256i q0 = blur_div16(hi + at, lo + at, half, m, s, low8);
        const __m256i q1 = blur_div16(hi + at + 16, lo + at + 16, half, m, s, low8);
        const __m256i b = _mm256_permute4x64_epi64(_mm256_packus_epi16(q0, q1), 0xd8);
        _mm256_storeu_si256((__m256i *)(void *)(px + at), b);
        if (at != k || k + 32 == len) {
            break;
        }
    }
}
#endif

static inline __attribute__((always_inline)) void blur_div_line(uint8_t *px, const uint16_t *hi, const uint16_t *lo,
                                                                int len, box_div_t dv, int wide)
{
#ifdef BLUR_PREFIX_AVX2
    if (wide && len >= 32) {
        blur_div_avx2(px, hi, lo, len, dv);
        return;
    }
#else
    (void)wide;
#endif
    switch (dv.shift) { /* n in [2, 40]: s in [1, 6] */
    case 1:
        blur_div(px, hi, lo, len, dv, 1);
        break;
    case 2:
        blur_div(px, hi, lo, len, dv, 2);
        break;
    case 3:
        blur_div(px, hi, lo, len, dv, 3);
        break;
    case 4:
        blur_div(px, hi, lo, len, dv, 4);
        break;
    case 5:
        blur_div(px, hi, lo, len, dv, 5);
        break;
    default:
        blur_div(px, hi, lo, len, dv, 6);
        break;
    }
}

RENDER_HOT static void blur_rows(uint8_t *plane, box_div_t dv)
{
    const int n = dv.n, h = n / 2;
    static_assert(40 * 255 + 20 < 16384, "window sums of n <= 40 fit box_div");
    static_assert(RENDER_W * 255 <= 65535, "row prefix sums fit 16 bits");
    const int head = n - 1 - h < RENDER_W - h ? n - 1 - h : RENDER_W - h;
    uint32_t hm[40], hh[40];
    for (int at = 0; at < head; at++) {
        hm[at] = box_head_m(at + h + 1);
        hh[at] = (uint32_t)(at + h + 1) / 2u;
    }
    const int a0 = n - 1 - h; /* the first pixel with a full window */
#ifdef BLUR_PREFIX_AVX2
    const int wide = __builtin_cpu_supports("avx2");
#else
    const int wide = 0;
#endif
    for (int j = 0; j < RENDER_H; j++) {
        uint8_t *const px = plane + j * RENDER_W;
        uint16_t ps[BLUR_PS_LEN] __attribute__((aligned(16)));
#ifdef BLUR_PREFIX_AVX2
        if (wide) {
            blur_prefix_avx2(px, ps);
        } else
#endif
        {
            blur_prefix(px, ps);
        }
        /* Pixel at takes the window [at + h + 1 - n, at + h]: ps[8 + at + h] - ps[8 + at + h - n]. */
        if (a0 < RENDER_W - h) {
            blur_div_line(px + a0, ps + 8 + a0 + h, ps + 8 + a0 + h - n, RENDER_W - h - a0, dv, wide);
        }
        const uint16_t *restrict pe = ps + 8 + h;
        for (int at = 0; at < head; at++) {
            px[at] = (uint8_t)(((pe[at] + hh[at]) * hm[at]) >> BLUR_HEAD_L);
        }
    }
}

/* The same down the columns, all columns of a row at once: the prefix sums of the rows so
 * far, ps[k] = rows 0 .. k - 1, in a ring of BLUR_RING rows (it stays in L1); row at is done as
 * soon as ps[at + h + 1] is, and the rows after it, which later sums read, are still intact. */
#define BLUR_RING 64 /* a power of two > 40 + 1 */
RENDER_HOT static void blur_cols(uint8_t *plane, box_div_t dv)
{
    const int n = dv.n, h = n / 2;
    static_assert(RENDER_H * 255 <= 65535, "column prefix sums fit 16 bits");
    static uint16_t const zero[RENDER_W];
    uint16_t ring[BLUR_RING][RENDER_W];
    memset(ring[0], 0, sizeof ring[0]);
#ifdef BLUR_PREFIX_AVX2
    const int wide = __builtin_cpu_supports("avx2");
#else
    const int wide = 0;
#endif
    for (int k = 0; k < RENDER_H; k++) {
        const uint8_t *px = plane + k * RENDER_W;
        const uint16_t *restrict prev = ring[k & (BLUR_RING - 1)];
        uint16_t *restrict cur = ring[(k + 1) & (BLUR_RING - 1)];
        for (int c = 0; c < RENDER_W; c++) {
            cur[c] = (uint16_t)(prev[c] + px[c]);
        }
        const int at = k - h; /* ps[at + h + 1] = cur */
        if (at < 0 || at >= RENDER_H - h) {
            continue;
        }
        if (at < n - 1 - h) {
            blur_div_line(plane + at * RENDER_W, cur, zero, RENDER_W, box_div_init(at + h + 1), wide);
        } else {
            blur_div_line(plane + at * RENDER_W, cur, ring[(k + 1 - n) & (BLUR_RING - 1)], RENDER_W, dv, wide);
        }
    }
}

static int16_t clamp_i16(int16_t v, int16_t lo, int16_t hi) { return v < lo ? lo : (v > hi ? hi : v); }

/* Each pixel's material YUV and class from its material: 16 pixels per byte shuffle (pshufb)
 * of a 16-entry table, where the processor has one (SSSE3), else a table load per pixel and
 * plane; the same bytes either way (the test of the baseline build takes the table loads). */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(RENDER_NO_SSSE3)
typedef uint8_t lut_v16_t __attribute__((vector_size(16)));
static_assert(RMAT_COUNT <= 16 && RENDER_PIXELS % 16 == 0, "one shuffle per 16 pixels");
/* One body for the SSSE3 and the AVX2 build (whose three-operand forms need no copies). */
#define MAT_PLANES_BODY                                                         \
    lut_v16_t t[4];                                                             \
    memcpy(t, r->mat_lut, sizeof t);                                            \
    for (int i = 0; i < RENDER_PIXELS; i += 16) {                               \
        lut_v16_t m, c;                                                         \
        memcpy(&m, out->mat + i, sizeof m); /* material < 16: no index wraps */ \
        c = __builtin_shuffle(t[0], m);                                         \
        memcpy(out->y + i, &c, sizeof c);                                       \
        c = __builtin_shuffle(t[1], m);                                         \
        memcpy(out->u + i, &c, sizeof c);                                       \
        c = __builtin_shuffle(t[2], m);                                         \
        memcpy(out->v + i, &c, sizeof c);                                       \
        c = __builtin_shuffle(t[3], m);                                         \
        memcpy(out->cls + i, &c, sizeof c);                                     \
    }
__attribute__((noinline, target("ssse3"))) static void mat_planes_ssse3(const render_t *r, render_image_t *out)
{
    MAT_PLANES_BODY
}
__attribute__((noinline, target("avx2"))) static void mat_planes_avx2(const render_t *r, render_image_t *out)
{
    MAT_PLANES_BODY
}
#undef MAT_PLANES_BODY
#endif

static void mat_planes(const render_t *r, render_image_t *out)
{
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(RENDER_NO_SSSE3)
    if (__builtin_cpu_supports("avx2")) {
        mat_planes_avx2(r, out);
        return;
    }
    if (__builtin_cpu_supports("ssse3")) {
        mat_planes_ssse3(r, out);
        return;
    }
#endif
    for (int i = 0; i < RENDER_PIXELS; i++) {
        const int m = out->mat[i] & 15;
        out->y[i] = r->mat_lut[0][m];
        out->u[i] = r->mat_lut[1][m];
        out->v[i] = r->mat_lut[2][m];
        out->cls[i] = r->mat_lut[3][m];
    }
}

/* One row's YUV from its gains and noise (the arguments' restrict lets the loop run without
 * gcc's run-time checks that the planes and tables do not overlap). */
static inline __attribute__((always_inline)) void shade_row(uint8_t *restrict py, uint8_t *restrict pu,
                                                            uint8_t *restrict pv, const int16_t *restrict gq,
                                                            const int16_t *restrict ny, const uint16_t *restrict nu,
                                                            const uint16_t *restrict nv)
{
    for (int i = 0; i < RENDER_W; i++) {
        /* Y = (y gq + ny + 128) >> 8 and U, V = 128 + ((c (128 + (gq >> 1)) + n + 128) >> 8),
         * c = u - 128, in 16-bit lanes (SSE2 has no 32-bit multiply or min / max): a product
         * P = a b of 16-bit a = 256 y (or 256 c) and b = gq (or 128 + (gq >> 1)) is
         * 256 (y b) (or 256 (c b)), so its high half (pmulhuw, pmulhw) is floor(y b / 256)
         * and its low half over 256 (pmullw, psrlw) is y b mod 256; the floor of the whole
         * over 256 then is the high half plus (low + n + 128) >> 8, which fits 16 bits
         * (|n| <= RENDER_NOISE_MAX; the tables hold n + 128). 256 c = 256 u - 32768 fits
         * (c in [-128, 127]; it is (u ^ 128) << 8 taken as signed), gq <= 512 and
         * 128 + (gq >> 1) <= 384. Clamped in 16 bits (pminsw, pmaxsw): Y in [-128, 638],
         * U, V in [-192, 446] before. The chroma's 128 comes with its noise: the table holds
         * 32768 + n, so the sum s + 32768 (s = low + n, in [-31872, 32383]) is in [0, 65535] and
         * its logical shift is (s >> 8) + 128. */
        const uint16_t gy = (uint16_t)gq[i];
        const int16_t gc = (int16_t)(128 + (gq[i] >> 1));
        const uint16_t y8 = (uint16_t)(py[i] << 8);
        const int16_t u8 = (int16_t)(uint16_t)((pu[i] ^ 0x80) << 8), v8 = (int16_t)(uint16_t)((pv[i] ^ 0x80) << 8);
        const uint16_t yhi = (uint16_t)(((uint32_t)y8 * gy) >> 16);
        const int16_t uhi = (int16_t)(((int32_t)u8 * gc) >> 16), vhi = (int16_t)(((int32_t)v8 * gc) >> 16);
        const uint16_t ylo = (uint16_t)((uint16_t)(y8 * gy) >> 8);
        const uint16_t ulo = (uint16_t)((uint16_t)(u8 * gc) >> 8), vlo = (uint16_t)((uint16_t)(v8 * gc) >> 8);
        const int16_t yv = (int16_t)(yhi + ((int16_t)(ylo + ny[i]) >> 8));
        const int16_t uv = (int16_t)(uhi + ((uint16_t)(ulo + nu[i]) >> 8));
        const int16_t vv = (int16_t)(vhi + ((uint16_t)(vlo + nv[i]) >> 8));
        py[i] = (uint8_t)clamp_i16(yv, 0, 255);
        pu[i] = (uint8_t)clamp_i16(uv, 0, 255);
        pv[i] = (uint8_t)clamp_i16(vv, 0, 255);
    }
}

/* Shading: the planes hold each pixel's material YUV; it becomes colour x illumination
 * (brighter towards +x, the lamps' side) x vignetting, plus noise: each row reads the Q8
 * noise tables from three offsets drawn from a xorshift stream seeded per frame (so the
 * noise depends on the seed alone). Both loops are branch-free and vectorise. */
RENDER_HOT static void shade(const render_t *r, const rays_t *rs, uint64_t noise_seed, render_image_t *out)
{
    uint64_t x = noise_seed * 0x9e3779b97f4a7c15ull + 0x632be59bd9b4e019ull;
    /* cppcheck-suppress knownConditionTrueFalse ; false report: one seed gives x == 0 (xorshift's stuck state) */
    x = x == 0 ? 1 : x;
    const float L2 = (float)(r->field->length_mm / 2.0);
    const float g = (float)(r->params.illum_gradient / (r->field->length_mm / 2.0));
    const float ox = (float)rs->o[0], dux = (float)rs->du[0];
    float fdu[RENDER_W]; /* i dux, the same for every row (rounded once, as per row before) */
    for (int i = 0; i < RENDER_W; i++) {
        fdu[i] = (float)i * dux;
    }
    for (int j = 0; j < RENDER_H; j++) {
        const int row = j * RENDER_W;
        const float dx0 = (float)(rs->d00[0] + j * rs->dv[0]);
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        const int16_t *restrict ny = r->noise_y + (x & (RENDER_NOISE_N - 1));
        const uint16_t *restrict nu = r->noise_c + ((x >> 16) & (RENDER_NOISE_N - 1));
        const uint16_t *restrict nv = r->noise_c + ((x >> 32) & (RENDER_NOISE_N - 1));
        const float *restrict vig = r->vignette_gain + row;
        const float *restrict dep = out->depth + row;
        int16_t gq[RENDER_W]; /* Q8 gains, 16 bits like the rest of the shading below */
        for (int i = 0; i < RENDER_W; i++) {
            /* hx = clamp(hit x, -L2, L2), 0 for the hall (depth FLT_MAX); floats here are never
             * NaN (gcc -O3 turns these selects into minps, maxps, cmpltps + andps). */
            float hx = ox + dep[i] * (dx0 + fdu[i]);
            hx = hx < L2 ? hx : L2;
            hx = hx > -L2 ? hx : -L2;
            hx = dep[i] < FLT_MAX ? hx : 0.0f;
            /* Q8 gain (1 + g hx) vig (the table holds vig x 256): in [0, 512] (to a few ulp,
             * which the truncation drops) as render_init bounds the parameters:
             * |g hx| <= |illum_gradient| <= 1, 0 < vig <= 1; so no clamp. */
            gq[i] = (int16_t)(int32_t)((1.0f + g * hx) * vig[i]);
        }
        shade_row(out->y + row, out->u + row, out->v + row, gq, ny, nu, nv);
    }
}

/* The same shading with the material planes folded in, where the processor has AVX2: per 16
 * pixels the material's YUV comes from a byte shuffle of the material plane straight into the
 * 16-bit lanes the shading works in (so Y, U, V are not written and read back), and the final
 * bytes are packed with unsigned saturation (packuswb), which is the clamp to [0, 255] of the
 * 16-bit values. The same operations as mat_planes and shade above, on the same values: the same
 * bytes (tests/sim/test_render_isa.c compares it with the plain C of the baseline build). */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(RENDER_NO_SSSE3)
#define RENDER_SHADE_AVX2 1

/* Y and U, V (signed, x 256) of 16 pixels from their material bytes: the word (m << 8) | 0x80
 * shuffles to (table[m] << 8) (a control byte with its top bit set gives a zero byte). */
#define SHADE_LUT16(lut, ctl) _mm256_shuffle_epi8((lut), (ctl))

typedef struct {
    __m256i luty, lutu, lutv, c128; /* c128: also the control's low byte 0x80 */
    __m256 dx0, ox, l2, nl2, fmax, one, g;
} shade_avx2_k_t;

__attribute__((target("avx2"), always_inline)) static inline void
shade16_avx2(const shade_avx2_k_t *k, const uint8_t *mat, const float *dep, const float *fdu, const float *vig,
             const int16_t *ny, const uint16_t *nu, const uint16_t *nv, __m256i *yv, __m256i *uv, __m256i *vv)
{
    __m256i gq32[2];
    for (int h = 0; h < 2; h++) {
        const __m256 d = _mm256_loadu_ps(dep + 8 * h);
        __m256 hx = _mm256_add_ps(k->ox, _mm256_mul_ps(d, _mm256_add_ps(k->dx0, _mm256_loadu_ps(fdu + 8 * h))));
        hx = _mm256_min_ps(hx, k->l2);  /* hx < L2 ? hx : L2 */
        hx = _mm256_max_ps(hx, k->nl2); /* hx > -L2 ? hx : -L2 */
        hx = _mm256_and_ps(_mm256_cmp_ps(d, k->fmax, _CMP_LT_OQ), hx);
        const __m256 gain = _mm256_mul_ps(_mm256_add_ps(k->one, _mm256_mul_ps(k->g, hx)), _mm256_loadu_ps(vig + 8 * h));
        gq32[h] = _mm256_cvttps_epi32(gain);
    }
    /* In [0, 512]: the signed pack saturates nothing; it interleaves the 128-bit halves. */
    const __m256i gq = _mm256_permute4x64_epi64(_mm256_packs_epi32(gq32[0], gq32[1]), 0xd8);
    const __m256i gc = _mm256_add_epi16(k->c128, _mm256_srai_epi16(gq, 1));
    const __m256i m = _mm256_cvtepu8_epi16(_mm_loadu_si128((const __m128i *)(const void *)mat));
    const __m256i ctl = _mm256_or_si256(_mm256_slli_epi16(m, 8), k->c128);
    const __m256i y8 = SHADE_LUT16(k->luty, ctl), u8 = SHADE_LUT16(k->lutu, ctl), v8 = SHADE_LUT16(k->lutv, ctl);
    const __m256i yhi = _mm256_mulhi_epu16(y8, gq), ylo = _mm256_srli_epi16(_mm256_mullo_epi16(y8, gq), 8);
    const __m256i uhi = _mm256_mulhi_epi16(u8, gc), ulo = _mm256_srli_epi16(_mm256_mullo_epi16(u8, gc), 8);
    const __m256i vhi = _mm256_mulhi_epi16(v8, gc), vlo = _mm256_srli_epi16(_mm256_mullo_epi16(v8, gc), 8);
    const __m256i nyv = _mm256_loadu_si256((const __m256i *)(const void *)ny);
    const __m256i nuv = _mm256_loadu_si256((const __m256i *)(const void *)nu);
    const __m256i nvv = _mm256_loadu_si256((const __m256i *)(const void *)nv);
    *yv = _mm256_add_epi16(yhi, _mm256_srai_epi16(_mm256_add_epi16(ylo, nyv), 8));
    *uv = _mm256_add_epi16(uhi, _mm256_srli_epi16(_mm256_add_epi16(ulo, nuv), 8)); /* the 128 in nu, see shade_row */
    *vv = _mm256_add_epi16(vhi, _mm256_srli_epi16(_mm256_add_epi16(vlo, nvv), 8));
}

/* 32 pixels' words (two vectors of 16, in order) to bytes, clamped: the pack works per 128-bit
 * half, the permutation puts the quarters back in order. */
__attribute__((target("avx2"), always_inline)) static inline void shade_store32(uint8_t *p, __m256i a, __m256i b)
{
    _mm256_storeu_si256((__m256i *)(void *)p, _mm256_permute4x64_epi64(_mm256_packus_epi16(a, b), 0xd8));
}

__attribute__((target("avx2"), always_inline)) static inline void shade_store16(uint8_t *p, __m256i a)
{
    _mm_storeu_si128((__m128i *)(void *)p, _mm_packus_epi16(_mm256_castsi256_si128(a), _mm256_extracti128_si256(a, 1)));
}

__attribute__((noinline, target("avx2"))) static void shade_avx2(const render_t *r, const rays_t *rs,
                                                                 uint64_t noise_seed, render_image_t *out)
{
    static_assert(RENDER_W % 32 == 16, "rows of whole 32-pixel blocks and one of 16");
    uint64_t x = noise_seed * 0x9e3779b97f4a7c15ull + 0x632be59bd9b4e019ull;
    x = x == 0 ? 1 : x;
    const float L2 = (float)(r->field->length_mm / 2.0);
    const float g = (float)(r->params.illum_gradient / (r->field->length_mm / 2.0));
    const float ox = (float)rs->o[0], dux = (float)rs->du[0];
    float fdu[RENDER_W];
    for (int i = 0; i < RENDER_W; i++) {
        fdu[i] = (float)i * dux;
    }
    shade_avx2_k_t k;
    const __m128i t80 = _mm_set1_epi8((char)0x80);
    const __m128i ly = _mm_loadu_si128((const __m128i *)(const void *)r->mat_lut[0]);
    const __m128i lu = _mm_xor_si128(_mm_loadu_si128((const __m128i *)(const void *)r->mat_lut[1]), t80);
    const __m128i lv = _mm_xor_si128(_mm_loadu_si128((const __m128i *)(const void *)r->mat_lut[2]), t80);
    const __m256i lc = _mm256_broadcastsi128_si256(_mm_loadu_si128((const __m128i *)(const void *)r->mat_lut[3]));
    k.luty = _mm256_broadcastsi128_si256(ly);
    k.lutu = _mm256_broadcastsi128_si256(lu);
    k.lutv = _mm256_broadcastsi128_si256(lv);
    k.c128 = _mm256_set1_epi16(128);
    k.ox = _mm256_set1_ps(ox);
    k.l2 = _mm256_set1_ps(L2);
    k.nl2 = _mm256_set1_ps(-L2);
    k.fmax = _mm256_set1_ps(FLT_MAX);
    k.one = _mm256_set1_ps(1.0f);
    k.g = _mm256_set1_ps(g);
    for (int j = 0; j < RENDER_H; j++) {
        const int row = j * RENDER_W;
        k.dx0 = _mm256_set1_ps((float)(rs->d00[0] + j * rs->dv[0]));
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        const int16_t *ny = r->noise_y + (x & (RENDER_NOISE_N - 1));
        const uint16_t *nu = r->noise_c + ((x >> 16) & (RENDER_NOISE_N - 1));
        const uint16_t *nv = r->noise_c + ((x >> 32) & (RENDER_NOISE_N - 1));
        const uint8_t *mat = out->mat + row;
        const float *dep = out->depth + row, *vig = r->vignette_gain + row;
        uint8_t *py = out->y + row, *pu = out->u + row, *pv = out->v + row, *pc = out->cls + row;
        int i = 0;
        for (; i + 32 <= RENDER_W; i += 32) {
            __m256i y0, u0, v0, y1, u1, v1;
            shade16_avx2(&k, mat + i, dep + i, fdu + i, vig + i, ny + i, nu + i, nv + i, &y0, &u0, &v0);
            shade16_avx2(&k, mat + i + 16, dep + i + 16, fdu + i + 16, vig + i + 16, ny + i + 16, nu + i + 16,
                         nv + i + 16, &y1, &u1, &v1);
            shade_store32(py + i, y0, y1);
            shade_store32(pu + i, u0, u1);
            shade_store32(pv + i, v0, v1);
            const __m256i m = _mm256_loadu_si256((const __m256i *)(const void *)(mat + i));
            _mm256_storeu_si256((__m256i *)(void *)(pc + i), _mm256_shuffle_epi8(lc, m));
        }
        __m256i y0, u0, v0;
        shade16_avx2(&k, mat + i, dep + i, fdu + i, vig + i, ny + i, nu + i, nv + i, &y0, &u0, &v0);
        shade_store16(py + i, y0);
        shade_store16(pu + i, u0);
        shade_store16(pv + i, v0);
        const __m128i m = _mm_loadu_si128((const __m128i *)(const void *)(mat + i));
        _mm_storeu_si128((__m128i *)(void *)(pc + i), _mm_shuffle_epi8(_mm256_castsi256_si128(lc), m));
    }
}
#undef SHADE_LUT16
#endif

void render_frame(const render_t *r, const render_scene_t *s, int self, const simcam_pose_t *cam,
                  const double head_rate[2], uint64_t noise_seed, render_image_t *out)
{
    rays_t rs;
    rays_setup(cam, &rs);
    background(r, cam, &rs, out);
    for (int g = 0; g < FIELD_GOAL_COUNT; g++) {
        draw_goal(r, cam, &rs, g, out);
    }
    for (int b = 0; b < r->field->beacon_count; b++) {
        draw_beacon(cam, &rs, &r->field->beacons[b], b, out);
    }
    for (int k = 0; k < s->robot_count; k++) {
        if (k != self && s->robots[k].visible && robot_in_view(cam, &s->robots[k])) {
            draw_robot(cam, &rs, &s->robots[k], k, out);
        }
    }
    draw_ball(r, s, cam, &rs, out);

#ifdef RENDER_SHADE_AVX2
    if (__builtin_cpu_supports("avx2")) {
        shade_avx2(r, &rs, noise_seed, out);
    } else
#endif
    {
        mat_planes(r, out);
        shade(r, &rs, noise_seed, out);
    }
    /* Motion blur: the image moves f * rate * exposure pixels during one exposure. */
    if (head_rate != NULL) {
        const int nx = (int)(fabs(head_rate[0]) * r->params.exposure_s * cam->f_px);
        const int ny = (int)(fabs(head_rate[1]) * r->params.exposure_s * cam->f_px);
        uint8_t *planes[3] = {out->y, out->u, out->v};
        for (int k = 0; k < 3; k++) {
            if (nx >= 2) {
                blur_rows(planes[k], box_div_init(nx > 40 ? 40 : nx));
            }
            if (ny >= 2) {
                blur_cols(planes[k], box_div_init(ny > 40 ? 40 : ny));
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
