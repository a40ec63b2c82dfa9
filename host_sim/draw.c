/* draw.c - pictures with cairo; see draw.h. */
#include "draw.h"

#include <cairo.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "afile.h"
#include "datapath.h"

#define PI 3.14159265358979323846

static void set_rgb(cairo_t *cr, const uint8_t rgb[3])
{
    cairo_set_source_rgb(cr, rgb[0] / 255.0, rgb[1] / 255.0, rgb[2] / 255.0);
}

/* Display colours of the classes, as data/colors.txt gives them (found beside the binary,
 * datapath.h); these are its values, used when the file cannot be found or read. */
typedef struct {
    uint8_t rgb[FIELD_CLASS_COUNT][3];
} palette_t;

static const palette_t palette_default = {{
    {128, 128, 128},
    {0, 128, 0},
    {255, 255, 255},
    {255, 128, 0},
    {0, 192, 255},
    {255, 255, 0},
    {255, 0, 255},
    {255, 0, 0},
    {0, 0, 255},
}};

/* Reads `id (r g b) ...` lines (Tekkotsu colour-file syntax); '#' lines are comments. */
static void palette_load(const char *path, palette_t *pal)
{
    *pal = palette_default;
    FILE *fp = fopen(path, "r");
    if (fp == NULL) {
        return;
    }
    char line[256];
    while (fgets(line, sizeof line, fp) != NULL) {
        int id, r, g, b;
        if (line[0] != '#' && sscanf(line, "%d (%d %d %d)", &id, &r, &g, &b) == 4 && id >= 0 &&
            id < FIELD_CLASS_COUNT && r >= 0 && r <= 255 && g >= 0 && g <= 255 && b >= 0 && b <= 255) {
            pal->rgb[id][0] = (uint8_t)r;
            pal->rgb[id][1] = (uint8_t)g;
            pal->rgb[id][2] = (uint8_t)b;
        }
    }
    fclose(fp);
}

static void class_rgb(uint8_t cls, uint8_t rgb[3])
{
    memcpy(rgb, palette_default.rgb[cls < FIELD_CLASS_COUNT ? cls : 0], 3);
}

static uint8_t u8(double v) { return v <= 0 ? 0 : (v >= 255 ? 255 : (uint8_t)(v + 0.5)); }

/* Field coordinates (mm) to sheet pixels: x right, y up. */
typedef struct {
    double scale, ox, oy;
} view_t;

static void to_px(const view_t *v, double x, double y, double *px, double *py)
{
    *px = v->ox + x * v->scale;
    *py = v->oy - y * v->scale;
}

static void robot_outline(cairo_t *cr, const view_t *v, double x, double y, double th, const phys_robot_params_t *b)
{
    const double c = cos(th), s = sin(th);
    const double cx[4] = {b->half_length_mm, b->half_length_mm, -b->half_length_mm, -b->half_length_mm};
    const double cy[4] = {b->half_width_mm, -b->half_width_mm, -b->half_width_mm, b->half_width_mm};
    for (int k = 0; k < 4; k++) {
        double px, py;
        to_px(v, x + c * cx[k] - s * cy[k], y + s * cx[k] + c * cy[k], &px, &py);
        if (k == 0) {
            cairo_move_to(cr, px, py);
        } else {
            cairo_line_to(cr, px, py);
        }
    }
    cairo_close_path(cr);
}

/* A team's light colour: its robots' beliefs (pose, balls) and kicks. */
static void set_team_light(cairo_t *cr, int team)
{
    if (team) {
        cairo_set_source_rgb(cr, 0.55, 0.65, 1.0);
    } else {
        cairo_set_source_rgb(cr, 1.0, 0.55, 0.55);
    }
}

/* The glyphs of the believed balls, at pixel (x, y) with radius rad: the own filters' ball a
 * ring, the team's (teammates' reports) a cross. */
static void glyph_own_ball(cairo_t *cr, double x, double y, double rad)
{
    cairo_new_sub_path(cr);
    cairo_arc(cr, x, y, rad, 0, 2 * PI);
    cairo_stroke(cr);
}

static void glyph_team_ball(cairo_t *cr, double x, double y, double rad)
{
    cairo_move_to(cr, x - rad, y - rad);
    cairo_line_to(cr, x + rad, y + rad);
    cairo_move_to(cr, x - rad, y + rad);
    cairo_line_to(cr, x + rad, y - rad);
    cairo_stroke(cr);
}

