/*
 * test_colortrain.c - the trainer (tools/colortrain/ct.c): sweeps against a brute-force double
 * sum, the colour file, the table file against the firmware loader, Tekkotsu TMAP files built
 * here byte by byte from the loader's rules, PGM example pairs.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "../../tools/colortrain/ct.h"
#include "../../tools/colortrain/pgm.h"
#include "vision/seg.h"

#if defined(__mips__)
#define VARIANT "mips"
#elif defined(__SANITIZE_ADDRESS__)
#define VARIANT "san"
#else
#define VARIANT "host"
#endif

static uint32_t rnd(uint32_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 17;
    *s ^= *s << 5;
    return *s;
}

static const char *colors_text(void)
{
    return "# test colours\n"
           "0 (128 128 128) \"unknown\" 1 0.5 1.0 0.5\n"
           "1 (0 128 0) \"floor\" 16 0.5 0.5 0.6   # trailing comment\n"
           "2 (255 255 255) \"white\" 8 0.5 1.0 0.4\n"
           "3 (255 128 0) \"orange\" 4 0.5 2.0 0.7\n";
}

/* Brute force: W_c(x) = sum_e w_e 0.5^(|dy|+|du|+|dv|) over the whole table. */
static void brute_force(const uint8_t (*ex)[4], const double *wts, size_t n_ex, size_t classes, double *w)
{
    memset(w, 0, sizeof(double) * classes * CT_CELLS);
    for (size_t e = 0; e < n_ex; e++) {
        int ey = ex[e][0] >> 4, eu = ex[e][1] >> 2, ev = ex[e][2] >> 2;
        for (int y = 0; y < 16; y++) {
            for (int u = 0; u < 64; u++) {
                for (int v = 0; v < 64; v++) {
                    int d = abs(y - ey) + abs(u - eu) + abs(v - ev);
                    w[(size_t)ex[e][3] * CT_CELLS + (size_t)((y * 64 + u) * 64 + v)] += wts[ex[e][3]] * ldexp(1.0, -d);
                }
            }
        }
    }
}

static void test_sweeps_match_brute_force(void **state)
{
    (void)state;
    ct_colors_t colors;
    char err[128];
    assert_true(ct_colors_parse(colors_text(), &colors, err, sizeof err));
    double wts[4] = {1.0, 0.5, 1.0, 2.0};
    double *ref = malloc(sizeof(double) * 4 * CT_CELLS);
    uint8_t *cells = malloc(CT_CELLS);
    assert_non_null(ref);
    uint32_t s = 99u;
    for (int set = 0; set < 4; set++) {
        uint8_t ex[24][4];
        size_t n = 4u + (size_t)set * 6u;
        ct_trainer_t t;
        assert_true(ct_trainer_init(&t, 4));
        for (size_t e = 0; e < n; e++) {
            /* clustered examples so classes compete in the same cells */
            ex[e][0] = (uint8_t)(96u + rnd(&s) % 64u);
            ex[e][1] = (uint8_t)(100u + rnd(&s) % 40u);
            ex[e][2] = (uint8_t)(100u + rnd(&s) % 40u);
            ex[e][3] = (uint8_t)(rnd(&s) % 4u);
            ct_trainer_add(&t, ex[e][0], ex[e][1], ex[e][2], ex[e][3], wts[ex[e][3]]);
        }
        ct_trainer_spread(&t);
        brute_force((const uint8_t(*)[4])ex, wts, n, 4, ref);
        double worst = 0.0;
        for (size_t i = 0; i < 4u * CT_CELLS; i++) {
            double r = ref[i];
            worst = fmax(worst, fabs(t.w[i] - r) / (r > 1e-300 ? r : 1.0));
        }
        assert_true(worst < 1e-12);
        /* Labels: recomputed here from the brute-force weights with the report's rule. */
        ct_trainer_label(&t, &colors, cells);
        size_t labelled = 0;
        for (size_t x = 0; x < CT_CELLS; x++) {
            double tot = 0.0;
            for (size_t c = 0; c < 4; c++) {
                tot += ref[c * CT_CELLS + x];
            }
            uint8_t want = 0;
            double best = 0.0;
            for (size_t c = 0; c < 4; c++) {
                double share = tot > 0.0 ? ref[c * CT_CELLS + x] / tot : 0.0;
                if (share > colors.colors[c].confidence && share > best) {
                    best = share;
                    want = (uint8_t)c;
                }
            }
            assert_int_equal(cells[x], want);
            labelled += want != 0;
        }
        assert_true(labelled > 0u);
        ct_trainer_free(&t);
    }
    free(ref);
    free(cells);
}

