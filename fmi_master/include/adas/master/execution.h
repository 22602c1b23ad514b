#pragma once
/// An execution: a loaded SSP system, its FMU instances and connections, stepped by a master algorithm.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "adas/core/time.h"
#include "adas/master/algorithm.h"
#include "adas/master/system.h"
#include "adas/ssp/system_structure.h"

namespace adas::master {

/// How to run a system; everything here overrides the .ssd.
struct execution_options {
    std::string algorithm = "jacobi";      ///< "jacobi" | "gauss-seidel"
    unsigned threads = 0;                  ///< 0: one per core
    schedule how = schedule::automatic;    ///< Jacobi: inline, overlapped or by measured cost
    std::optional<sim_duration> base_step; ///< default: the .ssd's annotation, else the FMUs' smallest default step, else 1 ms
    std::optional<double> stop_time;       ///< seconds; default: the .ssd's stopTime, else the FMUs' largest, else 1 s
    std::vector<std::string> parameters;   ///< "component.variable=value", applied after the .ssd's
    std::vector<std::string> record;       ///< glob patterns on "component.variable"; empty: every output
    bool fmu_logging = false;              ///< loggingOn for every FMU
    fmi::log_sink log;                     ///< empty: warnings and errors to stderr
};

/// A variable an observer can read: its published value after each base step.
struct probe {
    std::string name; ///< "component.variable"
    fmi::var_type type = fmi::var_type::real;
    std::size_t slave = 0;
    std::size_t index = 0; ///< into the slave's published block of `type`
    std::string unit;
};

/// An input that the master sets between steps instead of a connection (the live view's driving controls).
struct external_input {
    std::string name; ///< "component.variable"
    fmi::var_type type = fmi::var_type::real;
    std::size_t slave = 0;
    std::size_t index = 0; ///< into the slave's input block of `type`
};

/// The value of a String start value as the FMU gets it (docs/paths.md): for a variable of declaredType adas.Path a
/// relative path is made absolute against `base`, the directory of the file that names it (the .ssd's, or the
/// working directory for --param); adas.PathOrName likewise, except that a bare name without '/' and without such a
/// file there stays as it is (a built-in name: city, car). Any other type: the value unchanged.
std::string resolve_path_value(const std::string& declared_type, const std::string& value,
                               const std::filesystem::path& base);

/// Builds the system (loads and instantiates every FMU, resolves connections and parameters) on construction;
/// the destructor terminates what is still running and frees every instance, even after an error.
class execution {
public:
    execution(const ssp::system_structure& system, execution_options options);
    ~execution();
    execution(const execution&) = delete;
    execution& operator=(const execution&) = delete;

    /// fmi2SetupExperiment, start values, initialisation mode with values propagated along connections.
    void initialize();
    /// One base step of the algorithm.
    void step();
    /// True when the stop time is reached.
    bool finished() const;
    /// fmi2Terminate on every instance (errors reported, not thrown, after a failed run).
    void terminate();

    sim_time time() const { return sys_.now; }
    sim_time start_time() const { return sys_.start; }
    sim_time stop_time() const { return stop_; }
    sim_duration base_step() const { return sys_.base_step; }
    std::uint64_t steps() const { return sys_.step_index; }
    const std::string& system_name() const { return name_; }
    const algorithm& algo() const { return *algorithm_; }
    const system_model& model() const { return sys_; }

    /// The recorded variables, in column order.
    const std::vector<probe>& probes() const { return probes_; }
    /// A probe for any readable variable "component.variable" (added to what is read after each step).
    /// Only before initialize(). Throws adas::error for an unknown name.
    probe add_probe(const std::string& full_name);
    /// Makes an unconnected input settable with set_external(); it starts at its start value in the FMU's model
    /// description. Only before initialize(). Throws adas::error for an unknown name, a variable that is not an
    /// input, a String, or an input that is the end of a connection.
    external_input add_external_input(const std::string& full_name);
    /// Sets an external input (Integer rounded, Boolean: value != 0); the FMU gets it before its next step.
    /// Between steps only (from an observer).
    void set_external(const external_input& in, double value);
    /// Published values.
    double real(const probe& p) const;
    int integer(const probe& p) const;
    bool boolean(const probe& p) const;
    const std::string& string(const probe& p) const;
    /// The value formatted for CSV (Real with round-trip precision, Boolean 0/1, String quoted).
    void format(const probe& p, std::string& out) const;

private:
    /// A start value resolved at construction (so a bad --param fails before anything runs), set in initialize().
    struct start_value {
        std::size_t slave;
        const fmi::scalar_variable* variable;
        scalar_value value;
    };
    void build(const ssp::system_structure& system);
    void resolve_start_values(const ssp::system_structure& system);
    probe make_probe(std::size_t slave, const fmi::scalar_variable& v);
    void terminate_quietly() noexcept;

    execution_options options_;
    std::string name_;
    system_model sys_;
    std::unique_ptr<algorithm> algorithm_;
    std::vector<probe> probes_;
    sim_time stop_{};
    bool initialized_ = false;
    bool terminated_ = false;
    bool has_cycle_ = false;
    std::vector<start_value> start_values_;
};

} // namespace adas::master
