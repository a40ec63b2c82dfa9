/* test_comm.c - the team message: round trip, the wire layout worked out by hand from the LCM
 * encoding rules (big-endian, declaration order, 8-byte fingerprint first), and every drop
 * reason, each counted and leaving the world model untouched. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "comm/comm.h"
#include "comm/link.h"
#include "world/wm.h"

#define NOW 100000000

static comm_msg_t sample(void)
{
    comm_msg_t m;
    memset(&m, 0, sizeof m);
    m.t_us = NOW;
    m.pose.x_mm = -1200;
    m.pose.y_mm = 300;
    m.pose.heading_bam = -8000;
    m.pose.var_xx_mm2 = 2500;
    m.pose.var_xy_mm2 = -100;
    m.pose.var_yy_mm2 = 3600;
    m.pose.var_heading_bam2 = 90000;
    m.ball.valid = true;
    m.ball.x_mm = 500;
    m.ball.y_mm = -200;
    m.ball.vx_mm_s = 300;
    m.ball.vy_mm_s = -40;
    m.ball.var_xx_mm2 = 900;
    m.ball.var_xy_mm2 = 50;
    m.ball.var_yy_mm2 = 1600;
    m.ball.age_ms = 40;
    m.opp_count = 2;
    m.opp[0].x_mm = 1000;
    m.opp[0].y_mm = 800;
    m.opp[0].age_ms = 100;
    m.opp[1].x_mm = -2000;
    m.opp[1].y_mm = -5;
    m.opp[1].age_ms = 2000;
    m.intent.role = COMM_ROLE_SUPPORTER;
    m.intent.action = COMM_ACTION_POSITION;
    m.intent.ttb_ms = 2500;
    m.intent.target_x_mm = 700;
    m.intent.target_y_mm = -900;
    return m;
}

static size_t encode(uint8_t team, uint8_t number, const comm_msg_t *m, uint8_t *buf)
{
    comm_t tx;
    comm_params_t p = {team, number};
    assert_int_equal(comm_init(&tx, &p), COMM_OK);
    size_t len = 0;
    assert_int_equal(comm_encode(&tx, m, buf, COMM_MAX_BYTES, &len), COMM_OK);
    return len;
}

static uint32_t be(const uint8_t *b, int n)
{
    uint32_t v = 0;
    for (int i = 0; i < n; i++) {
        v = (v << 8) | b[i];
    }
    return v;
}

static void put16(uint8_t *b, int16_t v)
{
    b[0] = (uint8_t)((uint16_t)v >> 8);
    b[1] = (uint8_t)v;
}

static void test_layout_and_round_trip(void **state)
{
    (void)state;
    comm_msg_t m = sample();
    uint8_t buf[COMM_MAX_BYTES];
    size_t len = encode(0, 3, &m, buf);
    /* 8 + 1+1+4+8 + 2+2+2+12+4 + 1+2+2+2+2+12+4 + 1+6+6+12 + 1+1+2+2+2 = 102 bytes */
    assert_int_equal(len, 102);
    assert_int_equal(comm_msg_bytes(), 102);
    assert_int_equal(buf[8], 0);                       /* team */
    assert_int_equal(buf[9], 3);                       /* sender */
    assert_int_equal(be(buf + 10, 4), 0);              /* seq */
    assert_int_equal(be(buf + 14, 4), 0);              /* t_us high word */
    assert_int_equal(be(buf + 18, 4), NOW);            /* t_us low word */
    assert_int_equal(be(buf + 22, 2), 0x10000 - 1200); /* pose_x, two's complement */
    assert_int_equal(be(buf + 26, 2), 0x10000 - 8000); /* heading */
    assert_int_equal(be(buf + 28, 4), 2500);
    assert_int_equal(be(buf + 32, 4), 0xFFFFFFFFu - 99u); /* -100 */
    assert_int_equal(buf[44], 1);                         /* ball_valid */
    assert_int_equal(be(buf + 45, 2), 500);
    assert_int_equal(be(buf + 65, 4), 40);   /* ball age */
    assert_int_equal(buf[69], 2);            /* opp_count */
    assert_int_equal(be(buf + 70, 2), 1000); /* opp_x[0] */
    assert_int_equal(be(buf + 82, 4), 100);  /* opp_age[0] */
    assert_int_equal(buf[94], COMM_ROLE_SUPPORTER);
    assert_int_equal(buf[95], COMM_ACTION_POSITION);
    assert_int_equal(be(buf + 96, 2), 2500); /* ttb_ms */
    assert_int_equal(be(buf + 98, 2), 700);  /* target_x */
    assert_int_equal(be(buf + 100, 2), 0x10000 - 900);

    comm_t rx;
    comm_params_t p = {0, 1};
    assert_int_equal(comm_init(&rx, &p), COMM_OK);
    comm_msg_t d;
    assert_int_equal(comm_decode(&rx, buf, len, NOW + 200000, &d), COMM_OK);
    m.team = 0;
    m.sender = 3;
    m.seq = 0;
    assert_memory_equal(&m, &d, sizeof m);
    assert_int_equal(rx.received, 1);
}

