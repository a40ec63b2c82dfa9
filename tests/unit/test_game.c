/* test_game.c - the game controller's packet (gc.h) against bytes written by hand from its
 * documented layout, the robot's reading of the game state (game.h), the behaviour in each
 * state (bhv_update_game) and robot_on_game's answer. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "behavior/bhv.h"
#include "game/game.h"
#include "game/gc.h"
#include "robot.h"

/* A packet byte by byte from gc.h's table: PLAYING, second half, blue's kick-off, 431 s left,
 * packet 0x01020304, red defends yellow with 2 goals, blue defends cyan with 3, red's player
 * 3 penalised for pushing with 17 s to go. */
static void hand_packet(uint8_t b[GC_PACKET_BYTES])
{
    memset(b, 0, GC_PACKET_BYTES);
    b[0] = 'R', b[1] = 'G', b[2] = 'm', b[3] = 'e';
    b[4] = 1;           /* version */
    b[5] = 4;           /* players per team */
    b[6] = 3;           /* PLAYING */
    b[7] = 0;           /* second half */
    b[8] = 1;           /* blue kicks off */
    b[10] = 431 & 0xff; /* 431 = 0x01af */
    b[11] = 431 >> 8;
    b[12] = 0x04, b[13] = 0x03, b[14] = 0x02, b[15] = 0x01;
    b[16] = 0, b[17] = 1, b[18] = 2; /* red: defends yellow, 2 goals */
    b[16 + 4 + 2 * 2] = 3;           /* red player 3: pushing */
    b[16 + 5 + 2 * 2] = 17;
    b[28] = 1, b[29] = 0, b[30] = 3; /* blue: defends cyan, 3 goals */
}

static void test_gc_decode_by_hand(void **state)
{
    (void)state;
    uint8_t b[GC_PACKET_BYTES];
    hand_packet(b);
    gc_data_t d;
    assert_int_equal(gc_decode(b, sizeof b, &d), GC_OK);
    assert_int_equal(d.state, HAL_GAME_PLAYING);
    assert_false(d.first_half);
    assert_int_equal(d.kickoff_team, 1);
    assert_int_equal(d.secs_remaining, 431);
    assert_int_equal(d.packet_number, 0x01020304u);
    assert_int_equal(d.teams[0].goal, 1);
    assert_int_equal(d.teams[0].score, 2);
    assert_int_equal(d.teams[1].score, 3);
    assert_int_equal(d.teams[0].players[2].penalty, HAL_PENALTY_PUSHING);
    assert_int_equal(d.teams[0].players[2].secs_left, 17);
    assert_int_equal(d.teams[1].players[2].penalty, HAL_PENALTY_NONE);
    /* Encoding what was decoded gives the same bytes. */
    uint8_t e[64];
    size_t n = 0;
    assert_int_equal(gc_encode(&d, e, sizeof e, &n), GC_OK);
    assert_int_equal(n, GC_PACKET_BYTES);
    assert_memory_equal(e, b, GC_PACKET_BYTES);
}

/* Every malformed packet refused with its status; the output left as it was. */
static void test_gc_refuses(void **state)
{
    (void)state;
    uint8_t b[GC_PACKET_BYTES + 1];
    gc_data_t d, keep;
    memset(&d, 0x5a, sizeof d);
    keep = d;
    hand_packet(b);
    assert_int_equal(gc_decode(b, GC_PACKET_BYTES - 1, &d), GC_ERR_LENGTH);
    assert_int_equal(gc_decode(b, GC_PACKET_BYTES + 1, &d), GC_ERR_LENGTH);
    assert_int_equal(gc_decode(NULL, GC_PACKET_BYTES, &d), GC_ERR_ARG);
    struct {
        int at;
        uint8_t v;
        gc_status_t want;
    } bad[] = {
        {0, 'X', GC_ERR_HEADER}, {4, 2, GC_ERR_HEADER}, {5, 3, GC_ERR_HEADER},   {6, 5, GC_ERR_RANGE},
        {7, 2, GC_ERR_RANGE},    {8, 2, GC_ERR_RANGE},  {9, 1, GC_ERR_RANGE},    {10, 0x11, GC_ERR_RANGE},
        {16, 1, GC_ERR_RANGE},   {17, 0, GC_ERR_RANGE}, {18, 100, GC_ERR_RANGE}, {19, 1, GC_ERR_RANGE},
        {20, 5, GC_ERR_RANGE},   {21, 9, GC_ERR_RANGE}, {25, 121, GC_ERR_RANGE}, {29, 1, GC_ERR_RANGE},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        hand_packet(b);
        if (bad[k].at == 10) {
            b[11] = 0x11; /* 0x1111 = 4369 s > 3600 */
        }
        b[bad[k].at] = bad[k].v;
        assert_int_equal(gc_decode(b, GC_PACKET_BYTES, &d), bad[k].want);
        assert_memory_equal(&d, &keep, sizeof d);
    }
}

