/*
 * loc.h - Sensor Resetting Localization (Lenser and Veloso, ICRA 2000), the Monte Carlo
 * localisation CMPack used in this period; the team report (section 3) takes the robot's global
 * pose "from the localization subsystem" without describing it.
 *
 * Needs:    odometry deltas from the walk engine (egocentric motion since the last call), and
 *           whether something holds the body (contact: more motion noise);
 *           vision's landmark percepts (beacons, goals), which loc_percepts.c turns into
 *           observations with the noise of how each was measured (bearing, distance when
 *           trusted); radial vision's field points (the first field line and the first white
 *           wall along each scan line), which loc_points.c scores on distance maps of the
 *           field; the landmark table and the line geometry from the field file.
 * Provides: the pose estimate (global frame: field centre, x towards the opponent goal), its
 *           covariance and a confidence, every frame.
 * Params:   loc_params_t below.
 *
 * The filter, per camera frame:
 *   1. motion: every particle moves by the odometry delta plus Gaussian noise whose sigma grows
 *      with the motion (a fixed part, a part per mm travelled, a part per bam turned), plus a
 *      contact part when the body is blocked, hooked or at a wall;
 *   2. sensor: each particle's weight is exp(-sum_k e_k) with e_k = z_bearing^2/2 + z_dist^2/2,
 *      the residuals scaled by each observation's sigma (unnormalised Gaussians, so a perfect
 *      match weighs 1), each capped (the distance part alone and the whole observation: outlier
 *      floors); the field points add sum_j min(floor, d_j^2 / (2 sigma_j^2)), d_j the distance
 *      of point j, taken to the field by the particle's pose, to the nearest line (wall),
 *      scaled so a frame's points count as at most `effective` observations; weights are
 *      normalised by the smallest exponent before exp, so a frame with many observations
 *      cannot underflow every weight to zero;
 *   3. reset: the mean per-observation likelihood of the landmarks p = mean_i exp(-e_i / n_obs)
 *      measures how well the particles explain what the robot sees (smoothed over frames, more
 *      slowly when only weak landmarks, the goals, were seen); below `reset_threshold` a share
 *      1 - p / reset_threshold of the particles (at most max_reset_q16) is replaced by poses
 *      drawn from the observations (SRL's rule; each the best of a few candidates under the
 *      landmarks and the points), the rest are resampled (systematic resampling). Points alone
 *      resample but never reset: lines and walls are point-symmetric and cannot say where a
 *      lost robot is.
 *   4. size (KLD-sampling, Fox 2003): the resampled cloud has as many particles as the bins its
 *      copies occupy call for (few when the robot is sure, particle_count at most), counted
 *      before the resampling and the resets (loc_params_t.kld_min_particles).
 *
 * Fixed point: positions int32 mm, headings bam (65536 = one turn), weights Q16, exponents Q16.
 * No heap; capacities below; all state in loc_t, including the seeded generator.
 */
#ifndef LOC_H
#define LOC_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "field/field.h"
#include "fix/fix.h"
#include "fix/fix_pose.h"
#include "fix/fix_rng.h"
#include "vision/obj.h"
#include "vision/radial.h"

#define LOC_MAX_PARTICLES 512
#define LOC_MAX_LANDMARKS 16
#define LOC_MAX_OBS 8
/* Field points (loc_points.c): at most this many per frame, and the distance maps they are
 * scored on: 32 mm cells over 5376 x 3840 mm centred on the field (the 2004 field and its goal
 * boxes with 500 mm to spare), one byte per cell counting LOC_MAP_UNIT_MM, saturating. */
#define LOC_MAX_POINTS 16
#define LOC_MAX_SEGMENTS 16
#define LOC_MAP_CELL_SHIFT 5
#define LOC_MAP_NX 168
#define LOC_MAP_NY 120
#define LOC_MAP_UNIT_MM 4
/* A map column's length, a power of two >= LOC_MAP_NY: cell (ix, iy) at ix * 128 + iy takes a
 * shift where iy * LOC_MAP_NX took a multiply (43 KB for both maps instead of 40 KB). */
#define LOC_MAP_COL_SHIFT 7
/* KLD-sampling's bins (loc_params_t.kld_min_particles): 256 mm in x and y over a grid of
 * 24 x 16 (a 6 x 4 m field; larger fields fold into the border bins), 16 headings of 22.5 deg.
 * Beyond LOC_KLD_KMAX occupied bins the bound is particle_count. */
#define LOC_KLD_BIN_SHIFT 8
#define LOC_KLD_BIN_MM (1 << LOC_KLD_BIN_SHIFT)
#define LOC_KLD_NX 24
#define LOC_KLD_NY 16
#define LOC_KLD_HEADING_SHIFT 12
#define LOC_KLD_NH (65536 >> LOC_KLD_HEADING_SHIFT)
#define LOC_KLD_KMAX 128

