#include "adas/master/execution.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <map>
#include <sstream>

#include "adas/core/error.h"

namespace adas::master {

namespace fs = std::filesystem;

namespace {

using fmi::var_type;

/// Shell-style match of `*` and `?`.
bool glob_match(std::string_view pattern, std::string_view text)
{
    std::size_t p = 0, t = 0, star = std::string_view::npos, mark = 0;
    while (t < text.size()) {
        if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == text[t])) {
            ++p;
            ++t;
        } else if (p < pattern.size() && pattern[p] == '*') {
            star = p++;
            mark = t;
        } else if (star != std::string_view::npos) {
            p = star + 1;
            t = ++mark;
        } else {
            return false;
        }
    }
    while (p < pattern.size() && pattern[p] == '*') ++p;
    return p == pattern.size();
}

var_type from_ssp(ssp::value_type t)
{
    switch (t) {
    case ssp::value_type::real: return var_type::real;
    case ssp::value_type::integer: return var_type::integer;
    case ssp::value_type::boolean: return var_type::boolean;
    case ssp::value_type::string: return var_type::string;
    case ssp::value_type::enumeration: return var_type::enumeration;
    }
    return var_type::real;
}

std::string variable_list(const fmi::model_description& md)
{
    std::string out;
    for (const auto& v : md.variables) {
        if (!out.empty()) out += ", ";
        out += v.name;
        if (out.size() > 300) {
            out += ", …";
            break;
        }
    }
    return out;
}

using typed_value = scalar_value;

/// The shortest text that reads back to `x` (1e-05, 0.02), for messages.
std::string number_text(double x)
{
    char buf[32];
    return std::string(buf, std::to_chars(buf, buf + sizeof buf, x).ptr);
}

/// Parses `text` as a start value of `var`; throws adas::error(where + ...) when it does not fit its type or its
/// min/max. A Real must be finite unless the FMU's own start value for it is not (then it declares that it
/// takes ±inf or NaN): "1e999" would otherwise run to the end with inf in the results and status ok.
typed_value parse_value(const std::string& where, const fmi::scalar_variable& var, const std::string& text)
{
    typed_value v;
    const char* b = text.c_str();
    char* e = nullptr;
    auto check_bounds = [&](double x) {
        if (var.min && x < *var.min)
            throw error(where + ": " + text + " is below the variable's min " + number_text(*var.min) + " (its range is [" +
                        number_text(*var.min) + ", " + (var.max ? number_text(*var.max) : "inf") + "])");
        if (var.max && x > *var.max)
            throw error(where + ": " + text + " is above the variable's max " + number_text(*var.max) + " (its range is [" +
                        (var.min ? number_text(*var.min) : "-inf") + ", " + number_text(*var.max) + "])");
    };
    switch (fmi::transport_type(var.type)) {
    case var_type::real: {
        v.real = std::strtod(b, &e);
        if (e == b || *e != '\0') throw error(where + ": '" + text + "' is not a Real number");
        const bool fmu_allows = var.start && !std::isfinite(std::strtod(var.start->c_str(), nullptr));
        if (!std::isfinite(v.real) && !fmu_allows)
            throw error(where + ": '" + text + "' is " + (std::isnan(v.real) ? "not a number" : "beyond the range of a double") +
                        "; give a finite value");
        if (std::isfinite(v.real)) check_bounds(v.real);
        break;
    }
    case var_type::integer: {
        long n = std::strtol(b, &e, 10);
        if (e == b || *e != '\0' || n < INT32_MIN || n > INT32_MAX)
            throw error(where + ": '" + text + "' is not an Integer");
        check_bounds(static_cast<double>(n));
        v.integer = static_cast<int>(n);
        break;
    }
    case var_type::boolean:
        if (text == "true" || text == "1") v.integer = fmi2True;
        else if (text == "false" || text == "0") v.integer = fmi2False;
        else throw error(where + ": '" + text + "' is not a Boolean (use true/false or 1/0)");
        break;
    default: v.string = text; break;
    }
    return v;
}

