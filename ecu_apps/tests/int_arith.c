/* Integer arithmetic with known results: hardware divide, 64-bit arithmetic (libgcc), bit operations. Prints one
 * line per check and "int_arith: N/N ok"; exits 0 when every check passes. */
#include <inttypes.h>
#include <stdio.h>
#include <string.h>

#include "bsp/bsp.h"

static int checks, passed;

static void check_u64(const char* what, uint64_t got, uint64_t want)
{
    ++checks;
    if (got == want) ++passed;
    printf("%-16s %llu %s\n", what, (unsigned long long)got, got == want ? "ok" : "WRONG");
}

/* volatile inputs: the compiler must not fold the arithmetic away */
static volatile int32_t a = 1234567, b = -89;
static volatile uint32_t c = 0xDEADBEEF;
static volatile uint64_t big = 0x0123456789ABCDEFull;

static uint32_t crc32(const char* s)
{
    uint32_t crc = 0xFFFFFFFFu;
    for (; *s; ++s) {
        crc ^= (uint8_t)*s;
        for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}

static int primes_below(int n)
{
    int count = 0;
    for (int i = 2; i < n; ++i) {
        int prime = 1;
        for (int d = 2; d * d <= i; ++d)
            if (i % d == 0) {
                prime = 0;
                break;
            }
        count += prime;
    }
    return count;
}

static uint64_t fib(unsigned n)
{
    uint64_t x = 0, y = 1;
    while (n--) {
        const uint64_t t = x + y;
        x = y;
        y = t;
    }
    return x;
}

int main(void)
{
    check_u64("mul", (uint64_t)(int64_t)(a * b), (uint64_t)(int64_t)-109876463);
    check_u64("sdiv", (uint64_t)(int64_t)(a / b), (uint64_t)(int64_t)-13871);
    check_u64("smod", (uint64_t)(int64_t)(a % b), (uint64_t)(int64_t)48);
    check_u64("udiv", c / 7u, 533704079u);
    check_u64("u64 mul", big * 3u, 0x0369D0369D0369CDull);
    check_u64("u64 div", big / 1000u, 81985529216486ull);
    check_u64("u64 mod", big % 1000u, 895u);
    check_u64("clz", (uint64_t)__builtin_clz(c >> 5), 5u);
    check_u64("popcount", (uint64_t)__builtin_popcount(c), 24u);
    check_u64("bswap", __builtin_bswap32(c), 0xEFBEADDEu);
    check_u64("crc32", crc32("The quick brown fox jumps over the lazy dog"), 0x414FA339u);
    check_u64("primes<10000", (uint64_t)primes_below(10000), 1229u);
    check_u64("fib(90)", fib(90), 2880067194370816120ull);
    printf("int_arith: %d/%d ok\n", passed, checks);
    return passed == checks ? 0 : 1;
}
