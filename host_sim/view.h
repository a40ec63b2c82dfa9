/*
 * view.h - the simulator's optional live window (cmpack-sim --view): SDL2 shows what the PNG
 * sheets show (draw.h: the top-down field with every robot's pose and belief, and each
 * robot's camera image beside its firmware segmentation), redrawn at a modest wall-clock rate,
 * and paces the game against the wall clock.
 *
 * Needs: a sim_t to read (never written: the run is the same, byte for byte, with or without
 * the window, paused or not, at any speed); SDL2 at build time (SIM_HAVE_SDL2, set by
 * host_sim.mk when pkg-config finds sdl2) and a display at run time. Without either, view_open
 * returns NULL with a one-line reason and the caller runs headless.
 * Provides: view_open / view_frame / view_close; keyboard in the window:
 *   space      pause / resume          Escape, q  quit (window close too)
 *   + / -      speed x2 / x0.5 (1/8 .. 64 x real time, then "as fast as possible")
 *   1 .. 8     robot N's camera | segmentation, large      0  back to the sheet
 * Parameters: view_params_t.
 */
#ifndef HOST_SIM_VIEW_H
#define HOST_SIM_VIEW_H

#include <stddef.h>

#include "sim.h"

typedef struct view view_t;

typedef struct {
    double fps;       /* window redraws per second of wall time (default 15) */
    double speed;     /* game seconds per wall second at start; 0 = as fast as possible */
    int max_w, max_h; /* the window is the sheet scaled down to fit in this (pixels) */
} view_params_t;

void view_default_params(view_params_t *p);

/* Opens the window at the size of s's sheet (scaled down to fit the display); NULL when SDL2 is
 * not built in, there is no display, or SDL fails: err then holds one line saying which.
 * CMPACK_VIEW_STATS in the environment: a line per frame on stderr (its size, the drawing and
 * presenting times) and, at view_close, the frame count and rate. */
view_t *view_open(const view_params_t *p, const sim_t *s, char *err, size_t err_len);

/* Call after every sim_step (cheap when nothing is due): handles the keyboard, redraws when a
 * frame is due, sleeps to hold the game at the chosen speed, and blocks while paused.
 * Returns 1 when the user asked to quit, else 0. Reads s, never writes it. */
int view_frame(view_t *v, const sim_t *s);

void view_close(view_t *v);

#endif /* HOST_SIM_VIEW_H */
