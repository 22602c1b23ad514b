#pragma once
/// The FMU's shared library: dlopen'ed, every FMI 2.0 CS function resolved.
#include <filesystem>
#include <string>

#include "adas/fmi/fmi2.h"

namespace adas::fmi {

/// The resolved FMI 2.0 co-simulation function table.
struct fmi2_functions {
    fmi2GetTypesPlatformTYPE* get_types_platform = nullptr;
    fmi2GetVersionTYPE* get_version = nullptr;
    fmi2SetDebugLoggingTYPE* set_debug_logging = nullptr;
    fmi2InstantiateTYPE* instantiate = nullptr;
    fmi2FreeInstanceTYPE* free_instance = nullptr;
    fmi2SetupExperimentTYPE* setup_experiment = nullptr;
    fmi2EnterInitializationModeTYPE* enter_initialization_mode = nullptr;
    fmi2ExitInitializationModeTYPE* exit_initialization_mode = nullptr;
    fmi2TerminateTYPE* terminate = nullptr;
    fmi2ResetTYPE* reset = nullptr;
    fmi2GetRealTYPE* get_real = nullptr;
    fmi2GetIntegerTYPE* get_integer = nullptr;
    fmi2GetBooleanTYPE* get_boolean = nullptr;
    fmi2GetStringTYPE* get_string = nullptr;
    fmi2SetRealTYPE* set_real = nullptr;
    fmi2SetIntegerTYPE* set_integer = nullptr;
    fmi2SetBooleanTYPE* set_boolean = nullptr;
    fmi2SetStringTYPE* set_string = nullptr;
    fmi2GetFMUstateTYPE* get_fmu_state = nullptr;
    fmi2SetFMUstateTYPE* set_fmu_state = nullptr;
    fmi2FreeFMUstateTYPE* free_fmu_state = nullptr;
    fmi2SerializedFMUstateSizeTYPE* serialized_fmu_state_size = nullptr;
    fmi2SerializeFMUstateTYPE* serialize_fmu_state = nullptr;
    fmi2DeSerializeFMUstateTYPE* deserialize_fmu_state = nullptr;
    fmi2GetDirectionalDerivativeTYPE* get_directional_derivative = nullptr;
    fmi2SetRealInputDerivativesTYPE* set_real_input_derivatives = nullptr;
    fmi2GetRealOutputDerivativesTYPE* get_real_output_derivatives = nullptr;
    fmi2DoStepTYPE* do_step = nullptr;
    fmi2CancelStepTYPE* cancel_step = nullptr;
    fmi2GetStatusTYPE* get_status = nullptr;
    fmi2GetRealStatusTYPE* get_real_status = nullptr;
    fmi2GetIntegerStatusTYPE* get_integer_status = nullptr;
    fmi2GetBooleanStatusTYPE* get_boolean_status = nullptr;
    fmi2GetStringStatusTYPE* get_string_status = nullptr;
};

/// A dlopen'ed FMU binary. Throws adas::error naming the file and the first missing symbol.
class fmu_library {
public:
    /// `label` names the FMU in messages.
    fmu_library(const std::filesystem::path& so, const std::string& label);
    ~fmu_library();
    fmu_library(const fmu_library&) = delete;
    fmu_library& operator=(const fmu_library&) = delete;
    const fmi2_functions& fn() const { return fn_; }
    const std::filesystem::path& path() const { return path_; }

private:
    void* handle_ = nullptr;
    std::filesystem::path path_;
    fmi2_functions fn_;
};

} // namespace adas::fmi
