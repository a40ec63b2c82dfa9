/*
 * field.h - the soccer field as data: one `static const field_t` per rule year
 * (field_2004.c), shared by the firmware (localisation landmarks, line model) and the host
 * simulator (walls, rendering). Another year is a swap of that one file.
 *
 * Frame: field centre at the origin, x along the long axis towards the yellow goal, y to the
 * left looking along +x, z up; integers in mm. Which goal a team attacks is game state, not
 * field data.
 *
 * Provides: field_2004 (the data), field_wall_outline() (the inner wall as a clockwise
 * polygon: one-sided chain loops in the simulator keep the ball in), field_point_inside().
 * Needs: nothing (no state; the functions are pure).
 */
#ifndef CMPACK_FIELD_H
#define CMPACK_FIELD_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* Colour classes shared with vision's colour tables and the simulator's class labels. */
typedef enum {
    FIELD_CLASS_UNKNOWN = 0,
    FIELD_CLASS_FLOOR = 1,
    FIELD_CLASS_WHITE = 2,
    FIELD_CLASS_ORANGE = 3,
    FIELD_CLASS_CYAN = 4,
    FIELD_CLASS_YELLOW = 5,
    FIELD_CLASS_PINK = 6,
    FIELD_CLASS_RED = 7,
    FIELD_CLASS_BLUE = 8,
    FIELD_CLASS_COUNT
} field_class_t;

#define FIELD_MAX_LINES 16
#define FIELD_MAX_BEACONS 4
#define FIELD_GOAL_COUNT 2
/* Robots per team (2004 four-legged rules): player 1 is the goalie. */
#define FIELD_TEAM_SIZE 4
/* Inner wall polygon: 4 corners + 4 vertices per goal notch. */
#define FIELD_MAX_OUTLINE (4 + 4 * FIELD_GOAL_COUNT)

typedef struct {
    int32_t x_mm;
    int32_t y_mm;
} field_pt_t;

/* A straight white line of the field's line width, centre line from a to b. */
typedef struct {
    field_pt_t a;
    field_pt_t b;
} field_line_t;

/* A goal: its mouth lies in the end wall at x = end_x_mm, open over |y| < width/2, and a box
 * of depth_mm extends outwards (away from the field centre) with coloured back and side walls. */
typedef struct {
    int32_t end_x_mm;  /* x of the goal line / end wall: +length/2 or -length/2 */
    int32_t width_mm;  /* inner width of the mouth */
    int32_t depth_mm;  /* from the goal line to the back wall */
    int32_t height_mm; /* height of the goal's walls */
    uint8_t color;     /* field_class_t: FIELD_CLASS_CYAN or FIELD_CLASS_YELLOW */
} field_goal_t;

/* A beacon: a vertical cylinder, white base from the ground to base_mm, then two colour bands
 * of band_mm each: `lower` then `upper` (top at base_mm + 2 * band_mm). */
typedef struct {
    field_pt_t pos;
    int32_t radius_mm;
    int32_t base_mm;
    int32_t band_mm;
    uint8_t upper; /* field_class_t */
    uint8_t lower;
} field_beacon_t;

typedef struct {
    const char *name;
    int32_t length_mm; /* inside the end walls (goal line to goal line) */
    int32_t width_mm;  /* inside the side walls */
    int32_t wall_height_mm;
    int32_t line_width_mm;
    int32_t center_circle_radius_mm; /* radius of the circle's centre line */
    int32_t ball_radius_mm;
    int32_t goalie_box_depth_mm;          /* the goalie box in front of each goal: this deep ... */
    int32_t goalie_box_half_width_mm;     /* ... and |y| below this */
    field_goal_t goals[FIELD_GOAL_COUNT]; /* [0] at -x, [1] at +x */
    uint8_t beacon_count;
    field_beacon_t beacons[FIELD_MAX_BEACONS];
    uint8_t line_count;
    field_line_t lines[FIELD_MAX_LINES];
} field_t;

typedef enum {
    FIELD_OK = 0,
    FIELD_ERR_ARG,  /* null pointer */
    FIELD_ERR_FULL, /* the output buffer is too small; nothing written */
} field_status_t;

extern const field_t field_2004;

/*
 * The inner wall (end walls with goal notches, side walls) as a closed polygon, clockwise seen
 * from above (+z), starting at the corner (-length/2, +width/2). Writes up to `max` vertices to
 * `out`, sets *count. Vertex i to vertex (i+1) % count is one wall segment; seg_class (may be
 * NULL) receives its colour class (WHITE for field walls, the goal colour for goal walls).
 */
field_status_t field_wall_outline(const field_t *f, field_pt_t *out, uint8_t *seg_class, size_t max, size_t *count);

/* True when (x, y) lies in the goalie box at the end x_sign (-1: the -x goal, +1: the +x one). */
bool field_in_goalie_box(const field_t *f, int32_t x_sign, int32_t x_mm, int32_t y_mm);

/* True when (x, y) lies inside the carpet rectangle or one of the goal boxes. */
bool field_point_inside(const field_t *f, int32_t x_mm, int32_t y_mm);

#endif /* CMPACK_FIELD_H */
