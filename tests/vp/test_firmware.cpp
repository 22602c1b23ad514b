// Whole-system tests: real firmware with known results on the VP (Renode style: boot it, check its UART output).
#include <gtest/gtest.h>

#include <map>
#include <regex>

#include "vp_test_support.h"

using namespace adas;
using namespace adas::vp;
using namespace std::chrono_literals;

namespace {
test::vecu_result run_one(const std::string& fw, sim_duration quantum = 1ms)
{
    auto r = test::run_platform(test::config_of({fw}, quantum));
    return r.at(0);
}
using test::expect_passed;
} // namespace

TEST(Firmware, IntegerArithmetic)
{
    const auto r = run_one("int_arith");
    expect_passed(r, "int_arith: 13/13 ok");
    EXPECT_NE(r.uart.find("primes<10000     1229 ok"), std::string::npos) << r.uart;
}

TEST(Firmware, VfpArithmetic)
{
    const auto r = run_one("vfp_arith");
    expect_passed(r, "vfp_arith: 13/13 ok");
    EXPECT_NE(r.uart.find("sqrt2        1.414213562 ok"), std::string::npos) << r.uart;
}

TEST(Firmware, MemcpyAndPrintfThroughNewlib)
{
    const auto r = run_one("newlib_io");
    expect_passed(r, "newlib_io: 9/9 ok");
    EXPECT_NE(r.uart.find("formatted: -42| 3.14|beef|str|1234567890123"), std::string::npos) << r.uart;
}

TEST(Firmware, TimerInterruptsAtTheRightSimulatedTimes)
{
    const auto r = run_one("timer_irq", 100us);
    ASSERT_EQ(r.state, vecu_state::exited) << r.fault;
    // The handler traced 0x100 + n at each tick: exactly 1 ms apart (periodic reload, no drift), the first
    // one 1 ms after the timer was started plus the interrupt entry (a few instructions at 10 ns).
    std::vector<sim_time> at;
    for (const auto& t : r.trace)
        if ((t.value & 0xF00u) == 0x100u) at.push_back(t.time);
    ASSERT_EQ(at.size(), 10u);
    for (std::size_t i = 1; i < at.size(); ++i) EXPECT_EQ(at[i] - at[i - 1], sim_duration(1ms)) << "tick " << i;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(r.uart, m, std::regex("started at ([0-9]+) ns"))) << r.uart;
    const sim_time started{sim_duration{std::stoll(m[1])}};
    EXPECT_GE(at[0] - started, sim_duration(1ms));
    EXPECT_LT(at[0] - started, sim_duration(1ms + 10us)) << "interrupt latency";
    // The firmware's own view agrees.
    EXPECT_NE(r.uart.find("tick 9 at "), std::string::npos);
}

TEST(Firmware, TimerTimesDoNotDependOnTheQuantum)
{
    const auto a = run_one("timer_irq", 13us);
    const auto b = run_one("timer_irq", 2ms);
    EXPECT_EQ(a.uart, b.uart);
    EXPECT_EQ(a.instructions, b.instructions);
    EXPECT_EQ(a.local_time, b.local_time);
}

namespace {
/// timer_wake's samples: "<what> <k>" → (TimerValue, low cycle count), read in one block (the same time).
std::map<std::string, std::pair<std::int64_t, std::int64_t>> timer_samples(const std::string& uart)
{
    std::map<std::string, std::pair<std::int64_t, std::int64_t>> s;
    const std::regex line(R"((\w+ \d+) value (\d+) cycles (\d+))");
    for (auto it = std::sregex_iterator(uart.begin(), uart.end(), line); it != std::sregex_iterator(); ++it)
        s[(*it)[1]] = {std::stoll((*it)[2]), std::stoll((*it)[3])};
    return s;
}
} // namespace

// Issue 20, item 11: TimerValue read right after the timer's interrupt woke the CPU (ecu_apps/tests/timer_wake.c).
TEST(Firmware, TimerValueAfterTheWakeUpCountsOnFromTheReload)
{
    constexpr std::int64_t load = 100'000, rounds = 3;
    // TIMCLK = the CPU clock: one tick per cycle, so the counter must agree with the cycle counter to the cycle
    // across the WFI skip and the exception entry.
    auto fast = test::config_of({"timer_wake"});
    fast.vecus[0].timclk_hz = fast.vecus[0].cpu.clock_hz;
    const auto f = test::run_platform(fast).at(0);
    ASSERT_EQ(f.state, vecu_state::exited) << f.fault;
    auto s = timer_samples(f.uart);
    ASSERT_EQ(s.size(), 1u + 3 * rounds) << f.uart;
    const auto [v0, c0] = s["start 0"];
    EXPECT_GT(v0, load - 100) << "the counter starts from the whole Load (written before the 32-bit mode)";
    const std::int64_t expiry0 = c0 - (load - v0); // the cycle the counter was started at
    for (std::int64_t k = 0; k < rounds; ++k) {
        const auto kk = std::to_string(k);
        const auto [vw, cw] = s["wfi " + kk];
        const auto [vb, cb] = s["busy " + kk];
        const auto [vi, ci] = s["isr " + kk];
        // Counter = Load − cycles since the k-th reload: the wake-up lands on the expiry and time runs on from there.
        EXPECT_EQ(load - vw, cw - (expiry0 + (k + 1) * load)) << "wfi " << k;
        EXPECT_LE(load - vw, 10) << "main reads a few instructions after the wake-up";
        EXPECT_EQ(vw - vb, cb - cw) << "busy " << k;
        EXPECT_GE(cb - cw, 2000) << "the busy loop's 1000 × 2 instructions";
        EXPECT_EQ(load - vi, ci - (expiry0 + (rounds + 1 + k) * load)) << "isr " << k;
        EXPECT_GE(load - vi, 10) << "the exception entry and the BSP's IRQ prologue take cycles";
        EXPECT_LE(load - vi, 100) << "isr " << k;
    }
    // The Versatile PB's TIMCLK of 1 MHz: a tick is 100 cycles. Read less than a tick after the interrupt, the
    // value is the reload value (what the firmware sees at once); after the busy loop it is ~20 ticks down.
    const auto r = test::run_platform(test::config_of({"timer_wake"})).at(0);
    ASSERT_EQ(r.state, vecu_state::exited) << r.fault;
    s = timer_samples(r.uart);
    ASSERT_EQ(s.size(), 1u + 3 * rounds) << r.uart;
    EXPECT_EQ(s["start 0"].first, load);
    EXPECT_NEAR(static_cast<double>(s["wfi 0"].second - s["start 0"].second), load * 100.0, 50)
        << "the first period is all of Load (100 ms), not Load mod 65536";
    for (std::int64_t k = 0; k < rounds; ++k) {
        const auto kk = std::to_string(k);
        const auto [vw, cw] = s["wfi " + kk];
        const auto [vb, cb] = s["busy " + kk];
        EXPECT_EQ(vw, load) << "wfi " << k;
        EXPECT_EQ(load - vb, (cb - cw) / 100) << "busy " << k << ": whole ticks since the wake-up";
        EXPECT_EQ(s["isr " + kk].first, load) << "isr " << k;
        if (k > 0) {
            EXPECT_EQ(cw - s["wfi " + std::to_string(k - 1)].second, load * 100) << "period " << k;
        }
    }
}

