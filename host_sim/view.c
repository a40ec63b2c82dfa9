/* view.c - the live window (SDL2); see view.h. */
#define _POSIX_C_SOURCE 200809L
#include "view.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void view_default_params(view_params_t *p)
{
    p->fps = 15.0;
    p->speed = 1.0;
    p->max_w = 0; /* 0: the display's usable area */
    p->max_h = 0;
}

#ifndef SIM_HAVE_SDL2

view_t *view_open(const view_params_t *p, char *err, size_t err_len)
{
    (void)p;
    snprintf(err, err_len, "--view: this build has no SDL2 (install libsdl2-dev and rebuild); running headless");
    return NULL;
}

int view_frame(view_t *v, const sim_t *s)
{
    (void)v;
    (void)s;
    return 0;
}

void view_close(view_t *v)
{
    (void)v;
}

#else

#include <SDL.h>
#include <cairo.h>
#include <time.h>

#include "draw.h"

#define VIEW_SPEED_MIN (1.0 / 8.0)
#define VIEW_SPEED_MAX 64.0
#define VIEW_BEHIND_S 2.0 /* further behind the chosen speed than this (a slow machine): stop catching up */

struct view {
    view_params_t p;
    SDL_Window *win;
    SDL_Renderer *ren;
    SDL_Texture *tex;
    int tex_w, tex_h;
    double speed;        /* 0: unlimited */
    int paused, quit, follow; /* follow: robot index shown large, -1 none */
    double wall_anchor;  /* pacing: game time game_anchor_us is due at wall time wall_anchor */
    int64_t game_anchor_us;
    double next_draw, draw_cost_s;
    double sheet_s, upload_s; /* wall time of the last draw: the sheet, texture + present */
    double sum_draw_s;
    long frames;
    int robot_count, have_cams;
};

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

view_t *view_open(const view_params_t *p, char *err, size_t err_len)
{
    const char *drv = getenv("SDL_VIDEODRIVER");
    if (getenv("DISPLAY") == NULL && getenv("WAYLAND_DISPLAY") == NULL && drv == NULL) {
        snprintf(err, err_len, "--view: no display (DISPLAY is not set); running headless");
        return NULL;
    }
    if (SDL_Init(SDL_INIT_VIDEO) != 0) {
        snprintf(err, err_len, "--view: cannot open the display (SDL: %s); running headless", SDL_GetError());
        return NULL;
    }
    view_t *v = calloc(1, sizeof *v);
    if (v == NULL) {
        SDL_Quit();
        snprintf(err, err_len, "--view: out of memory; running headless");
        return NULL;
    }
    v->p = *p;
    if (!(v->p.fps > 0.5)) {
        v->p.fps = 15.0;
    }
    v->speed = p->speed > 0 ? p->speed : 0.0;
    v->follow = -1;
    /* Smooth scaling: the sheet is shrunk to the window, thin lines must not vanish. */
    SDL_SetHint(SDL_HINT_RENDER_SCALE_QUALITY, "1");
    v->win = SDL_CreateWindow("cmpack-sim", SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, 1200, 900,
                              SDL_WINDOW_RESIZABLE | SDL_WINDOW_HIDDEN);
    v->ren = v->win != NULL ? SDL_CreateRenderer(v->win, -1, 0) : NULL;
    if (v->ren == NULL) {
        snprintf(err, err_len, "--view: cannot create the window (SDL: %s); running headless", SDL_GetError());
        view_close(v);
        return NULL;
    }
    v->wall_anchor = now_s();
    v->next_draw = v->wall_anchor;
    return v;
}

void view_close(view_t *v)
{
    if (v == NULL) {
        return;
    }
    if (v->tex != NULL) {
        SDL_DestroyTexture(v->tex);
    }
    if (v->ren != NULL) {
        SDL_DestroyRenderer(v->ren);
    }
    if (v->win != NULL) {
        SDL_DestroyWindow(v->win);
    }
    free(v);
    SDL_Quit();
}

/* First sheet: size the window to it, scaled down to fit the display (or max_w x max_h). */
static void size_window(view_t *v, int w, int h)
{
    int mw = v->p.max_w, mh = v->p.max_h;
    SDL_Rect r;
    if ((mw <= 0 || mh <= 0) && SDL_GetDisplayUsableBounds(0, &r) == 0) {
        mw = mw > 0 ? mw : r.w - 40;
        mh = mh > 0 ? mh : r.h - 60;
    }
    mw = mw > 200 ? mw : 1200;
    mh = mh > 200 ? mh : 900;
    double k = 1.0;
    if (w * k > mw) {
        k = (double)mw / w;
    }
    if (h * k > mh) {
        k = (double)mh / h;
    }
    SDL_SetWindowSize(v->win, (int)(w * k), (int)(h * k));
    SDL_SetWindowPosition(v->win, SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED);
    SDL_ShowWindow(v->win);
}

