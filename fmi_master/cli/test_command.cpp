#include "test_command.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <pugixml.hpp>

#include "adas/core/error.h"
#include "adas/ssp/system_structure.h"
#include "child_process.h"
#include "job_runner.h"
#include "report.h"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace adas::cli {
namespace {

constexpr const char* criteria_file = "criteria.txt";
/// The configurations, in the order they run and are listed: the model in the loop first (the reference).
const std::vector<std::string> all_configurations{"adas", "sca", "scb", "scc", "scd"};
const std::vector<std::string> default_configurations{"adas", "scd"};

/// One catalogue entry: a folder with criteria.txt and a scenario per configuration.
struct entry {
    std::string name;
    fs::path dir;
    std::vector<std::string> groups; ///< the criteria file's groups, in order
};

/// One test drive: an entry in one configuration with one seed.
struct test_run {
    const entry* e = nullptr;
    std::string config;
    std::optional<long> seed;
    std::string name; ///< entry/config[-seedN]
    fs::path dir;
    std::vector<std::string> argv;
    int exit_code = -1;    ///< of the run; -1 not run
    double wall_s = 0;
    int reference = -1;    ///< index of the model-in-the-loop run of the same entry and seed, -1 none
    int verdict_code = -1; ///< of drive_metrics.py
};

/// The result of one criterion group of one run.
struct group_result {
    std::string group;
    std::string status; ///< pass, fail, skipped, error
    std::vector<json> criteria;
    std::string message; ///< for error: why
};

std::string number(double v, const char* fmt = "%.6g")
{
    char buf[64];
    std::snprintf(buf, sizeof buf, fmt, v);
    return buf;
}

/// The [group] lines of a criteria file, in order (drive_metrics.py --validate checks the rest).
std::vector<std::string> criteria_groups(const fs::path& file)
{
    std::ifstream in(file);
    if (!in) throw error(file.string() + ": cannot read the criteria file");
    static const std::regex header(R"(^\s*\[\s*(.*?)\s*\]\s*(#.*)?$)");
    std::vector<std::string> groups;
    std::string line;
    std::smatch m;
    while (std::getline(in, line))
        if (std::regex_match(line, m, header) && std::find(groups.begin(), groups.end(), m[1].str()) == groups.end())
            groups.push_back(m[1].str());
    return groups;
}

bool is_entry(const fs::path& d) { return fs::is_directory(d) && fs::is_regular_file(d / criteria_file); }

/// The entries the paths name: an entry folder, or a folder whose sub-folders are entries (the catalogue).
std::vector<entry> find_entries(const std::vector<std::string>& paths)
{
    std::vector<fs::path> dirs;
    const std::vector<std::string> given = paths.empty() ? std::vector<std::string>{ADAS_CATALOGUE_DIR} : paths;
    for (const auto& p : given) {
        const fs::path d = fs::absolute(p).lexically_normal();
        if (!fs::is_directory(d))
            throw error(p + ": not a folder (give a catalogue entry: a folder with " + criteria_file +
                        " and <configuration>.ssd files, or a folder of such entries)");
        if (is_entry(d)) {
            dirs.push_back(d);
            continue;
        }
        std::vector<fs::path> found;
        for (const auto& sub : fs::directory_iterator(d))
            if (is_entry(sub.path())) found.push_back(sub.path());
        if (found.empty())
            throw error(p + ": neither a catalogue entry (no " + criteria_file + ") nor a folder of entries");
        std::sort(found.begin(), found.end());
        dirs.insert(dirs.end(), found.begin(), found.end());
    }
    std::vector<entry> out;
    std::set<std::string> names;
    for (const auto& d : dirs) {
        entry e{d.filename().string(), d, criteria_groups(d / criteria_file)};
        if (!names.insert(e.name).second) throw error(d.string() + ": a second entry named " + e.name);
        out.push_back(std::move(e));
    }
    return out;
}

/// Runs drive_metrics.py --criteria FILE --validate; throws with its message (file:line: …) when the file is bad.
void validate_criteria(const entry& e, const fs::path& log_dir)
{
    const fs::path log = log_dir / (e.name + ".criteria.log");
    if (run_to_end({python_interpreter, find_script("drive_metrics.py").string(), "--criteria",
                    (e.dir / criteria_file).string(), "--validate"},
                   log) != 0) {
        std::ifstream in(log);
        std::stringstream text;
        text << in.rdbuf();
        std::string msg = text.str();
        while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
        throw error(msg.empty() ? (e.dir / criteria_file).string() + ": drive_metrics.py rejected it" : msg);
    }
    fs::remove(log);
}

std::vector<std::string> configurations(const test_args& a)
{
    if (a.sc.empty()) return default_configurations;
    std::vector<std::string> out;
    for (auto c : a.sc) {
        std::transform(c.begin(), c.end(), c.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
        if (c == "all") return all_configurations;
        if (c == "mil") c = "adas";
        if (c.size() == 1 && c >= "a" && c <= "d") c = "sc" + c;
        if (std::find(all_configurations.begin(), all_configurations.end(), c) == all_configurations.end())
            throw error("--sc " + c + ": not a system configuration (adas or mil, sca, scb, scc, scd, or all)");
        if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
    }
    // The model in the loop first: the firmware runs are compared with it.
    std::stable_sort(out.begin(), out.end(), [](const std::string& x, const std::string& y) {
        return std::find(all_configurations.begin(), all_configurations.end(), x) <
               std::find(all_configurations.begin(), all_configurations.end(), y);
    });
    return out;
}

std::vector<test_run> plan(const test_args& a, const std::vector<entry>& entries, const fs::path& out)
{
    const auto configs = configurations(a);
    const bool all = std::find(a.sc.begin(), a.sc.end(), "all") != a.sc.end();
    std::vector<std::optional<long>> seeds;
    for (const auto& s : a.seeds) {
        char* end = nullptr;
        const long v = std::strtol(s.c_str(), &end, 10);
        if (s.empty() || *end) throw error("--seeds: '" + s + "' is not an integer seed");
        seeds.push_back(v);
    }
    if (seeds.empty()) seeds.push_back(std::nullopt);
    const auto exe = self_executable();
    std::vector<test_run> runs;
    for (const auto& e : entries) {
        std::vector<std::string> have;
        for (const auto& c : all_configurations)
            if (fs::is_regular_file(e.dir / (c + ".ssd"))) have.push_back(c);
        for (const auto& seed : seeds) {
            int reference = -1;
            for (const auto& c : configs) {
                const fs::path ssd = e.dir / (c + ".ssd");
                if (!fs::is_regular_file(ssd)) {
                    if (all) continue; // --sc all: what the entry has
                    std::string list;
                    for (const auto& h : have) list += (list.empty() ? "" : ", ") + h;
                    throw error(e.dir.string() + ": no " + c + ".ssd (this entry has " + (list.empty() ? "none" : list) +
                                "); choose others with --sc");
                }
                test_run r;
                r.e = &e;
                r.config = c;
                r.seed = seed;
                r.name = e.name + "/" + c + (seed ? "-seed" + std::to_string(*seed) : "");
                r.dir = out / e.name / (c + (seed ? "-seed" + std::to_string(*seed) : ""));
                r.argv = {exe.string(), "run", ssd.string(), "--out", r.dir.string(), "-q"};
                if (!a.stop.empty()) r.argv.insert(r.argv.end(), {"--stop", a.stop});
                if (seed) {
                    const auto sys = adas::ssp::load_system_structure(ssd);
                    for (const char* comp : {"traffic", "driver"})
                        if (sys.find(comp)) r.argv.insert(r.argv.end(), {"--param", std::string(comp) + ".seed=" + std::to_string(*seed)});
                }
                for (const auto& p : a.params) r.argv.insert(r.argv.end(), {"--param", p});
                if (c == "adas") reference = static_cast<int>(runs.size());
                else r.reference = reference;
                runs.push_back(std::move(r));
            }
        }
    }
    if (runs.empty()) throw error("no test drives: none of the entries has the configurations asked for (--sc)");
    return runs;
}

/// The run's groups: from its metrics.json "criteria", or all "error" when the run or its evaluation failed.
std::vector<group_result> results_of(const test_run& r)
{
    std::vector<group_result> out;
    for (const auto& g : r.e->groups) out.push_back({g, "pass", {}, ""});
    auto fail_all = [&](const std::string& why) {
        for (auto& g : out) {
            g.status = "error";
            g.message = why;
        }
        return out;
    };
    if (r.exit_code != 0) {
        std::string why = "the run failed (exit code " + std::to_string(r.exit_code) + ")";
        const auto last = last_line(r.dir / "run.log");
        if (!last.empty()) why += ": " + last;
        return fail_all(why);
    }
    std::ifstream in(r.dir / "metrics.json");
    json m;
    try {
        if (!in) throw std::runtime_error("no metrics.json");
        m = json::parse(in);
    } catch (const std::exception& ex) {
        const auto last = last_line(r.dir / "verdict.log");
        return fail_all("the evaluation failed (" + std::string(ex.what()) + ")" + (last.empty() ? "" : ": " + last));
    }
    for (const auto& c : m.value("criteria", json::array())) {
        auto it = std::find_if(out.begin(), out.end(), [&](const group_result& g) { return g.group == c.value("group", ""); });
        if (it == out.end()) continue;
        it->criteria.push_back(c);
    }
    for (auto& g : out) {
        const bool any_fail = std::any_of(g.criteria.begin(), g.criteria.end(), [](const json& c) { return c.value("status", "") == "fail"; });
        const bool all_skipped = !g.criteria.empty() && std::all_of(g.criteria.begin(), g.criteria.end(), [](const json& c) {
            return c.value("status", "") == "skipped";
        });
        g.status = any_fail ? "fail" : all_skipped ? "skipped" : "pass";
    }
    return out;
}

/// "max_lane_offset = 0.41, wanted <= 0.3"
std::string criterion_text(const json& c)
{
    std::string v;
    const auto& value = c["value"];
    if (value.is_null()) v = "not measured";
    else if (value.is_boolean()) v = value.get<bool>() ? "yes" : "no";
    else if (value.is_number()) v = number(value.get<double>(), "%.4g");
    else v = value.dump();
    return c.value("metric", "?") + " = " + v + ", wanted " + c.value("wanted", "?");
}

void write_junit(const fs::path& file, const std::vector<test_run>& runs,
                 const std::vector<std::vector<group_result>>& results)
{
    pugi::xml_document doc;
    auto suites = doc.append_child("testsuites");
    suites.append_attribute("name") = "adas-cosim test";
    std::size_t total = 0, failures = 0, errors = 0, skipped = 0;
    // One testsuite per catalogue entry; a test case per configuration (and seed) × criterion group.
    std::map<std::string, pugi::xml_node> suite_of;
    for (std::size_t i = 0; i < runs.size(); ++i) {
        const auto& r = runs[i];
        auto& suite = suite_of[r.e->name];
        if (!suite) {
            suite = suites.append_child("testsuite");
            suite.append_attribute("name") = r.e->name.c_str();
            suite.append_attribute("tests") = 0;
            suite.append_attribute("failures") = 0;
            suite.append_attribute("errors") = 0;
            suite.append_attribute("skipped") = 0;
            suite.append_attribute("time") = 0.0;
        }
        const std::string classname = r.e->name + "." + r.config + (r.seed ? ".seed" + std::to_string(*r.seed) : "");
        suite.attribute("time").set_value(suite.attribute("time").as_double() + r.wall_s);
        for (const auto& g : results[i]) {
            auto tc = suite.append_child("testcase");
            tc.append_attribute("classname") = classname.c_str();
            tc.append_attribute("name") = g.group.c_str();
            tc.append_attribute("time") = r.wall_s / static_cast<double>(std::max<std::size_t>(results[i].size(), 1));
            std::string detail;
            for (const auto& c : g.criteria)
                detail += c.value("file", "") + ":" + std::to_string(c.value("line", 0)) + ": " + c.value("status", "") +
                          ": " + criterion_text(c) + "\n";
            auto bump = [&](const char* attr) { suite.attribute(attr).set_value(suite.attribute(attr).as_int() + 1); };
            bump("tests");
            ++total;
            if (g.status == "fail") {
                std::string msg;
                for (const auto& c : g.criteria)
                    if (c.value("status", "") == "fail") msg += (msg.empty() ? "" : "; ") + criterion_text(c);
                auto f = tc.append_child("failure");
                f.append_attribute("message") = msg.c_str();
                f.append_attribute("type") = "criterion";
                f.append_child(pugi::node_pcdata).set_value(detail.c_str());
                bump("failures");
                ++failures;
            } else if (g.status == "error") {
                auto f = tc.append_child("error");
                f.append_attribute("message") = g.message.c_str();
                f.append_attribute("type") = "run";
                bump("errors");
                ++errors;
            } else if (g.status == "skipped") {
                tc.append_child("skipped").append_attribute("message") =
                    g.group == "firmware" ? "no firmware in this configuration" : "no reference run to compare with";
                bump("skipped");
                ++skipped;
            } else {
                tc.append_child("system-out").append_child(pugi::node_pcdata).set_value(detail.c_str());
            }
        }
    }
    suites.append_attribute("tests") = static_cast<unsigned long long>(total);
    suites.append_attribute("failures") = static_cast<unsigned long long>(failures);
    suites.append_attribute("errors") = static_cast<unsigned long long>(errors);
    suites.append_attribute("skipped") = static_cast<unsigned long long>(skipped);
    std::error_code ec;
    fs::create_directories(file.parent_path(), ec);
    if (!doc.save_file(file.c_str(), "  ", pugi::format_default, pugi::encoding_utf8))
        throw error("cannot write the JUnit file " + file.string());
}

std::string mark(const std::string& status)
{
    if (status == "pass") return "pass";
    if (status == "fail") return "FAIL";
    if (status == "error") return "ERROR";
    return "skip";
}

/// report.md: the verdicts, then each run's criteria with the failing ones marked and their plots.
void write_report(const fs::path& out, const std::vector<test_run>& runs,
                  const std::vector<std::vector<group_result>>& results)
{
    std::ostringstream md;
    md << "# Test drives\n\n";
    std::size_t failed_runs = 0;
    for (const auto& r : results)
        failed_runs += std::any_of(r.begin(), r.end(), [](const group_result& g) { return g.status == "fail" || g.status == "error"; });
    md << runs.size() << " test drives, " << runs.size() - failed_runs << " passed, " << failed_runs << " failed.\n\n";
    md << "| test drive | wall [s] |";
    std::vector<std::string> groups;
    for (const auto& r : results)
        for (const auto& g : r)
            if (std::find(groups.begin(), groups.end(), g.group) == groups.end()) groups.push_back(g.group);
    for (const auto& g : groups) md << " " << g << " |";
    md << "\n|---|---|";
    for (std::size_t k = 0; k < groups.size(); ++k) md << "---|";
    md << "\n";
    for (std::size_t i = 0; i < runs.size(); ++i) {
        md << "| [" << runs[i].name << "](#" << runs[i].e->name << "-" << runs[i].dir.filename().string() << ") | "
           << number(runs[i].wall_s, "%.1f") << " |";
        for (const auto& g : groups) {
            auto it = std::find_if(results[i].begin(), results[i].end(), [&](const group_result& x) { return x.group == g; });
            md << " " << (it == results[i].end() ? "–" : it->status == "fail" || it->status == "error" ? "**" + mark(it->status) + "**" : mark(it->status)) << " |";
        }
        md << "\n";
    }
    for (std::size_t i = 0; i < runs.size(); ++i) {
        const auto& r = runs[i];
        md << "\n<a id=\"" << r.e->name << "-" << r.dir.filename().string() << "\"></a>\n## " << r.name << "\n\n";
        md << "`" << command_line(r.argv) << "`\n\n";
        const fs::path rel = fs::relative(r.dir, out);
        bool header = false;
        for (const auto& g : results[i]) {
            if (g.status == "error") {
                md << "- **" << g.group << ": ERROR** — " << g.message << "\n";
                continue;
            }
            for (const auto& c : g.criteria) {
                if (!header) {
                    md << "| group | criterion | result |\n|---|---|---|\n";
                    header = true;
                }
                const std::string st = c.value("status", "");
                md << "| " << g.group << " | `" << c.value("check", "") << "` | "
                   << (st == "fail" ? "**FAIL**: " + criterion_text(c) : st == "skipped" ? "skipped" : "pass: " + criterion_text(c))
                   << " |\n";
            }
        }
        for (const auto& g : results[i])
            for (const auto& c : g.criteria)
                if (c.value("status", "") == "fail" && c.contains("plot") && c["plot"].is_string())
                    md << "\n![" << c.value("check", "") << "](" << (rel / c["plot"].get<std::string>()).string() << ")\n";
    }
    write_text_file(out / "report.md", md.str());
}

} // namespace

CLI::App* add_test_command(CLI::App& app, test_args& a)
{
    auto* t = app.add_subcommand("test", "Test drives with verdicts: run catalogue entries in their configurations, "
                                         "evaluate each criterion, write a verdict table, JUnit XML and report.md");
    t->add_option("entries", a.paths, "Catalogue entries (folders with criteria.txt and <configuration>.ssd) or folders "
                                      "of entries (default: the project's catalogue, scenarios/catalogue)");
    t->add_option("--sc", a.sc, "Configurations: adas (mil), sca, scb, scc, scd, or all (default: adas,scd)")->delimiter(',');
    t->add_option("--seeds", a.seeds, "Seeds: traffic.seed and driver.seed of each run (1,2,3; default: the scenario's)")
        ->delimiter(',');
    t->add_option("-j,--jobs", a.jobs, "Runs at a time (default 1)")->check(CLI::Range(1u, 256u));
    t->add_option("--out", a.out, "Results folder: <entry>/<configuration>[-seedN]/ per run (default: results/test)");
    t->add_option("--stop", a.stop, "Stop time of every run in seconds (default: each scenario's)");
    t->add_option("--param", a.params, "component.variable=value for every run (repeatable)");
    t->add_option("--junit", a.junit, "JUnit XML file (default: <out>/junit.xml)");
    t->add_flag("--list", a.list, "Print the test drives and their commands, run nothing");
    t->add_flag("--no-plots", a.no_plots, "No plots of the failing criteria in report.md");
    t->footer("Exit code 0 when every criterion of every run passed, 1 when one failed or a run failed, 130 when "
              "interrupted. Criteria files and the catalogue: docs/testing.md.");
    return t;
}

int test_command(const test_args& a)
{
    const auto entries = find_entries(a.paths);
    const fs::path out = fs::absolute(a.out.empty() ? fs::path("results") / "test" : fs::path(a.out)).lexically_normal();
    auto runs = plan(a, entries, out);
    if (a.list) {
        std::cout << runs.size() << " test drives into " << out.string() << ":\n";
        for (const auto& r : runs) std::cout << "  " << r.name << "\n      " << command_line(r.argv) << "\n";
        return 0;
    }
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec) throw error("cannot create the results folder " + out.string() + ": " + ec.message());
    for (const auto& e : entries) validate_criteria(e, out);

