#pragma once
/// A one-line progress bar on a terminal: simulated time, percentage, real-time factor; redrawn ≤ 10 times a second.
#include <chrono>
#include <cstdio>

#include "adas/master/execution.h"
#include "adas/master/observer.h"

namespace adas::cli {

class progress_bar : public master::observer {
public:
    void started(const master::execution& ex) override
    {
        wall_start_ = last_ = std::chrono::steady_clock::now();
        draw(ex);
    }
    void stepped(const master::execution& ex) override
    {
        const auto now = std::chrono::steady_clock::now();
        if (now - last_ < std::chrono::milliseconds{100}) return;
        last_ = now;
        draw(ex);
    }
    void finished(const master::execution& ex, const std::string&) override
    {
        draw(ex);
        std::fputc('\n', stderr);
    }

private:
    void draw(const master::execution& ex)
    {
        const double total = to_seconds(ex.stop_time() - ex.start_time());
        const double done = to_seconds(ex.time() - ex.start_time());
        const double frac = total > 0 ? std::min(1.0, done / total) : 1.0;
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
        constexpr int width = 30;
        char bar[width + 1];
        const int filled = static_cast<int>(frac * width);
        for (int i = 0; i < width; ++i) bar[i] = i < filled ? '#' : '.';
        bar[width] = '\0';
        std::fprintf(stderr, "\r[%s] %5.1f%%  t=%.3f/%.3f s  wall %.1f s  RTF %.3f ", bar, 100 * frac, done, total, wall,
                     done > 0 ? wall / done : 0.0);
        std::fflush(stderr);
    }
    std::chrono::steady_clock::time_point wall_start_, last_;
};

} // namespace adas::cli
