/* sim.c - the simulated game; see sim.h. */
#define _POSIX_C_SOURCE 199309L
#include "sim.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "camcalib_file.h"
#include "scenario.h"
#include "telem.h"

#define SIM_PI 3.14159265358979323846
#define DEG (SIM_PI / 180.0)

static double wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int32_t sim_deg_to_bam(double deg) { return (int32_t)lround(deg * 65536.0 / 360.0); }

double sim_bam_to_rad(int32_t bam) { return (double)bam * (2.0 * SIM_PI / 65536.0); }

double sim_wrap_pi(double a)
{
    while (a > SIM_PI) {
        a -= 2 * SIM_PI;
    }
    while (a < -SIM_PI) {
        a += 2 * SIM_PI;
    }
    return a;
}

void sim_base_params(sim_params_t *p)
{
    memset(p, 0, sizeof *p);
    p->field = &field_2004; /* the field the scenario's positions are checked against */
    p->body = (phys_robot_params_t){.half_length_mm = 110,
                                    .half_width_mm = 80,
                                    .head_x_mm = 140,
                                    .head_radius_mm = 45,
                                    .mass_kg = 1.6,
                                    .max_accel_mm_s2 = 2000,
                                    .max_alpha_rad_s2 = 1440 * DEG,
                                    .friction = 0.5};
    p->accel_model = true;
    p->threads = 1;
}

void sim_default_params(sim_params_t *p)
{
    scenario_out_t o;
    scenario_defaults(p, &o);
}

/* The referee's numbers and the faults: 0, or -1 with what is wrong in err. */
static int sim_check_extras(const sim_params_t *p, char *err, size_t err_len)
{
    const ref_params_t *r = &p->referee;
    if (r->on && !(r->half_s > 0 && r->initial_s >= 0 && r->ready_s > 0 && r->set_s >= 0 && r->break_s >= 0 &&
                   r->penalty_s >= 0 && r->packet_every_s > 0 && r->defender_s >= 0 && r->holding_s > 0 &&
                   r->pushing_s > 0 && r->stuck_s > 0)) {
        snprintf(err, err_len,
                 "referee: a time out of range (half_s, ready_s, packet_every_s, holding_s, "
                 "pushing_s, stuck_s > 0; the rest >= 0)");
        return -1;
    }
    if (p->fault_count < 0 || p->fault_count > SIM_MAX_FAULTS) {
        snprintf(err, err_len, "faults: %d (0..%d)", p->fault_count, SIM_MAX_FAULTS);
        return -1;
    }
    for (int k = 0; k < p->fault_count; k++) {
        const sim_fault_t *f = &p->faults[k];
        if (f->robot < 0 || f->robot >= p->robot_count || f->kind < 0 || f->kind >= SIM_FAULT_KINDS ||
            !(f->from_s >= 0) || !(f->to_s == 0 || f->to_s > f->from_s)) {
            snprintf(err, err_len, "fault %d: robot %d (0..%d), from %g s, to %g s (0: for good, else after from)", k,
                     f->robot, p->robot_count - 1, f->from_s, f->to_s);
            return -1;
        }
    }
    return 0;
}

static void place_all(sim_t *s)
{
    for (int i = 0; i < s->p.robot_count; i++) {
        const sim_start_t *st = &s->p.start[i];
        sim_place_robot(s, i, st->x_mm, st->y_mm, st->heading_deg * DEG);
    }
    sim_place_ball(s, s->p.ball_x_mm, s->p.ball_y_mm, 0, 0);
}

