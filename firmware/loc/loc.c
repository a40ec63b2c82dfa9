/* loc.c - Sensor Resetting Localization; see loc.h for the method and the units. */
#include "loc.h"

#include <string.h>

#include "fix/fix_trig.h"
#include "loc/loc_points.h"

/* Residuals are scaled to sigma units in Q8 and clamped at 16 sigma: beyond that a particle is
 * simply "very wrong", and the clamp keeps every exponent in 32 bits. */
#define LOC_Z_SHIFT 8
#define LOC_Z_MAX (16 << LOC_Z_SHIFT)
#define LOC_EXP_MAX ((q16_t)(64 * FIX_ONE))
/* The default outlier floor: 8, an error of four sigma in one component. */
#define LOC_OUTLIER_EXP_Q16 (8 * FIX_ONE)
/* Candidates drawn per reset particle at most; the best under all observations is kept. */
#define LOC_RESET_CANDIDATES 4
/* The default of loc_params_t.reset_candidate_budget: every reset keeps its 4 candidates up to
 * 128 resets a frame (a kidnap resets 100). A tighter budget cost localisation in play with the
 * team's roles (README, issue 22). */
#define LOC_RESET_CANDIDATE_BUDGET (128 * LOC_RESET_CANDIDATES)
/* Bearing-only observations: the distance is drawn uniformly in this range. */
#define LOC_RESET_MIN_DIST_MM 200
#define LOC_RESET_MAX_DIST_MM 3500
/* The smoothed likelihood follows new frames with this Q16 gain. */
#define LOC_LIKELIHOOD_GAIN_Q16 (FIX_ONE / 4)
/* Mode finding for the estimate: histogram cells, grid capacity (a 6 x 4 m field at most, larger
 * fields fold into the border cells), and the radius of the mean around the mode. */
#define LOC_MODE_CELL_MM 250
/* Largest roughening jitter of resampled particles (see loc_sense). */
#define LOC_ROUGHEN_MM 60
#define LOC_ROUGHEN_BAM 546 /* 3 deg */
#define LOC_MODE_NX 24
#define LOC_MODE_NY 16
#define LOC_MODE_RADIUS_MM 400
/* KLD-sampling's defaults (loc_params_t.kld_min_particles, kld_epsilon_q16). */
#define LOC_KLD_MIN_PARTICLES 100
#define LOC_KLD_EPSILON_Q16 (FIX_ONE * 10 / 100)

/* KLD-sampling's bound (Fox 2003, eq. 12): n = chi2_(k-1, 1-delta) / (2 epsilon), the chi-square
 * quantile by the Wilson-Hilferty transformation, chi2_(k-1, 1-delta) ~ (k-1) (1 - 2/(9(k-1)) +
 * sqrt(2/(9(k-1))) z_(1-delta))^3, delta = 0.01 (z = 2.3263478740). The table holds
 * ceil(256 chi2_(k-1, 1-delta) / 2) for k = 1..LOC_KLD_KMAX (k = 1: 0), so that
 * n = ceil(table[k-1] / (256 epsilon)); test_loc recomputes it in double precision. */
static const uint16_t loc_kld_half_chi2_q8[LOC_KLD_KMAX] = {
    0,     843,   1181,  1456,  1704,  1935,  2156,  2369,  2576,  2778,  2975,  3169,  3360,  3548,  3734,  3918,
    4100,  4280,  4459,  4636,  4812,  4987,  5161,  5333,  5505,  5676,  5846,  6015,  6183,  6351,  6518,  6684,
    6849,  7014,  7179,  7343,  7506,  7669,  7832,  7994,  8155,  8317,  8477,  8638,  8798,  8957,  9117,  9276,
    9434,  9593,  9750,  9908,  10066, 10223, 10380, 10536, 10692, 10848, 11004, 11160, 11315, 11470, 11625, 11780,
    11934, 12089, 12243, 12396, 12550, 12704, 12857, 13010, 13163, 13316, 13468, 13621, 13773, 13925, 14077, 14229,
    14380, 14532, 14683, 14835, 14986, 15137, 15287, 15438, 15588, 15739, 15889, 16039, 16189, 16339, 16489, 16639,
    16788, 16938, 17087, 17236, 17385, 17534, 17683, 17832, 17981, 18130, 18278, 18426, 18575, 18723, 18871, 19019,
    19167, 19315, 19463, 19611, 19758, 19906, 20053, 20200, 20348, 20495, 20642, 20789, 20936, 21083, 21230, 21376,
};

void loc_default_params(loc_params_t *params)
{
    memset(params, 0, sizeof(*params));
    params->particle_count = 200;
    params->field_half_length_mm = 2100;
    params->field_half_width_mm = 1350;
    params->trans_fixed_mm = 2;
    params->trans_per_mm_q16 = FIX_ONE / 10;
    params->rot_fixed_bam = 40;
    params->rot_per_bam_q16 = FIX_ONE / 10;
    params->rot_per_mm_q16 = FIX_ONE / 2;
    params->reset_threshold_q16 = FIX_ONE / 10;
    params->max_reset_q16 = FIX_ONE / 2;
    params->outlier_exp_q16 = LOC_OUTLIER_EXP_Q16;
    params->distance_outlier_exp_q16 = 3 * FIX_ONE;
    params->weak_gain_q16 = LOC_LIKELIHOOD_GAIN_Q16;
    params->contact_trans_mm = 12;
    params->contact_rot_bam = 364; /* 2 deg */
    params->reset_candidate_budget = LOC_RESET_CANDIDATE_BUDGET;
    params->kld_min_particles = LOC_KLD_MIN_PARTICLES;
    params->kld_epsilon_q16 = LOC_KLD_EPSILON_Q16;
    loc_percept_params_default(&params->percept);
    params->seed = 1;
}

