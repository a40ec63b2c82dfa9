/*
 * bench_scene.h - realistic benchmark frames for vision (issue 3: "Keep the benchmark frames
 * realistic (rendered field scenes once the simulator exists), not uniform").
 *
 * Provides: BENCH_SCENE_VIEWS typical game views of the 2004 field rendered by the
 * simulator's own renderer (host_sim/render.c, host_sim/camchain.c) with the game's camera
 * parameters and seeded sensor noise, as camera frames the firmware reads (YUV planes, head
 * angles, body height and pitch), and the default colour table (data/tables/default.cmvt,
 * embedded at build time so the bench does not depend on the runner's working directory).
 * Needs: field_2004 (firmware/field), libm; hosted setup code only (doubles, assert): call it
 * from a bench case's setup(), never inside a measured loop. Build: list bench_scene.c,
 * host_sim/render.c and host_sim/camchain.c in BENCH_EXTRA_SRC_<bench> (tools/cycles/cycles.mk).
 *
 * The header itself is freestanding-clean, so ERS7-flag bench files can include it.
 * Rendering is deterministic (fixed poses and noise seeds): the same frames every run.
 */
#ifndef CMPACK_BENCH_SCENE_H
#define CMPACK_BENCH_SCENE_H

#include <stddef.h>
#include <stdint.h>

#include "hal.h"
#include "vision/vision.h"

typedef enum {
    BENCH_SCENE_GOAL = 0,  /* down the field at the yellow goal, a yellow-pink beacon beside it */
    BENCH_SCENE_BALL = 1,  /* head down at a ball 450 mm in front, near the centre circle */
    BENCH_SCENE_ROBOT = 2, /* a blue robot 850 mm ahead facing us, the ball, a team mate */
    BENCH_SCENE_WALL = 3,  /* the side wall at an angle, a beacon in the corner of the view */
    BENCH_SCENE_VIEWS
} bench_scene_view_t;

/* Short name of a view ("goal", "ball", "robot", "wall"); "?" out of range. */
const char *bench_scene_name(int view);

/* Renders the view on first use (later calls return the same frame) and returns the frame:
 * planes owned by bench_scene.c, 32-byte aligned, stride = width = 208. NULL for a bad view. */
const hal_camera_frame_t *bench_scene_frame(int view);

/* The ground-truth colour class per pixel (field_class_t = seg class ids) of a rendered view. */
const uint8_t *bench_scene_truth(int view);

/* The bytes of data/tables/default.cmvt. */
const uint8_t *bench_scene_table(size_t *len);

/* The one call for a vision bench: vision_init(v, NULL), load the default table (aborts with a
 * message on stderr if it does not load), render the view; returns its frame. */
const hal_camera_frame_t *bench_scene_setup(vision_t *v, int view);

#endif /* CMPACK_BENCH_SCENE_H */
