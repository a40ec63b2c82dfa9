/* position.c - supporter positioning and the walk there; see position.h. */
#include "behavior/position.h"

#include "fix/fix.h"
#include "fix/fix_pose.h"
#include "fix/fix_trig.h"

/* Our goalie box widened by the margin, as positioning keeps out of it. */
static bool position_in_box(const position_params_t *p, int32_t x, int32_t y)
{
    return x < -field_2004.length_mm / 2 + field_2004.goalie_box_depth_mm + p->box_margin_mm &&
           fix_abs_sat(y) < field_2004.goalie_box_half_width_mm + p->box_margin_mm;
}

void position_default_params(position_params_t *p)
{
    p->support_upfield_mm = -600; /* behind the ball: upfield (+700) lost to the pack, below */
    p->support_side_mm = 500;
    p->support_max_x_mm = 1300;
    p->support_min_x_mm = -1400;
    p->kick_line_mm = 350;
    p->mate_min_mm = 600;
    p->field_margin_mm = 200;
    p->box_margin_mm = 250; /* localisation errs by 300-500 mm by its own goal in play */
    p->potential_steps = 24;
    p->potential_step_mm = 50;
    p->arrive_mm = 100;
    p->side_max_mm_s = 250;
    p->defender_engage_x_mm = -1000;
    p->support_engage_mm = 700;
    p->engage_contest_mm = 0;
    p->guard_mm = 100; /* the rule counts the centre 65 mm in; beliefs err by ~60 mm there */
    p->guard_ahead_ms = 400;
}

void position_guard_box(const position_params_t *p, const bview_t *v, hal_walk_cmd_t *walk)
{
    const int32_t front = -field_2004.length_mm / 2 + field_2004.goalie_box_depth_mm + p->guard_mm;
    const int32_t side = field_2004.goalie_box_half_width_mm + p->guard_mm;
    const fix_pose_t *s = &v->self.pose;
    int32_t fvx, fvy; /* the walk in the field (attack) frame */
    fix_rotate(s->heading_bam, walk->vx_mm_s, walk->vy_mm_s, &fvx, &fvy);
    const int32_t ax = s->x_mm + (int32_t)((int64_t)fvx * p->guard_ahead_ms / 1000);
    const int32_t ay = s->y_mm + (int32_t)((int64_t)fvy * p->guard_ahead_ms / 1000);
    const bool in_now = s->x_mm < front && fix_abs_sat(s->y_mm) < side;
    if (!in_now && !(ax < front && fix_abs_sat(ay) < side)) {
        return;
    }
    const int32_t speed = fix_max(fix_hypot(fvx, fvy), 250);
    if (in_now) {
        /* Out by the nearer face: the front, or the side the robot is on. */
        if (front - s->x_mm <= side - fix_abs_sat(s->y_mm)) {
            fvx = speed;
            fvy = 0;
        } else {
            fvx = 0;
            fvy = s->y_mm >= 0 ? speed : -speed;
        }
    } else if (s->x_mm >= front) {
        fvx = fix_max(fvx, 0); /* in front of the box: no walking towards our goal line */
    } else {
        fvy = s->y_mm >= 0 ? fix_max(fvy, 0) : fix_min(fvy, 0); /* beside it: no walking inwards */
    }
    fix_rotate((bam_t)-s->heading_bam, fvx, fvy, &walk->vx_mm_s, &walk->vy_mm_s);
}

bool position_ball_in_own_box(const position_params_t *p, const bview_t *v)
{
    return v->ball.field_valid && position_in_box(p, v->ball.field_x_mm, v->ball.field_y_mm);
}

/* The ball as positioning sees it (field, attack frame): the world model's, else the middle. */
static void position_ball(const bview_t *v, int32_t *x, int32_t *y)
{
    *x = v->ball.field_valid ? v->ball.field_x_mm : 0;
    *y = v->ball.field_valid ? v->ball.field_y_mm : 0;
}

