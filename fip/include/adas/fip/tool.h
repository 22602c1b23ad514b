#pragma once
/// The tool-side stub library: a simulator becomes an FMU by deriving from fip::tool, binding its variables by name
/// in declare(), and calling fip::serve() from main(). The stub speaks FIP (PROTOCOL.md) with the generic adapter
/// FMU, resolves the FMU's variable list against the bindings, converts time to integer nanoseconds and turns
/// exceptions into FMI statuses. "A new tool is a class and a variable list, nothing more."
///
/// ```
/// class gain_tool : public adas::fip::tool {
/// public:
///     gain_tool() : tool("gain") {}
///     void declare(adas::fip::variables& v) override {
///         v.bind("u", u).input();
///         v.bind("k", k).parameter();
///         v.bind("y", y).output();
///     }
///     void step(adas::sim_time, adas::sim_duration) override { y = k * u; }
/// private:
///     double u = 0, k = 2, y = 0;
/// };
/// int main(int argc, char** argv) { gain_tool t; return adas::fip::serve(t, argc, argv); }
/// ```
#include <any>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "adas/core/error.h"
#include "adas/core/time.h"
#include "adas/fip/protocol.h"
#include "adas/fip/transport.h"
#include "adas/fip/values.h"

namespace adas::fip {

namespace detail {
class session;
class log_queue;
} // namespace detail

/// Throw from a tool callback to answer fmi2Discard (e.g. a step the tool cannot complete with this h).
class discard_error : public adas::error {
public:
    using adas::error::error;
};

/// Throw from a tool callback to answer fmi2Fatal (the tool cannot go on; the master stops everything).
class fatal_error : public adas::error {
public:
    using adas::error::error;
};

/// One declared variable. Returned by variables::bind*() so attributes can be chained:
/// `v.bind("speed", speed_).output().unit("m/s").description("ego speed")`.
/// The attributes are optional. A declared causality is checked against the FMU's (`cinst`); unit, description
/// and the field's value at declaration time (the start value) are what `--fip-describe` prints.
class variable {
public:
    /// Expects this causality in the FMU (mismatch → `e3` at cinst). Unset: any causality is accepted.
    variable& causality(fip::causality c) { causality_ = c; return *this; }
    variable& input() { return causality(fip::causality::input); }
    variable& output() { return causality(fip::causality::output); }
    variable& parameter() { return causality(fip::causality::parameter); }
    variable& local() { return causality(fip::causality::local); }
    variable& unit(std::string u) { unit_ = std::move(u); return *this; }
    variable& description(std::string d) { description_ = std::move(d); return *this; }
    /// Called after every write of this variable by the adapter (fmi2Set*, step inputs, start values).
    variable& on_set(std::function<void()> hook) { on_set_ = std::move(hook); return *this; }

    const std::string& name() const noexcept { return name_; }
    value_type type() const noexcept { return type_; }
    const std::optional<fip::causality>& declared_causality() const noexcept { return causality_; }
    const std::string& unit_text() const noexcept { return unit_; }
    const std::string& description_text() const noexcept { return description_; }
    /// False when bound with a getter but no setter: the adapter cannot write it (`e3 ... is read-only`).
    bool writable() const noexcept;
    /// The current value as wire text (append_real & co.; Strings hex-encoded), for messages and --fip-describe.
    std::string value_text() const;

    // The stub reads and writes through these; tools use their own fields.
    double get_real() const;
    std::int32_t get_integer() const;
    bool get_boolean() const;
    std::string get_string() const;
    void set_real(double v);
    void set_integer(std::int32_t v);
    void set_boolean(bool v);
    void set_string(std::string_view v);

private:
    friend class variables;
    variable(std::string name, value_type type) : name_(std::move(name)), type_(type) {}
    void after_set() const { if (on_set_) on_set_(); }

