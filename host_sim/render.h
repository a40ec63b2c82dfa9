/*
 * render.h - the synthetic ERS-7 camera: a 208x160 YUV image by ray casting, with the
 * ground-truth label images beside it.
 *
 * Per frame: a background pass works per row: along a row the ray is linear in the column,
 * so every background test (ground point inside the carpet or a goal floor, exit through an
 * end or side wall below its top, goal mouth) is the sign of a linear function of the column;
 * between their roots the class is constant and is decided by one ray, the depths come from
 * one formula per segment. A row's carpet points lie on one straight line on the ground, so
 * each field line (a capsule) and the centre circle (a ring) cover intervals of columns found
 * in closed form (linear and quadratic inequalities in the column). Robot boxes are drawn by
 * their silhouettes: the hull of the projected corners (the box clipped at the camera's near
 * plane) gives one run of columns per row, and within a run the face the ray enters by changes
 * only at the roots of linear functions, so a pixel costs one division. The other objects
 * (ball, beacons, goal walls) are projected to a screen rectangle and only the rays inside it
 * are intersected; everything is depth-tested against what is there. Shading adds
 * per-material YUV, an illumination gradient along the field, vignetting, seeded sensor noise
 * (per row: three offsets from a per-frame xorshift stream into Gaussian tables, so the noise
 * depends only on the seed) and, when the head turns fast, motion blur (box filters: window
 * sums by doubling along the rows, prefix sums down the columns, in place). The geometry
 * passes write each pixel's depth, material and object only; one pass then gives every pixel
 * its material's YUV and class (16-entry table lookups, 16 pixels per byte shuffle), and
 * shading turns the YUV into the final values in place, branch-free, in 16-bit lanes (it
 * vectorises).
 *
 * Labels per pixel: material (render_mat_t), object (render_obj_t), colour class
 * (field_class_t: 0 unknown .. 8 blue; robot bodies are unknown).
 */
#ifndef HOST_SIM_RENDER_H
#define HOST_SIM_RENDER_H

#include <stdint.h>

#include "camchain.h"
#include "hal.h"
#include "field/field.h"

#define RENDER_W 208
#define RENDER_H 160
#define RENDER_PIXELS (RENDER_W * RENDER_H)
#define RENDER_MAX_ROBOTS 16

typedef enum {
    RMAT_NONE = 0, /* beyond the field: the hall */
    RMAT_OUTSIDE,  /* floor outside the walls */
    RMAT_FLOOR,
    RMAT_LINE,
    RMAT_WALL,
    RMAT_GOAL_CYAN,
    RMAT_GOAL_YELLOW,
    RMAT_BALL,
    RMAT_BEACON_WHITE,
    RMAT_PINK,
    RMAT_BEACON_CYAN,
    RMAT_BEACON_YELLOW,
    RMAT_ROBOT_BODY,
    RMAT_RED,
    RMAT_BLUE,
    RMAT_COUNT
} render_mat_t;

typedef enum {
    ROBJ_NONE = 0,
    ROBJ_FIELD = 1, /* carpet and lines */
    ROBJ_WALL = 2,
    ROBJ_GOAL0 = 3, /* field->goals[0], then [1] */
    ROBJ_BALL = 5,
    ROBJ_BEACON0 = 6, /* + beacon index */
    ROBJ_ROBOT0 = 16, /* + robot index in the scene */
} render_obj_t;

typedef struct {
    double x_mm, y_mm, heading_rad;
    uint8_t team; /* 0 red, 1 blue */
    uint8_t visible;
} render_robot_t;

typedef struct {
    double ball_x_mm, ball_y_mm;
    int robot_count;
    render_robot_t robots[RENDER_MAX_ROBOTS];
} render_scene_t;

typedef struct {
    double y_noise, uv_noise; /* sensor noise sigma in code values */
    double illum_gradient;    /* relative brightness change from field centre to an end */
    double vignette;          /* brightness loss in the image corners (0..1) */
    double exposure_s;        /* for motion blur */
} render_params_t;

/* One camera's output. */
typedef struct {
    uint8_t y[RENDER_PIXELS], u[RENDER_PIXELS], v[RENDER_PIXELS];
    uint8_t mat[RENDER_PIXELS];
    uint8_t obj[RENDER_PIXELS];
    uint8_t cls[RENDER_PIXELS];
    float depth[RENDER_PIXELS];
} render_image_t;

/* Static per field and parameters: colours, vignetting gains, noise tables. (Field lines need
 * no tables: a row's ground points lie on one straight line, so each line's capsule and the
 * centre circle's ring cover intervals of columns found per row in closed form.) */
#define RENDER_NOISE_N 16384 /* noise table entries; each row reads RENDER_W from a random offset */
typedef struct {
    const field_t *field;
    render_params_t params;
    uint8_t mat_yuv[RMAT_COUNT][3];
    uint8_t mat_class[RMAT_COUNT];
    /* The same as four tables of 16 (Y, U, V, class by material), for the pass that fills
     * those planes from the material plane 16 pixels at a time (a byte shuffle). */
    uint8_t mat_lut[4][16] __attribute__((aligned(16)));
    float vignette_gain[RENDER_PIXELS]; /* x 256 (the Q8 of the shading) */
    int8_t gauss[4096];
    /* Sensor noise in Q8 code values (sigma x N(0, 1) x 256) plus the shading's rounding 128,
     * the chroma's plus 32768 too (see render.c's shade_row), RENDER_W entries repeated at the
     * end so a row never wraps. */
    int16_t noise_y[RENDER_NOISE_N + RENDER_W];
    uint16_t noise_c[RENDER_NOISE_N + RENDER_W];
} render_t;

/* Returns 0, or -1 (nothing usable) when the parameters are out of range (illum_gradient in
 * [-1, 1], vignette in [0, 1]). */
int render_init(render_t *r, const field_t *field, const render_params_t *params);

/* Renders one frame. `self` is the index of the camera's own robot in the scene (not drawn),
 * -1 for none. head_rate_rad_s: camera angular velocity (yaw about up, pitch about left) for
 * motion blur. noise_seed makes the noise reproducible. */
void render_frame(const render_t *r, const render_scene_t *s, int self, const simcam_pose_t *cam,
                  const double head_rate_rad_s[2], uint64_t noise_seed, render_image_t *out);

/* The frame the robot's firmware gets for a rendered image: img's planes (208 x 160, stride 208)
 * with the head angles and body posture of b, as hal.h carries them (binary angles rounded
 * from degrees, the body height rounded to mm). frame_index and t_us are the caller's. The
 * one place the simulator, its checks, tests and benchmarks turn a picture into a frame. */
void render_hal_frame(const render_image_t *img, const simcam_body_t *b, hal_camera_frame_t *f);

/* The material and colour classes as the renderer sees them (shared with tests and pictures). */
uint8_t render_mat_class(render_mat_t m);
void render_mat_rgb(render_mat_t m, uint8_t rgb[3]);

/* Robot geometry drawn by the renderer (robot frame, mm). */
#define RENDER_ROBOT_PARTS 6
typedef struct {
    double x0, x1, y0, y1, z0, z1;
} render_box_t;
extern const render_box_t render_robot_parts[RENDER_ROBOT_PARTS];

#endif /* HOST_SIM_RENDER_H */