void set_one(fmi::fmu_instance& fmu, const fmi::scalar_variable& var, const typed_value& v)
{
    const fmi2ValueReference vr[1] = {var.vr};
    switch (fmi::transport_type(var.type)) {
    case var_type::real: {
        const fmi2Real x[1] = {v.real};
        fmu.set_real(vr, x);
        break;
    }
    case var_type::integer: {
        const fmi2Integer x[1] = {v.integer};
        fmu.set_integer(vr, x);
        break;
    }
    case var_type::boolean: {
        const fmi2Boolean x[1] = {v.integer};
        fmu.set_boolean(vr, x);
        break;
    }
    default: {
        const fmi2String x[1] = {v.string.c_str()};
        fmu.set_string(vr, x);
        break;
    }
    }
}

std::size_t add_to(port_buffers& b, var_type type, fmi2ValueReference vr)
{
    switch (fmi::transport_type(type)) {
    case var_type::real: return b.real.add(vr);
    case var_type::integer: return b.integer.add(vr);
    case var_type::boolean: return b.boolean.add(vr);
    default: return b.string.add(vr);
    }
}

fmi2ValueReference vr_at(const port_buffers& b, var_type type, std::size_t i)
{
    switch (type) {
    case var_type::real: return b.real.vrs[i];
    case var_type::integer: return b.integer.vrs[i];
    case var_type::boolean: return b.boolean.vrs[i];
    default: return b.string.vrs[i];
    }
}

} // namespace

execution::execution(const ssp::system_structure& system, execution_options options) : options_(std::move(options))
{
    build(system);
    resolve_start_values(system);
}

execution::~execution()
{
    if (initialized_ && !terminated_) terminate_quietly();
    // Free the instances (fmi2FreeInstance) in reverse order of creation.
    while (!sys_.slaves.empty()) sys_.slaves.pop_back();
}

void execution::terminate_quietly() noexcept
{
    terminated_ = true;
    for (auto& s : sys_.slaves) {
        try {
            // Only instances that finished initialising: fmi2Terminate on one still in initialisation mode (the
            // run failed there) is illegal, and the FMU's complaint would hide the real error.
            if (s.fmu->can_terminate()) s.fmu->terminate();
        } catch (...) { // the run's own error has been reported; freeing must go on
        }
    }
}

