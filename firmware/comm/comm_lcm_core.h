/*
 * comm_lcm_core.h - the LCM primitives that lcm-gen's C output calls, for the firmware:
 * integers only, no heap, no OS header (replaces <lcm/lcm_coretypes.h>, see comm.mk).
 *
 * Wire format (LCM type specification, "Encoding"): an 8-byte big-endian fingerprint, then the
 * fields in declaration order, each integer big-endian two's complement, fixed arrays as their
 * elements in order. Every decoder checks the remaining length first and returns -1 (nothing
 * read) when the buffer is short, so a truncated packet cannot be read past its end.
 * Only the integer types are provided: a .lcm type with float, double, string or boolean
 * fields fails to compile here, on purpose.
 */
#ifndef COMM_LCM_CORE_H
#define COMM_LCM_CORE_H

#include <stddef.h>
#include <stdint.h>

/* The recursion guard lcm-gen threads through nested types' fingerprint computation. */
typedef struct ___lcm_hash_ptr __lcm_hash_ptr;
struct ___lcm_hash_ptr {
    const __lcm_hash_ptr *parent;
    void *v;
};

/* Big-endian store / load of the low `n` bytes of v (n = 1, 2, 4, 8). */
static inline void comm_lcm_put_be(uint8_t *b, uint64_t v, int n)
{
    for (int i = n - 1; i >= 0; i--) {
        b[i] = (uint8_t)(v & 0xFFu);
        v >>= 8;
    }
}

static inline uint64_t comm_lcm_get_be(const uint8_t *b, int n)
{
    uint64_t v = 0;
    for (int i = 0; i < n; i++) {
        v = (v << 8) | b[i];
    }
    return v;
}

/* One family per integer width. Return values follow LCM: bytes used, or -1. */
#define COMM_LCM_INT_TYPE(T, N, UT)                                                                      \
    static inline uint64_t __##T##_hash_recursive(const __lcm_hash_ptr *p)                               \
    {                                                                                                    \
        (void)p;                                                                                         \
        return 0;                                                                                        \
    }                                                                                                    \
    static inline int __##T##_encoded_array_size(const T *p, int elements)                               \
    {                                                                                                    \
        (void)p;                                                                                         \
        return (N)*elements;                                                                             \
    }                                                                                                    \
    static inline int __##T##_encode_array(void *_buf, int offset, int maxlen, const T *p, int elements) \
    {                                                                                                    \
        if (elements < 0 || offset < 0 || maxlen < (N)*elements) {                                       \
            return -1;                                                                                   \
        }                                                                                                \
        uint8_t *b = (uint8_t *)_buf + offset;                                                           \
        for (int e = 0; e < elements; e++) {                                                             \
            comm_lcm_put_be(b + (N)*e, (uint64_t)(UT)p[e], (N));                                         \
        }                                                                                                \
        return (N)*elements;                                                                             \
    }                                                                                                    \
    static inline int __##T##_decode_array(const void *_buf, int offset, int maxlen, T *p, int elements) \
    {                                                                                                    \
        if (elements < 0 || offset < 0 || maxlen < (N)*elements) {                                       \
            return -1;                                                                                   \
        }                                                                                                \
        const uint8_t *b = (const uint8_t *)_buf + offset;                                               \
        for (int e = 0; e < elements; e++) {                                                             \
            /* two's complement: the unsigned pattern converted back is the signed value */              \
            UT u = (UT)comm_lcm_get_be(b + (N)*e, (N));                                                  \
            p[e] = (T)u;                                                                                 \
        }                                                                                                \
        return (N)*elements;                                                                             \
    }                                                                                                    \
    static inline int __##T##_decode_array_cleanup(T *p, int elements)                                   \
    {                                                                                                    \
        (void)p;                                                                                         \
        (void)elements;                                                                                  \
        return 0;                                                                                        \
    }                                                                                                    \
    static inline int __##T##_clone_array(const T *p, T *q, int elements)                                \
    {                                                                                                    \
        for (int e = 0; e < elements; e++) {                                                             \
            q[e] = p[e];                                                                                 \
        }                                                                                                \
        return 0;                                                                                        \
    }

COMM_LCM_INT_TYPE(int8_t, 1, uint8_t)
COMM_LCM_INT_TYPE(int16_t, 2, uint16_t)
COMM_LCM_INT_TYPE(int32_t, 4, uint32_t)
COMM_LCM_INT_TYPE(int64_t, 8, uint64_t)

#undef COMM_LCM_INT_TYPE

#endif /* COMM_LCM_CORE_H */
