// The driver model in route mode, closed loop with a kinematic bicycle (no ODE) on small nets: a route with a lane
// change and a turn on the cross net, a block round with four turns and a 30 km/h side, a motorway at 60–130 km/h
// with the human imperfection and its reaction delay (bounded offset, no growing oscillation, where the old fixed
// preview diverges), the start from standstill, the stop at the end of the route, giving way, the LKA hand-over,
// the errors, and lane mode left as it was.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "adas/core/error.h"
#include "adas/driver/driver_model.h"
#include "driver_test_support.h"

using namespace adas::driver;

namespace {

std::string net_file(const std::string& name) { return std::string(ADAS_DRIVER_TEST_NET_DIR) + "/" + name + ".net.xml"; }

/// A kinematic bicycle in net coordinates: rear axle moving along the heading, yaw rate v·tan(δ)/wheelbase, the
/// steering wheel following the command at up to 0.8 rad/s (the car preset's rate), pedals as the driver's feed-forward
/// assumes less a little drag. The driver gets the centre of gravity (front_axle_offset behind the front axle).
struct bicycle {
    double x = 0, y = 0, yaw = 0, v = 0; ///< centre of gravity, heading, speed
    double steer = 0;                     ///< road-wheel angle
    double steer_rate = 0.8;              ///< [rad/s]
    double drag = 0.05;                   ///< [m/s²]
    double yield_dist = -1;               ///< given to the driver as it is
    double route_left = -1;

    driver_inputs inputs() const
    {
        driver_inputs in;
        in.speed = v;
        in.x = x;
        in.y = y;
        in.yaw = yaw;
        in.gear = 3;
        in.engine_rpm = 2500;
        in.yield_dist = yield_dist;
        in.route_left = route_left;
        return in;
    }
    void advance(const drive_sample& s, const driver_params& p, double h)
    {
        const int sub = 5; // 2 ms, as the vehicle
        const double dt = h / sub, lr = p.wheelbase - p.front_axle_offset;
        for (int k = 0; k < sub; ++k) {
            const double a = s.throttle * p.throttle_accel - s.brake * p.brake_decel - (v > 0 ? drag : 0.0);
            v = std::max(0.0, v + a * dt);
            steer += std::clamp(s.steer_driver - steer, -steer_rate * dt, steer_rate * dt);
            double rx = x - lr * std::cos(yaw), ry = y - lr * std::sin(yaw);
            rx += v * std::cos(yaw) * dt;
            ry += v * std::sin(yaw) * dt;
            yaw += v / p.wheelbase * std::tan(steer) * dt;
            x = rx + lr * std::cos(yaw);
            y = ry + lr * std::sin(yaw);
        }
    }
    /// Placed with its measuring point at `pos` along `lane` (its centre line), heading along it.
    void place(const adas::vehicle::road_network& net, const std::string& edge, int lane, double pos, const driver_params& p)
    {
        const auto pose = net.lane_pose(net.lane(edge, lane), pos);
        yaw = pose.yaw_rad;
        x = pose.x_m - p.front_axle_offset * std::cos(yaw);
        y = pose.y_m - p.front_axle_offset * std::sin(yaw);
    }
};

/// What a drive did, step by step.
struct trace {
    std::vector<double> t, offset, speed, progress, curve_speed, target;
    std::vector<int> lka, turns;
    std::vector<bool> changing, done;
    double max_abs_offset(double from = 0, double to = 1e9) const
    {
        double m = 0;
        for (std::size_t k = 0; k < t.size(); ++k)
            if (t[k] >= from && t[k] <= to) m = std::max(m, std::abs(offset[k]));
        return m;
    }
    double rms_offset(double from = 0, double to = 1e9) const
    {
        double s = 0;
        int n = 0;
        for (std::size_t k = 0; k < t.size(); ++k)
            if (t[k] >= from && t[k] <= to) {
                s += offset[k] * offset[k];
                ++n;
            }
        return n ? std::sqrt(s / n) : 0.0;
    }
};

/// Drives `model` with `car` for up to `seconds` (until the route is done and 3 s more, if `until_done`).
trace drive(driver_model& model, bicycle& car, double seconds, bool until_done = true,
            const std::function<void(double, bicycle&)>& world = {})
{
    const double h = 0.01;
    const auto step = adas::from_seconds(h);
    adas::sim_time t{};
    trace tr;
    double done_at = -1;
    for (long k = 0; k < std::lround(seconds / h); ++k) {
        const double ts = adas::to_seconds(t);
        if (world) world(ts, car);
        const drive_sample s = model.step(t, step, car.inputs());
        const auto& d = model.diagnostics();
        tr.t.push_back(ts);
        tr.offset.push_back(d.path_offset);
        tr.speed.push_back(car.v);
        tr.progress.push_back(d.route_progress);
        tr.curve_speed.push_back(d.curve_speed);
        tr.target.push_back(d.target_speed);
        tr.lka.push_back(s.lka_mode);
        tr.turns.push_back(d.turns_done);
        tr.changing.push_back(d.lane_changing);
        tr.done.push_back(d.route_done);
        car.advance(s, model.params(), h);
        t += step;
        if (d.route_done && done_at < 0) done_at = ts;
        if (until_done && done_at >= 0 && ts > done_at + 3.0) break;
    }
    return tr;
}

driver_params route_params(const std::string& net, const std::string& route)
{
    driver_params p;
    p.net = net_file(net);
    p.route = route;
    return p;
}

void print(const char* what, const trace& tr)
{
    std::printf("[ figures  ] %s: %.0f s, offset RMS %.3f m, max %.3f m, top speed %.2f m/s\n", what, tr.t.back(),
                tr.rms_offset(), tr.max_abs_offset(), *std::max_element(tr.speed.begin(), tr.speed.end()));
}

} // namespace

