/* klib.c - the kick library: built-in defaults, the file reader and writer; see klib.h. */
#include "motion/klib.h"

#include <string.h>

#include "fix/fix.h"
#include "vision/seg.h" /* seg_crc32: the one CRC-32 of the firmware's data files */

/* Arrays, not pointers to literals: every name is read by index within its array's bounds. */
static const char klib_hal_names[HAL_KICK_COUNT][KLIB_NAME_MAX] = {
    "", "forward", "head_right", "head_left", "hard_head_right", "hard_head_left",
};

const char *klib_kick_name(hal_kick_t kick)
{
    return kick > HAL_KICK_NONE && kick < HAL_KICK_COUNT ? klib_hal_names[kick] : NULL;
}

static void klib_set(klib_entry_t *e, hal_kick_t kick, int32_t angle_cdeg, int32_t angle_sd, int32_t dist_mm,
                     int32_t dist_sd)
{
    memset(e, 0, sizeof *e);
    const char *n = klib_hal_names[kick];
    size_t i = 0;
    for (; i < KLIB_NAME_MAX - 1 && n[i] != '\0'; i++) {
        e->name[i] = n[i];
    }
    e->kick = kick;
    e->angle_right_cdeg = angle_cdeg;
    e->angle_sd_cdeg = angle_sd;
    e->dist_mm = dist_mm;
    e->dist_sd_mm = dist_sd;
}

void klib_defaults(klib_t *lib)
{
    /* Report Fig. 4(b): the means; its text gives no spreads, Fig. 4(a) shows about +-10 deg. */
    memset(lib, 0, sizeof *lib);
    klib_set(&lib->kicks[0], HAL_KICK_FORWARD, 210, 800, 2200, 330);
    klib_set(&lib->kicks[1], HAL_KICK_HEAD_RIGHT, 7260, 1000, 1640, 250);
    klib_set(&lib->kicks[2], HAL_KICK_HEAD_LEFT, -7040, 1000, 1640, 250);
    klib_set(&lib->kicks[3], HAL_KICK_HARD_HEAD_RIGHT, 7260, 1000, 3070, 460);
    klib_set(&lib->kicks[4], HAL_KICK_HARD_HEAD_LEFT, -7040, 1000, 3070, 460);
    lib->count = 5;
}

const klib_entry_t *klib_find(const klib_t *lib, hal_kick_t kick)
{
    for (uint32_t i = 0; lib != NULL && i < lib->count && i < KLIB_MAX_KICKS; i++) {
        if (lib->kicks[i].kick == kick && kick != HAL_KICK_NONE) {
            return &lib->kicks[i];
        }
    }
    return NULL;
}

int32_t klib_angle_bam(const klib_entry_t *e)
{
    /* Centidegrees to the right -> bam counter-clockwise, rounded half away from zero. */
    const int64_t num = -(int64_t)e->angle_right_cdeg * 65536;
    return (int32_t)(num >= 0 ? (num + 18000) / 36000 : -((-num + 18000) / 36000));
}

/* ---------------------------------------------------------------- reader */

typedef struct {
    const uint8_t *p, *end; /* the current line's fields: p..end */
} klib_line_t;

static bool klib_word(klib_line_t *l, const uint8_t **w, size_t *n)
{
    if (l->p >= l->end) {
        return false;
    }
    const uint8_t *s = l->p;
    while (l->p < l->end && *l->p != ' ') {
        l->p++;
    }
    *w = s;
    *n = (size_t)(l->p - s);
    if (l->p < l->end) {
        l->p++; /* the one space; a second one makes an empty field */
    }
    return *n > 0;
}

/* Fields apart by single spaces: none leading, trailing or doubled. */
static bool klib_spaced(const klib_line_t *l)
{
    if (l->p < l->end && (l->p[0] == ' ' || l->end[-1] == ' ')) {
        return false;
    }
    for (const uint8_t *c = l->p; c + 1 < l->end; c++) {
        if (c[0] == ' ' && c[1] == ' ') {
            return false;
        }
    }
    return true;
}

static bool klib_is(const uint8_t *w, size_t n, const char *s)
{
    size_t i = 0;
    while (i < n && s[i] != '\0' && w[i] == (uint8_t)s[i]) {
        i++;
    }
    return i == n && s[i] == '\0';
}

