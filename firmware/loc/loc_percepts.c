/* loc_percepts.c - vision's landmark percepts as localisation observations, each with the noise
 * of how it was measured (see loc_percept_params_t in loc.h), and the landmark table from the
 * field file. */
#include "loc/loc.h"

#include <string.h>

#include "fix/fix_trig.h"

void loc_percept_params_default(loc_percept_params_t *p)
{
    /* tools/visioncheck, build/check/vision.md: beacon distances from apparent height err 2-4 %
     * median, 4-7 % p90, bearings under 0.2 deg; goal distances from the ground contact 3-4 %
     * beyond 2 m, worse close by; goal bearings to the region centroid several degrees off close
     * by, because the visible part of the goal is not its mouth centre. */
    p->beacon_sigma_bearing_bam = 273;     /* 1.5 deg */
    p->beacon_cut_sigma_bearing_bam = 910; /* 5 deg: the centroid is the visible part's */
    p->beacon_sigma0_mm = 40;
    p->beacon_sigma_div = 16;
    p->goal_sigma_bearing_bam = 364; /* 2 deg, plus the angle of the offset below */
    p->goal_offset_mm = 150;         /* a quarter goal width: whole goal in view */
    p->goal_cut_offset_mm = 300;     /* half the width: cut by the left or right edge */
    p->goal_near_mm = 300;
    p->goal_sigma0_mm = 100;
    p->goal_sigma_div = 8;
    memset(p->landmark_of_obj, LOC_NO_LANDMARK, sizeof p->landmark_of_obj);
}

void loc_landmarks_from_field(loc_params_t *params, const field_t *f)
{
    /* The percept of each beacon kind: the field names a beacon by its two colours. */
    static const struct {
        uint8_t obj, upper, lower;
    } beacon_kinds[] = {
        {OBJ_BEACON_PINK_CYAN, FIELD_CLASS_PINK, FIELD_CLASS_CYAN},
        {OBJ_BEACON_CYAN_PINK, FIELD_CLASS_CYAN, FIELD_CLASS_PINK},
        {OBJ_BEACON_PINK_YELLOW, FIELD_CLASS_PINK, FIELD_CLASS_YELLOW},
        {OBJ_BEACON_YELLOW_PINK, FIELD_CLASS_YELLOW, FIELD_CLASS_PINK},
    };
    loc_percept_params_t *pp = &params->percept;
    memset(pp->landmark_of_obj, LOC_NO_LANDMARK, sizeof pp->landmark_of_obj);
    params->weak_landmark_mask = 0;
    uint8_t n = 0;
    for (uint8_t i = 0; i < f->beacon_count && n < LOC_MAX_LANDMARKS; i++) {
        for (size_t k = 0; k < sizeof beacon_kinds / sizeof beacon_kinds[0]; k++) {
            if (f->beacons[i].upper == beacon_kinds[k].upper && f->beacons[i].lower == beacon_kinds[k].lower &&
                pp->landmark_of_obj[beacon_kinds[k].obj] == LOC_NO_LANDMARK) {
                pp->landmark_of_obj[beacon_kinds[k].obj] = n;
            }
        }
        params->landmarks[n++] = (loc_landmark_t){f->beacons[i].pos.x_mm, f->beacons[i].pos.y_mm};
    }
    for (uint8_t g = 0; g < FIELD_GOAL_COUNT && n < LOC_MAX_LANDMARKS; g++) {
        const uint8_t obj = f->goals[g].color == FIELD_CLASS_CYAN ? OBJ_GOAL_CYAN : OBJ_GOAL_YELLOW;
        pp->landmark_of_obj[obj] = n;
        params->weak_landmark_mask |= (uint16_t)(1u << n);
        params->landmarks[n++] = (loc_landmark_t){f->goals[g].end_x_mm, 0}; /* centre of the mouth */
    }
    params->landmark_count = n;
    /* tools/locgame: a goal percept was off by over 10 deg or 30 % of its distance in 7 % of
     * all rows of ten games; beacons rarely. */
    params->weak_gain_q16 = FIX_ONE / 16;
    params->field_half_length_mm = f->length_mm / 2;
    params->field_half_width_mm = f->width_mm / 2;
    loc_points_from_field(&params->points, f);
}

