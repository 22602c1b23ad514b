/* For the bare test programs without the BSP (plain assembly at address 0, entry _start). Written data, if
 * any, goes to its own 4 KiB page like in the BSP's script. */
ENTRY(_start)
SECTIONS
{
    . = 0x0;
    .text : { *(.text .text.*) }
    .rodata : { *(.rodata .rodata.*) }
    . = ALIGN(4096);
    .data : { *(.data .data.*) }
    .bss (NOLOAD) : { *(.bss .bss.*) }
}