/* The sheet layout of draw.c (4 panels a row, each (camera + one class image) + 8 wide and
 * RENDER_H + 24 high, under the field): where robot i's panel is in a w x h sheet. */
/* Robot i's camera | segmentation panel on the sheet, from draw.c's own layout. */
static SDL_Rect panel_rect(const sim_t *s, int i)
{
    SDL_Rect r = {0, 0, 0, 0};
    (void)draw_sheet_panel(s, DRAW_CLASSES_FIRMWARE, i, &r.x, &r.y, &r.w, &r.h);
    return r;
}

static void fit(int sw, int sh, int bx, int by, int bw, int bh, SDL_Rect *dst)
{
    double k = (double)bw / sw;
    if (sh * k > bh) {
        k = (double)bh / sh;
    }
    dst->w = (int)(sw * k);
    dst->h = (int)(sh * k);
    dst->x = bx + (bw - dst->w) / 2;
    dst->y = by + (bh - dst->h) / 2;
}

static void set_title(view_t *v, const sim_t *s)
{
    char speed[32], title[256];
    if (v->speed > 0) {
        snprintf(speed, sizeof speed, v->speed < 1 ? "1/%.0f x" : "%.0f x", v->speed < 1 ? 1 / v->speed : v->speed);
    } else {
        snprintf(speed, sizeof speed, "max");
    }
    snprintf(title, sizeof title,
             "cmpack-sim  %.1f s  red %d : %d blue  speed %s%s   [space pause, +/- speed, 1-8 camera, 0 sheet, q quit]",
             (double)s->t_us * 1e-6, s->score[0], s->score[1], speed, v->paused ? "  PAUSED" : "");
    SDL_SetWindowTitle(v->win, title);
}

static int ensure_texture(view_t *v, int w, int h)
{
    if (v->tex != NULL && v->tex_w == w && v->tex_h == h) {
        return 0;
    }
    if (v->tex == NULL) {
        size_window(v, w, h);
    } else {
        SDL_DestroyTexture(v->tex);
    }
    /* cairo RGB24 is a native-endian 32-bit 0x00RRGGBB word: SDL's RGB888. */
    v->tex = SDL_CreateTexture(v->ren, SDL_PIXELFORMAT_RGB888, SDL_TEXTUREACCESS_STREAMING, w, h);
    v->tex_w = w;
    v->tex_h = h;
    return v->tex != NULL ? 0 : -1;
}

/* The sheet painted straight into the locked texture. */
static int sheet_to_texture(view_t *v, const sim_t *s, int *w, int *h)
{
    void *px;
    int pitch;
    if (draw_sheet_size(s, DRAW_CLASSES_FIRMWARE, w, h) != 0 || ensure_texture(v, *w, *h) != 0 ||
        SDL_LockTexture(v->tex, NULL, &px, &pitch) != 0) {
        return -1;
    }
    const int rc = draw_sheet_into(s, DRAW_CLASSES_FIRMWARE, px, *w, *h, pitch);
    SDL_UnlockTexture(v->tex);
    return rc;
}

static void draw(view_t *v, const sim_t *s)
{
    const double t0 = now_s();
    v->robot_count = s->p.robot_count;
    v->have_cams = s->images != NULL;
    int w = 0, h = 0;
    if (sheet_to_texture(v, s, &w, &h) != 0) {
        return;
    }
    const double t1 = now_s();
    int ww, wh;
    SDL_GetRendererOutputSize(v->ren, &ww, &wh);
    SDL_SetRenderDrawColor(v->ren, 38, 38, 38, 255);
    SDL_RenderClear(v->ren);
    if (v->tex != NULL) {
        SDL_Rect dst;
        if (v->follow >= 0 && v->follow < v->robot_count && v->have_cams) {
            /* Robot's camera | segmentation across the top 60 %, the field below it. */
            const SDL_Rect src = panel_rect(s, v->follow);
            const SDL_Rect field = {0, 0, w, panel_rect(s, 0).y};
            fit(src.w, src.h, 0, 0, ww, wh * 6 / 10, &dst);
            SDL_RenderCopy(v->ren, v->tex, &src, &dst);
            fit(field.w, field.h, 0, wh * 6 / 10, ww, wh - wh * 6 / 10, &dst);
            SDL_RenderCopy(v->ren, v->tex, &field, &dst);
        } else {
            fit(w, h, 0, 0, ww, wh, &dst);
            SDL_RenderCopy(v->ren, v->tex, NULL, &dst);
        }
    }
    SDL_RenderPresent(v->ren);
    set_title(v, s);
    v->draw_cost_s = now_s() - t0;
    v->sheet_s = t1 - t0;
    v->upload_s = v->draw_cost_s - v->sheet_s;
    v->sum_draw_s += v->draw_cost_s;
    v->frames++;
    if (getenv("CMPACK_VIEW_STATS") != NULL) {
        fprintf(stderr, "view: frame %ld: sheet %.1f ms, texture + present %.1f ms\n", v->frames, 1e3 * v->sheet_s,
                1e3 * v->upload_s);
    }
}

