// The generic adapter FMU through the master's importer (fmu_instance): values of all four types, the caches
// (one round trip per step), asynchronous steps, two instances, TCP, a bundled tool, a tool that is already running,
// and the raw C API in poll mode.
#include <dlfcn.h>
#include <sys/wait.h>

#include <array>
#include <chrono>
#include <cstring>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "adapter_support.h"
#include "adas/core/error.h"
#include "adas/fmi/fmu_library.h"
#include "support/test_system.h"

using namespace adas;
using namespace std::chrono_literals;
using test::open_fmu;

namespace {

/// Steps the mass model through FMU `name` and returns the positions after each step.
std::vector<double> mass_positions(const std::string& name, bool async, int steps)
{
    fmi::instance_options o;
    o.allow_async = async;
    return test::mass_run(open_fmu(name), o, steps, [&](const fmi::fmu_instance& m) {
        EXPECT_EQ(m.asynchronous(), async && name != "mass_native");
    });
}

} // namespace

TEST(Adapter, MassToolMatchesTheNativeFmuBitForBit)
{
    const auto native = mass_positions("mass_native", false, 500);
    const auto tool_sync = mass_positions("mass", false, 500);
    const auto tool_async = mass_positions("mass", true, 500);
    ASSERT_EQ(native.size(), 500u);
    EXPECT_GT(native.back(), 0.0);
    for (std::size_t k = 0; k < native.size(); ++k) {
        ASSERT_EQ(std::memcmp(&native[k], &tool_sync[k], sizeof(double)), 0) << "step " << k;
        ASSERT_EQ(std::memcmp(&native[k], &tool_async[k], sizeof(double)), 0) << "step " << k;
    }
}

TEST(Adapter, AllFourTypesTravelBothWays)
{
    fmi::fmu_instance e(open_fmu("echo"), "echo1");
    const auto vr = [&](const char* n) { return test::vr_of(e, n); };
    e.setup_experiment(sim_time{}, std::nullopt);
    e.enter_initialization_mode();
    e.exit_initialization_mode();

    // After initialisation the outputs follow the start values of the modelDescription (pushed by the adapter).
    fmi2ValueReference text_vr[] = {vr("text")};
    std::string text[1];
    e.get_string(text_vr, text);
    EXPECT_EQ(text[0], "n=0");

    const fmi2ValueReference reals[] = {vr("u")};
    const fmi2Real u[] = {-2.5e-7};
    e.set_real(reals, u);
    const fmi2ValueReference ints[] = {vr("inc")};
    const fmi2Integer inc[] = {-7};
    e.set_integer(ints, inc);
    const fmi2ValueReference bools[] = {vr("enable")};
    const fmi2Boolean en[] = {fmi2True};
    e.set_boolean(bools, en);
    const fmi2ValueReference strs[] = {vr("prefix")};
    const std::string prefix = std::string("a;b,c=d$#}*") + '\n' + "é";
    const fmi2String pre[] = {prefix.c_str()};
    e.set_string(strs, pre);
    e.do_step(sim_time{}, 10ms);

    const fmi2ValueReference outs[] = {vr("y"), vr("t")};
    fmi2Real y[2];
    e.get_real(outs, y);
    EXPECT_EQ(y[0], -2.5e-7);
    EXPECT_EQ(y[1], 0.01);
    const fmi2ValueReference n_vr[] = {vr("n")};
    fmi2Integer n[1];
    e.get_integer(n_vr, n);
    EXPECT_EQ(n[0], -7);
    const fmi2ValueReference flag_vr[] = {vr("flag")};
    fmi2Boolean flag[1] = {fmi2True};
    e.get_boolean(flag_vr, flag);
    EXPECT_EQ(flag[0], fmi2False);
    e.get_string(text_vr, text);
    EXPECT_EQ(text[0], prefix + "-7");

    // A local is read from the tool (cget), a tunable parameter can change between steps.
    const fmi2ValueReference scratch[] = {vr("scratch")};
    fmi2Real s[1];
    e.get_real(scratch, s);
    EXPECT_EQ(s[0], -2.5e-7);
    const fmi2ValueReference gain[] = {vr("gain")};
    const fmi2Real g[] = {4};
    e.set_real(gain, g);
    e.do_step(sim_time{} + 10ms, 10ms);
    e.get_real(outs, y);
    EXPECT_EQ(y[0], 4 * -2.5e-7);
    fmi2Real g_back[1];
    e.get_real(gain, g_back);
    EXPECT_EQ(g_back[0], 4);
    e.terminate();
}

