/* The smallest firmware: no BSP, writes 42 to the system controller's EXIT register. */
    .syntax unified
    .arm
    .global _start
_start:
    ldr r0, =0x10000000     /* SYSCTRL_BASE */
    mov r1, #42
    str r1, [r0, #8]        /* SYSCTRL_EXIT */
    b .
    .ltorg
