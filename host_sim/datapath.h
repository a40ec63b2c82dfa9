/*
 * datapath.h - where the simulator finds the files it ships with (the colour table, the class
 * colours, the gait, the scenarios), wherever it is started from.
 *
 * Places, in this order (the first that holds the file wins):
 *   1. $CMPACK_DATA (when set): a folder laid out as the installed one below;
 *   2. beside the binary in the build tree: <binary's folder>/SIM_ROOT_FROM_BIN, the repository
 *      (host_sim.mk bakes in the relative path from build/host/bin to the source tree), with
 *      data/ and host_sim/scenarios/;
 *   3. after `make install PREFIX=P`: <binary's folder>/../share/cmpack04 (P/share/cmpack04),
 *      with the data files at its top and scenarios/;
 *   4. the working directory, as a repository root (data/, host_sim/scenarios/).
 * The binary's folder comes from /proc/self/exe, so a symbolic link to the binary works too.
 */
#ifndef HOST_SIM_DATAPATH_H
#define HOST_SIM_DATAPATH_H

#include <stddef.h>

typedef enum {
    SIM_FILE_DATA = 0, /* a file under data/: "tables/default.cmvt", "colors.txt" */
    SIM_FILE_SCENARIO, /* a scenario by file name: "default.yaml", "train.yaml" */
} sim_file_kind_t;

/* The first place holding `name` (a readable regular file): 0 with its path in out, or -1
 * with every path tried and why it failed ("PATH (No such file or directory); ...") in tried.
 * tried may be NULL. */
int sim_find_file(sim_file_kind_t kind, const char *name, char *out, size_t out_len, char *tried, size_t tried_len);

#endif /* HOST_SIM_DATAPATH_H */