TEST(Adapter, ValueReferencesAndCausalitiesAreCheckedLocally)
{
    test::log_capture logs;
    fmi::instance_options o;
    o.sink = logs.sink();
    fmi::fmu_instance e(open_fmu("echo"), "echo1", o);
    e.setup_experiment(sim_time{}, std::nullopt);
    e.enter_initialization_mode();
    e.exit_initialization_mode();

    const fmi2ValueReference unknown[] = {99};
    fmi2Real x[1];
    try {
        e.get_real(unknown, x);
        FAIL() << "an unknown value reference must fail";
    } catch (const error& err) {
        const std::string m = err.what();
        EXPECT_NE(m.find("FMU 'echo1'"), std::string::npos) << m;
        EXPECT_NE(m.find("no Real variable has value reference 99"), std::string::npos) << m;
        EXPECT_NE(m.find("0 u"), std::string::npos) << "lists the FMU's Real variables: " << m;
    }
}

TEST(Adapter, SettingAnOutputOrAFixedParameterAfterInitialisationIsRefused)
{
    // {FMU, variable, what the message must say}
    const std::array<std::array<const char*, 3>, 2> cases = {{
        {"echo", "y", "'y' (vr 2) is an output: after initialisation only inputs and tunable parameters can be set"},
        {"mass", "mass", "'mass' (vr 1) is a parameter with variability fixed: it can be set only before "
                         "fmi2ExitInitializationMode"},
    }};
    for (const auto& [fmu, variable, expected] : cases) {
        SCOPED_TRACE(variable);
        test::log_capture logs;
        fmi::instance_options o;
        o.sink = logs.sink();
        fmi::fmu_instance f(open_fmu(fmu), "f", o);
        f.setup_experiment(sim_time{}, std::nullopt);
        f.enter_initialization_mode();
        f.exit_initialization_mode();
        const fmi2ValueReference vr[] = {test::vr_of(f, variable)};
        const fmi2Real v[] = {1};
        try {
            f.set_real(vr, v);
            FAIL() << "set must be refused";
        } catch (const error& err) {
            EXPECT_NE(std::string(err.what()).find(expected), std::string::npos) << err.what();
        }
    }
}

TEST(Adapter, OneRoundTripPerStep)
{
    test::log_capture logs;
    fmi::instance_options o;
    o.logging_on = true;
    o.sink = logs.sink();
    {
        fmi::fmu_instance e(open_fmu("echo"), "echo1", o);
        e.setup_experiment(sim_time{}, std::nullopt); // hello, inst and setup with the start values: 3
        e.enter_initialization_mode();                 // 4
        e.exit_initialization_mode();                  // 5, with the outputs
        const fmi2ValueReference in[] = {test::vr_of(e, "u")}, out[] = {test::vr_of(e, "y"), test::vr_of(e, "t")};
        sim_time t{};
        for (int k = 0; k < 100; ++k) {
            const fmi2Real u[] = {double(k)};
            e.set_real(in, u);   // cached
            e.do_step(t, 10ms);  // one round trip, carrying u, bringing y and t
            t += 10ms;
            fmi2Real y[2];
            e.get_real(out, y);  // from the cache
            ASSERT_EQ(y[0], double(k));
        }
        e.terminate(); // 106
    }
    const std::string summary = logs.find("round trips:");
    EXPECT_NE(summary.find("round trips: 106 for 100 steps"), std::string::npos) << logs.all();
}

class AdapterCollection : public ::testing::TestWithParam<const char*> {};
INSTANTIATE_TEST_SUITE_P(FipAsync, AdapterCollection, ::testing::Values("collector", "reader"));

