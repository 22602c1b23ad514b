#pragma once
/// The vECU memory map: a modified ARM Versatile PB (docs/vp-memory-map.md). The BSP's C header
/// ecu_apps/bsp/include/bsp/memory_map.h holds the same numbers; a test checks that both agree.
#include <cstdint>

namespace adas::vp::memory_map {

inline constexpr std::uint64_t ram_base = 0x0000'0000;         ///< RAM starts at 0 (exception vectors)
inline constexpr std::uint64_t default_ram_size = 16u << 20;   ///< 16 MiB unless the platform file says otherwise

inline constexpr std::uint64_t sysctrl_base = 0x1000'0000;  ///< our system controller (Versatile's system-register slot)
inline constexpr std::uint64_t can0_base = 0x1001'0000;     ///< our CAN controller (docs/vp-can.md)
inline constexpr std::uint64_t vic_base = 0x1014'0000;      ///< PL190 vectored interrupt controller
inline constexpr std::uint64_t timer01_base = 0x101E'2000;  ///< SP804 dual timer 0/1
inline constexpr std::uint64_t timer23_base = 0x101E'3000;  ///< SP804 dual timer 2/3
inline constexpr std::uint64_t uart0_base = 0x101F'1000;    ///< PL011 UART0
inline constexpr std::uint64_t peripheral_size = 0x1000;    ///< every peripheral decodes one 4 KiB page

/// A peripheral's window, for checks made before the vECU exists (a platform file's ROM must not cover one).
struct peripheral_window {
    const char* name;
    std::uint64_t base;
};
inline constexpr peripheral_window peripherals[] = {{"sysctrl", sysctrl_base}, {"can0", can0_base},
                                                    {"vic", vic_base},         {"timer01", timer01_base},
                                                    {"timer23", timer23_base}, {"uart0", uart0_base}};

/// VIC interrupt sources (Versatile PB numbering).
inline constexpr unsigned irq_timer01 = 4;
inline constexpr unsigned irq_timer23 = 5;
inline constexpr unsigned irq_uart0 = 12;
inline constexpr unsigned irq_can0 = 24;  ///< the CAN controller (Versatile PB's Ethernet line, unused here)

/// SP804 reference clock (TIMCLK) on the Versatile PB.
inline constexpr std::uint64_t timclk_hz = 1'000'000;

} // namespace adas::vp::memory_map
