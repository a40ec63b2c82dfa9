/* opp.c - opponent sightings, kept 4 s; see opp.h. */
#include "world/opp.h"

#include <string.h>

void opp_init(opp_t *opp) { memset(opp, 0, sizeof(*opp)); }

/* Field by field into a zeroed slot: the store's bytes (padding too) depend only on the data,
 * so two stores fed the same sightings compare equal byte for byte. */
static void opp_store(opp_sighting_t *dst, const opp_sighting_t *s)
{
    memset(dst, 0, sizeof(*dst));
    dst->x_mm = s->x_mm;
    dst->y_mm = s->y_mm;
    dst->t_us = s->t_us;
    dst->source = s->source;
}

static bool opp_is_alive(const opp_sighting_t *s, int64_t now_us)
{
    return s->t_us <= now_us && now_us - s->t_us <= OPP_KEEP_US;
}

void opp_expire(opp_t *opp, int64_t now_us)
{
    uint8_t n = 0;
    for (uint8_t i = 0; i < opp->count; i++) {
        if (now_us - opp->s[i].t_us <= OPP_KEEP_US) {
            opp->s[n++] = opp->s[i];
        }
    }
    opp->count = n;
}

opp_status_t opp_add(opp_t *opp, const opp_sighting_t *s, int64_t now_us)
{
    if (opp == NULL || s == NULL || s->x_mm < -OPP_POS_LIMIT_MM || s->x_mm > OPP_POS_LIMIT_MM ||
        s->y_mm < -OPP_POS_LIMIT_MM || s->y_mm > OPP_POS_LIMIT_MM) {
        return OPP_ERR_ARG;
    }
    if (!opp_is_alive(s, now_us)) {
        return OPP_ERR_TIME;
    }
    opp_expire(opp, now_us);
    if (opp->count < OPP_CAPACITY) {
        opp_store(&opp->s[opp->count++], s);
        return OPP_OK;
    }
    uint8_t oldest = 0;
    for (uint8_t i = 1; i < opp->count; i++) {
        if (opp->s[i].t_us < opp->s[oldest].t_us) {
            oldest = i;
        }
    }
    opp->dropped++;
    if (s->t_us < opp->s[oldest].t_us) {
        return OPP_DROPPED;
    }
    opp_store(&opp->s[oldest], s);
    return OPP_OK;
}

/* Insert s into out[0..*n) kept newest first, capped at max. */
static void opp_insert_sorted(opp_sighting_t *out, size_t *n, size_t max, const opp_sighting_t *s)
{
    size_t k = *n < max ? *n : max - 1;
    if (*n >= max && out[max - 1].t_us >= s->t_us) {
        return;
    }
    while (k > 0 && out[k - 1].t_us < s->t_us) {
        out[k] = out[k - 1];
        k--;
    }
    out[k] = *s;
    if (*n < max) {
        (*n)++;
    }
}

size_t opp_query_rect(const opp_t *opp, const opp_rect_t *rect, int64_t now_us, opp_sighting_t *hits, size_t max_hits)
{
    if (opp == NULL || rect == NULL) {
        return 0;
    }
    size_t found = 0, written = 0;
    for (uint8_t i = 0; i < opp->count; i++) {
        const opp_sighting_t *s = &opp->s[i];
        if (opp_is_alive(s, now_us) && s->x_mm >= rect->x_min_mm && s->x_mm <= rect->x_max_mm &&
            s->y_mm >= rect->y_min_mm && s->y_mm <= rect->y_max_mm) {
            found++;
            if (hits != NULL && max_hits > 0) {
                opp_insert_sorted(hits, &written, max_hits, s);
            }
        }
    }
    return found;
}

size_t opp_recent(const opp_t *opp, uint8_t source, int64_t now_us, opp_sighting_t *out, size_t max)
{
    size_t n = 0;
    if (opp == NULL || out == NULL || max == 0) {
        return 0;
    }
    for (uint8_t i = 0; i < opp->count; i++) {
        if (opp->s[i].source == source && opp_is_alive(&opp->s[i], now_us)) {
            opp_insert_sorted(out, &n, max, &opp->s[i]);
        }
    }
    return n;
}

size_t opp_alive(const opp_t *opp, int64_t now_us, opp_sighting_t *out, size_t max)
{
    size_t n = 0;
    for (uint8_t i = 0; i < opp->count && n < max; i++) {
        if (opp_is_alive(&opp->s[i], now_us)) {
            out[n++] = opp->s[i];
        }
    }
    return n;
}