int sim_init(sim_t *s, const sim_params_t *p, char *err, size_t err_len)
{
    telem_t *keep = s->telem;
    memset(s, 0, sizeof *s);
    s->telem = keep;
    s->p = *p;
    if (p->robot_count < 0 || p->robot_count > SIM_MAX_ROBOTS || p->dt_us <= 0 || p->field == NULL) {
        snprintf(err, err_len, "robot count %d (0..%d), dt %lld us", p->robot_count, SIM_MAX_ROBOTS,
                 (long long)p->dt_us);
        return -1;
    }
    s->phys = phys_create();
    if (s->phys == NULL) {
        snprintf(err, err_len, "out of memory");
        return -1;
    }
    field_pt_t poly[FIELD_MAX_OUTLINE];
    size_t n = 0;
    field_wall_outline(p->field, poly, NULL, FIELD_MAX_OUTLINE, &n);
    double xy[2 * FIELD_MAX_OUTLINE];
    for (size_t i = 0; i < n; i++) {
        xy[2 * i] = poly[i].x_mm;
        xy[2 * i + 1] = poly[i].y_mm;
    }
    if (!phys_add_wall_loop(s->phys, xy, n, 0.0)) {
        snprintf(err, err_len, "physics: the field's wall outline was refused");
        phys_destroy(s->phys);
        s->phys = NULL;
        return -1;
    }
    memcpy(s->wall_xy, xy, sizeof(double) * 2 * n);
    s->wall_n = n;
    if (!(p->radio.loss >= 0 && p->radio.loss <= 1 && p->radio.duplicate >= 0 && p->radio.duplicate <= 1 &&
          p->radio.delay_ms >= 0 && p->radio.delay_ms <= 10000)) {
        snprintf(err, err_len, "radio: loss %g, duplicate %g (0..1), delay %g ms (0..10000)", p->radio.loss,
                 p->radio.duplicate, p->radio.delay_ms);
        phys_destroy(s->phys);
        s->phys = NULL;
        return -1;
    }
    s->p.ball.radius_mm = p->field->ball_radius_mm;
    if (!phys_set_ball(s->phys, &s->p.ball, p->ball_x_mm, p->ball_y_mm)) {
        snprintf(err, err_len, "physics: ball at (%.0f, %.0f) mm refused", p->ball_x_mm, p->ball_y_mm);
        phys_destroy(s->phys);
        s->phys = NULL;
        return -1;
    }
    phys_robot_params_t body = p->body;
    body.max_accel_mm_s2 = p->walk.accel_mm_s2;
    body.max_alpha_rad_s2 = p->walk.alpha_deg_s2 * DEG;
    for (int i = 0; i < p->robot_count; i++) {
        const sim_start_t *st = &p->start[i];
        sim_robot_t *r = &s->robots[i];
        if (st->number < 1 || st->number > FIELD_TEAM_SIZE || st->team > 1 ||
            !field_point_inside(p->field, (int32_t)st->x_mm, (int32_t)st->y_mm)) {
            snprintf(err, err_len, "robot %d: team %u number %u at (%.0f, %.0f) mm is not a valid start", i, st->team,
                     st->number, st->x_mm, st->y_mm);
            phys_destroy(s->phys);
            s->phys = NULL;
            return -1;
        }
        const sim_cam_fault_t *cf = &p->cam_fault[i];
        if (!(cf->drop >= 0 && cf->drop <= 1 && cf->freeze >= 0 && cf->freeze <= 1 && cf->drop + cf->freeze <= 1)) {
            snprintf(err, err_len, "robot %d: camera faults drop %g, freeze %g (each 0..1, together at most 1)", i,
                     cf->drop, cf->freeze);
            phys_destroy(s->phys);
            s->phys = NULL;
            return -1;
        }
        r->team = st->team;
        r->number = st->number;
        r->body = phys_add_robot(s->phys, &body, st->x_mm, st->y_mm, st->heading_deg * DEG);
        if (r->body < 0) {
            snprintf(err, err_len, "robot %d: physics refused its body", i);
            phys_destroy(s->phys);
            s->phys = NULL;
            return -1;
        }
        hal_host_init(&r->hal);
        simaccel_params_t ap;
        simaccel_params_default(&ap, SIMACCEL_FIELD, SIMACCEL_PLAYING, p->seed * 131u + (uint64_t)i + 1u);
        simaccel_init(&r->accel, &ap);
        camerr_robot_init(&r->cerr, &p->camerr, p->seed, i, p->accel_model ? &r->accel : NULL);
        cam_calib_t calib;
        memset(&calib, 0, sizeof calib);
        if (p->camerr.calibrated) {
            camerr_perfect_calib(&r->cerr, &calib);
        } else if (p->camerr.calib_file[0] != '\0') {
            if (camcalib_load_robot(p->camerr.calib_file, i, (unsigned long long)p->seed, &calib, err, err_len) !=
                CAMCALIB_OK) {
                phys_destroy(s->phys);
                s->phys = NULL;
                return -1;
            }
        }
        const robot_params_t rp = {.team = (robot_team_t)st->team,
                                   .number = st->number,
                                   .swap_sides = p->red_attacks_x < 0,
                                   .color_table = p->color_table,
                                   .color_table_len = p->color_table_len,
                                   .max_fwd_mm_s = p->robot_max_fwd_mm_s,
                                   .all_chase = p->all_chase[st->team],
                                   .potential_fields = p->potential[st->team],
                                   .kick_select = p->kick_select[st->team],
                                   .kick_lib = p->kick_lib,
                                   .kick_lib_len = p->kick_lib_len,
                                   .lab_mode = p->lab_mode,
                                   .lab_kick = p->lab_kick,
                                   .cam_calib = calib,
                                   .seed = p->seed};
        r->rp = rp;
        const robot_status_t rs = robot_init(&r->fw, &r->hal, &rp);
        if (rs != ROBOT_OK) {
            snprintf(err, err_len, "robot %d: %s", i,
                     rs == ROBOT_ERR_TABLE ? "the colour table was refused (corrupt or wrong format)"
                     : rs == ROBOT_ERR_KICKLIB
                         ? "the kick library was refused (corrupt or wrong format)"
                         : "robot_init refused its parameters (team, number, speed, lab, camera calibration)");
            phys_destroy(s->phys);
            s->phys = NULL;
            return -1;
        }
        r->odo[0] = st->x_mm;
        r->odo[1] = st->y_mm;
        r->odo[2] = st->heading_deg * DEG;
        r->last_x = st->x_mm;
        r->last_y = st->y_mm;
        r->situation = SIMACCEL_PLAYING;
        r->contact_free_s = 1e9;
    }
    if (sim_check_extras(p, err, err_len) != 0) {
        sim_free(s);
        return -1;
    }
    if (p->render) {
        s->render = malloc(sizeof *s->render);
        s->images = calloc((size_t)(p->robot_count > 0 ? p->robot_count : 1), sizeof *s->images);
        if (s->render == NULL || s->images == NULL || render_init(s->render, p->field, &p->cam) != 0) {
            snprintf(err, err_len, "renderer: out of memory or field too large");
            sim_free(s);
            return -1;
        }
        s->pool = simpool_create(p->threads);
        if (s->pool == NULL) {
            snprintf(err, err_len, "renderer: cannot start %d threads (1..%d)", p->threads, SIMPOOL_MAX_THREADS);
            sim_free(s);
            return -1;
        }
    }
    fix_rng_seed_stream(&s->kick_rng, p->seed, 0x6b69636bu);
    fix_rng_seed_stream(&s->radio_rng, p->seed, 0x72616469u);
    fix_rng_seed_stream(&s->cam_fault_rng, p->seed, 0x63616d66u);
    s->scene.robot_count = p->robot_count;
    place_all(s);
    if (p->referee.on) {
        ref_init(s);
    }
    return 0;
}

void sim_free(sim_t *s)
{
    if (s->phys != NULL) {
        phys_destroy(s->phys);
    }
    simpool_destroy(s->pool);
    s->pool = NULL;
    free(s->render);
    free(s->images);
    s->phys = NULL;
    s->render = NULL;
    s->images = NULL;
}

void sim_robot_pose(const sim_t *s, int i, phys_pose_t *out) { phys_robot_pose(s->phys, s->robots[i].body, out); }

void sim_ball(const sim_t *s, phys_pose_t *out) { phys_ball_pose(s->phys, out); }

void sim_script(sim_t *s, int i, const hal_walk_cmd_t *walk, hal_kick_t kick)
{
    sim_robot_t *r = &s->robots[i];
    r->scripted = true;
    r->script_walk = *walk;
    r->script_kick = kick;
}

void sim_place_robot(sim_t *s, int i, double x, double y, double heading)
{
    sim_robot_t *r = &s->robots[i];
    phys_robot_set(s->phys, r->body, x, y, heading);
    r->odo[0] = x;
    r->odo[1] = y;
    r->odo[2] = heading;
    r->last_x = x;
    r->last_y = y;
}

void sim_place_ball(sim_t *s, double x, double y, double vx, double vy) { phys_ball_set(s->phys, x, y, vx, vy); }

/* ---------------------------------------------------------------- commands and kicks */

