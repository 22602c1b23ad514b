#pragma once
/// resources/fip.json of a FIP tool FMU, read by the generic adapter at fmi2Instantiate: the variable table it
/// validates against, what it launches (or connects to), and the time-outs. Written by fip-package (docs/fip.md).
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "adas/fip/protocol.h"
#include "adas/fip/values.h"

namespace adas::fip::adapter {

/// One variable as fip.json lists it (the modelDescription's, reduced to what the adapter checks).
struct variable_config {
    std::string name;
    value_type type = value_type::real;
    value_reference vr = 0;
    fip::causality causality = fip::causality::local;
    bool tunable = false;              ///< variability="tunable": settable after initialisation
    bool constant = false;             ///< variability="constant": never settable
    std::optional<nlohmann::json> start; ///< pushed to the tool at instantiation (parameters, inputs, exact starts)
};

/// How the tool process is started.
struct launch_config {
    std::vector<std::string> command;         ///< argv; ${FMU_RESOURCES}, ${FIP_ENDPOINT}, ${FIP_INSTANCE} expand
    std::map<std::string, std::string> env;   ///< added to (or replacing in) the importer's environment
    std::string working_dir;                  ///< empty: the importer's working directory
    std::string transport = "unix";           ///< unix | tcp (loopback)
};

/// The tool built as a library the adapter can load into the importer's process (fip.json "in_process";
/// in_process.h). Used instead of `launch` unless FIP_TRANSPORT or FIP_ISOLATE ask for a process.
struct in_process_config {
    std::filesystem::path library;   ///< absolute, or relative to the resources directory
    std::vector<std::string> args;   ///< the tool's arguments; ${FMU_RESOURCES} and ${FIP_INSTANCE} expand
};

/// How the adapter reacts to asynchronous steps (FIP_ASYNC or fip.json "async").
enum class async_mode {
    collector, ///< the process's step collector (one epoll thread) reads the answer, calls stepFinished (default)
    reader,    ///< a reader thread per instance, woken by fmi2DoStep, does the same (measured for comparison)
    poll,      ///< fmi2GetStatus(fmi2DoStepStatus) polls the socket; stepFinished is called from there
    off,       ///< always step synchronously, even when the importer gives stepFinished
};

/// Time-outs and tuning, after the environment overrides.
struct tuning {
    std::chrono::milliseconds startup{10'000}; ///< spawn → connection → hello → inst (FIP_CONNECT_TIMEOUT, s)
    std::chrono::milliseconds call{30'000};    ///< any one answer, steps included (FIP_TIMEOUT, s)
    std::chrono::milliseconds shutdown{2'000}; ///< cfree → exit, then SIGTERM → exit, then SIGKILL (FIP_FREE_TIMEOUT, s)
    std::chrono::microseconds spin{0};         ///< spin before blocking for an answer (FIP_SPIN_US)
    async_mode async = async_mode::collector;  ///< FIP_ASYNC = collector | reader | poll | off
    bool inherit_stderr = false;               ///< FIP_TOOL_STDERR=inherit: the tool writes to our stdout/stderr
    std::vector<int> tool_cpus;                ///< FIP_TOOL_CPU=N or N,M,…: pin tools to these CPUs, round-robin
    /// FIP_SECRET_FILE: the secret shared with a tool started by hand (connect mode); launched tools get their own
    std::optional<std::filesystem::path> secret_file;
};

/// The whole of fip.json.
struct tool_config {
    std::filesystem::path file;   ///< where it was read (for messages)
    std::filesystem::path resources;
    std::string model_name;
    std::string guid;
    std::vector<variable_config> variables;
    std::optional<launch_config> launch;
    std::optional<std::string> connect; ///< endpoint of a running tool, e.g. "tcp:otherhost:5555"
    std::optional<in_process_config> in_process;
    /// FIP_TRANSPORT=unix|tcp (or launch.transport): always a process; in-process or unset: in-process when the FMU
    /// has a library and FIP_ISOLATE does not name the instance.
    bool process_forced = false;
    /// FIP_ISOLATE: instance names (comma-separated) that run as processes; "all" for every one.
    std::vector<std::string> isolate;
    tuning tune;
};

/// Reads `<resources>/fip.json` and applies the FIP_* environment overrides. Throws adas::error naming the file and
/// the field that is wrong, and what to do.
tool_config load_tool_config(const std::filesystem::path& resources);

/// The directory of an fmuResourceLocation URI: `file:///a/b%20c/`, `file:/a/b`, `file://localhost/a/b` → `/a/b c`.
/// Throws adas::error for another scheme or a bad percent escape.
std::filesystem::path resource_dir_from_uri(const std::string& uri);

/// Replaces ${FMU_RESOURCES}, ${FIP_ENDPOINT} and ${FIP_INSTANCE} in `text`; other ${...} stay as they are.
std::string expand(const std::string& text, const std::map<std::string, std::string>& values);

} // namespace adas::fip::adapter
