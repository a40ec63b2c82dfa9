/*
 * gc.h - the game controller's packet (wire format), decoded and checked by the robot.
 *
 * Modelled on the league's RoboCupGameControlData (header "RGme", version, state, first half,
 * kick-off team, seconds remaining, per team its colour, the goal it defends, the score and
 * per player the penalty and the seconds until it is lifted), with a packet number so that a
 * packet the network delivers late or twice is told from a new one. Little-endian, fixed
 * size, GC_PACKET_BYTES:
 *
 *   0  'R' 'G' 'm' 'e'
 *   4  u8  version (GC_VERSION)          5  u8  players per team (FIELD_TEAM_SIZE)
 *   6  u8  state (hal_game_state_t)      7  u8  first half (1) or second (0)
 *   8  u8  kick-off team (0 red, 1 blue) 9  u8  0 (reserved)
 *   10 u16 seconds remaining in the half
 *   12 u32 packet number (counts up from 1)
 *   16 team 0 (red), 28 team 1 (blue), 12 bytes each:
 *      u8 colour (0 red, 1 blue: the team's index), u8 goal it defends (0 cyan at -x,
 *      1 yellow at +x), u8 score, u8 0 (reserved), then per player 1..4:
 *      u8 penalty (hal_penalty_t), u8 seconds until unpenalised (0 without a penalty)
 *
 * gc_decode refuses a packet whole (a status, *out untouched) for a wrong length, header,
 * version or team size, a value out of range, both teams defending the same goal, a
 * reserved byte not 0, or a penalty time without a penalty.
 */
#ifndef CMPACK_GC_H
#define CMPACK_GC_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "field/field.h"
#include "hal.h"

#define GC_PACKET_BYTES 40
#define GC_VERSION 1
#define GC_MAX_SCORE 99
#define GC_MAX_SECS_REMAINING 3600
#define GC_MAX_PENALTY_SECS 120

typedef enum {
    GC_OK = 0,
    GC_ERR_ARG,    /* a null pointer, or a packet longer than the buffer given */
    GC_ERR_LENGTH, /* not GC_PACKET_BYTES long */
    GC_ERR_HEADER, /* not "RGme", or another version or team size */
    GC_ERR_RANGE,  /* a value out of range or inconsistent */
} gc_status_t;

typedef struct {
    uint8_t penalty;   /* hal_penalty_t */
    uint8_t secs_left; /* until the penalty is lifted */
} gc_player_t;

typedef struct {
    uint8_t goal; /* the goal it defends: 0 cyan (-x), 1 yellow (+x) */
    uint8_t score;
    gc_player_t players[FIELD_TEAM_SIZE]; /* [number - 1] */
} gc_team_t;

typedef struct {
    uint8_t state; /* hal_game_state_t */
    bool first_half;
    uint8_t kickoff_team; /* 0 red, 1 blue */
    uint16_t secs_remaining;
    uint32_t packet_number;
    gc_team_t teams[2]; /* [0] red, [1] blue */
} gc_data_t;

/* d into GC_PACKET_BYTES bytes at buf (cap at least that): GC_OK, or GC_ERR_ARG / GC_ERR_RANGE
 * (nothing written) for what gc_decode would refuse. */
gc_status_t gc_encode(const gc_data_t *d, uint8_t *buf, size_t cap, size_t *len);
gc_status_t gc_decode(const uint8_t *buf, size_t len, gc_data_t *out);

#endif /* CMPACK_GC_H */
