/*
 * hal.h - the one boundary between the robot firmware and the world.
 *
 * The firmware (firmware/) never includes an OS header and never calls the platform except
 * through what is declared here. Two platforms implement it:
 *   hal/target/  the ERS-7 stub: static buffers, no OS, freestanding MIPS image;
 *   hal/host/    the host binding: the simulator (host_sim/) fills the frames, hands them to
 *                the robot through hal/host (hal_host_deliver_*) and applies the commands,
 *                eight robots in one process, one hal_t each.
 *
 * Direction of calls (Tekkotsu style, one codebase for robot and host):
 *   platform -> robot_on_camera(robot, frame, out)    30 Hz, one YUV frame + head angles
 *   platform -> robot_on_sensors(robot, frame, out)  125 Hz, accelerometer + joint angles
 *   platform -> robot_on_radio(robot, packet)         when a teammate's packet arrives
 *   platform -> robot_on_game(robot, packet, out)     when a game-controller packet arrives
 * and the robot answers through hal_commands_t `out` (walk, kick, head, leg joints, radio),
 * which the platform applies after the call. That answer is the robot's only way out: a team
 * packet leaves in out->radio, never by a call of its own; the one service the robot calls is
 * the clock. The firmware keeps no pointer into a frame after the call returns.
 *
 * This header sits alone in hal/include/, the only folder of hal/ on the firmware's include
 * path (Makefile FW_INC): the platforms' own headers are out of the firmware's reach.
 *
 * Units (DESIGN.md): mm, microseconds, binary angle units (65536 = one turn), mm/s^2.
 */
#ifndef HAL_H
#define HAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* ERS-7 camera, full-resolution layer (208 x 160 YUV at 30 fps). */
#define HAL_CAM_WIDTH 208
#define HAL_CAM_HEIGHT 160
#define HAL_CAM_PERIOD_US 33333
/* Sensor frames at 125 Hz (the report's 125 accelerometer samples per second). */
#define HAL_SENSOR_PERIOD_US 8000
/* Team radio: one packet per 125 ms (8 Hz, report section 3). */
#define HAL_RADIO_PERIOD_US 125000
#define HAL_RADIO_MAX_BYTES 256

typedef enum {
    HAL_OK = 0,
    HAL_ERR_ARG,      /* a null pointer or a value out of range */
    HAL_ERR_FULL,     /* a queue is full; nothing was changed */
    HAL_ERR_TOO_LONG, /* a packet longer than HAL_RADIO_MAX_BYTES */
} hal_status_t;

/* Leg joints, ERS-7 order: per leg rotator (J1), abductor (J2), knee (J3). */
typedef enum {
    HAL_LEG_LF = 0, /* left front */
    HAL_LEG_RF,
    HAL_LEG_LH, /* left hind */
    HAL_LEG_RH,
    HAL_LEG_COUNT
} hal_leg_t;
#define HAL_JOINTS_PER_LEG 3
#define HAL_LEG_JOINT_COUNT (HAL_LEG_COUNT * HAL_JOINTS_PER_LEG)

/* Head chain (DESIGN.md): neck tilt -75..0 deg, pan -88..88 deg, nod -15..45 deg. */
#define HAL_HEAD_PAN_MAX_BAM 16019 /* 88 deg (floor of 88 * 65536 / 360) */
typedef struct {
    int32_t tilt_bam;
    int32_t pan_bam;
    int32_t nod_bam;
} hal_head_t;

/* One camera frame. Planes are row-major, `stride` bytes apart; the firmware must not write
 * them. `head` holds the joint angles at exposure, `body_*` the body posture the walk engine
 * held at exposure (the camera model needs both). */
typedef struct {
    const uint8_t *y;
    const uint8_t *u;
    const uint8_t *v;
    uint16_t width;
    uint16_t height;
    uint16_t stride;
    uint32_t frame_index;
    int64_t t_us;
    hal_head_t head;
    int32_t body_height_mm; /* height of the body centre above the ground (vision/cam.h) */
    int32_t body_pitch_bam; /* body pitch, positive nose down */
} hal_camera_frame_t;

