#include "sweep.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "adas/core/error.h"
#include "adas/core/time.h"
#include "adas/ssp/system_structure.h"
#include "child_process.h"
#include "job_runner.h"
#include "validators.h"

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

namespace adas::cli {
namespace {

/// One value of one list: its label in the summary, its part of the run name and what it sets.
struct axis_value {
    std::string label;
    std::string tag;                 ///< part of the run name; empty: none (--sc: the scenario's own name says it)
    std::vector<std::string> params; ///< component.variable=value
    fs::path scenario;               ///< --sc: the sibling scenario; empty: the swept one
};

/// One list of the sweep: its summary column and its values.
struct axis {
    std::string column;
    std::vector<axis_value> values;
};

/// One run of the sweep.
struct run_plan {
    std::size_t index = 0;
    std::string name;
    fs::path scenario;
    ojson values = ojson::object(); ///< column → label
    std::vector<std::string> argv;  ///< the adas-cosim run command
    fs::path dir;
};

/// A named weather: what it sets on the vehicle (docs/vehicle.md, Weather).
struct named_weather {
    const char* name;
    double precipitation; ///< mm/h
    double friction;      ///< surface_friction, relative to dry asphalt
};
constexpr named_weather weathers[] = {
    {"dry", 0, 1}, {"drizzle", 1, 1}, {"rain", 10, 1}, {"heavy_rain", 50, 1}, {"snow", 1, 0.3}, {"ice", 0, 0.1},
};

/// The files a run leaves that the summary reads; removed before a run so that nothing stale is merged.
constexpr const char* run_files[] = {"exit_code", "summary.json", "results.csv", "run.log", "vp_stats.json"};

std::vector<std::string> split(const std::string& s, char sep)
{
    std::vector<std::string> out;
    std::string cur;
    std::stringstream ss(s);
    while (std::getline(ss, cur, sep)) out.push_back(cur);
    if (!s.empty() && s.back() == sep) out.emplace_back();
    return out;
}

std::string lower(std::string s)
{
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

/// `s` with every character that does not belong in a directory name replaced by '_'.
std::string sanitize(const std::string& s)
{
    std::string r = s;
    for (auto& c : r)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '+' && c != '-') c = '_';
    return r;
}

std::string number(double v, const char* fmt = "%.6g")
{
    char buf[64];
    std::snprintf(buf, sizeof buf, fmt, v);
    return buf;
}

std::optional<double> parse_double(const std::string& s)
{
    if (s.empty()) return std::nullopt;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s.c_str(), &end);
    if (errno || end != s.c_str() + s.size()) return std::nullopt;
    return v;
}

/// The system configurations a scenario comes in: the model in the loop (adas) and the paper's SCA–SCD.
const std::set<std::string> configurations{"adas", "sca", "scb", "scc", "scd"};

/// The sibling of `scenario` for system configuration `sc`: city_scd.ssd → city_sca.ssd (or city_adas.ssd) in the
/// same folder. `sc` is a configuration's name or the letter of an SC (a … d).
fs::path sibling(const fs::path& scenario, const std::string& sc)
{
    const std::string stem = scenario.stem().string();
    const auto pos = stem.rfind('_');
    if (pos == std::string::npos || !configurations.count(stem.substr(pos + 1)))
        throw error("--sc " + sc + ": " + scenario.string() + " is not named <base>_<sc>.ssd (e.g. city_scd.ssd), so it "
                    "has no SC siblings; sweep one of the _adas, _sca … _scd scenarios");
    std::string want = lower(sc);
    if (want.size() == 1 && want >= "a" && want <= "d") want = "sc" + want;
    if (!configurations.count(want))
        throw error("--sc " + sc + ": not a system configuration (use adas, sca, scb, scc or scd)");
    const std::string base = stem.substr(0, pos);
    const fs::path p = scenario.parent_path() / (base + "_" + want + scenario.extension().string());
    if (!fs::exists(p)) {
        std::string have;
        for (const auto& c : configurations)
            if (fs::exists(scenario.parent_path() / (base + "_" + c + scenario.extension().string())))
                have += (have.empty() ? "" : ", ") + c;
        throw error("--sc " + sc + ": there is no " + p.string() + " beside " + scenario.filename().string() +
                    " (configurations present: " + (have.empty() ? "none" : have) + ")");
    }
    return p;
}

/// Each system's components, loaded once: the shortcuts check that what they set exists.
struct scenario_set {
    std::vector<adas::ssp::system_structure> systems;
    bool all_have(const std::string& component) const
    {
        return std::all_of(systems.begin(), systems.end(), [&](const auto& s) { return s.find(component) != nullptr; });
    }
    void require(const std::string& component, const std::string& option) const
    {
        for (const auto& s : systems)
            if (!s.find(component))
                throw error(option + " sets " + component + ".*, but " + s.file.string() + " has no component '" +
                            component + "'; vary a component it has with --vary COMPONENT.PARAMETER=…");
    }
};

std::vector<axis> build_axes(const sweep_args& a, const fs::path& scenario, scenario_set& set)
{
    std::vector<axis> axes;
    if (!a.sc.empty()) {
        axis ax{"sc", {}};
        for (const auto& sc : a.sc) {
            const auto p = sibling(scenario, sc);
            ax.values.push_back({lower(sc), "", {}, p});
            set.systems.push_back(adas::ssp::load_system_structure(p));
        }
        axes.push_back(std::move(ax));
    } else {
        set.systems.push_back(adas::ssp::load_system_structure(scenario));
    }
    if (!a.seeds.empty()) {
        std::vector<std::string> targets;
        for (const char* c : {"traffic", "driver"})
            if (set.all_have(c)) targets.emplace_back(c);
        if (targets.empty())
            throw error("--seeds sets traffic.seed and driver.seed, but " + scenario.string() +
                        " has neither component; use --vary COMPONENT.seed=…");
        axis ax{"seed", {}};
        for (const auto& s : a.seeds) {
            char* end = nullptr;
            (void)std::strtoll(s.c_str(), &end, 10);
            if (s.empty() || *end) throw error("--seeds: '" + s + "' is not an integer seed");
            axis_value v{s, "seed" + s, {}, {}};
            for (const auto& t : targets) v.params.push_back(t + ".seed=" + s);
            ax.values.push_back(std::move(v));
        }
        axes.push_back(std::move(ax));
    }
    if (!a.weather.empty()) {
        set.require("vehicle", "--weather");
        axis ax{"weather", {}};
        for (const auto& w : a.weather) {
            const auto it = std::find_if(std::begin(weathers), std::end(weathers),
                                         [&](const auto& n) { return lower(w) == n.name; });
            double p = 0, f = 1;
            std::string tag;
            if (it != std::end(weathers)) {
                p = it->precipitation;
                f = it->friction;
                tag = it->name;
            } else if (auto v = parse_double(w); v && *v >= 0) {
                p = *v;
                tag = "rain" + w;
            } else {
                std::string names;
                for (const auto& n : weathers) names += std::string(names.empty() ? "" : ", ") + n.name;
                throw error("--weather: '" + w + "' is neither a named weather (" + names +
                            ") nor a precipitation in mm/h (a number ≥ 0)");
            }
            ax.values.push_back({w, tag, {"vehicle.precipitation=" + number(p), "vehicle.surface_friction=" + number(f)}, {}});
        }
        axes.push_back(std::move(ax));
    }
    if (!a.quantum.empty()) {
        set.require("vp", "--quantum");
        axis ax{"quantum", {}};
        for (const auto& q : a.quantum) {
            const auto d = adas::parse_duration(q);
            if (d.count() <= 0) throw error("--quantum: '" + q + "' must be a positive duration such as 100us or 1ms");
            ax.values.push_back({q, "q" + sanitize(q), {"vp.quantum=" + number(adas::to_seconds(d), "%.9g")}, {}});
        }
        axes.push_back(std::move(ax));
    }
    for (const auto& v : a.vary) {
        const auto eq = v.find('=');
        const auto dot = v.find('.');
        if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 || dot + 1 == eq)
            throw error("--vary '" + v + "': expected COMPONENT.PARAMETER=VALUE1,VALUE2,… (e.g. traffic.seed=1,2,3)");
        const std::string key = v.substr(0, eq);
        const std::string comp = key.substr(0, dot);
        set.require(comp, "--vary " + key);
        axis ax{key, {}};
        // The run name says parameter and value: k2, seed7; x0_1 where the name ends in a digit.
        std::string prefix = key.substr(dot + 1);
        if (std::isdigit(static_cast<unsigned char>(prefix.back()))) prefix += "_";
        for (const auto& value : split(v.substr(eq + 1), ',')) {
            if (value.empty()) throw error("--vary '" + v + "': an empty value in the list");
            ax.values.push_back({value, prefix + sanitize(value), {key + "=" + value}, {}});
        }
        axes.push_back(std::move(ax));
    }
    if (axes.empty())
        throw error("nothing to sweep: give at least one list (--vary COMPONENT.PARAMETER=A,B, --seeds, --weather, --sc, "
                    "--quantum)");
    // Two lists setting the same parameter would make a run's value depend on the order.
    std::map<std::string, std::string> owner;
    for (const auto& ax : axes) {
        for (const auto& p : ax.values.front().params) {
            const auto k = p.substr(0, p.find('='));
            auto [it, fresh] = owner.emplace(k, ax.column);
            if (!fresh) throw error(k + " is set by two lists (" + it->second + " and " + ax.column + "); keep one");
        }
        std::set<std::string> seen;
        for (const auto& v : ax.values)
            if (!seen.insert(v.label).second) throw error(ax.column + ": the value " + v.label + " is listed twice");
    }
    return axes;
}

