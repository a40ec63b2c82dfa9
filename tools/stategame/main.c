/*
 * stategame - the game-state tree (playing / hooked / wall) trained on the simulator's own games
 * (issue 9). tools/statexp reproduces the report's experiment in the accelerometer model with its
 * own command mix; in the full simulator the robots' commands come from the firmware's behaviour,
 * and a tree trained on statexp's mix mistakes free play for contact. Here the data are recorded
 * where the tree is used.
 *
 *   stategame [--table data/tables/default.cmvt] [--out build/state] [--games N] [--seconds S]
 *             [--eval-games N] [--seed N] [--stride-playing K] [--stride-hooked K] [--stride-wall K]
 *             [--hold F] [--train-pushes 0|1] [--trees K]
 *
 * 1. Record: N games (seeds seed..seed+N-1, S seconds each, 4 against 4, cameras on, the whole
 *    firmware playing). Every sensor frame of every robot gives the firmware's own window
 *    features (robot_t.state_out.feat) and the simulator's contact situation
 *    (sim_robot_t.situation, from the Box2D contacts: the label). A row is written when the
 *    situation has held for at least F frames (default 63, over half the 125-sample window, so
 *    the label is the situation of most of the window's samples), every K-th frame (100 for
 *    playing, 40 for hooked, 14 for wall: windows 8 ms apart are nearly identical, so the stride
 *    thins correlated rows; wall contact is rare in play (about 2 % of the frames) and must be
 *    recognised within 1 s, so its rows are weighted 7x (at 5x the slowest push took 1.25 s);
 *    hooked rows 2.5x, since at 1x the forest
 *    took 85 % of them for playing and voted HOOKED in 12 % of hooked frames in play, and at 4x
 *    it took free play for contact in over 2 % of frames).
 *    Segment id = (game * segments_per_game + floor(t / 30 s)) * robots + robot: 30 s per
 *    robot and game. The ball starts at kick-off or, in some games, in a corner or at a wall,
 *    where play (and contact) crowds. With --train-pushes 1 (default) also 18 pushes into the
 *    wall (other starts, headings, speeds and seeds than step 3's), each its own segment:
 *    without them the games hold too few wall windows for a push to be recognised in time.
 * 2. Train: a forest of K bagged C4.5 trees (tools/c45, Release 8, -m 2, CF 0.25; --trees K,
 *    default 31, as the firmware's); 10-fold cross-validation over contiguous 30 s
 *    segments as report 4.2 does: a fold holds whole game periods (all robots of one game's 30 s
 *    period go to the same fold, since two hooked robots record the same coupling), fold =
 *    (segment id / robots) mod 10. Prints and writes the confusion matrix and accuracy.
 * 3. In play: E further games (seeds after the training ones, never trained on) and a set of
 *    pushes into the wall (one robot, the walk override at 150..350 mm/s, several headings and
 *    walls). For the forest linked into the firmware (the committed one) and the forest just
 *    trained (its tables run on the same firmware features by the firmware's st_forest_step,
 *    default trees per frame, and its 25-frame vote): false
 *    HOOKED/WALL with vote confidence >= 0.6 in free play (situation PLAYING for a whole
 *    window), frames classified correctly while in contact, and the time from first wall contact
 *    to WALL with confidence >= 0.6.
 * Writes OUT/game_sim.csv, .arff, .folds.csv (tools/c45/c45_set.h) and OUT/game_sim.md.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../c45/c45.h"
#include "../c45/c45_set.h"
#include "tool_out.h"
#include "sim.h"

/* c45_data_init keeps at most C45_MAX_FEAT features: every feature of the firmware must fit. */
_Static_assert(ST_FEATURE_COUNT <= C45_MAX_FEAT, "c45 holds fewer features than the firmware computes");

#define PI 3.14159265358979323846
#define SEG_S 30.0
#define FOLDS 10
#define CONF_MIN (FIX_ONE * 6 / 10)

static const char *const game_names[3] = {"playing", "hooked", "wall"};

/* Ball starts, cycled over the games: kick-off, corners, along the walls (field 4.2 x 2.7 m). */
static const double ball_starts[][2] = {{0, 0},        {1750, 1100},  {-1750, -1100}, {0, 1150},
                                        {-1750, 1100}, {1750, -1100}, {0, -1150},     {1800, 0}};
#define BALL_STARTS ((int)(sizeof ball_starts / sizeof ball_starts[0]))

