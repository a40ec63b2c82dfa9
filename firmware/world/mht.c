/* mht.c - the bank of ball Kalman filters; the model and the scaling are in mht.h. */
#include "world/mht.h"

#include <string.h>

/* F and the friction terms are Q28: every entry is at most 1 in magnitude (rotation, f) or
 * 0.25 s (a, for a substep of at most 250 ms), so Q28 keeps 4e-9 relative precision where Q16
 * would put a 2e-4 relative error on dt (33333 us = 2184.5 LSB of Q16 seconds). */
#define MHT_F_SHIFT 28
#define MHT_F_ONE ((int32_t)1 << MHT_F_SHIFT)
#define MHT_US_PER_S 1000000
/* 2 pi * 2^16 / 65536 bam: radians (Q16) per bam is 2 pi / 65536. */
#define MHT_TWO_PI_Q16 411775

void mht_params_default(mht_params_t *params)
{
    /* The ball rolls out about 1.3 s after a kick on carpet: a 1.5 m/s kick stops near 2 m. */
    params->friction_tau_ms = 1300;
    /* Unmodelled accelerations (bumps, robots brushing it); kicks start new hypotheses. */
    params->accel_sigma_mm_s2 = 600;
    params->odo_trans_frac_q16 = FIX_ONE / 10; /* 10 % of each step's translation */
    params->odo_rot_frac_q16 = FIX_ONE / 10;   /* 10 % of each step's rotation */
    params->gate_d2_q16 = 9 * FIX_ONE;         /* 3 standard deviations, see mht.h */
    params->init_vel_sigma_mm_s = 1500;
    /* "Covers the field": a position std of about 1.5 m on both axes. */
    params->prune_var_mm2 = 2 * 1500 * 1500;
}

bool mht_params_valid(const mht_params_t *p)
{
    return p != NULL && p->friction_tau_ms >= 100 && p->friction_tau_ms <= 100000 && p->accel_sigma_mm_s2 >= 0 &&
           p->accel_sigma_mm_s2 <= 20000 && p->odo_trans_frac_q16 >= 0 && p->odo_trans_frac_q16 <= FIX_ONE &&
           p->odo_rot_frac_q16 >= 0 && p->odo_rot_frac_q16 <= FIX_ONE && p->gate_d2_q16 > 0 &&
           p->init_vel_sigma_mm_s > 0 && p->init_vel_sigma_mm_s <= 8000 && p->prune_var_mm2 > 0 &&
           p->prune_var_mm2 <= INT32_MAX / 32;
}

mht_status_t mht_init(mht_t *mht, const mht_params_t *params)
{
    mht_params_t def;
    if (mht == NULL) {
        return MHT_ERR_ARG;
    }
    if (params == NULL) {
        mht_params_default(&def);
        params = &def;
    }
    if (!mht_params_valid(params)) {
        return MHT_ERR_ARG;
    }
    memset(mht, 0, sizeof(*mht));
    mht->params = *params;
    return MHT_OK;
}

void mht_clear(mht_t *mht)
{
    for (int i = 0; i < MHT_CAPACITY; i++) {
        mht->filters[i].active = false;
    }
}

bool mht_reading_valid(const mht_reading_t *z)
{
    if (z == NULL || z->x_mm < -MHT_POS_LIMIT_MM || z->x_mm > MHT_POS_LIMIT_MM || z->y_mm < -MHT_POS_LIMIT_MM ||
        z->y_mm > MHT_POS_LIMIT_MM) {
        return false;
    }
    if (z->var_xx_mm2 < MHT_R_MIN_MM2 || z->var_xx_mm2 > MHT_R_MAX_MM2 || z->var_yy_mm2 < MHT_R_MIN_MM2 ||
        z->var_yy_mm2 > MHT_R_MAX_MM2) {
        return false;
    }
    /* Positive definite: det > 0 (exact in 64 bits: each factor < 2^27). */
    int64_t det = (int64_t)z->var_xx_mm2 * z->var_yy_mm2 - (int64_t)z->var_xy_mm2 * z->var_xy_mm2;
    return det > 0;
}

