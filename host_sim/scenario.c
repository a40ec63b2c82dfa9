/* scenario.c - YAML scenarios through libyaml; see scenario.h. */
#include "scenario.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#define SCENARIO_MAX_DEPTH 16      /* nesting levels (the deepest real key is 3) */
#define SCENARIO_MAX_BYTES 1048576 /* a scenario is a page of YAML */
#define SCENARIO_MAX_EVENTS 100000

typedef struct {
    const char *path;
    yaml_document_t *doc;
    char *err;
    size_t err_len;
} ctx_t;

static int fail(ctx_t *c, const yaml_node_t *n, const char *key, const char *what)
{
    snprintf(c->err, c->err_len, "%s:%lu: key '%s': %s", c->path,
             n != NULL ? (unsigned long)n->start_mark.line + 1 : 0ul, key, what);
    return -1;
}

static const char *scalar(const yaml_node_t *n)
{
    return n != NULL && n->type == YAML_SCALAR_NODE ? (const char *)n->data.scalar.value : NULL;
}

static int get_num(ctx_t *c, const yaml_node_t *n, const char *key, double lo, double hi, double *out)
{
    const char *s = scalar(n);
    if (s == NULL) {
        return fail(c, n, key, "expected a number");
    }
    char *end;
    errno = 0;
    const double v = strtod(s, &end);
    if (end == s || *end != '\0' || errno != 0 || !isfinite(v)) {
        char msg[160];
        snprintf(msg, sizeof msg, "'%s' is not a number", s);
        return fail(c, n, key, msg);
    }
    if (v < lo || v > hi) {
        char msg[160];
        snprintf(msg, sizeof msg, "%g is out of range [%g, %g]", v, lo, hi);
        return fail(c, n, key, msg);
    }
    *out = v;
    return 0;
}

/* A whole number in [lo, hi]: 100.7 is refused, not truncated. */
static int get_whole(ctx_t *c, const yaml_node_t *n, const char *key, double lo, double hi, double *out)
{
    double v = 0.0;
    if (get_num(c, n, key, lo, hi, &v) != 0) {
        return -1;
    }
    if (v != floor(v)) {
        return fail(c, n, key, "expected a whole number");
    }
    *out = v;
    return 0;
}

typedef struct {
    const char *key;
    double *dst;
    double lo, hi;
} num_key_t;

static int get_bool(ctx_t *c, const yaml_node_t *n, const char *key, bool *out)
{
    const char *s = scalar(n);
    if (s != NULL && (strcmp(s, "true") == 0 || strcmp(s, "yes") == 0 || strcmp(s, "on") == 0)) {
        *out = true;
        return 0;
    }
    if (s != NULL && (strcmp(s, "false") == 0 || strcmp(s, "no") == 0 || strcmp(s, "off") == 0)) {
        *out = false;
        return 0;
    }
    return fail(c, n, key, "expected true or false");
}

typedef struct {
    const char *key;
    bool *dst;
} bool_key_t;

/* A string key: its text, at most cap - 1 bytes, into dst. */
typedef struct {
    const char *key;
    char *dst;
    size_t cap;
} str_key_t;

/* A mapping of numeric, boolean and string keys (bools and strs may be NULL with nb, ns 0);
 * anything else is an error. */
static int get_keys_str(ctx_t *c, const yaml_node_t *n, const char *section, const num_key_t *keys, size_t nk,
                        const bool_key_t *bools, size_t nb, const str_key_t *strs, size_t ns)
{
    if (n == NULL || n->type != YAML_MAPPING_NODE) {
        return fail(c, n, section, "expected a mapping");
    }
    for (yaml_node_pair_t *pr = n->data.mapping.pairs.start; pr < n->data.mapping.pairs.top; pr++) {
        const yaml_node_t *k = yaml_document_get_node(c->doc, pr->key);
        const yaml_node_t *v = yaml_document_get_node(c->doc, pr->value);
        const char *ks = scalar(k);
        char full[128];
        snprintf(full, sizeof full, "%s.%s", section, ks != NULL ? ks : "?");
        size_t b = 0;
        while (b < nb && (ks == NULL || strcmp(ks, bools[b].key) != 0)) {
            b++;
        }
        if (b < nb) {
            if (get_bool(c, v, full, bools[b].dst) != 0) {
                return -1;
            }
            continue;
        }
        size_t t = 0;
        while (t < ns && (ks == NULL || strcmp(ks, strs[t].key) != 0)) {
            t++;
        }
        if (t < ns) {
            const char *sv = scalar(v);
            if (sv == NULL || sv[0] == '\0' || strlen(sv) >= strs[t].cap) {
                return fail(c, v, full, "expected a non-empty string (shorter than 256 bytes)");
            }
            memcpy(strs[t].dst, sv, strlen(sv) + 1);
            continue;
        }
        size_t i = 0;
        while (i < nk && (ks == NULL || strcmp(ks, keys[i].key) != 0)) {
            i++;
        }
        if (i == nk) {
            return fail(c, k, full, "unknown key");
        }
        if (get_num(c, v, full, keys[i].lo, keys[i].hi, keys[i].dst) != 0) {
            return -1;
        }
    }
    return 0;
}