static void make_packet(const gc_data_t *d, uint8_t b[GC_PACKET_BYTES])
{
    size_t n;
    assert_int_equal(gc_encode(d, b, GC_PACKET_BYTES, &n), GC_OK);
}

static gc_data_t base_data(uint8_t state, uint8_t kickoff, uint32_t number)
{
    gc_data_t d;
    memset(&d, 0, sizeof d);
    d.state = state;
    d.first_half = true;
    d.kickoff_team = kickoff;
    d.secs_remaining = 600;
    d.packet_number = number;
    d.teams[0].goal = 0; /* red defends cyan: attacks +x */
    d.teams[1].goal = 1;
    return d;
}

static void test_game_states(void **state)
{
    (void)state;
    game_t g;
    game_params_t p;
    game_default_params(&p, 0, 2);
    assert_int_equal(game_init(&g, &p), GAME_OK);
    game_out_t o;
    game_update(&g, 0, false, 0, 0, &o);
    assert_int_equal(o.act, GAME_ACT_PLAY); /* no controller: play */
    uint8_t b[GC_PACKET_BYTES];
    const uint8_t want[HAL_GAME_STATE_COUNT] = {GAME_ACT_STAND, GAME_ACT_POSITION, GAME_ACT_STAND, GAME_ACT_PLAY,
                                                GAME_ACT_STAND};
    for (uint8_t s = 0; s < HAL_GAME_STATE_COUNT; s++) {
        gc_data_t d = base_data(s, 0, 10u + s);
        make_packet(&d, b);
        assert_int_equal(game_on_packet(&g, b, sizeof b, 1000000 * s, NULL), GAME_OK);
        game_update(&g, 1000000 * s, false, 0, 0, &o);
        assert_int_equal(o.act, want[s]);
    }
    /* READY's target: player 2's kick-off pose at our kick-off, legal by the rules' geometry:
     * own half, out of the box (x > -2100 + 650). */
    gc_data_t d = base_data(HAL_GAME_READY, 0, 100);
    make_packet(&d, b);
    game_on_packet(&g, b, sizeof b, 0, NULL);
    game_update(&g, 0, false, 0, 0, &o);
    assert_true(o.target.x_mm < 0 && o.target.x_mm > -1450);
    /* Penalised while PLAYING: stand. */
    d = base_data(HAL_GAME_PLAYING, 0, 101);
    d.teams[0].players[1] = (gc_player_t){HAL_PENALTY_BALL_HOLDING, 30};
    make_packet(&d, b);
    game_events_t ev;
    assert_int_equal(game_on_packet(&g, b, sizeof b, 0, &ev), GAME_OK);
    assert_true(ev.penalised);
    game_update(&g, 0, false, 0, 0, &o);
    assert_int_equal(o.act, GAME_ACT_STAND);
    assert_int_equal(o.penalty, HAL_PENALTY_BALL_HOLDING);
    /* Lifted: the re-entry event, and play. */
    d.teams[0].players[1] = (gc_player_t){0, 0};
    d.packet_number = 102;
    make_packet(&d, b);
    assert_int_equal(game_on_packet(&g, b, sizeof b, 0, &ev), GAME_OK);
    assert_true(ev.reentered && !ev.penalised);
    game_update(&g, 0, false, 0, 0, &o);
    assert_int_equal(o.act, GAME_ACT_PLAY);
}

/* The opponents' kick-off: hands off the ball until it has moved 300 mm from where it was first
 * believed or 10 s passed. */
