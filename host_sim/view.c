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

view_t *view_open(const view_params_t *p, const sim_t *s, char *err, size_t err_len)
{
    (void)p;
    (void)s;
    snprintf(err, err_len, "--view: this build has no SDL2 (install libsdl2-dev and rebuild); running headless");
    return NULL;
}

int view_frame(view_t *v, const sim_t *s)
{
    (void)v;
    (void)s;
    return 0;
}

void view_close(view_t *v) { (void)v; }

#else

#include <SDL.h>
#include <cairo.h>
#include <time.h>

#include "draw.h"

#define VIEW_SPEED_MIN (1.0 / 8.0)
#define VIEW_SPEED_MAX 64.0
#define VIEW_BEHIND_S 2.0   /* further behind the chosen speed than this (a slow machine): stop catching up */
#define VIEW_DRAW_SHARE 0.5 /* drawing takes at most this share of wall time (a slow machine draws less often) */

/* Drawing: cairo paints the sheet (draw.h) at the window's own size straight into the window's
 * surface (SDL_GetWindowSurface: on X11 a shared-memory image), so nothing is scaled or copied
 * after it and the picture always fits the window as it is now, whatever size the window
 * manager gave it. The sheet's static layer (field, legend) is kept at that size and painted
 * under the moving parts. A software renderer's texture scaling cost 30-50 ms a frame. */
struct view {
    view_params_t p;
    SDL_Window *win;
    SDL_Surface *conv;   /* drawn here and blitted when the window's pixels are not XRGB8888 */
    cairo_surface_t *bg; /* the static layer at bg_w x bg_h, for the whole-sheet view */
    int bg_w, bg_h;
    double speed;             /* 0: unlimited */
    int paused, quit, follow; /* follow: robot index shown large, -1 none */
    double wall_anchor;       /* pacing: game time game_anchor_us is due at wall time wall_anchor */
    int64_t game_anchor_us;
    double next_draw, draw_cost_s;
    double sum_draw_s, opened_s;
    long frames;
    int stats; /* CMPACK_VIEW_STATS set: a line per frame and a summary at the end */
};

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The window's first size: the sheet scaled down to fit the display (or max_w x max_h). */
static void first_size(const view_params_t *p, const sim_t *s, int *w, int *h)
{
    int sw = 1200, sh = 900;
    (void)draw_sheet_size(s, DRAW_CLASSES_FIRMWARE, &sw, &sh);
    int mw = p->max_w, mh = p->max_h;
    SDL_Rect r;
    if ((mw <= 0 || mh <= 0) && SDL_GetDisplayUsableBounds(0, &r) == 0) {
        mw = mw > 0 ? mw : r.w - 40;
        mh = mh > 0 ? mh : r.h - 60;
    }
    mw = mw > 200 ? mw : 1200;
    mh = mh > 200 ? mh : 900;
    double k = 1.0;
    if (sw * k > mw) {
        k = (double)mw / sw;
    }
    if (sh * k > mh) {
        k = (double)mh / sh;
    }
    *w = (int)(sw * k);
    *h = (int)(sh * k);
}

view_t *view_open(const view_params_t *p, const sim_t *s, char *err, size_t err_len)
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
    v->stats = getenv("CMPACK_VIEW_STATS") != NULL;
    /* Created at the sheet's size from the start: a window resized after it was shown is drawn
     * at its old size until the resize arrives (the first second came out cropped). */
    int w, h;
    first_size(&v->p, s, &w, &h);
    v->win = SDL_CreateWindow("cmpack-sim", SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, w, h, SDL_WINDOW_RESIZABLE);
    if (v->win == NULL || SDL_GetWindowSurface(v->win) == NULL) {
        snprintf(err, err_len, "--view: cannot create the window (SDL: %s); running headless", SDL_GetError());
        view_close(v);
        return NULL;
    }
    v->wall_anchor = now_s();
    v->opened_s = v->wall_anchor;
    v->next_draw = v->wall_anchor;
    return v;
}