typedef struct {
    const uint8_t *table;
    size_t table_len;
    int games, eval_games, seconds;
    uint64_t seed;
    int stride[3], hold; /* per class: playing, hooked, wall */
    int train_pushes;    /* 1: record the training wall pushes too */
    int trees;           /* bagged trees in the forest trained here (c45_forest_train) */
} opts_t;

/* The forest trained here as the firmware's tables (c45_export), run as the firmware runs it:
 * st_forest_step with the default trees per frame. */
static st_node_t forest_nodes[C45_MAX_TREES][ST_TREE_MAX_NODES];
static st_tree_t forest_trees[C45_MAX_TREES];

/* One forest's in-play record: the firmware's (voted st_out_t) or the new forest, stepped and
 * voted as the firmware does. */
typedef struct {
    st_forest_run_t run[SIM_MAX_ROBOTS];
    st_vote_t vote[SIM_MAX_ROBOTS];
    uint32_t free_frames, free_false;             /* PLAYING for a whole window; voted contact, conf >= 0.6 */
    uint32_t contact_frames[3], contact_right[3]; /* per situation: voted = situation */
} inplay_t;

typedef struct {
    int trials, detected;
    double t_s[64];
} wallrec_t;

static uint8_t trees_per_frame(void)
{
    st_params_t p;
    st_params_default(&p);
    return p.trees_per_frame;
}

static void game_params(sim_params_t *p, const opts_t *o, uint64_t seed, int game)
{
    sim_default_params(p);
    p->seed = seed;
    p->duration_s = o->seconds;
    p->color_table = o->table;
    p->color_table_len = o->table_len;
    p->ball_x_mm = ball_starts[game % BALL_STARTS][0];
    p->ball_y_mm = ball_starts[game % BALL_STARTS][1];
}

/* Voted class of a forest on this frame's features (the firmware's st_forest_step and vote). */
static void inplay_frame(inplay_t *ip, int i, const st_forest_t *tree, const st_out_t *so, simaccel_situation_t sit,
                         int held)
{
    uint8_t cls;
    int32_t conf;
    if (tree != NULL) {
        cls = st_vote_push(&ip->vote[i], st_forest_step(tree, &ip->run[i], so->feat.f, trees_per_frame()));
        conf = st_vote_conf_q16(&ip->vote[i]);
    } else {
        cls = so->game;
        conf = so->game_conf_q16;
    }
    if (sit == SIMACCEL_PLAYING) {
        if (held >= (int)ST_WINDOW) {
            ip->free_frames++;
            ip->free_false += cls != ST_GAME_PLAYING && conf >= CONF_MIN;
        }
    } else {
        ip->contact_frames[sit]++;
        ip->contact_right[sit] += cls == (uint8_t)sit;
    }
}

/* Runs one game; every sensor frame calls back with each robot's features and situation. When
 * `rec` is set, rows go into it; `fw` and `nw` collect the in-play record of the firmware's tree
 * and of `tree`. */
static int run_game(const opts_t *o, int game, uint64_t seed, c45_data_t *rec, inplay_t *fw, inplay_t *nw,
                    const st_forest_t *tree, uint32_t situ_frames[3])
{
    static sim_t s;
    sim_params_t p;
    char err[256];
    game_params(&p, o, seed, game);
    if (sim_init(&s, &p, err, sizeof err) != 0) {
        fprintf(stderr, "stategame: %s\n", err);
        return -1;
    }
    const int segs = (int)ceil(o->seconds / SEG_S);
    int held[SIM_MAX_ROBOTS], frame[SIM_MAX_ROBOTS];
    simaccel_situation_t last[SIM_MAX_ROBOTS];
    for (int i = 0; i < p.robot_count; i++) {
        held[i] = 0;
        frame[i] = 0;
        last[i] = SIMACCEL_PLAYING;
        if (nw != NULL) {
            st_vote_init(&nw->vote[i], 25);
            st_forest_run_init(&nw->run[i]);
        }
    }
    const int64_t end_us = (int64_t)o->seconds * 1000000;
    while (s.t_us < end_us) {
        const int64_t due = s.next_sensor_us;
        sim_step(&s);
        if (s.next_sensor_us == due) {
            continue;
        }
        const int tseg = (int)floor((double)due * 1e-6 / SEG_S);
        for (int i = 0; i < p.robot_count; i++) {
            const sim_robot_t *r = &s.robots[i];
            const st_out_t *so = &r->fw.state_out;
            held[i] = r->situation == last[i] ? held[i] + 1 : 1;
            last[i] = r->situation;
            situ_frames[r->situation]++;
            if (!so->valid) {
                continue;
            }
            if (fw != NULL) {
                inplay_frame(fw, i, NULL, so, r->situation, held[i]);
            }
            if (nw != NULL) {
                inplay_frame(nw, i, tree, so, r->situation, held[i]);
            }
            if (rec != NULL && held[i] >= o->hold) {
                const int stride = o->stride[r->situation];
                if (frame[i]++ % stride == 0) {
                    const int32_t seg = (int32_t)(((game * segs) + tseg) * p.robot_count + i);
                    c45_data_add(rec, so->feat.f, (uint8_t)r->situation, seg);
                }
            } else {
                frame[i] = 0;
            }
        }
    }
    sim_free(&s);
    return 0;
}

