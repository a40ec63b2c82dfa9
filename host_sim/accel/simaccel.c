/* simaccel.c - see simaccel.h. */
#include "simaccel.h"

#include <math.h>
#include <string.h>

#define SA_G 9.80665
#define SA_HZ 4000.0
#define SA_DT (1.0 / SA_HZ)
#define SA_SUBSTEPS 32 /* 8 ms sensor period at 4 kHz */
#define SA_M_BODY 1.4
#define SA_M_FOOT 0.05
#define SA_M_OTHER 1.6
#define SA_STANCE_H 0.105 /* rear hip height above the ground, m */

/* Assumed physical values (not measured; order-of-magnitude from materials):
 * cement under a rubber foot pad is stiff and lightly damped, smooth; the two carpets are
 * soft pile, more damped, with millimetre texture; the field carpet of 2004 a little thicker
 * and softer than the laboratory's. */
const simaccel_surface_t simaccel_surfaces[SIMACCEL_SURFACE_COUNT] = {
    {"cement", 1.5e5, 15.0, 5.0e4, 15.0, 0.9, 0.1e-3, 4e-3},
    {"field", 2.0e4, 40.0, 8.0e3, 30.0, 0.8, 1.0e-3, 6e-3},
    {"carpet", 3.0e4, 30.0, 1.0e4, 25.0, 0.7, 0.6e-3, 10e-3},
};

static const double sa_hip[4][2] = {{0.065, 0.0625}, {0.065, -0.0625}, {-0.065, 0.0625}, {-0.065, -0.0625}};
/* dt / I of the body's box inertia (1.4 kg, 0.26 x 0.12 x 0.10 m): the angular update multiplies. */
static const double sa_dt_per_inertia[3] = {SA_DT / (1.4 / 12.0 * (0.12 * 0.12 + 0.10 * 0.10)),
                                            SA_DT / (1.4 / 12.0 * (0.26 * 0.26 + 0.10 * 0.10)),
                                            SA_DT / (1.4 / 12.0 * (0.26 * 0.26 + 0.12 * 0.12))};

/* floor(x) for finite |x| < 2^62 by truncation (libm's floor is a call here, there being no
 * SSE4.1 round in the baseline): the same value but for -0.0, which gives +0.0; every use
 * below (a phase in [0, 1.5), a texture coordinate whose fraction is then squared) gives the
 * same results either way. */
static double sa_floor(double x)
{
    const double t = (double)(int64_t)x;
    return t > x ? t - 1.0 : t;
}

/* ---------------------------------------------------------------- random numbers */

static uint64_t sa_next(uint64_t *s)
{
    /* xorshift64* (Vigna) */
    uint64_t x = *s;
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    *s = x;
    return x * 2685821657736338717ull;
}

static double sa_uniform(uint64_t *s) { return (double)(sa_next(s) >> 11) * (1.0 / 9007199254740992.0); }

static double sa_gauss(uint64_t *s)
{
    double u = sa_uniform(s), v = sa_uniform(s);
    return sqrt(-2.0 * log(u + 1e-300)) * cos(6.283185307179586 * v);
}

