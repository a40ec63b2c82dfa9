/*
 * c45.h - Quinlan's C4.5 decision-tree learner for the state-detection features (report 4.1),
 * continuous attributes only (the six window features are integers in the firmware's units).
 *
 * Growing (Quinlan, C4.5: Programs for Machine Learning, 1993, ch. 2):
 *   - information gain of a test, gain ratio = gain / split info;
 *   - binary tests A <= t on continuous attributes; the candidate thresholds lie between
 *     adjacent distinct sorted values and t is the lower of the two, an actual data value
 *     (as C4.5 does), so the firmware's integer comparison reproduces every training decision;
 *   - a test is admissible only if both branches get at least `min_cases` cases (C4.5's -m,
 *     default 2); per attribute the threshold with the highest gain is kept;
 *   - among admissible tests with gain at least the average gain of all admissible tests, the
 *     one with the highest gain ratio is chosen (the book's guard against tiny split info);
 *   - a node becomes a leaf when its cases are one class, fewer than 2 * min_cases, or no test
 *     has positive gain. Ties go to the lower attribute index, then the lower threshold.
 *   - optional (`mdl_penalty`, off by default = the book): Release 8's correction, gain minus
 *     log2(candidate thresholds) / cases (Quinlan 1996, "Improved use of continuous attributes").
 * Pruning (ch. 4): error-based, subtree replacement, bottom-up. A leaf covering N training
 *   cases with E errors is charged N * U_CF(E, N) predicted errors, U_CF the upper limit of the
 *   binomial confidence interval at confidence CF (default 0.25), P(X <= E | N, p) = CF,
 *   evaluated as C4.5 evaluates it (c45_binomial_upper, which reproduces the book's numbers).
 *   A subtree is replaced by a leaf when the leaf's predicted errors are no more than the sum
 *   over the subtree's leaves + 0.1 (the tolerance of C4.5 Release 8's prune.c).
 *   Subtree raising is not done.
 *
 * Memory: tool code, heap allowed; portable C11 + libc + libm (it is cross-built for the
 * mipsel tests).
 */
#ifndef CMPACK_C45_H
#define CMPACK_C45_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "state/st_tree.h"

#define C45_MAX_FEAT 16
#define C45_MAX_CLASSES ST_TREE_MAX_CLASSES
#define C45_NAME_LEN 32

typedef struct {
    size_t n_rows, n_feat, n_classes, cap;
    char feat_names[C45_MAX_FEAT][C45_NAME_LEN];
    char class_names[C45_MAX_CLASSES][C45_NAME_LEN];
    int32_t *x;   /* n_rows * n_feat, row-major */
    uint8_t *y;   /* class index */
    int32_t *seg; /* segment id (cross-validation fold), -1 if none */
} c45_data_t;

typedef struct {
    int feature;       /* -1: leaf */
    int32_t threshold; /* x[feature] <= threshold -> left */
    int left, right;
    uint8_t cls;       /* majority class of the node's training cases */
    uint32_t n_cases, n_errors;
} c45_node_t;

typedef struct {
    c45_node_t *nodes;
    size_t count, cap;
    int root;
    size_t n_feat, n_classes;
} c45_tree_t;

typedef struct {
    uint32_t min_cases; /* C4.5 -m, default 2 */
    double cf;          /* pruning confidence, default 0.25 */
    bool prune;         /* default true */
    bool mdl_penalty;   /* Release 8 threshold penalty, default false */
} c45_params_t;

void c45_params_default(c45_params_t *p);

/* Data sets. c45_data_init names the features and classes; rows are appended. */
void c45_data_init(c45_data_t *d, size_t n_feat, const char *const *feat_names, size_t n_classes,
                   const char *const *class_names);
bool c45_data_add(c45_data_t *d, const int32_t *x, uint8_t y, int32_t seg);
void c45_data_free(c45_data_t *d);
/* CSV: "# classes: a,b,c" line, header "f1,...,fk,label,segment", then integer rows.
 * ARFF: numeric (integer) attributes, `segment` numeric, class nominal and last. */
bool c45_write_csv(const c45_data_t *d, FILE *f);
bool c45_write_arff(const c45_data_t *d, const char *relation, FILE *f);
/* Reads either format (by content: '@' lines mean ARFF). Returns false on a malformed file or
 * one without data rows; c45_read_why also says why ("line N: reason") into why. */
bool c45_read(c45_data_t *d, FILE *f);
bool c45_read_why(c45_data_t *d, FILE *f, char *why, size_t why_len);

/* Learning. rows == NULL means all rows. Returns false on allocation failure. */
bool c45_train(c45_tree_t *t, const c45_data_t *d, const size_t *rows, size_t n_rows,
               const c45_params_t *p);
void c45_tree_free(c45_tree_t *t);
uint8_t c45_classify(const c45_tree_t *t, const int32_t *x);
/* Number of leaves / reachable nodes. */
size_t c45_tree_leaves(const c45_tree_t *t);
size_t c45_tree_size(const c45_tree_t *t);

/* Upper limit of the binomial confidence interval, U_CF(E, N) (book ch. 4), computed as C4.5
 * Release 8 does (AddErrs: exact for E = 0, normal approximation with continuity correction
 * for E >= 1, z for CF interpolated in its table); the pruning uses this one. */
double c45_binomial_upper(uint32_t errors, uint32_t n, double cf);
/* The same bound by its definition, P(X <= E | N, U) = CF, solved by bisection. */
double c45_binomial_upper_exact(uint32_t errors, uint32_t n, double cf);

/* The firmware table: reachable nodes in preorder. Returns the node count, 0 if it does not fit
 * in `max` or the tree has more than 6 features / too many classes for st_tree. */
size_t c45_export(const c45_tree_t *t, st_node_t *out, size_t max);
/* Writes the table as a C source defining `const st_tree_t st_tree_<name>`. */
bool c45_write_table_c(const c45_tree_t *t, const c45_data_t *d, const char *name,
                       const char *source_note, FILE *f);
void c45_print(const c45_tree_t *t, const c45_data_t *d, FILE *f);

/* Cross-validation over segment ids (report 4.2): for each distinct id s, train on the rows
 * with seg != s, test on seg == s. conf[true][predicted] counts. Returns the fold count. */
size_t c45_cv_segments(const c45_data_t *d, const c45_params_t *p,
                       uint32_t conf[C45_MAX_CLASSES][C45_MAX_CLASSES]);

#endif
