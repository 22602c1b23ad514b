/* newlib through the BSP: memcpy/memmove/memset/string functions, malloc, qsort and printf formatting. Prints
 * "newlib_io: N/N ok"; exits 0 when all pass. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bsp/bsp.h"

static int checks, passed;
static void check(const char* what, int ok)
{
    ++checks;
    passed += ok != 0;
    printf("%-10s %s\n", what, ok ? "ok" : "WRONG");
}

static int cmp_int(const void* a, const void* b) { return *(const int*)a - *(const int*)b; }

int main(void)
{
    static char src[4096], dst[4096];
    for (int i = 0; i < 4096; ++i) src[i] = (char)(i * 7 + 3);
    memcpy(dst, src, sizeof src);
    check("memcpy", memcmp(dst, src, sizeof src) == 0);
    memmove(dst + 1, dst, 100);
    check("memmove", dst[1] == src[0] && dst[100] == src[99]);
    memset(dst, 0x5A, 333);
    check("memset", dst[0] == 0x5A && dst[332] == 0x5A && dst[333] == src[333]);
    check("strlen", strlen("virtual ECU") == 11);
    check("strcmp", strcmp("abc", "abd") < 0 && strcmp("b", "a") > 0);
    char buf[128];
    snprintf(buf, sizeof buf, "%d|%5.2f|%x|%s|%lld", -42, 3.14159, 0xBEEFu, "str", 1234567890123ll);
    check("snprintf", strcmp(buf, "-42| 3.14|beef|str|1234567890123") == 0);
    printf("formatted: %s\n", buf);

    int* a = malloc(1000 * sizeof *a);
    check("malloc", a != NULL);
    for (int i = 0; i < 1000; ++i) a[i] = (i * 7919) % 1000;
    qsort(a, 1000, sizeof *a, cmp_int);
    int sorted = 1;
    for (int i = 0; i < 1000; ++i) sorted &= a[i] == i;
    check("qsort", sorted);
    free(a);
    char* big = malloc(1 << 20);
    check("malloc 1M", big != NULL);
    free(big);
    printf("newlib_io: %d/%d ok\n", passed, checks);
    return passed == checks ? 0 : 1;
}
