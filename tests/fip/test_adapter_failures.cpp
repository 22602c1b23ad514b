// How the adapter fails: a tool that crashes mid-step, hangs, writes garbage, dies at start-up or cannot be
// started. Each must give a clear error (naming the FMU, with the tool's last output) within the time-out, and leave
// no zombie and no orphan behind.
#include <chrono>
#include <string>

#include <gtest/gtest.h>

#include "adapter_support.h"
#include "adas/core/error.h"
#include "support/test_system.h"

using namespace adas;
using namespace std::chrono_literals;
using clock_type = std::chrono::steady_clock;

namespace {

/// Runs FMU `fmu` in steps of 10 ms until it throws; returns the message and checks the clean-up. `async`: the
/// importer gives stepFinished (the adapter's collector thread reads the answer), else the steps are synchronous.
std::string run_until_failure(const std::string& fmu, bool async = true, double* failed_at = nullptr)
{
    std::string message;
    pid_t tool = 0;
    {
        fmi::instance_options o;
        o.allow_async = async;
        fmi::fmu_instance e(fmi::fmu_package::open(test::fmu_zip(fmu)), "victim", o);
        EXPECT_EQ(e.asynchronous(), async);
        const auto kids = test::children_of();
        EXPECT_EQ(kids.size(), 1u);
        if (!kids.empty()) tool = kids.front().pid;
        e.setup_experiment(sim_time{}, std::nullopt);
        e.enter_initialization_mode();
        e.exit_initialization_mode();
        sim_time t{};
        try {
            for (int k = 0; k < 1000; ++k) {
                e.do_step(t, 10ms);
                t += 10ms;
            }
            ADD_FAILURE() << fmu << " never failed";
        } catch (const error& err) {
            message = err.what();
            if (failed_at) *failed_at = to_seconds(t);
        }
    }
    // fmi2FreeInstance reaped the tool: no zombie child, and the process is gone.
    EXPECT_TRUE(test::children_of().empty()) << "children left behind";
    EXPECT_FALSE(test::alive(tool)) << "tool pid " << tool << " still runs";
    return message;
}

void expect_contains(const std::string& text, const std::string& part)
{
    EXPECT_NE(text.find(part), std::string::npos) << "expected '" << part << "' in:\n" << text;
}

} // namespace

class AdapterFailureBothWays : public ::testing::TestWithParam<bool> {};
INSTANTIATE_TEST_SUITE_P(Steps, AdapterFailureBothWays, ::testing::Values(true, false),
                         [](const auto& info) { return info.param ? "Asynchronous" : "Synchronous"; });

TEST_P(AdapterFailureBothWays, ToolCrashesMidStep)
{
    double at = -1;
    const auto t0 = clock_type::now();
    const std::string m = run_until_failure("echo_crash", GetParam(), &at);
    EXPECT_LT(clock_type::now() - t0, 10s);
    EXPECT_DOUBLE_EQ(at, 0.5);
    expect_contains(m, "FMU 'victim': fmi2DoStep failed at t=0.5 s with fmi2Error");
    expect_contains(m, "the tool 'echo' (fip-test-tool, pid ");
    expect_contains(m, "was killed by signal 6");
    expect_contains(m, "The tool's last output:\nfip-test-tool: crashing on purpose at t=0.5");
}

TEST_P(AdapterFailureBothWays, ToolHangsPastTheTimeout)
{
    test::scoped_env timeout("FIP_TIMEOUT", "1.5");
    const auto t0 = clock_type::now();
    const std::string m = run_until_failure("echo_hang", GetParam());
    const auto took = clock_type::now() - t0;
    EXPECT_GE(took, 1500ms);
    EXPECT_LT(took, 6s) << "time-out, then a quick stop (SIGTERM/SIGKILL), not the free time-outs on top";
    expect_contains(m, "did not answer within 1.5 s (the limit is FIP_TIMEOUT or timeouts.call_s in fip.json); "
                       "it was stopped");
    expect_contains(m, "hanging on purpose at t=0.5");
}

TEST_P(AdapterFailureBothWays, ToolWritesGarbage)
{
    const auto t0 = clock_type::now();
    const std::string m = run_until_failure("echo_garbage", GetParam());
    EXPECT_LT(clock_type::now() - t0, 5s) << "an error, not a hang";
    expect_contains(m, "broke the FIP protocol");
    expect_contains(m, "writing garbage on purpose");
}

TEST(AdapterFailure, ToolDiesAtStartup)
{
    const auto t0 = clock_type::now();
    try {
        fmi::fmu_instance e(fmi::fmu_package::open(test::fmu_zip("echo_exit_at_start")), "early");
        FAIL() << "instantiation must fail";
    } catch (const error& err) {
        const std::string m = err.what();
        expect_contains(m, "FMU 'early': fmi2Instantiate returned NULL");
        expect_contains(m, "exited with status 3 before connecting to the adapter");
        expect_contains(m, "exiting at start-up on purpose");
    }
    EXPECT_LT(clock_type::now() - t0, 3s) << "reported at once, not after the connect time-out";
    EXPECT_TRUE(test::children_of().empty());
}

TEST(AdapterFailure, ToolCannotBeStarted)
{
    test::temp_dir dir;
    const auto fmu = test::fmu_variant("echo", dir.path(), [](nlohmann::json& j) {
        j["launch"]["command"][0] = "/nonexistent/fip-tool";
    });
    const auto t0 = clock_type::now();
    try {
        fmi::fmu_instance e(fmi::fmu_package::open(fmu), "never");
        FAIL() << "instantiation must fail";
    } catch (const error& err) {
        const std::string m = err.what();
        expect_contains(m, "cannot start the tool '/nonexistent/fip-tool': No such file or directory");
        expect_contains(m, "launch.command");
    }
    EXPECT_LT(clock_type::now() - t0, 2s);
    EXPECT_TRUE(test::children_of().empty());
}

TEST(AdapterFailure, ToolThatNeverConnectsTimesOut)
{
    // A command that runs but never speaks FIP (sleep): the start-up time-out, then the process is stopped.
    test::temp_dir dir;
    const auto fmu = test::fmu_variant("echo", dir.path(), [](nlohmann::json& j) {
        j["launch"]["command"] = {"sleep", "60"};
    });
    test::scoped_env timeout("FIP_CONNECT_TIMEOUT", "1");
    const auto t0 = clock_type::now();
    try {
        fmi::fmu_instance e(fmi::fmu_package::open(fmu), "silent");
        FAIL() << "instantiation must fail";
    } catch (const error& err) {
        expect_contains(err.what(), "did not connect to unix:");
        expect_contains(err.what(), "within 1 s");
    }
    EXPECT_LT(clock_type::now() - t0, 5s);
    EXPECT_TRUE(test::children_of().empty());
}

TEST(AdapterFailure, GuidMismatchIsRefused)
{
    test::temp_dir dir;
    const auto fmu = test::fmu_variant("echo", dir.path(), [](nlohmann::json& j) {
        j["guid"] = "{00000000-0000-0000-0000-000000000000}";
    });
    try {
        fmi::fmu_instance e(fmi::fmu_package::open(fmu), "g");
        FAIL();
    } catch (const error& err) {
        expect_contains(err.what(), "does not match {00000000-0000-0000-0000-000000000000}");
        expect_contains(err.what(), "rebuild the FMU");
    }
    EXPECT_TRUE(test::children_of().empty()) << "nothing is started for a wrong GUID";
}