TEST(DriverRoute, ChangesLaneAndTurnsRightOnTheCrossNet)
{
    // w_c in lane 1 from standstill, 10 m in; the right turn into c_s leaves from lane 0: change, turn, stop before
    // the end of c_s
    driver_model m(route_params("cross", "w_c c_s"));
    bicycle car;
    const auto net = adas::vehicle::road_network::load(net_file("cross"));
    car.place(net, "w_c", 1, 10.0, m.params());
    const trace tr = drive(m, car, 120.0);
    print("cross w_c lane 1 -> c_s", tr);
    ASSERT_TRUE(tr.done.back()) << "not at the end of the route after " << tr.t.back() << " s";
    EXPECT_EQ(tr.turns.back(), 1);
    EXPECT_TRUE(std::any_of(tr.changing.begin(), tr.changing.end(), [](bool b) { return b; }));
    EXPECT_LE(tr.rms_offset(), 0.25);
    EXPECT_LE(tr.max_abs_offset(), 0.4);
    // stopped route_end_margin before the end of the route, and the path was the planned one (lane 0 at the end)
    const route_path& path = *m.path();
    EXPECT_EQ(path.legs()[0].entry_lane, 1);
    EXPECT_NEAR(path.length() - tr.progress.back(), m.params().route_end_margin, 1.5);
    EXPECT_LT(car.v, 0.05);
    // the turn is taken at the curve speed: at most a little above sqrt(2 / curvature)
    double max_lat = 0;
    for (std::size_t k = 0; k < tr.t.size(); ++k)
        max_lat = std::max(max_lat, tr.speed[k] * tr.speed[k] * std::abs(path.curvature_at(tr.progress[k])));
    std::printf("[ figures  ] cross: largest lateral acceleration on the path %.2f m/s^2\n", max_lat);
    EXPECT_LT(max_lat, 2.0 * 1.25);
}

