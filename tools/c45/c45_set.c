/* c45_set.c - a data set as the three files other tools read (c45.h), each whole or not at all. */
#include "c45_set.h"

#include <string.h>

#include "tool_out.h"

typedef enum { SET_CSV, SET_ARFF, SET_FOLDS } set_file_t;

static bool write_one(const c45_data_t *d, const char *tool, const char *dir, const char *name, set_file_t kind,
                      const char *relation)
{
    static const char *const ext[] = {".csv", ".arff", ".folds.csv"};
    char file[256];
    snprintf(file, sizeof file, "%s%s", name, ext[kind]);
    afile_t af;
    FILE *f = tool_out_open(tool, dir, file, &af);
    if (f == NULL) {
        return false;
    }
    bool ok = kind == SET_CSV ? c45_write_csv(d, f)
                              : (kind == SET_ARFF ? c45_write_arff(d, relation, f) : c45_write_folds(d, f));
    if (!ok) {
        /* out of memory for the row order: nothing written, the file is dropped */
        afile_abort(&af);
        fprintf(stderr, "%s: cannot write %s/%s: out of memory\n", tool, dir, file);
        return false;
    }
    return tool_out_close(tool, &af) == 0; /* checks every write */
}

bool c45_write_set(const c45_data_t *d, const char *tool, const char *dir, const char *name, const char *relation)
{
    return write_one(d, tool, dir, name, SET_CSV, relation) && write_one(d, tool, dir, name, SET_ARFF, relation) &&
           write_one(d, tool, dir, name, SET_FOLDS, relation);
}