typedef enum {
    LOC_OK = 0,
    LOC_ERR_ARG, /* null pointer, count out of range, landmark id unknown, sigma <= 0 */
} loc_status_t;

typedef struct {
    int32_t x_mm;
    int32_t y_mm;
} loc_landmark_t;

typedef struct {
    uint8_t landmark;  /* index into loc_params_t.landmarks */
    bool has_distance; /* false: bearing only (distance untrusted) */
    bam_t bearing_bam; /* egocentric, counter-clockwise positive */
    int32_t distance_mm;
    bam_t sigma_bearing_bam;   /* > 0 */
    int32_t sigma_distance_mm; /* > 0 when has_distance */
} loc_obs_t;

#define LOC_NO_LANDMARK 0xFF

/* The noise model of landmark percepts (loc_percepts.c):
 *   beacon: distance sigma beacon_sigma0_mm + d / beacon_sigma_div; bearing sigma
 *           beacon_sigma_bearing_bam, beacon_cut_sigma_bearing_bam when it touches the left or
 *           right image edge; no distance when it touches the top or bottom edge;
 *   goal:   distance sigma goal_sigma0_mm + d / goal_sigma_div, none when the region touches the
 *           image bottom (foot cut off); bearing sigma goal_sigma_bearing_bam + the angle of
 *           goal_offset_mm (goal_cut_offset_mm when cut at a side) at the distance, taken at
 *           least goal_near_mm away. */
typedef struct {
    bam_t beacon_sigma_bearing_bam;
    bam_t beacon_cut_sigma_bearing_bam;
    int32_t beacon_sigma0_mm;
    int32_t beacon_sigma_div;
    bam_t goal_sigma_bearing_bam;
    int32_t goal_offset_mm;
    int32_t goal_cut_offset_mm;
    int32_t goal_near_mm;
    int32_t goal_sigma0_mm;
    int32_t goal_sigma_div;
    /* Which landmark each percept is (LOC_NO_LANDMARK: not one); loc_landmarks_from_field. */
    uint8_t landmark_of_obj[OBJ_COUNT];
} loc_percept_params_t;

/* A field point: a ground point on a field line or at a white wall's foot, seen by radial
 * vision (egocentric, mm), with its noise. Lines and walls are point-symmetric about the
 * centre, so field points refine a pose and its heading but never tell the ends apart: that
 * stays the coloured landmarks' job. */
typedef enum { LOC_PT_LINE = 0, LOC_PT_WALL, LOC_PT_KINDS } loc_point_kind_t;

typedef struct {
    int32_t x_mm, y_mm;
    uint8_t kind;     /* loc_point_kind_t */
    int32_t sigma_mm; /* > 0: the distance to the nearest line (wall) is this uncertain */
} loc_point_t;

/* Where the points lie and how they are weighed (loc_points_from_field fills the geometry):
 *   sigma = sigma0_mm + distance * sigma_per_mm_q16 (the ground distance's error grows with it);
 *   one point costs a particle at most floor_exp_q16 (an outlier: a robot's white body, a
 *   stripe taken for a wall);
 *   a frame's points are neighbours on one or two lines, not independent: their exponents are
 *   scaled so that they count as at most `effective` observations. */
typedef struct {
    uint8_t line_count;
    field_line_t lines[LOC_MAX_SEGMENTS]; /* centre lines of the field lines */
    int32_t circle_radius_mm;             /* the centre circle's centre line; 0: none */
    uint8_t wall_count;
    field_line_t walls[LOC_MAX_SEGMENTS]; /* the white walls' foot on the carpet */
    int32_t sigma0_mm;
    q16_t sigma_per_mm_q16;
    q16_t floor_exp_q16;
    uint8_t effective;                  /* 0: field points off */
    int32_t min_range_mm, max_range_mm; /* points nearer or farther are not used */
} loc_point_params_t;

