#include "adapter_instance.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>

#include "adas/core/error.h"
#include "step_collector.h"

namespace adas::fip::adapter {

namespace fs = std::filesystem;
using clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

namespace {

/// Thrown inside create() when the failure has already been logged.
struct already_logged {};

int type_index(value_type t)
{
    switch (t) {
    case value_type::real: return 0;
    case value_type::integer: return 1;
    case value_type::boolean: return 2;
    case value_type::string: return 3;
    }
    return 0;
}

std::int64_t to_ns(double seconds) { return static_cast<std::int64_t>(std::llround(seconds * 1e9)); }

/// The worse of two statuses (fmi2Pending is not a result here).
fmi2Status worse(fmi2Status a, fmi2Status b) { return b > a ? b : a; }

/// "an input", "a parameter", ... for messages.
const char* causality_text(fip::causality c)
{
    switch (c) {
    case fip::causality::parameter: return "a parameter";
    case fip::causality::calculated_parameter: return "a calculated parameter";
    case fip::causality::input: return "an input";
    case fip::causality::output: return "an output";
    case fip::causality::local: return "a local variable";
    case fip::causality::independent: return "the independent variable";
    }
    return "a variable";
}

/// A saved FMU state: the tool's id for it, and where the adapter's clock was.
struct saved_state {
    std::uint64_t id = 0;
    std::int64_t time_ns = 0;
};

} // namespace

// --- Creation -----------------------------------------------------------------------------------------------------

instance::instance(std::string name, const fmi2CallbackFunctions& callbacks, bool logging_on)
    : name_(std::move(name)), callbacks_(callbacks)
{
    logging_on_.store(logging_on, std::memory_order_relaxed);
}

instance* instance::create(fmi2String instance_name, fmi2Type type, fmi2String guid, fmi2String resource_location,
                           const fmi2CallbackFunctions* functions, fmi2Boolean logging_on) noexcept
{
    if (!functions || !functions->logger) return nullptr; // nobody to tell why
    const std::string name = instance_name ? instance_name : "";
    std::unique_ptr<instance> self;
    try {
        self.reset(new instance(name, *functions, logging_on != fmi2False));
        if (type != fmi2CoSimulation)
            throw error("this is a co-simulation FMU (a FIP tool coupling); it cannot be instantiated for model "
                        "exchange");
        if (!guid || !resource_location)
            throw error(std::string(!guid ? "fmuGUID" : "fmuResourceLocation") + " is NULL");
        self->start(guid, resource_location);
        return self.release();
    } catch (const already_logged&) {
    } catch (const std::exception& e) {
        const std::string msg = std::string("fmi2Instantiate: ") + e.what();
        if (self) self->log(fmi2Error, "logStatusError", msg);
        else functions->logger(functions->componentEnvironment, name.c_str(), fmi2Error, "logStatusError", "%s",
                               msg.c_str());
    }
    return nullptr; // the destructor stops a tool that was started
}

void instance::start(const std::string& guid, const std::string& resource_location)
{
    config_ = load_tool_config(resource_dir_from_uri(resource_location));
    if (guid != config_.guid)
        throw error("GUID " + guid + " does not match " + config_.guid + " in " + config_.file.string() +
                    " (modelDescription.xml and resources/fip.json come from different packagings; rebuild the FMU)");
    build_variable_table();
    tool_ = std::make_unique<tool_coupling>(config_, name_, [this](fmi2Status st, const char* category,
                                                                 const std::string& message) { log(st, category, message); });
    round_trips_ += tool_->round_trips();
    handshake(guid, resource_location);
    queue_start_values();
    started_ = true;
}

void instance::build_variable_table()
{
    vars_.clear();
    std::uint32_t max_vr[4] = {0, 0, 0, 0};
    for (const auto& vc : config_.variables) {
        variable v;
        v.config = vc;
        vars_.push_back(std::move(v));
        max_vr[type_index(vc.type)] = std::max(max_vr[type_index(vc.type)], vc.vr);
    }
    // Value references are usually small and dense: a table lookup per vr, a hash map only for outliers.
    constexpr std::uint32_t dense_limit = 1u << 16;
    for (int t = 0; t < 4; ++t) dense_[t].assign(std::min(max_vr[t], dense_limit - 1) + 1, -1);
    for (std::size_t i = 0; i < vars_.size(); ++i) {
        const auto& c = vars_[i].config;
        const int t = type_index(c.type);
        if (find(c.type, c.vr) >= 0)
            throw error(config_.file.string() + ": " + std::string(type_name(c.type)) + " value reference " +
                        std::to_string(c.vr) + " is used twice ('" + vars_[static_cast<std::size_t>(find(c.type, c.vr))].config.name +
                        "' and '" + c.name + "'; regenerate the FMU with fip-package)");
        if (c.vr < dense_limit) dense_[t][c.vr] = static_cast<std::int32_t>(i);
        else sparse_[(static_cast<std::uint64_t>(t) << 32) | c.vr] = static_cast<std::int32_t>(i);
    }
}

int instance::find(value_type t, fmi2ValueReference vr) const
{
    const auto& d = dense_[type_index(t)];
    if (vr < d.size()) return d[vr];
    auto it = sparse_.find((static_cast<std::uint64_t>(type_index(t)) << 32) | vr);
    return it == sparse_.end() ? -1 : it->second;
}

void instance::handshake(const std::string& guid, const std::string& resource_location)
{
    inst_command cmd;
    cmd.instance_name = name_;
    cmd.guid = guid;
    cmd.resource_uri = resource_location;
    cmd.logging_on = logging_on_.load(std::memory_order_relaxed);
    for (const auto& v : vars_) cmd.variables.push_back({v.config.type, v.config.vr, v.config.causality, v.config.name});
    // Over a socket `chello` (and the challenge) went out when the tool connected, and the adapter's proof travels
    // with `cinst`; in-process `chello` travels here.
    const bool hello = tool_->in_process();
    const std::string& prove = tool_->prove_payload();
    if (hello) {
        payload_.clear();
        append_hello(payload_);
        queue_frame(payload_);
    }
    if (!prove.empty()) queue_frame(prove);
    payload_.clear();
    append_command(payload_, cmd);
    queue_frame(payload_);
    const fmi2Status st = hello            ? exchange("fmi2Instantiate", {verb::hello, verb::inst}, config_.tune.startup)
                          : prove.empty() ? exchange("fmi2Instantiate", {verb::inst}, config_.tune.startup)
                                          : exchange("fmi2Instantiate", {verb::prove, verb::inst}, config_.tune.startup);
    if (st >= fmi2Error) throw already_logged{};
    log(fmi2OK, "logFip", "coupled to " + tool_label() + " on " + tool_->endpoint());
}

void instance::queue_start_values()
{
    // The modelDescription's start values are the tool's starting point (tool.h: "start values follow through
    // fmi2Set*"); they travel with the first command, costing no round trip of their own.
    for (std::size_t i = 0; i < vars_.size(); ++i) {
        variable& v = vars_[i];
        const auto& c = v.config;
        if (!c.start || c.constant) continue;
        if (c.causality != fip::causality::parameter && c.causality != fip::causality::input) continue;
        const nlohmann::json& s = *c.start;
        const fmi2ValueReference vr[1] = {c.vr};
        switch (c.type) {
        case value_type::real: {
            const fmi2Real x[1] = {s.get<double>()};
            set_values("start values", c.type, vr, 1, x);
            break;
        }
        case value_type::integer: {
            const fmi2Integer x[1] = {s.get<int>()};
            set_values("start values", c.type, vr, 1, x);
            break;
        }
        case value_type::boolean: {
            const fmi2Boolean x[1] = {s.is_boolean() ? (s.get<bool>() ? fmi2True : fmi2False) : s.get<int>()};
            set_values("start values", c.type, vr, 1, x);
            break;
        }
        case value_type::string: {
            const std::string text = s.get<std::string>();
            const fmi2String x[1] = {text.c_str()};
            set_values("start values", c.type, vr, 1, x);
            break;
        }
        }
    }
}

// --- Shutdown -----------------------------------------------------------------------------------------------------

instance::~instance()
{
    if (!started_) {
        // fmi2Instantiate failed and said why: stop what was started, quietly (the coupling's destructor).
        close_connection();
        return;
    }
    const milliseconds grace = config_.tune.shutdown;
    if (phase_ == phase::pending && !step_done_.load(std::memory_order_acquire)) {
        // fmi2FreeInstance during a step (after fmi2CancelStep): a tool cannot be interrupted mid-step, so give it
        // the shutdown time, then kill it, which ends the collection with EOF.
        cancelled_.store(true, std::memory_order_relaxed);
        const auto until = clock::now() + grace;
        while (!step_done_.load(std::memory_order_acquire) && clock::now() < until) {
            if (config_.tune.async == async_mode::poll) collect_step(false);
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        if (!step_done_.load(std::memory_order_acquire)) {
            if (tool_process* p = tool_->process()) ::kill(-p->pid(), SIGKILL);
            else tool_->link().shutdown_send();
            if (config_.tune.async == async_mode::poll) {
                step_deadline_ = clock::now() + grace;
                collect_step(true);
            }
            while (!step_done_.load(std::memory_order_acquire)) std::this_thread::sleep_for(milliseconds(1));
        }
        finish_pending();
    }
    if (collector_) {
        collector_->forget(this); // no call into this instance runs after it
        collector_.reset();
    }
    if (reader_.joinable()) {
        reader_stop_.store(true, std::memory_order_release);
        reader_wake_.fetch_add(1, std::memory_order_release);
        reader_wake_.notify_one();
        reader_.join();
    }
    if (tool_->link().is_open() && phase_ != phase::failed) {
        // Ask politely; the stub answers afree, closes the connection and exits.
        try {
            payload_.clear();
            append_simple_command(payload_, verb::free);
            tool_->link().send_frame(payload_);
            bool got = false;
            read_answer(verb::free, clock::now() + grace, true, got);
        } catch (const std::exception&) { // the tool is going anyway; how it ended is reported below
        }
    }
    close_connection(); // EOF for a tool that did not get or answer cfree
    log(fmi2OK, "logFip",
        "round trips: " + std::to_string(round_trips_) + " for " + std::to_string(steps_) + " steps");
    if (tool_process* p = tool_->process()) {
        const auto& st = p->wait_for(grace);
        if (!st) {
            const exit_status forced = p->stop(grace);
            log(fmi2Warning, "logStatusWarning",
                "fmi2FreeInstance: " + tool_label() + " did not exit within " + seconds_text(grace) +
                    " s after the connection was closed; it was stopped (it " + forced.text() + ")" + tool_output());
        } else if (!st->success() && phase_ != phase::failed) {
            log(fmi2Warning, "logStatusWarning", "fmi2FreeInstance: " + tool_label() + " " + st->text() + tool_output());
        } else {
            log(fmi2OK, "logFip", tool_label() + " " + st->text());
        }
        tool_->release_process();
    }
}

// --- Logging and messages -----------------------------------------------------------------------------------------

void instance::log(fmi2Status s, const char* category, const std::string& message)
{
    if (s == fmi2OK && !logging_on_.load(std::memory_order_relaxed)) return;
    // "%s": the message is data, never a format.
    callbacks_.logger(callbacks_.componentEnvironment, name_.c_str(), s, category, "%s", message.c_str());
}

fmi2Status instance::unsupported(const char* function, const char* why)
{
    log(fmi2Error, "logStatusError", std::string(function) + " is not supported by FIP tool FMUs (" + why + ")");
    return fmi2Error;
}

std::string instance::tool_label() const { return tool_ ? tool_->label() : "the tool"; }

std::string instance::tool_output() const { return tool_ ? tool_->output() : std::string(); }

std::string instance::time_text() const { return "t=" + seconds_text(static_cast<double>(time_ns_) * 1e-9) + " s"; }

fmi2Status instance::unknown_vr(const char* function, value_type t, fmi2ValueReference vr)
{
    std::string known;
    int listed = 0;
    for (const auto& v : vars_) {
        if (v.config.type != t) continue;
        if (listed++ == 12) {
            known += ", …";
            break;
        }
        known += (known.empty() ? "" : ", ") + std::to_string(v.config.vr) + " " + v.config.name;
    }
    log(fmi2Error, "logStatusError",
        std::string(function) + ": no " + std::string(type_name(t)) + " variable has value reference " +
            std::to_string(vr) + " in FMU '" + config_.model_name + "' (its " + std::string(type_name(t)) +
            " variables: " + (known.empty() ? "none" : known) + ")");
    return fmi2Error;
}

std::string instance::not_settable(const variable& v) const
{
    const auto& c = v.config;
    const std::string what = "'" + c.name + "' (vr " + std::to_string(c.vr) + ") is " +
                             (c.constant ? std::string("a constant") : std::string(causality_text(c.causality)));
    if (c.constant) return what + ": it cannot be set";
    switch (phase_) {
    case phase::instantiated:
    case phase::initialization:
        if (c.causality == fip::causality::parameter || c.causality == fip::causality::input || c.start) return {};
        return what + " without a start value: only inputs, parameters and variables with initial exact or approx "
                      "can be set before the end of initialisation";
    case phase::stepping:
        if (c.causality == fip::causality::input) return {};
        if (c.causality == fip::causality::parameter && c.tunable) return {};
        if (c.causality == fip::causality::parameter)
            return what + " with variability fixed: it can be set only before fmi2ExitInitializationMode";
        return what + ": after initialisation only inputs and tunable parameters can be set";
    default: return what + ": nothing can be set after fmi2Terminate (call fmi2Reset first)";
    }
}

// --- Framing and the command/answer exchange ------------------------------------------------------------------------

void instance::queue_frame(const std::string& payload) { append_frame(tx_, payload); }

bool instance::queue_pending_sets()
{
    if (pending_.empty()) return false;
    payload_.clear();
    append_set(payload_, pending_);
    queue_frame(payload_);
    clear_pending_sets();
    return true;
}

void instance::clear_pending_sets()
{
    for (int i : pending_vars_) vars_[static_cast<std::size_t>(i)].pending_slot = -1;
    pending_vars_.clear();
    pending_.clear();
}

fmi2Status instance::read_answer(verb v, clock::time_point deadline, bool blocking, bool& got)
{
    got = false;
    for (;;) {
        if (blocking) tool_->link().receive_frame(rx_, remaining(deadline));
        else if (!tool_->link().poll_frame(rx_)) return fmi2OK;
        switch (classify_reply(rx_)) {
        case reply_kind::log: {
            const log_reply l = read_log(rx_);
            log(static_cast<fmi2Status>(l.status), l.category.c_str(), l.message);
            continue;
        }
        case reply_kind::failure: {
            const failure_reply f = read_failure(rx_);
            got = true;
            const auto s = static_cast<fmi2Status>(f.status);
            log(s, s == fmi2Discard ? "logStatusDiscard" : "logStatusError", f.message);
            return s;
        }
        case reply_kind::ack:
            expect_ack(rx_, v); // the answer of another command means the stream is out of step
            got = true;
            return fmi2OK;
        }
    }
}

fmi2Status instance::exchange(const char* function, std::initializer_list<verb> expected, milliseconds timeout,
                              const std::function<void(cursor&)>& parse_last)
{
    const auto deadline = clock::now() + timeout;
    fmi2Status worst = fmi2OK;
    ++round_trips_;
    try {
        tool_->link().send_encoded(tx_);
        tx_.clear();
        std::size_t n = 0;
        for (verb v : expected) {
            bool got = false;
            const fmi2Status s = read_answer(v, deadline, true, got);
            worst = worse(worst, s);
            if (++n == expected.size() && s <= fmi2Warning && parse_last) {
                cursor c = expect_ack(rx_, v);
                parse_last(c);
            }
        }
    } catch (const timeout_error& e) {
        return lose_tool(function, loss::timeout, e.what());
    } catch (const connection_closed& e) {
        return lose_tool(function, loss::closed, e.what());
    } catch (const std::exception& e) { // frame_error, grammar_error, socket errors, unknown vrs in answers
        return lose_tool(function, loss::garbage, e.what());
    }
    if (worst == fmi2Fatal) {
        // The master makes no further call after fmi2Fatal, not even fmi2FreeInstance: stop the tool now.
        failure_ = "the tool reported fmi2Fatal during " + std::string(function);
        failure_where_ = tool_label() + " reported fmi2Fatal in " + function + " at " + time_text();
        close_connection();
        if (tool_process* p = tool_->process()) p->stop(config_.tune.shutdown);
        if (phase_ != phase::pending) phase_ = phase::failed;
        tool_lost_ = true;
    }
    return worst;
}

fmi2Status instance::lose_tool(const char* function, loss kind, const std::string& what)
{
    tx_.clear();
    std::string msg = std::string(function) + " at " + time_text() + ": ";
    switch (kind) {
    case loss::timeout:
        msg += tool_label() + " did not answer within " + seconds_text(config_.tune.call) +
               " s (the limit is FIP_TIMEOUT or timeouts.call_s in fip.json); it was stopped";
        break;
    case loss::closed: {
        std::optional<exit_status> how;
        if (tool_process* p = tool_->process()) how = p->wait_for(milliseconds(1000)); // it closed the socket: it is dying
        if (how) msg += tool_label() + " " + how->text() + " (" + what + ")";
        else msg += tool_label() + " closed the connection (" + what + ")";
        break;
    }
    case loss::garbage: msg += tool_label() + " broke the FIP protocol: " + what + "; it was stopped"; break;
    case loss::local: msg += "the master could not wait for " + tool_label() + ": " + what + "; the tool was stopped"; break;
    }
    close_connection();
    if (tool_process* p = tool_->process(); p && !p->ended()) p->stop(milliseconds(200));
    msg += tool_output();
    failure_ = msg;
    failure_where_ = tool_label() + " was lost in " + function + " at " + time_text();
    tool_lost_ = true;
    if (phase_ != phase::pending) phase_ = phase::failed; // while pending, finish_pending() moves on
    log(fmi2Error, "logStatusError", msg);
    return fmi2Error;
}

void instance::store_values(cursor& c, const char* function)
{
    received_.clear();
    read_value_lists(c, received_);
    c.expect_end();
    auto slot = [&](value_type t, value_reference vr) -> variable& {
        const int i = find(t, vr);
        if (i < 0)
            throw error(std::string("its answer to ") + function + " holds a value for " + std::string(type_name(t)) +
                        " value reference " + std::to_string(vr) + ", which the FMU does not have");
        variable& v = vars_[static_cast<std::size_t>(i)];
        v.generation = generation_;
        return v;
    };
    for (const auto& [vr, x] : received_.reals) slot(value_type::real, vr).real = x;
    for (const auto& [vr, x] : received_.integers) slot(value_type::integer, vr).integer = x;
    for (const auto& [vr, x] : received_.booleans) slot(value_type::boolean, vr).boolean = x;
    for (auto& [vr, x] : received_.strings) slot(value_type::string, vr).string = std::move(x);
}

bool instance::ready(const char* function)
{
    if (phase_ == phase::pending) {
        if (config_.tune.async == async_mode::poll && !step_done_.load(std::memory_order_acquire)) collect_step(false);
        if (!step_done_.load(std::memory_order_acquire)) {
            log(fmi2Error, "logStatusError",
                std::string(function) + " at " + time_text() +
                    ": fmi2DoStep is still pending (wait for stepFinished, or until fmi2GetStatus(fmi2DoStepStatus) "
                    "is no longer fmi2Pending)");
            return false;
        }
        finish_pending();
    }
    if (phase_ == phase::failed) {
        log(fmi2Error, "logStatusError",
            std::string(function) + " is not possible: " + failure_where_ + " (reported then, with the tool's output)");
        return false;
    }
    return true;
}

// --- Lifecycle calls ------------------------------------------------------------------------------------------------

fmi2Status instance::set_debug_logging(bool on, std::size_t n, const fmi2String categories[])
{
    if (!ready("fmi2SetDebugLogging")) return fmi2Error;
    logging_on_.store(on, std::memory_order_relaxed);
    debug_command cmd;
    cmd.logging_on = on;
    for (std::size_t i = 0; i < n; ++i)
        if (categories && categories[i]) cmd.categories.emplace_back(categories[i]);
    queue_pending_sets();
    const bool with_sets = !tx_.empty();
    payload_.clear();
    append_command(payload_, cmd);
    queue_frame(payload_);
    return with_sets ? exchange("fmi2SetDebugLogging", {verb::set, verb::debug}, config_.tune.call)
                     : exchange("fmi2SetDebugLogging", {verb::debug}, config_.tune.call);
}

fmi2Status instance::setup_experiment(bool tolerance_defined, double tolerance, double start, bool stop_defined,
                                      double stop)
{
    if (!ready("fmi2SetupExperiment")) return fmi2Error;
    if (phase_ != phase::instantiated) {
        log(fmi2Error, "logStatusError", "fmi2SetupExperiment is only allowed right after fmi2Instantiate or fmi2Reset");
        return fmi2Error;
    }
    setup_command cmd;
    cmd.tolerance_defined = tolerance_defined;
    cmd.tolerance = tolerance;
    cmd.start = start;
    cmd.stop_defined = stop_defined;
    cmd.stop = stop;
    const bool with_sets = queue_pending_sets();
    payload_.clear();
    append_command(payload_, cmd);
    queue_frame(payload_);
    const fmi2Status s = with_sets ? exchange("fmi2SetupExperiment", {verb::set, verb::setup}, config_.tune.call)
                                   : exchange("fmi2SetupExperiment", {verb::setup}, config_.tune.call);
    if (s <= fmi2Warning) time_ns_ = to_ns(start);
    ++generation_;
    return s;
}

fmi2Status instance::enter_initialization_mode()
{
    if (!ready("fmi2EnterInitializationMode")) return fmi2Error;
    if (phase_ != phase::instantiated) {
        log(fmi2Error, "logStatusError", "fmi2EnterInitializationMode is only allowed once after fmi2Instantiate");
        return fmi2Error;
    }
    const bool with_sets = queue_pending_sets();
    payload_.clear();
    append_simple_command(payload_, verb::enter);
    queue_frame(payload_);
    ++generation_;
    const fmi2Status s =
        with_sets ? exchange("fmi2EnterInitializationMode", {verb::set, verb::enter}, config_.tune.call)
                  : exchange("fmi2EnterInitializationMode", {verb::enter}, config_.tune.call);
    if (s <= fmi2Warning) phase_ = phase::initialization;
    return s;
}

fmi2Status instance::exit_initialization_mode()
{
    if (!ready("fmi2ExitInitializationMode")) return fmi2Error;
    if (phase_ != phase::initialization) {
        log(fmi2Error, "logStatusError", "fmi2ExitInitializationMode without fmi2EnterInitializationMode");
        return fmi2Error;
    }
    const bool with_sets = queue_pending_sets();
    payload_.clear();
    append_simple_command(payload_, verb::exit);
    queue_frame(payload_);
    ++generation_; // the outputs in aexit are the current ones
    auto outputs = [&](cursor& c) { store_values(c, "fmi2ExitInitializationMode"); };
    const fmi2Status s =
        with_sets ? exchange("fmi2ExitInitializationMode", {verb::set, verb::exit}, config_.tune.call, outputs)
                  : exchange("fmi2ExitInitializationMode", {verb::exit}, config_.tune.call, outputs);
    if (s <= fmi2Warning) phase_ = phase::stepping;
    return s;
}

fmi2Status instance::terminate()
{
    if (phase_ == phase::pending && cancelled_.load(std::memory_order_relaxed)) {
        // After fmi2CancelStep: the step must end (or the tool be stopped) before anything else is sent.
        const auto until = clock::now() + config_.tune.shutdown;
        while (!step_done_.load(std::memory_order_acquire) && clock::now() < until) {
            if (config_.tune.async == async_mode::poll) collect_step(false);
            std::this_thread::sleep_for(milliseconds(1));
        }
    }
    if (!ready("fmi2Terminate")) return fmi2Error;
    if (phase_ == phase::terminated) return fmi2OK;
    clear_pending_sets(); // nothing can use them any more
    payload_.clear();
    append_simple_command(payload_, verb::term);
    queue_frame(payload_);
    const fmi2Status s = exchange("fmi2Terminate", {verb::term}, config_.tune.call);
    ++generation_;
    if (s <= fmi2Warning) phase_ = phase::terminated;
    return s;
}

fmi2Status instance::reset()
{
    if (!ready("fmi2Reset")) return fmi2Error;
    clear_pending_sets();
    payload_.clear();
    append_simple_command(payload_, verb::reset);
    queue_frame(payload_);
    const fmi2Status s = exchange("fmi2Reset", {verb::reset}, config_.tune.call);
    ++generation_;
    if (s <= fmi2Warning) {
        phase_ = phase::instantiated;
        cancelled_.store(false, std::memory_order_relaxed);
        time_ns_ = 0;
        queue_start_values(); // back to the state right after fmi2Instantiate
    }
    return s;
}

// --- Get and set --------------------------------------------------------------------------------------------------

template <class T>
fmi2Status instance::get_values(const char* function, value_type t, const fmi2ValueReference vr[], std::size_t n,
                                T value[])
{
    if (n == 0) return fmi2OK;
    if (!vr || !value) return unsupported(function, "NULL value reference or value array");
    if (!ready(function)) return fmi2Error;
    // Current values come from the cache (outputs after a step or fmi2ExitInitializationMode, values set or read
    // since the last change); the others are asked for in one cget, with the cached sets sent before it.
    stale_.clear();
    auto& wanted = stale_.of(t);
    for (std::size_t k = 0; k < n; ++k) {
        const int i = find(t, vr[k]);
        if (i < 0) return unknown_vr(function, t, vr[k]);
        if (vars_[static_cast<std::size_t>(i)].generation != generation_) wanted.push_back(vr[k]);
    }
    if (!wanted.empty()) {
        const bool with_sets = queue_pending_sets();
        payload_.clear();
        append_get(payload_, stale_);
        queue_frame(payload_);
        auto store = [&](cursor& c) { store_values(c, function); };
        const fmi2Status s = with_sets ? exchange(function, {verb::set, verb::get}, config_.tune.call, store)
                                       : exchange(function, {verb::get}, config_.tune.call, store);
        if (s > fmi2Warning) return s;
    }
    for (std::size_t k = 0; k < n; ++k) {
        const variable& v = vars_[static_cast<std::size_t>(find(t, vr[k]))];
        if (v.generation != generation_) {
            log(fmi2Error, "logStatusError",
                std::string(function) + ": " + tool_label() + " did not return '" + v.config.name + "' (vr " +
                    std::to_string(v.config.vr) + ") in its answer to cget (a bug in the tool's stub)");
            return fmi2Error;
        }
        // fmi2Integer and fmi2Boolean are both int: the value type, not T, says which field.
        if constexpr (std::is_same_v<T, fmi2Real>) value[k] = v.real;
        else if constexpr (std::is_same_v<T, fmi2String>) value[k] = v.string.c_str(); // valid until the next call
        else value[k] = t == value_type::boolean ? (v.boolean ? fmi2True : fmi2False) : v.integer;
    }
    return fmi2OK;
}

template <class T>
fmi2Status instance::set_values(const char* function, value_type t, const fmi2ValueReference vr[], std::size_t n,
                                const T value[])
{
    if (n == 0) return fmi2OK;
    if (!vr || !value) return unsupported(function, "NULL value reference or value array");
    if (!ready(function)) return fmi2Error;
    // Check everything first: a refused call changes nothing.
    for (std::size_t k = 0; k < n; ++k) {
        const int i = find(t, vr[k]);
        if (i < 0) return unknown_vr(function, t, vr[k]);
        if (std::string why = not_settable(vars_[static_cast<std::size_t>(i)]); !why.empty()) {
            log(fmi2Error, "logStatusError", std::string(function) + ": " + why);
            return fmi2Error;
        }
        if constexpr (std::is_same_v<T, fmi2String>) {
            if (!value[k]) {
                log(fmi2Error, "logStatusError", std::string(function) + ": NULL string for vr " + std::to_string(vr[k]));
                return fmi2Error;
            }
        }
    }
    // Outputs may depend on what is set: they are stale until the next answer. The values set are current.
    ++generation_;
    for (std::size_t k = 0; k < n; ++k) {
        const int i = find(t, vr[k]);
        variable& v = vars_[static_cast<std::size_t>(i)];
        v.generation = generation_;
        const bool fresh = v.pending_slot < 0;
        if (fresh) pending_vars_.push_back(i);
        auto place = [&](auto& list, auto x) {
            if (fresh) {
                v.pending_slot = static_cast<int>(list.size());
                list.emplace_back(vr[k], std::move(x));
            } else {
                list[static_cast<std::size_t>(v.pending_slot)].second = std::move(x);
            }
        };
        if constexpr (std::is_same_v<T, fmi2Real>) {
            v.real = value[k];
            place(pending_.reals, value[k]);
        } else if constexpr (std::is_same_v<T, fmi2String>) {
            v.string = value[k];
            place(pending_.strings, v.string);
        } else if (t == value_type::boolean) { // fmi2Boolean and fmi2Integer are the same C type
            v.boolean = value[k] != fmi2False;
            place(pending_.booleans, v.boolean);
        } else {
            v.integer = value[k];
            place(pending_.integers, static_cast<std::int32_t>(value[k]));
        }
    }
    return fmi2OK;
}

fmi2Status instance::get_real(const fmi2ValueReference vr[], std::size_t n, fmi2Real value[])
{
    return get_values("fmi2GetReal", value_type::real, vr, n, value);
}
fmi2Status instance::get_integer(const fmi2ValueReference vr[], std::size_t n, fmi2Integer value[])
{
    return get_values("fmi2GetInteger", value_type::integer, vr, n, value);
}
fmi2Status instance::get_boolean(const fmi2ValueReference vr[], std::size_t n, fmi2Boolean value[])
{
    return get_values("fmi2GetBoolean", value_type::boolean, vr, n, value);
}
fmi2Status instance::get_string(const fmi2ValueReference vr[], std::size_t n, fmi2String value[])
{
    return get_values("fmi2GetString", value_type::string, vr, n, value);
}
fmi2Status instance::set_real(const fmi2ValueReference vr[], std::size_t n, const fmi2Real value[])
{
    return set_values("fmi2SetReal", value_type::real, vr, n, value);
}
fmi2Status instance::set_integer(const fmi2ValueReference vr[], std::size_t n, const fmi2Integer value[])
{
    return set_values("fmi2SetInteger", value_type::integer, vr, n, value);
}
fmi2Status instance::set_boolean(const fmi2ValueReference vr[], std::size_t n, const fmi2Boolean value[])
{
    return set_values("fmi2SetBoolean", value_type::boolean, vr, n, value);
}
fmi2Status instance::set_string(const fmi2ValueReference vr[], std::size_t n, const fmi2String value[])
{
    return set_values("fmi2SetString", value_type::string, vr, n, value);
}

// --- Steps --------------------------------------------------------------------------------------------------------

fmi2Status instance::do_step(double t, double h)
{
    if (!ready("fmi2DoStep")) return fmi2Error;
    if (phase_ != phase::stepping) {
        log(fmi2Error, "logStatusError",
            std::string("fmi2DoStep at t=") + seconds_text(t) + " s is only allowed after fmi2ExitInitializationMode "
                                                                "and before fmi2Terminate");
        return fmi2Error;
    }
    const std::int64_t t_ns = to_ns(t);
    // One frame: h, t only when it is not where the tool is, and the inputs set since the last step.
    step_.h = h;
    step_.t = t_ns != time_ns_ ? std::optional<double>(t) : std::nullopt;
    std::swap(step_.inputs, pending_);
    payload_.clear();
    append_command(payload_, step_);
    queue_frame(payload_);
    std::swap(step_.inputs, pending_);
    clear_pending_sets();
    ++generation_; // outputs are stale until the acknowledgement brings them
    ++steps_;
    step_end_ns_ = t_ns + to_ns(h);
    if (t_ns != time_ns_) time_ns_ = t_ns; // messages name the step's start

    const bool async = !tool_->in_process() && callbacks_.stepFinished && config_.tune.async != async_mode::off;
    if (!async) {
        const fmi2Status s = exchange("fmi2DoStep", {verb::step}, config_.tune.call,
                                      [&](cursor& c) { store_values(c, "fmi2DoStep"); });
        if (s <= fmi2Warning) time_ns_ = step_end_ns_;
        last_step_status_ = s;
        return s;
    }
    try {
        tool_->link().send_encoded(tx_);
        tx_.clear();
    } catch (const connection_closed& e) {
        return lose_tool("fmi2DoStep", loss::closed, e.what());
    } catch (const timeout_error& e) {
        return lose_tool("fmi2DoStep", loss::timeout, e.what());
    } catch (const std::exception& e) {
        return lose_tool("fmi2DoStep", loss::garbage, e.what());
    }
    ++round_trips_;
    step_done_.store(0, std::memory_order_relaxed);
    step_deadline_ = clock::now() + config_.tune.call;
    phase_ = phase::pending;
    if (config_.tune.async == async_mode::collector) {
        // Arm the socket in the process's collector: a system call, no thread to wake (step_collector.h).
        try {
            if (!collector_) collector_ = step_collector::acquire();
            collector_->watch(this, tool_->link().fd(), step_deadline_);
        } catch (const std::exception& e) { // nothing the tool did: the collector could not be set up here
            phase_ = phase::stepping;
            return lose_tool("fmi2DoStep", loss::local, e.what());
        }
    } else if (config_.tune.async == async_mode::reader) {
        if (!reader_.joinable()) reader_ = std::thread([this] { reader_loop(); });
        reader_wake_.fetch_add(1, std::memory_order_release);
        reader_wake_.notify_one();
    }
    return fmi2Pending;
}

void instance::reader_loop()
{
    std::uint32_t seen = 0;
    for (;;) {
        std::uint32_t now = reader_wake_.load(std::memory_order_acquire);
        while (now == seen && !reader_stop_.load(std::memory_order_acquire)) {
            reader_wake_.wait(seen, std::memory_order_acquire);
            now = reader_wake_.load(std::memory_order_acquire);
        }
        if (reader_stop_.load(std::memory_order_acquire)) return;
        seen = now;
        collect_step(true);
        notify_step_finished();
    }
}

void instance::notify_step_finished()
{
    // Called after step_done_ is set: an importer woken by stepFinished asks fmi2GetStatus at once.
    if (!cancelled_.load(std::memory_order_relaxed) && callbacks_.stepFinished)
        callbacks_.stepFinished(callbacks_.componentEnvironment, step_status_);
}

void instance::close_connection()
{
    if (collector_) collector_->unregister(this); // before close(): the socket's number may be reused at once
    if (tool_) tool_->link().close();
}

bool instance::collect_step(bool blocking)
{
    fmi2Status s = fmi2OK;
    try {
        bool got = false;
        s = read_answer(verb::step, step_deadline_, blocking, got);
        if (!got) {
            if (clock::now() < step_deadline_) return false;
            throw timeout_error("no answer to cstep within the time-out");
        }
        if (s <= fmi2Warning) {
            cursor c = expect_ack(rx_, verb::step);
            store_values(c, "fmi2DoStep");
        } else if (s == fmi2Fatal) {
            failure_ = "the tool reported fmi2Fatal during fmi2DoStep";
            failure_where_ = tool_label() + " reported fmi2Fatal in fmi2DoStep at " + time_text();
            close_connection();
            if (tool_process* p = tool_->process()) p->stop(config_.tune.shutdown);
            tool_lost_ = true;
        }
    } catch (const timeout_error& e) {
        s = lose_tool("fmi2DoStep", loss::timeout, e.what());
    } catch (const connection_closed& e) {
        s = lose_tool("fmi2DoStep", loss::closed, e.what());
    } catch (const std::exception& e) {
        s = lose_tool("fmi2DoStep", loss::garbage, e.what());
    }
    step_status_ = s;
    step_done_.store(1, std::memory_order_release);
    return true;
}

void instance::finish_pending()
{
    last_step_status_ = step_status_;
    if (tool_lost_) {
        phase_ = phase::failed;
    } else {
        phase_ = phase::stepping;
        if (step_status_ <= fmi2Warning) time_ns_ = step_end_ns_;
    }
}

fmi2Status instance::cancel_step()
{
    if (phase_ != phase::pending) {
        log(fmi2Warning, "logStatusWarning", "fmi2CancelStep without a pending step: nothing to cancel");
        return fmi2Warning;
    }
    // A tool cannot be interrupted inside its step; the adapter stops waiting for it. Only fmi2Terminate and
    // fmi2FreeInstance may follow (FMI 2.0 §4.2.3); they give the step the shutdown time-out to end.
    cancelled_.store(true, std::memory_order_relaxed);
    return fmi2OK;
}

fmi2Status instance::get_status(fmi2StatusKind kind, fmi2Status* value)
{
    if (!value) return unsupported("fmi2GetStatus", "value is NULL");
    if (kind != fmi2DoStepStatus) {
        log(fmi2Discard, "logStatusDiscard", "fmi2GetStatus answers only fmi2DoStepStatus");
        return fmi2Discard;
    }
    if (phase_ != phase::pending) {
        *value = last_step_status_;
        return fmi2OK;
    }
    if (config_.tune.async == async_mode::poll && !step_done_.load(std::memory_order_acquire)) {
        // Poll mode: the importer's fmi2GetStatus is what reads the socket; stepFinished is called from here.
        if (collect_step(false)) notify_step_finished();
    }
    if (!step_done_.load(std::memory_order_acquire)) {
        *value = fmi2Pending;
        return fmi2OK;
    }
    finish_pending();
    *value = last_step_status_;
    return fmi2OK;
}

fmi2Status instance::get_real_status(fmi2StatusKind kind, fmi2Real* value)
{
    if (!value) return unsupported("fmi2GetRealStatus", "value is NULL");
    if (kind != fmi2LastSuccessfulTime) {
        log(fmi2Discard, "logStatusDiscard", "fmi2GetRealStatus answers only fmi2LastSuccessfulTime");
        return fmi2Discard;
    }
    if (phase_ == phase::pending && step_done_.load(std::memory_order_acquire)) finish_pending();
    *value = static_cast<double>(time_ns_) * 1e-9;
    return fmi2OK;
}

fmi2Status instance::get_integer_status(fmi2StatusKind, fmi2Integer*)
{
    log(fmi2Discard, "logStatusDiscard", "fmi2GetIntegerStatus: FMI 2.0 defines no integer status");
    return fmi2Discard;
}

fmi2Status instance::get_boolean_status(fmi2StatusKind kind, fmi2Boolean* value)
{
    if (!value) return unsupported("fmi2GetBooleanStatus", "value is NULL");
    if (kind != fmi2Terminated) {
        log(fmi2Discard, "logStatusDiscard", "fmi2GetBooleanStatus answers only fmi2Terminated");
        return fmi2Discard;
    }
    *value = fmi2False; // tools end a simulation through errors, never by asking to terminate
    return fmi2OK;
}

fmi2Status instance::get_string_status(fmi2StatusKind kind, fmi2String* value)
{
    if (!value) return unsupported("fmi2GetStringStatus", "value is NULL");
    if (kind != fmi2PendingStatus) {
        log(fmi2Discard, "logStatusDiscard", "fmi2GetStringStatus answers only fmi2PendingStatus");
        return fmi2Discard;
    }
    *value = phase_ == phase::pending && !step_done_.load(std::memory_order_acquire) ? "the tool is computing the step"
                                                                                     : "";
    return fmi2OK;
}

// --- FMU state ----------------------------------------------------------------------------------------------------

fmi2Status instance::get_fmu_state(fmi2FMUstate* state)
{
    if (!state) return unsupported("fmi2GetFMUstate", "state is NULL");
    if (!ready("fmi2GetFMUstate")) return fmi2Error;
    const bool with_sets = queue_pending_sets();
    payload_.clear();
    append_simple_command(payload_, verb::sget);
    queue_frame(payload_);
    std::uint64_t id = 0;
    auto read_id = [&](cursor& c) {
        id = c.read_unsigned("a state id");
        c.expect_end();
    };
    const fmi2Status s = with_sets ? exchange("fmi2GetFMUstate", {verb::set, verb::sget}, config_.tune.call, read_id)
                                   : exchange("fmi2GetFMUstate", {verb::sget}, config_.tune.call, read_id);
    if (s > fmi2Warning) return s;
    auto* saved = static_cast<saved_state*>(*state);
    if (!saved) saved = new saved_state; // FMI: a non-NULL state is overwritten in place
    saved->id = id;
    saved->time_ns = time_ns_;
    *state = saved;
    return s;
}

fmi2Status instance::set_fmu_state(fmi2FMUstate state)
{
    if (!state) return unsupported("fmi2SetFMUstate", "state is NULL");
    if (!ready("fmi2SetFMUstate")) return fmi2Error;
    const auto* saved = static_cast<const saved_state*>(state);
    clear_pending_sets(); // the state replaces whatever was set
    payload_.clear();
    append_state_command(payload_, verb::sset, saved->id);
    queue_frame(payload_);
    const fmi2Status s = exchange("fmi2SetFMUstate", {verb::sset}, config_.tune.call);
    ++generation_;
    if (s <= fmi2Warning) time_ns_ = saved->time_ns;
    return s;
}

fmi2Status instance::free_fmu_state(fmi2FMUstate* state)
{
    if (!state || !*state) return fmi2OK;
    auto* saved = static_cast<saved_state*>(*state);
    fmi2Status s = fmi2OK;
    if (phase_ != phase::failed && phase_ != phase::pending) {
        payload_.clear();
        append_state_command(payload_, verb::sfree, saved->id);
        queue_frame(payload_);
        s = exchange("fmi2FreeFMUstate", {verb::sfree}, config_.tune.call);
    }
    delete saved;
    *state = nullptr;
    return s;
}

} // namespace adas::fip::adapter
