/*
 * khist.h - the ball history of the kick lab's angle trials (report section 6.1): the ball
 * relative to the robot over the last KHIST_FRAMES vision frames, from vision alone (the
 * percept, not the world model), unknown for the frames it was not seen; and the line fitted
 * to it, whose direction is the angle of the ball's trajectory.
 *
 * The fit: least squares of x and of y on the frame time (the line through the history,
 * parametrised by time). Its direction atan2(S_yt, S_xt) is exactly the trajectory's for a
 * ball rolling straight at any speed (x and y are the same function of t, turned), whatever
 * the deceleration; the report's "slope of the line" (y on x) is the same direction for a
 * straight path, but cannot hold the near-vertical lines of the head kicks (70 deg) and gives
 * no sign (towards or away).
 *
 * A trial needs at least min_seen of the KHIST_FRAMES frames with the ball (the report's 20 of
 * 25), else it is refused (KHIST_TOO_FEW); a ball that has not moved (fitted speed below
 * min_speed_mm_s) is refused too (KHIST_NO_MOTION: the kick missed it).
 *
 * Capacity: KHIST_FRAMES entries, the oldest dropped (a ring). State: khist_t, the caller's.
 */
#ifndef CMPACK_KHIST_H
#define CMPACK_KHIST_H

#include <stdbool.h>
#include <stdint.h>

#define KHIST_FRAMES 25
#define KHIST_MAX_ABS_MM 16000     /* positions are clamped to this */
#define KHIST_MAX_SPAN_US 16000000 /* older entries' times are clamped to this before the newest */

typedef enum {
    KHIST_OK = 0,
    KHIST_ERR_ARG,   /* null pointer, bad parameters, or time going backwards: unchanged */
    KHIST_TOO_FEW,   /* fewer than min_seen frames with the ball */
    KHIST_NO_MOTION, /* the fitted speed is below min_speed_mm_s */
} khist_status_t;

typedef struct {
    uint32_t min_seen;      /* frames with the ball a fit needs (report: 20) */
    int32_t min_speed_mm_s; /* a slower ball has not been kicked */
} khist_params_t;

typedef struct {
    int64_t t_us;
    int32_t x_mm, y_mm; /* egocentric: x forward, y left */
    bool seen;
} khist_entry_t;

typedef struct {
    khist_params_t params;
    khist_entry_t e[KHIST_FRAMES]; /* entry k (counted from 0) at e[k % KHIST_FRAMES] */
    uint32_t n;                    /* entries pushed since the last clear */
} khist_t;

typedef struct {
    khist_status_t status;
    uint32_t frames;    /* frames in the window (KHIST_FRAMES once full) */
    uint32_t seen;      /* ... of them with the ball */
    int32_t angle_bam;  /* the trajectory's direction, egocentric, CCW (valid when OK) */
    int32_t speed_mm_s; /* the fitted speed along it (when OK or NO_MOTION) */
} khist_fit_t;

void khist_default_params(khist_params_t *p);
khist_status_t khist_init(khist_t *h, const khist_params_t *p);
void khist_clear(khist_t *h);
/* One vision frame: the ball's egocentric position when seen (x, y ignored otherwise). */
khist_status_t khist_push(khist_t *h, int64_t t_us, bool seen, int32_t x_mm, int32_t y_mm);
/* The fit over the window as it is now. */
khist_fit_t khist_fit(const khist_t *h);

#endif /* CMPACK_KHIST_H */
