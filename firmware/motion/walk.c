/* walk.c - parametric trot, foot paths, leg IK and odometry; see walk.h. */
#include "motion/walk.h"

#include <string.h>

/* 2 pi / 65536 in Q30: rad per bam. */
#define RAD_PER_BAM_Q30 102944

static const hal_leg_t leg_order[HAL_LEG_COUNT] = {HAL_LEG_LF, HAL_LEG_RF, HAL_LEG_LH, HAL_LEG_RH};

static bool leg_is_hind(hal_leg_t leg) { return leg == HAL_LEG_LH || leg == HAL_LEG_RH; }
static bool leg_is_left(hal_leg_t leg) { return leg == HAL_LEG_LF || leg == HAL_LEG_LH; }

void walk_default_params(walk_params_t *p)
{
    /* Hand-tuned in the walk lab (host_sim/walklab/, coordinate search by hand over a dozen
     * parameters, commanded at 400 mm/s): about 390 mm/s there. The GA's starting reference. */
    memset(p, 0, sizeof(*p));
    for (int k = 0; k < WALK_PAIR_COUNT; k++) {
        walk_leg_params_t *l = &p->leg[k];
        bool hind = k == WALK_PAIR_HIND;
        l->neutral_x_mm = hind ? -15 : 0;
        l->neutral_y_mm = 5;
        l->lift_vel_mm_s[0] = -300;
        l->lift_vel_mm_s[2] = hind ? 300 : 400;
        l->down_vel_mm_s[0] = -100;
        l->down_vel_mm_s[2] = hind ? -300 : -400;
        l->lift_phase_q16 = 0;
        l->down_phase_q16 = 32768; /* trot: each diagonal pair swings half the period */
        kin_default_leg(&p->kin[k], hind);
    }
    p->height_mm = 105;
    p->pitch_bam = fix_deg_to_bam(4);
    p->hop_mm = 0;
    p->sway_mm = 0;
    p->period_us = 350000;
    p->foot_radius_mm = 13;
    p->max_vx_mm_s = 400;
    p->max_vy_mm_s = 200;
    p->max_turn_bam_s = 26000; /* ~2.5 rad/s */
    p->max_acc_mm_s2 = 2000;
    p->max_turn_acc_bam_s2 = 80000;
}

bool walk_params_valid(const walk_params_t *p)
{
    if (p == NULL || p->period_us < 80000 || p->period_us > 2000000 || p->height_mm < 30 || p->height_mm > 200 ||
        p->foot_radius_mm < 0 || p->foot_radius_mm > 50 || p->hop_mm < 0 || p->hop_mm > 50 || p->sway_mm < 0 ||
        p->sway_mm > 50 || p->pitch_bam < -fix_deg_to_bam(45) || p->pitch_bam > fix_deg_to_bam(45) ||
        p->max_vx_mm_s <= 0 || p->max_vx_mm_s > 2000 || p->max_vy_mm_s <= 0 || p->max_vy_mm_s > 2000 ||
        p->max_turn_bam_s <= 0 || p->max_turn_bam_s > 200000 || p->max_acc_mm_s2 <= 0 || p->max_acc_mm_s2 > 100000 ||
        p->max_turn_acc_bam_s2 <= 0 || p->max_turn_acc_bam_s2 > 10000000) {
        return false;
    }
    for (int k = 0; k < WALK_PAIR_COUNT; k++) {
        const walk_leg_params_t *l = &p->leg[k];
        if (l->lift_phase_q16 < 0 || l->lift_phase_q16 >= 65536 || l->down_phase_q16 <= l->lift_phase_q16 ||
            l->down_phase_q16 > 65536 || l->down_phase_q16 - l->lift_phase_q16 >= 65536 - 64 || /* keep some stance */
            l->neutral_x_mm < -100 || l->neutral_x_mm > 100 || l->neutral_y_mm < -60 || l->neutral_y_mm > 60 ||
            !kin_params_valid(&p->kin[k])) {
            return false;
        }
        for (int a = 0; a < 3; a++) {
            if (l->lift_vel_mm_s[a] < -5000 || l->lift_vel_mm_s[a] > 5000 || l->down_vel_mm_s[a] < -5000 ||
                l->down_vel_mm_s[a] > 5000) {
                return false;
            }
        }
    }
    return true;
}

walk_status_t walk_init(walk_t *w, const walk_params_t *params)
{
    if (w == NULL) {
        return WALK_ERR_ARG;
    }
    if (!walk_params_valid(params)) {
        return WALK_ERR_PARAMS;
    }
    memset(w, 0, sizeof(*w));
    w->params = *params;
    return WALK_OK;
}

void walk_halt(walk_t *w) { w->vel = (hal_walk_cmd_t){0, 0, 0}; }

void walk_reset_odom(walk_t *w)
{
    w->odom_x_nm = 0;
    w->odom_y_nm = 0;
    w->odom_heading = 0u;
}

