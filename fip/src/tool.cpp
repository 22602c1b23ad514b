#include "adas/fip/tool.h"

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <map>
#include <mutex>
#include <stdexcept>
#include <unordered_map>

#include "adas/fip/frame.h"
#include "adas/fip/in_process.h"

namespace adas::fip {

// --- times from the adapter ---------------------------------------------------------------------------------------

namespace {

/// A time or step size of a command, in seconds, checked before it becomes a sim_time (int64 nanoseconds, ±292
/// years): NaN, infinities and magnitudes past a billion seconds (31 years) are errors the adapter is told about.
double checked_seconds(double s, const char* what)
{
    if (!std::isfinite(s) || std::fabs(s) > 1e9)
        throw adas::error(std::string(what) + " " + std::to_string(s) +
                          " s is out of range (a finite number of seconds, at most 1e9 in magnitude)");
    return s;
}

} // namespace

// --- variable ----------------------------------------------------------------------------------------------------

namespace {

[[noreturn]] void wrong_type(const variable& v, value_type asked)
{
    throw std::logic_error("fip::variable '" + v.name() + "' is " + std::string(type_name(v.type())) +
                           ", accessed as " + std::string(type_name(asked)));
}

[[noreturn]] void read_only(const variable& v)
{
    throw adas::error("variable '" + v.name() + "' is read-only in the tool (bound with a getter but no setter)");
}

} // namespace

bool variable::writable() const noexcept
{
    if (field_) return true;
    switch (type_) {
    case value_type::real: return static_cast<bool>(set_real_);
    case value_type::integer: return static_cast<bool>(set_integer_);
    case value_type::boolean: return static_cast<bool>(set_boolean_);
    case value_type::string: return static_cast<bool>(set_string_);
    }
    return false;
}

double variable::get_real() const
{
    if (type_ != value_type::real) wrong_type(*this, value_type::real);
    return field_ ? *static_cast<const double*>(field_) : get_real_();
}

std::int32_t variable::get_integer() const
{
    if (type_ != value_type::integer) wrong_type(*this, value_type::integer);
    return field_ ? *static_cast<const std::int32_t*>(field_) : get_integer_();
}

bool variable::get_boolean() const
{
    if (type_ != value_type::boolean) wrong_type(*this, value_type::boolean);
    return field_ ? *static_cast<const bool*>(field_) : get_boolean_();
}

std::string variable::get_string() const
{
    if (type_ != value_type::string) wrong_type(*this, value_type::string);
    return field_ ? *static_cast<const std::string*>(field_) : get_string_();
}

void variable::set_real(double v)
{
    if (type_ != value_type::real) wrong_type(*this, value_type::real);
    if (field_) *static_cast<double*>(field_) = v;
    else if (set_real_) set_real_(v);
    else read_only(*this);
    after_set();
}

void variable::set_integer(std::int32_t v)
{
    if (type_ != value_type::integer) wrong_type(*this, value_type::integer);
    if (field_) *static_cast<std::int32_t*>(field_) = v;
    else if (set_integer_) set_integer_(v);
    else read_only(*this);
    after_set();
}

void variable::set_boolean(bool v)
{
    if (type_ != value_type::boolean) wrong_type(*this, value_type::boolean);
    if (field_) *static_cast<bool*>(field_) = v;
    else if (set_boolean_) set_boolean_(v);
    else read_only(*this);
    after_set();
}

void variable::set_string(std::string_view v)
{
    if (type_ != value_type::string) wrong_type(*this, value_type::string);
    if (field_) static_cast<std::string*>(field_)->assign(v);
    else if (set_string_) set_string_(v);
    else read_only(*this);
    after_set();
}

std::string variable::value_text() const
{
    std::string s;
    switch (type_) {
    case value_type::real: append_real(s, get_real()); break;
    case value_type::integer: append_integer(s, get_integer()); break;
    case value_type::boolean: append_boolean(s, get_boolean()); break;
    case value_type::string: append_string(s, get_string()); break;
    }
    return s;
}

// --- variables ---------------------------------------------------------------------------------------------------

variable& variables::add(std::string name, value_type type)
{
    if (name.empty()) throw adas::error("a tool variable needs a name");
    if (find(name)) throw adas::error("the tool declares variable '" + name + "' twice");
    table_.push_back(variable(std::move(name), type));
    return table_.back();
}

variable& variables::bind(std::string name, double& field)
{
    variable& v = add(std::move(name), value_type::real);
    v.field_ = &field;
    return v;
}

variable& variables::bind(std::string name, std::int32_t& field)
{
    variable& v = add(std::move(name), value_type::integer);
    v.field_ = &field;
    return v;
}

variable& variables::bind(std::string name, bool& field)
{
    variable& v = add(std::move(name), value_type::boolean);
    v.field_ = &field;
    return v;
}

variable& variables::bind(std::string name, std::string& field)
{
    variable& v = add(std::move(name), value_type::string);
    v.field_ = &field;
    return v;
}

variable& variables::bind_real(std::string name, std::function<double()> get, std::function<void(double)> set)
{
    if (!get) throw adas::error("tool variable '" + name + "' needs a getter");
    variable& v = add(std::move(name), value_type::real);
    v.get_real_ = std::move(get);
    v.set_real_ = std::move(set);
    return v;
}

variable& variables::bind_integer(std::string name, std::function<std::int32_t()> get,
                                  std::function<void(std::int32_t)> set)
{
    if (!get) throw adas::error("tool variable '" + name + "' needs a getter");
    variable& v = add(std::move(name), value_type::integer);
    v.get_integer_ = std::move(get);
    v.set_integer_ = std::move(set);
    return v;
}

variable& variables::bind_boolean(std::string name, std::function<bool()> get, std::function<void(bool)> set)
{
    if (!get) throw adas::error("tool variable '" + name + "' needs a getter");
    variable& v = add(std::move(name), value_type::boolean);
    v.get_boolean_ = std::move(get);
    v.set_boolean_ = std::move(set);
    return v;
}

variable& variables::bind_string(std::string name, std::function<std::string()> get,
                                 std::function<void(std::string_view)> set)
{
    if (!get) throw adas::error("tool variable '" + name + "' needs a getter");
    variable& v = add(std::move(name), value_type::string);
    v.get_string_ = std::move(get);
    v.set_string_ = std::move(set);
    return v;
}

const variable* variables::find(std::string_view name) const noexcept
{
    for (const variable& v : table_)
        if (v.name() == name) return &v;
    return nullptr;
}

variable* variables::find(std::string_view name) noexcept
{
    return const_cast<variable*>(std::as_const(*this).find(name));
}

// --- logging -----------------------------------------------------------------------------------------------------

namespace detail {

/// Log records of a tool: queued as encoded `l` frames while a session runs (sent before the next answer), printed
/// on stderr otherwise. Shared by the tool's threads, hence the mutex.
class log_queue {
public:
    explicit log_queue(std::string tool_name) : tool_name_(std::move(tool_name)) {}