loc_status_t loc_init(loc_t *loc, const loc_params_t *params)
{
    if (loc == NULL || params == NULL || params->particle_count == 0 || params->particle_count > LOC_MAX_PARTICLES ||
        params->landmark_count == 0 || params->landmark_count > LOC_MAX_LANDMARKS ||
        params->field_half_length_mm <= 0 || params->field_half_width_mm <= 0 || params->reset_threshold_q16 <= 0 ||
        params->outlier_exp_q16 <= 0 || params->distance_outlier_exp_q16 <= 0 || params->weak_gain_q16 <= 0 ||
        params->weak_gain_q16 > FIX_ONE || params->max_reset_q16 < 0 || params->max_reset_q16 > FIX_ONE ||
        params->reset_candidate_budget == 0 || (params->kld_min_particles > 0 && params->kld_epsilon_q16 <= 0)) {
        return LOC_ERR_ARG;
    }
    const loc_point_params_t *pp = &params->points;
    if (pp->effective > 0 &&
        (!loc_points_fit_map(params->field_half_length_mm, params->field_half_width_mm) ||
         pp->line_count > LOC_MAX_SEGMENTS || pp->wall_count > LOC_MAX_SEGMENTS || pp->sigma0_mm <= 0 ||
         pp->sigma_per_mm_q16 < 0 || pp->floor_exp_q16 <= 0 || pp->floor_exp_q16 > LOC_EXP_MAX ||
         pp->min_range_mm < 0 || pp->max_range_mm < pp->min_range_mm)) {
        return LOC_ERR_ARG;
    }
    memset(loc, 0, sizeof(*loc));
    loc->params = *params;
    fix_rng_seed(&loc->rng, params->seed);
    loc->last_likelihood_q16 = 0;
    loc_spread_uniform(loc);
    if (pp->effective > 0) {
        loc_points_build_maps(loc);
    }
    return LOC_OK;
}

static int32_t loc_uniform(fix_rng_t *rng, int32_t lo, int32_t hi)
{
    return lo + (int32_t)fix_rng_range(rng, (uint32_t)(hi - lo) + 1u);
}

/* gauss * sigma, sigma in any integer unit, result rounded to that unit. The inverse CDF's
 * deviate: the ziggurat's (fix_rng_gauss_zig_q16) is about 20 cycles cheaper a draw, but twice
 * measured it left more of the field players' poses over 1 m off in play (README, issue 22). */
static int32_t loc_gauss(fix_rng_t *rng, int32_t sigma)
{
    return fix_sat32(fix_round_shift64((int64_t)fix_rng_gauss_q16(rng) * sigma, FIX_SHIFT));
}

static void loc_clamp_to_field(const loc_params_t *prm, int32_t *x_mm, int32_t *y_mm)
{
    *x_mm = fix_clamp(*x_mm, -prm->field_half_length_mm, prm->field_half_length_mm);
    *y_mm = fix_clamp(*y_mm, -prm->field_half_width_mm, prm->field_half_width_mm);
}

void loc_spread_uniform(loc_t *loc)
{
    const loc_params_t *prm = &loc->params;
    loc->count = prm->particle_count;
    for (uint32_t i = 0; i < prm->particle_count; i++) {
        loc->p.x_mm[i] = loc_uniform(&loc->rng, -prm->field_half_length_mm, prm->field_half_length_mm);
        loc->p.y_mm[i] = loc_uniform(&loc->rng, -prm->field_half_width_mm, prm->field_half_width_mm);
        loc->p.heading_bam[i] = fix_bam_wrap((bam_t)fix_rng_range(&loc->rng, 65536u));
        loc->p.weight_q16[i] = FIX_ONE;
    }
    loc->trig_valid = false;
}

void loc_set_pose(loc_t *loc, const fix_pose_t *pose, int32_t sigma_mm, bam_t sigma_bam)
{
    const loc_params_t *prm = &loc->params;
    loc->count = prm->particle_count;
    for (uint32_t i = 0; i < prm->particle_count; i++) {
        int32_t x = fix_add_sat(pose->x_mm, loc_gauss(&loc->rng, sigma_mm));
        int32_t y = fix_add_sat(pose->y_mm, loc_gauss(&loc->rng, sigma_mm));
        loc_clamp_to_field(prm, &x, &y);
        loc->p.x_mm[i] = x;
        loc->p.y_mm[i] = y;
        loc->p.heading_bam[i] = fix_bam_wrap(pose->heading_bam + loc_gauss(&loc->rng, sigma_bam));
        loc->p.weight_q16[i] = FIX_ONE;
    }
    loc->trig_valid = false;
}

void loc_predict(loc_t *loc, const fix_odo_t *odom) { loc_predict_contact(loc, odom, false); }

void loc_predict_contact(loc_t *loc, const fix_odo_t *odom, bool contact)
{
    const loc_params_t *prm = &loc->params;
    int32_t dist = fix_hypot(odom->dx_mm, odom->dy_mm);
    bam_t turn = fix_abs_sat(fix_bam_wrap(odom->dheading_bam));
    int32_t sigma_t = fix_add_sat(prm->trans_fixed_mm, fix_mul(prm->trans_per_mm_q16, dist));
    int32_t sigma_r = fix_add_sat(prm->rot_fixed_bam,
                                  fix_add_sat(fix_mul(prm->rot_per_bam_q16, turn), fix_mul(prm->rot_per_mm_q16, dist)));
    if (contact) {
        /* Pushed, hooked or against a wall the legs' odometry is not the body's motion: the
         * robot may slide or turn without it, or walk without moving. */
        sigma_t = fix_add_sat(sigma_t, prm->contact_trans_mm);
        sigma_r = fix_add_sat(sigma_r, prm->contact_rot_bam);
    }
    for (uint32_t i = 0; i < loc->count; i++) {
        int32_t dx = fix_add_sat(odom->dx_mm, loc_gauss(&loc->rng, sigma_t));
        int32_t dy = fix_add_sat(odom->dy_mm, loc_gauss(&loc->rng, sigma_t));
        bam_t dh = odom->dheading_bam + loc_gauss(&loc->rng, sigma_r);
        fix_rot_t rot;
        if (loc->trig_valid) {
            rot.sin_q30 = loc->p.sin_q30[i];
            rot.cos_q30 = loc->p.cos_q30[i];
        } else {
            rot = fix_rot(loc->p.heading_bam[i]);
        }
        int32_t gx, gy;
        fix_rot_apply(&rot, dx, dy, &gx, &gy);
        int32_t x = fix_add_sat(loc->p.x_mm[i], gx);
        int32_t y = fix_add_sat(loc->p.y_mm[i], gy);
        /* The field is walled: a particle outside it is a robot that cannot exist. */
        loc_clamp_to_field(prm, &x, &y);
        loc->p.x_mm[i] = x;
        loc->p.y_mm[i] = y;
        const bam_t h = fix_bam_wrap(loc->p.heading_bam[i] + dh);
        loc->p.heading_bam[i] = h;
        /* The frame's one rotation of this particle: the points, the resampling and the
         * estimate use it (and the next frame's motion, if no sensor update intervenes). */
        fix_sincos_q30(h, &loc->p.sin_q30[i], &loc->p.cos_q30[i]);
    }
    loc->trig_valid = true;
    loc->frames_since_obs++;
}

/* One observation's sigmas, prepared once per sensor update: the clamp limit and the divisor,
 * so that each of the particle_count evaluations multiplies instead of dividing. */