/* Stores m as the filter's covariance, mirrored to exact symmetry (the mean of the two
 * triangles) with the diagonal clamped to [1, MHT_VAR_MAX_Q4] (positive, never saturating). */
static void mht_store_p(mht_filter_t *f, const fix_m4i_t *m)
{
    for (int i = 0; i < 4; i++) {
        for (int j = i + 1; j < 4; j++) {
            int32_t v = (int32_t)fix_round_shift64((int64_t)m->m[i][j] + m->m[j][i], 1);
            f->p_q4[i][j] = v;
            f->p_q4[j][i] = v;
        }
        f->p_q4[i][i] = fix_clamp(m->m[i][i], 1, MHT_VAR_MAX_Q4);
    }
}

static void mht_load_p(const mht_filter_t *f, fix_m4i_t *m)
{
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            m->m[i][j] = f->p_q4[i][j];
        }
    }
}

void mht_filter_start(mht_filter_t *f, const mht_params_t *params, const mht_reading_t *z, int64_t t_us)
{
    memset(f, 0, sizeof(*f));
    f->x_q8[0] = z->x_mm * (1 << MHT_POS_SHIFT);
    f->x_q8[1] = z->y_mm * (1 << MHT_POS_SHIFT);
    f->p_q4[0][0] = z->var_xx_mm2 * (1 << MHT_COV_SHIFT);
    f->p_q4[0][1] = z->var_xy_mm2 * (1 << MHT_COV_SHIFT);
    f->p_q4[1][0] = f->p_q4[0][1];
    f->p_q4[1][1] = z->var_yy_mm2 * (1 << MHT_COV_SHIFT);
    int64_t vv = (int64_t)params->init_vel_sigma_mm_s * params->init_vel_sigma_mm_s;
    f->p_q4[2][2] = fix_sat32(vv * (1 << MHT_COV_SHIFT));
    f->p_q4[3][3] = f->p_q4[2][2];
    f->last_update_us = t_us;
    f->updates = 1;
    f->active = true;
}

static int32_t mht_mul_f(int64_t a, int64_t b) { return fix_sat32(fix_round_shift64(a * b, MHT_F_SHIFT)); }

