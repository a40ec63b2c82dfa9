/* loc_points.c - field points (lines, the centre circle, the white walls' foot) as
 * localisation evidence: the distance maps, the points from radial vision, and their exponent.
 *
 * The likelihood of a point is a Gaussian in its distance to the nearest line of its kind,
 * looked up in a map built once from the field (the "distance transform" way of scoring line
 * points, e.g. Thrun, Burgard and Fox, Probabilistic Robotics, 6.4, the likelihood field): one
 * table read per point and particle, where the line geometry would cost a distance to every
 * segment. */
#include <string.h>

#include "loc/loc_points.h"

#define LOC_MAP_HALF_X_MM (LOC_MAP_NX << (LOC_MAP_CELL_SHIFT - 1))
#define LOC_MAP_HALF_Y_MM (LOC_MAP_NY << (LOC_MAP_CELL_SHIFT - 1))
#define LOC_MAP_CELL_MM (1 << LOC_MAP_CELL_SHIFT)
_Static_assert(LOC_MAP_NY <= (1 << LOC_MAP_COL_SHIFT), "a map column holds LOC_MAP_NY cells");

/* Poses within 2^14 mm of the centre take loc_points_exponent_prepared's one-shift cells. */
#define LOC_POINTS_NEAR_MM (1 << 14)

void loc_points_from_field(loc_point_params_t *p, const field_t *f)
{
    memset(p, 0, sizeof(*p));
    for (uint8_t i = 0; i < f->line_count && p->line_count < LOC_MAX_SEGMENTS; i++) {
        p->lines[p->line_count++] = f->lines[i];
    }
    p->circle_radius_mm = f->center_circle_radius_mm;
    field_pt_t v[FIELD_MAX_OUTLINE];
    uint8_t cls[FIELD_MAX_OUTLINE];
    size_t nv = 0;
    if (field_wall_outline(f, v, cls, FIELD_MAX_OUTLINE, &nv) == FIELD_OK) {
        for (size_t i = 0; i < nv && p->wall_count < LOC_MAX_SEGMENTS; i++) {
            if (cls[i] == FIELD_CLASS_WHITE) {
                p->walls[p->wall_count++] = (field_line_t){v[i], v[(i + 1) % nv]};
            }
        }
    }
    p->sigma0_mm = 25;
    p->sigma_per_mm_q16 = FIX_ONE / 33; /* 3 % of the ground distance */
    p->floor_exp_q16 = 2 * FIX_ONE;     /* two sigma */
    p->effective = 4;
    p->min_range_mm = 100;
    p->max_range_mm = 3500;
}

/* Squared distance from (x, y) to the segment a-b (exact in 64 bits; |coordinates| < 2^20). */
static uint64_t loc_seg_dist2(const field_line_t *s, int64_t x, int64_t y)
{
    const int64_t ax = s->a.x_mm, ay = s->a.y_mm;
    const int64_t ux = s->b.x_mm - ax, uy = s->b.y_mm - ay;
    const int64_t px = x - ax, py = y - ay;
    const int64_t dot = px * ux + py * uy, len2 = ux * ux + uy * uy;
    if (dot <= 0 || len2 == 0) {
        return (uint64_t)(px * px + py * py);
    }
    if (dot >= len2) {
        const int64_t qx = x - s->b.x_mm, qy = y - s->b.y_mm;
        return (uint64_t)(qx * qx + qy * qy);
    }
    const int64_t cross = px * uy - py * ux;
    return (uint64_t)(cross * cross / len2);
}

static uint8_t loc_map_entry(uint32_t dist_mm)
{
    /* dist_mm may be UINT32_MAX (nothing of that kind on the field): no rounding overflow. */
    const uint32_t m = dist_mm / LOC_MAP_UNIT_MM + (dist_mm % LOC_MAP_UNIT_MM >= LOC_MAP_UNIT_MM / 2 ? 1u : 0u);
    return (uint8_t)(m > 255u ? 255u : m);
}

