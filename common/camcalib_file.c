/* camcalib_file.c - a robot's camera calibration file; see camcalib_file.h. */
#include "camcalib_file.h"

#include "afile.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CC_KEYS 9
#define CC_LINE_MAX 200

/* The nine keys in cam_calib_t's order: joint offsets (deg), mounting angles (deg), mm. */
static const char *const cc_keys[CC_KEYS] = {"tilt_offset_deg", "pan_offset_deg",  "nod_offset_deg",
                                             "mount_roll_deg",  "mount_pitch_deg", "mount_yaw_deg",
                                             "mount_fwd_mm",    "mount_left_mm",   "mount_up_mm"};
static const char *const cc_info[] = {"residual_px", "frames", "features"};

static camcalib_status_t cc_fail(camcalib_status_t st, char *err, size_t err_len, const char *fmt, ...)
{
    if (err != NULL && err_len > 0) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, err_len, fmt, ap);
        va_end(ap);
    }
    return st;
}

/* A whole token as a finite number. */
static bool cc_number(const char *s, double *out)
{
    if (*s == '\0') {
        return false;
    }
    char *end = NULL;
    errno = 0;
    const double v = strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !isfinite(v)) {
        return false;
    }
    *out = v;
    return true;
}

/* Splits a line in place into at most 3 whitespace-separated tokens; returns their count. */
static int cc_tokens(char *line, char *tok[3])
{
    int n = 0;
    char *p = line;
    while (*p != '\0') {
        while (*p == ' ' || *p == '\t' || *p == '\r') {
            *p++ = '\0';
        }
        if (*p == '\0') {
            break;
        }
        if (n == 3) {
            return 4; /* too many */
        }
        tok[n++] = p;
        while (*p != '\0' && *p != ' ' && *p != '\t' && *p != '\r') {
            p++;
        }
    }
    return n;
}

camcalib_status_t camcalib_parse(const char *text, size_t len, const char *name, cam_calib_t *out, char *err,
                                 size_t err_len)
{
    if (text == NULL || out == NULL) {
        return cc_fail(CAMCALIB_ERR_ARG, err, err_len, "camcalib: null argument");
    }
    if (name == NULL) {
        name = "(calibration)";
    }
    if (len > CAMCALIB_MAX_BYTES) {
        return cc_fail(CAMCALIB_ERR_IO, err, err_len, "%s: %zu bytes, more than a calibration file has (%d)", name, len,
                       CAMCALIB_MAX_BYTES);
    }
    double val[CC_KEYS] = {0};
    int line_of[CC_KEYS];
    memset(line_of, 0, sizeof line_of);
    bool header = false;
    size_t pos = 0;
    for (int lineno = 1; pos < len; lineno++) {
        size_t end = pos;
        while (end < len && text[end] != '\n') {
            end++;
        }
        const size_t n = end - pos;
        if (n > CC_LINE_MAX) {
            return cc_fail(CAMCALIB_ERR_FORMAT, err, err_len, "%s:%d: line longer than %d characters", name, lineno,
                           CC_LINE_MAX);
        }
        char line[CC_LINE_MAX + 1];
        memcpy(line, text + pos, n);
        line[n] = '\0';
        pos = end + 1;
        if (strlen(line) != n) {
            return cc_fail(CAMCALIB_ERR_FORMAT, err, err_len, "%s:%d: a NUL byte (not a text file)", name, lineno);
        }
        char *tok[3];
        const int nt = cc_tokens(line, tok);
        if (nt == 0 || tok[0][0] == '#') {
            continue;
        }
        if (!header) {
            double version = 0;
            if (nt != 2 || strcmp(tok[0], CAMCALIB_MAGIC) != 0 || !cc_number(tok[1], &version)) {
                return cc_fail(CAMCALIB_ERR_FORMAT, err, err_len,
                               "%s:%d: not a camera calibration file (want '%s %d' first)", name, lineno,
                               CAMCALIB_MAGIC, CAMCALIB_VERSION);
            }
            if (version != CAMCALIB_VERSION) {
                return cc_fail(CAMCALIB_ERR_FORMAT, err, err_len, "%s:%d: format version %s, this reader knows %d",
                               name, lineno, tok[1], CAMCALIB_VERSION);
            }
            header = true;
            continue;
        }
        if (nt != 2) {
            return cc_fail(CAMCALIB_ERR_FORMAT, err, err_len, "%s:%d: key '%s': expected 'KEY VALUE'", name, lineno,
                           tok[0]);
        }
        double v = 0;
        if (!cc_number(tok[1], &v)) {
            return cc_fail(CAMCALIB_ERR_FORMAT, err, err_len, "%s:%d: key '%s': '%s' is not a number", name, lineno,
                           tok[0], tok[1]);
        }
        int k = 0;
        while (k < CC_KEYS && strcmp(tok[0], cc_keys[k]) != 0) {
            k++;
        }
        if (k == CC_KEYS) {
            size_t i = 0;
            while (i < sizeof cc_info / sizeof cc_info[0] && strcmp(tok[0], cc_info[i]) != 0) {
                i++;
            }
            if (i == sizeof cc_info / sizeof cc_info[0]) {
                return cc_fail(CAMCALIB_ERR_FORMAT, err, err_len, "%s:%d: key '%s': unknown key", name, lineno, tok[0]);
            }
            continue;
        }
        if (line_of[k] != 0) {
            return cc_fail(CAMCALIB_ERR_FORMAT, err, err_len, "%s:%d: key '%s': given twice (first on line %d)", name,
                           lineno, tok[0], line_of[k]);
        }
        /* The range before the conversion, so nothing overflows: degrees to binary angles
         * (65536 per turn), mm to Q16. */
        const double q = k < 6 ? v * (65536.0 / 360.0) : v * 65536.0;
        const double lim = k < 6 ? (double)CAM_CALIB_MAX_BAM : (double)CAM_CALIB_MAX_MM * 65536.0;
        if (!(fabs(round(q)) <= lim)) {
            return cc_fail(CAMCALIB_ERR_RANGE, err, err_len, "%s:%d: key '%s': %s is beyond +-%g %s", name, lineno,
                           tok[0], tok[1], k < 6 ? CAM_CALIB_MAX_BAM * (360.0 / 65536.0) : (double)CAM_CALIB_MAX_MM,
                           k < 6 ? "deg" : "mm");
        }
        val[k] = q;
        line_of[k] = lineno;
    }
    if (!header) {
        return cc_fail(CAMCALIB_ERR_FORMAT, err, err_len, "%s: empty (no '%s %d' line)", name, CAMCALIB_MAGIC,
                       CAMCALIB_VERSION);
    }
    for (int k = 0; k < CC_KEYS; k++) {
        if (line_of[k] == 0) {
            return cc_fail(CAMCALIB_ERR_MISSING, err, err_len, "%s: key '%s': missing", name, cc_keys[k]);
        }
    }
    cam_calib_t c;
    memset(&c, 0, sizeof c);
    for (int k = 0; k < 3; k++) {
        c.joint_offset_bam[k] = (bam_t)lround(val[k]);
        c.mount_bam[k] = (bam_t)lround(val[3 + k]);
        c.mount_mm_q16[k] = (q16_t)lround(val[6 + k]);
    }
    if (!cam_calib_valid(&c)) {
        return cc_fail(CAMCALIB_ERR_RANGE, err, err_len, "%s: refused by cam_calib_valid", name);
    }
    *out = c;
    return CAMCALIB_OK;
}

