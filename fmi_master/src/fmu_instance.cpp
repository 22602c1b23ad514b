#include "adas/fmi/fmu_instance.h"

#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>
#include <vector>

#include "adas/core/error.h"

namespace adas::fmi {

const char* status_name(fmi2Status s)
{
    switch (s) {
    case fmi2OK: return "fmi2OK";
    case fmi2Warning: return "fmi2Warning";
    case fmi2Discard: return "fmi2Discard";
    case fmi2Error: return "fmi2Error";
    case fmi2Fatal: return "fmi2Fatal";
    case fmi2Pending: return "fmi2Pending";
    }
    return "fmi2Status(?)";
}

namespace {

/// "1.5", "0.002": simulated seconds for messages, exact to the nanosecond.
std::string seconds_text(sim_time t)
{
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.10g", to_seconds(t));
    return buf;
}

/// Formats printf-style text of any length.
std::string vformat(const char* format, va_list args)
{
    if (!format) return {};
    va_list probe;
    va_copy(probe, args);
    char small[512];
    int n = std::vsnprintf(small, sizeof small, format, probe);
    va_end(probe);
    if (n < 0) return format; // a broken format: show it raw rather than nothing
    if (static_cast<std::size_t>(n) < sizeof small) return std::string(small, static_cast<std::size_t>(n));
    std::string text(static_cast<std::size_t>(n) + 1, '\0');
    std::vsnprintf(text.data(), text.size(), format, args);
    text.resize(static_cast<std::size_t>(n));
    return text;
}

/// Order of severity, to combine the stepFinished status with fmi2GetStatus's answer.
int severity(fmi2Status s) { return s == fmi2Pending ? -1 : static_cast<int>(s); }

/// Process-wide bookkeeping shared by all instances.
struct registry {
    std::mutex mutex;
    /// One load per binary path while any instance of it lives.
    std::map<std::string, std::weak_ptr<fmu_library>> libraries;
    /// GUID → instance name, for FMUs that may be instantiated only once per process.
    std::map<std::string, std::string> once_only;

    static registry& get()
    {
        static registry r;
        return r;
    }
};

std::shared_ptr<fmu_library> load_library(const std::filesystem::path& so, const std::string& label)
{
    registry& r = registry::get();
    std::lock_guard lock(r.mutex);
    std::erase_if(r.libraries, [](const auto& e) { return e.second.expired(); }); // FMUs long gone
    std::weak_ptr<fmu_library>& slot = r.libraries[so.string()];
    if (auto lib = slot.lock()) return lib;
    auto lib = std::make_shared<fmu_library>(so, label); // may throw: the empty slot is harmless
    slot = lib;
    return lib;
}

} // namespace

/// The C callbacks handed to the FMU; componentEnvironment is the fmu_instance.
struct instance_callbacks {
    static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status, fmi2String category,
                       fmi2String message, ...)
    {
        // Nothing may propagate into the FMU's C code.
        try {
            va_list args;
            va_start(args, message);
            std::string text = vformat(message, args);
            va_end(args);
            if (env) {
                static_cast<fmu_instance*>(env)->on_log(status, category, text.c_str());
            } else {
                std::fprintf(stderr, "[%s] %s %s: %s\n", instance ? instance : "?", status_name(status),
                             category ? category : "", text.c_str());
            }
        } catch (...) {
        }
    }

    static void step_finished(fmi2ComponentEnvironment env, fmi2Status status)
    {
        if (env) static_cast<fmu_instance*>(env)->on_step_finished(status);
    }

    static void* allocate(std::size_t count, std::size_t size) { return std::calloc(count, size); }
    static void release(void* p) { std::free(p); }
};