void execution::build(const ssp::system_structure& system)
{
    name_ = system.name;
    const std::string ssd = system.file.string();

    // Components: open, instantiate, check declared connectors against the FMU.
    std::map<std::string, std::size_t> index;
    std::optional<double> fmu_step, fmu_stop;
    for (const auto& c : system.components) {
        const std::string where = at_location(ssd, c.line, "component '" + c.name + "'");
        std::shared_ptr<const fmi::fmu_package> pkg;
        try {
            pkg = fmi::fmu_package::open(c.source);
        } catch (const error& e) {
            throw error(where + ": " + e.what());
        }
        const auto& md = pkg->description();
        if (c.step_multiple < 1) throw error(where + ": stepMultiple must be at least 1");
        if (md.default_step) fmu_step = fmu_step ? std::min(*fmu_step, *md.default_step) : *md.default_step;
        if (md.default_stop) fmu_stop = fmu_stop ? std::max(*fmu_stop, *md.default_stop) : *md.default_stop;
        for (const auto& con : c.connectors) {
            const auto* var = md.find(con.name);
            if (!var)
                throw error(at_location(ssd, con.line, "component '" + c.name + "': FMU '" + md.model_name +
                                                           "' has no variable '" + con.name + "' (it has: " +
                                                           variable_list(md) + ")"));
            if (con.type && fmi::transport_type(from_ssp(*con.type)) != fmi::transport_type(var->type))
                throw error(at_location(ssd, con.line, "component '" + c.name + "': connector '" + con.name +
                                                           "' is declared " + std::string(ssp::to_string(*con.type)) +
                                                           " but the FMU's variable is " +
                                                           std::string(fmi::to_string(var->type))));
        }
        fmi::instance_options io;
        io.logging_on = options_.fmu_logging;
        io.sink = options_.log;
        slave s;
        s.name = c.name;
        try {
            s.fmu = std::make_unique<fmi::fmu_instance>(pkg, c.name, io);
        } catch (const error& e) {
            throw error(where + ": " + e.what());
        }
        s.step_multiple = c.step_multiple;
        s.variable_step = md.can_handle_variable_step;
        index[c.name] = sys_.slaves.size();
        sys_.slaves.push_back(std::move(s));
    }
    if (sys_.slaves.empty()) throw error(ssd + ": the system has no components");

    // Time.
    if (options_.base_step) sys_.base_step = *options_.base_step;
    else if (system.base_step) sys_.base_step = *system.base_step;
    else if (fmu_step) sys_.base_step = from_seconds(*fmu_step);
    else sys_.base_step = std::chrono::milliseconds{1};
    if (sys_.base_step.count() <= 0) throw error(ssd + ": the base step must be positive");
    sys_.start = at_seconds(system.start_time.value_or(0.0));
    sys_.now = sys_.start;
    const double stop = options_.stop_time ? *options_.stop_time : system.stop_time ? *system.stop_time : fmu_stop.value_or(1.0);
    stop_ = at_seconds(stop);
    sys_.stop = stop_;
    if (stop_ < sys_.start) throw error(ssd + ": stop time " + std::to_string(stop) + " s is before the start time");
    // A run shorter than one step of a component would hand it a first step shorter than its own (SUMO's
    // step_length, say), which the tool refuses with a message about its stepMultiple instead of the stop time.
    for (const auto& s : sys_.slaves) {
        const sim_duration full = sys_.base_step * s.step_multiple;
        if (stop_ > sys_.start && stop_ - sys_.start < full) {
            const auto sec = [](sim_duration d) { return number_text(to_seconds(d)); };
            throw error(ssd + ": the run (" + sec(stop_ - sys_.start) + " s) is shorter than one step of component '" +
                        s.name + "' (" + sec(full) + " s = stepMultiple " + std::to_string(s.step_multiple) +
                        " x base step " + sec(sys_.base_step) + " s): give a stop time of at least " +
                        sec(sys_.start.time_since_epoch() + full) + " s");
        }
    }

    // Connections.
    for (const auto& con : system.connections) {
        auto where = [&](const std::string& what) { return at_location(ssd, con.line, what); };
        auto src_it = index.find(con.start_element);
        auto dst_it = index.find(con.end_element);
        if (src_it == index.end()) throw error(where("connection from unknown component '" + con.start_element + "'"));
        if (dst_it == index.end()) throw error(where("connection to unknown component '" + con.end_element + "'"));
        slave& src = sys_.slaves[src_it->second];
        slave& dst = sys_.slaves[dst_it->second];
        const auto* sv = src.fmu->description().find(con.start_connector);
        const auto* dv = dst.fmu->description().find(con.end_connector);
        if (!sv) throw error(where("component '" + src.name + "' has no variable '" + con.start_connector + "'"));
        if (!dv) throw error(where("component '" + dst.name + "' has no variable '" + con.end_connector + "'"));
        const std::string label = src.name + "." + sv->name + " → " + dst.name + "." + dv->name;
        if (sv->causality_ != fmi::causality::output && sv->causality_ != fmi::causality::calculated_parameter)
            throw error(where("connection " + label + ": the start '" + sv->name + "' is a " +
                              std::string(fmi::to_string(sv->causality_)) + ", not an output"));
        if (dv->causality_ != fmi::causality::input)
            throw error(where("connection " + label + ": the end '" + dv->name + "' is a " +
                              std::string(fmi::to_string(dv->causality_)) + ", not an input"));
        if (fmi::transport_type(sv->type) != fmi::transport_type(dv->type))
            throw error(where("connection " + label + ": type mismatch, " + std::string(fmi::to_string(sv->type)) +
                              " to " + std::string(fmi::to_string(dv->type))));
        link l;
        l.source = src_it->second;
        l.target = dst_it->second;
        l.type = fmi::transport_type(sv->type);
        if (con.transformation) {
            if (l.type != var_type::real)
                throw error(where("connection " + label + ": a linear transformation needs Real variables"));
            l.factor = con.transformation->factor;
            l.offset = con.transformation->offset;
        }
        for (std::size_t li : dst.incoming) {
            const link& other = sys_.links[li];
            if (other.type == l.type && vr_at(dst.inputs, l.type, other.target_index) == dv->vr)
                throw error(where("input " + dst.name + "." + dv->name + " is the end of two connections"));
        }
        l.source_index = add_to(src.published, sv->type, sv->vr);
        add_to(src.staged, sv->type, sv->vr);
        l.target_index = add_to(dst.inputs, dv->type, dv->vr);
        dst.incoming.push_back(sys_.links.size());
        sys_.links.push_back(l);
    }

    // Probes: the recorded columns.
    std::vector<std::string> patterns = options_.record;
    for (std::size_t si = 0; si < sys_.slaves.size(); ++si) {
        const auto& md = sys_.slaves[si].fmu->description();
        for (const auto& v : md.variables) {
            if (v.causality_ == fmi::causality::independent) continue;
            const std::string full = sys_.slaves[si].name + "." + v.name;
            // Patterns with a leading + add to the default (every output); without one they replace it.
            bool take = std::all_of(patterns.begin(), patterns.end(), [](const std::string& p) { return p.starts_with('+'); })
                        && v.causality_ == fmi::causality::output;
            for (const auto& p : patterns) take = take || glob_match(p.starts_with('+') ? p.substr(1) : p, full);
            if (take) probes_.push_back(make_probe(si, v));
        }
    }
    for (const auto& p : patterns) {
        const std::string glob = p.starts_with('+') ? p.substr(1) : p;
        bool any = std::any_of(probes_.begin(), probes_.end(), [&](const probe& pr) { return glob_match(glob, pr.name); });
        if (!any) throw error("--record '" + p + "' matches no variable (names are component.variable, e.g. " +
                              sys_.slaves.front().name + ".*)");
    }

    // Gauss-Seidel order: sources before their targets (Kahn), ties and cycles in declaration order.
    const std::size_t n = sys_.slaves.size();
    std::vector<std::size_t> indeg(n, 0);
    std::vector<std::vector<std::size_t>> succ(n);
    for (const auto& l : sys_.links) {
        if (l.source == l.target) continue;
        succ[l.source].push_back(l.target);
        ++indeg[l.target];
    }
    std::vector<char> placed(n, 0);
    while (sys_.gs_order.size() < n) {
        std::size_t pick = n;
        for (std::size_t i = 0; i < n && pick == n; ++i)
            if (!placed[i] && indeg[i] == 0) pick = i;
        if (pick == n) { // a cycle: break it at the first component not yet placed
            has_cycle_ = true;
            for (std::size_t i = 0; i < n && pick == n; ++i)
                if (!placed[i]) pick = i;
        }
        placed[pick] = 1;
        sys_.gs_order.push_back(pick);
        for (std::size_t t : succ[pick])
            if (indeg[t] > 0) --indeg[t];
    }

    algorithm_ = make_algorithm(options_.algorithm, options_.threads, options_.how);
}

