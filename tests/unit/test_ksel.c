/* test_ksel.c - model-based kick selection (behavior/ksel.h) against the double-precision
 * reference of the same criterion (tests/ref/ref_ksel.h) on made-up situations: open field,
 * in front of the goal, along a side wall, in a corner, opponents and a goalie in the way, at
 * every heading; the decision against the reference's own ranking of the same options; bad
 * input refused with the state left as it was. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "behavior/ksel.h"
#include "ref/ref_ksel.h"

#define PI 3.14159265358979323846
#define BAM_RAD (2.0 * PI / 65536.0)

typedef struct {
    const char *name;
    int32_t bx, by;
    int n;
    int32_t ox[8], oy[8];
} scene_t;

/* Ball places (attack frame: the goal we attack at x = +2100, |y| < 300; walls at 2100, 1350). */
static const scene_t scenes[] = {
    {"centre", 0, 0, 0, {0}, {0}},
    {"short, direct", 1200, 150, 0, {0}, {0}},
    {"own half", -1500, -400, 0, {0}, {0}},
    {"side wall", 600, 1300, 0, {0}, {0}},
    {"wall near goal", 1500, -1300, 0, {0}, {0}},
    {"corner", 1990, 1240, 0, {0}, {0}},
    {"own corner", -2000, -1250, 0, {0}, {0}},
    {"own box", -1300, 200, 0, {0}, {0}},
    {"goalie", 1000, 100, 1, {2000}, {0}},
    {"opponents", 300, -200, 3, {1000, 1600, 700}, {-100, 300, 600}},
    {"corner, goalie", 1950, -1200, 2, {2000, 1700}, {-150, -900}},
    /* Ringed by opponents: no kick gets far (dribble). */
    {"ringed", 500, 0, 8, {700, 650, 650, 500, 500, 350, 350, 300}, {0, 200, -200, 280, -280, 220, -220, 0}},
};
#define NSCENES (int)(sizeof scenes / sizeof scenes[0])

static ksel_in_t in_of(const scene_t *sc, int32_t heading_bam)
{
    ksel_in_t in;
    memset(&in, 0, sizeof in);
    in.ball_x_mm = sc->bx;
    in.ball_y_mm = sc->by;
    in.heading_bam = heading_bam;
    in.opp_count = (uint8_t)sc->n;
    for (int i = 0; i < sc->n; i++) {
        in.opp_x_mm[i] = sc->ox[i];
        in.opp_y_mm[i] = sc->oy[i];
    }
    return in;
}

static ref_ksel_scene_t ref_of(const ksel_params_t *p, const scene_t *sc)
{
    ref_ksel_scene_t r;
    memset(&r, 0, sizeof r);
    r.goal_x = p->goal_x_mm;
    r.goal_half = p->goal_half_mm;
    r.wall_x = p->wall_x_mm;
    r.wall_y = p->wall_y_mm;
    r.block_radius = p->block_radius_mm;
    r.restitution = p->wall_restitution_q16 / 65536.0;
    r.friction = p->wall_friction_q16 / 65536.0;
    r.bounces = p->wall_bounces;
    r.wall_margin = p->wall_margin_mm;
    r.wall_cost = p->wall_cost_q16 / 65536.0;
    r.ball_x = sc->bx;
    r.ball_y = sc->by;
    r.opp_count = sc->n;
    for (int i = 0; i < sc->n; i++) {
        r.opp_x[i] = sc->ox[i];
        r.opp_y[i] = sc->oy[i];
    }
    return r;
}

static ref_ksel_kick_t ref_kick(const ksel_params_t *p, hal_kick_t k)
{
    const ksel_kick_t *q = &p->kicks[k];
    const double sa = fmax(q->angle_sd_bam, p->min_angle_sd_bam);
    return (ref_ksel_kick_t){q->angle_bam * BAM_RAD, sa * BAM_RAD, q->dist_mm, fmax(q->dist_sd_mm, p->min_dist_sd_mm)};
}

/* The firmware integrates the mouth in KSEL_SUBINT pieces, each opponent's shadow taken at the
 * pieces' midpoints: a shadow's edge can miscount at most one piece's mass, which is at most the
 * piece's width times the peak density. Tables and Q16 add a little (0.005). */
