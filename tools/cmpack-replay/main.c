/*
 * cmpack-replay LOG [--out DIR] [--video FILE] [--sheet-every S] [--quiet]
 *
 * The field view of a recorded game from its LCM log alone (lcm-logplayer's format, as
 * cmpack-sim --log writes it): the true robot poses (ROBOT_POSE), the ball (BALL), the score
 * (SCORE) and the referee's game state and penalties (GAME_STATE, host_sim/lcm/game_state_t.lcm).
 * One picture per ROBOT_POSE instant (every 100 ms of game time): a PNG sheet every
 * --sheet-every seconds under DIR (field_MMMMMMM.png, game time in ms) and every picture into
 * the video, an MP4 (H.264, 10 frames a second, so the video's duration is the game's) made
 * by Debian's ffmpeg reading raw frames on a pipe. Prints the frames and the video's length.
 * Exit status 0, 1 (a file could not be read or written, ffmpeg failed), 2 (usage).
 */
#define _POSIX_C_SOURCE 200809L
#include <cairo.h>
#include <errno.h>
#include <lcm/eventlog.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cmpack_ball_t.h"
#include "cmpack_game_state_t.h"
#include "cmpack_robot_pose_t.h"
#include "cmpack_score_t.h"
#include "field/field.h"

#define RP_MAX_ROBOTS 16
#define RP_SCALE 0.12 /* pixels per mm */
#define RP_MARGIN_PX 30
#define RP_TEXT_PX 34
#define RP_FPS 10

typedef struct {
    bool seen;
    int team, number;
    double x, y, th;
    int penalty; /* hal_penalty_t */
    int penalty_secs;
} rp_robot_t;

typedef struct {
    int64_t t_us;
    rp_robot_t robots[RP_MAX_ROBOTS];
    double ball_x, ball_y;
    int score[2];
    bool have_game;
    cmpack_game_state_t game;
} rp_state_t;

static const char *const rp_states[] = {"INITIAL", "READY", "SET", "PLAYING", "FINISHED"};
static const char *const rp_pens[] = {"", "illegal defender", "ball holding", "pushing", "leaving the field"};

static void rp_px(double x, double y, double *px, double *py)
{
    *px = RP_MARGIN_PX + (x + field_2004.length_mm / 2.0 + 300) * RP_SCALE;
    *py = RP_TEXT_PX + RP_MARGIN_PX + (field_2004.width_mm / 2.0 - y) * RP_SCALE;
}

static void rp_size(int *w, int *h)
{
    /* Even sizes: the video's 4:2:0 chroma needs them. */
    *w = 2 * (int)ceil((2 * RP_MARGIN_PX + (field_2004.length_mm + 600) * RP_SCALE) / 2);
    *h = 2 * (int)ceil((RP_TEXT_PX + 2 * RP_MARGIN_PX + field_2004.width_mm * RP_SCALE) / 2);
}

