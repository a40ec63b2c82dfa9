/*
 * pgm.c - PGM example pairs (see pgm.h). Portable C11 + stdio.
 */
#include "pgm.h"

#include "afile.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static bool pgm_skip_space(const uint8_t *b, size_t len, size_t *i)
{
    while (*i < len) {
        if (b[*i] == '#') {
            while (*i < len && b[*i] != '\n') {
                (*i)++;
            }
        } else if (b[*i] == ' ' || b[*i] == '\t' || b[*i] == '\n' || b[*i] == '\r') {
            (*i)++;
        } else {
            return true;
        }
    }
    return false;
}

static bool pgm_number(const uint8_t *b, size_t len, size_t *i, unsigned *out)
{
    if (!pgm_skip_space(b, len, i) || b[*i] < '0' || b[*i] > '9') {
        return false;
    }
    unsigned v = 0;
    while (*i < len && b[*i] >= '0' && b[*i] <= '9') {
        v = v * 10u + (unsigned)(b[*i] - '0');
        if (v > 1000000u) {
            return false;
        }
        (*i)++;
    }
    *out = v;
    return true;
}

bool pgm_parse(const uint8_t *bytes, size_t len, uint16_t *w, uint16_t *h, const uint8_t **pixels)
{
    if (bytes == NULL || len < 3 || bytes[0] != 'P' || bytes[1] != '5') {
        return false;
    }
    size_t i = 2;
    unsigned ww, hh, maxval;
    if (!pgm_number(bytes, len, &i, &ww) || !pgm_number(bytes, len, &i, &hh) || !pgm_number(bytes, len, &i, &maxval)) {
        return false;
    }
    if (maxval != 255u || ww == 0u || hh == 0u || ww > PGM_MAX_DIM || hh > 3u * PGM_MAX_DIM) {
        return false;
    }
    if (i >= len) { /* exactly one whitespace byte after maxval */
        return false;
    }
    i++;
    if (len - i < (size_t)ww * hh) {
        return false;
    }
    *w = (uint16_t)ww;
    *h = (uint16_t)hh;
    *pixels = bytes + i;
    return true;
}

uint8_t *pgm_read_file(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        return NULL;
    }
    size_t cap = 1u << 16, n = 0;
    uint8_t *buf = calloc(cap, 1); /* zeroed: scan-build does not see fread fill it */
    while (buf != NULL) {
        size_t got = fread(buf + n, 1, cap - n, f);
        n += got;
        if (n < cap) {
            break;
        }
        uint8_t *nb = realloc(buf, cap * 2u);
        if (nb == NULL) {
            free(buf);
            buf = NULL;
            break;
        }
        buf = nb;
        cap *= 2u;
    }
    bool err = ferror(f) != 0;
    fclose(f);
    if (err) {
        free(buf);
        return NULL;
    }
    *len = n;
    return buf;
}

static bool pgm_write_file(const char *path, uint16_t w, uint32_t h, const uint8_t *const *rows, size_t nrows)
{
    afile_t f;
    char err[AFILE_PATH_MAX + 128];
    if (afile_open(&f, path, err, sizeof err) != 0) {
        return false;
    }
    bool ok = fprintf(f.fp, "P5\n%u %u\n255\n", (unsigned)w, (unsigned)h) > 0;
    for (size_t r = 0; ok && r < nrows; r++) {
        ok = fwrite(rows[r], 1, w, f.fp) == w;
    }
    if (!ok) {
        afile_abort(&f);
        return false;
    }
    return afile_commit(&f, err, sizeof err) == 0;
}

bool pgm_write_yuv_example(const char *name, uint16_t w, uint16_t h, const uint8_t *y, const uint8_t *u,
                           const uint8_t *v, uint16_t stride, const uint8_t *labels)
{
    if (name == NULL || y == NULL || u == NULL || v == NULL || labels == NULL || w == 0u || h == 0u || stride < w ||
        strlen(name) > 4000u) {
        return false;
    }
    const uint8_t **rows = malloc(sizeof *rows * 3u * h);
    if (rows == NULL) {
        return false;
    }
    char path[4096 + 16];
    for (uint32_t r = 0; r < h; r++) {
        rows[r] = y + (size_t)r * stride;
        rows[h + r] = u + (size_t)r * stride;
        rows[2u * h + r] = v + (size_t)r * stride;
    }
    snprintf(path, sizeof path, "%s_yuv.pgm", name);
    bool ok = pgm_write_file(path, w, 3u * h, rows, 3u * (size_t)h);
    for (uint32_t r = 0; r < h; r++) {
        rows[r] = labels + (size_t)r * w;
    }
    snprintf(path, sizeof path, "%s_label.pgm", name);
    ok = ok && pgm_write_file(path, w, h, rows, h);
    free(rows);
    return ok;
}

bool pgm_read_yuv_example(const char *name, pgm_example_t *ex)
{
    if (name == NULL || ex == NULL || strlen(name) > 4000u) {
        return false;
    }
    memset(ex, 0, sizeof *ex);
    char path[4096 + 16];
    size_t ylen = 0, llen = 0;
    snprintf(path, sizeof path, "%s_yuv.pgm", name);
    uint8_t *yb = pgm_read_file(path, &ylen);
    snprintf(path, sizeof path, "%s_label.pgm", name);
    uint8_t *lb = pgm_read_file(path, &llen);
    uint16_t yw, yh, lw, lh;
    const uint8_t *yp, *lp;
    bool ok = yb != NULL && lb != NULL && pgm_parse(yb, ylen, &yw, &yh, &yp) && pgm_parse(lb, llen, &lw, &lh, &lp) &&
              yw == lw && yh == 3u * lh;
    if (ok) {
        size_t n = (size_t)lw * lh;
        uint8_t *mem = malloc(4u * n);
        ok = mem != NULL;
        if (ok) {
            ex->width = lw;
            ex->height = lh;
            ex->y = mem;
            ex->u = mem + n;
            ex->v = mem + 2u * n;
            ex->label = mem + 3u * n;
            memcpy(mem, yp, 3u * n);
            memcpy(ex->label, lp, n);
        }
        /* cppcheck-suppress memleak ; false report: mem is ex->y, freed by pgm_example_free */
    }
    free(yb);
    free(lb);
    return ok;
}

void pgm_example_free(pgm_example_t *ex)
{
    if (ex != NULL) {
        free(ex->y);
        memset(ex, 0, sizeof *ex);
    }
}
