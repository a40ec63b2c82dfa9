/*
 * phys.h - the simulator's 2-D rigid-body world (top-down, no gravity) behind a C interface.
 * Implemented over Box2D 2.4.1 in phys_box2d.cc; nothing else in host_sim/ sees Box2D.
 *
 * Units at this interface: mm, mm/s, radians, rad/s, seconds (Box2D works in metres inside).
 * Bodies: static wall chains, one ball (circle, rolling resistance as a constant deceleration,
 * restitution), robots (body box + head circle) that track a commanded egocentric velocity
 * within acceleration limits, so robots push and block each other and slip against walls.
 */
#ifndef HOST_SIM_PHYS_H
#define HOST_SIM_PHYS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define PHYS_MAX_ROBOTS 16

typedef struct phys phys_t;

typedef struct {
    double x_mm, y_mm, heading_rad; /* heading: CCW from +x */
    double vx_mm_s, vy_mm_s;        /* world frame */
    double omega_rad_s;
} phys_pose_t;

typedef struct {
    double radius_mm;
    double mass_kg;
    double restitution; /* against walls and robots */
    double friction;
    double roll_decel_mm_s2; /* rolling resistance: constant deceleration until rest */
} phys_ball_params_t;

typedef struct {
    double half_length_mm, half_width_mm; /* body + legs footprint, centred on the body */
    double head_x_mm, head_radius_mm;     /* head circle ahead of the body centre */
    double mass_kg;
    double max_accel_mm_s2;  /* the walk's acceleration limit (linear) */
    double max_alpha_rad_s2; /* angular acceleration limit */
    double friction;
} phys_robot_params_t;

/* Contact counters per robot (begin events). */
typedef struct {
    uint32_t robot_contacts;
    uint32_t wall_contacts;
    uint32_t ball_contacts;
} phys_contacts_t;

phys_t *phys_create(void);
void phys_destroy(phys_t *p);

/* A closed one-sided wall chain. Wind it clockwise (seen from +z) to keep bodies inside. */
bool phys_add_wall_loop(phys_t *p, const double *xy_mm, size_t n, double restitution);
bool phys_set_ball(phys_t *p, const phys_ball_params_t *bp, double x_mm, double y_mm);
/* Returns the robot index or -1. */
int phys_add_robot(phys_t *p, const phys_robot_params_t *rp, double x_mm, double y_mm, double heading_rad);

/* The commanded egocentric velocity the robot's legs try to reach (x forward, y left). */
void phys_robot_command(phys_t *p, int robot, double vx_mm_s, double vy_mm_s, double omega_rad_s);

void phys_step(phys_t *p, double dt_s);

void phys_robot_pose(const phys_t *p, int robot, phys_pose_t *out);
void phys_ball_pose(const phys_t *p, phys_pose_t *out);
void phys_ball_set(phys_t *p, double x_mm, double y_mm, double vx_mm_s, double vy_mm_s);
void phys_robot_set(phys_t *p, int robot, double x_mm, double y_mm, double heading_rad);
void phys_robot_contacts(const phys_t *p, int robot, phys_contacts_t *out);

/* The discrete stopping distance of the ball for launch speed v0 (mm/s) at time step dt (s):
 * what phys_step's rolling resistance does, in closed form; used to invert for kicks. */
double phys_ball_stop_distance_mm(const phys_t *p, double v0_mm_s, double dt_s);

#ifdef __cplusplus
}
#endif
#endif /* HOST_SIM_PHYS_H */