static void rp_field(cairo_t *cr)
{
    const field_t *f = &field_2004;
    cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
    cairo_paint(cr);
    double x0, y0, x1, y1;
    rp_px(-f->length_mm / 2.0, f->width_mm / 2.0, &x0, &y0);
    rp_px(f->length_mm / 2.0, -f->width_mm / 2.0, &x1, &y1);
    cairo_set_source_rgb(cr, 0.10, 0.50, 0.15);
    cairo_rectangle(cr, x0, y0, x1 - x0, y1 - y0);
    cairo_fill(cr);
    for (int g = 0; g < FIELD_GOAL_COUNT; g++) {
        const field_goal_t *gl = &f->goals[g];
        double a, b, c, d;
        const double back = gl->end_x_mm + (gl->end_x_mm > 0 ? gl->depth_mm : -gl->depth_mm);
        rp_px(fmin(gl->end_x_mm, back), gl->width_mm / 2.0, &a, &b);
        rp_px(fmax(gl->end_x_mm, back), -gl->width_mm / 2.0, &c, &d);
        if (gl->color == FIELD_CLASS_CYAN) {
            cairo_set_source_rgb(cr, 0.3, 0.8, 0.95);
        } else {
            cairo_set_source_rgb(cr, 0.95, 0.85, 0.1);
        }
        cairo_rectangle(cr, a, b, c - a, d - b);
        cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_set_line_width(cr, 2);
    cairo_rectangle(cr, x0, y0, x1 - x0, y1 - y0);
    cairo_stroke(cr);
    for (int i = 0; i < f->line_count; i++) {
        double ax, ay, bx, by;
        rp_px(f->lines[i].a.x_mm, f->lines[i].a.y_mm, &ax, &ay);
        rp_px(f->lines[i].b.x_mm, f->lines[i].b.y_mm, &bx, &by);
        cairo_move_to(cr, ax, ay);
        cairo_line_to(cr, bx, by);
    }
    cairo_stroke(cr);
    double cx, cy;
    rp_px(0, 0, &cx, &cy);
    cairo_arc(cr, cx, cy, f->center_circle_radius_mm * RP_SCALE, 0, 2 * M_PI);
    cairo_stroke(cr);
}

static void rp_robot(cairo_t *cr, const rp_robot_t *r)
{
    double px, py;
    rp_px(r->x, r->y, &px, &py);
    cairo_save(cr);
    cairo_translate(cr, px, py);
    cairo_rotate(cr, -r->th);
    cairo_rectangle(cr, -110 * RP_SCALE, -80 * RP_SCALE, 220 * RP_SCALE, 160 * RP_SCALE);
    if (r->team == 0) {
        cairo_set_source_rgb(cr, 0.9, 0.15, 0.15);
    } else {
        cairo_set_source_rgb(cr, 0.2, 0.3, 0.95);
    }
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1);
    cairo_stroke(cr);
    cairo_arc(cr, 140 * RP_SCALE, 0, 45 * RP_SCALE, 0, 2 * M_PI);
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_fill(cr);
    cairo_restore(cr);
    char num[8];
    snprintf(num, sizeof num, "%d", r->number);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_move_to(cr, px - 4, py + 5);
    cairo_show_text(cr, num);
}

static void rp_draw(cairo_t *cr, const rp_state_t *st)
{
    rp_field(cr);
    int penalised = 0;
    for (int i = 0; i < RP_MAX_ROBOTS; i++) {
        const rp_robot_t *r = &st->robots[i];
        if (!r->seen) {
            continue;
        }
        if (r->penalty != 0) {
            penalised++;
            continue; /* off the field: listed in the text line instead */
        }
        rp_robot(cr, r);
    }
    double bx, by;
    rp_px(st->ball_x, st->ball_y, &bx, &by);
    cairo_arc(cr, bx, by, fmax(3.0, field_2004.ball_radius_mm * RP_SCALE), 0, 2 * M_PI);
    cairo_set_source_rgb(cr, 1.0, 0.5, 0.0);
    cairo_fill(cr);
    char line[256];
    cairo_set_font_size(cr, 14);
    cairo_set_source_rgb(cr, 1, 1, 1);
    if (st->have_game) {
        const cmpack_game_state_t *g = &st->game;
        const double left = fmax(0.0, g->half_s - g->clock_s);
        snprintf(line, sizeof line, "red %d : %d blue   half %d  %d:%02d  %s  kick-off %s   t = %.1f s", st->score[0],
                 st->score[1], g->half, (int)left / 60, (int)left % 60,
                 g->state >= 0 && g->state < 5 ? rp_states[g->state] : "?", g->kickoff_team ? "blue" : "red",
                 (double)st->t_us * 1e-6);
    } else {
        snprintf(line, sizeof line, "red %d : %d blue   t = %.1f s", st->score[0], st->score[1],
                 (double)st->t_us * 1e-6);
    }
    cairo_move_to(cr, 10, 20);
    cairo_show_text(cr, line);
    if (penalised > 0) {
        size_t n = (size_t)snprintf(line, sizeof line, "off the field:");
        for (int i = 0; i < RP_MAX_ROBOTS && n < sizeof line; i++) {
            const rp_robot_t *r = &st->robots[i];
            if (r->seen && r->penalty > 0 && r->penalty < 5) {
                n += (size_t)snprintf(line + n, sizeof line - n, "  %s %d (%s, %d s)", r->team ? "blue" : "red",
                                      r->number, rp_pens[r->penalty], r->penalty_secs);
            }
        }
        int w, h;
        rp_size(&w, &h);
        cairo_set_font_size(cr, 12);
        cairo_move_to(cr, 10, h - 8);
        cairo_show_text(cr, line);
    }
}