void view_close(view_t *v)
{
    if (v == NULL) {
        return;
    }
    if (v->stats && v->frames > 0) {
        const double t = now_s() - v->opened_s;
        fprintf(stderr, "view: %ld frames in %.1f s (%.1f a second), drawing %.1f ms a frame on average\n", v->frames,
                t, (double)v->frames / t, 1e3 * v->sum_draw_s / (double)v->frames);
    }
    if (v->bg != NULL) {
        cairo_surface_destroy(v->bg);
    }
    if (v->conv != NULL) {
        SDL_FreeSurface(v->conv);
    }
    if (v->win != NULL) {
        SDL_DestroyWindow(v->win);
    }
    free(v);
    SDL_Quit();
}

/* Robot i's camera | segmentation panel on the sheet, from draw.c's own layout. */
static SDL_Rect panel_rect(const sim_t *s, int i)
{
    SDL_Rect r = {0, 0, 0, 0};
    (void)draw_sheet_panel(s, DRAW_CLASSES_FIRMWARE, i, &r.x, &r.y, &r.w, &r.h);
    return r;
}

/* Scales the sheet rectangle src to fit the box (bx, by, bw, bh), centred: cr's transform and
 * clip are set so that drawing in sheet pixels lands there. */
static void fit_region(cairo_t *cr, const SDL_Rect *src, double bx, double by, double bw, double bh)
{
    double k = bw / src->w;
    if (src->h * k > bh) {
        k = bh / src->h;
    }
    const double x = bx + (bw - src->w * k) / 2, y = by + (bh - src->h * k) / 2;
    cairo_rectangle(cr, x, y, src->w * k, src->h * k);
    cairo_clip(cr);
    cairo_translate(cr, x, y);
    cairo_scale(cr, k, k);
    cairo_translate(cr, -src->x, -src->y);
}

/* The static layer of the whole sheet at w x h (window background around it), kept until the
 * window's size changes. */
static cairo_surface_t *background(view_t *v, const sim_t *s, const SDL_Rect *sheet, int w, int h)
{
    if (v->bg != NULL && v->bg_w == w && v->bg_h == h) {
        return v->bg;
    }
    if (v->bg != NULL) {
        cairo_surface_destroy(v->bg);
    }
    v->bg = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
    v->bg_w = w;
    v->bg_h = h;
    cairo_t *cr = cairo_create(v->bg);
    cairo_set_source_rgb(cr, 38 / 255.0, 38 / 255.0, 38 / 255.0);
    cairo_paint(cr);
    fit_region(cr, sheet, 0, 0, w, h);
    draw_sheet_cairo(cr, s, DRAW_CLASSES_FIRMWARE, DRAW_LAYER_STATIC, DRAW_PANELS_NONE);
    cairo_destroy(cr);
    return v->bg;
}