/* Pushes into the wall: one robot, override walk straight at a wall from 500 mm away. Time from
 * the first WALL contact to the firmware's (fw) / the new tree's (nw) voted WALL, conf >= 0.6.
 * With `rec` set, the training pushes instead (other starts, headings and seeds than the
 * evaluation's): every frame's row as in run_game (held >= hold, per-class stride), until 4 s
 * after the first contact; push k is segment seg0 + k * SIM_MAX_ROBOTS (its own fold). */
static const double push_eval_starts[][3] = {
    {1550, 800, 0},   {1550, -300, 20},   {-1550, 500, 180}, {-1550, -700, 160}, {300, 800, 90}, {-500, 800, 70},
    {900, -800, -90}, {-900, -800, -110}, {1550, 200, -25},  {-1550, 0, 200},    {0, -800, -80}, {1200, 800, 100},
};
static const double push_train_starts[][3] = {
    {1500, 600, 10},  {1500, -600, -15},  {-1500, 300, 170}, {-1500, -400, 190}, {600, 800, 80},   {-200, 800, 95},
    {500, -800, -75}, {-600, -800, -100}, {1500, -100, 30},  {-1500, 700, 150},  {200, -800, -95}, {-1100, 800, 110},
    {1450, 350, -5},  {-1450, -200, 175}, {1000, -800, -60}, {-800, 800, 60},    {1500, 900, 40},  {-1500, -900, 220},
};