std::vector<run_plan> plan_runs(const sweep_args& a, const fs::path& scenario, const fs::path& out)
{
    scenario_set set;
    const auto axes = build_axes(a, scenario, set);
    const auto exe = self_executable();
    std::vector<run_plan> runs;
    std::vector<std::size_t> at(axes.size(), 0);
    std::set<std::string> names;
    for (;;) {
        run_plan r;
        r.index = runs.size();
        r.scenario = scenario;
        std::vector<std::string> params = a.params;
        for (std::size_t i = 0; i < axes.size(); ++i) {
            const auto& v = axes[i].values[at[i]];
            if (!v.scenario.empty()) r.scenario = v.scenario;
            r.values[axes[i].column] = v.label;
            params.insert(params.end(), v.params.begin(), v.params.end());
        }
        r.name = r.scenario.stem().string();
        for (std::size_t i = 0; i < axes.size(); ++i)
            if (const auto& t = axes[i].values[at[i]].tag; !t.empty()) r.name += "-" + t;
        if (!names.insert(r.name).second)
            throw error("two runs would both be named " + r.name + " (values that differ only in characters a directory "
                        "name cannot have); make the values distinct");
        r.dir = out / r.name;
        r.argv = {exe.string(), "run", r.scenario.string(), "--out", r.dir.string(), "-q"};
        if (!a.stop.empty()) r.argv.insert(r.argv.end(), {"--stop", a.stop});
        if (!a.step.empty()) r.argv.insert(r.argv.end(), {"--step", a.step});
        for (const auto& p : params) r.argv.insert(r.argv.end(), {"--param", p});
        runs.push_back(std::move(r));
        // Odometer: the last list varies fastest.
        std::size_t i = axes.size();
        while (i > 0 && ++at[i - 1] == axes[i - 1].values.size()) at[--i] = 0;
        if (i == 0) break;
    }
    return runs;
}

