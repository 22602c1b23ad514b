/* The VP's system controller: exit with a code, cycle counter, simulated time, trace port. On another platform
 * (qemu-system-arm -M versatilepb) bsp_on_vp() is false and the BSP exits through semihosting instead. */
#ifndef BSP_SYSCTRL_H
#define BSP_SYSCTRL_H

#include <stdint.h>

/* True when running on the ADAS virtual platform (the system controller answers with its ID). */
int bsp_on_vp(void);
/* Ends the simulation of this vECU with `code` (on QEMU: semihosting SYS_EXIT). */
void sysctrl_exit(uint32_t code) __attribute__((noreturn));
/* CPU cycles since reset (1 instruction = 1 cycle; idle WFI time included). 0 off the VP. */
uint64_t sysctrl_cycles(void);
/* Simulated time since reset in nanoseconds. 0 off the VP. */
uint64_t sysctrl_time_ns(void);
/* Records `value` with its simulated time on the trace port (vp: "trace_file"). */
void sysctrl_trace(uint32_t value);
/* RAM size in bytes (the platform's "ram_size"); 0 off the VP. */
uint32_t sysctrl_ram_size(void);
/* CPU clock in Hz; 0 off the VP. */
uint32_t sysctrl_clock_hz(void);

#endif
