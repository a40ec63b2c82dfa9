/* robot.c - composition of the firmware modules; see robot.h for the data flow. */
#include "robot.h"

#include <string.h>

#include "field/field.h"
#include "fix/fix_trig.h"

/* Static checks of the enums one module hands another by number. */
_Static_assert((int)RAD_WALL == (int)LM_TYPE_WALL && (int)RAD_STRIPE == (int)LM_TYPE_STRIPE &&
                   (int)RAD_UNKNOWN_OBST == (int)LM_TYPE_UNKNOWN_OBST && (int)RAD_RED_ROBOT == (int)LM_TYPE_RED_ROBOT &&
                   (int)RAD_BLUE_ROBOT == (int)LM_TYPE_BLUE_ROBOT && (int)RAD_BALL == (int)LM_TYPE_BALL &&
                   (int)RAD_CYAN_GOAL == (int)LM_TYPE_CYAN_GOAL && (int)RAD_YELLOW_GOAL == (int)LM_TYPE_YELLOW_GOAL &&
                   (int)RAD_CLEAR == (int)LM_TYPE_CLEAR && (int)RAD_TYPE_COUNT == (int)LM_TYPE_COUNT,
               "radial vision's point types are the local model's");
_Static_assert((int)ROBOT_TEAM_RED == 0 && (int)ROBOT_TEAM_BLUE == 1, "team numbers are the wire's and wm's colours");

robot_status_t robot_init(robot_t *robot, hal_t *hal, const robot_params_t *params)
{
    if (robot == NULL || params == NULL) {
        return ROBOT_ERR_ARG;
    }
    if (params->number < 1 || params->number > FIELD_TEAM_SIZE ||
        (params->team != ROBOT_TEAM_RED && params->team != ROBOT_TEAM_BLUE) ||
        (params->color_table == NULL && params->color_table_len != 0) || params->max_fwd_mm_s < 0 ||
        params->max_fwd_mm_s > 2000 || (params->kick_lib == NULL && params->kick_lib_len != 0) ||
        (unsigned)params->kick_select >= ROBOT_KICK_SELECT_COUNT ||
        (params->lab_mode != KLAB_OFF && params->lab_mode != KLAB_ANGLE && params->lab_mode != KLAB_DISTANCE) ||
        (params->lab_mode != KLAB_OFF && (params->lab_kick <= HAL_KICK_NONE || params->lab_kick >= HAL_KICK_COUNT)) ||
        !cam_calib_valid(&params->cam_calib)) {
        return ROBOT_ERR_ARG;
    }
    memset(robot, 0, sizeof(*robot));
    robot->hal = hal;
    robot->params = *params;
    robot->attack_sign = (params->team == ROBOT_TEAM_RED) != params->swap_sides ? 1 : -1;

    vision_params_t vp;
    vision_default_params(&vp);
    vp.cam.calib = params->cam_calib;
    vision_init(&robot->vision, &vp);

    loc_params_t lp;
    loc_default_params(&lp);
    loc_landmarks_from_field(&lp, &field_2004);
    /* One stream per robot: the same seed on eight robots must not give eight equal clouds. */
    lp.seed = params->seed * 16u + (uint64_t)params->team * 8u + params->number;
    (void)loc_init(&robot->loc, &lp);

    walk_params_t wp;
    walk_default_params(&wp);
    if (params->max_fwd_mm_s > 0) {
        wp.max_vx_mm_s = params->max_fwd_mm_s;
    }
    (void)walk_init(&robot->walk, &wp);

    st_params_t sp;
    st_params_default(&sp);
    (void)st_init(&robot->state, &sp);

    /* The kick library: the one the robot learned (params), else the built-in one. */
    klib_defaults(&robot->kicks);
    robot->kick_lib_result = (klib_result_t){KLIB_OK, 0};
    if (params->kick_lib != NULL) {
        robot->kick_lib_result = klib_parse(&robot->kicks, params->kick_lib, params->kick_lib_len);
    }
    bhv_params_t bp;
    bhv_default_params(&bp, params->number == 1 ? BHV_ROLE_GOALIE : BHV_ROLE_FIELD);
    /* The model-based selection for field players unless the baseline is asked for: the scoring
     * experiment's choice (README, Kick selection). The goalie clears as it did. */
    bp.attack.model_select = params->number != 1 && params->kick_select != ROBOT_KICK_SELECT_BASELINE;
    sk_attack_use_library(&bp.attack, &robot->kicks);
    if (params->lab_mode != KLAB_OFF) {
        klab_default_params(&bp.lab, params->lab_mode, params->lab_kick);
    }
    if (params->max_fwd_mm_s > 0) {
        bp.move.max_fwd_mm_s = params->max_fwd_mm_s;
    }
    bp.team_play = !params->all_chase;
    bp.positioning = params->potential_fields ? BHV_POS_POTENTIAL : BHV_POS_CONSTRAINT;
    (void)bhv_init(&robot->bhv, &bp);
    bview_default_params(&robot->view_params);
    kick_init(&robot->kick);

    const lm_params_t lmp = lm_params_default();
    (void)lm_init(&robot->lm, &lmp);

    /* The world engineer's recipe: defaults, team and number, the goalie's short history; the
     * trajectory fitted for the goalie alone, its one reader. */
    wm_params_t wmp;
    wm_params_default(&wmp);
    wmp.team_color = (uint8_t)params->team;
    wmp.fit_trajectory = params->number == 1;
    if (params->number == 1) {
        btraj_params_goalie(&wmp.traj);
    }
    (void)wm_init(&robot->wm, &wmp);
    game_params_t gp;
    game_default_params(&gp, (uint8_t)params->team, params->number);
    (void)game_init(&robot->game, &gp);
    const comm_params_t cp = {.team = (uint8_t)params->team, .number = params->number};
    (void)link_init(&robot->link, &cp, HAL_RADIO_PERIOD_US);

    if (params->color_table != NULL &&
        vision_load_table(&robot->vision, params->color_table, params->color_table_len) != SEG_OK) {
        return ROBOT_ERR_TABLE;
    }
    return robot->kick_lib_result.status == KLIB_OK ? ROBOT_OK : ROBOT_ERR_KICKLIB;
}