/// What the summary knows about a run: sweep.json (written before it starts), exit_code (after it ended).
ojson run_record(const run_plan& r)
{
    ojson j;
    j["sweep_index"] = r.index;
    j["name"] = r.name;
    j["scenario"] = r.scenario.string();
    j["values"] = r.values;
    j["command"] = command_line(r.argv);
    return j;
}

// ---- the summary ------------------------------------------------------------------------------------------

/// One row of the summary.
struct run_row {
    std::string name;
    std::optional<long long> index;
    ojson values = ojson::object();
    std::string status;
    std::map<std::string, std::string> cells; ///< the fixed and metric columns
    std::string error;
};

/// Columns after the varied values; the metric ones appear only when some run has them.
const std::vector<std::string> fixed_columns{"status", "exit_code", "steps", "simulated_s", "wall_s", "real_time_factor"};
const std::vector<std::string> metric_columns{"final_speed_mps", "mean_speed_mps", "min_leader_gap_m",
                                              "max_abs_lane_offset_m", "collisions", "teleports", "vp_mips", "can_load"};

/// Metrics of the ego from results.csv: speed (vehicle.speed), leader gap (traffic.leader_gap, -1 = none) and the
/// lateral offset from the lane centre ((lane_d_left − lane_d_right) / 2 while both lines are seen).
void csv_metrics(const fs::path& file, std::map<std::string, std::string>& cells)
{
    std::ifstream in(file);
    std::string line;
    if (!std::getline(in, line)) return;
    const auto head = split(line, ',');
    auto col = [&](const char* n) -> long {
        auto it = std::find(head.begin(), head.end(), n);
        return it == head.end() ? -1 : static_cast<long>(it - head.begin());
    };
    const long speed = col("vehicle.speed"), gap = col("traffic.leader_gap"), left = col("vehicle.lane_d_left"),
               right = col("vehicle.lane_d_right");
    if (speed < 0 && gap < 0 && (left < 0 || right < 0)) return;
    double sum = 0, last = 0, min_gap = 1e300, max_off = -1;
    std::size_t n = 0;
    std::vector<const char*> cell;
    while (std::getline(in, line)) {
        cell.clear();
        cell.push_back(line.c_str());
        for (std::size_t i = 0; i < line.size(); ++i)
            if (line[i] == ',') cell.push_back(line.c_str() + i + 1);
        auto at = [&](long c) { return c >= 0 && static_cast<std::size_t>(c) < cell.size() ? std::strtod(cell[c], nullptr) : 0.0; };
        if (speed >= 0) {
            last = at(speed);
            sum += last;
            ++n;
        }
        if (gap >= 0 && at(gap) >= 0) min_gap = std::min(min_gap, at(gap));
        if (left >= 0 && right >= 0 && at(left) >= 0 && at(right) >= 0)
            max_off = std::max(max_off, std::abs(at(left) - at(right)) / 2);
    }
    if (n) {
        cells["final_speed_mps"] = number(last, "%.4g");
        cells["mean_speed_mps"] = number(sum / static_cast<double>(n), "%.4g");
    }
    if (min_gap < 1e300) cells["min_leader_gap_m"] = number(min_gap, "%.4g");
    if (max_off >= 0) cells["max_abs_lane_offset_m"] = number(max_off, "%.4g");
}

