// The system configurations' C codec (ecu_apps/sc/common/sc_frames.h) against the C++ DBC reader on adas.dbc:
// identifiers and DLCs, packed bytes for many physical values (in range, out of range, NaN, rounding halves) and
// unpacked values for random frames must be identical.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "adas/vp/dbc.h"
#include "sc_frames.h"

using namespace adas::vp;

namespace {

const dbc::database& adas_dbc()
{
    static const dbc::database db = dbc::load(std::filesystem::path(ADAS_TEST_SOURCE_DIR) / "ecu_apps/dbc/adas.dbc");
    return db;
}

/// Values worth packing into `s`: its range ends, outside them, zero, raw steps and their halves, NaN, random.
std::vector<double> probe_values(const dbc::signal& s, std::mt19937& rng)
{
    const double lo = s.minimum, hi = s.maximum, span = hi - lo;
    std::vector<double> v{lo, hi, lo - 1, hi + 1, lo - 1e6, hi + 1e6, 0.0, s.offset, s.factor, -s.factor,
                          s.offset + 0.5 * s.factor, s.offset - 0.5 * s.factor, s.offset + 2.5 * s.factor,
                          std::numeric_limits<double>::quiet_NaN()};
    std::uniform_real_distribution<double> any(lo - 0.1 * span, hi + 0.1 * span);
    for (int i = 0; i < 300; ++i) v.push_back(any(rng));
    std::uniform_int_distribution<long> raw(-(1L << s.length), 1L << s.length);
    for (int i = 0; i < 100; ++i) v.push_back(static_cast<double>(raw(rng)) * s.factor + s.offset);
    return v;
}

/// Packs every signal of `name` with the DBC reader, the other signals at fixed values from `others`.
dbc::frame_data reference_pack(const dbc::message& m, const std::function<double(const std::string&)>& value)
{
    dbc::frame_data d{};
    for (const auto& s : m.signals) dbc::pack(s, value(s.name), d);
    return d;
}

/// One message's C functions with its fields addressed by signal name.
struct codec {
    std::string message;
    unsigned id, dlc;
    /// Packs with the C codec; the signals' values from `value`.
    std::function<unsigned(const std::function<double(const std::string&)>& value, std::uint8_t* data)> pack;
    /// Unpacks with the C codec; returns the field of `signal`.
    std::function<double(const std::uint8_t* data, const std::string& signal)> unpack;
};

int as_int(double v) { return std::isnan(v) ? 0 : static_cast<int>(std::max(-1e6, std::min(1e6, v))); }

std::vector<codec> codecs()
{
    using V = const std::function<double(const std::string&)>&;
    std::vector<codec> c;
    c.push_back({"LKA_Steering", SC_ID_LKA_STEERING, SC_DLC_LKA_STEERING,
                 [](V v, std::uint8_t* d) {
                     sc_lka_steering m{v("steer_adas"), as_int(v("adas_steer_active"))};
                     return sc_pack_lka_steering(&m, d);
                 },
                 [](const std::uint8_t* d, const std::string& s) {
                     sc_lka_steering m;
                     sc_unpack_lka_steering(d, &m);
                     return s == "steer_adas" ? m.steer_adas : m.adas_steer_active;
                 }});
    c.push_back({"ATC_Gear", SC_ID_ATC_GEAR, SC_DLC_ATC_GEAR,
                 [](V v, std::uint8_t* d) {
                     sc_atc_gear m{as_int(v("gear_cmd"))};
                     return sc_pack_atc_gear(&m, d);
                 },
                 [](const std::uint8_t* d, const std::string&) {
                     sc_atc_gear m;
                     sc_unpack_atc_gear(d, &m);
                     return static_cast<double>(m.gear_cmd);
                 }});
    c.push_back({"ATC_Status", SC_ID_ATC_STATUS, SC_DLC_ATC_STATUS,
                 [](V v, std::uint8_t* d) {
                     sc_atc_status m{as_int(v("fwd_lka_mode")), as_int(v("fwd_lane_select"))};
                     return sc_pack_atc_status(&m, d);
                 },
                 [](const std::uint8_t* d, const std::string& s) {
                     sc_atc_status m;
                     sc_unpack_atc_status(d, &m);
                     return static_cast<double>(s == "fwd_lka_mode" ? m.fwd_lka_mode : m.fwd_lane_select);
                 }});
    c.push_back({"RBS_LaneGeometry", SC_ID_RBS_LANE_GEOMETRY, SC_DLC_RBS_LANE_GEOMETRY,
                 [](V v, std::uint8_t* d) {
                     sc_rbs_lane_geometry m{v("lane_d_left"), v("lane_d_right"), v("lane_width"), v("road_width")};
                     return sc_pack_rbs_lane_geometry(&m, d);
                 },
                 [](const std::uint8_t* d, const std::string& s) {
                     sc_rbs_lane_geometry m;
                     sc_unpack_rbs_lane_geometry(d, &m);
                     return s == "lane_d_left" ? m.lane_d_left
                            : s == "lane_d_right" ? m.lane_d_right
                            : s == "lane_width"   ? m.lane_width
                                                  : m.road_width;
                 }});
    c.push_back({"RBS_LaneAngles", SC_ID_RBS_LANE_ANGLES, SC_DLC_RBS_LANE_ANGLES,
                 [](V v, std::uint8_t* d) {
                     sc_rbs_lane_angles m{v("veh_road_angle"), v("seg_rel_yaw")};
                     return sc_pack_rbs_lane_angles(&m, d);
                 },
                 [](const std::uint8_t* d, const std::string& s) {
                     sc_rbs_lane_angles m;
                     sc_unpack_rbs_lane_angles(d, &m);
                     return s == "veh_road_angle" ? m.veh_road_angle : m.seg_rel_yaw;
                 }});
    c.push_back({"RBS_Driver", SC_ID_RBS_DRIVER, SC_DLC_RBS_DRIVER,
                 [](V v, std::uint8_t* d) {
                     sc_rbs_driver m{as_int(v("lka_mode")), as_int(v("lane_select")), v("throttle")};
                     return sc_pack_rbs_driver(&m, d);
                 },
                 [](const std::uint8_t* d, const std::string& s) {
                     sc_rbs_driver m;
                     sc_unpack_rbs_driver(d, &m);
                     return s == "lka_mode" ? m.lka_mode : s == "lane_select" ? m.lane_select : m.throttle;
                 }});
    c.push_back({"RBS_Powertrain", SC_ID_RBS_POWERTRAIN, SC_DLC_RBS_POWERTRAIN,
                 [](V v, std::uint8_t* d) {
                     sc_rbs_powertrain m{v("engine_rpm"), as_int(v("clutch_released"))};
                     return sc_pack_rbs_powertrain(&m, d);
                 },
                 [](const std::uint8_t* d, const std::string& s) {
                     sc_rbs_powertrain m;
                     sc_unpack_rbs_powertrain(d, &m);
                     return s == "engine_rpm" ? m.engine_rpm : m.clutch_released;
                 }});
    return c;
}

/// Integer fields of the C structs get integer values only (what the firmware passes).
bool is_int_field(const dbc::signal& s) { return s.is_integer(); }

} // namespace