fmu_instance::fmu_instance(std::shared_ptr<const fmu_package> package, std::string instance_name,
                           instance_options options)
    : package_(std::move(package)), name_(std::move(instance_name)), options_(std::move(options))
{
    const model_description& md = package_->description();

    if (md.can_be_instantiated_only_once) {
        registry& r = registry::get();
        std::lock_guard lock(r.mutex);
        auto [it, inserted] = r.once_only.emplace(md.guid, name_);
        if (!inserted)
            throw error("FMU '" + name_ + "': " + package_->origin().string() +
                        " declares canBeInstantiatedOnlyOncePerProcess and instance '" + it->second +
                        "' of it is still alive (use a single instance of this FMU per process)");
        once_key_ = md.guid;
    }
    // From here on a throw skips the destructor: release the registration ourselves.
    try {
        try {
            library_ = load_library(package_->binary_path(), name_);
        } catch (const error& e) {
            // Name the binary inside what the user opened, not inside our temporary extraction directory.
            std::string msg = e.what();
            const std::string root = package_->root().string(), origin = package_->origin().string();
            for (std::size_t at = msg.find(root); at != std::string::npos; at = msg.find(root, at + origin.size()))
                msg.replace(at, root.size(), origin);
            throw error(msg);
        }
        const fmi2_functions& fn = library_->fn();

        const char* platform = fn.get_types_platform();
        if (!platform || std::strcmp(platform, fmi2TypesPlatform) != 0)
            throw error("FMU '" + name_ + "': fmi2GetTypesPlatform() is '" + (platform ? platform : "(null)") +
                        "', expected '" fmi2TypesPlatform "' (the binary uses other FMI types than this importer)");
        const char* version = fn.get_version();
        if (!version || std::strncmp(version, "2.0", 3) != 0)
            throw error("FMU '" + name_ + "': fmi2GetVersion() is '" + (version ? version : "(null)") +
                        "', expected 2.0 (the binary implements another FMI version)");

        async_ = options_.allow_async && md.can_run_asynchronously;
        callbacks_.logger = &instance_callbacks::logger;
        callbacks_.allocateMemory = &instance_callbacks::allocate;
        callbacks_.freeMemory = &instance_callbacks::release;
        // Without stepFinished an FMU must step synchronously (FMI 2.0 §4.2.2), so this also opts out of async.
        callbacks_.stepFinished = async_ ? &instance_callbacks::step_finished : nullptr;
        callbacks_.componentEnvironment = this;

        const std::string resources = package_->resource_uri();
        component_ = fn.instantiate(name_.c_str(), fmi2CoSimulation, md.guid.c_str(), resources.c_str(), &callbacks_,
                                    options_.visible ? fmi2True : fmi2False,
                                    options_.logging_on ? fmi2True : fmi2False);
        if (!component_) {
            std::string logged;
            {
                std::lock_guard lock(log_mutex_);
                logged = last_error_.empty() ? "the FMU logged no error" : "FMU says: " + last_error_;
            }
            throw error("FMU '" + name_ + "': fmi2Instantiate returned NULL (" + logged +
                        "; check that the modelDescription GUID matches the binary)");
        }
    } catch (...) {
        if (!once_key_.empty()) {
            registry& r = registry::get();
            std::lock_guard lock(r.mutex);
            r.once_only.erase(once_key_);
        }
        throw;
    }
}

fmu_instance::~fmu_instance()
{
    if (component_ && !fatal_) {
        const fmi2_functions& fn = library_->fn();
        // FMI 2.0 wants a step in progress cancelled and a running instance terminated before it is freed.
        // Statuses are ignored: a destructor cannot report them and the FMU has logged what went wrong.
        if (pending_ && step_done_.load(std::memory_order_acquire) == 0) {
            fn.cancel_step(component_);
        } else if (can_terminate()) {
            fn.terminate(component_);
        }
        fn.free_instance(component_);
    }
    if (!once_key_.empty()) {
        registry& r = registry::get();
        std::lock_guard lock(r.mutex);
        r.once_only.erase(once_key_);
    }
}

void fmu_instance::report(fmi2Status s, const std::string& category, const std::string& message)
{
    if (options_.sink) {
        options_.sink(name_, s, category, message);
    } else if (s != fmi2OK || options_.logging_on) {
        std::fprintf(stderr, "[%s] %s %s: %s\n", name_.c_str(), status_name(s), category.c_str(), message.c_str());
    }
}

void fmu_instance::on_log(fmi2Status s, const char* category, const char* message)
{
    const std::string text = message ? message : "";
    if (s == fmi2Discard || s == fmi2Error || s == fmi2Fatal) {
        std::lock_guard lock(log_mutex_);
        last_error_ = text;
    }
    report(s, category ? category : "", text);
}

void fmu_instance::on_step_finished(fmi2Status s)
{
    step_result_.store(s, std::memory_order_relaxed);
    step_done_.store(1, std::memory_order_release);
    step_done_.notify_all();
}

