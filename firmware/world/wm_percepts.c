/* wm_percepts.c - vision's ball percept and radial robot points as world-model readings, with
 * their noise (see wm_percept_params_t in wm.h). */
#include "world/wm.h"

#include <string.h>

void wm_percept_params_default(wm_percept_params_t *p)
{
    /* The percept's ground distance errs with the angle below the horizon, which shrinks with
     * range: sigma = 30 mm + 12 % of the distance. */
    p->ball_sigma0_mm = 30;
    p->ball_sigma_pct = 12;
    p->opp_merge_mm = 300;
}

static int32_t wm_sat_var(int64_t v) { return v > INT32_MAX ? INT32_MAX : (v < 0 ? 0 : (int32_t)v); }

/* Up to WM_MAX_OPP_READINGS opponents from the radial robot objects of the other team's
 * uniform, nearest first per line, sightings within opp_merge_mm of a kept one merged. */
static uint8_t wm_opp_readings(const wm_params_t *prm, const rad_out_t *rad, wm_opp_reading_t *opp)
{
    const rad_type_t want = prm->team_color == 0 ? RAD_BLUE_ROBOT : RAD_RED_ROBOT;
    uint8_t n = 0;
    for (uint8_t l = 0; l < rad->line_count; l++) {
        const rad_line_t *line = &rad->lines[l];
        for (uint8_t k = 0; k < line->object_count; k++) {
            const rad_object_t *o = &line->objects[k];
            if (o->type != want) {
                continue;
            }
            bool dup = false;
            for (uint8_t j = 0; j < n && !dup; j++) {
                dup = fix_hypot(o->x_mm - opp[j].x_mm, o->y_mm - opp[j].y_mm) < prm->percept.opp_merge_mm;
            }
            if (!dup && n < WM_MAX_OPP_READINGS) {
                opp[n++] = (wm_opp_reading_t){o->x_mm, o->y_mm};
            }
        }
    }
    return n;
}

void wm_readings_from_percepts(const wm_params_t *params, const wm_percepts_in_t *in, wm_in_t *out)
{
    const wm_percept_params_t *pp = &params->percept;
    memset(out, 0, sizeof *out);
    out->t_us = in->t_us;
    out->motion = in->motion;
    out->pose = in->pose;
    const obj_percept_t *ball = in->ball;
    if (ball->visible && ball->distance_source != OBJ_DIST_NONE) {
        const int32_t sig = pp->ball_sigma0_mm + ball->distance_mm / 100 * pp->ball_sigma_pct;
        const int32_t var = wm_sat_var((int64_t)sig * sig);
        out->balls[0] = (mht_reading_t){ball->x_mm, ball->y_mm, var, 0, var};
        out->ball_count = 1;
    }
    out->opp_count = wm_opp_readings(params, in->radial, out->opps);
}

wm_status_t wm_update_percepts(wm_t *wm, const wm_percepts_in_t *in, wm_out_t *out)
{
    if (wm == NULL || in == NULL || in->ball == NULL || in->radial == NULL) {
        return WM_ERR_ARG;
    }
    wm_in_t wi;
    wm_readings_from_percepts(&wm->params, in, &wi);
    return wm_update(wm, &wi, out);
}
