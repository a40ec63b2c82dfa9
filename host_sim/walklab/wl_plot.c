/* wl_plot.c - learning-curve PNG; see wl_plot.h. */
#include "wl_plot.h"

#include <cairo.h>
#include <stdio.h>

#include "tool_out.h"

int wl_plot_curve(const ga_t *ga, double hand_speed, const char *title, const char *png_path)
{
    const int w = 800, h = 500, ml = 70, mr = 20, mt = 40, mb = 50;
    cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
    cairo_t *c = cairo_create(s);
    cairo_set_source_rgb(c, 1, 1, 1);
    cairo_paint(c);
    double ymax = hand_speed > 0 ? hand_speed : 1;
    for (int g = 0; g < ga->gen; g++) {
        ymax = ga->hist[g].best > ymax ? ga->hist[g].best : ymax;
    }
    ymax = ((int)(ymax / 100.0) + 1) * 100.0;
    int ng = ga->gen > 1 ? ga->gen : 2;
    double pw = w - ml - mr, ph = h - mt - mb;
#define PX(g) (ml + pw * (double)(g) / (double)(ng - 1))
#define PY(v) (mt + ph * (1.0 - ((v) < 0 ? 0 : (v)) / ymax))
    cairo_select_font_face(c, "sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(c, 12);
    cairo_set_line_width(c, 1);
    char buf[64];
    for (int iv = 0; iv * 100.0 <= ymax + 1e-9; iv++) {
        const double v = iv * 100.0;
        cairo_set_source_rgb(c, 0.88, 0.88, 0.88);
        cairo_move_to(c, ml, PY(v));
        cairo_line_to(c, w - mr, PY(v));
        cairo_stroke(c);
        cairo_set_source_rgb(c, 0, 0, 0);
        snprintf(buf, sizeof buf, "%.0f", v);
        cairo_move_to(c, 20, PY(v) + 4);
        cairo_show_text(c, buf);
    }
    int step = ng > 20 ? ng / 10 : 1;
    for (int g = 0; g < ng; g += step) {
        snprintf(buf, sizeof buf, "%d", g + 1);
        cairo_move_to(c, PX(g) - 5, h - mb + 18);
        cairo_show_text(c, buf);
    }
    cairo_move_to(c, ml + pw / 2 - 30, h - 12);
    cairo_show_text(c, "generation");
    cairo_move_to(c, 8, mt - 12);
    cairo_show_text(c, "forward speed, mm/s");
    cairo_set_font_size(c, 14);
    cairo_move_to(c, ml + 150, 22);
    cairo_show_text(c, title);
    cairo_set_source_rgb(c, 0, 0, 0);
    cairo_rectangle(c, ml, mt, pw, ph);
    cairo_stroke(c);
    if (hand_speed > 0) {
        const double dash[] = {6, 4};
        cairo_set_dash(c, dash, 2, 0);
        cairo_set_source_rgb(c, 0.2, 0.6, 0.2);
        cairo_move_to(c, ml, PY(hand_speed));
        cairo_line_to(c, w - mr, PY(hand_speed));
        cairo_stroke(c);
        cairo_set_dash(c, dash, 0, 0);
        cairo_move_to(c, w - mr - 150, PY(hand_speed) - 6);
        cairo_show_text(c, "hand-tuned gait");
    }
    const double col[2][3] = {{0.8, 0.1, 0.1}, {0.1, 0.3, 0.8}};
    for (int k = 0; k < 2; k++) {
        cairo_set_source_rgb(c, col[k][0], col[k][1], col[k][2]);
        cairo_set_line_width(c, 2);
        for (int g = 0; g < ga->gen; g++) {
            double v = k == 0 ? ga->hist[g].best : ga->hist[g].mean;
            if (g == 0) {
                cairo_move_to(c, PX(g), PY(v));
            } else {
                cairo_line_to(c, PX(g), PY(v));
            }
        }
        cairo_stroke(c);
        cairo_move_to(c, ml + 10, mt + 18 + 16 * k);
        cairo_show_text(c, k == 0 ? "best (mean of its trials)" : "population mean");
    }
#undef PX
#undef PY
    cairo_destroy(c);
    const int rc = tool_out_png("gawalk", s, png_path);
    cairo_surface_destroy(s);
    return rc;
}
