/*
 * referee.h - the referee and its game controller (host_sim, doubles, the simulator's truth):
 * the league's game states, two halves, kick-off, the placement at SET, the penalties, the
 * stuck ball; it sends every robot the game controller's packet (firmware/game/gc.h) through
 * hal/host, several times a second and at once on every change.
 *
 * What is modelled of the 2004 four-legged rules (as best known; the numbers are scenario keys):
 *   states      INITIAL (initial_s) -> READY -> SET (set_s) -> PLAYING -> ... -> FINISHED;
 *               READY ends after ready_s, or sooner once every robot on the field has stood
 *               still in a legal position for 1 s; a goal sends the game back to READY.
 *   halves      two of half_s of PLAYING time each (the clock stops outside PLAYING), break_s
 *               between them; at half time the teams change ends (carried over by the
 *               referee, mirrored), penalties end.
 *   kick-off    a seeded coin toss for the first half, the other team in the second, and after
 *               a goal the team that conceded.
 *   legal kick-off position   the body centre in its own half and on the carpet; a field player
 *               not in its own goalie box; at the opponents' kick-off not in the centre circle.
 *               At SET the referee puts every robot not in a legal position on its placement
 *               pose (game_placement_pose, the rules' fixed places) and the ball on the spot.
 *   penalties   (PLAYING only; a penalised robot is off the field penalty_s, then put back at
 *               the half-way line on its own half's side, by the side line on its left as it
 *               attacks (the attack frame's +y; the league put it on the side away from the
 *               ball, which a robot cannot know for sure), facing across: game_reentry_pose)
 *     illegal defender   a field player's body centre in its own goalie box for defender_s;
 *     ball holding       the ball touching the robot's head or chest for holding_s on end;
 *     pushing            its head against another robot's body while it walks forward, for
 *                        pushing_s on end;
 *     leaving the field  its body centre past a goal line by more than half its length (into
 *                        the goal; the walls keep it in elsewhere): the league's "more than two
 *                        legs out".
 *   not modelled: the goalie's own rules (goalie pushing, leaving the box), obstruction,
 *               damage to the field, the request for pick-up, the kick-off's own-half rule
 *               after the ball is played, throw-ins (the wall keeps the ball in).
 *   stuck ball  no robot touching it and moved less than 50 mm for stuck_s: moved to the nearest
 *               free spot (300 mm from the walls, out of the goalie boxes, 400 mm from every
 *               robot).
 */
#ifndef HOST_SIM_REFEREE_H
#define HOST_SIM_REFEREE_H

#include <stdbool.h>
#include <stdint.h>

#include "hal.h"

#define REF_MAX_ROBOTS 8
#define REF_MAX_GOALS 64
#define REF_MAX_PENALTIES 256

typedef struct {
    bool on; /* off: the game without a referee (`make sim`'s) */
    double half_s;
    double initial_s, ready_s, set_s, break_s;
    double penalty_s;
    double packet_every_s;
    bool penalties; /* the penalties at all */
    double defender_s, holding_s, pushing_s;
    double stuck_s;
} ref_params_t;

typedef struct {
    hal_penalty_t penalty;
    int64_t until_us;
    double box_s, hold_s, push_s;      /* how long each condition has held */
    bool touching;                     /* the ball, at the last check */
    uint32_t touches;                  /* times it came to touch the ball */
    uint32_t count[HAL_PENALTY_COUNT]; /* penalties by kind */
    uint32_t placed;                   /* placed at SET */
    double off_s;                      /* time off the field, penalised */
} ref_robot_t;

typedef struct {
    int64_t t_us;
    int team; /* scorer */
    int half;
    double clock_s; /* PLAYING time into the half */
} ref_goal_t;

typedef struct {
    int64_t t_us;
    int robot;
    hal_penalty_t kind;
    int half;
    double clock_s;
    double x_mm, y_mm; /* where the robot stood when it was penalised (field frame) */
} ref_penalty_t;

typedef struct {
    hal_game_state_t state;
    int half;               /* 1 or 2 */
    int kickoff_team;       /* 0 red, 1 blue */
    int first_kickoff_team; /* the coin toss */
    int64_t state_since_us;
    int64_t last_look_us, next_look_us; /* it looks every 10 ms */
    double clock_s;                     /* PLAYING time into the half */
    bool over;                          /* the second half is finished */
    uint32_t packet_number;
    int64_t next_packet_us;
    bool dirty;           /* something changed: a packet now */
    double legal_still_s; /* READY: every robot legal and still this long */
    ref_robot_t robots[REF_MAX_ROBOTS];
    double anchor_x, anchor_y; /* the stuck-ball check: where the ball lay ... */
    int64_t anchor_us;         /* ... since when, untouched */
    uint32_t stuck_moves;
    uint32_t placements;
    uint32_t packets_sent;
    ref_goal_t goals[REF_MAX_GOALS];
    uint32_t goal_count;
    ref_penalty_t pens[REF_MAX_PENALTIES];
    uint32_t pen_count;
    /* The kick-off in play: the first team to touch the ball after PLAYING began, and the
     * defending team's touches before the ball was played (kickers' touch) or 10 s passed. */
    int first_touch_team; /* -1: none yet */
    uint32_t kicks_seen;  /* sim's kick events counted as touches */
    int64_t first_touch_us;
    uint32_t kickoff_count;
    uint32_t kickoff_violations;
} ref_t;

struct sim;
/* The match starts: INITIAL, the coin toss, the ball on the spot, a packet to everyone. */
void ref_init(struct sim *s);
/* One step of the referee (called after each physics step while it is on). */
void ref_step(struct sim *s);
/* The ball crossed a goal line; scorer 0 red, 1 blue. Counts only in PLAYING. */
void ref_goal(struct sim *s, int scorer);
/* Robot i is off the field (penalised): no camera, no walking, out of every picture. */
bool ref_robot_off(const struct sim *s, int i);
const char *ref_state_name(hal_game_state_t st);
const char *ref_penalty_name(hal_penalty_t p);

#endif /* HOST_SIM_REFEREE_H */