static double p_bound(const ref_ksel_scene_t *r, const ref_ksel_kick_t *k, int shadow_edges)
{
    const double dx = r->goal_x - r->ball_x;
    const double w = atan2(r->goal_half - r->ball_y, dx) - atan2(-r->goal_half - r->ball_y, dx);
    const double piece = fmin(w, 8 * k->angle_sd) / KSEL_SUBINT / (k->angle_sd * sqrt(2 * PI));
    return 0.005 + shadow_edges * piece;
}

/* The progress is discontinuous where a Gauss-Hermite node's line grazes an opponent (the ball
 * stopped or not): such nodes, within 3 mm of a shadow's edge, are not compared. */
static bool grazes(const ref_ksel_scene_t *r, const ref_ksel_kick_t *k, double heading)
{
    for (int j = -1; j <= 1; j++) {
        const double phi = heading + k->angle + j * sqrt(3.0) * k->angle_sd;
        for (int i = 0; i < r->opp_count; i++) {
            const double rx = r->opp_x[i] - r->ball_x, ry = r->opp_y[i] - r->ball_y;
            const double across = rx * sin(phi) - ry * cos(phi), along = rx * cos(phi) + ry * sin(phi);
            if (along > 0 && fabs(fabs(across) - r->block_radius) < 3.0) {
                return true;
            }
        }
    }
    return false;
}

static void test_criterion_against_reference(void **state)
{
    (void)state;
    ksel_params_t p;
    ksel_default_params(&p);
    p.kicks[HAL_KICK_HARD_HEAD_LEFT].use = true; /* every kick: the hard ones reach walls */
    p.kicks[HAL_KICK_HARD_HEAD_RIGHT].use = true;
    double worst_p = 0, worst_prog = 0;
    int checked = 0, scoring = 0, grazing = 0;
    for (int si = 0; si < NSCENES; si++) {
        const scene_t *sc = &scenes[si];
        const ref_ksel_scene_t r = ref_of(&p, sc);
        for (int hd = -180; hd < 180; hd += 5) {
            const int32_t h = (int32_t)lround(hd * 65536.0 / 360.0);
            const ksel_in_t in = in_of(sc, h);
            for (int k = HAL_KICK_NONE + 1; k < HAL_KICK_COUNT; k++) {
                ksel_option_t o;
                assert_int_equal(ksel_evaluate(&p, &in, (hal_kick_t)k, h, &o), KSEL_OK);
                const ref_ksel_kick_t rk = ref_kick(&p, (hal_kick_t)k);
                const double rp = ref_ksel_p_goal(&r, &rk, h * BAM_RAD);
                double rg = ref_ksel_progress(&r, &rk, h * BAM_RAD);
                const double fp = o.p_goal_q16 / 65536.0;
                if (grazes(&r, &rk, h * BAM_RAD)) {
                    grazing++;
                    rg = o.progress_mm;
                }
                const double bound = p_bound(&r, &rk, 2 * sc->n);
                if (fabs(fp - rp) > bound || fabs(o.progress_mm - rg) > 8.0) {
                    fprintf(stderr, "%s heading %d kick %d: p %.4f ref %.4f (bound %.4f), progress %d ref %.1f\n",
                            sc->name, hd, k, fp, rp, bound, o.progress_mm, rg);
                }
                assert_true(fabs(fp - rp) <= bound);
                /* Progress: Q16 sines over field distances (4300 mm * 2^-16 each), the rounded
                 * hypotenuses, and after each bounce the Q16 speed kept and its direction (a corner's two
                 * bounces, 7 mm): a few mm. */
                assert_true(fabs(o.progress_mm - rg) <= 8.0);
                if (sc->n == 0) {
                    worst_p = fmax(worst_p, fabs(fp - rp));
                }
                worst_prog = fmax(worst_prog, fabs(o.progress_mm - rg));
                scoring += rp > 0.2;
                checked++;
            }
        }
    }
    fprintf(stderr,
            "ksel: %d options, %d scoring, %d grazing; |p - ref| <= %.4f without opponents, |progress - ref| <= %.1f "
            "mm\n",
            checked, scoring, grazing, worst_p, worst_prog);
    assert_true(grazing * 20 < checked); /* the skip leaves 95 % of the options compared */
    assert_true(scoring > 50);           /* the scenes do test the goal term */
}

