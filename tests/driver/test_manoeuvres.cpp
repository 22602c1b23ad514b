// The manoeuvre file: every action and trigger, comments and blank lines, and errors with file:line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "adas/core/error.h"
#include "adas/driver/manoeuvre.h"
#include "support/temp_dir.h"

using namespace adas::driver;

namespace {

/// The message of the adas::error that parsing `text` throws ("" if none).
std::string error_of(const std::string& text)
{
    try {
        parse_manoeuvres(text, "drive.man");
    } catch (const adas::error& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST(Manoeuvres, ParsesEveryActionAndTrigger)
{
    const auto m = parse_manoeuvres("# a city drive\n"
                                    "\n"
                                    "t=5 lka_mode 2\n"
                                    "s=120.5 lane_select 1   # overtake\n"
                                    "t=8 throttle 0.6 2\n"
                                    "t=12 speed 8.5\n"
                                    "t=14 speed off\n"
                                    "s=300 stop\n",
                                    "drive.man");
    ASSERT_EQ(m.size(), 6u);
    EXPECT_FALSE(m[0].at_distance);
    EXPECT_EQ(m[0].time, adas::at_seconds(5));
    EXPECT_EQ(m[0].action, manoeuvre_action::lka_mode);
    EXPECT_EQ(m[0].mode, 2);
    EXPECT_EQ(m[0].line, 3);
    EXPECT_TRUE(m[1].at_distance);
    EXPECT_DOUBLE_EQ(m[1].distance, 120.5);
    EXPECT_EQ(m[1].action, manoeuvre_action::lane_select);
    EXPECT_EQ(m[1].mode, 1);
    EXPECT_EQ(m[2].action, manoeuvre_action::throttle_pulse);
    EXPECT_DOUBLE_EQ(m[2].value, 0.6);
    EXPECT_EQ(m[2].duration, std::chrono::seconds(2));
    EXPECT_EQ(m[3].action, manoeuvre_action::speed);
    EXPECT_DOUBLE_EQ(m[3].value, 8.5);
    EXPECT_EQ(m[4].action, manoeuvre_action::speed_off);
    EXPECT_EQ(m[5].action, manoeuvre_action::stop);
    EXPECT_EQ(m[5].line, 8);
}

TEST(Manoeuvres, ErrorsNameFileAndLine)
{
    EXPECT_NE(error_of("t=1 lka_mode 1\nx=3 stop\n").find("drive.man:2: 'x=3' is not a trigger"), std::string::npos);
    EXPECT_NE(error_of("t=abc stop\n").find("drive.man:1: 'abc' is not a number"), std::string::npos);
    EXPECT_NE(error_of("t=-1 stop\n").find("drive.man:1: time -1 s is negative"), std::string::npos);
    EXPECT_NE(error_of("s=-5 stop\n").find("drive.man:1: distance -5 m is negative"), std::string::npos);
    EXPECT_NE(error_of("t=1\n").find("drive.man:1: no action"), std::string::npos);
    EXPECT_NE(error_of("\n\nt=1 jump\n").find("drive.man:3: unknown action 'jump'"), std::string::npos);
    EXPECT_NE(error_of("t=1 lka_mode 3\n").find("drive.man:1: lka_mode must be an integer 0..2"), std::string::npos);
    EXPECT_NE(error_of("t=1 lka_mode 1.5\n").find("lka_mode must be an integer"), std::string::npos);
    EXPECT_NE(error_of("t=1 lane_select 2\n").find("lane_select must be an integer 0..1"), std::string::npos);
    EXPECT_NE(error_of("t=1 throttle 1.5 2\n").find("throttle value 1.5 is outside 0..1"), std::string::npos);
    EXPECT_NE(error_of("t=1 throttle 0.5 0\n").find("throttle duration 0 s must be positive"), std::string::npos);
    EXPECT_NE(error_of("t=1 throttle 0.5\n").find("throttle takes 2 argument(s)"), std::string::npos);
    EXPECT_NE(error_of("t=1 stop now\n").find("stop takes 0 argument(s)"), std::string::npos);
    EXPECT_NE(error_of("t=1 speed -3\n").find("target speed -3 m/s is negative"), std::string::npos);
}

TEST(Manoeuvres, LoadsAFileAndReportsAMissingOne)
{
    adas::test_support::temp_dir dir;
    std::ofstream(dir / "m.txt") << "t=1 stop\n";
    EXPECT_EQ(load_manoeuvres(dir / "m.txt").size(), 1u);
    try {
        load_manoeuvres(dir / "missing.txt");
        FAIL() << "no error";
    } catch (const adas::error& e) {
        EXPECT_NE(std::string(e.what()).find("cannot read manoeuvre file"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("missing.txt"), std::string::npos);
    }
}