TEST_P(AdapterCollection, AsynchronousStepsOfFourInstancesOverlap)
{
    // Start all four steps, then collect: what the Jacobi master does with canRunAsynchronuously FMUs.
    test::scoped_env mode("FIP_ASYNC", GetParam());
    std::vector<std::unique_ptr<fmi::fmu_instance>> tools;
    auto pkg = open_fmu("echo");
    for (int i = 0; i < 4; ++i) tools.push_back(std::make_unique<fmi::fmu_instance>(pkg, "echo" + std::to_string(i)));
    for (auto& e : tools) {
        ASSERT_TRUE(e->asynchronous());
        e->setup_experiment(sim_time{}, std::nullopt);
        e->enter_initialization_mode();
        e->exit_initialization_mode();
    }
    const fmi2ValueReference in[] = {test::vr_of(*tools[0], "u")}, out[] = {test::vr_of(*tools[0], "y")};
    sim_time t{};
    int pending = 0;
    for (int k = 0; k < 200; ++k) {
        for (int i = 0; i < 4; ++i) {
            const fmi2Real u[] = {k * 10.0 + i};
            tools[i]->set_real(in, u);
            if (!tools[i]->start_step(t, 10ms)) ++pending;
        }
        for (int i = 0; i < 4; ++i) {
            tools[i]->wait_step();
            fmi2Real y[1];
            tools[i]->get_real(out, y);
            ASSERT_EQ(y[0], k * 10.0 + i);
        }
        t += 10ms;
    }
    EXPECT_EQ(pending, 800) << "every step answered fmi2Pending";
}

TEST(Adapter, TwoInstancesOfOneToolFmuAreSeparateProcesses)
{
    auto pkg = open_fmu("mass");
    fmi::fmu_instance a(pkg, "a"), b(pkg, "b");
    const auto kids = test::children_of();
    EXPECT_EQ(kids.size(), 2u) << "one tool process per instance";
    for (auto* m : {&a, &b}) {
        m->setup_experiment(sim_time{}, std::nullopt);
        m->enter_initialization_mode();
        m->exit_initialization_mode();
    }
    const fmi2ValueReference force[] = {test::vr_of(a, "force")}, vel[] = {test::vr_of(a, "velocity")};
    const fmi2Real fa[] = {1}, fb[] = {-1};
    a.set_real(force, fa);
    b.set_real(force, fb);
    a.do_step(sim_time{}, 1s);
    b.do_step(sim_time{}, 1s);
    fmi2Real va[1], vb[1];
    a.get_real(vel, va);
    b.get_real(vel, vb);
    EXPECT_GT(va[0], 0);
    EXPECT_EQ(vb[0], -va[0]);
}

TEST(Adapter, TcpTransportAndBundledTool)
{
    for (const char* name : {"echo_tcp", "echo_bundled"}) {
        SCOPED_TRACE(name);
        fmi::fmu_instance e(open_fmu(name), "e");
        e.setup_experiment(sim_time{}, std::nullopt);
        e.enter_initialization_mode();
        e.exit_initialization_mode();
        const fmi2ValueReference in[] = {test::vr_of(e, "u")}, out[] = {test::vr_of(e, "y")};
        const fmi2Real u[] = {42};
        e.set_real(in, u);
        e.do_step(sim_time{}, 10ms);
        fmi2Real y[1];
        e.get_real(out, y);
        EXPECT_EQ(y[0], 42);
    }
    // The bundled FMU starts the copy inside its own resources (after extraction from the zip).
    std::ifstream cfg(test::fmu_dir("echo_bundled") / "resources" / "fip.json");
    const auto j = nlohmann::json::parse(cfg);
    EXPECT_EQ(j["launch"]["command"][0], "${FMU_RESOURCES}/fip-test-tool");
}