static int get_keys(ctx_t *c, const yaml_node_t *n, const char *section, const num_key_t *keys, size_t nk,
                    const bool_key_t *bools, size_t nb)
{
    return get_keys_str(c, n, section, keys, nk, bools, nb, NULL, 0);
}

/* A mapping of numeric keys only. */
static int get_map(ctx_t *c, const yaml_node_t *n, const char *section, const num_key_t *keys, size_t nk)
{
    return get_keys(c, n, section, keys, nk, NULL, 0);
}

/* Which robots' camera faults the scenario set itself (the rest take camera.drop_rate ...). */
typedef struct {
    bool drop[SIM_MAX_ROBOTS], freeze[SIM_MAX_ROBOTS];
} own_faults_t;

static int get_robots(ctx_t *c, const yaml_node_t *n, sim_params_t *p, own_faults_t *own)
{
    if (n->type != YAML_SEQUENCE_NODE) {
        return fail(c, n, "robots", "expected a list of robots");
    }
    int count = 0;
    for (yaml_node_item_t *it = n->data.sequence.items.start; it < n->data.sequence.items.top; it++) {
        const yaml_node_t *r = yaml_document_get_node(c->doc, *it);
        if (count >= SIM_MAX_ROBOTS) {
            return fail(c, r, "robots", "more than 8 robots");
        }
        if (r->type != YAML_MAPPING_NODE) {
            return fail(c, r, "robots[]", "expected a mapping with team, number, x_mm, y_mm, heading_deg");
        }
        sim_start_t st = {0, 0, 0, 0, 0};
        sim_cam_fault_t cf = {0, 0};
        own->drop[count] = own->freeze[count] = false;
        double num = -1;
        bool have_team = false;
        for (yaml_node_pair_t *pr = r->data.mapping.pairs.start; pr < r->data.mapping.pairs.top; pr++) {
            const yaml_node_t *k = yaml_document_get_node(c->doc, pr->key);
            const yaml_node_t *v = yaml_document_get_node(c->doc, pr->value);
            const char *ks = scalar(k) != NULL ? scalar(k) : "?";
            char full[96];
            snprintf(full, sizeof full, "robots[%d].%s", count, ks);
            int rc = 0;
            if (strcmp(ks, "team") == 0) {
                const char *t = scalar(v);
                if (t != NULL && strcmp(t, "red") == 0) {
                    st.team = ROBOT_TEAM_RED;
                } else if (t != NULL && strcmp(t, "blue") == 0) {
                    st.team = ROBOT_TEAM_BLUE;
                } else {
                    return fail(c, v, full, "expected red or blue");
                }
                have_team = true;
            } else if (strcmp(ks, "number") == 0) {
                rc = get_num(c, v, full, 1, FIELD_TEAM_SIZE, &num);
                if (rc == 0 && num != floor(num)) {
                    return fail(c, v, full, "expected a whole number");
                }
            } else if (strcmp(ks, "x_mm") == 0) {
                rc = get_num(c, v, full, -p->field->length_mm / 2.0, p->field->length_mm / 2.0, &st.x_mm);
            } else if (strcmp(ks, "y_mm") == 0) {
                rc = get_num(c, v, full, -p->field->width_mm / 2.0, p->field->width_mm / 2.0, &st.y_mm);
            } else if (strcmp(ks, "heading_deg") == 0) {
                rc = get_num(c, v, full, -360, 360, &st.heading_deg);
            } else if (strcmp(ks, "camera_drop_rate") == 0) {
                rc = get_num(c, v, full, 0, 1, &cf.drop);
                own->drop[count] = true;
            } else if (strcmp(ks, "camera_freeze_rate") == 0) {
                rc = get_num(c, v, full, 0, 1, &cf.freeze);
                own->freeze[count] = true;
            } else {
                return fail(c, k, full, "unknown key");
            }
            if (rc != 0) {
                return -1;
            }
        }
        char full[64];
        snprintf(full, sizeof full, "robots[%d]", count);
        if (!have_team || num < 0) {
            return fail(c, r, full, "needs team and number");
        }
        st.number = (uint8_t)num;
        for (int i = 0; i < count; i++) {
            if (p->start[i].team == st.team && p->start[i].number == st.number) {
                return fail(c, r, full, "the same team and number twice");
            }
        }
        p->cam_fault[count] = cf;
        p->start[count++] = st;
    }
    if (count == 0) {
        return fail(c, n, "robots", "an empty list: at least one robot");
    }
    p->robot_count = count;
    return 0;
}