/* The walk odometry since the previous camera frame, in the robot's frame at that frame. */
static fix_odo_t robot_odom_delta(robot_t *robot)
{
    const fix_odo_t d = fix_pose_delta(&robot->odom_at_camera, &robot->walk_out.odom);
    robot->odom_at_camera = robot->walk_out.odom;
    return d;
}

/* The frame's radial points into the local model, moved by the odometry (report 2.2). */
static void robot_local_model(robot_t *robot, const hal_camera_frame_t *frame, const fix_odo_t *d)
{
    rad_point_t pts[ROBOT_MAX_LM_POINTS];
    lm_obs_t obs[ROBOT_MAX_LM_POINTS];
    const size_t n = robot->vision_out.radial_ok
                         ? rad_points(&robot->vision_out.radial, ROBOT_CLEAR_STEP_MM, pts, ROBOT_MAX_LM_POINTS)
                         : 0;
    for (size_t i = 0; i < n; i++) {
        obs[i] = (lm_obs_t){pts[i].x_mm, pts[i].y_mm, (lm_type_t)pts[i].type};
    }
    const lm_in_t li = {.t_us = frame->t_us,
                        .odo = {d->dx_mm, d->dy_mm, d->dheading_bam},
                        .frame_id = frame->frame_index,
                        .obs = obs,
                        .n_obs = n};
    if (lm_update(&robot->lm, &li, NULL) != LM_OK) {
        robot->counters.lm_errors++;
    }
}

static int32_t sat_var(int64_t v) { return v > INT32_MAX ? INT32_MAX : (v < 0 ? 0 : (int32_t)v); }

