// The DBC reader: bit layouts of both byte orders against byte vectors worked out by hand, scaling, clamping,
// rounding, signed values, round trips, attributes (cycle times, start values) and errors with file:line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include "adas/core/error.h"
#include "adas/vp/dbc.h"

using namespace adas::vp;
using namespace std::chrono_literals;

namespace {

/// A signal without a DBC around it.
dbc::signal sig(unsigned start, unsigned length, dbc::byte_order order, bool is_signed = false, double factor = 1,
                double offset = 0, double min = 0, double max = 0)
{
    dbc::signal s;
    s.name = "s";
    s.start_bit = start;
    s.length = length;
    s.order = order;
    s.is_signed = is_signed;
    s.factor = factor;
    s.offset = offset;
    s.minimum = min;
    s.maximum = max;
    return s;
}

constexpr auto intel = dbc::byte_order::intel;
constexpr auto motorola = dbc::byte_order::motorola;

std::string error_of(const std::string& text)
{
    try {
        dbc::parse(text, "/x/bad.dbc");
    } catch (const adas::error& e) {
        return e.what();
    }
    return "";
}

/// A valid head for the error cases: lines 1..3.
const std::string head = "VERSION \"\"\nBS_:\nBU_: A B\n";

} // namespace

TEST(DbcLayout, IntelTwelveBitsAtStartFour)
{
    // Intel: the start bit is the LSB; bits count up through the bytes (bit p = byte p/8, bit p%8). 0xABC at
    // bits 4..15: the little-endian word is 0xABC << 4 = 0xABC0 → byte 0 = 0xC0, byte 1 = 0xAB.
    const auto s = sig(4, 12, intel);
    dbc::frame_data d{};
    dbc::insert_raw(s, 0xABC, d);
    EXPECT_EQ(d, (dbc::frame_data{0xC0, 0xAB, 0, 0, 0, 0, 0, 0}));
    EXPECT_EQ(dbc::extract_raw(s, d), 0xABCu);
    // The other bits stay: all ones around a zero signal leave byte 0 = 0x0F, byte 1 = 0x00.
    dbc::frame_data f;
    f.fill(0xFF);
    dbc::insert_raw(s, 0, f);
    EXPECT_EQ(f, (dbc::frame_data{0x0F, 0x00, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
}

TEST(DbcLayout, MotorolaSixteenBitsAtStartSeven)
{
    // Motorola, Vector's convention: the start bit is the MSB in the sawtooth numbering (byte 0 holds bits 7..0,
    // byte 1 bits 15..8). Start 7 = the MSB of byte 0, so 16 bits fill bytes 0, 1 big-endian: 0x1234 → 12 34.
    const auto s = sig(7, 16, motorola);
    dbc::frame_data d{};
    dbc::insert_raw(s, 0x1234, d);
    EXPECT_EQ(d, (dbc::frame_data{0x12, 0x34, 0, 0, 0, 0, 0, 0}));
    EXPECT_EQ(dbc::extract_raw(s, d), 0x1234u);
}

TEST(DbcLayout, MotorolaTwelveBitsAtStartEleven)
{
    // Start 11 = bit 3 of byte 1 is the MSB; the signal runs down through bits 3..0 of byte 1 and on into byte 2
    // (bits 7..0): 0xABC → byte 1 = 0x0A, byte 2 = 0xBC.
    const auto s = sig(11, 12, motorola);
    dbc::frame_data d{};
    dbc::insert_raw(s, 0xABC, d);
    EXPECT_EQ(d, (dbc::frame_data{0, 0x0A, 0xBC, 0, 0, 0, 0, 0}));
    EXPECT_EQ(dbc::extract_raw(s, d), 0xABCu);
    // The bits it occupies: byte 1 bits 0..3 (positions 8..11) and byte 2 (16..23).
    EXPECT_EQ(s.occupied_bits(), 0xFF0F00u);
}

TEST(DbcLayout, SixtyFourBitSignals)
{
    const std::uint64_t v = 0x0123456789ABCDEFull;
    dbc::frame_data d{};
    dbc::insert_raw(sig(0, 64, intel), v, d); // little endian: the low byte first
    EXPECT_EQ(d, (dbc::frame_data{0xEF, 0xCD, 0xAB, 0x89, 0x67, 0x45, 0x23, 0x01}));
    EXPECT_EQ(dbc::extract_raw(sig(0, 64, intel), d), v);
    dbc::frame_data b{};
    dbc::insert_raw(sig(7, 64, motorola), v, b); // big endian from the MSB of byte 0
    EXPECT_EQ(b, (dbc::frame_data{0x01, 0x23, 0x45, 0x67, 0x89, 0xAB, 0xCD, 0xEF}));
    EXPECT_EQ(dbc::extract_raw(sig(7, 64, motorola), b), v);
    // Signed 64 bits: all ones is -1.
    EXPECT_EQ(sig(0, 64, intel, true).physical_of(~0ull), -1.0);
    EXPECT_EQ(sig(0, 64, intel, true).raw_of(-1), ~0ull);
}

TEST(DbcValues, SignedTwosComplement)
{
    // -1 in an 8-bit Intel signal at bit 8 is 0xFF in byte 1.
    const auto s8 = sig(8, 8, intel, true);
    dbc::frame_data d{};
    dbc::pack(s8, -1, d);
    EXPECT_EQ(d, (dbc::frame_data{0, 0xFF, 0, 0, 0, 0, 0, 0}));
    EXPECT_EQ(dbc::unpack(s8, d), -1);
    // -2 in a 4-bit Motorola signal at start 7 (the high nibble of byte 0): 0b1110 → 0xE0.
    const auto s4 = sig(7, 4, motorola, true);
    dbc::frame_data e{};
    dbc::pack(s4, -2, e);
    EXPECT_EQ(e, (dbc::frame_data{0xE0, 0, 0, 0, 0, 0, 0, 0}));
    EXPECT_EQ(dbc::unpack(s4, e), -2);
    // The same bits unsigned are 14.
    EXPECT_EQ(dbc::unpack(sig(7, 4, motorola), e), 14);
    // Saturation at what the bits hold (no [min|max]): -200 → -128 = 0x80, 200 → 127.
    EXPECT_EQ(s8.raw_of(-200), 0x80u);
    EXPECT_EQ(s8.raw_of(200), 0x7Fu);
}

TEST(DbcValues, FactorOffsetRoundingAndClamping)
{
    // speed = raw · 0.01 − 100: 12.34 → raw round(11234.0) = 0x2BE2 → Intel bytes E2 2B.
    const auto speed = sig(0, 16, intel, false, 0.01, -100, -100, 555.35);
    dbc::frame_data d{};
    dbc::pack(speed, 12.34, d);
    EXPECT_EQ(d[0], 0xE2);
    EXPECT_EQ(d[1], 0x2B);
    EXPECT_NEAR(dbc::unpack(speed, d), 12.34, 1e-9);
    // Rounding to the nearest raw value: 0.26 / 0.1 = 2.6 → 3; -0.26 → -3 (signed), -0.24 → -2.
    const auto tenth = sig(0, 8, intel, true, 0.1, 0);
    EXPECT_EQ(tenth.raw_of(0.26), 3u);
    EXPECT_EQ(tenth.raw_of(-0.26), 0xFDu);
    EXPECT_EQ(tenth.raw_of(-0.24), 0xFEu);
    // Clamping to [min|max] when min < max: 150 % with [0|100] packs as 100 %.
    const auto pct = sig(0, 8, intel, false, 0.5, 0, 0, 100);
    EXPECT_EQ(pct.raw_of(150), 200u);
    EXPECT_EQ(pct.raw_of(-3), 0u);
    // Without a range (min = max) only the bits limit: 8 bits unsigned, factor 0.5 → at most 127.5.
    const auto open = sig(0, 8, intel, false, 0.5, 0);
    EXPECT_EQ(open.raw_of(1000), 255u);
    EXPECT_EQ(open.raw_of(-1000), 0u);
    EXPECT_EQ(open.raw_of(std::nan("")), 0u);
    // Unpack does not clamp: raw 255 is 127.5 although [0|100] is declared.
    EXPECT_EQ(pct.physical_of(255), 127.5);
}

TEST(DbcValues, InitialValueIsTheOffsetClampedOrTheStartValue)
{
    EXPECT_EQ(sig(0, 8, intel, false, 1, -40, 0, 100).initial_value(), 0);    // offset −40 clamped into [0|100]
    EXPECT_EQ(sig(0, 8, intel, false, 1, -40, -40, 100).initial_value(), -40);
    EXPECT_EQ(sig(0, 8, intel, false, 1, 5).initial_value(), 5);               // no range: the offset
    auto s = sig(0, 8, intel, false, 0.5, 1, 0, 100);
    s.attributes["GenSigStartValue"] = "10";
    EXPECT_EQ(s.initial_value(), 6);                                           // raw 10 → 10·0.5 + 1
}

TEST(DbcValues, RoundTripsOfRandomValues)
{
    std::mt19937_64 rng(7);
    for (int n = 0; n < 2000; ++n) {
        const auto order = rng() % 2 ? intel : motorola;
        const unsigned length = 1 + static_cast<unsigned>(rng() % 32);
        const bool is_signed = length > 1 && rng() % 2;
        // Any start bit that keeps the signal inside 8 bytes.
        unsigned start;
        if (order == intel) {
            start = static_cast<unsigned>(rng() % (65 - length));
        } else {
            const unsigned msb_index = static_cast<unsigned>(rng() % (65 - length)); // big-endian index of the MSB
            start = (msb_index / 8) * 8 + (7 - msb_index % 8);
        }
        const double factor = (rng() % 2 ? 0.25 : 0.001) * (rng() % 2 ? 1 : -1);
        const double offset = static_cast<double>(rng() % 200) - 100;
        const auto s = sig(start, length, order, is_signed, factor, offset);
        const std::int64_t lo = is_signed ? -(std::int64_t{1} << (length - 1)) : 0;
        const std::int64_t hi = is_signed ? (std::int64_t{1} << (length - 1)) - 1 : (std::int64_t{1} << length) - 1;
        const std::int64_t raw = lo + static_cast<std::int64_t>(rng() % static_cast<std::uint64_t>(hi - lo + 1));
        const double physical = static_cast<double>(raw) * factor + offset;
        dbc::frame_data d;
        d.fill(static_cast<std::uint8_t>(rng()));
        const dbc::frame_data before = d;
        dbc::pack(s, physical, d);
        ASSERT_NEAR(dbc::unpack(s, d), physical, std::abs(factor) * 1e-6)
            << "start " << start << " length " << length << (order == intel ? " intel" : " motorola") << " raw " << raw;
        // Only the signal's own bits changed.
        for (unsigned p = 0; p < 64; ++p) {
            if (!((s.occupied_bits() >> p) & 1)) {
                ASSERT_EQ((d[p / 8] >> (p % 8)) & 1, (before[p / 8] >> (p % 8)) & 1) << "bit " << p;
            }
        }
    }
}

TEST(DbcParse, ReadsMessagesSignalsNodesAndComments)
{
    const auto db = dbc::parse(R"(VERSION "1.2"

NS_ :
	NS_DESC_
	CM_
	BA_DEF_
	VAL_

BS_:

BU_: RBS LKA ATC

BO_ 256 lane: 8 RBS
 SG_ lane_d_left : 0|16@1+ (0.001,-10) [-10|55.535] "m" LKA,ATC
 SG_ angle : 23|12@0- (0.0005,0) [-1|1] "rad"  LKA

BO_ 2147487744 ext_msg: 4 ATC
 SG_ gear_cmd : 0|4@1- (1,0) [-1|6] "" RBS

BO_ 3221225472 VECTOR__INDEPENDENT_SIG_MSG: 0 Vector__XXX
 SG_ orphan : 0|8@1+ (1,0) [0|0] "" Vector__XXX

CM_ "the network";
CM_ BO_ 256 "lane sensors";
CM_ SG_ 256 lane_d_left "distance to the left line,
over two lines";
VAL_ 2147487744 gear_cmd -1 "R" 0 "N" ;
VAL_TABLE_ gears 1 "one" 0 "zero" ;
)",
                               "adas.dbc");
    EXPECT_EQ(db.version, "1.2");
    EXPECT_EQ(db.nodes, (std::vector<std::string>{"RBS", "LKA", "ATC"}));
    ASSERT_EQ(db.messages.size(), 2u);
    const auto& lane = db.messages[0];
    EXPECT_EQ(lane.id, 256u);
    EXPECT_FALSE(lane.extended);
    EXPECT_EQ(lane.name, "lane");
    EXPECT_EQ(lane.dlc, 8);
    EXPECT_EQ(lane.transmitter, "RBS");
    EXPECT_EQ(lane.comment, "lane sensors");
    EXPECT_EQ(lane.line, 13);
    ASSERT_EQ(lane.signals.size(), 2u);
    const auto& d = lane.signals[0];
    EXPECT_EQ(d.name, "lane_d_left");
    EXPECT_EQ(d.start_bit, 0u);
    EXPECT_EQ(d.length, 16u);
    EXPECT_EQ(d.order, intel);
    EXPECT_FALSE(d.is_signed);
    EXPECT_EQ(d.factor, 0.001);
    EXPECT_EQ(d.offset, -10);
    EXPECT_EQ(d.minimum, -10);
    EXPECT_EQ(d.maximum, 55.535);
    EXPECT_EQ(d.unit, "m");
    EXPECT_EQ(d.receivers, (std::vector<std::string>{"LKA", "ATC"}));
    EXPECT_EQ(d.comment, "distance to the left line,\nover two lines");
    const auto& a = lane.signals[1];
    EXPECT_EQ(a.order, motorola);
    EXPECT_TRUE(a.is_signed);
    EXPECT_EQ(a.receivers, (std::vector<std::string>{"LKA"}));
    EXPECT_EQ(lane.find("angle"), &a);
    EXPECT_EQ(lane.find("nope"), nullptr);
    // Bit 31 of the identifier marks a 29-bit one.
    const auto* ext = db.find(0x1000, true);
    ASSERT_NE(ext, nullptr);
    EXPECT_EQ(ext->name, "ext_msg");
    EXPECT_EQ(db.find(0x1000, false), nullptr);
    EXPECT_EQ(db.find("lane"), &lane);
    // No cycle time attribute at all: event messages.
    EXPECT_EQ(lane.cycle_time, adas::sim_duration{0});
}

TEST(DbcParse, CycleTimesFromAttributesAndTheirDefault)
{
    const auto db = dbc::parse(R"(BU_: A
BO_ 1 one: 1 A
 SG_ s : 0|8@1+ (0.5,0) [0|100] "" A
BA_DEF_ BO_ "GenMsgCycleTime" INT 0 65535;
BA_DEF_ SG_ "GenSigStartValue" INT 0 100000;
BA_ "GenSigStartValue" SG_ 1 s 20;
BO_ 2 two: 1 A
BO_ 3 three: 1 A
BA_DEF_ "BusType" STRING ;
BA_DEF_DEF_ "GenMsgCycleTime" 10;
BA_DEF_DEF_ "BusType" "CAN";
BA_ "BusType" "CAN";
BA_ "GenMsgCycleTime" BO_ 1 2;
BA_ "GenMsgCycleTime" BO_ 3 0;
)",
                               "c.dbc");
    EXPECT_EQ(db.find("one")->cycle_time, adas::sim_duration(2ms));
    EXPECT_EQ(db.find("two")->cycle_time, adas::sim_duration(10ms)); // the default
    EXPECT_EQ(db.find("three")->cycle_time, adas::sim_duration(0));
    EXPECT_EQ(db.attribute_definitions.at("GenMsgCycleTime").default_value, "10");
    EXPECT_EQ(db.find("one")->attributes.at("GenMsgCycleTime"), "2");
    // A signal's start value (raw 20 · 0.5), read although more messages followed the BA_.
    EXPECT_EQ(db.find("one")->find("s")->initial_value(), 10);
}

TEST(DbcParse, ErrorsNameTheFileLineAndWhatIsWrong)
{
    struct bad_case {
        std::string text;
        int line;
        std::string what;
    };
    const std::vector<bad_case> cases = {
        {head + " SG_ x : 0|8@1+ (1,0) [0|0] \"\" A\n", 4, "outside a message"},
        {head + "BO_ 1 m: 2 A\n SG_ x : 10|8@1+ (1,0) [0|0] \"\" A\n", 5, "does not fit"},
        {head + "BO_ 1 m: 2 A\n SG_ x : 7|9@0+ (1,0) [0|0] \"\" A\n SG_ y : 0|1@1+ (1,0) [0|0] \"\" A\n", 6,
         "overlaps signal 'x'"},
        {head + "BO_ 1 m: 8 A\n SG_ x : 0|8@2+ (1,0) [0|0] \"\" A\n", 5, "byte order and sign '2+'"},
        {head + "BO_ 1 m: 8 A\n SG_ x : 0|0@1+ (1,0) [0|0] \"\" A\n", 5, "length 0"},
        {head + "BO_ 1 m: 8 A\n SG_ x : 0|65@1+ (1,0) [0|0] \"\" A\n", 5, "out of range"},
        {head + "BO_ 1 m: 8 A\n SG_ x : 0|8@1+ (1,0) [0|0] \"\" C\n", 5, "receiver 'C' is not a node"},
        {head + "BO_ 1 m: 8 A\n SG_ x : 0|8@1+ (one,0) [0|0] \"\" A\n", 5, "factor: expected a number"},
        {head + "BO_ 1 m: 8 A\n SG_ x : 0|8@1+ (1,0 [0|0] \"\" A\n", 5, "expected ')'"},
        {head + "BO_ 1 m: 8 A\n SG_ x M : 0|8@1+ (1,0) [0|0] \"\" A\n", 5, "multiplexed"},
        {head + "BO_ 1 m: 9 A\n", 4, "message length 9 is out of range"},
        {head + "BO_ 2048 m: 8 A\n", 4, "standard ids 0..2047"},
        {head + "BO_ 1 m: 8 Z\n", 4, "transmitter 'Z'"},
        {head + "BO_ 1 m: 8 A\nBO_ 1 n: 8 A\n", 5, "used twice"},
        {head + "FOO_ 1 2 3;\n", 4, "unknown keyword 'FOO_'"},
        {head + "SIG_VALTYPE_ 1 x : 1;\n", 4, "not supported"},
        {head + "BO_ 1 m: 8 A\nCM_ BO_ 2 \"x\";\n", 5, "no message with identifier 2"},
        {head + "BO_ 1 m: 8 A\nCM_ SG_ 1 y \"x\";\n", 5, "has no signal 'y'"},
        {head + "BA_ \"GenMsgCycleTime\" BO_ 1 10;\n", 4, "has no definition"},
        {head + "BO_ 1 m: 8 A\nBA_DEF_ BO_ \"GenMsgCycleTime\" INT 0 100;\nBA_ \"GenMsgCycleTime\" BO_ 1 -5;\n", 6,
         "not an integer >= 0"},
        {head + "BO_ 1 m: 8 A\nBA_DEF_ BO_ \"GenMsgCycleTime\" INT 0 100;\nBA_ \"GenMsgCycleTime\" SG_ 1 x 5;\n", 6,
         "defined for BO_ but given for SG_"},
        {head + "BO_ 1 m: 8 A\n SG_ x : 0|8@1+ (1,0) [0|0] \"\" A\nBA_DEF_ SG_ \"GenSigStartValue\" INT 0 1000;\n"
                "BA_ \"GenSigStartValue\" SG_ 1 x 300;\n", 7, "does not fit its 8 bits"},
        {head + "CM_ \"never closed;\n\n", 4, "string not closed"},
        {head + "VAL_ 1 x 0 \"a\"\n", 4, "VAL_ statement not closed"},
    };
    for (const auto& c : cases) {
        const std::string e = error_of(c.text);
        EXPECT_NE(e.find("/x/bad.dbc:" + std::to_string(c.line) + ": "), std::string::npos) << c.text << "\n→ " << e;
        EXPECT_NE(e.find(c.what), std::string::npos) << c.text << "\n→ " << e;
    }
}

TEST(DbcParse, LoadNamesAMissingFile)
{
    try {
        dbc::load("/nonexistent/x.dbc");
        FAIL();
    } catch (const adas::error& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/x.dbc"), std::string::npos);
    }
}

TEST(DbcAdas, HoldsTheSignalsOfTheVpRowOfTheSignalContract)
{
    // DESIGN.md §4, "vp / adas": inputs come from the residual bus (RBS), outputs from the ECU functions.
    const auto db = dbc::load(std::filesystem::path(ADAS_TEST_SOURCE_DIR) / "ecu_apps/dbc/adas.dbc");
    std::vector<std::string> from_rbs, from_ecus;
    for (const auto& m : db.messages) {
        EXPECT_FALSE(m.extended) << m.name;
        EXPECT_TRUE(m.cycle_time == 1ms || m.cycle_time == 2ms) << m.name;
        for (const auto& s : m.signals) (m.transmitter == "RBS" ? from_rbs : from_ecus).push_back(s.name);
    }
    std::sort(from_rbs.begin(), from_rbs.end());
    std::sort(from_ecus.begin(), from_ecus.end());
    EXPECT_EQ(from_rbs, (std::vector<std::string>{"clutch_released", "engine_rpm", "lane_d_left", "lane_d_right",
                                                  "lane_select", "lane_width", "lka_mode", "road_width",
                                                  "seg_rel_yaw", "throttle", "veh_road_angle"}));
    EXPECT_EQ(from_ecus, (std::vector<std::string>{"adas_steer_active", "fwd_lane_select", "fwd_lka_mode", "gear_cmd",
                                                  "steer_adas"}));
    // The ranges the signals need fit their encodings: -1 (no line) and 0.001 m steps; gear -1..6 signed.
    const auto* lane = db.find("RBS_LaneGeometry");
    ASSERT_NE(lane, nullptr);
    for (double v : {-1.0, 0.0, 1.75, 3.5, 30.0})
        EXPECT_NEAR(lane->find("lane_d_left")->physical_of(lane->find("lane_d_left")->raw_of(v)), v, 5e-4) << v;
    const auto& gear = *db.find("ATC_Gear")->find("gear_cmd");
    for (double g = -1; g <= 6; ++g) EXPECT_EQ(gear.physical_of(gear.raw_of(g)), g);
    EXPECT_EQ(db.find("ATC_Gear")->transmitter, "ATC");
    EXPECT_EQ(db.find("LKA_Steering")->transmitter, "LKA");
}