static void test_single_example_by_hand(void **state)
{
    (void)state;
    ct_trainer_t t;
    assert_true(ct_trainer_init(&t, 2));
    ct_trainer_add(&t, 0x50, 0x80, 0x80, 1, 1.0); /* cell (5, 32, 32) */
    ct_trainer_spread(&t);
    assert_true(fabs(t.w[CT_CELLS + seg_index(0x50, 0x80, 0x80)] - 1.0) < 1e-15);
    assert_true(fabs(t.w[CT_CELLS + seg_index(0x60, 0x84, 0x80)] - 0.25) < 1e-15);
    assert_true(fabs(t.w[CT_CELLS + seg_index(0x00, 0x80, 0x7C)] - 0.5 * 0.03125) < 1e-15);
    assert_true(t.w[seg_index(0x50, 0x80, 0x80)] == 0.0); /* class 0 untouched */
    ct_trainer_free(&t);
}

/* The committed colour file (data/colors.txt), parsed: the file itself is under test, and the
 * end-to-end training uses the colours the robot's table is trained with. */
static void parse_committed_colors(ct_colors_t *colors)
{
    char err[128];
    FILE *f = fopen("data/colors.txt", "rb");
    assert_non_null(f);
    static char text[8192];
    size_t n = fread(text, 1, sizeof text - 1u, f);
    fclose(f);
    text[n] = '\0';
    assert_true(ct_colors_parse(text, colors, err, sizeof err));
}

static void test_color_file(void **state)
{
    (void)state;
    ct_colors_t c;
    char err[128];
    parse_committed_colors(&c);
    assert_int_equal(c.count, SEG_CLASS_COUNT);
    const char *names[SEG_CLASS_COUNT] = {"unknown", "floor", "white", "orange", "cyan",
                                          "yellow",  "pink",  "red",   "blue"};
    for (size_t i = 0; i < SEG_CLASS_COUNT; i++) {
        assert_string_equal(c.colors[i].name, names[i]);
    }
    assert_int_equal(c.colors[SEG_ORANGE].r, 255);
    /* round trip through the formatter */
    static char out[4096];
    assert_true(ct_colors_format(&c, out, sizeof out) > 0u);
    ct_colors_t d;
    assert_true(ct_colors_parse(out, &d, err, sizeof err));
    assert_int_equal(d.count, c.count);
    for (size_t i = 0; i < c.count; i++) {
        assert_string_equal(d.colors[i].name, c.colors[i].name);
        assert_true(d.colors[i].confidence == c.colors[i].confidence);
        assert_true(d.colors[i].weight == c.colors[i].weight);
    }
    /* defaults for the extra columns, Tekkotsu-only lines */
    assert_true(ct_colors_parse("0 (1 2 3) \"a\" 1 0.5\n1 (1 2 3) \"b\" 1 0.5\n", &d, err, sizeof err));
    assert_true(d.colors[1].weight == 1.0 && d.colors[1].confidence == 0.5);
    /* malformed */
    assert_false(ct_colors_parse("0 (1 2) \"a\" 1 0.5\n", &d, err, sizeof err));
    assert_false(ct_colors_parse("0 (1 2 3) \"a\" 1 0.5\n0 (1 2 3) \"b\" 1 0.5\n", &d, err, sizeof err));
    assert_false(ct_colors_parse("1 (1 2 3) \"a\" 1 0.5\n", &d, err, sizeof err)); /* id 0 missing */
    assert_false(ct_colors_parse("0 (1 2 300) \"a\" 1 0.5\n", &d, err, sizeof err));
    assert_false(ct_colors_parse("0 (1 2 3) \"a\" 1 0.5 1.0 1.5\n", &d, err, sizeof err));
    assert_false(ct_colors_parse("# nothing\n", &d, err, sizeof err));
}

static void test_crc_check_value(void **state)
{
    (void)state;
    /* The CRC-32 check value of "123456789" (IEEE 802.3 / zlib). */
    assert_int_equal(seg_crc32(0u, (const uint8_t *)"123456789", 9), 0xCBF43926u);
    assert_int_equal(seg_crc32(seg_crc32(0u, (const uint8_t *)"1234", 4), (const uint8_t *)"56789", 5), 0xCBF43926u);
}