/* One propagation over dt_us <= min(MHT_MAX_SUBSTEP_US, tau / 4) (so x = dt / tau <= 1/4). */
static void mht_propagate_once(mht_filter_t *flt, const mht_params_t *params, const fix_odo_t *motion, int32_t dt_us)
{
    /* x = dt / tau; phi(x) = (1 - e^-x) / x by its series (Horner, truncation x^6/5040 < 5e-8
     * at x = 1/4); a = dt phi(x) = tau (1 - f); f = e^-x = 1 - x phi(x). All Q28. */
    int32_t x = fix_muldiv(dt_us, MHT_F_ONE, params->friction_tau_ms * 1000);
    int64_t phi = MHT_F_ONE;
    for (int k = 6; k >= 2; k--) {
        phi = MHT_F_ONE - fix_round_shift64((int64_t)x * phi, MHT_F_SHIFT) / k;
    }
    int32_t dt_s = fix_muldiv(dt_us, MHT_F_ONE, MHT_US_PER_S);
    int32_t a = mht_mul_f(dt_s, phi);
    int32_t fr = MHT_F_ONE - mht_mul_f(x, phi);

    int32_t s30, c30;
    fix_sincos_q30(motion->dheading_bam, &s30, &c30);
    int32_t c = fix_round_shift32(c30, 30 - MHT_F_SHIFT);
    int32_t s = fix_round_shift32(s30, 30 - MHT_F_SHIFT);
    /* Rot(-dtheta) = [c s; -s c]. */
    fix_m4i_t F;
    memset(&F, 0, sizeof F);
    const int32_t rot[2][2] = {{c, s}, {-s, c}};
    for (int i = 0; i < 2; i++) {
        for (int j = 0; j < 2; j++) {
            F.m[i][j] = rot[i][j];
            F.m[i][2 + j] = mht_mul_f(a, rot[i][j]);
            F.m[2 + i][2 + j] = mht_mul_f(fr, rot[i][j]);
        }
    }

    /* x' = F x - Rot d */
    fix_v4i_t xv, xn;
    memcpy(xv.v, flt->x_q8, sizeof xv.v);
    fix_m4i_mul_v_q(&F, &xv, MHT_F_SHIFT, &xn);
    int64_t dx = (int64_t)motion->dx_mm * (1 << MHT_POS_SHIFT);
    int64_t dy = (int64_t)motion->dy_mm * (1 << MHT_POS_SHIFT);
    xn.v[0] = fix_sub_sat(xn.v[0], fix_sat32(fix_round_shift64(c * dx + s * dy, MHT_F_SHIFT)));
    xn.v[1] = fix_sub_sat(xn.v[1], fix_sat32(fix_round_shift64(-s * dx + c * dy, MHT_F_SHIFT)));
    memcpy(flt->x_q8, xn.v, sizeof xn.v);

    /* P' = F P F' */
    fix_m4i_t P, FP, Ft, FPFt;
    mht_load_p(flt, &P);
    fix_m4i_mul_q(&F, &P, MHT_F_SHIFT, &FP);
    fix_m4i_transpose(&F, &Ft);
    fix_m4i_mul_q(&FP, &Ft, MHT_F_SHIFT, &FPFt);

    /* + G Q G': g_v = sigma_a dt (mm/s), g_p = sigma_a dt^2 / 2 (mm), both * 2^8. */
    int64_t gv = (int64_t)params->accel_sigma_mm_s2 * dt_us * (1 << MHT_POS_SHIFT) / MHT_US_PER_S;
    int64_t gp = gv * dt_us / (2 * MHT_US_PER_S);
    const unsigned q8sq_to_q4 = 2 * MHT_POS_SHIFT - MHT_COV_SHIFT;
    int32_t qpp = fix_sat32(fix_round_shift64(gp * gp, q8sq_to_q4));
    int32_t qpv = fix_sat32(fix_round_shift64(gp * gv, q8sq_to_q4));
    int32_t qvv = fix_sat32(fix_round_shift64(gv * gv, q8sq_to_q4));

    /* + Q_odo: (k_t |d|)^2 + (k_r |dtheta| |p'|)^2 on both position variances. */
    int64_t d_mm = fix_hypot(motion->dx_mm, motion->dy_mm);
    int64_t st_q8 = fix_round_shift64(params->odo_trans_frac_q16 * d_mm, 16 - MHT_POS_SHIFT);
    int64_t rad_q16 = (int64_t)fix_abs_sat(fix_bam_wrap(motion->dheading_bam)) * MHT_TWO_PI_Q16;
    rad_q16 = fix_round_shift64(rad_q16, 16);
    int64_t range_q8 = fix_hypot(flt->x_q8[0], flt->x_q8[1]);
    int64_t sr_q8 = fix_round_shift64(fix_round_shift64(params->odo_rot_frac_q16 * rad_q16, 16) * range_q8, 16);
    int64_t qodo = fix_round_shift64(st_q8 * st_q8 + sr_q8 * sr_q8, q8sq_to_q4);

    int32_t qpos = fix_sat32(qpp + qodo);
    for (int i = 0; i < 2; i++) {
        FPFt.m[i][i] = fix_add_sat(FPFt.m[i][i], qpos);
        FPFt.m[i][2 + i] = fix_add_sat(FPFt.m[i][2 + i], qpv);
        FPFt.m[2 + i][i] = fix_add_sat(FPFt.m[2 + i][i], qpv);
        FPFt.m[2 + i][2 + i] = fix_add_sat(FPFt.m[2 + i][2 + i], qvv);
    }
    mht_store_p(flt, &FPFt);
}

