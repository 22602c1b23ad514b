#pragma once
/// Child processes of the command line (the sweep's runs): started with posix_spawn, output into a log file.
#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace adas::cli {

/// Starts `argv[0]` (a path, not searched in PATH) with `argv`, standard input from /dev/null, standard output and
/// error into `log` (truncated), the default dispositions of SIGINT/SIGTERM and an empty signal mask (whatever the
/// caller blocks). Returns its pid; throws adas::error when it cannot be started.
pid_t spawn_process(const std::vector<std::string>& argv, const std::filesystem::path& log);

/// The shell's view of a waitpid() status: the exit status, or 128 + the signal number that ended it.
int exit_code_of(int wait_status);

/// `s` quoted for a POSIX shell: unchanged when it only has safe characters, else in single quotes.
std::string shell_quote(const std::string& s);

/// `argv` as one shell command line (each word shell_quote()d), for messages and job lists.
std::string command_line(const std::vector<std::string>& argv);

/// spawn_process() and wait for it; returns its exit_code_of(). Throws adas::error when it cannot be waited for.
int run_to_end(const std::vector<std::string>& argv, const std::filesystem::path& log);

} // namespace adas::cli