/* The world model's step (report 3): odometry, loc pose, the ball percept, opponents. */
static void robot_world(robot_t *robot, int64_t t_us, const fix_odo_t *d)
{
    const loc_estimate_t *e = &robot->pose;
    const wm_percepts_in_t wi = {
        .t_us = t_us,
        .motion = {d->dx_mm, d->dy_mm, d->dheading_bam},
        .pose = {e->pose.x_mm, e->pose.y_mm, e->pose.heading_bam, sat_var(e->cov_xx_mm2), fix_sat32(e->cov_xy_mm2),
                 sat_var(e->cov_yy_mm2), sat_var(e->var_heading_bam2)},
        .ball = &robot->vision_out.objects.percepts[OBJ_BALL],
        .radial = &robot->vision_out.radial,
    };
    if (wm_update_percepts(&robot->wm, &wi, &robot->wm_out) != WM_OK) {
        robot->counters.wm_errors++;
    }
}

/* Vision: percepts and radial vision; a refused frame leaves nothing seen. */
static void robot_vision(robot_t *robot, const hal_camera_frame_t *frame)
{
    if (vision_process(&robot->vision, frame, &robot->vision_out) != VISION_OK) {
        robot->counters.vision_errors++;
        memset(&robot->vision_out.objects, 0, sizeof(robot->vision_out.objects));
        robot->vision_out.radial_ok = false;
        robot->vision_out.radial.line_count = 0;
    } else if (!robot->vision_out.radial_ok) {
        robot->counters.radar_errors++;
    }
}

/* Localisation: the odometry of what the walk engine executed, then the landmark percepts. */
static void robot_loc(robot_t *robot, const fix_odo_t *d)
{
    /* Contact from the last frame's view: an obstacle in front or the body hooked or at a wall. */
    const bview_t *v = &robot->view;
    const bool contact = v->obstacle_ahead || v->body_game == ST_GAME_HOOKED || v->body_game == ST_GAME_WALL;
    const loc_in_t in = {.odom = *d,
                         .contact = contact,
                         .objects = &robot->vision_out.objects,
                         .radial = robot->vision_out.radial_ok ? &robot->vision_out.radial : NULL,
                         .image_width = robot->vision.cam.params.width,
                         .image_height = robot->vision.cam.params.height};
    loc_out_t out;
    (void)loc_update(&robot->loc, &in, &out);
    robot->pose = out.estimate;
    robot->loc_report = out.report;
}

/* The behaviour's view from every model, then the behaviour; a scripted override wins. */
static void robot_reentry_prior(robot_t *robot);

static void robot_behave(robot_t *robot, int64_t t_us)
{
    const bview_in_t vi = {.t_us = t_us,
                           .number = robot->params.number,
                           .attack_sign = robot->attack_sign,
                           .vision = &robot->vision_out,
                           .loc = &robot->loc,
                           .pose = &robot->pose,
                           .wm = &robot->wm,
                           .lm = &robot->lm,
                           .state = &robot->state_out,
                           .odo = &robot->walk_out.odom,
                           .kick = &robot->kick.state,
                           .link = &robot->link};
    bview_fill(&robot->view, &robot->view_params, &vi);
    const bview_ball_t *ball = &robot->view.ball;
    if (robot->reentry_pending) {
        robot_reentry_prior(robot);
        bview_fill(&robot->view, &robot->view_params, &vi);
    }
    /* The kick-off's "played" needs a ball the robot sees: a remembered one may lie anywhere. */
    game_update(&robot->game, t_us, ball->field_valid && ball->source == BVIEW_BALL_SEEN, ball->field_x_mm,
                ball->field_y_mm, &robot->game_out);
    (void)bhv_update_game(&robot->bhv, &robot->view, &robot->game_out, &robot->bhv_out);
    robot->counters.backoffs = robot->bhv.backoff.backoffs;
    if (robot->override.walk_valid) {
        robot->bhv_out.walk = robot->override.walk;
        robot->bhv_out.kick = HAL_KICK_NONE;
    }
    if (robot->override.head_valid) {
        robot->bhv_out.head = robot->override.head;
    }
}

/* The commands: walk (the walk engine executes it at 125 Hz), head, kick. */
static void robot_command(robot_t *robot, hal_commands_t *out)
{
    robot->walk_cmd = robot->bhv_out.walk;
    out->walk_valid = true;
    out->walk = robot->bhv_out.walk;
    out->head_valid = true;
    out->head = robot->bhv_out.head;
    out->kick = robot->bhv_out.kick;
    if (out->kick != HAL_KICK_NONE) {
        kick_request(&robot->kick, out->kick);
        robot->counters.kicks_requested++;
    }
}

