/* ksel.c - model-based kick selection (report section 6.3); the criterion is in ksel.h. */
#include "behavior/ksel.h"

#include <string.h>

#include "field/field.h"
#include "fix/fix_trig.h"

#define DEG_BAM(d) ((int32_t)((d)*65536 / 360))
#define FAR_MM (1 << 24)       /* "no wall / opponent this way" */
#define SD_MAX_BAM DEG_BAM(45) /* spreads are capped here: the mouth's angle stays unwrapped */
#define SQRT3_Q16 113512       /* sqrt(3): the 3-point Gauss-Hermite nodes */

/* The standard normal CDF at z = k / 8, k = 0..32, Q16 (0.5 erfc(-z / sqrt 2), rounded). Linear
 * interpolation between them errs by at most h^2 / 8 * max|phi'| = 4.7e-4. */
static const uint16_t phi_tab[33] = {32768, 36028, 39237, 42347, 45316, 48104, 50684, 53033, 55138, 56997, 58612,
                                     59994, 61158, 62123, 62911, 63544, 64045, 64435, 64735, 64961, 65129, 65252,
                                     65341, 65404, 65448, 65478, 65498, 65512, 65521, 65527, 65530, 65533, 65534};

/* Phi(z), z in Q16, result in Q16 (0..65536). */
static int32_t normal_cdf_q16(int32_t z_q16)
{
    const int32_t az = fix_abs_sat(z_q16);
    int32_t v;
    if (az >= 4 * FIX_ONE) {
        v = FIX_ONE;
    } else {
        const int32_t i = az >> 13, f = az & 8191;
        v = phi_tab[i] + (((int32_t)(phi_tab[i + 1] - phi_tab[i]) * f + 4096) >> 13);
    }
    return z_q16 >= 0 ? v : FIX_ONE - v;
}

/* x / sd in Q16 for |x| <= 4 sd (+1), sd in 1..SD caps: 32-bit arithmetic only. */
static int32_t z_q16(int32_t x, int32_t sd)
{
    const int32_t lim = 4 * sd + 1;
    x = fix_clamp(x, -lim, lim);
    return (x * 16384 / sd) * 4;
}

void ksel_default_params(ksel_params_t *p)
{
    memset(p, 0, sizeof *p);
    const field_t *f = &field_2004;
    p->goal_x_mm = f->length_mm / 2;
    p->goal_half_mm = f->goals[1].width_mm / 2 - f->ball_radius_mm;
    p->wall_x_mm = f->length_mm / 2 - f->ball_radius_mm;
    p->wall_y_mm = f->width_mm / 2 - f->ball_radius_mm;
    /* The ball against the walls: default.yaml's ball (restitution 0.6, friction 0.2 against
     * walls of the same friction), a kick followed through two bounces. */
    p->wall_restitution_q16 = FIX_ONE * 6 / 10;
    p->wall_friction_q16 = FIX_ONE / 5;
    p->wall_bounces = 2;
    /* A ball left at a wall is worth less than its distance says: from there no kick can be
     * lined up behind it (README, Team play: where the kicks go). */
    p->wall_margin_mm = 300;
    p->wall_cost_q16 = FIX_ONE * 3 / 2;
    /* An ERS-7 is about 300 mm long and 180 wide: a ball within half its width and the ball's
     * radius of its centre meets it. */
    p->block_radius_mm = 90 + f->ball_radius_mm;
    p->p_min_q16 = FIX_ONE / 5;
    p->p_tol_q16 = FIX_ONE / 10;
    p->progress_tol_mm = 300;
    p->min_progress_mm = 250;
    p->heading_tol_bam = DEG_BAM(15);
    /* sk_attack circles at 350 mm; an ERS-7's centre keeps about 150 mm from a wall. */
    p->turn_radius_mm = 350;
    p->robot_wall_x_mm = f->length_mm / 2 - 150;
    p->robot_wall_y_mm = f->width_mm / 2 - 150;
    /* The goalie box and 50 mm (position.h keeps field players out of it by their belief). */
    p->own_box_x_mm = -(f->length_mm / 2 - f->goalie_box_depth_mm) + 50;
    p->own_box_half_y_mm = f->goalie_box_half_width_mm + 50;
    p->min_angle_sd_bam = DEG_BAM(2);
    p->min_dist_sd_mm = 20;
    klib_t lib;
    klib_defaults(&lib);
    p->kicks[HAL_KICK_FORWARD].use = true;
    p->kicks[HAL_KICK_HEAD_LEFT].use = true;
    p->kicks[HAL_KICK_HEAD_RIGHT].use = true;
    ksel_use_library(p, &lib);
}

