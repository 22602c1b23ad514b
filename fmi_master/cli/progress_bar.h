#pragma once
/// Progress of a run on stderr: on a terminal a one-line bar (simulated time, percentage, real-time factor)
/// redrawn ≤ 10 times a second; elsewhere (a log file, CI) a plain line every few seconds, so that a long run is
/// never silent there.
#include <chrono>
#include <cstdio>

#include "adas/master/execution.h"
#include "adas/master/observer.h"

namespace adas::cli {

class progress_bar : public master::observer {
public:
    /// `terminal`: redraw a bar in place; otherwise print a line every `line_period`.
    explicit progress_bar(bool terminal, std::chrono::milliseconds line_period = std::chrono::seconds{5})
        : terminal_(terminal), period_(terminal ? std::chrono::milliseconds{100} : line_period)
    {
    }
    void started(const master::execution& ex) override
    {
        wall_start_ = last_ = std::chrono::steady_clock::now();
        if (terminal_) draw(ex);
    }
    void stepped(const master::execution& ex) override
    {
        const auto now = std::chrono::steady_clock::now();
        if (now - last_ < period_) return;
        last_ = now;
        draw(ex);
    }
    void finished(const master::execution& ex, const std::string&) override
    {
        if (!terminal_) return; // the run's final line follows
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
        const double rtf = done > 0 ? wall / done : 0.0; // wall per simulated second, as summary.json has it
        if (!terminal_) {
            std::fprintf(stderr, "adas-cosim: t=%.3f/%.3f s (%.1f%%), wall %.1f s, real-time factor %.3f\n", done, total,
                         100 * frac, wall, rtf);
            std::fflush(stderr);
            return;
        }
        constexpr int width = 30;
        char bar[width + 1];
        const int filled = static_cast<int>(frac * width);
        for (int i = 0; i < width; ++i) bar[i] = i < filled ? '#' : '.';
        bar[width] = '\0';
        std::fprintf(stderr, "\r[%s] %5.1f%%  t=%.3f/%.3f s  wall %.1f s  RTF %.3f ", bar, 100 * frac, done, total, wall, rtf);
        std::fflush(stderr);
    }
    bool terminal_;
    std::chrono::milliseconds period_;
    std::chrono::steady_clock::time_point wall_start_, last_;
};

} // namespace adas::cli
