// Finding the driver component for --replay and --record-drive (docs/master.md "Drive record and replay").
#include "adas/master/drive_component.h"

#include "adas/core/error.h"
#include "adas/fmi/fmu_package.h"

namespace adas::master {
namespace {

bool has_string_parameter(const fmi::model_description& md, const std::string& name)
{
    for (const auto& v : md.variables)
        if (v.name == name && v.type == fmi::var_type::string && v.causality_ == fmi::causality::parameter) return true;
    return false;
}

} // namespace

std::string find_drive_component(const ssp::system_structure& system)
{
    std::vector<std::string> found;
    for (const auto& c : system.components) {
        const auto pkg = fmi::fmu_package::open(c.source);
        if (has_string_parameter(pkg->description(), "mode") && has_string_parameter(pkg->description(), "drive_log"))
            found.push_back(c.name);
    }
    if (found.empty())
        throw error(system.file.string() + ": no component is a driver with drive record/replay (an FMU with String "
                    "parameters mode and drive_log, such as driver.fmu): add one to record or replay a drive");
    if (found.size() > 1) {
        std::string names;
        for (const auto& n : found) names += (names.empty() ? "" : ", ") + n;
        throw error(system.file.string() + ": several components can record or replay a drive (" + names +
                    "): set the one you mean with --param NAME.mode=replay --param NAME.drive_log=FILE");
    }
    return found.front();
}

std::vector<std::string> drive_parameters(const ssp::system_structure& system, const std::filesystem::path& log, bool record)
{
    const std::string comp = find_drive_component(system);
    const std::string path = std::filesystem::absolute(log).lexically_normal().string();
    std::vector<std::string> p{comp + ".mode=" + (record ? "record" : "replay"), comp + ".drive_log=" + path};
    if (record) p.push_back(comp + ".scenario=" + (system.name.empty() ? system.file.stem().string() : system.name));
    return p;
}

} // namespace adas::master
