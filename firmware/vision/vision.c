/*
 * vision.c - the pipeline of vision.h.
 */
#include "vision/vision.h"

#include <string.h>

void vision_default_params(vision_params_t *params)
{
    if (params == NULL) {
        return;
    }
    cmv_default_params(&params->cmv);
    cam_default_params(&params->cam);
    obj_default_params(&params->obj);
    rad_default_params(&params->radial);
    params->radial_enabled = true;
}

void vision_init(vision_t *vision, const vision_params_t *params)
{
    if (vision == NULL) {
        return;
    }
    vision_params_t def;
    if (params == NULL) {
        vision_default_params(&def);
        params = &def;
    }
    seg_table_init(&vision->table);
    memset(vision->classes, SEG_UNKNOWN, sizeof vision->classes);
    cmv_init(&vision->cmv, &params->cmv);
    cam_init(&vision->cam, &params->cam);
    obj_init(&vision->obj, &params->obj);
    (void)rad_init(&vision->rad, &params->radial); /* out of range: its defaults */
    vision->radial_enabled = params->radial_enabled;
    vision->frames = 0;
}

seg_status_t vision_load_table(vision_t *vision, const uint8_t *bytes, size_t len)
{
    if (vision == NULL) {
        return SEG_ERR_ARG;
    }
    return seg_table_load(&vision->table, bytes, len);
}

vision_status_t vision_process(vision_t *vision, const hal_camera_frame_t *frame, vision_out_t *out)
{
    if (vision == NULL || frame == NULL || out == NULL || frame->width != HAL_CAM_WIDTH ||
        frame->height != HAL_CAM_HEIGHT) {
        return VISION_ERR_ARG;
    }
    if (!vision->table.loaded) {
        return VISION_ERR_TABLE;
    }
    if (seg_classify(&vision->table, frame->y, frame->u, frame->v, frame->width, frame->height, frame->stride,
                     vision->classes) != SEG_OK) {
        return VISION_ERR_ARG;
    }
    cmv_update(&vision->cmv, vision->classes, frame->width, frame->height);
    cam_pose_t pose = {frame->head, frame->body_height_mm, frame->body_pitch_bam};
    cam_update(&vision->cam, &pose);
    obj_update(&vision->obj, &vision->cmv, &vision->cam, &out->objects);
    cam_horizon(&vision->cam, &out->horizon);
    out->radial_ok = false;
    out->radial.line_count = 0;
    if (vision->radial_enabled) {
        const rad_in_t ri = {
            .cam = &vision->cam, .classes = vision->classes, .width = frame->width, .height = frame->height};
        out->radial_ok = rad_update(&vision->rad, &ri, &out->radial) == RAD_OK;
        if (!out->radial_ok) {
            out->radial.line_count = 0;
        }
    }
    out->runs_overflow = vision->cmv.runs_overflow;
    out->regions_overflow = vision->cmv.regions_overflow;
    out->frame_index = frame->frame_index;
    vision->frames++;
    return VISION_OK;
}
