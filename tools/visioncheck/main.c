/*
 * visioncheck - the vision percepts and radial vision of the firmware against the simulator's
 * ground truth (issues 3 and 5; team report 2, 2.1, Fig. 1).
 *
 *   visioncheck [--table data/tables/default.cmvt] [--out build/check] [--dump]
 *
 * --dump prints every wall/stripe confusion and every robot left unknown: the view, the scan
 * line, the object, and the line's samples as class and material runs.
 *
 * Every scene is rendered by host_sim/render (the synthetic ERS-7 camera, with its material and
 * object labels) from a camera pose given by host_sim/camchain (double precision); the frame then
 * goes through the real firmware: vision_process (seg, cmv, cam, obj) and rad_update on its class
 * image. Truth is geometric, computed here in double from the scene (field_2004, the scene's ball
 * and robots, render_robot_parts), or read from the renderer's labels (which surface a pixel
 * shows: wall or field line, which robot). Writes OUT/vision.md (tables) and OUT/radial_fig1.png
 * (the report's Fig. 1: camera image, scan lines, objects).
 *
 * Truth definitions (stated once, used by every table):
 *   percept distance: ground distance from the egocentric origin (under the body centre) to the
 *     ball centre, the goal's mouth centre (the point localisation uses), the beacon's axis;
 *   percept bearing: of the same point, egocentric, ccw positive;
 *   in view: at least 4 (ball), 40 (goal), 12 (beacon) pixels labelled with the object;
 *   radial wall: distance along the scan ray from the origin to the first white wall face of the
 *     inner outline; robot: to the first of the robot's ground-touching boxes (the four legs of
 *     render_robot_parts, z0 = 0); ball: the contact point projected on the ray, for rays passing
 *     within one ball radius of it;
 *   wall or stripe: the majority material (RMAT_WALL / RMAT_LINE) of the pixels of the object's
 *     image run.
 */
#include <cairo.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afile.h"
#include "camcalib_file.h"
#include "scenario.h"
#include "sim.h"
#include "tool_out.h"
#include "vision/radial.h"
#include "vision/vision.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define MAX_SAMPLES 20000
#define BODY_H_MM 160.0

/* ------------------------------------------------------------------ samples and percentiles */

typedef struct {
    double v[MAX_SAMPLES];
    int n;
} samples_t;