/* referee: on (a boolean), penalties (a boolean), the times in seconds (referee.h). */
static int get_referee(ctx_t *c, const yaml_node_t *v, sim_params_t *p)
{
    ref_params_t *r = &p->referee;
    const num_key_t keys[] = {
        {"half_s", &r->half_s, 1, 3600},
        {"initial_s", &r->initial_s, 0, 600},
        {"ready_s", &r->ready_s, 1, 600},
        {"set_s", &r->set_s, 0, 600},
        {"break_s", &r->break_s, 0, 3600},
        {"penalty_s", &r->penalty_s, 0, 600},
        {"packet_every_s", &r->packet_every_s, 0.01, 10},
        {"illegal_defender_s", &r->defender_s, 0, 60},
        {"ball_holding_s", &r->holding_s, 0.1, 60},
        {"pushing_s", &r->pushing_s, 0.1, 60},
        {"ball_stuck_s", &r->stuck_s, 1, 600},
    };
    const bool_key_t bools[] = {{"on", &r->on}, {"penalties", &r->penalties}};
    return get_keys(c, v, "referee", keys, sizeof keys / sizeof keys[0], bools, sizeof bools / sizeof bools[0]);
}

/* faults: a list of {robot, kind, from_s, to_s} (sim.h: sim_fault_t). Checked against the
 * robots by sim_init (the list of robots may come later in the file). */
static int get_faults(ctx_t *c, const yaml_node_t *n, sim_params_t *p)
{
    static const char *const kinds[SIM_FAULT_KINDS] = {"restart", "camera_drop", "camera_freeze", "radio_out", "stop"};
    if (n->type != YAML_SEQUENCE_NODE) {
        return fail(c, n, "faults", "expected a list of faults");
    }
    int count = 0;
    for (yaml_node_item_t *it = n->data.sequence.items.start; it < n->data.sequence.items.top; it++) {
        const yaml_node_t *f = yaml_document_get_node(c->doc, *it);
        char sec[48];
        snprintf(sec, sizeof sec, "faults[%d]", count);
        if (count >= SIM_MAX_FAULTS) {
            return fail(c, f, "faults", "more than 16 faults");
        }
        if (f->type != YAML_MAPPING_NODE) {
            return fail(c, f, sec, "expected a mapping with robot, kind, from_s, to_s");
        }
        sim_fault_t ft = {-1, SIM_FAULT_KINDS, 0, 0};
        for (yaml_node_pair_t *pr = f->data.mapping.pairs.start; pr < f->data.mapping.pairs.top; pr++) {
            const yaml_node_t *k = yaml_document_get_node(c->doc, pr->key);
            const yaml_node_t *v = yaml_document_get_node(c->doc, pr->value);
            const char *ks = scalar(k) != NULL ? scalar(k) : "?";
            char full[96];
            snprintf(full, sizeof full, "%s.%s", sec, ks);
            double d = 0.0; /* get_whole leaves it unset on an error (rc then says so) */
            int rc = 0;
            if (strcmp(ks, "robot") == 0) {
                rc = get_whole(c, v, full, 0, SIM_MAX_ROBOTS - 1, &d);
                ft.robot = (int)d;
            } else if (strcmp(ks, "kind") == 0) {
                const char *t = scalar(v);
                int kk = 0;
                while (kk < SIM_FAULT_KINDS && (t == NULL || strcmp(t, kinds[kk]) != 0)) {
                    kk++;
                }
                if (kk == SIM_FAULT_KINDS) {
                    return fail(c, v, full, "expected restart, camera_drop, camera_freeze, radio_out or stop");
                }
                ft.kind = (sim_fault_kind_t)kk;
            } else if (strcmp(ks, "from_s") == 0) {
                rc = get_num(c, v, full, 0, 86400, &ft.from_s);
            } else if (strcmp(ks, "to_s") == 0) {
                rc = get_num(c, v, full, 0, 86400, &ft.to_s);
            } else {
                return fail(c, k, full, "unknown key");
            }
            if (rc != 0) {
                return -1;
            }
        }
        if (ft.robot < 0 || ft.kind == SIM_FAULT_KINDS) {
            return fail(c, f, sec, "needs robot and kind");
        }
        if (ft.to_s != 0 && ft.to_s <= ft.from_s) {
            return fail(c, f, sec, "to_s must be after from_s (or 0: for good)");
        }
        p->faults[count++] = ft;
    }
    p->fault_count = count;
    return 0;
}