void ksel_use_library(ksel_params_t *p, const klib_t *lib)
{
    for (int k = HAL_KICK_NONE + 1; k < HAL_KICK_COUNT; k++) {
        const klib_entry_t *e = klib_find(lib, (hal_kick_t)k);
        if (e == NULL) {
            p->kicks[k].use = false;
            continue;
        }
        p->kicks[k].angle_bam = klib_angle_bam(e);
        /* centidegrees -> bam: * 65536 / 36000 */
        p->kicks[k].angle_sd_bam = (int32_t)(((int64_t)e->angle_sd_cdeg * 65536 + 18000) / 36000);
        p->kicks[k].dist_mm = e->dist_mm;
        p->kicks[k].dist_sd_mm = e->dist_sd_mm;
    }
}

static bool params_ok(const ksel_params_t *p)
{
    if (p->goal_x_mm <= 0 || p->goal_x_mm > 10000 || p->goal_half_mm <= 0 || p->goal_half_mm > 2000 ||
        p->wall_x_mm <= 0 || p->wall_x_mm > 10000 || p->wall_y_mm <= 0 || p->wall_y_mm > 10000 ||
        p->wall_restitution_q16 < 0 || p->wall_restitution_q16 > FIX_ONE || p->wall_friction_q16 < 0 ||
        p->wall_friction_q16 > FIX_ONE || p->wall_bounces < 0 || p->wall_bounces > KSEL_MAX_BOUNCES ||
        p->wall_margin_mm < 0 || p->wall_margin_mm > 2000 || p->wall_cost_q16 < 0 || p->wall_cost_q16 > 4 * FIX_ONE ||
        p->block_radius_mm < 0 || p->block_radius_mm > 2000 || p->p_min_q16 < 0 || p->p_min_q16 > FIX_ONE ||
        p->p_tol_q16 < 0 || p->progress_tol_mm < 0 || p->heading_tol_bam < 0 || p->min_angle_sd_bam <= 0 ||
        p->turn_radius_mm < 0 || p->turn_radius_mm > 2000 || p->robot_wall_x_mm <= 0 || p->robot_wall_x_mm > 10000 ||
        p->robot_wall_y_mm <= 0 || p->robot_wall_y_mm > 10000 || fix_abs_sat(p->own_box_x_mm) > 10000 ||
        p->own_box_half_y_mm < 0 || p->own_box_half_y_mm > 10000 || p->min_angle_sd_bam > SD_MAX_BAM ||
        p->min_dist_sd_mm <= 0 || p->min_dist_sd_mm > KLIB_MAX_DIST_MM) {
        return false;
    }
    for (int k = 0; k < HAL_KICK_COUNT; k++) {
        const ksel_kick_t *q = &p->kicks[k];
        if (q->use && (k == HAL_KICK_NONE || q->dist_mm < 0 || q->dist_mm > KLIB_MAX_DIST_MM || q->angle_sd_bam < 0 ||
                       q->dist_sd_mm < 0 || q->dist_sd_mm > KLIB_MAX_DIST_MM)) {
            return false;
        }
    }
    return true;
}

