/*
 * ref_kin.h - double-precision reference model of the ERS-7 leg (the frames and conventions of
 * firmware/motion/kin.h), for tests. FK multiplies explicit 3x3 rotation matrices (an independent
 * formulation of kin.h's closed form); IK uses acos / atan2 from libm.
 * Lengths in mm, angles in radians.
 */
#ifndef REF_KIN_H
#define REF_KIN_H

#include <stdbool.h>

typedef struct {
    double upper_mm;
    double lower_mm;
    double knee_offset_rad;
} ref_kin_leg_t;

/* The ERS-7 values (DESIGN.md lengths; Tekkotsu ERS-7.kin foot-frame offsets). */
void ref_kin_default_leg(ref_kin_leg_t *leg, bool hind);

/* Foot-ball centre in the leg frame for joint angles j[0..2] (rotator, abductor, knee). */
void ref_kin_fk(const ref_kin_leg_t *leg, const double j_rad[3], double foot_mm[3]);

/* Analytic IK with cos J2 >= 0; returns false if the target is out of reach (j untouched). */
bool ref_kin_ik(const ref_kin_leg_t *leg, const double foot_mm[3], double j_rad[3]);

#endif /* REF_KIN_H */