static const char *const kick_names[HAL_KICK_COUNT] = {
    NULL, "forward", "head_right", "head_left", "hard_head_right", "hard_head_left",
};

static int get_kicks(ctx_t *c, const yaml_node_t *n, sim_params_t *p)
{
    if (n->type != YAML_MAPPING_NODE) {
        return fail(c, n, "kicks", "expected a mapping of kick names");
    }
    for (yaml_node_pair_t *pr = n->data.mapping.pairs.start; pr < n->data.mapping.pairs.top; pr++) {
        const yaml_node_t *k = yaml_document_get_node(c->doc, pr->key);
        const yaml_node_t *v = yaml_document_get_node(c->doc, pr->value);
        const char *ks = scalar(k) != NULL ? scalar(k) : "?";
        int kick = 1;
        while (kick < HAL_KICK_COUNT && strcmp(ks, kick_names[kick]) != 0) {
            kick++;
        }
        char sec[64];
        snprintf(sec, sizeof sec, "kicks.%s", ks);
        if (kick == HAL_KICK_COUNT) {
            return fail(c, k, sec, "unknown kick (forward, head_right, head_left, hard_head_right, hard_head_left)");
        }
        sim_kick_t *kk = &p->kicks[kick];
        const num_key_t keys[] = {
            {"angle_deg", &kk->angle_deg, -180, 180}, {"angle_sigma_deg", &kk->angle_sigma_deg, 0, 90},
            {"dist_mm", &kk->dist_mm, 0, 10000},      {"dist_sigma_mm", &kk->dist_sigma_mm, 0, 5000},
            {"zone_x0_mm", &kk->zone_x0, -500, 500},  {"zone_x1_mm", &kk->zone_x1, -500, 500},
            {"zone_y0_mm", &kk->zone_y0, -500, 500},  {"zone_y1_mm", &kk->zone_y1, -500, 500},
            {"duration_s", &kk->duration_s, 0, 5},
        };
        if (get_map(c, v, sec, keys, sizeof keys / sizeof keys[0]) != 0) {
            return -1;
        }
        if (!(kk->zone_x0 < kk->zone_x1 && kk->zone_y0 < kk->zone_y1)) {
            char msg[160];
            snprintf(msg, sizeof msg, "empty or inverted zone: x %g..%g, y %g..%g mm (needs x0 < x1, y0 < y1)",
                     kk->zone_x0, kk->zone_x1, kk->zone_y0, kk->zone_y1);
            return fail(c, v, sec, msg);
        }
    }
    return 0;
}

/* physics: dt_us, a whole number of microseconds. */
static int get_physics(ctx_t *c, const yaml_node_t *v, sim_params_t *p)
{
    if (v->type != YAML_MAPPING_NODE) {
        return fail(c, v, "physics", "expected a mapping");
    }
    for (yaml_node_pair_t *q = v->data.mapping.pairs.start; q < v->data.mapping.pairs.top; q++) {
        const yaml_node_t *qk = yaml_document_get_node(c->doc, q->key);
        const char *qs = scalar(qk) != NULL ? scalar(qk) : "?";
        char full[96];
        snprintf(full, sizeof full, "physics.%s", qs);
        if (strcmp(qs, "dt_us") != 0) {
            return fail(c, qk, full, "unknown key");
        }
        double dt;
        if (get_whole(c, yaml_document_get_node(c->doc, q->value), full, 100, 8000, &dt) != 0) {
            return -1;
        }
        p->dt_us = (int64_t)dt;
    }
    return 0;
}

