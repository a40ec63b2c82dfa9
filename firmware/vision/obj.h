/*
 * obj.h - object percepts from regions: the ball, the two goals, the four beacons (team
 * report 2; CMPack'04 high-level vision).
 *
 * Needs:    cmv_t regions of this frame, cam_t posed for this frame.
 * Provides: obj_out_t, one obj_percept_t per object type (visible or not), with egocentric
 *           bearing (ccw positive), elevation of the image centroid's ray, distance on the
 *           ground from the egocentric origin, the distance's source, a confidence, and the
 *           image centroid, box and area.
 * Params:   obj_params_t (object sizes from DESIGN.md's field, thresholds).
 *
 * Distances: the ball from the ray through its centroid meeting the plane z = ball radius
 *   (accurate close by, report 2.1) when that point is nearer than ground_max_mm, else from
 *   its apparent radius (D = R sqrt(f^2 + r^2) / r). Goals from the ray through the bottom
 *   centre of the region meeting the ground. Beacons from their apparent height: for a
 *   vertical object of height H between rays of slopes t_top and t_bottom (dz / horizontal),
 *   the horizontal distance is H / (t_top - t_bottom), exact for any camera height.
 * Order: beacons first; a goal-coloured region that is one band of an accepted beacon is never
 *   a goal candidate (a beacon's cyan or yellow band looked like a goal five metres away and
 *   made localisation reset while it was right: found by tools/loccheck).
 * Rejections (counted in obj_out_t.rejected): regions smaller than the minimum area; a goal whose
 *   region is taller than 1.5 x (goal height at its ground distance) + 4 px; a ball or
 *   goal whose ground contact lies at or above the horizon; a ball whose pixel radius differs
 *   from the radius expected at its ground-plane distance by more than size_tolerance (or only
 *   when larger, if it touches the image border) unless the camera tilts (tilt_sd_q16 above the
 *   observation's own noise) and its elevation agrees with its size within 3 SDs; a beacon whose implied centre height is further than
 *   beacon_height_tol_mm (plus 3 tilt SDs times its distance) from the known one.
 * Tilt observations (issue 28): the accepted ball, if unclipped and round, and each accepted beacon
 *   give the residual of their measured elevation against the one their size-based distance implies
 *   (tilt.h): the ball's centre at asin((R - z_cam) / D) for D = R / sin a from the camera, the
 *   beacon's band boundary at atan((300 - z_cam) / d), d its size-based horizontal distance; and
 *   each accepted goal wholly inside the image, its foot at atan(-z_cam / d), d = H / (t_top - t_foot)
 *   the distance of the front corner its region spans (obj.c, obj_goal_tilt_obs).
 */
#ifndef CMPACK_VISION_OBJ_H
#define CMPACK_VISION_OBJ_H

#include <stdbool.h>
#include <stdint.h>

#include "fix/fix.h"
#include "vision/cam.h"
#include "vision/cmv.h"
#include "vision/tilt.h"

typedef enum {
    OBJ_BALL = 0,
    OBJ_GOAL_CYAN,
    OBJ_GOAL_YELLOW,
    OBJ_BEACON_PINK_CYAN,   /* pink over cyan */
    OBJ_BEACON_CYAN_PINK,   /* cyan over pink */
    OBJ_BEACON_PINK_YELLOW, /* pink over yellow */
    OBJ_BEACON_YELLOW_PINK, /* yellow over pink */
    OBJ_COUNT
} obj_type_t;

typedef enum { OBJ_DIST_NONE = 0, OBJ_DIST_GROUND, OBJ_DIST_SIZE } obj_dist_src_t;

typedef struct {
    bool visible;
    bam_t bearing_bam;   /* egocentric, ccw positive */
    bam_t elevation_bam; /* of the centroid's ray */
    int32_t distance_mm; /* on the ground, from the egocentric origin */
    int32_t x_mm, y_mm;  /* egocentric position */
    obj_dist_src_t distance_source;
    q16_t confidence_q16; /* 0..1 */
    q16_t cen_x_q16, cen_y_q16;
    uint16_t x_min, x_max, y_min, y_max;
    uint32_t area_px;
} obj_percept_t;

typedef struct {
    obj_percept_t percepts[OBJ_COUNT];
    uint32_t rejected;
    /* Tilt observations (tilt.h, issue 28) of this frame's accepted ball (unclipped and round) and
     * beacons, in that order: what their sizes say of the camera's tilt. */
    tilt_obs_t tilt_obs[TILT_OBS_MAX];
    uint8_t tilt_obs_n;
} obj_out_t;

typedef struct {
    int32_t ball_radius_mm;       /* 42 */
    int32_t ground_max_mm;        /* ball: ground-plane distance used below this, 1500 */
    q16_t size_tolerance_q16;     /* ball pixel radius / expected within [1/t, t], t = 1.6 */
    uint32_t ball_min_area_px;    /* 4 */
    uint32_t goal_min_area_px;    /* 40 */
    uint32_t beacon_min_area_px;  /* 6 per colour */
    int32_t beacon_band_mm;       /* height of each coloured band, 100 */
    int32_t beacon_centre_mm;     /* height of the pink/colour boundary above ground, 300 */
    int32_t beacon_height_tol_mm; /* 120 */
    int32_t beacon_radius_mm;     /* 50: size gives the near surface, percepts the axis */
    int32_t goal_height_mm;       /* 300: a goal region much taller than this is not a goal */
    /* Measurement noise of the tilt observations (tilt.h), pixels: the ball's angular radius, a
     * beacon's angular height (two edges), an elevation (a centroid or a band boundary). */
    q16_t tilt_ball_radius_sd_q16; /* 0.2 px */
    /* The ball region's angular radius exceeds the disc's by this much (0.05 px; visioncheck's ideal
     * camera, 0.2-2.5 m: 0.04-0.11 px over): taken off for the tilt observation only, the percept's
     * own size-based distance stays as it was (with it, the ideal camera's games were worse). */
    q16_t ball_radius_bias_q16;
    q16_t tilt_beacon_height_sd_q16; /* 0.5 px */
    q16_t tilt_row_sd_q16;           /* 0.3 px */
    int32_t tilt_goal_min_px;        /* 8: a goal this many rows tall or more gives a tilt observation; 0: none */
    /* The height a goal's rows span in one column for the tilt observation: 305 mm for the walls' 300
     * (the edge pixels the goal's colour takes at its top and foot; visioncheck's ideal camera, goals at
     * 1-5 m: with 300 the size-based distance was 2.8 % longer than the ground-plane one, with 305
     * 0.0 % in the median). */
    int32_t tilt_goal_height_mm;
    int32_t tilt_goal_foot_px; /* 4: the edge's rows may fall short of the region's by this + 1/6 of them */
} obj_params_t;

typedef struct {
    obj_params_t params;
    /* The tilt's SD the checks allow for (tilt.h, Q16 rad; set by vision before each frame): a
     * ball whose size and elevation disagree within 3 SD of it is kept, a beacon's centre height
     * may be off by 3 SD times its distance more. 0 (obj_init): the checks of an untilted camera. */
    q16_t tilt_sd_q16;
} obj_t;

void obj_default_params(obj_params_t *params);
void obj_init(obj_t *obj, const obj_params_t *params);
void obj_update(obj_t *obj, const cmv_t *cmv, const cam_t *cam, obj_out_t *out);

#endif /* CMPACK_VISION_OBJ_H */