TEST(DriverRoute, DrivesABlockRoundWithFourTurnsAndASlowerSide)
{
    driver_model m(route_params("block", "w0_sw sw_se se_ne ne_nw nw_sw sw_w0"));
    bicycle car;
    const auto net = adas::vehicle::road_network::load(net_file("block"));
    car.place(net, "w0_sw", 0, 10.0, m.params());
    const trace tr = drive(m, car, 300.0);
    print("block round", tr);
    ASSERT_TRUE(tr.done.back());
    EXPECT_EQ(tr.turns.back(), 4);
    EXPECT_LE(tr.rms_offset(), 0.25);
    EXPECT_LE(tr.max_abs_offset(), 0.5);
    // on the 30 km/h side (ne_nw) the speed keeps to 8.33 m/s: it braked before it, not on it
    const route_path& path = *m.path();
    for (std::size_t k = 0; k < tr.t.size(); ++k) {
        const auto& pc = path.piece_at(tr.progress[k]);
        if (pc.what == path_piece::kind::lane && net.edges()[net.lanes()[pc.lane].edge].id == "ne_nw" &&
            tr.progress[k] > pc.begin_m + 3.0) {
            ASSERT_LE(tr.speed[k], 8.33 * 1.03) << tr.t[k];
        }
    }
    // and it drove 50 km/h where it could
    EXPECT_GT(*std::max_element(tr.speed.begin(), tr.speed.end()), 13.0);
}

TEST(DriverRoute, StaysOnTheMotorwayAt120KmhWithReactionDelayWithoutGrowingOscillation)
{
    // 2 km straight, a 1000 m left curve, 1.5 km straight at 33.33 m/s, the default imperfection (reaction delay
    // 0.3 s, drift 0.15 m, noise 0.05 m): the offset stays within 0.5 m and the late peaks are no larger than the
    // early ones.
    driver_params p = route_params("motorway", "m0_m1 m1_m2 m2_m3");
    ASSERT_DOUBLE_EQ(p.reaction_delay, 0.3);
    driver_model m(p);
    bicycle car;
    const auto net = adas::vehicle::road_network::load(net_file("motorway"));
    car.place(net, "m0_m1", 0, 10.0, p);
    car.v = 33.33;
    const trace tr = drive(m, car, 100.0, false);
    print("motorway 120 km/h", tr);
    EXPECT_GT(tr.progress.back(), 3000.0);
    EXPECT_LE(tr.max_abs_offset(), 0.5);
    EXPECT_LE(tr.rms_offset(), 0.25);
    const double early = tr.max_abs_offset(5, 35), late = tr.max_abs_offset(65, 95);
    std::printf("[ figures  ] motorway 120 km/h: peak |offset| 5-35 s %.3f m, 65-95 s %.3f m\n", early, late);
    EXPECT_LE(late, 1.5 * early + 0.05);
}

TEST(DriverRoute, FixedPreviewOscillatesWhereTheSpeedDependentLookAheadIsStable)
{
    // The proof by contrast: the same drive with the look-ahead fixed at the lane mode's 12.65 m (wheelbase +
    // 10 m preview) and the same 0.3 s reaction delay oscillates with growing amplitude at 25 m/s (every swing
    // about 1.3 times the last, measured) and leaves the lane; the speed-dependent look-ahead (24.5 m there) settles.
    // Imperfection off, a 0.3 m initial offset.
    auto run = [](bool fixed) {
        driver_params p = route_params("motorway", "m0_m1 m1_m2 m2_m3");
        p.drift_amplitude = 0;
        p.noise_std = 0;
        p.speed_factor = 0.75; // 25 m/s
        if (fixed) {
            p.look_ahead_base = p.look_ahead_min = p.look_ahead_max = p.wheelbase + 10.0;
            p.look_ahead_time = 0;
        }
        driver_model m(p);
        bicycle car;
        const auto net = adas::vehicle::road_network::load(net_file("motorway"));
        car.place(net, "m0_m1", 0, 10.0, p);
        car.y += 0.3;
        car.v = 25.0;
        return drive(m, car, 40.0, false);
    };
    const trace fixed = run(true), adaptive = run(false);
    std::printf("[ figures  ] 25 m/s, 0.3 m off: fixed 12.65 m look-ahead peak 0.5-2 s %.2f m, 4-6 s %.2f m, 0-40 s %.2f m; "
                "speed-dependent %.2f m, 20-40 s %.4f m\n", fixed.max_abs_offset(0.5, 2), fixed.max_abs_offset(4, 6),
                fixed.max_abs_offset(), adaptive.max_abs_offset(), adaptive.max_abs_offset(20, 40));
    EXPECT_GT(fixed.max_abs_offset(4, 6), 2.0 * fixed.max_abs_offset(0.5, 2)); // grows
    EXPECT_GT(fixed.max_abs_offset(), 1.75);                                    // out of its lane
    EXPECT_LT(adaptive.max_abs_offset(20, 40), 0.02);                           // settled
    EXPECT_LE(adaptive.max_abs_offset(), 0.35);
}