typedef struct {
    int32_t lim_bearing, lim_distance;
    fix_divisor_t div_bearing, div_distance;
} loc_obs_prep_t;

/* Residuals are clamped at 16 sigma, so |r| << LOC_Z_SHIFT fits 32 bits. */
static int32_t loc_z_limit(int32_t sigma)
{
    return sigma < (INT32_MAX >> (LOC_Z_SHIFT + 5)) ? sigma * 16 : INT32_MAX >> LOC_Z_SHIFT;
}

static void loc_obs_prepare(const loc_obs_t *obs, size_t n, loc_obs_prep_t *prep)
{
    for (size_t k = 0; k < n; k++) {
        /* loc_sense has checked the sigmas (> 0); an unused distance sigma may be anything,
         * so it is taken as 1 to keep every field defined. */
        int32_t sb = obs[k].sigma_bearing_bam > 0 ? obs[k].sigma_bearing_bam : 1;
        int32_t sd = obs[k].has_distance && obs[k].sigma_distance_mm > 0 ? obs[k].sigma_distance_mm : 1;
        prep[k].lim_bearing = loc_z_limit(sb);
        prep[k].lim_distance = loc_z_limit(sd);
        (void)fix_divisor_init(&prep[k].div_bearing, (uint32_t)sb);
        (void)fix_divisor_init(&prep[k].div_distance, (uint32_t)sd);
    }
}

/* (residual / sigma)^2 / 2 in Q16 with z = trunc(residual * 2^8 / sigma) (only |z| matters),
 * the residual clamped at 16 sigma: the same z as a 32-bit division, by multiplication. */
static q16_t loc_half_z2(int32_t residual, int32_t lim, const fix_divisor_t *div)
{
    int32_t r = fix_clamp(residual, -lim, lim);
    uint32_t mag = (uint32_t)(r < 0 ? -r : r) << LOC_Z_SHIFT; /* < 2^31 */
    int32_t z = (int32_t)fix_divide(div, mag);
    z = z < LOC_Z_MAX ? z : LOC_Z_MAX;
    return (q16_t)((z * z) >> 1); /* Q8 * Q8 = Q16, at most 2^23 */
}

static q16_t loc_exponent_prepared(const loc_params_t *params, const fix_pose_t *pose, const loc_obs_t *obs,
                                   const loc_obs_prep_t *prep, size_t n)
{
    int32_t e = 0;
    for (size_t k = 0; k < n; k++) {
        const loc_landmark_t *lm = &params->landmarks[obs[k].landmark];
        int32_t dx = fix_sub_sat(lm->x_mm, pose->x_mm);
        int32_t dy = fix_sub_sat(lm->y_mm, pose->y_mm);
        bam_t predicted = fix_atan2(dy, dx) - pose->heading_bam;
        bam_t db = fix_bam_wrap(obs[k].bearing_bam - predicted);
        int32_t ek = loc_half_z2(db, prep[k].lim_bearing, &prep[k].div_bearing);
        /* The distance can only add to ek, so once the bearing alone costs the floor the
         * observation costs the floor whatever the distance: skip its square root. */
        if (obs[k].has_distance && ek < params->outlier_exp_q16) {
            int32_t dd = fix_sub_sat(obs[k].distance_mm, fix_hypot(dx, dy));
            /* A distance wrong by metres with the bearing right is a bad percept (a goal whose
             * foot the goalie hides reads metres long) far more often than a bad pose: the
             * distance alone costs at most distance_outlier_exp_q16, so it cannot reset a cloud
             * the bearing agrees with; a wrong bearing (a mirrored or lost robot) still can. */
            const q16_t ed = loc_half_z2(dd, prep[k].lim_distance, &prep[k].div_distance);
            ek = fix_add_sat(ek, ed < params->distance_outlier_exp_q16 ? ed : params->distance_outlier_exp_q16);
        }
        /* Outliers: a percept that no pose near this one explains (a goal whose foot a robot
         * hides, a beacon half occluded) is likelier a bad percept than a bad pose. The
         * likelihood is a Gaussian with a floor (a mixture with a uniform outlier density):
         * one observation costs at most outlier_exp_q16. */
        e = fix_add_sat(e, ek < params->outlier_exp_q16 ? ek : params->outlier_exp_q16);
    }
    return e > LOC_EXP_MAX ? LOC_EXP_MAX : e;
}

q16_t loc_obs_exponent_q16(const loc_params_t *params, const fix_pose_t *pose, const loc_obs_t *obs, size_t n)
{
    loc_obs_prep_t prep[LOC_MAX_OBS];
    n = n < LOC_MAX_OBS ? n : LOC_MAX_OBS;
    loc_obs_prepare(obs, n, prep);
    return loc_exponent_prepared(params, pose, obs, prep, n);
}

static bool loc_obs_valid(const loc_params_t *prm, const loc_obs_t *obs, size_t n)
{
    if (n > LOC_MAX_OBS || (n > 0 && obs == NULL)) {
        return false;
    }
    for (size_t k = 0; k < n; k++) {
        if (obs[k].landmark >= prm->landmark_count || obs[k].sigma_bearing_bam <= 0 ||
            obs[k].sigma_bearing_bam > FIX_BAM_HALF ||
            (obs[k].has_distance && (obs[k].sigma_distance_mm <= 0 || obs[k].distance_mm < 0))) {
            return false;
        }
    }
    return true;
}

static bool loc_inside_field(const loc_params_t *prm, const fix_pose_t *pose)
{
    return pose->x_mm >= -prm->field_half_length_mm && pose->x_mm <= prm->field_half_length_mm &&
           pose->y_mm >= -prm->field_half_width_mm && pose->y_mm <= prm->field_half_width_mm;
}

/* The field and every landmark within 2^20 mm of the centre: the coarse first look of
 * loc_draw_from_obs computes in 32 bits without overflow. */
#define LOC_COARSE_MAX_MM (1 << 20)
static bool loc_coarse_ok(const loc_params_t *prm)
{
    if (prm->field_half_length_mm > LOC_COARSE_MAX_MM || prm->field_half_width_mm > LOC_COARSE_MAX_MM) {
        return false;
    }
    for (uint32_t k = 0; k < prm->landmark_count; k++) {
        const loc_landmark_t *lm = &prm->landmarks[k];
        if (lm->x_mm < -LOC_COARSE_MAX_MM || lm->x_mm > LOC_COARSE_MAX_MM || lm->y_mm < -LOC_COARSE_MAX_MM ||
            lm->y_mm > LOC_COARSE_MAX_MM) {
            return false;
        }
    }
    return true;
}

