/* The program of the gdb-multiarch test: a function with a local variable to break in, step through and print. */
#include <stdio.h>

#include "bsp/bsp.h"

volatile int result;

__attribute__((noinline)) int compute(int n)
{
    int acc = 0;
    for (int i = 1; i <= n; ++i) acc += i * i;
    result = acc;
    return acc;
}

int main(void)
{
    const int r = compute(10);
    printf("compute(10) = %d\n", r);
    return r == 385 ? 0 : 1;
}
