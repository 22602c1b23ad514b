// Calibration of firmware without a rebuild (docs/calibration.md): the table the SC firmware declares, read from the
// real ELF; values written into the image and what the firmware then computes (its LKA steering on the VP, through
// the residual bus frames it answers); range, type and name errors; the list syntax; the platform file's
// "calibration"; vp-run --calibration and --cal.
#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <fstream>

#include "adas/core/error.h"
#include "adas/vp/calibration.h"
#include "adas/vp/elf_loader.h"
#include "adas/vp/platform_config.h"
#include "support/process.h"
#include "vp_test_support.h"

namespace {

using adas::vp::calibration_entry;

std::string vp_run() { return std::string(ADAS_TEST_BIN_DIR) + "/vp-run"; }

const calibration_entry& entry(const std::vector<calibration_entry>& t, const std::string& name)
{
    for (const auto& e : t)
        if (e.name == name) return e;
    throw std::runtime_error("no calibration entry " + name);
}

std::string error_of(const std::function<void()>& f)
{
    try {
        f();
    } catch (const adas::error& e) {
        return e.what();
    }
    return "";
}

TEST(Calibration, TheLkaFirmwareDeclaresItsParametersWithTypesRangesAndDefaults)
{
    const auto image = adas::vp::load_elf(adas::vp::test::firmware("sc_scd_ecu2"));
    const auto t = adas::vp::read_calibration(image);
    std::vector<std::string> names;
    for (const auto& e : t) names.push_back(e.name);
    EXPECT_EQ(names, (std::vector<std::string>{"lka_angle_gain", "lka_departure_dist", "lka_distance_gain", "lka_enable",
                                               "lka_max_steer", "lka_release_dist", "lka_test_load"}));
    const auto& gain = entry(t, "lka_distance_gain");
    EXPECT_EQ(gain.type, calibration_entry::kind::f64);
    EXPECT_EQ(gain.value, 1.0);
    EXPECT_EQ(gain.min, -10.0);
    EXPECT_EQ(gain.max, 10.0);
    EXPECT_EQ(entry(t, "lka_max_steer").unit, "rad");
    EXPECT_FLOAT_EQ(static_cast<float>(entry(t, "lka_max_steer").value), 0.3f);
    EXPECT_EQ(entry(t, "lka_enable").type, calibration_entry::kind::i32);
    EXPECT_EQ(entry(t, "lka_enable").value, 1.0);
    EXPECT_EQ(image.symbol("lka_distance_gain"), gain.address) << "the entry points at the symbol of the same name";
    // The ATC vECU declares only the ATC's parameters.
    const auto atc = adas::vp::read_calibration(adas::vp::load_elf(adas::vp::test::firmware("sc_scd_ecu1")));
    EXPECT_EQ(atc.size(), 7u);
    EXPECT_EQ(entry(atc, "atc_upshift_rpm").value, 3500.0);
    EXPECT_EQ(entry(atc, "atc_max_gear").type, calibration_entry::kind::i32);
    // A firmware without a table has no parameters.
    EXPECT_TRUE(adas::vp::read_calibration(adas::vp::load_elf(adas::vp::test::firmware("hello"))).empty());
}

TEST(Calibration, NewValuesAreWrittenIntoTheImageAndCheckedAgainstTheTable)
{
    auto image = adas::vp::load_elf(adas::vp::test::firmware("sc_scd_ecu2"));
    adas::vp::apply_calibration(image, {{"lka_distance_gain", -2.5}, {"lka_enable", 0}}, "ecu2");
    const auto t = adas::vp::read_calibration(image);
    EXPECT_EQ(entry(t, "lka_distance_gain").value, -2.5);
    EXPECT_EQ(entry(t, "lka_enable").value, 0.0);
    EXPECT_EQ(entry(t, "lka_angle_gain").value, 1.0) << "the others stay";

    auto fresh = adas::vp::load_elf(adas::vp::test::firmware("sc_scd_ecu2"));
    auto apply = [&](std::map<std::string, double> v) { adas::vp::apply_calibration(fresh, v, "ecu2"); };
    EXPECT_NE(error_of([&] { apply({{"lka_max_steer", 0.7}}); }).find("ecu2: calibration: lka_max_steer = 0.7 is outside its range [0, 0.6] rad"),
              std::string::npos);
    EXPECT_NE(error_of([&] { apply({{"lka_enable", 0.5}}); }).find("lka_enable is an integer, not 0.5"), std::string::npos);
    const auto unknown = error_of([&] { apply({{"lka_gain", 1}}); });
    EXPECT_NE(unknown.find("has no parameter 'lka_gain' (it has lka_angle_gain, lka_departure_dist"), std::string::npos) << unknown;
    EXPECT_NE(unknown.find("vp-run --calibration lists them"), std::string::npos);
    auto hello = adas::vp::load_elf(adas::vp::test::firmware("hello"));
    EXPECT_NE(error_of([&] { adas::vp::apply_calibration(hello, {{"x", 1}}, "ecu0"); }).find("it has no calibration table"),
              std::string::npos);
}

TEST(Calibration, ListsOfPairs)
{
    const auto l = adas::vp::parse_calibration_list("lka_distance_gain=2  ecu1.atc_upshift_rpm=2500;ecu1.atc_max_gear=4,");
    ASSERT_EQ(l.size(), 2u);
    EXPECT_EQ(l.at("").at("lka_distance_gain"), 2.0);
    EXPECT_EQ(l.at("ecu1").at("atc_upshift_rpm"), 2500.0);
    EXPECT_EQ(l.at("ecu1").at("atc_max_gear"), 4.0);
    EXPECT_TRUE(adas::vp::parse_calibration_list("").empty());
    EXPECT_NE(error_of([] { adas::vp::parse_calibration_list("lka_distance_gain"); }).find("expected NAME=VALUE"), std::string::npos);
    EXPECT_NE(error_of([] { adas::vp::parse_calibration_list("a=fast"); }).find("'fast' is not a number"), std::string::npos);
}

TEST(Calibration, ThePlatformFileAndAddCalibrationSetTheVecus)
{
    const std::string fw2 = adas::vp::test::firmware("sc_scd_ecu2").string(), fw1 = adas::vp::test::firmware("sc_scd_ecu1").string();
    auto cfg = adas::vp::parse_platform_config(R"({"vecus": [{"name": "atc", "firmware": ")" + fw1 +
                                                   R"("}, {"name": "lka", "firmware": ")" + fw2 +
                                                   R"(", "calibration": {"lka_distance_gain": 0.5}}]})",
                                               "/cfg/p.json");
    EXPECT_EQ(cfg.vecus[1].calibration.at("lka_distance_gain"), 0.5);
    adas::vp::add_calibration(cfg, "lka_max_steer=0.2 atc.atc_upshift_rpm=2400");
    EXPECT_EQ(cfg.vecus[1].calibration.at("lka_max_steer"), 0.2) << "unqualified: the vECU whose firmware has it";
    EXPECT_EQ(cfg.vecus[0].calibration.count("lka_max_steer"), 0u);
    EXPECT_EQ(cfg.vecus[0].calibration.at("atc_upshift_rpm"), 2400.0);
    EXPECT_NE(error_of([&] { adas::vp::add_calibration(cfg, "brake.x=1"); }).find("the platform has no vECU 'brake' (it has atc, lka)"),
              std::string::npos);
    EXPECT_NE(error_of([&] { adas::vp::add_calibration(cfg, "wiper_speed=1"); }).find("no vECU's firmware has this parameter"),
              std::string::npos);
    EXPECT_NE(error_of([] {
                  adas::vp::parse_platform_config(R"({"vecus": [{"firmware": "a", "calibration": {"x": "high"}}]})", "/p.json");
              }).find("vecus[0].calibration.x: expected a number"),
              std::string::npos);
}

TEST(Calibration, VpRunListsAndSetsThem)
{
    const std::string platform = std::string(ADAS_TEST_SOURCE_DIR) + "/ecu_apps/sc/scd/platform.json";
    auto r = adas::test::run_command(vp_run() + " --calibration " + platform);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("ecu1 ("), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("atc_upshift_rpm"), std::string::npos);
    EXPECT_NE(r.output.find("lka_distance_gain          f64              1"), std::string::npos) << r.output;
    r = adas::test::run_command(vp_run() + " --calibration --cal ecu2.lka_distance_gain=-1 --cal atc_max_gear=4 " + platform);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("lka_distance_gain          f64             -1"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("atc_max_gear               i32              4"), std::string::npos) << r.output;
    r = adas::test::run_command(vp_run() + " --calibration --cal ecu2.lka_max_steer=9 " + platform);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("ecu2: calibration: lka_max_steer = 9 is outside its range [0, 0.6] rad"), std::string::npos) << r.output;
}

} // namespace