static void add(samples_t *s, double x)
{
    if (s->n < MAX_SAMPLES) {
        s->v[s->n++] = x;
    }
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Nearest-rank percentile (p in 0..1) of |x| over the samples; NAN when empty. */
static double pct_abs(const samples_t *s, double p)
{
    if (s->n <= 0) {
        return (double)NAN;
    }
    static double tmp[MAX_SAMPLES];
    for (int i = 0; i < s->n; i++) {
        tmp[i] = fabs(s->v[i]);
    }
    qsort(tmp, (size_t)s->n, sizeof tmp[0], cmp_double);
    int k = (int)ceil(p * s->n) - 1;
    k = k < 0 ? 0 : (k >= s->n ? s->n - 1 : k);
    return tmp[k];
}

/* Median of the signed values (the bias). */
static double median(const samples_t *s)
{
    if (s->n <= 0) {
        return (double)NAN;
    }
    static double tmp[MAX_SAMPLES];
    memcpy(tmp, s->v, sizeof(double) * (size_t)s->n);
    qsort(tmp, (size_t)s->n, sizeof tmp[0], cmp_double);
    return tmp[(s->n - 1) / 2];
}

/* ------------------------------------------------------------------ one shot: render + firmware */

typedef struct {
    double x, y, th;       /* robot pose, world mm / rad */
    double tilt, pan, nod; /* head joints, rad */
} view_t;

typedef struct {
    render_t render;
    render_image_t img;
    vision_t vis;
    vision_out_t vout;
    rad_t rad;
    rad_out_t rout;
    simcam_pose_t cam;
    uint64_t shots;
    int dump; /* --dump: print each wall/stripe confusion and each unrelabelled robot to stdout */
    /* --scenario with camera errors (host_sim/camerr.h, issue 28): shot k is taken by robot
     * k mod 8 with its own errors, from a body trotting at 200 mm/s, a few periods on each time. */
    bool realcam;
    camerr_params_t cep;
    camerr_robot_t cer[SIM_MAX_ROBOTS];
    simaccel_t body;
    bool calib_file;                   /* camera.calib_file: each robot's calibration from its file */
    cam_calib_t calib[SIM_MAX_ROBOTS]; /* (a calibration tool's, tools/camcalib) */
} vc_t;

#define VC_TROT_MM_S 200

static int realcam_init(vc_t *vc, const camerr_params_t *p, uint64_t seed)
{
    vc->realcam = camerr_any(p);
    vc->cep = *p;
    simaccel_params_t ap;
    simaccel_params_default(&ap, SIMACCEL_FIELD, SIMACCEL_PLAYING, seed);
    simaccel_init(&vc->body, &ap);
    for (int i = 0; i < SIM_MAX_ROBOTS; i++) {
        camerr_robot_init(&vc->cer[i], p, seed, i, &vc->body);
    }
    vc->calib_file = p->calib_file[0] != '\0';
    for (int i = 0; vc->calib_file && i < SIM_MAX_ROBOTS; i++) {
        char why[768] = "";
        if (camcalib_load_robot(p->calib_file, i, (unsigned long long)seed, &vc->calib[i], why, sizeof why) !=
            CAMCALIB_OK) {
            fprintf(stderr, "visioncheck: %s\n", why);
            return -1;
        }
    }
    return 0;
}

/* The camera under the picture and the frame the firmware is told of (b: nominal, true head). */
static void realcam_shot(vc_t *vc, simcam_body_t *b)
{
    simaccel_cmd_t trot;
    memset(&trot, 0, sizeof trot);
    trot.walk.vx_mm_s = VC_TROT_MM_S;
    for (uint64_t k = 0; k < 1 + vc->shots % 7; k++) {
        int32_t sample[3];
        simaccel_step(&vc->body, &trot, NULL, sample);
    }
    camerr_robot_t *e = &vc->cer[vc->shots % SIM_MAX_ROBOTS];
    if (vc->cep.calibrated) {
        camerr_perfect_calib(e, &vc->vis.cam.params.calib); /* this robot's calibration */
    } else if (vc->calib_file) {
        vc->vis.cam.params.calib = vc->calib[vc->shots % SIM_MAX_ROBOTS]; /* its file's */
    }
    simcam_body_t bt;
    simcam_errors_t err;
    camerr_true_body(e, &vc->cep, &vc->body, b, &bt, &err);
    simcam_chain_err(&bt, &err, RENDER_W, RENDER_H, &vc->cam);
    const double head[3] = {b->tilt_rad, b->pan_rad, b->nod_rad};
    double read[3];
    camerr_camera_head(e, &vc->cep, head, read);
    b->tilt_rad = read[0];
    b->pan_rad = read[1];
    b->nod_rad = read[2];
}

static void body_of(const view_t *v, simcam_body_t *b)
{
    b->x_mm = v->x;
    b->y_mm = v->y;
    b->heading_rad = v->th;
    b->body_h_mm = BODY_H_MM;
    b->pitch_rad = 0;
    b->tilt_rad = v->tilt;
    b->pan_rad = v->pan;
    b->nod_rad = v->nod;
}

/* Renders the scene from the view and runs vision and radial vision on the frame. */
static int shoot(vc_t *vc, const view_t *v, const render_scene_t *scene)
{
    simcam_body_t b;
    body_of(v, &b);
    if (vc->realcam) {
        realcam_shot(vc, &b); /* b: what the firmware is told */
    } else {
        simcam_chain(&b, RENDER_W, RENDER_H, &vc->cam);
    }
    const double rate[2] = {0, 0};
    render_frame(&vc->render, scene, -1, &vc->cam, rate, 0x5eed0000u + vc->shots, &vc->img);
    hal_camera_frame_t f;
    render_hal_frame(&vc->img, &b, &f);
    f.frame_index = (uint32_t)vc->shots++;
    if (vision_process(&vc->vis, &f, &vc->vout) != VISION_OK) {
        return -1;
    }
    rad_in_t in = {&vc->vis.cam, vc->vis.classes, RENDER_W, RENDER_H, NULL, NULL};
    return rad_update(&vc->rad, &in, &vc->rout) == RAD_OK ? 0 : -1;
}

/* World point -> egocentric (x forward, y left) of the view's robot. */
static void to_ego(const view_t *v, double wx, double wy, double *ex, double *ey)
{
    const double dx = wx - v->x, dy = wy - v->y, c = cos(v->th), s = sin(v->th);
    *ex = c * dx + s * dy;
    *ey = -s * dx + c * dy;
}

/* Head pan to the point's bearing plus pan_off, and the tilt (nod 0) that puts the point closest
 * to the image centre row (1 degree steps over the joint range). */
static void aim(view_t *v, double wx, double wy, double wz, double pan_off)
{
    double ex, ey;
    to_ego(v, wx, wy, &ex, &ey);
    double pan = atan2(ey, ex) + pan_off;
    pan = fmax(-88 * DEG, fmin(88 * DEG, pan));
    v->pan = pan;
    v->nod = 0;
    double best = 1e18, best_tilt = 0;
    for (int t = -75; t <= 0; t++) {
        v->tilt = t * DEG;
        simcam_body_t b;
        body_of(v, &b);
        simcam_pose_t c;
        simcam_chain(&b, RENDER_W, RENDER_H, &c);
        const double p[3] = {wx, wy, wz};
        double u, w;
        if (simcam_project(&c, p, &u, &w) && fabs(w - c.cy) < best) {
            best = fabs(w - c.cy);
            best_tilt = v->tilt;
        }
    }
    v->tilt = best_tilt;
}

static render_scene_t scene_ball(double bx, double by)
{
    render_scene_t s;
    memset(&s, 0, sizeof s);
    s.ball_x_mm = bx;
    s.ball_y_mm = by;
    return s;
}

static int count_obj(const render_image_t *img, int obj)
{
    int n = 0;
    for (int i = 0; i < RENDER_PIXELS; i++) {
        n += img->obj[i] == obj;
    }
    return n;
}

static int on_carpet(double x, double y, double margin) { return fabs(x) <= 2100 - margin && fabs(y) <= 1350 - margin; }

/* ------------------------------------------------------------------ tables */

#define NBINS 16

typedef struct {
    const char *label[NBINS];
    samples_t dist[NBINS]; /* signed error, mm */
    samples_t rel[NBINS];  /* signed error / truth */
    samples_t bear[NBINS]; /* signed error, deg */
    int in_view[NBINS], detected[NBINS], false_pos[NBINS];
    int nbins;
} table_t;

static void print_percept_table(FILE *md, const char *title, const table_t *t)
{
    fprintf(md, "\n### %s\n\n", title);
    fprintf(md, "| true distance | in view | detected | rate | false (not in view) | dist err median mm | "
                "p90 mm | median %% | p90 %% | bias mm | bearing err median deg | p90 deg |\n");
    fprintf(md, "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (int b = 0; b < t->nbins; b++) {
        if (t->in_view[b] == 0 && t->false_pos[b] == 0) {
            continue;
        }
        fprintf(md, "| %s | %d | %d | %.2f | %d | %.0f | %.0f | %.1f | %.1f | %+.0f | %.2f | %.2f |\n", t->label[b],
                t->in_view[b], t->detected[b], t->in_view[b] ? (double)t->detected[b] / t->in_view[b] : (double)NAN,
                t->false_pos[b], pct_abs(&t->dist[b], 0.5), pct_abs(&t->dist[b], 0.9), 100 * pct_abs(&t->rel[b], 0.5),
                100 * pct_abs(&t->rel[b], 0.9), median(&t->dist[b]), pct_abs(&t->bear[b], 0.5),
                pct_abs(&t->bear[b], 0.9));
    }
}

static void record(table_t *t, int bin, double meas_d, double meas_b, double true_d, double true_b)
{
    t->detected[bin]++;
    add(&t->dist[bin], meas_d - true_d);
    add(&t->rel[bin], (meas_d - true_d) / true_d);
    add(&t->bear[bin], sim_wrap_pi(meas_b - true_b) / DEG);
}

/* ------------------------------------------------------------------ (a) percepts */

static const double ball_d[] = {200, 300, 400, 500, 700, 1000, 1500, 2000, 2500, 3000};
#define BALL_BINS ((int)(sizeof ball_d / sizeof ball_d[0]))

static void check_ball(vc_t *vc, table_t *t)
{
    static char labels[BALL_BINS][16];
    t->nbins = BALL_BINS;
    for (int b = 0; b < BALL_BINS; b++) {
        snprintf(labels[b], sizeof labels[b], "%.1f m", ball_d[b] / 1000);
        t->label[b] = labels[b];
    }
    const double poses[3][3] = {{-1700, 0, 0}, {-1700, -500, 15}, {-1600, 500, -15}};
    const double bearings[5] = {-30, -15, 0, 15, 30};
    const double pan_off[3] = {-12, 0, 12};
    for (int p = 0; p < 3; p++) {
        for (int b = 0; b < BALL_BINS; b++) {
            for (int k = 0; k < 5; k++) {
                for (int o = 0; o < 3; o++) {
                    view_t v = {poses[p][0], poses[p][1], poses[p][2] * DEG, 0, 0, 0};
                    const double a = v.th + bearings[k] * DEG;
                    render_scene_t sc = scene_ball(v.x + ball_d[b] * cos(a), v.y + ball_d[b] * sin(a));
                    if (!on_carpet(sc.ball_x_mm, sc.ball_y_mm, 60)) {
                        continue;
                    }
                    aim(&v, sc.ball_x_mm, sc.ball_y_mm, 42, pan_off[o] * DEG);
                    if (shoot(vc, &v, &sc) != 0) {
                        continue;
                    }
                    double ex, ey;
                    to_ego(&v, sc.ball_x_mm, sc.ball_y_mm, &ex, &ey);
                    const obj_percept_t *pc = &vc->vout.objects.percepts[OBJ_BALL];
                    const int seen = count_obj(&vc->img, ROBJ_BALL) >= 4;
                    if (!seen) {
                        t->false_pos[b] += pc->visible;
                        continue;
                    }
                    t->in_view[b]++;
                    if (pc->visible) {
                        record(t, b, pc->distance_mm, sim_bam_to_rad(pc->bearing_bam), hypot(ex, ey), atan2(ey, ex));
                    }
                }
            }
        }
    }
}

/* Landmarks from poses over the field: goals (mouth centre) and beacons (axis). */
static void check_landmarks(vc_t *vc, table_t *goal, table_t *beacon)
{
    static const char *labels[5] = {"0-1 m", "1-2 m", "2-3 m", "3-4 m", "4-5 m"};
    goal->nbins = beacon->nbins = 5;
    for (int b = 0; b < 5; b++) {
        goal->label[b] = beacon->label[b] = labels[b];
    }
    const field_t *f = &field_2004;
    /* obj percept of beacon i (field order), from its colours (obj.h names: upper over lower). */
    int beacon_obj[FIELD_MAX_BEACONS];
    for (int i = 0; i < f->beacon_count; i++) {
        const field_beacon_t *bc = &f->beacons[i];
        if (bc->upper == FIELD_CLASS_PINK) {
            beacon_obj[i] = bc->lower == FIELD_CLASS_CYAN ? OBJ_BEACON_PINK_CYAN : OBJ_BEACON_PINK_YELLOW;
        } else {
            beacon_obj[i] = bc->upper == FIELD_CLASS_CYAN ? OBJ_BEACON_CYAN_PINK : OBJ_BEACON_YELLOW_PINK;
        }
    }
    render_scene_t sc = scene_ball(0, 0);
    for (int ix = -3; ix <= 3; ix++) {
        for (int iy = -2; iy <= 2; iy++) {
            for (int ih = 0; ih < 8; ih++) {
                for (int ip = -1; ip <= 1; ip++) {
                    view_t v = {ix * 600.0, iy * 500.0, ih * 45 * DEG, -5 * DEG, ip * 60 * DEG, 0};
                    sc.ball_x_mm = -3000; /* out of the way (outside the hall walls: occluded) */
                    sc.ball_y_mm = 3000;
                    if (shoot(vc, &v, &sc) != 0) {
                        continue;
                    }
                    for (int g = 0; g < FIELD_GOAL_COUNT; g++) {
                        double ex, ey;
                        to_ego(&v, f->goals[g].end_x_mm, 0, &ex, &ey);
                        const double d = hypot(ex, ey);
                        int bin = (int)(d / 1000);
                        bin = bin > 4 ? 4 : bin;
                        const obj_percept_t *pc =
                            &vc->vout.objects
                                 .percepts[f->goals[g].color == FIELD_CLASS_CYAN ? OBJ_GOAL_CYAN : OBJ_GOAL_YELLOW];
                        if (count_obj(&vc->img, ROBJ_GOAL0 + g) < 40) {
                            goal->false_pos[bin] += pc->visible;
                            continue;
                        }
                        goal->in_view[bin]++;
                        if (pc->visible) {
                            record(goal, bin, pc->distance_mm, sim_bam_to_rad(pc->bearing_bam), d, atan2(ey, ex));
                        }
                    }
                    for (int i = 0; i < f->beacon_count; i++) {
                        double ex, ey;
                        to_ego(&v, f->beacons[i].pos.x_mm, f->beacons[i].pos.y_mm, &ex, &ey);
                        const double d = hypot(ex, ey);
                        int bin = (int)(d / 1000);
                        bin = bin > 4 ? 4 : bin;
                        const obj_percept_t *pc = &vc->vout.objects.percepts[beacon_obj[i]];
                        if (count_obj(&vc->img, ROBJ_BEACON0 + i) < 12) {
                            beacon->false_pos[bin] += pc->visible;
                            continue;
                        }
                        beacon->in_view[bin]++;
                        if (pc->visible) {
                            record(beacon, bin, pc->distance_mm, sim_bam_to_rad(pc->bearing_bam), d, atan2(ey, ex));
                        }
                    }
                }
            }
        }
    }
}

/* ------------------------------------------------------------------ (b) radial truth */

/* Ray (origin o, unit direction d) against segment a-b: distance along the ray, or -1. */
static double ray_segment(const double o[2], const double d[2], const double a[2], const double b[2])
{
    const double ex = b[0] - a[0], ey = b[1] - a[1];
    const double den = d[0] * ey - d[1] * ex;
    if (fabs(den) < 1e-12) {
        return -1;
    }
    const double wx = a[0] - o[0], wy = a[1] - o[1];
    const double t = (wx * ey - wy * ex) / den;
    const double u = (wx * d[1] - wy * d[0]) / den;
    return (t > 0 && u >= 0 && u <= 1) ? t : -1;
}

/* Distance along the ray to the first wall face of the inner outline; *white says whether that
 * face is a white field wall (not a goal wall). -1 when no face is hit. */
static double truth_wall(const double o[2], const double d[2], int *white)
{
    field_pt_t poly[FIELD_MAX_OUTLINE];
    uint8_t cls[FIELD_MAX_OUTLINE];
    size_t n = 0;
    field_wall_outline(&field_2004, poly, cls, FIELD_MAX_OUTLINE, &n);
    double best = -1;
    for (size_t i = 0; i < n; i++) {
        const double a[2] = {poly[i].x_mm, poly[i].y_mm};
        const double b[2] = {poly[(i + 1) % n].x_mm, poly[(i + 1) % n].y_mm};
        const double t = ray_segment(o, d, a, b);
        if (t > 0 && (best < 0 || t < best)) {
            best = t;
            *white = cls[i] == FIELD_CLASS_WHITE;
        }
    }
    return best;
}

/* Ray against an axis-aligned rectangle (slabs): entry distance, or -1 (also when inside). */
static double ray_rect(const double o[2], const double d[2], double x0, double x1, double y0, double y1)
{
    double tmin = -1e18, tmax = 1e18;
    const double lo[2] = {x0, y0}, hi[2] = {x1, y1};
    for (int k = 0; k < 2; k++) {
        if (fabs(d[k]) < 1e-12) {
            if (o[k] < lo[k] || o[k] > hi[k]) {
                return -1;
            }
            continue;
        }
        double t0 = (lo[k] - o[k]) / d[k], t1 = (hi[k] - o[k]) / d[k];
        if (t0 > t1) {
            const double s = t0;
            t0 = t1;
            t1 = s;
        }
        tmin = fmax(tmin, t0);
        tmax = fmin(tmax, t1);
    }
    return (tmin <= tmax && tmin > 0) ? tmin : -1;
}

/* Distance along the world ray to robot rb's ground-touching boxes (the legs). */
static double truth_robot(const double o[2], const double d[2], const render_robot_t *rb)
{
    const double c = cos(rb->heading_rad), s = sin(rb->heading_rad);
    const double lo[2] = {c * (o[0] - rb->x_mm) + s * (o[1] - rb->y_mm),
                          -s * (o[0] - rb->x_mm) + c * (o[1] - rb->y_mm)};
    const double ld[2] = {c * d[0] + s * d[1], -s * d[0] + c * d[1]};
    double best = -1;
    for (int p = 0; p < RENDER_ROBOT_PARTS; p++) {
        const render_box_t *b = &render_robot_parts[p];
        if (b->z0 > 0) {
            continue;
        }
        const double t = ray_rect(lo, ld, b->x0, b->x1, b->y0, b->y1);
        if (t > 0 && (best < 0 || t < best)) {
            best = t;
        }
    }
    return best;
}

/* Majority material / object label of the pixels of an object's image run (c0,r0)-(c1,r1). */
static void run_labels(const render_image_t *img, const rad_object_t *ob, int *mat, int *obj)
{
    int hist_m[RMAT_COUNT] = {0};
    static int hist_o[256];
    memset(hist_o, 0, sizeof hist_o);
    const int steps = 1 + (int)fmax(fabs((double)ob->c1 - ob->c0), fabs((double)ob->r1 - ob->r0));
    for (int k = 0; k < steps; k++) {
        const double a = steps > 1 ? (double)k / (steps - 1) : 0;
        const int c = (int)lround(ob->c0 + a * (ob->c1 - ob->c0));
        const int r = (int)lround(ob->r0 + a * (ob->r1 - ob->r0));
        if (c < 0 || c >= RENDER_W || r < 0 || r >= RENDER_H) {
            continue;
        }
        hist_m[img->mat[r * RENDER_W + c]]++;
        hist_o[img->obj[r * RENDER_W + c]]++;
    }
    *mat = 0;
    *obj = 0;
    for (int m = 1; m < RMAT_COUNT; m++) {
        *mat = hist_m[m] > hist_m[*mat] ? m : *mat;
    }
    for (int o = 1; o < 256; o++) {
        *obj = hist_o[o] > hist_o[*obj] ? o : *obj;
    }
}

static const double rad_bins_m[] = {0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8, 2.0};
#define RAD_BINS ((int)(sizeof rad_bins_m / sizeof rad_bins_m[0]))

static int rad_bin(double d_mm)
{
    const int b = (int)lround(d_mm / 200.0) - 1;
    return (b < 0 || b >= RAD_BINS) ? -1 : b;
}

typedef struct {
    table_t wall, robot, ball;
    int conf[3][3]; /* truth wall / stripe / other  x  detected wall / stripe / none */
    int robot_objs, robot_right, robot_wrong, robot_unknown;
} radial_stats_t;

static void rad_labels(table_t *t)
{
    static char labels[RAD_BINS][16];
    t->nbins = RAD_BINS;
    for (int b = 0; b < RAD_BINS; b++) {
        snprintf(labels[b], sizeof labels[b], "%.1f m", rad_bins_m[b]);
        t->label[b] = labels[b];
    }
}

/* --dump: the line's samples (the firmware's DDA, major axis one pixel per step) as runs of
 * class letters and of renderer materials, so a confused scene can be read off the output. */
static void dump_line(const vc_t *vc, const rad_line_t *ln)
{
    static const char cls_ch[] = "uGWoCYprb";
    static const char mat_ch[] = "nOgLWcyBwpCYbRU";
    const double c0 = ln->c0_q16 / 65536.0, r0 = ln->r0_q16 / 65536.0;
    const double c1 = ln->c1_q16 / 65536.0, r1 = ln->r1_q16 / 65536.0;
    const int n = ln->samples;
    for (int pass = 0; pass < 2; pass++) {
        printf(pass == 0 ? "    cls:" : "    mat:");
        int prev = -1, len = 0;
        for (int i = 0; i <= n; i++) {
            int x = -2;
            if (i < n) {
                const double a = n > 1 ? (double)i / (n - 1) : 0;
                const int c = (int)lround(c0 + a * (c1 - c0)), r = (int)lround(r0 + a * (r1 - r0));
                const int px = (c < 0 ? 0 : (c >= RENDER_W ? RENDER_W - 1 : c)) +
                               RENDER_W * (r < 0 ? 0 : (r >= RENDER_H ? RENDER_H - 1 : r));
                x = pass == 0 ? vc->vis.classes[px] : vc->img.mat[px];
            }
            if (x != prev) {
                if (prev >= 0) {
                    printf(" %c%d",
                           pass == 0 ? (prev < 9 ? cls_ch[prev] : '?') : (prev < RMAT_COUNT ? mat_ch[prev] : '?'), len);
                }
                prev = x;
                len = 0;
            }
            len++;
        }
        printf("\n");
    }
}

static void dump_object(const vc_t *vc, const view_t *v, const rad_line_t *ln, const rad_object_t *ob, const char *what)
{
    printf("%s: view x %.0f y %.0f th %.0f tilt %.0f pan %.0f | line %d deg near %d far %d n %u | "
           "obj type %d first %u last %u dist %d far %d width %d face %d off %d best %u other %u\n",
           what, v->x, v->y, v->th / DEG, v->tilt / DEG, v->pan / DEG, ln->angle_idx * 5, ln->near_mm, ln->far_mm,
           ln->samples, ob->type, ob->first, ob->last, ob->distance_mm, ob->far_mm, ob->far_mm - ob->distance_mm,
           ob->face_mm, ob->off_carpet, ob->best_px, ob->other_px);
    printf("    camera at (%.0f, %.0f, %.0f) mm egocentric; near point (%d, %d)\n", vc->vis.cam.pos_mm_q16[0] / 65536.0,
           vc->vis.cam.pos_mm_q16[1] / 65536.0, vc->vis.cam.pos_mm_q16[2] / 65536.0, ob->x_mm, ob->y_mm);
    dump_line(vc, ln);
    if (ob->type == RAD_UNKNOWN_OBST) {
        /* where the uniform is in the image: material (truth) and class (firmware) pixels */
        int nm = 0, nc = 0, c0 = RENDER_W, c1 = -1, r0 = RENDER_H, r1 = -1;
        for (int p = 0; p < RENDER_PIXELS; p++) {
            const int um = vc->img.mat[p] == RMAT_RED || vc->img.mat[p] == RMAT_BLUE;
            const int uc = vc->vis.classes[p] == SEG_RED || vc->vis.classes[p] == SEG_BLUE;
            nm += um;
            nc += uc;
            if (uc) {
                const int c = p % RENDER_W, r = p / RENDER_W;
                c0 = c < c0 ? c : c0;
                c1 = c > c1 ? c : c1;
                r0 = r < r0 ? r : r0;
                r1 = r > r1 ? r : r1;
            }
        }
        printf("    uniform: %d material px, %d class px in cols %d..%d rows %d..%d; line (%.0f,%.0f)-(%.0f,%.0f)\n",
               nm, nc, c0, c1, r0, r1, ln->c0_q16 / 65536.0, ln->r0_q16 / 65536.0, ln->c1_q16 / 65536.0,
               ln->r1_q16 / 65536.0);
    }
}

/* One frame's radial output against the scene. */
static void radial_frame(vc_t *vc, const view_t *v, const render_scene_t *sc, radial_stats_t *st)
{
    for (int li = 0; li < vc->rout.line_count; li++) {
        const rad_line_t *ln = &vc->rout.lines[li];
        if (ln->samples == 0) {
            continue;
        }
        const double a = v->th + sim_bam_to_rad(ln->angle_bam);
        const double o[2] = {v->x, v->y}, d[2] = {cos(a), sin(a)};
        int white = 0;
        const double tw = truth_wall(o, d, &white);
        double tr = -1;
        int tr_team = -1;
        for (int k = 0; k < sc->robot_count; k++) {
            const double t = truth_robot(o, d, &sc->robots[k]);
            if (t > 0 && (tr < 0 || t < tr)) {
                tr = t;
                tr_team = sc->robots[k].team;
            }
        }
        const rad_object_t *wall = NULL, *robot = NULL, *ball = NULL;
        for (int k = 0; k < ln->object_count; k++) {
            const rad_object_t *ob = &ln->objects[k];
            if (ob->type == RAD_WALL || ob->type == RAD_STRIPE) {
                int mat, obj;
                run_labels(&vc->img, ob, &mat, &obj);
                const int truth = mat == RMAT_WALL ? 0 : (mat == RMAT_LINE ? 1 : 2);
                st->conf[truth][ob->type == RAD_WALL ? 0 : 1]++;
                if (vc->dump) {
                    printf("WHITE truth %d face %d ground %d dist %d\n", truth, ob->face_mm,
                           ob->far_mm - ob->distance_mm, ob->distance_mm);
                }
                if (vc->dump && truth == 1 && ob->type == RAD_WALL) {
                    dump_object(vc, v, ln, ob, "STRIPE-AS-WALL");
                } else if (vc->dump && truth == 0 && ob->type == RAD_STRIPE) {
                    dump_object(vc, v, ln, ob, "WALL-AS-STRIPE");
                }
                if (ob->type == RAD_WALL && wall == NULL) {
                    wall = ob;
                }
            } else if (ob->type == RAD_UNKNOWN_OBST || ob->type == RAD_RED_ROBOT || ob->type == RAD_BLUE_ROBOT) {
                robot = robot == NULL ? ob : robot;
            } else if (ob->type == RAD_BALL) {
                ball = ob;
            }
        }
        /* Walls: the visible part of the ray must contain the true face (not at its ends). */
        const int wall_blocked = tr > 0 && tr < tw;
        if (tw > 0 && white && !wall_blocked && tw > ln->near_mm + 30 && tw < ln->far_mm - 30) {
            const int b = rad_bin(tw);
            if (b >= 0) {
                st->wall.in_view[b]++;
                if (wall != NULL && !wall->clipped_near && wall->distance_mm > 0) {
                    record(&st->wall, b, wall->distance_mm, a - v->th, tw, a - v->th);
                }
            }
        }
        if (tr > 0 && tr > ln->near_mm + 30 && tr < ln->far_mm - 30) {
            const int b = rad_bin(tr);
            if (b >= 0) {
                st->robot.in_view[b]++;
                if (robot != NULL && !robot->clipped_near && robot->distance_mm > 0) {
                    record(&st->robot, b, robot->distance_mm, a - v->th, tr, a - v->th);
                    st->robot_objs++;
                    const rad_type_t want = tr_team ? RAD_BLUE_ROBOT : RAD_RED_ROBOT;
                    if (robot->type == want) {
                        st->robot_right++;
                    } else if (robot->type == RAD_UNKNOWN_OBST) {
                        st->robot_unknown++;
                        if (vc->dump) {
                            dump_object(vc, v, ln, robot, "ROBOT-UNKNOWN");
                        }
                    } else {
                        st->robot_wrong++;
                    }
                }
            }
        }
        /* Ball: rays passing within a radius of the contact point. */
        double bx, by;
        to_ego(v, sc->ball_x_mm, sc->ball_y_mm, &bx, &by);
        const double ca = cos(sim_bam_to_rad(ln->angle_bam)), sa = sin(sim_bam_to_rad(ln->angle_bam));
        const double along = bx * ca + by * sa, perp = fabs(-bx * sa + by * ca);
        if (perp < 0.8 * 42 && along > ln->near_mm + 30 && along < ln->far_mm - 30 && (tr < 0 || along < tr)) {
            const int b = rad_bin(along);
            if (b >= 0) {
                st->ball.in_view[b]++;
                if (ball != NULL && !ball->clipped_near && ball->distance_mm > 0) {
                    record(&st->ball, b, ball->distance_mm, 0, along, 0);
                }
            }
        }
    }
}

static void check_radial(vc_t *vc, radial_stats_t *st)
{
    rad_labels(&st->wall);
    rad_labels(&st->robot);
    rad_labels(&st->ball);
    render_scene_t sc = scene_ball(-3000, 3000);
    const double tilts[3] = {-50, -30, -12}, pans[3] = {-30, 0, 30};
    /* Walls: facing the +y side wall and the +x end wall (beside the goal) from 0.2..2 m. */
    for (int side = 0; side < 2; side++) {
        for (int dd = 200; dd <= 2000; dd += 100) {
            for (int h = -1; h <= 1; h++) {
                for (int t = 0; t < 3; t++) {
                    for (int p = 0; p < 3; p++) {
                        view_t v;
                        if (side == 0) {
                            v = (view_t){-300.0 + 100 * h, 1350.0 - dd, (90 + 30 * h) * DEG, 0, 0, 0};
                        } else {
                            v = (view_t){2100.0 - dd, -800.0, (30 * h) * DEG, 0, 0, 0};
                        }
                        v.tilt = tilts[t] * DEG;
                        v.pan = pans[p] * DEG;
                        if (shoot(vc, &v, &sc) == 0) {
                            radial_frame(vc, &v, &sc, st);
                        }
                    }
                }
            }
        }
    }
    /* Robots: one robot ahead at 0.3..2 m, several headings, both teams. */
    for (int dd = 300; dd <= 2100; dd += 100) {
        for (int h = 0; h < 6; h++) {
            for (int bb = -1; bb <= 1; bb++) {
                view_t v = {-1200, 0, 0, 0, 0, 0};
                const double a = bb * 20 * DEG;
                render_scene_t rs = scene_ball(-3000, 3000);
                rs.robot_count = 1;
                rs.robots[0] = (render_robot_t){v.x + dd * cos(a), v.y + dd * sin(a), h * 60 * DEG,
                                                (uint8_t)((h + bb + 3) % 2), 1};
                aim(&v, rs.robots[0].x_mm, rs.robots[0].y_mm, 0, 0);
                if (shoot(vc, &v, &rs) == 0) {
                    radial_frame(vc, &v, &rs, st);
                }
            }
        }
    }
    /* Ball: ahead at 0.2..2 m; field lines and the wall behind give stripes and walls. */
    for (int dd = 200; dd <= 2000; dd += 50) {
        for (int bb = -2; bb <= 2; bb++) {
            view_t v = {-1400, 300, -10 * DEG, 0, 0, 0};
            const double a = v.th + bb * 12 * DEG;
            render_scene_t bs = scene_ball(v.x + dd * cos(a), v.y + dd * sin(a));
            aim(&v, bs.ball_x_mm, bs.ball_y_mm, 0, 0);
            if (shoot(vc, &v, &bs) == 0) {
                radial_frame(vc, &v, &bs, st);
            }
        }
    }
    /* Lines and walls together: around the centre circle and the goalie boxes. */
    for (int ix = -4; ix <= 4; ix++) {
        for (int ih = 0; ih < 8; ih++) {
            view_t v = {ix * 450.0, (ix % 2) * 400.0, ih * 45 * DEG, -30 * DEG, 0, 0};
            if (shoot(vc, &v, &sc) == 0) {
                radial_frame(vc, &v, &sc, st);
            }
            v.tilt = -15 * DEG;
            if (shoot(vc, &v, &sc) == 0) {
                radial_frame(vc, &v, &sc, st);
            }
        }
    }
}

static void print_radial_table(FILE *md, const char *title, const table_t *t)
{
    fprintf(md, "\n### %s\n\n", title);
    fprintf(md, "| true distance | rays | detected | rate | err median mm | p90 mm | median %% | p90 %% | bias mm |\n");
    fprintf(md, "|---|---|---|---|---|---|---|---|---|\n");
    for (int b = 0; b < t->nbins; b++) {
        if (t->in_view[b] == 0) {
            continue;
        }
        fprintf(md, "| %s | %d | %d | %.2f | %.0f | %.0f | %.1f | %.1f | %+.0f |\n", t->label[b], t->in_view[b],
                t->detected[b], (double)t->detected[b] / t->in_view[b], pct_abs(&t->dist[b], 0.5),
                pct_abs(&t->dist[b], 0.9), 100 * pct_abs(&t->rel[b], 0.5), 100 * pct_abs(&t->rel[b], 0.9),
                median(&t->dist[b]));
    }
}

/* ------------------------------------------------------------------ (c) Fig. 1 */

static void type_rgb(rad_type_t t, double rgb[3])
{
    static const double c[RAD_TYPE_COUNT][3] = {
        [RAD_WALL] = {1, 1, 1},          [RAD_STRIPE] = {1, 0, 1},         [RAD_UNKNOWN_OBST] = {0.6, 0.6, 0.6},
        [RAD_RED_ROBOT] = {1, 0.1, 0.1}, [RAD_BLUE_ROBOT] = {0.2, 0.4, 1}, [RAD_BALL] = {1, 0.55, 0},
        [RAD_CYAN_GOAL] = {0, 1, 1},     [RAD_YELLOW_GOAL] = {1, 1, 0},    [RAD_CLEAR] = {0, 1, 0},
    };
    memcpy(rgb, c[t], sizeof c[t]);
}

static uint8_t clamp8(double x) { return (uint8_t)(x < 0 ? 0 : (x > 255 ? 255 : x + 0.5)); }

static int write_fig1(vc_t *vc, const char *path)
{
    view_t v = {-900, -700, 50 * DEG, -22 * DEG, 0, 0};
    render_scene_t sc = scene_ball(-450, -200);
    sc.robot_count = 1;
    sc.robots[0] = (render_robot_t){-100, 100, -120 * DEG, 0, 1};
    if (shoot(vc, &v, &sc) != 0) {
        return -1;
    }
    const int S = 3, W = RENDER_W * S, H = RENDER_H * S, LEG = 70;
    cairo_surface_t *surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, W, H + LEG);
    cairo_surface_flush(surf);
    unsigned char *data = cairo_image_surface_get_data(surf);
    const int stride = cairo_image_surface_get_stride(surf);
    for (int r = 0; r < H + LEG; r++) {
        for (int c = 0; c < W; c++) {
            uint8_t rgb[3] = {20, 20, 20};
            if (r < H) {
                /* BT.601 full range, as the renderer converts (render.c). */
                const int p = (r / S) * RENDER_W + c / S;
                const double y = vc->img.y[p], u = vc->img.u[p] - 128.0, w = vc->img.v[p] - 128.0;
                rgb[0] = clamp8(y + 1.402 * w);
                rgb[1] = clamp8(y - 0.344136 * u - 0.714136 * w);
                rgb[2] = clamp8(y + 1.772 * u);
            }
            uint32_t *px = (uint32_t *)(void *)(data + r * stride + 4 * c);
            *px = (uint32_t)rgb[0] << 16 | (uint32_t)rgb[1] << 8 | rgb[2];
        }
    }
    cairo_surface_mark_dirty(surf);
    cairo_t *cr = cairo_create(surf);
    const double sc_px = S;
    /* Scan lines (pixel centres at integer coordinates: +0.5 to the cell centre). */
    cairo_set_line_width(cr, 1.0);
    for (int li = 0; li < vc->rout.line_count; li++) {
        const rad_line_t *ln = &vc->rout.lines[li];
        if (ln->samples == 0) {
            continue;
        }
        cairo_set_source_rgba(cr, 0.85, 0.85, 0.85, 0.7);
        cairo_move_to(cr, (ln->c0_q16 / 65536.0 + 0.5) * sc_px, (ln->r0_q16 / 65536.0 + 0.5) * sc_px);
        cairo_line_to(cr, (ln->c1_q16 / 65536.0 + 0.5) * sc_px, (ln->r1_q16 / 65536.0 + 0.5) * sc_px);
        cairo_stroke(cr);
        for (int k = 0; k < ln->object_count; k++) {
            const rad_object_t *ob = &ln->objects[k];
            double rgb[3];
            type_rgb(ob->type, rgb);
            cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
            cairo_set_line_width(cr, 3.0);
            cairo_move_to(cr, (ob->c0 + 0.5) * sc_px, (ob->r0 + 0.5) * sc_px);
            cairo_line_to(cr, (ob->c1 + 0.5) * sc_px, (ob->r1 + 0.5) * sc_px);
            cairo_stroke(cr);
            cairo_arc(cr, (ob->c0 + 0.5) * sc_px, (ob->r0 + 0.5) * sc_px, 5, 0, 2 * PI);
            cairo_fill_preserve(cr);
            cairo_set_source_rgb(cr, 0, 0, 0); /* outlined: an orange mark on the orange ball */
            cairo_set_line_width(cr, 1.5);
            cairo_stroke(cr);
            cairo_set_line_width(cr, 1.0);
        }
    }
    /* Region percepts: boxes. */
    for (int k = 0; k < OBJ_COUNT; k++) {
        const obj_percept_t *pc = &vc->vout.objects.percepts[k];
        if (!pc->visible) {
            continue;
        }
        cairo_set_source_rgb(cr, 1, 1, 0.3);
        cairo_set_line_width(cr, 2.0);
        cairo_rectangle(cr, pc->x_min * sc_px, pc->y_min * sc_px, (pc->x_max - pc->x_min + 1) * sc_px,
                        (pc->y_max - pc->y_min + 1) * sc_px);
        cairo_stroke(cr);
    }
    /* Legend. */
    static const char *names[RAD_TYPE_COUNT] = {"wall", "stripe",    "unknown",     "red robot", "blue robot",
                                                "ball", "cyan goal", "yellow goal", "clear"};
    cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, 13);
    for (int t = 0; t < RAD_CLEAR; t++) {
        double rgb[3];
        type_rgb((rad_type_t)t, rgb);
        const double x = 10 + (t % 4) * 150, y = H + 20 + (t / 4) * 22;
        cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
        cairo_rectangle(cr, x, y - 10, 14, 10);
        cairo_fill(cr);
        cairo_move_to(cr, x + 20, y);
        cairo_show_text(cr, names[t]);
    }
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, 10 + 3 * 150, H + 20 + 44);
    cairo_show_text(cr, "boxes: region percepts");
    cairo_destroy(cr);
    const int rc = tool_out_png("visioncheck", surf, path);
    cairo_surface_destroy(surf);
    return rc;
}

