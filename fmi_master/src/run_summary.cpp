#include "adas/master/run_summary.h"

#include <fstream>

#include <nlohmann/json.hpp>

#include "adas/core/error.h"
#include "adas/master/execution.h"

namespace adas::master {

void run_summary::started(const execution&)
{
    wall_start_ = std::chrono::steady_clock::now();
}

void run_summary::finished(const execution& ex, const std::string& error)
{
    using nlohmann::json;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
    const double simulated = to_seconds(ex.time() - ex.start_time());
    json j;
    j["system"] = ex.system_name();
    j["status"] = error.empty() ? "ok" : "error";
    if (!error.empty()) j["error"] = error;
    j["algorithm"] = ex.algo().name();
    j["threads"] = ex.algo().threads();
    j["base_step_s"] = to_seconds(ex.base_step());
    j["steps"] = ex.steps();
    j["start_s"] = to_seconds(ex.start_time());
    j["stop_s"] = to_seconds(ex.stop_time());
    j["simulated_s"] = simulated;
    j["wall_s"] = wall;
    // As the product defines it: wall time per simulated time (< 1 is faster than real time).
    j["real_time_factor"] = simulated > 0 ? wall / simulated : 0.0;
    json fmus = json::object();
    for (std::size_t i = 0; i < ex.model().slaves.size(); ++i) {
        const auto& s = ex.model().slaves[i];
        json f;
        f["step_multiple"] = s.step_multiple;
        f["steps"] = s.stats.steps;
        f["mean_do_step_us"] = s.stats.steps ? 1e-3 * static_cast<double>(s.stats.total_ns) / static_cast<double>(s.stats.steps) : 0.0;
        f["max_do_step_us"] = 1e-3 * static_cast<double>(s.stats.max_ns);
        f["asynchronous"] = s.fmu->asynchronous();
        f["schedule"] = ex.algo().schedule_of(i);
        fmus[s.name] = f;
    }
    j["fmus"] = fmus;
    // The last published value of every recorded variable: totals such as traffic.collisions or
    // traffic.teleports are read here without opening the CSV.
    json last = json::object();
    for (const auto& p : ex.probes()) {
        switch (p.type) {
        case fmi::var_type::real: last[p.name] = ex.real(p); break;
        case fmi::var_type::boolean: last[p.name] = ex.boolean(p); break;
        case fmi::var_type::string: last[p.name] = ex.string(p); break;
        default: last[p.name] = ex.integer(p); break;
        }
    }
    j["final_values"] = last;
    if (pacer_) j["realtime_overruns"] = pacer_->overruns();
    // Serialised before the file is opened, and with invalid UTF-8 replaced: an error message quoting a binary
    // byte of some input must not cost the summary itself (docs/failure.md: a summary on every exit).
    const std::string text = j.dump(2, ' ', false, json::error_handler_t::replace) + '\n';
    std::ofstream out(file_);
    out << text;
    out.close();
    if (!out) {
        std::string what = "cannot write the run summary " + file_.string() + " (is the disk full, or is it a directory?)";
        if (!error.empty()) what += "; the run itself failed: " + error;
        throw adas::error(what);
    }
}

} // namespace adas::master
