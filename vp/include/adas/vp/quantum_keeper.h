#pragma once
/// A vECU's local time and its CPU budgets (QBox's time_to_sync()). The CPU counts cycles (1 instruction = 1
/// cycle, idle cycles skipped by WFI included); the keeper converts them to simulated time and says how far
/// the CPU may run before it must stop: at the quantum boundary or at the next event of the vECU.
#include <cstdint>
#include <optional>

#include "adas/core/time.h"

namespace adas::vp {

/// Cycle ↔ time conversion and budget computation for one clock.
class quantum_keeper {
public:
    /// `clock_hz` in [1 Hz, 1 GHz] (at most one cycle per nanosecond keeps both conversions exact inverses).
    explicit quantum_keeper(std::uint64_t clock_hz);

    std::uint64_t clock_hz() const { return hz_; }
    /// Time at the start of `cycle` (cycle 0 at t = 0), rounded down to the nanosecond.
    sim_time time_at(std::uint64_t cycle) const
    {
        if (cycle < fast_cycles_)
            return sim_time{sim_duration{static_cast<std::int64_t>(cycle * ns_per_cycle_)}};
        return time_at_exact(cycle);
    }
    /// The first cycle that starts at or after `t`.
    std::uint64_t cycle_at(sim_time t) const;

    /// The cycle the CPU may run to: the first cycle at or after the quantum end or the next event, whichever is
    /// earlier. The CPU stops at the first basic-block boundary at or past it.
    std::uint64_t budget_end(sim_time quantum_end, std::optional<sim_time> next_event) const;
    /// True when the local time has reached the quantum end (the vECU must synchronise).
    bool need_sync(std::uint64_t now_cycle, sim_time quantum_end) const { return now_cycle >= cycle_at(quantum_end); }

private:
    sim_time time_at_exact(std::uint64_t cycle) const;
    std::uint64_t hz_;
    std::uint64_t ns_per_cycle_ = 0; ///< when the period is a whole number of ns (100 MHz: 10): no 128-bit division
    std::uint64_t fast_cycles_ = 0;  ///< cycles below which cycle · ns_per_cycle_ fits (0: no fast path)
};

} // namespace adas::vp
