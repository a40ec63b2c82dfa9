/* datapath.c - the files the simulator ships with, found from wherever it runs; see datapath.h. */
#define _POSIX_C_SOURCE 200809L
#include "datapath.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* The repository seen from the binary's folder in the build tree (host_sim.mk passes the real
 * one for its BUILD; this is the one for the default build/host/bin). */
#ifndef SIM_ROOT_FROM_BIN
#define SIM_ROOT_FROM_BIN "../../.."
#endif

#define DATAPATH_MAX 4096

/* The folder of the running binary, without a trailing '/'; "" when unknown. */
static void exe_dir(char *out, size_t len)
{
    char buf[DATAPATH_MAX];
    const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    out[0] = '\0';
    if (n <= 0) {
        return;
    }
    buf[n] = '\0';
    char *slash = strrchr(buf, '/');
    if (slash != NULL) {
        *slash = '\0';
        snprintf(out, len, "%s", buf);
    }
}

/* dir joined with the relative path rel, its "." and ".." taken lexically (dir is the binary's
 * real folder, so the result names the place even when it does not exist). */
static void join(const char *dir, const char *rel, char *out, size_t len)
{
    snprintf(out, len, "%s", dir);
    const char *p = rel;
    while (*p != '\0') {
        const char *end = strchr(p, '/');
        const size_t n = end != NULL ? (size_t)(end - p) : strlen(p);
        if (n == 2 && p[0] == '.' && p[1] == '.') {
            char *slash = strrchr(out, '/');
            if (slash != NULL && slash != out) {
                *slash = '\0';
            } else {
                snprintf(out, len, "/");
            }
        } else if (n > 0 && !(n == 1 && p[0] == '.')) {
            const size_t used = strlen(out);
            snprintf(out + used, len - used, "%s%.*s", used > 0 && out[used - 1] == '/' ? "" : "/", (int)n, p);
        }
        if (end == NULL) {
            break;
        }
        p = end + 1;
    }
}

/* Tries root/sub/name: 1 when it is a readable regular file (its path in out), else 0 with
 * the attempt appended to tried. */
static int try_path(const char *root, const char *sub, const char *name, char *out, size_t out_len, char *tried,
                    size_t tried_len)
{
    char path[DATAPATH_MAX];
    const int n = snprintf(path, sizeof path, "%s/%s%s%s", root, sub, sub[0] != '\0' ? "/" : "", name);
    struct stat st;
    const char *why = NULL;
    if (n < 0 || (size_t)n >= sizeof path) {
        why = "path too long";
    } else if (stat(path, &st) != 0) {
        why = strerror(errno);
    } else if (!S_ISREG(st.st_mode)) {
        why = "not a regular file";
    } else if (access(path, R_OK) != 0) {
        why = strerror(errno);
    }
    if (why == NULL) {
        snprintf(out, out_len, "%s", path);
        return 1;
    }
    if (tried != NULL) {
        const size_t used = strlen(tried);
        snprintf(tried + used, tried_len - used, "%s%s (%s)", used > 0 ? "; " : "", path, why);
    }
    return 0;
}

int sim_find_file(sim_file_kind_t kind, const char *name, char *out, size_t out_len, char *tried, size_t tried_len)
{
    if (tried != NULL && tried_len > 0) {
        tried[0] = '\0';
    }
    /* Each place: its root folder, and where data files and scenarios lie under it. */
    char bin[DATAPATH_MAX], repo[DATAPATH_MAX], share[DATAPATH_MAX], cwd[DATAPATH_MAX];
    exe_dir(bin, sizeof bin);
    join(bin, SIM_ROOT_FROM_BIN, repo, sizeof repo);
    join(bin, "../share/cmpack04", share, sizeof share);
    if (getcwd(cwd, sizeof cwd) == NULL) {
        snprintf(cwd, sizeof cwd, ".");
    }
    const char *env = getenv("CMPACK_DATA");
    const struct {
        const char *root, *data, *scenarios;
    } places[] = {
        {env != NULL && env[0] != '\0' ? env : NULL, "", "scenarios"},
        {bin[0] != '\0' ? repo : NULL, "data", "host_sim/scenarios"},
        {bin[0] != '\0' ? share : NULL, "", "scenarios"},
        {cwd, "data", "host_sim/scenarios"},
    };
    for (size_t i = 0; i < sizeof places / sizeof places[0]; i++) {
        if (places[i].root == NULL) {
            continue;
        }
        const char *sub = kind == SIM_FILE_SCENARIO ? places[i].scenarios : places[i].data;
        if (try_path(places[i].root, sub, name, out, out_len, tried, tried_len)) {
            return 0;
        }
    }
    return -1;
}
