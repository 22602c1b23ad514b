/* Known instruction counts for the exact-counting test (tests/vp/test_cpu.cpp):
 * 12 + 4·ARM_ITERS + 4·THUMB_ITERS instructions up to and including the exit. An ARM loop, then a Thumb-2 loop
 * mixing 16- and 32-bit encodings (libunicorn reports block sizes in bytes, so Thumb needs decoding). */
    .syntax unified
    .arm
    .global _start
    .equ ARM_ITERS, 100000
    .equ THUMB_ITERS, 50000
_start:
    mov r0, #0                  /* 1 */
    ldr r1, =ARM_ITERS          /* 2 */
    mov r2, #0                  /* 3 */
arm_loop:                       /* 4 per iteration */
    add r0, r0, #1
    add r2, r2, r0
    subs r1, r1, #1
    bne arm_loop
    ldr r3, =thumb_part + 1     /* 1 */
    blx r3                      /* 2: to Thumb */
    ldr r4, =0x10000000         /* 1: SYSCTRL_BASE */
    mov r5, #0                  /* 2 */
    str r5, [r4, #8]            /* 3: EXIT = 0 */
    b .                         /* 4: same block as the store, runs once */
    .ltorg

    .thumb
    .thumb_func
thumb_part:
    movs r6, #0                 /* 1: 16-bit */
    movw r7, #THUMB_ITERS       /* 2: 32-bit */
thumb_loop:                     /* 4 per iteration */
    adds r6, #1                 /* 16-bit */
    add.w r2, r2, r6            /* 32-bit */
    subs r7, #1                 /* 16-bit */
    bne thumb_loop              /* 16-bit */
    bx lr                       /* 1 */