mht_status_t mht_filter_propagate(mht_filter_t *f, const mht_params_t *params, const fix_odo_t *motion, int32_t dt_us)
{
    if (f == NULL || motion == NULL || !mht_params_valid(params) || dt_us < 0 || dt_us > MHT_MAX_GAP_US ||
        motion->dx_mm < -MHT_POS_LIMIT_MM || motion->dx_mm > MHT_POS_LIMIT_MM || motion->dy_mm < -MHT_POS_LIMIT_MM ||
        motion->dy_mm > MHT_POS_LIMIT_MM) {
        return MHT_ERR_ARG;
    }
    /* Substeps of at most min(250 ms, tau / 4); the motion is applied in the first one. */
    int32_t step = fix_min(MHT_MAX_SUBSTEP_US, params->friction_tau_ms * 250);
    int32_t n = (dt_us + step - 1) / step;
    if (n < 1) {
        n = 1;
    }
    const fix_odo_t still = {0, 0, 0};
    int32_t done = 0;
    for (int32_t k = 0; k < n; k++) {
        int32_t next = (int32_t)((int64_t)dt_us * (k + 1) / n);
        mht_propagate_once(f, params, k == 0 ? motion : &still, next - done);
        done = next;
    }
    return MHT_OK;
}

static void mht_s_and_r(const mht_filter_t *f, const mht_reading_t *z, fix_m2i_t *S, fix_v2i_t *r, fix_v2i_t *r_q8)
{
    const int32_t k = 1 << MHT_COV_SHIFT;
    S->m[0][0] = fix_sat32((int64_t)f->p_q4[0][0] + (int64_t)z->var_xx_mm2 * k);
    S->m[0][1] = fix_sat32((int64_t)f->p_q4[0][1] + (int64_t)z->var_xy_mm2 * k);
    S->m[1][0] = S->m[0][1];
    S->m[1][1] = fix_sat32((int64_t)f->p_q4[1][1] + (int64_t)z->var_yy_mm2 * k);
    for (int i = 0; i < 2; i++) {
        int32_t zi = (i == 0 ? z->x_mm : z->y_mm) * (1 << MHT_POS_SHIFT);
        r_q8->v[i] = fix_sub_sat(zi, f->x_q8[i]);
        /* mm * 2^2 so that r has the unit whose square is S's (mm^2 * 2^4) */
        r->v[i] = fix_round_shift32(r_q8->v[i], MHT_POS_SHIFT - MHT_COV_SHIFT / 2);
    }
}

q16_t mht_filter_distance(const mht_filter_t *f, const mht_reading_t *z)
{
    fix_m2i_t S;
    fix_v2i_t r, r8;
    mht_s_and_r(f, z, &S, &r, &r8);
    return fix_m2i_mahalanobis_q16(&r, &S);
}

mht_status_t mht_filter_update(mht_filter_t *f, const mht_reading_t *z, int64_t t_us)
{
    if (f == NULL || !mht_reading_valid(z)) {
        return MHT_ERR_ARG;
    }
    fix_m2i_t S, Ppp, Pvp;
    fix_v2i_t r, r8;
    mht_s_and_r(f, z, &S, &r, &r8);
    for (int i = 0; i < 2; i++) {
        for (int j = 0; j < 2; j++) {
            Ppp.m[i][j] = f->p_q4[i][j];
            Pvp.m[i][j] = f->p_q4[2 + i][j];
        }
    }
    fix_m2_t Kp, Kv;
    if (!fix_m2i_gain_q16(&Ppp, &S, &Kp) || !fix_m2i_gain_q16(&Pvp, &S, &Kv)) {
        return MHT_ERR_NUMERIC;
    }
    int32_t K[4][2];
    for (int i = 0; i < 2; i++) {
        for (int j = 0; j < 2; j++) {
            K[i][j] = Kp.m[i][j];
            K[2 + i][j] = Kv.m[i][j];
        }
    }
    /* x += K r (Q16 * mm*2^8 -> mm*2^8) */
    for (int i = 0; i < 4; i++) {
        int64_t acc = (int64_t)K[i][0] * r8.v[0] + (int64_t)K[i][1] * r8.v[1];
        f->x_q8[i] = fix_add_sat(f->x_q8[i], fix_sat32(fix_round_shift64(acc, FIX_SHIFT)));
    }
    /* Joseph form: P = A P A' + K R K', A = I - K H. */
    fix_m4i_t A, At, P, AP, APAt;
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            A.m[i][j] = (i == j ? FIX_ONE : 0) - (j < 2 ? K[i][j] : 0);
        }
    }
    mht_load_p(f, &P);
    fix_m4i_mul_q(&A, &P, FIX_SHIFT, &AP);
    fix_m4i_transpose(&A, &At);
    fix_m4i_mul_q(&AP, &At, FIX_SHIFT, &APAt);
    const int32_t R[2][2] = {{z->var_xx_mm2 * (1 << MHT_COV_SHIFT), z->var_xy_mm2 * (1 << MHT_COV_SHIFT)},
                             {z->var_xy_mm2 * (1 << MHT_COV_SHIFT), z->var_yy_mm2 * (1 << MHT_COV_SHIFT)}};
    int32_t KR[4][2];
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 2; j++) {
            int64_t acc = (int64_t)K[i][0] * R[0][j] + (int64_t)K[i][1] * R[1][j];
            KR[i][j] = fix_sat32(fix_round_shift64(acc, FIX_SHIFT));
        }
    }
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            int64_t acc = (int64_t)KR[i][0] * K[j][0] + (int64_t)KR[i][1] * K[j][1];
            APAt.m[i][j] = fix_add_sat(APAt.m[i][j], fix_sat32(fix_round_shift64(acc, FIX_SHIFT)));
        }
    }
    mht_store_p(f, &APAt);
    f->last_update_us = t_us;
    f->updates++;
    return MHT_OK;
}

