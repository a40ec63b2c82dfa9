/* gc.c - the game controller's packet; see gc.h. */
#include "game/gc.h"

#include <string.h>

static const uint8_t gc_header[4] = {'R', 'G', 'm', 'e'};

/* The checks both directions share: every value in range and the teams consistent. */
static bool gc_valid(const gc_data_t *d)
{
    if (d->state >= HAL_GAME_STATE_COUNT || d->kickoff_team > 1 || d->secs_remaining > GC_MAX_SECS_REMAINING) {
        return false;
    }
    if (d->teams[0].goal > 1 || d->teams[1].goal > 1 || d->teams[0].goal == d->teams[1].goal) {
        return false;
    }
    for (int t = 0; t < 2; t++) {
        if (d->teams[t].score > GC_MAX_SCORE) {
            return false;
        }
        for (int i = 0; i < FIELD_TEAM_SIZE; i++) {
            const gc_player_t *p = &d->teams[t].players[i];
            if (p->penalty >= HAL_PENALTY_COUNT || p->secs_left > GC_MAX_PENALTY_SECS ||
                (p->penalty == HAL_PENALTY_NONE && p->secs_left != 0)) {
                return false;
            }
        }
    }
    return true;
}

gc_status_t gc_encode(const gc_data_t *d, uint8_t *buf, size_t cap, size_t *len)
{
    if (d == NULL || buf == NULL || len == NULL || cap < GC_PACKET_BYTES) {
        return GC_ERR_ARG;
    }
    if (!gc_valid(d)) {
        return GC_ERR_RANGE;
    }
    memset(buf, 0, GC_PACKET_BYTES);
    memcpy(buf, gc_header, sizeof gc_header);
    buf[4] = GC_VERSION;
    buf[5] = FIELD_TEAM_SIZE;
    buf[6] = d->state;
    buf[7] = d->first_half ? 1u : 0u;
    buf[8] = d->kickoff_team;
    buf[10] = (uint8_t)(d->secs_remaining & 0xffu);
    buf[11] = (uint8_t)(d->secs_remaining >> 8);
    for (int k = 0; k < 4; k++) {
        buf[12 + k] = (uint8_t)(d->packet_number >> (8 * k));
    }
    for (int t = 0; t < 2; t++) {
        uint8_t *tb = buf + 16 + 12 * t;
        tb[0] = (uint8_t)t;
        tb[1] = d->teams[t].goal;
        tb[2] = d->teams[t].score;
        for (int i = 0; i < FIELD_TEAM_SIZE; i++) {
            tb[4 + 2 * i] = d->teams[t].players[i].penalty;
            tb[5 + 2 * i] = d->teams[t].players[i].secs_left;
        }
    }
    *len = GC_PACKET_BYTES;
    return GC_OK;
}

gc_status_t gc_decode(const uint8_t *buf, size_t len, gc_data_t *out)
{
    if (buf == NULL || out == NULL) {
        return GC_ERR_ARG;
    }
    if (len != GC_PACKET_BYTES) {
        return GC_ERR_LENGTH;
    }
    /* By hand: the firmware links nothing of libc but memcpy, memset and memmove. */
    for (size_t k = 0; k < sizeof gc_header; k++) {
        if (buf[k] != gc_header[k]) {
            return GC_ERR_HEADER;
        }
    }
    if (buf[4] != GC_VERSION || buf[5] != FIELD_TEAM_SIZE) {
        return GC_ERR_HEADER;
    }
    if (buf[7] > 1 || buf[9] != 0) {
        return GC_ERR_RANGE;
    }
    gc_data_t d;
    memset(&d, 0, sizeof d);
    d.state = buf[6];
    d.first_half = buf[7] == 1;
    d.kickoff_team = buf[8];
    d.secs_remaining = (uint16_t)(buf[10] | (uint16_t)(buf[11] << 8));
    d.packet_number = (uint32_t)buf[12] | (uint32_t)buf[13] << 8 | (uint32_t)buf[14] << 16 | (uint32_t)buf[15] << 24;
    for (int t = 0; t < 2; t++) {
        const uint8_t *tb = buf + 16 + 12 * t;
        if (tb[0] != t || tb[3] != 0) {
            return GC_ERR_RANGE;
        }
        d.teams[t].goal = tb[1];
        d.teams[t].score = tb[2];
        for (int i = 0; i < FIELD_TEAM_SIZE; i++) {
            d.teams[t].players[i].penalty = tb[4 + 2 * i];
            d.teams[t].players[i].secs_left = tb[5 + 2 * i];
        }
    }
    if (!gc_valid(&d)) {
        return GC_ERR_RANGE;
    }
    *out = d;
    return GC_OK;
}