    std::cout << "adas-cosim test: " << runs.size() << " test drives of " << entries.size() << " entries, " << a.jobs
              << " at a time, into " << out.string() << std::endl;
    const auto t0 = std::chrono::steady_clock::now();
    std::size_t done = 0;
    const auto total = std::to_string(runs.size());
    const auto ran = run_jobs(
        runs.size(), a.jobs,
        [&](std::size_t i) {
            auto& r = runs[i];
            fs::create_directories(r.dir, ec);
            if (ec) throw error("cannot create " + r.dir.string() + ": " + ec.message());
            for (const char* f : {"metrics.json", "metrics.md", "summary.json", "results.csv", "verdict.log"})
                fs::remove(r.dir / f, ec);
            return job{r.argv, r.dir / "run.log"};
        },
        [&](std::size_t i, int code, double wall) {
            runs[i].exit_code = code;
            runs[i].wall_s = wall;
            std::cout << "[" << ++done << "/" << total << "] " << runs[i].name << "  "
                      << (code == 0 ? "ran" : "FAILED (exit code " + std::to_string(code) + ")") << "  "
                      << number(wall, "%.1f") << " s" << std::endl;
        },
        "adas-cosim test");
    if (ran.cancelled) return 130;

    // The criteria, all runs at once; a firmware run against the model-in-the-loop run of its seed.
    std::vector<std::size_t> evaluated;
    for (std::size_t i = 0; i < runs.size(); ++i)
        if (runs[i].exit_code == 0) evaluated.push_back(i);
    const auto script = find_script("drive_metrics.py").string();
    const auto judged = run_jobs(
        evaluated.size(), a.jobs,
        [&](std::size_t k) {
            const auto& r = runs[evaluated[k]];
            std::vector<std::string> argv{python_interpreter, script, r.dir.string(), "--criteria",
                                          (r.e->dir / criteria_file).string()};
            if (r.reference >= 0 && runs[r.reference].exit_code == 0)
                argv.insert(argv.end(), {"--reference", runs[r.reference].dir.string()});
            if (!a.no_plots) argv.insert(argv.end(), {"--plots", (r.dir / "criteria").string()});
            return job{argv, r.dir / "verdict.log"};
        },
        [&](std::size_t k, int code, double) { runs[evaluated[k]].verdict_code = code; }, "adas-cosim test");
    if (judged.cancelled) return 130;