    void log(status s, std::string_view category, std::string_view message)
    {
        std::lock_guard lock(mutex_);
        if (!attached_) {
            std::cerr << "tool '" << tool_name_ << "' [" << to_string(s) << "] " << category << ": " << message
                      << '\n';
            return;
        }
        if (s == status::ok && !enabled(category)) return;
        scratch_.clear();
        append_log(scratch_, s, category, message);
        append_frame(pending_, scratch_);
    }

    void attach(bool logging_on)
    {
        std::lock_guard lock(mutex_);
        attached_ = true;
        logging_on_ = logging_on;
        categories_.clear();
        pending_.clear();
    }

    void detach()
    {
        std::lock_guard lock(mutex_);
        attached_ = false;
        pending_.clear();
    }

    void set_logging(bool on, std::vector<std::string> categories)
    {
        std::lock_guard lock(mutex_);
        logging_on_ = on;
        categories_ = std::move(categories);
    }

    /// Appends the queued frames to `out` and empties the queue.
    void drain_into(std::string& out)
    {
        std::lock_guard lock(mutex_);
        out += pending_;
        pending_.clear();
    }

private:
    bool enabled(std::string_view category) const
    {
        if (!logging_on_) return false;
        if (categories_.empty()) return true;
        for (const auto& c : categories_)
            if (c == category) return true;
        return false;
    }

    std::mutex mutex_;
    std::string tool_name_;
    bool attached_ = false;
    bool logging_on_ = false;
    std::vector<std::string> categories_; // empty: every category
    std::string pending_;                 // encoded frames
    std::string scratch_;
};

} // namespace detail

// --- tool --------------------------------------------------------------------------------------------------------

tool::tool(std::string name) : name_(std::move(name)), logs_(std::make_unique<detail::log_queue>(name_)) {}
tool::~tool() = default;

void tool::instantiate(const instance_info&) {}
void tool::setup(sim_time, std::optional<sim_time>) {}
void tool::enter_initialization() {}
void tool::exit_initialization() {}
void tool::terminate() {}
void tool::reset()
{
    throw adas::error("fmi2Reset is not supported by this tool (it does not override fip::tool::reset())");
}
std::any tool::save_state() { return {}; }
void tool::restore_state(const std::any&) {}

void tool::log(status s, std::string_view category, std::string_view message) { logs_->log(s, category, message); }

variables& tool::declared_variables()
{
    if (!declared_) {
        declared_ = true; // before declare(): a throwing declare() must not run twice
        declare(vars_);
    }
    return vars_;
}

// --- the command loop --------------------------------------------------------------------------------------------

namespace detail {

class session {
public:
    session(tool& t, const std::optional<std::string>& secret) : tool_(t), secret_(secret)
    {
        tool_.declared_variables();
        tool_.logs_->attach(false);
    }
    ~session() { tool_.logs_->detach(); }
    session(const session&) = delete;
    session& operator=(const session&) = delete;