/* A kick's glyph: a dashed line from (ax, ay) to (bx, by) with an arrowhead at b. */
static void glyph_kick(cairo_t *cr, double ax, double ay, double bx, double by)
{
    const double dash[1] = {6};
    cairo_set_dash(cr, dash, 1, 0);
    cairo_move_to(cr, ax, ay);
    cairo_line_to(cr, bx, by);
    cairo_stroke(cr);
    cairo_set_dash(cr, NULL, 0, 0);
    const double th = atan2(by - ay, bx - ax), len = 9;
    cairo_move_to(cr, bx, by);
    cairo_line_to(cr, bx - len * cos(th - 0.4), by - len * sin(th - 0.4));
    cairo_line_to(cr, bx - len * cos(th + 0.4), by - len * sin(th + 0.4));
    cairo_close_path(cr);
    cairo_fill(cr);
}

/* Robot i's beliefs about the ball (world/wm.h): its own bank's most likely filter (egocentric,
 * put on the field with its believed pose) and the teammates' bank (global), each with the
 * robot's number beside it. */
static void draw_believed_balls(cairo_t *cr, const sim_t *s, int i, const view_t *v)
{
    const sim_robot_t *r = &s->robots[i];
    const wm_out_t *w = &r->fw.wm_out;
    const double rad = s->p.field->ball_radius_mm * v->scale * 1.6;
    char label[8];
    snprintf(label, sizeof label, "%d", r->number);
    cairo_set_line_width(cr, 1.5);
    cairo_set_font_size(cr, 10);
    set_team_light(cr, r->team);
    double x, y;
    if (w->own.valid) {
        const fix_pose_t *pose = &r->fw.pose.pose;
        const double h = pose->heading_bam * (2 * PI / 65536.0);
        const double gx = pose->x_mm + cos(h) * w->own.x_mm - sin(h) * w->own.y_mm;
        const double gy = pose->y_mm + sin(h) * w->own.x_mm + cos(h) * w->own.y_mm;
        to_px(v, gx, gy, &x, &y);
        glyph_own_ball(cr, x, y, rad);
        cairo_move_to(cr, x + rad + 1, y - 2);
        cairo_show_text(cr, label);
    }
    if (w->team.valid) {
        to_px(v, w->team.x_mm, w->team.y_mm, &x, &y);
        glyph_team_ball(cr, x, y, rad * 0.8);
        cairo_move_to(cr, x + rad + 1, y + 9);
        cairo_show_text(cr, label);
    }
}

/* The ball's true path over the last SIM_TRAIL_N samples (sim.h), older parts fainter. */
static void draw_trail(cairo_t *cr, const sim_t *s, const view_t *v)
{
    const uint32_t n = s->trail_n < SIM_TRAIL_N ? s->trail_n : SIM_TRAIL_N;
    uint8_t rgb[3];
    render_mat_rgb(RMAT_BALL, rgb);
    cairo_set_line_width(cr, 2.0);
    /* cppcheck-suppress knownConditionTrueFalse ; false report: n is trail_n, at most SIM_TRAIL_N */
    for (uint32_t k = 1; k < n; k++) {
        const uint32_t a = (s->trail_n - n + k - 1) % SIM_TRAIL_N, b = (s->trail_n - n + k) % SIM_TRAIL_N;
        double ax, ay, bx, by;
        to_px(v, s->trail_xy[a][0], s->trail_xy[a][1], &ax, &ay);
        to_px(v, s->trail_xy[b][0], s->trail_xy[b][1], &bx, &by);
        cairo_set_source_rgba(cr, rgb[0] / 255.0, rgb[1] / 255.0, rgb[2] / 255.0, 0.15 + 0.85 * k / n);
        cairo_move_to(cr, ax, ay);
        cairo_line_to(cr, bx, by);
        cairo_stroke(cr);
    }
}

/* The kicks of the last DRAW_KICK_S seconds: from the ball to where the kick's hidden
 * distribution sent it (sim_kick_event_t: the stop point on an empty field), in the kicker's
 * team colour. */
#define DRAW_KICK_S 5.0
static void draw_kicks(cairo_t *cr, const sim_t *s, const view_t *v)
{
    const uint32_t n = s->kick_events < SIM_KICKS_KEPT ? s->kick_events : SIM_KICKS_KEPT;
    cairo_set_line_width(cr, 2.0);
    for (uint32_t k = s->kick_events - n; k < s->kick_events; k++) {
        const sim_kick_event_t *e = &s->kicks[k % SIM_KICKS_KEPT];
        if ((double)(s->t_us - e->t_us) * 1e-6 > DRAW_KICK_S) {
            continue;
        }
        double ax, ay, bx, by;
        to_px(v, e->from_x, e->from_y, &ax, &ay);
        to_px(v, e->stop_x, e->stop_y, &bx, &by);
        set_team_light(cr, s->robots[e->robot].team);
        glyph_kick(cr, ax, ay, bx, by);
    }
}