static void reanchor(view_t *v, int64_t t_us)
{
    v->wall_anchor = now_s();
    v->game_anchor_us = t_us;
}

static void on_key(view_t *v, const SDL_Keysym *k, int64_t t_us)
{
    const SDL_Keycode c = k->sym;
    if (c == SDLK_ESCAPE || c == SDLK_q) {
        v->quit = 1;
    } else if (c == SDLK_SPACE) {
        v->paused = !v->paused;
    } else if (c == SDLK_PLUS || c == SDLK_EQUALS || c == SDLK_KP_PLUS) {
        v->speed = v->speed <= 0 ? 0 : (v->speed * 2 > VIEW_SPEED_MAX ? 0 : v->speed * 2);
    } else if (c == SDLK_MINUS || c == SDLK_KP_MINUS) {
        v->speed = v->speed <= 0 ? VIEW_SPEED_MAX : (v->speed / 2 < VIEW_SPEED_MIN ? VIEW_SPEED_MIN : v->speed / 2);
    } else if (c >= SDLK_1 && c <= SDLK_8) {
        v->follow = (int)(c - SDLK_1);
    } else if (c >= SDLK_KP_1 && c <= SDLK_KP_8) {
        v->follow = (int)(c - SDLK_KP_1);
    } else if (c == SDLK_0 || c == SDLK_KP_0) {
        v->follow = -1;
    } else {
        return;
    }
    reanchor(v, t_us);
    v->next_draw = 0; /* show the change at once */
}

static void poll(view_t *v, int64_t t_us, int wait_ms)
{
    SDL_Event e;
    int got = wait_ms > 0 ? SDL_WaitEventTimeout(&e, wait_ms) : SDL_PollEvent(&e);
    while (got) {
        if (e.type == SDL_QUIT) {
            v->quit = 1;
        } else if (e.type == SDL_KEYDOWN) {
            on_key(v, &e.key.keysym, t_us);
        } else if (e.type == SDL_WINDOWEVENT && e.window.event == SDL_WINDOWEVENT_EXPOSED) {
            v->next_draw = 0;
        }
        got = SDL_PollEvent(&e);
    }
}

/* Redraw when due; at most ~1/4 of wall time goes to drawing (a slow machine draws less often). */
static void maybe_draw(view_t *v, const sim_t *s, double now)
{
    if (now >= v->next_draw) {
        draw(v, s);
        const double gap = 1.0 / v->p.fps, min_gap = 4.0 * v->draw_cost_s;
        v->next_draw = now_s() + (gap > min_gap ? gap : min_gap);
    }
}

int view_frame(view_t *v, const sim_t *s)
{
    if (v == NULL) {
        return 0;
    }
    double now = now_s();
    if (now >= v->next_draw) {
        poll(v, s->t_us, 0);
        maybe_draw(v, s, now);
    }
    while (v->paused && !v->quit) {
        poll(v, s->t_us, 30);
        maybe_draw(v, s, now_s());
        reanchor(v, s->t_us);
    }
    if (v->speed <= 0 || v->quit) {
        return v->quit;
    }
    /* Hold the game at speed x real time; keep the window alive while waiting. */
    for (;;) {
        const double due = v->wall_anchor + (double)(s->t_us - v->game_anchor_us) * 1e-6 / v->speed;
        now = now_s();
        if (now >= due) {
            if (now - due > VIEW_BEHIND_S) {
                reanchor(v, s->t_us); /* the machine is slower than asked: no catch-up burst */
            }
            break;
        }
        const double until = due < v->next_draw ? due : v->next_draw;
        if (until > now) {
            const double d = until - now;
            struct timespec ts = {(time_t)d, (long)((d - (double)(time_t)d) * 1e9)};
            nanosleep(&ts, NULL);
        }
        if (now_s() >= v->next_draw) {
            poll(v, s->t_us, 0);
            maybe_draw(v, s, now_s());
            if (v->quit || v->paused) {
                break;
            }
        }
    }
    return v->quit;
}

#endif /* SIM_HAVE_SDL2 */