    std::string name_;
    value_type type_;
    std::optional<fip::causality> causality_;
    std::string unit_, description_;
    void* field_ = nullptr; // double*, std::int32_t*, bool* or std::string* by type_; null when accessors are used
    std::function<double()> get_real_;
    std::function<void(double)> set_real_;
    std::function<std::int32_t()> get_integer_;
    std::function<void(std::int32_t)> set_integer_;
    std::function<bool()> get_boolean_;
    std::function<void(bool)> set_boolean_;
    std::function<std::string()> get_string_;
    std::function<void(std::string_view)> set_string_;
    std::function<void()> on_set_;
};

/// The variables a tool declares: names bound to member fields or to getter/setter pairs. References returned by
/// bind*() stay valid (the table never moves its entries). Declaring a name twice throws adas::error.
class variables {
public:
    /// Binds a Real to a field (read and written directly).
    variable& bind(std::string name, double& field);
    /// Binds an Integer (fmi2Integer, also Enumerations).
    variable& bind(std::string name, std::int32_t& field);
    /// Binds a Boolean.
    variable& bind(std::string name, bool& field);
    /// Binds a String.
    variable& bind(std::string name, std::string& field);
    /// Binds through accessors; without `set` the variable is read-only.
    variable& bind_real(std::string name, std::function<double()> get, std::function<void(double)> set = {});
    variable& bind_integer(std::string name, std::function<std::int32_t()> get,
                           std::function<void(std::int32_t)> set = {});
    variable& bind_boolean(std::string name, std::function<bool()> get, std::function<void(bool)> set = {});
    variable& bind_string(std::string name, std::function<std::string()> get,
                          std::function<void(std::string_view)> set = {});

    /// The variable named `name`, or nullptr.
    const variable* find(std::string_view name) const noexcept;
    variable* find(std::string_view name) noexcept;
    std::size_t size() const noexcept { return table_.size(); }
    auto begin() const noexcept { return table_.begin(); }
    auto end() const noexcept { return table_.end(); }

private:
    variable& add(std::string name, value_type type);
    std::deque<variable> table_;
};

/// What fmi2Instantiate told the adapter (`cinst`).
struct instance_info {
    std::string instance_name;
    std::string guid;
    std::string resource_uri;            ///< as given, e.g. "file:///tmp/fmu/resources"
    std::filesystem::path resource_dir;  ///< the decoded file: URI; empty for other schemes
    bool logging_on = false;
};

/// A simulator coupled through FIP. Derive, bind variables in declare(), implement step(); override the rest as
/// needed. Every callback may throw: adas::error / std::exception → the FMI call returns fmi2Error with the
/// message, discard_error → fmi2Discard, fatal_error → fmi2Fatal. Callbacks run on the thread that called serve().
class tool {
public:
    /// `name` appears in `ahello`, in every error message ("tool 'vehicle': ...") and in --help.
    explicit tool(std::string name);
    virtual ~tool();
    tool(const tool&) = delete;
    tool& operator=(const tool&) = delete;

    const std::string& name() const noexcept { return name_; }

    /// Binds the tool's variables (called once, before the first connection or --fip-describe).
    virtual void declare(variables& vars) = 0;
    /// fmi2Instantiate: the variables are resolved; start values follow through fmi2Set* (`cset`).
    virtual void instantiate(const instance_info& info);
    /// fmi2SetupExperiment. `stop` is empty when the master gives no stop time.
    virtual void setup(sim_time start, std::optional<sim_time> stop);
    /// fmi2EnterInitializationMode.
    virtual void enter_initialization();
    /// fmi2ExitInitializationMode; the outputs are read right after it and sent to the adapter.
    virtual void exit_initialization();
    /// fmi2DoStep from `t` over `h`: the inputs are already written; the outputs are read right after it.
    virtual void step(sim_time t, sim_duration h) = 0;
    /// fmi2Terminate.
    virtual void terminate();
    /// fmi2Reset: back to the state right after instantiate(). The default throws ("not supported").
    virtual void reset();
    /// fmi2GetFMUstate: return a copy of everything step() depends on (any copyable value). The default returns an
    /// empty std::any, which means "not supported" (`csget` is then answered `e3 ... does not support FMU state`).
    /// The stub saves its own time with it.
    virtual std::any save_state();
    /// fmi2SetFMUstate with a value returned by save_state().
    virtual void restore_state(const std::any& state);

    /// Sends a log message to the FMU's logger (an `l` frame, delivered before the answer of the current command).
    /// Thread-safe; from another thread it is delivered with the next answer. Messages with status OK are dropped
    /// unless the master switched logging on (loggingOn, fmi2SetDebugLogging) for `category` (or for all).
    /// Without a connection (before serve(), after it) it goes to stderr.
    void log(fip::status s, std::string_view category, std::string_view message);
    void log_info(std::string_view message) { log(fip::status::ok, "info", message); }
    void log_warning(std::string_view message) { log(fip::status::warning, "warning", message); }
    void log_error(std::string_view message) { log(fip::status::error, "error", message); }