void fmu_instance::check(fmi2Status s, const char* function, bool discard_is_error)
{
    switch (s) {
    case fmi2OK: return;
    case fmi2Warning:
        report(fmi2Warning, "adas", std::string(function) + " returned fmi2Warning at t=" +
                                        seconds_text(report_time()) + " s");
        return;
    case fmi2Discard:
        if (!discard_is_error) return;
        break;
    case fmi2Error: failed_ = true; break;
    case fmi2Fatal:
        failed_ = true;
        fatal_ = true;
        break;
    case fmi2Pending: break;
    }
    std::string logged;
    {
        std::lock_guard lock(log_mutex_);
        logged = last_error_.empty() ? "(the FMU logged no error message)" : last_error_;
        last_error_.clear(); // consumed: a later failure must not repeat it
    }
    if (s == fmi2Pending)
        logged = "only fmi2DoStep of an FMU that may run asynchronously can answer fmi2Pending; " + logged;
    throw error("FMU '" + name_ + "': " + function + " failed at t=" + seconds_text(report_time()) + " s with " +
                status_name(s) + ": " + logged);
}

void fmu_instance::setup_experiment(sim_time start, std::optional<sim_time> stop, std::optional<double> tolerance)
{
    time_ = start;
    check(library_->fn().setup_experiment(component_, tolerance ? fmi2True : fmi2False, tolerance.value_or(0.0),
                                          to_seconds(start), stop ? fmi2True : fmi2False,
                                          stop ? to_seconds(*stop) : 0.0),
          "fmi2SetupExperiment");
}

void fmu_instance::enter_initialization_mode()
{
    check(library_->fn().enter_initialization_mode(component_), "fmi2EnterInitializationMode");
}

void fmu_instance::exit_initialization_mode()
{
    check(library_->fn().exit_initialization_mode(component_), "fmi2ExitInitializationMode");
    running_ = true;
}

namespace {
template <typename A, typename B>
void check_sizes(const std::string& name, const char* function, const A& vr, const B& v)
{
    if (vr.size() != v.size())
        throw error("FMU '" + name + "': " + function + " given " + std::to_string(vr.size()) +
                    " value references but " + std::to_string(v.size()) + " values (pass one value per reference)");
}
} // namespace

void fmu_instance::set_real(std::span<const fmi2ValueReference> vr, std::span<const fmi2Real> v)
{
    check_sizes(name_, "fmi2SetReal", vr, v);
    check(library_->fn().set_real(component_, vr.data(), vr.size(), v.data()), "fmi2SetReal");
}

void fmu_instance::set_integer(std::span<const fmi2ValueReference> vr, std::span<const fmi2Integer> v)
{
    check_sizes(name_, "fmi2SetInteger", vr, v);
    check(library_->fn().set_integer(component_, vr.data(), vr.size(), v.data()), "fmi2SetInteger");
}

void fmu_instance::set_boolean(std::span<const fmi2ValueReference> vr, std::span<const fmi2Boolean> v)
{
    check_sizes(name_, "fmi2SetBoolean", vr, v);
    check(library_->fn().set_boolean(component_, vr.data(), vr.size(), v.data()), "fmi2SetBoolean");
}

void fmu_instance::set_string(std::span<const fmi2ValueReference> vr, std::span<const fmi2String> v)
{
    check_sizes(name_, "fmi2SetString", vr, v);
    check(library_->fn().set_string(component_, vr.data(), vr.size(), v.data()), "fmi2SetString");
}

void fmu_instance::get_real(std::span<const fmi2ValueReference> vr, std::span<fmi2Real> v)
{
    check_sizes(name_, "fmi2GetReal", vr, v);
    check(library_->fn().get_real(component_, vr.data(), vr.size(), v.data()), "fmi2GetReal");
}

void fmu_instance::get_integer(std::span<const fmi2ValueReference> vr, std::span<fmi2Integer> v)
{
    check_sizes(name_, "fmi2GetInteger", vr, v);
    check(library_->fn().get_integer(component_, vr.data(), vr.size(), v.data()), "fmi2GetInteger");
}

void fmu_instance::get_boolean(std::span<const fmi2ValueReference> vr, std::span<fmi2Boolean> v)
{
    check_sizes(name_, "fmi2GetBoolean", vr, v);
    check(library_->fn().get_boolean(component_, vr.data(), vr.size(), v.data()), "fmi2GetBoolean");
}

void fmu_instance::get_string(std::span<const fmi2ValueReference> vr, std::span<std::string> v)
{
    check_sizes(name_, "fmi2GetString", vr, v);
    std::vector<fmi2String> raw(vr.size(), nullptr);
    check(library_->fn().get_string(component_, vr.data(), vr.size(), raw.data()), "fmi2GetString");
    for (std::size_t i = 0; i < raw.size(); ++i) v[i] = raw[i] ? raw[i] : "";
}

