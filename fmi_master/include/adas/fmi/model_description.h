#pragma once
/// modelDescription.xml of an FMI 2.0 co-simulation FMU: parsed and validated.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "adas/fmi/fmi2.h"

namespace adas::fmi {

/// The base type of a scalar variable. Enumeration travels as fmi2Integer.
enum class var_type { real, integer, boolean, string, enumeration };
/// Causality of a variable (FMI 2.0 §2.2.7).
enum class causality { parameter, calculated_parameter, input, output, local, independent };
/// Variability of a variable (FMI 2.0 §2.2.7).
enum class variability { constant, fixed, tunable, discrete, continuous };
/// The `initial` attribute; `unset` means the default of the causality/variability combination applies.
enum class initial_kind { unset, exact, approx, calculated };

std::string_view to_string(var_type t);
std::string_view to_string(causality c);
std::string_view to_string(variability v);
std::string_view to_string(initial_kind i);

/// The type used for get/set and connections: enumeration → integer.
inline var_type transport_type(var_type t) { return t == var_type::enumeration ? var_type::integer : t; }

/// One ScalarVariable.
struct scalar_variable {
    std::string name;
    fmi2ValueReference vr = 0;
    var_type type = var_type::real;
    causality causality_ = causality::local;
    variability variability_ = variability::continuous;
    /// After validation: the effective value, never unset (an input counts as exact, the independent variable
    /// as calculated: FMI 2.0 gives neither an initial attribute).
    initial_kind initial = initial_kind::unset;
    std::optional<std::string> start;           ///< as written in the XML (Boolean "true"/"false"/"1"/"0")
    std::string unit;
    std::optional<double> min, max; ///< Real, Integer and Enumeration bounds, where given
    std::string declared_type;      ///< the type element's declaredType ("" none), e.g. adas.Path (docs/paths.md)
    std::string description;
    int line = 0; ///< line in modelDescription.xml
};

/// The parts of modelDescription.xml the master needs.
struct model_description {
    std::string fmi_version;
    std::string model_name;
    std::string guid;
    std::string description;
    std::string generation_tool;
    std::string model_identifier; ///< of the CoSimulation element
    bool can_handle_variable_step = false;
    bool can_be_instantiated_only_once = false;
    bool can_get_and_set_state = false;
    bool can_serialize_state = false;
    bool can_run_asynchronously = false; ///< canRunAsynchronuously (the standard's spelling)
    bool can_interpolate_inputs = false;
    bool needs_execution_tool = false;
    std::optional<double> default_start, default_stop, default_tolerance, default_step;
    std::vector<scalar_variable> variables;
    std::vector<unsigned> outputs; ///< ModelStructure/Outputs: 1-based indices into variables
    std::string source;            ///< file (or label) it was read from, for messages

    /// The variable named `name`, or nullptr.
    const scalar_variable* find(std::string_view name) const;
};

/// Parses and validates; throws adas::error naming the file and line of the first problem.
model_description parse_model_description(const std::filesystem::path& file);
/// The same for XML text; `source` names it in messages.
model_description parse_model_description_text(std::string_view xml, const std::string& source);

} // namespace adas::fmi