/* Where the robot can stand while it turns the ball to heading h (ksel.h): the heading itself or
 * the nearest towards `from` in 10 deg steps; *edge set when a step was within 2 mm of a limit. */
static bool ref_standable(const ksel_params_t *p, const scene_t *sc, double h, double from, double *out, bool *edge)
{
    for (int i = 0; i < 19; i++) {
        const double px = sc->bx - p->turn_radius_mm * cos(h), py = sc->by - p->turn_radius_mm * sin(h);
        double margin = fmin(p->robot_wall_x_mm - fabs(px), p->robot_wall_y_mm - fabs(py));
        /* Its own goalie box: outside when either coordinate is out of it. */
        const double box_out = fmax(px - p->own_box_x_mm, fabs(py) - p->own_box_half_y_mm);
        *edge |= fabs(box_out) < 2.0;
        margin = fmin(margin, box_out >= 0 ? 1e9 : -1e9);
        *edge |= fabs(margin) < 2.0;
        if (margin >= 0) {
            *out = h;
            return true;
        }
        const double left = remainder(from - h, 2 * PI);
        if (fabs(left) < 1e-9) {
            return false;
        }
        h += fmax(-10 * PI / 180, fmin(10 * PI / 180, left));
    }
    return false;
}

/* The decision ranks the same options as the reference ranks them: the best option by key
 * (P_goal when >= p_min, else progress), then kick now / turn / dribble. Cases within the
 * firmware's error of a threshold or a tie are skipped (and counted). */
