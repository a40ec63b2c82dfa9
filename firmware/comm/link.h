/*
 * link.h - the team link (report section 3): our world model's report to every teammate at
 * 8 Hz, and teammates' packets into our world model. The wire format is comm.h's team_msg.
 *
 * Needs:    the world model (wm_report to send, wm_merge_report for what arrives); the
 *           behaviour's intent (role, time to the ball, action, target) to send; the clock.
 * Provides: link_due (the 8 Hz schedule, staggered by player number so four teammates do not
 *           send at once), link_make_packet, link_on_packet (decode, validate, merge; drops
 *           counted by reason in link.comm.dropped[]); each teammate's last intent (mates[]).
 * Params:   comm_params_t (team, player number).
 *
 * The report is clamped to the wire's ranges on the way out (positions to COMM_POS_LIMIT_MM,
 * covariances positive definite below COMM_VAR_MAX_MM2, velocities, ages); times travel as ages
 * relative to the message's time, so a receiver places a sighting at t_us - age.
 */
#ifndef CMPACK_LINK_H
#define CMPACK_LINK_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "comm/comm.h"
#include "world/wm.h"

typedef struct {
    bool heard;
    int64_t t_us;         /* the time its last accepted packet was sent */
    comm_intent_t intent; /* global frame */
} link_mate_t;

typedef struct {
    comm_t comm;
    int64_t period_us;
    int64_t next_send_us;
    link_mate_t mates[FIELD_TEAM_SIZE + 1]; /* by player number */
} link_t;

comm_status_t link_init(link_t *link, const comm_params_t *params, int64_t period_us);
/* True when a packet is due at t_us; the schedule then moves one period on (after a gap, one
 * period from now: no burst). */
bool link_due(link_t *link, int64_t t_us);
/* Our packet: the world model's report and the behaviour's intent (NULL: none; ranges are
 * clamped to the wire's). */
comm_status_t link_make_packet(link_t *link, const wm_t *wm, const comm_intent_t *intent, int64_t now_us, uint8_t *buf,
                               size_t cap, size_t *len);
comm_status_t link_on_packet(link_t *link, wm_t *wm, const uint8_t *buf, size_t len, int64_t now_us);

#endif /* CMPACK_LINK_H */
