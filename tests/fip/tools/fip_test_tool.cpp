// fip-test-tool: a small FIP tool for the adapter's tests and benchmark (tests/fip/tools/echo.json). It echoes its
// inputs, and misbehaves on request so that the adapter's failure handling can be tested:
//   --crash-at T     abort() in the step that starts at t >= T (a crash mid-step: SIGABRT, stderr message)
//   --hang-at T      sleep forever in that step (a hung tool: the adapter's time-out)
//   --garbage-at T   write bytes that are not FIP onto the connection in that step
//   --exit-at-start  print an error and exit 3 before connecting (a tool that dies at start-up)
//   --work-us N      sleep N µs in every step (a tool that computes; lets overlapped steps show)
//   --spin-us N      busy-wait N µs in every step
//   --throw-at T     throw adas::error in that step (a tool's own error: fmi2Error with its message)
// Also built as the in-process libraries libfip-test-fip.so and libfip-test-once-fip.so (one instance per process),
// which take --work-us, --spin-us, --throw-at and --crash-at.
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <thread>

#include "adas/fip/in_process.h"
#include "adas/fip/tool.h"

namespace {

struct misbehaviour {
    std::optional<double> crash_at, hang_at, garbage_at, throw_at;
    long work_us = 0, spin_us = 0;
};

class echo_tool final : public adas::fip::tool {
public:
    explicit echo_tool(misbehaviour m) : tool("echo"), m_(m) {}
    adas::fip::connection* conn = nullptr; // for --garbage-at

    void declare(adas::fip::variables& v) override
    {
        v.bind("u", u_).input();
        v.bind("gain", gain_).parameter();
        v.bind("y", y_).output();
        v.bind("t", t_).output();
        v.bind("scratch", scratch_).local();
        v.bind("inc", inc_).input();
        v.bind("n", n_).output();
        v.bind("enable", enable_).input();
        v.bind("flag", flag_).output();
        v.bind("prefix", prefix_).input();
        v.bind("text", text_).output();
    }

    void exit_initialization() override { outputs(); }

    void step(adas::sim_time t, adas::sim_duration h) override
    {
        const double now = adas::to_seconds(t);
        if (m_.crash_at && now >= *m_.crash_at - 1e-12) {
            std::fprintf(stderr, "fip-test-tool: crashing on purpose at t=%g\n", now);
            std::fflush(stderr);
            std::abort();
        }
        if (m_.hang_at && now >= *m_.hang_at - 1e-12) {
            std::fprintf(stderr, "fip-test-tool: hanging on purpose at t=%g\n", now);
            std::fflush(stderr);
            for (;;) ::pause();
        }
        if (m_.garbage_at && now >= *m_.garbage_at - 1e-12 && conn) {
            std::fprintf(stderr, "fip-test-tool: writing garbage on purpose at t=%g\n", now);
            std::fflush(stderr);
            conn->send_raw("HTTP/1.1 200 OK\r\n\r\n\x01\x02garbage");
        }
        if (m_.throw_at && now >= *m_.throw_at - 1e-12)
            throw adas::error("failing on purpose at t=" + std::to_string(now) + " (--throw-at)");
        if (m_.work_us > 0) std::this_thread::sleep_for(std::chrono::microseconds(m_.work_us));
        if (m_.spin_us > 0) {
            const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(m_.spin_us);
            while (std::chrono::steady_clock::now() < until) {
            }
        }
        scratch_ = u_;
        if (enable_) n_ += inc_;
        t_ = adas::to_seconds(t + h);
        outputs();
    }

private:
    void outputs()
    {
        y_ = gain_ * u_;
        flag_ = !enable_;
        text_ = prefix_ + std::to_string(n_);
    }

    misbehaviour m_;
    double u_ = 0, gain_ = 1, y_ = 0, t_ = 0, scratch_ = 0;
    std::int32_t inc_ = 1, n_ = 0;
    bool enable_ = true, flag_ = false;
    std::string prefix_ = "n=", text_;
};

double number(const char* option, const char* text)
{
    char* end = nullptr;
    const double v = std::strtod(text, &end);
    if (!text || end == text || *end) {
        std::fprintf(stderr, "fip-test-tool: %s needs a number, got '%s'\n", option, text ? text : "");
        std::exit(2);
    }
    return v;
}

#ifdef ADAS_FIP_MODULE
std::unique_ptr<adas::fip::tool> make_echo(const std::vector<std::string>& args)
{
    misbehaviour m;
    for (std::size_t i = 0; i < args.size(); ++i) {
        // In the importer's process: a bad value is an exception, not exit().
        const std::string option = args[i];
        const auto num = [&] {
            char* end = nullptr;
            const std::string v = i + 1 < args.size() ? args[++i] : "";
            const double x = std::strtod(v.c_str(), &end);
            if (v.empty() || *end) throw adas::error(option + " needs a number, got '" + v + "'");
            return x;
        };
        if (args[i] == "--work-us") m.work_us = static_cast<long>(num());
        else if (args[i] == "--spin-us") m.spin_us = static_cast<long>(num());
        else if (args[i] == "--throw-at") m.throw_at = num();
        else if (args[i] == "--crash-at") m.crash_at = num(); // abort() in the importer's process
        else throw adas::error("unknown argument '" + args[i] + "' (the in-process echo takes --work-us, --spin-us, --throw-at, --crash-at)");
    }
    return std::make_unique<echo_tool>(m);
}
#endif

} // namespace

#ifndef ECHO_MAX_INSTANCES
#define ECHO_MAX_INSTANCES 0
#endif
ADAS_FIP_MODULE_ENTRY("echo", make_echo, ECHO_MAX_INSTANCES)

int main(int argc, char** argv)
{
    adas::fip::serve_options options;
    try {
        options = adas::fip::extract_serve_options(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fip-test-tool: %s\n", e.what());
        return 2;
    }
    misbehaviour m;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const char* value = i + 1 < argc ? argv[i + 1] : nullptr;
        if (a == "--crash-at") m.crash_at = number("--crash-at", value), ++i;
        else if (a == "--hang-at") m.hang_at = number("--hang-at", value), ++i;
        else if (a == "--garbage-at") m.garbage_at = number("--garbage-at", value), ++i;
        else if (a == "--work-us") m.work_us = static_cast<long>(number("--work-us", value)), ++i;
        else if (a == "--spin-us") m.spin_us = static_cast<long>(number("--spin-us", value)), ++i;
        else if (a == "--throw-at") m.throw_at = number("--throw-at", value), ++i;
        else if (a == "--exit-at-start") {
            std::fprintf(stderr, "fip-test-tool: exiting at start-up on purpose (--exit-at-start)\n");
            return 3;
        } else {
            std::fprintf(stderr, "fip-test-tool: unknown argument '%s' (see tests/fip/tools/fip_test_tool.cpp)\n",
                         a.c_str());
            return 2;
        }
    }
    echo_tool tool(m);
    if (!m.garbage_at) return adas::fip::serve(tool, options);
    // --garbage-at needs the connection itself: the same as serve(), by hand.
    if (!options.connect_to) {
        std::fprintf(stderr, "fip-test-tool: --garbage-at needs --fip ENDPOINT\n");
        return 2;
    }
    try {
        adas::fip::connection conn = adas::fip::connect(*options.connect_to, options.connect_timeout);
        tool.conn = &conn;
        adas::fip::serve_connection(tool, conn, options.secret);
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fip-test-tool: %s\n", e.what());
        return 1;
    }
}
