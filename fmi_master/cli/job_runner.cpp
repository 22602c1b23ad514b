#include "job_runner.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <fstream>
#include <iostream>
#include <map>

#include "adas/core/error.h"
#include "child_process.h"

namespace fs = std::filesystem;

namespace adas::cli {

jobs_outcome run_jobs(std::size_t count, unsigned parallel, const std::function<job(std::size_t)>& start,
                      const std::function<void(std::size_t, int, double)>& finished, const std::string& who)
{
    sigset_t wait_set, old;
    sigemptyset(&wait_set);
    sigaddset(&wait_set, SIGCHLD);
    sigaddset(&wait_set, SIGINT);
    sigaddset(&wait_set, SIGTERM);
    // Blocked, the signals queue up for sigtimedwait below: no handler, no race between a check and a wait.
    sigprocmask(SIG_BLOCK, &wait_set, &old);

    using clock = std::chrono::steady_clock;
    struct child {
        std::size_t index;
        clock::time_point start;
    };
    std::map<pid_t, child> running;
    jobs_outcome out;
    std::size_t next = 0;
    clock::time_point kill_at{};
    if (parallel == 0) parallel = 1;
    try {
        for (;;) {
            while (!out.cancelled && next < count && running.size() < parallel) {
                const job j = start(next);
                running[spawn_process(j.argv, j.log)] = {next, clock::now()};
                out.started.push_back(next);
                ++next;
            }
            if (running.empty()) break;
            int status = 0;
            const pid_t pid = ::waitpid(-1, &status, WNOHANG);
            if (pid > 0) {
                auto it = running.find(pid);
                if (it == running.end()) continue;
                const auto c = it->second;
                running.erase(it);
                finished(c.index, exit_code_of(status), std::chrono::duration<double>(clock::now() - c.start).count());
                continue;
            }
            if (pid < 0 && errno != EINTR) break; // no children left (should not happen with `running` non-empty)
            timespec ts{0, 200'000'000};
            siginfo_t info;
            const int sig = ::sigtimedwait(&wait_set, &info, &ts);
            if ((sig == SIGINT || sig == SIGTERM) && !out.cancelled) {
                out.cancelled = true;
                kill_at = clock::now() + std::chrono::seconds(10);
                std::cout << who << ": " << (sig == SIGINT ? "interrupted" : "terminated") << "; ending "
                          << running.size() << " running run(s), " << count - next << " not started" << std::endl;
                for (const auto& [p, c] : running) ::kill(p, SIGTERM);
            }
            if (out.cancelled && kill_at != clock::time_point{} && clock::now() > kill_at) {
                for (const auto& [p, c] : running) ::kill(p, SIGKILL);
                kill_at = {};
            }
        }
    } catch (...) {
        for (const auto& [p, c] : running) ::kill(p, SIGTERM);
        for (const auto& [p, c] : running) ::waitpid(p, nullptr, 0);
        sigprocmask(SIG_SETMASK, &old, nullptr);
        throw;
    }
    sigprocmask(SIG_SETMASK, &old, nullptr);
    return out;
}

fs::path self_executable()
{
    std::error_code ec;
    auto p = fs::read_symlink("/proc/self/exe", ec);
    if (ec) throw error("cannot find the adas-cosim executable (/proc/self/exe): " + ec.message());
    return p;
}

void write_text_file(const fs::path& file, const std::string& text)
{
    std::ofstream o(file);
    o << text;
    o.close();
    if (!o) throw error("cannot write " + file.string() + "; check that the directory is writable and not full");
}

std::string last_line(const fs::path& file)
{
    std::ifstream in(file);
    std::string line, last;
    while (std::getline(in, line))
        if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
    return last;
}

} // namespace adas::cli