int64_t mht_filter_trace_q4(const mht_filter_t *f) { return (int64_t)f->p_q4[0][0] + f->p_q4[1][1]; }

void mht_best(const mht_t *mht, mht_out_t *out)
{
    memset(out, 0, sizeof(*out));
    for (int i = 0; i < MHT_MAX_READINGS; i++) {
        out->assoc[i] = -1;
    }
    int best = -1;
    int64_t best_tr = 0;
    for (int i = 0; i < MHT_CAPACITY; i++) {
        const mht_filter_t *f = &mht->filters[i];
        if (!f->active) {
            continue;
        }
        out->count++;
        int64_t tr = mht_filter_trace_q4(f);
        if (best < 0 || tr < best_tr) {
            best = i;
            best_tr = tr;
        }
    }
    if (best < 0) {
        return;
    }
    const mht_filter_t *f = &mht->filters[best];
    out->valid = true;
    out->best = (uint8_t)best;
    out->x_mm = fix_round_shift32(f->x_q8[0], MHT_POS_SHIFT);
    out->y_mm = fix_round_shift32(f->x_q8[1], MHT_POS_SHIFT);
    out->vx_mm_s = fix_round_shift32(f->x_q8[2], MHT_POS_SHIFT);
    out->vy_mm_s = fix_round_shift32(f->x_q8[3], MHT_POS_SHIFT);
    out->var_xx_mm2 = fix_max(1, fix_round_shift32(f->p_q4[0][0], MHT_COV_SHIFT));
    out->var_xy_mm2 = fix_round_shift32(f->p_q4[0][1], MHT_COV_SHIFT);
    out->var_yy_mm2 = fix_max(1, fix_round_shift32(f->p_q4[1][1], MHT_COV_SHIFT));
    out->last_update_us = f->last_update_us;
}

/* Start a filter from z in a free slot or in place of the least likely one. Returns the slot,
 * or -1 when every filter is likelier than the newcomer. */
static int mht_spawn(mht_t *mht, const mht_reading_t *z, int64_t t_us, uint8_t *pruned_mask)
{
    int slot = -1;
    int64_t worst_tr = -1;
    for (int i = 0; i < MHT_CAPACITY; i++) {
        if (!mht->filters[i].active) {
            slot = i;
            worst_tr = -1;
            break;
        }
        int64_t tr = mht_filter_trace_q4(&mht->filters[i]);
        if (tr > worst_tr) {
            worst_tr = tr;
            slot = i;
        }
    }
    if (worst_tr >= 0) {
        int64_t new_tr = ((int64_t)z->var_xx_mm2 + z->var_yy_mm2) * (1 << MHT_COV_SHIFT);
        if (new_tr >= worst_tr) {
            mht->counters.dropped++;
            return -1;
        }
        mht->counters.evicted++;
        *pruned_mask = (uint8_t)(*pruned_mask | (1u << slot));
    }
    mht_filter_start(&mht->filters[slot], &mht->params, z, t_us);
    mht->counters.spawned++;
    return slot;
}

