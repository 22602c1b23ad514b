#pragma once
/// The platform file: a JSON description of N vECUs, the quantum, the thread mapping strategy and the host
/// thread count (docs/vp-platform.md). Paths in it are relative to the file. Every error names the file, the
/// line and the JSON path of the offending value.
#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "adas/core/time.h"
#include "adas/vp/vecu.h"

namespace adas::vp {

/// One CAN bus of the platform.
struct can_bus_config {
    std::string name = "can0";         ///< in the trace and in a vECU's "can_bus"
    std::uint32_t bitrate = 500'000;   ///< bit/s
    std::filesystem::path trace;       ///< candump log file (empty: none)
};

/// A whole platform.
struct platform_config {
    std::filesystem::path source;                 ///< the platform file (empty when built in code)
    sim_duration quantum = std::chrono::milliseconds(1); ///< synchronisation interval of the vECUs
    std::string strategy = "per-vecu-threads";    ///< thread mapping (sync_strategy.h)
    unsigned threads = 0;                         ///< host threads; 0 = one per vECU, at most the cores
    std::chrono::microseconds spin{50};           ///< how long the quantum barrier spins before blocking
    std::optional<sim_duration> stop_time;        ///< default run length for vp-run (--time overrides)
    std::vector<vecu_config> vecus;
    std::vector<can_bus_config> can{can_bus_config{}}; ///< the CAN buses (default: can0 at 500 kbit/s)
};

/// Reads and validates a platform file.
platform_config load_platform_config(const std::filesystem::path& file);
/// Parses platform JSON `text`; `source` names it in messages and anchors relative paths.
platform_config parse_platform_config(const std::string& text, const std::filesystem::path& source);
/// A one-vECU platform running `elf` with the defaults (what `vp-run firmware.elf` uses).
platform_config single_vecu_platform(const std::filesystem::path& elf);
/// Adds calibration values to the vECUs (docs/calibration.md): `list` holds NAME=VALUE (every vECU whose firmware
/// has NAME) or VECU.NAME=VALUE pairs, separated by spaces, commas or semicolons. Throws for an unknown vECU, or a
/// NAME no vECU's firmware declares.
void add_calibration(platform_config& cfg, const std::string& list);
/// Parses sizes such as 16777216, "16MiB", "64KiB", "0x1000000".
std::uint64_t parse_size(const std::string& text);

} // namespace adas::vp