static double clampd(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }

/* A standard normal deviate from the kick stream (Box-Muller over two 32-bit draws). */
static double kick_gauss(sim_t *s)
{
    const double u1 = ((double)fix_rng_u32(&s->kick_rng) + 0.5) / 4294967296.0;
    const double u2 = (double)fix_rng_u32(&s->kick_rng) / 4294967296.0;
    return sqrt(-2.0 * log(u1)) * cos(2 * SIM_PI * u2);
}

/* The launch speed that makes the ball stop dist_mm away under the rolling resistance:
 * bisection on phys' discrete stopping distance (monotone in v0). */
static double launch_speed(const sim_t *s, double dist_mm)
{
    const double dt = (double)s->p.dt_us * 1e-6;
    double lo = 0, hi = sqrt(2.0 * s->p.ball.roll_decel_mm_s2 * dist_mm) * 2 + 10;
    for (int k = 0; k < 60; k++) {
        const double mid = 0.5 * (lo + hi);
        if (phys_ball_stop_distance_mm(s->phys, mid, dt) < dist_mm) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return 0.5 * (lo + hi);
}

static void try_kick(sim_t *s, int i, hal_kick_t kick)
{
    sim_robot_t *r = &s->robots[i];
    if (kick <= HAL_KICK_NONE || kick >= HAL_KICK_COUNT || s->t_us < r->kick_until_us) {
        return;
    }
    r->stats.kicks_requested++;
    const sim_kick_t *k = &s->p.kicks[kick];
    r->kick_until_us = s->t_us + (int64_t)(k->duration_s * 1e6);
    phys_pose_t rp, bp;
    sim_robot_pose(s, i, &rp);
    sim_ball(s, &bp);
    const double c = cos(rp.heading_rad), sn = sin(rp.heading_rad);
    const double dx = bp.x_mm - rp.x_mm, dy = bp.y_mm - rp.y_mm;
    const double lx = c * dx + sn * dy, ly = -sn * dx + c * dy;
    /* The draw happens for every kick made, in order, so the stream stays reproducible. */
    if (lx < k->zone_x0 || lx > k->zone_x1 || ly < k->zone_y0 || ly > k->zone_y1) {
        return;
    }
    const double ang = k->angle_deg + k->angle_sigma_deg * kick_gauss(s);
    double dist = k->dist_mm + k->dist_sigma_mm * kick_gauss(s);
    dist = dist < 50 ? 50 : dist;
    const double dir = sim_wrap_pi(rp.heading_rad - ang * DEG); /* report's + = right = clockwise */
    const double v0 = launch_speed(s, dist);
    sim_place_ball(s, bp.x_mm, bp.y_mm, v0 * cos(dir), v0 * sin(dir));
    r->stats.kicks_made++;
    sim_kick_event_t *e = &s->last_kick;
    e->t_us = s->t_us;
    e->robot = i;
    e->kick = kick;
    e->from_x = bp.x_mm;
    e->from_y = bp.y_mm;
    e->angle_rad = dir;
    e->dist_mm = dist;
    e->stop_x = bp.x_mm + dist * cos(dir);
    e->stop_y = bp.y_mm + dist * sin(dir);
    s->kicks[s->kick_events % SIM_KICKS_KEPT] = *e;
    s->kick_events++;
    if (s->telem != NULL) {
        telem_kick(s->telem, s->t_us, r->team, r->number, kick, dir, dist, e->stop_x, e->stop_y);
    }
}

/* Applies a firmware answer: walk within the limits, head targets within the joint ranges,
 * kicks; `radio` is what the HAL's queue said to its packet (hal_host_deliver_*). */
static void apply(sim_t *s, int i, const hal_commands_t *out, hal_status_t radio)
{
    sim_robot_t *r = &s->robots[i];
    if (out->walk_valid) {
        const sim_walk_t *w = &s->p.walk;
        r->walk.vx_mm_s = (int32_t)clampd(out->walk.vx_mm_s, -w->back_mm_s, w->fwd_mm_s);
        r->walk.vy_mm_s = (int32_t)clampd(out->walk.vy_mm_s, -w->side_mm_s, w->side_mm_s);
        const double tb = w->turn_deg_s * 65536.0 / 360.0;
        r->walk.turn_bam_s = (int32_t)clampd(out->walk.turn_bam_s, -tb, tb);
    }
    if (out->head_valid) {
        r->head_target.tilt_bam = (int32_t)clampd(out->head.tilt_bam, sim_deg_to_bam(-75), 0);
        r->head_target.pan_bam = (int32_t)clampd(out->head.pan_bam, sim_deg_to_bam(-88), sim_deg_to_bam(88));
        r->head_target.nod_bam = (int32_t)clampd(out->head.nod_bam, sim_deg_to_bam(-15), sim_deg_to_bam(45));
    }
    try_kick(s, i, out->kick);
    if (radio != HAL_OK) {
        r->stats.radio_refused++; /* the HAL's queue refused the packet (full or too long) */
    }
}

void sim_apply(sim_t *s, int i, const hal_commands_t *out) { apply(s, i, out, HAL_OK); }

/* Poses of all robots at one sensor step, with their heading's cos and sin: the contact tests
 * of every robot against every other read them (computed once, the same values as before). */
typedef struct {
    phys_pose_t pose[SIM_MAX_ROBOTS];
    double c[SIM_MAX_ROBOTS], sn[SIM_MAX_ROBOTS];
} pose_cache_t;

static void pose_cache_fill(const sim_t *s, pose_cache_t *pc)
{
    for (int j = 0; j < s->p.robot_count; j++) {
        sim_robot_pose(s, j, &pc->pose[j]);
        pc->c[j] = cos(pc->pose[j].heading_rad);
        pc->sn[j] = sin(pc->pose[j].heading_rad);
    }
}

/* hypot(dx, dy) < lim, exactly as written, without hypot in the clear cases: hypot is within
 * one ulp of the true length and dx^2 + dy^2 within a few, so only lengths within 1e-9 of lim
 * need the real call (there are about 100 of these tests per robot and sensor step). */
static bool len_below(double dx, double dy, double lim)
{
    const double d2 = dx * dx + dy * dy, lo = lim * (1.0 - 1e-9), hi = lim * (1.0 + 1e-9);
    if (d2 < lo * lo) {
        return true;
    }
    if (d2 > hi * hi) {
        return false;
    }
    return hypot(dx, dy) < lim;
}

/* The point (px, py) is closer than lim to the segment a-b. */
/* Where on segment a + t e (t in [0, 1]) the point p is nearest: t. */
static double seg_t(double px, double py, double ax, double ay, double ex, double ey)
{
    return clampd(((px - ax) * ex + (py - ay) * ey) / (ex * ex + ey * ey), 0, 1);
}

static bool seg_near(double px, double py, double ax, double ay, double bx, double by, double lim)
{
    const double ex = bx - ax, ey = by - ay;
    const double t = seg_t(px, py, ax, ay, ex, ey);
    return len_below(px - ax - t * ex, py - ay - t * ey, lim);
}

/* The point is closer than lim to the wall outline. */
static bool wall_near(const sim_t *s, double x, double y, double lim)
{
    for (size_t k = 0; k < s->wall_n; k++) {
        const size_t j = (k + 1) % s->wall_n;
        if (seg_near(x, y, s->wall_xy[2 * k], s->wall_xy[2 * k + 1], s->wall_xy[2 * j], s->wall_xy[2 * j + 1], lim)) {
            return true;
        }
    }
    return false;
}

/* The normal of the wall segment nearest robot i's head, pointing from the robot into the wall,
 * as an angle relative to the robot's heading (rad): the accelerometer model's wall then stands
 * where the field's does, so a head-on push and a glancing one feel as they are. */
static double wall_rel_heading_rad(const sim_t *s, const pose_cache_t *pc, int i)
{
    const phys_pose_t *pp = &pc->pose[i];
    const double c = pc->c[i], sn = pc->sn[i];
    const double hx = pp->x_mm + c * s->p.body.head_x_mm, hy = pp->y_mm + sn * s->p.body.head_x_mm;
    double best = INFINITY, nx = c, ny = sn;
    for (size_t k = 0; k < s->wall_n; k++) {
        const size_t j = (k + 1) % s->wall_n;
        const double ax = s->wall_xy[2 * k], ay = s->wall_xy[2 * k + 1];
        const double ex = s->wall_xy[2 * j] - ax, ey = s->wall_xy[2 * j + 1] - ay;
        const double len2 = ex * ex + ey * ey;
        if (len2 <= 0) {
            continue;
        }
        const double t = seg_t(hx, hy, ax, ay, ex, ey);
        const double qx = ax + t * ex, qy = ay + t * ey;
        const double d2 = (hx - qx) * (hx - qx) + (hy - qy) * (hy - qy);
        if (d2 < best) {
            best = d2;
            const double inv = 1.0 / sqrt(len2);
            const double sgn = (-ey * (qx - pp->x_mm) + ex * (qy - pp->y_mm)) >= 0 ? 1.0 : -1.0;
            nx = -ey * inv * sgn;
            ny = ex * inv * sgn;
        }
    }
    return atan2(ny * c - nx * sn, nx * c + ny * sn);
}

/* The point is closer than lim to robot j's body box (inside counts as 0). */
static bool box_near(const sim_t *s, const pose_cache_t *pc, int j, double x, double y, double lim)
{
    const phys_pose_t *pp = &pc->pose[j];
    const double c = pc->c[j], sn = pc->sn[j];
    const double lx = c * (x - pp->x_mm) + sn * (y - pp->y_mm), ly = -sn * (x - pp->x_mm) + c * (y - pp->y_mm);
    const double ox = fmax(fabs(lx) - s->p.body.half_length_mm, 0), oy = fmax(fabs(ly) - s->p.body.half_width_mm, 0);
    return len_below(ox, oy, lim);
}

/* The physical situation of robot i from the Box2D geometry: its head circle or the front
 * corners of its body touching the wall (WALL), or touching another robot's body or head
 * (HOOKED; either robot's front against the other). */
static simaccel_situation_t contact_situation(const sim_t *s, const pose_cache_t *pc, int i)
{
    const phys_pose_t *pp = &pc->pose[i];
    const phys_robot_params_t *b = &s->p.body;
    const double c = pc->c[i], sn = pc->sn[i];
    const double hx = pp->x_mm + c * b->head_x_mm, hy = pp->y_mm + sn * b->head_x_mm;
    const double fl[2] = {pp->x_mm + c * b->half_length_mm - sn * b->half_width_mm,
                          pp->y_mm + sn * b->half_length_mm + c * b->half_width_mm};
    const double fr[2] = {pp->x_mm + c * b->half_length_mm + sn * b->half_width_mm,
                          pp->y_mm + sn * b->half_length_mm - c * b->half_width_mm};
    if (wall_near(s, hx, hy, b->head_radius_mm + SIM_CONTACT_MM) || wall_near(s, fl[0], fl[1], SIM_CONTACT_MM) ||
        wall_near(s, fr[0], fr[1], SIM_CONTACT_MM)) {
        return SIMACCEL_WALL;
    }
    for (int j = 0; j < s->p.robot_count; j++) {
        if (j == i) {
            continue;
        }
        const phys_pose_t *po = &pc->pose[j];
        const double ohx = po->x_mm + pc->c[j] * b->head_x_mm;
        const double ohy = po->y_mm + pc->sn[j] * b->head_x_mm;
        if (box_near(s, pc, j, hx, hy, b->head_radius_mm + SIM_CONTACT_MM) ||
            box_near(s, pc, i, ohx, ohy, b->head_radius_mm + SIM_CONTACT_MM) ||
            len_below(hx - ohx, hy - ohy, 2 * b->head_radius_mm + SIM_CONTACT_MM)) {
            return SIMACCEL_HOOKED;
        }
    }
    return SIMACCEL_PLAYING;
}

/* Moves the accelerometer model into a new situation without restarting its body: the
 * constraint objects (wall, other robot) are placed where the model's body is now. */
static void set_situation(sim_robot_t *r, simaccel_situation_t sit)
{
    if (sit == r->situation) {
        return;
    }
    simaccel_t *a = &r->accel;
    a->par.situation = sit;
    if (sit == SIMACCEL_WALL) {
        /* No wall this step; simaccel places one against the front at the end of the step
         * (it re-places the wall whenever the body has been free of it for 0.3 s). */
        a->wall_n[0] = cos(a->ang[2]);
        a->wall_n[1] = sin(a->ang[2]);
        a->wall_d = 1e9;
        a->wall_free_s = 1.0;
    } else if (sit == SIMACCEL_HOOKED) {
        a->q2[0] = a->p[0] + 0.13 * cos(a->ang[2]);
        a->q2[1] = a->p[1] + 0.13 * sin(a->ang[2]);
        a->v2[0] = a->v[0];
        a->v2[1] = a->v[1];
    }
    r->situation = sit;
}

/* The poses of a sensor step, for its tasks (sensor_task); nothing moves the bodies meanwhile. */
typedef struct {
    sim_t *s;
    pose_cache_t pc;
} sensor_step_t;

/* Robot i's sensor step (sim_sensor_task_t), on any thread. */
static void sensor_task(void *ctx, int i)
{
    const sensor_step_t *ss = ctx;
    sim_t *s = ss->s;
    sim_robot_t *r = &s->robots[i];
    sim_sensor_task_t *k = &s->sensor_tasks[i];
    const double dt = HAL_SENSOR_PERIOD_US * 1e-6;
    const phys_pose_t pp = ss->pc.pose[i];
    hal_sensor_frame_t f;
    memset(&f, 0, sizeof f);
    f.t_us = s->t_us;
    const simaccel_situation_t now = contact_situation(s, &ss->pc, i);
    if (now == SIMACCEL_WALL) {
        r->accel.wall_rel_rad = wall_rel_heading_rad(s, &ss->pc, i);
        r->accel.wall_rel_known = true;
    }
    if (now != SIMACCEL_PLAYING) {
        r->contact_free_s = 0;
        set_situation(r, now);
    } else {
        r->contact_free_s += dt;
        if (r->contact_free_s >= SIM_CONTACT_HOLD_S) {
            set_situation(r, SIMACCEL_PLAYING);
        }
    }
    r->stats.wall_frames += r->situation == SIMACCEL_WALL;
    r->stats.hooked_frames += r->situation == SIMACCEL_HOOKED;
    k->accel_s = 0.0;
    if (s->p.accel_model) {
        simaccel_cmd_t cmd;
        memset(&cmd, 0, sizeof cmd);
        cmd.kick = s->t_us < r->kick_until_us;
        if (!cmd.kick) {
            cmd.walk = r->walk;
        }
        const double t0 = wall_s();
        simaccel_step(&r->accel, &cmd, NULL, f.accel_mm_s2);
        k->accel_s = wall_s() - t0;
    } else {
        /* Gravity plus the body's acceleration, egocentric, from velocity differences. */
        const double ax = (pp.vx_mm_s - r->last_v[0]) / dt, ay = (pp.vy_mm_s - r->last_v[1]) / dt;
        const double c = ss->pc.c[i], sn = ss->pc.sn[i];
        f.accel_mm_s2[0] = (int32_t)lround(clampd(c * ax + sn * ay, -1e8, 1e8));
        f.accel_mm_s2[1] = (int32_t)lround(clampd(-sn * ax + c * ay, -1e8, 1e8));
        f.accel_mm_s2[2] = 9807;
    }
    memcpy(r->accel_mm_s2, f.accel_mm_s2, sizeof r->accel_mm_s2);
    r->last_v[0] = pp.vx_mm_s;
    r->last_v[1] = pp.vy_mm_s;
    f.kick_active = s->t_us < r->kick_until_us;
    double head_read[3] = {r->head[0], r->head[1], r->head[2]};
    if (camerr_any(&s->p.camerr)) {
        camerr_sense_head(&r->cerr, &s->p.camerr, r->head, head_read); /* its own robot's state */
    }
    f.head.tilt_bam = sim_deg_to_bam(head_read[0] / DEG);
    f.head.pan_bam = sim_deg_to_bam(head_read[1] / DEG);
    f.head.nod_bam = sim_deg_to_bam(head_read[2] / DEG);
    k->fw = !r->scripted && !r->stopped;
    k->fw_s = 0.0;
    if (k->fw) {
        const double t0 = wall_s();
        k->st = hal_host_deliver_sensors(&r->hal, &r->fw, &f, &k->out);
        k->fw_s = wall_s() - t0;
    }
}

/* A sensor step: each robot's task on the pool's threads (a function of the step's poses and
 * its own robot's state), the answers applied here in robot order, each once its task is done;
 * applying one (walk, head, a kick that moves the ball) changes nothing another task reads. */
static void sensors(sim_t *s)
{
    sensor_step_t ss;
    ss.s = s;
    pose_cache_fill(s, &ss.pc);
    const int n = s->p.robot_count;
    if (s->pool != NULL && n > 0) {
        simpool_begin(s->pool, n, sensor_task, &ss);
    }
    for (int i = 0; i < n; i++) {
        if (s->pool != NULL) {
            simpool_wait(s->pool, i);
        } else {
            sensor_task(&ss, i);
        }
        const sim_sensor_task_t *k = &s->sensor_tasks[i];
        s->accel_s += k->accel_s;
        s->fw_s += k->fw_s;
        if (k->fw) {
            apply(s, i, &k->out, k->st);
        }
    }
}

/* Robot i's camera as the firmware assumes it: the walk's nominal stance and the true head
 * angles (the ideal camera, and the start of the true one under camerr). */
static void cam_body_of(const sim_t *s, int i, simcam_body_t *b)
{
    const sim_robot_t *r = &s->robots[i];
    phys_pose_t pp;
    sim_robot_pose(s, i, &pp);
    b->x_mm = pp.x_mm;
    b->y_mm = pp.y_mm;
    b->heading_rad = pp.heading_rad;
    b->body_h_mm = s->p.walk.body_h_mm;
    b->pitch_rad = s->p.walk.pitch_deg * DEG;
    b->tilt_rad = r->head[0];
    b->pan_rad = r->head[1];
    b->nod_rad = r->head[2];
}

typedef enum { CAM_FRESH, CAM_DROPPED, CAM_FROZEN } cam_fate_t;

/* What happens to robot i's frame (sim_cam_fault_t); no draw when its faults are off. */
static cam_fate_t cam_fate(sim_t *s, int i)
{
    if (s->p.fault_count > 0 && sim_fault_on(s, i, SIM_FAULT_CAM_DROP)) {
        return CAM_DROPPED;
    }
    if (s->p.fault_count > 0 && sim_fault_on(s, i, SIM_FAULT_CAM_FREEZE) && s->robots[i].frame_index > 0) {
        return CAM_FROZEN;
    }
    const sim_cam_fault_t *cf = &s->p.cam_fault[i];
    if (cf->drop <= 0 && cf->freeze <= 0) {
        return CAM_FRESH;
    }
    const double u = (double)fix_rng_u32(&s->cam_fault_rng) / 4294967296.0;
    if (u < cf->drop) {
        return CAM_DROPPED;
    }
    /* A frozen frame needs a picture to repeat: the first frame is always fresh. */
    return u < cf->drop + cf->freeze && s->robots[i].frame_index > 0 ? CAM_FROZEN : CAM_FRESH;
}

/* The pool's job `job`: a robot's picture and its firmware's camera call (sim_cam_task_t), on any
 * thread. */
static void cam_task(void *ctx, int job)
{
    sim_t *s = ctx;
    sim_cam_task_t *k = &s->cam_tasks[s->cam_order[job]];
    sim_robot_t *r = &s->robots[k->robot];
    const double t0 = wall_s();
    if (k->job >= 0) {
        const sim_cam_job_t *j = &s->cam_jobs[k->job];
        render_frame(s->render, &s->scene, j->robot, &j->cam, j->rate, j->noise_seed, &s->images[j->robot]);
    }
    hal_camera_frame_t f;
    memset(&f, 0, sizeof f); /* no planes without rendering: the robot skips the frame */
    if (s->render != NULL) {
        render_hal_frame(&s->images[k->robot], &k->body, &f); /* (a frozen frame: the previous picture) */
    }
    f.frame_index = r->frame_index;
    f.t_us = s->t_us;
    const double t1 = wall_s();
    k->render_s = t1 - t0;
    k->fw_s = 0.0;
    if (k->fw) {
        k->st = hal_host_deliver_camera(&r->hal, &r->fw, &f, &k->out);
        k->fw_s = wall_s() - t1;
    }
}

/* A camera frame: every robot's fate and camera pose first, in robot order; then each robot
 * with a frame has its picture rendered (when fresh) and its firmware called on it, as one task
 * on the pool's threads (each a function of the scene, its job and its own robot's firmware);
 * the answers are applied on this thread in robot order, each once its task is done. Nothing
 * an answer's application changes is read by a task: a robot's walk and head move its camera
 * only in the next frame, and a kick moves the ball, which only the next frame's scene holds. */
static void cameras(sim_t *s)
{
    phys_pose_t bp;
    sim_ball(s, &bp);
    s->scene.ball_x_mm = bp.x_mm;
    s->scene.ball_y_mm = bp.y_mm;
    for (int i = 0; i < s->p.robot_count; i++) {
        phys_pose_t pp;
        sim_robot_pose(s, i, &pp);
        /* A penalised robot is off the field: in no camera's picture. */
        s->scene.robots[i] = (render_robot_t){pp.x_mm, pp.y_mm, pp.heading_rad, s->robots[i].team,
                                              ref_robot_off(s, i) ? 0 : 1};
    }
    int ntasks = 0;
    const int nrob = s->p.robot_count;
    s->cam_njobs = 0;
    for (int i = 0; i < nrob; i++) {
        sim_robot_t *r = &s->robots[i];
        if (r->stopped || ref_robot_off(s, i)) {
            r->frame_index++; /* stopped, or held by the referee off the field */
            r->stats.cam_off++;
            continue;
        }
        const cam_fate_t fate = cam_fate(s, i);
        if (fate == CAM_DROPPED) {
            r->frame_index++;
            r->stats.cam_dropped++;
            continue;
        }
        r->stats.cam_frozen += fate == CAM_FROZEN;
        sim_cam_task_t *k = &s->cam_tasks[ntasks++];
        k->robot = i;
        k->job = -1;
        k->fw = !r->scripted;
        if (s->render != NULL) {
            cam_body_of(s, i, &k->body);
        }
        if (fate == CAM_FRESH && s->render != NULL) {
            sim_cam_job_t *j = &s->cam_jobs[s->cam_njobs];
            j->robot = i;
            if (camerr_any(&s->p.camerr)) {
                simcam_body_t bt;
                simcam_errors_t e;
                camerr_true_body(&r->cerr, &s->p.camerr, s->p.accel_model ? &r->accel : NULL, &k->body, &bt, &e);
                simcam_chain_err(&bt, &e, RENDER_W, RENDER_H, &j->cam);
                r->cam_tilt_true_rad[0] = bt.pitch_rad - k->body.pitch_rad;
                r->cam_tilt_true_rad[1] = e.roll_rad;
            } else {
                simcam_chain(&k->body, RENDER_W, RENDER_H, &j->cam);
            }
            /* Image motion: pan turns the picture sideways, tilt and nod up and down. */
            j->rate[0] = r->head_rate[1] + sim_bam_to_rad(r->walk.turn_bam_s);
            j->rate[1] = r->head_rate[0] + r->head_rate[2];
            j->noise_seed = s->p.seed * 1000003u + (uint64_t)i * 7919u + r->frame_index;
            k->job = s->cam_njobs++;
        }
        if (s->render != NULL && camerr_any(&s->p.camerr)) {
            /* The frame carries the joints as read, late and noisy, and the nominal stance (drawn
             * here, in robot order, so the draws do not depend on the threads). */
            const double head_true[3] = {k->body.tilt_rad, k->body.pan_rad, k->body.nod_rad};
            double head_read[3];
            camerr_camera_head(&r->cerr, &s->p.camerr, head_true, head_read);
            k->body.tilt_rad = head_read[0];
            k->body.pan_rad = head_read[1];
            k->body.nod_rad = head_read[2];
        }
    }
    /* The dearest tasks of the last frame first (longest processing time first): the batch then
     * ends with short ones, and the threads finish together. The answers are still applied in
     * robot order, and no task reads what another writes, so the order changes nothing else. */
    for (int t = 0; t < ntasks; t++) {
        int j = t;
        const double c = s->robots[s->cam_tasks[t].robot].cam_task_s;
        for (; j > 0 && s->robots[s->cam_tasks[s->cam_order[j - 1]].robot].cam_task_s < c; j--) {
            s->cam_order[j] = s->cam_order[j - 1];
        }
        s->cam_order[j] = t;
    }
    for (int j = 0; j < ntasks; j++) {
        s->cam_job_of[s->cam_order[j]] = j;
    }
    if (s->pool != NULL && ntasks > 0) {
        simpool_begin(s->pool, ntasks, cam_task, s);
    }
    for (int t = 0; t < ntasks; t++) {
        sim_cam_task_t *k = &s->cam_tasks[t];
        if (s->pool != NULL) {
            simpool_wait(s->pool, s->cam_job_of[t]);
        } else {
            cam_task(s, s->cam_job_of[t]);
        }
        s->robots[k->robot].cam_task_s = k->render_s + k->fw_s;
        s->render_s += k->render_s;
        s->fw_s += k->fw_s;
        sim_robot_t *r = &s->robots[k->robot];
        r->frame_index++;
        if (k->fw) {
            apply(s, k->robot, &k->out, k->st);
        }
    }
}

static double radio_u01(sim_t *s) { return (double)fix_rng_u32(&s->radio_rng) / 4294967296.0; }

static void radio_enqueue(sim_t *s, int to, int64_t due_us, const hal_radio_packet_t *pkt)
{
    if (s->radio_n >= SIM_RADIO_QUEUE) {
        s->radio_overflow++;
        return;
    }
    sim_packet_t *q = &s->radio_q[s->radio_n++];
    q->due_us = due_us;
    q->to = (uint8_t)to;
    q->pkt = *pkt;
}

/* The team radio: new packets into the channel (one copy per teammate, loss, delay,
 * duplication), then every copy that is due delivered in queue order. */
static void radio(sim_t *s)
{
    const sim_radio_t *rc = &s->p.radio;
    const int64_t delay_us = (int64_t)llround(rc->delay_ms * 1000.0);
    for (int i = 0; i < s->p.robot_count; i++) {
        hal_radio_packet_t pkt;
        while (hal_host_radio_pop(&s->robots[i].hal, &pkt)) {
            if (s->robots[i].radio_silent || s->robots[i].stopped ||
                (s->p.fault_count > 0 && sim_fault_on(s, i, SIM_FAULT_RADIO_OUT))) {
                continue; /* a broken radio: no copies, and no draws for them */
            }
            if (s->telem != NULL) {
                telem_team_msg(s->telem, s->t_us, pkt.data, pkt.len);
            }
            for (int k = 0; k < s->p.robot_count; k++) {
                if (k == i || s->robots[k].team != s->robots[i].team) {
                    continue;
                }
                s->robots[i].stats.radio_sent++;
                /* Two draws per copy, always, so the stream does not depend on outcomes. */
                const double u_loss = radio_u01(s), u_dup = radio_u01(s);
                if (u_loss < rc->loss) {
                    s->robots[i].stats.radio_lost++;
                    continue;
                }
                radio_enqueue(s, k, s->t_us + delay_us, &pkt);
                if (u_dup < rc->duplicate) {
                    s->robots[i].stats.radio_duplicated++;
                    radio_enqueue(s, k, s->t_us + delay_us + s->p.dt_us, &pkt);
                }
            }
        }
    }
    uint32_t kept = 0;
    for (uint32_t q = 0; q < s->radio_n; q++) {
        sim_packet_t *e = &s->radio_q[q];
        if (e->due_us <= s->t_us) {
            sim_robot_t *to = &s->robots[e->to];
            if (to->stopped || (s->p.fault_count > 0 && sim_fault_on(s, e->to, SIM_FAULT_RADIO_OUT))) {
                to->stats.radio_lost++; /* its wireless is down: the copy is lost */
                continue;
            }
            to->stats.radio_delivered++;
            if (!to->scripted) {
                const double t0 = wall_s();
                if (hal_host_deliver_radio(&to->hal, &to->fw, s->t_us, &e->pkt) != ROBOT_OK) {
                    to->stats.radio_refused++; /* malformed: the firmware dropped and counted it */
                }
                s->fw_s += wall_s() - t0;
            }
        } else {
            if (kept != q) {
                s->radio_q[kept] = *e;
            }
            kept++;
        }
    }
    s->radio_n = kept;
}

static void move_head(sim_robot_t *r, double max_step, double dt)
{
    const double tgt[3] = {sim_bam_to_rad(r->head_target.tilt_bam), sim_bam_to_rad(r->head_target.pan_bam),
                           sim_bam_to_rad(r->head_target.nod_bam)};
    for (int k = 0; k < 3; k++) {
        const double d = clampd(tgt[k] - r->head[k], -max_step, max_step);
        r->head[k] += d;
        r->head_rate[k] = d / dt;
    }
}

static void check_goal(sim_t *s)
{
    phys_pose_t bp;
    sim_ball(s, &bp);
    const field_t *f = s->p.field;
    const double l2 = f->length_mm / 2.0;
    if (fabs(bp.x_mm) < l2 + f->ball_radius_mm) {
        return;
    }
    /* Past the goal line by a whole ball: a goal for the team attacking that end. */
    const int end = bp.x_mm > 0 ? 1 : -1;
    const int scorer = end == s->p.red_attacks_x ? ROBOT_TEAM_RED : ROBOT_TEAM_BLUE;
    if (s->p.referee.on) {
        ref_goal(s, scorer); /* the score, the kick-off to the team that conceded, READY */
        return;
    }
    s->score[scorer]++;
    if (s->telem != NULL) {
        telem_score(s->telem, s->t_us, s->score[0], s->score[1]);
    }
    place_all(s);
    s->trail_n = 0; /* the ball is back at the kick-off spot: its path starts again */
}

void sim_step(sim_t *s)
{
    const double dt = (double)s->p.dt_us * 1e-6;
    if (s->p.fault_count > 0) {
        sim_faults_step(s);
    }
    if (s->t_us >= s->next_sensor_us) {
        s->next_sensor_us += HAL_SENSOR_PERIOD_US;
        sensors(s);
    }
    if (s->t_us >= s->next_cam_us) {
        s->cam_frames++;
        s->next_cam_us = (int64_t)s->cam_frames * HAL_CAM_PERIOD_US + s->cam_frames / 3;
        cameras(s);
    }
    radio(s);
    for (int i = 0; i < s->p.robot_count; i++) {
        sim_robot_t *r = &s->robots[i];
        if (r->scripted) {
            hal_commands_t out;
            hal_commands_clear(&out);
            out.walk_valid = true;
            out.walk = r->script_walk;
            out.kick = r->script_kick;
            r->script_kick = HAL_KICK_NONE;
            apply(s, i, &out, HAL_OK); /* a script sends no packets */
        }
        /* Kicking, stopped or held off the field by the referee: the legs do not walk. */
        const bool kicking = s->t_us < r->kick_until_us || r->stopped || ref_robot_off(s, i);
        const double vx = kicking ? 0 : r->walk.vx_mm_s, vy = kicking ? 0 : r->walk.vy_mm_s;
        const double w = kicking ? 0 : sim_bam_to_rad(r->walk.turn_bam_s);
        phys_robot_command(s->phys, r->body, vx, vy, w);
        /* What the firmware's odometry believes: its own commands, integrated (DESIGN.md). */
        const double c = cos(r->odo[2]), sn = sin(r->odo[2]);
        r->odo[0] += (c * vx - sn * vy) * dt;
        r->odo[1] += (sn * vx + c * vy) * dt;
        r->odo[2] = sim_wrap_pi(r->odo[2] + w * dt);
        move_head(r, s->p.walk.head_deg_s * DEG * dt, dt);
    }
    const double t0 = wall_s();
    phys_step(s->phys, dt);
    s->phys_s += wall_s() - t0;
    s->t_us += s->p.dt_us;
    for (int i = 0; i < s->p.robot_count; i++) {
        sim_robot_t *r = &s->robots[i];
        phys_pose_t pp;
        sim_robot_pose(s, i, &pp);
        r->stats.distance_mm += hypot(pp.x_mm - r->last_x, pp.y_mm - r->last_y);
        r->last_x = pp.x_mm;
        r->last_y = pp.y_mm;
        phys_contacts_t ct;
        phys_robot_contacts(s->phys, r->body, &ct);
        r->stats.robot_collisions = ct.robot_contacts;
        r->stats.wall_collisions = ct.wall_contacts;
    }
    check_goal(s);
    if (s->p.referee.on) {
        ref_step(s);
    }
    if (s->t_us % SIM_TRAIL_US == 0) {
        phys_pose_t bp;
        sim_ball(s, &bp);
        s->trail_xy[s->trail_n % SIM_TRAIL_N][0] = bp.x_mm;
        s->trail_xy[s->trail_n % SIM_TRAIL_N][1] = bp.y_mm;
        s->trail_n++;
    }
    if (s->telem != NULL && s->t_us % 100000 == 0) {
        for (int i = 0; i < s->p.robot_count; i++) {
            phys_pose_t pp;
            sim_robot_pose(s, i, &pp);
            telem_robot(s->telem, s->t_us, &s->robots[i], &pp);
            telem_command(s->telem, s->t_us, &s->robots[i]);
        }
        phys_pose_t bp;
        sim_ball(s, &bp);
        telem_ball(s->telem, s->t_us, &bp);
        if (s->t_us % 1000000 == 0) {
            telem_score(s->telem, s->t_us, s->score[0], s->score[1]);
        }
        telem_pump(s->telem);
    }
}

size_t sim_read_file(const char *path, uint8_t *buf, size_t cap)
{
    FILE *fp = fopen(path, "rb");
    if (fp == NULL) {
        return 0;
    }
    const size_t n = fread(buf, 1, cap, fp);
    fclose(fp);
    return n;
}

static const char *seg_reason(seg_status_t st)
{
    switch (st) {
    case SEG_OK:
        return "accepted";
    case SEG_ERR_ARG:
        return "empty";
    case SEG_ERR_MAGIC:
        return "not a colour table (no CMVT magic)";
    case SEG_ERR_VERSION:
        return "a format version this firmware does not read";
    case SEG_ERR_DIMS:
        return "Y/U/V bits other than 4/6/6 or a class count out of range";
    case SEG_ERR_TRUNCATED:
        return "shorter than its header announces";
    case SEG_ERR_CRC:
        return "CRC-32 mismatch (corrupt)";
    case SEG_ERR_CELL:
        return "a cell holds a class id beyond the class count";
    }
    return "refused";
}

/* The whole file at path into buf (at most cap bytes): its length in *n, or -1 with why in err
 * (cannot open, a read error, or more than cap bytes: "larger than any <what>"). */
static int sim_read_capped(const char *path, uint8_t *buf, size_t cap, size_t *n, const char *what, char *err,
                           size_t err_len)
{
    FILE *fp = fopen(path, "rb");
    if (fp == NULL) {
        snprintf(err, err_len, "%s: %s", path, strerror(errno));
        return -1;
    }
    *n = fread(buf, 1, cap, fp);
    const int more = fgetc(fp) != EOF, bad = ferror(fp);
    fclose(fp);
    if (bad || more) {
        snprintf(err, err_len, "%s: %s%s", path, bad ? "read error" : "larger than any ", bad ? "" : what);
        return -1;
    }
    return 0;
}

int sim_load_table(const char *path, uint8_t *buf, size_t cap, size_t *len, char *err, size_t err_len)
{
    size_t n = 0;
    if (sim_read_capped(path, buf, cap, &n, "colour table", err, err_len) != 0) {
        return -1;
    }
    seg_table_t *probe = malloc(sizeof *probe);
    if (probe == NULL) {
        snprintf(err, err_len, "%s: out of memory", path);
        return -1;
    }
    seg_table_init(probe);
    const seg_status_t st = seg_table_load(probe, buf, n);
    free(probe);
    if (st != SEG_OK) {
        const unsigned ver = n >= 6 ? (unsigned)buf[4] | (unsigned)buf[5] << 8 : 0u;
        snprintf(err, err_len, "%s: colour table refused: %s (%zu bytes, version %u, this firmware reads %u)", path,
                 seg_reason(st), n, ver, SEG_FILE_VERSION);
        return -1;
    }
    *len = n;
    return 0;
}

int sim_load_kick_lib(const char *path, uint8_t *buf, size_t cap, size_t *len, char *err, size_t err_len)
{
    size_t n = 0;
    if (sim_read_capped(path, buf, cap, &n, "kick library", err, err_len) != 0) {
        return -1;
    }
    klib_t lib;
    const klib_result_t r = klib_parse(&lib, buf, n);
    if (r.status != KLIB_OK) {
        snprintf(err, err_len, "%s: kick library refused: see motion/klib.h (status %d, line %u)", path, (int)r.status,
                 (unsigned)r.line);
        return -1;
    }
    *len = n;
    return 0;
}
