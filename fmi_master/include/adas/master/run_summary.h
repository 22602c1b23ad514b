#pragma once
/// Run summary: steps, simulated and wall time, real-time factor (wall / simulated), per-FMU doStep times,
/// written as JSON when the run ends (successfully or not).
#include <chrono>
#include <filesystem>
#include <string>

#include "adas/master/observer.h"
#include "adas/master/realtime_pacer.h"

namespace adas::master {

class run_summary : public observer {
public:
    explicit run_summary(std::filesystem::path file) : file_(std::move(file)) {}
    void started(const execution& ex) override;
    void finished(const execution& ex, const std::string& error) override;
    /// Reports the pacer's overrun count as "realtime_overruns".
    void track(const realtime_pacer& pacer) { pacer_ = &pacer; }

private:
    std::filesystem::path file_;
    std::chrono::steady_clock::time_point wall_start_;
    const realtime_pacer* pacer_ = nullptr;
};

} // namespace adas::master
