/*
 * radial.h - radial scan-line vision (team report 2.1, Fig. 1 and Fig. 2): obstacles, walls,
 * field lines, robots, the ball and goals along ground rays every 5 degrees around the robot,
 * with ground-plane distances, plus the free carpet in front of the first object.
 *
 * Needs:    cam_t posed for this frame (cam.h), and either the frame's class image (seg.h
 *           class ids, row-major, width == stride) or, for lazy classification, the YUV frame
 *           and the colour table (only the pixels on the scan lines are looked up).
 * Provides: rad_out_t: per scan angle the image segment walked, its runs' count, the objects
 *           found (type, distance, angle, egocentric point, image run) and the clear extent;
 *           rad_points() turns it into egocentric points for the local model.
 * Params:   rad_params_t: ranges, k, the 50 mm wall width, the peek-ahead window, and the
 *           ok/best table (default: rad_default_rules in radial.c, the one place it lives).
 *
 * Procedure (Fig. 2):
 *   1. Corners: the four corner pixels' rays meet the ground at g (egocentric). A corner whose
 *      ray misses the ground (at or above the horizon) or meets it beyond max_range_mm from
 *      the origin is clipped to the point of its ray's horizontal direction max_range_mm
 *      away from the camera. The corners' bearings seen from the origin (the point under the
 *      body centre), measured relative to the optical axis so the span never wraps, give
 *      [min, max]; it is snapped inwards to the fixed angles i * 5 deg (i = 0..71).
 *   2. Line: the ground ray P(r) = r (cos a, sin a, 0), r in [min_range, max_range] mm, is a
 *      straight image line. Its camera coordinates are affine in r, so "in front of the
 *      camera" (depth >= RAD_MIN_DEPTH_MM) and "inside the image" (0 <= col <= W-1,
 *      0 <= row <= H-1) are five linear inequalities A + B r >= 0: their intersection is
 *      the visible r-interval (exact: no projection of points behind the camera, no
 *      clipping after saturation). Its end points are projected and the segment is walked
 *      from the near end (DDA: one sample per pixel along the major axis, positions exact in
 *      Q16, no accumulated error). Every sample is a ground point, hence below the horizon.
 *   3. Runs: consecutive samples of one class form a run (class, first sample, length, start
 *      and end pixel). At most RAD_MAX_RUNS per line: the walk stops there (line.truncated).
 *   4. IdentifyObjects (report 2.1): for each rule, the object is the first maximal set of
 *      consecutive runs all of "ok" classes whose pixels of the "best" class outnumber all
 *      its other pixels by at least k. Its image run and near end are those of the first
 *      best-class run in the set, its far end that of the last one.
 *      - White (wall rule): the set bridges gaps of at most RAD_WHITE_GAP_PX unknown pixels
 *        between white runs (counted as other pixels: noise and shading on a wall face
 *        otherwise cut it into pieces below k). A wall only if at least wall_min_width_mm wide and its white
 *        pixels are at least as many as the floor pixels after it on the line; otherwise a
 *        stripe. The width is measured across the scan line where the object stands: the
 *        white seen as a face standing at its near boundary, i.e. the height at which the ray
 *        through its far boundary crosses the near boundary's distance from the camera,
 *        face = Hc (Df - Dn) / Df (D horizontal from the camera's foot, Hc its height;
 *        unbounded when the far boundary's ray misses the ground). A wall shows its height
 *        (100 mm) at any range; a flat 25 mm line shows 25 Hc / (Df sin i) at incidence i,
 *        a few mm. (The width on the ground, far minus near, fails both ways: a line crossed
 *        at a grazing angle is 50..100 mm long on the ray, and the whole face of a wall
 *        200 mm away projects to 40 mm of ground. tools/visioncheck --dump shows the scenes.)
 *        A face measured so assumes the wall faces the camera: seen obliquely from close it
 *        reads low, and one cut off by the image edge shows only part of itself. So a white
 *        set whose far end is off the carpet is a wall whatever its face (off_carpet): the
 *        run after it is unknown (the hall above a wall) with fewer than k floor pixels on
 *        the rest of the line, or it runs into the image edge (not max_range_mm) with a face
 *        of at least half wall_min_width_mm (a flat 25 mm line shows a few mm, unless seen
 *        almost along its length: the residual stripe-as-wall cases).
 *        (visioncheck: walls taken for stripes 546 -> 45 of 7564, stripes for walls 28 ->
 *        36 of 1930.) The white rule goes on past stripes: the first stripe and the first
 *        wall are reported.
 *      - Unknown: an unknown obstacle, then peek ahead: the red and blue runs after it on the
 *        line whose rays pass through the robot's uniform volume (uniform_z_min..max mm up,
 *        from 50 mm before to robot_depth_mm beyond its near end, horizontally from the
 *        camera): at least uniform_min_px red (or blue) pixels, more than of the other
 *        uniform, relabel it red (blue) robot (relabelled). Then peek across: the uniform is
 *        on the robot's back and sides, often under the neighbouring line only; an unknown
 *        obstacle within robot_join_mm (ground) of a red (blue) robot on a neighbouring line
 *        becomes one too (relabelled, across), unless its two neighbours disagree or the line
 *        has a robot of that colour already.
 *      - One object per type per line, the nearest; sorted near to far; with stop_at_wall,
 *        objects starting beyond the first wall's far end are dropped (off the field).
 *   5. Distance: the ray through the object's near boundary (midpoint between its first
 *      sample and the sample before, or the first sample at the line's start) meets the
 *      ground plane (cam_pixel_to_ray, cam_ray_to_plane); distance_mm = |(x, y)| from the
 *      origin. Ball: that ray is tangent to the ball and meets the ground R tan(b/2) short
 *      of its contact point (b the ray's depression, R = ball_radius_mm): the point is moved
 *      on by that much, so the ball's point is its contact point (rays through the ball's
 *      centre line; a ray passing it off-centre reads up to 0.4 R / sin b long). Clear: when floor pixels precede the first object, the carpet from the line's
 *      first sample to the first object's near boundary (or to the end of the last floor run
 *      when there is no object) is free.
 *
 * Types: rad_type_t has the order of the local model's lm_type_t (localmodel/lm.h), so a
 *   rad_type_t value is an lm_type_t value (test_radial.c checks every one).
 * Capacities: RAD_MAX_LINES (all 72 angles: cannot overflow), RAD_MAX_RUNS per line
 *   (truncates the line), RAD_MAX_OBJECTS per line (one per type: cannot overflow).
 * Bad input (null pointers, wrong image size, neither classes nor frame+table, parameters
 *   out of range): a status, and neither rad_t nor *out is changed.
 */
