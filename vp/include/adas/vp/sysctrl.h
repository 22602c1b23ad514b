#pragma once
/// Our system controller (in the Versatile PB's system-register slot, 0x10000000): identification, simulation
/// exit with a code, a 64-bit cycle counter, simulated time, and a trace port (docs/vp-memory-map.md).
#include <cstdint>
#include <functional>
#include <vector>

#include "adas/vp/peripheral.h"
#include "adas/vp/quantum_keeper.h"

namespace adas::vp {

/// One value the firmware wrote to the trace port, with its time.
struct trace_record {
    sim_time time;
    std::uint32_t value;
};

/// The system controller.
class sysctrl : public peripheral {
public:
    static constexpr std::uint32_t id_value = 0x4144'4153; ///< "ADAS" (what SYS_ID reads)

    reg id;        ///< 0x00 identification (RO)
    reg version;   ///< 0x04 model version (RO)
    reg exit_code; ///< 0x08 write: the vECU exits with this code (WO)
    reg cycle_lo;  ///< 0x0C cycle counter, low word; reading it latches the high word (RO)
    reg cycle_hi;  ///< 0x10 latched high word (RO)
    reg time_lo;   ///< 0x14 simulated time in ns, low word; latches the high word (RO)
    reg time_hi;   ///< 0x18 latched high word (RO)
    reg trace;     ///< 0x1C trace port: every write is recorded with its time (WO)
    reg clock_hz;  ///< 0x20 CPU clock in Hz (RO)
    reg ram_size;  ///< 0x24 RAM size in bytes (RO)
    reg scratch;   ///< 0x28 free for the firmware (RW)

    /// `clock` converts transaction times to cycles; `on_exit` is called with the code when firmware exits.
    sysctrl(sc_core::sc_module_name name, vecu_context& ctx, quantum_keeper clock, std::uint32_t ram_bytes,
            std::function<void(std::uint32_t)> on_exit);

    /// Trace records since the last call.
    std::vector<trace_record> take_trace();
    /// True when take_trace() would return something.
    bool has_trace() const { return !trace_.empty(); }

private:
    quantum_keeper clock_;
    std::function<void(std::uint32_t)> on_exit_;
    std::vector<trace_record> trace_;
    std::uint32_t cycle_hi_latch_ = 0, time_hi_latch_ = 0;
};

} // namespace adas::vp
