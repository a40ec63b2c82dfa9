/*
 * kin.h - ERS-7 leg kinematics in fixed point: forward and inverse, within the joint limits.
 *
 * Needs:    fix/ (atan2, sin/cos Q30, isqrt64).
 * Provides: kin_ik() foot position -> (J1 rotator, J2 abductor, J3 knee) in bam, clamped to what
 *           the leg can reach and to its joint limits, with the clamping reported;
 *           kin_fk() joint angles -> foot position.
 * Params:   kin_leg_params_t per leg (link lengths, knee offset, joint limits); kin_default_leg()
 *           fills the ERS-7 values below.
 *
 * Geometry (DESIGN.md "Target facts"; Tekkotsu's ERS-7.kin for the knee offset and foot ball):
 *   upper leg L1 = 69.5 mm (hip to knee); lower leg L2 = 65.434 mm front, 67.647 mm hind (knee to
 *   the centre of the foot ball, diameter 26 mm). The lower leg is not in line with the upper leg
 *   at J3 = 0: the knee-to-foot line sits 4.4088 deg (front) / 11.537 deg (hind) folded, the
 *   theta offsets of the foot frames in ERS-7.kin. The small sideways offsets of the knee and foot
 *   along the knee axis (9 mm and -4.7 mm in ERS-7.kin, net 4.3 mm) are not modelled: the foot
 *   moves in the plane spanned by the upper leg and the body's x axis rotated by J2.
 * Joint limits (Tekkotsu ERS7Info.h outputRanges, in the forward-positive HAL convention):
 *   J1 front -115..130 deg, hind -130..115 deg; J2 -10..88 deg; J3 -25..122 deg.
 *
 * Leg frame (all lengths in micrometres, so 69.5 mm is exact): origin at the hip joint, x along
 * the body axis pointing AWAY from the body centre (forward for front legs, backward for hind
 * legs), y outward (left for left legs, right for right legs), z up. In this frame the four legs
 * are the same mechanism (the hind legs are the front legs mirrored), so one solver serves all:
 *   J1 (rotator, about y): positive swings the foot toward +x of the leg frame;
 *   J2 (abductor, after J1, about the rotated x): positive moves the foot outward (+y);
 *   J3 (knee, after J2): positive folds the lower leg toward +x (front: elbow points back;
 *      hind: knee points forward).
 * FK, with f = J3 + knee_offset (fold of the lower leg against the upper leg):
 *   v  = (L2 sin f, 0, -(L1 + L2 cos f))                  leg vector before J2, J1
 *   v' = Rx(J2) v = (v_x, -v_z sin J2, v_z cos J2)
 *   p  = Ry(J1) v' = (v'_x cos J1 - v'_z sin J1, v'_y, v'_x sin J1 + v'_z cos J1)
 * The HAL joint angle J1 is forward-positive in the body frame for all legs: J1_hal = J1 for the
 * front legs and -J1 for the hind legs (mirror); J2, J3 keep their sign. kin_leg_to_hal() does it.
 */
#ifndef CMPACK_KIN_H
#define CMPACK_KIN_H

#include "fix/fix.h"

typedef struct {
    int32_t x_um;
    int32_t y_um;
    int32_t z_um;
} kin_vec_t;

typedef struct {
    int32_t upper_um;      /* hip to knee */
    int32_t lower_um;      /* knee to foot-ball centre */
    bam_t knee_offset_bam; /* fold of the lower leg at J3 = 0 */
    bam_t min_bam[3];      /* joint limits in the leg frame (J1 mirrored for hind legs) */
    bam_t max_bam[3];
    int32_t reach_margin_um; /* targets are kept this far inside full stretch */
} kin_leg_params_t;

typedef struct {
    bam_t j_bam[3]; /* J1, J2, J3 in the leg frame */
} kin_joints_t;

/* Result flags of kin_ik (a bit set), 0 = the target was reached as asked. */
typedef enum {
    KIN_OK = 0,
    KIN_CLAMPED_REACH = 1u << 0, /* farther than full stretch (or nearer than full fold): moved
                                    along the hip-foot line to the reachable shell */
    KIN_CLAMPED_SIDE = 1u << 1,  /* sideways offset larger than the leg plane allows */
    KIN_CLAMPED_JOINT = 1u << 2, /* a joint limit was hit; the angle was clamped */
    KIN_ERR_ARG = 1u << 7,       /* null pointer or bad parameters: outputs untouched */
} kin_status_t;

/* ERS-7 values for one leg; `hind` selects the hind-leg lower length and knee offset. */
void kin_default_leg(kin_leg_params_t *p, bool hind);

/* Checks a parameter set: positive lengths, lower < upper limits. */
bool kin_params_valid(const kin_leg_params_t *p);

/*
 * Inverse kinematics: foot-ball centre `foot` in the leg frame -> joint angles. Never produces
 * out-of-range angles: unreachable targets are clamped (flags say how) and `reached` (may be
 * NULL) receives the foot position the returned angles actually give (kin_fk of them).
 * Accuracy (tests/unit/test_kin.c against the double model tests/ref/ref_kin.c): for reachable
 * targets inside the limits, |fk(ik(p)) - p| <= KIN_IK_BOUND_UM; the error is the 1-bam output
 * resolution (1 bam = 96 urad, 13 um at the 135 mm stretched leg) plus atan2's 1-bam error.
 */
#define KIN_IK_BOUND_UM 25 /* measured worst 13.2 um over 2 x 10000 targets */
unsigned kin_ik(const kin_leg_params_t *p, const kin_vec_t *foot, kin_joints_t *out, kin_vec_t *reached);

/* Forward kinematics (formula above); |error| <= 3 um against double for any angles (measured 2.03). */
void kin_fk(const kin_leg_params_t *p, const kin_joints_t *j, kin_vec_t *foot);

/* Leg frame joints -> HAL joint angles (J1 forward-positive in the body frame for all legs). */
void kin_leg_to_hal(const kin_joints_t *j, bool hind, int32_t hal_bam[3]);

#endif /* CMPACK_KIN_H */
