/* test_radio.c - the team radio channel (issue 7) and what the world model makes of it.
 *
 * 1. The channel on its own (firmware packets, no cameras): copies go to teammates only, the
 *    lost fraction matches the loss probability (binomial bound), duplicates match theirs, and
 *    the same seed gives the same counts.
 * 2. A robot that cannot see the ball (facing away from it, head fixed by robot_set_override)
 *    with 30 percent loss and 200 ms delay: its world model's ball (wm_ball, the teammates'
 *    estimate) against the simulator's true ball, over 12 s of play by two teammates; and the
 *    same game with every packet lost, where it must know nothing. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "simtest.h"

static uint8_t table[1 << 17];
static size_t table_len;

static void load_table(void) { table_len = sim_read_file("data/tables/default.cmvt", table, sizeof table); }

/* Three red robots and one blue one; red 3 faces its own goal with the ball behind it. */
static void game_params(sim_params_t *p, double loss, double delay_ms, double dup)
{
    sim_default_params(p);
    p->robot_count = 4;
    p->start[0] = (sim_start_t){ROBOT_TEAM_RED, 2, -700, 400, -20};
    p->start[1] = (sim_start_t){ROBOT_TEAM_RED, 4, -600, -300, 20};
    p->start[2] = (sim_start_t){ROBOT_TEAM_RED, 3, -900, -900, 180};
    p->start[3] = (sim_start_t){ROBOT_TEAM_BLUE, 2, 1700, 1000, 180};
    p->ball_x_mm = 0;
    p->ball_y_mm = 0;
    p->radio = (sim_radio_t){loss, delay_ms, dup};
    p->color_table = table;
    p->color_table_len = table_len;
}

typedef struct {
    double mean_err, max_err_after, known_frac;
    double mate_err; /* mean error of the seeing teammates' own beliefs (wm_ball) vs truth */
    double vs_mates; /* mean distance of the blind robot's ball to the nearer teammate's belief */
    int own_seen;
} blind_result_t;

static blind_result_t run_blind(sim_t *s, double loss, double delay_ms, double seconds)
{
    sim_params_t p;
    char err[256];
    game_params(&p, loss, delay_ms, 0);
    blind_result_t res = {0, 0, 0, 0, 0, 0};
    if (sim_init(s, &p, err, sizeof err) != 0) {
        printf("# sim_init: %s\n", err);
        res.mean_err = 1e9;
        return res;
    }
    robot_override_t ov;
    memset(&ov, 0, sizeof ov);
    ov.walk_valid = true; /* stands still */
    ov.head_valid = true;
    ov.head = (hal_head_t){sim_deg_to_bam(-10), 0, 0};
    robot_set_override(&s->robots[2].fw, &ov);
    const int steps = (int)(seconds * 1000);
    double sum = 0;
    int n = 0, known = 0, samples = 0;
    for (int k = 0; k < steps; k++) {
        sim_step(s);
        if (k % 500 != 499 || k < 2000) {
            continue; /* every 0.5 s after the first 2 s */
        }
        samples++;
        wm_ball_t b;
        wm_ball(&s->robots[2].fw.wm, &b);
        phys_pose_t tb;
        sim_ball(s, &tb);
        res.own_seen += s->robots[2].fw.vision_out.objects.percepts[OBJ_BALL].visible;
        if (b.source == WM_BALL_NONE) {
            continue;
        }
        known++;
        const double e = hypot(b.x_mm - tb.x_mm, b.y_mm - tb.y_mm);
        sum += e;
        n++;
        double near = 1e18;
        for (int m = 0; m < 2; m++) {
            wm_ball_t mb;
            wm_ball(&s->robots[m].fw.wm, &mb);
            res.mate_err += hypot(mb.x_mm - tb.x_mm, mb.y_mm - tb.y_mm) / 2;
            near = fmin(near, hypot(mb.x_mm - b.x_mm, mb.y_mm - b.y_mm));
        }
        res.vs_mates += near;
        res.max_err_after = fmax(res.max_err_after, e);
        printf("# t %5.1f s  wm_ball %s (%6d, %6d)  truth (%6.0f, %6.0f)  error %5.0f mm\n", (double)s->t_us * 1e-6,
               b.source == WM_BALL_TEAM ? "team" : "own ", b.x_mm, b.y_mm, tb.x_mm, tb.y_mm, e);
    }
    res.mean_err = n > 0 ? sum / n : 1e9;
    res.mate_err = n > 0 ? res.mate_err / n : 1e9;
    res.vs_mates = n > 0 ? res.vs_mates / n : 1e9;
    res.known_frac = samples > 0 ? (double)known / samples : 0;
    sim_free(s);
    return res;
}

