// LKA (paper Algorithm 1) against hand-computed cases: every branch of the algorithm, the normalisation loop, the
// invalid-sensor cases and the three operating modes.
#include <gtest/gtest.h>

#include <cmath>

#include "adas_apps/lka.h"

namespace {

lka_inputs centred()
{
    lka_inputs in{};
    in.lane_width = 3.5;
    in.road_width = 7.0;
    in.d_left = 1.75;
    in.d_right = 1.75;
    in.mode = LKA_KEEP_CENTRE;
    in.lane_select = LKA_LANE_ONGOING;
    return in;
}

lka_params defaults()
{
    lka_params p;
    lka_default_params(&p);
    return p;
}

} // namespace

TEST(Lka, OngoingLaneUsesTheRightLine)
{
    // d_opt = 3.5 / 2 = 1.75; d_diff = d_right - d_opt = 2.0 - 1.75 = 0.25;
    // steer = (0.01 + 0.02) - 0.25 / 7 = 0.03 - 0.035714285714... = -0.005714285714...
    const lka_params p = defaults();
    lka_inputs in = centred();
    in.d_right = 2.0;
    in.d_left = 1.5;
    in.veh_road_angle = 0.01;
    in.seg_rel_yaw = 0.02;
    double steer = 99, diff = 99;
    ASSERT_EQ(lka_steer_angle(&p, &in, &steer, &diff), 1);
    EXPECT_DOUBLE_EQ(diff, 0.25);
    EXPECT_NEAR(steer, 0.03 - 0.25 / 7.0, 1e-15);
    EXPECT_NEAR(steer, -0.0057142857142857, 1e-12);
    EXPECT_LT(steer, 0) << "too far left of the right line: steer right (negative)";
}

TEST(Lka, IncomingLaneUsesTheLeftLine)
{
    // d_diff = d_opt - d_left = 1.75 - 1.0 = 0.75; steer = 0.03 - 0.75 / 7 = -0.077142857...
    const lka_params p = defaults();
    lka_inputs in = centred();
    in.lane_select = LKA_LANE_INCOMING;
    in.d_left = 1.0;
    in.d_right = 99; // not used for the incoming lane
    in.veh_road_angle = 0.01;
    in.seg_rel_yaw = 0.02;
    double steer = 0, diff = 0;
    ASSERT_EQ(lka_steer_angle(&p, &in, &steer, &diff), 1);
    EXPECT_DOUBLE_EQ(diff, 0.75);
    EXPECT_NEAR(steer, -0.0771428571428571, 1e-12);
}

TEST(Lka, CentredAndAlignedNeedsNoSteering)
{
    const lka_params p = defaults();
    lka_inputs in = centred();
    double steer = 1, diff = 1;
    ASSERT_EQ(lka_steer_angle(&p, &in, &steer, &diff), 1);
    EXPECT_EQ(steer, 0.0);
    EXPECT_EQ(diff, 0.0);
}

TEST(Lka, GainsScaleTheTwoTerms)
{
    lka_params p = defaults();
    p.angle_gain = 0.5;
    p.distance_gain = 2.0;
    lka_inputs in = centred();
    in.d_right = 2.45; // d_diff 0.7 -> 2 * 0.7 / 7 = 0.2
    in.veh_road_angle = 0.1;
    in.seg_rel_yaw = 0.1; // 0.5 * 0.2 = 0.1
    double steer = 0, diff = 0;
    ASSERT_EQ(lka_steer_angle(&p, &in, &steer, &diff), 1);
    EXPECT_NEAR(steer, 0.1 - 0.2, 1e-12);
}

TEST(Lka, NormalisesToPlusMinusPi)
{
    EXPECT_NEAR(lka_normalize_angle(3.5), 3.5 - 2 * M_PI, 1e-12);
    EXPECT_NEAR(lka_normalize_angle(-3.5), -3.5 + 2 * M_PI, 1e-12);
    EXPECT_NEAR(lka_normalize_angle(10.0), 10.0 - 4 * M_PI, 1e-12) << "two turns of the while loop";
    EXPECT_NEAR(lka_normalize_angle(-10.0), -10.0 + 4 * M_PI, 1e-12);
    EXPECT_EQ(lka_normalize_angle(1.0), 1.0);
    EXPECT_EQ(lka_normalize_angle(M_PI), M_PI) << "pi itself stays";
    // Through the algorithm: 3.0 + 0.5 - 0 = 3.5 rad -> -2.783...
    const lka_params p = defaults();
    lka_inputs in = centred();
    in.veh_road_angle = 3.0;
    in.seg_rel_yaw = 0.5;
    double steer = 0, diff = 0;
    ASSERT_EQ(lka_steer_angle(&p, &in, &steer, &diff), 1);
    EXPECT_NEAR(steer, -2.7831853071795862, 1e-12);
}