/* A decimal integer in [lo, hi]: 0 ok, 1 syntax, 2 range. */
static int klib_int(klib_line_t *l, int32_t lo, int32_t hi, int32_t *out)
{
    const uint8_t *w;
    size_t n;
    if (!klib_word(l, &w, &n)) {
        return 1;
    }
    size_t i = 0;
    const bool neg = w[0] == '-';
    i += neg;
    if (i == n || n > 12) {
        return 1;
    }
    int64_t v = 0;
    for (; i < n; i++) {
        if (w[i] < '0' || w[i] > '9') {
            return 1;
        }
        v = v * 10 + (w[i] - '0');
    }
    v = neg ? -v : v;
    if (v < lo || v > hi) {
        return 2;
    }
    *out = (int32_t)v;
    return 0;
}

static bool klib_hex32(klib_line_t *l, uint32_t *out)
{
    const uint8_t *w;
    size_t n;
    if (!klib_word(l, &w, &n) || n != 8) {
        return false;
    }
    uint32_t v = 0;
    for (size_t i = 0; i < n; i++) {
        const uint8_t c = w[i];
        const uint32_t d = c >= '0' && c <= '9'   ? (uint32_t)(c - '0')
                           : c >= 'a' && c <= 'f' ? (uint32_t)(c - 'a' + 10)
                                                  : 16u;
        if (d > 15u) {
            return false;
        }
        v = v << 4 | d;
    }
    *out = v;
    return true;
}

static klib_status_t klib_kick_line(klib_t *lib, klib_line_t *l)
{
    const uint8_t *w;
    size_t n;
    if (!klib_word(l, &w, &n) || n >= KLIB_NAME_MAX) {
        return KLIB_ERR_SYNTAX;
    }
    for (size_t i = 0; i < n; i++) {
        if (!((w[i] >= 'a' && w[i] <= 'z') || (w[i] >= '0' && w[i] <= '9') || w[i] == '_')) {
            return KLIB_ERR_SYNTAX;
        }
    }
    for (uint32_t k = 0; k < lib->count; k++) {
        if (klib_is(w, n, lib->kicks[k].name)) {
            return KLIB_ERR_DUPLICATE;
        }
    }
    if (lib->count >= KLIB_MAX_KICKS) {
        return KLIB_ERR_FULL;
    }
    klib_entry_t e;
    memset(&e, 0, sizeof e);
    memcpy(e.name, w, n);
    e.kick = HAL_KICK_NONE;
    for (int k = HAL_KICK_NONE + 1; k < HAL_KICK_COUNT; k++) {
        if (klib_is(w, n, klib_hal_names[k])) {
            e.kick = (hal_kick_t)k;
        }
    }
    int32_t *const dst[6] = {&e.angle_right_cdeg, &e.angle_sd_cdeg, &e.angle_n, &e.dist_mm, &e.dist_sd_mm, &e.dist_n};
    static const int32_t lo[6] = {-18000, 0, 0, 0, 0, 0};
    static const int32_t hi[6] = {18000, 18000, KLIB_MAX_N, KLIB_MAX_DIST_MM, KLIB_MAX_DIST_MM, KLIB_MAX_N};
    for (int f = 0; f < 6; f++) {
        const int rc = klib_int(l, lo[f], hi[f], dst[f]);
        if (rc != 0) {
            return rc == 1 ? KLIB_ERR_SYNTAX : KLIB_ERR_RANGE;
        }
    }
    if (l->p != l->end) {
        return KLIB_ERR_SYNTAX; /* a seventh field */
    }
    lib->kicks[lib->count++] = e;
    return KLIB_OK;
}

/* The `end COUNT CRC` line starting at `line`; the file's CRC covers bytes[0..line). */
static klib_status_t klib_end_line(const klib_t *lib, klib_line_t *l, const uint8_t *bytes, const uint8_t *line)
{
    int32_t count;
    uint32_t crc;
    const int rc = klib_int(l, 0, KLIB_MAX_KICKS, &count);
    if (rc == 1 || !klib_hex32(l, &crc) || l->p != l->end) {
        return KLIB_ERR_SYNTAX;
    }
    if (rc == 2 || (uint32_t)count != lib->count) {
        return KLIB_ERR_TRUNCATED;
    }
    return seg_crc32(0u, bytes, (size_t)(line - bytes)) == crc ? KLIB_OK : KLIB_ERR_CRC;
}

static klib_status_t klib_check_chars(const uint8_t *bytes, size_t len, uint32_t *line)
{
    *line = 1;
    for (size_t i = 0; i < len; i++) {
        if (bytes[i] == '\n') {
            (*line)++;
        } else if (bytes[i] < 0x20 || bytes[i] > 0x7e) {
            return KLIB_ERR_CHAR;
        }
    }
    *line = 0;
    return KLIB_OK;
}

