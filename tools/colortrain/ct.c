/*
 * ct.c - colour file, geometric-decay trainer, table file and TMAP (see ct.h).
 */
#include "ct.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------- colour file */

bool ct_colors_parse(const char *text, ct_colors_t *out, char *err, size_t err_len)
{
    ct_colors_t c;
    memset(&c, 0, sizeof c);
    bool seen[SEG_MAX_CLASSES] = {false};
    int line_no = 0;
    const char *p = text;
    while (p != NULL && *p != '\0') {
        line_no++;
        const char *nl = strchr(p, '\n');
        size_t n = nl != NULL ? (size_t)(nl - p) : strlen(p);
        char line[512];
        if (n >= sizeof line) {
            snprintf(err, err_len, "line %d: too long", line_no);
            return false;
        }
        memcpy(line, p, n);
        line[n] = '\0';
        p = nl != NULL ? nl + 1 : NULL;
        char *hash = strchr(line, '#');
        if (hash != NULL) {
            *hash = '\0';
        }
        char *s = line;
        while (*s == ' ' || *s == '\t' || *s == '\r') {
            s++;
        }
        if (*s == '\0') {
            continue;
        }
        int id, r, g, b, min_area, used = 0;
        char name[64];
        double merge, weight = 1.0, conf = 0.5;
        int k = sscanf(s, "%d (%d %d %d) \"%63[^\"]\" %d %lf%n", &id, &r, &g, &b, name, &min_area, &merge, &used);
        if (k != 7) {
            snprintf(err, err_len, "line %d: expected id (r g b) \"name\" min_area merge", line_no);
            return false;
        }
        double extra[2];
        int m = sscanf(s + used, "%lf %lf", &extra[0], &extra[1]);
        if (m >= 1) {
            weight = extra[0];
        }
        if (m >= 2) {
            conf = extra[1];
        }
        if (id < 0 || id >= SEG_MAX_CLASSES || seen[id] || r < 0 || r > 255 || g < 0 || g > 255 || b < 0 || b > 255 ||
            strlen(name) >= SEG_NAME_LEN || !(weight >= 0.0) || !(conf >= 0.0 && conf <= 1.0)) {
            snprintf(err, err_len, "line %d: bad or duplicate value", line_no);
            return false;
        }
        seen[id] = true;
        ct_color_t *e = &c.colors[id];
        e->id = (uint8_t)id;
        e->r = (uint8_t)r;
        e->g = (uint8_t)g;
        e->b = (uint8_t)b;
        memcpy(e->name, name, strlen(name) + 1u);
        e->min_area = min_area;
        e->merge = merge;
        e->weight = weight;
        e->confidence = conf;
        if ((size_t)id + 1u > c.count) {
            c.count = (size_t)id + 1u;
        }
    }
    for (size_t i = 0; i < c.count; i++) {
        if (!seen[i]) {
            snprintf(err, err_len, "class id %zu missing", i);
            return false;
        }
    }
    if (c.count == 0u) {
        snprintf(err, err_len, "no classes");
        return false;
    }
    *out = c;
    return true;
}

size_t ct_colors_format(const ct_colors_t *c, char *buf, size_t cap)
{
    size_t n = 0;
    int k = snprintf(buf, cap, "# id (r g b) \"name\" min_area merge example_weight confidence\n");
    if (k < 0 || (size_t)k >= cap) {
        return 0;
    }
    n = (size_t)k;
    for (size_t i = 0; i < c->count; i++) {
        const ct_color_t *e = &c->colors[i];
        k = snprintf(buf + n, cap - n, "%u (%u %u %u) \"%s\" %d %g %g %g\n", (unsigned)e->id, (unsigned)e->r,
                     (unsigned)e->g, (unsigned)e->b, e->name, e->min_area, e->merge, e->weight, e->confidence);
        if (k < 0 || (size_t)k >= cap - n) {
            return 0;
        }
        n += (size_t)k;
    }
    return n;
}

/* ---------------------------------------------------------------- trainer */

bool ct_trainer_init(ct_trainer_t *t, size_t classes)
{
    t->classes = classes;
    t->w = classes > 0u && classes <= SEG_MAX_CLASSES ? calloc(classes * CT_CELLS, sizeof(double)) : NULL;
    return t->w != NULL;
}

