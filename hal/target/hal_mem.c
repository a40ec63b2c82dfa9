/*
 * hal_mem.c - the only libc the firmware may use on the robot: memcpy, memset, memmove.
 *
 * Compiled with -fno-tree-loop-distribute-patterns (see the Makefile), otherwise gcc turns these
 * very loops back into calls to themselves. Word-at-a-time when both pointers are aligned: the
 * firmware copies whole structs (filter banks, packets), rarely single bytes.
 */
#include <stdint.h>
#include <string.h>

void *memcpy(void *dst, const void *src, size_t n)
{
    uint8_t *d = dst;
    const uint8_t *s = src;
    if ((((uintptr_t)d | (uintptr_t)s) & 3u) == 0) {
        for (; n >= 4; n -= 4, d += 4, s += 4) {
            *(uint32_t *)(void *)d = *(const uint32_t *)(const void *)s;
        }
    }
    while (n-- > 0) {
        *d++ = *s++;
    }
    return dst;
}

void *memmove(void *dst, const void *src, size_t n)
{
    uint8_t *d = dst;
    const uint8_t *s = src;
    if (d < s) {
        while (n-- > 0) {
            *d++ = *s++;
        }
    } else if (d > s) {
        d += n;
        s += n;
        while (n-- > 0) {
            *--d = *--s;
        }
    }
    return dst;
}

void *memset(void *dst, int c, size_t n)
{
    uint8_t *d = dst;
    uint8_t byte = (uint8_t)c;
    if ((((uintptr_t)d) & 3u) == 0) {
        uint32_t word = byte * 0x01010101u;
        for (; n >= 4; n -= 4, d += 4) {
            *(uint32_t *)(void *)d = word;
        }
    }
    while (n-- > 0) {
        *d++ = byte;
    }
    return dst;
}