/* A pose drawn from one observation alone: on the circle of the observed distance around the
 * landmark, facing so that the landmark appears at the observed bearing. Returns whether it
 * lies inside the field. A try outside the field that is not the last (keep) is thrown away:
 * one draw is taken for its heading's deviate, not transformed, and a try surely outside by a
 * coarse rotation is not rotated exactly either (the same draws and poses as without). */
static bool loc_draw_from_obs(loc_t *loc, const loc_obs_t *o, bool keep, bool coarse, fix_pose_t *pose)
{
    const loc_landmark_t *lm = &loc->params.landmarks[o->landmark];
    int32_t d = o->has_distance ? fix_max(0, fix_add_sat(o->distance_mm, loc_gauss(&loc->rng, o->sigma_distance_mm)))
                                : loc_uniform(&loc->rng, LOC_RESET_MIN_DIST_MM, LOC_RESET_MAX_DIST_MM);
    /* The global direction robot -> landmark, uniform: fix_rng_range(rng, 65536), which is the
     * draw's top 16 bits (2^32 mod 2^16 = 0: never a rejection; test_fix_rng checks the identity). */
    const bam_t phi = (bam_t)(fix_rng_u32(&loc->rng) >> 16);
    int32_t s, c;
    if (!keep && coarse && d < (1 << 17)) {
        /* A first look with the coarse pair (each within 2^-7 of the exact one) in Q14, in 32
         * bits (d < 2^17, coarse: the field and the landmarks within 2^20 mm, loc_coarse_ok): the
         * exact offset below is within d / 128 (the coarse angle) + d / 2^14
         * (Q14) + 1.5 mm (the two roundings) of this one, under the margin, so a pose outside
         * the field by more than the margin is outside by the exact rotation too, and is thrown
         * away unrotated. */
        fix_sincos_coarse_q30(phi, &s, &c);
        const int32_t margin = (d >> 7) + (d >> 13) + 4;
        const int32_t cx = lm->x_mm - fix_asr32(d * (c >> 16), 14);
        const int32_t cy = lm->y_mm - fix_asr32(d * (s >> 16), 14);
        const loc_params_t *prm = &loc->params;
        if (cx < -prm->field_half_length_mm - margin || cx > prm->field_half_length_mm + margin ||
            cy < -prm->field_half_width_mm - margin || cy > prm->field_half_width_mm + margin) {
            (void)fix_rng_u32(&loc->rng); /* the heading's draw, as below */
            return false;
        }
    }
    /* fix_rotate(phi, d, 0): with y = 0 its products are d c and d s alone. */
    fix_sincos_q30(phi, &s, &c);
    const int32_t ox = fix_sat32(fix_round_shift64((int64_t)d * c, 30));
    const int32_t oy = fix_sat32(fix_round_shift64((int64_t)d * s, 30));
    pose->x_mm = fix_sub_sat(lm->x_mm, ox);
    pose->y_mm = fix_sub_sat(lm->y_mm, oy);
    const bool inside = loc_inside_field(&loc->params, pose);
    if (!inside && !keep) {
        (void)fix_rng_u32(&loc->rng); /* the heading's draw, as above */
        return false;
    }
    pose->heading_bam = fix_bam_wrap(phi - o->bearing_bam + loc_gauss(&loc->rng, o->sigma_bearing_bam));
    return inside;
}

/* The observations reset poses are drawn from: those with a distance when there are any (a
 * bearing alone puts the pose anywhere on a ray of 3.3 m, and such candidates scattered the
 * cloud in play), else all. Their indices into obs go to src; returns how many. */
static uint32_t loc_reset_sources(const loc_obs_t *obs, size_t n, uint8_t *src)
{
    uint32_t n_src = 0;
    for (size_t k = 0; k < n; k++) {
        if (obs[k].has_distance) {
            src[n_src++] = (uint8_t)k;
        }
    }
    if (n_src == 0) {
        for (size_t k = 0; k < n; k++) {
            src[n_src++] = (uint8_t)k;
        }
    }
    return n_src;
}

/* The frame's field points and their preparation, for scoring reset candidates. */
typedef struct {
    const loc_point_t *pts;
    size_t n;
    const loc_point_prep_t *prep;
} loc_frame_points_t;

static void loc_reset_particle(loc_t *loc, const loc_obs_t *obs, const loc_obs_prep_t *prep, size_t n,
                               const loc_frame_points_t *fp, const uint8_t *src, uint32_t n_src, uint32_t slot,
                               uint32_t candidates, bool coarse)
{
    fix_pose_t best = {0, 0, 0};
    fix_rot_t best_rot = {0, FIX_Q30_ONE};
    bool best_rot_known = false;
    q16_t best_e = FIX_MAX;
    for (uint32_t c = 0; c < candidates; c++) {
        fix_pose_t cand;
        /* A few tries to land inside the field; the last try is clamped into it. */
        for (int t = 0; t < 4; t++) {
            if (loc_draw_from_obs(loc, &obs[src[fix_rng_range(&loc->rng, n_src)]], t == 3, coarse, &cand)) {
                break;
            }
        }
        loc_clamp_to_field(&loc->params, &cand.x_mm, &cand.y_mm);
        /* Scored by everything the frame saw: a pose on the landmark's circle that also lays the
         * seen lines and walls on the field's beats one that only matches the landmark. */
        q16_t e = loc_exponent_prepared(&loc->params, &cand, obs, prep, n);
        /* The points only add to e: a candidate the landmarks already rank no better than the
         * best so far cannot win (strict <), so its points are not scored. */
        fix_rot_t rot = {0, FIX_Q30_ONE};
        if (fp->n > 0 && e < best_e) {
            rot = fix_rot(cand.heading_bam);
            e = fix_add_sat(e, loc_points_exponent_prepared(loc, &cand, &rot, fp->pts, fp->n, fp->prep));
        }
        if (e < best_e) {
            best_e = e;
            best = cand;
            best_rot = rot;
            best_rot_known = fp->n > 0;
        }
    }
    loc->scratch.x_mm[slot] = best.x_mm;
    loc->scratch.y_mm[slot] = best.y_mm;
    loc->scratch.heading_bam[slot] = best.heading_bam;
    loc->scratch.weight_q16[slot] = FIX_ONE;
    if (loc->trig_valid) {
        if (!best_rot_known) {
            best_rot = fix_rot(best.heading_bam);
        }
        loc->scratch.sin_q30[slot] = best_rot.sin_q30;
        loc->scratch.cos_q30[slot] = best_rot.cos_q30;
    }
}

