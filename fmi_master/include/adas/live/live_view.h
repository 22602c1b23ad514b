#pragma once
/// The live view of a run: an observer that samples the execution at a wall-clock frame rate and publishes JSON
/// frames through the live_server, and the controls (pause, resume, speed) that browsers send back.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "adas/live/live_server.h"
#include "adas/master/execution.h"
#include "adas/master/observer.h"
#include "adas/master/realtime_pacer.h"

namespace adas::live {

/// What browsers asked for, written by server threads, read by the co-simulation thread between steps.
/// Messages (JSON text): {"cmd":"pause"}, {"cmd":"resume"}, {"cmd":"speed","value":S} with S > 0 simulated seconds
/// per wall second, or 0 for as fast as possible, and {"cmd":"drive", "throttle", "brake", "steer", "lka_mode",
/// "lane_select", "gear"} (each optional; numbers). Anything else is counted as rejected and otherwise ignored.
class live_control {
public:
    /// The page's driving controls (a field the message did not have stays empty).
    struct drive_command {
        std::optional<double> throttle, brake, steer, lka_mode, lane_select, gear;
    };
    /// Parses one message; never throws.
    void handle(const std::string& message);
    /// True while a pause is requested.
    bool paused() const { return paused_.load(); }
    /// A speed requested since the last call, once.
    std::optional<double> take_speed();
    /// The newest drive command since the last call, once.
    std::optional<drive_command> take_drive();
    /// Messages that were not a known command.
    std::uint64_t rejected() const { return rejected_.load(); }

private:
    std::mutex drive_mutex_;
    std::optional<drive_command> drive_;
    std::atomic<bool> paused_{false};
    std::atomic<bool> speed_pending_{false};
    std::atomic<double> speed_{1.0};
    std::atomic<std::uint64_t> rejected_{0};
};

/// How often and what the live view samples.
struct live_view_options {
    std::chrono::milliseconds frame_interval{40}; ///< wall time between frames (25 frames/s)
    std::string vehicles_variable = "traffic.vehicle_states"; ///< String output with the background vehicles
    std::string drive_component; ///< the driver component whose ext_* inputs the page's drive commands set; empty: none
    /// Unrecorded variables (locals such as vp.fmu's `ecu1_mips`) sampled into "signals" too; unknown names skipped.
    std::vector<std::string> local_signals;
    /// String variable with every traffic light's state (traffic.fmu's `tls_states`), sent as "tls"; empty: none.
    std::string tls_variable = "traffic.tls_states";
};

/// Publishes a frame after the first step that ends at or after the next point of a wall-clock grid of one frame
/// interval, so the browser sees 25 frames/s whatever the step size; while paused it keeps the co-simulation thread
/// inside stepped() and publishes frames of the frozen state. Put it before the pacer in the observer list.
///
/// A frame: {"type":"frame", "frame":N, "state":"running"|"paused"|"finished"|"failed", "t":sim_s, "stop":s,
/// "wall":s, "rtf":simulated/wall seconds over the last second of wall time, "speed":S (0: unpaced), "steps":N,
/// "signals":{"component.variable": number, ...} (every recorded Real/Integer/Boolean probe and the local_signals),
/// "vehicles":"<vehicles_variable's text>", "tls":"<tls_variable's text>" (when the system has them),
/// "driving":true (with a drive component),
/// "error":"..." (state failed)}.
class live_view : public master::observer {
public:
    /// Adds the probes of `options.vehicles_variable`, `tls_variable` and `local_signals` the execution has, and the
    /// drive component's ext_throttle,
    /// ext_brake, ext_steer, ext_lka_mode, ext_lane_select and ext_gear_cmd as external inputs (before
    /// initialisation; throws adas::error when the drive component has none of them).
    live_view(master::execution& ex, live_server& server, live_control& control, master::realtime_pacer& pacer,
              const std::atomic<bool>* cancel = nullptr, live_view_options options = {});
    void started(const master::execution& ex) override;
    void stepped(const master::execution& ex) override;
    void finished(const master::execution& ex, const std::string& error) override;
    /// Frames published so far.
    std::uint64_t frames() const { return frame_; }

private:
    void publish(const master::execution& ex, const char* state, const std::string& error = {});
    void hold_while_paused(const master::execution& ex);
    bool frame_due() const;
    void apply_controls(const master::execution& ex);

    live_server& server_;
    live_control& control_;
    master::realtime_pacer& pacer_;
    const std::atomic<bool>* cancel_;
    live_view_options options_;
    std::optional<master::probe> vehicles_, tls_;
    std::vector<master::probe> locals_;
    master::execution& ex_;
    /// The drive inputs, in the order of drive_command's fields (absent ones empty).
    std::vector<std::optional<master::external_input>> drive_inputs_;
    std::uint64_t frame_ = 0;
    std::chrono::steady_clock::time_point wall_start_, next_frame_wall_;
    std::deque<std::pair<std::chrono::steady_clock::time_point, sim_time>> history_; ///< frames of the last second, for rtf
    std::string json_;
};

} // namespace adas::live
