#pragma once
// Helpers of the adapter suites: FMU paths, captured FMU logs, environment overrides, and /proc scans and logged
// tool pids for the "no zombie, no orphan" checks.
#include <dirent.h>
#include <signal.h>
#include <sys/types.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "adas/fmi/fmu_instance.h"
#include "adas/fmi/fmu_package.h"

namespace adas::test {

namespace fs = std::filesystem;

/// The zipped FMU build/fmus/<name>.fmu and its unpacked twin build/fmus/<name>/.
inline fs::path fmu_zip(const std::string& name) { return fs::path(ADAS_TEST_FMU_DIR) / (name + ".fmu"); }
inline fs::path fmu_dir(const std::string& name) { return fs::path(ADAS_TEST_FMU_DIR) / name; }
inline std::shared_ptr<const fmi::fmu_package> open_fmu(const std::string& name)
{
    return fmi::fmu_package::open(fmu_zip(name));
}

/// Sets an environment variable for the lifetime of the object (the previous value comes back).
class scoped_env {
public:
    scoped_env(std::string name, const std::string& value) : name_(std::move(name))
    {
        if (const char* old = std::getenv(name_.c_str())) old_ = old;
        ::setenv(name_.c_str(), value.c_str(), 1);
    }
    ~scoped_env()
    {
        if (old_) ::setenv(name_.c_str(), old_->c_str(), 1);
        else ::unsetenv(name_.c_str());
    }
    scoped_env(const scoped_env&) = delete;
    scoped_env& operator=(const scoped_env&) = delete;

private:
    std::string name_;
    std::optional<std::string> old_;
};

/// Collects what FMUs log (thread-safe: the adapter logs from its collector thread too).
struct log_capture {
    struct entry {
        std::string instance;
        fmi2Status status;
        std::string category, message;
    };
    std::mutex mutex;
    std::vector<entry> entries;

    fmi::log_sink sink()
    {
        return [this](const std::string& i, fmi2Status s, const std::string& c, const std::string& m) {
            std::lock_guard lock(mutex);
            entries.push_back({i, s, c, m});
        };
    }
    /// Every message containing `text`, joined by newlines.
    std::string find(const std::string& text)
    {
        std::lock_guard lock(mutex);
        std::string out;
        for (const auto& e : entries)
            if (e.message.find(text) != std::string::npos) out += e.message + "\n";
        return out;
    }
    std::string all()
    {
        std::lock_guard lock(mutex);
        std::string out;
        for (const auto& e : entries) out += "[" + e.instance + "] " + e.category + ": " + e.message + "\n";
        return out;
    }
};

/// One line of /proc/<pid>/stat: the state letter and the parent.
struct proc_stat {
    pid_t pid = 0;
    char state = '?';
    pid_t ppid = 0;
};

inline std::optional<proc_stat> read_stat(pid_t pid)
{
    std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    if (!std::getline(in, line)) return std::nullopt;
    const auto close = line.rfind(')'); // the command name may hold spaces and parentheses
    if (close == std::string::npos) return std::nullopt;
    std::istringstream rest(line.substr(close + 2));
    proc_stat s;
    s.pid = pid;
    rest >> s.state >> s.ppid;
    return s;
}

/// The processes whose parent is `parent` (default: this test process).
inline std::vector<proc_stat> children_of(pid_t parent = ::getpid())
{
    std::vector<proc_stat> out;
    DIR* d = ::opendir("/proc");
    if (!d) return out;
    while (dirent* e = ::readdir(d)) {
        char* end = nullptr;
        const long pid = std::strtol(e->d_name, &end, 10);
        if (!end || *end || pid <= 0) continue;
        if (auto s = read_stat(static_cast<pid_t>(pid)); s && s->ppid == parent) out.push_back(*s);
    }
    ::closedir(d);
    return out;
}

/// True while `pid` exists and is not a zombie.
inline bool alive(pid_t pid)
{
    auto s = read_stat(pid);
    return s && s->state != 'Z';
}

/// The pids the adapter logged ("started tool pid N") with --fmu-log.
inline std::vector<pid_t> logged_tool_pids(const std::string& output)
{
    std::vector<pid_t> pids;
    const std::regex started("started tool pid ([0-9]+)");
    for (auto it = std::sregex_iterator(output.begin(), output.end(), started); it != std::sregex_iterator(); ++it)
        pids.push_back(static_cast<pid_t>(std::stol((*it)[1])));
    return pids;
}

/// Polls `condition` every 10 ms until it holds or `timeout` passes.
inline bool eventually(const std::function<bool()>& condition, std::chrono::milliseconds timeout)
{
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (!condition()) {
        if (std::chrono::steady_clock::now() >= until) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
}

/// Copies the unpacked FMU `name` into `dir/<name>/` and lets `patch` edit its resources/fip.json.
inline fs::path fmu_variant(const std::string& name, const fs::path& dir,
                            const std::function<void(nlohmann::json&)>& patch)
{
    const fs::path dst = dir / name;
    fs::copy(fmu_dir(name), dst, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    const fs::path cfg = dst / "resources" / "fip.json";
    nlohmann::json j;
    {
        std::ifstream in(cfg);
        j = nlohmann::json::parse(in);
    }
    patch(j);
    std::ofstream(cfg) << j.dump(2);
    return dst;
}

/// The value reference of `variable` in FMU `fmu`'s description.
inline fmi2ValueReference vr_of(const fmi::fmu_instance& fmu, const std::string& variable)
{
    const auto* v = fmu.description().find(variable);
    if (!v) throw std::runtime_error("no variable " + variable);
    return v->vr;
}

/// fmi2SetupExperiment (start 0, no stop), then into and out of initialisation mode: ready to step.
inline void initialize(fmi::fmu_instance& fmu)
{
    fmu.setup_experiment(sim_time{}, std::nullopt);
    fmu.enter_initialization_mode();
    fmu.exit_initialization_mode();
}

/// The mass model through `fmu`: 2 kg, damping 0.25, a sine force, `steps` steps of 1 ms; the positions.
/// `check` sees the instance once it is made.
inline std::vector<double> mass_run(std::shared_ptr<const fmi::fmu_package> fmu, fmi::instance_options o, int steps,
                                    const std::function<void(const fmi::fmu_instance&)>& check = {})
{
    fmi::fmu_instance m(std::move(fmu), "mass1", o);
    if (check) check(m);
    m.setup_experiment(sim_time{}, std::nullopt);
    const fmi2ValueReference params[] = {vr_of(m, "mass"), vr_of(m, "damping")};
    const fmi2Real values[] = {2.0, 0.25};
    m.set_real(params, values);
    m.enter_initialization_mode();
    m.exit_initialization_mode();
    const fmi2ValueReference force[] = {vr_of(m, "force")}, pos[] = {vr_of(m, "position")};
    std::vector<double> out;
    sim_time t{};
    const sim_duration h = std::chrono::milliseconds(1);
    for (int k = 0; k < steps; ++k) {
        const fmi2Real f[] = {std::sin(0.01 * k) * 3.0};
        m.set_real(force, f);
        m.do_step(t, h);
        t += h;
        fmi2Real x[1];
        m.get_real(pos, x);
        out.push_back(x[0]);
    }
    m.terminate();
    return out;
}

} // namespace adas::test