/* ------------------------------------------------------------------ main */


int main(int argc, char **argv)
{
    const char *table_path = "data/tables/default.cmvt", *out = "build/check", *scenario = NULL;
    static vc_t vc;
    bool no_tilt = false;
    if (tool_help(argc, argv,
                  "usage: visioncheck [--table FILE] [--out DIR] [--scenario FILE] [--dump] [--no-tilt]\n"
                  "  percepts and radial vision against the simulator's truth; report\n"
                  "  DIR/vision.md (default build/check); --dump writes the frames too;\n"
                  "  --scenario: its camera errors (camera: body_motion, joint_*, mount_*;\n"
                  "  e.g. host_sim/scenarios/realcam.yaml) and seed, the rest ignored;\n"
                  "  --no-tilt: the firmware's tilt correction off (vision/tilt.h, issue 28)\n")) {
        return 0;
    }
    for (int i = 1; i < argc; i += 2) {
        if (strcmp(argv[i], "--dump") == 0) {
            vc.dump = 1;
            i--;
        } else if (strcmp(argv[i], "--no-tilt") == 0) {
            no_tilt = true;
            i--;
        } else if (i + 1 >= argc) {
            fprintf(stderr, "usage: visioncheck [--table FILE] [--out DIR] [--scenario FILE] [--dump] [--no-tilt]\n");
            return 2;
        } else if (strcmp(argv[i], "--table") == 0) {
            table_path = argv[i + 1];
        } else if (strcmp(argv[i], "--out") == 0) {
            out = argv[i + 1];
        } else if (strcmp(argv[i], "--scenario") == 0) {
            scenario = argv[i + 1];
        } else {
            fprintf(stderr, "usage: visioncheck [--table FILE] [--out DIR] [--scenario FILE] [--dump] [--no-tilt]\n");
            return 2;
        }
    }
    static uint8_t table[1 << 18];
    const size_t tlen = sim_read_file(table_path, table, sizeof table);
    sim_params_t sp;
    sim_default_params(&sp);
    if (scenario != NULL) {
        scenario_out_t so;
        char err[512];
        if (scenario_load(scenario, &sp, &so, err, sizeof err) != 0) {
            fprintf(stderr, "visioncheck: %s\n", err);
            return 2;
        }
        if (realcam_init(&vc, &sp.camerr, sp.seed) != 0) {
            return 2;
        }
    }
    if (render_init(&vc.render, &field_2004, &sp.cam) != 0) {
        fprintf(stderr, "visioncheck: render_init failed\n");
        return 1;
    }
    vision_init(&vc.vis, NULL);
    vc.vis.tilt_enabled = !no_tilt;
    if (tlen == 0 || vision_load_table(&vc.vis, table, tlen) != SEG_OK) {
        fprintf(stderr, "visioncheck: cannot load colour table %s\n", table_path);
        return 1;
    }
    rad_init(&vc.rad, NULL);
    char path[512];
    afile_t md_file;
    FILE *md = tool_out_open("visioncheck", out, "vision.md", &md_file);
    if (md == NULL) {
        return 1;
    }
    static table_t ball, goal, beacon;
    static radial_stats_t rs;
    check_ball(&vc, &ball);
    check_landmarks(&vc, &goal, &beacon);
    check_radial(&vc, &rs);

    fprintf(md, "# Vision against the simulator's ground truth\n\n");
    fprintf(md,
            "Generated by `make vision-check` (tools/visioncheck/main.c): %llu rendered frames "
            "(host_sim/render, noise on), run through the firmware's vision_process and rad_update "
            "with %s. Errors are measured minus true; percentiles of the absolute error "
            "(nearest rank); bias is the median signed error. Truth definitions: see the header of "
            "tools/visioncheck/main.c.\n",
            (unsigned long long)vc.shots, table_path);
    fprintf(md, "\nThe firmware's tilt correction from the ball's and beacons' sizes (vision/tilt.h, issue 28): %s.\n",
            no_tilt ? "off (--no-tilt)" : "on");
    if (vc.realcam) {
        fprintf(md,
                "\nThe camera as a robot has it (%s; host_sim/camerr.h): body motion %s (a body trotting at "
                "%d mm/s), head joints %.2f deg noise, %.2f deg offsets (SD, per robot), camera mounting "
                "%.2f deg and %.2f mm (SD, per robot); shot k by robot k mod 8. The firmware is told the "
                "nominal stance and the joints as read; %s.\n",
                scenario, vc.cep.body_motion ? "on" : "off", VC_TROT_MM_S, vc.cep.joint_noise_deg,
                vc.cep.joint_offset_deg, vc.cep.mount_deg, vc.cep.mount_mm,
                vc.cep.calibrated ? "each robot's firmware has its joint offsets and mounting as its calibration "
                                    "(a perfect one)"
                : vc.calib_file   ? "each robot's firmware has the calibration of its file (camera.calib_file)"
                                  : "it has no calibration");
    }
    fprintf(md, "\n## (a) Percepts (issue 3)\n");
    print_percept_table(md,
                        "Ball (distance to the ball centre on the ground; robot 1.6-1.7 m from the cyan "
                        "end, bearings -30..30 deg, head aimed with pan offsets -12/0/+12 deg)",
                        &ball);
    print_percept_table(md, "Goals (distance to the mouth centre; 7 x 5 poses x 8 headings x 3 pans, tilt -5 deg)",
                        &goal);
    print_percept_table(md, "Beacons (distance to the beacon axis; same poses)", &beacon);
    fprintf(md, "\n## (b) Radial vision (issue 5)\n");
    fprintf(md, "\nRays counted when the truth lies inside the walked part of the scan line (30 mm margin) "
                "and unobstructed; objects that start at the line's first sample (clipped_near) are "
                "counted as not detected.\n");
    print_radial_table(md, "Walls (white wall face along the ray)", &rs.wall);
    print_radial_table(md, "Robots (first leg box along the ray)", &rs.robot);
    print_radial_table(md, "Ball (contact point projected on the ray, rays within 0.8 R of it)", &rs.ball);
    fprintf(md, "\n### Wall versus stripe (truth: majority material of the object's pixels)\n\n");
    fprintf(md, "| truth \\\\ detected | wall | stripe |\n|---|---|---|\n");
    static const char *tn[3] = {"wall", "stripe (field line)", "other"};
    for (int t = 0; t < 3; t++) {
        fprintf(md, "| %s | %d | %d |\n", tn[t], rs.conf[t][0], rs.conf[t][1]);
    }
    const int stripes = rs.conf[1][0] + rs.conf[1][1];
    fprintf(md, "\nStripes taken for walls: %d of %d (%.2f %%).\n", rs.conf[1][0], stripes,
            stripes ? 100.0 * rs.conf[1][0] / stripes : 0.0);
    fprintf(md, "\n### Robots: unknown obstacles relabelled by the peek-ahead\n\n");
    fprintf(
        md,
        "| robot objects on rays hitting a robot | right uniform | still unknown | wrong uniform | share right |\n");
    fprintf(md, "|---|---|---|---|---|\n| %d | %d | %d | %d | %.2f |\n", rs.robot_objs, rs.robot_right,
            rs.robot_unknown, rs.robot_wrong, rs.robot_objs ? (double)rs.robot_right / rs.robot_objs : 0.0);
    snprintf(path, sizeof path, "%s/radial_fig1.png", out);
    const int fig = write_fig1(&vc, path);
    fprintf(md, "\n## (c) Fig. 1\n\n`radial_fig1.png`: the camera image (x3), the scan lines (grey), each "
                "object's image run and near end in its type's colour, region percepts as boxes.\n");
    if (tool_out_close("visioncheck", &md_file) != 0) {
        return 1;
    }
    printf("visioncheck: %llu frames, tables in %s/vision.md, picture %s%s\n", (unsigned long long)vc.shots, out, path,
           fig == 0 ? "" : " (FAILED)");
    return fig == 0 ? 0 : 1;
}
