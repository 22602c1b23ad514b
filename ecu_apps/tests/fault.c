/* A deliberate guest fault (FAULT_KIND 1: data abort on an unmapped address, 2: undefined instruction,
 * 3: prefetch abort from a jump to unmapped memory, 4: a store to 0x00100000, where the ROM test maps a ROM).
 * The global label fault_insn marks the faulting
 * instruction, so a test can compare the reported PC with the ELF symbol. With FAULT_AFTER_NS it first runs that
 * long (simulated), so that a co-simulation has completed steps before the fault. */
#include <stdio.h>

#include "bsp/bsp.h"

#ifndef FAULT_KIND
#define FAULT_KIND 1
#endif

int main(void)
{
#ifdef FAULT_AFTER_NS
    while (sysctrl_time_ns() < FAULT_AFTER_NS) {
    }
#endif
    printf("about to fault (kind %d)\n", FAULT_KIND);
#if FAULT_KIND == 1
    uint32_t v;
    __asm__ volatile("ldr r1, =0x20000000\n\t"
                     ".global fault_insn\n"
                     "fault_insn:\n\t"
                     "ldr %0, [r1, #4]\n\t"
                     : "=r"(v)::"r1", "memory");
    printf("read %u: no fault?\n", (unsigned)v);
#elif FAULT_KIND == 2
    __asm__ volatile(".global fault_insn\n"
                     "fault_insn:\n\t"
                     ".word 0xe7f000f0\n\t" /* UDF */
                     ::: "memory");
    printf("no fault?\n");
#elif FAULT_KIND == 4
    __asm__ volatile("ldr r1, =0x00100000\n\t"
                     "mov r2, #1\n\t"
                     ".global fault_insn\n"
                     "fault_insn:\n\t"
                     "str r2, [r1]\n\t" ::: "r1", "r2", "memory");
    printf("no fault?\n");
#else
    __asm__ volatile("ldr r1, =0x30000000\n\t"
                     ".global fault_insn\n"
                     "fault_insn:\n\t"
                     "blx r1\n\t" ::: "r1", "lr", "memory");
    printf("no fault?\n");
#endif
    return 0;
}
