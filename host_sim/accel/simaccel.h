/*
 * simaccel.h - physical model of the ERS-7 body on its legs, producing the 3-axis accelerometer
 * at 125 Hz for state and surface detection (team report section 4). Host-only (double).
 *
 * Model (all SI inside; the output is int32 mm/s^2 like hal_sensor_frame_t.accel_mm_s2):
 *   - A rigid body (1.4 kg, box inertia of 0.26 x 0.12 x 0.10 m) with four point feet of 0.05 kg;
 *     roll, pitch, yaw treated as small-angle Euler angles (roll and pitch stay a few degrees).
 *   - Each foot is pulled to the walk engine's commanded position by a servo spring-damper
 *     (3D, stiffness k_leg), the reaction acting on the body at the hip (+-65 mm, +-62.5 mm).
 *   - Ground contact per foot: normal spring-damper (surface stiffness, damping), tangential
 *     spring-damper anchored at touchdown with a Coulomb limit mu * N (the foot slips when the
 *     legs push harder than friction allows). The ground height under a foot is the surface's
 *     texture: spatially seeded value noise (amplitude, wavelength), fixed in the world.
 *   - Gait: trot (diagonal pairs half a period apart) at the walk's period, stance lean forward
 *     (front legs shorter: nose down), foot lift in swing; step impacts arise when a swing foot
 *     strikes the ground (foot mass against the surface spring-damper).
 *   - Situations as physical constraints: PLAYING (nothing), WALL (a rigid wall touching the
 *     body's front, spring-damper with friction along it), HOOKED (a second 1.6 kg robot
 *     coupled at our front by a spring-damper, driving itself in a slowly varying direction).
 *   - Optional external body force each step (from the top-down Box2D world).
 *   - Integration: semi-implicit Euler at 4 kHz (the foot-on-cement contact needs it: its
 *     natural frequency is about 1.7 krad/s); the accelerometer is the specific force at the
 *     body centre in body axes (x forward, y left, z up; +9807 mm/s^2 on z at rest), averaged over
 *     each 8 ms sensor period (the sensor's low-pass), plus Gaussian noise, quantised and
 *     clipped to the sensor range.
 * The label (surface, situation) only selects physical parameters and constraints.
 */
#ifndef CMPACK_SIMACCEL_H
#define CMPACK_SIMACCEL_H

#include <stdbool.h>
#include <stdint.h>

#include "hal.h"

typedef enum { SIMACCEL_CEMENT = 0, SIMACCEL_FIELD, SIMACCEL_CARPET, SIMACCEL_SURFACE_COUNT } simaccel_surface_id_t;
typedef enum { SIMACCEL_PLAYING = 0, SIMACCEL_HOOKED, SIMACCEL_WALL, SIMACCEL_SITUATION_COUNT } simaccel_situation_t;

typedef struct {
    const char *name;
    double k_n_m;        /* normal stiffness under one foot, N/m */
    double c_ns_m;       /* normal damping, N s/m */
    double kt_n_m;       /* tangential stiffness (pile shear / pad), N/m */
    double ct_ns_m;      /* tangential damping, N s/m */
    double mu;           /* Coulomb friction foot-surface */
    double texture_m;    /* height variation amplitude, m */
    double wavelength_m; /* texture correlation length, m */
} simaccel_surface_t;

extern const simaccel_surface_t simaccel_surfaces[SIMACCEL_SURFACE_COUNT];

typedef struct {
    simaccel_surface_t surface;
    simaccel_situation_t situation;
    uint64_t seed;
    double period_s;  /* gait period (trot), s */
    double duty;      /* stance fraction of each foot */
    double lift_m;    /* swing foot lift */
    double lean_m;    /* front legs shorter by this much than the rear: nose-down stance */
    double k_leg_n_m; /* servo stiffness at the foot */
    double c_leg_ns_m;
    double noise_mm_s2; /* sensor noise, standard deviation */
    double lsb_mm_s2;   /* quantisation step */
    double range_mm_s2; /* sensor clips at +- this */
} simaccel_params_t;

typedef struct {
    hal_walk_cmd_t walk;
    bool kick; /* true while a kick motion runs (all feet down, lunge) */
} simaccel_cmd_t;

typedef struct {
    double p[3], v[3], ang[3], w[3]; /* body: position, velocity (world); roll, pitch, yaw; rates */
    double fp[4][3], fv[4][3];       /* feet */
    double anchor[4][2];
    bool contact[4];
    double cmd_prev[4][3];
    bool have_prev;
    double phase;  /* gait phase in [0, 1) */
    double kick_t; /* time into the current kick, < 0 when none */
    double t_s;
    /* wall: n . q <= d for the body's front points */
    double wall_n[2], wall_d, wall_free_s;
    /* The wall's normal (into the wall) relative to the heading when the world knows it (the
     * field simulator's geometry); otherwise each wall is drawn within +-40 deg of the heading. */
    double wall_rel_rad;
    bool wall_rel_known;
    /* hooked: the other robot */
    double q2[2], v2[2], drive_dir, drive_rate;
    double acc_sum[3];
    int acc_n;
    uint64_t rng;
    simaccel_params_t par;
    double ext_f[3];
    /* Lattice values of the texture cell under each foot (cell i, j): a foot stays in one
     * cell for tens of substeps, so the four hashes are recomputed only when it leaves. */
    int64_t cell_i[4], cell_j[4];
    double cell_h[4][4];
    bool cell_valid[4];
    double inv_wavelength, inv_stance, inv_swing, inv_kt; /* of par: products instead of divisions */
} simaccel_t;

void simaccel_params_default(simaccel_params_t *p, simaccel_surface_id_t surface, simaccel_situation_t situation,
                             uint64_t seed);
void simaccel_init(simaccel_t *s, const simaccel_params_t *p);
/* Advances one sensor period (8 ms, 32 steps) under `cmd`, with an optional external force on
 * the body (world frame, N; NULL = none), and writes the accelerometer sample (mm/s^2). */
void simaccel_step(simaccel_t *s, const simaccel_cmd_t *cmd, const double ext_force_n[3], int32_t accel_mm_s2[3]);

/* A command source for experiments: marching in place (march = true) or an attacker's mix of
 * walking, turning and kicks, the same for every situation. Seeded, deterministic. */
typedef struct {
    uint64_t rng;
    bool march;
    double next_change_s, t_s, kick_left_s;
    simaccel_cmd_t cmd;
} simaccel_cmdgen_t;

void simaccel_cmdgen_init(simaccel_cmdgen_t *g, bool march, uint64_t seed);
const simaccel_cmd_t *simaccel_cmdgen_next(simaccel_cmdgen_t *g, double dt_s);

#endif