/* Systematic resampling of n_keep particles into scratch[0, n_keep), roughened by up to
 * rough_mm / rough_bam (0: not): the k-th pointer sits at (u0 + k W) / n_keep, compared as
 * cum * n_keep against u0 + k W in 64 bits, so nothing is rounded. */
static void loc_resample(loc_t *loc, uint32_t w_sum, uint32_t n_keep, int32_t rough_mm, int32_t rough_bam)
{
    const uint32_t count = loc->count;
    if (n_keep > 0 && w_sum > 0) {
        uint64_t u = fix_rng_range(&loc->rng, w_sum);
        uint64_t cum = 0;
        uint32_t i = 0;
        cum = (uint64_t)(uint32_t)loc->p.weight_q16[0] * n_keep;
        for (uint32_t k = 0; k < n_keep; k++) {
            while (cum <= u && i + 1 < count) {
                i++;
                cum += (uint64_t)(uint32_t)loc->p.weight_q16[i] * n_keep;
            }
            int32_t x = loc->p.x_mm[i], y = loc->p.y_mm[i];
            bam_t h = loc->p.heading_bam[i];
            int32_t s = loc->p.sin_q30[i], c = loc->p.cos_q30[i];
            if (rough_mm > 0) {
                x = fix_add_sat(x, loc_gauss(&loc->rng, rough_mm));
                y = fix_add_sat(y, loc_gauss(&loc->rng, rough_mm));
                h = fix_bam_wrap(h + loc_gauss(&loc->rng, rough_bam));
                loc_clamp_to_field(&loc->params, &x, &y);
                if (loc->trig_valid) {
                    fix_sincos_q30(h, &s, &c);
                }
            }
            loc->scratch.x_mm[k] = x;
            loc->scratch.y_mm[k] = y;
            loc->scratch.heading_bam[k] = h;
            loc->scratch.weight_q16[k] = FIX_ONE;
            loc->scratch.sin_q30[k] = s;
            loc->scratch.cos_q30[k] = c;
            u += w_sum;
        }
    }
}

static void loc_commit_scratch(loc_t *loc, uint32_t count)
{
    loc->count = (uint16_t)count;
    memcpy(loc->p.x_mm, loc->scratch.x_mm, count * sizeof(int32_t));
    memcpy(loc->p.y_mm, loc->scratch.y_mm, count * sizeof(int32_t));
    memcpy(loc->p.heading_bam, loc->scratch.heading_bam, count * sizeof(bam_t));
    memcpy(loc->p.weight_q16, loc->scratch.weight_q16, count * sizeof(q16_t));
    memcpy(loc->p.sin_q30, loc->scratch.sin_q30, count * sizeof(int32_t));
    memcpy(loc->p.cos_q30, loc->scratch.cos_q30, count * sizeof(int32_t));
}

static bool loc_points_valid(const loc_point_t *pts, size_t n)
{
    if (n > LOC_MAX_POINTS || (n > 0 && pts == NULL)) {
        return false;
    }
    for (size_t k = 0; k < n; k++) {
        /* sigma up to 2^13 mm: 2^27 / sigma^2 stays above 1, and the gain never rounds to 0. */
        if (pts[k].kind >= LOC_PT_KINDS || pts[k].sigma_mm <= 0 || pts[k].sigma_mm > (1 << 13) ||
            pts[k].x_mm < -(1 << 16) || pts[k].x_mm > (1 << 16) || pts[k].y_mm < -(1 << 16) ||
            pts[k].y_mm > (1 << 16)) {
            return false;
        }
    }
    return true;
}

uint32_t loc_kld_bound(const loc_params_t *params, uint32_t k)
{
    const uint32_t max = params->particle_count;
    /* KLD off, more bins than the table, or an epsilon loc_init refuses: the maximum. */
    if (params->kld_min_particles == 0 || k > LOC_KLD_KMAX || params->kld_epsilon_q16 <= 0) {
        return max;
    }
    /* ceil(table / (256 epsilon)) with epsilon = kld_epsilon_q16 / 2^16: table 2^8 / eps_q16,
     * at most 21376 * 256 < 2^23, a 32-bit division. No bin (k = 0) bounds like one: 0. */
    const uint32_t eps = (uint32_t)params->kld_epsilon_q16;
    const uint32_t n = k == 0u ? 0u : ((uint32_t)loc_kld_half_chi2_q8[k - 1u] * 256u + eps - 1u) / eps;
    return n < params->kld_min_particles ? params->kld_min_particles : (n > max ? max : n);
}

/* The bin of a pose (clamped into the grid), as a bit index. */
static uint32_t loc_kld_bin(const loc_params_t *prm, int32_t x_mm, int32_t y_mm, bam_t heading_bam)
{
    const int32_t bx = fix_clamp(fix_asr32(x_mm + prm->field_half_length_mm, LOC_KLD_BIN_SHIFT), 0, LOC_KLD_NX - 1);
    const int32_t by = fix_clamp(fix_asr32(y_mm + prm->field_half_width_mm, LOC_KLD_BIN_SHIFT), 0, LOC_KLD_NY - 1);
    const uint32_t bh = (uint32_t)(uint16_t)heading_bam >> LOC_KLD_HEADING_SHIFT;
    return ((uint32_t)(by * LOC_KLD_NX + bx) * LOC_KLD_NH) + bh;
}

/* KLD-sampling (Fox 2003, table 1) on systematic resampling: the particles a resampling of
 * particle_count would copy are counted into bins, and the next cloud has loc_kld_bound(k) of
 * them for the k bins they occupy. Fox draws one sample at a time until the count meets the
 * bound; systematic resampling fixes its count first, so the bins come from a dry run with
 * the pointers at the middle of their strides (no draw: the generator's stream is untouched).
 * The frame's reset particles enter the bins in the next frame. Cost: one pass over the
 * cloud and the pointers, whatever the spread. */
static uint32_t loc_kld_next_count(const loc_t *loc, uint32_t w_sum)
{
    const loc_params_t *prm = &loc->params;
    const uint32_t max = prm->particle_count, count = loc->count;
    if (prm->kld_min_particles == 0 || prm->kld_min_particles >= max) {
        return max; /* KLD off, or its minimum is the maximum */
    }
    if (w_sum == 0) {
        return count;
    }
    uint32_t bits[(LOC_KLD_NX * LOC_KLD_NY * LOC_KLD_NH + 31) / 32];
    memset(bits, 0, sizeof bits);
    uint32_t k = 0, i = 0, last = UINT32_MAX;
    uint64_t u = w_sum / 2;
    uint64_t cum = (uint64_t)(uint32_t)loc->p.weight_q16[0] * max;
    for (uint32_t j = 0; j < max && k <= LOC_KLD_KMAX; j++) {
        while (cum <= u && i + 1 < count) {
            i++;
            cum += (uint64_t)(uint32_t)loc->p.weight_q16[i] * max;
        }
        if (i != last) {
            last = i;
            const uint32_t b = loc_kld_bin(prm, loc->p.x_mm[i], loc->p.y_mm[i], loc->p.heading_bam[i]);
            const uint32_t m = 1u << (b & 31u);
            if (!(bits[b >> 5] & m)) {
                bits[b >> 5] |= m;
                k++;
            }
        }
        u += w_sum;
    }
    return loc_kld_bound(prm, k);
}

