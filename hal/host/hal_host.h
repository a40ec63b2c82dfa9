/*
 * hal_host.h - the host platform: one hal_t per simulated robot, owned by the caller.
 *
 * The simulator (host_sim/) sets the clock, builds camera and sensor frames, calls the robot,
 * and drains the radio queue into its radio channel. Nothing here is global, so any number of
 * robots run side by side in one process.
 */
#ifndef HAL_HOST_H
#define HAL_HOST_H

#include "hal.h"

#define HAL_HOST_RADIO_QUEUE 8

typedef void (*hal_host_log_fn)(void *user, const char *text);

struct hal {
    int64_t now_us;
    uint32_t radio_head;
    uint32_t radio_count;
    uint32_t radio_refused; /* packets refused because the queue was full */
    hal_radio_packet_t radio_queue[HAL_HOST_RADIO_QUEUE];
    hal_host_log_fn log_fn;
    void *log_user;
};

void hal_host_init(hal_t *hal);
void hal_host_set_time(hal_t *hal, int64_t now_us);
void hal_host_set_log(hal_t *hal, hal_host_log_fn fn, void *user);
/* Takes the oldest queued packet; returns false when the queue is empty. */
bool hal_host_radio_pop(hal_t *hal, hal_radio_packet_t *out);
/* Applies the radio part of a command answer (queues the packet). */
hal_status_t hal_host_apply_radio(hal_t *hal, const hal_commands_t *cmd);

#endif /* HAL_HOST_H */