/* A role's letter: G goalie, F a field player without team play (all chase), A attacker,
 * S supporter, D defender (behavior/team.h). */
static const char *role_letter(bhv_role_t role)
{
    static const char *const letters[BHV_ROLE_COUNT] = {"G", "F", "A", "S", "D"};
    return role < BHV_ROLE_COUNT ? letters[role] : "?";
}

/* The target glyph: a diamond at (x, y). */
static void glyph_target(cairo_t *cr, double x, double y, double rad)
{
    cairo_move_to(cr, x, y - rad);
    cairo_line_to(cr, x + rad, y);
    cairo_line_to(cr, x, y + rad);
    cairo_line_to(cr, x - rad, y);
    cairo_close_path(cr);
    cairo_stroke(cr);
}

/* Robot i's role (team play, behavior/team.h) as a letter beside its body, and, when its role
 * walks it somewhere (supporter, defender: bhv_out_t.target, attack frame), that target as a
 * diamond joined to the robot by a thin line, in the team's colour. */
static void draw_role(cairo_t *cr, const sim_t *s, int i, const view_t *v)
{
    const sim_robot_t *r = &s->robots[i];
    const bhv_out_t *b = &r->fw.bhv_out;
    phys_pose_t pp;
    sim_robot_pose(s, i, &pp);
    double x, y;
    to_px(v, pp.x_mm, pp.y_mm, &x, &y);
    if (b->target_valid) {
        /* The attack frame is the field frame turned half a turn for a team attacking -x. */
        const int32_t sign = r->fw.attack_sign;
        double tx, ty;
        to_px(v, sign * b->target_x_mm, sign * b->target_y_mm, &tx, &ty);
        set_team_light(cr, r->team);
        cairo_set_line_width(cr, 1.0);
        const double dot[2] = {1, 3};
        cairo_set_dash(cr, dot, 2, 0);
        cairo_move_to(cr, x, y);
        cairo_line_to(cr, tx, ty);
        cairo_stroke(cr);
        cairo_set_dash(cr, NULL, 0, 0);
        cairo_set_line_width(cr, 2.0);
        glyph_target(cr, tx, ty, 7);
    }
    cairo_set_font_size(cr, 13);
    cairo_set_source_rgb(cr, 1, 1, 0.6);
    cairo_move_to(cr, x + 0.45 * s->p.body.half_length_mm * 2 * v->scale,
                  y - 0.6 * s->p.body.half_width_mm * 2 * v->scale);
    cairo_show_text(cr, role_letter(b->role));
}