static void test_game_kickoff_wait(void **state)
{
    (void)state;
    game_t g;
    game_params_t p;
    game_default_params(&p, 0, 4);
    game_init(&g, &p);
    uint8_t b[GC_PACKET_BYTES];
    gc_data_t d = base_data(HAL_GAME_PLAYING, 1, 1);
    make_packet(&d, b);
    game_on_packet(&g, b, sizeof b, 5000000, NULL);
    game_out_t o;
    game_update(&g, 5000000 + 100000, true, 150, 100, &o); /* believed 180 mm off the spot */
    assert_int_equal(o.act, GAME_ACT_POSITION);
    game_update(&g, 5000000 + 9990000, true, 350, 200, &o); /* moved 224 mm by 9.99 s */
    assert_int_equal(o.act, GAME_ACT_POSITION);
    assert_false(o.ball_allowed);
    /* Its target: out of the centre circle (300 mm) */
    assert_true((int64_t)o.target.x_mm * o.target.x_mm + (int64_t)o.target.y_mm * o.target.y_mm > 300 * 300);
    game_update(&g, 5000000 + 10000000, true, 150, 100, &o); /* 10 s */
    assert_int_equal(o.act, GAME_ACT_PLAY);
    /* Again, played: the ball moved 310 mm at 1 s; and it stays played when it rolls back. */
    d.packet_number = 2;
    d.state = HAL_GAME_READY;
    make_packet(&d, b);
    game_on_packet(&g, b, sizeof b, 20000000, NULL);
    d.packet_number = 3;
    d.state = HAL_GAME_PLAYING;
    make_packet(&d, b);
    game_on_packet(&g, b, sizeof b, 21000000, NULL);
    game_update(&g, 21500000, true, 0, 0, &o);
    assert_int_equal(o.act, GAME_ACT_POSITION);
    game_update(&g, 22000000, true, 0, -310, &o);
    assert_int_equal(o.act, GAME_ACT_PLAY);
    game_update(&g, 22100000, true, 0, 0, &o);
    assert_int_equal(o.act, GAME_ACT_PLAY);
    /* Our own kick-off: no wait. */
    d.packet_number = 4;
    d.kickoff_team = 0;
    d.state = HAL_GAME_READY;
    make_packet(&d, b);
    game_on_packet(&g, b, sizeof b, 30000000, NULL);
    d.packet_number = 5;
    d.state = HAL_GAME_PLAYING;
    make_packet(&d, b);
    game_on_packet(&g, b, sizeof b, 31000000, NULL);
    game_update(&g, 31000000, true, 0, 0, &o);
    assert_int_equal(o.act, GAME_ACT_PLAY);
}

/* Bad and stale packets change nothing; a half time swaps the side attacked. */
static void test_game_bad_and_stale(void **state)
{
    (void)state;
    game_t g;
    game_params_t p;
    game_default_params(&p, 1, 3);
    game_init(&g, &p);
    uint8_t b[GC_PACKET_BYTES];
    gc_data_t d = base_data(HAL_GAME_SET, 0, 50);
    make_packet(&d, b);
    assert_int_equal(game_on_packet(&g, b, sizeof b, 0, NULL), GAME_OK);
    assert_int_equal(g.attack_sign, -1); /* blue defends yellow (+x): attacks -x */
    game_t keep = g;
    b[6] = 9;
    assert_int_equal(game_on_packet(&g, b, sizeof b, 1, NULL), GAME_ERR_PACKET);
    g.refused = keep.refused;
    assert_memory_equal(&g, &keep, sizeof g);
    d.state = HAL_GAME_PLAYING; /* number 50 again: a repeat */
    make_packet(&d, b);
    assert_int_equal(game_on_packet(&g, b, sizeof b, 2, NULL), GAME_ERR_STALE);
    assert_int_equal(g.gc.state, HAL_GAME_SET);
    d.packet_number = 51;
    d.first_half = false;
    d.teams[0].goal = 1;
    d.teams[1].goal = 0;
    make_packet(&d, b);
    game_events_t ev;
    assert_int_equal(game_on_packet(&g, b, sizeof b, 3, &ev), GAME_OK);
    assert_true(ev.sides_changed);
    assert_int_equal(g.attack_sign, 1);
    assert_int_equal(game_init(&g, &(game_params_t){.team = 2, .number = 1}), GAME_ERR_ARG);
}

/* The league's positions are legal by the rules: checked against the field's numbers. */
static void test_game_positions_legal(void **state)
{
    (void)state;
    for (uint8_t n = 1; n <= FIELD_TEAM_SIZE; n++) {
        for (int ours = 0; ours < 2; ours++) {
            fix_pose_t k, pl;
            game_kickoff_pose(n, ours, &k);
            game_placement_pose(n, ours, &pl);
            assert_true(game_pose_legal(n, ours, k.x_mm, k.y_mm, 0));
            assert_true(game_pose_legal(n, ours, pl.x_mm, pl.y_mm, 0));
            assert_true(k.x_mm < 0 && pl.x_mm < 0);
        }
    }
    assert_false(game_pose_legal(2, false, -100, 100, 0)); /* in the circle at their kick-off */
    assert_true(game_pose_legal(2, true, -100, 100, 0));
    assert_false(game_pose_legal(2, true, 100, 0, 0));   /* the opponents' half */
    assert_false(game_pose_legal(3, true, -1800, 0, 0)); /* a field player in its box */
    assert_true(game_pose_legal(1, true, -1800, 0, 0));  /* the goalie may */
    fix_pose_t r;
    game_reentry_pose(1, &r);
    assert_true(r.x_mm < 0 && r.x_mm > -400 && r.y_mm > 900 && r.y_mm < 1350);
}

