/* test_render_label.c - a rendered pixel's label matches the geometry at that ray. The test
 * has its own camera (4x4 homogeneous matrices from DESIGN.md's head chain) and its own brute
 * force ray caster over every primitive (no culling, no cell masks, no exit tests); pixels whose
 * label changes within a quarter pixel are edges and not compared. */
#include <float.h>
#include <math.h>
#include <string.h>

#include "simtest.h"

#define PI 3.14159265358979323846

typedef double m4[4][4];

static void mul(m4 a, m4 b)
{ /* a = a * b */
    m4 r;
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            r[i][j] = 0;
            for (int k = 0; k < 4; k++) {
                r[i][j] += a[i][k] * b[k][j];
            }
        }
    }
    memcpy(a, r, sizeof r);
}

static void tr(m4 a, double x, double y, double z)
{
    m4 t = {{1, 0, 0, x}, {0, 1, 0, y}, {0, 0, 1, z}, {0, 0, 0, 1}};
    mul(a, t);
}

static void rot(m4 a, char axis, double q)
{
    const double c = cos(q), s = sin(q);
    m4 ry = {{c, 0, s, 0}, {0, 1, 0, 0}, {-s, 0, c, 0}, {0, 0, 0, 1}};
    m4 rz = {{c, -s, 0, 0}, {s, c, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
    mul(a, axis == 'y' ? ry : rz);
}

typedef struct {
    double x, y, th, tilt, pan, nod;
} pose_t;

/* Camera matrix: DESIGN.md offsets body->neck (67.5, 0, 19.5), neck->nod (0, 0, 80),
 * nod->camera (81.06, 0, -14.6); tilt down negative, nod up positive, pan left positive. */
static void camera(const pose_t *p, double body_h, m4 out)
{
    m4 m = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
    tr(m, p->x, p->y, body_h);
    rot(m, 'z', p->th);
    tr(m, 67.5, 0, 19.5);
    rot(m, 'y', -p->tilt);
    rot(m, 'z', p->pan);
    tr(m, 0, 0, 80);
    rot(m, 'y', -p->nod);
    tr(m, 81.06, 0, -14.6);
    memcpy(out, m, sizeof m);
}

/* Brute-force class of the ray o + t d. */
static int cast(const sim_t *s, int self, const double o[3], const double d[3])
{
    const field_t *f = s->p.field;
    double best = DBL_MAX;
    int cls = FIELD_CLASS_UNKNOWN;
    /* Ground: carpet (lines), goal floors; outside the outline unknown. */
    if (d[2] < 0) {
        const double t = -o[2] / d[2], x = o[0] + t * d[0], y = o[1] + t * d[1];
        best = t;
        cls = FIELD_CLASS_UNKNOWN;
        if (field_point_inside(f, (int32_t)floor(x), (int32_t)floor(y)) && fabs(x) <= 2400 &&
            !(fabs(x) > 2100 && fabs(y) > 300)) {
            cls = FIELD_CLASS_FLOOR;
            if (fabs(x) <= 2100) {
                if (fabs(hypot(x, y) - 300) <= 12.5) {
                    cls = FIELD_CLASS_WHITE;
                }
                for (int i = 0; i < f->line_count; i++) {
                    const double ax = f->lines[i].a.x_mm, ay = f->lines[i].a.y_mm;
                    const double ex = f->lines[i].b.x_mm - ax, ey = f->lines[i].b.y_mm - ay;
                    double u = ((x - ax) * ex + (y - ay) * ey) / (ex * ex + ey * ey);
                    u = u < 0 ? 0 : (u > 1 ? 1 : u);
                    if (hypot(x - ax - u * ex, y - ay - u * ey) <= 12.5) {
                        cls = FIELD_CLASS_WHITE;
                    }
                }
            }
        }
    }
    /* Walls: every outline segment as a vertical rectangle (white 100 mm, goal walls 300). */
    field_pt_t v[FIELD_MAX_OUTLINE];
    uint8_t vc[FIELD_MAX_OUTLINE];
    size_t n;
    field_wall_outline(f, v, vc, FIELD_MAX_OUTLINE, &n);
    for (size_t i = 0; i < n; i++) {
        const double ax = v[i].x_mm, ay = v[i].y_mm, ex = v[(i + 1) % n].x_mm - ax, ey = v[(i + 1) % n].y_mm - ay;
        const double den = d[0] * ey - d[1] * ex;
        if (fabs(den) < 1e-12) {
            continue;
        }
        const double t = ((ax - o[0]) * ey - (ay - o[1]) * ex) / den;
        const double u = ((ax - o[0]) * d[1] - (ay - o[1]) * d[0]) / den;
        const double z = o[2] + t * d[2], h = vc[i] == FIELD_CLASS_WHITE ? 100 : 300;
        if (t > 0 && u >= 0 && u <= 1 && z >= 0 && z <= h && t < best) {
            best = t;
            cls = vc[i];
        }
    }
    /* Beacons. */
    for (int i = 0; i < f->beacon_count; i++) {
        const field_beacon_t *b = &f->beacons[i];
        const double qx = o[0] - b->pos.x_mm, qy = o[1] - b->pos.y_mm;
        const double A = d[0] * d[0] + d[1] * d[1], B = 2 * (qx * d[0] + qy * d[1]), C = qx * qx + qy * qy - 2500;
        const double disc = B * B - 4 * A * C;
        if (disc < 0) {
            continue;
        }
        const double t = (-B - sqrt(disc)) / (2 * A), z = o[2] + t * d[2];
        if (t > 0 && z >= 0 && z <= 400 && t < best) {
            best = t;
            cls = z < 200 ? FIELD_CLASS_WHITE : (z < 300 ? b->lower : b->upper);
        }
    }
    /* Ball. */
    phys_pose_t bp;
    sim_ball(s, &bp);
    {
        const double q[3] = {o[0] - bp.x_mm, o[1] - bp.y_mm, o[2] - 42};
        const double A = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        const double B = 2 * (q[0] * d[0] + q[1] * d[1] + q[2] * d[2]);
        const double C = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] - 42 * 42;
        const double disc = B * B - 4 * A * C;
        if (disc >= 0) {
            const double t = (-B - sqrt(disc)) / (2 * A);
            if (t > 0 && t < best) {
                best = t;
                cls = FIELD_CLASS_ORANGE;
            }
        }
    }
    /* Other robots: boxes of render_robot_parts (geometry data), team colour on the back and
     * on side patches |x| < 60, z > 150 of the body. */
    for (int r = 0; r < s->p.robot_count; r++) {
        if (r == self) {
            continue;
        }
        phys_pose_t rp;
        sim_robot_pose(s, r, &rp);
        const double c = cos(rp.heading_rad), sn = sin(rp.heading_rad);
        const double lo[3] = {c * (o[0] - rp.x_mm) + sn * (o[1] - rp.y_mm),
                              -sn * (o[0] - rp.x_mm) + c * (o[1] - rp.y_mm), o[2]};
        const double ld[3] = {c * d[0] + sn * d[1], -sn * d[0] + c * d[1], d[2]};
        for (int k = 0; k < RENDER_ROBOT_PARTS; k++) {
            const render_box_t *b = &render_robot_parts[k];
            const double mn[3] = {b->x0, b->y0, b->z0}, mx[3] = {b->x1, b->y1, b->z1};
            /* Each face plane in turn: the nearest hit inside its rectangle. */
            for (int ax = 0; ax < 3; ax++) {
                for (int side = 0; side < 2; side++) {
                    if (ld[ax] == 0) {
                        continue;
                    }
                    const double t = ((side ? mx[ax] : mn[ax]) - lo[ax]) / ld[ax];
                    if (t <= 0 || t >= best) {
                        continue;
                    }
                    double h[3];
                    int in = 1;
                    for (int q = 0; q < 3; q++) {
                        h[q] = lo[q] + t * ld[q];
                        if (q != ax && (h[q] < mn[q] || h[q] > mx[q])) {
                            in = 0;
                        }
                    }
                    if (!in) {
                        continue;
                    }
                    best = t;
                    const int uni = k == 0 && (ax == 2 || (ax == 1 && fabs(h[0]) < 60 && h[2] > 150));
                    cls = uni ? (s->robots[r].team ? FIELD_CLASS_BLUE : FIELD_CLASS_RED) : FIELD_CLASS_UNKNOWN;
                }
            }
        }
    }
    return cls;
}

static void ray(m4 m, double u, double v, double f, double o[3], double d[3])
{
    /* Pinhole of vision/cam.h: fx from 56.9 deg, fy from 45.2 deg, centre of the image. */
    const double fy = 80.0 / tan(45.2 * PI / 360.0);
    const double cam[3] = {1.0, (104.0 - u) / f, (80.0 - v) / fy}; /* x forward, y left, z up */
    for (int i = 0; i < 3; i++) {
        o[i] = m[i][3];
        d[i] = m[i][0] * cam[0] + m[i][1] * cam[1] + m[i][2] * cam[2];
    }
}

int main(void)
{
    static sim_t s;
    sim_params_t p;
    sim_default_params(&p);
    p.cam.y_noise = 0;
    p.cam.uv_noise = 0;
    char err[256];
    sim_init(&s, &p, err, sizeof err);
    const double f = 104.0 / tan(56.9 * PI / 360.0);
    /* Poses: towards the ball and a robot, at the yellow goal and beacons, steeply down at
     * lines, panned and nodded, across the field at the far wall. */
    const pose_t poses[] = {
        {-700, 100, 0.1, -0.35, 0.2, 0.1}, {1300, 0, 0.05, -0.2, 0.3, 0.0},      {-200, -300, 1.2, -0.9, -0.4, 0.3},
        {0, 900, -1.57, -0.1, 0.0, 0.2},   {-1800, -1000, 0.6, -0.5, 0.8, -0.2}, {400, 200, 3.0, -0.3, -1.2, 0.4},
    };
    const int np = (int)(sizeof poses / sizeof poses[0]);
    sim_place_ball(&s, -300, 150, 0, 0);
    sim_place_robot(&s, 3, 300, -150, 2.5);
    long compared = 0, mismatched = 0, edges = 0;
    int first_i = -1, first_j = -1, first_pose = -1, first_got = 0, first_want = 0;
    for (int k = 0; k < np; k++) {
        /* Robot 0 carries the camera; body height as the renderer's walk posture. */
        sim_place_robot(&s, 0, poses[k].x, poses[k].y, poses[k].th);
        s.robots[0].head[0] = poses[k].tilt;
        s.robots[0].head[1] = poses[k].pan;
        s.robots[0].head[2] = poses[k].nod;
        s.robots[0].head_target.tilt_bam = sim_deg_to_bam(poses[k].tilt * 180 / PI);
        s.robots[0].head_target.pan_bam = sim_deg_to_bam(poses[k].pan * 180 / PI);
        s.robots[0].head_target.nod_bam = sim_deg_to_bam(poses[k].nod * 180 / PI);
        const hal_walk_cmd_t stand = {0, 0, 0};
        for (int r = 0; r < p.robot_count; r++) {
            sim_script(&s, r, &stand, HAL_KICK_NONE);
        }
        /* Step to the next camera frame (no motion: the head is at its target). */
        const uint32_t frames = s.cam_frames;
        while (s.cam_frames == frames) {
            sim_step(&s);
        }
        phys_pose_t rp;
        sim_robot_pose(&s, 0, &rp);
        const pose_t at = {
            rp.x_mm, rp.y_mm, rp.heading_rad, s.robots[0].head[0], s.robots[0].head[1], s.robots[0].head[2]};
        m4 m;
        camera(&at, p.walk.body_h_mm, m);
        for (int j = 0; j < RENDER_H; j++) {
            for (int i = 0; i < RENDER_W; i++) {
                double o[3], d[3];
                int want = -1, edge = 0;
                static const double off[5][2] = {{0.5, 0.5}, {0.25, 0.5}, {0.75, 0.5}, {0.5, 0.25}, {0.5, 0.75}};
                for (int q = 0; q < 5; q++) {
                    ray(m, i + off[q][0], j + off[q][1], f, o, d);
                    const int c = cast(&s, 0, o, d);
                    if (q == 0) {
                        want = c;
                    } else if (c != want) {
                        edge = 1;
                    }
                }
                if (edge) {
                    edges++;
                    continue;
                }
                compared++;
                const int got = s.images[0].cls[j * RENDER_W + i];
                if (got != want) {
                    if (mismatched == 0) {
                        first_i = i;
                        first_j = j;
                        first_pose = k;
                        first_got = got;
                        first_want = want;
                    }
                    mismatched++;
                }
            }
        }
    }
    SIM_CHECK(
        "rendered_label_matches_ray_geometry", mismatched == 0 && compared > np * RENDER_PIXELS * 8 / 10,
        "%ld of %ld pixels differ (%ld edge pixels skipped); first: pose %d pixel (%d, %d) renderer %d, geometry %d",
        mismatched, compared, edges, first_pose, first_i, first_j, first_got, first_want);
    /* The chain at zero angles by hand: lens at body centre + (67.5 + 81.06, 0, 19.5 + 80 - 14.6). */
    simcam_body_t b = {100, -50, 0, 160, 0, 0, 0, 0};
    simcam_pose_t cp;
    simcam_chain(&b, RENDER_W, RENDER_H, &cp);
    SIM_CHECK("head_chain_zero_pose_by_hand",
              fabs(cp.o[0] - (100 + 148.56)) < 1e-9 && fabs(cp.o[1] + 50) < 1e-9 &&
                  fabs(cp.o[2] - (160 + 84.9)) < 1e-9 && fabs(cp.fwd[0] - 1) < 1e-12,
              "lens at (%.3f, %.3f, %.3f)", cp.o[0], cp.o[1], cp.o[2]);
    /* The classes the image shows for each material, against the agreed ids. */
    SIM_CHECK("class_ids_agreed",
              render_mat_class(RMAT_BALL) == 3 && render_mat_class(RMAT_GOAL_CYAN) == 4 &&
                  render_mat_class(RMAT_GOAL_YELLOW) == 5 && render_mat_class(RMAT_PINK) == 6 &&
                  render_mat_class(RMAT_RED) == 7 && render_mat_class(RMAT_BLUE) == 8 &&
                  render_mat_class(RMAT_ROBOT_BODY) == 0 && render_mat_class(RMAT_FLOOR) == 1 &&
                  render_mat_class(RMAT_LINE) == 2,
              "material -> class table differs from 0 unknown .. 8 blue");
    sim_free(&s);
    return simtest_failed ? 1 : 0;
}
