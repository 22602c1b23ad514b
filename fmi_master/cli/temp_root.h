#pragma once
/// One temporary directory per adas-cosim process, holding every temporary file of its run: the unpacked FMUs,
/// the FIP adapters' socket directories and whatever the tools write to TMPDIR (they inherit it). Removed on every
/// exit path the process lives through; the roots of a process that was killed (SIGKILL, a crash) are removed by
/// the next adas-cosim that starts (docs/failure.md).
#include <filesystem>

namespace adas::cli {

class temp_root {
public:
    /// Removes stale roots in the temporary directory (TMPDIR or /tmp), creates this process's root
    /// `adas-run-<pid>-XXXXXX` there and points TMPDIR at it. Throws adas::error if it cannot be created.
    temp_root();
    ~temp_root(); ///< removes the root and everything in it
    temp_root(const temp_root&) = delete;
    temp_root& operator=(const temp_root&) = delete;

    const std::filesystem::path& path() const { return path_; }

    /// Removes every `adas-run-<pid>-*` directory in `dir` whose process is gone (or is not an adas-cosim, the
    /// pid having been reused); returns how many it removed.
    static int remove_stale(const std::filesystem::path& dir);

private:
    std::filesystem::path path_;
};

} // namespace adas::cli