static void draw_field_static(cairo_t *cr, const sim_t *s, const view_t *v)
{
    const field_t *f = s->p.field;
    uint8_t rgb[3];
    /* Surroundings, then the carpet inside the wall outline. */
    cairo_set_source_rgb(cr, 0.35, 0.35, 0.37);
    cairo_paint(cr);
    field_pt_t poly[FIELD_MAX_OUTLINE];
    uint8_t cls[FIELD_MAX_OUTLINE];
    size_t n = 0;
    field_wall_outline(f, poly, cls, FIELD_MAX_OUTLINE, &n);
    for (size_t i = 0; i < n; i++) {
        double px, py;
        to_px(v, poly[i].x_mm, poly[i].y_mm, &px, &py);
        if (i == 0) {
            cairo_move_to(cr, px, py);
        } else {
            cairo_line_to(cr, px, py);
        }
    }
    cairo_close_path(cr);
    render_mat_rgb(RMAT_FLOOR, rgb);
    set_rgb(cr, rgb);
    cairo_fill(cr);
    /* Lines and centre circle. */
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_set_line_width(cr, f->line_width_mm * v->scale);
    for (int i = 0; i < f->line_count; i++) {
        double ax, ay, bx, by;
        to_px(v, f->lines[i].a.x_mm, f->lines[i].a.y_mm, &ax, &ay);
        to_px(v, f->lines[i].b.x_mm, f->lines[i].b.y_mm, &bx, &by);
        cairo_move_to(cr, ax, ay);
        cairo_line_to(cr, bx, by);
        cairo_stroke(cr);
    }
    double cx, cy;
    to_px(v, 0, 0, &cx, &cy);
    cairo_arc(cr, cx, cy, f->center_circle_radius_mm * v->scale, 0, 2 * PI);
    cairo_stroke(cr);
    /* Walls, coloured where they belong to a goal. */
    cairo_set_line_width(cr, 30 * v->scale);
    for (size_t i = 0; i < n; i++) {
        const field_pt_t a = poly[i], b = poly[(i + 1) % n];
        double ax, ay, bx, by;
        to_px(v, a.x_mm, a.y_mm, &ax, &ay);
        to_px(v, b.x_mm, b.y_mm, &bx, &by);
        class_rgb(cls[i], rgb);
        set_rgb(cr, rgb);
        cairo_move_to(cr, ax, ay);
        cairo_line_to(cr, bx, by);
        cairo_stroke(cr);
    }
    /* Beacons: upper colour as the disc, lower as a ring. */
    for (int i = 0; i < f->beacon_count; i++) {
        const field_beacon_t *b = &f->beacons[i];
        double px, py;
        to_px(v, b->pos.x_mm, b->pos.y_mm, &px, &py);
        class_rgb(b->lower, rgb);
        set_rgb(cr, rgb);
        cairo_arc(cr, px, py, 1.6 * b->radius_mm * v->scale, 0, 2 * PI);
        cairo_fill(cr);
        class_rgb(b->upper, rgb);
        set_rgb(cr, rgb);
        cairo_arc(cr, px, py, b->radius_mm * v->scale, 0, 2 * PI);
        cairo_fill(cr);
    }
}

/* What moves: the ball's path, kicks, robots with their beliefs, the ball, time and score. */
static void draw_field_dynamic(cairo_t *cr, const sim_t *s, const view_t *v)
{
    const field_t *f = s->p.field;
    uint8_t rgb[3];
    draw_trail(cr, s, v);
    draw_kicks(cr, s, v);
    /* Robots: body in team colour and its heading line; what it believes: localisation's pose
     * as a dashed outline in the team colour with its 1-sigma position circle, and the dead
     * reckoning of its own commands as a thin dotted grey outline. */
    for (int i = 0; i < s->p.robot_count; i++) {
        const sim_robot_t *r = &s->robots[i];
        phys_pose_t pp;
        sim_robot_pose(s, i, &pp);
        const double dot[1] = {2};
        cairo_set_dash(cr, dot, 1, 0);
        cairo_set_line_width(cr, 1.0);
        cairo_set_source_rgb(cr, 0.75, 0.75, 0.75);
        robot_outline(cr, v, r->odo[0], r->odo[1], r->odo[2], &s->p.body);
        cairo_stroke(cr);
        const loc_estimate_t *est = &r->fw.pose;
        const double lx = est->pose.x_mm, ly = est->pose.y_mm;
        const double bh = est->pose.heading_bam * (2 * PI / 65536.0);
        const double dash[1] = {5};
        cairo_set_dash(cr, dash, 1, 0);
        cairo_set_line_width(cr, 1.8);
        set_team_light(cr, r->team);
        robot_outline(cr, v, lx, ly, bh, &s->p.body);
        cairo_stroke(cr);
        double sx, sy;
        to_px(v, lx, ly, &sx, &sy);
        cairo_arc(cr, sx, sy, est->sigma_pos_mm * v->scale, 0, 2 * PI);
        cairo_stroke(cr);
        cairo_set_dash(cr, NULL, 0, 0);
        robot_outline(cr, v, pp.x_mm, pp.y_mm, pp.heading_rad, &s->p.body);
        render_mat_rgb(r->team ? RMAT_BLUE : RMAT_RED, rgb);
        set_rgb(cr, rgb);
        cairo_fill_preserve(cr);
        cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
        cairo_stroke(cr);
        double ax, ay, bx, by;
        to_px(v, pp.x_mm, pp.y_mm, &ax, &ay);
        to_px(v, pp.x_mm + 250 * cos(pp.heading_rad + r->head[1]), pp.y_mm + 250 * sin(pp.heading_rad + r->head[1]),
              &bx, &by);
        cairo_set_source_rgb(cr, 1, 1, 0.6);
        cairo_move_to(cr, ax, ay);
        cairo_line_to(cr, bx, by);
        cairo_stroke(cr);
        char label[8];
        snprintf(label, sizeof label, "%d", r->number);
        cairo_set_source_rgb(cr, 1, 1, 1);
        cairo_set_font_size(cr, 14);
        cairo_move_to(cr, ax - 4, ay + 5);
        cairo_show_text(cr, label);
        draw_role(cr, s, i, v);
    }
    phys_pose_t bp;
    sim_ball(s, &bp);
    double bx, by;
    to_px(v, bp.x_mm, bp.y_mm, &bx, &by);
    render_mat_rgb(RMAT_BALL, rgb);
    set_rgb(cr, rgb);
    cairo_arc(cr, bx, by, f->ball_radius_mm * v->scale * 1.3, 0, 2 * PI);
    cairo_fill(cr);
    /* What each robot believes of the ball, over the true one so that it stays visible. */
    for (int i = 0; i < s->p.robot_count; i++) {
        draw_believed_balls(cr, s, i, v);
    }
    char text[96];
    snprintf(text, sizeof text, "t = %.1f s   red %d : %d blue", (double)s->t_us * 1e-6, s->score[0], s->score[1]);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_set_font_size(cr, 18);
    cairo_move_to(cr, 10, 22);
    cairo_show_text(cr, text);
}

