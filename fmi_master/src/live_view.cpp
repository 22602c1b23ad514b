#include "adas/live/live_view.h"

#include <thread>

#include <nlohmann/json.hpp>

namespace adas::live {

using clock = std::chrono::steady_clock;

void live_control::handle(const std::string& message)
{
    const auto j = nlohmann::json::parse(message, nullptr, false);
    const std::string cmd = j.is_object() && j.contains("cmd") && j["cmd"].is_string() ? j["cmd"].get<std::string>() : "";
    if (cmd == "pause") paused_ = true;
    else if (cmd == "resume") paused_ = false;
    else if (cmd == "speed" && j.contains("value") && j["value"].is_number() && j["value"].get<double>() >= 0) {
        speed_ = j["value"].get<double>();
        speed_pending_ = true;
    } else ++rejected_;
}

std::optional<double> live_control::take_speed()
{
    if (!speed_pending_.exchange(false)) return std::nullopt;
    return speed_.load();
}

live_view::live_view(master::execution& ex, live_server& server, live_control& control, master::realtime_pacer& pacer,
                     const std::atomic<bool>* cancel, live_view_options options)
    : server_(server), control_(control), pacer_(pacer), cancel_(cancel), options_(std::move(options))
{
    if (options_.vehicles_variable.empty()) return;
    try {
        vehicles_ = ex.add_probe(options_.vehicles_variable);
    } catch (const std::exception&) {
        // A system without SUMO traffic (or an older traffic.fmu): the page shows no background vehicles.
    }
}

bool live_view::frame_due() const
{
    return clock::now() - last_frame_wall_ >= options_.frame_interval;
}

void live_view::started(const master::execution& ex)
{
    wall_start_ = clock::now();
    publish(ex, "running");
}

void live_view::stepped(const master::execution& ex)
{
    if (const auto s = control_.take_speed()) pacer_.set_speed(ex, *s);
    if (control_.paused()) {
        // Hold the co-simulation between two steps; frames keep coming so the page shows the pause.
        while (control_.paused() && !(cancel_ && cancel_->load())) {
            if (frame_due()) publish(ex, "paused");
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
            if (const auto s = control_.take_speed()) pacer_.set_speed(ex, *s);
        }
        pacer_.restart(ex);
    }
    if (frame_due()) publish(ex, "running");
}

void live_view::finished(const master::execution& ex, const std::string& error)
{
    publish(ex, error.empty() ? "finished" : "failed", error);
}

void live_view::publish(const master::execution& ex, const char* state, const std::string& error)
{
    const auto now = clock::now();
    // The real-time factor over about one second: per frame interval it jitters with every traffic step.
    while (history_.size() > 1 && now - history_[1].first >= std::chrono::seconds(1)) history_.pop_front();
    const double wall_dt = history_.empty() ? 0.0 : std::chrono::duration<double>(now - history_.front().first).count();
    const double sim_dt = history_.empty() ? 0.0 : to_seconds(ex.time() - history_.front().second);
    nlohmann::json j;
    j["type"] = "frame";
    j["frame"] = ++frame_;
    j["state"] = state;
    j["system"] = ex.system_name();
    j["t"] = to_seconds(ex.time());
    j["stop"] = to_seconds(ex.stop_time());
    j["steps"] = ex.steps();
    j["wall"] = std::chrono::duration<double>(now - wall_start_).count();
    j["rtf"] = wall_dt > 0 ? sim_dt / wall_dt : 0.0;
    j["speed"] = pacer_.speed();
    j["clients"] = server_.clients();
    auto& sig = j["signals"] = nlohmann::json::object();
    for (const auto& p : ex.probes()) {
        switch (p.type) {
        case fmi::var_type::real: sig[p.name] = ex.real(p); break;
        case fmi::var_type::integer: sig[p.name] = ex.integer(p); break;
        case fmi::var_type::boolean: sig[p.name] = ex.boolean(p) ? 1 : 0; break;
        default: break;
        }
    }
    if (vehicles_) j["vehicles"] = ex.string(*vehicles_);
    if (!error.empty()) j["error"] = error;
    server_.publish(j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
    last_frame_wall_ = now;
    history_.emplace_back(now, ex.time());
}

} // namespace adas::live