typedef struct {
    uint16_t particle_count; /* 1..LOC_MAX_PARTICLES */
    uint8_t landmark_count;  /* 1..LOC_MAX_LANDMARKS */
    loc_landmark_t landmarks[LOC_MAX_LANDMARKS];
    /* Bit k: landmark k's percepts are often wrong (the goals: partly hidden by the goalie or
     * seen in part, their bearing and distance off by tens of degrees and metres). A frame that
     * saw only such landmarks moves the reset likelihood by weak_gain_q16, not the usual 1/4:
     * one bad goal over a few frames no longer throws half a good cloud away; a wrong belief
     * that keeps disagreeing with them is still reset, more slowly. */
    uint16_t weak_landmark_mask;
    q16_t weak_gain_q16;
    /* Field area where a robot can be (resets and uniform spreads draw inside it). */
    int32_t field_half_length_mm;
    int32_t field_half_width_mm;
    /* Motion noise: sigma_trans = trans_fixed_mm + trans_per_mm_q16 * |d|,
     * sigma_rot = rot_fixed_bam + rot_per_bam_q16 * |dtheta| + rot_per_mm_q16 * |d| (bam/mm). */
    int32_t trans_fixed_mm;
    q16_t trans_per_mm_q16;
    bam_t rot_fixed_bam;
    q16_t rot_per_bam_q16;
    q16_t rot_per_mm_q16;
    /* Added to both sigmas in a frame of contact (loc_in_t.contact). */
    int32_t contact_trans_mm;
    bam_t contact_rot_bam;
    /* Sensor resetting (Lenser and Veloso): threshold on the mean per-observation likelihood,
     * and the largest share of particles replaced in one frame. */
    q16_t reset_threshold_q16;
    q16_t max_reset_q16;
    /* Reset candidates scored per frame at most (>= 1): each reset particle is the best of up
     * to 4 poses drawn from the observations, fewer when many particles reset at once (at least
     * one each), so that a lost robot's frame has a bounded cost. */
    uint16_t reset_candidate_budget;
    /* KLD-sampling (Fox 2003, "Adapting the sample size in particle filters through
     * KLD-sampling", IJRR 22(12)): each resampling keeps as many particles as it takes for the
     * sample-based posterior to lie within kld_epsilon_q16 (Kullback-Leibler distance) of the
     * true one with probability 0.99, counted from the bins (LOC_KLD_BIN_MM in x and y,
     * 65536 >> LOC_KLD_HEADING_SHIFT bam in heading) the resampled cloud occupies; at least
     * kld_min_particles, at most particle_count. kld_min_particles 0 (or >= particle_count):
     * the count is fixed at particle_count. */
    uint16_t kld_min_particles;
    q16_t kld_epsilon_q16;
    /* The most one observation's exponent may cost a particle (see loc_exponent in loc.c):
     * the Gaussian's floor, so an outlier percept cannot empty the cloud. */
    q16_t outlier_exp_q16;
    /* The most an observation's distance residual alone may cost (a floor inside the floor). */
    q16_t distance_outlier_exp_q16;
    loc_percept_params_t percept;
    loc_point_params_t points;
    uint64_t seed;
} loc_params_t;

typedef struct {
    int32_t x_mm[LOC_MAX_PARTICLES];
    int32_t y_mm[LOC_MAX_PARTICLES];
    bam_t heading_bam[LOC_MAX_PARTICLES];
    q16_t weight_q16[LOC_MAX_PARTICLES];
    /* sin and cos of heading_bam (Q30, fix_sincos_q30), a cache that loc_t.trig_valid vouches
     * for: each particle's heading is turned into a rotation once per frame, in loc_predict,
     * and the sensor update, the resampling and the estimate reuse it. */
    int32_t sin_q30[LOC_MAX_PARTICLES];
    int32_t cos_q30[LOC_MAX_PARTICLES];
} loc_particles_t;

/* What the last sensor update did, for telemetry and tests. */
typedef struct {
    uint8_t obs_used;
    uint8_t points_used;
    q16_t mean_likelihood_q16; /* p above (landmarks only) */
    uint16_t reset_count;      /* particles drawn from the observations */
    uint16_t particle_count;   /* particles after the update (KLD-sampling: may be fewer) */
} loc_sense_report_t;

typedef struct {
    fix_pose_t pose;
    /* Covariance of x, y (mm^2) and the heading variance (bam^2); saturating. */
    int64_t cov_xx_mm2;
    int64_t cov_xy_mm2;
    int64_t cov_yy_mm2;
    int64_t var_heading_bam2;
    int32_t sigma_pos_mm; /* sqrt of the larger eigenvalue of the position covariance */
    bam_t sigma_heading_bam;
    q16_t confidence_q16; /* 1 when tight and recently confirmed, falling with spread */
} loc_estimate_t;

typedef struct {
    loc_params_t params;
    loc_particles_t p;
    /* Particles in use, p[0, count): params.particle_count but after a KLD-sampling
     * resampling (params.kld_min_particles > 0), which may keep fewer. */
    uint16_t count;
    fix_rng_t rng;
    q16_t last_likelihood_q16; /* smoothed mean likelihood of recent sensor updates */
    uint32_t frames_since_obs;
    /* p.sin_q30 / p.cos_q30 hold the sine and cosine of every particle's heading. Code that
     * writes p.heading_bam directly (a test setting up a cloud) sets it false. */
    bool trig_valid;
    /* scratch for one sensor update: exponents and the resampling copy */
    q16_t scratch_exp_q16[LOC_MAX_PARTICLES];
    loc_particles_t scratch;
    /* Distance of each map cell's centre to the nearest line / wall foot, in LOC_MAP_UNIT_MM,
     * built by loc_init from params.points. Cell (ix, iy) is [(ix << LOC_MAP_COL_SHIFT) + iy];
     * entries iy >= LOC_MAP_NY of a column are never read. */
    uint8_t map[LOC_PT_KINDS][LOC_MAP_NX << LOC_MAP_COL_SHIFT];
} loc_t;

