// Drive log writing and strict reading (docs/driver.md "Drive log").
#include "adas/driver/drive_log.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "adas/core/error.h"

namespace adas::driver {
namespace {

constexpr const char* columns = "time_ns throttle brake steer_driver lka_mode lane_select gear_cmd";
constexpr std::size_t n_columns = 7;

void append_real(std::string& out, double v)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    out += buf;
}

std::vector<std::string> split(const std::string& s)
{
    std::vector<std::string> w;
    std::istringstream in(s);
    for (std::string t; in >> t;) w.push_back(t);
    return w;
}

} // namespace

std::string format_drive_row(const drive_sample& s)
{
    std::string out = std::to_string(s.time.time_since_epoch().count());
    for (double v : {s.throttle, s.brake, s.steer_driver}) {
        out += ' ';
        append_real(out, v);
    }
    for (int v : {s.lka_mode, s.lane_select, s.gear_cmd}) {
        out += ' ';
        out += std::to_string(v);
    }
    return out;
}

drive_log parse_drive_log(const std::string& text, const std::string& file)
{
    drive_log log;
    log.file = file;
    bool have_version = false, have_step = false, have_columns = false;
    std::size_t pos = 0;
    int line = 0;
    while (pos < text.size()) {
        ++line;
        const std::size_t nl = text.find('\n', pos);
        const bool complete = nl != std::string::npos;
        std::string raw = text.substr(pos, complete ? nl - pos : std::string::npos);
        pos = complete ? nl + 1 : text.size();
        if (!raw.empty() && raw.back() == '\r') raw.pop_back();
        auto fail = [&](const std::string& msg) { throw error(at_location(file, line, printable(msg))); };
        if (!raw.empty() && raw[0] == '#') {
            if (!log.rows.empty()) fail("header line after the first row");
            const auto w = split(raw.substr(1));
            if (w.empty()) continue;
            const std::string& key = w[0];
            std::string rest = raw.substr(raw.find(key) + key.size()); // the value: everything after the key
            rest.erase(0, rest.find_first_not_of(" \t"));
            rest.erase(rest.find_last_not_of(" \t") + 1);
            if (key == "adas-drive-log") {
                if (w.size() != 2) fail("expected '# adas-drive-log VERSION'");
                char* end = nullptr;
                const long v = std::strtol(w[1].c_str(), &end, 10);
                if (*end != '\0') fail("format version '" + w[1] + "' is not an integer");
                if (v != drive_log_version)
                    fail("drive log format version " + w[1] + " is not supported (this driver reads version " +
                         std::to_string(drive_log_version) + "; record the drive again)");
                log.header.version = static_cast<int>(v);
                have_version = true;
            } else if (key == "step_ns") {
                char* end = nullptr;
                const long long v = w.size() == 2 ? std::strtoll(w[1].c_str(), &end, 10) : 0;
                if (w.size() != 2 || *end != '\0' || v <= 0) fail("step_ns must be a positive integer (nanoseconds)");
                log.header.step = sim_duration{v};
                have_step = true;
            } else if (key == "scenario") {
                log.header.scenario = rest;
            } else if (key == "seed") {
                char* end = nullptr;
                const unsigned long long v = w.size() == 2 ? std::strtoull(w[1].c_str(), &end, 10) : 0;
                if (w.size() != 2 || *end != '\0') fail("seed must be an unsigned integer");
                log.header.seed = v;
            } else if (key == "fmu") {
                log.header.fmu_version = rest;
            } else if (key == "columns") {
                if (rest != columns) fail("columns '" + rest + "' are not those of version 1: '" + columns + "'");
                have_columns = true;
            } // other keys: comments, ignored
            continue;
        }
        if (!have_version) fail("not a drive log: the first header line must be '# adas-drive-log " +
                                std::to_string(drive_log_version) + "'");
        if (!have_step) fail("the header has no step_ns line");
        if (!have_columns) fail("the header has no columns line");
        const std::size_t row = log.rows.size();
        const std::string where = "row " + std::to_string(row) + ": ";
        if (raw.empty()) {
            if (!complete) break;
            fail(where + "empty line (a drive log has no blank lines)");
        }
        if (log.rows.empty()) log.first_row_line = line;
        const auto w = split(raw);
        if (!complete)
            fail(where + "the last row has no newline: the log is truncated (the recording was cut short); "
                         "replay only complete logs");
        if (w.size() != n_columns)
            fail(where + std::to_string(w.size()) + " values, expected " + std::to_string(n_columns) + " (" + columns + ")");
        drive_sample s;
        {
            errno = 0;
            char* end = nullptr;
            const long long t = std::strtoll(w[0].c_str(), &end, 10);
            if (*end != '\0' || errno == ERANGE) fail(where + "time_ns '" + w[0] + "' is not an integer");
            s.time = sim_time{sim_duration{t}};
        }
        static const char* const names[] = {"time_ns", "throttle", "brake", "steer_driver", "lka_mode", "lane_select", "gear_cmd"};
        double* reals[] = {&s.throttle, &s.brake, &s.steer_driver};
        for (std::size_t k = 0; k < 3; ++k) {
            // No ERANGE check: glibc sets it for subnormal results, which are exact; overflow gives ±inf.
            char* end = nullptr;
            const double v = std::strtod(w[k + 1].c_str(), &end);
            if (*end != '\0' || !std::isfinite(v))
                fail(where + names[k + 1] + " '" + w[k + 1] + "' is not a finite number");
            *reals[k] = v;
        }
        int* ints[] = {&s.lka_mode, &s.lane_select, &s.gear_cmd};
        for (std::size_t k = 0; k < 3; ++k) {
            errno = 0;
            char* end = nullptr;
            const long v = std::strtol(w[k + 4].c_str(), &end, 10);
            if (*end != '\0' || errno == ERANGE || v < -1000 || v > 1000)
                fail(where + names[k + 4] + " '" + w[k + 4] + "' is not a small integer");
            *ints[k] = static_cast<int>(v);
        }
        if (!log.rows.empty() && s.time - log.rows.back().time != log.header.step)
            fail(where + "time " + w[0] + " ns does not follow the previous row's " +
                 std::to_string(log.rows.back().time.time_since_epoch().count()) + " ns by step_ns " +
                 std::to_string(log.header.step.count()));
        log.rows.push_back(s);
    }
    if (!have_version) throw error(file + ": not a drive log (no '# adas-drive-log' header; empty file?)");
    if (log.rows.empty()) throw error(file + ": the drive log has no rows");
    return log;
}

