#pragma once
// Helpers shared by the benchmarks that time individual steps: thread pinning and a latency summary.
#include <sched.h>

#include <algorithm>
#include <thread>
#include <vector>

namespace adas::bench {

/// Pins the calling thread to `cpu`, or lets it run on every CPU again with -1.
inline void pin_self(int cpu)
{
    cpu_set_t set;
    CPU_ZERO(&set);
    if (cpu >= 0) CPU_SET(cpu, &set);
    else
        for (unsigned c = 0; c < std::max(1u, std::thread::hardware_concurrency()); ++c) CPU_SET(c, &set);
    sched_setaffinity(0, sizeof set, &set);
}

/// Mean, median and 99th percentile of a set of times in µs.
struct stats {
    double mean_us = 0, median_us = 0, p99_us = 0;
};

inline stats summarise(std::vector<double> us)
{
    stats s;
    if (us.empty()) return s;
    std::sort(us.begin(), us.end());
    double sum = 0;
    for (double u : us) sum += u;
    s.mean_us = sum / static_cast<double>(us.size());
    s.median_us = us[us.size() / 2];
    s.p99_us = us[std::min(us.size() - 1, us.size() * 99 / 100)];
    return s;
}

} // namespace adas::bench