static void test_decision_against_reference(void **state)
{
    (void)state;
    ksel_params_t p;
    ksel_default_params(&p);
    ksel_t ks;
    assert_int_equal(ksel_init(&ks, &p), KSEL_OK);
    const double pmin = p.p_min_q16 / 65536.0, ptol = p.p_tol_q16 / 65536.0;
    int agree = 0, skipped = 0, turns = 0, kicks = 0, dribbles = 0;
    for (int si = 0; si < NSCENES; si++) {
        const scene_t *sc = &scenes[si];
        const ref_ksel_scene_t r = ref_of(&p, sc);
        const double gdir = atan2(-(double)sc->by, p.goal_x_mm - (double)sc->bx);
        for (int hd = -180; hd < 180; hd += 10) {
            const double h = hd * PI / 180.0;
            /* The reference's options: each kick now and turned to the goal's centre. */
            double now_key = -1e30, best_key = -1e30, now_p = 0, now_g = 0, best_p = 0, best_g = 0, best_h = 0;
            int now_k = 0, best_k = 0;
            double keys[2 * HAL_KICK_COUNT], heads[2 * HAL_KICK_COUNT];
            int kks[2 * HAL_KICK_COUNT], nows[2 * HAL_KICK_COUNT];
            int nk = 0;
            bool edge = false;
            for (int k = HAL_KICK_NONE + 1; k < HAL_KICK_COUNT; k++) {
                if (!p.kicks[k].use) {
                    continue;
                }
                const ref_ksel_kick_t rk = ref_kick(&p, (hal_kick_t)k);
                for (int turned = 0; turned < 2; turned++) {
                    double hh = h;
                    if (turned && !ref_standable(&p, sc, gdir - rk.angle, h, &hh, &edge)) {
                        continue;
                    }
                    const double pg = ref_ksel_p_goal(&r, &rk, hh), pr = ref_ksel_progress(&r, &rk, hh);
                    const double key = pg >= pmin ? 1e6 + pg : pr;
                    keys[nk] = key, heads[nk] = hh, kks[nk] = k, nows[nk] = !turned;
                    nk++;
                    if (!turned && key > now_key) {
                        now_key = key, now_p = pg, now_g = pr, now_k = k;
                    }
                    if (key > best_key) {
                        best_key = key, best_p = pg, best_g = pr, best_k = k, best_h = hh;
                    }
                }
            }
            if (now_key >= best_key) {
                best_key = now_key, best_p = now_p, best_g = now_g, best_k = now_k, best_h = h;
            }
            /* Values near a threshold: the firmware's few-thousandths may decide otherwise,
             * rightly within its accuracy. */
            const bool scoring = best_p >= pmin;
            bool close_call = edge || fabs(best_p - pmin) < 0.01;
            close_call |= scoring
                              ? fabs(now_p + ptol - best_p) < 0.01
                              : fabs(now_g + p.progress_tol_mm - best_g) < 8 || fabs(best_g - p.min_progress_mm) < 8;
            const double turn = fabs(remainder(best_h - h, 2 * PI));
            close_call |= fabs(turn - p.heading_tol_bam * BAM_RAD) < 0.01;
            /* A near-tie at the top between options at headings on either side of the turn
             * threshold: either may be the best. */
            bool tie_risk = false;
            for (int i = 0; i < nk; i++) {
                const bool tied = fabs(keys[i] - best_key) < (best_key > 1e5 ? 0.01 : 8);
                const bool other_side = (fabs(remainder(heads[i] - h, 2 * PI)) <= p.heading_tol_bam * BAM_RAD) !=
                                        (turn <= p.heading_tol_bam * BAM_RAD);
                tie_risk |= tied && other_side;
            }
            if (close_call) {
                skipped++;
                continue;
            }
            const bool close = scoring ? now_p + ptol >= best_p : now_g + p.progress_tol_mm >= best_g;
            ksel_action_t want;
            double gh = 0;
            bool gedge = false;
            const bool behind = ref_standable(&p, sc, gdir, gdir, &gh, &gedge);
            if (gedge) {
                skipped++;
                continue;
            }
            if (!scoring && best_g < p.min_progress_mm && behind) {
                want = KSEL_DRIBBLE;
            } else if (close || turn <= p.heading_tol_bam * BAM_RAD) {
                want = KSEL_KICK;
            } else {
                want = KSEL_TURN;
            }
            if (tie_risk && want != KSEL_DRIBBLE) { /* which option is best decides the action */
                skipped++;
                continue;
            }
            const ksel_in_t in = in_of(sc, (int32_t)lround(hd * 65536.0 / 360.0));
            ksel_out_t out;
            assert_int_equal(ksel_update(&ks, &in, &out), KSEL_OK);
            if (out.action != want) {
                fprintf(stderr,
                        "%s heading %d: firmware %d kick %d, reference %d kick %d/%d (p %.3f/%.3f g %.0f/%.0f)\n",
                        sc->name, hd, out.action, out.kick, want, now_k, best_k, now_p, best_p, now_g, best_g);
            }
            assert_int_equal(out.action, want);
            /* The kick: the reference's best (of the options now for KICK, of all for TURN), or
             * one whose key is as good within the firmware's accuracy. */
            if (want == KSEL_DRIBBLE) {
                assert_int_equal(out.kick, HAL_KICK_NONE);
            } else {
                const double top = want == KSEL_KICK ? now_key : best_key;
                bool ok = false;
                for (int i = 0; i < nk; i++) {
                    const bool eligible = want == KSEL_TURN || nows[i];
                    const bool tied = fabs(keys[i] - top) < (top > 1e5 ? 0.01 : 8);
                    if (eligible && tied && kks[i] == (int)out.kick &&
                        (want == KSEL_KICK ||
                         fabs(remainder(out.target_heading_bam * BAM_RAD - heads[i], 2 * PI)) < 0.01)) {
                        ok = true;
                    }
                }
                if (!ok) {
                    fprintf(stderr, "%s heading %d: action %d, firmware kick %d, reference %d/%d\n", sc->name, hd, want,
                            out.kick, now_k, best_k);
                }
                assert_true(ok);
            }
            turns += want == KSEL_TURN;
            kicks += want == KSEL_KICK;
            dribbles += want == KSEL_DRIBBLE;
            agree++;
        }
    }
    fprintf(stderr, "ksel decisions: %d agree (%d kick, %d turn, %d dribble), %d close calls skipped\n", agree, kicks,
            turns, dribbles, skipped);
    assert_true(kicks > 20 && turns > 20 && dribbles > 5);
    assert_true(skipped * 5 < agree);
}

