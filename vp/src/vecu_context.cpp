#include "adas/vp/vecu_context.h"

#include <cstdio>

namespace adas::vp {

std::string format_time(sim_time t)
{
    const auto ns = t.time_since_epoch().count();
    char buf[48];
    std::snprintf(buf, sizeof buf, "%lld.%06lld ms", static_cast<long long>(ns / 1'000'000),
                  static_cast<long long>(ns % 1'000'000));
    return buf;
}

void vecu_context::log(std::string_view severity, std::string_view who, std::string_view message, sim_time at)
{
    std::string line = "[" + format_time(at) + "] " + name_;
    if (!who.empty()) line += "." + std::string(who);
    line += ": " + std::string(severity) + ": " + std::string(message) + "\n";
    pending_log_ += line;
    if (history_.size() < (1u << 16)) history_ += line; // bounded: tests read it, long runs must not grow
}

std::string vecu_context::take_log()
{
    std::string out;
    if (!pending_log_.empty()) out.swap(pending_log_);
    return out;
}

} // namespace adas::vp