/* The attacker's position: a teammate that says it attacks, else the ball. */
static void position_attacker(const bview_t *v, int32_t *x, int32_t *y)
{
    position_ball(v, x, y);
    for (uint8_t n = 1; n <= FIELD_TEAM_SIZE; n++) {
        if (n != v->number && v->mates[n].known && v->mates[n].role == BHV_ROLE_ATTACKER) {
            *x = v->mates[n].pose.x_mm;
            *y = v->mates[n].pose.y_mm;
            return;
        }
    }
}

static void position_role_point(const position_params_t *p, bhv_role_t role, const bview_t *v, int32_t *x, int32_t *y)
{
    int32_t bx, by;
    position_ball(v, &bx, &by);
    const int32_t goal_x = -field_2004.length_mm / 2;
    if (role == BHV_ROLE_DEFENDER) {
        *x = (bx + goal_x) / 2;
        *y = by / 2;
        return;
    }
    int32_t ax, ay;
    position_attacker(v, &ax, &ay);
    /* The other side of the ball from the attacker; level with it: towards the middle. */
    int32_t side = ay > by ? -1 : (ay < by ? 1 : (by > 0 ? -1 : 1));
    if (fix_abs_sat(ay - by) < 100) {
        side = by > 0 ? -1 : 1;
    }
    *x = fix_clamp(bx + p->support_upfield_mm, p->support_min_x_mm, p->support_max_x_mm);
    *y = by + side * p->support_side_mm;
}

/* Distance from (px, py) to the segment a-b, and the segment's nearest point. */
static int32_t position_seg_dist(int32_t px, int32_t py, int32_t ax, int32_t ay, int32_t bx, int32_t by, int32_t *qx,
                                 int32_t *qy)
{
    const int64_t dx = (int64_t)bx - ax, dy = (int64_t)by - ay;
    const int64_t len2 = dx * dx + dy * dy;
    int64_t t_q16 = len2 > 0 ? (((int64_t)px - ax) * dx + ((int64_t)py - ay) * dy) * 65536 / len2 : 0;
    t_q16 = t_q16 < 0 ? 0 : (t_q16 > 65536 ? 65536 : t_q16);
    *qx = ax + (int32_t)(dx * t_q16 / 65536);
    *qy = ay + (int32_t)(dy * t_q16 / 65536);
    return fix_hypot(px - *qx, py - *qy);
}

/* Moves (x, y) to dist from (cx, cy) along the line from it (straight up when they coincide). */
static void position_push_to(int32_t cx, int32_t cy, int32_t dist, int32_t *x, int32_t *y)
{
    const int32_t d = fix_hypot(*x - cx, *y - cy);
    if (d == 0) {
        *y = cy + (cy > 0 ? -dist : dist);
        return;
    }
    *x = cx + (int32_t)((int64_t)(*x - cx) * dist / d);
    *y = cy + (int32_t)((int64_t)(*y - cy) * dist / d);
}

void position_constrain(const position_params_t *p, const bview_t *v, int32_t *x, int32_t *y)
{
    int32_t bx, by;
    position_ball(v, &bx, &by);
    const int32_t half_l = field_2004.length_mm / 2, half_w = field_2004.width_mm / 2;
    /* Clear of the attacker's kick line, ball to the opponent goal. */
    if (v->ball.field_valid) {
        int32_t qx, qy;
        if (position_seg_dist(*x, *y, bx, by, half_l, 0, &qx, &qy) < p->kick_line_mm) {
            position_push_to(qx, qy, p->kick_line_mm, x, y);
        }
    }
    /* Apart from every teammate. */
    for (uint8_t n = 1; n <= FIELD_TEAM_SIZE; n++) {
        const bview_mate_t *m = &v->mates[n];
        if (n != v->number && m->known && fix_hypot(*x - m->pose.x_mm, *y - m->pose.y_mm) < p->mate_min_mm) {
            position_push_to(m->pose.x_mm, m->pose.y_mm, p->mate_min_mm, x, y);
        }
    }
    /* On the field, out of its own goalie box (in front of it). */
    *x = fix_clamp(*x, -half_l + p->field_margin_mm, half_l - p->field_margin_mm);
    *y = fix_clamp(*y, -half_w + p->field_margin_mm, half_w - p->field_margin_mm);
    if (position_in_box(p, *x, *y)) {
        *x = -half_l + field_2004.goalie_box_depth_mm + p->box_margin_mm; /* its front */
    }
}

