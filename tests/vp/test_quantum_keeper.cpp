// The quantum keeper alone (cycle/time conversion, budgets), the vECU event queue and the sync strategy factory.
#include <gtest/gtest.h>

#include <chrono>

#include "adas/core/error.h"
#include "adas/vp/event_queue.h"
#include "adas/vp/quantum_keeper.h"
#include "adas/vp/sync_strategy.h"

using namespace adas;
using namespace adas::vp;
using namespace std::chrono_literals;

namespace {
sim_time at(sim_duration d) { return sim_time{d}; }
} // namespace

TEST(QuantumKeeper, ConvertsCyclesAndTimeAt100MHz)
{
    quantum_keeper qk(100'000'000);
    EXPECT_EQ(qk.time_at(0), at(0ns));
    EXPECT_EQ(qk.time_at(1), at(10ns));
    EXPECT_EQ(qk.time_at(100'000'000), at(1s));
    EXPECT_EQ(qk.cycle_at(at(1ms)), 100'000u);
    EXPECT_EQ(qk.cycle_at(at(15ns)), 2u); // the first cycle starting at or after 15 ns
    EXPECT_EQ(qk.cycle_at(at(20ns)), 2u);
}

TEST(QuantumKeeper, ConversionsAreInversesForOddClocks)
{
    for (std::uint64_t hz : {1ull, 3ull, 33'333'333ull, 123'456'789ull, 1'000'000'000ull}) {
        quantum_keeper qk(hz);
        for (std::uint64_t c : {0ull, 1ull, 2ull, 7ull, 1000ull, 123456789ull, 10'000'000'000ull}) {
            if (static_cast<long double>(c) * 1e9L / hz > 9e18L) continue; // beyond ±292 years of int64 ns
            EXPECT_EQ(qk.cycle_at(qk.time_at(c)), c) << hz << " Hz, cycle " << c;
        }
    }
}

TEST(QuantumKeeper, LargeTimesDoNotOverflow)
{
    quantum_keeper qk(1'000'000'000);
    const sim_time ten_years = at(std::chrono::duration_cast<sim_duration>(std::chrono::hours(24 * 365 * 10)));
    EXPECT_EQ(qk.time_at(qk.cycle_at(ten_years)), ten_years);
}

TEST(QuantumKeeper, BudgetEndsAtTheQuantumOrTheNextEventWhicheverIsFirst)
{
    quantum_keeper qk(100'000'000);
    EXPECT_EQ(qk.budget_end(at(1ms), std::nullopt), 100'000u);
    EXPECT_EQ(qk.budget_end(at(1ms), at(300us)), 30'000u);
    EXPECT_EQ(qk.budget_end(at(1ms), at(2ms)), 100'000u);
    EXPECT_TRUE(qk.need_sync(100'000, at(1ms)));
    EXPECT_TRUE(qk.need_sync(100'007, at(1ms))); // overshoot of the last block
    EXPECT_FALSE(qk.need_sync(99'999, at(1ms)));
}

TEST(QuantumKeeper, RejectsImpossibleClocks)
{
    EXPECT_THROW(quantum_keeper(0), adas::error);
    EXPECT_THROW(quantum_keeper(2'000'000'000), adas::error);
}

TEST(EventQueue, FiresInTimeOrderWithTiesInRegistrationOrder)
{
    event_queue q;
    std::vector<std::string> fired;
    timed_event a(q, "a", [&](sim_time t) { fired.push_back("a@" + std::to_string(t.time_since_epoch().count())); });
    timed_event b(q, "b", [&](sim_time t) { fired.push_back("b@" + std::to_string(t.time_since_epoch().count())); });
    timed_event c(q, "c", [&](sim_time t) { fired.push_back("c@" + std::to_string(t.time_since_epoch().count())); });
    c.schedule(at(100ns));
    b.schedule(at(50ns));
    a.schedule(at(100ns));
    EXPECT_EQ(q.next(), at(50ns));
    q.run_due(at(99ns));
    ASSERT_EQ(fired.size(), 1u);
    q.run_due(at(1us));
    EXPECT_EQ(fired, (std::vector<std::string>{"b@50", "a@100", "c@100"}));
    EXPECT_FALSE(q.next().has_value());
}

TEST(EventQueue, HandlersMayRescheduleAndDueOnesRunInTheSameCall)
{
    event_queue q;
    int n = 0;
    timed_event periodic(q, "p", [&](sim_time t) {
        ++n;
        periodic.schedule(t + 10ns);
    });
    periodic.schedule(at(10ns));
    q.run_due(at(45ns));
    EXPECT_EQ(n, 4); // 10, 20, 30, 40
    EXPECT_EQ(q.next(), at(50ns));
}

TEST(EventQueue, ReportsAnEarlierEventSoTheCpuCanShortenItsBudget)
{
    event_queue q;
    std::vector<sim_time> earlier;
    q.on_earlier_event([&](sim_time t) { earlier.push_back(t); });
    timed_event a(q, "a", [](sim_time) {});
    timed_event b(q, "b", [](sim_time) {});
    a.schedule(at(100ns));
    b.schedule(at(200ns)); // not earlier: no call
    b.schedule(at(40ns));
    EXPECT_EQ(earlier, (std::vector<sim_time>{at(100ns), at(40ns)}));
    a.cancel();
    b.cancel();
    EXPECT_FALSE(q.next().has_value());
}

TEST(SyncStrategy, FactoryKnowsItsNames)
{
    EXPECT_EQ(make_sync_strategy("single-thread", 4)->name(), "single-thread");
    EXPECT_EQ(make_sync_strategy("single-thread", 4)->threads(), 1u);
    auto p = make_sync_strategy("per-vecu-threads", 2, 2);
    EXPECT_EQ(p->name(), "per-vecu-threads");
    EXPECT_EQ(p->threads(), 2u);
    // Never more threads than vECUs; one thread is the single-thread strategy.
    EXPECT_EQ(make_sync_strategy("per-vecu-threads", 2, 8)->threads(), 2u);
    EXPECT_EQ(make_sync_strategy("per-vecu-threads", 1, 4)->name(), "single-thread");
    EXPECT_THROW(make_sync_strategy("round-robin-of-doom", 2), adas::error);
    EXPECT_EQ(make_sync_strategy("adaptive", 2, 2)->name(), "adaptive");
    EXPECT_EQ(sync_strategy_names().size(), 3u);
}

TEST(SyncStrategy, EmptyQuantaHandOffWithoutHanging)
{
    // Many quanta with nothing to run: the spin-then-block barrier must never lose a wake-up.
    auto p = make_sync_strategy("per-vecu-threads", 3, 3, std::chrono::microseconds(0));
    std::vector<vecu*> none;
    for (int i = 0; i < 20000; ++i) p->run_quantum(none, at(std::chrono::microseconds(i)));
    SUCCEED();
}

TEST(SyncStrategy, RunQuantaRunsTheStepOncePerQuantumInOrder)
{
    // Whichever thread arrives last runs the step; every strategy must call it once per quantum, in time order,
    // and stop exactly when it returns nothing.
    for (const char* name : {"per-vecu-threads", "single-thread", "adaptive"}) {
        auto p = make_sync_strategy(name, 3, 3, std::chrono::microseconds(0));
        std::vector<vecu*> none;
        std::vector<sim_time> seen;
        const sync_strategy::boundary_step step = [&](sim_time t) -> std::optional<sim_time> {
            seen.push_back(t);
            if (t >= at(std::chrono::microseconds(4999))) return std::nullopt;
            return t + std::chrono::microseconds(1);
        };
        p->run_quanta(none, at(std::chrono::microseconds(0)), step);
        ASSERT_EQ(seen.size(), 5000u) << name;
        for (std::size_t i = 0; i < seen.size(); ++i)
            ASSERT_EQ(seen[i], at(std::chrono::microseconds(static_cast<long>(i)))) << name;
        // A second chain after the first has ended, then a plain quantum: the workers are back in step.
        seen.clear();
        p->run_quanta(none, at(std::chrono::microseconds(4999)), step);
        EXPECT_EQ(seen.size(), 1u) << name;
        p->run_quantum(none, at(std::chrono::microseconds(6000)));
        // Chains of one quantum back to back (a tool stepping quantum by quantum), mixed with plain quanta: no
        // worker may miss a chain's end or the next publish.
        const sync_strategy::boundary_step once = [&](sim_time t) -> std::optional<sim_time> {
            seen.push_back(t);
            return std::nullopt;
        };
        seen.clear();
        for (int i = 0; i < 3000; ++i) {
            p->run_quanta(none, at(std::chrono::microseconds(7000 + i)), once);
            if (i % 3 == 0) p->run_quantum(none, at(std::chrono::microseconds(7000 + i)));
        }
        EXPECT_EQ(seen.size(), 3000u) << name;
    }
}

TEST(SyncStrategy, RunQuantaRethrowsWhatTheStepThrows)
{
    auto p = make_sync_strategy("per-vecu-threads", 2, 2, std::chrono::microseconds(0));
    std::vector<vecu*> none;
    int calls = 0;
    const sync_strategy::boundary_step step = [&](sim_time t) -> std::optional<sim_time> {
        if (++calls == 100) throw adas::error("boundary failed");
        return t + std::chrono::microseconds(1);
    };
    EXPECT_THROW(p->run_quanta(none, at(std::chrono::microseconds(0)), step), adas::error);
    EXPECT_EQ(calls, 100);
    // The strategy is still usable afterwards.
    calls = 0;
    const sync_strategy::boundary_step three = [&](sim_time t) -> std::optional<sim_time> {
        if (++calls == 3) return std::nullopt;
        return t + std::chrono::microseconds(1);
    };
    p->run_quanta(none, at(std::chrono::microseconds(200)), three);
    EXPECT_EQ(calls, 3);
}
