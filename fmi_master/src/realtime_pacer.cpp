#include "adas/master/realtime_pacer.h"

#include <thread>

#include "adas/master/execution.h"

namespace adas::master {

void realtime_pacer::started(const execution& ex)
{
    restart(ex);
}

void realtime_pacer::restart(const execution& ex)
{
    wall_start_ = std::chrono::steady_clock::now();
    sim_start_ = ex.time();
}

void realtime_pacer::set_speed(const execution& ex, double speed)
{
    speed_ = speed;
    restart(ex);
}

void realtime_pacer::stepped(const execution& ex)
{
    if (!(speed_ > 0)) return;
    const auto simulated = ex.time() - sim_start_;
    const auto target = wall_start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                          std::chrono::duration<double, std::nano>(static_cast<double>(simulated.count()) / speed_));
    const auto now = std::chrono::steady_clock::now();
    if (now < target) std::this_thread::sleep_until(target);
    else if (now - target > ex.base_step()) ++overruns_;
}

} // namespace adas::master
