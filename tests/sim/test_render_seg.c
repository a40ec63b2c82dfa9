/* test_render_seg.c - the pictures' segmented panel is the firmware's view: draw_robot_classes
 * equals a table lookup done here by the formula of vision/seg.h (cell = (Y>>4)<<12 | (U>>2)<<6
 * | V>>2), the trained default table agrees with the renderer's truth on most non-edge pixels,
 * and the PNG sheet shows those classes in the colours of data/colors.txt (parsed here). */
#include <cairo.h>
#include <stdlib.h>
#include <string.h>

#include "draw.h"
#include "simtest.h"


/* data/colors.txt: `id (r g b) ...` per class line. */
static int colors(uint8_t rgb[FIELD_CLASS_COUNT][3])
{
    FILE *fp = fopen("data/colors.txt", "r");
    if (fp == NULL) {
        return 0;
    }
    char line[256];
    int n = 0;
    while (fgets(line, sizeof line, fp) != NULL) {
        int id, r, g, b;
        if (line[0] != '#' && sscanf(line, "%d (%d %d %d)", &id, &r, &g, &b) == 4 && id >= 0 &&
            id < FIELD_CLASS_COUNT) {
            rgb[id][0] = (uint8_t)r, rgb[id][1] = (uint8_t)g, rgb[id][2] = (uint8_t)b;
            n++;
        }
    }
    fclose(fp);
    return n;
}

int main(void)
{
    static uint8_t table[1 << 17];
    static sim_t s;
    sim_params_t p;
    sim_default_params(&p);
    p.color_table = table;
    p.color_table_len = sim_read_file("data/tables/default.cmvt", table, sizeof table);
    char err[256];
    if (p.color_table_len == 0 || sim_init(&s, &p, err, sizeof err) != 0) {
        SIM_CHECK("setup", 0, "no default colour table or sim_init failed");
        return 1;
    }
    /* Play one second so the cameras see the ball, robots, lines and the walls. */
    while (s.t_us < 1000000) {
        sim_step(&s);
    }
    uint8_t seg[RENDER_PIXELS] __attribute__((aligned(4)));
    long lookups_differ = 0, compared = 0, agree = 0;
    int ok_all = 1;
    for (int i = 0; i < p.robot_count; i++) {
        ok_all &= draw_robot_classes(&s, i, seg) == 0;
        const render_image_t *im = &s.images[i];
        const uint8_t *cells = s.robots[i].fw.vision.table.cells;
        for (int j = 0; j < RENDER_H; j++) {
            for (int x = 0; x < RENDER_W; x++) {
                const int q = j * RENDER_W + x;
                const uint32_t cell = ((uint32_t)im->y[q] >> 4) << 12 | ((uint32_t)im->u[q] >> 2) << 6 |
                                      (uint32_t)im->v[q] >> 2;
                lookups_differ += seg[q] != cells[cell];
                const uint8_t c = im->cls[q];
                const int edge = x == 0 || j == 0 || x + 1 == RENDER_W || j + 1 == RENDER_H || im->cls[q - 1] != c ||
                                 im->cls[q + 1] != c || im->cls[q - RENDER_W] != c || im->cls[q + RENDER_W] != c;
                if (!edge) {
                    compared++;
                    agree += seg[q] == c;
                }
            }
        }
    }
    SIM_CHECK("segmented_panel_is_table_lookup", ok_all && lookups_differ == 0,
              "%ld pixels differ from the seg.h lookup (all robots had a table: %d)", lookups_differ, ok_all);
    SIM_CHECK("default_table_agrees_with_truth", compared > 0 && agree * 100 >= compared * 90,
              "%ld of %ld non-edge pixels agree", agree, compared);
    /* Blind robot: no table, no segmentation. */
    s.robots[0].fw.vision.table.loaded = false;
    SIM_CHECK("no_table_no_segmentation", draw_robot_classes(&s, 0, seg) == -1, "returned an image without a table");
    s.robots[0].fw.vision.table.loaded = true;

    /* The sheet: the segmentation panel of robot 1 (second panel of the first row) shows its
     * classes in the colours of data/colors.txt. Layout by hand from draw.c's description:
     * 4 panels of (2 x 208 + 8) px per row under the field view and its 46 px legend band, the
     * field view (5000 x 3300 mm) scaled to the sheet width; images 18 px under the panel top,
     * class image at +208. */
    uint8_t pal[FIELD_CLASS_COUNT][3];
    const int n_colors = colors(pal);
    /* In the build folder the tests run from (tests/sim/run.sh passes BUILD; make coverage's is
     * build/cov). */
    char path[512];
    const char *build = getenv("BUILD");
    snprintf(path, sizeof path, "%s/host/simtests/test_render_seg.png",
             build != NULL && build[0] != '\0' ? build : "build");
    char werr[256];
    const int wrote = draw_sheet_png(&s, path, werr, sizeof werr) == 0;
    cairo_surface_t *img = wrote ? cairo_image_surface_create_from_png(path) : NULL;
    long px_bad = 0, px_n = 0;
    if (img != NULL && cairo_surface_status(img) == CAIRO_STATUS_SUCCESS) {
        const int width = 4 * (2 * RENDER_W + 8);
        const int fh = (int)(3300.0 * width / 5000.0);
        const int x0 = (2 * RENDER_W + 8) + RENDER_W, y0 = fh + 46 + 18;
        draw_robot_classes(&s, 1, seg);
        cairo_surface_flush(img);
        const unsigned char *data = cairo_image_surface_get_data(img);
        const int stride = cairo_image_surface_get_stride(img);
        for (int j = 0; j < RENDER_H; j += 3) {
            for (int x = 0; x < RENDER_W; x += 3) {
                const uint32_t v = *(const uint32_t *)(const void *)(data + (y0 + j) * stride + 4 * (x0 + x));
                const uint8_t *c = pal[seg[j * RENDER_W + x]];
                px_n++;
                px_bad += ((v >> 16) & 255) != c[0] || ((v >> 8) & 255) != c[1] || (v & 255) != c[2];
            }
        }
    }
    SIM_CHECK("sheet_shows_segmentation_in_palette", n_colors == FIELD_CLASS_COUNT && px_n > 0 && px_bad == 0,
              "%ld of %ld sampled pixels off the palette (colours read: %d, png %s)", px_bad, px_n, n_colors,
              img != NULL ? "read" : "missing");
    if (img != NULL) {
        cairo_surface_destroy(img);
    }
    sim_free(&s);
    return simtest_failed ? 1 : 0;
}
