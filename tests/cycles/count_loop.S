/*
 * count_loop.S - self-test program for the cycle counter: an exactly hand-countable loop.
 * No libc, own _start, o32 Linux exit syscall. Assembled with .set noreorder so the
 * assembler inserts nothing (no delay-slot nops, no macro expansion: every line below is
 * exactly one machine instruction; `li` of a value < 32768 is a single addiu/ori).
 *
 * K (the loop trip count) is a preprocessor symbol: -DK=<n>, n >= 1.
 *
 * Hand count (every instruction executed exactly once unless noted):
 *   _start:  lui   t0, K >> 16    1
 *            ori   t0, K & 0xffff 1      t0 = K  (two instructions for any K < 2^32)
 *            move  t1, zero      1
 *   loop:    addiu t1, t1, 1     K
 *            addiu t0, t0, -1    K
 *            bnez  t0, loop      K      (branch, taken K-1 times)
 *            nop                 K      (delay slot, executed on every pass incl. the last)
 *   exit:    li    a0, 0         1
 *            li    v0, 4001      1
 *            syscall             1      (exit; does not return)
 *   total = 6 + 4*K
 * K=1: 10, K=1000: 4006, K=100000: 400006.
 * The per-iteration difference (insns(K2) - insns(K1)) / (K2 - K1) = 4 exactly.
 *
 * Cache: 6+4K instructions all lie in the .text section, which starts at a 32-byte aligned
 * address (ALIGN below) and is 10 instructions = 40 bytes long, so it spans exactly 2 lines:
 * l1i_miss = 2, l2_miss = 2 (+ 0 data accesses: loads = stores = 0, l1d_miss = 0).
 */
#ifndef K
#error "define K"
#endif
        .text
        .set    noreorder
        .set    noat
        .align  5
        .globl  _start
        .ent    _start
_start:
        lui     $8, ((K) >> 16)
        ori     $8, $8, ((K) & 0xffff)
        move    $9, $0
1:
        addiu   $9, $9, 1
        addiu   $8, $8, -1
        bnez    $8, 1b
        nop
        addiu   $4, $0, 0
        addiu   $2, $0, 4001
        syscall
        .end    _start