/* The legend band under the field (y0, width w, height h): each glyph of draw_field drawn
 * small, with what it means, four entries a row. */
static void draw_legend(cairo_t *cr, const sim_t *s, int y0, int w, int h)
{
    cairo_set_source_rgb(cr, 0.22, 0.22, 0.24);
    cairo_rectangle(cr, 0, y0, w, h);
    cairo_fill(cr);
    static const char *const text[] = {
        "robot (team colour), line: where its head looks",
        "believed pose (localisation), 1-sigma circle",
        "dead reckoning of its own walk commands",
        "ball; its path over the last 4 s",
        "ball a robot's own filters believe (its number)",
        "ball its teammates' reports give (its number)",
        "kick: where the ball was sent, last 5 s",
        "role (A att., S supp., D def., G goalie, F chase), its target",
    };
    const int n = (int)(sizeof text / sizeof text[0]), per_row = 4, col_w = w / per_row, row_h = (h - 6) / 2;
    const phys_robot_params_t *b = &s->p.body;
    uint8_t rgb[3];
    cairo_set_font_size(cr, 12);
    for (int k = 0; k < n; k++) {
        const double x = 8 + (k % per_row) * col_w, y = y0 + 3 + (k / per_row) * row_h + row_h / 2.0;
        /* A glyph 28 px wide at (x, y), in the shapes draw_field uses, on a 0.06 px/mm scale. */
        const view_t g = {0.06, x + 14, y};
        cairo_set_line_width(cr, 1.5);
        const double dash[1] = {5}, dot[1] = {2};
        switch (k) {
        case 0:
            robot_outline(cr, &g, 0, 0, 0, b);
            render_mat_rgb(RMAT_RED, rgb);
            set_rgb(cr, rgb);
            cairo_fill(cr);
            cairo_set_source_rgb(cr, 1, 1, 0.6);
            cairo_move_to(cr, x + 14, y);
            cairo_line_to(cr, x + 30, y);
            cairo_stroke(cr);
            break;
        case 1:
            cairo_set_dash(cr, dash, 1, 0);
            set_team_light(cr, 0);
            robot_outline(cr, &g, 0, 0, 0, b);
            cairo_stroke(cr);
            cairo_arc(cr, x + 14, y, 8, 0, 2 * PI);
            cairo_stroke(cr);
            cairo_set_dash(cr, NULL, 0, 0);
            break;
        case 2:
            cairo_set_dash(cr, dot, 1, 0);
            cairo_set_line_width(cr, 1.0);
            cairo_set_source_rgb(cr, 0.75, 0.75, 0.75);
            robot_outline(cr, &g, 0, 0, 0, b);
            cairo_stroke(cr);
            cairo_set_dash(cr, NULL, 0, 0);
            break;
        case 3:
            render_mat_rgb(RMAT_BALL, rgb);
            cairo_set_source_rgba(cr, rgb[0] / 255.0, rgb[1] / 255.0, rgb[2] / 255.0, 0.6);
            cairo_set_line_width(cr, 2.0);
            cairo_move_to(cr, x, y + 4);
            cairo_line_to(cr, x + 22, y - 2);
            cairo_stroke(cr);
            set_rgb(cr, rgb);
            cairo_arc(cr, x + 24, y - 2, 4, 0, 2 * PI);
            cairo_fill(cr);
            break;
        case 4:
            set_team_light(cr, 0);
            glyph_own_ball(cr, x + 14, y, 5);
            break;
        case 5:
            set_team_light(cr, 0);
            glyph_team_ball(cr, x + 14, y, 4);
            break;
        case 6:
            set_team_light(cr, 0);
            cairo_set_line_width(cr, 2.0);
            glyph_kick(cr, x, y, x + 28, y);
            break;
        default:
            cairo_set_source_rgb(cr, 1, 1, 0.6);
            cairo_move_to(cr, x, y + 4);
            cairo_show_text(cr, "S");
            set_team_light(cr, 0);
            cairo_set_line_width(cr, 2.0);
            glyph_target(cr, x + 22, y, 5);
            break;
        }
        cairo_set_source_rgb(cr, 1, 1, 1);
        cairo_move_to(cr, x + 38, y + 4);
        cairo_show_text(cr, text[k]);
    }
}

