/*
 * look.h - the active-localisation head skill (issue 17): a field player that keeps its camera on
 * the ball sees a landmark in a third of its frames, mostly one at a time, and its belief drifts
 * with the odometry of every push. Between looks at the ball, this skill glances at a landmark
 * (a beacon or a goal, chosen by the caller from the localisation pose) when localisation has
 * had no landmark for a while or is unsure, and gives the head back to the ball.
 *
 * Needs:    look_in_t every camera frame: time, whether localisation wants a look (and how
 *           urgently), the landmark to look at (egocentric bearing from the believed pose), and
 *           whether the ball allows it (not about to be kicked).
 * Provides: look_out_t: glancing or not, and the head angles while glancing.
 * Params:   look_params_t: the glance's dwell, the gaps between glances (short when unsure).
 *
 * A glance: the head turns to the landmark's bearing (the neck at 400 deg/s takes about 0.15 s
 * for 60 deg), holds it for dwell_us so a few frames see it, and returns; the next glance comes
 * no sooner than gap_us (gap_unsure_us when unsure) after this one ends.
 */
#ifndef CMPACK_LOOK_H
#define CMPACK_LOOK_H

#include <stdbool.h>
#include <stdint.h>

#include "hal.h"

typedef enum {
    LOOK_OK = 0,
    LOOK_ERR_ARG, /* null pointer or parameters out of range; state unchanged */
} look_status_t;

typedef struct {
    int32_t dwell_us;      /* time from the glance's start to the head's return */
    int32_t gap_us;        /* between glances when localisation only lacks a recent landmark */
    int32_t gap_unsure_us; /* between glances when localisation is unsure */
    int32_t tilt_bam;      /* head tilt while glancing: landmarks stand above the carpet */
} look_params_t;

typedef struct {
    int64_t t_us;
    bool wanted;                /* localisation would like a landmark (none seen for a while) */
    bool unsure;                /* ... and is unsure of the pose: glance more often */
    bool allowed;               /* the ball is far enough that the head may leave it */
    bool target_valid;          /* a landmark is within the head's reach */
    int32_t target_bearing_bam; /* egocentric, CCW positive */
} look_in_t;

typedef struct {
    bool glancing;
    hal_head_t head; /* set when glancing */
} look_out_t;

typedef struct {
    look_params_t params;
    int64_t until_us;    /* the current glance ends then (0: none yet) */
    int64_t next_us;     /* no new glance before then */
    int32_t bearing_bam; /* the current glance's target, held for the whole glance */
    uint32_t glances;
} look_t;

void look_default_params(look_params_t *p);
look_status_t look_init(look_t *l, const look_params_t *p);
look_status_t look_update(look_t *l, const look_in_t *in, look_out_t *out);

#endif /* CMPACK_LOOK_H */