/* Both maps, by brute force over the segments at every cell centre: 20 k cells, done once. */
void loc_points_build_maps(loc_t *loc)
{
    const loc_point_params_t *p = &loc->params.points;
    memset(loc->map, 255, sizeof loc->map); /* the columns' unread tails too: no stale bytes */
    for (int32_t iy = 0; iy < LOC_MAP_NY; iy++) {
        const int32_t y = iy * LOC_MAP_CELL_MM + LOC_MAP_CELL_MM / 2 - LOC_MAP_HALF_Y_MM;
        for (int32_t ix = 0; ix < LOC_MAP_NX; ix++) {
            const int32_t x = ix * LOC_MAP_CELL_MM + LOC_MAP_CELL_MM / 2 - LOC_MAP_HALF_X_MM;
            uint64_t best = UINT64_MAX;
            for (uint8_t k = 0; k < p->line_count; k++) {
                const uint64_t d2 = loc_seg_dist2(&p->lines[k], x, y);
                best = d2 < best ? d2 : best;
            }
            uint32_t d_line = best == UINT64_MAX ? UINT32_MAX : fix_isqrt64(best);
            if (p->circle_radius_mm > 0) {
                const uint32_t r = fix_isqrt64((uint64_t)((int64_t)x * x + (int64_t)y * y));
                const uint32_t R = (uint32_t)p->circle_radius_mm;
                const uint32_t dc = r > R ? r - R : R - r;
                d_line = dc < d_line ? dc : d_line;
            }
            best = UINT64_MAX;
            for (uint8_t k = 0; k < p->wall_count; k++) {
                const uint64_t d2 = loc_seg_dist2(&p->walls[k], x, y);
                best = d2 < best ? d2 : best;
            }
            const uint32_t d_wall = best == UINT64_MAX ? UINT32_MAX : fix_isqrt64(best);
            loc->map[LOC_PT_LINE][(ix << LOC_MAP_COL_SHIFT) + iy] = loc_map_entry(d_line);
            loc->map[LOC_PT_WALL][(ix << LOC_MAP_COL_SHIFT) + iy] = loc_map_entry(d_wall);
        }
    }
}

static uint32_t loc_map_index(int32_t x_mm, int32_t y_mm)
{
    const int32_t ix = fix_clamp((x_mm + LOC_MAP_HALF_X_MM) >> LOC_MAP_CELL_SHIFT, 0, LOC_MAP_NX - 1);
    const int32_t iy = fix_clamp((y_mm + LOC_MAP_HALF_Y_MM) >> LOC_MAP_CELL_SHIFT, 0, LOC_MAP_NY - 1);
    return (uint32_t)((ix << LOC_MAP_COL_SHIFT) + iy);
}

int32_t loc_map_distance_mm(const loc_t *loc, loc_point_kind_t kind, int32_t x_mm, int32_t y_mm)
{
    return (int32_t)loc->map[kind][loc_map_index(x_mm, y_mm)] * LOC_MAP_UNIT_MM;
}

bool loc_points_fit_map(int32_t half_length_mm, int32_t half_width_mm)
{
    /* A robot's points reach past the wall: the map keeps 256 mm beyond the field's area. */
    return half_length_mm + 256 <= LOC_MAP_HALF_X_MM && half_width_mm + 256 <= LOC_MAP_HALF_Y_MM;
}

/* One point of a radial object, with its noise. */
static loc_point_t loc_point_of(const loc_point_params_t *p, const rad_object_t *o, loc_point_kind_t kind)
{
    loc_point_t pt = {o->x_mm, o->y_mm, (uint8_t)kind, 0};
    if (kind == LOC_PT_LINE && o->far_mm > o->distance_mm && o->distance_mm > 0) {
        /* The middle of the white along the ray: on the line's centre however obliquely the ray
         * crosses it (a chord of a band is halved by the band's centre line). */
        const int32_t mid = (o->distance_mm + o->far_mm) / 2;
        pt.x_mm = fix_muldiv(o->x_mm, mid, o->distance_mm);
        pt.y_mm = fix_muldiv(o->y_mm, mid, o->distance_mm);
    }
    pt.sigma_mm = fix_add_sat(p->sigma0_mm, fix_mul(p->sigma_per_mm_q16, o->distance_mm));
    return pt;
}