static bool in_ok(const ksel_in_t *in)
{
    if (in->opp_count > KSEL_MAX_OPPS || fix_abs_sat(in->ball_x_mm) > 10000 || fix_abs_sat(in->ball_y_mm) > 10000) {
        return false;
    }
    for (uint8_t i = 0; i < in->opp_count; i++) {
        if (fix_abs_sat(in->opp_x_mm[i]) > 10000 || fix_abs_sat(in->opp_y_mm[i]) > 10000) {
            return false;
        }
    }
    return true;
}

ksel_status_t ksel_init(ksel_t *s, const ksel_params_t *p)
{
    if (s == NULL || p == NULL || !params_ok(p)) {
        return KSEL_ERR_ARG;
    }
    s->params = *p;
    s->updates = 0;
    return KSEL_OK;
}

/* The nearest opponent in the way of a ball from (ox, oy) along (c, s) (Q16), closer than
 * limit_mm: its distance along the line, else limit_mm. */
static int32_t opp_stop_from(const ksel_params_t *p, const ksel_in_t *in, int32_t ox, int32_t oy, int32_t c, int32_t s,
                             int32_t limit_mm)
{
    int32_t best = limit_mm;
    for (uint8_t i = 0; i < in->opp_count; i++) {
        const int32_t rx = in->opp_x_mm[i] - ox, ry = in->opp_y_mm[i] - oy;
        const int32_t along = (int32_t)(((int64_t)rx * c + (int64_t)ry * s) >> 16);
        const int32_t across = (int32_t)(((int64_t)rx * s - (int64_t)ry * c) >> 16);
        if (along > 0 && along < best && fix_abs_sat(across) < p->block_radius_mm) {
            best = along;
        }
    }
    return best;
}

static int32_t opp_stop_mm(const ksel_params_t *p, const ksel_in_t *in, int32_t c, int32_t s, int32_t limit_mm)
{
    return opp_stop_from(p, in, in->ball_x_mm, in->ball_y_mm, c, s, limit_mm);
}

/* How far a ball from (x, y) along (c, s) rolls before the field's rectangle: the distance, and
 * whether the wall it meets is an end wall (|x| = wall_x) rather than a side wall. */
static int32_t wall_hit_mm(const ksel_params_t *p, int32_t x, int32_t y, int32_t c, int32_t s, bool *end_wall)
{
    int32_t sx = FAR_MM, sy = FAR_MM;
    if (c != 0) {
        sx = fix_clamp(((c > 0 ? p->wall_x_mm : -p->wall_x_mm) - x) * 65536 / c, 0, FAR_MM);
    }
    if (s != 0) {
        sy = fix_clamp(((s > 0 ? p->wall_y_mm : -p->wall_y_mm) - y) * 65536 / s, 0, FAR_MM);
    }
    *end_wall = sx <= sy;
    return fix_min(sx, sy);
}

/* The speed a ball keeps through a bounce (ksel.h): the normal part n reversed and scaled by the
 * restitution e, the tangential part t less the friction's impulse mu (1 + e) n, at most t / 3
 * (a rolling disc's contact point stops sliding there: its tangential effective mass is m / 3).
 * In and out in Q16 along (normal, tangent); n, t >= 0. */
static void bounce(const ksel_params_t *p, int32_t n, int32_t t, int32_t *n_out, int32_t *t_out)
{
    const int32_t slide = (int32_t)(((int64_t)p->wall_friction_q16 * (FIX_ONE + p->wall_restitution_q16) >> 16) * n >>
                                    16);
    *n_out = (int32_t)(((int64_t)p->wall_restitution_q16 * n) >> 16);
    *t_out = t - fix_min(slide, t / 3);
}

/* Where a ball from B along phi with dist_mm of roll stops: stopped by an opponent, at the goal
 * line inside either mouth, or after wall_bounces bounces off the walls, each keeping
 * the share of the remaining roll that its speed squared keeps (rolling resistance is a constant
 * deceleration, so the roll left goes with the speed squared). */