/* Hand-made cases a reader can check without the reference. */
static void test_hand_cases(void **state)
{
    (void)state;
    ksel_params_t p;
    ksel_default_params(&p);
    ksel_t ks;
    assert_int_equal(ksel_init(&ks, &p), KSEL_OK);
    ksel_out_t out;
    /* 1 m straight in front of the goal, facing it: the forward kick (2.2 m, 8 deg) scores,
     * its line within +-15 deg of the posts: P > 0.9. */
    ksel_in_t in = in_of(&(scene_t){"", 1100, 0, 0, {0}, {0}}, 0);
    assert_int_equal(ksel_update(&ks, &in, &out), KSEL_OK);
    assert_int_equal(out.action, KSEL_KICK);
    assert_int_equal(out.kick, HAL_KICK_FORWARD);
    assert_true(out.now.p_goal_q16 > FIX_ONE * 9 / 10);
    /* The same ball facing the left wall: forward goes into it; the right head kick (72 deg
     * right) points at the goal: kick it now. */
    in.heading_bam = (int32_t)(72.6 * 65536 / 360);
    assert_int_equal(ksel_update(&ks, &in, &out), KSEL_OK);
    assert_int_equal(out.action, KSEL_KICK);
    assert_int_equal(out.kick, HAL_KICK_HEAD_RIGHT);
    /* Facing its own goal: no kick scores now; turn (with the ball) to face the goal. */
    in.heading_bam = -32768;
    assert_int_equal(ksel_update(&ks, &in, &out), KSEL_OK);
    assert_int_equal(out.action, KSEL_TURN);
    assert_true(out.best.p_goal_q16 > FIX_ONE / 2);
    /* A goalie on the line in the middle: the forward kick's P falls. */
    in.heading_bam = 0;
    ksel_option_t free_o, blocked_o;
    assert_int_equal(ksel_evaluate(&p, &in, HAL_KICK_FORWARD, 0, &free_o), KSEL_OK);
    in.opp_count = 1;
    in.opp_x_mm[0] = 2000;
    in.opp_y_mm[0] = 0;
    assert_int_equal(ksel_evaluate(&p, &in, HAL_KICK_FORWARD, 0, &blocked_o), KSEL_OK);
    assert_true(blocked_o.p_goal_q16 < free_o.p_goal_q16 / 2);
    /* Against the side wall (the ball's centre 8 mm off it, at y = 1308), the forward kick's
     * line square into it, its spread at the floor (2 deg): the ball comes back with 0.6 of its
     * speed, 0.36 of the roll left, E = (0, 1308 - 0.36 (d - 8)): d = 2200 gives progress
     * c(B) - c(E) = (2470.0 + 1.5 * (300 - 8)) - 2161.9 = 746 mm, E beyond the walls' margin (the
     * +-3.5 deg nodes shift it < 10 mm). */
    ksel_params_t narrow = p;
    narrow.kicks[HAL_KICK_FORWARD].angle_sd_bam = 0;
    const int32_t fwd_a = narrow.kicks[HAL_KICK_FORWARD].angle_bam;
    const double fwd_d = narrow.kicks[HAL_KICK_FORWARD].dist_mm;
    in = in_of(&(scene_t){"", 0, 1300, 0, {0}, {0}}, 16384 - fwd_a);
    ksel_option_t o;
    assert_int_equal(ksel_evaluate(&narrow, &in, HAL_KICK_FORWARD, 16384 - fwd_a, &o), KSEL_OK);
    const double back_y = 1308 - 0.36 * (fwd_d - 8);
    const double wall_b = 1.5 * (300 - 8);
    const double square = hypot(2100, 1300) + wall_b - hypot(2100, back_y);
    assert_true(fabs(o.progress_mm - square) < 15);
    assert_int_equal(o.p_goal_q16, 0);
    /* The same ball, the line 20 deg into the wall: it meets the wall after 8 / sin 20 = 23.4
     * mm, keeps v_n = 0.6 sin 20 = 0.205 and v_t = cos 20 - 0.2 * 1.6 sin 20 = 0.830 (sliding:
     * under cos 20 / 3), k^2 = 0.731 of the roll left, along (0.830, -0.205) / 0.855: a kick
     * along the wall, worth 1.4 m where a ball stopped by the wall was worth nothing. */
    const double s20 = sin(20 * PI / 180), c20 = cos(20 * PI / 180);
    const double hit = 8 / s20, vt = c20 - 0.2 * 1.6 * s20, vn = 0.6 * s20, kept = hypot(vt, vn);
    const double ex = hit * c20 + (fwd_d - hit) * kept * vt, ey = 1308 - (fwd_d - hit) * kept * vn;
    const double along = hypot(2100, 1300) + wall_b - hypot(2100 - ex, ey); /* E clear of the walls */
    const int32_t h20 = (int32_t)lround(20 * 65536.0 / 360) - fwd_a;
    in.heading_bam = h20;
    assert_int_equal(ksel_evaluate(&narrow, &in, HAL_KICK_FORWARD, h20, &o), KSEL_OK);
    assert_true(along > 1300);
    assert_true(fabs(o.progress_mm - along) < 30);
    /* No bounces followed: the wall stops it where it meets it (progress ~0: both at the wall). */
    narrow.wall_bounces = 0;
    assert_int_equal(ksel_evaluate(&narrow, &in, HAL_KICK_FORWARD, h20, &o), KSEL_OK);
    assert_true(o.progress_mm < 60 && o.progress_mm > -60);
    /* Behind the goal line nothing scores. */
    in = in_of(&(scene_t){"", 2150, 0, 0, {0}, {0}}, 0);
    assert_int_equal(ksel_evaluate(&p, &in, HAL_KICK_FORWARD, 0, &o), KSEL_OK);
    assert_int_equal(o.p_goal_q16, 0);
    /* No kick in use: dribble towards the goal. */
    ksel_params_t none = p;
    for (int k = 0; k < HAL_KICK_COUNT; k++) {
        none.kicks[k].use = false;
    }
    assert_int_equal(ksel_init(&ks, &none), KSEL_OK);
    in = in_of(&(scene_t){"", 0, 0, 0, {0}, {0}}, 0);
    assert_int_equal(ksel_update(&ks, &in, &out), KSEL_OK);
    assert_int_equal(out.action, KSEL_DRIBBLE);
    assert_int_equal(out.target_heading_bam, 0);
}