/* No mapping anywhere in the document holds the same key twice (YAML forbids it; libyaml
 * does not check). The depth is bounded by scenario_load's pre-scan. */
static int check_unique_keys(ctx_t *c, const yaml_node_t *n)
{
    if (n->type == YAML_SEQUENCE_NODE) {
        for (yaml_node_item_t *it = n->data.sequence.items.start; it < n->data.sequence.items.top; it++) {
            if (check_unique_keys(c, yaml_document_get_node(c->doc, *it)) != 0) {
                return -1;
            }
        }
        return 0;
    }
    if (n->type != YAML_MAPPING_NODE) {
        return 0;
    }
    for (yaml_node_pair_t *a = n->data.mapping.pairs.start; a < n->data.mapping.pairs.top; a++) {
        const yaml_node_t *ka = yaml_document_get_node(c->doc, a->key);
        for (yaml_node_pair_t *b = n->data.mapping.pairs.start; b < a; b++) {
            const char *sa = scalar(ka), *sb = scalar(yaml_document_get_node(c->doc, b->key));
            if (sa != NULL && sb != NULL && strcmp(sa, sb) == 0) {
                return fail(c, ka, sa, "the same key twice in one mapping");
            }
        }
        if (check_unique_keys(c, yaml_document_get_node(c->doc, a->value)) != 0) {
            return -1;
        }
    }
    return 0;
}

/* camera: "render" (a boolean), the image keys and the global camera faults. */
static int get_camera(ctx_t *c, const yaml_node_t *v, sim_params_t *p, sim_cam_fault_t *global)
{
    render_params_t *cp = &p->cam;
    const num_key_t keys[] = {
        {"y_noise", &cp->y_noise, 0, 100},
        {"uv_noise", &cp->uv_noise, 0, 100},
        {"illum_gradient", &cp->illum_gradient, -1, 1},
        {"vignette", &cp->vignette, 0, 1},
        {"exposure_s", &cp->exposure_s, 0, 1},
        {"drop_rate", &global->drop, 0, 1},
        {"freeze_rate", &global->freeze, 0, 1},
        /* The camera as a robot has it (camerr.h): SDs of errors drawn per robot and reading. */
        {"joint_noise_deg", &p->camerr.joint_noise_deg, 0, 10},
        {"joint_offset_deg", &p->camerr.joint_offset_deg, 0, 10},
        {"joint_latency_ms", &p->camerr.joint_latency_ms, 0, 8.0 * (CAMERR_LAG_MAX - 1)},
        {"mount_deg", &p->camerr.mount_deg, 0, 10},
        {"mount_mm", &p->camerr.mount_mm, 0, 20},
    };
    const bool_key_t bools[] = {
        {"render", &p->render}, {"body_motion", &p->camerr.body_motion}, {"calibrated", &p->camerr.calibrated}};
    /* A calibration tool's files (tools/camcalib, common/camcalib_file.h), read by sim_init. */
    const str_key_t strs[] = {{"calib_file", p->camerr.calib_file, sizeof p->camerr.calib_file}};
    if (get_keys_str(c, v, "camera", keys, sizeof keys / sizeof keys[0], bools, 3, strs, 1) != 0) {
        return -1;
    }
    if (p->camerr.calibrated && p->camerr.calib_file[0] != '\0') {
        return fail(c, v, "camera", "calibrated (perfect) and calib_file (a tool's) exclude each other");
    }
    if (global->drop + global->freeze > 1) {
        return fail(c, v, "camera", "drop_rate + freeze_rate is more than 1");
    }
    return 0;
}

