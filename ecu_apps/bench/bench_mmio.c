/* MMIO cost: a loop that reads and writes the system controller's SCRATCH register (each access leaves the
 * translated code for a libunicorn MMIO callback and a TLM b_transport). Runs until the benchmark's time limit. */
#include <stdint.h>

#include "bsp/bsp.h"

int main(void)
{
    volatile uint32_t* scratch = (volatile uint32_t*)(SYSCTRL_BASE + SYSCTRL_SCRATCH);
    uint32_t acc = 0;
    for (;;) {
        acc += *scratch;
        *scratch = acc + 1;
    }
}
