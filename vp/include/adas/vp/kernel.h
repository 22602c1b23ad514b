#pragma once
/// The SystemC kernel seen from our code: time conversions and a fresh kernel per platform.
#include <systemc>

#include "adas/core/time.h"

namespace adas::vp {

/// sim_duration → sc_time. Pure arithmetic on the raw value (the kernel's resolution is fixed to 1 ps),
/// so it is safe on a vECU's worker thread.
inline sc_core::sc_time to_sc_time(sim_duration d)
{
    return sc_core::sc_time::from_value(static_cast<sc_core::sc_time::value_type>(d.count()) * 1000u);
}
/// sc_time → sim_duration (truncates sub-nanosecond parts).
inline sim_duration to_sim_duration(const sc_core::sc_time& t)
{
    return sim_duration{static_cast<std::int64_t>(t.value() / 1000u)};
}

/// The kernel's current time as sim_time. SystemC thread only.
sim_time kernel_time();

/// Makes the SystemC kernel ready for a new platform: if the current simulation context has already been
/// elaborated or run, a new one replaces it (SystemC 2.3 cannot elaborate twice). Also silences the banner
/// and checks the 1 ps time resolution our conversions assume. SystemC thread only.
void prepare_kernel();

} // namespace adas::vp