static void wall_pushes(const opts_t *o, const st_forest_t *tree, wallrec_t *fw, wallrec_t *nw, c45_data_t *rec,
                        int32_t seg0)
{
    static sim_t s;
    static const double speeds[] = {300, 200, 350, 150, 250};
    const double(*starts)[3] = rec != NULL ? push_train_starts : push_eval_starts;
    const int n = rec != NULL ? (int)(sizeof push_train_starts / sizeof push_train_starts[0])
                              : (int)(sizeof push_eval_starts / sizeof push_eval_starts[0]);
    for (int k = 0; k < n; k++) {
        sim_params_t p;
        char err[256];
        sim_default_params(&p);
        p.seed = o->seed * 7u + (uint64_t)k + (rec != NULL ? 1000u : 0u);
        p.robot_count = 1;
        p.color_table = o->table; /* the firmware's commands run on camera frames */
        p.color_table_len = o->table_len;
        p.start[0] = (sim_start_t){ROBOT_TEAM_RED, 3, starts[k][0], starts[k][1], starts[k][2]};
        p.ball_x_mm = starts[k][0] > 0 ? -1500 : 1500;
        p.ball_y_mm = 0;
        if (sim_init(&s, &p, err, sizeof err) != 0) {
            fprintf(stderr, "stategame: %s\n", err);
            return;
        }
        robot_override_t ov;
        memset(&ov, 0, sizeof ov);
        ov.walk_valid = true;
        ov.walk = (hal_walk_cmd_t){(int32_t)speeds[rec != NULL ? k % 5 : k % 4], 0, 0};
        ov.head_valid = true;
        ov.head = (hal_head_t){sim_deg_to_bam(-10), 0, 0};
        robot_set_override(&s.robots[0].fw, &ov);
        st_vote_t v;
        st_vote_init(&v, 25);
        st_forest_run_t run;
        st_forest_run_init(&run);
        double t_contact = -1, t_fw = -1, t_nw = -1;
        int held = 0, frame = 0;
        simaccel_situation_t last = SIMACCEL_PLAYING;
        while (s.t_us < 12000000 && (rec != NULL || t_fw < 0 || t_nw < 0)) {
            const int64_t due = s.next_sensor_us;
            sim_step(&s);
            if (s.next_sensor_us == due) {
                continue;
            }
            const double t = (double)due * 1e-6;
            const st_out_t *so = &s.robots[0].fw.state_out;
            const simaccel_situation_t sit = s.robots[0].situation;
            held = sit == last ? held + 1 : 1;
            last = sit;
            if (t_contact < 0 && sit == SIMACCEL_WALL) {
                t_contact = t;
            }
            if (!so->valid) {
                continue;
            }
            if (rec != NULL) {
                if (held >= o->hold) {
                    if (frame++ % o->stride[sit] == 0) {
                        c45_data_add(rec, so->feat.f, (uint8_t)sit, seg0 + (int32_t)k * SIM_MAX_ROBOTS);
                    }
                } else {
                    frame = 0;
                }
                if (t_contact >= 0 && t - t_contact > 4.0) {
                    break;
                }
                continue;
            }
            const uint8_t c = st_vote_push(&v, st_forest_step(tree, &run, so->feat.f, trees_per_frame()));
            if (t_contact >= 0 && t_nw < 0 && c == ST_GAME_WALL && st_vote_conf_q16(&v) >= CONF_MIN) {
                t_nw = t - t_contact;
            }
            if (t_contact >= 0 && t_fw < 0 && so->game == ST_GAME_WALL && so->game_conf_q16 >= CONF_MIN) {
                t_fw = t - t_contact;
            }
            if (t_contact >= 0 && t - t_contact > 8.0) {
                break;
            }
        }
        sim_free(&s);
        if (t_contact < 0 || rec != NULL) {
            continue;
        }
        fw->t_s[fw->trials++] = t_fw;
        nw->t_s[nw->trials++] = t_nw;
        fw->detected += t_fw >= 0;
        nw->detected += t_nw >= 0;
    }
}

