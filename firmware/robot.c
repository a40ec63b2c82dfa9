/* robot.c - composition of the firmware modules; see robot.h for the data flow. */
#include "robot.h"

#include <string.h>

#include "field/field.h"

/* Observation noise handed to localisation, by landmark kind (vision/obj.h's distance sources):
 * beacons from their apparent height, goals from the ground contact of the region's bottom. */
#define ROBOT_BEACON_SIGMA_BEARING_BAM 546 /* 3 deg */
#define ROBOT_GOAL_SIGMA_BEARING_BAM 910   /* 5 deg */
#define ROBOT_LANDMARK_BEACONS 0           /* loc landmarks 0..3: field beacons */
#define ROBOT_LANDMARK_GOALS 4             /* loc landmarks 4..5: field goals */

void robot_landmarks(loc_params_t *params)
{
    const field_t *f = &field_2004;
    uint8_t n = 0;
    for (uint8_t i = 0; i < f->beacon_count && n < LOC_MAX_LANDMARKS; i++) {
        params->landmarks[n++] = (loc_landmark_t){f->beacons[i].pos.x_mm, f->beacons[i].pos.y_mm};
    }
    for (uint8_t g = 0; g < FIELD_GOAL_COUNT && n < LOC_MAX_LANDMARKS; g++) {
        params->landmarks[n++] = (loc_landmark_t){f->goals[g].end_x_mm, 0};
    }
    params->landmark_count = n;
    params->field_half_length_mm = f->length_mm / 2;
    params->field_half_width_mm = f->width_mm / 2;
}

robot_status_t robot_init(robot_t *robot, hal_t *hal, const robot_params_t *params)
{
    if (robot == NULL || params == NULL) {
        return ROBOT_ERR_ARG;
    }
    if (params->number < 1 || params->number > ROBOT_TEAM_SIZE ||
        (params->team != ROBOT_TEAM_RED && params->team != ROBOT_TEAM_BLUE) ||
        (params->color_table == NULL && params->color_table_len != 0)) {
        return ROBOT_ERR_ARG;
    }
    memset(robot, 0, sizeof(*robot));
    robot->hal = hal;
    robot->params = *params;
    robot->attack_sign = (params->team == ROBOT_TEAM_RED) != params->swap_sides ? 1 : -1;

    vision_params_t vp;
    vision_default_params(&vp);
    vision_init(&robot->vision, &vp);

    loc_params_t lp;
    loc_default_params(&lp);
    robot_landmarks(&lp);
    /* One stream per robot: the same seed on eight robots must not give eight equal clouds. */
    lp.seed = params->seed * 16u + (uint64_t)params->team * 8u + params->number;
    (void)loc_init(&robot->loc, &lp);

    walk_params_t wp;
    walk_default_params(&wp);
    (void)walk_init(&robot->walk, &wp);

    st_params_t sp;
    st_params_default(&sp);
    (void)st_init(&robot->state, &sp);

    bhv_params_t bp;
    bhv_default_params(&bp, params->number == 1 ? BHV_ROLE_GOALIE : BHV_ROLE_FIELD);
    (void)bhv_init(&robot->bhv, &bp);

    if (params->color_table != NULL &&
        vision_load_table(&robot->vision, params->color_table, params->color_table_len) != SEG_OK) {
        return ROBOT_ERR_TABLE;
    }
    return ROBOT_OK;
}

/* The walk odometry since the previous camera frame, in the robot's frame at that frame. */
static loc_odom_t robot_odom_delta(robot_t *robot)
{
    const walk_odom_t *now = &robot->walk_out.odom;
    const walk_odom_t *then = &robot->odom_at_camera;
    int32_t s, c;
    fix_sincos_q30(then->heading_bam, &s, &c);
    int64_t dx = (int64_t)now->x_mm - then->x_mm;
    int64_t dy = (int64_t)now->y_mm - then->y_mm;
    loc_odom_t d;
    d.dx_mm = fix_sat32(fix_round_shift64(dx * c + dy * s, 30));
    d.dy_mm = fix_sat32(fix_round_shift64(-dx * s + dy * c, 30));
    d.dheading_bam = fix_bam_wrap(now->heading_bam - then->heading_bam);
    robot->odom_at_camera = *now;
    return d;
}

/* Beacon and goal percepts as localisation observations. */
static size_t robot_landmark_obs(const robot_t *robot, loc_obs_t *obs, size_t max)
{
    const field_t *f = &field_2004;
    const obj_percept_t *pc = robot->vision_out.objects.percepts;
    static const struct {
        uint8_t obj, upper, lower;
    } beacon_kinds[4] = {
        {OBJ_BEACON_PINK_CYAN, FIELD_CLASS_PINK, FIELD_CLASS_CYAN},
        {OBJ_BEACON_CYAN_PINK, FIELD_CLASS_CYAN, FIELD_CLASS_PINK},
        {OBJ_BEACON_PINK_YELLOW, FIELD_CLASS_PINK, FIELD_CLASS_YELLOW},
        {OBJ_BEACON_YELLOW_PINK, FIELD_CLASS_YELLOW, FIELD_CLASS_PINK},
    };
    size_t n = 0;
    for (size_t k = 0; k < 4 && n < max; k++) {
        const obj_percept_t *p = &pc[beacon_kinds[k].obj];
        if (!p->visible) {
            continue;
        }
        for (uint8_t i = 0; i < f->beacon_count; i++) {
            if (f->beacons[i].upper == beacon_kinds[k].upper && f->beacons[i].lower == beacon_kinds[k].lower) {
                loc_obs_t *o = &obs[n++];
                o->landmark = (uint8_t)(ROBOT_LANDMARK_BEACONS + i);
                o->bearing_bam = p->bearing_bam;
                o->sigma_bearing_bam = ROBOT_BEACON_SIGMA_BEARING_BAM;
                o->has_distance = p->distance_source != OBJ_DIST_NONE && p->distance_mm > 0;
                o->distance_mm = p->distance_mm;
                o->sigma_distance_mm = p->distance_mm / 6 + 50; /* ~17 percent: apparent size */
                break;
            }
        }
    }
    for (uint8_t g = 0; g < FIELD_GOAL_COUNT && n < max; g++) {
        const obj_percept_t *p =
            &pc[f->goals[g].color == FIELD_CLASS_CYAN ? OBJ_GOAL_CYAN : OBJ_GOAL_YELLOW];
        if (!p->visible) {
            continue;
        }
        loc_obs_t *o = &obs[n++];
        o->landmark = (uint8_t)(ROBOT_LANDMARK_GOALS + g);
        o->bearing_bam = p->bearing_bam;
        o->sigma_bearing_bam = ROBOT_GOAL_SIGMA_BEARING_BAM;
        o->has_distance = p->distance_source != OBJ_DIST_NONE && p->distance_mm > 0;
        o->distance_mm = p->distance_mm;
        o->sigma_distance_mm = p->distance_mm / 4 + 100; /* the goal's foot is often cut off */
    }
    return n;
}

