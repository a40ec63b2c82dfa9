/*
 * field_2004.c - the 2004 four-legged league field, as best known (DESIGN.md "Field"; the
 * team report describes walls, two goals, beacons, lines and a 42 mm ball, not all numbers):
 * green carpet 4200 x 2700 mm inside a white wall 100 mm high; goals 600 mm wide, 300 mm deep,
 * 300 mm high, sky-blue (cyan) at -x, yellow at +x; four beacons 50 mm in radius beside the
 * side walls at x = +-1350 mm (the quarter lines), 150 mm outside the walls, white base to
 * 200 mm then two 100 mm bands, tops at 400 mm; pink on top on the -y side, pink below on the
 * +y side, the other band the colour of the nearer goal; lines 25 mm wide: centre line,
 * centre circle of 300 mm radius, a goalie box 1300 x 650 mm in front of each goal.
 */
#include "field/field.h"

#define L2 2100 /* half length */
#define W2 1350 /* half width */
#define BOX_X (L2 - 650)
#define BOX_Y 650

const field_t field_2004 = {
    .name = "rc2004-4legged",
    .length_mm = 2 * L2,
    .width_mm = 2 * W2,
    .wall_height_mm = 100,
    .line_width_mm = 25,
    .center_circle_radius_mm = 300,
    .ball_radius_mm = 42,
    .goalie_box_depth_mm = L2 - BOX_X,
    .goalie_box_half_width_mm = BOX_Y,
    .goals =
        {
            {.end_x_mm = -L2, .width_mm = 600, .depth_mm = 300, .height_mm = 300, .color = FIELD_CLASS_CYAN},
            {.end_x_mm = L2, .width_mm = 600, .depth_mm = 300, .height_mm = 300, .color = FIELD_CLASS_YELLOW},
        },
    .beacon_count = 4,
    .beacons =
        {
            {{-1350, W2 + 150}, 50, 200, 100, FIELD_CLASS_CYAN, FIELD_CLASS_PINK},
            {{1350, W2 + 150}, 50, 200, 100, FIELD_CLASS_YELLOW, FIELD_CLASS_PINK},
            {{-1350, -W2 - 150}, 50, 200, 100, FIELD_CLASS_PINK, FIELD_CLASS_CYAN},
            {{1350, -W2 - 150}, 50, 200, 100, FIELD_CLASS_PINK, FIELD_CLASS_YELLOW},
        },
    .line_count = 7,
    .lines =
        {
            {{0, -W2}, {0, W2}},             /* centre line */
            {{-L2, BOX_Y}, {-BOX_X, BOX_Y}}, /* cyan goalie box */
            {{-BOX_X, BOX_Y}, {-BOX_X, -BOX_Y}},
            {{-BOX_X, -BOX_Y}, {-L2, -BOX_Y}},
            {{L2, BOX_Y}, {BOX_X, BOX_Y}}, /* yellow goalie box */
            {{BOX_X, BOX_Y}, {BOX_X, -BOX_Y}},
            {{BOX_X, -BOX_Y}, {L2, -BOX_Y}},
        },
};
