#include "temp_root.h"

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include "adas/core/error.h"

namespace fs = std::filesystem;

namespace adas::cli {
namespace {

constexpr const char* prefix = "adas-run-";

/// True while `pid` is a live adas-cosim: a reused pid of another program does not keep a root alive.
bool alive_master(long pid)
{
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/" + std::to_string(pid) + "/exe", ec);
    if (ec) return ec == std::errc::permission_denied; // another user's process: leave its files alone
    return exe.filename().string().rfind("adas-cosim", 0) == 0;
}

} // namespace

int temp_root::remove_stale(const fs::path& dir)
{
    int removed = 0;
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.rfind(prefix, 0) != 0 || !it->is_directory(ec)) continue;
        char* pid_end = nullptr;
        const long pid = std::strtol(name.c_str() + std::strlen(prefix), &pid_end, 10);
        if (pid <= 0 || *pid_end != '-' || pid == static_cast<long>(::getpid()) || alive_master(pid)) continue;
        std::error_code rm;
        fs::remove_all(it->path(), rm);
        if (!rm) ++removed;
    }
    return removed;
}

temp_root::temp_root()
{
    std::error_code ec;
    const fs::path base = fs::temp_directory_path(ec);
    if (ec) throw error("no temporary directory: " + ec.message() + " (set TMPDIR to a writable directory)");
    remove_stale(base);
    std::string templ = (base / (prefix + std::to_string(::getpid()) + "-XXXXXX")).string();
    if (!::mkdtemp(templ.data()))
        throw error("cannot create the run's temporary directory in " + base.string() + ": " + std::strerror(errno) +
                    " (set TMPDIR to a writable directory)");
    path_ = templ;
    ::setenv("TMPDIR", path_.c_str(), 1);
}

temp_root::~temp_root()
{
    std::error_code ec; // a destructor never throws; the next run removes what is left
    fs::remove_all(path_, ec);
}

} // namespace adas::cli