q16_t walk_leg_phase(uint32_t phase, hal_leg_t leg)
{
    /* trot: the diagonal pairs LF+RH and RF+LH half a period apart */
    uint32_t off = (leg == HAL_LEG_RF || leg == HAL_LEG_LH) ? 0x80000000u : 0u;
    return (q16_t)((phase + off) >> 16);
}

bool walk_swing_progress(const walk_leg_params_t *lp, q16_t ph, q16_t *progress_q16)
{
    uint32_t lift = (uint32_t)lp->lift_phase_q16, down = (uint32_t)lp->down_phase_q16;
    uint32_t swing = down - lift; /* > 0, < 65536 (validated) */
    uint32_t uph = (uint32_t)ph;
    if (uph >= lift && uph < down) {
        *progress_q16 = (q16_t)(((uph - lift) << 16) / swing);
        return true;
    }
    uint32_t stance = 65536u - swing;
    uint32_t since = (uph - down) & 0xFFFFu; /* time since set-down */
    *progress_q16 = (q16_t)((since << 16) / stance);
    return false;
}

static int32_t sat(int64_t v) { return fix_sat32(v); }

/* nm -> mm, rounded to nearest (ties away from zero) */
static int64_t nm_to_mm(int64_t nm) { return nm >= 0 ? (nm + 500000) / 1000000 : -((-nm + 500000) / 1000000); }

/* Cubic Hermite from p0 to p1 with end tangents t0, t1 (already scaled by the duration). */
static int32_t hermite(q16_t s, int32_t p0, int32_t t0, int32_t p1, int32_t t1)
{
    q16_t s2 = fix_mul(s, s), s3 = fix_mul(s2, s);
    q16_t h00 = 2 * s3 - 3 * s2 + FIX_ONE;
    q16_t h10 = s3 - 2 * s2 + s;
    q16_t h01 = -2 * s3 + 3 * s2;
    q16_t h11 = s3 - s2;
    int64_t acc = (int64_t)h00 * p0 + (int64_t)h10 * t0 + (int64_t)h01 * p1 + (int64_t)h11 * t1;
    return sat(fix_round_shift64(acc, 16u));
}

/* mm/s * duration (s, Q16) -> um */
static int32_t vel_times_q16(int64_t v_um_s, int32_t t_s_q16) { return sat(fix_round_shift64(v_um_s * t_s_q16, 16u)); }

static int32_t step_toward(int32_t cur, int32_t target, int32_t max_step)
{
    int32_t d = fix_clamp(fix_sub_sat(target, cur), -max_step, max_step);
    return cur + d;
}

