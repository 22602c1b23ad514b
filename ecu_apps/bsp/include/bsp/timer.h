/* SP804 timers 0…3 (two dual timers). Ticks are TIMCLK periods: 1 µs on the Versatile PB. Timers 0 and 1
 * share VIC source IRQ_TIMER01, timers 2 and 3 share IRQ_TIMER23 (timer_irq_source). */
#ifndef BSP_TIMER_H
#define BSP_TIMER_H

#include <stdint.h>

#include "bsp/vic.h"

/* Interrupts every `ticks` ticks (32-bit, prescale 1) until stopped. */
void timer_start_periodic(unsigned timer, uint32_t ticks);
/* A periodic tick: installs `handler` for the timer's VIC source in slot `priority` (vic_attach), then starts the
 * timer (timer_start_periodic). The handler acknowledges each tick with timer_clear_irq(timer). */
void timer_start_periodic_irq(unsigned timer, uint32_t ticks, unsigned priority, irq_handler handler);
/* One interrupt after `ticks` ticks. */
void timer_start_oneshot(unsigned timer, uint32_t ticks);
void timer_stop(unsigned timer);
/* Acknowledges the timer's interrupt (write TimerXIntClr). */
void timer_clear_irq(unsigned timer);
/* True if the timer's masked interrupt is pending. */
int timer_irq_pending(unsigned timer);
/* The current counter value. */
uint32_t timer_value(unsigned timer);
/* The VIC source of a timer. */
unsigned timer_irq_source(unsigned timer);

#endif
