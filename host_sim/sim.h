/*
 * sim.h - the simulated game: Box2D world (phys.h), eight robots each running the real
 * firmware (robot_t) through its own hal_t, the synthetic cameras (render.h), kicks drawn from
 * hidden per-kick distributions, goals and score, statistics.
 *
 * Time: a fixed physics step (sim_params_t.dt_us, default 1 ms); sensor frames every 8 ms,
 * camera frames every 33333 us (on the first step at or after each due time). Everything
 * random comes from seeded streams, so one scenario and seed give one run, byte for byte.
 *
 * Radio (sim_radio_t): each packet a robot queues goes to each teammate (never the other
 * team, never back to the sender) as its own copy: lost with probability `loss`, else
 * delivered delay_ms later (on the first step at or after that time), and with probability
 * `duplicate` a second copy one step after the first. Draws come from their own stream in
 * a fixed order (sender, then teammate by index), so the channel is deterministic.
 *
 * Camera faults (sim_params_t.cam_fault, one sim_cam_fault_t per robot): at each camera frame a robot's
 * frame is dropped with probability `drop` (the firmware gets no camera call; its frame index
 * still advances, so the gap shows) or frozen with probability `freeze` (the firmware gets the
 * previous picture again, stale, with the new time and index). Draws come from their own
 * stream, robot by robot, and only for a robot whose rates are not both 0: off by default,
 * and a game without faults is the game it was.
 *
 * Accelerometer: host_sim/accel's physical body model (simaccel) per robot, driven by the
 * limited walk command (and kicks); its situation follows the Box2D contacts of the body:
 * the head or the front of the body touching the wall -> WALL (pushing), touching another
 * robot -> HOOKED, neither for SIM_CONTACT_HOLD_S -> PLAYING (sim_robot_t.situation).
 */
#ifndef HOST_SIM_SIM_H
#define HOST_SIM_SIM_H

#include <stdbool.h>
#include <stdint.h>

#include "field/field.h"
#include "fix/fix.h"
#include "hal.h"
#include "host/hal_host.h"
#include "phys.h"
#include "accel/simaccel.h"
#include "camerr.h"
#include "referee.h"
#include "render.h"
#include "robot.h"
#include "simpool.h"

#define SIM_MAX_ROBOTS 8
#define SIM_TEAMS 2
#define SIM_RADIO_QUEUE 512     /* packets in flight; more are dropped (sim_t.radio_overflow) */
#define SIM_CONTACT_MM 15.0     /* a gap this small counts as touching */
#define SIM_CONTACT_HOLD_S 0.25 /* the situation stays this long after the contact ends */
/* The recent past, kept for the pictures (draw.h) and nothing else: the ball's true position
 * every SIM_TRAIL_US for the last SIM_TRAIL_N samples (4 s), and the last SIM_KICKS_KEPT kicks. */
#define SIM_TRAIL_N 40
#define SIM_TRAIL_US 100000
#define SIM_KICKS_KEPT 8

typedef struct {
    double loss;      /* probability a copy is lost, 0..1 */
    double delay_ms;  /* latency of every copy */
    double duplicate; /* probability a delivered copy arrives twice */
} sim_radio_t;

typedef struct {
    int64_t due_us;
    uint8_t to;
    hal_radio_packet_t pkt;
} sim_packet_t;

/* One kick's hidden effect: mean and spread of the ball's direction relative to the robot's
 * heading (degrees, report convention: positive to the robot's RIGHT, Fig. 4(b)) and of the
 * distance to where the ball stops; and the zone (robot frame, mm, x forward, y left) the
 * ball must be in for the kick to touch it. */
typedef struct {
    double angle_deg, angle_sigma_deg;
    double dist_mm, dist_sigma_mm;
    double zone_x0, zone_x1, zone_y0, zone_y1;
    double duration_s; /* the robot stands while kicking */
} sim_kick_t;

typedef struct {
    double fwd_mm_s, back_mm_s, side_mm_s, turn_deg_s; /* speed limits */
    double accel_mm_s2, alpha_deg_s2;                  /* acceleration limits */
    double head_deg_s;                                 /* joint speed of the head */
    double body_h_mm, pitch_deg;                       /* walk posture for the camera */
} sim_walk_t;

typedef struct {
    double drop;   /* probability a camera frame never reaches the firmware, 0..1 */
    double freeze; /* probability it repeats the previous picture, 0..1; drop + freeze <= 1 */
} sim_cam_fault_t;

