/*
 * telem.h - telemetry over LCM (types in host_sim/lcm/, C from lcm-gen in build/gen/lcm/):
 * robot poses (true and believed: the firmware's localisation), percepts, commands, ball,
 * score, kicks; and on TEAM_MSG every packet a robot sends its teammates over the radio, as
 * sent (firmware/comm/team_msg.lcm, type cmpack.team_msg; once per packet, before the
 * channel's loss, delay and duplication). Publishes to an LCM URL
 * (default memq://, in-process, no network) and optionally writes an LCM event log with the
 * simulation's own clock as timestamps, so the same run gives the same log byte for byte and
 * lcm-logplayer replays it.
 */
#ifndef HOST_SIM_TELEM_H
#define HOST_SIM_TELEM_H

#include <stddef.h>
#include <stdint.h>

#include "phys.h"

typedef struct telem telem_t;
struct sim_robot;

/* url NULL -> "memq://"; log_path NULL -> no log. Returns NULL and fills err on failure.
 * The log goes to a temporary file beside log_path, renamed into place by telem_close only
 * when every write succeeded (common/afile.h). */
telem_t *telem_open(const char *url, const char *log_path, char *err, size_t err_len);
/* -1 with "cannot write LCM log PATH: reason" in err once a log write has failed, else 0. */
int telem_error(const telem_t *t, char *err, size_t err_len);
/* Drops the log (a run that failed): nothing is left at log_path. telem_close still frees. */
void telem_abort(telem_t *t);
/* Finishes the log (whole, or removed with -1 and the reason in err) and frees t. */
int telem_close(telem_t *t, char *err, size_t err_len);

void telem_robot(telem_t *t, int64_t t_us, const struct sim_robot *r, const phys_pose_t *truth);
void telem_command(telem_t *t, int64_t t_us, const struct sim_robot *r);
void telem_ball(telem_t *t, int64_t t_us, const phys_pose_t *ball);
void telem_score(telem_t *t, int64_t t_us, int red, int blue);
void telem_kick(telem_t *t, int64_t t_us, int team, int number, int kick, double angle_rad, double dist_mm,
                double stop_x, double stop_y);
/* A radio packet a robot sent (len bytes, at most HAL_RADIO_MAX_BYTES), on channel TEAM_MSG. */
void telem_team_msg(telem_t *t, int64_t t_us, const uint8_t *packet, size_t len);
/* The referee's game state (channel GAME_STATE, cmpack.game_state_t; referee.h). */
struct sim;
void telem_game(telem_t *t, const struct sim *s);
/* Drains the provider's queue (memq keeps what nobody handled). */
void telem_pump(telem_t *t);
uint64_t telem_messages(const telem_t *t);

#endif /* HOST_SIM_TELEM_H */