mht_status_t mht_step(mht_t *mht, const mht_in_t *in, mht_out_t *out)
{
    if (out != NULL) {
        memset(out, 0, sizeof(*out));
    }
    if (mht == NULL || in == NULL || out == NULL) {
        return MHT_ERR_ARG;
    }
    bool ok = in->reading_count <= MHT_MAX_READINGS && in->motion.dx_mm >= -MHT_POS_LIMIT_MM &&
              in->motion.dx_mm <= MHT_POS_LIMIT_MM && in->motion.dy_mm >= -MHT_POS_LIMIT_MM &&
              in->motion.dy_mm <= MHT_POS_LIMIT_MM;
    for (int i = 0; ok && i < in->reading_count; i++) {
        ok = mht_reading_valid(&in->readings[i]);
    }
    if (!ok) {
        mht->counters.rejected++;
        mht_best(mht, out);
        return MHT_ERR_ARG;
    }
    if (mht->started && in->t_us < mht->t_us) {
        mht->counters.rejected++;
        mht_best(mht, out);
        return MHT_ERR_TIME;
    }
    int64_t dt = mht->started ? in->t_us - mht->t_us : 0;
    mht->t_us = in->t_us;
    mht->started = true;
    mht->counters.steps++;

    uint8_t pruned = 0;
    if (dt > MHT_MAX_GAP_US) {
        for (int i = 0; i < MHT_CAPACITY; i++) {
            if (mht->filters[i].active) {
                pruned = (uint8_t)(pruned | (1u << i));
                mht->counters.pruned++;
            }
        }
        mht_clear(mht);
    } else {
        for (int i = 0; i < MHT_CAPACITY; i++) {
            if (mht->filters[i].active) {
                (void)mht_filter_propagate(&mht->filters[i], &mht->params, &in->motion, (int32_t)dt);
            }
        }
    }

    int8_t assoc[MHT_MAX_READINGS];
    uint8_t spawned = 0;
    for (int r = 0; r < in->reading_count; r++) {
        const mht_reading_t *z = &in->readings[r];
        int best = -1;
        q16_t best_d2 = FIX_MAX;
        for (int i = 0; i < MHT_CAPACITY; i++) {
            if (!mht->filters[i].active) {
                continue;
            }
            q16_t d2 = mht_filter_distance(&mht->filters[i], z);
            if (best < 0 || d2 < best_d2) {
                best = i;
                best_d2 = d2;
            }
        }
        if (best >= 0 && best_d2 < mht->params.gate_d2_q16) {
            if (mht_filter_update(&mht->filters[best], z, in->t_us) == MHT_OK) {
                mht->counters.updates++;
                assoc[r] = (int8_t)best;
                continue;
            }
            mht->counters.numeric++;
        }
        int slot = mht_spawn(mht, z, in->t_us, &pruned);
        assoc[r] = (int8_t)slot;
        if (slot >= 0) {
            spawned = (uint8_t)(spawned | (1u << r));
        }
    }

    int64_t prune_q4 = (int64_t)mht->params.prune_var_mm2 * (1 << MHT_COV_SHIFT);
    const int32_t lim = MHT_POS_LIMIT_MM * (1 << MHT_POS_SHIFT);
    for (int i = 0; i < MHT_CAPACITY; i++) {
        mht_filter_t *f = &mht->filters[i];
        if (f->active && (mht_filter_trace_q4(f) > prune_q4 || f->x_q8[0] < -lim || f->x_q8[0] > lim ||
                          f->x_q8[1] < -lim || f->x_q8[1] > lim)) {
            f->active = false;
            pruned = (uint8_t)(pruned | (1u << i));
            mht->counters.pruned++;
        }
    }
    mht_best(mht, out);
    for (int r = 0; r < in->reading_count; r++) {
        /* cppcheck-suppress uninitvar ; the loop over the readings above sets every assoc[r] */
        out->assoc[r] = assoc[r];
    }
    out->spawned_mask = spawned;
    out->pruned_mask = pruned;
    return MHT_OK;
}
