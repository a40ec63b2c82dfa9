/*
 * tool_out.h - opening the report a check tool writes into its --out folder (loccheck,
 * stategame, visioncheck), so the path, the mode and the message are the same in every tool.
 *
 * Header-only: the tools share no library file that would be its natural home, and a folder of
 * tools/ holding no .c file adds nothing to libtools or to the tool programs (see the Makefile).
 */
#ifndef CMPACK_TOOL_OUT_H
#define CMPACK_TOOL_OUT_H

#include <stddef.h>
#include <stdio.h>

/* Opens DIR/NAME for writing. `path` gets the joined name either way: the tools print it when
 * they are done. On failure says "TOOL: cannot write PATH" on stderr and returns NULL. */
static inline FILE *tool_open_out(const char *tool, const char *dir, const char *name, char *path,
                                  size_t path_size)
{
    snprintf(path, path_size, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        fprintf(stderr, "%s: cannot write %s\n", tool, path);
    }
    return f;
}

#endif /* CMPACK_TOOL_OUT_H */