static int cmp_d(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* Median and maximum over the detected trials (undetected ones count as +inf for the median). */
static void wall_stats(const wallrec_t *w, double *median, double *max)
{
    double t[64];
    for (int i = 0; i < w->trials; i++) {
        t[i] = w->t_s[i] < 0 ? 1e9 : w->t_s[i];
    }
    /* cppcheck-suppress uninitvar ; t[0 .. trials) is set above, all that is sorted and read */
    qsort(t, (size_t)w->trials, sizeof t[0], cmp_d);
    *median = w->trials > 0 ? t[w->trials / 2] : -1;
    *max = w->trials > 0 ? t[w->trials - 1] : -1;
}

static void md_inplay(FILE *f, const char *name, const inplay_t *ip, const wallrec_t *w)
{
    double med, max;
    wall_stats(w, &med, &max);
    char smed[32], smax[32];
    snprintf(smed, sizeof smed, med > 1e8 || med < 0 ? "not detected" : "%.2f s", med);
    snprintf(smax, sizeof smax, max > 1e8 || max < 0 ? "not detected" : "%.2f s", max);
    fprintf(f, "| %s | %.2f%% (%u / %u) | %.1f%% (%u) | %.1f%% (%u) | %d / %d | %s | %s |\n", name,
            100.0 * ip->free_false / (ip->free_frames ? ip->free_frames : 1), ip->free_false, ip->free_frames,
            100.0 * ip->contact_right[1] / (ip->contact_frames[1] ? ip->contact_frames[1] : 1), ip->contact_frames[1],
            100.0 * ip->contact_right[2] / (ip->contact_frames[2] ? ip->contact_frames[2] : 1), ip->contact_frames[2],
            w->detected, w->trials, smed, smax);
}

static const char stategame_usage[] =
    "usage: stategame [--table CMVT] [--out DIR] [--games N] [--seconds S] [--eval-games N]\n"
    "                 [--seed N] [--stride-playing K] [--stride-hooked K] [--stride-wall K] [--hold FRAMES]\n"
    "                 [--train-pushes 0|1] [--trees K]\n"
    "  trains the game-state forest (K bagged C4.5 trees, default 31) on the simulator's own games\n"
    "  and checks it (report under DIR)\n";

static int usage(void)
{
    fputs(stategame_usage, stderr);
    return 2;
}

/* A whole-number option in [lo, hi] into *out; 0, or -1 having said why. */
static int int_opt(const char *opt, const char *text, double lo, double hi, int *out)
{
    double v;
    if (tool_num("stategame", opt, text, lo, hi, 1, &v) != 0) {
        return -1;
    }
    *out = (int)v;
    return 0;
}

int main(int argc, char **argv)
{
    const char *out = "build/state", *table_path = "data/tables/default.cmvt";
    opts_t o = {NULL, 0, 10, 4, 60, 1, {100, 40, 14}, 63, 1, 31};
    if (tool_help(argc, argv, stategame_usage)) {
        return 0;
    }
    for (int i = 1; i < argc; i++) {
        if (i + 1 >= argc) {
            return usage();
        }
        const char *a = argv[i], *v = argv[++i];
        if (strcmp(a, "--out") == 0) {
            out = v;
        } else if (strcmp(a, "--table") == 0) {
            table_path = v;
        } else if (strcmp(a, "--games") == 0) {
            if (int_opt(a, v, 1, 1000, &o.games) != 0) {
                return 2;
            }
        } else if (strcmp(a, "--eval-games") == 0) {
            if (int_opt(a, v, 0, 1000, &o.eval_games) != 0) {
                return 2;
            }
        } else if (strcmp(a, "--seconds") == 0) {
            if (int_opt(a, v, 30, 86400, &o.seconds) != 0) {
                return 2;
            }
        } else if (strcmp(a, "--seed") == 0) {
            double sd;
            if (tool_num("stategame", a, v, 0, 4294967295.0, 1, &sd) != 0) {
                return 2;
            }
            o.seed = (uint64_t)sd;
        } else if (strcmp(a, "--stride-playing") == 0) {
            if (int_opt(a, v, 1, 100000, &o.stride[0]) != 0) {
                return 2;
            }
        } else if (strcmp(a, "--stride-hooked") == 0) {
            if (int_opt(a, v, 1, 100000, &o.stride[1]) != 0) {
                return 2;
            }
        } else if (strcmp(a, "--stride-wall") == 0) {
            if (int_opt(a, v, 1, 100000, &o.stride[2]) != 0) {
                return 2;
            }
        } else if (strcmp(a, "--trees") == 0) {
            if (int_opt(a, v, 1, C45_MAX_TREES, &o.trees) != 0) {
                return 2;
            }
        } else if (strcmp(a, "--train-pushes") == 0) {
            if (int_opt(a, v, 0, 1, &o.train_pushes) != 0) {
                return 2;
            }
        } else if (strcmp(a, "--hold") == 0) {
            if (int_opt(a, v, 1, 100000, &o.hold) != 0) {
                return 2;
            }
        } else {
            return usage();
        }
    }
    if (o.games < 1 || o.eval_games < 0 || o.seconds < 30 || o.stride[0] < 1 || o.stride[1] < 1 || o.stride[2] < 1 ||
        o.hold < 1) {
        return usage();
    }
    static uint8_t table[1 << 18];
    FILE *fp = fopen(table_path, "rb");
    if (fp == NULL) {
        fprintf(stderr, "stategame: cannot read %s\n", table_path);
        return 1;
    }
    o.table_len = fread(table, 1, sizeof table, fp);
    fclose(fp);
    o.table = table;

    /* 1. record */
    c45_data_t d;
    c45_data_init(&d, ST_FEATURE_COUNT, st_feature_names, 3, game_names);
    uint32_t rec_frames[3] = {0, 0, 0};
    for (int g = 0; g < o.games; g++) {
        if (run_game(&o, g, o.seed + (uint64_t)g, &d, NULL, NULL, NULL, rec_frames) != 0) {
            return 1;
        }
        fprintf(stderr, "stategame: game %d/%d recorded, %zu rows\n", g + 1, o.games, d.n_rows);
    }
    if (o.train_pushes) { /* the pushes' segments after every game's: (games * segs + k) robots */
        const int32_t segs = (int32_t)ceil(o.seconds / SEG_S);
        wall_pushes(&o, NULL, NULL, NULL, &d, (int32_t)o.games * segs * SIM_MAX_ROBOTS);
        fprintf(stderr, "stategame: training wall pushes recorded, %zu rows\n", d.n_rows);
    }
    uint32_t rows[3] = {0, 0, 0};
    for (size_t i = 0; i < d.n_rows; i++) {
        rows[d.y[i]]++;
    }
    if (!c45_write_set(&d, "stategame", out, "game_sim", "cmpack04_game_states_sim")) {
        fprintf(stderr, "stategame: cannot write %s/game_sim.{csv,arff,folds.csv}\n", out);
        return 1;
    }

    /* 2. train and cross-validate */
    c45_params_t cp;
    c45_params_default(&cp);
    /* in the files' row order, so the forest is the one `c45 train` grows from game_sim.csv
     * (bootstrap samples draw row numbers): make state-game-tables commits that one */
    static c45_forest_t fo;
    size_t *order = c45_file_order(&d);
    const bool trained = order != NULL &&
                         c45_forest_train(&fo, &d, order, d.n_rows, &cp, (size_t)o.trees, C45_FOREST_SEED);
    free(order);
    if (!trained) {
        fprintf(stderr, "stategame: training failed\n");
        return 1;
    }
    size_t nodes = 0, leaves = 0;
    for (size_t k = 0; k < fo.count; k++) {
        const size_t n = c45_export(&fo.trees[k], forest_nodes[k], ST_TREE_MAX_NODES);
        forest_trees[k] = (st_tree_t){"game", forest_nodes[k], (uint16_t)n, 3, game_names};
        nodes += n;
        leaves += c45_tree_leaves(&fo.trees[k]);
    }
    const st_forest_t tree = {"game", forest_trees, (uint8_t)fo.count, 3, game_names};
    if (!st_forest_check(&tree)) {
        fprintf(stderr, "stategame: the forest does not fit the firmware's tables\n");
        return 1;
    }
    c45_data_t dcv = d;
    if (d.n_rows == 0) {
        fprintf(stderr, "stategame: no rows to cross-validate\n");
        return 1;
    }
    int32_t *fold = malloc(d.n_rows * sizeof *fold);
    if (fold == NULL) {
        return 1;
    }
    for (size_t i = 0; i < d.n_rows; i++) {
        fold[i] = (d.seg[i] / SIM_MAX_ROBOTS) % FOLDS;
    }
    dcv.seg = fold;
    uint32_t conf[C45_MAX_CLASSES][C45_MAX_CLASSES];
    const size_t folds = c45_cv_segments_forest(&dcv, &cp, (size_t)o.trees, C45_FOREST_SEED, conf);
    free(fold);
    double pct[3][3], all_ok = 0, all = 0;
    for (int a = 0; a < 3; a++) {
        double n = 0;
        for (int b = 0; b < 3; b++) {
            n += conf[a][b];
        }
        for (int b = 0; b < 3; b++) {
            pct[a][b] = n > 0 ? 100.0 * conf[a][b] / n : 0;
        }
        all_ok += conf[a][a];
        all += n;
    }
    const double acc = all > 0 ? 100.0 * all_ok / all : 0;
    printf("Game states in the simulator's games: %zu windows, %zu folds over 30 s segments\n", d.n_rows, folds);
    printf("%10s %9s %9s %9s\n", "true\\cls", game_names[0], game_names[1], game_names[2]);
    for (int a = 0; a < 3; a++) {
        printf("%10s %8.1f%% %8.1f%% %8.1f%%   (%u windows)\n", game_names[a], pct[a][0], pct[a][1], pct[a][2],
               rows[a]);
    }
    printf("overall correct %.1f%%; %zu trees, %zu nodes, %zu leaves\n", acc, fo.count, nodes, leaves);

    /* 3. in play, on games never trained on, and wall pushes */
    inplay_t ifw, inw;
    memset(&ifw, 0, sizeof ifw);
    memset(&inw, 0, sizeof inw);
    uint32_t eval_frames[3] = {0, 0, 0};
    for (int g = 0; g < o.eval_games; g++) {
        if (run_game(&o, o.games + g, o.seed + (uint64_t)(o.games + g), NULL, &ifw, &inw, &tree, eval_frames) != 0) {
            return 1;
        }
        fprintf(stderr, "stategame: evaluation game %d/%d\n", g + 1, o.eval_games);
    }
    wallrec_t wfw, wnw;
    memset(&wfw, 0, sizeof wfw);
    memset(&wnw, 0, sizeof wnw);
    wall_pushes(&o, &tree, &wfw, &wnw, NULL, 0);
    double m0, x0, m1, x1;
    wall_stats(&wfw, &m0, &x0);
    wall_stats(&wnw, &m1, &x1);
    printf("In play (%d games never trained on, %u robot sensor frames; free = PLAYING for a whole window):\n",
           o.eval_games, eval_frames[0] + eval_frames[1] + eval_frames[2]);
    printf("  firmware tree: false contact (conf >= 0.6) in %.2f%% of %u free frames; hooked right %u/%u, wall "
           "right %u/%u; wall pushes detected %d/%d, median %.2f s, max %.2f s\n",
           100.0 * ifw.free_false / (ifw.free_frames ? ifw.free_frames : 1), ifw.free_frames, ifw.contact_right[1],
           ifw.contact_frames[1], ifw.contact_right[2], ifw.contact_frames[2], wfw.detected, wfw.trials, m0, x0);
    printf("  new tree:      false contact (conf >= 0.6) in %.2f%% of %u free frames; hooked right %u/%u, wall "
           "right %u/%u; wall pushes detected %d/%d, median %.2f s, max %.2f s\n",
           100.0 * inw.free_false / (inw.free_frames ? inw.free_frames : 1), inw.free_frames, inw.contact_right[1],
           inw.contact_frames[1], inw.contact_right[2], inw.contact_frames[2], wnw.detected, wnw.trials, m1, x1);

    afile_t md_file;
    FILE *f = tool_out_open("stategame", out, "game_sim.md", &md_file);
    if (f == NULL) {
        return 1;
    }
    fprintf(f, "### Game states in the simulator's own games (tools/stategame)\n\n");
    fprintf(f,
            "%d games of %d s (seeds %llu..%llu, 4 against 4, cameras on, the whole firmware playing); "
            "label = the simulator's contact situation, held >= %d frames; a row every %d / %d / %d frames (playing / "
            "hooked / wall).\n"
            "Sensor frames in the recorded games: playing %u, hooked %u, wall %u.\n\n",
            o.games, o.seconds, (unsigned long long)o.seed, (unsigned long long)(o.seed + (uint64_t)o.games - 1),
            o.hold, o.stride[0], o.stride[1], o.stride[2], rec_frames[0], rec_frames[1], rec_frames[2]);
    fprintf(f,
            "C4.5 Release 8 (-m 2, CF 0.25), %zu bagged trees; %zu-fold cross-validation over contiguous 30 s "
            "segments (whole game periods per fold), %zu windows; forest on all data: %zu nodes, %zu leaves.\n\n",
            fo.count, folds, d.n_rows, nodes, leaves);
    fprintf(f, "| true \\ classified as | playing | hooked | wall | windows |\n|---|---|---|---|---|\n");
    for (int a = 0; a < 3; a++) {
        fprintf(f, "| %s | %.1f%% | %.1f%% | %.1f%% | %u |\n", game_names[a], pct[a][0], pct[a][1], pct[a][2], rows[a]);
    }
    fprintf(f, "| **overall correct** | **%.1f%%** | | | %zu |\n\n", acc, d.n_rows);
    fprintf(f, "Counts (rows true, columns classified):\n\n| | playing | hooked | wall |\n|---|---|---|---|\n");
    for (int a = 0; a < 3; a++) {
        fprintf(f, "| %s | %u | %u | %u |\n", game_names[a], conf[a][0], conf[a][1], conf[a][2]);
    }
    fprintf(f,
            "\n### In play\n\n%d games never trained on (seeds %llu..%llu), the firmware's features every sensor "
            "frame, 25-frame vote; plus %d pushes into the wall (override walk 150..350 mm/s).\n\n",
            o.eval_games, (unsigned long long)(o.seed + (uint64_t)o.games),
            (unsigned long long)(o.seed + (uint64_t)(o.games + o.eval_games) - 1), wfw.trials);
    fprintf(f, "| tree | false HOOKED/WALL (conf >= 0.6) in free play | hooked frames voted HOOKED | wall frames "
               "voted WALL | wall pushes detected | median time to WALL | max |\n|---|---|---|---|---|---|---|\n");
    md_inplay(f, "linked in the firmware (st_tree_game.c as built)", &ifw, &wfw);
    md_inplay(f, "trained here", &inw, &wnw);
    const int rc = tool_out_close("stategame", &md_file) == 0 ? 0 : 1;
    c45_forest_free(&fo);
    c45_data_free(&d);
    return rc;
}
