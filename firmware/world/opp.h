/*
 * opp.h - opponent robot sightings (report section 3.3).
 *
 * Needs:    sightings (global position, time, who saw it: own vision or a teammate's message).
 * Provides: every sighting of the last OPP_KEEP_US inside a query rectangle; the newest own
 *           sightings for the team message.
 * Params:   none (the 4 s horizon is the report's; capacity is compile-time).
 *
 * "Each visual observation of an opponent robot is stored for a maximum of 4 seconds"; the
 * teammates' sightings join the same set and age the same way. Full store: the oldest
 * sighting (smallest t_us) goes, which may be the newcomer itself if it is older than all.
 */
#ifndef CMPACK_OPP_H
#define CMPACK_OPP_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define OPP_CAPACITY 32
#define OPP_KEEP_US 4000000
#define OPP_POS_LIMIT_MM 10000
#define OPP_SOURCE_OWN 0 /* 1..4: the teammate's player number */

typedef enum { OPP_OK = 0, OPP_ERR_ARG, OPP_ERR_TIME, OPP_DROPPED } opp_status_t;

typedef struct {
    int32_t x_mm; /* global frame */
    int32_t y_mm;
    int64_t t_us;
    uint8_t source;
} opp_sighting_t;

/* Inclusive bounds; x_min <= x_max and y_min <= y_max. */
typedef struct {
    int32_t x_min_mm;
    int32_t y_min_mm;
    int32_t x_max_mm;
    int32_t y_max_mm;
} opp_rect_t;

typedef struct {
    opp_sighting_t s[OPP_CAPACITY];
    uint8_t count;
    uint32_t dropped; /* oldest sightings pushed out by a full store */
} opp_t;

void opp_init(opp_t *opp);

/* Adds s. OPP_ERR_ARG: position out of range; OPP_ERR_TIME: s is newer than now_us or already
 * older than OPP_KEEP_US; OPP_DROPPED: store full and s older than everything kept.
 * In all three cases nothing changed. Expires old entries first. */
opp_status_t opp_add(opp_t *opp, const opp_sighting_t *s, int64_t now_us);

/* Removes sightings older than OPP_KEEP_US at now_us. */
void opp_expire(opp_t *opp, int64_t now_us);

/* Every sighting not older than OPP_KEEP_US, in the store's order (unsorted: the cheap form for
 * a per-frame copy), at most max written. Returns the number written. */
size_t opp_alive(const opp_t *opp, int64_t now_us, opp_sighting_t *out, size_t max);

/* Sightings inside rect not older than OPP_KEEP_US, newest first, at most max_hits written
 * (hits may be NULL with max_hits 0). Returns the number found (may exceed max_hits). */
size_t opp_query_rect(const opp_t *opp, const opp_rect_t *rect, int64_t now_us, opp_sighting_t *hits, size_t max_hits);

/* The newest sightings from `source`, newest first, up to max. Returns how many. */
size_t opp_recent(const opp_t *opp, uint8_t source, int64_t now_us, opp_sighting_t *out, size_t max);

#endif /* CMPACK_OPP_H */