    /// The current communication point: the setup start time, advanced by h after each step.
    sim_time time() const noexcept { return time_; }
    /// The tolerance of fmi2SetupExperiment, if it was defined.
    std::optional<double> tolerance() const noexcept { return tolerance_; }
    /// The declared variables (declare() is called on first use).
    variables& declared_variables();

private:
    friend class detail::session;
    std::string name_;
    variables vars_;
    bool declared_ = false;
    sim_time time_{};
    std::optional<double> tolerance_;
    std::unique_ptr<detail::log_queue> logs_;
};

/// The options of a tool executable (all start with --fip except --help/-h).
struct serve_options {
    std::optional<endpoint> connect_to; ///< --fip ENDPOINT, else $FIP_ENDPOINT: connect to the adapter's listener
    std::optional<endpoint> listen_on;  ///< --fip-listen ENDPOINT: wait for an adapter to connect (tool on another host)
    milliseconds connect_timeout{10'000}; ///< --fip-timeout MS: how long to retry connecting (--fip)
    milliseconds accept_timeout = forever; ///< --fip-accept-timeout MS: how long to wait for the adapter (--fip-listen)
    microseconds spin{0};               ///< --fip-spin US: spin before blocking for the next command (default 0)
    /// The secret the adapter must prove it knows, and this tool proves it knows (PROTOCOL.md, "Authentication"):
    /// --fip-secret-file FILE, else $FIP_SECRET (how a launching adapter hands over its per-launch secret), else
    /// $FIP_SECRET_FILE. None: the tool serves an adapter that does not authenticate (--fip-listen without a secret).
    std::optional<std::string> secret;
    bool help = false;                  ///< --help, -h: print usage and the declared variables
    bool describe = false;              ///< --fip-describe: print the declared variables as a table and exit
    std::string program = "tool";       ///< argv[0], for --help and messages
};

/// Removes the options above from argv (argc is updated, argv[0] kept, the rest keeps its order) so a tool can
/// parse its own options afterwards. FIP_ENDPOINT is read when --fip/--fip-listen are absent. FIP_SECRET is read
/// and removed from the environment, so processes the tool starts (sumo, ...) do not inherit it.
/// Throws adas::error on a missing or bad value ("--fip-spin: expected microseconds, got 'x'").
serve_options extract_serve_options(int& argc, char** argv);

/// The usage text of the options above for program `program`.
std::string serve_usage(std::string_view program);

/// Prints the declared variables, one per line, tab-separated: name, type (Real/Integer/Boolean/String), causality
/// (FMI spelling or empty), start (the current value: Reals shortest round-trip, Integers decimal, Booleans
/// true/false, Strings as text), unit, description.
/// The first line is the header `name\ttype\tcausality\tstart\tunit\tdescription`; tabs and newlines inside fields
/// are replaced by spaces.
void describe_variables(tool& t, std::ostream& out);

/// Runs the tool: --help / --fip-describe print and return 0; otherwise connects (--fip, FIP_ENDPOINT) or listens
/// (--fip-listen) and runs serve_connection(). Returns 0 after `cfree`; 1 when the connection is lost (EOF: the
/// master died — a message on stderr says so) or broken (bad frame), or connecting fails; 2 on bad options, an
/// unknown argument, or no endpoint. Never throws. Before connecting it ignores SIGXFSZ for the process: a tool
/// writing past a file size limit (ulimit -f) gets a write error it reports, instead of dying (docs/failure.md).
int serve(tool& t, int argc, char** argv);
/// The same with parsed options (a tool that has its own options calls extract_serve_options() first).
int serve(tool& t, const serve_options& options);

/// The command loop on an open connection: answers commands until `cfree` has been answered, then returns (the
/// caller closes the connection). A command with bad grammar, in the wrong state or failing in the tool is answered
/// with `e<status> <message>` and the loop goes on. Throws connection_closed on EOF, frame_error on a bad frame.
/// Waits for commands without a time-out (the adapter's EOF ends the wait).
void serve_connection(tool& t, connection& conn);
/// The same for a tool with a secret: after `chello` it accepts only `cauth` and then `cprove` (and refuses a
/// peer that does not prove it knows the secret); without one (nullopt) it is the call above.
/// Throws authentication_error after answering the `e4` that refuses the peer.
void serve_connection(tool& t, connection& conn, const std::optional<std::string>& secret);

/// The peer did not authenticate (wrong proof, no challenge, a command before `cprove`): it was refused with `e4`.
class authentication_error : public adas::error {
public:
    using adas::error::error;
};

/// The path of a `file:` URI (`file:///a/b%20c` and `file:/a/b` → `/a/b c`); empty for other schemes.
std::filesystem::path path_from_file_uri(std::string_view uri);

} // namespace adas::fip
