#pragma once
/// Child runs of the command line, N at a time (adas-cosim sweep and test): each job a process with its output in a
/// log file; SIGINT/SIGTERM stop starting new ones and end the running ones; every child is reaped.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace adas::cli {

/// One child process: its command (argv[0] a path) and the file its standard output and error go to.
struct job {
    std::vector<std::string> argv;
    std::filesystem::path log;
};

/// What run_jobs did: the indices of the jobs it started, in order, and whether a signal cut it short.
struct jobs_outcome {
    std::vector<std::size_t> started;
    bool cancelled = false;
};

/// Runs jobs 0 … count-1, `parallel` at a time, in index order. `start(i)` makes job i just before it starts (and
/// may prepare its directory); `finished(i, exit_code, wall_s)` is called in the calling thread when it has ended
/// (exit_code as a shell shows it, 128 + signal). On SIGINT/SIGTERM no new job starts, the running ones get
/// SIGTERM, SIGKILL after 10 s, and `who` names the command in the message. Throws what start/finished throw,
/// after ending and reaping the running children.
jobs_outcome run_jobs(std::size_t count, unsigned parallel, const std::function<job(std::size_t)>& start,
                      const std::function<void(std::size_t, int, double)>& finished, const std::string& who);

/// The running adas-cosim (/proc/self/exe), for the commands of child runs.
std::filesystem::path self_executable();

/// Writes `text` to `file`; throws naming the file when it cannot.
void write_text_file(const std::filesystem::path& file, const std::string& text);

/// The last line of `file` that is not blank ("" when none or unreadable).
std::string last_line(const std::filesystem::path& file);

} // namespace adas::cli