/* The potential's slope at (x, y), as a force (mm-scaled unit vectors summed with gains). */
static void position_force(const position_params_t *p, bhv_role_t role, const bview_t *v, int32_t x, int32_t y,
                           int32_t gx, int32_t gy, int64_t *fx, int64_t *fy)
{
    int32_t bx, by;
    position_ball(v, &bx, &by);
    *fx = 0;
    *fy = 0;
    /* Attraction to the role's point: a unit pull (x 1024). */
    int32_t d = fix_hypot(gx - x, gy - y);
    if (d > 0) {
        *fx += (int64_t)(gx - x) * 1024 / d;
        *fy += (int64_t)(gy - y) * 1024 / d;
    }
    /* The ball: keep about 1 m away (pulled in beyond, pushed out within). */
    d = fix_hypot(bx - x, by - y);
    if (d > 0 && role != BHV_ROLE_DEFENDER) {
        const int32_t pull = d > 1000 ? 512 : -512;
        *fx += (int64_t)(bx - x) * pull / d;
        *fy += (int64_t)(by - y) * pull / d;
    }
    /* Repulsion growing as 1/d within 800 mm: teammates and opponents. */
    for (uint8_t n = 1; n <= FIELD_TEAM_SIZE; n++) {
        const bview_mate_t *m = &v->mates[n];
        d = fix_hypot(x - m->pose.x_mm, y - m->pose.y_mm);
        if (n != v->number && m->known && d < 800) {
            const int32_t dd = fix_max(d, 50);
            *fx += (int64_t)(x - m->pose.x_mm) * 1024 * 300 / ((int64_t)dd * dd);
            *fy += (int64_t)(y - m->pose.y_mm) * 1024 * 300 / ((int64_t)dd * dd);
        }
    }
    for (uint8_t i = 0; i < v->opp_count; i++) {
        d = fix_hypot(x - v->opps[i].x_mm, y - v->opps[i].y_mm);
        if (d < 600) {
            const int32_t dd = fix_max(d, 50);
            *fx += (int64_t)(x - v->opps[i].x_mm) * 1024 * 200 / ((int64_t)dd * dd);
            *fy += (int64_t)(y - v->opps[i].y_mm) * 1024 * 200 / ((int64_t)dd * dd);
        }
    }
    /* The walls and the goalie box push within 300 mm; the kick line within kick_line_mm. */
    const int32_t half_l = field_2004.length_mm / 2, half_w = field_2004.width_mm / 2;
    if (x > half_l - 300) {
        *fx -= 1024;
    }
    if (x < -half_l + 300) {
        *fx += 1024;
    }
    if (y > half_w - 300) {
        *fy -= 1024;
    }
    if (y < -half_w + 300) {
        *fy += 1024;
    }
    if (x < -half_l + field_2004.goalie_box_depth_mm + 300 &&
        fix_abs_sat(y) < field_2004.goalie_box_half_width_mm + 300) {
        *fx += 2048;
    }
    if (v->ball.field_valid) {
        int32_t qx, qy;
        d = position_seg_dist(x, y, bx, by, half_l, 0, &qx, &qy);
        if (d < p->kick_line_mm && d > 0) {
            *fx += (int64_t)(x - qx) * 2048 / d;
            *fy += (int64_t)(y - qy) * 2048 / d;
        } else if (d == 0) {
            *fy += y > 0 ? 2048 : -2048;
        }
    }
}

