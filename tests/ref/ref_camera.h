/*
 * ref_camera.h - double-precision reference of the ERS-7 camera chain (cam.h defines the
 * frames; the constants here are typed in again from DESIGN.md / the ERS-7 data, not taken
 * from the firmware), built with 4x4 homogeneous matrices, plus pinhole projection from the
 * field of view. Used by the vision unit tests; angles in radians, lengths in mm.
 */
#ifndef CMPACK_REF_CAMERA_H
#define CMPACK_REF_CAMERA_H

#include <stdbool.h>

typedef struct {
    double m[4][4]; /* egocentric <- camera */
    double fx, fy, cx, cy;
} ref_cam_t;

/* tilt, pan, nod, body pitch (nose down) in radians; body centre height in mm. */
void ref_cam_pose(ref_cam_t *c, double tilt, double pan, double nod, double body_height_mm, double body_pitch);
/* Camera centre in egocentric coordinates. */
void ref_cam_position(const ref_cam_t *c, double p[3]);
/* Egocentric direction of the ray through pixel (col, row), camera-frame x = 1. */
void ref_cam_ray(const ref_cam_t *c, double col, double row, double d[3]);
/* Ray hits plane z = plane_z: false if it never does (going up or level). */
bool ref_cam_ray_plane(const ref_cam_t *c, const double d[3], double plane_z, double *x, double *y);
/* Pixel of an egocentric point; false when behind the camera. */
bool ref_cam_project(const ref_cam_t *c, const double p[3], double *col, double *row);
/* Row of the horizon at a column (rays level); false when undefined. */
bool ref_cam_horizon_row(const ref_cam_t *c, double col, double *row);

#endif /* CMPACK_REF_CAMERA_H */