/* A robot's camera image (YUV -> sRGB, BT.601) at (x, y), then each class image beside it. */
static void draw_camera(cairo_t *cr, const palette_t *pal, const render_image_t *im, const uint8_t *const *cls,
                        int n_cls, double x, double y, const char *title)
{
    cairo_surface_t *cam = cairo_image_surface_create(CAIRO_FORMAT_RGB24, (1 + n_cls) * RENDER_W, RENDER_H);
    cairo_surface_flush(cam);
    unsigned char *data = cairo_image_surface_get_data(cam);
    const int stride = cairo_image_surface_get_stride(cam);
    for (int j = 0; j < RENDER_H; j++) {
        uint32_t *row = (uint32_t *)(void *)(data + j * stride);
        for (int i = 0; i < RENDER_W; i++) {
            const int p = j * RENDER_W + i;
            const double Y = im->y[p], U = im->u[p] - 128.0, V = im->v[p] - 128.0;
            const uint32_t r = u8(Y + 1.402 * V), g = u8(Y - 0.344136 * U - 0.714136 * V), b = u8(Y + 1.772 * U);
            row[i] = (r << 16) | (g << 8) | b;
            for (int k = 0; k < n_cls; k++) {
                const uint8_t *c = pal->rgb[cls[k][p] < FIELD_CLASS_COUNT ? cls[k][p] : 0];
                row[(k + 1) * RENDER_W + i] = ((uint32_t)c[0] << 16) | ((uint32_t)c[1] << 8) | c[2];
            }
        }
    }
    cairo_surface_mark_dirty(cam);
    cairo_set_source_surface(cr, cam, x, y + 18);
    /* The live window draws the sheet scaled: bilinear is fast and, at 1:1 on whole pixels
     * (the PNG sheets), exactly the image. */
    cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_BILINEAR);
    cairo_paint(cr);
    cairo_surface_destroy(cam);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_set_font_size(cr, 13);
    cairo_move_to(cr, x + 4, y + 14);
    cairo_show_text(cr, title);
}

int draw_robot_classes(const sim_t *s, int i, uint8_t *out)
{
    if (s->images == NULL || i < 0 || i >= s->p.robot_count || !s->robots[i].fw.vision.table.loaded) {
        return -1;
    }
    const render_image_t *im = &s->images[i];
    return seg_classify(&s->robots[i].fw.vision.table, im->y, im->u, im->v, RENDER_W, RENDER_H, RENDER_W, out) == SEG_OK
               ? 0
               : -1;
}

int draw_sheet_png(const sim_t *s, const char *path, char *err, size_t err_len)
{
    return draw_sheet_png_ex(s, path, DRAW_CLASSES_FIRMWARE, err, err_len);
}