/* The first stripe or wall of a line within the range, or NULL. */
static const rad_object_t *loc_line_object(const loc_point_params_t *p, const rad_line_t *line, rad_type_t type)
{
    for (uint8_t k = 0; k < line->object_count; k++) {
        const rad_object_t *o = &line->objects[k];
        if (o->type == type) {
            return o->distance_mm >= p->min_range_mm && o->distance_mm <= p->max_range_mm ? o : NULL;
        }
    }
    return NULL;
}

size_t loc_points_from_radial(const loc_point_params_t *p, const rad_out_t *radial, loc_point_t *pts, size_t max)
{
    if (radial == NULL || p->effective == 0 || max == 0) {
        return 0;
    }
    /* Candidates in line order, stripe before wall; the i-th of max picks candidate
     * i * count / max, so a wide view keeps points from all its lines. */
    static const rad_type_t types[LOC_PT_KINDS] = {RAD_STRIPE, RAD_WALL};
    uint32_t count = 0;
    for (uint8_t l = 0; l < radial->line_count; l++) {
        for (uint32_t t = 0; t < LOC_PT_KINDS; t++) {
            count += loc_line_object(p, &radial->lines[l], types[t]) != NULL;
        }
    }
    size_t n = 0;
    uint32_t c = 0, next = 0;
    for (uint8_t l = 0; l < radial->line_count && n < max; l++) {
        for (uint32_t t = 0; t < LOC_PT_KINDS && n < max; t++) {
            const rad_object_t *o = loc_line_object(p, &radial->lines[l], types[t]);
            if (o == NULL) {
                continue;
            }
            if (c == next) {
                pts[n++] = loc_point_of(p, o, (loc_point_kind_t)t);
                next = count <= max ? c + 1 : (uint32_t)(((uint64_t)n * count) / max);
            }
            c++;
        }
    }
    return n;
}

void loc_points_prepare(const loc_t *loc, const loc_point_t *pts, size_t n, loc_point_prep_t *prep)
{
    const loc_params_t *params = &loc->params;
    /* e_k = d^2 / (2 sigma^2) in Q16 with d = 4 m (m the map entry): m^2 * 2^19 / sigma^2,
     * i.e. (m^2 * gain) >> 8 with gain = 2^27 / sigma^2. */
    const uint64_t floor_q16 = (uint64_t)params->points.floor_exp_q16;
    for (size_t k = 0; k < n; k++) {
        const uint64_t s2 = (uint64_t)pts[k].sigma_mm * (uint64_t)pts[k].sigma_mm;
        const uint64_t gain = ((uint64_t)1 << 27) / s2;
        prep->gain[k] = (uint32_t)gain;
        /* Below m_floor the exponent is under the floor, so m^2 gain < (floor + 1) 2^8 <= 2^31
         * (floor <= 64 in Q16): the per-particle product fits 32 bits. */
        uint64_t m = gain > 0 ? fix_isqrt64((floor_q16 << 8) / gain) : 256;
        while (m < 256 && ((m * m * gain) >> 8) < floor_q16) {
            m++;
        }
        while (m > 0 && (((m - 1) * (m - 1) * gain) >> 8) >= floor_q16) {
            m--;
        }
        prep->m_floor[k] = (uint32_t)m;
        prep->map[k] = loc->map[pts[k].kind];
    }
    const uint32_t eff = params->points.effective;
    prep->scale_q16 = n <= eff ? FIX_ONE : (q16_t)(((uint32_t)eff << FIX_SHIFT) / (uint32_t)n);
}