probe execution::make_probe(std::size_t si, const fmi::scalar_variable& v)
{
    slave& s = sys_.slaves[si];
    probe p;
    p.name = s.name + "." + v.name;
    p.type = fmi::transport_type(v.type);
    p.slave = si;
    p.index = add_to(s.published, v.type, v.vr);
    add_to(s.staged, v.type, v.vr);
    p.unit = v.unit;
    return p;
}

probe execution::add_probe(const std::string& full_name)
{
    if (initialized_) throw error("add_probe('" + full_name + "') after initialisation");
    const auto dot = full_name.find('.');
    if (dot != std::string::npos) {
        const std::string comp = full_name.substr(0, dot), var = full_name.substr(dot + 1);
        for (std::size_t si = 0; si < sys_.slaves.size(); ++si) {
            if (sys_.slaves[si].name != comp) continue;
            if (const auto* v = sys_.slaves[si].fmu->description().find(var)) return make_probe(si, *v);
        }
    }
    throw error("no variable '" + full_name + "' in system '" + name_ + "' (names are component.variable)");
}

external_input execution::add_external_input(const std::string& full_name)
{
    if (initialized_) throw error("add_external_input('" + full_name + "') after initialisation");
    const auto dot = full_name.find('.');
    for (std::size_t si = 0; dot != std::string::npos && si < sys_.slaves.size(); ++si) {
        slave& s = sys_.slaves[si];
        if (s.name != full_name.substr(0, dot)) continue;
        const auto* v = s.fmu->description().find(full_name.substr(dot + 1));
        if (!v) break;
        if (v->causality_ != fmi::causality::input)
            throw error("'" + full_name + "' is not an input (only inputs can be set between steps)");
        const auto type = fmi::transport_type(v->type);
        if (type == fmi::var_type::string) throw error("'" + full_name + "' is a String input; external inputs are numbers");
        for (std::size_t li : s.incoming)
            if (fmi::transport_type(sys_.links[li].type) == type && vr_at(s.inputs, type, sys_.links[li].target_index) == v->vr)
                throw error("'" + full_name + "' is the end of a connection; an external input must be unconnected");
        external_input in{full_name, type, si, add_to(s.inputs, type, v->vr)};
        const std::string start = v->start.value_or("0");
        set_external(in, start == "true" ? 1.0 : start == "false" ? 0.0 : std::strtod(start.c_str(), nullptr));
        return in;
    }
    throw error("no variable '" + full_name + "' in system '" + name_ + "' (names are component.variable)");
}

