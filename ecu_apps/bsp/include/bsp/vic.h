/* PL190 vectored interrupt controller driver. Handlers are plain C functions; the BSP's IRQ entry reads the
 * vector address (which acknowledges the interrupt), re-enables IRQs so that higher priorities can nest, calls
 * the handler and then writes VICVECTADDR (end of interrupt). Slot 0 is the highest priority. */
#ifndef BSP_VIC_H
#define BSP_VIC_H

typedef void (*irq_handler)(void);

/* Disables every source, clears software interrupts and vector slots, installs a default (spurious) handler.
 * Called by the startup code. */
void vic_init(void);
/* Installs `handler` for `source` in vectored slot `priority` (0…15, 0 highest) and enables the source. */
void vic_attach(unsigned source, unsigned priority, irq_handler handler);
/* The handler for sources without a vectored slot (lowest priority). */
void vic_set_default(irq_handler handler);
void vic_enable(unsigned source);
void vic_disable(unsigned source);
/* Routes `source` to FIQ (1) or IRQ (0). */
void vic_select_fiq(unsigned source, int fiq);
/* Raises / clears a software interrupt on `source`. */
void vic_soft_raise(unsigned source);
void vic_soft_clear(unsigned source);

#endif
