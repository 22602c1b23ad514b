#include "tool_process.h"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <thread>

#include "adas/core/error.h"

namespace adas::fip::adapter {

namespace {

exit_status decode(int raw)
{
    exit_status s;
    if (WIFSIGNALED(raw)) {
        s.signaled = true;
        s.code = WTERMSIG(raw);
    } else {
        s.code = WEXITSTATUS(raw);
    }
    return s;
}

/// RAII for the posix_spawn attribute objects.
struct spawn_setup {
    posix_spawn_file_actions_t actions;
    posix_spawnattr_t attr;
    spawn_setup()
    {
        posix_spawn_file_actions_init(&actions);
        posix_spawnattr_init(&attr);
    }
    ~spawn_setup()
    {
        posix_spawn_file_actions_destroy(&actions);
        posix_spawnattr_destroy(&attr);
    }
};

} // namespace

std::string exit_status::text() const
{
    if (!known) return "ended (exit status unknown: another part of the process reaped it)";
    if (!signaled) return "exited with status " + std::to_string(code);
    const char* name = ::strsignal(code);
    return "was killed by signal " + std::to_string(code) + " (" + (name ? name : "?") + ")";
}

tool_process::tool_process(const options& o) : log_file_(o.log_file)
{
    if (o.argv.empty()) throw error("no tool command to start (launch.command is empty)");
    program_ = o.argv.front();

    spawn_setup s;
    posix_spawn_file_actions_addopen(&s.actions, 0, "/dev/null", O_RDONLY, 0);
    if (!o.log_file.empty()) {
        posix_spawn_file_actions_addopen(&s.actions, 1, o.log_file.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0600);
        posix_spawn_file_actions_adddup2(&s.actions, 1, 2);
    }
    if (!o.working_dir.empty()) posix_spawn_file_actions_addchdir_np(&s.actions, o.working_dir.c_str());
    // Nothing of the importer leaks into the tool: another tool's socket held open here would keep that tool from
    // seeing EOF when the master dies.
    posix_spawn_file_actions_addclosefrom_np(&s.actions, 3);

    // Its own process group: a Ctrl-C in the terminal reaches only the master, which then stops every tool in
    // order; and stop() can signal the tool together with anything it started.
    sigset_t none, all;
    sigemptyset(&none);
    sigfillset(&all);
    posix_spawnattr_setflags(&s.attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    posix_spawnattr_setpgroup(&s.attr, 0);
    posix_spawnattr_setsigmask(&s.attr, &none);
    posix_spawnattr_setsigdefault(&s.attr, &all);

    std::vector<char*> argv, envp;
    for (const auto& a : o.argv) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    for (const auto& e : o.env) envp.push_back(const_cast<char*>(e.c_str()));
    envp.push_back(nullptr);

    const bool search_path = program_.find('/') == std::string::npos;
    const int rc = search_path ? ::posix_spawnp(&pid_, program_.c_str(), &s.actions, &s.attr, argv.data(), envp.data())
                               : ::posix_spawn(&pid_, program_.c_str(), &s.actions, &s.attr, argv.data(), envp.data());
    if (rc != 0) {
        pid_ = -1;
        std::string hint = search_path ? "it is not in PATH" : "check the path";
        if (!o.working_dir.empty()) hint += ", and that the working directory '" + o.working_dir + "' exists";
        throw error("cannot start the tool '" + program_ + "': " + std::strerror(rc) + " (" + hint + ")");
    }
    if (o.cpu) {
        cpu_set_t set;
        CPU_ZERO(&set);
        CPU_SET(*o.cpu, &set);
        // Best effort: a CPU outside the allowed set leaves the tool where the scheduler puts it.
        ::sched_setaffinity(pid_, sizeof set, &set);
    }
}

tool_process::~tool_process()
{
    if (pid_ > 0 && !status_) stop(std::chrono::milliseconds(0));
}

const std::optional<exit_status>& tool_process::poll()
{
    if (pid_ <= 0 || status_) return status_;
    int raw = 0;
    const pid_t r = ::waitpid(pid_, &raw, WNOHANG);
    if (r == pid_) status_ = decode(raw);
    else if (r < 0 && errno == ECHILD) status_ = exit_status{false, false, 0};
    return status_;
}

const std::optional<exit_status>& tool_process::wait_for(std::chrono::milliseconds timeout)
{
    using clock = std::chrono::steady_clock;
    const auto until = clock::now() + timeout;
    // No SIGCHLD handler (the importer owns signals): short sleeps, growing from 0.2 ms to 10 ms.
    auto nap = std::chrono::microseconds(200);
    while (!poll() && clock::now() < until) {
        std::this_thread::sleep_for(nap);
        nap = std::min(nap * 2, std::chrono::microseconds(10'000));
    }
    return status_;
}

void tool_process::signal_group(int sig) const
{
    if (::kill(-pid_, sig) != 0) ::kill(pid_, sig); // not a group leader (yet): the process alone
}

exit_status tool_process::stop(std::chrono::milliseconds grace)
{
    if (pid_ <= 0) return exit_status{false, false, 0};
    if (poll()) return *status_;
    if (grace.count() > 0) {
        signal_group(SIGTERM);
        if (wait_for(grace)) return *status_;
    }
    signal_group(SIGKILL);
    int raw = 0;
    pid_t r;
    do r = ::waitpid(pid_, &raw, 0);
    while (r < 0 && errno == EINTR);
    status_ = r == pid_ ? decode(raw) : exit_status{false, false, 0};
    return *status_;
}

std::string tool_process::log_tail(std::size_t max_bytes) const
{
    if (log_file_.empty()) return {};
    std::ifstream in(log_file_, std::ios::binary);
    if (!in) return {};
    in.seekg(0, std::ios::end);
    const auto size = static_cast<std::size_t>(in.tellg());
    const std::size_t from = size > max_bytes ? size - max_bytes : 0;
    in.seekg(static_cast<std::streamoff>(from));
    std::string text(size - from, '\0');
    in.read(text.data(), static_cast<std::streamsize>(text.size()));
    if (from > 0) {
        // Start at a line boundary when one is near, and say that something was cut.
        const auto nl = text.find('\n');
        if (nl != std::string::npos && nl < text.size() / 2) text.erase(0, nl + 1);
        text = "[…]\n" + text;
    }
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    return text;
}

} // namespace adas::fip::adapter