static cairo_status_t png_to_file(void *closure, const unsigned char *data, unsigned int len)
{
    FILE *fp = closure;
    return fwrite(data, 1, len, fp) == len ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

int draw_png_file(cairo_surface_t *surf, const char *path, char *err, size_t err_len)
{
    afile_t f;
    if (afile_open(&f, path, err, err_len) != 0) {
        return -1;
    }
    const cairo_status_t st = cairo_surface_write_to_png_stream(surf, png_to_file, f.fp);
    if (st != CAIRO_STATUS_SUCCESS) {
        /* A write error says why in errno (the disk is full); anything else is cairo's. */
        const int e = ferror(f.fp) ? errno : 0;
        afile_abort(&f);
        snprintf(err, err_len, "%s: %s", path, e != 0 ? strerror(e) : cairo_status_to_string(st));
        return -1;
    }
    return afile_commit(&f, err, err_len);
}

/* Sheet layout: the top-down field, its legend under it, then 4 panels a row (camera +
 * n_cls class images). */
#define DRAW_LEGEND_H 46
typedef struct {
    int n_cls, cols, panel_w, panel_h, width, height, fh, lh;
    double scale;
} sheet_layout_t;

static void sheet_layout(const sim_t *s, draw_classes_t which, sheet_layout_t *l)
{
    const field_t *f = s->p.field;
    l->n_cls = which == DRAW_CLASSES_BOTH ? 2 : 1;
    l->cols = 4;
    l->panel_w = (1 + l->n_cls) * RENDER_W + 8;
    l->panel_h = RENDER_H + 24;
    l->width = l->cols * l->panel_w;
    const double field_w = f->length_mm + 2.0 * 400, field_h = f->width_mm + 2.0 * 300;
    l->scale = l->width / field_w;
    l->fh = (int)(field_h * l->scale);
    l->lh = DRAW_LEGEND_H;
    const int rows = s->images != NULL ? (s->p.robot_count + l->cols - 1) / l->cols : 0;
    l->height = l->fh + l->lh + rows * l->panel_h;
}

int draw_sheet_size(const sim_t *s, draw_classes_t which, int *w, int *h)
{
    sheet_layout_t l;
    sheet_layout(s, which, &l);
    *w = l.width;
    *h = l.height;
    return 0;
}

int draw_sheet_panel(const sim_t *s, draw_classes_t which, int i, int *x, int *y, int *w, int *h)
{
    sheet_layout_t l;
    sheet_layout(s, which, &l);
    if (s->images == NULL || i < 0 || i >= s->p.robot_count) {
        return -1;
    }
    *x = (i % l.cols) * l.panel_w;
    *y = l.fh + l.lh + (i / l.cols) * l.panel_h;
    *w = l.panel_w - 8;
    *h = l.panel_h;
    return 0;
}

int draw_sheet_png_ex(const sim_t *s, const char *path, draw_classes_t which, char *err, size_t err_len)
{
    sheet_layout_t l;
    sheet_layout(s, which, &l);
    cairo_surface_t *surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, l.width, l.height);
    cairo_surface_flush(surf);
    int rc = draw_sheet_into(s, which, cairo_image_surface_get_data(surf), l.width, l.height,
                             cairo_image_surface_get_stride(surf));
    cairo_surface_mark_dirty(surf);
    if (rc != 0) {
        snprintf(err, err_len, "%s: cannot draw the sheet", path);
    } else {
        rc = draw_png_file(surf, path, err, err_len);
    }
    cairo_surface_destroy(surf);
    return rc;
}

int draw_sheet_cairo(cairo_t *cr, const sim_t *s, draw_classes_t which, draw_layer_t layers, int panels)
{
    sheet_layout_t l;
    sheet_layout(s, which, &l);
    const int cols = l.cols, panel_w = l.panel_w, panel_h = l.panel_h;
    const int width = l.width, fh = l.fh;
    const view_t v = {l.scale, width / 2.0, fh / 2.0};
    cairo_save(cr);
    if (layers & DRAW_LAYER_STATIC) {
        cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
        cairo_rectangle(cr, 0, 0, l.width, l.height);
        cairo_fill(cr);
    }
    cairo_save(cr);
    cairo_rectangle(cr, 0, 0, width, fh);
    cairo_clip(cr);
    if (layers & DRAW_LAYER_STATIC) {
        draw_field_static(cr, s, &v);
    }
    if (layers & DRAW_LAYER_DYNAMIC) {
        draw_field_dynamic(cr, s, &v);
    }
    cairo_restore(cr);
    if (layers & DRAW_LAYER_STATIC) {
        draw_legend(cr, s, fh, width, l.lh);
    }
    if ((layers & DRAW_LAYER_DYNAMIC) && panels != DRAW_PANELS_NONE) {
        palette_t pal;
        char colors[4096];
        palette_load(sim_find_file(SIM_FILE_DATA, "colors.txt", colors, sizeof colors, NULL, 0) == 0 ? colors : "",
                     &pal);
        uint8_t seg[RENDER_PIXELS] __attribute__((aligned(4)));
        for (int i = 0; s->images != NULL && i < s->p.robot_count; i++) {
            if (panels != DRAW_PANELS_ALL && panels != i) {
                continue;
            }
            const render_image_t *im = &s->images[i];
            /* The firmware's view: its own colour table over the very image it was given. */
            const int have_seg = which != DRAW_CLASSES_TRUTH && draw_robot_classes(s, i, seg) == 0;
            const uint8_t *cls[2];
            int n = 0;
            const char *what;
            if (which == DRAW_CLASSES_BOTH) {
                cls[n++] = have_seg ? seg : im->cls;
                cls[n++] = im->cls;
                what = have_seg ? "camera | firmware segmentation | truth" : "camera | truth (no table) | truth";
            } else if (have_seg) {
                cls[n++] = seg;
                what = "camera | firmware segmentation";
            } else {
                cls[n++] = im->cls;
                what = which == DRAW_CLASSES_TRUTH ? "camera | colour classes (truth)"
                                                   : "camera | truth (no colour table)";
            }
            char title[128];
            snprintf(title, sizeof title, "%s %d: %s", s->robots[i].team ? "blue" : "red", s->robots[i].number, what);
            draw_camera(cr, &pal, im, cls, n, (i % cols) * panel_w, fh + l.lh + (i / cols) * panel_h, title);
        }
    }
    cairo_restore(cr);
    return cairo_status(cr) == CAIRO_STATUS_SUCCESS ? 0 : -1;
}