TEST(Firmware, NestedInterruptsByVicPriority)
{
    const auto r = run_one("nested_irq", 100us);
    ASSERT_EQ(r.state, vecu_state::exited) << r.fault;
    // Phase 1: the high-priority timer preempts the low handler (10 30 40 20). Phase 2: the low one waits
    // for the high handler to finish (31 41 11 21).
    EXPECT_NE(r.uart.find("10 30 40 20 31 41 11 21"), std::string::npos) << r.uart;
    std::vector<std::uint32_t> order;
    for (const auto& t : r.trace) order.push_back(t.value);
    EXPECT_EQ(order, (std::vector<std::uint32_t>{0x10, 0x30, 0x40, 0x20, 0x31, 0x41, 0x11, 0x21}));
}

TEST(Firmware, InterruptUnmaskedByExceptionReturnIsTakenAtOnce)
{
    // 21 becomes deliverable at the end of 20's handler (IRQs masked there) and must preempt the low handler
    // right after the return into it, before "low out" (5).
    const auto r = run_one("irq_unmask", 1ms);
    ASSERT_EQ(r.state, vecu_state::exited) << r.fault;
    std::vector<std::uint32_t> order;
    for (const auto& t : r.trace) order.push_back(t.value);
    EXPECT_EQ(order, (std::vector<std::uint32_t>{1, 2, 3, 4, 5}));
}

TEST(Firmware, WfiIdleSkipsTimeInsteadOfSpinning)
{
    const auto r = run_one("wfi_idle");
    ASSERT_EQ(r.state, vecu_state::exited) << r.fault;
    EXPECT_NE(r.uart.find("wfi_idle: 100 ticks"), std::string::npos) << r.uart;
    // One simulated second (100 ticks of 10 ms) at 100 MHz = 1e8 cycles, nearly all of them skipped.
    EXPECT_GE(r.local_time, sim_time{1s});
    EXPECT_LT(r.local_time, sim_time{1s + 1ms});
    EXPECT_GT(static_cast<double>(r.idle_cycles) / static_cast<double>(r.cycles), 0.999);
    EXPECT_LT(r.instructions, 200'000u) << "the CPU executed only the handlers and the boot code";
}

TEST(Firmware, TwoVecusAtOnce)
{
    auto c = test::config_of({"int_arith", "vfp_arith"}, 100us, "per-vecu-threads", 2);
    c.vecus[1].cpu.clock_hz = 50'000'000;
    const auto r = test::run_platform(c);
    ASSERT_EQ(r.size(), 2u);
    expect_passed(r[0], "int_arith: 13/13 ok");
    expect_passed(r[1], "vfp_arith: 13/13 ok");
    // ecu1 runs at half the clock: each instruction takes 20 ns.
    EXPECT_EQ(r[1].local_time, sim_time{r[1].cycles * 20ns});
}

TEST(Firmware, RunUntilStopsExactlyAtTheRequestedTime)
{
    platform p(test::config_of({"bench_idle"}, 1ms));
    p.run_until(sim_time{2500us}); // not a multiple of the quantum: the last quantum is shortened
    EXPECT_EQ(p.time(), sim_time{2500us});
    EXPECT_GE(p.vecus()[0]->stats().local_time, sim_time{2500us});
    std::vector<sim_time> boundaries;
    p.on_quantum_boundary([&](sim_time t) { boundaries.push_back(t); });
    p.run_until(sim_time{4us + 4ms});
    // Boundaries stay on multiples of the quantum.
    EXPECT_EQ(boundaries, (std::vector<sim_time>{sim_time{3ms}, sim_time{4ms}, sim_time{4ms + 4us}}));
    EXPECT_EQ(to_sim_duration(sc_core::sc_time_stamp()), sim_duration(4ms + 4us)) << "the kernel follows";
}