void execution::set_external(const external_input& in, double value)
{
    port_buffers& b = sys_.slaves[in.slave].inputs;
    switch (in.type) {
    case fmi::var_type::real: b.real.values[in.index] = value; break;
    case fmi::var_type::integer: b.integer.values[in.index] = static_cast<fmi2Integer>(std::lround(value)); break;
    case fmi::var_type::boolean: b.boolean.values[in.index] = value != 0 ? fmi2True : fmi2False; break;
    default: break;
    }
}

std::string resolve_path_value(const std::string& declared_type, const std::string& value, const fs::path& base)
{
    if (declared_type != "adas.Path" && declared_type != "adas.PathOrName") return value;
    if (value.empty()) return value;
    const fs::path p(value);
    if (p.is_absolute()) return value;
    const fs::path there = (base / p).lexically_normal();
    std::error_code ec;
    // a bare name (city, car) with no such file next to the naming file is the FMU's own name for something
    if (declared_type == "adas.PathOrName" && value.find('/') == std::string::npos && !fs::is_regular_file(there, ec))
        return value;
    return there.string();
}

void execution::resolve_start_values(const ssp::system_structure& system)
{
    auto resolve = [&](std::size_t si, const std::string& var, std::string text, std::optional<var_type> declared,
                       const std::string& where, const fs::path& base) {
        slave& s = sys_.slaves[si];
        const auto* v = s.fmu->description().find(var);
        if (!v)
            throw error(where + ": component '" + s.name + "' has no variable '" + var + "' (it has: " +
                        variable_list(s.fmu->description()) + ")");
        if (v->variability_ == fmi::variability::constant || v->causality_ == fmi::causality::independent ||
            v->causality_ == fmi::causality::calculated_parameter ||
            (v->initial == fmi::initial_kind::calculated && v->causality_ != fmi::causality::input))
            throw error(where + ": " + s.name + "." + var + " cannot be set (it is " +
                        std::string(fmi::to_string(v->causality_)) + ", " +
                        std::string(fmi::to_string(v->variability_)) + ")");
        if (declared && fmi::transport_type(*declared) != fmi::transport_type(v->type))
            throw error(where + ": " + s.name + "." + var + " is " + std::string(fmi::to_string(v->type)) +
                        ", the value is given as " + std::string(fmi::to_string(*declared)));
        // One rule for paths (docs/paths.md): relative to the file that names the value; the FMU gets it absolute.
        if (v->type == var_type::string) text = resolve_path_value(v->declared_type, text, base);
        start_values_.push_back({si, v, parse_value(where + ": " + s.name + "." + var, *v, text)});
    };
    for (std::size_t si = 0; si < system.components.size(); ++si)
        for (const auto& p : system.components[si].parameters)
            resolve(si, p.name, p.value, from_ssp(p.type), at_location(p.file, p.line, "parameter"),
                    fs::absolute(p.file).parent_path());
    // A component with an adas.Calibration variable (vp.fmu) collects its calibration from the .ssd's value and
    // every --param COMPONENT.calibration=… or COMPONENT.VECU.NAME=VALUE, in order (docs/calibration.md).
    std::map<std::size_t, std::string> calibration;
    auto calibration_variable = [&](std::size_t si) -> const fmi::scalar_variable* {
        for (const auto& v : sys_.slaves[si].fmu->description().variables)
            if (v.declared_type == "adas.Calibration") return &v;
        return nullptr;
    };
    for (const auto& assignment : options_.parameters) {
        const auto eq = assignment.find('=');
        const auto dot = assignment.find('.');
        if (eq == std::string::npos || dot == std::string::npos || dot > eq)
            throw error("--param '" + assignment + "': expected component.variable=value");
        const std::string comp = assignment.substr(0, dot);
        std::size_t si = 0;
        while (si < sys_.slaves.size() && sys_.slaves[si].name != comp) ++si;
        if (si == sys_.slaves.size()) throw error("--param '" + assignment + "': no component '" + comp + "'");
        const std::string var = assignment.substr(dot + 1, eq - dot - 1), value = assignment.substr(eq + 1);
        if (const auto* cal = calibration_variable(si)) {
            const bool whole = var == cal->name;
            const bool pair = var.find('.') != std::string::npos && !sys_.slaves[si].fmu->description().find(var);
            if (whole || pair) {
                if (!calibration.count(si))
                    for (const auto& p : system.components[si].parameters)
                        if (p.name == cal->name) calibration[si] = p.value;
                calibration[si] += (calibration[si].empty() ? "" : " ") + (whole ? value : var + "=" + value);
                continue;
            }
        }
        resolve(si, var, value, std::nullopt, "--param '" + assignment + "'", fs::current_path());
    }
    for (const auto& [si, text] : calibration)
        resolve(si, calibration_variable(si)->name, text, std::nullopt, "--param " + sys_.slaves[si].name + ".calibration",
                fs::current_path());
}

