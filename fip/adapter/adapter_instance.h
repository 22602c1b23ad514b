#pragma once
/// One instance of the generic FIP adapter FMU: what fmi2Instantiate returns as the fmi2Component. It owns the tool
/// process (or the connection to a running tool), forwards every FMI call as a FIP command, validates value
/// references locally, caches sets until a command needs them and outputs until they can change, and runs
/// asynchronous steps (fmi2Pending, then stepFinished / fmi2GetStatus). docs/fip.md, "The adapter FMU".
#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "adas/fip/protocol.h"
#include "adas/fip/transport.h"
#include "adas/fip/values.h"
#include "adas/fmi/fmi2.h"
#include "tool_config.h"
#include "tool_coupling.h"


namespace adas::fip::adapter {

class step_collector;

class instance {
public:
    /// fmi2Instantiate. Returns nullptr after logging why (through the logger, with the instance name).
    static instance* create(fmi2String instance_name, fmi2Type type, fmi2String guid, fmi2String resource_location,
                            const fmi2CallbackFunctions* functions, fmi2Boolean logging_on) noexcept;
    /// fmi2FreeInstance: `cfree`, then the tool is given the shutdown time-out to exit, then SIGTERM, then SIGKILL;
    /// always reaped. The temporary directory is removed.
    ~instance();
    instance(const instance&) = delete;
    instance& operator=(const instance&) = delete;

    fmi2Status set_debug_logging(bool on, std::size_t n, const fmi2String categories[]);
    fmi2Status setup_experiment(bool tolerance_defined, double tolerance, double start, bool stop_defined,
                                double stop);
    fmi2Status enter_initialization_mode();
    fmi2Status exit_initialization_mode();
    fmi2Status terminate();
    fmi2Status reset();

    fmi2Status get_real(const fmi2ValueReference vr[], std::size_t n, fmi2Real value[]);
    fmi2Status get_integer(const fmi2ValueReference vr[], std::size_t n, fmi2Integer value[]);
    fmi2Status get_boolean(const fmi2ValueReference vr[], std::size_t n, fmi2Boolean value[]);
    fmi2Status get_string(const fmi2ValueReference vr[], std::size_t n, fmi2String value[]);
    fmi2Status set_real(const fmi2ValueReference vr[], std::size_t n, const fmi2Real value[]);
    fmi2Status set_integer(const fmi2ValueReference vr[], std::size_t n, const fmi2Integer value[]);
    fmi2Status set_boolean(const fmi2ValueReference vr[], std::size_t n, const fmi2Boolean value[]);
    fmi2Status set_string(const fmi2ValueReference vr[], std::size_t n, const fmi2String value[]);

    fmi2Status do_step(double t, double h);
    fmi2Status cancel_step();
    fmi2Status get_status(fmi2StatusKind kind, fmi2Status* value);
    fmi2Status get_real_status(fmi2StatusKind kind, fmi2Real* value);
    fmi2Status get_integer_status(fmi2StatusKind kind, fmi2Integer* value);
    fmi2Status get_boolean_status(fmi2StatusKind kind, fmi2Boolean* value);
    fmi2Status get_string_status(fmi2StatusKind kind, fmi2String* value);

    fmi2Status get_fmu_state(fmi2FMUstate* state);
    fmi2Status set_fmu_state(fmi2FMUstate state);
    fmi2Status free_fmu_state(fmi2FMUstate* state);

    /// Logs `message` as coming from this instance (fmi2OK messages only with logging on).
    void log(fmi2Status s, const char* category, const std::string& message);
    /// For functions the adapter does not support: logs "<function> is not supported ..." and answers fmi2Error.
    fmi2Status unsupported(const char* function, const char* why);

private:
    /// Where the instance is in FMI 2.0's co-simulation state machine (as far as the adapter needs to know).
    enum class phase { instantiated, initialization, stepping, pending, terminated, failed };

    struct variable {
        variable_config config;
        double real = 0;
        std::int32_t integer = 0;
        bool boolean = false;
        std::string string;
        std::uint64_t generation = 0; ///< the value is current while this equals generation_
        int pending_slot = -1;        ///< index into the pending set list of its type, or -1
    };

    /// A connection failure, time-out or protocol violation: the tool cannot be used any more.
    enum class loss { timeout, closed, garbage, local }; ///< local: this process failed (out of descriptors…)

    instance(std::string name, const fmi2CallbackFunctions& callbacks, bool logging_on);
    void start(const std::string& guid, const std::string& resource_location);
    void build_variable_table();
    void handshake(const std::string& guid, const std::string& resource_location);
    void queue_start_values();

    /// Index into vars_ of (type, vr), or -1.
    int find(value_type t, fmi2ValueReference vr) const;
    /// "no Real variable has value reference 42 (...)", logged; returns fmi2Error.
    fmi2Status unknown_vr(const char* function, value_type t, fmi2ValueReference vr);
    /// Why `v` cannot be set now, or empty when it can.
    std::string not_settable(const variable& v) const;

    /// Before any call but fmi2GetStatus/fmi2CancelStep: collects a finished asynchronous step; false (with
    /// fmi2Error logged) while one is still running or when the tool has failed before.
    bool ready(const char* function);
    /// The "t=… s" of messages.
    std::string time_text() const;