/* Every drop reason through the link into the world model: counted once, nothing else
 * changes (neither the world model nor the link). */
static void expect_drop(const uint8_t *buf, size_t len, int64_t now, comm_status_t why)
{
    static wm_t wm, wm_before;
    static link_t link, link_before;
    wm_params_t p;
    wm_params_default(&p);
    assert_int_equal(wm_init(&wm, &p), WM_OK);
    const comm_params_t cp = {.team = 0, .number = 1};
    assert_int_equal(link_init(&link, &cp, 125000), COMM_OK);
    /* one good packet from player 2 first, so STALE has a predecessor */
    comm_msg_t m = sample();
    m.t_us = NOW - 500000;
    uint8_t good[COMM_MAX_BYTES];
    size_t glen = encode(0, 2, &m, good);
    assert_int_equal(link_on_packet(&link, &wm, good, glen, NOW - 500000), COMM_OK);
    wm_before = wm;
    link_before = link;
    assert_int_equal(link_on_packet(&link, &wm, buf, len, now), why);
    link_before.comm.dropped[why]++;
    assert_memory_equal(&wm_before, &wm, sizeof wm);
    assert_memory_equal(&link_before, &link, sizeof link);
}

static void test_drops(void **state)
{
    (void)state;
    comm_msg_t m = sample();
    uint8_t buf[COMM_MAX_BYTES + 1], bad[COMM_MAX_BYTES + 1];
    size_t len = encode(0, 3, &m, buf);
    memset(buf + len, 0, 1);

    expect_drop(buf, len - 1, NOW, COMM_DROP_LENGTH); /* truncated */
    expect_drop(buf, 5, NOW, COMM_DROP_LENGTH);       /* shorter than a fingerprint */
    expect_drop(buf, 0, NOW, COMM_DROP_LENGTH);
    expect_drop(buf, len + 1, NOW, COMM_DROP_LENGTH); /* trailing byte */
    memcpy(bad, buf, len);
    bad[3] ^= 0x10;
    expect_drop(bad, len, NOW, COMM_DROP_FINGERPRINT);

    uint8_t foreign[COMM_MAX_BYTES];
    size_t flen = encode(1, 3, &m, foreign);
    expect_drop(foreign, flen, NOW, COMM_DROP_TEAM);
    memcpy(bad, buf, len);
    bad[9] = 0;
    expect_drop(bad, len, NOW, COMM_DROP_SENDER);
    bad[9] = 5;
    expect_drop(bad, len, NOW, COMM_DROP_SENDER);
    bad[9] = 0xFF; /* -1 */
    expect_drop(bad, len, NOW, COMM_DROP_SENDER);
    uint8_t echo[COMM_MAX_BYTES];
    size_t elen = encode(0, 1, &m, echo);
    expect_drop(echo, elen, NOW, COMM_DROP_ECHO);

    memcpy(bad, buf, len);
    put16(bad + 22, 6000); /* pose x beyond the limit */
    expect_drop(bad, len, NOW, COMM_DROP_RANGE);
    memcpy(bad, buf, len);
    bad[44] = 2; /* ball_valid not 0/1 */
    expect_drop(bad, len, NOW, COMM_DROP_RANGE);
    memcpy(bad, buf, len);
    bad[69] = 4; /* opp_count */
    expect_drop(bad, len, NOW, COMM_DROP_RANGE);
    memcpy(bad, buf, len);
    bad[53] = 0x80; /* ball var_xx negative */
    expect_drop(bad, len, NOW, COMM_DROP_RANGE);
    memcpy(bad, buf, len);
    bad[57] = 0x7F; /* ball var_xy huge: not positive definite */
    expect_drop(bad, len, NOW, COMM_DROP_RANGE);
    memcpy(bad, buf, len);
    bad[65] = 0xFF; /* ball age negative */
    expect_drop(bad, len, NOW, COMM_DROP_RANGE);
    memcpy(bad, buf, len);
    bad[94] = COMM_ROLE_COUNT; /* an unknown role */
    expect_drop(bad, len, NOW, COMM_DROP_RANGE);
    memcpy(bad, buf, len);
    bad[94] = 0xFF; /* a negative role */
    expect_drop(bad, len, NOW, COMM_DROP_RANGE);
    memcpy(bad, buf, len);
    bad[95] = COMM_ACTION_COUNT; /* an unknown action */
    expect_drop(bad, len, NOW, COMM_DROP_RANGE);
    memcpy(bad, buf, len);
    put16(bad + 96, 30001); /* a time to the ball above COMM_TTB_MAX_MS */
    expect_drop(bad, len, NOW, COMM_DROP_RANGE);
    memcpy(bad, buf, len);
    put16(bad + 96, -1);
    expect_drop(bad, len, NOW, COMM_DROP_RANGE);

    expect_drop(buf, len, NOW + COMM_MAX_SKEW_US + 1, COMM_DROP_TIME); /* from the past */
    expect_drop(buf, len, NOW - COMM_MAX_SKEW_US - 1, COMM_DROP_TIME); /* from the future */
    memcpy(bad, buf, len);
    bad[14] = 0x80; /* t_us = INT64_MIN + ...: no overflow in the check */
    expect_drop(bad, len, NOW, COMM_DROP_TIME);

    /* player 2's packet again (duplicate) and an older one (reordered) */
    comm_msg_t m2 = sample();
    m2.t_us = NOW - 500000;
    uint8_t dup[COMM_MAX_BYTES];
    size_t dlen = encode(0, 2, &m2, dup);
    expect_drop(dup, dlen, NOW, COMM_DROP_STALE);
    m2.t_us = NOW - 600000;
    dlen = encode(0, 2, &m2, dup);
    expect_drop(dup, dlen, NOW, COMM_DROP_STALE);
}

static void test_encode_refuses_out_of_range(void **state)
{
    (void)state;
    comm_t tx;
    comm_params_t p = {0, 2};
    assert_int_equal(comm_init(&tx, &p), COMM_OK);
    comm_msg_t m = sample();
    uint8_t buf[COMM_MAX_BYTES];
    size_t len = 0;
    m.ball.var_xy_mm2 = 5000; /* 5000^2 > 900 * 1600 */
    assert_int_equal(comm_encode(&tx, &m, buf, sizeof buf, &len), COMM_ERR_ARG);
    m = sample();
    assert_int_equal(comm_encode(&tx, &m, buf, 93, &len), COMM_ERR_ARG);
    assert_int_equal(tx.sent, 0);
    comm_params_t bad = {2, 1};
    assert_int_equal(comm_init(&tx, &bad), COMM_ERR_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_layout_and_round_trip),
        cmocka_unit_test(test_drops),
        cmocka_unit_test(test_encode_refuses_out_of_range),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