static void test_table_file_loads_in_firmware(void **state)
{
    (void)state;
    ct_colors_t c;
    char err[128];
    assert_true(ct_colors_parse(colors_text(), &c, err, sizeof err));
    static uint8_t cells[CT_CELLS], buf[SEG_FILE_BYTES(SEG_MAX_CLASSES)];
    uint32_t s = 5u;
    for (size_t i = 0; i < CT_CELLS; i++) {
        cells[i] = (uint8_t)(rnd(&s) % 4u);
    }
    size_t n = ct_table_write(&c, cells, buf, sizeof buf);
    assert_int_equal(n, 12u + 16u * 4u + 65536u + 4u);
    assert_memory_equal(buf, "CMVT\x01\x00\x04\x06\x06\x04", 10);
    static seg_table_t table;
    seg_table_init(&table);
    assert_int_equal(seg_table_load(&table, buf, n), SEG_OK);
    assert_memory_equal(table.cells, cells, CT_CELLS);
    assert_int_equal(table.class_count, 4);
    assert_string_equal(table.names[3], "orange");
    assert_int_equal(ct_table_write(&c, cells, buf, n - 1u), 0);
}

/* A Tekkotsu YUV8 file by the loader's rules: per Y, V outer, U inner (U fastest). */
static void test_tmap_yuv8_by_loader_rules(void **state)
{
    (void)state;
    static uint8_t file[32 + CT_CELLS], cells[CT_CELLS], back[32 + CT_CELLS];
    const char *hdr = "TMAP\nYUV8\n16 64 64\n";
    size_t h = strlen(hdr);
    memcpy(file, hdr, h);
    for (size_t y = 0; y < 16; y++) {
        for (size_t v = 0; v < 64; v++) {
            for (size_t u = 0; u < 64; u++) {
                file[h + y * 4096 + v * 64 + u] = (uint8_t)((y * 7 + u * 3 + v * 5) % 11);
            }
        }
    }
    ct_tmap_kind_t kind;
    assert_true(ct_tmap_parse(file, h + CT_CELLS, cells, &kind));
    assert_int_equal(kind, CT_TMAP_YUV8);
    for (size_t y = 0; y < 16; y++) {
        for (size_t u = 0; u < 64; u++) {
            for (size_t v = 0; v < 64; v++) {
                assert_int_equal(cells[(y * 64 + u) * 64 + v], (y * 7 + u * 3 + v * 5) % 11);
            }
        }
    }
    /* written back byte for byte */
    assert_int_equal(ct_tmap_write(cells, CT_TMAP_YUV8, back, sizeof back), h + CT_CELLS);
    assert_memory_equal(back, file, h + CT_CELLS);
    /* YUV'8 is the raw cell order */
    size_t n = ct_tmap_write(cells, CT_TMAP_YUVP8, back, sizeof back);
    assert_memory_equal(back, "TMAP\nYUV'8\n16 64 64\n", 20);
    assert_memory_equal(back + 20, cells, CT_CELLS);
    static uint8_t again[CT_CELLS];
    assert_true(ct_tmap_parse(back, n, again, &kind));
    assert_int_equal(kind, CT_TMAP_YUVP8);
    assert_memory_equal(again, cells, CT_CELLS);
    /* CheckTMapColors: ids >= class count become the default */
    size_t bad = 0;
    for (size_t i = 0; i < CT_CELLS; i++) {
        bad += again[i] >= 9;
    }
    assert_int_equal(ct_tmap_to_classes(again, 9, 0), bad);
    for (size_t i = 0; i < CT_CELLS; i++) {
        assert_true(again[i] < 9 && (again[i] == cells[i] || again[i] == 0));
    }
}

static void test_tmap_malformed(void **state)
{
    (void)state;
    static uint8_t f[64 + CT_CELLS], cells[CT_CELLS];
    memset(cells, 0xAB, sizeof cells);
    const char *bad[] = {
        "TMAQ\nYUV'8\n16 64 64\n", "TMAP\nYUV'8 \n16 64 64\n", "TMAP\nYUV8\r\n16 64 64\n", "TMAP\nYUV'8\n16 32 32\n",
        "TMAP\nYUV'8\n8 64 64\n",  "TMAP\nYUV'8\n16 64\n",     "TMAP\nRGB8\n16 64 64\n",
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        size_t h = strlen(bad[k]);
        memcpy(f, bad[k], h);
        memset(f + h, 1, CT_CELLS);
        assert_false(ct_tmap_parse(f, h + CT_CELLS, cells, NULL));
    }
    /* Tekkotsu reads only the first four characters of the magic line */
    const char *ok = "TMAPv2 whatever\nYUV'8\n16 64 64\n";
    size_t h = strlen(ok);
    memcpy(f, ok, h);
    memset(f + h, 2, CT_CELLS);
    assert_true(ct_tmap_parse(f, h + CT_CELLS, cells, NULL));
    assert_int_equal(cells[12345], 2);
    assert_false(ct_tmap_parse(f, h + CT_CELLS - 1u, cells, NULL));     /* one cell short */
    assert_true(ct_tmap_parse(f, h + CT_CELLS - 1u + 2u, cells, NULL)); /* extra ignored */
}