static uint64_t sa_mix(uint64_t z)
{
    /* splitmix64 finaliser: a hash of lattice coordinates */
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/* Ground height: value noise on a lattice of the surface's wavelength, smoothstep-interpolated,
 * seeded by the run's seed, fixed in the world. */
static double sa_lattice(uint64_t seed, int64_t i, int64_t j)
{
    uint64_t h = sa_mix(seed ^ sa_mix((uint64_t)i * 0x100000001b3ull ^ sa_mix((uint64_t)j)));
    return (double)(h >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

/* Height under foot `leg` at (x, y); the cell's four lattice values are cached per foot (the
 * same numbers as hashing every time, so runs are unchanged by the cache). */
static inline __attribute__((always_inline)) double sa_ground(simaccel_t *s, int leg, double x, double y)
{
    const simaccel_surface_t *g = &s->par.surface;
    double u = x * s->inv_wavelength, v = y * s->inv_wavelength;
    double fu = sa_floor(u), fv = sa_floor(v);
    int64_t i = (int64_t)fu, j = (int64_t)fv;
    double a = u - fu, b = v - fv;
    a = a * a * (3.0 - 2.0 * a);
    b = b * b * (3.0 - 2.0 * b);
    double *h = s->cell_h[leg];
    if (!s->cell_valid[leg] || s->cell_i[leg] != i || s->cell_j[leg] != j) {
        uint64_t seed = s->par.seed * 0x2545f4914f6cdd1dull + 17u;
        h[0] = sa_lattice(seed, i, j);
        h[1] = sa_lattice(seed, i + 1, j);
        h[2] = sa_lattice(seed, i, j + 1);
        h[3] = sa_lattice(seed, i + 1, j + 1);
        s->cell_i[leg] = i;
        s->cell_j[leg] = j;
        s->cell_valid[leg] = true;
    }
    return g->texture_m * ((h[0] * (1 - a) + h[1] * a) * (1 - b) + (h[2] * (1 - a) + h[3] * a) * b);
}

/* ---------------------------------------------------------------- geometry */

/* R = Rz(yaw) Ry(pitch) Rx(roll); positive pitch is nose down (hal.h). */
static inline __attribute__((always_inline)) void sa_rot(const double ang[3], double r[3][3])
{
    double cr = cos(ang[0]), sr = sin(ang[0]), cp = cos(ang[1]), sp = sin(ang[1]);
    double cy = cos(ang[2]), sy = sin(ang[2]);
    r[0][0] = cy * cp;
    r[0][1] = cy * sp * sr - sy * cr;
    r[0][2] = cy * sp * cr + sy * sr;
    r[1][0] = sy * cp;
    r[1][1] = sy * sp * sr + cy * cr;
    r[1][2] = sy * sp * cr - cy * sr;
    r[2][0] = -sp;
    r[2][1] = cp * sr;
    r[2][2] = cp * cr;
}

static void sa_mul(double r[3][3], const double a[3], double out[3])
{
    for (int i = 0; i < 3; i++) {
        out[i] = r[i][0] * a[0] + r[i][1] * a[1] + r[i][2] * a[2];
    }
}

static void sa_mul_t(double r[3][3], const double a[3], double out[3])
{
    for (int i = 0; i < 3; i++) {
        out[i] = r[0][i] * a[0] + r[1][i] * a[1] + r[2][i] * a[2];
    }
}

static void sa_cross(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

/* What the foot commands of one sensor period share: the command is fixed for its 32
 * substeps, so the sweep of each leg (the distance the body should travel in a stance) and its
 * standing length are worked out once, by the same expressions (the same values). */
typedef struct {
    double hx[4], hy[4], len[4], front[4];
    double sweep_x[4], sweep_y[4];
} sa_gait_t;

static void sa_gait(const simaccel_t *s, const simaccel_cmd_t *cmd, sa_gait_t *g)
{
    const simaccel_params_t *p = &s->par;
    const double vx = cmd->walk.vx_mm_s * 1e-3, vy = cmd->walk.vy_mm_s * 1e-3;
    const double wz = cmd->walk.turn_bam_s * (6.283185307179586 / 65536.0);
    for (int leg = 0; leg < 4; leg++) {
        const double hx = sa_hip[leg][0], hy = sa_hip[leg][1];
        const double front = hx > 0 ? 1.0 : 0.0;
        g->hx[leg] = hx;
        g->hy[leg] = hy;
        g->front[leg] = front;
        g->len[leg] = SA_STANCE_H - front * p->lean_m;
        g->sweep_x[leg] = (vx - wz * hy) * p->period_s * p->duty;
        g->sweep_y[leg] = (vy + wz * hx) * p->period_s * p->duty;
    }
}

/* Commanded foot position relative to the body centre, body frame: trot, diagonal pairs
 * LF+RH and RF+LH half a period apart; stance sweeps the foot back by the distance the body
 * should travel, swing brings it forward and lifts it. A kick keeps all feet down, bends the
 * front legs and pushes with the rear ones (a lunge); bump is its profile now,
 * sin(pi kick_t / 0.6), the same for every leg. */
static inline __attribute__((always_inline)) void sa_foot_cmd(const simaccel_t *s, const sa_gait_t *g, double bump,
                                                              int leg, double out[3])
{
    const simaccel_params_t *p = &s->par;
    const double front = g->front[leg];
    const double len = g->len[leg];
    out[0] = g->hx[leg];
    out[1] = g->hy[leg];
    if (s->kick_t >= 0.0) {
        out[0] += front > 0 ? 0.01 * bump : -0.03 * bump;
        out[2] = -(len - front * 0.025 * bump);
        return;
    }
    const double sweep_x = g->sweep_x[leg], sweep_y = g->sweep_y[leg];
    double ph = s->phase + ((leg == 0 || leg == 3) ? 0.0 : 0.5);
    ph -= sa_floor(ph);
    double z = 0.0;
    if (ph < p->duty) {
        double u = ph * s->inv_stance;
        out[0] += (0.5 - u) * sweep_x;
        out[1] += (0.5 - u) * sweep_y;
    } else {
        double u = (ph - p->duty) * s->inv_swing;
        out[0] += (u - 0.5) * sweep_x;
        out[1] += (u - 0.5) * sweep_y;
        z = p->lift_m * sin(3.141592653589793 * u);
    }
    out[2] = -len + z;
}

/* The kick's profile for sa_foot_cmd (0 when no kick runs: then it is not used). */
static double sa_bump(const simaccel_t *s)
{
    if (s->kick_t < 0.0) {
        return 0.0;
    }
    double u = s->kick_t / 0.6;
    return sin(3.141592653589793 * u);
}

/* ---------------------------------------------------------------- set-up */

void simaccel_params_default(simaccel_params_t *p, simaccel_surface_id_t surface, simaccel_situation_t situation,
                             uint64_t seed)
{
    memset(p, 0, sizeof *p);
    p->surface = simaccel_surfaces[surface < SIMACCEL_SURFACE_COUNT ? surface : 0];
    p->situation = situation;
    p->seed = seed ? seed : 1u;
    p->period_s = 0.5; /* assumed: trot period of the CMPack'04 walk */
    p->duty = 0.55;
    p->lift_m = 0.02;
    p->lean_m = 0.012; /* about 5 degrees nose down */
    p->k_leg_n_m = 2500.0;
    p->c_leg_ns_m = 10.0;
    p->noise_mm_s2 = 30.0;
    p->lsb_mm_s2 = 2.0 * SA_G * 1000.0 / 2048.0; /* assumed 12-bit over +-2 g */
    p->range_mm_s2 = 2.0 * SA_G * 1000.0;
}

static void sa_place_wall(simaccel_t *s)
{
    /* a wall just touching the body's front, its normal within +-40 degrees of the heading, or
     * where the world's wall is (the draw is made either way: the stream stays the same) */
    const double drawn_rad = (sa_uniform(&s->rng) - 0.5) * 1.4;
    double a = s->ang[2] + (s->wall_rel_known ? s->wall_rel_rad : drawn_rad);
    s->wall_n[0] = cos(a);
    s->wall_n[1] = sin(a);
    double fx = s->p[0] + 0.12 * cos(s->ang[2]), fy = s->p[1] + 0.12 * sin(s->ang[2]);
    s->wall_d = s->wall_n[0] * fx + s->wall_n[1] * fy + 0.005;
    s->wall_free_s = 0.0;
}

void simaccel_init(simaccel_t *s, const simaccel_params_t *p)
{
    memset(s, 0, sizeof *s);
    s->par = *p;
    s->inv_wavelength = 1.0 / p->surface.wavelength_m;
    s->inv_kt = 1.0 / p->surface.kt_n_m;
    s->inv_stance = 1.0 / p->duty;
    s->inv_swing = 1.0 / (1.0 - p->duty);
    s->rng = sa_mix(p->seed ^ 0x5a5a5a5aull) | 1u;
    s->kick_t = -1.0;
    s->p[2] = SA_STANCE_H - 0.004; /* roughly settled under its weight */
    s->ang[1] = atan2(p->lean_m, 0.13);
    double r[3][3];
    sa_rot(s->ang, r);
    simaccel_cmd_t none;
    memset(&none, 0, sizeof none);
    sa_gait_t gait;
    sa_gait(s, &none, &gait);
    for (int i = 0; i < 4; i++) {
        double c[3], w[3];
        sa_foot_cmd(s, &gait, sa_bump(s), i, c);
        sa_mul(r, c, w);
        for (int k = 0; k < 3; k++) {
            s->fp[i][k] = s->p[k] + w[k];
        }
        s->fp[i][2] = sa_ground(s, i, s->fp[i][0], s->fp[i][1]) + 0.001;
    }
    s->phase = sa_uniform(&s->rng);
    s->drive_dir = sa_uniform(&s->rng) * 6.283185307179586;
    s->q2[0] = s->p[0] + 0.13;
    s->q2[1] = s->p[1];
    if (p->situation == SIMACCEL_WALL) {
        sa_place_wall(s);
    }
}

/* ---------------------------------------------------------------- dynamics */

static void sa_substep(simaccel_t *s, const sa_gait_t *gait, double spec_body[3])
{
    const simaccel_params_t *p = &s->par;
    const simaccel_surface_t *g = &p->surface;
    double r[3][3];
    sa_rot(s->ang, r);
    double fb[3] = {s->ext_f[0], s->ext_f[1], s->ext_f[2] - SA_M_BODY * SA_G};
    double tq[3] = {0, 0, 0};
    const double bump = sa_bump(s);
    for (int i = 0; i < 4; i++) {
        double c_b[3], c_w[3], cmdp[3], cmdv[3];
        sa_foot_cmd(s, gait, bump, i, c_b);
        sa_mul(r, c_b, c_w);
        for (int k = 0; k < 3; k++) {
            cmdp[k] = s->p[k] + c_w[k];
            cmdv[k] = s->have_prev ? (cmdp[k] - s->cmd_prev[i][k]) * SA_HZ : s->v[k];
            s->cmd_prev[i][k] = cmdp[k];
        }
        double fs[3]; /* servo force on the foot */
        for (int k = 0; k < 3; k++) {
            fs[k] = p->k_leg_n_m * (cmdp[k] - s->fp[i][k]) + p->c_leg_ns_m * (cmdv[k] - s->fv[i][k]);
        }
        double ff[3] = {fs[0], fs[1], fs[2] - SA_M_FOOT * SA_G};
        double gh = sa_ground(s, i, s->fp[i][0], s->fp[i][1]);
        double pen = gh - s->fp[i][2];
        if (pen > 0.0) {
            double n = g->k_n_m * pen - g->c_ns_m * s->fv[i][2];
            n = n > 0.0 ? n : 0.0;
            if (!s->contact[i]) {
                s->contact[i] = true;
                s->anchor[i][0] = s->fp[i][0];
                s->anchor[i][1] = s->fp[i][1];
            }
            double ft[2];
            for (int k = 0; k < 2; k++) {
                ft[k] = -g->kt_n_m * (s->fp[i][k] - s->anchor[i][k]) - g->ct_ns_m * s->fv[i][k];
            }
            const double mag2 = ft[0] * ft[0] + ft[1] * ft[1], lim = g->mu * n;
            if (mag2 > lim * lim && mag2 > 0.0) { /* slip: the anchor follows the foot */
                double sc = lim / sqrt(mag2);
                for (int k = 0; k < 2; k++) {
                    ft[k] *= sc;
                    s->anchor[i][k] = s->fp[i][k] + ft[k] * s->inv_kt;
                }
            }
            ff[0] += ft[0];
            ff[1] += ft[1];
            ff[2] += n;
        } else {
            s->contact[i] = false;
        }
        for (int k = 0; k < 3; k++) {
            s->fv[i][k] += ff[k] * (SA_DT / SA_M_FOOT);
            s->fp[i][k] += s->fv[i][k] * SA_DT;
        }
        /* reaction on the body at the hip */
        double hip_b[3] = {sa_hip[i][0], sa_hip[i][1], 0.0}, hip_w[3], t[3];
        double fr[3] = {-fs[0], -fs[1], -fs[2]};
        sa_mul(r, hip_b, hip_w);
        sa_cross(hip_w, fr, t);
        for (int k = 0; k < 3; k++) {
            fb[k] += fr[k];
            tq[k] += t[k];
        }
    }
    /* situations */
    if (p->situation == SIMACCEL_WALL) {
        static const double pts[3][3] = {{0.12, 0.0, 0.02}, {0.10, 0.06, 0.0}, {0.10, -0.06, 0.0}};
        bool touching = false;
        for (int j = 0; j < 3; j++) {
            double pw[3], vw[3], om[3];
            sa_mul(r, pts[j], pw);
            om[0] = s->w[0];
            om[1] = s->w[1];
            om[2] = s->w[2];
            double om_w[3];
            sa_mul(r, om, om_w);
            sa_cross(om_w, pw, vw);
            const double q[2] = {s->p[0] + pw[0], s->p[1] + pw[1]};
            const double qv[3] = {s->v[0] + vw[0], s->v[1] + vw[1], s->v[2] + vw[2]};
            double pen = s->wall_n[0] * q[0] + s->wall_n[1] * q[1] - s->wall_d;
            if (pen <= 0.0) {
                continue;
            }
            touching = true;
            double vn = s->wall_n[0] * qv[0] + s->wall_n[1] * qv[1];
            double fn = 2.0e4 * pen + 30.0 * vn;
            fn = fn > 0.0 ? fn : 0.0;
            const double tdir[2] = {-s->wall_n[1], s->wall_n[0]};
            double vt = tdir[0] * qv[0] + tdir[1] * qv[1];
            double fr = -0.3 * fn * tanh(vt / 0.01);
            double fz = -0.3 * fn * tanh(qv[2] / 0.01);
            double f[3] = {-fn * s->wall_n[0] + fr * tdir[0], -fn * s->wall_n[1] + fr * tdir[1], fz};
            double t[3];
            sa_cross(pw, f, t);
            for (int k = 0; k < 3; k++) {
                fb[k] += f[k];
                tq[k] += t[k];
            }
        }
        s->wall_free_s = touching ? 0.0 : s->wall_free_s + SA_DT;
    } else if (p->situation == SIMACCEL_HOOKED) {
        double kb[3] = {0.13, 0.0, 0.0}, kw[3], om[3] = {s->w[0], s->w[1], s->w[2]}, om_w[3], vk[3];
        sa_mul(r, kb, kw);
        sa_mul(r, om, om_w);
        sa_cross(om_w, kw, vk);
        double f[3] = {0, 0, 0};
        for (int k = 0; k < 2; k++) {
            double d = s->q2[k] - (s->p[k] + kw[k]);
            double dv = s->v2[k] - (s->v[k] + vk[k]);
            f[k] = 800.0 * d + 10.0 * dv;
        }
        double drive = 6.0;
        const double f2[2] = {-f[0] + drive * cos(s->drive_dir) - 20.0 * s->v2[0],
                              -f[1] + drive * sin(s->drive_dir) - 20.0 * s->v2[1]};
        for (int k = 0; k < 2; k++) {
            s->v2[k] += f2[k] / SA_M_OTHER * SA_DT;
            s->q2[k] += s->v2[k] * SA_DT;
        }
        double t[3];
        sa_cross(kw, f, t);
        for (int k = 0; k < 3; k++) {
            fb[k] += f[k];
            tq[k] += t[k];
        }
    }
    /* body */
    double a[3];
    for (int k = 0; k < 3; k++) {
        a[k] = fb[k] * (1.0 / SA_M_BODY);
        s->v[k] += a[k] * SA_DT;
        s->p[k] += s->v[k] * SA_DT;
    }
    double tb[3];
    sa_mul_t(r, tq, tb);
    for (int k = 0; k < 3; k++) {
        s->w[k] += tb[k] * sa_dt_per_inertia[k];
        s->ang[k] += s->w[k] * SA_DT; /* small roll/pitch: body rates ~ Euler rates */
    }
    /* specific force in body axes: R^T (a - g), g = (0, 0, -G) */
    double sf[3] = {a[0], a[1], a[2] + SA_G};
    sa_mul_t(r, sf, spec_body);
    s->have_prev = true;
}

void simaccel_step(simaccel_t *s, const simaccel_cmd_t *cmd, const double ext_force_n[3], int32_t accel_mm_s2[3])
{
    for (int k = 0; k < 3; k++) {
        s->ext_f[k] = ext_force_n ? ext_force_n[k] : 0.0;
    }
    double acc[3] = {0, 0, 0};
    sa_gait_t gait;
    sa_gait(s, cmd, &gait);
    for (int n = 0; n < SA_SUBSTEPS; n++) {
        if (cmd->kick && s->kick_t < 0.0) {
            s->kick_t = 0.0;
        }
        double sf[3];
        sa_substep(s, &gait, sf);
        for (int k = 0; k < 3; k++) {
            acc[k] += sf[k];
        }
        s->t_s += SA_DT;
        if (s->kick_t >= 0.0) {
            s->kick_t += SA_DT;
            if (s->kick_t >= 0.6) {
                s->kick_t = -1.0;
            }
        } else {
            s->phase += SA_DT / s->par.period_s;
            s->phase -= sa_floor(s->phase);
        }
        if (s->par.situation == SIMACCEL_HOOKED) {
            /* the other robot's heading wanders: an Ornstein-Uhlenbeck turn rate */
            s->drive_rate += -s->drive_rate * SA_DT / 0.5 + 2.0 * sqrt(SA_DT) * sa_gauss(&s->rng);
            s->drive_dir += s->drive_rate * SA_DT;
        }
    }
    if (s->par.situation == SIMACCEL_WALL && s->wall_free_s > 0.3) {
        sa_place_wall(s); /* the robot walked off the wall: it runs into the wall again */
    }
    for (int k = 0; k < 3; k++) {
        double mm = acc[k] / SA_SUBSTEPS * 1000.0 + s->par.noise_mm_s2 * sa_gauss(&s->rng);
        double lim = s->par.range_mm_s2;
        mm = mm > lim ? lim : (mm < -lim ? -lim : mm);
        double lsb = s->par.lsb_mm_s2 > 0.0 ? s->par.lsb_mm_s2 : 1.0;
        accel_mm_s2[k] = (int32_t)lrint(lsb * nearbyint(mm / lsb));
    }
}

/* ---------------------------------------------------------------- commands */

void simaccel_cmdgen_init(simaccel_cmdgen_t *g, bool march, uint64_t seed)
{
    memset(g, 0, sizeof *g);
    g->rng = sa_mix(seed + 99u) | 1u;
    g->march = march;
}

const simaccel_cmd_t *simaccel_cmdgen_next(simaccel_cmdgen_t *g, double dt_s)
{
    g->t_s += dt_s;
    if (g->march) {
        memset(&g->cmd, 0, sizeof g->cmd);
        return &g->cmd;
    }
    if (g->kick_left_s > 0.0) {
        g->kick_left_s -= dt_s;
        g->cmd.kick = g->kick_left_s > 0.0;
        return &g->cmd;
    }
    if (g->t_s >= g->next_change_s) {
        g->next_change_s = g->t_s + 1.0 + 2.0 * sa_uniform(&g->rng);
        g->cmd.kick = false;
        if (sa_uniform(&g->rng) < 0.15) { /* a kick (0.6 s motion) */
            g->kick_left_s = 0.6;
            g->cmd.kick = true;
            memset(&g->cmd.walk, 0, sizeof g->cmd.walk);
            return &g->cmd;
        }
        double u = sa_uniform(&g->rng);
        g->cmd.walk.vx_mm_s = (int32_t)(u < 0.2 ? 0.0 : 50.0 + 200.0 * sa_uniform(&g->rng));
        g->cmd.walk.vy_mm_s = (int32_t)(60.0 * (2.0 * sa_uniform(&g->rng) - 1.0));
        g->cmd.walk.turn_bam_s = (int32_t)(65536.0 / 6.283185307179586 * 1.5 * (2.0 * sa_uniform(&g->rng) - 1.0));
    }
    return &g->cmd;
}
