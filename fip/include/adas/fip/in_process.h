#pragma once
/// In-process tools: a FIP tool built as a shared library that the generic adapter loads into the importer's
/// process instead of starting it (docs/fip.md, "In-process tools"). The adapter sends the same FIP frames as over a
/// socket; the library answers them at once, on the thread that called the FMI function: no process, no socket, no
/// wake-up of another thread. The price is isolation: a tool that crashes takes the importer with it.
///
/// The boundary between the adapter and the library is the C structure below, so that the two may come from
/// different builds (each links its own copy of adas_fip). A tool becomes such a library with one line next to its
/// class, and the same source still builds the executable:
///
/// ```
/// ADAS_FIP_TOOL_MODULE(vehicle_tool, "vehicle", 0) // compiled into a MODULE library with -DADAS_FIP_MODULE
/// int main(int argc, char** argv) { vehicle_tool t; return adas::fip::serve(t, argc, argv); }
/// ```
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "adas/fip/tool.h"

extern "C" {

/// The version of the structure below; an adapter refuses a library with another one.
#define ADAS_FIP_MODULE_ABI 1u

/// Receives bytes (answer frames, or an error message) from the library.
typedef void (*adas_fip_sink)(void* context, const char* data, std::size_t size);

struct adas_fip_module {
    std::uint32_t abi;     ///< ADAS_FIP_MODULE_ABI
    const char* tool_name; ///< the tool's name, as in `ahello`
    /// Creates the tool from `argv` (fip.json's launch arguments without the program name and the --fip options)
    /// and a session for it. Returns nullptr after passing the reason to `error`; `busy` is set when the reason
    /// is only that this process already holds as many instances as the tool allows (the adapter then starts the
    /// tool as a process instead).
    void* (*open)(int argc, const char* const argv[], adas_fip_sink error, void* context, int* busy);
    /// Answers every frame in `frames` (append_frame encoding) in order and passes the encoded answers (log
    /// frames first) to `sink`. Returns 1 once `cfree` has been answered, 0 otherwise, -1 for bytes that are not
    /// frames (the message goes to `sink` as plain text; the session is unusable).
    int (*exchange)(void* session, const char* frames, std::size_t size, adas_fip_sink sink, void* context);
    /// Destroys the session and the tool.
    void (*close)(void* session);
};

/// The symbol an in-process tool library exports.
typedef const adas_fip_module* (*adas_fip_module_entry)(void);
#define ADAS_FIP_MODULE_SYMBOL "adas_fip_module_v1"
}

namespace adas::fip {

/// A tool served in this process: each batch of command frames is answered at once on the calling thread.
class in_process_session {
public:
    explicit in_process_session(std::unique_ptr<tool> t);
    ~in_process_session();
    in_process_session(const in_process_session&) = delete;
    in_process_session& operator=(const in_process_session&) = delete;

    /// Decodes `frames`, answers each command in order and appends the answer frames (log frames first) to
    /// `answers`. Returns true once `cfree` has been answered. Throws frame_error for bytes that are not frames.
    bool exchange(std::string_view frames, std::string& answers);

    tool& served() noexcept { return *tool_; }

private:
    struct state;
    std::unique_ptr<tool> tool_;
    std::unique_ptr<state> state_;
};

/// Makes a tool from the launch arguments; throws adas::error for arguments it does not take.
using tool_factory = std::function<std::unique_ptr<tool>(const std::vector<std::string>& args)>;

/// The C table of a library serving the tools `make` creates; at most `max_instances` at once in one process
/// (0: any number). Used by ADAS_FIP_TOOL_MODULE; a tool with its own options passes its own factory.
const adas_fip_module* module_table(const char* tool_name, tool_factory make, int max_instances);

/// A factory for a tool class that takes no arguments.
template <class Tool>
tool_factory plain_factory()
{
    return [](const std::vector<std::string>& args) -> std::unique_ptr<tool> {
        if (!args.empty()) throw adas::error("unknown argument '" + args.front() + "'");
        return std::make_unique<Tool>();
    };
}

} // namespace adas::fip

#ifdef ADAS_FIP_MODULE
/// Exports the in-process entry of a tool library (only when compiled with -DADAS_FIP_MODULE).
#define ADAS_FIP_MODULE_ENTRY(tool_name, factory, max_instances)                                                   \
    extern "C" __attribute__((visibility("default"))) const adas_fip_module* adas_fip_module_v1(void)            \
    {                                                                                                               \
        static const adas_fip_module* table = ::adas::fip::module_table(tool_name, factory, max_instances);        \
        return table;                                                                                               \
    }
#else
#define ADAS_FIP_MODULE_ENTRY(tool_name, factory, max_instances)
#endif
/// The same for a tool class without arguments.
#define ADAS_FIP_TOOL_MODULE(tool_class, tool_name, max_instances)                                                  \
    ADAS_FIP_MODULE_ENTRY(tool_name, ::adas::fip::plain_factory<tool_class>(), max_instances)
