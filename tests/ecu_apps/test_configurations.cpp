// The ADAS functions driving the ODE car on the country road through adas-cosim, once per system configuration
// (docs/adas-apps.md "Tests"): the same 15 s drive, starting 0.8 m right of the lane centre and 0.03 rad off the
// road direction, must show LKA bringing the car back into the lane centre (|lateral offset| < 0.5 m once settled)
// and ATC reaching at least 4th gear with legal shifts only (one gear at a time, at least atc_min_gear_time apart,
// never back to neutral).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "support/process.h"
#include "support/results_csv.h"
#include "support/temp_dir.h"

namespace {

namespace fs = std::filesystem;
using adas::test_support::temp_dir;

/// Runs scenarios/<name>.ssd for 15 s with the start offset; returns the result columns.
std::map<std::string, std::vector<double>> drive(const std::string& name, const temp_dir& dir)
{
    const auto ssd = adas::test::scenario_for_build(fs::path(ADAS_TEST_SOURCE_DIR) / "scenarios" / (name + ".ssd"),
                                                    dir.path(), ADAS_TEST_FMU_DIR);
    const auto r = adas::test::run_command(
        adas::test::cosim() + " run " + ssd.string() + " --stop 15 -q --out " + (dir.path() / "out").string() +
        " --param vehicle.start_edge= --param vehicle.start_x=20 --param vehicle.start_y=-2.55"
        " --param vehicle.start_yaw=0.03");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return adas::test::read_columns(dir.path() / "out" / "results.csv");
}

class Configuration : public testing::TestWithParam<std::string> {};

TEST_P(Configuration, KeepsTheLaneAndShiftsUpLegally)
{
    temp_dir dir;
    auto csv = drive(GetParam(), dir);
    const auto& t = csv["time"];
    ASSERT_GT(t.size(), 7000u) << "15 s at 2 ms";
    const auto& dl = csv["vehicle.lane_d_left"];
    const auto& dr = csv["vehicle.lane_d_right"];
    ASSERT_EQ(dl.size(), t.size());
    // Settling: the start offset must be gone after 6 s (LKA's closed loop at 0..15 m/s takes ~5 s on this car).
    double worst = 0, first = std::fabs((dl[0] - dr[0]) / 2);
    for (std::size_t i = 0; i < t.size(); ++i) {
        if (t[i] < 6.0) continue;
        ASSERT_GE(dl[i], 0) << "left line lost at t = " << t[i];
        ASSERT_GE(dr[i], 0) << "right line lost at t = " << t[i];
        worst = std::max(worst, std::fabs((dl[i] - dr[i]) / 2));
    }
    EXPECT_NEAR(first, 0.8, 0.1) << "the drive starts off-centre";
    EXPECT_LT(worst, 0.5) << "lateral offset after settling";

    // Gears: the command sequence is legal and the vehicle follows it to at least 4th.
    const auto& cmd = csv[GetParam() == "country_adas" ? "adas.gear_cmd" : "vp.gear_cmd"];
    const auto& gear = csv["vehicle.gear"];
    ASSERT_EQ(cmd.size(), t.size());
    double last_change = -1e9, top = 0;
    for (std::size_t i = 1; i < t.size(); ++i) {
        top = std::max(top, gear[i]);
        if (cmd[i] == cmd[i - 1]) continue;
        EXPECT_EQ(std::fabs(cmd[i] - cmd[i - 1]), 1.0) << "one gear at a time, t = " << t[i];
        EXPECT_GE(cmd[i], 1.0) << "no neutral once started, t = " << t[i];
        if (cmd[i - 1] >= 1) {
            EXPECT_GE(t[i] - last_change, 1.0 - 1e-9) << "time in gear, t = " << t[i];
        }
        last_change = t[i];
    }
    EXPECT_GE(top, 4.0) << "ATC reaches 4th gear in 15 s";
}

INSTANTIATE_TEST_SUITE_P(Country, Configuration, testing::Values(std::string("country_adas")),
                         [](const auto& info) { return info.param; });

} // namespace
