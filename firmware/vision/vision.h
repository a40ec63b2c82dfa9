/*
 * vision.h - the low-level vision pipeline of one robot, in one place (team report 2, 2.1).
 *
 *   hal_camera_frame_t (YUV 208x160 planes, head angles, body posture)
 *     -> seg  (seg.h)  one table lookup per pixel: Y>>4, U>>2, V>>2 index a 64 KB threshold
 *                      map trained offline by tools/colortrain      -> class image, 1 B/pixel
 *     -> cmv  (cmv.h)  run-length encoding of each row, union-find over runs (CMVision),
 *                      regions per class with area, box, centroid, sorted by area
 *     -> cam  (cam.h)  the ERS-7 camera chain for this frame's joint angles: pixel <-> ray,
 *                      ray -> ground plane, horizon
 *     -> obj  (obj.h)  ball, two goals, four beacons with bearing, elevation, distance,
 *                      confidence; implausible regions rejected
 *     -> tilt (tilt.h) the body's pitch and roll in this frame from the ball's and the beacons'
 *                      sizes against their elevations (issue 28); a correction of 0.2 deg or more
 *                      poses the camera again and obj runs once more on it
 *     -> radial (radial.h) 72 scan lines from the robot on the class image: obstacles,
 *                      walls, field stripes, red and blue robots, clear carpet, each with its
 *                      ground distance (report 2.1), for the local model and the world model
 *
 * Needs:    a colour table (vision_load_table: the bytes of a table file), camera frames.
 * Provides: vision_out_t: percepts, radial vision, the horizon, counters of overflow and
 *           rejections.
 * Params:   vision_params_t: the parameters of cmv, cam, obj and radial.
 * Memory:   vision_t is about 250 KB (table 64 KB, class image 33 KB, runs and regions); the
 *           caller owns it, one per robot.
 */
#ifndef CMPACK_VISION_VISION_H
#define CMPACK_VISION_VISION_H

#include <stdbool.h>
#include <stdint.h>

#include "hal.h"
#include "vision/cam.h"
#include "vision/cmv.h"
#include "vision/obj.h"
#include "vision/radial.h"
#include "vision/seg.h"
#include "vision/tilt.h"

typedef enum {
    VISION_OK = 0,
    VISION_ERR_ARG,   /* null pointer, or frame size other than the camera's */
    VISION_ERR_TABLE, /* no colour table loaded: nothing was classified */
} vision_status_t;

typedef struct {
    cmv_params_t cmv;
    cam_params_t cam;
    obj_params_t obj;
    rad_params_t radial;
    bool radial_enabled; /* radial scan lines after the objects (report 2.1); default on */
    tilt_params_t tilt;
    bool tilt_enabled; /* the tilt correction (issue 28); default on */
} vision_params_t;

typedef struct {
    obj_out_t objects;
    cam_horizon_t horizon;
    tilt_est_t tilt; /* this frame's tilt correction (applied false: none, the nominal stance) */
    bool runs_overflow, regions_overflow;
    uint32_t frame_index;
    /* Radial vision on this frame's class image: obstacles, walls, stripes, robots, carpet. */
    bool radial_ok; /* false: disabled, or rad_update refused the frame (lines empty) */
    rad_out_t radial;
} vision_out_t;

typedef struct {
    seg_table_t table;
    uint8_t classes[HAL_CAM_WIDTH * HAL_CAM_HEIGHT] __attribute__((aligned(4)));
    cmv_t cmv;
    cam_t cam;
    obj_t obj;
    rad_t rad;
    tilt_t tilt;
    bool radial_enabled;
    bool tilt_enabled;
    uint32_t frames;
} vision_t;

void vision_default_params(vision_params_t *params);
void vision_init(vision_t *vision, const vision_params_t *params);
/* Load the colour table from a table file's bytes; on error the old table stays. */
seg_status_t vision_load_table(vision_t *vision, const uint8_t *bytes, size_t len);
vision_status_t vision_process(vision_t *vision, const hal_camera_frame_t *frame, vision_out_t *out);

#endif /* CMPACK_VISION_VISION_H */