klib_result_t klib_parse(klib_t *lib, const uint8_t *bytes, size_t len)
{
    klib_result_t r = {KLIB_ERR_ARG, 0};
    if (lib == NULL || bytes == NULL || len == 0 || len > KLIB_MAX_BYTES) {
        return r;
    }
    r.status = klib_check_chars(bytes, len, &r.line);
    if (r.status != KLIB_OK) {
        return r;
    }
    klib_t tmp;
    memset(&tmp, 0, sizeof tmp);
    bool header = false, ended = false;
    const uint8_t *p = bytes, *end = bytes + len;
    for (r.line = 1; p < end; r.line++) {
        const uint8_t *nl = p;
        while (nl < end && *nl != '\n') {
            nl++;
        }
        if (nl == end) {
            r.status = KLIB_ERR_TRUNCATED; /* the last line has no '\n': cut short */
            return r;
        }
        klib_line_t l = {p, nl};
        const uint8_t *line = p;
        p = nl + 1;
        if (ended) {
            r.status = KLIB_ERR_TRAILING;
            return r;
        }
        if (l.p < l.end && *l.p == '#') {
            continue;
        }
        const uint8_t *w;
        size_t n;
        if (!klib_spaced(&l) || !klib_word(&l, &w, &n)) {
            r.status = KLIB_ERR_SYNTAX;
            return r;
        }
        if (!header) {
            int32_t ver = 0;
            const int rc = klib_is(w, n, "klib") ? klib_int(&l, 0, 1000000, &ver) : 1;
            r.status = rc != 0 || l.p != l.end ? KLIB_ERR_HEADER : (ver != KLIB_VERSION ? KLIB_ERR_VERSION : KLIB_OK);
            header = true;
        } else if (klib_is(w, n, "kick")) {
            r.status = klib_kick_line(&tmp, &l);
        } else if (klib_is(w, n, "end")) {
            r.status = klib_end_line(&tmp, &l, bytes, line);
            ended = true;
        } else {
            r.status = KLIB_ERR_SYNTAX;
        }
        if (r.status != KLIB_OK) {
            return r;
        }
    }
    r.line = 0;
    if (!header || !ended) {
        r.status = header ? KLIB_ERR_TRUNCATED : KLIB_ERR_HEADER;
        return r;
    }
    for (int k = HAL_KICK_NONE + 1; k < HAL_KICK_COUNT; k++) {
        if (klib_find(&tmp, (hal_kick_t)k) == NULL) {
            r.status = KLIB_ERR_MISSING;
            return r;
        }
    }
    *lib = tmp;
    r.status = KLIB_OK;
    return r;
}

/* ---------------------------------------------------------------- statistics */

void klib_acc_init(klib_acc_t *a) { memset(a, 0, sizeof *a); }

bool klib_acc_add(klib_acc_t *a, int32_t v)
{
    if (a->overflow || a->n >= KLIB_ACC_MAX_N || v > KLIB_ACC_MAX_ABS || v < -KLIB_ACC_MAX_ABS) {
        a->overflow = true;
        return false;
    }
    if (a->n == 0) {
        a->first = v;
    }
    const int64_t d = (int64_t)v - a->first; /* |d| <= 2^21 */
    a->n++;
    a->sum += v;
    a->sum_d += d;
    a->sum_sq += (uint64_t)(d * d);
    return true;
}

/* Round-half-away-from-zero quotient. */
static int64_t klib_div_round(int64_t num, int64_t den)
{
    return num >= 0 ? (num + den / 2) / den : -((-num + den / 2) / den);
}

bool klib_acc_result(const klib_acc_t *a, int32_t *mean, int32_t *sd)
{
    if (a->n == 0 || a->overflow) {
        return false;
    }
    *mean = (int32_t)klib_div_round(a->sum, a->n);
    *sd = 0;
    if (a->n >= 2) {
        /* sum of squared deviations = sum_sq - sum_d^2 / n, with sum_d^2 / n split as
         * sum_d * q + sum_d * r / n (q, r: quotient and remainder of sum_d / n) so no product
         * passes 2^63: |sum_d| < 2^33, |q| < 2^21, |r| < 2^12. */
        const int64_t q = a->sum_d / a->n, rem = a->sum_d % a->n;
        const int64_t ss = (int64_t)a->sum_sq - (a->sum_d * q + klib_div_round(a->sum_d * rem, a->n));
        const uint64_t var4 = (uint64_t)(ss > 0 ? ss : 0) * 4u / (uint64_t)(a->n - 1);
        *sd = (int32_t)((fix_isqrt64(var4) + 1u) / 2u);
    }
    return true;
}