TEST(ScFrames, CoversEveryMessageOfAdasDbcWithItsIdAndDlc)
{
    const auto all = codecs();
    EXPECT_EQ(all.size(), adas_dbc().messages.size());
    for (const auto& c : all) {
        const auto* m = adas_dbc().find(c.message);
        ASSERT_NE(m, nullptr) << c.message;
        EXPECT_EQ(m->id, c.id) << c.message;
        EXPECT_EQ(m->dlc, c.dlc) << c.message;
        EXPECT_FALSE(m->extended) << c.message;
    }
}

TEST(ScFrames, PacksEveryValueToTheBytesOfTheDbcReader)
{
    std::mt19937 rng(10);
    for (const auto& c : codecs()) {
        const auto& m = *adas_dbc().find(c.message);
        for (const auto& varied : m.signals) {
            auto values = probe_values(varied, rng);
            for (double x : values) {
                if (is_int_field(varied) && !std::isnan(x)) x = std::round(x);
                // The other signals at a random in-range value each.
                std::map<std::string, double> vals;
                for (const auto& s : m.signals) {
                    std::uniform_real_distribution<double> in(s.minimum, s.maximum);
                    vals[s.name] = is_int_field(s) ? std::round(in(rng)) : in(rng);
                }
                vals[varied.name] = x;
                auto value = [&](const std::string& n) { return vals.at(n); };
                // NaN in an integer field: the C struct cannot hold it; as_int passes 0, the reader packs raw 0.
                const auto expected = reference_pack(m, value);
                std::uint8_t got[8];
                for (auto& b : got) b = 0xA5;
                EXPECT_EQ(c.pack(value, got), m.dlc);
                for (int i = 0; i < 8; ++i)
                    ASSERT_EQ(got[i], expected[i])
                        << c.message << "." << varied.name << " = " << x << ": byte " << i;
            }
        }
    }
}

TEST(ScFrames, UnpacksRandomFramesToTheValuesOfTheDbcReader)
{
    std::mt19937 rng(11);
    std::uniform_int_distribution<int> byte(0, 255);
    for (const auto& c : codecs()) {
        const auto& m = *adas_dbc().find(c.message);
        for (int k = 0; k < 2000; ++k) {
            dbc::frame_data d{};
            for (auto& b : d) b = static_cast<std::uint8_t>(byte(rng));
            for (const auto& s : m.signals) {
                const double ref = dbc::unpack(s, d);
                ASSERT_EQ(c.unpack(d.data(), s.name), ref) << c.message << "." << s.name << " frame " << k;
            }
        }
    }
}

TEST(ScFrames, RoundTripsPhysicalValuesToTheSignalResolution)
{
    sc_rbs_lane_geometry g{1.75, 0.0, 3.5, -1.0}, g2;
    std::uint8_t d[8];
    sc_pack_rbs_lane_geometry(&g, d);
    sc_unpack_rbs_lane_geometry(d, &g2);
    EXPECT_NEAR(g2.lane_d_left, 1.75, 5e-4);
    EXPECT_NEAR(g2.lane_d_right, 0.0, 5e-4);
    EXPECT_NEAR(g2.lane_width, 3.5, 5e-4);
    EXPECT_EQ(g2.road_width, -1.0);
    for (int gear = -1; gear <= 6; ++gear) {
        sc_atc_gear a{gear}, b{};
        sc_pack_atc_gear(&a, d);
        sc_unpack_atc_gear(d, &b);
        EXPECT_EQ(b.gear_cmd, gear);
    }
    sc_lka_steering s{-0.123456, 1}, s2;
    sc_pack_lka_steering(&s, d);
    sc_unpack_lka_steering(d, &s2);
    EXPECT_NEAR(s2.steer_adas, -0.1235, 1e-9);
    EXPECT_EQ(s2.adas_steer_active, 1);
    sc_lka_steering big{5.0, 0};
    sc_pack_lka_steering(&big, d);
    sc_unpack_lka_steering(d, &s2);
    EXPECT_NEAR(s2.steer_adas, 1.0, 1e-9); // clamped to the DBC range [-1, 1]
}
