/*
 * camcalib_file.h - a robot's camera calibration file (issue 28): what tools/camcalib writes
 * and the simulator reads into robot_params_t.cam_calib (scenario key camera.calib_file).
 * Host-side code only (the firmware gets the numbers, never the file).
 *
 * Format: plain text, one robot per file, at most CAMCALIB_MAX_BYTES bytes. Lines starting
 * with '#' and blank lines are comments. The first other line is exactly
 *     cmpack04-camcalib 1
 * (the format and its version), then one "KEY VALUE" pair per line (spaces or tabs between),
 * each of these nine exactly once, in any order:
 *     tilt_offset_deg, pan_offset_deg, nod_offset_deg   what each head joint reads at its true
 *                                                       zero (cam_calib_t.joint_offset_bam)
 *     mount_roll_deg, mount_pitch_deg, mount_yaw_deg    the camera's mounting rotation about its
 *                                                       forward, left (+ looks down) and up
 *                                                       (+ looks left) axes (cam_calib_t.mount_bam)
 *     mount_fwd_mm, mount_left_mm, mount_up_mm          its displacement along them
 * and optionally, for the reader's information only: residual_px, frames, features (numbers).
 * VALUE is a decimal number (strtod's syntax, finite). Anything else (another key, a key twice,
 * a missing key, trailing text, a value out of cam_calib_valid's range) is refused with a
 * message naming the file, the line and the key, and the caller's calibration is left as it was.
 */
#ifndef CMPACK_CAMCALIB_FILE_H
#define CMPACK_CAMCALIB_FILE_H

#include <stddef.h>

#include "vision/cam.h"

#define CAMCALIB_MAGIC "cmpack04-camcalib"
#define CAMCALIB_VERSION 1
#define CAMCALIB_MAX_BYTES 4096
#define CAMCALIB_ROBOT_TOKEN "{robot}" /* in a file pattern: the robot's index in the scenario */
#define CAMCALIB_SEED_TOKEN "{seed}"   /* and the scenario's seed (a simulated robot's errors are drawn from it) */

typedef enum {
    CAMCALIB_OK = 0,
    CAMCALIB_ERR_ARG,     /* null pointer, or a pattern that does not fit */
    CAMCALIB_ERR_IO,      /* cannot open or read the file, or it is too long */
    CAMCALIB_ERR_FORMAT,  /* not a calibration file, a malformed line, an unknown or repeated key */
    CAMCALIB_ERR_MISSING, /* a required key is absent */
    CAMCALIB_ERR_RANGE,   /* a value beyond what cam_calib_valid accepts */
} camcalib_status_t;

/* Parses len bytes of text (named `name` in messages) into *out. On any error *out is untouched
 * and err holds "NAME:LINE: key 'K': what is wrong" (err may be NULL). */
camcalib_status_t camcalib_parse(const char *text, size_t len, const char *name, cam_calib_t *out, char *err,
                                 size_t err_len);

/* The same for the file at path. */
camcalib_status_t camcalib_load(const char *path, cam_calib_t *out, char *err, size_t err_len);

/* The file of robot `robot` in a game of `seed`: pattern with each CAMCALIB_ROBOT_TOKEN replaced
 * by the robot's index and each CAMCALIB_SEED_TOKEN by the seed (a pattern without them is one
 * file for every robot and seed). 0, or -1 (out "") when it does not fit. */
int camcalib_path(const char *pattern, int robot, unsigned long long seed, char *out, size_t out_len);

/* Robot `robot`'s calibration in a game of `seed`: camcalib_path, then camcalib_load; on any
 * error *out is untouched and err says "robot N: camera calibration: why". */
camcalib_status_t camcalib_load_robot(const char *pattern, int robot, unsigned long long seed, cam_calib_t *out,
                                      char *err, size_t err_len);

#endif /* CMPACK_CAMCALIB_FILE_H */