/* One percept as an observation:
 *   - beacons: distance sigma sigma0 + d / div; the bearing's sigma larger when the beacon
 *     touches the left or right image edge; no distance when it touches the top or bottom edge
 *     (the apparent height is partial);
 *   - goals: bearing-only when the region touches the image bottom (its foot is cut off, so the
 *     ground contact lies beyond the goal: +115..145 mm bias under 2 m before this rule);
 *     otherwise distance sigma sigma0 + d / div; bearing sigma a base plus the angle of the
 *     centroid's offset from the mouth centre at the distance (taken at least goal_near_mm). */
static void loc_obs_of(const loc_percept_params_t *pp, bool goal, const obj_percept_t *p, uint16_t img_w,
                       uint16_t img_h, uint8_t landmark, loc_obs_t *o)
{
    const bool cut_x = p->x_min == 0 || p->x_max + 1 >= img_w;
    o->landmark = landmark;
    o->bearing_bam = p->bearing_bam;
    o->distance_mm = p->distance_mm;
    bool distance_ok;
    if (goal) {
        const int32_t d_mm = fix_max(p->distance_mm, pp->goal_near_mm);
        o->sigma_bearing_bam = (bam_t)(pp->goal_sigma_bearing_bam +
                                       fix_atan2(cut_x ? pp->goal_cut_offset_mm : pp->goal_offset_mm, d_mm));
        distance_ok = p->y_max + 1 < img_h;
        o->sigma_distance_mm = pp->goal_sigma0_mm + p->distance_mm / pp->goal_sigma_div;
    } else {
        o->sigma_bearing_bam = cut_x ? pp->beacon_cut_sigma_bearing_bam : pp->beacon_sigma_bearing_bam;
        distance_ok = !(p->y_min == 0 || p->y_max + 1 >= img_h);
        o->sigma_distance_mm = pp->beacon_sigma0_mm + p->distance_mm / pp->beacon_sigma_div;
    }
    o->has_distance = distance_ok && p->distance_source != OBJ_DIST_NONE && p->distance_mm > 0;
}

size_t loc_obs_from_percepts(const loc_params_t *params, const obj_out_t *objects, uint16_t img_w, uint16_t img_h,
                             loc_obs_t *obs, size_t max)
{
    /* Beacons first, then goals, each in the percept order: the order loc_sense sees them in. */
    static const uint8_t order[] = {OBJ_BEACON_PINK_CYAN,   OBJ_BEACON_CYAN_PINK, OBJ_BEACON_PINK_YELLOW,
                                    OBJ_BEACON_YELLOW_PINK, OBJ_GOAL_CYAN,        OBJ_GOAL_YELLOW};
    const loc_percept_params_t *pp = &params->percept;
    size_t n = 0;
    for (size_t k = 0; k < sizeof order && n < max; k++) {
        const obj_percept_t *p = &objects->percepts[order[k]];
        const uint8_t lm = pp->landmark_of_obj[order[k]];
        if (!p->visible || lm == LOC_NO_LANDMARK) {
            continue;
        }
        loc_obs_of(pp, order[k] == OBJ_GOAL_CYAN || order[k] == OBJ_GOAL_YELLOW, p, img_w, img_h, lm, &obs[n++]);
    }
    return n;
}

loc_status_t loc_update(loc_t *loc, const loc_in_t *in, loc_out_t *out)
{
    if (loc == NULL || in == NULL || out == NULL || in->objects == NULL) {
        return LOC_ERR_ARG;
    }
    loc_predict_contact(loc, &in->odom, in->contact);
    loc_obs_t obs[LOC_MAX_OBS];
    const size_t n = loc_obs_from_percepts(&loc->params, in->objects, in->image_width, in->image_height, obs,
                                           LOC_MAX_OBS);
    loc_point_t pts[LOC_MAX_POINTS];
    const size_t n_pts = loc_points_from_radial(&loc->params.points, in->radial, pts, LOC_MAX_POINTS);
    const loc_status_t st = loc_sense_points(loc, obs, n, pts, n_pts, &out->report);
    loc_estimate(loc, &out->estimate);
    return st;
}