TEST(Lka, InvalidSensorsGiveNoAngle)
{
    const lka_params p = defaults();
    double steer = 42, diff = 42;
    lka_inputs in = centred();
    in.lane_width = -1;
    EXPECT_EQ(lka_steer_angle(&p, &in, &steer, &diff), 0);
    in = centred();
    in.road_width = -1;
    EXPECT_EQ(lka_steer_angle(&p, &in, &steer, &diff), 0);
    in = centred();
    in.d_right = -1;
    EXPECT_EQ(lka_steer_angle(&p, &in, &steer, &diff), 0) << "ongoing lane needs the right line";
    EXPECT_EQ(steer, 42) << "outputs untouched when invalid";
    EXPECT_EQ(diff, 42);
    in.lane_select = LKA_LANE_INCOMING;
    EXPECT_EQ(lka_steer_angle(&p, &in, &steer, &diff), 1) << "incoming lane does not";
    in = centred();
    in.d_left = -1;
    EXPECT_EQ(lka_steer_angle(&p, &in, &steer, &diff), 1) << "ongoing lane does not need the left line";
    in.lane_select = LKA_LANE_INCOMING;
    EXPECT_EQ(lka_steer_angle(&p, &in, &steer, &diff), 0);
}

TEST(Lka, ModeOffAndUnknownModesKeepHandsOff)
{
    const lka_params p = defaults();
    lka_state s;
    lka_init(&s);
    lka_inputs in = centred();
    in.d_right = 3.0;
    in.mode = LKA_OFF;
    lka_outputs o = lka_step(&p, &s, &in);
    EXPECT_EQ(o.active, 0);
    EXPECT_EQ(o.steer, 0.0);
    in.mode = 7;
    o = lka_step(&p, &s, &in);
    EXPECT_EQ(o.active, 0);
}

TEST(Lka, KeepCentreSteersAndIsLimited)
{
    const lka_params p = defaults();
    lka_state s;
    lka_init(&s);
    lka_inputs in = centred();
    in.d_right = 2.0;
    lka_outputs o = lka_step(&p, &s, &in);
    EXPECT_EQ(o.active, 1);
    EXPECT_NEAR(o.steer, -0.25 / 7.0, 1e-15);
    EXPECT_DOUBLE_EQ(o.d_diff, 0.25);
    in.veh_road_angle = 1.0; // 1.0 - 0.0357 > max_steer 0.3
    o = lka_step(&p, &s, &in);
    EXPECT_EQ(o.steer, p.max_steer);
    in.veh_road_angle = -1.0;
    o = lka_step(&p, &s, &in);
    EXPECT_EQ(o.steer, -p.max_steer);
    in.lane_width = -1; // lines lost: hand back to the driver
    o = lka_step(&p, &s, &in);
    EXPECT_EQ(o.active, 0);
}

TEST(Lka, AvoidDepartureInterveningWithHysteresis)
{
    const lka_params p = defaults(); // departure 1.2 m, release 1.6 m
    lka_state s;
    lka_init(&s);
    lka_inputs in = centred();
    in.mode = LKA_AVOID_DEPARTURE;
    lka_outputs o = lka_step(&p, &s, &in);
    EXPECT_EQ(o.active, 0) << "centred: the driver steers";
    in.d_left = 2.4;
    in.d_right = 1.1; // near the right line
    o = lka_step(&p, &s, &in);
    EXPECT_EQ(o.active, 1);
    EXPECT_GT(o.steer, 0) << "pull back left: d_diff = 1.1 - 1.75 < 0";
    EXPECT_NEAR(o.steer, 0.65 / 7.0, 1e-12);
    in.d_left = 2.1;
    in.d_right = 1.4; // between the thresholds: keeps steering
    EXPECT_EQ(lka_step(&p, &s, &in).active, 1);
    in.d_left = 1.75;
    in.d_right = 1.75; // both beyond 1.6: hands back
    EXPECT_EQ(lka_step(&p, &s, &in).active, 0);
    in.d_left = 1.4;
    in.d_right = 2.1; // between again, but not intervening: stays passive
    EXPECT_EQ(lka_step(&p, &s, &in).active, 0);
    in.d_left = 1.0; // near the left line
    in.d_right = 2.5;
    o = lka_step(&p, &s, &in);
    EXPECT_EQ(o.active, 1);
    EXPECT_LT(o.steer, 0) << "pull back right";
    in.mode = LKA_KEEP_CENTRE;
    lka_step(&p, &s, &in);
    EXPECT_EQ(s.intervening, 0) << "another mode resets the intervention";
}
