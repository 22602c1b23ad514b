#include "adas/live/live_view.h"

#include <thread>

#include <nlohmann/json.hpp>

#include "adas/core/error.h"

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
    } else if (cmd == "drive") {
        drive_command d;
        auto field = [&](const char* key, std::optional<double>& to) {
            if (j.contains(key) && j[key].is_number()) to = j[key].get<double>();
        };
        field("throttle", d.throttle);
        field("brake", d.brake);
        field("steer", d.steer);
        field("lka_mode", d.lka_mode);
        field("lane_select", d.lane_select);
        field("gear", d.gear);
        std::lock_guard lock(drive_mutex_);
        drive_ = d;
    } else ++rejected_;
}

std::optional<live_control::drive_command> live_control::take_drive()
{
    std::lock_guard lock(drive_mutex_);
    auto d = std::move(drive_);
    drive_.reset();
    return d;
}

std::optional<double> live_control::take_speed()
{
    if (!speed_pending_.exchange(false)) return std::nullopt;
    return speed_.load();
}

live_view::live_view(master::execution& ex, live_server& server, live_control& control, master::realtime_pacer& pacer,
                     const std::atomic<bool>* cancel, live_view_options options)
    : server_(server), control_(control), pacer_(pacer), cancel_(cancel), options_(std::move(options)), ex_(ex)
{
    if (!options_.drive_component.empty()) {
        bool any = false;
        for (const char* var : {"ext_throttle", "ext_brake", "ext_steer", "ext_lka_mode", "ext_lane_select", "ext_gear_cmd"}) {
            const std::string name = options_.drive_component + "." + var;
            const auto* slave = [&]() -> const master::slave* {
                for (const auto& s : ex.model().slaves)
                    if (s.name == options_.drive_component) return &s;
                return nullptr;
            }();
            if (slave && slave->fmu->description().find(var)) {
                drive_inputs_.emplace_back(ex.add_external_input(name));
                any = true;
            } else drive_inputs_.emplace_back();
        }
        if (!any)
            throw error("live view: component '" + options_.drive_component +
                        "' has no ext_throttle/ext_brake/ext_steer/ext_lka_mode/ext_lane_select/ext_gear_cmd inputs to drive");
    }
    // A system without SUMO traffic or the VP (or older FMUs): the page shows no vehicles, lights or loads.
    auto probe = [&](const std::string& name) -> std::optional<master::probe> {
        if (name.empty()) return std::nullopt;
        try {
            return ex.add_probe(name);
        } catch (const std::exception&) {
            return std::nullopt;
        }
    };
    vehicles_ = probe(options_.vehicles_variable);
    tls_ = probe(options_.tls_variable);
    for (const auto& name : options_.local_signals)
        if (auto p = probe(name); p && p->type != fmi::var_type::string) locals_.push_back(*p);
}

void live_view::apply_controls(const master::execution& ex)
{
    if (const auto s = control_.take_speed()) pacer_.set_speed(ex, *s);
    const auto d = control_.take_drive();
    if (!d || drive_inputs_.empty()) return;
    const std::optional<double>* values[] = {&d->throttle, &d->brake, &d->steer, &d->lka_mode, &d->lane_select, &d->gear};
    for (std::size_t i = 0; i < drive_inputs_.size(); ++i)
        if (drive_inputs_[i] && *values[i]) ex_.set_external(*drive_inputs_[i], **values[i]);
}

bool live_view::frame_due() const
{
    return clock::now() >= next_frame_wall_;
}

void live_view::started(const master::execution& ex)
{
    wall_start_ = clock::now();
    next_frame_wall_ = wall_start_;
    // Started paused (--live-paused): the page shows t = 0 until a resume.
    hold_while_paused(ex);
    if (frame_due()) publish(ex, "running");
}

void live_view::stepped(const master::execution& ex)
{
    apply_controls(ex);
    hold_while_paused(ex);
    if (frame_due()) publish(ex, "running");
}

void live_view::hold_while_paused(const master::execution& ex)
{
    if (!control_.paused()) return;
    // Hold the co-simulation between two steps; frames keep coming so the page shows the pause.
    while (control_.paused() && !(cancel_ && cancel_->load())) {
        if (frame_due()) publish(ex, "paused");
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        apply_controls(ex);
    }
    pacer_.restart(ex);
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
    // As summary.json and the progress bar define it: wall per simulated time (< 1 is faster than real time).
    j["rtf"] = sim_dt > 0 ? wall_dt / sim_dt : 0.0;
    j["speed"] = pacer_.speed();
    j["clients"] = server_.clients();
    auto& sig = j["signals"] = nlohmann::json::object();
    auto sample = [&](const master::probe& p) {
        switch (p.type) {
        case fmi::var_type::real: sig[p.name] = ex.real(p); break;
        case fmi::var_type::integer: sig[p.name] = ex.integer(p); break;
        case fmi::var_type::boolean: sig[p.name] = ex.boolean(p) ? 1 : 0; break;
        default: break;
        }
    };
    for (const auto& p : ex.probes()) sample(p);
    for (const auto& p : locals_) sample(p);
    if (vehicles_) j["vehicles"] = ex.string(*vehicles_);
    if (tls_) j["tls"] = ex.string(*tls_);
    if (!drive_inputs_.empty()) j["driving"] = true;
    if (!error.empty()) j["error"] = error;
    server_.publish(j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
    // Frames on a fixed wall-clock grid (a late frame does not push the next ones back), so the rate is the
    // configured one and not one base step less; after a long stall the grid restarts from now.
    next_frame_wall_ += options_.frame_interval;
    if (next_frame_wall_ <= now) next_frame_wall_ = now + options_.frame_interval;
    history_.emplace_back(now, ex.time());
}

} // namespace adas::live
