// adas-vp-tool: the virtual platform as a FIP tool (build/fmus/vp.fmu through the generic adapter,
// docs/vp-residual-bus.md). Its FMI variables are the signals of a DBC: the ones the residual-bus node RBS sends
// are inputs, the others outputs. fmi2DoStep(t, h) packs the inputs of t into the frames due at t and runs the
// platform to t + h; the residual-bus node and the CAN bus exchange at every quantum boundary. Under adas-cosim run
// ($ADAS_OUT_DIR) its outputs (task and CAN traces, vp_stats.json) go into the run's folder.
//
//   adas-vp-tool --dbc adas.dbc --fip ENDPOINT       what vp.fmu runs
//   adas-vp-tool --variables adas.dbc [-o vp.json]   the FMU's variable list (fip-package input), built from the DBC
#include <array>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "adas/fip/in_process.h"
#include "adas/fip/tool.h"
#include "adas/vp/can.h"
#include "adas/vp/can_log.h"
#include "adas/vp/dbc.h"
#include "adas/vp/platform.h"
#include "adas/vp/residual_bus.h"

namespace {

using namespace adas;
namespace fs = std::filesystem;
using json = nlohmann::json;

/// The FMI type of a signal: 1-bit unsigned integers are Booleans, other factor-1/offset-0 signals Integers,
/// the rest Reals. A signal attribute "FmiType" ("Real", "Integer" or "Boolean") overrides the rule.
fip::value_type fmi_type(const vp::dbc::signal& s, const fs::path& source)
{
    if (auto it = s.attributes.find("FmiType"); it != s.attributes.end()) {
        if (it->second == "Real") return fip::value_type::real;
        if (it->second == "Integer") return fip::value_type::integer;
        if (it->second == "Boolean") return fip::value_type::boolean;
        throw error(at_location(source.string(), s.line, "signal '" + s.name + "': FmiType '" + it->second +
                                                "' is not Real, Integer or Boolean"));
    }
    if (s.is_integer() && s.length == 1 && !s.is_signed) return fip::value_type::boolean;
    if (s.is_integer() && s.length <= 32) return fip::value_type::integer;
    return fip::value_type::real;
}

const char* type_text(fip::value_type t)
{
    switch (t) {
    case fip::value_type::integer: return "Integer";
    case fip::value_type::boolean: return "Boolean";
    case fip::value_type::string: return "String";
    default: return "Real";
    }
}

std::string hex_id(const vp::dbc::message& m)
{
    std::ostringstream o;
    o << "0x" << std::hex << std::uppercase << m.id;
    return o.str();
}

std::string signal_description(const vp::dbc::message& m, const vp::dbc::signal& s)
{
    std::string d = s.comment.empty() ? std::string() : s.comment + "; ";
    return d + "CAN " + hex_id(m) + " " + m.name + " (" + m.transmitter + ")";
}

/// How many vECUs get live load variables (`ecu1_mips`, `ecu1_idle`, … `ecu8_idle`): the i-th vECU of the platform
/// file, whatever its name; the slots of vECUs the platform does not have stay -1.
constexpr std::size_t load_slots = 8;

/// The name of load slot `i` (from 0): "ecu<i+1>_<what>".
std::string load_name(std::size_t i, const char* what) { return "ecu" + std::to_string(i + 1) + "_" + what; }

/// The tool's parameters with their start values (the variable list says the same).
struct parameters {
    std::string platform;
    double quantum = 0;
    std::int32_t threads = 0;
    std::string strategy;
    std::string dbc;
    std::string can_bus;
    std::string stats_file;
    std::string can_trace;
    std::string calibration;
    std::string can_replay;
    double load_period = 0;
};

/// The variable list fip-package turns into vp.fmu's modelDescription.xml.
json variable_list(const vp::dbc::database& db)
{
    json vars = json::array();
    const parameters p;
    vars.push_back(json{{"name", "platform"}, {"type", "String"}, {"causality", "parameter"}, {"start", p.platform},
                    {"declared_type", "adas.Path"},
                    {"description", "platform JSON (docs/vp-platform.md) or one firmware .elf; relative: to the file "
                                    "that names it (docs/paths.md), else the working directory, then the FMU's resources"}});
    vars.push_back(json{{"name", "quantum"}, {"type", "Real"}, {"causality", "parameter"}, {"start", p.quantum},
                    {"unit", "s"}, {"description", "synchronisation quantum; 0: the platform file's"}});
    vars.push_back(json{{"name", "threads"}, {"type", "Integer"}, {"causality", "parameter"}, {"start", p.threads},
                    {"description", "host threads; 0: the platform file's"}});
    vars.push_back(json{{"name", "strategy"}, {"type", "String"}, {"causality", "parameter"}, {"start", p.strategy},
                    {"description", "thread mapping (per-vecu-threads, single-thread, adaptive); empty: the platform file's"}});
    vars.push_back(json{{"name", "dbc"}, {"type", "String"}, {"causality", "parameter"}, {"start", p.dbc}, {"declared_type", "adas.Path"},
                    {"description", "DBC mapping the variables to CAN frames; empty: the one packaged in the FMU"}});
    vars.push_back(json{{"name", "can_bus"}, {"type", "String"}, {"causality", "parameter"}, {"start", p.can_bus},
                    {"description", "the platform's CAN bus the residual bus joins; empty: the first (a platform "
                                    "without CAN gets a private can0 at 500 kbit/s)"}});
    vars.push_back(json{{"name", "stats_file"}, {"type", "String"}, {"causality", "parameter"}, {"start", p.stats_file},
                    {"declared_type", "adas.Path"},
                    {"description", "write run statistics as JSON here at terminate; empty: vp_stats.json in the run's "
                                    "folder (adas-cosim run --out), none without one"}});
    vars.push_back(json{{"name", "can_trace"}, {"type", "String"}, {"causality", "parameter"}, {"start", p.can_trace},
                    {"declared_type", "adas.PathOrName"},
                    {"description", "write the residual bus's frames in candump log format here; empty: the platform "
                                    "file's trace, else <bus>.log in the run's folder (adas-cosim run --out); none: "
                                    "no trace"}});
    vars.push_back(json{{"name", "calibration"}, {"type", "String"}, {"causality", "parameter"}, {"start", p.calibration},
                    {"declared_type", "adas.Calibration"},
                    {"description", "calibrate the firmware (docs/calibration.md): NAME=VALUE or VECU.NAME=VALUE pairs "
                                    "separated by spaces or semicolons, added to the platform file's"}});
    vars.push_back(json{{"name", "can_replay"}, {"type", "String"}, {"causality", "parameter"}, {"start", p.can_replay},
                    {"declared_type", "adas.Path"},
                    {"description", "a candump log to replay onto the bus instead of the residual bus's own frames "
                                    "(its messages' frames, at their recorded times; docs/resim.md); empty: none"}});
    vars.push_back(json{{"name", "load_period"}, {"type", "Real"}, {"causality", "parameter"}, {"start", p.load_period},
                    {"unit", "s"},
                    {"description", "wall seconds over which ecuN_mips and ecuN_idle are measured; 0 never (adas-cosim "
                                    "run --live sets 0.5)"}});
    for (std::size_t i = 0; i < load_slots; ++i) {
        vars.push_back(json{{"name", load_name(i, "mips")}, {"type", "Real"}, {"causality", "local"},
                            {"variability", "continuous"}, {"start", -1.0},
                            {"description", "host MIPS of the platform's vECU " + std::to_string(i + 1) +
                                                " over the last load_period of wall time (live view; -1: no such vECU "
                                                "or load_period 0)"}});
        vars.push_back(json{{"name", load_name(i, "idle")}, {"type", "Real"}, {"causality", "local"},
                            {"variability", "continuous"}, {"start", -1.0},
                            {"description", "share of the simulated cycles vECU " + std::to_string(i + 1) +
                                                " spent idle (WFI) in the same window; -1 as for its mips"}});
    }
    const vp::residual_bus rbs(db); // checks the node and unique names
    for (const auto& e : rbs.endpoints()) {
        const auto t = fmi_type(*e.signal, db.source);
        json v = {{"name", e.signal->name}, {"type", type_text(t)}, {"causality", e.input ? "input" : "output"},
                  {"description", signal_description(*e.message, *e.signal)}};
        const double start = e.signal->initial_value();
        if (t == fip::value_type::real) {
            v["start"] = start;
            if (!e.signal->unit.empty()) v["unit"] = e.signal->unit;
        } else if (t == fip::value_type::integer) {
            v["start"] = static_cast<std::int64_t>(std::llround(start));
        } else {
            v["start"] = start != 0;
        }
        vars.push_back(std::move(v));
    }
    return {{"name", "vp"},
            {"description", "SystemC/TLM virtual platform of Cortex-A15 vECUs coupled through the CAN residual bus of " +
                                db.source.filename().string() + " (docs/vp-residual-bus.md)"},
            {"default_experiment", {{"start", 0}, {"stop", 10}, {"step", 0.002}}},
            {"timeouts", {{"connect_s", 30}, {"call_s", 120}, {"free_s", 10}}},
            {"variables", vars}};
}

/// `name` as given when it exists (absolute, or relative to the working directory: adas-cosim passes a relative path
/// of the scenario made absolute against the file that names it, docs/paths.md), else inside `resources`.
fs::path resolve_input(const std::string& name, const fs::path& resources, const char* what)
{
    const fs::path p(name);
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return p;
    std::string tried = fs::absolute(p, ec).string();
    if (p.is_relative() && !resources.empty()) {
        if (fs::is_regular_file(resources / p, ec)) return resources / p;
        tried += ", " + (resources / p).string();
    }
    throw error(std::string(what) + " '" + name + "' not found (tried " + tried + ")");
}

/// The run's output folder: $ADAS_OUT_DIR, which `adas-cosim run` sets to its --out for every tool; empty when the
/// tool runs without it (then the platform file's paths hold as written).
fs::path run_folder()
{
    const char* dir = std::getenv("ADAS_OUT_DIR");
    return dir && *dir ? fs::path(dir) : fs::path();
}

/// Moves the platform's output files (UART files, task traces, CAN traces) into the run's folder `dir` under their
/// own file names, so that runs into different folders (a sweep's) never share a file; the bus `rbs_bus` (the
/// residual bus's) gets `<bus>.log` there when the platform file gives it no trace. Two files that would meet in
/// `dir` are an error.
void into_run_folder(vp::platform_config& cfg, const fs::path& dir, const std::string& rbs_bus)
{
    std::map<fs::path, std::string> taken{{"vp_stats.json", "the statistics (stats_file)"}};
    const auto move = [&](fs::path& file, const std::string& what) {
        if (file.empty()) return;
        const auto [it, fresh] = taken.emplace(file.filename(), what);
        if (!fresh)
            throw error(cfg.source.string() + ": " + what + " and " + it->second + " would both be " +
                        (dir / file.filename()).string() + " in the run's folder: give them different file names");
        file = dir / file.filename();
    };
    for (auto& v : cfg.vecus) {
        move(v.uart.file, "vECU " + v.name + "'s UART file");
        move(v.trace_file, "vECU " + v.name + "'s trace_file");
        if (!v.trace_file.empty())
            taken.emplace(vp::trace_names_beside(v.trace_file).filename(), "vECU " + v.name + "'s trace names");
    }
    for (auto& b : cfg.can) {
        if (b.name == rbs_bus && b.trace.empty()) b.trace = b.name + ".log";
        move(b.trace, "CAN bus " + b.name + "'s trace");
    }
}

const char* state_name(vp::vecu_state s)
{
    switch (s) {
    case vp::vecu_state::running: return "running";
    case vp::vecu_state::exited: return "exited";
    case vp::vecu_state::faulted: return "faulted";
    case vp::vecu_state::killed: return "killed";
    }
    return "?";
}

class vp_tool final : public fip::tool {
public:
    vp_tool(vp::dbc::database db, fs::path dbc_file) : tool("vp"), declared_db_(std::move(db)), dbc_file_(std::move(dbc_file))
    {
        const vp::residual_bus probe(declared_db_);
        for (const auto& e : probe.endpoints()) {
            signals_.push_back({e.signal->name, e.input, fmi_type(*e.signal, declared_db_.source)});
            values_.push_back(e.signal->initial_value());
        }
    }

