#include "adas/master/system.h"

#include <algorithm>

namespace adas::master {

template <class T>
std::size_t value_block<T>::add(fmi2ValueReference vr)
{
    auto it = std::find(vrs.begin(), vrs.end(), vr);
    if (it != vrs.end()) return static_cast<std::size_t>(it - vrs.begin());
    vrs.push_back(vr);
    values.emplace_back();
    return vrs.size() - 1;
}
template struct value_block<fmi2Real>;
template struct value_block<fmi2Integer>;
template struct value_block<std::string>;

bool port_buffers::empty() const
{
    return real.vrs.empty() && integer.vrs.empty() && boolean.vrs.empty() && string.vrs.empty();
}

void step_stats::add(std::int64_t ns)
{
    ++steps;
    total_ns += ns;
    max_ns = std::max(max_ns, ns);
}

void slave::set_inputs()
{
    if (!inputs.real.vrs.empty()) fmu->set_real(inputs.real.vrs, inputs.real.values);
    if (!inputs.integer.vrs.empty()) fmu->set_integer(inputs.integer.vrs, inputs.integer.values);
    if (!inputs.boolean.vrs.empty()) fmu->set_boolean(inputs.boolean.vrs, inputs.boolean.values);
    if (!inputs.string.vrs.empty()) {
        std::vector<fmi2String> ptrs;
        ptrs.reserve(inputs.string.values.size());
        for (const auto& s : inputs.string.values) ptrs.push_back(s.c_str());
        fmu->set_string(inputs.string.vrs, ptrs);
    }
}

void slave::read_outputs(port_buffers& into)
{
    if (!into.real.vrs.empty()) fmu->get_real(into.real.vrs, into.real.values);
    if (!into.integer.vrs.empty()) fmu->get_integer(into.integer.vrs, into.integer.values);
    if (!into.boolean.vrs.empty()) fmu->get_boolean(into.boolean.vrs, into.boolean.values);
    if (!into.string.vrs.empty()) fmu->get_string(into.string.vrs, into.string.values);
}

sim_duration system_model::step_size(std::size_t i) const
{
    const sim_duration full = base_step * slaves[i].step_multiple;
    if (now + full <= stop || stop <= now) return full;
    return slaves[i].variable_step ? stop - now : sim_duration::zero();
}

void system_model::gather(std::size_t target)
{
    slave& dst = slaves[target];
    for (std::size_t li : dst.incoming) {
        const link& l = links[li];
        const port_buffers& src = slaves[l.source].published;
        switch (l.type) {
        case fmi::var_type::real:
            {
            const double v = src.real.values[l.source_index];
            // Untransformed values pass bit for bit (no -0.0 → +0.0 from adding a zero offset).
            dst.inputs.real.values[l.target_index] = (l.factor == 1.0 && l.offset == 0.0) ? v : l.factor * v + l.offset;
        }
            break;
        case fmi::var_type::integer:
        case fmi::var_type::enumeration:
            dst.inputs.integer.values[l.target_index] = src.integer.values[l.source_index];
            break;
        case fmi::var_type::boolean:
            dst.inputs.boolean.values[l.target_index] = src.boolean.values[l.source_index];
            break;
        case fmi::var_type::string:
            dst.inputs.string.values[l.target_index] = src.string.values[l.source_index];
            break;
        }
    }
}

} // namespace adas::master
