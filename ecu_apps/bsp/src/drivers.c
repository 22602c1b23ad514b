/* UART0 (PL011), VIC (PL190) and timer (SP804) drivers. */
#include "bsp/bsp.h"

/* ---- PL011 -------------------------------------------------------------------------------------------------- */
#define UART_DR (UART0_BASE + 0x000)
#define UART_FR (UART0_BASE + 0x018)
#define UART_IBRD (UART0_BASE + 0x024)
#define UART_FBRD (UART0_BASE + 0x028)
#define UART_LCR_H (UART0_BASE + 0x02C)
#define UART_CR (UART0_BASE + 0x030)
#define UART_IMSC (UART0_BASE + 0x038)
#define UART_ICR (UART0_BASE + 0x044)
#define UART_FR_RXFE (1u << 4)
#define UART_FR_TXFF (1u << 5)

void uart_init(void)
{
    REG32(UART_CR) = 0;              /* disable while configuring */
    REG32(UART_IBRD) = 13;           /* 115200 baud from the PB's 24 MHz UARTCLK: 13 + 1/64 … */
    REG32(UART_FBRD) = 1;
    REG32(UART_LCR_H) = (3u << 5) | (1u << 4); /* 8 bits, FIFOs on */
    REG32(UART_IMSC) = 0;
    REG32(UART_ICR) = 0x7FF;
    REG32(UART_CR) = (1u << 0) | (1u << 8) | (1u << 9); /* UARTEN, TXE, RXE */
}

void uart_putc(char c)
{
    while (REG32(UART_FR) & UART_FR_TXFF) {
    }
    REG32(UART_DR) = (uint32_t)(unsigned char)c;
}

void uart_write(const char* s, size_t n)
{
    for (size_t i = 0; i < n; ++i) uart_putc(s[i]);
}

void uart_puts(const char* s)
{
    while (*s) uart_putc(*s++);
}

int uart_getc(void)
{
    if (REG32(UART_FR) & UART_FR_RXFE) return -1;
    return (int)(REG32(UART_DR) & 0xFFu);
}

void uart_put_hex(unsigned v)
{
    for (int shift = 28; shift >= 0; shift -= 4) uart_putc("0123456789abcdef"[(v >> shift) & 0xFu]);
}

/* ---- PL190 -------------------------------------------------------------------------------------------------- */
#define VIC_INTSELECT (VIC_BASE + 0x00C)
#define VIC_INTENABLE (VIC_BASE + 0x010)
#define VIC_INTENCLEAR (VIC_BASE + 0x014)
#define VIC_SOFTINT (VIC_BASE + 0x018)
#define VIC_SOFTINTCLEAR (VIC_BASE + 0x01C)
#define VIC_VECTADDR (VIC_BASE + 0x030)
#define VIC_DEFVECTADDR (VIC_BASE + 0x034)
#define VIC_VECTADDRN(n) (VIC_BASE + 0x100 + 4u * (n))
#define VIC_VECTCNTLN(n) (VIC_BASE + 0x200 + 4u * (n))

static void spurious_irq(void) {}

void vic_init(void)
{
    REG32(VIC_INTENCLEAR) = 0xFFFFFFFFu;
    REG32(VIC_SOFTINTCLEAR) = 0xFFFFFFFFu;
    REG32(VIC_INTSELECT) = 0;
    for (unsigned i = 0; i < 16; ++i) {
        REG32(VIC_VECTCNTLN(i)) = 0;
        REG32(VIC_VECTADDRN(i)) = 0;
    }
    REG32(VIC_DEFVECTADDR) = (uint32_t)(uintptr_t)&spurious_irq;
    /* Unwind any priority left in service (e.g. after a debugger restart). */
    for (unsigned i = 0; i < 17; ++i) REG32(VIC_VECTADDR) = 0;
}

void vic_attach(unsigned source, unsigned priority, irq_handler handler)
{
    REG32(VIC_VECTADDRN(priority)) = (uint32_t)(uintptr_t)handler;
    REG32(VIC_VECTCNTLN(priority)) = (1u << 5) | (source & 0x1Fu);
    vic_enable(source);
}

void vic_set_default(irq_handler handler) { REG32(VIC_DEFVECTADDR) = (uint32_t)(uintptr_t)handler; }
void vic_enable(unsigned source) { REG32(VIC_INTENABLE) = 1u << source; }
void vic_disable(unsigned source) { REG32(VIC_INTENCLEAR) = 1u << source; }
void vic_select_fiq(unsigned source, int fiq)
{
    if (fiq) REG32(VIC_INTSELECT) |= 1u << source;
    else REG32(VIC_INTSELECT) &= ~(1u << source);
}
void vic_soft_raise(unsigned source) { REG32(VIC_SOFTINT) = 1u << source; }
void vic_soft_clear(unsigned source) { REG32(VIC_SOFTINTCLEAR) = 1u << source; }

/* ---- SP804 -------------------------------------------------------------------------------------------------- */
#define TIMER_LOAD 0x00u
#define TIMER_VALUE 0x04u
#define TIMER_CONTROL 0x08u
#define TIMER_INTCLR 0x0Cu
#define TIMER_MIS 0x14u
#define TIMER_CTL_ENABLE (1u << 7)
#define TIMER_CTL_PERIODIC (1u << 6)
#define TIMER_CTL_INTEN (1u << 5)
#define TIMER_CTL_32BIT (1u << 1)
#define TIMER_CTL_ONESHOT (1u << 0)

static uint32_t timer_base(unsigned t) { return (t < 2 ? TIMER01_BASE : TIMER23_BASE) + ((t & 1u) ? 0x20u : 0u); }

unsigned timer_irq_source(unsigned t) { return t < 2 ? IRQ_TIMER01 : IRQ_TIMER23; }

void timer_start_periodic(unsigned t, uint32_t ticks)
{
    const uint32_t b = timer_base(t);
    REG32(b + TIMER_CONTROL) = 0;
    REG32(b + TIMER_INTCLR) = 1;
    REG32(b + TIMER_LOAD) = ticks;
    REG32(b + TIMER_CONTROL) = TIMER_CTL_ENABLE | TIMER_CTL_PERIODIC | TIMER_CTL_INTEN | TIMER_CTL_32BIT;
}

void timer_start_periodic_irq(unsigned t, uint32_t ticks, unsigned priority, irq_handler handler)
{
    vic_attach(timer_irq_source(t), priority, handler);
    timer_start_periodic(t, ticks);
}

void timer_start_oneshot(unsigned t, uint32_t ticks)
{
    const uint32_t b = timer_base(t);
    REG32(b + TIMER_CONTROL) = 0;
    REG32(b + TIMER_INTCLR) = 1;
    REG32(b + TIMER_LOAD) = ticks;
    REG32(b + TIMER_CONTROL) = TIMER_CTL_ENABLE | TIMER_CTL_ONESHOT | TIMER_CTL_INTEN | TIMER_CTL_32BIT;
}

void timer_stop(unsigned t) { REG32(timer_base(t) + TIMER_CONTROL) = 0; }
void timer_clear_irq(unsigned t) { REG32(timer_base(t) + TIMER_INTCLR) = 1; }
int timer_irq_pending(unsigned t) { return REG32(timer_base(t) + TIMER_MIS) & 1u; }
uint32_t timer_value(unsigned t) { return REG32(timer_base(t) + TIMER_VALUE); }
