/*
 * move.h - the walking and head motions every skill is made of: turn towards a bearing, walk
 * to an egocentric point, keep the head on a target, scan. Plain functions of their inputs
 * except the scan, whose phase lives in head_scan_t (one per robot: a scan that is interrupted
 * and taken up again goes on where it was).
 */
#ifndef CMPACK_MOVE_H
#define CMPACK_MOVE_H

#include <stdint.h>

#include "hal.h"

/* Degrees to bam, for parameters written in degrees. */
#define MOVE_DEG(d) ((int32_t)((d)*65536 / 360))

typedef struct {
    int32_t max_fwd_mm_s;   /* e.g. 400 */
    int32_t max_turn_bam_s; /* e.g. 180 deg/s = 32768 */
} move_limits_t;

typedef struct {
    int32_t phase_bam; /* a triangle wave's phase, half a turn per second */
} head_scan_t;

/* Turn rate proportional to the bearing (full rate at 45 deg), clamped. */
int32_t move_turn_towards(const move_limits_t *m, int32_t bearing_bam);
/* Walk to an egocentric point: turn to it, walk faster the better it is ahead (none beyond
 * 60 deg). Sets turn and forward speed; leaves vy alone. */
void move_walk_to(const move_limits_t *m, int32_t x_mm, int32_t y_mm, hal_walk_cmd_t *walk);

/* Head at a target: pan at its bearing, tilt down more the closer it is (about -5 deg at
 * 1.5 m, -50 near). */
void head_track(int32_t bearing_bam, int32_t dist_mm, hal_head_t *head);
/* Head straight ahead, tilted by tilt_bam. */
void head_ahead(int32_t tilt_bam, hal_head_t *head);
/* Sweep +-80 deg at tilt -10 deg (searching). */
void head_scan(head_scan_t *s, int64_t dt_us, hal_head_t *head);
/* Track a target's bearing swept +-20 deg (looking where something should be). */
void head_sweep_at(head_scan_t *s, int64_t dt_us, int32_t bearing_bam, int32_t dist_mm, hal_head_t *head);

#endif /* CMPACK_MOVE_H */