    /// Answers commands from `conn` until `cfree` has been answered.
    void run(connection& conn)
    {
        try {
            for (;;) {
                conn.receive_frame(command_, forever);
                out_.clear();
                const bool done = handle(command_, out_);
                conn.send_encoded(out_);
                if (!refused_.empty()) throw authentication_error(refused_);
                if (done) return;
            }
        } catch (const authentication_error&) {
            throw;
        } catch (const adas::error& e) {
            // A peer that breaks off before proving itself is refused like one that proves wrong; after it, EOF
            // means the master went away.
            if (secret_ && !authenticated_)
                throw authentication_error(std::string("it broke off before authenticating (") + e.what() + ")");
            throw;
        }
    }

    /// Answers one command: appends the queued log frames and the answer's frame to `out`. True after `cfree`.
    /// A refused peer (authentication) leaves the reason in refused().
    bool handle(std::string_view command, std::string& out)
    {
        answer_.clear();
        context_ = nullptr;
        bool done = false;
        try {
            done = dispatch(command);
        } catch (const authentication_error& e) {
            fail(status::fatal, e.what());
            refused_ = e.what();
        } catch (const discard_error& e) {
            fail(status::discard, e.what());
        } catch (const fatal_error& e) {
            fail(status::fatal, e.what());
        } catch (const std::exception& e) {
            fail(status::error, e.what());
        } catch (...) {
            fail(status::error, "unknown exception (not derived from std::exception)");
        }
        if (!secret_ || authenticated_) tool_.logs_->drain_into(out); // nothing for a peer not yet proven
        append_frame(out, answer_);
        return done;
    }

    const std::string& refused() const noexcept { return refused_; }

private:
    enum class phase { connected, instantiated, initializing, stepping, terminated };

    struct saved {
        std::any state;
        sim_time time;
        phase at;
    };

    void fail(status s, std::string_view what)
    {
        answer_.clear();
        std::string m = "tool '" + tool_.name() + "'";
        if (context_) {
            m += " in ";
            m += context_;
            if (context_ == step_context) {
                m += " at t=";
                append_real(m, to_seconds(step_time_));
                m += " s";
            }
        }
        m += ": ";
        m += what;
        append_failure(answer_, s, m);
    }

    static std::string_view phase_name(phase p)
    {
        switch (p) {
        case phase::connected: return "not instantiated";
        case phase::instantiated: return "instantiated";
        case phase::initializing: return "initialization mode";
        case phase::stepping: return "step mode";
        case phase::terminated: return "terminated";
        }
        return "?";
    }

    void require(bool ok, verb v, std::string_view needs)
    {
        if (!ok)
            throw adas::error("'c" + std::string(verb_name(v)) + "' is not allowed when " +
                              std::string(phase_name(phase_)) + " (it needs " + std::string(needs) + ")");
    }

    static std::uint64_t key(value_type t, value_reference vr)
    {
        return static_cast<std::uint64_t>(static_cast<unsigned char>(t)) << 32 | vr;
    }

    /// The bound variables of (type, vr): aliases share a vr, so there may be several.
    const std::vector<variable*>& lookup(value_type t, value_reference vr) const
    {
        const auto it = by_vr_.find(key(t, vr));
        if (it == by_vr_.end())
            throw adas::error("no " + std::string(type_name(t)) + " variable with value reference " +
                              std::to_string(vr) + " (cinst did not list it)");
        return it->second;
    }

    void check_writable(value_type t, value_reference vr) const
    {
        for (const variable* v : lookup(t, vr))
            if (!v->writable()) read_only(*v);
    }

    /// Writes `values` into the bindings; validates every reference first so a bad list changes nothing.
    void apply(const value_lists& values)
    {
        for (const auto& e : values.reals) check_writable(value_type::real, e.first);
        for (const auto& e : values.integers) check_writable(value_type::integer, e.first);
        for (const auto& e : values.booleans) check_writable(value_type::boolean, e.first);
        for (const auto& e : values.strings) check_writable(value_type::string, e.first);
        context_ = "setting variables";
        for (const auto& [vr, x] : values.reals)
            for (variable* v : lookup(value_type::real, vr)) v->set_real(x);
        for (const auto& [vr, x] : values.integers)
            for (variable* v : lookup(value_type::integer, vr)) v->set_integer(x);
        for (const auto& [vr, x] : values.booleans)
            for (variable* v : lookup(value_type::boolean, vr)) v->set_boolean(x);
        for (const auto& [vr, x] : values.strings)
            for (variable* v : lookup(value_type::string, vr)) v->set_string(x);
        context_ = nullptr;
    }

