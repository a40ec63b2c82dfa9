/*
 * walklab.h - the walk lab: a side-view (sagittal) Box2D 2.4.1 model of the ERS-7 whose motorised
 * hip (J1) and knee (J3) joints track the angles the real firmware walk engine (firmware/motion/)
 * produces. A trial runs one gait for a fixed time and measures the body's forward speed; a gait
 * that stumbles, drags or falls is slow or fails.
 *
 * Model: body box 20 x 6 cm, 1.3 kg, hips at +-6.5 cm; four two-link legs (upper 69.5 mm; lower
 * 65.4 mm front / 67.6 mm hind to the centre of a 13 mm foot ball), 0.07 + 0.05 kg each: about the
 * ERS-7's 1.6 kg (Sony spec). All four legs are kept, not lumped per side: in a trot the left and
 * right legs of a pair are half a period apart, so a lumped leg would average a standing and a
 * swinging leg into one that never lifts. Legs collide only with the ground (no leg-leg contact:
 * in 3-D they are 125 mm apart). Not modelled: roll and yaw (the robot cannot fall sideways),
 * the abductor J2, the head.
 * Units inside Box2D: cm, kg, s (Box2D is tuned for objects of 0.1 - 10 units).
 * Servos: Box2D revolute motors, speed = gain * (target - angle), capped at the ERS-7 leg joint
 * speed (Tekkotsu ERS7Info.h MaxOutputSpeed, 4.87 / 5.28 rad/s) and a torque limit (assumed
 * 0.9 N m; no datasheet value found), joint limits of kin.h.
 * Noise per trial (seeded): ground friction 0.8 +- 15 %, servo gain and torque +- 10 %.
 */
#ifndef WALKLAB_H
#define WALKLAB_H

#include <stdbool.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#include "motion/walk.h"

typedef struct {
    double friction;     /* ground friction coefficient */
    double gain_scale;   /* servo gain multiplier */
    double torque_scale; /* servo torque multiplier */
} wl_noise_t;

typedef struct {
    double speed_mm_s; /* forward speed over the measured window, body centre */
    double distance_mm;
    bool fell; /* body pitch beyond 40 deg or body on the ground */
    double fell_at_s;
    double max_pitch_deg;
    double min_height_mm;
} wl_result_t;

typedef struct {
    double settle_s;  /* walk before measuring (start-up transient) */
    double measure_s; /* measured window */
    double physics_hz;
} wl_config_t;

void wl_default_config(wl_config_t *c);

/* The noise of trial `seed` (deterministic); seed 0 = no noise (nominal world). */
void wl_noise_from_seed(uint64_t seed, wl_noise_t *n);

/* Runs one trial of `params` commanded at vx_cmd_mm_s. Returns 0, or -1 if the params are
 * invalid for the walk engine (result: fell, speed 0). */
int wl_trial(const wl_config_t *cfg, const walk_params_t *params, int32_t vx_cmd_mm_s, const wl_noise_t *noise,
             wl_result_t *res);

/* The GA's fitness of one trial: speed (mm/s), 0 if the gait fell. */
double wl_fitness(const wl_result_t *r);

#ifdef __cplusplus
}
#endif

#endif /* WALKLAB_H */