bool is_run_dir(const fs::path& d)
{
    return fs::is_directory(d) &&
           (fs::exists(d / "sweep.json") || fs::exists(d / "summary.json") || fs::exists(d / "exit_code"));
}

run_row load_run(const fs::path& dir)
{
    run_row r;
    r.name = dir.filename().string();
    if (std::ifstream in(dir / "sweep.json"); in) {
        try {
            const auto j = ojson::parse(in);
            if (j.contains("sweep_index")) r.index = j["sweep_index"].get<long long>();
            if (j.contains("values")) r.values = j["values"];
        } catch (const std::exception& e) {
            r.error = "unreadable sweep.json: " + std::string(e.what());
        }
    }
    std::optional<int> code;
    if (std::ifstream in(dir / "exit_code"); in) {
        int c;
        if (in >> c) code = c;
    }
    nlohmann::json s;
    if (std::ifstream in(dir / "summary.json"); in) {
        try {
            s = nlohmann::json::parse(in);
        } catch (const std::exception&) {
        }
    }
    if (code) r.cells["exit_code"] = std::to_string(*code);
    if (code) r.status = *code == 0 ? "ok" : (*code == 130 || *code == 128 + SIGTERM || *code == 128 + SIGKILL) ? "cancelled" : "failed";
    else if (s.is_object()) r.status = s.value("status", "") == "ok" ? "ok" : "failed";
    else r.status = "not run";
    if (s.is_object()) {
        if (s.contains("steps")) r.cells["steps"] = std::to_string(s["steps"].get<long long>());
        if (s.contains("simulated_s")) r.cells["simulated_s"] = number(s["simulated_s"].get<double>());
        if (s.contains("wall_s")) r.cells["wall_s"] = number(s["wall_s"].get<double>(), "%.4g");
        if (s.contains("real_time_factor")) r.cells["real_time_factor"] = number(s["real_time_factor"].get<double>(), "%.4g");
        if (s.contains("final_values")) {
            const auto& f = s["final_values"];
            for (const char* k : {"collisions", "teleports"})
                if (auto it = f.find(std::string("traffic.") + k); it != f.end() && it->is_number())
                    r.cells[k] = std::to_string(it->get<long long>());
        }
        if (s.value("status", "") == "error") r.error = s.value("error", "");
    }
    csv_metrics(dir / "results.csv", r.cells);
    if (std::ifstream in(dir / "vp_stats.json"); in) {
        try {
            const auto v = nlohmann::json::parse(in);
            double mips = 0;
            for (const auto& e : v.value("vecus", nlohmann::json::array())) mips += e.value("mips", 0.0);
            r.cells["vp_mips"] = number(mips, "%.4g");
            if (v.contains("can") && v["can"].contains("load")) r.cells["can_load"] = number(v["can"]["load"].get<double>(), "%.3g");
        } catch (const std::exception&) {
        }
    }
    if (r.status != "ok" && r.error.empty()) {
        r.error = last_line(dir / "run.log");
        const std::string prefix = "adas-cosim: error: ";
        if (r.error.rfind(prefix, 0) == 0) r.error.erase(0, prefix.size());
    }
    if (r.error.size() > 200) r.error = r.error.substr(0, 197) + "...";
    return r;
}

