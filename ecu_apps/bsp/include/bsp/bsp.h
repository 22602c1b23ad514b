/* The vECU board support package: startup, exception vectors, newlib syscalls and drivers (docs/bsp.md).
 * Include this one header. The startup code has set up stacks for every mode, VFP/NEON, .data/.bss, UART0 and
 * the VIC before main() runs in SYS mode with IRQs masked (irq_enable() to take them). */
#ifndef BSP_BSP_H
#define BSP_BSP_H

#include <stdint.h>

#include "bsp/can.h"
#include "bsp/cpu.h"
#include "bsp/memory_map.h"
#include "bsp/sysctrl.h"
#include "bsp/timer.h"
#include "bsp/uart.h"
#include "bsp/vic.h"

/* Exception kinds passed to bsp_exception. */
enum bsp_exception_kind { BSP_EXC_UNDEFINED = 1, BSP_EXC_SVC = 2, BSP_EXC_PREFETCH_ABORT = 3, BSP_EXC_DATA_ABORT = 4 };

/* Exit codes of the default exception handlers: 0xF0 + kind. */
#define BSP_EXIT_EXCEPTION(kind) (0xF0u + (unsigned)(kind))

/* Called for undefined instructions and aborts with the faulting PC and (aborts) the fault address. The default
 * prints "BSP: <kind> at PC 0x…" on UART0 and exits with BSP_EXIT_EXCEPTION(kind). Weak: firmware may replace it. */
void bsp_exception(unsigned kind, uint32_t pc, uint32_t address, uint32_t status);
/* Called for SVC #n with the caller's saved r0…r3, r12, lr in `frame`. Weak; the default reports and exits. */
void bsp_svc_handler(uint32_t number, uint32_t* frame);
/* Called for FIQs (no nesting; must not use VFP). Weak; the default does nothing. */
void bsp_fiq_handler(void);
/* Board initialisation run by the startup code before main (UART, VIC). Weak. */
void bsp_init(void);

#endif