loc_status_t loc_sense(loc_t *loc, const loc_obs_t *obs, size_t n, loc_sense_report_t *report)
{
    return loc_sense_points(loc, obs, n, NULL, 0, report);
}

loc_status_t loc_sense_points(loc_t *loc, const loc_obs_t *obs, size_t n, const loc_point_t *pts, size_t n_pts,
                              loc_sense_report_t *report)
{
    /* A loc_t that loc_init never accepted (no particles) is refused, not divided by. */
    if (loc == NULL || loc->params.particle_count == 0 || loc->params.particle_count > LOC_MAX_PARTICLES ||
        loc->count == 0 || loc->count > loc->params.particle_count || !loc_obs_valid(&loc->params, obs, n) ||
        !loc_points_valid(pts, n_pts)) {
        return LOC_ERR_ARG;
    }
    loc_sense_report_t rep = {0, 0, 0, 0, loc->count};
    if (loc->params.points.effective == 0) {
        n_pts = 0;
    }
    if (n == 0 && n_pts == 0) {
        if (report != NULL) {
            *report = rep;
        }
        return LOC_OK;
    }
    const uint32_t count = loc->count;
    q16_t e_min = FIX_MAX;
    loc_obs_prep_t prep[LOC_MAX_OBS];
    loc_obs_prepare(obs, n, prep);
    loc_point_prep_t pt_prep;
    loc_points_prepare(loc, pts, n_pts, &pt_prep);
    if (n_pts > 0 && !loc->trig_valid) {
        /* A cloud set without a motion update since (loc_set_pose): its rotations, once. */
        for (uint32_t i = 0; i < count; i++) {
            fix_sincos_q30(loc->p.heading_bam[i], &loc->p.sin_q30[i], &loc->p.cos_q30[i]);
        }
        loc->trig_valid = true;
    }
    /* The mean per-observation likelihood of the landmarks (absolute: it decides the resets),
     * and every particle's whole exponent, landmarks and points, for its weight. */
    uint64_t like_sum = 0;
    fix_divisor_t per_obs; /* exponents are >= 0: e / n as an unsigned quotient */
    (void)fix_divisor_init(&per_obs, n > 0 ? (uint32_t)n : 1u);
    for (uint32_t i = 0; i < count; i++) {
        fix_pose_t pose = {loc->p.x_mm[i], loc->p.y_mm[i], loc->p.heading_bam[i]};
        q16_t e = 0;
        if (n > 0) {
            e = loc_exponent_prepared(&loc->params, &pose, obs, prep, n);
            like_sum += (uint32_t)fix_exp_neg_q16((q16_t)fix_divide(&per_obs, (uint32_t)e));
        }
        if (n_pts > 0) {
            const fix_rot_t rot = {loc->p.sin_q30[i], loc->p.cos_q30[i]};
            e = fix_add_sat(e, loc_points_exponent_prepared(loc, &pose, &rot, pts, n_pts, &pt_prep));
        }
        loc->scratch_exp_q16[i] = e;
        e_min = e < e_min ? e : e_min;
    }
    uint32_t w_sum = 0;
    for (uint32_t i = 0; i < count; i++) {
        q16_t w = fix_exp_neg_q16(loc->scratch_exp_q16[i] - e_min);
        loc->p.weight_q16[i] = w;
        w_sum += (uint32_t)w; /* <= 512 * 65536: fits */
    }
    rep.obs_used = (uint8_t)n;
    rep.points_used = (uint8_t)n_pts;
    /* The next cloud's size (KLD-sampling; the present count when off). */
    const uint32_t next = loc_kld_next_count(loc, w_sum);
    rep.particle_count = (uint16_t)next;
    if (n == 0) {
        /* Points alone: weigh and resample; no reset, no roughening, and the landmark
         * likelihood and its age stay as they were. */
        loc_resample(loc, w_sum, next, 0, 0);
        loc_commit_scratch(loc, next);
        if (report != NULL) {
            *report = rep;
        }
        return LOC_OK;
    }
    q16_t p = (q16_t)(like_sum / count);
    rep.mean_likelihood_q16 = p;

    /* SRL: replace 1 - p / threshold of the particles, bounded by max_reset. p is smoothed over
     * the last frames (gain LOC_LIKELIHOOD_GAIN_Q16): one frame with an outlier percept, or the
     * first sight of a landmark after the cloud drifted a little, must not throw half of a good
     * cloud away (found by tools/loccheck: single-landmark resets left the estimate on the wrong
     * side of the landmark's circle); a kidnap lowers p frame after frame and still resets within
     * a few frames. */
    q16_t gain = loc->params.weak_gain_q16;
    for (size_t k = 0; k < n; k++) {
        if (!(loc->params.weak_landmark_mask & (1u << obs[k].landmark))) {
            gain = LOC_LIKELIHOOD_GAIN_Q16;
        }
    }
    loc->last_likelihood_q16 += fix_mul(gain, p - loc->last_likelihood_q16);
    const q16_t p_smooth = loc->last_likelihood_q16;
    uint32_t n_reset = 0;
    if (p_smooth < loc->params.reset_threshold_q16) {
        q16_t share = FIX_ONE - fix_div(p_smooth, loc->params.reset_threshold_q16);
        share = share > loc->params.max_reset_q16 ? loc->params.max_reset_q16 : share;
        n_reset = (uint32_t)(((uint64_t)next * (uint32_t)share + FIX_HALF) >> FIX_SHIFT);
    }
    uint32_t n_keep = next - n_reset;
    /* Roughening (Gordon, Salmond and Smith 1993): when this frame's observations are unlikely
     * under the cloud, the resampled particles are jittered by up to LOC_ROUGHEN_MM /
     * LOC_ROUGHEN_BAM, growing with 1 - p / threshold. The cloud is then overconfident (odometry
     * slipping against a wall drifts more than the motion noise says) and must widen where it
     * is before the evidence can pull it back; resetting answers only the large errors. */
    int32_t rough_mm = 0, rough_bam = 0;
    if (p < loc->params.reset_threshold_q16) {
        q16_t r = FIX_ONE - fix_div(p, loc->params.reset_threshold_q16);
        rough_mm = fix_mul(r, fix_from_int(LOC_ROUGHEN_MM)) >> FIX_SHIFT;
        rough_bam = fix_mul(r, fix_from_int(LOC_ROUGHEN_BAM)) >> FIX_SHIFT;
    }

    loc_resample(loc, w_sum, n_keep, rough_mm, rough_bam);
    uint8_t src[LOC_MAX_OBS];
    const loc_frame_points_t fp = {pts, n_pts, &pt_prep};
    const uint32_t n_src = n_reset > 0 ? loc_reset_sources(obs, n, src) : 0;
    /* The frame's candidates are bounded (reset_candidate_budget): a few resets get the best of
     * LOC_RESET_CANDIDATES each, a lost robot's many resets fewer each (at least one), so a
     * reset frame costs at most the budget's candidates, not n_reset * LOC_RESET_CANDIDATES.
     * The budget's remainder goes to the first of them. */
    const uint32_t budget = loc->params.reset_candidate_budget;
    const uint32_t per = n_reset > 0 ? budget / n_reset : 0, extra = n_reset > 0 ? budget % n_reset : 0;
    const bool coarse = n_reset > 0 && loc_coarse_ok(&loc->params);
    for (uint32_t k = n_keep; k < next; k++) {
        uint32_t c = per + (k - n_keep < extra ? 1u : 0u);
        c = c < 1u ? 1u : (c > LOC_RESET_CANDIDATES ? LOC_RESET_CANDIDATES : c);
        loc_reset_particle(loc, obs, prep, n, &fp, src, n_src, k, c, coarse);
    }
    loc_commit_scratch(loc, next);

    loc->frames_since_obs = 0;
    rep.reset_count = (uint16_t)n_reset;
    if (report != NULL) {
        *report = rep;
    }
    return LOC_OK;
}