static void ball_stop(const ksel_params_t *p, const ksel_in_t *in, int32_t phi_bam, int32_t dist_mm, int32_t *ex,
                      int32_t *ey)
{
    int32_t s, c;
    fix_sincos(phi_bam, &s, &c);
    int32_t x = in->ball_x_mm, y = in->ball_y_mm, rem = dist_mm;
    for (int32_t b = 0;; b++) {
        bool end_wall;
        const int32_t hit = wall_hit_mm(p, x, y, c, s, &end_wall);
        const int32_t go = opp_stop_from(p, in, x, y, c, s, fix_min(rem, hit));
        x += (int32_t)(((int64_t)go * c) >> 16);
        y += (int32_t)(((int64_t)go * s) >> 16);
        if (go < hit || b >= p->wall_bounces || (end_wall && fix_abs_sat(y) < p->goal_half_mm)) {
            break;
        }
        int32_t n, t;
        if (end_wall) {
            bounce(p, fix_abs_sat(c), fix_abs_sat(s), &n, &t);
            c = c > 0 ? -n : n;
            s = s >= 0 ? t : -t;
        } else {
            bounce(p, fix_abs_sat(s), fix_abs_sat(c), &n, &t);
            s = s > 0 ? -n : n;
            c = c >= 0 ? t : -t;
        }
        const int32_t k = fix_hypot(c, s); /* the speed kept, Q16 */
        if (k <= 0) {
            break;
        }
        rem = (int32_t)(((int64_t)(rem - hit) * k >> 16) * k >> 16);
        /* Unit length again through a 32-bit reciprocal (k <= 2^16: inv >= 2^15, 3e-5 relative),
         * not two 64-bit divisions, which the robot does in software. */
        const int32_t inv = INT32_MAX / k;
        c = (int32_t)(((int64_t)c * inv) >> 15);
        s = (int32_t)(((int64_t)s * inv) >> 15);
    }
    *ex = x;
    *ey = y;
}

/* What a ball at (x, y) is worth, as a distance (ksel.h): to the goal's centre, and more at a wall
 * (across the mouth we attack the end wall is open: the nearer post's side of it counts, so the
 * cost has no step at the post). */
static int32_t place_cost_mm(const ksel_params_t *p, int32_t x, int32_t y)
{
    const int32_t ay = fix_abs_sat(y);
    const int32_t to_end = x >= 0 && ay < p->goal_half_mm ? fix_hypot(p->wall_x_mm - x, p->goal_half_mm - ay)
                                                          : p->wall_x_mm - fix_abs_sat(x);
    const int32_t to_wall = fix_min(p->wall_y_mm - ay, to_end);
    const int32_t in_margin = fix_clamp(p->wall_margin_mm - to_wall, 0, p->wall_margin_mm);
    return fix_hypot(p->goal_x_mm - x, y) + (int32_t)(((int64_t)p->wall_cost_q16 * in_margin) >> 16);
}

/* cost(B) - cost(E), E where the ball along phi stops (ball_stop). */
static int32_t progress_along(const ksel_params_t *p, const ksel_in_t *in, int32_t phi_bam, int32_t dist_mm,
                              int32_t cost_b_mm)
{
    int32_t ex, ey;
    ball_stop(p, in, phi_bam, dist_mm, &ex, &ey);
    return cost_b_mm - place_cost_mm(p, ex, ey);
}

