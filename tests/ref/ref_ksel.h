/*
 * ref_ksel.h - double-precision reference of the kick selection criterion (behavior/ksel.h):
 * the probability that a kick's ball ends in the goal mouth (the mouth's angle integrated
 * finely, the exact normal density and survival), and its expected progress towards the goal
 * (3-point Gauss-Hermite over the angle, the ball stopped by opponents and the mouths and
 * followed through bounces off the walls). Units: mm,
 * radians (CCW), attack frame.
 */
#ifndef REF_KSEL_H
#define REF_KSEL_H

#define REF_KSEL_MAX_OPPS 8

typedef struct {
    double goal_x, goal_half; /* goal line, half the mouth the ball's centre passes */
    double wall_x, wall_y;    /* the ball's centre stays within these */
    double block_radius;
    double restitution, friction;  /* the ball against the walls (ksel.h) */
    int bounces;                   /* bounces followed */
    double wall_margin, wall_cost; /* a place's cost near a wall (ksel.h) */
    double ball_x, ball_y;
    int opp_count;
    double opp_x[REF_KSEL_MAX_OPPS], opp_y[REF_KSEL_MAX_OPPS];
} ref_ksel_scene_t;

typedef struct {
    double angle, angle_sd; /* mean direction from the heading (CCW) and spread, rad */
    double dist, dist_sd;
} ref_ksel_kick_t;

/* P(the ball passes the goal line inside the mouth, reaching it, no opponent in the way). */
double ref_ksel_p_goal(const ref_ksel_scene_t *s, const ref_ksel_kick_t *k, double heading);
/* E[c(B) - c(E)] (the places' costs, ksel.h) over the angle (3-point Gauss-Hermite), the ball's distance its mean. */
double ref_ksel_progress(const ref_ksel_scene_t *s, const ref_ksel_kick_t *k, double heading);

#endif /* REF_KSEL_H */