/* A robot without camera_drop_rate / camera_freeze_rate of its own takes camera's. */
static int apply_cam_faults(ctx_t *c, const yaml_node_t *root, sim_params_t *p, const sim_cam_fault_t *global,
                            const own_faults_t *own)
{
    for (int i = 0; i < p->robot_count; i++) {
        sim_cam_fault_t *cf = &p->cam_fault[i];
        if (!own->drop[i]) {
            cf->drop = global->drop;
        }
        if (!own->freeze[i]) {
            cf->freeze = global->freeze;
        }
        if (cf->drop + cf->freeze > 1) {
            char key[48];
            snprintf(key, sizeof key, "robots[%d]", i);
            return fail(c, root, key, "camera drop rate + freeze rate is more than 1");
        }
    }
    return 0;
}

static int walk_doc(ctx_t *c, sim_params_t *p, scenario_out_t *o)
{
    const yaml_node_t *root = yaml_document_get_root_node(c->doc);
    if (root == NULL) {
        return 0; /* an empty file: all defaults */
    }
    if (root->type != YAML_MAPPING_NODE) {
        return fail(c, root, "(top)", "expected a mapping");
    }
    if (check_unique_keys(c, root) != 0) {
        return -1;
    }
    sim_cam_fault_t global_cam = {0, 0};
    sim_cam_fault_t *const global = &global_cam;
    own_faults_t own;
    memset(&own, 0, sizeof own);
    for (yaml_node_pair_t *pr = root->data.mapping.pairs.start; pr < root->data.mapping.pairs.top; pr++) {
        const yaml_node_t *k = yaml_document_get_node(c->doc, pr->key);
        const yaml_node_t *v = yaml_document_get_node(c->doc, pr->value);
        const char *ks = scalar(k) != NULL ? scalar(k) : "?";
        int rc = 0;
        double d = 0.0;
        if (strcmp(ks, "seed") == 0) {
            rc = get_whole(c, v, ks, 0, 4294967295.0, &d);
            p->seed = rc == 0 ? (uint64_t)d : p->seed;
        } else if (strcmp(ks, "duration_s") == 0) {
            rc = get_num(c, v, ks, 0, 86400, &p->duration_s);
        } else if (strcmp(ks, "field") == 0) {
            const char *f = scalar(v);
            if (f == NULL || strcmp(f, field_2004.name) != 0) {
                char msg[128];
                snprintf(msg, sizeof msg, "unknown field '%s' (known: %s)", f != NULL ? f : "?", field_2004.name);
                return fail(c, v, ks, msg);
            }
            p->field = &field_2004;
        } else if (strcmp(ks, "red_attacks") == 0) {
            const char *f = scalar(v);
            if (f != NULL && strcmp(f, "yellow") == 0) {
                p->red_attacks_x = 1;
            } else if (f != NULL && strcmp(f, "cyan") == 0) {
                p->red_attacks_x = -1;
            } else {
                return fail(c, v, ks, "expected yellow or cyan");
            }
        } else if (strcmp(ks, "red_play") == 0 || strcmp(ks, "blue_play") == 0) {
            /* The team's play: roles (attacker, supporter, defender) or the all-chase baseline. */
            const char *f = scalar(v);
            const int team = ks[0] == 'r' ? 0 : 1;
            if (f != NULL && strcmp(f, "roles") == 0) {
                p->all_chase[team] = false;
            } else if (f != NULL && strcmp(f, "all_chase") == 0) {
                p->all_chase[team] = true;
            } else {
                return fail(c, v, ks, "expected roles or all_chase");
            }
        } else if (strcmp(ks, "red_positioning") == 0 || strcmp(ks, "blue_positioning") == 0) {
            const char *f = scalar(v);
            const int team = ks[0] == 'r' ? 0 : 1;
            if (f != NULL && strcmp(f, "constraint") == 0) {
                p->potential[team] = false;
            } else if (f != NULL && strcmp(f, "potential") == 0) {
                p->potential[team] = true;
            } else {
                return fail(c, v, ks, "expected constraint or potential");
            }
        } else if (strcmp(ks, "red_kick_select") == 0 || strcmp(ks, "blue_kick_select") == 0) {
            /* The field players' kick choice (robot.h, issue 19). */
            const char *f = scalar(v);
            const int team = ks[0] == 'r' ? 0 : 1;
            if (f != NULL && strcmp(f, "default") == 0) {
                p->kick_select[team] = ROBOT_KICK_SELECT_DEFAULT;
            } else if (f != NULL && strcmp(f, "baseline") == 0) {
                p->kick_select[team] = ROBOT_KICK_SELECT_BASELINE;
            } else if (f != NULL && strcmp(f, "model") == 0) {
                p->kick_select[team] = ROBOT_KICK_SELECT_MODEL;
            } else {
                return fail(c, v, ks, "expected default, baseline or model");
            }
        } else if (strcmp(ks, "physics") == 0) {
            rc = get_physics(c, v, p);
        } else if (strcmp(ks, "ball") == 0) {
            const num_key_t keys[] = {
                {"x_mm", &p->ball_x_mm, -2100, 2100},     {"y_mm", &p->ball_y_mm, -1350, 1350},
                {"mass_kg", &p->ball.mass_kg, 0.001, 10}, {"restitution", &p->ball.restitution, 0, 1},
                {"friction", &p->ball.friction, 0, 2},    {"roll_decel_mm_s2", &p->ball.roll_decel_mm_s2, 1, 100000},
            };
            rc = get_map(c, v, ks, keys, sizeof keys / sizeof keys[0]);
        } else if (strcmp(ks, "walk") == 0) {
            sim_walk_t *w = &p->walk;
            const num_key_t keys[] = {
                {"fwd_mm_s", &w->fwd_mm_s, 0, 2000},         {"back_mm_s", &w->back_mm_s, 0, 2000},
                {"side_mm_s", &w->side_mm_s, 0, 2000},       {"turn_deg_s", &w->turn_deg_s, 0, 1000},
                {"accel_mm_s2", &w->accel_mm_s2, 1, 100000}, {"alpha_deg_s2", &w->alpha_deg_s2, 1, 100000},
                {"head_deg_s", &w->head_deg_s, 1, 5000},     {"body_h_mm", &w->body_h_mm, 50, 400},
                {"pitch_deg", &w->pitch_deg, -45, 45},
            };
            rc = get_map(c, v, ks, keys, sizeof keys / sizeof keys[0]);
        } else if (strcmp(ks, "camera") == 0) {
            rc = get_camera(c, v, p, global);
        } else if (strcmp(ks, "radio") == 0) {
            /* The team radio channel between teammates (sim.h: sim_radio_t). */
            const num_key_t keys[] = {{"loss", &p->radio.loss, 0, 1},
                                      {"delay_ms", &p->radio.delay_ms, 0, 10000},
                                      {"duplicate", &p->radio.duplicate, 0, 1}};
            rc = get_map(c, v, ks, keys, sizeof keys / sizeof keys[0]);
        } else if (strcmp(ks, "kicks") == 0) {
            rc = get_kicks(c, v, p);
        } else if (strcmp(ks, "referee") == 0) {
            rc = get_referee(c, v, p);
        } else if (strcmp(ks, "faults") == 0) {
            rc = get_faults(c, v, p);
        } else if (strcmp(ks, "robots") == 0) {
            rc = get_robots(c, v, p, &own);
        } else if (strcmp(ks, "lab") == 0) {
            /* The kick lab (tools/kicklab): trials per kick and procedure. */
            double trials = p->lab_trials;
            const num_key_t keys[] = {{"trials", &trials, 1, 10000}};
            rc = get_map(c, v, ks, keys, 1);
            if (rc == 0 && trials != floor(trials)) {
                return fail(c, v, "lab.trials", "expected a whole number");
            }
            p->lab_trials = (int)trials;
        } else if (strcmp(ks, "output") == 0) {
            const num_key_t keys[] = {{"picture_every_s", &o->picture_every_s, 0, 3600},
                                      {"train_every_s", &o->train_every_s, 0, 3600}};
            rc = get_map(c, v, ks, keys, 2);
        } else {
            return fail(c, k, ks, "unknown key");
        }
        if (rc != 0) {
            return -1;
        }
    }
    return apply_cam_faults(c, root, p, global, &own);
}

