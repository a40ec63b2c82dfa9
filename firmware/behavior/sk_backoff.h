/*
 * sk_backoff.h - skill: back off and turn away when hooked on a robot or pushing a wall
 * (report section 4), for about a second, then ignore the body state for a cooldown (the 1 s
 * window still holds the old samples).
 *
 * The accelerometer's verdict alone is not trusted: in the simulator the tree (trained on
 * tools/statexp's command mix) says HOOKED/WALL in about half the frames of free walking, so
 * the local model must also see an obstacle (wall or robot) right in front.
 *
 * State:  backing off until, cooldown until, the turn's direction, back-offs so far.
 * Params: sk_backoff_params_t.
 */
#ifndef CMPACK_SK_BACKOFF_H
#define CMPACK_SK_BACKOFF_H

#include <stdbool.h>
#include <stdint.h>

#include "behavior/bview.h"
#include "hal.h"

typedef struct {
    int32_t duration_us; /* backing off: about a second */
    int32_t back_mm_s;   /* backwards speed then (positive number) */
    int32_t turn_bam_s;  /* turn rate then */
    int32_t cooldown_us; /* the body state is ignored this long after a back-off */
    q16_t min_conf_q16;  /* voted confidence needed */
} sk_backoff_params_t;

typedef struct {
    sk_backoff_params_t params;
    int64_t until_us;
    int64_t cooldown_until_us;
    int32_t turn_sign; /* +1 CCW, -1 CW */
    uint32_t backoffs;
} sk_backoff_t;

void sk_backoff_default_params(sk_backoff_params_t *p);
void sk_backoff_init(sk_backoff_t *s, const sk_backoff_params_t *p);
/* Starts a back-off when the view calls for one; true while backing off (walk and head set). */
bool sk_backoff_update(sk_backoff_t *s, const bview_t *v, hal_walk_cmd_t *walk, hal_head_t *head);

#endif /* CMPACK_SK_BACKOFF_H */
