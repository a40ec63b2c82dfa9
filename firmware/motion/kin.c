/* kin.c - ERS-7 leg kinematics; see kin.h for the frames, formulas and sources. */
#include "motion/kin.h"

/* Q30 product of a length (um) and a Q30 sine/cosine, rounded: |l| < 2^18, so < 2^48. */
static int64_t mul_q30(int64_t len_um, int32_t s_q30) { return fix_round_shift64(len_um * s_q30, 30u); }

static int32_t sat_i32(int64_t v) { return fix_sat32(v); }

void kin_default_leg(kin_leg_params_t *p, bool hind)
{
    p->upper_um = 69500;
    p->lower_um = hind ? 67647 : 65434;
    p->knee_offset_bam = fix_mdeg_to_bam(hind ? 11537 : 4409);
    /* leg frame: J1 of the hind legs is mirrored, so both pairs read -115..130 here */
    p->min_bam[0] = fix_deg_to_bam(-115);
    p->max_bam[0] = fix_deg_to_bam(130);
    p->min_bam[1] = fix_deg_to_bam(-10);
    p->max_bam[1] = fix_deg_to_bam(88);
    p->min_bam[2] = fix_deg_to_bam(-25);
    p->max_bam[2] = fix_deg_to_bam(122);
    p->reach_margin_um = 500;
}

bool kin_params_valid(const kin_leg_params_t *p)
{
    if (p == NULL || p->upper_um <= 0 || p->lower_um <= 0 || p->upper_um > 200000 || p->lower_um > 200000 ||
        p->reach_margin_um < 0 || p->reach_margin_um >= p->upper_um + p->lower_um) {
        return false;
    }
    for (int i = 0; i < 3; i++) {
        if (p->min_bam[i] >= p->max_bam[i] || p->min_bam[i] < -32768 || p->max_bam[i] > 32767) {
            return false;
        }
    }
    return true;
}

void kin_fk(const kin_leg_params_t *p, const kin_joints_t *j, kin_vec_t *foot)
{
    int32_t sf, cf, s2, c2, s1, c1;
    fix_sincos_q30(j->j_bam[2] + p->knee_offset_bam, &sf, &cf);
    fix_sincos_q30(j->j_bam[1], &s2, &c2);
    fix_sincos_q30(j->j_bam[0], &s1, &c1);
    int64_t vx = mul_q30(p->lower_um, sf);
    int64_t vz = -((int64_t)p->upper_um + mul_q30(p->lower_um, cf));
    int64_t wy = -mul_q30(vz, s2);
    int64_t wz = mul_q30(vz, c2);
    foot->x_um = sat_i32(mul_q30(vx, c1) - mul_q30(wz, s1));
    foot->y_um = sat_i32(wy);
    foot->z_um = sat_i32(mul_q30(vx, s1) + mul_q30(wz, c1));
}

/* round(v * num / den) for den > 0, |v| < 2^31, 0 <= num <= den < 2^31 (no overflow). */
static int32_t scale_ratio(int32_t v, uint32_t num, uint32_t den)
{
    int64_t n = (int64_t)v * (int64_t)num;
    int64_t half = (int64_t)(den / 2u);
    return (int32_t)(n >= 0 ? (n + half) / (int64_t)den : -((-n + half) / (int64_t)den));
}