static int rp_robot_slot(int team, int number)
{
    const int k = team * 8 + number - 1;
    return team >= 0 && team < 2 && number >= 1 && number <= 8 ? k : -1;
}

static void rp_apply_game(rp_state_t *st)
{
    const cmpack_game_state_t *g = &st->game;
    for (int i = 0; i < g->robot_count && i < 8; i++) {
        const int k = rp_robot_slot(g->robot_team[i], g->robot_number[i]);
        if (k >= 0) {
            st->robots[k].penalty = g->penalty[i];
            st->robots[k].penalty_secs = g->penalty_secs[i];
        }
    }
}

static const char usage[] = "usage: cmpack-replay LOG [--out DIR] [--video FILE.mp4] [--sheet-every S] [--quiet]\n";

int main(int argc, char **argv)
{
    const char *log_path = NULL, *out_dir = NULL, *video = NULL;
    double sheet_every_s = 60;
    int quiet = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
            out_dir = argv[++i];
        } else if (strcmp(argv[i], "--video") == 0 && i + 1 < argc) {
            video = argv[++i];
        } else if (strcmp(argv[i], "--sheet-every") == 0 && i + 1 < argc) {
            char *end;
            sheet_every_s = strtod(argv[++i], &end);
            if (*end != '\0' || !(sheet_every_s > 0)) {
                fprintf(stderr, "cmpack-replay: --sheet-every '%s' is not a positive number\n", argv[i]);
                return 2;
            }
        } else if (strcmp(argv[i], "--quiet") == 0) {
            quiet = 1;
        } else if (strcmp(argv[i], "--help") == 0) {
            fputs(usage, stdout);
            return 0;
        } else if (argv[i][0] != '-' && log_path == NULL) {
            log_path = argv[i];
        } else {
            fprintf(stderr, "cmpack-replay: unknown or incomplete option '%s'\n%s", argv[i], usage);
            return 2;
        }
    }
    if (log_path == NULL) {
        fputs(usage, stderr);
        return 2;
    }
    lcm_eventlog_t *log = lcm_eventlog_create(log_path, "r");
    if (log == NULL) {
        fprintf(stderr, "cmpack-replay: cannot read %s: %s\n", log_path, strerror(errno));
        return 1;
    }
    if (out_dir != NULL && mkdir(out_dir, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "cmpack-replay: cannot create %s: %s\n", out_dir, strerror(errno));
        lcm_eventlog_destroy(log);
        return 1;
    }
    int w, h;
    rp_size(&w, &h);
    cairo_surface_t *surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
    cairo_t *cr = cairo_create(surf);
    FILE *ff = NULL;
    if (video != NULL) {
        char cmd[4096];
        /* Raw BGRA words (cairo's RGB24 on a little-endian machine) in, H.264 out, one thread. */
        snprintf(cmd, sizeof cmd,
                 "ffmpeg -loglevel error -y -f rawvideo -pix_fmt bgra -s %dx%d -r %d -i - -c:v libx264 "
                 "-preset veryfast -threads 1 -pix_fmt yuv420p -r %d '%s'",
                 w, h, RP_FPS, RP_FPS, video);
        ff = popen(cmd, "w");
        if (ff == NULL) {
            fprintf(stderr, "cmpack-replay: cannot start ffmpeg: %s\n", strerror(errno));
            return 1;
        }
    }
    static rp_state_t st;
    memset(&st, 0, sizeof st);
    int64_t pending_us = -1; /* a ROBOT_POSE instant whose picture is not out yet */
    int64_t next_sheet_us = 0;
    long frames = 0, sheets = 0, events = 0, bad = 0;
    int rc = 0;
    for (;;) {
        lcm_eventlog_event_t *ev = lcm_eventlog_read_next_event(log);
        const int64_t t = ev != NULL ? ev->timestamp : INT64_MAX;
        /* Every message of an instant comes before the next instant's: its picture is due. */
        if (pending_us >= 0 && t > pending_us) {
            st.t_us = pending_us;
            rp_draw(cr, &st);
            cairo_surface_flush(surf);
            if (ff != NULL) {
                const unsigned char *px = cairo_image_surface_get_data(surf);
                const int stride = cairo_image_surface_get_stride(surf);
                for (int y = 0; y < h && rc == 0; y++) {
                    if (fwrite(px + (size_t)y * (size_t)stride, 4, (size_t)w, ff) != (size_t)w) {
                        fprintf(stderr, "cmpack-replay: ffmpeg stopped taking frames\n");
                        rc = 1;
                    }
                }
            }
            frames++;
            if (out_dir != NULL && pending_us >= next_sheet_us) {
                next_sheet_us += (int64_t)llround(sheet_every_s * 1e6);
                char path[4096];
                snprintf(path, sizeof path, "%s/field_%07lld.png", out_dir, (long long)(pending_us / 1000));
                if (cairo_surface_write_to_png(surf, path) != CAIRO_STATUS_SUCCESS) {
                    fprintf(stderr, "cmpack-replay: cannot write %s\n", path);
                    rc = 1;
                }
                sheets++;
            }
            pending_us = -1;
            if (!quiet && frames % 3000 == 0) {
                fprintf(stderr, "cmpack-replay: %ld frames, %.0f s of game\n", frames, (double)st.t_us * 1e-6);
            }
        }
        if (ev == NULL || rc != 0) {
            if (ev != NULL) {
                lcm_eventlog_free_event(ev);
            }
            break;
        }
        events++;
        if (strcmp(ev->channel, "ROBOT_POSE") == 0) {
            cmpack_robot_pose_t m;
            if (cmpack_robot_pose_t_decode(ev->data, 0, ev->datalen, &m) >= 0) {
                const int k = rp_robot_slot(m.team, m.number);
                if (k >= 0) {
                    rp_robot_t *r = &st.robots[k];
                    r->seen = true;
                    r->team = m.team;
                    r->number = m.number;
                    r->x = m.true_x_mm;
                    r->y = m.true_y_mm;
                    r->th = m.true_heading_rad;
                    pending_us = ev->timestamp;
                }
            } else {
                bad++;
            }
        } else if (strcmp(ev->channel, "BALL") == 0) {
            cmpack_ball_t m;
            if (cmpack_ball_t_decode(ev->data, 0, ev->datalen, &m) >= 0) {
                st.ball_x = m.x_mm;
                st.ball_y = m.y_mm;
            } else {
                bad++;
            }
        } else if (strcmp(ev->channel, "SCORE") == 0) {
            cmpack_score_t m;
            if (cmpack_score_t_decode(ev->data, 0, ev->datalen, &m) >= 0) {
                st.score[0] = m.red;
                st.score[1] = m.blue;
            } else {
                bad++;
            }
        } else if (strcmp(ev->channel, "GAME_STATE") == 0) {
            if (cmpack_game_state_t_decode(ev->data, 0, ev->datalen, &st.game) >= 0) {
                st.have_game = true;
                st.score[0] = st.game.score_red;
                st.score[1] = st.game.score_blue;
                rp_apply_game(&st);
            } else {
                bad++;
            }
        }
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
    cairo_destroy(cr);
    cairo_surface_destroy(surf);
    if (ff != NULL && pclose(ff) != 0 && rc == 0) {
        fprintf(stderr, "cmpack-replay: ffmpeg failed making %s\n", video);
        rc = 1;
    }
    printf("cmpack-replay: %ld events (%ld undecodable), %ld frames at %d fps (%.1f s)", events, bad, frames, RP_FPS,
           (double)frames / RP_FPS);
    if (out_dir != NULL) {
        printf(", %ld field sheets under %s", sheets, out_dir);
    }
    if (video != NULL && rc == 0) {
        printf(", video %s", video);
    }
    printf("\n");
    return rc;
}