/* Faults a scenario injects (faults: in the YAML), each in a test of its own
 * (tests/sim/test_faults.c): robot `robot` (index in robots:) from from_s to to_s (game time;
 * to_s 0: for good)
 *   restart       its firmware restarts at from_s: robot_init again, every state lost;
 *   camera_drop   no camera frame reaches its firmware;
 *   camera_freeze every frame repeats the last picture taken before from_s;
 *   radio_out     its wireless is down: no team packets out or in, no game-controller packets;
 *   stop          its firmware stops (no calls, legs still) and the body stays where it is. */
#define SIM_MAX_FAULTS 16
typedef enum {
    SIM_FAULT_RESTART = 0,
    SIM_FAULT_CAM_DROP,
    SIM_FAULT_CAM_FREEZE,
    SIM_FAULT_RADIO_OUT,
    SIM_FAULT_STOP,
    SIM_FAULT_KINDS
} sim_fault_kind_t;

typedef struct {
    int robot;
    sim_fault_kind_t kind;
    double from_s, to_s;
} sim_fault_t;

typedef struct {
    uint8_t team;   /* ROBOT_TEAM_RED / ROBOT_TEAM_BLUE */
    uint8_t number; /* 1..4, 1 = goalie */
    double x_mm, y_mm, heading_deg;
} sim_start_t;

typedef struct {
    uint64_t seed;
    double duration_s;
    int64_t dt_us;
    const field_t *field;
    int robot_count;
    sim_start_t start[SIM_MAX_ROBOTS];
    sim_cam_fault_t cam_fault[SIM_MAX_ROBOTS]; /* per robot, default none */
    double ball_x_mm, ball_y_mm;
    sim_walk_t walk;
    phys_ball_params_t ball;
    phys_robot_params_t body;
    sim_kick_t kicks[HAL_KICK_COUNT];
    render_params_t cam;
    camerr_params_t camerr;     /* the camera as a robot has it (camerr.h); default all off */
    bool render;                /* cameras on (off for physics-only tests) */
    int red_attacks_x;          /* +1: red attacks the +x (yellow) goal; -1: the cyan one */
    const uint8_t *color_table; /* table file bytes every robot's vision loads (NULL: blind) */
    size_t color_table_len;
    sim_radio_t radio;
    bool accel_model;                   /* simaccel (default); false: gravity + Box2D body acceleration */
    int32_t robot_max_fwd_mm_s;         /* the gait's forward speed for the firmware (0: its default) */
    bool all_chase[2];                  /* per team (red, blue): no team play, every field player chases */
    bool potential[2];                  /* per team: supporters by potential fields, not constraints */
    robot_kick_select_t kick_select[2]; /* per team: the field players' kick choice (robot.h) */
    int threads;                        /* threads for the robots' tasks (simpool.h), 1..SIMPOOL_MAX_THREADS;
                               the game is the same, byte for byte, for any number */
    const uint8_t *kick_lib;            /* the kick library file every robot loads (NULL: its built-in);
                               the defaults hold data/kicks/kicks.txt as compiled in */
    size_t kick_lib_len;
    klab_mode_t lab_mode; /* the kick lab (tools/kicklab): every robot runs this procedure */
    hal_kick_t lab_kick;
    int lab_trials;       /* the scenario's trials per kick and procedure (lab.trials) */
    ref_params_t referee; /* the referee (referee.h); off: the ball back on the spot after a goal */
    int fault_count;
    sim_fault_t faults[SIM_MAX_FAULTS];
} sim_params_t;

typedef struct {
    double distance_mm;
    uint32_t kicks_requested, kicks_made;
    uint32_t robot_collisions, wall_collisions;
    uint32_t radio_sent, radio_lost, radio_delivered, radio_duplicated;
    uint32_t wall_frames, hooked_frames; /* sensor frames spent in each situation */
    uint32_t cam_dropped, cam_frozen;    /* camera faults (sim_cam_fault_t) */
    uint32_t radio_refused;              /* packets the HAL or the firmware refused */
    uint32_t cam_off;                    /* camera frames not taken: off the field or stopped */
    uint32_t restarts;                   /* firmware restarts (faults) */
    uint32_t game_refused;               /* game-controller packets the firmware refused */
} sim_stats_t;

typedef struct {
    int64_t t_us;
    int robot;
    hal_kick_t kick;
    double from_x, from_y; /* ball position at the kick */
    double angle_rad;      /* drawn direction, world frame, CCW */
    double dist_mm;        /* drawn distance */
    double stop_x, stop_y; /* where the ball must stop (open field) */
} sim_kick_event_t;

