// In-process tools (docs/fip.md, "In-process tools"): the adapter loads the tool's library instead of starting it.
// Same frames, same answers, bit for bit; no process; FIP_TRANSPORT / FIP_ISOLATE bring the process back; a
// library that allows one instance per process gets a process for the second; a tool's exception is an fmi2Error.
#include <algorithm>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "adapter_support.h"
#include "adas/core/error.h"
#include "adas/master/execution.h"
#include "adas/ssp/system_structure.h"
#include "support/test_system.h"

using namespace adas;
using namespace std::chrono_literals;
using test::open_fmu;

namespace {

/// Instantiates echo FMU `fmu` as `instance` with logging on, and runs `steps` steps of 10 ms with u = k and a
/// prefix that needs escaping; returns every y and text.
struct echo_trace {
    std::vector<double> y;
    std::vector<std::string> text;
};

echo_trace run_echo(const std::string& fmu, const std::string& instance, test::log_capture& logs, int steps = 50)
{
    fmi::instance_options o;
    o.logging_on = true;
    o.sink = logs.sink();
    fmi::fmu_instance e(open_fmu(fmu), instance, o);
    test::initialize(e);
    const fmi2ValueReference u_vr[] = {test::vr_of(e, "u")}, y_vr[] = {test::vr_of(e, "y")},
                             text_vr[] = {test::vr_of(e, "text")}, prefix_vr[] = {test::vr_of(e, "prefix")};
    const std::string prefix = std::string("a;b,c=d$#}*") + '\n' + "é";
    const fmi2String pre[] = {prefix.c_str()};
    e.set_string(prefix_vr, pre);
    echo_trace out;
    sim_time t{};
    for (int k = 0; k < steps; ++k) {
        const fmi2Real u[] = {k * 0.1 - 1e-9};
        e.set_real(u_vr, u);
        e.do_step(t, 10ms);
        t += 10ms;
        fmi2Real y[1];
        e.get_real(y_vr, y);
        std::string text[1];
        e.get_string(text_vr, text);
        out.y.push_back(y[0]);
        out.text.push_back(text[0]);
    }
    e.terminate();
    return out;
}

std::size_t tool_processes() { return test::children_of().size(); }

} // namespace

TEST(InProcessTools, TheMassToolGivesTheProcessToolsResultsBitForBit)
{
    fmi::instance_options o;
    o.allow_async = true;
    const auto in_process = test::mass_run(open_fmu("mass_inproc"), o, 500, [](const fmi::fmu_instance& m) {
        EXPECT_EQ(tool_processes(), 0u) << "no tool process for an in-process tool";
        EXPECT_TRUE(m.asynchronous()) << "the modelDescription still allows asynchronous steps";
    });
    const auto process = test::mass_run(open_fmu("mass"), o, 500);
    ASSERT_EQ(in_process.size(), 500u);
    EXPECT_GT(in_process.back(), 0.0);
    for (std::size_t k = 0; k < process.size(); ++k)
        ASSERT_EQ(std::memcmp(&in_process[k], &process[k], sizeof(double)), 0) << "step " << k;
}

