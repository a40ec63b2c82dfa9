/*
 * test_seg.c - segmentation (firmware/vision/seg.c): the word loop against a naive per-pixel
 * reference written here, and every malformed table file (state must stay untouched).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "vision/seg.h"

static uint32_t rnd(uint32_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 17;
    *s ^= *s << 5;
    return *s;
}

static seg_table_t table, before;
static uint8_t y[208 * 160 + 64], u[208 * 160 + 64], v[208 * 160 + 64];
static uint8_t out[208 * 160 + 64], ref[208 * 160];

static void random_table(uint32_t seed)
{
    seg_table_init(&table);
    uint32_t s = seed;
    for (uint32_t i = 0; i < SEG_TABLE_CELLS; i++) {
        table.cells[i] = (uint8_t)(rnd(&s) % SEG_CLASS_COUNT);
    }
}

/* The reference: the report's index, spelled out bit by bit. */
static uint8_t naive(uint8_t py, uint8_t pu, uint8_t pv)
{
    unsigned yi = py / 16u, ui = pu / 4u, vi = pv / 4u;
    return table.cells[yi * 64u * 64u + ui * 64u + vi];
}

static void check_case(size_t off_y, size_t off_u, size_t off_v, size_t off_out, uint16_t w, uint16_t h,
                       uint16_t stride, uint32_t seed)
{
    uint32_t s = seed;
    for (size_t i = 0; i < sizeof y; i++) {
        y[i] = (uint8_t)rnd(&s);
        u[i] = (uint8_t)rnd(&s);
        v[i] = (uint8_t)rnd(&s);
    }
    memset(out, 0xEE, sizeof out);
    assert_int_equal(seg_classify(&table, y + off_y, u + off_u, v + off_v, w, h, stride, out + off_out), SEG_OK);
    for (uint16_t r = 0; r < h; r++) {
        for (uint16_t c = 0; c < w; c++) {
            size_t i = (size_t)r * stride + c;
            ref[(size_t)r * w + c] = naive(y[off_y + i], u[off_u + i], v[off_v + i]);
        }
    }
    assert_memory_equal(out + off_out, ref, (size_t)w * h);
    if (off_out + (size_t)w * h < sizeof out) {
        assert_int_equal(out[off_out + (size_t)w * h], 0xEE); /* nothing written past the end */
    }
}

static void test_classify_matches_naive(void **state)
{
    (void)state;
    random_table(1u);
    check_case(0, 0, 0, 0, 208, 160, 208, 11u); /* the camera frame: word path, one run */
    check_case(0, 0, 0, 0, 200, 100, 208, 12u); /* stride > w, w % 16 != 0 */
    check_case(1, 0, 0, 0, 208, 20, 208, 13u);  /* misaligned Y: byte path */
    check_case(0, 0, 0, 3, 64, 20, 64, 14u);    /* misaligned output */
    check_case(0, 2, 0, 0, 17, 9, 19, 15u);     /* odd everything */
    check_case(0, 0, 0, 0, 1, 1, 1, 16u);
    random_table(2u);
    check_case(0, 0, 0, 0, 208, 160, 208, 17u);
}

static void test_classify_bad_args(void **state)
{
    (void)state;
    random_table(3u);
    memset(out, 0x55, sizeof out);
    assert_int_equal(seg_classify(NULL, y, u, v, 8, 8, 8, out), SEG_ERR_ARG);
    assert_int_equal(seg_classify(&table, y, NULL, v, 8, 8, 8, out), SEG_ERR_ARG);
    assert_int_equal(seg_classify(&table, y, u, v, 0, 8, 8, out), SEG_ERR_ARG);
    assert_int_equal(seg_classify(&table, y, u, v, 8, 0, 8, out), SEG_ERR_ARG);
    assert_int_equal(seg_classify(&table, y, u, v, 8, 8, 7, out), SEG_ERR_ARG);
    assert_int_equal(seg_classify(&table, y, u, v, 8, 8, 8, NULL), SEG_ERR_ARG);
    for (size_t i = 0; i < 64; i++) {
        assert_int_equal(out[i], 0x55);
    }
}

/* A valid file written here from the format description in seg.h (independent of the tool). */
static uint8_t file[SEG_FILE_BYTES(SEG_MAX_CLASSES) + 8];

static uint32_t crc_bitwise(const uint8_t *b, size_t n)
{
    uint32_t c = 0xFFFFFFFFu;
    for (size_t i = 0; i < n; i++) {
        c ^= b[i];
        for (int k = 0; k < 8; k++) {
            c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
        }
    }
    return ~c;
}

