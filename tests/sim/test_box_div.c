/* test_box_div.c - the renderer's blur divisions (host_sim/boxdiv.h) against the hardware
 * divide, exhaustively: every blur length n = 2..40 with every window sum 0..255 n, and every
 * head count c = 1..40 with every sum 0..255 c. */
#include "boxdiv.h"
#include "simtest.h"

int main(void)
{
    long bad = 0, checked = 0;
    int first_n = 0, first_sum = 0;
    for (int n = 2; n <= 40; n++) {
        const box_div_t dv = box_div_init(n);
        for (int sum = 0; sum <= 255 * n; sum++) {
            const int want = (sum + n / 2) / n;
            checked++;
            if (box_div(dv, (uint16_t)sum, dv.shift) != want && bad++ == 0) {
                first_n = n;
                first_sum = sum;
            }
        }
    }
    SIM_CHECK("box_div: (sum + n/2) / n for n = 2..40 and every sum <= 255 n", bad == 0,
              "%ld of %ld wrong, first n %d sum %d", bad, checked, first_n, first_sum);
    bad = checked = 0;
    for (int c = 1; c <= 40; c++) {
        const uint32_t m = box_head_m(c);
        for (uint32_t sum = 0; sum <= 255u * (uint32_t)c; sum++) {
            const uint32_t y = sum + (uint32_t)c / 2u;
            checked++;
            if (((y * m) >> BLUR_HEAD_L) != y / (uint32_t)c && bad++ == 0) {
                first_n = c;
                first_sum = (int)sum;
            }
        }
    }
    SIM_CHECK("box_head_m: (sum + c/2) / c for c = 1..40 and every sum <= 255 c", bad == 0,
              "%ld of %ld wrong, first c %d sum %d", bad, checked, first_n, first_sum);
    return simtest_failed != 0;
}