    /// `;<lists>` of every output, in cinst order per type.
    void append_outputs(std::string& out)
    {
        context_ = "reading outputs";
        list_writer r(out, value_type::real);
        for (const auto& [vr, v] : outputs_real_) r.add_real(vr, v->get_real());
        list_writer i(out, value_type::integer);
        for (const auto& [vr, v] : outputs_integer_) i.add_integer(vr, v->get_integer());
        list_writer b(out, value_type::boolean);
        for (const auto& [vr, v] : outputs_boolean_) b.add_boolean(vr, v->get_boolean());
        list_writer s(out, value_type::string);
        for (const auto& [vr, v] : outputs_string_) s.add_string(vr, v->get_string());
        context_ = nullptr;
    }

    void resolve(const inst_command& cmd)
    {
        variables& vars = tool_.declared_variables();
        std::vector<std::string> problems;
        std::vector<std::string> unknown;
        by_vr_.clear();
        outputs_real_.clear();
        outputs_integer_.clear();
        outputs_boolean_.clear();
        outputs_string_.clear();
        for (const variable_decl& d : cmd.variables) {
            variable* v = vars.find(d.name);
            if (!v) {
                unknown.push_back("'" + d.name + "'");
                continue;
            }
            if (v->type() != d.type) {
                problems.push_back("variable '" + d.name + "' is " + std::string(type_name(d.type)) +
                                   " in the FMU but " + std::string(type_name(v->type())) + " in the tool");
                continue;
            }
            if (v->declared_causality() && *v->declared_causality() != d.causality) {
                problems.push_back("variable '" + d.name + "' is " + std::string(to_string(d.causality)) +
                                   " in the FMU but declared " + std::string(to_string(*v->declared_causality())) +
                                   " by the tool");
                continue;
            }
            by_vr_[key(d.type, d.vr)].push_back(v);
            if (d.causality == causality::output) {
                switch (d.type) {
                case value_type::real: outputs_real_.emplace_back(d.vr, v); break;
                case value_type::integer: outputs_integer_.emplace_back(d.vr, v); break;
                case value_type::boolean: outputs_boolean_.emplace_back(d.vr, v); break;
                case value_type::string: outputs_string_.emplace_back(d.vr, v); break;
                }
            }
        }
        if (!unknown.empty()) {
            std::string m = (unknown.size() == 1 ? "unknown variable " : "unknown variables ");
            for (std::size_t k = 0; k < unknown.size(); ++k) m += (k ? ", " : "") + unknown[k];
            m += " (the FMU's modelDescription.xml declares it, the tool does not; the tool declares:";
            std::size_t shown = 0;
            for (const variable& v : vars) {
                if (++shown > 30) {
                    m += " ...";
                    break;
                }
                m += " " + v.name();
            }
            if (vars.size() == 0) m += " nothing";
            m += ")";
            problems.insert(problems.begin(), m);
        }
        if (!problems.empty()) {
            std::string m;
            for (std::size_t k = 0; k < problems.size(); ++k) m += (k ? "; " : "") + problems[k];
            throw adas::error(m + " — rebuild the FMU from this tool, or fix its variable list");
        }
    }