    void declare(fip::variables& v) override
    {
        v.bind("platform", p_.platform).parameter();
        v.bind("quantum", p_.quantum).parameter().unit("s");
        v.bind("threads", p_.threads).parameter();
        v.bind("strategy", p_.strategy).parameter();
        v.bind("dbc", p_.dbc).parameter();
        v.bind("can_bus", p_.can_bus).parameter();
        v.bind("stats_file", p_.stats_file).parameter();
        v.bind("can_trace", p_.can_trace).parameter();
        v.bind("calibration", p_.calibration).parameter();
        v.bind("can_replay", p_.can_replay).parameter();
        v.bind("load_period", p_.load_period).parameter().unit("s");
        for (std::size_t i = 0; i < load_slots; ++i) {
            v.bind(load_name(i, "mips"), load_[i].mips).local();
            v.bind(load_name(i, "idle"), load_[i].idle).local();
        }
        for (std::size_t i = 0; i < signals_.size(); ++i) {
            const auto& s = signals_[i];
            double& value = values_[i];
            fip::variable* var = nullptr;
            switch (s.type) {
            case fip::value_type::boolean:
                var = &v.bind_boolean(s.name, [&value] { return value != 0; }, [&value](bool b) { value = b ? 1 : 0; });
                break;
            case fip::value_type::integer:
                var = &v.bind_integer(s.name, [&value] { return static_cast<std::int32_t>(std::llround(value)); },
                                      [&value](std::int32_t n) { value = n; });
                break;
            default: var = &v.bind_real(s.name, [&value] { return value; }, [&value](double d) { value = d; });
            }
            if (s.input) var->input();
            else var->output();
        }
    }

