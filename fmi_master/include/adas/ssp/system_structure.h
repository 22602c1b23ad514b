#pragma once
/// SSP 1.0 System Structure Description (.ssd), the subset the master runs: components, connectors,
/// connections with linear transformations, parameter values (inline or .ssv), default experiment,
/// and our annotation for the base step and per-component step multiples.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "adas/core/time.h"

namespace adas::ssp {

/// Kind of a connector (SSP `kind`).
enum class connector_kind { input, output, parameter, calculated_parameter, inout };
/// Type of a connector or parameter: the SSC type elements (Real, Integer, Boolean, String, Enumeration).
enum class value_type { real, integer, boolean, string, enumeration };

/// One connector of a component.
struct connector {
    std::string name;
    connector_kind kind = connector_kind::input;
    std::optional<value_type> type; ///< absent: taken from the FMU's variable
    int line = 0;
};

/// A parameter value (ssv:Parameter or an inline binding) to apply as a start value.
struct parameter_value {
    std::string name;  ///< variable name inside the component
    value_type type = value_type::real;
    std::string value; ///< textual value as written
    std::string file;  ///< where it was written, for messages
    int line = 0;
};

/// A component: one FMU instance.
struct component {
    std::string name;
    std::filesystem::path source; ///< absolute path of the .fmu (or unpacked directory)
    std::vector<connector> connectors;
    std::vector<parameter_value> parameters;
    int step_multiple = 1; ///< steps every step_multiple base steps
    int line = 0;
};

/// An optional linear transformation on a connection: end = factor * start + offset.
struct linear_transformation {
    double factor = 1.0;
    double offset = 0.0;
};

/// A connection from an output connector to an input connector.
struct connection {
    std::string start_element, start_connector;
    std::string end_element, end_connector;
    std::optional<linear_transformation> transformation;
    int line = 0;
};

/// A loaded .ssd.
struct system_structure {
    std::filesystem::path file; ///< absolute path of the .ssd
    std::string name;           ///< System name
    std::vector<component> components;
    std::vector<connection> connections;
    std::optional<double> start_time, stop_time; ///< DefaultExperiment
    std::optional<sim_duration> base_step;       ///< our annotation
    /// Our annotation's `record`: the --record patterns to use when the command line gives none (space-separated
    /// globs; a leading + adds to the default outputs, e.g. "+driver.path_offset").
    std::vector<std::string> record;
    /// The component named `name`, or nullptr.
    const component* find(const std::string& name) const;
};

/// Loads `ssd`; throws adas::error naming the file and line of the first problem.
/// Only the structure is checked here (unique names, connections refer to declared connectors); variable names
/// and types are checked against the FMUs when the system is instantiated.
system_structure load_system_structure(const std::filesystem::path& ssd);

std::string_view to_string(connector_kind k);
std::string_view to_string(value_type t);

} // namespace adas::ssp
