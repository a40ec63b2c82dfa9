/* start.S - ERS-7 image entry: no OS below us in the stub, so set up a stack, clear .bss and
 * call hal_target_main(). o32 ABI: $sp 8-byte aligned, 16 bytes of argument save area. */
    .set noreorder
    .text
    .globl _start
    .type _start, @function
_start:
    lw      $sp, hal_target_stack_top_ptr
    la      $t0, __bss_start
    la      $t1, _end
1:  beq     $t0, $t1, 2f
    nop
    sw      $zero, 0($t0)
    b       1b
    addiu   $t0, $t0, 4
2:  addiu   $sp, $sp, -16
    jal     hal_target_main
    nop
3:  b       3b              /* the main loop never returns; if it does, park here */
    nop
    .size _start, .-_start