static void test_bad_input(void **state)
{
    (void)state;
    ksel_params_t p;
    ksel_default_params(&p);
    ksel_t ks;
    assert_int_equal(ksel_init(&ks, &p), KSEL_OK);
    const ksel_t before = ks;
    ksel_params_t bad = p;
    bad.min_angle_sd_bam = 0;
    assert_int_equal(ksel_init(&ks, &bad), KSEL_ERR_ARG);
    bad = p;
    bad.kicks[HAL_KICK_FORWARD].dist_mm = -1;
    assert_int_equal(ksel_init(&ks, &bad), KSEL_ERR_ARG);
    bad = p;
    bad.kicks[HAL_KICK_NONE].use = true;
    assert_int_equal(ksel_init(&ks, &bad), KSEL_ERR_ARG);
    /* Every parameter out of its range, one at a time, is refused. */
    for (int i = 0; i < 36; i++) {
        bad = p;
        switch (i) {
        case 0:
            bad.goal_x_mm = 0;
            break;
        case 1:
            bad.goal_x_mm = 10001;
            break;
        case 2:
            bad.goal_half_mm = 0;
            break;
        case 3:
            bad.goal_half_mm = 2001;
            break;
        case 4:
            bad.wall_x_mm = 0;
            break;
        case 5:
            bad.wall_x_mm = 10001;
            break;
        case 6:
            bad.wall_y_mm = 0;
            break;
        case 7:
            bad.wall_y_mm = 10001;
            break;
        case 8:
            bad.block_radius_mm = -1;
            break;
        case 9:
            bad.block_radius_mm = 2001;
            break;
        case 10:
            bad.p_min_q16 = -1;
            break;
        case 11:
            bad.p_min_q16 = FIX_ONE + 1;
            break;
        case 12:
            bad.p_tol_q16 = -1;
            break;
        case 13:
            bad.progress_tol_mm = -1;
            break;
        case 14:
            bad.heading_tol_bam = -1;
            break;
        case 15:
            bad.min_angle_sd_bam = 8193;
            break;
        case 16:
            bad.min_dist_sd_mm = 0;
            break;
        case 17:
            bad.turn_radius_mm = -1;
            break;
        case 18:
            bad.turn_radius_mm = 2001;
            break;
        case 19:
            bad.robot_wall_x_mm = 0;
            break;
        case 20:
            bad.robot_wall_y_mm = 10001;
            break;
        case 21:
            bad.own_box_x_mm = -10001;
            break;
        case 22:
            bad.own_box_half_y_mm = -1;
            break;
        case 23:
            bad.kicks[HAL_KICK_FORWARD].angle_sd_bam = -1;
            break;
        case 24:
            bad.kicks[HAL_KICK_FORWARD].dist_sd_mm = KLIB_MAX_DIST_MM + 1;
            break;
        case 25:
            bad.wall_restitution_q16 = -1;
            break;
        case 26:
            bad.wall_restitution_q16 = FIX_ONE + 1;
            break;
        case 27:
            bad.wall_friction_q16 = -1;
            break;
        case 28:
            bad.wall_friction_q16 = FIX_ONE + 1;
            break;
        case 29:
            bad.wall_bounces = -1;
            break;
        case 30:
            bad.wall_bounces = KSEL_MAX_BOUNCES + 1;
            break;
        case 31:
            bad.wall_margin_mm = -1;
            break;
        case 32:
            bad.wall_margin_mm = 2001;
            break;
        case 33:
            bad.wall_cost_q16 = -1;
            break;
        case 34:
            bad.wall_cost_q16 = 4 * FIX_ONE + 1;
            break;
        default:
            bad.kicks[HAL_KICK_FORWARD].dist_mm = KLIB_MAX_DIST_MM + 1;
            break;
        }
        assert_int_equal(ksel_init(&ks, &bad), KSEL_ERR_ARG);
    }
    assert_false(ksel_standable(NULL, &(ksel_in_t){0}, 0));
    assert_int_equal(ksel_init(NULL, &p), KSEL_ERR_ARG);
    assert_int_equal(ksel_init(&ks, NULL), KSEL_ERR_ARG);
    assert_memory_equal(&ks, &before, sizeof ks);
    ksel_in_t in = in_of(&scenes[0], 0);
    ksel_out_t out;
    memset(&out, 0x5a, sizeof out);
    const ksel_out_t out0 = out;
    in.opp_count = KSEL_MAX_OPPS + 1;
    assert_int_equal(ksel_update(&ks, &in, &out), KSEL_ERR_ARG);
    in.opp_count = 0;
    in.ball_x_mm = INT32_MIN;
    assert_int_equal(ksel_update(&ks, &in, &out), KSEL_ERR_ARG);
    assert_int_equal(ksel_update(&ks, NULL, &out), KSEL_ERR_ARG);
    assert_int_equal(ksel_update(NULL, &in, &out), KSEL_ERR_ARG);
    in.ball_x_mm = 0;
    in.opp_count = 1;
    in.opp_x_mm[0] = 10001;
    assert_int_equal(ksel_update(&ks, &in, &out), KSEL_ERR_ARG);
    in.opp_count = 0;
    in.ball_x_mm = INT32_MIN;
    assert_memory_equal(&out, &out0, sizeof out);
    assert_memory_equal(&ks, &before, sizeof ks);
    ksel_option_t o;
    assert_int_equal(ksel_evaluate(&p, &in, HAL_KICK_FORWARD, 0, &o), KSEL_ERR_ARG);
    in.ball_x_mm = 0;
    assert_int_equal(ksel_evaluate(&p, &in, HAL_KICK_NONE, 0, &o), KSEL_ERR_ARG);
    assert_int_equal(ksel_evaluate(&p, &in, HAL_KICK_COUNT, 0, &o), KSEL_ERR_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_criterion_against_reference),
        cmocka_unit_test(test_decision_against_reference),
        cmocka_unit_test(test_hand_cases),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
