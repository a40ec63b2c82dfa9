/*
 * vision.c - the pipeline of vision.h.
 */
#include "vision/vision.h"

#include <string.h>

/* 0.2 deg (36 bam): 2.6 % of a ground distance at 3 m from a camera 230 mm up, a tenth of what the
 * trotting body's tilt does there; an ideal camera's corrections (0.11 deg RMS) stay under it. */
#define VISION_TILT_MIN_BAM 36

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
    tilt_default_params(&params->tilt);
    params->tilt_enabled = true;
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
    tilt_init(&vision->tilt, &params->tilt);
    vision->tilt_enabled = params->tilt_enabled;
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
    memset(&out->tilt, 0, sizeof out->tilt);
    if (vision->tilt_enabled) {
        /* The objects on the nominal stance give the tilt observations; with a correction the
         * camera is posed again and every percept (and radial vision below) uses it. */
        vision->obj.tilt_sd_q16 = tilt_sd(&vision->tilt);
        obj_update(&vision->obj, &vision->cmv, &vision->cam, &out->objects);
        (void)tilt_estimate(&vision->tilt, out->objects.tilt_obs, out->objects.tilt_obs_n, &out->tilt);
        /* A correction under VISION_TILT_MIN_BAM is not worth the second pass: an ideal camera's frames
         * (its learnt SD near the floor, its corrections 0.1 deg RMS) keep their percepts. */
        if (out->tilt.applied &&
            (out->tilt.pitch_bam >= VISION_TILT_MIN_BAM || out->tilt.pitch_bam <= -VISION_TILT_MIN_BAM ||
             out->tilt.roll_bam >= VISION_TILT_MIN_BAM || out->tilt.roll_bam <= -VISION_TILT_MIN_BAM)) {
            cam_pose_t tilted = pose;
            tilted.body_pitch_bam += out->tilt.pitch_bam;
            cam_update_rolled(&vision->cam, &tilted, out->tilt.roll_bam);
            obj_update(&vision->obj, &vision->cmv, &vision->cam, &out->objects);
        } else {
            out->tilt.applied = false; /* what the frame was seen with: the nominal stance */
            out->tilt.pitch_bam = 0;
            out->tilt.roll_bam = 0;
        }
    } else {
        vision->obj.tilt_sd_q16 = 0;
        obj_update(&vision->obj, &vision->cmv, &vision->cam, &out->objects);
    }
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