std::string csv_cell(const std::string& s)
{
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
    return q + "\"";
}

std::string md_cell(std::string s)
{
    std::string r;
    for (char c : s) r += c == '|' ? std::string("\\|") : std::string(1, c == '\n' ? ' ' : c);
    return r;
}

struct summary_counts {
    std::size_t ok = 0, failed = 0, other = 0;
};

/// Writes dir/summary.csv and dir/summary.md from the run directories `runs` (all of dir's when empty).
summary_counts write_summary(const fs::path& dir, std::vector<fs::path> runs)
{
    if (runs.empty()) {
        std::error_code ec;
        for (const auto& e : fs::directory_iterator(dir, ec))
            if (is_run_dir(e.path())) runs.push_back(e.path());
        if (ec) throw error("cannot read " + dir.string() + ": " + ec.message());
    }
    if (runs.empty())
        throw error("no run directories in " + dir.string() +
                    " (a run directory holds summary.json, sweep.json or exit_code); give the sweep's --out directory");
    std::vector<run_row> rows;
    for (const auto& r : runs) rows.push_back(load_run(r));
    std::sort(rows.begin(), rows.end(), [](const run_row& a, const run_row& b) {
        if (a.index.has_value() != b.index.has_value()) return a.index.has_value();
        if (a.index && *a.index != *b.index) return *a.index < *b.index;
        return a.name < b.name;
    });
    std::vector<std::string> value_cols;
    for (const auto& r : rows)
        for (const auto& [k, v] : r.values.items())
            if (std::find(value_cols.begin(), value_cols.end(), k) == value_cols.end()) value_cols.push_back(k);
    std::vector<std::string> cols{"run"};
    cols.insert(cols.end(), value_cols.begin(), value_cols.end());
    cols.insert(cols.end(), fixed_columns.begin(), fixed_columns.end());
    for (const auto& m : metric_columns)
        if (std::any_of(rows.begin(), rows.end(), [&](const run_row& r) { return r.cells.count(m); })) cols.push_back(m);
    cols.push_back("error");

    summary_counts n;
    std::string csv, md;
    for (std::size_t i = 0; i < cols.size(); ++i) csv += (i ? "," : "") + cols[i];
    csv += "\n";
    md += "|";
    for (const auto& c : cols) md += " " + c + " |";
    md += "\n|";
    for (std::size_t i = 0; i < cols.size(); ++i) md += "---|";
    md += "\n";
    for (const auto& r : rows) {
        (r.status == "ok" ? n.ok : r.status == "failed" ? n.failed : n.other)++;
        std::vector<std::string> cells;
        for (const auto& c : cols) {
            if (c == "run") cells.push_back(r.name);
            else if (c == "status") cells.push_back(r.status);
            else if (c == "error") cells.push_back(r.error);
            else if (std::find(value_cols.begin(), value_cols.end(), c) != value_cols.end())
                cells.push_back(r.values.contains(c) ? r.values[c].get<std::string>() : "");
            else cells.push_back(r.cells.count(c) ? r.cells.at(c) : "");
        }
        md += "|";
        for (std::size_t i = 0; i < cells.size(); ++i) {
            csv += (i ? "," : "") + csv_cell(cells[i]);
            md += " " + md_cell(cells[i]) + " |";
        }
        csv += "\n";
        md += "\n";
    }
    std::string head = "# Sweep " + fs::absolute(dir).lexically_normal().filename().string() + "\n\n" +
                       std::to_string(rows.size()) + " runs: " + std::to_string(n.ok) + " ok, " +
                       std::to_string(n.failed) + " failed" +
                       (n.other ? ", " + std::to_string(n.other) + " cancelled or not run" : std::string()) +
                       ". Times in seconds; real_time_factor = wall / simulated time (< 1 faster than real time).\n\n";
    write_text_file(dir / "summary.csv", csv);
    write_text_file(dir / "summary.md", head + md);
    return n;
}

