/*
 * game.h - the robot's side of the game controller: the packets it hears (gc.h), what the
 * game state asks of it, and the league's positions it needs to know.
 *
 *   INITIAL, SET, FINISHED, or penalised    stand still (the head may look around)
 *   READY                                   walk to its kick-off pose (game_kickoff_pose)
 *   PLAYING                                 play; at the opponents' kick-off keep off the ball
 *                                           (hold the kick-off pose) until the ball is played
 *                                           (it has moved ball_played_mm from where it was
 *                                           first believed in PLAYING) or
 *                                           kickoff_wait_us have passed since PLAYING began
 *   no packet ever                          play (a game without a referee, `make sim`)
 *
 * Events the robot acts on (game_events_t): SET began (the referee has placed the robots not in
 * legal positions: localisation gets the kick-off prior), its penalty was lifted (it was put
 * back at a re-entry pose by the half-way line), the goal it attacks changed (half time).
 *
 * Positions are in the attack frame (x towards the goal attacked, mm, heading bam) and are the
 * rules' (the 2004 league as modelled in host_sim/referee.h): the referee places robots on
 * game_placement_pose and returns penalised ones on game_reentry_pose.
 *
 * Needs:    gc.h packets, the clock, the believed ball (attack frame).
 * Provides: game_out_t (act, whether the ball may be played, the target pose), events.
 */
#ifndef CMPACK_GAME_H
#define CMPACK_GAME_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "fix/fix_pose.h"
#include "game/gc.h"
#include "hal.h"

typedef enum {
    GAME_OK = 0,
    GAME_ERR_ARG,    /* null pointer or parameter out of range; state unchanged */
    GAME_ERR_PACKET, /* a malformed packet (gc.h): refused, state unchanged */
    GAME_ERR_STALE,  /* an older or repeated packet number: ignored, state unchanged */
} game_status_t;

typedef enum {
    GAME_ACT_PLAY = 0, /* the behaviour as usual */
    GAME_ACT_STAND,    /* legs still */
    GAME_ACT_POSITION, /* walk to (and hold) target, keep off the ball */
} game_act_t;

typedef struct {
    uint8_t team;            /* 0 red, 1 blue */
    uint8_t number;          /* 1..FIELD_TEAM_SIZE */
    int64_t kickoff_wait_us; /* the opponents' kick-off: hands off the ball this long */
    int32_t ball_played_mm;  /* ... or until the ball has moved this far */
    uint32_t stale_window;   /* a packet number this much below the last is stale; further
                                 below, the controller restarted and it is taken */
} game_params_t;

typedef struct {
    bool placed;        /* SET began */
    bool reentered;     /* this robot's penalty was lifted */
    bool penalised;     /* this robot was penalised */
    bool sides_changed; /* the goal it attacks is not the one before */
    bool state_changed;
} game_events_t;

typedef struct {
    game_params_t params;
    bool have_gc;                     /* a packet accepted since init */
    gc_data_t gc;                     /* the last accepted */
    int64_t state_since_us;           /* when gc.state began (by this robot's clock) */
    bool ball_played;                 /* at the opponents' kick-off: latched */
    bool anchor_valid;                /* the ball as first believed in PLAYING ... */
    int32_t anchor_x_mm, anchor_y_mm; /* ... attack frame */
    int32_t attack_sign;              /* +1: attack +x, -1: -x; 0 before the first packet */
    uint32_t accepted, refused, stale;
} game_t;

typedef struct {
    game_act_t act;
    bool ball_allowed;
    hal_game_state_t state;
    hal_penalty_t penalty;
    bool our_kickoff;
    fix_pose_t target; /* attack frame, for GAME_ACT_POSITION */
} game_out_t;

void game_default_params(game_params_t *p, uint8_t team, uint8_t number);
game_status_t game_init(game_t *g, const game_params_t *p);
/* A packet's bytes at now_us: its events in *ev (cleared first; may be NULL). */
game_status_t game_on_packet(game_t *g, const uint8_t *data, size_t len, int64_t now_us, game_events_t *ev);
/* What to do at t_us; ball_valid with the believed ball in the attack frame. */
void game_update(game_t *g, int64_t t_us, bool ball_valid, int32_t ball_x_mm, int32_t ball_y_mm, game_out_t *out);
/* This robot's own penalty in the last packet (NONE without one). */
hal_penalty_t game_penalty(const game_t *g);

/* The league's positions (attack frame). number 1..FIELD_TEAM_SIZE (others: the goalie's). */
void game_kickoff_pose(uint8_t number, bool our_kickoff, fix_pose_t *pose);
void game_placement_pose(uint8_t number, bool our_kickoff, fix_pose_t *pose);
/* side +1: the +y side line, -1: the -y one; facing into the field. The referee puts a robot
 * back on side +1 (host_sim/referee.h). */
void game_reentry_pose(int32_t side, fix_pose_t *pose);
/* A legal kick-off position by the robot's own reckoning (attack frame, body centre): in its
 * own half, a field player out of its goalie box, at the opponents' kick-off out of the centre
 * circle. margin_mm shrinks the legal region on every side. */
bool game_pose_legal(uint8_t number, bool our_kickoff, int32_t x_mm, int32_t y_mm, int32_t margin_mm);

#endif /* CMPACK_GAME_H */