    /// Appends `payload` as a frame to the outgoing batch.
    void queue_frame(const std::string& payload);
    /// Appends a `cset` frame with the cached sets (if any) to the batch and forgets them; returns whether it did.
    bool queue_pending_sets();
    void clear_pending_sets();
    /// Sends the batch, then reads one answer per verb in `expected`, forwarding log frames. Returns the worst
    /// status; the last acknowledgement's payload is left in rx_. On a transport or protocol failure the tool is
    /// stopped, the failure logged, and fmi2Error returned.
    /// `parse_last` (if given) reads the last acknowledgement's results; its exceptions count as protocol failures.
    fmi2Status exchange(const char* function, std::initializer_list<verb> expected,
                        std::chrono::milliseconds timeout, const std::function<void(cursor&)>& parse_last = {});
    /// Reads frames until the answer to `v` (log frames are forwarded). Throws the transport's exceptions.
    fmi2Status read_answer(verb v, std::chrono::steady_clock::time_point deadline, bool blocking, bool& got);
    /// Stores the value lists after an acknowledgement (in rx_, cursor at `c`) into the cache as current.
    void store_values(cursor& c, const char* function);
    /// Stops the tool after a transport failure and records why; returns fmi2Error.
    fmi2Status lose_tool(const char* function, loss kind, const std::string& what);
    /// The tool's last output as a message suffix, or a note that it wrote nothing.
    std::string tool_output() const;
    /// "the tool 'mass' (pid 1234)" or "the tool at tcp:host:5555".
    std::string tool_label() const;

    template <class T>
    fmi2Status get_values(const char* function, value_type t, const fmi2ValueReference vr[], std::size_t n, T value[]);
    template <class T>
    fmi2Status set_values(const char* function, value_type t, const fmi2ValueReference vr[], std::size_t n,
                          const T value[]);

    // Asynchronous steps.
    friend class step_collector;
    /// Reads the step's answer (blocking until the deadline, or only what is there when !blocking; past the
    /// deadline that is the time-out) and stores the outputs; true when the step is over (status in step_status_).
    bool collect_step(bool blocking);
    /// stepFinished, unless the step was cancelled.
    void notify_step_finished();
    void finish_pending();
    /// Closes the connection (and takes it out of the collector's epoll first).
    void close_connection();
    /// FIP_ASYNC=reader: the per-instance thread's loop.
    void reader_loop();

    std::string name_;
    fmi2CallbackFunctions callbacks_{};
    std::atomic<bool> logging_on_{false};
    tool_config config_;
    std::unique_ptr<tool_coupling> tool_; ///< how the tool is reached (its process, link, directory)

    std::vector<variable> vars_;
    std::vector<std::int32_t> dense_[4];                      ///< vr → index into vars_, per type (small vrs)
    std::unordered_map<std::uint64_t, std::int32_t> sparse_;  ///< (type, vr) → index, for the others

    bool started_ = false; ///< fmi2Instantiate succeeded

    phase phase_ = phase::instantiated;
    std::string failure_;          ///< why the tool is gone (phase failed)
    std::string failure_where_;    ///< "the tool 'x' (pid n) was lost in fmi2DoStep at t=…", for later calls
    bool tool_lost_ = false;       ///< the connection is unusable; the tool has been stopped
    fmi2Status last_step_status_ = fmi2OK;
    std::uint64_t generation_ = 1; ///< bumped whenever cached values may have become stale
    value_lists pending_;          ///< sets not sent yet
    std::vector<int> pending_vars_;
    std::int64_t time_ns_ = 0;     ///< where the tool is: the end of the last completed step
    std::int64_t step_end_ns_ = 0; ///< end of the step in progress

    std::string tx_;           ///< outgoing batch of frames
    std::string payload_;      ///< scratch for one payload
    std::string rx_;           ///< last received payload
    vr_lists stale_;           ///< gets that need the tool
    value_lists received_;     ///< scratch for decoded lists
    step_command step_;        ///< reused step command

    // Asynchronous step state. Between fmi2DoStep answering fmi2Pending and the collection of the answer, the
    // collector thread (or fmi2GetStatus in poll mode) alone touches the receiving side, the cache and process_.
    std::shared_ptr<step_collector> collector_;
    // FIP_ASYNC=reader: a thread of this instance, woken by fmi2DoStep, blocks in collect_step(true).
    std::thread reader_;
    std::atomic<std::uint32_t> reader_wake_{0};
    std::atomic<bool> reader_stop_{false};
    std::atomic<int> step_done_{0}; ///< 1 once the pending step's answer (or failure) is in
    fmi2Status step_status_ = fmi2OK;
    std::chrono::steady_clock::time_point step_deadline_{};
    std::atomic<bool> cancelled_{false};

    // Counted for the summary logged at fmi2FreeInstance (with logging on): tests check "one step, one round trip".
    std::uint64_t round_trips_ = 0; ///< writes that waited for an answer (a batch of pipelined frames counts once)
    std::uint64_t steps_ = 0;
};

} // namespace adas::fip::adapter
