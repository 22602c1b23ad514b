#pragma once
/// Real-time pacing: after each base step, sleeps until wall time catches up with simulated time
/// (times `speed`); a step that ends later than one base step behind wall time is an overrun.
#include <chrono>
#include <cstdint>

#include "adas/master/observer.h"

namespace adas::master {

class realtime_pacer : public observer {
public:
    /// speed 1 = real time, 2 = twice as fast as real time.
    explicit realtime_pacer(double speed = 1.0) : speed_(speed) {}
    void started(const execution& ex) override;
    void stepped(const execution& ex) override;
    std::uint64_t overruns() const { return overruns_; }

private:
    double speed_;
    std::chrono::steady_clock::time_point wall_start_;
    std::uint64_t overruns_ = 0;
};

} // namespace adas::master