void position_target(const position_params_t *p, bhv_positioning_t mode, bhv_role_t role, const bview_t *v,
                     int32_t *x_mm, int32_t *y_mm)
{
    int32_t gx, gy;
    position_role_point(p, role, v, &gx, &gy);
    if (mode == BHV_POS_POTENTIAL) {
        int32_t x = v->self.pose.x_mm, y = v->self.pose.y_mm;
        for (int32_t k = 0; k < p->potential_steps; k++) {
            int64_t fx, fy;
            position_force(p, role, v, x, y, gx, gy, &fx, &fy);
            const int64_t f = (int64_t)fix_hypot(fix_sat32(fx), fix_sat32(fy));
            if (f < 256) {
                break; /* settled: the forces (nearly) balance */
            }
            x = fix_sat32(x + fx * p->potential_step_mm / f);
            y = fix_sat32(y + fy * p->potential_step_mm / f);
        }
        gx = x;
        gy = y;
    }
    position_constrain(p, v, &gx, &gy);
    *x_mm = gx;
    *y_mm = gy;
}


/* The way to a target must not cross our goalie box: a robot inside walks straight out to the
 * front, one whose straight line crosses it goes by the box's front corner on its own side
 * (eight points along the line are tested: the box is 800 mm deep, the points closer). */
static void position_waypoint(const position_params_t *p, const bview_t *v, int32_t *x, int32_t *y)
{
    const int32_t sx = v->self.pose.x_mm, sy = v->self.pose.y_mm;
    const int32_t front = -field_2004.length_mm / 2 + field_2004.goalie_box_depth_mm + p->box_margin_mm;
    const int32_t side = field_2004.goalie_box_half_width_mm + p->box_margin_mm;
    if (position_in_box(p, sx, sy)) {
        *x = front + 100;
        *y = sy;
        return;
    }
    for (int32_t k = 1; k <= 8; k++) {
        const int32_t px = sx + (int32_t)((int64_t)(*x - sx) * k / 8), py = sy + (int32_t)((int64_t)(*y - sy) * k / 8);
        if (position_in_box(p, px, py)) {
            *x = front + 100;
            *y = (sy >= 0 ? 1 : -1) * (side + 100);
            return;
        }
    }
}

int32_t sk_position_walk(const position_params_t *p, const move_limits_t *m, const bview_t *v, int32_t x_mm,
                         int32_t y_mm, hal_walk_cmd_t *walk)
{
    position_waypoint(p, v, &x_mm, &y_mm);
    int32_t ex, ey;
    fix_pose_to_ego(&v->self.pose, x_mm, y_mm, &ex, &ey);
    const int32_t d = fix_hypot(ex, ey);
    walk->turn_bam_s = move_turn_towards(
        m, v->ball.source != BVIEW_BALL_NONE ? v->ball.bearing_bam : (d > p->arrive_mm ? fix_atan2(ey, ex) : 0));
    if (d <= p->arrive_mm) {
        walk->vx_mm_s = 0;
        walk->vy_mm_s = 0;
        return d;
    }
    /* Straight there: forward and sideways in proportion, the larger at full speed near
     * 400 mm and beyond, slower on arrival (2 mm/s per mm). */
    const int32_t speed = fix_min(m->max_fwd_mm_s, 2 * d);
    walk->vx_mm_s = (int32_t)((int64_t)ex * speed / d);
    walk->vy_mm_s = fix_clamp((int32_t)((int64_t)ey * speed / d), -p->side_max_mm_s, p->side_max_mm_s);
    if (v->obstacle_ahead && walk->vx_mm_s > 0) {
        walk->vx_mm_s = fix_min(walk->vx_mm_s, m->max_fwd_mm_s / 4);
        walk->vy_mm_s = (v->free_side < 0 ? -1 : 1) * p->side_max_mm_s;
    }
    return d;
}
