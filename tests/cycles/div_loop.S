/*
 * div_loop.S - self-test for the cycle counter's divide count: K iterations, one DIVU each.
 * .set noreorder; every line is one machine instruction ("divu $0, rs, rt" is the raw
 * instruction, not the assembler's checking macro).
 *
 * Hand count:
 *   _start:  lui   t0, K >> 16     1
 *            ori   t0, K & 0xffff  1
 *            addiu t1, zero, 7     1
 *   loop:    divu  zero, t0, t1    K      <- the only divide
 *            addiu t0, t0, -1      K
 *            bnez  t0, loop        K
 *            nop                   K      (delay slot)
 *   exit:    li a0, 0; li v0, 4001; syscall   3
 *   insns = 6 + 4*K, divs = K.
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
        addiu   $9, $0, 7
1:
        divu    $0, $8, $9
        addiu   $8, $8, -1
        bnez    $8, 1b
        nop
        addiu   $4, $0, 0
        addiu   $2, $0, 4001
        syscall
        .end    _start
