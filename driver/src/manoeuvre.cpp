// The manoeuvre file parser (docs/driver.md "Manoeuvre file").
#include "adas/driver/manoeuvre.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "adas/core/error.h"

namespace adas::driver {
namespace {

/// A whole-token number, or an error naming what it should have been.
double number(const std::string& token, const std::string& what, const std::string& file, int line)
{
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (token.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
        throw error(at_location(file, line, "'" + token + "' is not a number (" + what + ")"));
    return v;
}

int mode_value(const std::string& token, int max, const std::string& what, const std::string& file, int line)
{
    const double v = number(token, what, file, line);
    if (v != std::floor(v) || v < 0 || v > max)
        throw error(at_location(file, line, what + " must be an integer 0.." + std::to_string(max) + ", not " + token));
    return static_cast<int>(v);
}

} // namespace

std::vector<manoeuvre> parse_manoeuvres(const std::string& text, const std::string& file)
{
    std::vector<manoeuvre> out;
    std::istringstream in(text);
    std::string raw;
    int line = 0;
    while (std::getline(in, raw)) {
        ++line;
        if (auto hash = raw.find('#'); hash != std::string::npos) raw.erase(hash);
        std::istringstream words(raw);
        std::vector<std::string> w;
        for (std::string s; words >> s;) w.push_back(s);
        if (w.empty()) continue;
        auto fail = [&](const std::string& msg) { throw error(at_location(file, line, msg)); };
        manoeuvre m;
        m.line = line;
        const std::string& trig = w[0];
        if (trig.rfind("t=", 0) == 0) {
            const double t = number(trig.substr(2), "time in seconds after t=", file, line);
            if (t < 0) fail("time " + trig.substr(2) + " s is negative");
            m.time = at_seconds(t);
        } else if (trig.rfind("s=", 0) == 0) {
            m.at_distance = true;
            m.distance = number(trig.substr(2), "distance in metres after s=", file, line);
            if (m.distance < 0) fail("distance " + trig.substr(2) + " m is negative");
        } else {
            fail("'" + trig + "' is not a trigger: start the line with t=SECONDS or s=METRES");
        }
        if (w.size() < 2) fail("no action after " + trig + " (lka_mode, lane_select, throttle, speed or stop)");
        const std::string& act = w[1];
        auto want = [&](std::size_t n, const std::string& usage) {
            if (w.size() != n + 2) fail(act + " takes " + std::to_string(n) + " argument(s): " + usage);
        };
        if (act == "lka_mode") {
            want(1, "lka_mode 0|1|2");
            m.action = manoeuvre_action::lka_mode;
            m.mode = mode_value(w[2], 2, "lka_mode", file, line);
        } else if (act == "lane_select") {
            want(1, "lane_select 0|1");
            m.action = manoeuvre_action::lane_select;
            m.mode = mode_value(w[2], 1, "lane_select", file, line);
        } else if (act == "throttle") {
            want(2, "throttle VALUE(0..1) DURATION(s)");
            m.action = manoeuvre_action::throttle_pulse;
            m.value = number(w[2], "throttle value", file, line);
            if (m.value < 0 || m.value > 1) fail("throttle value " + w[2] + " is outside 0..1");
            const double d = number(w[3], "duration in seconds", file, line);
            if (d <= 0) fail("throttle duration " + w[3] + " s must be positive");
            m.duration = from_seconds(d);
        } else if (act == "speed") {
            want(1, "speed M_PER_S|off");
            if (w[2] == "off") {
                m.action = manoeuvre_action::speed_off;
            } else {
                m.action = manoeuvre_action::speed;
                m.value = number(w[2], "target speed in m/s", file, line);
                if (m.value < 0) fail("target speed " + w[2] + " m/s is negative");
            }
        } else if (act == "stop") {
            want(0, "stop");
            m.action = manoeuvre_action::stop;
        } else {
            fail("unknown action '" + act + "' (lka_mode, lane_select, throttle, speed or stop)");
        }
        out.push_back(m);
    }
    return out;
}

std::vector<manoeuvre> load_manoeuvres(const std::filesystem::path& file)
{
    std::ifstream in(file, std::ios::binary);
    if (!in) throw error("cannot read manoeuvre file " + file.string() + " (check the driver's manoeuvres parameter)");
    std::ostringstream s;
    s << in.rdbuf();
    return parse_manoeuvres(s.str(), file.string());
}

} // namespace adas::driver