bool fmu_instance::start_step(sim_time t, sim_duration h)
{
    if (pending_)
        throw error("FMU '" + name_ + "': fmi2DoStep at t=" + seconds_text(t) +
                    " s while the previous step is still pending (call wait_step() first)");
    step_start_ = t;
    step_size_ = h;
    in_step_ = true;
    // Reset before the call: an asynchronous FMU may call stepFinished before fmi2DoStep returns.
    step_done_.store(0, std::memory_order_relaxed);
    step_result_.store(fmi2OK, std::memory_order_relaxed);
    const fmi2Status s = library_->fn().do_step(component_, to_seconds(t), to_seconds(h), fmi2True);
    if (s == fmi2Pending) {
        if (!async_) check(s, "fmi2DoStep"); // throws: no stepFinished was given, so pending is illegal
        pending_ = true;
        return false;
    }
    check(s, "fmi2DoStep");
    in_step_ = false;
    time_ = t + h;
    return true;
}

void fmu_instance::wait_step()
{
    if (!pending_)
        throw error("FMU '" + name_ + "': wait_step() without a pending step (start_step() returned true or was "
                    "not called)");
    // Spin briefly: a step that ends within microseconds costs no wake-up (cross-core wake-ups cost ≈35 µs on
    // the target machines), then sleep on the atomic until stepFinished stores 1.
    if (step_done_.load(std::memory_order_acquire) == 0) {
        const auto spin_until = std::chrono::steady_clock::now() + std::chrono::microseconds(20);
        while (step_done_.load(std::memory_order_acquire) == 0 && std::chrono::steady_clock::now() < spin_until) {
#if defined(__x86_64__) || defined(__i386__)
            __builtin_ia32_pause();
#else
            std::this_thread::yield();
#endif
        }
        while (step_done_.load(std::memory_order_acquire) == 0) step_done_.wait(0, std::memory_order_acquire);
    }
    pending_ = false;

    fmi2Status result = fmi2Pending;
    check(library_->fn().get_status(component_, fmi2DoStepStatus, &result), "fmi2GetStatus(fmi2DoStepStatus)");
    if (result == fmi2Pending)
        throw error("FMU '" + name_ + "': fmi2DoStep at t=" + seconds_text(step_start_) +
                    " s called stepFinished but fmi2GetStatus(fmi2DoStepStatus) still answers fmi2Pending (the FMU "
                    "breaks the FMI 2.0 asynchronous protocol; run it with asynchronous steps off)");
    // Take the worse of the two reports, should the FMU's two answers disagree.
    const auto callback = static_cast<fmi2Status>(step_result_.load(std::memory_order_relaxed));
    if (severity(callback) > severity(result)) result = callback;
    check(result, "fmi2DoStep");
    in_step_ = false;
    time_ = step_start_ + step_size_;
}

void fmu_instance::cancel_step()
{
    check(library_->fn().cancel_step(component_), "fmi2CancelStep", false);
    pending_ = false;
}

void fmu_instance::terminate()
{
    check(library_->fn().terminate(component_), "fmi2Terminate");
    terminated_ = true;
}

void fmu_instance::reset()
{
    check(library_->fn().reset(component_), "fmi2Reset");
    // Back to the state right after fmi2Instantiate.
    terminated_ = running_ = failed_ = in_step_ = pending_ = false;
    time_ = sim_time{};
    state_times_.clear();
}

void fmu_instance::require_state_support(const char* function) const
{
    if (!description().can_get_and_set_state)
        throw error("FMU '" + name_ + "': " + function + " is not available: " + package_->origin().string() +
                    " does not declare canGetAndSetFMUstate=\"true\" (this FMU cannot save and restore its state)");
}

fmi2FMUstate fmu_instance::get_state()
{
    require_state_support("fmi2GetFMUstate");
    fmi2FMUstate s = nullptr;
    check(library_->fn().get_fmu_state(component_, &s), "fmi2GetFMUstate");
    state_times_[s] = time_;
    return s;
}

void fmu_instance::set_state(fmi2FMUstate s)
{
    require_state_support("fmi2SetFMUstate");
    check(library_->fn().set_fmu_state(component_, s), "fmi2SetFMUstate");
    // The FMU is back at the time the state was taken.
    if (auto it = state_times_.find(s); it != state_times_.end()) time_ = it->second;
}

void fmu_instance::free_state(fmi2FMUstate& s)
{
    require_state_support("fmi2FreeFMUstate");
    if (!s) return;
    state_times_.erase(s);
    check(library_->fn().free_fmu_state(component_, &s), "fmi2FreeFMUstate");
    s = nullptr;
}

} // namespace adas::fmi