void ct_trainer_free(ct_trainer_t *t)
{
    free(t->w);
    t->w = NULL;
}

void ct_trainer_add(ct_trainer_t *t, uint8_t y, uint8_t u, uint8_t v, uint8_t cls, double weight)
{
    if (cls < t->classes) {
        t->w[(size_t)cls * CT_CELLS + seg_index(y, u, v)] += weight;
    }
}

void ct_trainer_add_image(ct_trainer_t *t, const ct_colors_t *colors, const uint8_t *y, const uint8_t *u,
                          const uint8_t *v, const uint8_t *labels, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        uint8_t c = labels[i];
        if (c < t->classes && c < colors->count) {
            ct_trainer_add(t, y[i], u[i], v[i], c, colors->colors[c].weight);
        }
    }
}

/* One axis: n cells `stride` apart starting at f. g = forward + backward - f. */
static void ct_sweep_line(double *f, size_t n, size_t stride, double *tmp)
{
    /* cppcheck-suppress variableScope ; false report: a carries the sum from one cell to the next */
    double a = 0.0;
    for (size_t i = 0; i < n; i++) {
        a = f[i * stride] + 0.5 * a;
        tmp[i] = a;
    }
    /* cppcheck-suppress variableScope ; false report: b carries the sum from one cell to the next */
    double b = 0.0;
    for (size_t i = n; i-- > 0u;) {
        double fi = f[i * stride];
        b = fi + 0.5 * b;
        f[i * stride] = tmp[i] + b - fi;
    }
}

void ct_trainer_spread(ct_trainer_t *t)
{
    double tmp[64];
    for (size_t c = 0; c < t->classes; c++) {
        double *w = t->w + c * CT_CELLS;
        for (size_t y = 0; y < CT_NY; y++) {
            for (size_t u = 0; u < CT_NU; u++) {
                ct_sweep_line(w + (y * CT_NU + u) * CT_NV, CT_NV, 1, tmp); /* along V */
            }
            for (size_t v = 0; v < CT_NV; v++) {
                ct_sweep_line(w + y * CT_NU * CT_NV + v, CT_NU, CT_NV, tmp); /* along U */
            }
        }
        for (size_t uv = 0; uv < (size_t)CT_NU * CT_NV; uv++) {
            ct_sweep_line(w + uv, CT_NY, (size_t)CT_NU * CT_NV, tmp); /* along Y */
        }
    }
}

void ct_trainer_label(const ct_trainer_t *t, const ct_colors_t *colors, uint8_t *cells)
{
    for (size_t x = 0; x < CT_CELLS; x++) {
        double total = 0.0;
        for (size_t c = 0; c < t->classes; c++) {
            total += t->w[c * CT_CELLS + x];
        }
        /* Every class whose share exceeds its threshold qualifies (report 2.1); with
         * thresholds below 0.5 several may, and the largest share wins (lowest id on ties). */
        uint8_t label = SEG_UNKNOWN;
        double best = 0.0;
        for (size_t c = 0; c < t->classes && c < colors->count && total > 0.0; c++) {
            double w = t->w[c * CT_CELLS + x];
            if (w / total > colors->colors[c].confidence && w > best) {
                best = w;
                label = (uint8_t)c;
            }
        }
        cells[x] = label;
    }
}

/* ---------------------------------------------------------------- table file */

static void ct_put_u32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
}

size_t ct_table_write(const ct_colors_t *colors, const uint8_t *cells, uint8_t *buf, size_t cap)
{
    size_t n = colors->count;
    size_t total = SEG_FILE_BYTES(n);
    if (n == 0u || n > SEG_MAX_CLASSES || cap < total) {
        return 0;
    }
    memset(buf, 0, total);
    memcpy(buf, "CMVT", 4);
    buf[4] = (uint8_t)SEG_FILE_VERSION;
    buf[5] = 0;
    buf[6] = SEG_Y_BITS;
    buf[7] = SEG_U_BITS;
    buf[8] = SEG_V_BITS;
    buf[9] = (uint8_t)n;
    for (size_t c = 0; c < n; c++) {
        memcpy(buf + SEG_FILE_HEADER_BYTES + SEG_NAME_LEN * c, colors->colors[c].name, strlen(colors->colors[c].name));
    }
    memcpy(buf + SEG_FILE_HEADER_BYTES + SEG_NAME_LEN * n, cells, CT_CELLS);
    ct_put_u32(buf + total - 4u, seg_crc32(0u, buf, total - 4u));
    return total;
}