walk_status_t walk_update(walk_t *w, const walk_in_t *in, walk_out_t *out)
{
    if (w == NULL || in == NULL || out == NULL || in->dt_us <= 0 || in->dt_us > 100000) {
        return WALK_ERR_ARG;
    }
    const walk_params_t *p = &w->params;
    const int32_t dt = in->dt_us;

    /* 1. speed and acceleration limits: the executed velocity */
    int32_t dv = fix_max(1, fix_muldiv(p->max_acc_mm_s2, dt, 1000000));
    int32_t dw = fix_max(1, fix_muldiv(p->max_turn_acc_bam_s2, dt, 1000000));
    w->vel.vx_mm_s = step_toward(w->vel.vx_mm_s, fix_clamp(in->cmd.vx_mm_s, -p->max_vx_mm_s, p->max_vx_mm_s), dv);
    w->vel.vy_mm_s = step_toward(w->vel.vy_mm_s, fix_clamp(in->cmd.vy_mm_s, -p->max_vy_mm_s, p->max_vy_mm_s), dv);
    w->vel.turn_bam_s = step_toward(w->vel.turn_bam_s,
                                    fix_clamp(in->cmd.turn_bam_s, -p->max_turn_bam_s, p->max_turn_bam_s), dw);
    const hal_walk_cmd_t v = w->vel;

    /* 2. odometry, midpoint rule: heading advances w dt, the step is rotated by the mean heading */
    int64_t dth = ((int64_t)v.turn_bam_s * dt * 65536) / 1000000; /* 2^32 = one turn */
    uint32_t mid = w->odom_heading + (uint32_t)(int32_t)(dth / 2);
    int32_t s30, c30;
    fix_sincos_q30((bam_t)(mid >> 16), &s30, &c30);
    int64_t dx = (int64_t)v.vx_mm_s * dt, dy = (int64_t)v.vy_mm_s * dt; /* mm/s * us = nm */
    w->odom_x_nm += fix_round_shift64(dx * c30 - dy * s30, 30u);
    w->odom_y_nm += fix_round_shift64(dx * s30 + dy * c30, 30u);
    w->odom_heading += (uint32_t)(int32_t)dth;

    /* 3. phase */
    w->phase += (uint32_t)(((uint64_t)(uint32_t)dt << 32) / (uint32_t)p->period_us);

    /* 4. body posture this tick */
    bam_t ph_bam = (bam_t)(w->phase >> 16);
    int32_t body_h_um = p->height_mm * 1000 + fix_mul(p->hop_mm * 1000, fix_sin(2 * ph_bam));
    int32_t sway_um = fix_mul(p->sway_mm * 1000, fix_sin(ph_bam));
    int32_t sp, cp;
    fix_sincos_q30(p->pitch_bam, &sp, &cp);
    const int64_t w_q30 = (int64_t)v.turn_bam_s * RAD_PER_BAM_Q30; /* rad/s, Q30 */

    out->stance_mask = 0;
    out->clamp_mask = 0;
    for (int i = 0; i < HAL_LEG_COUNT; i++) {
        hal_leg_t leg = leg_order[i];
        bool hind = leg_is_hind(leg), left = leg_is_left(leg);
        int pair = hind ? WALK_PAIR_HIND : WALK_PAIR_FRONT;
        const walk_leg_params_t *lp = &p->leg[pair];
        int32_t side = left ? 1 : -1;
        /* neutral point from the body centre, ground-aligned body frame, um */
        int32_t nx = (hind ? -WALK_HIP_X_MM : WALK_HIP_X_MM) * 1000 + lp->neutral_x_mm * 1000;
        int32_t ny = side * (WALK_HIP_Y_MM_X10 * 100 + lp->neutral_y_mm * 1000);
        /* velocity of the ground under this foot vs the body (um/s): v + w x r */
        int64_t gx = (int64_t)v.vx_mm_s * 1000 - fix_round_shift64(w_q30 * ny, 30u);
        int64_t gy = (int64_t)v.vy_mm_s * 1000 + fix_round_shift64(w_q30 * nx, 30u);
        uint32_t swing_q16 = (uint32_t)(lp->down_phase_q16 - lp->lift_phase_q16);
        /* durations in seconds, Q16 */
        int32_t t_swing = fix_muldiv(p->period_us, (int32_t)swing_q16, 1000000);
        int32_t t_stance = fix_muldiv(p->period_us, (int32_t)(65536u - swing_q16), 1000000);
        int32_t dxs = vel_times_q16(gx, t_stance), dys = vel_times_q16(gy, t_stance);
        q16_t prog;
        bool air = walk_swing_progress(lp, walk_leg_phase(w->phase, leg), &prog);
        int32_t fx, fy, fz;
        if (!air) {
            q16_t k = FIX_HALF - prog; /* +1/2 at set-down .. -1/2 at lift */
            fx = nx + fix_mul(dxs, k);
            fy = ny + fix_mul(dys, k);
            fz = 0;
            out->stance_mask |= (uint8_t)(1u << leg);
        } else {
            int32_t lx = nx - dxs / 2, ly = ny - dys / 2, dnx = nx + dxs / 2, dny = ny + dys / 2;
            fx = hermite(prog, lx, vel_times_q16((int64_t)lp->lift_vel_mm_s[0] * 1000, t_swing), dnx,
                         vel_times_q16((int64_t)lp->down_vel_mm_s[0] * 1000, t_swing));
            fy = hermite(prog, ly, vel_times_q16((int64_t)side * lp->lift_vel_mm_s[1] * 1000, t_swing), dny,
                         vel_times_q16((int64_t)side * lp->down_vel_mm_s[1] * 1000, t_swing));
            fz = hermite(prog, 0, vel_times_q16((int64_t)lp->lift_vel_mm_s[2] * 1000, t_swing), 0,
                         vel_times_q16((int64_t)lp->down_vel_mm_s[2] * 1000, t_swing));
            fz = fix_max(fz, 0); /* the foot cannot go into the ground */
        }
        /* relative to the body centre, then into the pitched body frame, then the hip */
        int64_t rx = fx, ry = (int64_t)fy - sway_um;
        int64_t rz = (int64_t)fz + p->foot_radius_mm * 1000 - body_h_um;
        int64_t bx = fix_round_shift64(rx * cp - rz * sp, 30u);
        int64_t bz = fix_round_shift64(rx * sp + rz * cp, 30u);
        int64_t hx = bx - (hind ? -WALK_HIP_X_MM : WALK_HIP_X_MM) * 1000;
        int64_t hy = ry - side * WALK_HIP_Y_MM_X10 * 100;
        kin_vec_t target = {sat(hind ? -hx : hx), sat(left ? hy : -hy), sat(bz)};
        kin_joints_t j;
        unsigned flags = kin_ik(&p->kin[pair], &target, &j, NULL);
        if ((flags & ~(unsigned)KIN_OK) != 0u) {
            out->clamp_mask |= (uint8_t)(1u << leg);
        }
        out->foot_leg[leg] = target;
        kin_leg_to_hal(&j, hind, &out->leg_joint_bam[leg * HAL_JOINTS_PER_LEG]);
    }
    if (out->clamp_mask != 0u) {
        w->clamp_count++;
    }
    out->executed = v;
    out->odom.x_mm = sat(nm_to_mm(w->odom_x_nm));
    out->odom.y_mm = sat(nm_to_mm(w->odom_y_nm));
    out->odom.heading_bam = fix_bam_wrap((bam_t)(w->odom_heading >> 16));
    out->body_height_mm = body_h_um / 1000;
    out->body_pitch_bam = p->pitch_bam;
    return WALK_OK;
}