TEST(Adapter, ConnectsToAToolThatIsAlreadyRunning)
{
    // The tool listens (as it would on another host); the FMU's fip.json says where.
    test::temp_dir dir;
    const std::string endpoint = "unix:" + (dir.path() / "t.sock").string();
    const pid_t tool = ::fork();
    if (tool == 0) {
        const std::string exe = std::string(ADAS_TEST_BIN_DIR) + "/fip-test-tool";
        ::execl(exe.c_str(), exe.c_str(), "--fip-listen", endpoint.c_str(), static_cast<char*>(nullptr));
        ::_exit(127);
    }
    const auto fmu = test::fmu_variant("echo", dir.path(), [&](nlohmann::json& j) {
        j.erase("launch");
        j["connect"] = endpoint;
    });
    {
        fmi::fmu_instance e(fmi::fmu_package::open(fmu), "remote");
        e.setup_experiment(sim_time{}, std::nullopt);
        e.enter_initialization_mode();
        e.exit_initialization_mode();
        e.do_step(sim_time{}, 10ms);
        const fmi2ValueReference t_vr[] = {test::vr_of(e, "t")};
        fmi2Real t[1];
        e.get_real(t_vr, t);
        EXPECT_EQ(t[0], 0.01);
        e.terminate();
    }
    // fmi2FreeInstance sent cfree: the tool answers and exits by itself with status 0.
    int status = -1;
    ASSERT_TRUE(test::eventually([&] { return ::waitpid(tool, &status, WNOHANG) == tool; }, 5s));
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
}

namespace {

struct raw_env {
    std::atomic<int> finished{0};
    std::atomic<int> status{-1};
};

void raw_logger(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...) {}
void raw_step_finished(fmi2ComponentEnvironment env, fmi2Status s)
{
    auto* e = static_cast<raw_env*>(env);
    e->status = s;
    e->finished = 1;
}

} // namespace

TEST(Adapter, PollModeAnswersPendingUntilTheStepIsDone)
{
    // FIP_ASYNC=poll: no collector thread; fmi2GetStatus(fmi2DoStepStatus) reads the answer and calls stepFinished.
    test::scoped_env mode("FIP_ASYNC", "poll");
    auto pkg = open_fmu("echo");
    fmi::fmu_library lib(pkg->binary_path(), "echo");
    const auto& fn = lib.fn();
    raw_env env;
    fmi2CallbackFunctions cb{raw_logger, calloc, free, raw_step_finished, &env};
    const std::string uri = pkg->resource_uri();
    fmi2Component c = fn.instantiate("raw", fmi2CoSimulation, pkg->description().guid.c_str(), uri.c_str(), &cb,
                                     fmi2False, fmi2False);
    ASSERT_NE(c, nullptr);
    ASSERT_EQ(fn.setup_experiment(c, fmi2False, 0, 0, fmi2False, 0), fmi2OK);
    ASSERT_EQ(fn.enter_initialization_mode(c), fmi2OK);
    ASSERT_EQ(fn.exit_initialization_mode(c), fmi2OK);
    const fmi2ValueReference u_vr[] = {0};
    const fmi2Real u[] = {3};
    ASSERT_EQ(fn.set_real(c, u_vr, 1, u), fmi2OK);
    ASSERT_EQ(fn.do_step(c, 0, 0.01, fmi2True), fmi2Pending);
    fmi2Status s = fmi2Pending;
    int polls = 0;
    while (s == fmi2Pending) {
        ASSERT_EQ(fn.get_status(c, fmi2DoStepStatus, &s), fmi2OK);
        ++polls;
        ASSERT_LT(polls, 10'000'000);
    }
    EXPECT_EQ(s, fmi2OK);
    EXPECT_EQ(env.finished.load(), 1);
    EXPECT_EQ(env.status.load(), fmi2OK);
    const fmi2ValueReference y_vr[] = {2};
    fmi2Real y[1];
    ASSERT_EQ(fn.get_real(c, y_vr, 1, y), fmi2OK);
    EXPECT_EQ(y[0], 3);
    // Freed while a step is pending: the adapter waits for the answer, then frees and reaps the tool.
    ASSERT_EQ(fn.do_step(c, 0.01, 0.01, fmi2True), fmi2Pending);
    fn.free_instance(c);
    EXPECT_TRUE(test::children_of().empty());
}
