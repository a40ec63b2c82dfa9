/* hal_host.c - host platform services; see hal_host.h. */
#include "hal_host.h"

#include <string.h>

void hal_host_init(hal_t *hal) { memset(hal, 0, sizeof(*hal)); }

void hal_host_set_time(hal_t *hal, int64_t now_us) { hal->now_us = now_us; }

int64_t hal_clock_us(const hal_t *hal) { return hal->now_us; }

/* The queue behind hal_host_apply_radio: the platform's own, not a service of the robot's
 * (the robot's packets arrive in its answers). */
static hal_status_t radio_push(hal_t *hal, const hal_radio_packet_t *pkt)
{
    if (pkt->len > HAL_RADIO_MAX_BYTES) {
        return HAL_ERR_TOO_LONG;
    }
    if (hal->radio_count >= HAL_HOST_RADIO_QUEUE) {
        hal->radio_refused++;
        return HAL_ERR_FULL;
    }
    uint32_t slot = (hal->radio_head + hal->radio_count) % HAL_HOST_RADIO_QUEUE;
    hal->radio_queue[slot].len = pkt->len;
    memcpy(hal->radio_queue[slot].data, pkt->data, pkt->len);
    hal->radio_count++;
    return HAL_OK;
}

bool hal_host_radio_pop(hal_t *hal, hal_radio_packet_t *out)
{
    if (hal->radio_count == 0) {
        return false;
    }
    *out = hal->radio_queue[hal->radio_head];
    hal->radio_head = (hal->radio_head + 1u) % HAL_HOST_RADIO_QUEUE;
    hal->radio_count--;
    return true;
}

hal_status_t hal_host_apply_radio(hal_t *hal, const hal_commands_t *cmd)
{
    if (hal == NULL || cmd == NULL) {
        return HAL_ERR_ARG;
    }
    if (!cmd->radio_valid) {
        return HAL_OK;
    }
    return radio_push(hal, &cmd->radio);
}