    /// Handles one command and writes its acknowledgement into answer_; true after `cfree`.
    bool dispatch(std::string_view payload)
    {
        cursor c(payload);
        if (!c.accept('c')) c.fail("a command ('c' followed by a verb)");
        const verb v = read_verb(c);
        if (!hello_done_ && v != verb::hello) throw adas::error("expected 'chello' before any other command");
        if (secret_ && hello_done_ && !authenticated_ && v != verb::auth && v != verb::prove)
            throw authentication_error(
                "this tool has a FIP secret and serves only an adapter that proves it knows it, but the adapter sent 'c" +
                std::string(verb_name(v)) + "' without authenticating ('cauth', 'cprove'): give the FMU the same "
                "secret (FIP_SECRET_FILE, docs/fip.md \"Authentication\")");
        switch (v) {
        case verb::hello: {
            const int version = read_hello(c);
            if (version != protocol_version)
                throw fatal_error("the adapter speaks FIP version " + std::to_string(version) + ", this tool version " +
                                  std::to_string(protocol_version) + ": build the FMU and the tool from the same release");
            hello_done_ = true;
            append_hello_ack(answer_, tool_.name());
            return false;
        }
        case verb::auth: {
            const nonce theirs = read_auth(c);
            if (!secret_)
                throw fatal_error("the adapter asks this tool to authenticate, but the tool has no FIP secret (a tool the "
                                  "FMU starts gets FIP_SECRET in its environment; one started with --fip-listen needs "
                                  "--fip-secret-file FILE or FIP_SECRET_FILE, the file the FMU's FIP_SECRET_FILE names)");
            if (challenged_) throw authentication_error("'cauth' a second time");
            challenged_ = true;
            adapter_nonce_ = theirs;
            tool_nonce_ = random_nonce();
            append_auth_ack(answer_, {tool_nonce_, tool_proof(*secret_, adapter_nonce_, tool_nonce_)});
            return false;
        }
        case verb::prove: {
            const proof theirs = read_prove(c);
            if (!secret_ || !challenged_) throw authentication_error("'cprove' without 'cauth' before it");
            if (!same_proof(theirs, adapter_proof(*secret_, adapter_nonce_, tool_nonce_)))
                throw authentication_error("the adapter's proof does not match: it does not know this tool's FIP "
                                           "secret (a different secret file, or not the FMU this tool serves)");
            authenticated_ = true;
            break;
        }
        case verb::inst: {
            require(phase_ == phase::connected, v, "a fresh connection");
            const inst_command cmd = read_inst(c);
            resolve(cmd);
            instance_info info{cmd.instance_name, cmd.guid, cmd.resource_uri, path_from_file_uri(cmd.resource_uri),
                               cmd.logging_on};
            tool_.logs_->set_logging(cmd.logging_on, {});
            context_ = "instantiate";
            tool_.instantiate(info);
            phase_ = phase::instantiated;
            break;
        }
        case verb::debug: {
            debug_command cmd = read_debug(c);
            tool_.logs_->set_logging(cmd.logging_on, std::move(cmd.categories));
            break;
        }
        case verb::setup: {
            require(phase_ == phase::instantiated, v, "an instantiated FMU, before initialization");
            const setup_command cmd = read_setup(c);
            checked_seconds(cmd.start, "start time");
            if (cmd.stop_defined) checked_seconds(cmd.stop, "stop time");
            if (cmd.stop_defined && cmd.stop < cmd.start)
                throw adas::error("stop time " + std::to_string(cmd.stop) + " s is before start time " +
                                  std::to_string(cmd.start) + " s");
            tool_.time_ = at_seconds(cmd.start);
            tool_.tolerance_ = cmd.tolerance_defined ? std::optional<double>(cmd.tolerance) : std::nullopt;
            context_ = "setup";
            tool_.setup(tool_.time_, cmd.stop_defined ? std::optional<sim_time>(at_seconds(cmd.stop)) : std::nullopt);
            break;
        }
        case verb::enter:
            c.expect_end();
            require(phase_ == phase::instantiated, v, "an instantiated FMU");
            context_ = "enter_initialization";
            tool_.enter_initialization();
            phase_ = phase::initializing;
            break;
        case verb::exit:
            c.expect_end();
            require(phase_ == phase::initializing, v, "initialization mode");
            context_ = "exit_initialization";
            tool_.exit_initialization();
            phase_ = phase::stepping;
            append_ack(answer_, v);
            append_outputs(answer_);
            return false;
        case verb::set:
            require(phase_ != phase::connected, v, "an instantiated FMU");
            set_values_.clear();
            read_value_lists(c, set_values_);
            c.expect_end();
            apply(set_values_);
            break;
        case verb::get: {
            require(phase_ != phase::connected, v, "an instantiated FMU");
            get_vrs_.clear();
            read_vr_lists(c, get_vrs_);
            c.expect_end();
            for (const value_type t : {value_type::real, value_type::integer, value_type::boolean, value_type::string})
                for (const value_reference vr : get_vrs_.of(t)) lookup(t, vr);
            append_ack(answer_, v);
            context_ = "reading variables";
            list_writer r(answer_, value_type::real);
            for (const value_reference vr : get_vrs_.reals) r.add_real(vr, lookup(value_type::real, vr).front()->get_real());
            list_writer i(answer_, value_type::integer);
            for (const value_reference vr : get_vrs_.integers)
                i.add_integer(vr, lookup(value_type::integer, vr).front()->get_integer());
            list_writer b(answer_, value_type::boolean);
            for (const value_reference vr : get_vrs_.booleans)
                b.add_boolean(vr, lookup(value_type::boolean, vr).front()->get_boolean());
            list_writer s(answer_, value_type::string);
            for (const value_reference vr : get_vrs_.strings)
                s.add_string(vr, lookup(value_type::string, vr).front()->get_string());
            return false;
        }
        case verb::step: {
            read_step(c, step_);
            require(phase_ == phase::stepping, v, "step mode (after 'cexit')");
            const sim_duration h = from_seconds(checked_seconds(step_.h, "communication step size"));
            if (h < sim_duration::zero())
                throw adas::error("negative communication step size " + std::to_string(step_.h) + " s");
            const sim_time t = step_.t ? at_seconds(checked_seconds(*step_.t, "step start time")) : tool_.time_;
            apply(step_.inputs);
            context_ = step_context;
            step_time_ = t;
            tool_.step(t, h);
            tool_.time_ = t + h;
            context_ = nullptr;
            append_ack(answer_, v);
            append_outputs(answer_);
            return false;
        }
        case verb::cancel:
            // Steps run to completion before the next command is read: there is never a step to cancel.
            c.expect_end();
            break;
        case verb::term:
            c.expect_end();
            require(phase_ == phase::initializing || phase_ == phase::stepping, v, "initialization or step mode");
            context_ = "terminate";
            tool_.terminate();
            phase_ = phase::terminated;
            break;
        case verb::reset:
            c.expect_end();
            require(phase_ != phase::connected, v, "an instantiated FMU");
            context_ = "reset";
            tool_.reset();
            tool_.time_ = sim_time{};
            phase_ = phase::instantiated;
            break;
        case verb::sget: {
            c.expect_end();
            require(phase_ != phase::connected, v, "an instantiated FMU");
            context_ = "save_state";
            std::any s = tool_.save_state();
            context_ = nullptr;
            if (!s.has_value()) throw adas::error(state_unsupported);
            const std::uint64_t id = next_state_id_++;
            states_.emplace(id, saved{std::move(s), tool_.time_, phase_});
            append_ack(answer_, v);
            answer_ += std::to_string(id);
            return false;
        }
        case verb::sset: {
            const std::uint64_t id = c.read_unsigned("an FMU state id");
            c.expect_end();
            const auto it = states_.find(id);
            if (it == states_.end()) throw adas::error(next_state_id_ == 1 ? state_unsupported : unknown_state(id));
            context_ = "restore_state";
            tool_.restore_state(it->second.state);
            tool_.time_ = it->second.time;
            phase_ = it->second.at;
            break;
        }
        case verb::sfree: {
            const std::uint64_t id = c.read_unsigned("an FMU state id");
            c.expect_end();
            if (states_.erase(id) == 0)
                throw adas::error(next_state_id_ == 1 ? state_unsupported : unknown_state(id));
            break;
        }
        case verb::free:
            c.expect_end();
            append_ack(answer_, v);
            return true;
        }
        append_ack(answer_, v);
        return false;
    }

