#include "adas/master/realtime_pacer.h"

#include <thread>

#include "adas/master/execution.h"

namespace adas::master {

void realtime_pacer::started(const execution&)
{
    wall_start_ = std::chrono::steady_clock::now();
}

void realtime_pacer::stepped(const execution& ex)
{
    const auto simulated = ex.time() - ex.start_time();
    const auto target = wall_start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                          std::chrono::duration<double, std::nano>(static_cast<double>(simulated.count()) / speed_));
    const auto now = std::chrono::steady_clock::now();
    if (now < target) std::this_thread::sleep_until(target);
    else if (now - target > ex.base_step()) ++overruns_;
}

} // namespace adas::master
