/* Task context switch of the OSEK kernel (os_kernel.c). SYS mode, IRQs masked by the caller.
 *
 * A saved context on a task's stack, from the saved SP upwards: FPSCR and a pad word, d8–d15, r4–r12, lr
 * (the AAPCS callee-saved registers; the caller-saved ones are on the stack already: saved by the C caller or by
 * the BSP's IRQ entry). 112 bytes, so the stack stays 8-byte aligned. */
    .syntax unified
    .arm
    .text

/* void osek_switch(uint32_t** save, uint32_t* load): saves the context into *save (unless save is NULL) and
   resumes the one saved at `load`. */
    .global osek_switch
    .type osek_switch, %function
osek_switch:
    cmp r0, #0
    beq 1f
    push {r4-r12, lr}
    vpush {d8-d15}
    vmrs r2, fpscr
    push {r2, r3}
    str sp, [r0]
1:  mov sp, r1
    pop {r2, r3}
    vmsr fpscr, r2
    vpop {d8-d15}
    pop {r4-r12, pc}
    .size osek_switch, . - osek_switch

/* void osek_start(uint32_t** save, uint32_t* stack_top): saves the context into *save (unless NULL) and starts
   a task activation on the fresh stack `stack_top` (osek_task_entry never returns). */
    .global osek_start
    .type osek_start, %function
osek_start:
    cmp r0, #0
    beq 1f
    push {r4-r12, lr}
    vpush {d8-d15}
    vmrs r2, fpscr
    push {r2, r3}
    str sp, [r0]
1:  bic sp, r1, #7
    mov lr, #0                  /* end of the call chain for debuggers */
    b osek_task_entry
    .size osek_start, . - osek_start