/* Cell of the mode-finding histogram holding (x, y), clamped into the grid. */
static uint32_t loc_mode_cell(const loc_params_t *prm, int32_t x_mm, int32_t y_mm)
{
    int32_t cx = fix_clamp((x_mm + prm->field_half_length_mm) / LOC_MODE_CELL_MM, 0, LOC_MODE_NX - 1);
    int32_t cy = fix_clamp((y_mm + prm->field_half_width_mm) / LOC_MODE_CELL_MM, 0, LOC_MODE_NY - 1);
    return (uint32_t)(cy * LOC_MODE_NX + cx);
}

/* Fields up to this half size keep every particle, every mean and every mode cell within
 * 2^14 mm of each other, so the estimate's products fit 32 bits (loc_narrow_field). */
#define LOC_NARROW_HALF_MM 4096

static bool loc_narrow_field(const loc_params_t *prm)
{
    return prm->field_half_length_mm <= LOC_NARROW_HALF_MM && prm->field_half_width_mm <= LOC_NARROW_HALF_MM;
}

/* floor(w * v / 2^16) for 0 <= w <= 2^16 and |v| <= 2^30, in 32 bits: with v = 2^16 h + l
 * (h = v >> 16, 0 <= l < 2^16), w v / 2^16 = w h + w l / 2^16 exactly, |w h| <= 2^30 and
 * w l < 2^32. */
static int32_t loc_mul_w_q16(int32_t w, int32_t v)
{
    const int32_t h = fix_asr32(v, 16);
    const uint32_t l = (uint32_t)v & 0xFFFFu;
    return w * h + (int32_t)(((uint32_t)w * l) >> 16);
}

/* Weighted mean pose of the particles within radius_mm of (cx, cy), all of them when
 * radius_mm < 0; false when no weight falls inside. */
static bool loc_mean_near(const loc_t *loc, int32_t cx, int32_t cy, int32_t radius_mm, fix_pose_t *out)
{
    const uint32_t count = loc->count;
    const int64_t r2 = (int64_t)radius_mm * radius_mm;
    /* Narrow: |dx|, |dy| < 2^14 (squares sum below 2^29), w x below 2^28. */
    const bool narrow = loc_narrow_field(&loc->params) && cx >= -2 * LOC_NARROW_HALF_MM &&
                        cx <= 2 * LOC_NARROW_HALF_MM && cy >= -2 * LOC_NARROW_HALF_MM && cy <= 2 * LOC_NARROW_HALF_MM;
    int64_t sx = 0, sy = 0, sc = 0, ss = 0, w_sum = 0;
    for (uint32_t i = 0; i < count; i++) {
        if (radius_mm >= 0) {
            bool outside;
            if (narrow) {
                const int32_t dx = loc->p.x_mm[i] - cx, dy = loc->p.y_mm[i] - cy;
                outside = (int64_t)(dx * dx + dy * dy) > r2;
            } else {
                const int64_t dx = (int64_t)loc->p.x_mm[i] - cx, dy = (int64_t)loc->p.y_mm[i] - cy;
                outside = dx * dx + dy * dy > r2;
            }
            if (outside) {
                continue;
            }
        }
        const int32_t w = loc->p.weight_q16[i]; /* 0 .. 2^16 */
        int32_t s, c;
        if (loc->trig_valid) {
            s = loc->p.sin_q30[i];
            c = loc->p.cos_q30[i];
        } else {
            fix_sincos_q30(loc->p.heading_bam[i], &s, &c);
        }
        if (narrow) {
            sx += w * loc->p.x_mm[i];
            sy += w * loc->p.y_mm[i];
        } else {
            sx += (int64_t)w * loc->p.x_mm[i];
            sy += (int64_t)w * loc->p.y_mm[i];
        }
        sc += loc_mul_w_q16(w, c); /* Q30 * Q16 >> 16: Q30 sums, at most 2^39 */
        ss += loc_mul_w_q16(w, s);
        w_sum += w;
    }
    if (w_sum == 0) {
        return false;
    }
    out->x_mm = (int32_t)(sx / w_sum);
    out->y_mm = (int32_t)(sy / w_sum);
    /* Circular mean: atan2 of the summed unit vectors, scaled into 32 bits first. */
    while (sc > INT32_MAX / 2 || sc < -(INT32_MAX / 2) || ss > INT32_MAX / 2 || ss < -(INT32_MAX / 2)) {
        sc = fix_asr64(sc, 1);
        ss = fix_asr64(ss, 1);
    }
    out->heading_bam = fix_atan2((int32_t)ss, (int32_t)sc);
    return true;
}