/* ---------------------------------------------------------------- writer */

typedef struct {
    char *buf;
    size_t cap, len;
    bool full;
} klib_out_t;

static void klib_put(klib_out_t *o, const char *s)
{
    for (; *s != '\0'; s++) {
        if (o->len >= o->cap) {
            o->full = true;
            return;
        }
        o->buf[o->len++] = *s;
    }
}

static void klib_put_int(klib_out_t *o, int64_t v)
{
    char t[24];
    int n = 0;
    const bool neg = v < 0;
    uint64_t u = neg ? (uint64_t)(-v) : (uint64_t)v;
    do {
        t[n++] = (char)('0' + (int)(u % 10u));
        u /= 10u;
    } while (u > 0 && n < 22);
    char s[24];
    int k = 0;
    if (neg) {
        s[k++] = '-';
    }
    while (n > 0) {
        s[k++] = t[--n];
    }
    s[k] = '\0';
    klib_put(o, " ");
    klib_put(o, s);
}

static bool klib_entry_ok(const klib_entry_t *e)
{
    size_t n = 0;
    while (n < KLIB_NAME_MAX && e->name[n] != '\0') {
        const char c = e->name[n];
        if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) {
            return false;
        }
        n++;
    }
    return n > 0 && n < KLIB_NAME_MAX && e->angle_right_cdeg >= -18000 && e->angle_right_cdeg <= 18000 &&
           e->angle_sd_cdeg >= 0 && e->angle_sd_cdeg <= 18000 && e->angle_n >= 0 && e->angle_n <= KLIB_MAX_N &&
           e->dist_mm >= 0 && e->dist_mm <= KLIB_MAX_DIST_MM && e->dist_sd_mm >= 0 &&
           e->dist_sd_mm <= KLIB_MAX_DIST_MM && e->dist_n >= 0 && e->dist_n <= KLIB_MAX_N;
}

klib_status_t klib_format(const klib_t *lib, const char *comment, char *buf, size_t cap, size_t *len)
{
    if (lib == NULL || buf == NULL || len == NULL || lib->count > KLIB_MAX_KICKS) {
        return KLIB_ERR_ARG;
    }
    for (uint32_t k = 0; k < lib->count; k++) {
        if (!klib_entry_ok(&lib->kicks[k])) {
            return KLIB_ERR_RANGE;
        }
    }
    klib_out_t o = {buf, cap, 0, false};
    for (const char *c = comment; c != NULL && *c != '\0';) {
        klib_put(&o, "# ");
        char line[2] = {0, 0};
        for (; *c != '\0' && *c != '\n'; c++) {
            line[0] = *c >= 0x20 && *c <= 0x7e ? *c : '?';
            klib_put(&o, line);
        }
        klib_put(&o, "\n");
        c += *c == '\n';
    }
    klib_put(&o, "klib");
    klib_put_int(&o, KLIB_VERSION);
    klib_put(&o, "\n# name angle_right_cdeg angle_sd_cdeg angle_n dist_mm dist_sd_mm dist_n\n");
    for (uint32_t k = 0; k < lib->count; k++) {
        const klib_entry_t *e = &lib->kicks[k];
        klib_put(&o, "kick ");
        klib_put(&o, e->name);
        const int32_t v[6] = {e->angle_right_cdeg, e->angle_sd_cdeg, e->angle_n, e->dist_mm, e->dist_sd_mm, e->dist_n};
        for (int f = 0; f < 6; f++) {
            klib_put_int(&o, v[f]);
        }
        klib_put(&o, "\n");
    }
    if (o.full) {
        return KLIB_ERR_SPACE;
    }
    const uint32_t crc = seg_crc32(0u, (const uint8_t *)buf, o.len);
    klib_put(&o, "end");
    klib_put_int(&o, lib->count);
    char hex[10] = {' '};
    for (int i = 0; i < 8; i++) {
        hex[1 + i] = "0123456789abcdef"[(crc >> (28 - 4 * i)) & 15u];
    }
    hex[9] = '\0';
    klib_put(&o, hex);
    klib_put(&o, "\n");
    if (o.full || o.len > KLIB_MAX_BYTES) {
        return KLIB_ERR_SPACE;
    }
    *len = o.len;
    return KLIB_OK;
}