/* Streams the file's events once, before libyaml builds the document (which took 37 s on
 * 100 000 nested brackets): at most SCENARIO_MAX_DEPTH levels, SCENARIO_MAX_BYTES bytes and
 * SCENARIO_MAX_EVENTS events. 0, or -1 with the reason in err. */
static int prescan(FILE *fp, const char *path, char *err, size_t err_len)
{
    if (fseek(fp, 0, SEEK_END) != 0 || ftell(fp) < 0) {
        snprintf(err, err_len, "%s: not a regular file", path);
        return -1;
    }
    const long bytes = ftell(fp);
    rewind(fp);
    if (bytes > SCENARIO_MAX_BYTES) {
        snprintf(err, err_len, "%s: %ld bytes, more than a scenario may have (%d)", path, bytes, SCENARIO_MAX_BYTES);
        return -1;
    }
    yaml_parser_t parser;
    yaml_parser_initialize(&parser);
    yaml_parser_set_input_file(&parser, fp);
    int depth = 0, rc = 1;
    for (long events = 0; rc == 1; events++) {
        yaml_event_t ev;
        if (!yaml_parser_parse(&parser, &ev)) {
            break; /* yaml_parser_load reports the syntax error with its line */
        }
        depth += ev.type == YAML_SEQUENCE_START_EVENT || ev.type == YAML_MAPPING_START_EVENT;
        depth -= ev.type == YAML_SEQUENCE_END_EVENT || ev.type == YAML_MAPPING_END_EVENT;
        if (depth > SCENARIO_MAX_DEPTH || events > SCENARIO_MAX_EVENTS) {
            snprintf(err, err_len, "%s:%lu: nested deeper than %d levels or more than %d nodes", path,
                     (unsigned long)ev.start_mark.line + 1, SCENARIO_MAX_DEPTH, SCENARIO_MAX_EVENTS);
            rc = -1;
        } else if (ev.type == YAML_STREAM_END_EVENT) {
            rc = 0;
        }
        yaml_event_delete(&ev);
    }
    yaml_parser_delete(&parser);
    rewind(fp);
    return rc < 0 ? -1 : 0;
}