void loc_estimate(const loc_t *loc, loc_estimate_t *out)
{
    const loc_params_t *prm = &loc->params;
    const uint32_t count = loc->count;
    int64_t w_sum = 0;
    /* The mean of a multimodal cloud lies between its modes, where no particle is: the pose is
     * the mean of the particles near the densest part instead. Densest part: the 3 x 3 block
     * of LOC_MODE_CELL_MM cells with the most weight; its mean, then one mean-shift step (the
     * mean within LOC_MODE_RADIUS_MM of it). */
    uint32_t hist[LOC_MODE_NX * LOC_MODE_NY];
    memset(hist, 0, sizeof hist);
    for (uint32_t i = 0; i < count; i++) {
        hist[loc_mode_cell(prm, loc->p.x_mm[i], loc->p.y_mm[i])] += (uint32_t)loc->p.weight_q16[i];
        w_sum += loc->p.weight_q16[i];
    }
    /* Block sums are separable: per block row, the column sums of its (up to) three cell rows,
     * then each block is three neighbouring column sums (cells outside the grid count 0). */
    _Static_assert((uint64_t)LOC_MAX_PARTICLES * FIX_ONE <= UINT32_MAX, "block sums fit 32 bits");
    uint32_t best = 0;
    int32_t best_x = 0, best_y = 0;
    for (int32_t cy = 0; cy < LOC_MODE_NY; cy++) {
        uint32_t col[LOC_MODE_NX + 2]; /* col[cx + 1]: cells cy-1..cy+1 of column cx */
        col[0] = col[LOC_MODE_NX + 1] = 0;
        const int32_t j0 = fix_max(cy - 1, 0), j1 = fix_min(cy + 1, LOC_MODE_NY - 1);
        for (int32_t cx = 0; cx < LOC_MODE_NX; cx++) {
            uint32_t c = 0;
            for (int32_t j = j0; j <= j1; j++) {
                c += hist[j * LOC_MODE_NX + cx];
            }
            col[cx + 1] = c;
        }
        for (int32_t cx = 0; cx < LOC_MODE_NX; cx++) {
            uint32_t s = col[cx] + col[cx + 1] + col[cx + 2];
            if (s > best) { /* strict: the first of equal blocks, deterministic */
                best = s;
                best_x = cx;
                best_y = cy;
            }
        }
    }
    fix_pose_t mode;
    const int32_t mx = (best_x * LOC_MODE_CELL_MM + LOC_MODE_CELL_MM / 2) - prm->field_half_length_mm;
    const int32_t my = (best_y * LOC_MODE_CELL_MM + LOC_MODE_CELL_MM / 2) - prm->field_half_width_mm;
    if (!loc_mean_near(loc, mx, my, LOC_MODE_RADIUS_MM, &mode) ||
        !loc_mean_near(loc, mode.x_mm, mode.y_mm, LOC_MODE_RADIUS_MM, &mode)) {
        (void)loc_mean_near(loc, 0, 0, -1, &mode);
    }
    out->pose = mode;
    if (w_sum == 0) {
        w_sum = 1;
    }
    int64_t cxx = 0, cxy = 0, cyy = 0, chh = 0;
    const bool narrow = loc_narrow_field(prm);
    for (uint32_t i = 0; i < count; i++) {
        const int32_t w32 = loc->p.weight_q16[i]; /* 0 .. 2^16 */
        const int32_t dh32 = fix_bam_wrap(loc->p.heading_bam[i] - out->pose.heading_bam);
        /* w |dh| <= 2^31: unsigned; its product with |dh| is the same as w dh^2. */
        const uint32_t wdh = (uint32_t)w32 * (uint32_t)(dh32 < 0 ? -dh32 : dh32);
        chh += (int64_t)(((uint64_t)wdh * (uint32_t)(dh32 < 0 ? -dh32 : dh32)) >> 16);
        if (narrow) {
            /* |d| < 2^14 mm: w d < 2^30, one 32 x 32 -> 64 bit product each. */
            const int32_t dx = loc->p.x_mm[i] - out->pose.x_mm, dy = loc->p.y_mm[i] - out->pose.y_mm;
            const int32_t wdx = w32 * dx, wdy = w32 * dy;
            cxx += ((int64_t)wdx * dx) >> 16;
            cxy += ((int64_t)wdx * dy) >> 16;
            cyy += ((int64_t)wdy * dy) >> 16;
        } else {
            const int64_t w = w32;
            const int64_t dx = (int64_t)loc->p.x_mm[i] - out->pose.x_mm;
            const int64_t dy = (int64_t)loc->p.y_mm[i] - out->pose.y_mm;
            cxx += (w * dx * dx) >> 16;
            cxy += (w * dx * dy) >> 16;
            cyy += (w * dy * dy) >> 16;
        }
    }
    int64_t wn = w_sum >> 16 > 0 ? w_sum >> 16 : 1;
    out->cov_xx_mm2 = cxx / wn;
    out->cov_xy_mm2 = cxy / wn;
    out->cov_yy_mm2 = cyy / wn;
    out->var_heading_bam2 = chh / wn;
    /* Larger eigenvalue of [[a b][b c]]: (a+c)/2 + sqrt(((a-c)/2)^2 + b^2). */
    int64_t half_tr = (out->cov_xx_mm2 + out->cov_yy_mm2) / 2;
    int64_t half_diff = (out->cov_xx_mm2 - out->cov_yy_mm2) / 2;
    uint64_t disc = (uint64_t)(half_diff * half_diff) + (uint64_t)(out->cov_xy_mm2 * out->cov_xy_mm2);
    int64_t lmax = half_tr + (int64_t)fix_isqrt64(disc);
    out->sigma_pos_mm = (int32_t)fix_isqrt64((uint64_t)(lmax > 0 ? lmax : 0));
    out->sigma_heading_bam = (bam_t)fix_isqrt64((uint64_t)out->var_heading_bam2);
    /* Confidence: e^-(sigma_pos / 400 mm + sigma_heading / 30 deg), scaled by how well the
     * recent observations were explained (1 at or above the reset threshold). */
    q16_t x = fix_add_sat(fix_muldiv(out->sigma_pos_mm, FIX_ONE, 400),
                          fix_muldiv(out->sigma_heading_bam, FIX_ONE, 5461));
    q16_t conf = fix_exp_neg_q16(x);
    q16_t agree = loc->last_likelihood_q16 >= loc->params.reset_threshold_q16
                      ? FIX_ONE
                      : fix_div(loc->last_likelihood_q16, loc->params.reset_threshold_q16);
    out->confidence_q16 = fix_mul(conf, agree);
}
