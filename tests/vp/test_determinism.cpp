// Determinism across thread counts and strategies: bit-identical UART output, instruction and cycle counts,
// trace records and final simulated times for threads = 1 and threads = N.
#include <gtest/gtest.h>

#include "vp_test_support.h"

using namespace adas;
using namespace adas::vp;
using namespace std::chrono_literals;

namespace {
void expect_identical(const std::vector<test::vecu_result>& a, const std::vector<test::vecu_result>& b, const std::string& what)
{
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].state, b[i].state) << what << " ecu" << i;
        EXPECT_EQ(a[i].exit_code, b[i].exit_code) << what << " ecu" << i;
        EXPECT_EQ(a[i].uart, b[i].uart) << what << " ecu" << i;
        EXPECT_EQ(a[i].instructions, b[i].instructions) << what << " ecu" << i;
        EXPECT_EQ(a[i].cycles, b[i].cycles) << what << " ecu" << i;
        EXPECT_EQ(a[i].local_time, b[i].local_time) << what << " ecu" << i;
        ASSERT_EQ(a[i].trace.size(), b[i].trace.size()) << what << " ecu" << i;
        for (std::size_t k = 0; k < a[i].trace.size(); ++k) {
            EXPECT_EQ(a[i].trace[k].time, b[i].trace[k].time) << what;
            EXPECT_EQ(a[i].trace[k].value, b[i].trace[k].value) << what;
        }
    }
}
} // namespace

TEST(Determinism, BitIdenticalForOneAndTwoThreadsAndEveryStrategy)
{
    const std::vector<std::string> fws = {"timer_irq", "bench_mixed_short", "nested_irq"};
    const auto reference = test::run_platform(test::config_of(fws, 100us, "single-thread"));
    for (const auto& r : reference) ASSERT_EQ(r.state, vecu_state::exited) << r.fault;
    expect_identical(reference, test::run_platform(test::config_of(fws, 100us, "per-vecu-threads", 1)), "1 thread");
    expect_identical(reference, test::run_platform(test::config_of(fws, 100us, "per-vecu-threads", 2)), "2 threads");
    expect_identical(reference, test::run_platform(test::config_of(fws, 100us, "per-vecu-threads", 3)), "3 threads");
    expect_identical(reference, test::run_platform(test::config_of(fws, 100us, "adaptive", 2)), "adaptive");
}

TEST(Determinism, RepeatedParallelRunsAgree)
{
    const std::vector<std::string> fws = {"int_arith", "newlib_io"};
    const auto first = test::run_platform(test::config_of(fws, 50us, "per-vecu-threads", 2));
    for (int i = 0; i < 3; ++i)
        expect_identical(first, test::run_platform(test::config_of(fws, 50us, "per-vecu-threads", 2)), "repeat " + std::to_string(i));
}

TEST(Determinism, ASingleVecuDoesNotDependOnTheQuantum)
{
    // Budgets end on block boundaries and interrupts are taken at the first boundary after their time, so a
    // vECU alone behaves the same for every quantum (only cross-vECU exchange depends on it).
    const std::vector<std::string> fws = {"nested_irq"};
    const auto reference = test::run_platform(test::config_of(fws, 1ms));
    expect_identical(reference, test::run_platform(test::config_of(fws, 17us)), "quantum 17 us");
    expect_identical(reference, test::run_platform(test::config_of(fws, 500us)), "quantum 500 us");
}
