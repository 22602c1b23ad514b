#include "adas/vp/can_log.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>

#include "adas/core/error.h"

namespace adas::vp {

namespace {

bool hex_digits(const std::string& s)
{
    return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isxdigit(c) != 0; });
}

} // namespace

std::vector<logged_frame> read_candump(const std::filesystem::path& file, const std::string& bus)
{
    std::ifstream in(file);
    if (!in) throw error(file.string() + ": cannot read the CAN log (candump -l format: \"(1.000250) can0 123#DEADBEEF\")");
    std::vector<logged_frame> out;
    std::string line;
    std::size_t n = 0;
    while (std::getline(in, line)) {
        ++n;
        if (line.empty() || line[0] == '#') continue;
        auto fail = [&](const std::string& why) {
            throw error(file.string() + ":" + std::to_string(n) + ": " + why + " in '" + line +
                        "' (candump -l format: \"(SECONDS) BUS ID#DATA\")");
        };
        const auto close = line.find(')');
        if (line[0] != '(' || close == std::string::npos) fail("no (time)");
        const std::string secs = line.substr(1, close - 1);
        const auto dot = secs.find('.');
        if (dot == std::string::npos || secs.find_first_not_of("0123456789.") != std::string::npos) fail("a bad time");
        // Integer nanoseconds from the decimal text: no rounding through a double.
        std::string frac = secs.substr(dot + 1);
        if (frac.size() > 9) fail("more than 9 decimals");
        frac.resize(9, '0');
        const long long ns = std::stoll(secs.substr(0, dot)) * 1'000'000'000ll + std::stoll(frac);
        std::size_t p = close + 1;
        while (p < line.size() && line[p] == ' ') ++p;
        const auto space = line.find(' ', p);
        if (space == std::string::npos) fail("no frame");
        const std::string name = line.substr(p, space - p);
        const std::string f = line.substr(space + 1, line.find_first_of(" \r", space + 1) - space - 1);
        const auto hash = f.find('#');
        if (hash == std::string::npos) fail("no '#'");
        const std::string id = f.substr(0, hash), data = f.substr(hash + 1);
        if (!hex_digits(id) || (id.size() != 3 && id.size() != 8)) fail("a bad identifier");
        logged_frame lf;
        lf.at = sim_time{sim_duration{ns}};
        lf.frame.id = static_cast<std::uint32_t>(std::strtoul(id.c_str(), nullptr, 16));
        lf.frame.extended = id.size() == 8;
        if (data == "R" || (data.size() == 2 && data[0] == 'R')) {
            lf.frame.remote = true;
            lf.frame.dlc = data.size() == 2 ? static_cast<std::uint8_t>(data[1] - '0') : 0;
        } else {
            if (data.size() % 2 || data.size() > 16 || (!data.empty() && !hex_digits(data))) fail("bad data bytes");
            lf.frame.dlc = static_cast<std::uint8_t>(data.size() / 2);
            for (std::size_t i = 0; i < lf.frame.dlc; ++i)
                lf.frame.data[i] = static_cast<std::uint8_t>(std::strtoul(data.substr(2 * i, 2).c_str(), nullptr, 16));
        }
        if (bus.empty() || name == bus) out.push_back(lf);
    }
    return out;
}

can_log_player::can_log_player(std::vector<logged_frame> log, const std::set<std::pair<std::uint32_t, bool>>& ids,
                               const can_bus& bus, sim_duration quantum)
{
    if (quantum.count() <= 0) throw error("CAN log replay: the quantum must be positive");
    // The log's times are microseconds: a start on a boundary may read up to 0.5 µs before it.
    const sim_duration slack = std::chrono::microseconds(1);
    for (const auto& l : log) {
        if (!ids.count({l.frame.id, l.frame.extended})) continue;
        const sim_duration start = l.at.time_since_epoch() - bus.frame_duration(l.frame) + slack;
        const sim_time requested{sim_duration{std::max<long long>(0, start.count() / quantum.count() * quantum.count())}};
        frames_.push_back({l.frame, requested, static_cast<std::uint32_t>(frames_.size())});
    }
    std::stable_sort(frames_.begin(), frames_.end(),
                     [](const can_tx_request& a, const can_tx_request& b) { return a.requested < b.requested; });
}

void can_log_player::release_before(sim_time t)
{
    while (next_ < frames_.size() && frames_[next_].requested < t) released_.push_back(frames_[next_++]);
}

std::vector<can_tx_request> can_log_player::take_tx_requests() { return std::exchange(released_, {}); }

} // namespace adas::vp