#ifndef CMPACK_VISION_RADIAL_H
#define CMPACK_VISION_RADIAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "fix/fix.h"
#include "hal.h"
#include "vision/cam.h"
#include "vision/seg.h"

#define RAD_ANGLES 72 /* scan angles, every 5 degrees (report 2.1) */
#define RAD_MAX_LINES RAD_ANGLES
#define RAD_MAX_RUNS 64       /* runs kept per line */
#define RAD_MIN_DEPTH_MM 10   /* ground points closer than this to the camera plane: not seen */
#define RAD_WHITE_GAP_PX 2    /* unknown pixels bridged inside a white set (step 4) */
#define RAD_DIST_UNKNOWN (-1) /* a boundary whose ray missed the ground (rounding at the horizon) */

/* Same order and values as lm_type_t (localmodel/lm.h). */
typedef enum {
    RAD_WALL = 0,
    RAD_STRIPE,
    RAD_UNKNOWN_OBST,
    RAD_RED_ROBOT,
    RAD_BLUE_ROBOT,
    RAD_BALL,
    RAD_CYAN_GOAL,
    RAD_YELLOW_GOAL,
    RAD_CLEAR,
    RAD_TYPE_COUNT
} rad_type_t;

#define RAD_OBJECT_TYPES RAD_CLEAR /* types an object can have */
#define RAD_MAX_OBJECTS RAD_OBJECT_TYPES

typedef enum {
    RAD_OK = 0,
    RAD_ERR_ARG,    /* null pointer, bad image size, no classes and no frame + table */
    RAD_ERR_PARAMS, /* a parameter out of range (rad_init keeps the defaults) */
} rad_status_t;

/* One row of the ok/best table: ok_mask bit c set = class c may be part of the object. A rule
 * with ok_mask 0 is off. The stripe row is not used: stripes come from the wall rule. */
typedef struct {
    uint16_t ok_mask;
    uint8_t best;
} rad_rule_t;