q16_t loc_points_exponent_prepared(const loc_t *loc, const fix_pose_t *pose, const fix_rot_t *rot,
                                   const loc_point_t *pts, size_t n, const loc_point_prep_t *prep)
{
    /* Q14 sine and cosine: 32-bit products for points under 2^17 mm away. */
    const int32_t s14 = rot->sin_q30 >> 16, c14 = rot->cos_q30 >> 16;
    const uint32_t floor_q16 = (uint32_t)loc->params.points.floor_exp_q16;
    uint32_t sum = 0;
    if (pose->x_mm >= -LOC_POINTS_NEAR_MM && pose->x_mm <= LOC_POINTS_NEAR_MM && pose->y_mm >= -LOC_POINTS_NEAR_MM &&
        pose->y_mm <= LOC_POINTS_NEAR_MM) {
        /* The cell of the point's rounded field position in one shift: floor(floor(n / a) / b)
         * = floor(n / (a b)) for a, b > 0, so ((p + 2^13) >> 14) + pose + half, shifted by 5,
         * is (2^14 (pose + half) + 2^13 + p) >> 19: the same cell as loc_map_index's. |p| <=
         * 2^14 * 2^16 * sqrt 2 (loc_points_valid) and |2^14 (pose + half)| < 2^28.3 with |pose|
         * <= LOC_POINTS_NEAR_MM: the sum fits 32 bits. */
        const uint32_t kx = ((uint32_t)(pose->x_mm + LOC_MAP_HALF_X_MM) << 14) + (1u << 13);
        const uint32_t ky = ((uint32_t)(pose->y_mm + LOC_MAP_HALF_Y_MM) << 14) + (1u << 13);
        /* The rotation by three products (Gauss's for complex numbers): with k = c (x + y),
         * c x - s y = k - y (c + s) and s x + c y = k + x (s - c). The terms may wrap in 32 bits,
         * the sums do not (above), so modulo 2^32 they are exact. */
        const uint32_t c = (uint32_t)c14, cps = (uint32_t)(c14 + s14), smc = (uint32_t)(s14 - c14);
        for (size_t k = 0; k < n; k++) {
            const uint32_t x = (uint32_t)pts[k].x_mm, y = (uint32_t)pts[k].y_mm;
            const uint32_t kk = c * (x + y);
            const int32_t px = (int32_t)(kx + kk - y * cps), py = (int32_t)(ky + kk + x * smc);
            const int32_t ix = fix_clamp(px >> (14 + LOC_MAP_CELL_SHIFT), 0, LOC_MAP_NX - 1);
            const int32_t iy = fix_clamp(py >> (14 + LOC_MAP_CELL_SHIFT), 0, LOC_MAP_NY - 1);
            const uint32_t m = prep->map[k][(ix << LOC_MAP_COL_SHIFT) + iy];
            sum += m < prep->m_floor[k] ? (m * m * prep->gain[k]) >> 8 : floor_q16;
        }
        return (q16_t)(((uint64_t)sum * (uint32_t)prep->scale_q16) >> FIX_SHIFT);
    }
    for (size_t k = 0; k < n; k++) {
        const int32_t x = pts[k].x_mm, y = pts[k].y_mm;
        const int32_t gx = pose->x_mm + ((c14 * x - s14 * y + (1 << 13)) >> 14);
        const int32_t gy = pose->y_mm + ((s14 * x + c14 * y + (1 << 13)) >> 14);
        const uint32_t m = prep->map[k][loc_map_index(gx, gy)];
        sum += m < prep->m_floor[k] ? (m * m * prep->gain[k]) >> 8 : floor_q16;
    }
    return (q16_t)(((uint64_t)sum * (uint32_t)prep->scale_q16) >> FIX_SHIFT);
}

q16_t loc_points_exponent_q16(const loc_t *loc, const fix_pose_t *pose, const loc_point_t *pts, size_t n_pts)
{
    loc_point_prep_t prep;
    n_pts = n_pts < LOC_MAX_POINTS ? n_pts : LOC_MAX_POINTS;
    loc_points_prepare(loc, pts, n_pts, &prep);
    const fix_rot_t rot = fix_rot(pose->heading_bam);
    return loc_points_exponent_prepared(loc, pose, &rot, pts, n_pts, &prep);
}