TEST(InProcessTools, StepsAreSynchronousAndEveryTypeTravels)
{
    test::log_capture logs;
    fmi::instance_options o;
    o.logging_on = true;
    o.sink = logs.sink();
    fmi::fmu_instance e(open_fmu("echo_inproc"), "echo1", o);
    ASSERT_TRUE(e.asynchronous());
    test::initialize(e);
    const fmi2ValueReference u_vr[] = {test::vr_of(e, "u")}, n_vr[] = {test::vr_of(e, "n")},
                             inc_vr[] = {test::vr_of(e, "inc")}, flag_vr[] = {test::vr_of(e, "flag")},
                             en_vr[] = {test::vr_of(e, "enable")};
    const fmi2Real u[] = {2.5};
    e.set_real(u_vr, u);
    const fmi2Integer inc[] = {-3};
    e.set_integer(inc_vr, inc);
    const fmi2Boolean off[] = {fmi2False};
    e.set_boolean(en_vr, off);
    EXPECT_TRUE(e.start_step(sim_time{}, 10ms)) << "an in-process step is done when fmi2DoStep returns";
    fmi2Integer n[1];
    e.get_integer(n_vr, n);
    EXPECT_EQ(n[0], 0); // disabled: not incremented
    fmi2Boolean flag[1];
    e.get_boolean(flag_vr, flag);
    EXPECT_EQ(flag[0], fmi2True);
    e.terminate();
    EXPECT_NE(logs.find("(in-process, libfip-test-fip.so) into this process"), "") << logs.all();
    EXPECT_EQ(logs.find("started tool pid"), "") << logs.all();
}

TEST(InProcessTools, GiveTheSameValuesAsTheProcessTransports)
{
    test::log_capture a, b, c;
    const auto in_process = run_echo("echo_inproc", "e", a);
    const auto process = run_echo("echo", "e", b);
    test::scoped_env tcp("FIP_TRANSPORT", "tcp");
    const auto over_tcp = run_echo("echo_inproc", "e", c);
    EXPECT_NE(c.find("started tool pid"), "") << "FIP_TRANSPORT=tcp starts the process: " << c.all();
    ASSERT_EQ(in_process.y.size(), 50u);
    for (std::size_t k = 0; k < in_process.y.size(); ++k) {
        ASSERT_EQ(std::memcmp(&in_process.y[k], &process.y[k], sizeof(double)), 0) << "step " << k;
        ASSERT_EQ(std::memcmp(&in_process.y[k], &over_tcp.y[k], sizeof(double)), 0) << "step " << k;
        ASSERT_EQ(in_process.text[k], process.text[k]);
        ASSERT_EQ(in_process.text[k], over_tcp.text[k]);
    }
    EXPECT_EQ(in_process.text.back(), std::string("a;b,c=d$#}*") + '\n' + "é50");
}

TEST(InProcessTools, FipTransportAndFipIsolateAskForAProcess)
{
    {
        test::scoped_env unix_socket("FIP_TRANSPORT", "unix");
        fmi::fmu_instance e(open_fmu("echo_inproc"), "e1");
        EXPECT_EQ(tool_processes(), 1u);
    }
    {
        test::scoped_env isolate("FIP_ISOLATE", "e2,e9");
        auto pkg = open_fmu("echo_inproc");
        fmi::fmu_instance one(pkg, "e1");
        EXPECT_EQ(tool_processes(), 0u) << "e1 is not named";
        fmi::fmu_instance two(pkg, "e2");
        EXPECT_EQ(tool_processes(), 1u) << "e2 is named";
    }
    {
        test::scoped_env isolate("FIP_ISOLATE", "all");
        fmi::fmu_instance e(open_fmu("echo_inproc"), "e1");
        EXPECT_EQ(tool_processes(), 1u);
    }
    test::scoped_env bad("FIP_TRANSPORT", "pipe");
    EXPECT_THROW(fmi::fmu_instance(open_fmu("echo_inproc"), "e1"), adas::error);
}