TEST(DriverRoute, OffsetStaysSmallFrom60To130Kmh)
{
    for (double kmh : {60.0, 90.0, 110.0, 130.0}) {
        driver_params p = route_params("motorway", "m0_m1 m1_m2 m2_m3");
        p.speed_factor = kmh / 3.6 / 33.33;
        driver_model m(p);
        bicycle car;
        const auto net = adas::vehicle::road_network::load(net_file("motorway"));
        car.place(net, "m0_m1", 0, 10.0, p);
        car.v = kmh / 3.6;
        const trace tr = drive(m, car, 3500.0 / car.v, false);
        std::printf("[ figures  ] motorway %.0f km/h: offset RMS %.3f m, max %.3f m (peaks 5-35 s %.3f m, last 30 s %.3f m)\n",
                    kmh, tr.rms_offset(), tr.max_abs_offset(), tr.max_abs_offset(5, 35),
                    tr.max_abs_offset(tr.t.back() - 30, tr.t.back()));
        EXPECT_LE(tr.rms_offset(), 0.25) << kmh;
        EXPECT_LE(tr.max_abs_offset(), 0.5) << kmh;
        EXPECT_LE(tr.max_abs_offset(tr.t.back() - 30, tr.t.back()), 1.5 * tr.max_abs_offset(5, 35) + 0.05) << kmh;
    }
}

TEST(DriverRoute, StartsFromStandstillAndStopsBeforeTheEndOfTheRoute)
{
    // No route_left from traffic: the driver knows the end from its path, stops route_end_margin before it and stays.
    driver_model m(route_params("cross", "w_c c_e"));
    bicycle car;
    const auto net = adas::vehicle::road_network::load(net_file("cross"));
    car.place(net, "w_c", 0, 1.0, m.params());
    const trace tr = drive(m, car, 120.0, false);
    print("cross w_c -> c_e from standstill", tr);
    // moving off: the wheel does not wander while slow
    EXPECT_LE(tr.max_abs_offset(0, 10), 0.3);
    EXPECT_GT(tr.speed[500], 2.0);
    ASSERT_TRUE(tr.done.back());
    const double left = m.path()->length() - tr.progress.back();
    EXPECT_NEAR(left, m.params().route_end_margin, 1.5);
    EXPECT_LT(car.v, 0.05);
    // done for good, and not before the end: route_done comes only once at rest there
    const auto first_done = std::find(tr.done.begin(), tr.done.end(), true) - tr.done.begin();
    EXPECT_LT(tr.speed[static_cast<std::size_t>(first_done)], 0.3);
    EXPECT_TRUE(std::all_of(tr.done.begin() + first_done, tr.done.end(), [](bool b) { return b; }));
    EXPECT_LT(tr.max_abs_offset(), 0.3);
    EXPECT_LE(tr.rms_offset(), 0.25);
}

