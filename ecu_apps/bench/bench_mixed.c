/* Mixed benchmark: function calls, memcpy of small blocks, stores to arrays and structures — the guest-store
 * path that libunicorn 2.0.1 makes slow. ITERATIONS rounds, then a checksum and exit. */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "bsp/bsp.h"

#ifndef ITERATIONS
#define ITERATIONS 200000u
#endif

struct sample {
    uint32_t id;
    int32_t value[6];
    uint16_t flags;
};

static uint8_t src[512], dst[512];
static struct sample ring[64];
static uint32_t histogram[32];

__attribute__((noinline)) static uint32_t filter(const struct sample* s)
{
    int32_t sum = 0;
    for (int i = 0; i < 6; ++i) sum += s->value[i] * (i + 1);
    return (uint32_t)sum;
}

__attribute__((noinline)) static void produce(struct sample* s, uint32_t id)
{
    s->id = id;
    for (int i = 0; i < 6; ++i) s->value[i] = (int32_t)(id * 31u + (uint32_t)i);
    s->flags = (uint16_t)(id & 0xFFFFu);
}

int main(void)
{
    for (unsigned i = 0; i < sizeof src; ++i) src[i] = (uint8_t)i;
    uint32_t check = 0;
    for (uint32_t n = 0; n < ITERATIONS; ++n) {
        struct sample* s = &ring[n & 63u];
        produce(s, n);
        check += filter(s);
        memcpy(dst, src + (n & 15u), 256);
        check ^= dst[n & 255u];
        histogram[check & 31u]++;
    }
    for (unsigned i = 0; i < 32; ++i) check += histogram[i];
    printf("bench_mixed: %u iterations, checksum %08x\n", (unsigned)ITERATIONS, (unsigned)check);
    return 0;
}