/* One sensor frame. Accelerometer axes egocentric: x forward, y left, z up; a robot at rest
 * reads about +9807 mm/s^2 on z. */
typedef struct {
    int64_t t_us;
    int32_t accel_mm_s2[3];
    int32_t leg_joint_bam[HAL_LEG_JOINT_COUNT];
    hal_head_t head;
    /* The motion system is executing a kick (the legs are not walking): the walk engine and its
     * odometry stand still until it ends, and the behaviour knows it is kicking. */
    bool kick_active;
} hal_sensor_frame_t;

/* Walk velocity in the egocentric frame. */
typedef struct {
    int32_t vx_mm_s;
    int32_t vy_mm_s;
    int32_t turn_bam_s; /* counter-clockwise positive */
} hal_walk_cmd_t;

/* The kick library (report section 6, Fig. 4(b)). */
typedef enum {
    HAL_KICK_NONE = 0,
    HAL_KICK_FORWARD,
    HAL_KICK_HEAD_RIGHT,
    HAL_KICK_HEAD_LEFT,
    HAL_KICK_HARD_HEAD_RIGHT,
    HAL_KICK_HARD_HEAD_LEFT,
    HAL_KICK_COUNT
} hal_kick_t;

typedef struct {
    uint16_t len;
    uint8_t data[HAL_RADIO_MAX_BYTES];
} hal_radio_packet_t;

/* The game controller (the league's referee box): the game state, whose kick-off, the score
 * and each robot's penalty, as a packet of bytes. On the robot it arrives over the wireless
 * network (UDP broadcast, several times a second); on the host the simulator's referee sends
 * it through hal/host (hal_host_deliver_game). The firmware decodes and checks it itself
 * (firmware/game/gc.h: the wire format); hal.h gives the vocabulary and the call:
 *   platform -> robot_on_game(robot, packet, out)    when a game-controller packet arrives
 * States and penalties as the league's game controller numbers them. */
typedef enum {
    HAL_GAME_INITIAL = 0, /* before a half: stand still */
    HAL_GAME_READY,       /* walk to the kick-off positions */
    HAL_GAME_SET,         /* stand still; the referee places robots not in legal positions */
    HAL_GAME_PLAYING,
    HAL_GAME_FINISHED, /* the half is over */
    HAL_GAME_STATE_COUNT
} hal_game_state_t;

typedef enum {
    HAL_PENALTY_NONE = 0,
    HAL_PENALTY_ILLEGAL_DEFENDER, /* a field player in its own goalie box */
    HAL_PENALTY_BALL_HOLDING,     /* holding the ball too long */
    HAL_PENALTY_PUSHING,          /* pushing another robot too long */
    HAL_PENALTY_LEAVING_FIELD,    /* the body left the field */
    HAL_PENALTY_COUNT
} hal_penalty_t;

#define HAL_GC_MAX_BYTES 64
typedef struct {
    uint16_t len;
    uint8_t data[HAL_GC_MAX_BYTES];
} hal_gc_packet_t;

/* What the robot answers to each call. `*_valid` flags say which parts were set this call; the
 * platform keeps the previous command for the parts not set. */
typedef struct {
    bool walk_valid;
    hal_walk_cmd_t walk;
    hal_kick_t kick; /* HAL_KICK_NONE: no kick requested */
    bool head_valid;
    hal_head_t head;
    bool legs_valid;
    int32_t leg_joint_bam[HAL_LEG_JOINT_COUNT];
    bool radio_valid;
    hal_radio_packet_t radio;
} hal_commands_t;

/* Platform services, implemented by hal/target/ and hal/host/. A hal_t is one robot's
 * connection to its world; its layout belongs to the platform. */
typedef struct hal hal_t;

/* Monotonic time in microseconds since the platform started. */
int64_t hal_clock_us(const hal_t *hal);

/* Clears a command struct to "nothing requested". */
static inline void hal_commands_clear(hal_commands_t *out)
{
    out->walk_valid = false;
    out->kick = HAL_KICK_NONE;
    out->head_valid = false;
    out->legs_valid = false;
    out->radio_valid = false;
    out->radio.len = 0;
}

#endif /* HAL_H */
