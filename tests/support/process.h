#pragma once
// Runs a shell command for end-to-end tests and captures its exit code and combined output.
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace adas::test {

struct command_result {
    int exit_code = -1;
    std::string output; ///< stdout and stderr together
};

inline command_result run_command(const std::string& command)
{
    command_result r;
    std::FILE* p = ::popen((command + " 2>&1").c_str(), "r");
    if (!p) return r;
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
    const int status = ::pclose(p);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return r;
}

/// The adas-cosim binary of this build.
inline std::string cosim() { return std::string(ADAS_TEST_BIN_DIR) + "/adas-cosim"; }

} // namespace adas::test
