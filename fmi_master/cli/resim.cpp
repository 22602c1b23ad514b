#include "resim.h"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <pugixml.hpp>

#include "adas/core/csv_line.h"
#include "adas/core/error.h"
#include "child_process.h"
#include "job_runner.h"

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

namespace adas::cli {
namespace {

/// The ADAS component's inputs, as replay.fmu plays them (DESIGN §4, the adas / vp row).
const char* const adas_inputs[] = {"lane_d_left", "lane_d_right", "lane_width",     "road_width",
                                   "veh_road_angle", "seg_rel_yaw", "engine_rpm", "clutch_released",
                                   "throttle",    "lka_mode",     "lane_select"};
/// The outputs compared: recorded (replay.rec_<name>) against recomputed (<adas>.<name>).
const char* const adas_outputs[] = {"steer_adas", "adas_steer_active", "gear_cmd"};

std::vector<std::string> split(const std::string& line) { return split_csv_line(line); }

std::string number(double v)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return buf;
}

std::string first_line(const fs::path& file)
{
    std::ifstream in(file);
    std::string line;
    std::getline(in, line);
    return line;
}

/// "adas" or "vp": the component of a results.csv header with a steer_adas column; "" when none has one.
std::string adas_component_of(const std::string& header)
{
    for (const auto& h : split(header))
        if (h.size() > 11 && h.compare(h.size() - 11, 11, ".steer_adas") == 0) return h.substr(0, h.size() - 11);
    return "";
}

double last_time(const fs::path& csv)
{
    std::ifstream in(csv);
    std::string line, last;
    std::getline(in, line);
    while (std::getline(in, line))
        if (!line.empty()) last = line;
    if (last.empty()) throw error(csv.string() + ": no rows");
    return std::strtod(last.c_str(), nullptr);
}

/// A component with start values: (name, value) Strings, and (name, SSP type, value) of other types.
std::string component_xml(const std::string& name, const fs::path& fmu, const std::vector<std::pair<std::string, std::string>>& strings,
                          const std::vector<std::array<std::string, 3>>& typed = {})
{
    std::string x = "      <ssd:Component name=\"" + name + "\" source=\"" + fmu.string() + "\">\n";
    if (!strings.empty() || !typed.empty()) {
        x += "        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>\n"
             "          <ssv:ParameterSet version=\"1.0\" name=\"" + name + "\"><ssv:Parameters>\n";
        for (const auto& [p, v] : strings)
            x += "            <ssv:Parameter name=\"" + p + "\"><ssv:String value=\"" + v + "\"/></ssv:Parameter>\n";
        for (const auto& [p, type, v] : typed)
            x += "            <ssv:Parameter name=\"" + p + "\"><ssv:" + type + " value=\"" + v + "\"/></ssv:Parameter>\n";
        x += "          </ssv:Parameters></ssv:ParameterSet>\n        </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>\n";
    }
    return x + "      </ssd:Component>\n";
}

double last_fcd_time(const fs::path& file)
{
    pugi::xml_document doc;
    if (!doc.load_file(file.c_str())) throw error(file.string() + ": not readable XML");
    double t = 0;
    for (auto ts : doc.child("fcd-export").children("timestep")) t = ts.attribute("time").as_double();
    return t;
}

/// One compared output: how the recomputed values differ from the recorded ones.
struct difference {
    std::string name;
    std::size_t rows = 0, differing = 0;
    double max_abs = 0, max_abs_time = 0;
    std::vector<std::pair<double, double>> intervals; ///< [from, to] of consecutive differing rows
};

} // namespace