typedef struct {
    int32_t min_range_mm;                       /* nearest ground point scanned, 0 */
    int32_t max_range_mm;                       /* farthest ground point scanned and corner clip, 4000 */
    uint16_t k;                                 /* best pixels minus others, 5 (report) */
    int32_t wall_min_width_mm;                  /* 50 (report), measured as a face (step 4) */
    uint16_t uniform_min_px;                    /* uniform pixels needed to relabel, 4 */
    int32_t robot_depth_mm;                     /* peek-ahead: uniform up to this far beyond the foot, 350 */
    int32_t uniform_z_min_mm, uniform_z_max_mm; /* height band of the uniform, 100..240 */
    int32_t robot_join_mm;                      /* peek across: near points this close are one robot, 200 */
    int32_t ball_radius_mm;                     /* 42: ball distance is to its contact point (step 5) */
    bool stop_at_wall;                          /* drop objects beyond the first wall, true */
    rad_rule_t rules[RAD_OBJECT_TYPES];
} rad_params_t;

/* One run of one class along a line, in walk order (near to far). */
typedef struct {
    uint8_t cls;
    uint16_t first;          /* index of its first sample on the line */
    uint16_t len;            /* samples */
    uint16_t c0, r0, c1, r1; /* pixel of its first and last sample */
} rad_run_t;

typedef struct {
    rad_type_t type;
    bool relabelled;            /* an unknown obstacle the peek-ahead (or across) made a robot */
    bool across;                /* relabelled from the neighbouring line's robot */
    bool clipped_near;          /* starts at the line's first sample: may extend closer */
    int32_t distance_mm;        /* ground distance of the near boundary from the origin */
    int32_t x_mm, y_mm;         /* egocentric ground point of the near boundary */
    int32_t far_mm;             /* same for the far boundary, RAD_DIST_UNKNOWN if it missed */
    bam_t angle_bam;            /* the scan angle */
    uint16_t first, last;       /* sample indices of its first and last best-class pixel */
    uint16_t c0, r0, c1, r1;    /* image run: first and last best-class pixel */
    uint16_t best_px, other_px; /* counts over the ok set that made it */
    int32_t face_mm;            /* wall/stripe: height of the white as a face at its near end */
    bool off_carpet;            /* wall by its far end off the carpet, not by its face (step 4) */
} rad_object_t;

typedef struct {
    uint8_t angle_idx; /* 0..71: angle = idx * 5 deg */
    bam_t angle_bam;
    int32_t near_mm, far_mm;              /* ground range of the visible segment (r at its ends) */
    q16_t c0_q16, r0_q16, c1_q16, r1_q16; /* image end points (near, far), Q16 px */
    uint16_t samples;                     /* pixels walked; 0: the ray is not in the image */
    uint16_t run_count;
    bool truncated; /* RAD_MAX_RUNS reached: the rest of the line was not read */
    uint8_t object_count;
    rad_object_t objects[RAD_MAX_OBJECTS];
    bool clear_valid;
    int32_t clear_near_mm, clear_far_mm; /* free carpet along the ray */
} rad_line_t;

typedef struct {
    uint8_t line_count;
    rad_line_t lines[RAD_MAX_LINES];
    int32_t span_lo_bam, span_hi_bam; /* corner bearings (unsnapped), lo <= hi, may exceed +-half */
    uint32_t samples;                 /* pixels walked in all lines */
    uint32_t truncated_lines;
} rad_out_t;

/* What one frame offers: classes, or frame + table (lazy classification). */
typedef struct {
    const cam_t *cam;
    const uint8_t *classes;          /* width x height, or NULL */
    uint16_t width, height;          /* must equal the camera's */
    const hal_camera_frame_t *frame; /* used when classes is NULL */
    const seg_table_t *table;
} rad_in_t;

typedef struct {
    rad_params_t params;
    rad_run_t runs[RAD_MAX_RUNS]; /* scratch: the runs of the line being read */
    uint32_t frames;
} rad_t;

/* An egocentric point for the local model (type as lm_type_t). */
typedef struct {
    int32_t x_mm, y_mm;
    rad_type_t type;
} rad_point_t;

void rad_default_params(rad_params_t *params);
/* NULL params: defaults. Returns RAD_ERR_PARAMS (and uses the defaults) when out of range. */
rad_status_t rad_init(rad_t *rad, const rad_params_t *params);
rad_status_t rad_update(rad_t *rad, const rad_in_t *in, rad_out_t *out);

/* Angle of scan index i (0..71) in bam, i * 65536 / 72 rounded, wrapped to [-32768, 32767]. */
bam_t rad_angle_bam(int32_t idx);

/* Points for the local model: every object's near point, then clear points every
 * clear_step_mm (> 0) along each clear extent, its far end included. Returns the number
 * written (at most max_points; the rest is dropped, objects first so they survive). */
size_t rad_points(const rad_out_t *out, int32_t clear_step_mm, rad_point_t *points, size_t max_points);

#endif /* CMPACK_VISION_RADIAL_H */