TEST(DriverRoute, TheTrafficsRouteLeftDoesNotEndTheRoute)
{
    // SUMO's route of the ego may differ from the driver's: its route_left (here a constant 60 m) is not the end
    driver_model m(route_params("cross", "w_c c_e"));
    bicycle car;
    const auto net = adas::vehicle::road_network::load(net_file("cross"));
    car.place(net, "w_c", 0, 10.0, m.params());
    car.route_left = 60.0;
    const trace tr = drive(m, car, 120.0);
    ASSERT_TRUE(tr.done.back());
    EXPECT_NEAR(m.path()->length() - tr.progress.back(), m.params().route_end_margin, 1.5);
}

TEST(DriverRoute, GivesWayAtYieldDistLikeAtARedLight)
{
    // yield_dist: a stop line 80 m ahead while a vehicle approaches on the priority road; it stops before it and
    // drives on when the way is clear (yield_dist -1 again)
    driver_model m(route_params("cross", "s_c c_e"));
    bicycle car;
    const auto net = adas::vehicle::road_network::load(net_file("cross"));
    car.place(net, "s_c", 0, 10.0, m.params());
    car.v = 8.0;
    const double line = net.lane("s_c", 0).length_m;
    double stopped_at = -1;
    const trace tr = drive(m, car, 80.0, true, [&](double t, bicycle& c) {
        const double front = m.diagnostics().route_progress + 1.0;
        c.yield_dist = t < 30.0 && front < line ? line - front : -1.0;
        if (t > 25.0 && t < 30.0 && stopped_at < 0) stopped_at = line - front;
    });
    EXPECT_GE(stopped_at, 0.0);
    EXPECT_LE(stopped_at, 3.0);
    EXPECT_LT(tr.speed[2900], 0.05); // standing at 29 s
    ASSERT_TRUE(tr.done.back());     // then on, turning right into c_e, to the end
    EXPECT_EQ(tr.turns.back(), 1);
}

TEST(DriverRoute, LkaIsHandedOverInLaneChangesJunctionsAndBeforeTurns)
{
    driver_params p = route_params("cross", "w_c c_s");
    p.lka_mode = 2;
    driver_model m(p);
    bicycle car;
    const auto net = adas::vehicle::road_network::load(net_file("cross"));
    car.place(net, "w_c", 1, 10.0, p);
    const trace tr = drive(m, car, 120.0);
    const route_path& path = *m.path();
    const path_piece* change = nullptr;
    const path_piece* turn = nullptr;
    for (const auto& pc : path.pieces()) {
        if (pc.what == path_piece::kind::lane_change) change = &pc;
        if (pc.what == path_piece::kind::internal && !turn) turn = &pc;
    }
    ASSERT_TRUE(change && turn);
    for (std::size_t k = 0; k < tr.t.size(); ++k) {
        const double s = tr.progress[k];
        const bool off = (s >= change->begin_m && s <= change->end_m + 10.0) || (s >= turn->begin_m - 20.0 && s <= path.pieces().back().begin_m + 10.0);
        ASSERT_EQ(tr.lka[k], off ? 0 : 2) << "at " << s << " m (" << tr.t[k] << " s)";
    }
    EXPECT_EQ(tr.lka.front(), 2);
    EXPECT_EQ(tr.lka.back(), 2);
}

