/* ref_ksel.c - see ref_ksel.h. Plain double geometry, no fixed point, no tables. */
#include "ref/ref_ksel.h"

#include <math.h>

/* Midpoint steps over the mouth (at most about 0.5 rad): on the smooth parts the rule's error is
 * far below the firmware's 0.005, and a shadow's edge miscounts at most one step, a 250th of one
 * of the firmware's KSEL_SUBINT pieces. (20000 gave the same comparisons at ten times the cost,
 * too slow under valgrind.) */
#define STEPS 2000

/* The nearest opponent in the way of a ball from (x, y) along (c, sn), closer than limit. */
static double stop_opp(const ref_ksel_scene_t *s, double x, double y, double c, double sn, double limit)
{
    double best = limit;
    for (int i = 0; i < s->opp_count; i++) {
        const double rx = s->opp_x[i] - x, ry = s->opp_y[i] - y;
        const double along = rx * c + ry * sn, across = rx * sn - ry * c;
        if (along > 0 && along < best && fabs(across) < s->block_radius) {
            best = along;
        }
    }
    return best;
}

double ref_ksel_p_goal(const ref_ksel_scene_t *s, const ref_ksel_kick_t *k, double heading)
{
    const double dx = s->goal_x - s->ball_x;
    if (dx <= 0) {
        return 0;
    }
    const double lo = atan2(-s->goal_half - s->ball_y, dx), hi = atan2(s->goal_half - s->ball_y, dx);
    double mu = heading + k->angle;
    /* The mean's turn nearest the mouth. */
    while (mu - lo > M_PI) {
        mu -= 2 * M_PI;
    }
    while (lo - mu > M_PI) {
        mu += 2 * M_PI;
    }
    const double h = (hi - lo) / STEPS;
    double acc = 0;
    for (int i = 0; i < STEPS; i++) {
        const double phi = lo + (i + 0.5) * h;
        const double z = (phi - mu) / k->angle_sd;
        const double dens = exp(-0.5 * z * z) / (k->angle_sd * sqrt(2 * M_PI));
        const double c = cos(phi), sn = sin(phi);
        const double t = dx / c;
        const double reach = 0.5 * erfc((t - k->dist) / (k->dist_sd * sqrt(2.0)));
        if (stop_opp(s, s->ball_x, s->ball_y, c, sn, t) >= t) {
            acc += dens * reach * h;
        }
    }
    return acc;
}

/* The ball's roll from (x, y) along (c, sn) for dist, followed through bounces off the walls as
 * ksel.h states them; where it stops. */
static void roll(const ref_ksel_scene_t *s, double x, double y, double c, double sn, double dist, double *ex,
                 double *ey)
{
    for (int b = 0;; b++) {
        double hx = INFINITY, hy = INFINITY;
        if (c > 0) {
            hx = (s->wall_x - x) / c;
        } else if (c < 0) {
            hx = (-s->wall_x - x) / c;
        }
        if (sn > 0) {
            hy = (s->wall_y - y) / sn;
        } else if (sn < 0) {
            hy = (-s->wall_y - y) / sn;
        }
        hx = fmax(hx, 0);
        hy = fmax(hy, 0);
        const int end_wall = hx <= hy;
        const double hit = fmin(hx, hy);
        const double go = stop_opp(s, x, y, c, sn, fmin(dist, hit));
        x += go * c;
        y += go * sn;
        if (go < hit || b >= s->bounces || (end_wall && fabs(y) < s->goal_half)) {
            break;
        }
        double vn = end_wall ? fabs(c) : fabs(sn), vt = end_wall ? fabs(sn) : fabs(c);
        const double vt2 = vt - fmin(s->friction * (1 + s->restitution) * vn, vt / 3);
        vn *= s->restitution;
        double nc, ns;
        if (end_wall) {
            nc = c > 0 ? -vn : vn;
            ns = sn >= 0 ? vt2 : -vt2;
        } else {
            ns = sn > 0 ? -vn : vn;
            nc = c >= 0 ? vt2 : -vt2;
        }
        const double k = hypot(nc, ns);
        if (k <= 0) {
            break;
        }
        dist = (dist - hit) * k * k;
        c = nc / k;
        sn = ns / k;
    }
    *ex = x;
    *ey = y;
}

/* A place's cost (ksel.h): its distance to the goal's centre, more within the walls' margin. */
static double place_cost(const ref_ksel_scene_t *s, double x, double y)
{
    const double to_end = x >= 0 && fabs(y) < s->goal_half ? hypot(s->wall_x - x, s->goal_half - fabs(y))
                                                           : s->wall_x - fabs(x);
    const double to_wall = fmin(s->wall_y - fabs(y), to_end);
    return hypot(s->goal_x - x, y) + s->wall_cost * fmin(fmax(s->wall_margin - to_wall, 0), s->wall_margin);
}

static double progress_at(const ref_ksel_scene_t *s, double phi, double dist)
{
    double ex, ey;
    roll(s, s->ball_x, s->ball_y, cos(phi), sin(phi), dist, &ex, &ey);
    return place_cost(s, s->ball_x, s->ball_y) - place_cost(s, ex, ey);
}

double ref_ksel_progress(const ref_ksel_scene_t *s, const ref_ksel_kick_t *k, double heading)
{
    const double mu = heading + k->angle, off = sqrt(3.0) * k->angle_sd;
    return (progress_at(s, mu - off, k->dist) + 4 * progress_at(s, mu, k->dist) + progress_at(s, mu + off, k->dist)) /
           6;
}
