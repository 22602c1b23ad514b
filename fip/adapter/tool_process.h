#pragma once
/// The tool process an adapter instance starts: spawned with posix_spawn in its own process group, stdout and
/// stderr into a log file whose tail goes into error messages, watched without signals (waitpid WNOHANG), and
/// always reaped: SIGTERM, then SIGKILL, then waitpid.
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace adas::fip::adapter {

/// How a process ended.
struct exit_status {
    bool known = true;   ///< false when somebody else reaped it (an importer's SIGCHLD handler)
    bool signaled = false;
    int code = 0;        ///< exit code, or the signal number when signaled

    /// "exited with status 3", "was killed by signal 6 (Aborted)", "ended (exit status unknown)".
    std::string text() const;
    bool success() const { return known && !signaled && code == 0; }
};

class tool_process {
public:
    struct options {
        std::vector<std::string> argv;
        std::vector<std::string> env;      ///< the complete environment, "NAME=value"
        std::string working_dir;           ///< empty: the caller's
        std::filesystem::path log_file;    ///< stdout + stderr of the tool; empty: inherit the caller's
        std::optional<int> cpu;            ///< pin the tool to this CPU (sched_setaffinity)
    };

    /// Starts the tool. Throws adas::error when it cannot be started (executable missing, not executable, bad
    /// working directory), naming the command.
    explicit tool_process(const options& o);
    /// Stops (SIGKILL at once) and reaps a tool that is still running.
    ~tool_process();
    tool_process(const tool_process&) = delete;
    tool_process& operator=(const tool_process&) = delete;

    pid_t pid() const { return pid_; }
    const std::string& program() const { return program_; }
    const std::filesystem::path& log_file() const { return log_file_; }
    /// Ended and reaped (its exit status is in status()).
    bool ended() const { return status_.has_value(); }
    const std::optional<exit_status>& status() const { return status_; }

    /// Non-blocking: reaps the process if it has ended.
    const std::optional<exit_status>& poll();
    /// Waits up to `timeout` for the process to end by itself.
    const std::optional<exit_status>& wait_for(std::chrono::milliseconds timeout);
    /// SIGTERM to its process group, up to `grace` to end, then SIGKILL; always reaps. Returns how it ended.
    exit_status stop(std::chrono::milliseconds grace);

    /// The last `max_bytes` of the log file (whole lines where possible), or "" without a log file.
    std::string log_tail(std::size_t max_bytes = 2048) const;

private:
    void signal_group(int sig) const;

    pid_t pid_ = -1;
    std::string program_;
    std::filesystem::path log_file_;
    std::optional<exit_status> status_;
};

} // namespace adas::fip::adapter
