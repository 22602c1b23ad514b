/* Linker script of the vECU BSP (docs/bsp.md). Everything runs from RAM at 0 (vectors first).
 *
 * Code and written data never share a 4 KiB page: .data starts on a fresh page after the code and read-only
 * data. libunicorn's self-modifying-code check would otherwise flush translated code whenever the firmware
 * stores next to it.
 *
 * __ram_size: the RAM the firmware may assume when the platform does not report one (on the VP, _sbrk asks
 * the system controller). Override with -Wl,--defsym=__ram_size=... */
ENTRY(_vectors)

__ram_size = DEFINED(__ram_size) ? __ram_size : 16M;
__sys_stack_size = DEFINED(__sys_stack_size) ? __sys_stack_size : 64K;
__svc_stack_size = 4K;
__irq_stack_size = 1K;
__fiq_stack_size = 2K;
__abt_stack_size = 1K;
__und_stack_size = 1K;

SECTIONS
{
    . = 0x0;

    /* ---- code and read-only data ---- */
    .text : {
        KEEP(*(.vectors))
        *(.text.unlikely .text.unlikely.*)
        *(.text.startup .text.startup.*)
        *(.text .text.* .gnu.linkonce.t.*)
        *(.glue_7 .glue_7t .vfp11_veneer .v4_bx)
        KEEP(*(.init))
        KEEP(*(.fini))
    }
    .rodata : { *(.rodata .rodata.* .gnu.linkonce.r.*) }
    /* Calibration (docs/calibration.md): the values a tool may set when it loads the image, and their table. */
    .calibration : { KEEP(*(.calibration)) }
    .calibration_table : {
        . = ALIGN(4);
        __calibration_table_start = .;
        KEEP(*(.calibration_table))
        __calibration_table_end = .;
    }
    .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) }
    .ARM.exidx : {
        __exidx_start = .;
        *(.ARM.exidx* .gnu.linkonce.armexidx.*)
        __exidx_end = .;
    }
    .preinit_array : {
        PROVIDE_HIDDEN(__preinit_array_start = .);
        KEEP(*(.preinit_array))
        PROVIDE_HIDDEN(__preinit_array_end = .);
    }
    .init_array : {
        PROVIDE_HIDDEN(__init_array_start = .);
        KEEP(*(SORT(.init_array.*)))
        KEEP(*(.init_array))
        PROVIDE_HIDDEN(__init_array_end = .);
    }
    .fini_array : {
        PROVIDE_HIDDEN(__fini_array_start = .);
        KEEP(*(SORT(.fini_array.*)))
        KEEP(*(.fini_array))
        PROVIDE_HIDDEN(__fini_array_end = .);
    }

    /* ---- written data: a new 4 KiB page ---- */
    . = ALIGN(4096);
    .data : {
        __data_start = .;
        *(.data .data.* .gnu.linkonce.d.*)
        . = ALIGN(4);
        __data_end = .;
    }
    __data_load = LOADADDR(.data);
    .bss (NOLOAD) : {
        __bss_start = .;
        *(.bss .bss.* .gnu.linkonce.b.* COMMON)
        . = ALIGN(4);
        __bss_end = .;
    }
    .stacks (NOLOAD) : {
        . = ALIGN(8);
        . += __und_stack_size; __und_stack_top = .;
        . += __abt_stack_size; __abt_stack_top = .;
        . += __fiq_stack_size; __fiq_stack_top = .;
        . += __irq_stack_size; __irq_stack_top = .;
        . += __svc_stack_size; __svc_stack_top = .;
        . += __sys_stack_size; __sys_stack_top = .;
    }
    . = ALIGN(8);
    __heap_start = .;
    end = .;
    __ram_end = __ram_size;
    ASSERT(__heap_start <= __ram_end, "the image does not fit into __ram_size")

    /DISCARD/ : { *(.note.GNU-stack) *(.comment) }
}
