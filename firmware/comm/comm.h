/*
 * comm.h - the team message (report section 3: own pose, best ball, 3 newest opponent
 * sightings, to every teammate at 8 Hz), encoded with the LCM type team_msg.lcm.
 *
 * The sender's intent travels too (issue 20): its role, its time to the ball, what it is about
 * to do and where it is going, so teammates agree on who attacks.
 *
 * Needs:    own team and number (params); the packet bytes and the receiver's clock.
 * Provides: comm_encode (fills team, sender, seq; checks ranges), comm_decode (validates and
 *           returns the message or drops it with a reason, counted in comm_t.dropped[]).
 * Params:   comm_params_t (team 0/1, number 1..FIELD_TEAM_SIZE).
 *
 * A packet is dropped (and nothing else changes but the counter) when it is
 *   COMM_DROP_LENGTH       shorter or longer than one encoded team_msg (truncated, trailing bytes)
 *   COMM_DROP_FINGERPRINT  another LCM type (or a different version of this one)
 *   COMM_DROP_TEAM         from the other team
 *   COMM_DROP_SENDER       sender number outside 1..FIELD_TEAM_SIZE
 *   COMM_DROP_ECHO         our own packet coming back
 *   COMM_DROP_RANGE        a value outside its range (positions beyond COMM_POS_LIMIT_MM,
 *                          covariances not positive definite or above COMM_VAR_MAX_MM2,
 *                          flags not 0/1, counts above 3, ages out of range, a role or
 *                          action unknown, a time to the ball above COMM_TTB_MAX_MS)
 *   COMM_DROP_TIME         |t_us - now_us| > COMM_MAX_SKEW_US (clocks are game-synchronised:
 *                          the simulator shares one clock; on the field the game controller)
 *   COMM_DROP_STALE        not newer than the last accepted packet of that sender (a
 *                          duplicate or a reordered older packet).
 */
#ifndef CMPACK_COMM_H
#define CMPACK_COMM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "field/field.h"
#include "fix/fix.h"

#define COMM_OPP_COUNT 3
#define COMM_MAX_SKEW_US 2000000
#define COMM_POS_LIMIT_MM 5000     /* field 4.2 x 2.7 m: generous for global x, y */
#define COMM_VAR_MAX_MM2 (1 << 26) /* (8.2 m)^2 */
#define COMM_VAR_HEADING_MAX_BAM2 (1 << 30)
#define COMM_VEL_LIMIT_MM_S 10000
#define COMM_BALL_AGE_MAX_MS 60000
#define COMM_OPP_AGE_MAX_MS 4000
#define COMM_TTB_MAX_MS 30000 /* "cannot reach it": unknown ball, or far too far */
#define COMM_MAX_BYTES 128    /* one encoded team_msg is COMM_MSG_BYTES <= this */

typedef enum {
    COMM_OK = 0,
    COMM_ERR_ARG, /* null pointer, bad parameter, value out of range on encode, short buffer */
    COMM_DROP_LENGTH,
    COMM_DROP_FINGERPRINT,
    COMM_DROP_TEAM,
    COMM_DROP_SENDER,
    COMM_DROP_ECHO,
    COMM_DROP_RANGE,
    COMM_DROP_TIME,
    COMM_DROP_STALE,
    COMM_STATUS_COUNT
} comm_status_t;

typedef struct {
    int32_t x_mm, y_mm;
    bam_t heading_bam;
    int32_t var_xx_mm2, var_xy_mm2, var_yy_mm2;
    int32_t var_heading_bam2;
} comm_pose_t;

typedef struct {
    bool valid;
    int32_t x_mm, y_mm;
    int32_t vx_mm_s, vy_mm_s;
    int32_t var_xx_mm2, var_xy_mm2, var_yy_mm2;
    int32_t age_ms;
} comm_ball_t;

typedef struct {
    int32_t x_mm, y_mm;
    int32_t age_ms;
} comm_opp_t;

/* Roles on the wire (the behaviour's bhv_role_t has the same numbers, checked there). */
typedef enum {
    COMM_ROLE_GOALIE = 0,
    COMM_ROLE_FIELD, /* a field player of the all-chase team: no role play */
    COMM_ROLE_ATTACKER,
    COMM_ROLE_SUPPORTER,
    COMM_ROLE_DEFENDER,
    COMM_ROLE_COUNT
} comm_role_t;

typedef enum {
    COMM_ACTION_NONE = 0,
    COMM_ACTION_GO_TO_BALL, /* chasing it, kicking it */
    COMM_ACTION_POSITION,   /* walking to (or holding) target */
    COMM_ACTION_SEARCH,
    COMM_ACTION_BACKOFF,
    COMM_ACTION_COUNT
} comm_action_t;

typedef struct {
    uint8_t role;                     /* comm_role_t */
    uint8_t action;                   /* comm_action_t */
    int32_t ttb_ms;                   /* 0..COMM_TTB_MAX_MS */
    int32_t target_x_mm, target_y_mm; /* global */
} comm_intent_t;

typedef struct {
    uint8_t team;
    uint8_t sender;
    uint32_t seq;
    int64_t t_us;
    comm_pose_t pose;
    comm_ball_t ball;
    uint8_t opp_count;
    comm_opp_t opp[COMM_OPP_COUNT]; /* newest first */
    comm_intent_t intent;
} comm_msg_t;

typedef struct {
    uint8_t team;   /* 0 red, 1 blue */
    uint8_t number; /* 1..FIELD_TEAM_SIZE */
} comm_params_t;

typedef struct {
    comm_params_t params;
    uint32_t next_seq;
    bool heard[FIELD_TEAM_SIZE + 1];
    int64_t last_t_us[FIELD_TEAM_SIZE + 1];
    uint32_t sent;
    uint32_t received;
    uint32_t dropped[COMM_STATUS_COUNT]; /* indexed by the COMM_DROP_* reason */
} comm_t;

comm_status_t comm_init(comm_t *comm, const comm_params_t *params);

/* The fixed size of one encoded message. */
size_t comm_msg_bytes(void);

/* Encodes msg (its team, sender and seq are replaced by ours) into buf[0..cap). */
comm_status_t comm_encode(comm_t *comm, const comm_msg_t *msg, uint8_t *buf, size_t cap, size_t *len);

/* Decodes and validates; COMM_OK fills *out and marks the sender heard. Otherwise *out is
 * zeroed, the reason is returned and counted. */
comm_status_t comm_decode(comm_t *comm, const uint8_t *buf, size_t len, int64_t now_us, comm_msg_t *out);

/* The range check comm_decode applies (team/sender excluded), for encoders and tests. */
bool comm_msg_in_range(const comm_msg_t *msg);

#endif /* CMPACK_COMM_H */
