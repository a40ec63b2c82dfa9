/*
 * cam.h - the ERS-7 camera model in fixed point: pixel to ray, ray to ground plane, ground
 * point to pixel, horizon line.
 *
 * Needs:    head joint angles and body posture at exposure (hal_camera_frame_t).
 * Provides: the camera pose in the egocentric frame and the four projections below.
 * Params:   cam_params_t: image size, principal point, focal lengths, chain offsets.
 *
 * Frames (this header is the definition the simulator's double-precision chain matches):
 *   Egocentric E: origin on the ground directly under the body centre, x forward, y left,
 *     z up; angles counter-clockwise positive about z (bearing), up positive (elevation).
 *   Body B: origin at the body centre, body_height_mm above E's origin (hal.h's
 *     body_height_mm, read as THE BODY CENTRE's height), pitched nose down by body_pitch_bam.
 *   Chain, applied right to left to a point p in the camera frame (DESIGN.md offsets, mm):
 *     p_E = T(0, 0, body_height) Ry(pitch) T(67.5, 0, 19.5) Ry(-tilt) Rz(pan)
 *           T(0, 0, 80) Ry(-nod) T(81.06, 0, -14.6) p
 *   i.e. the neck tilt joint is 67.5 mm forward of and 19.5 mm above the body centre; tilt
 *   about y there, then pan about z, then 80 mm up to the nod joint, nod about y, then the
 *   camera 81.06 mm forward and 14.6 mm down. Ry(a) = [[cos a, 0, sin a], [0, 1, 0],
 *   [-sin a, 0, cos a]] (right-handed: positive a turns +x towards -z, nose down); Rz(a)
 *   turns +x towards +y. ERS-7 joint signs: tilt 0 = level, negative = head down
 *   (-75..0 deg); pan positive = left; nod positive = nose up (-15..45 deg); hence the minus
 *   signs on tilt and nod.
 *   then, for a calibrated robot (cam_calib_t), the readings less their offsets and the mounting
 *   T(mount) Rz(yaw) Ry(pitch) Rx(roll) after the last offset.
 *   Camera frame: optical axis +x, image columns grow towards -y, image rows towards -z.
 * Image: column 0 at the left, row 0 at the top; pixel (c, r) has its centre at (c, r);
 *   pinhole with the principal point at ((W-1)/2, (H-1)/2) = (103.5, 79.5) and focal lengths
 *   fx = (W/2) / tan(hfov/2) = 104 / tan(28.45 deg) = 191.943 px,
 *   fy = (H/2) / tan(vfov/2) =  80 / tan(22.60 deg) = 192.188 px (FOV 56.9 x 45.2 deg).
 *   The ray of pixel (c, r) in the camera frame is (1, -(c - cx)/fx, -(r - cy)/fy).
 * Numbers: rotation in Q2.30, positions and ray components in Q16 (mm, or the ray scaled so its
 *   camera-frame x is 1.0); results in mm and bam.
 */
#ifndef CMPACK_VISION_CAM_H
#define CMPACK_VISION_CAM_H

#include <stdbool.h>
#include <stdint.h>

#include "fix/fix.h"
#include "hal.h"

/* Defaults in Q16 (value * 65536, rounded): the formulas are in the header comment. */
#define CAM_FX_Q16 12579205    /* 191.9434 px */
#define CAM_FY_Q16 12595210    /* 192.1877 px */
#define CAM_MAX_RANGE_MM 20000 /* ground points beyond this are reported as CAM_ERR_FAR */

typedef enum {
    CAM_OK = 0,
    CAM_ERR_ARG,    /* null pointer */
    CAM_ERR_NO_HIT, /* the ray does not reach the plane (at or above the horizon) */
    CAM_ERR_FAR,    /* the hit is beyond CAM_MAX_RANGE_MM */
    CAM_ERR_BEHIND, /* the point is behind the camera (or in its plane) */
} cam_status_t;