typedef struct sim_robot {
    hal_t hal;
    robot_t fw;
    int body; /* phys index */
    uint8_t team, number;
    hal_walk_cmd_t walk; /* last walk command (limited) */
    hal_head_t head_target;
    double head[3];      /* current tilt, pan, nod (rad) */
    double head_rate[3]; /* rad/s */
    int64_t kick_until_us;
    double odo[3]; /* pose integrated from the robot's own commands (x, y, th) */
    double last_x, last_y;
    double last_v[2]; /* for the accelerometer: world velocity at the last sensor frame */
    sim_stats_t stats;
    bool scripted; /* tests drive the robot directly, bypassing the firmware */
    hal_walk_cmd_t script_walk;
    hal_kick_t script_kick;
    bool radio_silent; /* tests: its packets never leave it (a broken radio); it still hears */
    uint32_t frame_index;
    robot_params_t rp;      /* its firmware's parameters (a restart uses them again) */
    bool stopped;           /* a stop fault: its firmware is never called again */
    simaccel_t accel;       /* the accelerometer's physical model */
    int32_t accel_mm_s2[3]; /* its last sample as the firmware got it (for checks) */
    simaccel_situation_t situation;
    double contact_free_s; /* time since the last wall / robot contact */
    camerr_robot_t cerr;   /* its camera's and head joints' errors (camerr.h) */
    /* The body's tilt under its last fresh picture less the nominal stance (pitch, roll; rad): the
     * truth that the firmware's tilt estimate (vision/tilt.h) is checked against (tools/locgame). */
    double cam_tilt_true_rad[2];
    /* Its last camera task's wall-clock seconds: the next batch starts the dearest tasks first. */
    double cam_task_s;
} sim_robot_t;

typedef struct telem telem_t;

/* One camera's picture of a camera frame, rendered by whichever thread takes it: its inputs,
 * fixed before the renders start (render_frame is a function of them alone). */
typedef struct {
    int robot;
    simcam_pose_t cam;
    double rate[2];
    uint64_t noise_seed;
} sim_cam_job_t;

/* One robot's part of a camera frame on the pool: its picture (job >= 0: cam_jobs[job]), then
 * its firmware's camera call on it (a frozen frame: the previous picture); the answer is
 * applied afterwards on the simulator's thread, in robot order. A firmware reads and writes
 * only its own robot_t and hal_t, so which thread runs it changes nothing. */
typedef struct {
    int robot, job;
    bool fw;               /* the firmware is called (not scripted) */
    simcam_body_t body;    /* the camera's body pose, taken before the batch */
    hal_commands_t out;    /* the firmware's answer */
    hal_status_t st;       /* hal_host_deliver_camera's status */
    double render_s, fw_s; /* the task's own wall-clock seconds, by part */
} sim_cam_task_t;

/* One robot's part of a sensor step on the pool: its contact situation, its accelerometer
 * model's step and its firmware's sensor call, all of its own state (the poses are the step's
 * cache); the answer is applied afterwards on the simulator's thread, in robot order. */
typedef struct {
    hal_commands_t out;
    hal_status_t st;
    bool fw;              /* the firmware was called */
    double accel_s, fw_s; /* the task's own wall-clock seconds, by part */
} sim_sensor_task_t;