drive_log load_drive_log(const std::filesystem::path& file)
{
    std::ifstream in(file, std::ios::binary);
    if (!in) throw error("cannot read drive log " + file.string() + " (check the driver's drive_log parameter)");
    std::ostringstream s;
    s << in.rdbuf();
    return parse_drive_log(s.str(), file.string());
}

drive_log_writer::drive_log_writer(const std::filesystem::path& file, const drive_log_header& h) : path_(file.string())
{
    f_ = std::fopen(path_.c_str(), "w");
    if (!f_)
        throw error("cannot create drive log " + path_ + ": " + std::strerror(errno) +
                    " (check the driver's drive_log parameter and that its directory exists)");
    std::fprintf(f_, "# adas-drive-log %d\n# step_ns %lld\n# scenario %s\n# seed %llu\n# fmu %s\n# columns %s\n",
                 drive_log_version, static_cast<long long>(h.step.count()), h.scenario.c_str(),
                 static_cast<unsigned long long>(h.seed), h.fmu_version.c_str(), columns);
}

drive_log_writer::~drive_log_writer()
{
    if (f_) std::fclose(f_);
}

void drive_log_writer::write(const drive_sample& s)
{
    const std::string row = format_drive_row(s) + "\n";
    if (std::fwrite(row.data(), 1, row.size(), f_) != row.size() || std::fflush(f_) != 0)
        throw error("cannot write drive log " + path_ + ": " + std::strerror(errno));
}

} // namespace adas::driver
