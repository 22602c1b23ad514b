#include "adas/vp/kernel.h"

#include <cstdlib>

#include "adas/core/error.h"

namespace adas::vp {

sim_time kernel_time() { return sim_time{to_sim_duration(sc_core::sc_time_stamp())}; }

void prepare_kernel()
{
    ::setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "1", 0);
    // A context that has seen elaboration cannot take new modules: start a new one. The old context is kept
    // alive (leaked on purpose): modules of an earlier platform may still refer to it while they are destroyed.
    if (sc_core::sc_get_status() != sc_core::SC_ELABORATION || sc_core::sc_is_running()) {
        sc_core::sc_curr_simcontext = new sc_core::sc_simcontext();
        sc_core::sc_default_global_context = sc_core::sc_curr_simcontext;
    }
    if (sc_core::sc_get_time_resolution() != sc_core::sc_time(1, sc_core::SC_PS))
        throw error("SystemC time resolution is " + sc_core::sc_get_time_resolution().to_string() +
                    "; the virtual platform needs the default 1 ps");
}

} // namespace adas::vp