TEST(InProcessTools, ASecondInstanceOfAOneInstanceLibraryRunsAsAProcess)
{
    test::log_capture logs;
    fmi::instance_options o;
    o.logging_on = true;
    o.sink = logs.sink();
    auto pkg = open_fmu("echo_once");
    auto first = std::make_unique<fmi::fmu_instance>(pkg, "first", o);
    EXPECT_EQ(tool_processes(), 0u);
    fmi::fmu_instance second(pkg, "second", o);
    EXPECT_EQ(tool_processes(), 1u);
    EXPECT_NE(logs.find("allows 1 instance(s) per process and this process already has them: starting it as a process"),
              "")
        << logs.all();
    for (auto* e : {first.get(), &second}) {
        test::initialize(*e);
        const fmi2ValueReference u_vr[] = {test::vr_of(*e, "u")}, y_vr[] = {test::vr_of(*e, "y")};
        const fmi2Real u[] = {7};
        e->set_real(u_vr, u);
        e->do_step(sim_time{}, 10ms);
        fmi2Real y[1];
        e->get_real(y_vr, y);
        EXPECT_EQ(y[0], 7);
        e->terminate();
    }
    // Once the first is freed, its place in this process is free again.
    first.reset();
    fmi::fmu_instance third(pkg, "third", o);
    EXPECT_EQ(tool_processes(), 1u) << "only the second's process";
    const std::string loaded = logs.find("(in-process, libfip-test-once-fip.so) into this process");
    EXPECT_EQ(std::count(loaded.begin(), loaded.end(), '\n'), 2) << "the first and the third: " << logs.all();
}

TEST(InProcessTools, AToolsExceptionIsAnFmiErrorWithItsMessage)
{
    test::log_capture logs;
    fmi::instance_options o;
    o.sink = logs.sink();
    fmi::fmu_instance e(open_fmu("echo_throw"), "thrower", o);
    test::initialize(e);
    sim_time t{};
    for (int k = 0; k < 50; ++k, t += 10ms) e.do_step(t, 10ms);
    try {
        e.do_step(t, 10ms);
        FAIL() << "the step at t=0.5 s should fail";
    } catch (const adas::error& err) {
        const std::string what = err.what();
        EXPECT_NE(what.find("fmi2Error"), std::string::npos) << what;
        EXPECT_NE(logs.find("failing on purpose at t=0.5"), "") << logs.all();
    }
}

TEST(InProcessTools, TheMasterOverlapsALongInProcessStepAndKeepsShortOnesInline)
{
    test::temp_dir dir;
    test::ssd_builder b;
    b.component("clock", "clock");
    b.component("fast", "echo_inproc", 1, {{"gain", "2"}});
    b.component("slow", "echo_slow", 5, {{"gain", "3"}}); // spins 400 µs a step, every 5 base steps
    b.connect("clock.time", "fast.u").connect("fast.y", "slow.u");
    b.stop = 0.6;
    const auto ssd = b.write(dir);
    const auto run = [&](master::schedule how, std::vector<std::string>& schedules) {
        auto sys = ssp::load_system_structure(ssd);
        master::execution_options opt;
        opt.threads = 2;
        opt.how = how;
        master::execution ex(sys, opt);
        const auto fy = ex.add_probe("fast.y"), sy = ex.add_probe("slow.y");
        ex.initialize();
        std::vector<double> values;
        while (!ex.finished()) {
            ex.step();
            values.push_back(ex.real(fy));
            values.push_back(ex.real(sy));
        }
        for (std::size_t i = 0; i < ex.model().slaves.size(); ++i)
            schedules.push_back(ex.model().slaves[i].name + "=" + std::string(ex.algo().schedule_of(i)));
        return values;
    };
    std::vector<std::string> by_cost, all_inline;
    const auto a = run(master::schedule::automatic, by_cost);
    const auto b2 = run(master::schedule::inline_all, all_inline);
    // slow spins 400 µs a step, so its measured steps are long on any host; whether fast's few microseconds stay
    // inline depends on the host not stalling its probe steps, so that is not asserted (no timing assertions).
    ASSERT_EQ(by_cost.size(), 3u);
    EXPECT_EQ(by_cost[2], "slow=overlapped");
    EXPECT_EQ(all_inline, (std::vector<std::string>{"clock=inline", "fast=inline", "slow=inline"}));
    ASSERT_EQ(a.size(), b2.size());
    ASSERT_EQ(a.size(), 120u);
    for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(std::memcmp(&a[k], &b2[k], sizeof(double)), 0) << "value " << k;
    EXPECT_GT(a.back(), 0.0);
}