CLI::App* add_resim_command(CLI::App& app, resim_args& a)
{
    auto* r = app.add_subcommand("resim", "Re-simulate a recorded drive open loop: play its recorded ADAS inputs into "
                                          "the model in the loop or a firmware configuration and compare the outputs");
    r->add_option("recording", a.recording, "A run's folder (adas-cosim run --out DIR) or its results.csv")
        ->required()
        ->check(CLI::ExistingPath);
    r->add_option("--sc", a.sc, "The ADAS component: adas (model in the loop), sca, scb, scc, scd (default: the "
                                "recording's: adas, or scd for vp)")
        ->check(CLI::IsMember({"adas", "sca", "scb", "scc", "scd"}));
    r->add_option("--platform", a.platform, "A platform file for vp.fmu instead of ecu_apps/sc/<sc>/platform.json")
        ->check(CLI::ExistingFile);
    r->add_option("--param", a.params, "component.variable=value for the re-simulation (repeatable), e.g. "
                                       "vp.ecu2.lka_distance_gain=1.5 (docs/calibration.md)");
    r->add_option("--out", a.out, "Output folder (default: <recording>/resim-<sc>)");
    r->add_option("--fmu-dir", a.fmu_dir, "Where replay.fmu, adas.fmu and vp.fmu are (default: the build's)");
    r->add_flag("--expect-identical", a.expect_identical, "Exit 1 when a recomputed output differs from the recording");
    r->add_option("--can-log", a.can_log, "CAN log replay: play this candump file (default with --can: the "
                                          "recording's can0.log) onto the ECUs' bus instead of the recorded signals")
        ->check(CLI::ExistingFile);
    r->add_flag("--can", a.can, "CAN log replay of the recording's can0.log (a firmware configuration only)");
    r->add_flag("--trajectory", a.trajectory, "Trajectory replay: the recording is an ego trajectory (a run's results.csv, "
                                              "a time,x,y,yaw,speed CSV or SUMO FCD output) the vehicle follows exactly on --net");
    r->add_option("--net", a.net, "With --trajectory: the SUMO net (.net.xml, or country, city)");
    r->add_option("--vehicle", a.vehicle, "With --trajectory: the vehicle preset or file (default car)");
    r->add_option("--trajectory-vehicle", a.trajectory_vehicle, "With --trajectory and FCD: the vehicle id (default ego)");
    r->footer("Writes resim.ssd, results.csv (the re-simulation), resim.csv (recorded, recomputed and their "
              "difference per output), resim.json and resim.md (docs/resim.md).");
    return r;
}