/* The team message when due (8 Hz, report section 3). */
static void robot_team_message(robot_t *robot, int64_t t_us, hal_commands_t *out)
{
    if (!link_due(&robot->link, t_us)) {
        return;
    }
    /* The behaviour's intent, in the field frame the team shares. */
    const bhv_out_t *b = &robot->bhv_out;
    const int32_t s = robot->attack_sign;
    const comm_intent_t intent = {
        .role = (uint8_t)b->role,
        .action = b->mode == BHV_POSITION  ? COMM_ACTION_POSITION
                  : b->mode == BHV_SEARCH  ? COMM_ACTION_SEARCH
                  : b->mode == BHV_BACKOFF ? COMM_ACTION_BACKOFF
                                           : COMM_ACTION_GO_TO_BALL,
        .ttb_ms = b->ttb_ms,
        .target_x_mm = b->target_valid ? s * b->target_x_mm : 0,
        .target_y_mm = b->target_valid ? s * b->target_y_mm : 0,
    };
    size_t len = 0;
    if (link_make_packet(&robot->link, &robot->wm, &intent, t_us, out->radio.data, HAL_RADIO_MAX_BYTES, &len) ==
            COMM_OK &&
        len <= HAL_RADIO_MAX_BYTES) {
        out->radio.len = (uint16_t)len;
        out->radio_valid = true;
        robot->counters.radio_sent++;
    }
}

void robot_on_camera(robot_t *robot, const hal_camera_frame_t *frame, hal_commands_t *out)
{
    hal_commands_clear(out);
    if (frame == NULL || frame->y == NULL || frame->u == NULL || frame->v == NULL) {
        return;
    }
    if (robot->counters.camera_frames > 0 && frame->t_us < robot->last_camera_us) {
        return; /* time went backwards: the models refuse it, so the frame is ignored */
    }
    robot->counters.camera_frames++;
    robot->last_camera_us = frame->t_us;

    const fix_odo_t d = robot_odom_delta(robot);
    robot_vision(robot, frame);
    robot_loc(robot, &d);
    robot_local_model(robot, frame, &d);
    robot_world(robot, frame->t_us, &d);
    robot_behave(robot, frame->t_us);
    robot_command(robot, out);
    robot_team_message(robot, frame->t_us, out);
}

/* Eight camera periods (30 Hz) with no frame: the camera is taken for gone. */
#define ROBOT_CAMERA_STALE_US 266000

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

    if (robot->counters.camera_frames > 0 && frame->t_us - robot->last_camera_us > ROBOT_CAMERA_STALE_US) {
        /* No picture for a while (a camera fault): the last walk was chosen on a world that is
         * gone, and walking it on blind took robots across the field into a penalty. Stand
         * until the camera is back. */
        robot->walk_cmd = (hal_walk_cmd_t){0, 0, 0};
        out->walk_valid = true;
        out->walk = robot->walk_cmd;
    }
    if (kick_on_sensors(&robot->kick, frame->kick_active, frame->t_us)) {
        /* The kick owns the legs: no walk tick, no odometry (the body stands while it kicks). */
        walk_halt(&robot->walk);
    } else {
        walk_in_t wi = {robot->walk_cmd, (int32_t)dt};
        if (walk_update(&robot->walk, &wi, &robot->walk_out) == WALK_OK) {
            out->legs_valid = true;
            memcpy(out->leg_joint_bam, robot->walk_out.leg_joint_bam, sizeof(out->leg_joint_bam));
        }
    }
    (void)st_update(&robot->state, frame, &robot->state_out);
}

robot_status_t robot_on_radio(robot_t *robot, const hal_radio_packet_t *packet)
{
    if (robot == NULL) {
        return ROBOT_ERR_ARG;
    }
    if (packet == NULL || packet->len > HAL_RADIO_MAX_BYTES) {
        robot->counters.radio_dropped++;
        return ROBOT_ERR_PACKET;
    }
    robot->counters.radio_received++;
    const int64_t now = robot->hal != NULL ? hal_clock_us(robot->hal) : robot->last_camera_us;
    if (link_on_packet(&robot->link, &robot->wm, packet->data, packet->len, now) != COMM_OK) {
        robot->counters.radio_dropped++;
        return ROBOT_ERR_PACKET;
    }
    return ROBOT_OK;
}