static q16_t p_goal(const ksel_params_t *p, const ksel_in_t *in, int32_t mu_bam, int32_t sa_bam, int32_t d_mm,
                    int32_t sd_mm)
{
    const int32_t dx = p->goal_x_mm - in->ball_x_mm;
    if (dx <= 0) {
        return 0;
    }
    const int32_t a_lo = fix_atan2(-p->goal_half_mm - in->ball_y_mm, dx);
    const int32_t a_hi = fix_atan2(p->goal_half_mm - in->ball_y_mm, dx);
    /* The mouth relative to the mean: both posts are ahead (dx > 0), so it spans < 180 deg. */
    const int32_t rel_lo = fix_bam_wrap(a_lo - mu_bam), rel_hi = rel_lo + (a_hi - a_lo);
    const int32_t r0 = fix_max(rel_lo, -4 * sa_bam), r1 = fix_min(rel_hi, 4 * sa_bam);
    if (r1 <= r0) {
        return 0;
    }
    int32_t acc = 0;
    int32_t e0 = r0, cdf0 = normal_cdf_q16(z_q16(e0, sa_bam));
    for (int32_t j = 1; j <= KSEL_SUBINT; j++) {
        const int32_t e1 = r0 + (r1 - r0) * j / KSEL_SUBINT;
        const int32_t cdf1 = normal_cdf_q16(z_q16(e1, sa_bam));
        const int32_t mass = cdf1 - cdf0;
        if (mass > 0) {
            int32_t s, c;
            fix_sincos(mu_bam + (e0 + e1) / 2, &s, &c);
            /* The travel to the goal line; c > 0 within the mouth. */
            const int32_t t = c > 0 ? fix_min(dx * 65536 / c, FAR_MM) : FAR_MM;
            const int32_t reach = normal_cdf_q16(z_q16(d_mm - t, sd_mm));
            if (opp_stop_mm(p, in, c, s, t) >= t) {
                acc += (int32_t)(((int64_t)mass * reach + 32768) >> 16);
            }
        }
        e0 = e1;
        cdf0 = cdf1;
    }
    return fix_clamp(acc, 0, FIX_ONE);
}

static void evaluate(const ksel_params_t *p, const ksel_in_t *in, hal_kick_t k, int32_t heading_bam, int32_t cost_b_mm,
                     ksel_option_t *o)
{
    const ksel_kick_t *q = &p->kicks[k];
    const int32_t mu = fix_bam_wrap(heading_bam + q->angle_bam);
    const int32_t sa = fix_clamp(q->angle_sd_bam, p->min_angle_sd_bam, SD_MAX_BAM);
    const int32_t sd = fix_max(q->dist_sd_mm, p->min_dist_sd_mm);
    o->kick = k;
    o->heading_bam = fix_bam_wrap(heading_bam);
    o->p_goal_q16 = p_goal(p, in, mu, sa, q->dist_mm, sd);
    const int32_t off = (int32_t)(((int64_t)sa * SQRT3_Q16) >> 16);
    const int32_t pm = progress_along(p, in, mu - off, q->dist_mm, cost_b_mm);
    const int32_t p0 = progress_along(p, in, mu, q->dist_mm, cost_b_mm);
    const int32_t pp = progress_along(p, in, mu + off, q->dist_mm, cost_b_mm);
    o->progress_mm = (pm + 4 * p0 + pp) / 6;
    o->key = o->p_goal_q16 >= p->p_min_q16 ? ((int64_t)1 << 40) + o->p_goal_q16 : (int64_t)o->progress_mm;
}

ksel_status_t ksel_evaluate(const ksel_params_t *p, const ksel_in_t *in, hal_kick_t k, int32_t heading_bam,
                            ksel_option_t *out)
{
    if (p == NULL || in == NULL || out == NULL || !params_ok(p) || !in_ok(in) || k <= HAL_KICK_NONE ||
        k >= HAL_KICK_COUNT) {
        return KSEL_ERR_ARG;
    }
    evaluate(p, in, k, heading_bam, place_cost_mm(p, in->ball_x_mm, in->ball_y_mm), out);
    return KSEL_OK;
}

/* Can the robot stand turn_radius behind the ball at heading h? */
bool ksel_standable(const ksel_params_t *p, const ksel_in_t *in, int32_t h_bam)
{
    if (p == NULL || in == NULL) {
        return false;
    }
    int32_t s, c;
    fix_sincos(h_bam, &s, &c);
    const int32_t px = in->ball_x_mm - ((p->turn_radius_mm * c) >> 16);
    const int32_t py = in->ball_y_mm - ((p->turn_radius_mm * s) >> 16);
    const bool in_box = px < p->own_box_x_mm && fix_abs_sat(py) < p->own_box_half_y_mm;
    return fix_abs_sat(px) <= p->robot_wall_x_mm && fix_abs_sat(py) <= p->robot_wall_y_mm && !in_box;
}

