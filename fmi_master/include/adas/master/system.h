#pragma once
/// The running system as the master algorithms see it: one `slave` per component, value buffers, and links.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "adas/core/time.h"
#include "adas/fmi/fmu_instance.h"

namespace adas::master {

/// One value of any base type (Boolean in `integer`, Enumeration in `integer`).
struct scalar_value {
    double real = 0;
    int integer = 0;
    std::string string;
};

/// Values of one base type exchanged with an FMU in a single fmi2Get/fmi2Set call.
template <class T>
struct value_block {
    std::vector<fmi2ValueReference> vrs;
    std::vector<T> values;
    /// Appends vr (unless present) and returns its index.
    std::size_t add(fmi2ValueReference vr);
};

/// The four blocks of one direction (inputs to set, or outputs to read).
struct port_buffers {
    value_block<fmi2Real> real;
    value_block<fmi2Integer> integer;
    value_block<fmi2Boolean> boolean;
    value_block<std::string> string;
    bool empty() const;
};

/// Where a connection takes its value from and puts it to.
struct link {
    std::size_t source = 0;       ///< slave index of the start
    std::size_t source_index = 0; ///< index into the source's output block of `type`
    std::size_t target = 0;       ///< slave index of the end
    std::size_t target_index = 0; ///< index into the target's input block of `type`
    fmi::var_type type = fmi::var_type::real; ///< transport type (enumeration → integer)
    double factor = 1.0, offset = 0.0;        ///< Real only: target = factor·source + offset
};

/// Step-time statistics of one FMU.
struct step_stats {
    std::uint64_t steps = 0;
    std::int64_t total_ns = 0; ///< wall time inside set + doStep + get
    std::int64_t max_ns = 0;
    void add(std::int64_t ns);
};

/// One component at run time.
struct slave {
    std::string name;
    std::unique_ptr<fmi::fmu_instance> fmu;
    int step_multiple = 1;
    port_buffers inputs;    ///< what gather() fills and set_inputs() writes to the FMU
    port_buffers staged;    ///< outputs read after the FMU's last step
    port_buffers published; ///< outputs visible to other FMUs and observers
    std::vector<std::size_t> incoming; ///< links ending here, in connection order
    step_stats stats;
    bool variable_step = false;     ///< the FMU declares canHandleVariableCommunicationStepSize
    std::uint64_t publish_at = 0;   ///< base-step index at which `staged` becomes `published` (Jacobi)

    void set_inputs();
    void read_outputs(port_buffers& into);
};

/// All slaves, links and the clock.
struct system_model {
    std::vector<slave> slaves;
    std::vector<link> links;
    sim_time start{};
    sim_time now{};
    sim_time stop{};
    sim_duration base_step{};
    std::uint64_t step_index = 0;      ///< base steps done so far
    std::vector<std::size_t> gs_order; ///< slaves in connection (topological) order

    /// Fills the input blocks of slave `target` from the published outputs of its sources.
    void gather(std::size_t target);
    /// True when slave i steps at base step `k`.
    bool due(std::size_t i, std::uint64_t k) const { return k % static_cast<std::uint64_t>(slaves[i].step_multiple) == 0; }
    /// The step slave i takes from `now`: step_multiple base steps, shortened to end at the stop time when the FMU
    /// can handle a variable step; zero when it would pass the stop time and cannot (it then holds its outputs).
    sim_duration step_size(std::size_t i) const;
};

} // namespace adas::master