static void test_pgm_pair_and_training_end_to_end(void **state)
{
    (void)state;
    enum { W = 24, H = 10, STRIDE = 28 };
    static uint8_t y[STRIDE * H], u[STRIDE * H], v[STRIDE * H], lab[W * H];
    for (int r = 0; r < H; r++) {
        for (int c = 0; c < W; c++) {
            /* left: green-ish floor, right: orange; row 0 unlabelled */
            bool right = c >= W / 2;
            y[r * STRIDE + c] = (uint8_t)(right ? 150 + r : 80 + r);
            u[r * STRIDE + c] = (uint8_t)(right ? 90 : 110);
            v[r * STRIDE + c] = (uint8_t)(right ? 200 : 100);
            lab[r * W + c] = r == 0 ? PGM_UNLABELLED : (uint8_t)(right ? SEG_ORANGE : SEG_FLOOR);
        }
    }
    const char *name = "build/test_colortrain_example_" VARIANT;
    assert_true(pgm_write_yuv_example(name, W, H, y, u, v, STRIDE, lab));
    /* the file header is exactly the documented one */
    char path[128];
    snprintf(path, sizeof path, "%s_yuv.pgm", name);
    size_t len = 0;
    uint8_t *raw = pgm_read_file(path, &len);
    assert_non_null(raw);
    assert_int_equal(len, strlen("P5\n24 30\n255\n") + 3u * W * H);
    assert_memory_equal(raw, "P5\n24 30\n255\n", 13);
    assert_memory_equal(raw + 13 + W * H, u, W); /* U plane starts after H rows of Y */
    free(raw);
    pgm_example_t ex;
    assert_true(pgm_read_yuv_example(name, &ex));
    assert_int_equal(ex.width, W);
    assert_int_equal(ex.height, H);
    for (int r = 0; r < H; r++) {
        assert_memory_equal(ex.v + r * W, v + r * STRIDE, W);
        assert_memory_equal(ex.label + r * W, lab + r * W, W);
    }
    ct_colors_t colors;
    parse_committed_colors(&colors);
    ct_trainer_t t;
    assert_true(ct_trainer_init(&t, colors.count));
    ct_trainer_add_image(&t, &colors, ex.y, ex.u, ex.v, ex.label, (size_t)W * H);
    ct_trainer_spread(&t);
    static uint8_t cells[CT_CELLS];
    ct_trainer_label(&t, &colors, cells);
    ct_trainer_free(&t);
    static uint8_t buf[SEG_FILE_BYTES(SEG_MAX_CLASSES)];
    size_t bytes = ct_table_write(&colors, cells, buf, sizeof buf);
    static seg_table_t table;
    seg_table_init(&table);
    assert_int_equal(seg_table_load(&table, buf, bytes), SEG_OK);
    static uint8_t out[W * H];
    assert_int_equal(seg_classify(&table, y, u, v, W, H, STRIDE, out), SEG_OK);
    for (int r = 1; r < H; r++) {
        for (int c = 0; c < W; c++) {
            assert_int_equal(out[r * W + c], lab[r * W + c]);
        }
    }
    pgm_example_free(&ex);
    assert_false(pgm_read_yuv_example("build/does_not_exist", &ex));
    snprintf(path, sizeof path, "%s_yuv.pgm", name);
    remove(path);
    snprintf(path, sizeof path, "%s_label.pgm", name);
    remove(path);
}

static void test_pgm_parse_malformed(void **state)
{
    (void)state;
    uint16_t w, h;
    const uint8_t *px;
    const uint8_t ok[] = "P5\n# comment\n2 1\n255\nab";
    assert_true(pgm_parse(ok, sizeof ok - 1u, &w, &h, &px));
    assert_true(w == 2 && h == 1 && px[0] == 'a');
    const uint8_t p2[] = "P2\n2 1\n255\nab", mv[] = "P5\n2 1\n65535\nab", tr[] = "P5\n2 1\n255\na";
    assert_false(pgm_parse(p2, sizeof p2 - 1u, &w, &h, &px));
    assert_false(pgm_parse(mv, sizeof mv - 1u, &w, &h, &px));
    assert_false(pgm_parse(tr, sizeof tr - 1u, &w, &h, &px));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sweeps_match_brute_force),
        cmocka_unit_test(test_single_example_by_hand),
        cmocka_unit_test(test_color_file),
        cmocka_unit_test(test_crc_check_value),
        cmocka_unit_test(test_table_file_loads_in_firmware),
        cmocka_unit_test(test_tmap_yuv8_by_loader_rules),
        cmocka_unit_test(test_tmap_malformed),
        cmocka_unit_test(test_pgm_pair_and_training_end_to_end),
        cmocka_unit_test(test_pgm_parse_malformed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