/* A pose of the attack frame in the field frame (localisation's). */
static fix_pose_t robot_attack_to_field(const robot_t *robot, const fix_pose_t *a)
{
    const int32_t s = robot->attack_sign;
    return (fix_pose_t){s * a->x_mm, s * a->y_mm, s > 0 ? a->heading_bam : (bam_t)(a->heading_bam + FIX_BAM_HALF)};
}

/* Localisation told where the referee has put the robot: at SET, a robot whose belief is not
 * a legal kick-off position was placed on its placement pose; a robot whose penalty was
 * lifted stands at the re-entry pose. */
static void robot_game_priors(robot_t *robot, const game_events_t *ev)
{
    const int32_t s = robot->attack_sign;
    const int32_t ax = s * robot->pose.pose.x_mm, ay = s * robot->pose.pose.y_mm;
    const bool ours = robot->game.gc.kickoff_team == robot->params.team;
    fix_pose_t a;
    if (ev->placed && !game_pose_legal(robot->params.number, ours, ax, ay, 0)) {
        game_placement_pose(robot->params.number, ours, &a);
        const fix_pose_t f = robot_attack_to_field(robot, &a);
        loc_set_pose(&robot->loc, &f, 250, (bam_t)(65536 * 20 / 360));
        robot->counters.loc_priors++;
    } else if (ev->reentered) {
        /* At the next camera frame, after the frame's localisation update (which would
         * otherwise move it by the odometry of the time off the field). */
        robot->reentry_pending = true;
    }
}

/* The re-entry prior: the pose by the half-way line on the side line to its left as it attacks
 * (the referee's rule, game.h); the estimate follows at once, so this frame's behaviour
 * already starts from it. */
static void robot_reentry_prior(robot_t *robot)
{
    robot->reentry_pending = false;
    fix_pose_t a;
    game_reentry_pose(1, &a);
    const fix_pose_t f = robot_attack_to_field(robot, &a);
    loc_set_pose(&robot->loc, &f, 200, (bam_t)(65536 * 15 / 360));
    loc_estimate(&robot->loc, &robot->pose);
    robot->counters.loc_priors++;
}

robot_status_t robot_on_game(robot_t *robot, const hal_gc_packet_t *packet, hal_commands_t *out)
{
    if (robot == NULL) {
        return ROBOT_ERR_ARG;
    }
    if (out != NULL) {
        hal_commands_clear(out);
    }
    if (packet == NULL || packet->len > HAL_GC_MAX_BYTES) {
        robot->counters.game_refused++;
        return ROBOT_ERR_PACKET;
    }
    const int64_t now = robot->hal != NULL ? hal_clock_us(robot->hal) : robot->last_camera_us;
    game_events_t ev;
    const game_status_t st = game_on_packet(&robot->game, packet->data, packet->len, now, &ev);
    if (st != GAME_OK) {
        robot->counters.game_refused++;
        return st == GAME_ERR_STALE ? ROBOT_ERR_STALE : ROBOT_ERR_PACKET;
    }
    robot->counters.game_packets++;
    robot->attack_sign = robot->game.attack_sign; /* the goal the team defends, half by half */
    robot_game_priors(robot, &ev);
    game_out_t g;
    const bview_ball_t *b = &robot->view.ball;
    game_update(&robot->game, now, b->field_valid, b->field_x_mm, b->field_y_mm, &g);
    if (g.act == GAME_ACT_STAND) {
        /* Legs still now: the walk engine would go on with the last command until the next
         * camera frame, and a penalised robot gets none (it is off the field). */
        robot->walk_cmd = (hal_walk_cmd_t){0, 0, 0};
        if (out != NULL) {
            out->walk_valid = true;
            out->walk = robot->walk_cmd;
        }
    }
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