    void instantiate(const fip::instance_info& info) override { resources_ = info.resource_dir; }

    void setup(sim_time start, std::optional<sim_time>) override { start_ = start; }

    void exit_initialization() override
    {
        if (p_.platform.empty())
            throw error("the parameter 'platform' is empty: give a platform JSON file (docs/vp-platform.md) or a "
                        "firmware .elf");
        const fs::path pf = resolve_input(p_.platform, resources_, "platform");
        vp::platform_config cfg = pf.extension() == ".json" ? vp::load_platform_config(pf) : vp::single_vecu_platform(pf);
        if (p_.quantum < 0) throw error("quantum " + std::to_string(p_.quantum) + " s must be >= 0 (0: the platform file's)");
        if (p_.quantum > 0) cfg.quantum = from_seconds(p_.quantum);
        if (p_.threads < 0) throw error("threads must be >= 0 (0: the platform file's)");
        if (p_.threads > 0) cfg.threads = static_cast<unsigned>(p_.threads);
        if (!p_.strategy.empty()) cfg.strategy = p_.strategy;
        vp::add_calibration(cfg, p_.calibration);
        for (auto& v : cfg.vecus) v.uart.console = false; // stdout is the tool's log file; UART files stay
        // The residual bus's CAN bus, found in the file (find_bus below reports a wrong name).
        vp::can_bus_config* rbs_bus = nullptr;
        for (auto& b : cfg.can)
            if (p_.can_bus.empty() ? &b == &cfg.can.front() : b.name == p_.can_bus) rbs_bus = &b;
        const fs::path folder = run_folder();
        if (!folder.empty()) into_run_folder(cfg, folder, rbs_bus ? rbs_bus->name : "");
        // can_trace: a file wins over the platform's and the run folder's trace; "none" turns it off.
        fs::path trace = rbs_bus ? rbs_bus->trace : (folder.empty() ? fs::path() : folder / "can0.log");
        if (p_.can_trace == "none") trace.clear();
        else if (!p_.can_trace.empty()) trace = p_.can_trace;
        if (rbs_bus) rbs_bus->trace = trace;
        stats_path_ = !p_.stats_file.empty() ? fs::path(p_.stats_file)
                      : folder.empty()          ? fs::path()
                                                : folder / "vp_stats.json";

        vp::dbc::database db = declared_db_;
        fs::path dbc_used = dbc_file_;
        if (!p_.dbc.empty()) {
            dbc_used = resolve_input(p_.dbc, resources_, "dbc");
            db = vp::dbc::load(dbc_used);
        }
        rbs_ = std::make_unique<vp::residual_bus>(std::move(db));
        index_.clear();
        for (const auto& s : signals_) {
            const auto i = rbs_->index_of(s.name);
            if (!i || rbs_->endpoints()[*i].input != s.input)
                throw error(dbc_used.string() + ": " + (i ? "signal '" + s.name + "' is sent by another node" :
                                                            "no signal '" + s.name + "'") +
                            " (the FMU was built from " + dbc_file_.filename().string() + ", where " + s.name + " is an " +
                            (s.input ? "input sent by RBS" : "output") + "; a replacement DBC must keep its signals)");
            index_.push_back(*i);
        }

        platform_ = std::make_unique<vp::platform>(cfg);
        own_bus_.reset();
        if (!p_.can_bus.empty()) {
            bus_ = &platform_->find_bus(p_.can_bus);
        } else if (!platform_->can_buses().empty()) {
            bus_ = platform_->can_buses().front();
        } else { // no CAN in the platform: the residual bus talks to nobody, but its frames are still traced
            own_bus_ = std::make_unique<vp::can_bus>("can0", 500'000);
            bus_ = own_bus_.get();
            if (!trace.empty()) own_bus_->trace_to(trace);
        }
        bus_->attach(*rbs_);
        player_.reset();
        if (!p_.can_replay.empty()) {
            const fs::path log = resolve_input(p_.can_replay, resources_, "can_replay");
            player_ = std::make_unique<vp::can_log_player>(vp::read_candump(log, bus_->name()), rbs_->sent_messages(),
                                                           *bus_, platform_->quantum());
            if (player_->total() == 0)
                throw error(log.string() + ": no frame of the residual bus's messages on " + bus_->name() + " to replay");
            rbs_->set_sending(false);
            bus_->attach(*player_);
            player_->release_before(sim_time{platform_->quantum()});
            log_info("replaying " + std::to_string(player_->total()) + " frames of " + log.string() + " on " +
                     bus_->name() + " instead of the residual bus's");
        }
        // The platform exchanges its buses before the boundary hooks (platform.h): the residual bus follows.
        platform_->on_quantum_boundary([this](sim_time b) {
            if (own_bus_) own_bus_->exchange(b);
            if (player_) player_->release_before(b + platform_->quantum());
            rbs_->deliver(b);
            // The frames due at the step's end carry the next step's inputs (sent in step()).
            if (b < step_end_) rbs_->send_due(b);
        });
        publish();
        if (p_.load_period < 0) throw error("load_period " + std::to_string(p_.load_period) + " s must be >= 0 (0: never)");
        for (auto& l : load_) l = load_slot{};
        load_wall_ = std::chrono::steady_clock::now();
        sample_load(true);
        std::string what = "platform " + pf.string() + ": " + std::to_string(cfg.vecus.size()) + " vECU(s), quantum " +
                           std::to_string(to_seconds(cfg.quantum) * 1e6) + " us, " + platform_->strategy().name() + ", " +
                           std::to_string(platform_->strategy().threads()) + " thread(s); residual bus on " + bus_->name() +
                           ", DBC " + dbc_used.string();
        if (!folder.empty()) what += "; outputs into " + folder.string();
        log_info(what);
    }

    void step(sim_time t, sim_duration h) override
    {
        if (!platform_) throw error("step before initialisation");
        const sim_time now = sim_time{t - start_};
        const sim_time end = now + h;
        for (std::size_t i = 0; i < signals_.size(); ++i)
            if (signals_[i].input) rbs_->set(index_[i], values_[i]);
        step_end_ = end;
        rbs_->send_due(now);
        platform_->run_until(end);
        for (auto* v : platform_->vecus())
            if (v->state() == vp::vecu_state::faulted) throw error(v->fault_message());
        if (platform_->time() < end && !stopped_reported_) {
            stopped_reported_ = true;
            log_warning("every vECU has stopped at t = " + std::to_string(to_seconds(platform_->time())) +
                        " s; the outputs keep their last values");
        }
        rbs_->deliver(end);
        publish();
        if (p_.load_period > 0) sample_load(false);
    }

    void terminate() override
    {
        if (!platform_) return;
        platform_->finish();
        bus_->flush();
        const json stats = statistics();
        for (const auto& v : stats["vecus"])
            log_info("vECU " + v["name"].get<std::string>() + ": " + v["state"].get<std::string>() + ", " +
                     std::to_string(v["instructions"].get<std::uint64_t>()) + " instructions, " +
                     std::to_string(v["mips"].get<double>()) + " MIPS, idle " +
                     std::to_string(100 * v["idle_share"].get<double>()) + " %");
        const auto& c = stats["can"];
        log_info("CAN " + c["bus"].get<std::string>() + ": " + std::to_string(c["frames"].get<std::uint64_t>()) +
                 " frames, load " + std::to_string(100 * c["load"].get<double>()) + " %, residual bus sent " +
                 std::to_string(c["rbs"]["frames_sent"].get<std::uint64_t>()) + " received " +
                 std::to_string(c["rbs"]["frames_received"].get<std::uint64_t>()) + " overruns " +
                 std::to_string(c["rbs"]["overruns"].get<std::uint64_t>()));
        if (!stats_path_.empty()) {
            std::ofstream f(stats_path_);
            if (!f) throw error("cannot write the stats_file " + stats_path_.string());
            f << stats.dump(2) << "\n";
        }
    }

private:
    struct signal_info {
        std::string name;
        bool input;
        fip::value_type type;
    };

    /// The live load variables: per vECU the instructions per wall second and the idle share of the simulated cycles
    /// since the last sample, once at least load_period of wall time has passed (a clock read per step otherwise).
    void sample_load(bool first)
    {
        const auto now = std::chrono::steady_clock::now();
        const double wall = std::chrono::duration<double>(now - load_wall_).count();
        if (!first && wall < p_.load_period) return;
        const auto& vecus = platform_->vecus();
        for (std::size_t i = 0; i < load_slots && i < vecus.size(); ++i) {
            const auto s = vecus[i]->stats();
            load_slot& l = load_[i];
            if (!first) {
                const auto cycles = s.cycles - l.cycles;
                l.mips = static_cast<double>(s.instructions - l.instructions) / wall / 1e6;
                l.idle = cycles ? static_cast<double>(s.idle_cycles - l.idle_cycles) / static_cast<double>(cycles) : 1.0;
            }
            l.instructions = s.instructions;
            l.cycles = s.cycles;
            l.idle_cycles = s.idle_cycles;
        }
        load_wall_ = now;
    }

    void publish()
    {
        for (std::size_t i = 0; i < signals_.size(); ++i)
            if (!signals_[i].input) values_[i] = rbs_->get(index_[i]);
    }

    json statistics() const
    {
        json js;
        const auto elapsed = platform_->time().time_since_epoch();
        js["simulated_s"] = to_seconds(elapsed);
        js["wall_s"] = platform_->wall_seconds();
        js["quantum_s"] = to_seconds(platform_->quantum());
        js["strategy"] = platform_->strategy().name();
        js["threads"] = platform_->strategy().threads();
        js["quanta"] = platform_->quanta();
        js["libunicorn"] = {{"version", vp::libunicorn_version()}, {"library", vp::libunicorn_library()}};
        js["vecus"] = json::array();
        const double wall = std::max(platform_->wall_seconds(), 1e-9);
        for (auto* v : platform_->vecus()) {
            const auto s = v->stats();
            json jv;
            jv["name"] = v->name();
            jv["state"] = state_name(v->state());
            jv["exit_code"] = v->exit_code();
            jv["instructions"] = s.instructions;
            jv["cycles"] = s.cycles;
            jv["idle_share"] = s.cycles ? static_cast<double>(s.idle_cycles) / static_cast<double>(s.cycles) : 0.0;
            jv["mips"] = static_cast<double>(s.instructions) / wall / 1e6;
            jv["interrupts"] = s.interrupts;
            jv["translation_buffer_bytes"] = v->core().translation_buffer();
            if (v->state() == vp::vecu_state::faulted) jv["fault"] = v->fault_message();
            js["vecus"].push_back(jv);
        }
        const auto& bs = bus_->stats();
        const auto& rs = rbs_->stats();
        js["can"] = {{"bus", bus_->name()},
                     {"bitrate", bus_->bitrate()},
                     {"frames", bs.frames},
                     {"bits", bs.bits},
                     {"arbitration_losses", bs.arbitration_losses},
                     {"load", elapsed.count() > 0 ? bus_->load(elapsed) : 0.0},
                     {"rbs",
                      {{"frames_queued", rs.frames_queued},
                       {"frames_sent", rs.frames_sent},
                       {"frames_received", rs.frames_received},
                       {"frames_ignored", rs.frames_ignored},
                       {"overruns", rs.overruns}}}};
        return js;
    }

    vp::dbc::database declared_db_;
    fs::path dbc_file_;
    std::vector<signal_info> signals_;
    std::vector<double> values_;     // per signal, what the FMI side sees
    std::vector<std::size_t> index_; // per signal, its endpoint in rbs_
    parameters p_;
    fs::path resources_;
    fs::path stats_path_; // stats_file, else vp_stats.json in the run's folder, else none
    std::unique_ptr<vp::can_log_player> player_; // can_replay
    sim_time start_{};
    sim_time step_end_{};
    bool stopped_reported_ = false;
    /// A vECU's load variables and the counters of the last sample.
    struct load_slot {
        double mips = -1, idle = -1;
        std::uint64_t instructions = 0, cycles = 0, idle_cycles = 0;
    };
    std::array<load_slot, load_slots> load_{};
    std::chrono::steady_clock::time_point load_wall_{};
    std::unique_ptr<vp::residual_bus> rbs_;
    std::unique_ptr<vp::platform> platform_;
    std::unique_ptr<vp::can_bus> own_bus_;
    vp::can_bus* bus_ = nullptr;
};

} // namespace

#ifdef ADAS_FIP_MODULE
namespace {
/// The in-process VP takes the arguments of the executable's FMU command line: --dbc FILE.
std::unique_ptr<fip::tool> make_vp_tool(const std::vector<std::string>& args)
{
    std::string dbc_file = ADAS_DEFAULT_DBC;
    for (std::size_t k = 0; k < args.size(); ++k) {
        if (args[k] == "--dbc" && k + 1 < args.size()) dbc_file = args[++k];
        else throw error("unknown argument '" + args[k] + "' (the in-process VP takes --dbc FILE)");
    }
    return std::make_unique<vp_tool>(vp::dbc::load(dbc_file), dbc_file);
}
} // namespace
#endif
// SystemC holds one simulation context per process: one in-process VP at a time.
ADAS_FIP_MODULE_ENTRY("vp", make_vp_tool, 1)

int main(int argc, char** argv)
{
    fip::serve_options serve;
    try {
        serve = fip::extract_serve_options(argc, argv);
    } catch (const std::exception& e) {
        std::cerr << "adas-vp-tool: " << e.what() << '\n';
        return 2;
    }
    CLI::App app{"adas-vp-tool — the virtual platform as a FIP tool (vp.fmu); its variables are a DBC's signals"};
    std::string dbc_file = ADAS_DEFAULT_DBC, variables_of, out;
    app.add_option("--dbc", dbc_file, "DBC whose signals are the tool's FMI variables (default: " ADAS_DEFAULT_DBC ")");
    app.add_option("--variables", variables_of, "Print the FMU variable list (fip-package JSON) of this DBC and exit");
    app.add_option("-o,--out", out, "With --variables: write the list to this file instead of stdout");
    app.name(serve.program);
    if (serve.help) {
        std::cout << app.help() << "\n";
    } else {
        try {
            app.parse(argc, argv);
        } catch (const CLI::ParseError& e) {
            app.exit(e);
            return 2; // bad usage, as for the --fip options
        }
    }
    try {
        if (!variables_of.empty()) {
            const std::string text = variable_list(vp::dbc::load(variables_of)).dump(2) + "\n";
            if (out.empty()) {
                std::cout << text;
            } else {
                std::ofstream f(out);
                if (!f) throw error("cannot write " + out);
                f << text;
            }
            return 0;
        }
        vp_tool tool(vp::dbc::load(dbc_file), dbc_file);
        return fip::serve(tool, serve);
    } catch (const std::exception& e) {
        std::cerr << "adas-vp-tool: " << e.what() << '\n';
        return 1;
    }
}
