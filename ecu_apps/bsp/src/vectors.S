/* Exception vectors, reset/startup and exception entries of the vECU BSP (docs/bsp.md). ARM state. */
#include "bsp/memory_map.h"

    .syntax unified
    .arm

/* ---- vector table (at 0; VBAR points here) ------------------------------------------------------------------ */
    .section .vectors, "ax"
    .global _vectors
_vectors:
    ldr pc, reset_addr
    ldr pc, undef_addr
    ldr pc, svc_addr
    ldr pc, pabt_addr
    ldr pc, dabt_addr
    nop
    ldr pc, irq_addr
    ldr pc, fiq_addr
reset_addr: .word _reset
undef_addr: .word _undef_entry
svc_addr:   .word _svc_entry
pabt_addr:  .word _pabt_entry
dabt_addr:  .word _dabt_entry
irq_addr:   .word _irq_entry
fiq_addr:   .word _fiq_entry

    .text
/* ---- reset -------------------------------------------------------------------------------------------------- */
    .global _reset
    .type _reset, %function
_reset:
    /* A stack for every exception mode; main() runs in SYS mode (privileged, the USR register set), IRQ/FIQ
       masked. Interrupt handlers run on the SYS stack too (see _irq_entry), so nesting needs no IRQ stack. */
    msr cpsr_c, #0xD1
    ldr sp, =__fiq_stack_top
    msr cpsr_c, #0xD2
    ldr sp, =__irq_stack_top
    msr cpsr_c, #0xD7
    ldr sp, =__abt_stack_top
    msr cpsr_c, #0xDB
    ldr sp, =__und_stack_top
    msr cpsr_c, #0xD3
    ldr sp, =__svc_stack_top
    msr cpsr_c, #0xDF
    ldr sp, =__sys_stack_top

    /* Vectors at VBAR (SCTLR.V = 0), VBAR = our table. */
    ldr r0, =_vectors
    mcr p15, 0, r0, c12, c0, 0
    mrc p15, 0, r0, c1, c0, 0
    bic r0, r0, #(1 << 13)
    mcr p15, 0, r0, c1, c0, 0

    /* VFP/NEON: full access to cp10/cp11 (CPACR), then FPEXC.EN. */
    mrc p15, 0, r0, c1, c0, 2
    orr r0, r0, #(0xF << 20)
    mcr p15, 0, r0, c1, c0, 2
    isb
    mov r0, #(1 << 30)
    vmsr fpexc, r0

    /* .data from its load address (nothing to do when the loader put it in place), .bss zeroed. */
    ldr r0, =__data_load
    ldr r1, =__data_start
    ldr r2, =__data_end
    cmp r0, r1
    beq 2f
1:  cmp r1, r2
    ldrlo r3, [r0], #4
    strlo r3, [r1], #4
    blo 1b
2:  ldr r1, =__bss_start
    ldr r2, =__bss_end
    mov r3, #0
3:  cmp r1, r2
    strlo r3, [r1], #4
    blo 3b

    bl bsp_init
    bl __libc_init_array
    mov r0, #0
    mov r1, #0
    bl main
    bl exit
    b .
    .size _reset, . - _reset

/* ---- IRQ: nested, through the VIC's vector address ---------------------------------------------------------- */
    .global _irq_entry
    .type _irq_entry, %function
_irq_entry:
    sub lr, lr, #4
    srsdb sp!, #0x1F            /* LR_irq and SPSR_irq onto the SYS stack */
    cps #0x1F                   /* SYS mode, IRQs still masked */
    push {r0-r3, r12, lr}       /* AAPCS caller-saved registers and the interrupted code's LR */
    and r1, sp, #4              /* 8-byte stack alignment for the C handler */
    sub sp, sp, r1
    vmrs r2, fpscr
    push {r1, r2}
    vpush {d0-d7}               /* caller-saved VFP/NEON registers: handlers may use floating point */
    vpush {d16-d31}
    ldr r0, =(VIC_BASE + 0x30)
    ldr r0, [r0]                /* VICVECTADDR: acknowledges; the VIC masks this priority and lower ones */
    cpsie i                     /* higher priorities may now interrupt the handler */
    cmp r0, #0
    blxne r0
    cpsid i
    ldr r0, =(VIC_BASE + 0x30)
    str r0, [r0]                /* end of interrupt: the VIC returns to the previous priority */
    bl bsp_irq_exit             /* IRQs masked; an OS may switch tasks here (weak, default: nothing) */
    vpop {d16-d31}
    vpop {d0-d7}
    pop {r1, r2}
    vmsr fpscr, r2
    add sp, sp, r1
    pop {r0-r3, r12, lr}
    rfeia sp!                   /* PC and CPSR back from the SYS stack */
    .size _irq_entry, . - _irq_entry

/* ---- FIQ: not nested, handler must not use VFP -------------------------------------------------------------- */
    .type _fiq_entry, %function
_fiq_entry:
    sub lr, lr, #4
    push {r0-r5, r12, lr}
    bl bsp_fiq_handler
    pop {r0-r5, r12, lr}
    movs pc, lr
    .size _fiq_entry, . - _fiq_entry

/* ---- SVC: bsp_svc_handler(number, frame) -------------------------------------------------------------------- */
    .type _svc_entry, %function
_svc_entry:
    push {r0-r3, r12, lr}
    mov r1, sp
    mrs r2, spsr
    tst r2, #0x20               /* caller in Thumb state? */
    ldrhne r0, [lr, #-2]
    bicne r0, r0, #0xFF00
    ldreq r0, [lr, #-4]
    biceq r0, r0, #0xFF000000
    and r3, sp, #4
    sub sp, sp, r3
    push {r2, r3}
    bl bsp_svc_handler
    pop {r2, r3}
    add sp, sp, r3
    msr spsr_cxsf, r2
    pop {r0-r3, r12, lr}
    movs pc, lr
    .size _svc_entry, . - _svc_entry

/* ---- undefined instruction and aborts: bsp_exception(kind, pc, address, status) ----------------------------- */
    .type _undef_entry, %function
_undef_entry:
    mrs r3, spsr
    tst r3, #0x20
    subne r1, lr, #2
    subeq r1, lr, #4
    mov r0, #1
    mov r2, #0
    mov r3, #0
    b bsp_exception_entry
    .size _undef_entry, . - _undef_entry

    .type _pabt_entry, %function
_pabt_entry:
    sub r1, lr, #4
    mrc p15, 0, r2, c6, c0, 2   /* IFAR */
    mrc p15, 0, r3, c5, c0, 1   /* IFSR */
    mov r0, #3
    b bsp_exception_entry
    .size _pabt_entry, . - _pabt_entry

    .type _dabt_entry, %function
_dabt_entry:
    sub r1, lr, #8
    mrc p15, 0, r2, c6, c0, 0   /* DFAR */
    mrc p15, 0, r3, c5, c0, 0   /* DFSR */
    mov r0, #4
    b bsp_exception_entry
    .size _dabt_entry, . - _dabt_entry

    .type bsp_exception_entry, %function
bsp_exception_entry:
    bic sp, sp, #7
    bl bsp_exception
    b .                         /* bsp_exception does not return by default */
    .size bsp_exception_entry, . - bsp_exception_entry
