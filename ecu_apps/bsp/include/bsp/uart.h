/* PL011 UART0 driver (polled transmit; newlib's stdout/stderr go here through _write). */
#ifndef BSP_UART_H
#define BSP_UART_H

#include <stddef.h>

/* 115200 8N1, FIFOs on, transmitter and receiver enabled. Called by the startup code. */
void uart_init(void);
void uart_putc(char c);
void uart_write(const char* s, size_t n);
void uart_puts(const char* s);
/* The next received byte, or -1 if none is waiting. */
int uart_getc(void);
/* Writes `v` as 8 hex digits (no printf: safe in fault handlers). */
void uart_put_hex(unsigned v);

#endif