void execution::initialize()
{
    if (initialized_) throw error("execution of '" + name_ + "' initialised twice");
    initialized_ = true;
    const std::optional<sim_time> stop = stop_;
    for (auto& s : sys_.slaves) s.fmu->setup_experiment(sys_.start, stop);
    for (const auto& sv : start_values_) set_one(*sys_.slaves[sv.slave].fmu, *sv.variable, sv.value);
    for (auto& s : sys_.slaves) s.fmu->enter_initialization_mode();
    // Propagate along connections in dependency order (twice around a cycle).
    for (int pass = 0; pass < (has_cycle_ ? 2 : 1); ++pass) {
        for (std::size_t i : sys_.gs_order) {
            slave& s = sys_.slaves[i];
            sys_.gather(i);
            s.set_inputs();
            s.read_outputs(s.published);
        }
    }
    for (auto& s : sys_.slaves) s.fmu->exit_initialization_mode();
    for (auto& s : sys_.slaves) {
        s.read_outputs(s.published);
        s.staged = s.published;
    }
}

void execution::step()
{
    algorithm_->step(sys_);
}

bool execution::finished() const
{
    // Stop when the next base step would pass the stop time (half a step tolerance against rounding).
    return sys_.now + sys_.base_step / 2 >= stop_;
}

void execution::terminate()
{
    if (!initialized_ || terminated_) return;
    terminated_ = true;
    for (auto& s : sys_.slaves) s.fmu->terminate();
}

double execution::real(const probe& p) const { return sys_.slaves[p.slave].published.real.values[p.index]; }
int execution::integer(const probe& p) const { return sys_.slaves[p.slave].published.integer.values[p.index]; }
bool execution::boolean(const probe& p) const { return sys_.slaves[p.slave].published.boolean.values[p.index] != 0; }
const std::string& execution::string(const probe& p) const
{
    return sys_.slaves[p.slave].published.string.values[p.index];
}

void execution::format(const probe& p, std::string& out) const
{
    char buf[64];
    switch (p.type) {
    case var_type::real: {
        auto r = std::to_chars(buf, buf + sizeof buf, real(p)); // shortest text that reads back bit for bit
        out.append(buf, r.ptr);
        break;
    }
    case var_type::integer:
    case var_type::enumeration: {
        auto r = std::to_chars(buf, buf + sizeof buf, integer(p));
        out.append(buf, r.ptr);
        break;
    }
    case var_type::boolean: out += boolean(p) ? '1' : '0'; break;
    case var_type::string: {
        const std::string& s = string(p);
        out += '"';
        for (char c : s) {
            if (c == '"') out += '"';
            out += c;
        }
        out += '"';
        break;
    }
    }
}

} // namespace adas::master
