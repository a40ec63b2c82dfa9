/* wl_plot.h - the GA learning curve as a PNG (cairo): best and mean fitness per generation and
 * the hand-tuned gait's speed as a reference line. */
#ifndef WL_PLOT_H
#define WL_PLOT_H

#include "ga.h"

/* Returns 0, or -1 if the PNG could not be written. `hand_speed` <= 0: no reference line. */
int wl_plot_curve(const ga_t *ga, double hand_speed, const char *title, const char *png_path);

#endif /* WL_PLOT_H */
