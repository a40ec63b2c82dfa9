/*
 * stride.S - self-test program for the cache model: PASSES passes over NLINES addresses
 * STRIDE bytes apart in a 64 KB-aligned .bss array, one load (or, with -DSTORE=1, one store)
 * per address. No libc, own _start, o32 exit syscall, .set noreorder: one line = one
 * instruction (lui+ori (high half, low half) build any 32-bit constant; lui+addiu with %hi/%lo (sign-adjusted) build the address).
 *
 * Parameters: -DSTRIDE=<bytes> -DNLINES=<n >= 1> -DPASSES=<p >= 1> [-DSTORE=1]
 *
 * Hand instruction count:
 *   prologue  lui/ori t2=PASSES, lui/ori t4=STRIDE               4
 *   outer     lui/addiu t0=arr, lui/ori t1=NLINES                 4      x PASSES
 *   inner     lw|sw, addiu t1-1, bnez, addu t0+=t4 (delay slot)   4      x PASSES x NLINES
 *   outer end addiu t2-1, bnez, nop (delay slot)                  3      x PASSES
 *   exit      li a0, li v0, syscall                               3
 *   total = 7 + PASSES * (7 + 4 * NLINES)
 *
 * Code: 18 instructions = 72 bytes from a 32-byte aligned start = 3 I-cache lines, which map
 * to L1/L2 sets other than the array's (the array starts at a 64 KB boundary = set 0 of both
 * L1D (128 sets) and L2 (2048 sets); the code sits a few lines after 0x400000 + headers).
 *
 * Hand cache counts (cold caches, LRU, 4 ways; L1D 128 sets x 32 B, so addresses 4096 B apart
 * share an L1D set; L2 2048 sets, 65536 B apart share an L2 set):
 *   STRIDE=32    NLINES=256 (8 KB, fits L1D)      l1d_miss = 256            l2_miss = 256 + 3
 *   STRIDE=32    NLINES=1024 (32 KB, > L1D, < L2: sequential LRU misses every time)
 *                                                 l1d_miss = 1024*PASSES    l2_miss = 1024 + 3
 *   STRIDE=4096  NLINES=4   (4 lines, one set)    l1d_miss = 4              l2_miss = 4 + 3
 *   STRIDE=4096  NLINES=5   (5 lines, one set)    l1d_miss = 5*PASSES       l2_miss = 5 + 3
 *                (LRU with 5 lines cycling through 4 ways misses every time; in L2 they
 *                 fall in 5 different sets)
 *   STRIDE=65536 NLINES=5   (5 lines, one L1 set and one L2 set)
 *                                                 l1d_miss = 5*PASSES       l2_miss = 5*PASSES + 3
 *   STRIDE=4096  NLINES=5 STORE=1: as the load case, and every eviction after the first four
 *                fills is of a dirty line: l1d_wb = 5*PASSES - 4, l2_wb = 0 (the write-backs hit
 *                their lines in L2).
 *   l1i_miss = 3 always; loads (or stores) = PASSES * NLINES.
 */
#ifndef STORE
#define STORE 0
#endif
        .bss
        .align  16
arr:    .space  STRIDE * NLINES

        .text
        .set    noreorder
        .set    noat
        .align  5
        .globl  _start
        .ent    _start
_start:
        lui     $10, ((PASSES) >> 16)
        ori     $10, $10, ((PASSES) & 0xffff)
        lui     $12, ((STRIDE) >> 16)
        ori     $12, $12, ((STRIDE) & 0xffff)
2:
        lui     $8, %hi(arr)
        addiu   $8, $8, %lo(arr)
        lui     $9, ((NLINES) >> 16)
        ori     $9, $9, ((NLINES) & 0xffff)
1:
#if STORE
        sw      $0, 0($8)
#else
        lw      $11, 0($8)
#endif
        addiu   $9, $9, -1
        bnez    $9, 1b
        addu    $8, $8, $12
        addiu   $10, $10, -1
        bnez    $10, 2b
        nop
        addiu   $4, $0, 0
        addiu   $2, $0, 4001
        syscall
        .end    _start
