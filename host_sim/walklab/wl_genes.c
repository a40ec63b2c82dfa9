/* wl_genes.c - genome <-> walk parameters; see wl_genes.h. */
#include "wl_genes.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

const wl_gene_range_t wl_gene_ranges[WLG_COUNT] = {
    {"period_ms", 200, 700},
    {"height_mm", 70, 120},
    {"pitch_deg", -5, 15},
    {"hop_mm", 0, 10},
    {"vx_cmd_mm_s", 100, 600},
    {"front_neutral_x_mm", -30, 40},
    {"front_lift_phase", 0, 0.3},
    {"front_swing_frac", 0.3, 0.7},
    {"front_lift_vz_mm_s", 0, 900},
    {"front_down_vz_mm_s", -900, 0},
    {"front_lift_vx_mm_s", -600, 400},
    {"front_down_vx_mm_s", -600, 400},
    {"hind_neutral_x_mm", -40, 30},
    {"hind_lift_phase", 0, 0.3},
    {"hind_swing_frac", 0.3, 0.7},
    {"hind_lift_vz_mm_s", 0, 900},
    {"hind_down_vz_mm_s", -900, 0},
    {"hind_lift_vx_mm_s", -600, 400},
    {"hind_down_vx_mm_s", -600, 400},
};

static double value(const double *g, int i)
{
    double u = g[i] < 0 ? 0 : (g[i] > 1 ? 1 : g[i]);
    return wl_gene_ranges[i].lo + u * (wl_gene_ranges[i].hi - wl_gene_ranges[i].lo);
}

static int32_t r32(double v) { return (int32_t)lround(v); }

void wl_genes_to_params(const double *g, walk_params_t *p, int32_t *vx_cmd_mm_s)
{
    walk_default_params(p);
    p->period_us = r32(value(g, WLG_PERIOD) * 1000.0);
    p->height_mm = r32(value(g, WLG_HEIGHT));
    p->pitch_bam = r32(value(g, WLG_PITCH) * 65536.0 / 360.0);
    p->hop_mm = r32(value(g, WLG_HOP));
    p->max_vx_mm_s = 600;
    *vx_cmd_mm_s = r32(value(g, WLG_VX));
    for (int k = 0; k < WALK_PAIR_COUNT; k++) {
        int b = k == 0 ? WLG_F_NX : WLG_H_NX;
        walk_leg_params_t *l = &p->leg[k];
        l->neutral_x_mm = r32(value(g, b));
        double lift = value(g, b + 1), swing = value(g, b + 2);
        l->lift_phase_q16 = r32(lift * 65536.0);
        l->down_phase_q16 = r32((lift + swing) * 65536.0);
        l->lift_vel_mm_s[0] = r32(value(g, b + 5));
        l->lift_vel_mm_s[1] = 0;
        l->lift_vel_mm_s[2] = r32(value(g, b + 3));
        l->down_vel_mm_s[0] = r32(value(g, b + 6));
        l->down_vel_mm_s[1] = 0;
        l->down_vel_mm_s[2] = r32(value(g, b + 4));
    }
}

static double gene_of(int i, double v)
{
    return (v - wl_gene_ranges[i].lo) / (wl_gene_ranges[i].hi - wl_gene_ranges[i].lo);
}

void wl_hand_genes(double *g)
{
    walk_params_t p;
    walk_default_params(&p);
    g[WLG_PERIOD] = gene_of(WLG_PERIOD, p.period_us / 1000.0);
    g[WLG_HEIGHT] = gene_of(WLG_HEIGHT, p.height_mm);
    g[WLG_PITCH] = gene_of(WLG_PITCH, p.pitch_bam * 360.0 / 65536.0);
    g[WLG_HOP] = gene_of(WLG_HOP, p.hop_mm);
    g[WLG_VX] = gene_of(WLG_VX, 400); /* the hand-tuned command */
    for (int k = 0; k < WALK_PAIR_COUNT; k++) {
        int b = k == 0 ? WLG_F_NX : WLG_H_NX;
        const walk_leg_params_t *l = &p.leg[k];
        g[b] = gene_of(b, l->neutral_x_mm);
        g[b + 1] = gene_of(b + 1, l->lift_phase_q16 / 65536.0);
        g[b + 2] = gene_of(b + 2, (l->down_phase_q16 - l->lift_phase_q16) / 65536.0);
        g[b + 3] = gene_of(b + 3, l->lift_vel_mm_s[2]);
        g[b + 4] = gene_of(b + 4, l->down_vel_mm_s[2]);
        g[b + 5] = gene_of(b + 5, l->lift_vel_mm_s[0]);
        g[b + 6] = gene_of(b + 6, l->down_vel_mm_s[0]);
    }
}

void wl_genes_write(FILE *f, const double *g)
{
    for (int i = 0; i < WLG_COUNT; i++) {
        fprintf(f, "%s %.6f\n", wl_gene_ranges[i].name, value(g, i));
    }
}

int wl_genes_read(FILE *f, double *g)
{
    char line[256];
    int seen = 0;
    while (fgets(line, sizeof line, f) != NULL) {
        char key[128];
        double v;
        if (line[0] == '#' || sscanf(line, "%127s %lf", key, &v) != 2) {
            continue;
        }
        for (int i = 0; i < WLG_COUNT; i++) {
            if (strcmp(key, wl_gene_ranges[i].name) == 0) {
                g[i] = gene_of(i, v);
                seen |= 1 << i;
            }
        }
    }
    if (seen != (1 << WLG_COUNT) - 1) {
        fprintf(stderr, "walk parameter file: missing keys (mask %x)\n", (unsigned)seen);
        return -1;
    }
    return 0;
}