TEST(DriverRoute, TakesOverFromAnLkaThatLeavesThePath)
{
    // An LKA that keeps lines which do not follow the route (here: it steers a constant 0.01 rad left whenever the
    // driver leaves it on): once the car is lka_override_offset (0.4 m) off the path the driver switches it off,
    // brings the car back, and hands back lka_override_length (50 m) after the car was last that far off.
    driver_params p = route_params("motorway", "m0_m1 m1_m2 m2_m3");
    driver_model m(p);
    bicycle car;
    const auto net = adas::vehicle::road_network::load(net_file("motorway"));
    car.place(net, "m0_m1", 0, 10.0, p);
    car.v = 20.0;
    const double h = 0.01;
    adas::sim_time t{};
    double max_offset = 0, first_off = -1, back_on = -1;
    int handovers = 0, last_lka = p.lka_mode;
    for (int k = 0; k < 3000; ++k) { // 30 s
        drive_sample s = m.step(t, adas::from_seconds(h), car.inputs());
        const auto& d = m.diagnostics();
        max_offset = std::max(max_offset, std::abs(d.path_offset));
        if (s.lka_mode != 0) s.steer_driver = 0.01; // the LKA steers
        if (s.lka_mode == 0 && last_lka != 0) {
            ++handovers;
            if (first_off < 0) first_off = d.route_progress;
        }
        if (s.lka_mode != 0 && last_lka == 0 && first_off >= 0 && back_on < 0) back_on = d.route_progress;
        last_lka = s.lka_mode;
        car.advance(s, p, h);
        t += adas::from_seconds(h);
    }
    ASSERT_GE(first_off, 0) << "the driver never took over";
    EXPECT_GE(handovers, 2); // the LKA pulls again after each hand-back
    EXPECT_LT(max_offset, 1.0); // 0.4 m, then the reaction delay and the steering rate
    EXPECT_GE(back_on - first_off, p.lka_override_length);
    EXPECT_LE(back_on - first_off, p.lka_override_length + 30.0); // the way back within 0.4 m at 20 m/s
}

TEST(DriverRoute, ErrorsNameTheFileTheEdgesAndWhatToDo)
{
    auto error_of = [](driver_params p) {
        try {
            driver_model m(p);
        } catch (const adas::error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    std::string e = error_of(route_params("nonexistent", "w_c c_s"));
    EXPECT_NE(e.find("driver parameter net: "), std::string::npos) << e;
    EXPECT_NE(e.find("nonexistent.net.xml: cannot open the SUMO network"), std::string::npos) << e;
    e = error_of(route_params("cross", "w_c nowhere"));
    EXPECT_NE(e.find("driver parameter route: "), std::string::npos) << e;
    EXPECT_NE(e.find("'nowhere' is not an edge"), std::string::npos) << e;
    e = error_of(route_params("cross", "w_c e_c"));
    EXPECT_NE(e.find("from edge 'w_c' to 'e_c'"), std::string::npos) << e;
    EXPECT_NE(e.find("it can go to: c_e, c_s"), std::string::npos) << e;
    e = error_of(route_params("cross", "   "));
    EXPECT_NE(e.find("no edges"), std::string::npos) << e;
    // a vehicle that is not on the first edge
    driver_model m(route_params("cross", "w_c c_s"));
    driver_inputs in;
    in.x = 500;
    in.y = 500;
    try {
        m.step({}, adas::from_seconds(0.01), in);
        ADD_FAILURE() << "no error";
    } catch (const adas::error& err) {
        const std::string w = err.what();
        EXPECT_NE(w.find("from the route's first edge 'w_c'"), std::string::npos) << w;
        EXPECT_NE(w.find("start_edge=w_c"), std::string::npos) << w;
    }
}

TEST(DriverRoute, WithoutARouteTheModelIsTheLaneModelBitForBit)
{
    // net alone (or route alone) is not route mode: the same outputs as without either
    using adas::driver::test::plant;
    auto outputs = [](driver_params p) {
        driver_model m(p);
        plant w;
        w.v = 5.0;
        w.y = 0.4;
        std::vector<drive_sample> out;
        adas::driver::test::run(m, w, 10.0, 0.01, [&](const drive_sample& s, const plant&) { out.push_back(s); });
        return out;
    };
    const auto plain = outputs(driver_params{});
    driver_params net_only;
    net_only.net = net_file("cross");
    driver_params route_only;
    route_only.route = "w_c c_s";
    EXPECT_TRUE(outputs(net_only) == plain);
    EXPECT_TRUE(outputs(route_only) == plain);
}

TEST(DriverRoute, SameSeedSameDrive)
{
    auto once = [] {
        driver_model m(route_params("block", "w0_sw sw_se se_ne"));
        bicycle car;
        const auto net = adas::vehicle::road_network::load(net_file("block"));
        car.place(net, "w0_sw", 0, 10.0, m.params());
        return drive(m, car, 40.0, false).offset;
    };
    EXPECT_TRUE(once() == once());
}