unsigned kin_ik(const kin_leg_params_t *p, const kin_vec_t *foot, kin_joints_t *out, kin_vec_t *reached)
{
    if (foot == NULL || out == NULL || !kin_params_valid(p)) {
        return KIN_ERR_ARG;
    }
    unsigned flags = KIN_OK;
    int32_t px = foot->x_um, py = foot->y_um, pz = foot->z_um;
    /* Reject magnitudes whose squares could overflow (far beyond any leg: 1 m). */
    px = fix_clamp(px, -1000000, 1000000);
    py = fix_clamp(py, -1000000, 1000000);
    pz = fix_clamp(pz, -1000000, 1000000);
    if (px != foot->x_um || py != foot->y_um || pz != foot->z_um) {
        flags |= KIN_CLAMPED_REACH;
    }
    const int64_t l1 = p->upper_um, l2 = p->lower_um;
    const int64_t m = 2 * l1 * l2;          /* < 2^37 */
    const int64_t l1l2 = l1 * l1 + l2 * l2; /* < 2^37 */
    int64_t d2 = (int64_t)px * px + (int64_t)py * py + (int64_t)pz * pz;
    /* d^2 = L1^2 + L2^2 + 2 L1 L2 cos f (law of cosines, f = fold): X = d^2 - L1^2 - L2^2. The
     * fold range the knee allows (and the reach margin) bounds X. */
    bam_t fold_lo = fix_max(0, p->min_bam[2] + p->knee_offset_bam);
    bam_t fold_hi = fix_min(32767, p->max_bam[2] + p->knee_offset_bam);
    /* M < 2^34: scaled by 2^-4 before the Q30 product so it stays inside 64 bits */
    const int64_t ms = fix_round_shift64(m, 4u);
    int64_t x_hi = mul_q30(ms, fix_cos_q30(fold_lo)) * 16;
    int64_t dmax = l1 + l2 - p->reach_margin_um;
    x_hi = x_hi < dmax * dmax - l1l2 ? x_hi : dmax * dmax - l1l2;
    int64_t x_lo = mul_q30(ms, fix_cos_q30(fold_hi)) * 16;
    int64_t xx = d2 - l1l2;
    if (xx > x_hi || xx < x_lo) {
        xx = xx > x_hi ? x_hi : x_lo;
        uint32_t dn = fix_isqrt64((uint64_t)(xx + l1l2));
        uint32_t d = fix_isqrt64((uint64_t)d2);
        if (d == 0u) {
            px = 0;
            py = 0;
            pz = -(int32_t)dn;
        } else {
            /* both magnitudes < 2^22, so the ratio fits */
            uint32_t num = dn < d ? dn : d, den = dn < d ? d : dn;
            if (dn <= d) {
                px = scale_ratio(px, num, den);
                py = scale_ratio(py, num, den);
                pz = scale_ratio(pz, num, den);
            } else {
                /* grow: v * dn / d, |v| <= d so the result <= dn */
                px = (int32_t)(((int64_t)px * dn) / (int64_t)d);
                py = (int32_t)(((int64_t)py * dn) / (int64_t)d);
                pz = (int32_t)(((int64_t)pz * dn) / (int64_t)d);
            }
        }
        flags |= KIN_CLAMPED_REACH;
    }
    /* fold f = atan2(sqrt(M^2 - X^2), X); scaled by 2^-4 so M^2 fits in 64 bits (M < 2^37). */
    int64_t xs = fix_round_shift64(xx, 4u);
    if (xs > ms) {
        xs = ms;
    }
    if (xs < -ms) {
        xs = -ms;
    }
    uint32_t ys = fix_isqrt64((uint64_t)(ms * ms - xs * xs));
    bam_t fold = fix_atan2((int32_t)ys, (int32_t)xs);
    int32_t sf, cf;
    fix_sincos_q30(fold, &sf, &cf);
    int64_t a = mul_q30(l2, sf);
    int64_t c_abs = l1 + mul_q30(l2, cf); /* |v_z| > 0: L1 > L2 |cos f| for the ERS-7 */
    if (c_abs < 1) {
        c_abs = 1;
    }
    /* abductor: sin J2 = p_y / |v_z| */
    if ((int64_t)py > c_abs || (int64_t)py < -c_abs) {
        py = py > 0 ? (int32_t)c_abs : -(int32_t)c_abs;
        flags |= KIN_CLAMPED_SIDE;
    }
    int64_t q_abs = (int64_t)fix_isqrt64((uint64_t)(c_abs * c_abs - (int64_t)py * py));
    bam_t j2 = fix_atan2(py, (int32_t)q_abs);
    /* rotator: angle of (p_x, p_z) = angle of (a, -|q|) + J1 */
    bam_t j1 = fix_bam_wrap(fix_atan2(pz, px) - fix_atan2(-(int32_t)q_abs, (int32_t)a));
    bam_t j3 = fold - p->knee_offset_bam;
    bam_t j[3] = {j1, j2, j3};
    for (int i = 0; i < 3; i++) {
        bam_t cl = fix_clamp(j[i], p->min_bam[i], p->max_bam[i]);
        if (cl != j[i]) {
            flags |= KIN_CLAMPED_JOINT;
            j[i] = cl;
        }
        out->j_bam[i] = j[i];
    }
    if (reached != NULL) {
        kin_fk(p, out, reached);
    }
    return flags;
}

void kin_leg_to_hal(const kin_joints_t *j, bool hind, int32_t hal_bam[3])
{
    hal_bam[0] = hind ? -j->j_bam[0] : j->j_bam[0];
    hal_bam[1] = j->j_bam[1];
    hal_bam[2] = j->j_bam[2];
}
