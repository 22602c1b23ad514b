/* Prints a greeting with the vECU's clock and a little arithmetic; used for two vECUs at once. */
#include <stdio.h>

#include "bsp/bsp.h"

int main(void)
{
    unsigned sum = 0;
    for (unsigned i = 0; i < 100000; ++i) sum += i ^ (sum >> 3);
    printf("hello from a %u MHz vECU, sum %u\n", (unsigned)(sysctrl_clock_hz() / 1000000u), sum);
    return 0;
}
