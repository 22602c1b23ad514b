// Replays a fuzz target's seed corpus and regression inputs (fuzz/corpus/<target>/) through the target's own
// LLVMFuzzerTestOneInput, compiled by gcc without libFuzzer: every input must be handled (parsed, or rejected with
// adas::error) without a crash, another exception or a failed invariant. So the normal suite keeps every input
// that once found a bug, without clang (docs/fuzzing.md).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> corpus_files()
{
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(ADAS_FUZZ_CORPUS_DIR))
        if (e.is_regular_file()) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    return files;
}

TEST(fuzz_corpus, every_seed_and_regression_input_is_handled)
{
    const std::vector<fs::path> files = corpus_files();
    ASSERT_FALSE(files.empty()) << "no inputs in " << ADAS_FUZZ_CORPUS_DIR;
    for (const fs::path& f : files) {
        SCOPED_TRACE(f.string());
        std::ifstream in(f, std::ios::binary);
        const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        ASSERT_TRUE(in.eof() || in.good());
        EXPECT_NO_THROW(EXPECT_EQ(LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), 0));
    }
}

// An empty input is the first thing libFuzzer tries.
TEST(fuzz_corpus, the_empty_input_is_handled)
{
    EXPECT_NO_THROW(EXPECT_EQ(LLVMFuzzerTestOneInput(nullptr, 0), 0));
}

} // namespace