/* ---------------------------------------------------------------- TMAP */

/* One line as fgets(buf, 256) sees it: up to and including '\n', at most 255 bytes. */
static size_t ct_line(const uint8_t *b, size_t len, size_t at, char *out)
{
    size_t n = 0;
    while (at + n < len && n < 255u) {
        out[n] = (char)b[at + n];
        n++;
        if (out[n - 1u] == '\n') {
            break;
        }
    }
    out[n] = '\0';
    return n;
}

bool ct_tmap_parse(const uint8_t *bytes, size_t len, uint8_t *cells, ct_tmap_kind_t *kind)
{
    char line[256];
    size_t at = 0, n;
    if ((n = ct_line(bytes, len, at, line)) == 0u) {
        return false;
    }
    at += n;
    line[4] = '\0'; /* Tekkotsu compares the first four characters only */
    if (strcmp(line, "TMAP") != 0) {
        return false;
    }
    if ((n = ct_line(bytes, len, at, line)) == 0u) {
        return false;
    }
    at += n;
    bool swap;
    if (strcmp(line, "YUV8\n") == 0) {
        swap = true;
    } else if (strcmp(line, "YUV'8\n") == 0) {
        swap = false;
    } else {
        return false;
    }
    if ((n = ct_line(bytes, len, at, line)) == 0u) {
        return false;
    }
    at += n;
    int d[3] = {0, 0, 0};
    if (sscanf(line, "%d %d %d", &d[0], &d[1], &d[2]) < 1) {
        /* Tekkotsu ignores the sscanf count; unread sizes stay 0 and then mismatch */
    }
    /* YUV8 lists Y V U; ours is 16 x 64 x 64, so both orders read 16 64 64. */
    if (d[0] != CT_NY || d[1] != (swap ? CT_NV : CT_NU) || d[2] != (swap ? CT_NU : CT_NV)) {
        return false;
    }
    if (len - at < (size_t)CT_CELLS) {
        return false;
    }
    const uint8_t *src = bytes + at;
    if (!swap) {
        memcpy(cells, src, CT_CELLS);
    } else {
        /* File order per Y: V outer, U fastest; cell (y, u, v) at y*NU*NV + u*NV + v. */
        size_t k = 0;
        for (size_t y = 0; y < CT_NY; y++) {
            for (size_t v = 0; v < CT_NV; v++) {
                for (size_t u = 0; u < CT_NU; u++) {
                    cells[(y * CT_NU + u) * CT_NV + v] = src[k++];
                }
            }
        }
    }
    if (kind != NULL) {
        *kind = swap ? CT_TMAP_YUV8 : CT_TMAP_YUVP8;
    }
    return true;
}

size_t ct_tmap_write(const uint8_t *cells, ct_tmap_kind_t kind, uint8_t *buf, size_t cap)
{
    const char *hdr = kind == CT_TMAP_YUV8 ? "TMAP\nYUV8\n16 64 64\n" : "TMAP\nYUV'8\n16 64 64\n";
    size_t h = strlen(hdr);
    if (cap < h + CT_CELLS) {
        return 0;
    }
    memcpy(buf, hdr, h);
    uint8_t *dst = buf + h;
    if (kind != CT_TMAP_YUV8) {
        memcpy(dst, cells, CT_CELLS);
    } else {
        size_t k = 0;
        for (size_t y = 0; y < CT_NY; y++) {
            for (size_t v = 0; v < CT_NV; v++) {
                for (size_t u = 0; u < CT_NU; u++) {
                    dst[k++] = cells[(y * CT_NU + u) * CT_NV + v];
                }
            }
        }
    }
    return h + CT_CELLS;
}

size_t ct_tmap_to_classes(uint8_t *cells, size_t classes, uint8_t default_id)
{
    size_t n = 0;
    for (size_t i = 0; i < CT_CELLS; i++) {
        if (cells[i] >= classes) {
            cells[i] = default_id;
            n++;
        }
    }
    return n;
}