    std::vector<std::vector<group_result>> results;
    for (const auto& r : runs) results.push_back(results_of(r));
    const fs::path junit = a.junit.empty() ? out / "junit.xml" : fs::absolute(a.junit);
    write_junit(junit, runs, results);
    write_report(out, runs, results);

    // The verdict table.
    std::size_t width = 10;
    for (const auto& r : runs) width = std::max(width, r.name.size());
    std::cout << "\n";
    bool any_failed = false;
    for (std::size_t i = 0; i < runs.size(); ++i) {
        std::string line = runs[i].name + std::string(width + 2 - runs[i].name.size(), ' ');
        bool failed = false;
        for (const auto& g : results[i]) {
            line += g.group + " " + mark(g.status) + "   ";
            failed = failed || g.status == "fail" || g.status == "error";
        }
        any_failed = any_failed || failed;
        std::cout << (failed ? "FAIL  " : "PASS  ") << line << "\n";
        for (const auto& g : results[i]) {
            if (g.status == "error") std::cout << "        " << g.group << ": " << g.message << "\n";
            for (const auto& c : g.criteria)
                if (c.value("status", "") == "fail")
                    std::cout << "        " << c.value("file", "") << ":" << c.value("line", 0) << ": [" << g.group
                              << "] " << criterion_text(c) << "\n";
        }
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "\nadas-cosim test: " << (any_failed ? "FAILED" : "passed") << " in " << number(wall, "%.1f")
              << " s; " << junit.string() << ", " << (out / "report.md").string() << std::endl;
    return any_failed ? 1 : 0;
}

} // namespace adas::cli
