#pragma once
/// Real-time pacing: after each base step, sleeps until wall time catches up with simulated time
/// (times `speed`); a step that ends later than one base step behind wall time is an overrun.
#include <chrono>
#include <cstdint>

#include "adas/core/time.h"
#include "adas/master/observer.h"

namespace adas::master {

class realtime_pacer : public observer {
public:
    /// speed 1 = real time, 2 = twice as fast as real time; 0 = as fast as possible (no pacing).
    explicit realtime_pacer(double speed = 1.0) : speed_(speed) {}
    void started(const execution& ex) override;
    void stepped(const execution& ex) override;
    std::uint64_t overruns() const { return overruns_; }
    /// The speed now.
    double speed() const { return speed_; }
    /// Changes the speed from the execution's present time on (the live view's speed buttons); call between steps.
    void set_speed(const execution& ex, double speed);
    /// Pacing starts afresh at the execution's present time (after a pause), so the run neither races nor overruns.
    void restart(const execution& ex);

private:
    double speed_;
    std::chrono::steady_clock::time_point wall_start_;
    sim_time sim_start_{};
    std::uint64_t overruns_ = 0;
};

} // namespace adas::master