int main(void)
{
    static sim_t s;
    sim_params_t p;
    char err[256];
    load_table();

    /* 1. The channel: 4 red robots, 2 blue, no cameras, 10 s of 8 Hz packets. */
    sim_default_params(&p);
    p.render = false;
    p.robot_count = 6;
    p.start[4] = p.start[5];
    p.start[5] = p.start[6];
    p.radio = (sim_radio_t){0.3, 200, 0.1};
    uint32_t sent = 0, lost = 0, dup = 0, delivered_red = 0, delivered_blue = 0, blue_sent = 0;
    uint32_t counts_a[4] = {0};
    for (int run = 0; run < 2; run++) {
        sim_init(&s, &p, err, sizeof err);
        /* Cameras off: robot_on_camera returns early, so feed the radio by hand: every robot's
         * firmware makes its packet as it would (link_make_packet) every 125 ms, and the packet
         * leaves as the robot's would, in an answer's radio part. */
        for (int k = 0; k < 10000; k++) {
            if (k % 125 == 0) {
                for (int i = 0; i < p.robot_count; i++) {
                    hal_commands_t answer;
                    hal_commands_clear(&answer);
                    size_t len = 0;
                    if (link_make_packet(&s.robots[i].fw.link, &s.robots[i].fw.wm, NULL, s.t_us, answer.radio.data,
                                         sizeof answer.radio.data, &len) == COMM_OK) {
                        answer.radio_valid = true;
                        answer.radio.len = (uint16_t)len;
                        (void)hal_host_apply_radio(&s.robots[i].hal, &answer);
                    }
                }
            }
            sim_step(&s);
        }
        sent = lost = dup = delivered_red = delivered_blue = blue_sent = 0;
        for (int i = 0; i < p.robot_count; i++) {
            const sim_stats_t *st = &s.robots[i].stats;
            sent += st->radio_sent;
            lost += st->radio_lost;
            dup += st->radio_duplicated;
            if (s.robots[i].team == ROBOT_TEAM_RED) {
                delivered_red += st->radio_delivered;
            } else {
                delivered_blue += st->radio_delivered;
                blue_sent += st->radio_sent;
            }
        }
        const uint32_t c[4] = {sent, lost, dup, delivered_red};
        if (run == 0) {
            memcpy(counts_a, c, sizeof c);
        } else {
            SIM_CHECK("radio_deterministic", memcmp(counts_a, c, sizeof c) == 0, "second run differs");
        }
        sim_free(&s);
    }
    /* Copies: red 4 robots x 3 mates, blue 2 x 1, 80 packets each in 10 s: 12 x 80 + 2 x 80. */
    SIM_CHECK("radio_copies_to_teammates_only", sent == 14 * 80 && blue_sent == 2 * 80,
              "copies %u (expected %u), blue %u (expected 160)", sent, 14 * 80, blue_sent);
    /* Loss 0.3 of 1120 copies: mean 336, sigma sqrt(1120 * 0.21) = 15.3; 4 sigma. */
    SIM_CHECK("radio_loss_fraction", fabs((double)lost - 336.0) < 4 * 15.3, "lost %u of %u (expected 336 +- 61)", lost,
              sent);
    /* Delivered = (sent - lost) + dup, less what is still in flight (200 ms at the end). */
    const uint32_t through = sent - lost;
    SIM_CHECK("radio_duplicates", fabs((double)dup - 0.1 * through) < 4 * sqrt(through * 0.09),
              "duplicated %u of %u delivered (expected 10 percent)", dup, through);
    SIM_CHECK("radio_delivered_counts",
              delivered_red + delivered_blue <= through + dup &&
                  delivered_red + delivered_blue + 2 * 14 * 2 >= through + dup,
              "delivered %u + %u, through %u + dup %u", delivered_red, delivered_blue, through, dup);
    printf("# channel: %u copies, %u lost (%.1f %%), %u duplicated, %u delivered\n", sent, lost, 100.0 * lost / sent,
           dup, delivered_red + delivered_blue);

    if (table_len == 0) {
        SIM_CHECK("radio_colour_table", false, "data/tables/default.cmvt not found (run from the repo root)");
        return 1;
    }
    /* 2. The blind robot, 30 % loss, 200 ms delay. */
    const blind_result_t r = run_blind(&s, 0.3, 200, 12);
    printf("# blind robot, 30%% loss, 200 ms: mean error %.0f mm vs truth (max %.0f), known %.0f %% of samples; "
           "the seeing teammates' own beliefs err %.0f mm; blind vs nearer teammate belief %.0f mm\n",
           r.mean_err, r.max_err_after, 100 * r.known_frac, r.mate_err, r.vs_mates);
    SIM_CHECK("blind_robot_never_sees_ball", r.own_seen == 0, "it saw the ball in %d samples", r.own_seen);
    /* What radio and merge can do: carry the teammates' belief. The belief itself is only as
     * good as their localisation (see the report: 0.5-1 m pose errors today), so the truth
     * threshold is loose and the one on the transfer tight. */
    SIM_CHECK("blind_robot_knows_ball_from_team", r.known_frac >= 0.8 && r.vs_mates < 400,
              "known in %.0f %% of samples, %.0f mm from the nearer teammate's belief (thresholds 80 %%, 400 mm)",
              100 * r.known_frac, r.vs_mates);
    SIM_CHECK("blind_robot_ball_error_vs_truth", r.mean_err < 1500 && r.mean_err < r.mate_err + 400,
              "mean error %.0f mm vs truth (threshold 1500 mm and teammates' own %.0f + 400 mm)", r.mean_err,
              r.mate_err);
    const blind_result_t none = run_blind(&s, 1.0, 200, 6);
    SIM_CHECK("blind_robot_without_radio_knows_nothing", none.known_frac == 0.0,
              "known in %.0f %% of samples with every packet lost", 100 * none.known_frac);
    return simtest_failed ? 1 : 0;
}