/* h, or the heading nearest it towards `from` in 10 deg steps where the robot can stand;
 * false when there is none up to `from`. */
static bool standable_heading(const ksel_params_t *p, const ksel_in_t *in, int32_t h_bam, int32_t from_bam,
                              int32_t *out_bam)
{
    int32_t h = fix_bam_wrap(h_bam);
    for (int i = 0; i < 19; i++) {
        if (ksel_standable(p, in, h)) {
            *out_bam = h;
            return true;
        }
        const int32_t left = fix_bam_wrap(from_bam - h);
        if (left == 0) {
            return false;
        }
        h = fix_bam_wrap(h + fix_clamp(left, -DEG_BAM(10), DEG_BAM(10)));
    }
    return false;
}

ksel_status_t ksel_update(ksel_t *st, const ksel_in_t *in, ksel_out_t *out)
{
    if (st == NULL || in == NULL || out == NULL || !in_ok(in)) {
        return KSEL_ERR_ARG;
    }
    const ksel_params_t *p = &st->params;
    const int32_t cost_b = place_cost_mm(p, in->ball_x_mm, in->ball_y_mm);
    const int32_t goal_dir = fix_atan2(-in->ball_y_mm, p->goal_x_mm - in->ball_x_mm);
    ksel_option_t now = {HAL_KICK_NONE, 0, 0, 0, INT64_MIN}, best = now, o;
    for (int k = HAL_KICK_NONE + 1; k < HAL_KICK_COUNT; k++) {
        if (!p->kicks[k].use) {
            continue;
        }
        evaluate(p, in, (hal_kick_t)k, in->heading_bam, cost_b, &o);
        if (o.key > now.key) {
            now = o;
        }
        int32_t h;
        if (standable_heading(p, in, goal_dir - p->kicks[k].angle_bam, in->heading_bam, &h)) {
            evaluate(p, in, (hal_kick_t)k, h, cost_b, &o);
            if (o.key > best.key) {
                best = o;
            }
        }
    }
    if (now.key >= best.key) {
        best = now;
    }
    out->now = now;
    out->best = best;
    const bool scoring = best.p_goal_q16 >= p->p_min_q16;
    const bool close = scoring ? now.p_goal_q16 + p->p_tol_q16 >= best.p_goal_q16
                               : now.progress_mm + p->progress_tol_mm >= best.progress_mm;
    const int32_t turn = fix_abs_sat(fix_bam_wrap(best.heading_bam - in->heading_bam));
    int32_t push_dir = goal_dir;
    if (!standable_heading(p, in, goal_dir, in->heading_bam, &push_dir)) {
        push_dir = in->heading_bam;
    }
    if (now.kick == HAL_KICK_NONE) {
        /* No kick in use: push the ball towards the goal. */
        out->action = KSEL_DRIBBLE;
        out->kick = HAL_KICK_NONE;
        out->target_heading_bam = push_dir;
    } else if (!scoring && best.progress_mm < p->min_progress_mm && ksel_standable(p, in, goal_dir)) {
        /* Walk the ball towards the goal; in a corner, where the robot cannot get behind it
         * that way, the best kick instead (it gets the ball off the walls). */
        out->action = KSEL_DRIBBLE;
        out->kick = HAL_KICK_NONE;
        out->target_heading_bam = goal_dir;
    } else if (close || turn <= p->heading_tol_bam) {
        out->action = KSEL_KICK;
        out->kick = now.kick;
        out->target_heading_bam = now.heading_bam;
    } else {
        out->action = KSEL_TURN;
        out->kick = best.kick;
        out->target_heading_bam = best.heading_bam;
    }
    st->updates++;
    return KSEL_OK;
}
