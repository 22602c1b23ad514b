/* CPU helpers for ARMv7-A firmware: interrupt masking, WFI, memory-mapped register access. */
#ifndef BSP_CPU_H
#define BSP_CPU_H

#include <stdint.h>

/* Memory-mapped register access. */
#define REG32(addr) (*(volatile uint32_t*)(uintptr_t)(addr))

/* Masks IRQs and returns the previous CPSR (for irq_restore). */
static inline uint32_t irq_save(void)
{
    uint32_t cpsr;
    __asm__ volatile("mrs %0, cpsr\n\tcpsid i" : "=r"(cpsr)::"memory");
    return cpsr;
}
/* Restores the IRQ mask saved by irq_save. */
static inline void irq_restore(uint32_t cpsr)
{
    if (!(cpsr & 0x80u)) __asm__ volatile("cpsie i" ::: "memory");
}
static inline void irq_enable(void) { __asm__ volatile("cpsie i" ::: "memory"); }
static inline void irq_disable(void) { __asm__ volatile("cpsid i" ::: "memory"); }
static inline void fiq_enable(void) { __asm__ volatile("cpsie f" ::: "memory"); }
/* Sleeps until an interrupt is pending (on the VP: simulated time skips ahead to the next event). */
static inline void wfi(void) { __asm__ volatile("wfi" ::: "memory"); }
/* The current processor mode (CPSR[4:0]). */
static inline uint32_t cpu_mode(void)
{
    uint32_t cpsr;
    __asm__ volatile("mrs %0, cpsr" : "=r"(cpsr));
    return cpsr & 0x1Fu;
}

#endif
