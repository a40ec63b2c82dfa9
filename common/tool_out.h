/*
 * tool_out.h - the command-line pieces the tools and the walk lab share: --help, numbers from
 * the user (checked for finiteness and range before any conversion), and opening the report a
 * check tool writes into its --out folder (loccheck, stategame, visioncheck), so the path, the
 * mode and the message are the same in every tool.
 *
 * Header-only (its file writing is afile.c's, in libcommon); tool_out_png exists where cairo.h
 * was included first.
 */
#ifndef CMPACK_TOOL_OUT_H
#define CMPACK_TOOL_OUT_H

#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afile.h"

/* 1 (having printed usage on stdout) when any argument is --help or -h. */
static inline int tool_help(int argc, char **argv, const char *usage)
{
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            fputs(usage, stdout);
            return 1;
        }
    }
    return 0;
}

/* A number: the whole text, finite, in [lo, hi]; whole_only refuses a fraction. 0, or -1
 * having said "TOOL: OPT 'TEXT' ..." on stderr. */
static inline int tool_num(const char *tool, const char *opt, const char *text, double lo, double hi, int whole_only,
                           double *out)
{
    char *end;
    errno = 0;
    const double v = strtod(text, &end);
    if (end == text || *end != '\0' || errno == ERANGE || !isfinite(v) || !(v >= lo && v <= hi) ||
        (whole_only && v != floor(v))) {
        fprintf(stderr, "%s: %s '%s' is not a %s in [%g, %g]\n", tool, opt, text,
                whole_only ? "whole number" : "number", lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

/* Opens DIR/NAME for a whole-or-nothing write (afile.h): write to the returned stream, then
 * tool_out_close. NULL, having said "TOOL: cannot write PATH: reason" on stderr. */
static inline FILE *tool_out_open(const char *tool, const char *dir, const char *name, afile_t *f)
{
    char path[AFILE_PATH_MAX], err[AFILE_PATH_MAX + 128];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    if (afile_open(f, path, err, sizeof err) != 0) {
        fprintf(stderr, "%s: cannot write %s\n", tool, err);
        return NULL;
    }
    return f->fp;
}

/* Checks every write and puts the file in place: 0, or -1 having said which file and why
 * (nothing is left at the path then). */
static inline int tool_out_close(const char *tool, afile_t *f)
{
    char err[AFILE_PATH_MAX + 128];
    if (afile_commit(f, err, sizeof err) != 0) {
        fprintf(stderr, "%s: cannot write %s\n", tool, err);
        return -1;
    }
    return 0;
}

#ifdef CAIRO_H
static inline cairo_status_t tool_png_chunk(void *closure, const unsigned char *data, unsigned int len)
{
    return fwrite(data, 1, len, (FILE *)closure) == len ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

/* A cairo surface as PATH, whole or not at all: 0, or -1 having said why. */
static inline int tool_out_png(const char *tool, cairo_surface_t *surf, const char *path)
{
    char err[AFILE_PATH_MAX + 128];
    afile_t f;
    if (afile_open(&f, path, err, sizeof err) != 0) {
        fprintf(stderr, "%s: cannot write %s\n", tool, err);
        return -1;
    }
    const cairo_status_t st = cairo_surface_write_to_png_stream(surf, tool_png_chunk, f.fp);
    if (st != CAIRO_STATUS_SUCCESS) {
        const int e = ferror(f.fp) ? errno : 0;
        afile_abort(&f);
        fprintf(stderr, "%s: cannot write %s: %s\n", tool, path, e != 0 ? strerror(e) : cairo_status_to_string(st));
        return -1;
    }
    return tool_out_close(tool, &f);
}
#endif

#endif /* CMPACK_TOOL_OUT_H */
