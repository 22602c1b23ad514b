// read_sumo_config and resolve_sumocfg: broken, incomplete and missing configurations are reported with the file,
// the line and what to do, before SUMO sees them.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "adas/core/error.h"
#include "adas/traffic/sumo_config.h"

namespace fs = std::filesystem;
using adas::traffic::read_sumo_config;
using adas::traffic::resolve_sumocfg;

namespace {

class SumoConfig : public ::testing::Test {
protected:
    void SetUp() override
    {
        dir_ = fs::temp_directory_path() /
               ("adas-sumocfg-" + std::to_string(::getpid()) + "-" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::create_directories(dir_);
        std::ofstream(dir_ / "x.net.xml") << "<net/>\n";
        std::ofstream(dir_ / "x.rou.xml") << "<routes/>\n";
    }
    void TearDown() override { fs::remove_all(dir_); }

    fs::path write(const std::string& name, const std::string& text)
    {
        std::ofstream(dir_ / name) << text;
        return dir_ / name;
    }
    /// The message of the adas::error that read_sumo_config throws.
    static std::string error_of(const fs::path& file)
    {
        try {
            read_sumo_config(file);
        } catch (const adas::error& e) {
            return e.what();
        }
        return "(no error)";
    }
    fs::path dir_;
};

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

} // namespace

TEST_F(SumoConfig, ReadsTheFilesItNames)
{
    const auto f = write("ok.sumocfg", "<configuration>\n <input>\n  <net-file value=\"x.net.xml\"/>\n"
                                       "  <route-files value=\"x.rou.xml, x.rou.xml\"/>\n </input>\n</configuration>\n");
    const auto cfg = read_sumo_config(f);
    EXPECT_EQ(cfg.net_file, dir_ / "x.net.xml");
    ASSERT_EQ(cfg.route_files.size(), 2u);
    EXPECT_EQ(cfg.route_files[1], dir_ / "x.rou.xml");
    EXPECT_TRUE(cfg.additional_files.empty());
}

TEST_F(SumoConfig, AcceptsSumosSynonyms)
{
    const auto f = write("syn.sumocfg", "<configuration><input><net value=\"x.net.xml\"/><r value=\"x.rou.xml\"/>"
                                        "</input></configuration>");
    EXPECT_EQ(read_sumo_config(f).net_file, dir_ / "x.net.xml");
}

TEST_F(SumoConfig, AMissingFileSaysWhatToSet)
{
    const auto m = error_of(dir_ / "nope.sumocfg");
    EXPECT_TRUE(contains(m, "nope.sumocfg' does not exist")) << m;
    EXPECT_TRUE(contains(m, "'city' or 'country'")) << m;
}

TEST_F(SumoConfig, BrokenXmlNamesTheLine)
{
    const auto f = write("broken.sumocfg", "<configuration>\n<input>\n<net-file value=\"x.net.xml\">\n</input>\n");
    const auto m = error_of(f);
    EXPECT_TRUE(contains(m, "broken.sumocfg:")) << m;
    EXPECT_TRUE(contains(m, "not well-formed XML")) << m;
}

TEST_F(SumoConfig, AnotherRootElementIsNoConfiguration)
{
    const auto m = error_of(write("net.sumocfg", "<net version=\"1.9\"/>\n"));
    EXPECT_TRUE(contains(m, "net.sumocfg:1: root element <net> is not a SUMO configuration")) << m;
}

TEST_F(SumoConfig, AMissingNetFileSaysWhereItLookedAndHowToBuildIt)
{
    const auto f = write("missing.sumocfg", "<configuration>\n  <input>\n    <net-file value=\"gone.net.xml\"/>\n"
                                            "  </input>\n</configuration>\n");
    const auto m = error_of(f);
    EXPECT_TRUE(contains(m, "missing.sumocfg:3: net-file 'gone.net.xml' not found")) << m;
    EXPECT_TRUE(contains(m, (dir_ / "gone.net.xml").string())) << m;
    EXPECT_TRUE(contains(m, "ninja sumo_nets")) << m;
}

TEST_F(SumoConfig, AMissingRouteFileIsNamed)
{
    const auto f = write("r.sumocfg", "<configuration><input><net-file value=\"x.net.xml\"/>"
                                      "<route-files value=\"x.rou.xml,lost.rou.xml\"/></input></configuration>");
    EXPECT_TRUE(contains(error_of(f), "route-files 'lost.rou.xml' not found")) << error_of(f);
}

TEST_F(SumoConfig, NoNetFileAtAll)
{
    const auto m = error_of(write("empty.sumocfg", "<configuration><input/></configuration>"));
    EXPECT_TRUE(contains(m, "empty.sumocfg:1: no net-file")) << m;
}

TEST_F(SumoConfig, TwoNetFiles)
{
    const auto m = error_of(write("two.sumocfg", "<configuration><input>\n<net-file value=\"x.net.xml\"/>\n"
                                                 "<net-file value=\"x.net.xml\"/></input></configuration>"));
    EXPECT_TRUE(contains(m, "two.sumocfg:3: a second net-file (the first is on line 2")) << m;
}

TEST_F(SumoConfig, BuiltInNamesResolveInTheSearchDirectories)
{
    fs::create_directories(dir_ / "nets" / "city");
    std::ofstream(dir_ / "nets" / "city" / "city.sumocfg") << "<configuration/>";
    std::ofstream(dir_ / "flat.sumocfg") << "<configuration/>";
    EXPECT_EQ(resolve_sumocfg("city", {dir_ / "elsewhere", dir_ / "nets"}), dir_ / "nets" / "city" / "city.sumocfg");
    EXPECT_EQ(resolve_sumocfg("flat", {dir_}), dir_ / "flat.sumocfg");
    EXPECT_EQ(resolve_sumocfg("some/where.sumocfg", {dir_}), fs::path("some/where.sumocfg"));
    EXPECT_EQ(resolve_sumocfg("x.sumocfg", {dir_}), fs::path("x.sumocfg"));
    try {
        resolve_sumocfg("village", {dir_});
        FAIL() << "no error";
    } catch (const adas::error& e) {
        EXPECT_TRUE(contains(e.what(), "no built-in network 'village'")) << e.what();
        EXPECT_TRUE(contains(e.what(), (dir_ / "village" / "village.sumocfg").string())) << e.what();
    }
}
