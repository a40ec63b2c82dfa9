/* kick.c - kick execution state; see kick.h. */
#include "motion/kick.h"

#include <string.h>

void kick_init(kick_t *kick) { memset(kick, 0, sizeof *kick); }

void kick_request(kick_t *kick, hal_kick_t kind)
{
    if (kind > HAL_KICK_NONE && kind < HAL_KICK_COUNT) {
        kick->requested = kind;
    }
}

bool kick_on_sensors(kick_t *kick, bool active, int64_t t_us)
{
    kick_state_t *s = &kick->state;
    if (active && !s->active) {
        s->kind = kick->requested;
        s->started_us = t_us;
        s->kicks++;
        kick->requested = HAL_KICK_NONE;
    } else if (!active && s->active) {
        s->ended_us = t_us;
    }
    s->active = active;
    return active;
}
