/* Compute-bound benchmark: integer arithmetic in registers (LCG, xorshift, multiply-accumulate), no memory
 * traffic in the loop. ITERATIONS iterations, then the checksum is printed and the firmware exits, so the same
 * ELF runs under qemu-system-arm for the reference (bench/vp). */
#include <stdint.h>
#include <stdio.h>

#include "bsp/bsp.h"

#ifndef ITERATIONS
#define ITERATIONS 100000000u
#endif

int main(void)
{
    uint32_t x = 12345, y = 0x9E3779B9u, acc = 0;
    for (uint32_t i = 0; i < ITERATIONS; ++i) {
        x = x * 1664525u + 1013904223u;
        y ^= y << 13;
        y ^= y >> 17;
        y ^= y << 5;
        acc += (x >> 7) ^ y;
    }
    printf("bench_compute: %u iterations, checksum %08x\n", (unsigned)ITERATIONS, (unsigned)acc);
    return 0;
}
