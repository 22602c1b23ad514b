// End to end: adas-cosim runs scenarios/traffic_*.ssd — traffic.fmu (the generic FIP adapter starting
// adas-traffic-tool, SUMO inside it) every 20 ms and the scripted ego every 2 ms — for a few simulated seconds.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/process.h"
#include "support/test_system.h"

namespace fs = std::filesystem;
using adas::test::run_command;

namespace {

std::string read(const fs::path& p)
{
    std::ifstream in(p);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// The scenario with its FMUs taken from this build's build/fmus (the .ssd points at ../build/fmus).
fs::path scenario_copy(const adas::test::temp_dir& dir, const std::string& net)
{
    std::string text = read(fs::path(ADAS_TEST_SOURCE_DIR) / "scenarios" / ("traffic_" + net + ".ssd"));
    const std::string from = "../build/fmus/";
    for (auto at = text.find(from); at != std::string::npos; at = text.find(from))
        text.replace(at, from.size(), std::string(ADAS_TEST_FMU_DIR) + "/");
    const auto p = dir / ("traffic_" + net + ".ssd");
    std::ofstream(p) << text;
    return p;
}

std::vector<std::string> split(const std::string& line, char sep = ',')
{
    std::vector<std::string> out;
    std::stringstream in(line);
    for (std::string f; std::getline(in, f, sep);) out.push_back(f);
    return out;
}

struct csv {
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;
    double at(std::size_t row, const std::string& column) const
    {
        for (std::size_t i = 0; i < header.size(); ++i)
            if (header[i] == column) return std::stod(rows.at(row).at(i));
        ADD_FAILURE() << "no column " << column;
        return 0;
    }
};

csv read_csv(const fs::path& p)
{
    std::ifstream in(p);
    csv c;
    std::string line;
    std::getline(in, line);
    c.header = split(line);
    while (std::getline(in, line)) c.rows.push_back(split(line));
    return c;
}

} // namespace

TEST(TrafficFmu, RunsTheCityScenarioWithTheScriptedEgo)
{
    adas::test::temp_dir dir;
    const auto ssd = scenario_copy(dir, "city");
    const auto out = dir / "out";
    const auto r = run_command(adas::test::cosim() + " run " + ssd.string() + " --stop 6 --out " + out.string() + " -q");
    ASSERT_EQ(r.exit_code, 0) << r.output;

    const auto summary = nlohmann::json::parse(read(out / "summary.json"));
    EXPECT_EQ(summary["status"], "ok") << summary.dump(2);
    EXPECT_DOUBLE_EQ(summary["simulated_s"].get<double>(), 6.0);

    const auto c = read_csv(out / "results.csv");
    ASSERT_GT(c.rows.size(), 100u);
    for (const char* col : {"traffic.vehicles", "traffic.collisions", "traffic.teleports", "traffic.leader_gap",
                            "traffic.tls_state", "traffic.tls_dist", "traffic.speed_limit", "traffic.mean_speed",
                            "traffic.ego_collisions", "ego.x", "ego.speed"})
        EXPECT_NE(std::find(c.header.begin(), c.header.end(), col), c.header.end()) << col;
    const std::size_t last = c.rows.size() - 1;
    EXPECT_GT(c.at(last, "traffic.vehicles"), 200);      // normal traffic (scale 0.1 of 5000)
    EXPECT_NEAR(c.at(last, "traffic.speed_limit"), 30 / 3.6, 0.01); // the ego starts in the 30 km/h district
    EXPECT_GT(c.at(last, "ego.x"), c.at(0, "ego.x") + 10);  // and drives
    EXPECT_GE(c.at(last, "traffic.tls_dist"), 0);         // towards the light at n3_5
    EXPECT_GT(c.at(last, "traffic.mean_speed"), 1);        // the background traffic moves
    EXPECT_LT(c.at(last, "traffic.mean_speed"), 50 / 3.6 * 1.3); // at city speeds (speedFactor spread)
    EXPECT_EQ(c.at(last, "traffic.ego_collisions"), 0);
}

TEST(TrafficFmu, RunsTheCountryScenario)
{
    adas::test::temp_dir dir;
    const auto ssd = scenario_copy(dir, "country");
    const auto out = dir / "out";
    const auto r = run_command(adas::test::cosim() + " run " + ssd.string() + " --stop 4 --out " + out.string() + " -q");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto c = read_csv(out / "results.csv");
    const std::size_t last = c.rows.size() - 1;
    EXPECT_NEAR(c.at(last, "traffic.speed_limit"), 100 / 3.6, 0.01);
    EXPECT_GT(c.at(last, "traffic.vehicles"), 20);
    EXPECT_GT(c.at(last, "ego.speed"), 3);
}

TEST(TrafficFmu, TheSameSeedGivesTheSameResultsFile)
{
    adas::test::temp_dir dir;
    const auto ssd = scenario_copy(dir, "city");
    for (const char* run : {"a", "b"}) {
        const auto r = run_command(adas::test::cosim() + " run " + ssd.string() + " --stop 3 --out " +
                                   (dir / run).string() + " -q");
        ASSERT_EQ(r.exit_code, 0) << r.output;
    }
    EXPECT_EQ(read(dir / "a" / "results.csv"), read(dir / "b" / "results.csv"));
}

TEST(TrafficFmu, AnUnknownNetworkIsAClearError)
{
    adas::test::temp_dir dir;
    const auto ssd = scenario_copy(dir, "city");
    const auto r = run_command(adas::test::cosim() + " run " + ssd.string() + " --stop 1 --out " +
                               (dir / "out").string() + " -q --param traffic.sumocfg=nowhere");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("no built-in network 'nowhere'"), std::string::npos) << r.output;
}