    static std::string unknown_state(std::uint64_t id)
    {
        return "unknown FMU state id " + std::to_string(id) + " (never saved, or already freed)";
    }
    static constexpr const char* state_unsupported =
        "does not support FMU state (fmi2GetFMUstate/SetFMUstate): the tool does not override save_state()";

    tool& tool_;
    phase phase_ = phase::connected;
    bool hello_done_ = false;
    const std::optional<std::string>& secret_;
    bool challenged_ = false, authenticated_ = false;
    nonce adapter_nonce_{}, tool_nonce_{};
    std::string command_, answer_, out_, refused_;
    // What the stub is doing, for failure messages; built into text only on failure (no allocation per step).
    static constexpr const char* step_context = "step";
    const char* context_ = nullptr;
    sim_time step_time_{};
    std::unordered_map<std::uint64_t, std::vector<variable*>> by_vr_;
    std::vector<std::pair<value_reference, variable*>> outputs_real_, outputs_integer_, outputs_boolean_,
        outputs_string_;
    value_lists set_values_;
    vr_lists get_vrs_;
    step_command step_;
    std::map<std::uint64_t, saved> states_;
    std::uint64_t next_state_id_ = 1;
};

} // namespace detail

void serve_connection(tool& t, connection& conn) { serve_connection(t, conn, std::nullopt); }

void serve_connection(tool& t, connection& conn, const std::optional<std::string>& secret)
{
    detail::session s(t, secret);
    s.run(conn);
}

// --- in-process sessions ------------------------------------------------------------------------------------------

struct in_process_session::state {
    explicit state(tool& t) : s(t, no_secret) {}
    static inline const std::optional<std::string> no_secret{};
    detail::session s;
    frame_decoder decoder;
    std::string command;
};

in_process_session::in_process_session(std::unique_ptr<tool> t)
    : tool_(std::move(t)), state_(std::make_unique<state>(*tool_))
{
}

in_process_session::~in_process_session() = default;

bool in_process_session::exchange(std::string_view frames, std::string& answers)
{
    bool done = false;
    while (!frames.empty()) {
        frames.remove_prefix(state_->decoder.feed(frames));
        if (!state_->decoder.has_frame()) break;
        state_->decoder.take(state_->command);
        done = state_->s.handle(state_->command, answers) || done;
    }
    if (!state_->decoder.idle())
        throw frame_error("the adapter sent an incomplete FIP frame to the in-process tool '" + tool_->name() + "'");
    return done;
}

// --- the executable ----------------------------------------------------------------------------------------------

namespace {

std::int64_t parse_count(const std::string& option, const std::string& value, const char* unit)
{
    std::size_t used = 0;
    long long v = -1;
    try {
        v = std::stoll(value, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != value.size() || v < 0)
        throw adas::error(option + ": expected " + unit + " (a non-negative integer), got '" + value + "'");
    return v;
}

void replace_tabs(std::string& s)
{
    for (char& c : s)
        if (c == '\t' || c == '\n' || c == '\r') c = ' ';
}

} // namespace

serve_options extract_serve_options(int& argc, char** argv)
{
    serve_options o;
    if (argc > 0 && argv[0]) o.program = argv[0];
    int kept = 1;
    for (int i = 1; i < argc; ++i) {
        std::string arg = argv[i];
        std::string value;
        bool has_value = false;
        if (const auto eq = arg.find('='); arg.starts_with("--fip") && eq != std::string::npos) {
            value = arg.substr(eq + 1);
            arg.resize(eq);
            has_value = true;
        }
        const auto take_value = [&]() -> std::string {
            if (has_value) return value;
            if (i + 1 >= argc) throw adas::error(arg + ": a value is missing");
            return argv[++i];
        };
        if (arg == "--fip") o.connect_to = endpoint::parse(take_value());
        else if (arg == "--fip-listen") o.listen_on = endpoint::parse(take_value());
        else if (arg == "--fip-timeout") o.connect_timeout = milliseconds(parse_count(arg, take_value(), "milliseconds"));
        else if (arg == "--fip-accept-timeout")
            o.accept_timeout = milliseconds(parse_count(arg, take_value(), "milliseconds"));
        else if (arg == "--fip-spin") o.spin = microseconds(parse_count(arg, take_value(), "microseconds"));
        else if (arg == "--fip-secret-file") o.secret = read_secret_file(take_value());
        else if (arg == "--fip-describe" && !has_value) o.describe = true;
        else if ((arg == "--help" || arg == "-h") && !has_value) o.help = true;
        else if (arg.starts_with("--fip")) throw adas::error("unknown option " + arg + " (see --help)");
        else argv[kept++] = argv[i];
    }
    argc = kept;
    if (argc >= 0) argv[argc] = nullptr;
    // The launching adapter's per-launch secret: taken out of the environment, so the tool's own children never
    // see it.
    if (const char* env = std::getenv("FIP_SECRET"); env && *env && !o.secret) o.secret = env;
    ::unsetenv("FIP_SECRET");
    if (const char* file = std::getenv("FIP_SECRET_FILE"); file && *file && !o.secret) {
        try {
            o.secret = read_secret_file(file);
        } catch (const adas::error& e) {
            throw adas::error(std::string("environment variable FIP_SECRET_FILE: ") + e.what());
        }
    }
    if (o.connect_to && o.listen_on) throw adas::error("give either --fip (connect) or --fip-listen (listen), not both");
    if (!o.connect_to && !o.listen_on) {
        if (const char* env = std::getenv("FIP_ENDPOINT"); env && *env) {
            try {
                o.connect_to = endpoint::parse(env);
            } catch (const adas::error& e) {
                throw adas::error(std::string("environment variable FIP_ENDPOINT: ") + e.what());
            }
        }
    }
    return o;
}

std::string serve_usage(std::string_view program)
{
    std::string u = "Usage: " + std::string(program) + " [--fip ENDPOINT | --fip-listen ENDPOINT] [options]\n";
    u += R"(
A FIP tool: an FMU's generic adapter drives it over a socket. Normally the FMU starts it with --fip.

Options:
  --fip ENDPOINT            connect to the adapter listening at ENDPOINT (default: $FIP_ENDPOINT)
  --fip-listen ENDPOINT     listen at ENDPOINT and serve the first adapter that connects
                            (a tool started by hand, e.g. on another host: tcp:0.0.0.0:5000)
  --fip-timeout MS          how long to retry connecting with --fip (default 10000)
  --fip-accept-timeout MS   how long to wait for the adapter with --fip-listen (default: forever)
  --fip-spin US             busy-poll this long for the next command before blocking (default 0)
  --fip-secret-file FILE    the secret shared with the FMU (FIP_SECRET_FILE on its side): serve only an adapter
                            that proves it knows it (default: $FIP_SECRET from a launching FMU, $FIP_SECRET_FILE)
  --fip-describe            print the tool's variables as a tab-separated table and exit
  -h, --help                print this help and the tool's variables

ENDPOINT: unix:/path/to/socket | tcp:host:port | tcp:port (host 127.0.0.1)
Exit status: 0 after the FMU is freed, 1 when the connection is lost (the master died) or fails, 2 on bad options.
)";
    return u;
}

void describe_variables(tool& t, std::ostream& out)
{
    out << "name\ttype\tcausality\tstart\tunit\tdescription\n";
    for (const variable& v : t.declared_variables()) {
        std::string start;
        switch (v.type()) {
        case value_type::real: append_real(start, v.get_real()); break;
        case value_type::integer: append_integer(start, v.get_integer()); break;
        case value_type::boolean: start = v.get_boolean() ? "true" : "false"; break;
        case value_type::string: start = v.get_string(); break;
        }
        std::string fields[] = {v.name(), std::string(type_name(v.type())),
                                v.declared_causality() ? std::string(to_string(*v.declared_causality())) : "",
                                start, v.unit_text(), v.description_text()};
        for (std::size_t k = 0; k < std::size(fields); ++k) {
            replace_tabs(fields[k]);
            out << (k ? "\t" : "") << fields[k];
        }
        out << '\n';
    }
}

int serve(tool& t, int argc, char** argv)
{
    serve_options o;
    try {
        o = extract_serve_options(argc, argv);
    } catch (const std::exception& e) {
        std::cerr << (argc > 0 && argv[0] ? argv[0] : "tool") << ": " << e.what() << '\n';
        return 2;
    }
    if (argc > 1 && !o.help) {
        std::cerr << o.program << ": unknown argument '" << argv[1] << "' (see --help)\n";
        return 2;
    }
    return serve(t, o);
}

int serve(tool& t, const serve_options& o)
{
    const std::string who = "tool '" + t.name() + "'";
    try {
        if (o.help) {
            std::cout << serve_usage(o.program) << "\nVariables of " << who << ":\n";
            describe_variables(t, std::cout);
            return 0;
        }
        if (o.describe) {
            describe_variables(t, std::cout);
            return 0;
        }
    } catch (const std::exception& e) {
        std::cerr << who << ": " << e.what() << '\n';
        return 1;
    }
    if (!o.connect_to && !o.listen_on) {
        std::cerr << who << ": no FIP endpoint: give --fip ENDPOINT (or set FIP_ENDPOINT) or --fip-listen ENDPOINT."
                  << " This program is normally started by its FMU; see --help.\n";
        return 2;
    }
    // A file size limit reached by the tool's own outputs must be an error the tool reports over FIP, not SIGXFSZ.
    std::signal(SIGXFSZ, SIG_IGN);
    try {
        t.declared_variables();
        const connection_options copts{o.spin};
        connection conn;
        if (o.listen_on) {
            listener l(*o.listen_on);
            std::cout << "fip: " << who << " listening on " << l.local_endpoint().to_string() << std::endl;
            if (!o.secret)
                std::cerr << who << ": warning: no FIP secret (--fip-secret-file): any process that reaches "
                          << l.local_endpoint().to_string() << " can drive this tool\n";
            // With a secret, a peer that does not authenticate is refused and the tool waits for the next one.
            const auto until = o.accept_timeout == forever ? std::chrono::steady_clock::time_point::max()
                                                           : std::chrono::steady_clock::now() + o.accept_timeout;
            for (;;) {
                const auto left = until == std::chrono::steady_clock::time_point::max()
                                      ? forever
                                      : std::max(milliseconds(0), std::chrono::duration_cast<milliseconds>(
                                                                      until - std::chrono::steady_clock::now()));
                conn = l.accept(left, copts);
                try {
                    serve_connection(t, conn, o.secret);
                    return 0;
                } catch (const authentication_error& e) {
                    std::cerr << who << ": refused the adapter at " << conn.peer() << ": " << e.what()
                              << "; waiting for the next one\n";
                }
                conn.close();
            }
        }
        conn = connect(*o.connect_to, o.connect_timeout, copts);
        serve_connection(t, conn, o.secret);
        return 0;
    } catch (const authentication_error& e) {
        std::cerr << who << ": refused the adapter: " << e.what() << "; stopping\n";
        return 1;
    } catch (const connection_closed& e) {
        std::cerr << who << ": " << e.what() << ": the master has gone away (exited or crashed); stopping\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << who << ": " << e.what() << '\n';
        return 1;
    }
}

std::filesystem::path path_from_file_uri(std::string_view uri)
{
    if (!uri.starts_with("file:")) return {};
    std::string_view rest = uri.substr(5);
    if (rest.starts_with("//")) {
        rest.remove_prefix(2);
        // An authority: empty or localhost means this machine.
        if (rest.starts_with("localhost/")) rest.remove_prefix(9);
        else if (!rest.starts_with("/")) return {};
    }
    std::string path;
    for (std::size_t k = 0; k < rest.size(); ++k) {
        const auto hex = [](char c) {
            return c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1;
        };
        if (rest[k] == '%' && k + 2 < rest.size() + 0 && hex(rest[k + 1]) >= 0 && hex(rest[k + 2]) >= 0) {
            path.push_back(static_cast<char>(hex(rest[k + 1]) << 4 | hex(rest[k + 2])));
            k += 2;
        } else {
            path.push_back(rest[k]);
        }
    }
    return path;
}

} // namespace adas::fip
