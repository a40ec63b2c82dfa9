/*
 * c45 - the C4.5 trainer's command line (the learner is c45.c, see c45.h).
 *
 *   c45 train DATA [--m N] [--cf CF] [--no-prune] [--book] [--no-mdl] [--no-raise] [--table OUT.c --name NAME] [--print]
 *   c45 cv DATA [--m N] [--cf CF] [--no-prune] [--book] [--no-mdl] [--no-raise]     cross-validation over the segment ids
 *   c45 convert DATA OUT.{csv,arff}
 * Defaults follow C4.5 Release 8 (Weka's J48 -C 0.25 -M 2); --book is the 1993 book's Release 5,
 * --no-mdl drops only the threshold correction. DATA is CSV or ARFF (c45.h). --table writes the firmware table (st_tree.h) defining
 * st_tree_NAME, e.g. firmware/state/st_tree_surface.c.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "c45.h"

static int usage(void)
{
    fprintf(stderr, "usage: c45 train DATA [--m N] [--cf CF] [--no-prune] [--book] [--no-mdl] [--no-raise] [--table OUT.c --name NAME] [--print]\n"
                    "       c45 cv DATA [options]\n       c45 convert DATA OUT.csv|OUT.arff\n");
    return 2;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        return usage();
    }
    const char *cmd = argv[1], *data = argv[2], *table = NULL, *name = NULL;
    bool print = false;
    c45_params_t p;
    c45_params_default(&p);
    if (strcmp(cmd, "convert") == 0 && argc != 4) {
        return usage();
    }
    for (int i = 3; strcmp(cmd, "convert") != 0 && i < argc; i++) {
        if (strcmp(argv[i], "--m") == 0 && i + 1 < argc) {
            p.min_cases = (uint32_t)strtoul(argv[++i], NULL, 10);
        } else if (strcmp(argv[i], "--cf") == 0 && i + 1 < argc) {
            p.cf = strtod(argv[++i], NULL);
        } else if (strcmp(argv[i], "--no-prune") == 0) {
            p.prune = false;
        } else if (strcmp(argv[i], "--mdl") == 0) {
            p.mdl_penalty = true; /* the default since Release 8 became it; kept for scripts */
        } else if (strcmp(argv[i], "--no-raise") == 0) {
            p.subtree_raising = false;
        } else if (strcmp(argv[i], "--no-mdl") == 0) {
            p.mdl_penalty = false;
        } else if (strcmp(argv[i], "--book") == 0) {
            c45_params_book(&p); /* Release 5 as in the 1993 book; options after it still apply */
        } else if (strcmp(argv[i], "--table") == 0 && i + 1 < argc) {
            table = argv[++i];
        } else if (strcmp(argv[i], "--name") == 0 && i + 1 < argc) {
            name = argv[++i];
        } else if (strcmp(argv[i], "--print") == 0) {
            print = true;
        } else {
            return usage();
        }
    }
    FILE *f = fopen(data, "r");
    c45_data_t d;
    if (f == NULL || !c45_read(&d, f)) {
        fprintf(stderr, "c45: cannot read %s\n", data);
        return 1;
    }
    fclose(f);
    if (strcmp(cmd, "convert") == 0) {
        const char *o = argv[3];
        size_t n = strlen(o);
        FILE *g = fopen(o, "w");
        bool ok = g && (n > 5 && strcmp(o + n - 5, ".arff") == 0 ? c45_write_arff(&d, "data", g) : c45_write_csv(&d, g));
        if (g) {
            fclose(g);
        }
        c45_data_free(&d);
        return ok ? 0 : 1;
    }
    if (strcmp(cmd, "cv") == 0) {
        uint32_t conf[C45_MAX_CLASSES][C45_MAX_CLASSES];
        size_t folds = c45_cv_segments(&d, &p, conf);
        uint32_t ok = 0, all = 0;
        printf("%zu folds; rows true class, columns predicted\n", folds);
        for (size_t a = 0; a < d.n_classes; a++) {
            printf("%10s", d.class_names[a]);
            for (size_t b = 0; b < d.n_classes; b++) {
                printf(" %6u", conf[a][b]);
                all += conf[a][b];
            }
            ok += conf[a][a];
            printf("\n");
        }
        printf("correct %.1f%%\n", all ? 100.0 * ok / all : 0.0);
        c45_data_free(&d);
        return 0;
    }
    if (strcmp(cmd, "train") != 0) {
        return usage();
    }
    c45_tree_t t;
    if (!c45_train(&t, &d, NULL, 0, &p)) {
        fprintf(stderr, "c45: out of memory\n");
        return 1;
    }
    uint32_t ok = 0;
    for (size_t i = 0; i < d.n_rows; i++) {
        ok += c45_classify(&t, &d.x[i * d.n_feat]) == d.y[i];
    }
    printf("c45: %zu rows, %zu nodes, %zu leaves, training accuracy %.1f%%\n", d.n_rows, c45_tree_size(&t),
           c45_tree_leaves(&t), 100.0 * ok / (double)(d.n_rows ? d.n_rows : 1));
    if (print) {
        c45_print(&t, &d, stdout);
    }
    int rc = 0;
    if (table != NULL) {
        char note[512];
        const bool r8 = p.mdl_penalty && p.min_split_frac > 0.0 && p.collapse && p.subtree_raising;
        snprintf(note, sizeof note, "From %s: %zu rows, C4.5 %s, -m %u, CF %.2f%s.", data, d.n_rows,
                 r8 ? "Release 8" : "Release 5 / modified", p.min_cases, p.cf, p.prune ? "" : ", unpruned");
        FILE *g = fopen(table, "w");
        if (g == NULL || !c45_write_table_c(&t, &d, name ? name : "tree", note, g)) {
            fprintf(stderr, "c45: cannot write %s (tree too large or unwritable)\n", table);
            rc = 1;
        }
        if (g) {
            fclose(g);
        }
    }
    c45_tree_free(&t);
    c45_data_free(&d);
    return rc;
}