void robot_on_camera(robot_t *robot, const hal_camera_frame_t *frame, hal_commands_t *out)
{
    hal_commands_clear(out);
    if (frame == NULL || frame->y == NULL || frame->u == NULL || frame->v == NULL) {
        return;
    }
    robot->counters.camera_frames++;
    robot->last_camera_us = frame->t_us;

    if (vision_process(&robot->vision, frame, &robot->vision_out) != VISION_OK) {
        robot->counters.vision_errors++;
        memset(&robot->vision_out.objects, 0, sizeof(robot->vision_out.objects));
    }

    /* Localisation: odometry of what the walk engine executed, then the landmarks. */
    loc_odom_t d = robot_odom_delta(robot);
    loc_predict(&robot->loc, &d);
    loc_obs_t obs[LOC_MAX_OBS];
    size_t n = robot_landmark_obs(robot, obs, LOC_MAX_OBS);
    (void)loc_sense(&robot->loc, obs, n, &robot->loc_report);
    loc_estimate(&robot->loc, &robot->pose);

    /* Behaviour on the firmware's own percepts. */
    const obj_percept_t *pc = robot->vision_out.objects.percepts;
    const obj_type_t opp = robot->attack_sign > 0 ? OBJ_GOAL_YELLOW : OBJ_GOAL_CYAN;
    const obj_type_t own = robot->attack_sign > 0 ? OBJ_GOAL_CYAN : OBJ_GOAL_YELLOW;
    bhv_in_t in;
    memset(&in, 0, sizeof in);
    in.ball_seen = pc[OBJ_BALL].visible;
    in.ball_bearing_bam = pc[OBJ_BALL].bearing_bam;
    in.ball_distance_mm = pc[OBJ_BALL].distance_mm;
    in.opp_goal_seen = pc[opp].visible;
    in.opp_goal_bearing_bam = pc[opp].bearing_bam;
    in.own_goal_seen = pc[own].visible;
    in.own_goal_bearing_bam = pc[own].bearing_bam;
    in.odo_x_mm = robot->walk_out.odom.x_mm;
    in.odo_y_mm = robot->walk_out.odom.y_mm;
    in.odo_heading_bam = robot->walk_out.odom.heading_bam;
    in.t_us = frame->t_us;
    (void)bhv_update(&robot->bhv, &in, &robot->bhv_out);

    if (robot->override.walk_valid) {
        robot->bhv_out.walk = robot->override.walk;
        robot->bhv_out.kick = HAL_KICK_NONE;
    }
    if (robot->override.head_valid) {
        robot->bhv_out.head = robot->override.head;
    }
    robot->walk_cmd = robot->bhv_out.walk;
    out->walk_valid = true;
    out->walk = robot->bhv_out.walk;
    out->head_valid = true;
    out->head = robot->bhv_out.head;
    out->kick = robot->bhv_out.kick;
    if (out->kick != HAL_KICK_NONE) {
        robot->counters.kicks_requested++;
    }
}

void robot_on_sensors(robot_t *robot, const hal_sensor_frame_t *frame, hal_commands_t *out)
{
    hal_commands_clear(out);
    if (frame == NULL) {
        return;
    }
    int64_t dt = robot->last_sensor_us > 0 ? frame->t_us - robot->last_sensor_us : HAL_SENSOR_PERIOD_US;
    if (dt < 1 || dt > 100000) {
        dt = HAL_SENSOR_PERIOD_US; /* a gap or a clock jump: one nominal tick */
    }
    robot->counters.sensor_frames++;
    robot->last_sensor_us = frame->t_us;

    walk_in_t wi = {robot->walk_cmd, (int32_t)dt};
    if (walk_update(&robot->walk, &wi, &robot->walk_out) == WALK_OK) {
        out->legs_valid = true;
        memcpy(out->leg_joint_bam, robot->walk_out.leg_joint_bam, sizeof(out->leg_joint_bam));
    }
    (void)st_update(&robot->state, frame, &robot->state_out);
}

robot_status_t robot_on_radio(robot_t *robot, const hal_radio_packet_t *packet)
{
    if (packet == NULL || packet->len > HAL_RADIO_MAX_BYTES) {
        robot->counters.radio_dropped++;
        return ROBOT_ERR_PACKET;
    }
    robot->counters.radio_received++;
    return ROBOT_OK;
}

void robot_set_override(robot_t *robot, const robot_override_t *override)
{
    if (override == NULL) {
        memset(&robot->override, 0, sizeof(robot->override));
    } else {
        robot->override = *override;
    }
}
