/* Board initialisation, the system controller and the default exception handlers. */
#include "bsp/bsp.h"

static int on_vp = -1;

int bsp_on_vp(void)
{
    if (on_vp < 0) on_vp = REG32(SYSCTRL_BASE + SYSCTRL_ID) == SYSCTRL_ID_VALUE;
    return on_vp;
}

/* ARM semihosting (QEMU with -semihosting): SYS_EXIT with an ADP stop reason. */
static void semihosting_exit(uint32_t code)
{
    register uint32_t op __asm__("r0") = 0x18;                            /* SYS_EXIT */
    register uint32_t reason __asm__("r1") = code == 0 ? 0x20026u : 0x20023u; /* ApplicationExit / RunTimeErrorUnknown */
    __asm__ volatile("svc 0x123456" : : "r"(op), "r"(reason) : "memory");
}

void sysctrl_exit(uint32_t code)
{
    if (bsp_on_vp()) REG32(SYSCTRL_BASE + SYSCTRL_EXIT) = code;
    else semihosting_exit(code);
    for (;;) wfi(); /* the VP stops this CPU at the write; elsewhere, park */
}

uint64_t sysctrl_cycles(void)
{
    if (!bsp_on_vp()) return 0;
    const uint32_t lo = REG32(SYSCTRL_BASE + SYSCTRL_CYCLE_LO); /* latches the high word */
    return ((uint64_t)REG32(SYSCTRL_BASE + SYSCTRL_CYCLE_HI) << 32) | lo;
}

uint64_t sysctrl_time_ns(void)
{
    if (!bsp_on_vp()) return 0;
    const uint32_t lo = REG32(SYSCTRL_BASE + SYSCTRL_TIME_LO);
    return ((uint64_t)REG32(SYSCTRL_BASE + SYSCTRL_TIME_HI) << 32) | lo;
}

void sysctrl_trace(uint32_t value)
{
    if (bsp_on_vp()) REG32(SYSCTRL_BASE + SYSCTRL_TRACE) = value;
}

uint32_t sysctrl_ram_size(void) { return bsp_on_vp() ? REG32(SYSCTRL_BASE + SYSCTRL_RAM_SIZE) : 0; }
uint32_t sysctrl_clock_hz(void) { return bsp_on_vp() ? REG32(SYSCTRL_BASE + SYSCTRL_CLOCK_HZ) : 0; }

__attribute__((weak)) void bsp_init(void)
{
    uart_init();
    vic_init();
}

static const char* const exception_names[] = {"?", "undefined instruction", "SVC", "prefetch abort", "data abort"};

__attribute__((weak)) void bsp_exception(unsigned kind, uint32_t pc, uint32_t address, uint32_t status)
{
    /* No printf here: the C library may be what faulted. */
    uart_puts("\nBSP: ");
    uart_puts(kind < 5 ? exception_names[kind] : "exception");
    uart_puts(" at PC 0x");
    uart_put_hex(pc);
    if (kind == BSP_EXC_DATA_ABORT || kind == BSP_EXC_PREFETCH_ABORT) {
        uart_puts(", address 0x");
        uart_put_hex(address);
        uart_puts(", status 0x");
        uart_put_hex(status);
    }
    uart_puts("\n");
    sysctrl_exit(BSP_EXIT_EXCEPTION(kind));
}

__attribute__((weak)) void bsp_svc_handler(uint32_t number, uint32_t* frame)
{
    (void)frame;
    uart_puts("\nBSP: unhandled SVC #0x");
    uart_put_hex(number);
    uart_puts("\n");
    sysctrl_exit(BSP_EXIT_EXCEPTION(BSP_EXC_SVC));
}

__attribute__((weak)) void bsp_fiq_handler(void) {}

__attribute__((weak)) void bsp_irq_exit(void) {}

/* __libc_init_array calls these (crti/crtn are not linked: our startup replaces them). */
void _init(void) {}
void _fini(void) {}
