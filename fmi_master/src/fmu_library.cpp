#include "adas/fmi/fmu_library.h"

#include <dlfcn.h>

#include "adas/core/error.h"

namespace fs = std::filesystem;

namespace adas::fmi {

namespace {

/// Resolves `name` in `handle` into `slot`; returns false when the library does not export it.
template <typename F>
bool resolve(void* handle, const char* name, F*& slot)
{
    dlerror(); // clear: a symbol may legitimately be NULL, so dlerror() tells failure apart
    void* sym = dlsym(handle, name);
    if (dlerror() != nullptr || sym == nullptr) return false;
    slot = reinterpret_cast<F*>(sym);
    return true;
}

} // namespace

fmu_library::fmu_library(const fs::path& so, const std::string& label) : path_(so)
{
    std::error_code ec;
    if (!fs::is_regular_file(so, ec))
        throw error("FMU '" + label + "': binary " + so.string() + " not found (the FMU has no binaries/linux64/" +
                    so.filename().string() + ": it was not built for Linux x86-64)");

    // RTLD_LOCAL: every FMU exports the same fmi2* names; they must not resolve into one another.
    handle_ = dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle_) {
        const char* why = dlerror();
        throw error("FMU '" + label + "': cannot load " + so.string() + " (" + (why ? why : "unknown dlopen error") +
                    "; check that it is built for this platform and that its dependencies are installed)");
    }

    // Every function of the FMI 2.0 co-simulation API, by its standard name. An FMU must export all of them,
    // even those it only implements as "not supported".
    struct entry {
        const char* name;
        bool (*bind)(void*, const char*, fmi2_functions&);
    };
#define ADAS_FMI2_SYMBOL(member, name)                                                                             \
    entry{name, [](void* h, const char* n, fmi2_functions& f) { return resolve(h, n, f.member); }}
    static const entry table[] = {
        ADAS_FMI2_SYMBOL(get_types_platform, "fmi2GetTypesPlatform"),
        ADAS_FMI2_SYMBOL(get_version, "fmi2GetVersion"),
        ADAS_FMI2_SYMBOL(set_debug_logging, "fmi2SetDebugLogging"),
        ADAS_FMI2_SYMBOL(instantiate, "fmi2Instantiate"),
        ADAS_FMI2_SYMBOL(free_instance, "fmi2FreeInstance"),
        ADAS_FMI2_SYMBOL(setup_experiment, "fmi2SetupExperiment"),
        ADAS_FMI2_SYMBOL(enter_initialization_mode, "fmi2EnterInitializationMode"),
        ADAS_FMI2_SYMBOL(exit_initialization_mode, "fmi2ExitInitializationMode"),
        ADAS_FMI2_SYMBOL(terminate, "fmi2Terminate"),
        ADAS_FMI2_SYMBOL(reset, "fmi2Reset"),
        ADAS_FMI2_SYMBOL(get_real, "fmi2GetReal"),
        ADAS_FMI2_SYMBOL(get_integer, "fmi2GetInteger"),
        ADAS_FMI2_SYMBOL(get_boolean, "fmi2GetBoolean"),
        ADAS_FMI2_SYMBOL(get_string, "fmi2GetString"),
        ADAS_FMI2_SYMBOL(set_real, "fmi2SetReal"),
        ADAS_FMI2_SYMBOL(set_integer, "fmi2SetInteger"),
        ADAS_FMI2_SYMBOL(set_boolean, "fmi2SetBoolean"),
        ADAS_FMI2_SYMBOL(set_string, "fmi2SetString"),
        ADAS_FMI2_SYMBOL(get_fmu_state, "fmi2GetFMUstate"),
        ADAS_FMI2_SYMBOL(set_fmu_state, "fmi2SetFMUstate"),
        ADAS_FMI2_SYMBOL(free_fmu_state, "fmi2FreeFMUstate"),
        ADAS_FMI2_SYMBOL(serialized_fmu_state_size, "fmi2SerializedFMUstateSize"),
        ADAS_FMI2_SYMBOL(serialize_fmu_state, "fmi2SerializeFMUstate"),
        ADAS_FMI2_SYMBOL(deserialize_fmu_state, "fmi2DeSerializeFMUstate"),
        ADAS_FMI2_SYMBOL(get_directional_derivative, "fmi2GetDirectionalDerivative"),
        ADAS_FMI2_SYMBOL(set_real_input_derivatives, "fmi2SetRealInputDerivatives"),
        ADAS_FMI2_SYMBOL(get_real_output_derivatives, "fmi2GetRealOutputDerivatives"),
        ADAS_FMI2_SYMBOL(do_step, "fmi2DoStep"),
        ADAS_FMI2_SYMBOL(cancel_step, "fmi2CancelStep"),
        ADAS_FMI2_SYMBOL(get_status, "fmi2GetStatus"),
        ADAS_FMI2_SYMBOL(get_real_status, "fmi2GetRealStatus"),
        ADAS_FMI2_SYMBOL(get_integer_status, "fmi2GetIntegerStatus"),
        ADAS_FMI2_SYMBOL(get_boolean_status, "fmi2GetBooleanStatus"),
        ADAS_FMI2_SYMBOL(get_string_status, "fmi2GetStringStatus"),
    };
#undef ADAS_FMI2_SYMBOL
    static_assert(sizeof(table) / sizeof(table[0]) == sizeof(fmi2_functions) / sizeof(void*),
                  "every member of fmi2_functions is resolved");

    for (const entry& e : table) {
        if (!e.bind(handle_, e.name, fn_)) {
            dlclose(handle_);
            handle_ = nullptr;
            throw error("FMU '" + label + "': " + so.string() + " does not export " + e.name +
                        " (every FMI 2.0 co-simulation function must be exported with C linkage; rebuild the FMU)");
        }
    }
}

fmu_library::~fmu_library()
{
    if (handle_) dlclose(handle_);
}

} // namespace adas::fmi