int draw_sheet_into(const sim_t *s, draw_classes_t which, unsigned char *xrgb, int w, int h, int stride)
{
    sheet_layout_t l;
    sheet_layout(s, which, &l);
    if (xrgb == NULL || w != l.width || h != l.height || stride < 4 * w || stride % 4 != 0) {
        return -1;
    }
    cairo_surface_t *surf = cairo_image_surface_create_for_data(xrgb, CAIRO_FORMAT_RGB24, w, h, stride);
    cairo_t *cr = cairo_create(surf);
    int rc = draw_sheet_cairo(cr, s, which, DRAW_LAYER_ALL, DRAW_PANELS_ALL);
    cairo_destroy(cr);
    cairo_surface_flush(surf);
    rc = cairo_surface_status(surf) == CAIRO_STATUS_SUCCESS ? rc : -1;
    cairo_surface_destroy(surf);
    return rc;
}

static int write_pgm(const char *path, int w, int h, const uint8_t *const *rows_of, const int *counts, int parts,
                     char *err, size_t err_len)
{
    afile_t f;
    if (afile_open(&f, path, err, err_len) != 0) {
        return -1;
    }
    fprintf(f.fp, "P5\n%d %d\n255\n", w, h);
    for (int k = 0; k < parts; k++) {
        fwrite(rows_of[k], 1, (size_t)counts[k], f.fp); /* afile_commit checks the stream */
    }
    return afile_commit(&f, err, err_len);
}

int draw_write_training(const sim_t *s, int i, const char *name, char *err, size_t err_len)
{
    if (s->images == NULL || i < 0 || i >= s->p.robot_count) {
        snprintf(err, err_len, "%s: robot %d has no camera image", name, i);
        return -1;
    }
    const render_image_t *im = &s->images[i];
    char path[512];
    const uint8_t *planes[3] = {im->y, im->u, im->v};
    const int counts[3] = {RENDER_PIXELS, RENDER_PIXELS, RENDER_PIXELS};
    snprintf(path, sizeof path, "%s_yuv.pgm", name);
    if (write_pgm(path, RENDER_W, 3 * RENDER_H, planes, counts, 3, err, err_len) != 0) {
        return -1;
    }
    /* Pixels whose class changes within one pixel are mixed by blur and edges: unlabelled. */
    uint8_t label[RENDER_PIXELS];
    for (int j = 0; j < RENDER_H; j++) {
        for (int x = 0; x < RENDER_W; x++) {
            const int p = j * RENDER_W + x;
            const uint8_t c = im->cls[p];
            const int edge = (x > 0 && im->cls[p - 1] != c) || (x + 1 < RENDER_W && im->cls[p + 1] != c) ||
                             (j > 0 && im->cls[p - RENDER_W] != c) || (j + 1 < RENDER_H && im->cls[p + RENDER_W] != c);
            label[p] = edge ? 255 : c;
        }
    }
    const uint8_t *lp[1] = {label};
    const int lc[1] = {RENDER_PIXELS};
    snprintf(path, sizeof path, "%s_label.pgm", name);
    return write_pgm(path, RENDER_W, RENDER_H, lp, lc, 1, err, err_len);
}
