#pragma once
// A private temporary directory for a test, removed with everything in it at the end of its scope.
// Shared by the master, FIP and VP test helpers (its own namespace, so `test::` stays unambiguous in each).
#include <unistd.h>

#include <filesystem>
#include <string>

namespace adas::test_support {

/// A fresh temporary directory, removed at destruction.
class temp_dir {
public:
    temp_dir()
    {
        std::string templ = (std::filesystem::temp_directory_path() / "adas-test-XXXXXX").string();
        path_ = ::mkdtemp(templ.data());
    }
    ~temp_dir()
    {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    const std::filesystem::path& path() const { return path_; }
    std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

private:
    std::filesystem::path path_;
};

} // namespace adas::test_support