int resim_command(const resim_args& a)
{
    fs::path csv = fs::absolute(a.recording);
    if (fs::is_directory(csv)) csv /= "results.csv";
    if (!fs::is_regular_file(csv)) throw error(csv.string() + ": not found (give a run's folder or its results.csv)");
    const std::string header = first_line(csv);
    const bool fcd = header.rfind("<", 0) == 0;
    if (a.trajectory && a.net.empty()) throw error("--trajectory needs --net (the SUMO net the trajectory was driven on)");
    // What the recording holds of the ADAS outputs: with a trajectory there may be none (a CSV, FCD).
    const std::string recorded = fcd ? "" : adas_component_of(header);
    if (!a.trajectory && recorded.empty())
        throw error(csv.string() + ": no column <component>.steer_adas: not the results.csv of a run with an ADAS "
                    "component (adas.fmu or vp.fmu); an ego trajectory goes with --trajectory --net NET");
    const std::string sc = !a.sc.empty() ? a.sc : (recorded == "adas" || (a.trajectory && recorded.empty())) ? "adas" : "scd";
    const fs::path out = fs::absolute(a.out.empty() ? csv.parent_path() / ("resim-" + sc) : fs::path(a.out)).lexically_normal();
    const fs::path fmus = a.fmu_dir.empty() ? fs::path(ADAS_DEFAULT_FMU_DIR) : fs::absolute(a.fmu_dir);
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec) throw error("cannot create " + out.string() + ": " + ec.message());
    for (const char* f : {"replay.fmu", "adas.fmu", "vp.fmu", "vehicle.fmu"})
        if (!fs::is_regular_file(fmus / f)) throw error((fmus / f).string() + " not found (build the FMUs, or give --fmu-dir)");
    if (!a.platform.empty() && sc == "adas") throw error("--platform goes with a firmware configuration (--sc sca … scd)");
    const double stop = fcd ? last_fcd_time(csv) : last_time(csv);

    // The re-simulation: replay.fmu → the ADAS component, or the CAN log → vp.fmu.
    const std::string target = sc == "adas" ? "adas" : "vp";
    fs::path can_log;
    if (a.can || !a.can_log.empty()) {
        if (target == "adas") throw error("CAN log replay needs a firmware configuration (--sc sca … scd)");
        can_log = a.can_log.empty() ? csv.parent_path() / "can0.log" : fs::absolute(a.can_log);
        if (!fs::is_regular_file(can_log)) throw error(can_log.string() + ": no CAN log (the run's can0.log; or give --can-log FILE)");
    }
    std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- Written by adas-cosim resim: " +
                    (can_log.empty() ? csv.string() : can_log.string()) + " played into " + sc +
                    " (docs/resim.md). -->\n"
                    "<ssd:SystemStructureDescription version=\"1.0\" name=\"resim_" + sc + "\"\n"
                    "    xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\"\n"
                    "    xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\"\n"
                    "    xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\"\n"
                    "    xmlns:adas=\"http://adas-cosim.org/SSP/1\">\n  <ssd:System name=\"resim_" + sc + "\">\n    <ssd:Elements>\n";
    // A run's results.csv as the trajectory also gives the driver's inputs (replay.fmu); a bare trajectory does not.
    const bool driver_replay = a.trajectory && !recorded.empty();
    if (a.trajectory) {
        x += component_xml("vehicle", fmus / "vehicle.fmu",
                           {{"vehicle", a.vehicle}, {"net", a.net}, {"trajectory", csv.string()},
                            {"trajectory_vehicle", a.trajectory_vehicle}});
        if (driver_replay) x += component_xml("replay", fmus / "replay.fmu", {{"recording", csv.string()}, {"adas", recorded}});
    } else if (can_log.empty()) {
        x += component_xml("replay", fmus / "replay.fmu", {{"recording", csv.string()}, {"adas", recorded}});
    }
    // With a trajectory nobody drives: the LKA keeps the lane centre (mode 1), a light throttle starts the ATC.
    const std::vector<std::array<std::string, 3>> driver_constants =
        a.trajectory && !driver_replay ? std::vector<std::array<std::string, 3>>{{"throttle", "Real", "0.2"}, {"lka_mode", "Integer", "1"},
                                                              {"lane_select", "Integer", "0"}}
                     : std::vector<std::array<std::string, 3>>{};
    if (target == "adas") {
        x += component_xml("adas", fmus / "adas.fmu", {}, driver_constants);
    } else {
        const fs::path platform = a.platform.empty() ? fs::path(ADAS_SC_DIR) / sc / "platform.json" : fs::absolute(a.platform);
        std::vector<std::pair<std::string, std::string>> vp{{"platform", platform.string()}};
        if (!can_log.empty()) vp.push_back({"can_replay", can_log.string()});
        x += component_xml("vp", fmus / "vp.fmu", vp, driver_constants);
    }
    x += "    </ssd:Elements>\n    <ssd:Connections>\n";
    auto connect = [&](const std::string& from, const std::string& out_var, const std::string& to, const std::string& in_var) {
        x += "      <ssd:Connection startElement=\"" + from + "\" startConnector=\"" + out_var + "\" endElement=\"" + to +
             "\" endConnector=\"" + in_var + "\"/>\n";
    };
    if (a.trajectory) {
        // The camera's and the powertrain's signals from the vehicle on the trajectory; the ATC's gear back to it
        // (it sets the engine speed); the driver's inputs as constants (below).
        for (const char* s : adas_inputs) {
            const bool from_driver = std::string(s) == "throttle" || std::string(s) == "lka_mode" || std::string(s) == "lane_select";
            if (!from_driver) connect("vehicle", s, target, s);
            else if (driver_replay) connect("replay", s, target, s);
        }
        connect(target, "gear_cmd", "vehicle", "gear_cmd");
    } else if (can_log.empty()) {
        for (const char* s : adas_inputs) connect("replay", s, target, s);
    }
    x += "    </ssd:Connections>\n  </ssd:System>\n  <ssd:DefaultExperiment startTime=\"0\" stopTime=\"" + number(stop) +
         "\">\n    <ssd:Annotations>\n      <ssc:Annotation type=\"org.adas-cosim.master\"><adas:Master baseStep=\"2ms\"/>"
         "</ssc:Annotation>\n    </ssd:Annotations>\n  </ssd:DefaultExperiment>\n</ssd:SystemStructureDescription>\n";
    write_text_file(out / "resim.ssd", x);

    std::vector<std::string> argv{self_executable().string(), "run", (out / "resim.ssd").string(), "--out", out.string(), "-q"};
    for (const auto& p : a.params) argv.insert(argv.end(), {"--param", p});
    std::cout << "adas-cosim resim: " << csv.string() << " (" << number(stop) << " s, recorded " << recorded << ") into "
              << sc << "; " << out.string() << std::endl;
    if (const int code = run_to_end(argv, out / "resim.log"); code != 0) {
        std::cerr << "adas-cosim resim: the re-simulation failed (exit code " << code << "): " << last_line(out / "resim.log")
                  << " (" << (out / "resim.log").string() << ")\n";
        return 1;
    }

    if (recorded.empty()) {
        // A trajectory without recorded ADAS outputs (a CSV, FCD): what the functions computed along it.
        std::ifstream in(out / "results.csv");
        std::string line;
        std::getline(in, line);
        const auto head = split(line);
        auto col = [&](const std::string& n) {
            for (std::size_t i = 0; i < head.size(); ++i)
                if (head[i] == n) return i;
            throw error((out / "results.csv").string() + ": no column " + n);
        };
        const auto steer = col(target + ".steer_adas"), active = col(target + ".adas_steer_active"),
                   gear = col("vehicle.gear");
        double max_steer = 0;
        std::size_t rows = 0, active_rows = 0;
        std::vector<int> gears;
        while (std::getline(in, line)) {
            if (line.empty()) continue;
            const auto c = split(line);
            ++rows;
            max_steer = std::max(max_steer, std::abs(std::strtod(c[steer].c_str(), nullptr)));
            active_rows += std::strtod(c[active].c_str(), nullptr) != 0;
            const int g = static_cast<int>(std::lround(std::strtod(c[gear].c_str(), nullptr)));
            if (gears.empty() || gears.back() != g) gears.push_back(g);
        }
        ojson j{{"recording", csv.string()}, {"configuration", sc}, {"mode", "trajectory"}, {"params", a.params},
                {"rows", rows}, {"max_abs_steer_adas", max_steer},
                {"steer_active_fraction", rows ? static_cast<double>(active_rows) / static_cast<double>(rows) : 0.0},
                {"gears", gears}};
        std::ostringstream md;
        md << "# Trajectory re-simulation of " << csv.string() << "\n\nThe vehicle followed the trajectory on " << a.net
           << "; " << sc << " computed from its lane camera. The trajectory has no recorded ADAS outputs to compare with: "
           << "the recomputed ones are in results.csv.\n\n| rows | max \\|steer_adas\\| [rad] | steering active | gears |\n"
           << "|---|---|---|---|\n| " << rows << " | " << number(max_steer) << " | "
           << number(100.0 * j["steer_active_fraction"].get<double>()) << " % | ";
        for (std::size_t i = 0; i < gears.size() && i < 30; ++i) md << (i ? "→" : "") << gears[i];
        md << " |\n";
        write_text_file(out / "resim.json", j.dump(2) + "\n");
        write_text_file(out / "resim.md", md.str());
        std::cout << md.str();
        return 0;
    }

    // Compare, row by row: the recording's outputs against the re-simulation's.
    struct table {
        std::ifstream in;
        std::vector<std::string> head;
        std::size_t col(const std::string& n, const fs::path& f) const
        {
            for (std::size_t i = 0; i < head.size(); ++i)
                if (head[i] == n) return i;
            throw error(f.string() + ": no column " + n);
        }
    };
    table rec{std::ifstream(csv), {}}, now{std::ifstream(out / "results.csv"), {}};
    std::string line, line2;
    std::getline(rec.in, line);
    rec.head = split(line);
    std::getline(now.in, line);
    now.head = split(line);
    std::vector<difference> diffs;
    std::vector<std::pair<std::size_t, std::size_t>> cols;
    for (const char* s : adas_outputs) {
        diffs.emplace_back();
        diffs.back().name = s;
        cols.push_back({rec.col(recorded + "." + s, csv), now.col(target + "." + s, out / "results.csv")});
    }
    std::ofstream side(out / "resim.csv");
    side << "time";
    for (const char* s : adas_outputs) side << ",recorded_" << s << ",recomputed_" << s << ",diff_" << s;
    side << "\n";
    while (std::getline(now.in, line)) {
        if (line.empty()) continue;
        do {
            if (!std::getline(rec.in, line2)) throw error(csv.string() + ": fewer rows than the re-simulation");
        } while (line2.empty());
        const auto cells = split(line), recorded_cells = split(line2);
        const double t = std::strtod(cells[0].c_str(), nullptr);
        if (std::abs(std::strtod(recorded_cells[0].c_str(), nullptr) - t) > 1e-9)
            throw error(csv.string() + ": its rows are not at the re-simulation's 2 ms steps (t = " + recorded_cells[0] +
                        " against " + cells[0] + "; was it run with --decimate?)");
        side << cells[0];
        for (std::size_t k = 0; k < diffs.size(); ++k) {
            auto& d = diffs[k];
            const double was = std::strtod(recorded_cells[cols[k].first].c_str(), nullptr);
            const double is = std::strtod(cells[cols[k].second].c_str(), nullptr);
            const double delta = is - was;
            side << "," << recorded_cells[cols[k].first] << "," << cells[cols[k].second] << "," << number(delta);
            ++d.rows;
            if (delta != 0) {
                if (d.differing == 0 || d.intervals.empty() || d.intervals.back().second < t - 0.0021)
                    d.intervals.push_back({t, t});
                else
                    d.intervals.back().second = t;
                ++d.differing;
                if (std::abs(delta) > d.max_abs) {
                    d.max_abs = std::abs(delta);
                    d.max_abs_time = t;
                }
            }
        }
        side << "\n";
    }
    side.close();
    if (!side) throw error("cannot write " + (out / "resim.csv").string());

    ojson j;
    j["recording"] = csv.string();
    j["configuration"] = sc;
    j["mode"] = a.trajectory ? "trajectory" : can_log.empty() ? "signals" : "can_log";
    if (!can_log.empty()) j["can_log"] = can_log.string();
    j["params"] = a.params;
    j["identical"] = true;
    std::ostringstream md;
    md << "# Re-simulation of " << csv.string() << "\n\n"
       << (a.trajectory ? "The vehicle followed the recorded trajectory on " + a.net + ", its lane camera measuring. "
           : can_log.empty() ? "The recorded ADAS inputs played back (replay.fmu). "
                             : "The CAN log " + can_log.string() + " played onto the ECUs' bus. ")
       << "Recorded " << recorded << ", re-simulated as " << sc
       << (a.params.empty() ? "" : " with --param") ;
    for (const auto& p : a.params) md << " `" << p << "`";
    md << ", " << number(stop) << " s.\n\n| output | rows | differing | first difference [s] | max \\|Δ\\| | at [s] |\n|---|---|---|---|---|---|\n";
    for (const auto& d : diffs) {
        ojson o;
        o["rows"] = d.rows;
        o["differing_rows"] = d.differing;
        o["identical"] = d.differing == 0;
        o["max_abs_difference"] = d.max_abs;
        o["max_abs_difference_time_s"] = d.differing ? ojson(d.max_abs_time) : ojson(nullptr);
        o["first_difference_s"] = d.differing ? ojson(d.intervals.front().first) : ojson(nullptr);
        ojson iv = ojson::array();
        for (std::size_t i = 0; i < d.intervals.size() && i < 50; ++i) iv.push_back({d.intervals[i].first, d.intervals[i].second});
        o["intervals_s"] = iv;
        o["intervals"] = d.intervals.size();
        j["outputs"][d.name] = o;
        if (d.differing) j["identical"] = false;
        md << "| " << d.name << " | " << d.rows << " | " << d.differing << " | "
           << (d.differing ? number(d.intervals.front().first) : "–") << " | " << number(d.max_abs) << " | "
           << (d.differing ? number(d.max_abs_time) : "–") << " |\n";
    }
    md << "\n";
    for (const auto& d : diffs) {
        if (!d.differing) continue;
        md << "- `" << d.name << "` differs in " << d.intervals.size() << " interval(s):";
        for (std::size_t i = 0; i < d.intervals.size() && i < 10; ++i)
            md << " " << number(d.intervals[i].first) << "–" << number(d.intervals[i].second) << " s"
               << (i + 1 < std::min<std::size_t>(d.intervals.size(), 10) ? "," : "");
        md << (d.intervals.size() > 10 ? " …" : "") << "\n";
    }
    const bool same = j["identical"].get<bool>();
    md << (same ? "Every output is identical to the recording.\n" : "\nresim.csv has both values and their difference at every row.\n");
    write_text_file(out / "resim.json", j.dump(2) + "\n");
    write_text_file(out / "resim.md", md.str());
    std::cout << md.str();
    return (a.expect_identical && !same) ? 1 : 0;
}

} // namespace adas::cli