// ---- running ----------------------------------------------------------------------------------------------

void prepare_dir(const run_plan& r)
{
    std::error_code ec;
    fs::create_directories(r.dir, ec);
    if (ec) throw error("cannot create " + r.dir.string() + ": " + ec.message());
    for (const char* f : run_files) fs::remove(r.dir / f, ec);
    write_text_file(r.dir / "sweep.json", run_record(r).dump(2) + "\n");
}

/// Runs `runs` `jobs` at a time (run_jobs: a signal ends the running ones). Returns the directories of the runs that
/// were started and whether it was interrupted.
std::pair<std::vector<fs::path>, bool> run_all(const std::vector<run_plan>& runs, unsigned jobs)
{
    std::size_t done = 0;
    const auto total = std::to_string(runs.size());
    const auto outcome = run_jobs(
        runs.size(), jobs,
        [&](std::size_t i) {
            prepare_dir(runs[i]);
            return job{runs[i].argv, runs[i].dir / "run.log"};
        },
        [&](std::size_t i, int exit_code, double wall) {
            const auto& r = runs[i];
            write_text_file(r.dir / "exit_code", std::to_string(exit_code) + "\n");
            const auto row = load_run(r.dir);
            std::cout << "[" << ++done << "/" << total << "] " << r.name << "  " << row.status << "  "
                      << number(wall, "%.2f") << " s" << (row.error.empty() ? "" : "  " + row.error) << std::endl;
        },
        "adas-cosim sweep");
    std::vector<fs::path> started;
    for (auto i : outcome.started) started.push_back(runs[i].dir);
    return {started, outcome.cancelled};
}

/// One line of the GNU parallel job list: self-contained, so that it also runs on another host that sees the same paths.
std::string job_line(const run_plan& r, const fs::path& cwd)
{
    const auto d = shell_quote(r.dir.string());
    std::string rm = "rm -f";
    for (const char* f : run_files) rm += " " + shell_quote((r.dir / f).string());
    return "mkdir -p " + d + " && cd " + shell_quote(cwd.string()) + " && " + rm + " && printf '%s\\n' " +
           shell_quote(run_record(r).dump()) + " > " + shell_quote((r.dir / "sweep.json").string()) + " && " +
           command_line(r.argv) + " > " + shell_quote((r.dir / "run.log").string()) + " 2>&1; rc=$?; echo $rc > " +
           shell_quote((r.dir / "exit_code").string()) + "; exit $rc";
}

} // namespace