/* Sensible defaults for the 2004 field; landmarks must still be filled by the caller. */
/* One camera frame's input and output (loc_update = predict, sense the percepts, estimate). */
typedef struct {
    fix_odo_t odom;                     /* walk odometry since the previous frame */
    bool contact;                       /* something blocks or holds the body: odometry is unsure */
    const obj_out_t *objects;           /* this frame's percepts */
    const rad_out_t *radial;            /* this frame's radial vision, or NULL: no field points */
    uint16_t image_width, image_height; /* to tell percepts cut by the image edge */
} loc_in_t;

typedef struct {
    loc_estimate_t estimate;
    loc_sense_report_t report;
} loc_out_t;

void loc_default_params(loc_params_t *params);
void loc_percept_params_default(loc_percept_params_t *params);
/* The landmark table from the field file: its beacons, then its goals (centre of the mouth);
 * also the field's size and which percept is which landmark. */
void loc_landmarks_from_field(loc_params_t *params, const field_t *field);
/* The frame's landmark percepts as observations (beacons, then goals), at most max. */
size_t loc_obs_from_percepts(const loc_params_t *params, const obj_out_t *objects, uint16_t img_w, uint16_t img_h,
                             loc_obs_t *obs, size_t max);
/* The field's lines, centre circle and white walls, and the default point noise. */
void loc_points_from_field(loc_point_params_t *params, const field_t *field);
/* The frame's field points from radial vision: per scan line the first stripe (the middle of
 * its white, on the line's centre) and the first wall (its foot), within the range; at most
 * max, spread evenly over the lines when there are more. */
size_t loc_points_from_radial(const loc_point_params_t *params, const rad_out_t *radial, loc_point_t *pts, size_t max);
/* The map entry under a global point (clamped into the map), in mm. */
int32_t loc_map_distance_mm(const loc_t *loc, loc_point_kind_t kind, int32_t x_mm, int32_t y_mm);
loc_status_t loc_update(loc_t *loc, const loc_in_t *in, loc_out_t *out);
loc_status_t loc_init(loc_t *loc, const loc_params_t *params);
/* All particles spread uniformly over the field (the kidnapped robot's prior). */
void loc_spread_uniform(loc_t *loc);
/* All particles at one pose with the given spread (e.g. a known kick-off position). */
void loc_set_pose(loc_t *loc, const fix_pose_t *pose, int32_t sigma_mm, bam_t sigma_bam);
void loc_predict(loc_t *loc, const fix_odo_t *odom);
/* The same with the contact noise added when contact is true. */
void loc_predict_contact(loc_t *loc, const fix_odo_t *odom, bool contact);
/* Sensor update with n observations (n may be 0: nothing changes but the ageing). Bad input
 * (n > LOC_MAX_OBS, unknown landmark, sigma <= 0) returns LOC_ERR_ARG and changes nothing. */
loc_status_t loc_sense(loc_t *loc, const loc_obs_t *obs, size_t n, loc_sense_report_t *report);
/* The same with field points (n_pts <= LOC_MAX_POINTS, known kind, sigma > 0; else LOC_ERR_ARG
 * and nothing changes). Points weigh the particles and resample them; only landmarks measure
 * the likelihood that triggers resets (points cannot say where a lost robot is). */
loc_status_t loc_sense_points(loc_t *loc, const loc_obs_t *obs, size_t n, const loc_point_t *pts, size_t n_pts,
                              loc_sense_report_t *report);
void loc_estimate(const loc_t *loc, loc_estimate_t *out);

/* The sensor model for one particle, exposed for tests: the exponent sum_k e_k in Q16. */
q16_t loc_obs_exponent_q16(const loc_params_t *params, const fix_pose_t *pose, const loc_obs_t *obs, size_t n);
/* The field points' exponent for one pose (scaled to `effective`), exposed for tests. */
q16_t loc_points_exponent_q16(const loc_t *loc, const fix_pose_t *pose, const loc_point_t *pts, size_t n_pts);
/* KLD-sampling's bound for k occupied bins, exposed for tests: the particles the next cloud
 * keeps, within [kld_min_particles, particle_count] (particle_count when KLD is off). */
uint32_t loc_kld_bound(const loc_params_t *params, uint32_t k);

#endif /* LOC_H */