/* The scenario in fp (named `path` in messages) over *p and *o. */
static int load_stream(FILE *fp, const char *path, sim_params_t *p, scenario_out_t *o, char *err, size_t err_len)
{
    if (prescan(fp, path, err, err_len) != 0) {
        return -1;
    }
    yaml_parser_t parser;
    yaml_document_t doc;
    yaml_parser_initialize(&parser);
    yaml_parser_set_input_file(&parser, fp);
    int rc = 0;
    if (!yaml_parser_load(&parser, &doc)) {
        snprintf(err, err_len, "%s:%lu: YAML error: %s %s", path, (unsigned long)parser.problem_mark.line + 1,
                 parser.problem != NULL ? parser.problem : "", parser.context != NULL ? parser.context : "");
        rc = -1;
    } else {
        ctx_t c = {path, &doc, err, err_len};
        rc = walk_doc(&c, p, o);
        yaml_document_delete(&doc);
    }
    yaml_parser_delete(&parser);
    return rc;
}

int scenario_load(const char *path, sim_params_t *p, scenario_out_t *o, char *err, size_t err_len)
{
    FILE *fp = fopen(path, "rb");
    if (fp == NULL) {
        snprintf(err, err_len, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    const int rc = load_stream(fp, path, p, o, err, err_len);
    fclose(fp);
    return rc;
}

int scenario_load_text(const char *name, const char *text, size_t len, sim_params_t *p, scenario_out_t *o, char *err,
                       size_t err_len)
{
    /* A read-only memory stream: the same reader, pre-scan and messages as for a file. */
    FILE *fp = len > 0 ? fmemopen((void *)(uintptr_t)text, len, "rb") : NULL;
    if (fp == NULL) {
        snprintf(err, err_len, "%s: cannot read (%zu bytes)", name, len);
        return -1;
    }
    const int rc = load_stream(fp, name, p, o, err, err_len);
    fclose(fp);
    return rc;
}

void scenario_defaults(sim_params_t *p, scenario_out_t *o)
{
    sim_base_params(p);
    o->picture_every_s = 0;
    o->train_every_s = 0;
    char err[512];
    if (scenario_load_text(SCENARIO_DEFAULT_NAME, scenario_default_yaml, scenario_default_yaml_len, p, o, err,
                           sizeof err) != 0) {
        /* The text is default.yaml as the build found it; make test reads the same file. */
        fprintf(stderr, "cmpack-sim: the built-in defaults are refused (a build defect): %s\n", err);
        abort();
    }
    /* The kick library the robots learned (data/kicks/kicks.txt, compiled in like default.yaml). */
    p->kick_lib = scenario_default_kicks;
    p->kick_lib_len = scenario_default_kicks_len;
}