CLI::App* add_sweep_command(CLI::App& app, sweep_args& a)
{
    auto* s = app.add_subcommand("sweep", "Run a scenario over the Cartesian product of parameter lists, N at a time, "
                                          "each run in OUT/<run name>, with OUT/summary.csv and summary.md");
    s->add_option("scenario", a.scenario, "System structure description (.ssd) to sweep")->check(CLI::ExistingFile);
    s->add_option("--vary", a.vary, "COMPONENT.PARAMETER=V1,V2,… one list of start values (repeatable)");
    s->add_option("--seeds", a.seeds, "Seeds: traffic.seed, and driver.seed when there is a driver (1,2,3)")->delimiter(',');
    s->add_option("--weather", a.weather, "Weathers: dry, drizzle, rain, heavy_rain, snow, ice or a precipitation in "
                                          "mm/h (sets vehicle.precipitation and vehicle.surface_friction)")->delimiter(',');
    s->add_option("--sc", a.sc, "System configurations: the scenario's siblings <base>_<sc>.ssd (sca,scd)")->delimiter(',');
    s->add_option("--quantum", a.quantum, "VP quantum values: vp.quantum (100us,1ms)")->delimiter(',');
    s->add_option("--stop", a.stop, "Stop time in seconds for every run");
    s->add_option("--step", a.step, "Base step for every run, e.g. 2ms");
    s->add_option("--param", a.params, "Start value component.variable=value for every run (repeatable)");
    s->add_option("-j,--jobs", a.jobs, "Runs at a time")->check(whole_at_least(1));
    s->add_option("--out", a.out, "Sweep directory (default: results/sweep-<scenario>)");
    s->add_option("--emit-jobs", a.emit_jobs, "Write the runs as a job list for GNU parallel (one shell command a line) "
                                              "instead of running them");
    s->add_option("--summarize", a.summarize, "Only merge the run directories in this directory into summary.csv/.md")
        ->check(CLI::ExistingDirectory);
    s->add_flag("--dry-run", a.dry_run, "Print the runs and their commands, run nothing");
    return s;
}

int sweep_command(const sweep_args& a)
{
    if (!a.summarize.empty()) {
        if (!a.scenario.empty()) throw error("--summarize DIR merges existing run directories; give no scenario with it");
        const auto n = write_summary(a.summarize, {});
        std::cout << "adas-cosim sweep: " << n.ok + n.failed + n.other << " runs (" << n.ok << " ok, " << n.failed
                  << " failed) in " << (fs::path(a.summarize) / "summary.csv").string() << ", summary.md\n";
        return n.failed || n.other ? 1 : 0;
    }
    if (a.scenario.empty()) throw error("sweep needs a scenario (.ssd), or --summarize DIR; see adas-cosim sweep --help");
    const fs::path scenario = fs::absolute(a.scenario).lexically_normal();
    const fs::path out = fs::absolute(a.out.empty() ? fs::path("results") / ("sweep-" + scenario.stem().string())
                                                    : fs::path(a.out)).lexically_normal();
    const auto runs = plan_runs(a, scenario, out);

    if (a.dry_run) {
        std::cout << runs.size() << " runs into " << out.string() << ":\n";
        for (const auto& r : runs) std::cout << "  " << r.name << "\n      " << command_line(r.argv) << "\n";
        return 0;
    }
    if (!a.emit_jobs.empty()) {
        const auto cwd = fs::current_path();
        std::string text;
        for (const auto& r : runs) text += job_line(r, cwd) + "\n";
        write_text_file(a.emit_jobs, text);
        std::cout << runs.size() << " jobs written to " << a.emit_jobs << " (one shell command a line, each writing "
                  << "its own directory under " << out.string() << "). Run them with GNU parallel, here or on hosts "
                  << "that see the same paths:\n"
                  << "  parallel --jobs " << a.jobs << " :::: " << shell_quote(a.emit_jobs) << "\n"
                  << "  parallel --jobs " << a.jobs << " --sshlogin HOST1,HOST2,: :::: " << shell_quote(a.emit_jobs) << "\n"
                  << "then merge the run directories into summary.csv and summary.md:\n"
                  << "  adas-cosim sweep --summarize " << shell_quote(out.string()) << "\n";
        return 0;
    }
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec) throw error("cannot create the sweep directory " + out.string() + ": " + ec.message());
    std::cout << "adas-cosim sweep: " << runs.size() << " runs, " << a.jobs << " at a time, into " << out.string()
              << std::endl;
    const auto t0 = std::chrono::steady_clock::now();
    const auto [started, cancelled] = run_all(runs, a.jobs);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (started.empty()) return cancelled ? 130 : 1;
    const auto n = write_summary(out, started);
    std::cout << "adas-cosim sweep: " << n.ok << " ok, " << n.failed << " failed"
              << (cancelled ? ", " + std::to_string(runs.size() - n.ok - n.failed) + " cancelled or not run" : "")
              << " in " << number(wall, "%.1f") << " s; " << (out / "summary.csv").string() << ", summary.md\n";
    if (cancelled) return 130;
    return n.failed || n.other ? 1 : 0;
}

} // namespace adas::cli
