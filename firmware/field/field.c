/* field.c - geometry helpers over field_t; see field.h. */
#include "field/field.h"

field_status_t field_wall_outline(const field_t *f, field_pt_t *out, uint8_t *seg_class, size_t max, size_t *count)
{
    if (f == NULL || out == NULL || count == NULL) {
        return FIELD_ERR_ARG;
    }
    if (max < FIELD_MAX_OUTLINE) {
        return FIELD_ERR_FULL;
    }
    const int32_t l2 = f->length_mm / 2;
    const int32_t w2 = f->width_mm / 2;
    /* goals[1] is the +x goal, goals[0] the -x one (field.h). */
    const field_goal_t *gp = &f->goals[1];
    const field_goal_t *gn = &f->goals[0];
    const int32_t hp = gp->width_mm / 2;
    const int32_t hn = gn->width_mm / 2;
    /* Clockwise from above: along +y side towards +x, down the +x end through the goal notch,
     * back along the -y side, up the -x end through the other notch. Segment i runs from
     * vertex i to vertex i + 1. */
    const field_pt_t v[FIELD_MAX_OUTLINE] = {
        {-l2, w2}, {l2, w2},   {l2, hp},   {l2 + gp->depth_mm, hp},   {l2 + gp->depth_mm, -hp}, {l2, -hp},
        {l2, -w2}, {-l2, -w2}, {-l2, -hn}, {-l2 - gn->depth_mm, -hn}, {-l2 - gn->depth_mm, hn}, {-l2, hn},
    };
    const uint8_t c[FIELD_MAX_OUTLINE] = {
        FIELD_CLASS_WHITE, FIELD_CLASS_WHITE, gp->color, gp->color, gp->color, FIELD_CLASS_WHITE,
        FIELD_CLASS_WHITE, FIELD_CLASS_WHITE, gn->color, gn->color, gn->color, FIELD_CLASS_WHITE,
    };
    for (size_t i = 0; i < FIELD_MAX_OUTLINE; i++) {
        out[i] = v[i];
        if (seg_class != NULL) {
            seg_class[i] = c[i];
        }
    }
    *count = FIELD_MAX_OUTLINE;
    return FIELD_OK;
}

bool field_point_inside(const field_t *f, int32_t x_mm, int32_t y_mm)
{
    if (f == NULL) {
        return false;
    }
    const int32_t l2 = f->length_mm / 2;
    const int32_t w2 = f->width_mm / 2;
    if (x_mm >= -l2 && x_mm <= l2 && y_mm >= -w2 && y_mm <= w2) {
        return true;
    }
    for (int g = 0; g < FIELD_GOAL_COUNT; g++) {
        const field_goal_t *goal = &f->goals[g];
        const int32_t h = goal->width_mm / 2;
        const int32_t x0 = goal->end_x_mm;
        const int32_t x1 = goal->end_x_mm + (goal->end_x_mm > 0 ? goal->depth_mm : -goal->depth_mm);
        const int32_t lo = x0 < x1 ? x0 : x1;
        const int32_t hi = x0 < x1 ? x1 : x0;
        if (x_mm >= lo && x_mm <= hi && y_mm >= -h && y_mm <= h) {
            return true;
        }
    }
    return false;
}

bool field_in_goalie_box(const field_t *f, int32_t x_sign, int32_t x_mm, int32_t y_mm)
{
    const int32_t end = x_sign < 0 ? -f->length_mm / 2 : f->length_mm / 2;
    const int32_t into = x_sign < 0 ? x_mm - end : end - x_mm; /* distance in from the goal line */
    return into >= 0 && into < f->goalie_box_depth_mm && y_mm > -f->goalie_box_half_width_mm &&
           y_mm < f->goalie_box_half_width_mm;
}