/* A robot's own camera (its calibration, issue 28): what the nominal chain leaves out. The joint
 * offsets are what its joints read at true zero (subtracted from every reading); the mounting is
 * the camera's rotation Rz(yaw) Ry(pitch) Rx(roll) about its own forward, left and up axes after a
 * displacement along them, applied after the chain's last offset. All zero: the nominal camera. */
typedef struct {
    bam_t joint_offset_bam[3]; /* tilt, pan, nod */
    bam_t mount_bam[3];        /* roll (about forward), pitch (about left, + looks down), yaw (+ left) */
    q16_t mount_mm_q16[3];     /* along forward, left, up */
} cam_calib_t;

#define CAM_CALIB_MAX_BAM 1820 /* 10 deg: a larger error is a broken robot, not a calibration */
#define CAM_CALIB_MAX_MM 20

/* True when every value is within CAM_CALIB_MAX_*. */
bool cam_calib_valid(const cam_calib_t *calib);

typedef struct {
    uint16_t width, height;
    q16_t cx_q16, cy_q16;   /* principal point, pixels */
    q16_t fx_q16, fy_q16;   /* focal lengths, pixels */
    q16_t neck_mm_q16[3];   /* body centre to neck tilt joint */
    q16_t nod_mm_q16[3];    /* tilt/pan joint to nod joint */
    q16_t camera_mm_q16[3]; /* nod joint to camera */
    cam_calib_t calib;      /* this robot's camera; zero in cam_default_params */
} cam_params_t;

typedef struct {
    hal_head_t head;
    int32_t body_height_mm; /* body centre above ground */
    bam_t body_pitch_bam;   /* nose down positive */
} cam_pose_t;

typedef struct {
    int32_t m[3][3]; /* Q2.30 */
} cam_rot_t;

typedef struct {
    cam_params_t params;
    cam_rot_t rot_q30;   /* E <- camera */
    q16_t pos_mm_q16[3]; /* camera centre in E */
} cam_t;

/* A ray in E: dir = rot * (1, -(c-cx)/fx, -(r-cy)/fy), Q16; bearing and elevation in bam. */
typedef struct {
    q16_t dir_q16[3];
    bam_t bearing_bam;
    bam_t elevation_bam;
} cam_ray_t;

/* Horizon: pixels whose ray is level. row(c) = row0 + slope * c. `valid` false when the
 * camera looks straight up or down (no horizon line in the image plane). */
typedef struct {
    bool valid;
    q16_t row_at_col0_q16;
    q16_t slope_q16;      /* rows per column */
    bool up_is_row_minus; /* true when "above the horizon" means smaller rows (camera upright) */
} cam_horizon_t;

void cam_default_params(cam_params_t *params);
void cam_init(cam_t *cam, const cam_params_t *params);
/* Recompute the pose for new joint angles and posture. */
void cam_update(cam_t *cam, const cam_pose_t *pose);
/* The same with the body rolled by roll_bam (left side up positive; Rx(roll) after the pitch, as the
 * simulator's body model rolls): the frame's tilt correction (tilt.h, issue 28). 0: cam_update. */
void cam_update_rolled(cam_t *cam, const cam_pose_t *pose, bam_t roll_bam);

cam_status_t cam_pixel_to_ray(const cam_t *cam, q16_t col_q16, q16_t row_q16, cam_ray_t *ray);
/* Intersection of the ray with the horizontal plane z = plane_z_mm (0 = ground). */
cam_status_t cam_ray_to_plane(const cam_t *cam, const cam_ray_t *ray, int32_t plane_z_mm, int32_t *x_mm, int32_t *y_mm);
/* Pixel of an egocentric point (mm). Coordinates may lie outside the image. */
cam_status_t cam_point_to_pixel(const cam_t *cam, int32_t x_mm, int32_t y_mm, int32_t z_mm, q16_t *col_q16,
                                q16_t *row_q16);
void cam_horizon(const cam_t *cam, cam_horizon_t *hz);
/* True when the ray of the pixel points above the horizontal (dir z > 0). */
bool cam_above_horizon(const cam_t *cam, q16_t col_q16, q16_t row_q16);

#endif /* CMPACK_VISION_CAM_H */
