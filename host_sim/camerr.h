/*
 * camerr.h - the camera as a robot has it (issue 28): how the camera that draws a robot's picture
 * differs from the camera its firmware assumes. Host-only (double); all off by default, so a
 * scenario without these keys plays exactly as before.
 *
 * Three errors, each a scenario parameter (camera: in the scenario file), drawn per robot from the
 * scenario's seed where they are errors of the robot:
 * - The body rides the gait. The picture is drawn from the accelerometer's body model (simaccel:
 *   its height, pitch and roll as it trots), while the frame tells the firmware the walk's nominal
 *   stance (walk.body_h_mm, walk.pitch_deg), as a real walk engine knows only its commanded stance.
 *   The body model's own rest stance (standing, settled) maps onto the nominal one, so the error is
 *   the trot's motion and what pushes the body, not the two models' different zeros.
 * - Head joint sensing. The angles the firmware reads (sensor and camera frames) are the true
 *   angles of a few sensor periods before (the joint readings' latency), plus a fixed offset per
 *   joint and robot (a potentiometer's zero), plus Gaussian noise per reading.
 * - Camera mounting. The camera sits off its nominal place in the head by a small rotation about
 *   its own axes and a small displacement, fixed per robot.
 */
#ifndef HOST_SIM_CAMERR_H
#define HOST_SIM_CAMERR_H

#include <stdbool.h>
#include <stdint.h>

#include "accel/simaccel.h"
#include "camchain.h"
#include "vision/cam.h"

/* Readings kept for the latency: up to 7 sensor periods (56 ms) late. */
#define CAMERR_LAG_MAX 8

typedef struct {
    bool body_motion;        /* the picture rides the body model (needs the accelerometer model) */
    double joint_noise_deg;  /* SD of each head joint reading */
    double joint_offset_deg; /* SD of each joint's fixed offset, drawn per robot */
    double joint_latency_ms; /* the readings' age, rounded to whole 8 ms sensor periods */
    double mount_deg;        /* SD of the camera's mounting rotation about each of its axes */
    double mount_mm;         /* SD of its mounting displacement along each axis */
    bool calibrated;         /* each firmware is given its robot's joint offsets and mounting as
                                its calibration: a perfect calibration (an upper bound for any
                                calibration tool); the body's motion and the noise stay */
    char calib_file[256];    /* each firmware's calibration from this file instead (a calibration
                                tool's, common/camcalib_file.h; "{robot}" is replaced by the robot's
                                index in the scenario, "{seed}" by the seed); "" none */
} camerr_params_t;

typedef struct {
    double joint_offset_rad[3];                     /* tilt, pan, nod */
    double mount_rot_rad[3];                        /* about the camera's forward, left and up axes */
    double mount_mm[3];                             /* along them */
    double rest_h_m, rest_pitch_rad, rest_roll_rad; /* the body model's settled stance */
    double lag_rad[CAMERR_LAG_MAX][3];              /* true head angles of the last sensor periods */
    uint32_t lag_n;                                 /* readings pushed so far */
    int lag_frames;
    uint64_t rng; /* the readings' noise */
} camerr_robot_t;

/* True when any error is on (the scenario asked for one). */
bool camerr_any(const camerr_params_t *p);

/* Draws robot `robot`'s errors from `seed`, and its body model's rest stance from `accel` (stepped
 * on a copy: `accel` is untouched). */
void camerr_robot_init(camerr_robot_t *e, const camerr_params_t *p, uint64_t seed, int robot, const simaccel_t *accel);

/* The robot's fixed errors as the firmware's calibration (vision/cam.h), rounded to its units. */
void camerr_perfect_calib(const camerr_robot_t *e, cam_calib_t *out);

/* A sensor period: the true head angles (tilt, pan, nod, rad) at this period, and the reading the
 * firmware gets in this period's sensor frame. */
void camerr_sense_head(camerr_robot_t *e, const camerr_params_t *p, const double true_rad[3], double read_rad[3]);

/* A camera frame's reading: the latest period's (late) true angles with a fresh noise draw. Before
 * any sensor period, the angles given. */
void camerr_camera_head(camerr_robot_t *e, const camerr_params_t *p, const double true_rad[3], double read_rad[3]);

/* The camera under the picture: `nominal` (the walk's stance and the true head) moved by the body
 * model's deviation from its rest stance (into `out`), and the body's roll and the mounting error
 * (into `err`, for simcam_chain_err). `accel` NULL: no body motion. */
void camerr_true_body(const camerr_robot_t *e, const camerr_params_t *p, const simaccel_t *accel,
                      const simcam_body_t *nominal, simcam_body_t *out, simcam_errors_t *err);

#endif /* HOST_SIM_CAMERR_H */