static size_t make_file(unsigned n, uint32_t seed)
{
    memset(file, 0, sizeof file);
    memcpy(file, "CMVT", 4);
    file[4] = 1;
    file[6] = 4;
    file[7] = 6;
    file[8] = 6;
    file[9] = (uint8_t)n;
    for (unsigned c = 0; c < n; c++) {
        file[12 + 16 * c] = (uint8_t)('a' + c);
    }
    uint32_t s = seed;
    size_t cells = 12u + 16u * n;
    for (size_t i = 0; i < 65536u; i++) {
        file[cells + i] = (uint8_t)(rnd(&s) % n);
    }
    size_t total = cells + 65536u;
    uint32_t crc = crc_bitwise(file, total);
    file[total] = (uint8_t)crc;
    file[total + 1] = (uint8_t)(crc >> 8);
    file[total + 2] = (uint8_t)(crc >> 16);
    file[total + 3] = (uint8_t)(crc >> 24);
    return total + 4u;
}

static void refresh_crc(size_t len)
{
    uint32_t crc = crc_bitwise(file, len - 4u);
    for (int k = 0; k < 4; k++) {
        file[len - 4u + (size_t)k] = (uint8_t)(crc >> (8 * k));
    }
}

static void expect_rejected(size_t len, seg_status_t want)
{
    assert_int_equal(seg_table_load(&table, file, len), want);
    assert_memory_equal(&table, &before, sizeof table);
}

static void test_load_valid(void **state)
{
    (void)state;
    size_t len = make_file(9, 21u);
    seg_table_init(&table);
    assert_int_equal(seg_table_load(&table, file, len), SEG_OK);
    assert_true(table.loaded);
    assert_int_equal(table.class_count, 9);
    assert_string_equal(table.names[2], "c");
    assert_memory_equal(table.cells, file + 12 + 16 * 9, 65536);
    /* trailing bytes are ignored */
    assert_int_equal(seg_table_load(&table, file, len + 8u), SEG_OK);
}

static void test_load_each_defect(void **state)
{
    (void)state;
    random_table(8u);
    table.loaded = true;
    before = table;
    size_t len;
    /* bad magic */
    len = make_file(9, 1u);
    file[0] = 'X';
    expect_rejected(len, SEG_ERR_MAGIC);
    /* version */
    len = make_file(9, 1u);
    file[4] = 2;
    refresh_crc(len);
    expect_rejected(len, SEG_ERR_VERSION);
    len = make_file(9, 1u);
    file[5] = 1; /* version 257 */
    refresh_crc(len);
    expect_rejected(len, SEG_ERR_VERSION);
    /* dimensions */
    for (int k = 6; k <= 8; k++) {
        len = make_file(9, 1u);
        file[k] = 5;
        refresh_crc(len);
        expect_rejected(len, SEG_ERR_DIMS);
    }
    len = make_file(9, 1u);
    file[9] = 0;
    expect_rejected(len, SEG_ERR_DIMS);
    len = make_file(9, 1u);
    file[9] = 17;
    expect_rejected(len, SEG_ERR_DIMS);
    /* truncation at every interesting length */
    len = make_file(9, 1u);
    size_t cuts[] = {0, 3, 4, 11, 12, 100, 12 + 16 * 9, len - 5u, len - 1u};
    for (size_t k = 0; k < sizeof cuts / sizeof cuts[0]; k++) {
        expect_rejected(cuts[k], SEG_ERR_TRUNCATED);
    }
    /* a flipped bit anywhere after the header checks: CRC */
    size_t flips[] = {10, 12, 12 + 16 * 9, 12 + 16 * 9 + 40000, len - 4u, len - 1u};
    for (size_t k = 0; k < sizeof flips / sizeof flips[0]; k++) {
        len = make_file(9, 1u);
        file[flips[k]] ^= 0x10;
        expect_rejected(len, SEG_ERR_CRC);
    }
    /* a cell naming a class beyond the count, with a correct CRC */
    len = make_file(9, 1u);
    file[12 + 16 * 9 + 777] = 9;
    refresh_crc(len);
    expect_rejected(len, SEG_ERR_CELL);
    /* null */
    assert_int_equal(seg_table_load(&table, NULL, len), SEG_ERR_ARG);
    assert_int_equal(seg_table_load(NULL, file, len), SEG_ERR_ARG);
    assert_memory_equal(&table, &before, sizeof table);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_classify_matches_naive),
        cmocka_unit_test(test_classify_bad_args),
        cmocka_unit_test(test_load_valid),
        cmocka_unit_test(test_load_each_defect),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
