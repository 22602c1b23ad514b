// adas-cosim report: finds scripts/report.py and runs it with Debian's python3, forwarding the exit code.
#include "report.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>
#include <sstream>

#include "adas/core/error.h"
#include "validators.h"

namespace fs = std::filesystem;

namespace adas::cli {

namespace {

constexpr const char* python = python_interpreter;

std::string number(double v)
{
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
}

} // namespace

CLI::App* add_report_command(CLI::App& app, report_args& a)
{
    auto* report = app.add_subcommand(
        "report", "Plot runs like the paper's Figs. 10-16 (lane position, LKA steer, engine speed, gear, clutch, "
                  "OSEK task timeline) into PNGs and report.md; several runs are overlaid");
    report->add_option("results_dir", a.dirs, "Results directories written by 'adas-cosim run --out DIR'")->required();
    report->add_option("--out", a.out, "Output directory (default: the results directory; with several, "
                                       "<parent of the first>/<label>_vs_<label>...)");
    report->add_option("--label", a.labels, "Legend label per results directory, in order (default: directory names)");
    report->add_option("--task-start", a.task_start, "Task timeline from this simulated time in s (default 1)");
    report->add_option("--task-span", a.task_span, "Task timeline length in ms (default 3)")->check(positive());
    report->add_option("--task-zoom", a.task_zoom, "Zoom window on one job in µs (default 30)")->check(positive());
    report->footer("Runs /usr/bin/python3 (with python3-matplotlib, scripts/setup.sh) on report.py from "
                   "<bin>/../share/adas-cosim/ or the source tree's scripts/; see docs/report.md.");
    return report;
}

fs::path find_script(const std::string& name)
{
    std::error_code ec;
    const auto exe = fs::read_symlink("/proc/self/exe", ec);
    const auto installed = exe.parent_path().parent_path() / "share" / "adas-cosim" / name;
    if (!ec && fs::is_regular_file(installed)) return installed;
    const auto source = fs::path(ADAS_SOURCE_DIR) / "scripts" / name;
    if (fs::is_regular_file(source)) return source;
    throw adas::error(name + " not found in " + installed.string() + " nor " + source.string() +
                      ": rebuild adas-cosim (cmake --build build --target adas-cosim), which copies it there");
}

int report_command(const report_args& a)
{
    if (access(python, X_OK) != 0)
        throw adas::error(std::string(python) + " not found: the report needs Debian's python3 with "
                          "python3-matplotlib (run scripts/setup.sh)");
    std::vector<std::string> args{python, find_report_script().string()};
    args.insert(args.end(), a.dirs.begin(), a.dirs.end());
    if (!a.out.empty()) args.insert(args.end(), {"--out", a.out});
    if (!a.labels.empty()) {
        args.push_back("--label");
        args.insert(args.end(), a.labels.begin(), a.labels.end());
    }
    if (a.task_start) args.insert(args.end(), {"--task-start", number(*a.task_start)});
    if (a.task_span) args.insert(args.end(), {"--task-span", number(*a.task_span)});
    if (a.task_zoom) args.insert(args.end(), {"--task-zoom", number(*a.task_zoom)});

    std::vector<char*> argv;
    for (auto& s : args) argv.push_back(s.data());
    argv.push_back(nullptr);
    std::cout.flush();
    const pid_t pid = fork();
    if (pid < 0) throw adas::error(std::string("cannot start ") + python + ": " + std::strerror(errno));
    if (pid == 0) {
        execv(python, argv.data());
        std::cerr << "adas-cosim: error: cannot run " << python << ": " << std::strerror(errno) << "\n";
        _exit(127);
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) throw adas::error(std::string("waiting for ") + python + ": " + std::strerror(errno));
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

} // namespace adas::cli