typedef struct sim {
    sim_params_t p;
    phys_t *phys;
    render_t *render;
    render_image_t *images; /* one per robot (when rendering) */
    render_scene_t scene;
    sim_robot_t robots[SIM_MAX_ROBOTS];
    int64_t t_us;
    int64_t next_sensor_us, next_cam_us;
    uint32_t cam_frames;
    fix_rng_t kick_rng;
    int score[SIM_TEAMS];
    sim_kick_event_t last_kick;
    uint32_t kick_events;
    sim_kick_event_t kicks[SIM_KICKS_KEPT]; /* kick k (counted from 0) at kicks[k % SIM_KICKS_KEPT] */
    double trail_xy[SIM_TRAIL_N][2];        /* sample k at trail_xy[k % SIM_TRAIL_N] */
    uint32_t trail_n;                       /* samples since the last kick-off (a goal restarts it) */
    telem_t *telem;                         /* may be NULL */
    /* Wall-clock seconds by part, for the summary's account of where the time goes. */
    double render_s; /* rendering the cameras (summed over the threads) */
    double fw_s;     /* in the firmware (camera and sensor callbacks, radio; summed over the threads) */
    double accel_s;  /* the accelerometer's body model */
    double phys_s;   /* Box2D */
    fix_rng_t radio_rng;
    fix_rng_t cam_fault_rng; /* camera faults' own stream (drawn only when a fault is on) */
    sim_packet_t radio_q[SIM_RADIO_QUEUE];
    uint32_t radio_n;
    uint32_t radio_overflow;
    double wall_xy[2 * FIELD_MAX_OUTLINE]; /* the wall outline, for contact tests */
    size_t wall_n;
    ref_t ref;                       /* the referee (p.referee.on) */
    bool fault_done[SIM_MAX_FAULTS]; /* one-off faults (restart, stop) taken */
    struct simpool *pool;            /* the threads (when rendering; without, all on this one) */
    sim_cam_job_t cam_jobs[SIM_MAX_ROBOTS];
    int cam_njobs;
    sim_cam_task_t cam_tasks[SIM_MAX_ROBOTS];
    /* The pool's job j is cam_tasks[cam_order[j]]; cam_job_of is its inverse. */
    int cam_order[SIM_MAX_ROBOTS], cam_job_of[SIM_MAX_ROBOTS];
    sim_sensor_task_t sensor_tasks[SIM_MAX_ROBOTS];
} sim_t;

/* What no scenario sets: the 2004 field to check positions against, the ERS-7 body, the
 * accelerometer model on; everything else zero. */
void sim_base_params(sim_params_t *p);
/* The defaults: the base and host_sim/scenarios/default.yaml as compiled in (scenario.h):
 * 2004 field, 4 against 4 at kick-off, Fig. 4(b) kicks, the game `make sim` plays. */
void sim_default_params(sim_params_t *p);

/* Returns 0 or -1 (bad parameters, out of memory); the message names what is wrong. */
int sim_init(sim_t *s, const sim_params_t *p, char *err, size_t err_len);
void sim_free(sim_t *s);

/* One physics step (dt_us), with whatever sensor/camera/radio events fall due. */
void sim_step(sim_t *s);

/* True pose of robot i and of the ball. */
void sim_robot_pose(const sim_t *s, int i, phys_pose_t *out);
void sim_ball(const sim_t *s, phys_pose_t *out);

/* Tests: drive robot i directly (walk command and kick requests), bypassing its firmware. */
void sim_script(sim_t *s, int i, const hal_walk_cmd_t *walk, hal_kick_t kick);
void sim_place_robot(sim_t *s, int i, double x_mm, double y_mm, double heading_rad);
void sim_place_ball(sim_t *s, double x_mm, double y_mm, double vx_mm_s, double vy_mm_s);

/* Fault `kind` is on for robot i now (faults.c). */
bool sim_fault_on(const sim_t *s, int i, sim_fault_kind_t kind);
/* The one-off faults due now (restart, stop); called at the start of each step. */
void sim_faults_step(sim_t *s);
/* Applies a firmware answer outside the frame calls (the referee's packets): walk and kick. */
void sim_apply(sim_t *s, int i, const hal_commands_t *out);
/* The sign of the end team t attacks: +1 the +x (yellow) goal. */
int sim_attack_sign(const sim_t *s, int team);

/* Degrees <-> binary angle units. */
int32_t sim_deg_to_bam(double deg);
double sim_bam_to_rad(int32_t bam);
/* An angle in radians into [-pi, pi]. */
double sim_wrap_pi(double a);

/* Reads a whole file (at most cap bytes) into buf: the byte count, 0 when it cannot be read.
 * The one loader of colour tables and other data files for the CLI, the checks and the tests. */
size_t sim_read_file(const char *path, uint8_t *buf, size_t cap);

/* Reads the colour table at path into buf (cap bytes) and checks it as the firmware will
 * (seg_table_load). 0 with its length in *len, or -1 with "PATH: reason" in err: missing,
 * larger than cap, or refused (magic, version, dimensions, size, CRC, a cell). */
int sim_load_table(const char *path, uint8_t *buf, size_t cap, size_t *len, char *err, size_t err_len);

/* The same for a kick library file (motion/klib.h): 0 with *len, or -1 with "PATH: reason". */
int sim_load_kick_lib(const char *path, uint8_t *buf, size_t cap, size_t *len, char *err, size_t err_len);

#endif /* HOST_SIM_SIM_H */
