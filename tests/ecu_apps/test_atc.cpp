// ATC (paper Fig. 7) against hand-computed cases: every transition of the flow chart, the wait-time rule, the
// start from neutral, the return to first gear when stopping and no unrequested neutral.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "adas_apps/atc.h"

namespace {

struct atc {
    atc_params p{};
    atc_state s{};
    atc()
    {
        atc_default_params(&p); // up 3500, down 1500, kickdown below 2200 at throttle >= 0.9, 1 s in gear
        atc_init(&s, 0.0);
    }
    int step(double t, double rpm, double throttle, int clutch_released = 1)
    {
        const atc_inputs in{rpm, clutch_released, throttle};
        return atc_step(&p, &s, &in, t);
    }
};

} // namespace

TEST(Atc, StartsInNeutralAndEngagesFirstOnThrottle)
{
    atc a;
    EXPECT_EQ(a.s.gear, 0);
    EXPECT_EQ(a.step(0.0, 800, 0.0), 0);
    EXPECT_EQ(a.s.branch, ATC_IDLE);
    EXPECT_EQ(a.step(0.1, 800, 0.04), 0) << "below the start threshold 0.05";
    EXPECT_EQ(a.step(0.2, 800, 0.3), 1);
    EXPECT_EQ(a.s.branch, ATC_START);
    EXPECT_EQ(a.s.shifts, 1u);
    EXPECT_DOUBLE_EQ(a.s.last_shift, 0.2);
}

TEST(Atc, WaitsWhileTheClutchIsNotReleased)
{
    atc a;
    a.step(0.0, 800, 0.5);
    EXPECT_EQ(a.step(5.0, 5000, 0.5, 0), 1) << "rpm above the upshift threshold, but a shift is in progress";
    EXPECT_EQ(a.s.branch, ATC_WAIT_CLUTCH);
    EXPECT_EQ(a.step(5.1, 5000, 0.5, 1), 2);
    EXPECT_EQ(a.s.branch, ATC_UPSHIFT);
}

TEST(Atc, KeepsTheMinimumTimeInGear)
{
    atc a;
    a.step(0.0, 800, 0.5); // first gear at t = 0
    EXPECT_EQ(a.step(0.999, 4000, 0.5), 1);
    EXPECT_EQ(a.s.branch, ATC_WAIT_TIME);
    EXPECT_EQ(a.step(1.0, 4000, 0.5), 2) << "exactly min_gear_time later is allowed";
    EXPECT_EQ(a.step(1.5, 4000, 0.5), 2);
    EXPECT_EQ(a.s.branch, ATC_WAIT_TIME);
    EXPECT_EQ(a.step(2.0, 4000, 0.5), 3);
}

TEST(Atc, ShiftsUpAndDownAtTheThresholds)
{
    atc a;
    a.step(0.0, 800, 0.5);
    EXPECT_EQ(a.step(1.0, 3500, 0.5), 1) << "3500 is not above 3500";
    EXPECT_EQ(a.s.branch, ATC_HOLD);
    EXPECT_EQ(a.step(1.0, 3501, 0.5), 2);
    EXPECT_EQ(a.step(2.0, 1500, 0.5), 2) << "1500 is not below 1500";
    EXPECT_EQ(a.s.branch, ATC_HOLD);
    EXPECT_EQ(a.step(2.0, 1499, 0.5), 1);
    EXPECT_EQ(a.s.branch, ATC_DOWNSHIFT);
}

TEST(Atc, KicksDownWhenMorePowerIsRequested)
{
    atc a;
    a.s.gear = 3;
    a.s.last_shift = -10;
    EXPECT_EQ(a.step(0.0, 2300, 0.95), 3) << "rpm not below the kickdown threshold: hold";
    EXPECT_EQ(a.s.branch, ATC_HOLD);
    EXPECT_EQ(a.step(0.0, 2100, 0.85), 3) << "throttle below the kickdown threshold: hold";
    EXPECT_EQ(a.step(0.0, 2100, 0.9), 2);
    EXPECT_EQ(a.s.branch, ATC_KICKDOWN);
    EXPECT_EQ(a.step(0.5, 1900, 1.0), 2) << "the next kickdown waits for the time in gear";
    EXPECT_EQ(a.step(1.0, 1900, 1.0), 1);
    EXPECT_EQ(a.s.branch, ATC_KICKDOWN);
    EXPECT_EQ(a.step(3.0, 1900, 1.0), 1) << "no kickdown below first gear";
    EXPECT_EQ(a.s.branch, ATC_HOLD);
}

TEST(Atc, NeverShiftsIntoNeutralOrAboveTheTopGear)
{
    atc a;
    a.step(0.0, 800, 0.5);
    for (int i = 1; i <= 20; ++i) EXPECT_EQ(a.step(i, 600, 0.0), 1) << "stopped: stays in first, never neutral";
    a.s.gear = 6;
    a.s.last_shift = 0;
    EXPECT_EQ(a.step(100, 6500, 1.0), 6);
    EXPECT_EQ(a.s.branch, ATC_HOLD);
}

TEST(Atc, ComesBackToFirstGearWhenStopping)
{
    atc a;
    a.s.gear = 5;
    a.s.last_shift = 0;
    std::vector<std::pair<double, int>> commands;
    for (int k = 0; k <= 100; ++k) { // 10 s at 100 ms, the engine near idle
        const double t = 0.1 * k;
        const int before = a.s.gear;
        const int g = a.step(t, 900, 0.0);
        if (g != before) commands.emplace_back(t, g);
    }
    ASSERT_EQ(commands.size(), 4u);
    EXPECT_EQ(commands.back().second, 1);
    for (std::size_t i = 0; i < commands.size(); ++i) {
        EXPECT_EQ(commands[i].second, 4 - static_cast<int>(i)) << "one gear at a time";
        EXPECT_NEAR(commands[i].first, 1.0 + static_cast<double>(i), 1e-9) << "one per min_gear_time";
    }
}

TEST(Atc, NoTwoShiftsCloserThanTheMinimumTimeOnRandomInputs)
{
    // A fixed pseudo-random drive (a small LCG, so the sequence is the same everywhere): whatever the inputs,
    // commands are at least min_gear_time apart, stay within 0..max_gear, change by one gear, and neutral only
    // before the start.
    atc a;
    std::uint32_t x = 12345;
    auto rnd = [&] {
        x = x * 1664525u + 1013904223u;
        return (x >> 8) / double(1u << 24);
    };
    double last = -1;
    int prev = 0;
    bool started = false;
    for (int k = 0; k < 20000; ++k) {
        const double t = 0.001 * k;
        const int g = a.step(t, 600 + 5000 * rnd(), rnd(), rnd() > 0.1);
        if (g != prev) {
            if (prev != 0) {
                EXPECT_GE(t - last, a.p.min_gear_time - 1e-12) << "at t = " << t;
            }
            EXPECT_EQ(std::abs(g - prev), 1) << "at t = " << t;
            last = t;
            started = true;
        }
        EXPECT_GE(g, started ? 1 : 0);
        EXPECT_LE(g, a.p.max_gear);
        prev = g;
    }
    EXPECT_GT(a.s.shifts, 5u) << "the random drive shifted";
}
