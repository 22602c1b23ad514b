#pragma once
/// Shared helpers of the libFuzzer targets (docs/fuzzing.md). A target calls the real parser and lets only the
/// documented adas::error through as "rejected input"; any other exception, a crash, a sanitizer report or a hang
/// is a finding. The same target sources are compiled by the gcc build into corpus-replay tests
/// (tests/fuzz), so every seed and every regression input also runs in the normal test suite.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <unistd.h>

#include "adas/core/error.h"

namespace adas::fuzz {

/// The input as text (any bytes, including NUL).
inline std::string_view as_text(const std::uint8_t* data, std::size_t size)
{
    return {reinterpret_cast<const char*>(data), size};
}

/// Runs `parse`; an adas::error (the parsers' documented rejection) counts as a handled input. Returns 0, the only
/// value libFuzzer accepts from LLVMFuzzerTestOneInput.
template <class F>
int reject_adas_errors(F&& parse)
{
    try {
        parse();
    } catch (const adas::error&) {
        // A clear rejection of a bad input is the wanted outcome.
    }
    return 0;
}

/// Stops the process with `what` when an invariant of a parsed result does not hold (libFuzzer then saves the input).
[[noreturn]] inline void invariant_failed(const char* what)
{
    std::fprintf(stderr, "fuzz invariant failed: %s\n", what);
    std::abort();
}

/// A directory of this process (removed at exit) for parsers that only read files: in $TMPDIR if set, else in
/// /dev/shm when it exists (a file written per input on a disk costs more than the parse), else in /tmp.
inline const std::filesystem::path& scratch_dir()
{
    struct dir {
        std::filesystem::path path;
        dir()
        {
            std::error_code ec;
            const std::filesystem::path base = std::getenv("TMPDIR") == nullptr && std::filesystem::is_directory("/dev/shm", ec)
                                                   ? std::filesystem::path("/dev/shm")
                                                   : std::filesystem::temp_directory_path();
            std::string templ = (base / "adas-fuzz-XXXXXX").string();
            if (!mkdtemp(templ.data())) invariant_failed("cannot create a scratch directory in $TMPDIR");
            path = templ;
        }
        ~dir()
        {
            std::error_code ec;
            std::filesystem::remove_all(path, ec);
        }
    };
    static const dir d;
    return d.path;
}

/// Writes `bytes` to `name` in the scratch directory (replacing it) and returns the file's path.
inline std::filesystem::path write_scratch_file(const std::string& name, std::string_view bytes)
{
    const std::filesystem::path p = scratch_dir() / name;
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) invariant_failed("cannot write a scratch file");
    return p;
}

} // namespace adas::fuzz