/* Paints the view into w x h pixels of XRGB8888 (stride bytes a row). */
static void paint(view_t *v, const sim_t *s, unsigned char *px, int w, int h, int stride)
{
    cairo_surface_t *cs = cairo_image_surface_create_for_data(px, CAIRO_FORMAT_RGB24, w, h, stride);
    cairo_t *cr = cairo_create(cs);
    SDL_Rect sheet = {0, 0, 0, 0};
    (void)draw_sheet_size(s, DRAW_CLASSES_FIRMWARE, &sheet.w, &sheet.h);
    if (v->follow >= 0 && v->follow < s->p.robot_count && s->images != NULL) {
        /* Robot's camera | segmentation across the top 60 %, the field (and legend) below it. */
        cairo_set_source_rgb(cr, 38 / 255.0, 38 / 255.0, 38 / 255.0);
        cairo_paint(cr);
        const SDL_Rect cam = panel_rect(s, v->follow);
        const SDL_Rect field = {0, 0, sheet.w, panel_rect(s, 0).y};
        cairo_save(cr);
        fit_region(cr, &cam, 0, 0, w, h * 0.6);
        draw_sheet_cairo(cr, s, DRAW_CLASSES_FIRMWARE, DRAW_LAYER_ALL, v->follow);
        cairo_restore(cr);
        cairo_save(cr);
        fit_region(cr, &field, 0, h * 0.6, w, h * 0.4);
        draw_sheet_cairo(cr, s, DRAW_CLASSES_FIRMWARE, DRAW_LAYER_ALL, DRAW_PANELS_NONE);
        cairo_restore(cr);
    } else {
        cairo_set_source_surface(cr, background(v, s, &sheet, w, h), 0, 0);
        cairo_paint(cr);
        fit_region(cr, &sheet, 0, 0, w, h);
        draw_sheet_cairo(cr, s, DRAW_CLASSES_FIRMWARE, DRAW_LAYER_DYNAMIC, DRAW_PANELS_ALL);
    }
    cairo_destroy(cr);
    cairo_surface_flush(cs);
    cairo_surface_destroy(cs);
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

static void draw(view_t *v, const sim_t *s)
{
    const double t0 = now_s();
    SDL_Surface *ws = SDL_GetWindowSurface(v->win); /* a new one after each resize */
    if (ws == NULL) {
        return;
    }
    const Uint32 fmt = ws->format->format;
    SDL_Surface *target = ws;
    if (fmt != SDL_PIXELFORMAT_RGB888 && fmt != SDL_PIXELFORMAT_ARGB8888) {
        if (v->conv == NULL || v->conv->w != ws->w || v->conv->h != ws->h) {
            if (v->conv != NULL) {
                SDL_FreeSurface(v->conv);
            }
            v->conv = SDL_CreateRGBSurfaceWithFormat(0, ws->w, ws->h, 32, SDL_PIXELFORMAT_RGB888);
            if (v->conv == NULL) {
                return;
            }
        }
        target = v->conv;
    }
    if (SDL_MUSTLOCK(target) && SDL_LockSurface(target) != 0) {
        return;
    }
    paint(v, s, target->pixels, target->w, target->h, target->pitch);
    if (SDL_MUSTLOCK(target)) {
        SDL_UnlockSurface(target);
    }
    if (target != ws) {
        SDL_BlitSurface(target, NULL, ws, NULL);
    }
    const double t1 = now_s();
    SDL_UpdateWindowSurface(v->win);
    set_title(v, s);
    v->draw_cost_s = now_s() - t0;
    v->sum_draw_s += v->draw_cost_s;
    v->frames++;
    if (v->stats) {
        fprintf(stderr, "view: frame %ld: %dx%d, drawing %.1f ms, presenting %.1f ms\n", v->frames, ws->w, ws->h,
                1e3 * (t1 - t0), 1e3 * (v->draw_cost_s - (t1 - t0)));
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
        } else if (e.type == SDL_WINDOWEVENT &&
                   (e.window.event == SDL_WINDOWEVENT_EXPOSED || e.window.event == SDL_WINDOWEVENT_SIZE_CHANGED)) {
            v->next_draw = 0; /* redraw at once, at the window's new size */
        }
        got = SDL_PollEvent(&e);
    }
}

/* Redraw when due, frames 1 / fps apart counted from the start of each (not from its end, which
 * took 11 of the 15 frames a second); at most VIEW_DRAW_SHARE of wall time goes to drawing,
 * and a frame that is late is not made up for. */
static void maybe_draw(view_t *v, const sim_t *s, double now)
{
    if (now >= v->next_draw) {
        draw(v, s);
        const double min_gap = v->draw_cost_s / VIEW_DRAW_SHARE;
        double next = (v->next_draw > 0 ? v->next_draw : now) + 1.0 / v->p.fps;
        next = next > now + min_gap ? next : now + min_gap;
        const double after = now_s();
        v->next_draw = next > after ? next : after;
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
