#pragma once
/// One instance of an FMI 2.0 co-simulation FMU, with its callbacks, status checks and error messages.
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>

#include "adas/core/time.h"
#include "adas/fmi/fmu_library.h"
#include "adas/fmi/fmu_package.h"

namespace adas::fmi {

/// Where FMU log messages go: (instance, status, category, message). Called from any thread.
using log_sink = std::function<void(const std::string& instance, fmi2Status status, const std::string& category,
                                    const std::string& message)>;

/// Options of one instance.
struct instance_options {
    bool logging_on = false;  ///< loggingOn of fmi2Instantiate
    bool visible = false;     ///< visible of fmi2Instantiate
    bool allow_async = true;  ///< hand a stepFinished callback to FMUs that declare canRunAsynchronuously
    log_sink sink;            ///< empty: warnings and errors to stderr
};

/// Name of an fmi2Status ("fmi2OK", ...).
const char* status_name(fmi2Status s);

/// An instantiated FMU. Not movable: the callback struct handed to the FMU lives inside it.
/// Every call checks its status; fmi2Error, fmi2Fatal and (for doStep) fmi2Discard throw adas::error naming the
/// instance, the function, the simulated time and the FMU's last logged error.
class fmu_instance {
public:
    fmu_instance(std::shared_ptr<const fmu_package> package, std::string instance_name, instance_options options = {});
    ~fmu_instance(); ///< fmi2FreeInstance (never throws)
    fmu_instance(const fmu_instance&) = delete;
    fmu_instance& operator=(const fmu_instance&) = delete;

    const std::string& name() const { return name_; }
    const model_description& description() const { return package_->description(); }
    const fmu_package& package() const { return *package_; }
    /// True when steps may answer fmi2Pending (the FMU declared canRunAsynchronuously and got stepFinished).
    bool asynchronous() const { return async_; }

    void setup_experiment(sim_time start, std::optional<sim_time> stop, std::optional<double> tolerance = {});
    void enter_initialization_mode();
    void exit_initialization_mode();

    void set_real(std::span<const fmi2ValueReference> vr, std::span<const fmi2Real> v);
    void set_integer(std::span<const fmi2ValueReference> vr, std::span<const fmi2Integer> v);
    void set_boolean(std::span<const fmi2ValueReference> vr, std::span<const fmi2Boolean> v);
    void set_string(std::span<const fmi2ValueReference> vr, std::span<const fmi2String> v);
    void get_real(std::span<const fmi2ValueReference> vr, std::span<fmi2Real> v);
    void get_integer(std::span<const fmi2ValueReference> vr, std::span<fmi2Integer> v);
    void get_boolean(std::span<const fmi2ValueReference> vr, std::span<fmi2Boolean> v);
    /// Strings are copied out at once: the FMU's pointers are only valid until its next call.
    void get_string(std::span<const fmi2ValueReference> vr, std::span<std::string> v);

    /// fmi2DoStep from t over h. Returns true when the step is done, false when it answered fmi2Pending
    /// (then call wait_step()).
    bool start_step(sim_time t, sim_duration h);
    /// For a pending step: waits for stepFinished (spinning briefly, then blocking) and checks fmi2DoStepStatus.
    void wait_step();
    /// start_step + wait_step.
    void do_step(sim_time t, sim_duration h)
    {
        if (!start_step(t, h)) wait_step();
    }
    void cancel_step();
    /// True between a start_step() that answered fmi2Pending and the wait_step() that collects it.
    bool step_pending() const noexcept { return pending_; }
    /// For a pending step: true once the FMU has called stepFinished (wait_step() will not block).
    bool step_finished() const noexcept { return step_done_.load(std::memory_order_acquire) != 0; }

    void terminate();
    /// True when fmi2Terminate is legal and due: initialised, not terminated, no failed call. After a failed
    /// initialisation it is false: FMI 2.0 then allows only fmi2Reset or fmi2FreeInstance.
    bool can_terminate() const noexcept { return running_ && !terminated_ && !failed_; }
    void reset();

    /// FMU state (only when canGetAndSetFMUstate); throws adas::error otherwise.
    fmi2FMUstate get_state();
    void set_state(fmi2FMUstate s);
    void free_state(fmi2FMUstate& s);

    /// The time the last completed step ended at.
    sim_time time() const { return time_; }

private:
    friend struct instance_callbacks;
    void check(fmi2Status s, const char* function, bool discard_is_error = true);
    void on_log(fmi2Status s, const char* category, const char* message);
    void on_step_finished(fmi2Status s);
    /// Routes one message to options_.sink, or to stderr (warnings and errors; info only when logging_on).
    void report(fmi2Status s, const std::string& category, const std::string& message);
    /// The simulated time a failure is reported at: the start of a step in progress, else time_.
    sim_time report_time() const { return in_step_ ? step_start_ : time_; }
    void require_state_support(const char* function) const;

    std::shared_ptr<const fmu_package> package_;
    std::shared_ptr<fmu_library> library_;
    std::string name_;
    instance_options options_;
    fmi2CallbackFunctions callbacks_{};
    fmi2Component component_ = nullptr;
    bool async_ = false;
    bool terminated_ = false;
    bool running_ = false;  ///< fmi2ExitInitializationMode succeeded (fmi2Terminate is due before freeing)
    bool failed_ = false;   ///< a call answered fmi2Error or fmi2Fatal: only fmi2Reset/fmi2FreeInstance are legal
    bool fatal_ = false;    ///< a call answered fmi2Fatal: no further call is legal, not even fmi2FreeInstance
    bool in_step_ = false;  ///< between fmi2DoStep and the step's completion
    bool pending_ = false;  ///< fmi2DoStep answered fmi2Pending and wait_step() has not collected it yet
    std::string once_key_;  ///< GUID registered as live when canBeInstantiatedOnlyOncePerProcess
    std::map<fmi2FMUstate, sim_time> state_times_; ///< time_ at each get_state, restored by set_state
    sim_time time_{};
    sim_time step_start_{};
    sim_duration step_size_{};
    std::atomic<int> step_done_{0}; ///< 0 running, 1 finished (stepFinished called)
    std::atomic<int> step_result_{fmi2OK};
    std::mutex log_mutex_;
    std::string last_error_; ///< the FMU's last logged discard/error/fatal message, appended to exceptions
};

} // namespace adas::fmi