/* The behaviour stands with its legs still, walks towards the target in POSITION, plays in
 * PLAY exactly as bhv_update does. */
static void test_bhv_game(void **state)
{
    (void)state;
    bhv_t b, b2;
    bhv_params_t p;
    bhv_default_params(&p, BHV_ROLE_FIELD);
    bhv_init(&b, &p);
    bhv_init(&b2, &p);
    bview_t v;
    memset(&v, 0, sizeof v);
    v.t_us = 1000000;
    v.ball.source = BVIEW_BALL_SEEN;
    v.ball.dist_mm = 150;
    v.ball.x_mm = 150; /* in front, close: bhv_update would kick */
    game_out_t g;
    memset(&g, 0, sizeof g);
    g.act = GAME_ACT_STAND;
    bhv_out_t o, o2;
    assert_int_equal(bhv_update_game(&b, &v, &g, &o), BHV_OK);
    assert_int_equal(o.kick, HAL_KICK_NONE);
    assert_true(o.walk.vx_mm_s == 0 && o.walk.vy_mm_s == 0 && o.walk.turn_bam_s == 0);
    assert_int_equal(o.ttb_ms, COMM_TTB_MAX_MS);
    g.act = GAME_ACT_POSITION;
    g.target = (fix_pose_t){-1000, 0, 0}; /* self at the origin facing +x: the target behind */
    assert_int_equal(bhv_update_game(&b, &v, &g, &o), BHV_OK);
    assert_int_equal(o.kick, HAL_KICK_NONE);
    assert_int_equal(o.mode, BHV_POSITION);
    assert_true(o.walk.vx_mm_s < 0 || o.walk.turn_bam_s != 0);
    g.act = GAME_ACT_PLAY;
    bhv_t b3;
    bhv_init(&b3, &p);
    memset(&o, 0, sizeof o);
    memset(&o2, 0, sizeof o2);
    bhv_update_game(&b2, &v, &g, &o);
    bhv_update(&b3, &v, &o2);
    assert_memory_equal(&o, &o2, sizeof o);
    assert_int_equal(bhv_update_game(&b, &v, NULL, &o), BHV_ERR_ARG);
}

/* robot_on_game: a penalty halts the walk in the answer at once; a bad packet is refused. */
static void test_robot_on_game(void **state)
{
    (void)state;
    static robot_t r;
    const robot_params_t rp = {.team = ROBOT_TEAM_RED, .number = 2};
    assert_int_equal(robot_init(&r, NULL, &rp), ROBOT_OK);
    r.walk_cmd = (hal_walk_cmd_t){300, 0, 0};
    gc_data_t d = base_data(HAL_GAME_PLAYING, 0, 7);
    d.teams[0].players[1] = (gc_player_t){HAL_PENALTY_LEAVING_FIELD, 30};
    hal_gc_packet_t pk;
    size_t n;
    gc_encode(&d, pk.data, sizeof pk.data, &n);
    pk.len = (uint16_t)n;
    hal_commands_t out;
    assert_int_equal(robot_on_game(&r, &pk, &out), ROBOT_OK);
    assert_true(out.walk_valid);
    assert_int_equal(out.walk.vx_mm_s, 0);
    assert_int_equal(r.walk_cmd.vx_mm_s, 0);
    pk.len = 3;
    assert_int_equal(robot_on_game(&r, &pk, &out), ROBOT_ERR_PACKET);
    pk.len = HAL_GC_MAX_BYTES + 1;
    assert_int_equal(robot_on_game(&r, &pk, &out), ROBOT_ERR_PACKET);
    assert_int_equal(robot_on_game(&r, NULL, &out), ROBOT_ERR_PACKET);
    assert_int_equal(r.counters.game_packets, 1);
    assert_int_equal(r.counters.game_refused, 3);
    assert_int_equal(r.game.gc.teams[0].players[1].penalty, HAL_PENALTY_LEAVING_FIELD);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gc_decode_by_hand),  cmocka_unit_test(test_gc_refuses),
        cmocka_unit_test(test_game_states),        cmocka_unit_test(test_game_kickoff_wait),
        cmocka_unit_test(test_game_bad_and_stale), cmocka_unit_test(test_game_positions_legal),
        cmocka_unit_test(test_bhv_game),           cmocka_unit_test(test_robot_on_game),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
