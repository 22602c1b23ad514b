// Finding the driver component for --replay and --record-drive, and the drive recorded by default (docs/master.md
// "Drive record and replay").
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

std::vector<std::string> drive_parameters_of(const std::string& comp, const ssp::system_structure& system,
                                             const std::filesystem::path& log, bool record)
{
    const std::string path = std::filesystem::absolute(log).lexically_normal().string();
    std::vector<std::string> p{comp + ".mode=" + (record ? "record" : "replay"), comp + ".drive_log=" + path};
    if (record) p.push_back(comp + ".scenario=" + (system.name.empty() ? system.file.stem().string() : system.name));
    return p;
}

} // namespace

std::vector<std::string> drive_components(const ssp::system_structure& system)
{
    std::vector<std::string> found;
    for (const auto& c : system.components) {
        std::shared_ptr<const fmi::fmu_package> pkg;
        try {
            pkg = fmi::fmu_package::open(c.source);
        } catch (const error& e) { // as the execution reports it: this runs first
            throw error(at_location(system.file.string(), c.line, "component '" + c.name + "'") + ": " + e.what());
        }
        if (has_string_parameter(pkg->description(), "mode") && has_string_parameter(pkg->description(), "drive_log"))
            found.push_back(c.name);
    }
    return found;
}

std::string find_drive_component(const ssp::system_structure& system)
{
    const std::vector<std::string> found = drive_components(system);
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
    return drive_parameters_of(find_drive_component(system), system, log, record);
}

std::vector<std::string> default_drive_recording(const ssp::system_structure& system,
                                                 const std::vector<std::string>& params,
                                                 const std::filesystem::path& log)
{
    const std::vector<std::string> found = drive_components(system);
    if (found.size() != 1) return {};
    const std::string& comp = found.front();
    // A mode or log the scenario or the user chose (a replay scenario, --param driver.mode=model) is theirs.
    for (const auto& c : system.components)
        if (c.name == comp)
            for (const auto& p : c.parameters)
                if ((p.name == "mode" && p.value != "model") || (p.name == "drive_log" && !p.value.empty())) return {};
    for (const auto& p : params)
        if (p.rfind(comp + ".mode=", 0) == 0 || p.rfind(comp + ".drive_log=", 0) == 0) return {};
    return drive_parameters_of(comp, system, log, true);
}

} // namespace adas::master
