#include "adas/vp/quantum_keeper.h"

#include <string>

#include "adas/core/error.h"

namespace adas::vp {

namespace {
constexpr unsigned __int128 ns_per_s = 1'000'000'000u;
}

quantum_keeper::quantum_keeper(std::uint64_t clock_hz) : hz_(clock_hz)
{
    if (clock_hz == 0 || clock_hz > 1'000'000'000u)
        throw error("CPU clock " + std::to_string(clock_hz) + " Hz is out of range (1 Hz … 1 GHz)");
    if (1'000'000'000u % clock_hz == 0) {
        ns_per_cycle_ = 1'000'000'000u / clock_hz;
        fast_cycles_ = (1ull << 63) / ns_per_cycle_;
    }
}

sim_time quantum_keeper::time_at_exact(std::uint64_t cycle) const
{
    const auto ns = static_cast<unsigned __int128>(cycle) * ns_per_s / hz_;
    return sim_time{sim_duration{static_cast<std::int64_t>(ns)}};
}

std::uint64_t quantum_keeper::cycle_at(sim_time t) const
{
    const auto ns = t.time_since_epoch().count();
    if (ns <= 0) return 0;
    if (ns_per_cycle_) return (static_cast<std::uint64_t>(ns) + ns_per_cycle_ - 1) / ns_per_cycle_;
    const auto num = static_cast<unsigned __int128>(ns) * hz_;
    return static_cast<std::uint64_t>((num + ns_per_s - 1) / ns_per_s);
}

std::uint64_t quantum_keeper::budget_end(sim_time quantum_end, std::optional<sim_time> next_event) const
{
    sim_time end = quantum_end;
    if (next_event && *next_event < end) end = *next_event;
    return cycle_at(end);
}

} // namespace adas::vp
