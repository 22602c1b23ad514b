// Checks what the clang fuzz tree replaces: fuzz/sync_strategy_names.cpp must list exactly the strategies of
// vp/src/sync_strategy.cpp, in the same order, or fuzz_platform_json would reject (or accept) other names than
// the real parser.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "adas/vp/sync_strategy.h"

TEST(fuzz_tree, sync_strategy_names_copy_matches_the_vp)
{
    std::string expected = "{";
    for (const std::string& n : adas::vp::sync_strategy_names()) expected += (expected.size() > 1 ? ", \"" : "\"") + n + "\"";
    expected += "}";
    std::ifstream in(std::filesystem::path(ADAS_TEST_SOURCE_DIR) / "fuzz/sync_strategy_names.cpp");
    ASSERT_TRUE(in) << "fuzz/sync_strategy_names.cpp is missing";
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("return " + expected + ";"), std::string::npos)
        << "fuzz/sync_strategy_names.cpp must return " << expected << " like vp/src/sync_strategy.cpp";
}