camcalib_status_t camcalib_load(const char *path, cam_calib_t *out, char *err, size_t err_len)
{
    if (path == NULL || out == NULL) {
        return cc_fail(CAMCALIB_ERR_ARG, err, err_len, "camcalib: null argument");
    }
    FILE *fp = fopen(path, "rb");
    if (fp == NULL) {
        return cc_fail(CAMCALIB_ERR_IO, err, err_len, "%s: cannot open: %s", path, strerror(errno));
    }
    char buf[CAMCALIB_MAX_BYTES + 1] = {0}; /* set: the analyser cannot see fread fill n bytes */
    const size_t n = fread(buf, 1, sizeof buf, fp);
    const bool bad = ferror(fp) != 0;
    fclose(fp);
    if (bad) {
        return cc_fail(CAMCALIB_ERR_IO, err, err_len, "%s: read error", path);
    }
    if (n > CAMCALIB_MAX_BYTES) {
        return cc_fail(CAMCALIB_ERR_IO, err, err_len, "%s: more than %d bytes: not a calibration file", path,
                       CAMCALIB_MAX_BYTES);
    }
    return camcalib_parse(buf, n, path, out, err, err_len);
}

int camcalib_path(const char *pattern, int robot, unsigned long long seed, char *out, size_t out_len)
{
    if (pattern == NULL || out == NULL || out_len == 0) {
        return -1;
    }
    const size_t rl = strlen(CAMCALIB_ROBOT_TOKEN), sl = strlen(CAMCALIB_SEED_TOKEN);
    size_t o = 0;
    for (const char *p = pattern; *p != '\0';) {
        char num[24];
        const char *piece = p;
        size_t pl = 1;
        if (strncmp(p, CAMCALIB_ROBOT_TOKEN, rl) == 0) {
            snprintf(num, sizeof num, "%d", robot);
            piece = num;
            pl = strlen(num);
            p += rl;
        } else if (strncmp(p, CAMCALIB_SEED_TOKEN, sl) == 0) {
            snprintf(num, sizeof num, "%llu", seed);
            piece = num;
            pl = strlen(num);
            p += sl;
        } else {
            p++;
        }
        if (o + pl >= out_len) {
            out[0] = '\0';
            return -1;
        }
        memcpy(out + o, piece, pl);
        o += pl;
    }
#ifndef __clang_analyzer__
    /* o < out_len (each piece is refused above unless it leaves room for the terminator).
     * scan-build's alpha.security.ArrayBoundV2, following camcalib_load_robot's call into this
     * loop, takes o, a size_t grown by strlen, for a negative offset here. */
    out[o] = '\0';
#endif
    return 0;
}

camcalib_status_t camcalib_load_robot(const char *pattern, int robot, unsigned long long seed, cam_calib_t *out,
                                      char *err, size_t err_len)
{
    char path[AFILE_PATH_MAX] = "", why[512] = "";
    if (camcalib_path(pattern, robot, seed, path, sizeof path) != 0) {
        return cc_fail(CAMCALIB_ERR_ARG, err, err_len, "robot %d: camera calibration: the file pattern is too long",
                       robot);
    }
    const camcalib_status_t st = camcalib_load(path, out, why, sizeof why);
    if (st != CAMCALIB_OK) {
        return cc_fail(st, err, err_len, "robot %d: camera calibration: %s", robot, why);
    }
    return CAMCALIB_OK;
}
