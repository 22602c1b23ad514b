#include "tool_coupling.h"

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <vector>

#include "adas/core/error.h"
#include "tool_gate.h"

extern char** environ;

namespace adas::fip::adapter {

namespace fs = std::filesystem;
using clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

std::string seconds_text(double s)
{
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.10g", s);
    return buf;
}

std::string seconds_text(milliseconds ms) { return seconds_text(static_cast<double>(ms.count()) / 1000.0); }

milliseconds remaining(clock::time_point deadline)
{
    const auto left = std::chrono::duration_cast<milliseconds>(deadline - clock::now());
    return left.count() > 0 ? left : milliseconds(0);
}

namespace {

/// A file name part that is safe in a temporary directory name.
std::string file_safe(const std::string& s)
{
    std::string out;
    for (char c : s.substr(0, 24)) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    return out.empty() ? "tool" : out;
}

} // namespace

tool_coupling::tool_coupling(const tool_config& config, std::string instance_name, logger log)
    : config_(config), name_(std::move(instance_name)), log_(std::move(log))
{
    try {
        if (!load()) {
            if (config_.launch) launch();
            else connect();
        }
    } catch (...) {
        clean_up();
        throw;
    }
}

tool_coupling::~tool_coupling() { clean_up(); }

void tool_coupling::clean_up() noexcept
{
    try {
        if (link_) link_->close();
        if (process_) process_->stop(milliseconds(200));
        process_.reset();
    } catch (...) {
    }
    if (!temp_dir_.empty()) {
        std::error_code ec;
        fs::remove_all(temp_dir_, ec);
        temp_dir_.clear();
    }
}

void tool_coupling::launch()
{
    const launch_config& how = *config_.launch;
    const tuning& tune = config_.tune;

    // A private directory for the socket and the tool's output. Unix socket paths are limited to 107 bytes.
    std::string templ = (fs::temp_directory_path() / ("fip-" + file_safe(config_.model_name) + "-XXXXXX")).string();
    if (templ.size() + std::strlen("/tool.sock") > 100) templ = "/tmp/fip-XXXXXX";
    if (!::mkdtemp(templ.data()))
        throw error("cannot create a temporary directory '" + templ + "': " + std::strerror(errno) +
                    " (set TMPDIR to a writable directory)");
    temp_dir_ = templ;

    const fip::endpoint where = how.transport == "tcp" ? fip::endpoint::tcp("127.0.0.1", 0)
                                                          : fip::endpoint::unix_socket((temp_dir_ / "tool.sock").string());
    listener lst(where);
    endpoint_text_ = lst.local_endpoint().to_string();

    const std::map<std::string, std::string> substitutions = {
        {"FMU_RESOURCES", config_.resources.string()}, {"FIP_ENDPOINT", endpoint_text_}, {"FIP_INSTANCE", name_}};
    tool_process::options o;
    for (const auto& a : how.command) o.argv.push_back(expand(a, substitutions));
    fs::path program = o.argv.front();
    if (program.is_relative() && o.argv.front().find('/') != std::string::npos)
        program = config_.resources / program; // "bin/tool" means inside the FMU's resources
    o.argv.front() = program.lexically_normal().string();
    // A tool bundled in the .fmu: zip extraction drops the mode bits (our importer writes 0644), so restore x.
    const std::string res = config_.resources.string() + "/";
    if (o.argv.front().rfind(res, 0) == 0 && ::access(o.argv.front().c_str(), X_OK) != 0)
        ::chmod(o.argv.front().c_str(), 0755);

    std::map<std::string, std::string> env;
    for (char** e = environ; e && *e; ++e) {
        const char* eq = std::strchr(*e, '=');
        if (eq) env[std::string(*e, static_cast<std::size_t>(eq - *e))] = eq + 1;
    }
    env["FIP_ENDPOINT"] = endpoint_text_;
    env["FIP_INSTANCE"] = name_;
    for (const auto& [k, v] : how.env) env[k] = expand(v, substitutions);
    // The per-launch secret goes in the environment, which only the tool's own user can read (/proc/<pid>/environ
    // is 0400), never in the command line every process can see. The stub removes it from its environment.
    secret_ = random_secret();
    env["FIP_SECRET"] = *secret_;
    env.erase("FIP_SECRET_FILE"); // the importer's connect-mode secret is not this tool's
    for (const auto& [k, v] : env) o.env.push_back(k + "=" + v);

    if (!how.working_dir.empty()) {
        fs::path wd = expand(how.working_dir, substitutions);
        if (wd.is_relative()) wd = config_.resources / wd;
        o.working_dir = wd.string();
    }
    if (!tune.inherit_stderr) o.log_file = temp_dir_ / "tool.log";
    if (!tune.tool_cpus.empty()) {
        static std::atomic<unsigned> launched{0}; // round-robin over the tools this process starts
        o.cpu = tune.tool_cpus[launched.fetch_add(1) % tune.tool_cpus.size()];
    }

    exe_name_ = fs::path(o.argv.front()).filename().string();
    tool_name_ = exe_name_;
    try {
        process_ = std::make_unique<tool_process>(o);
    } catch (const error& e) {
        throw error(std::string(e.what()) + "; the command comes from " + config_.file.string() + " (launch.command)");
    }
    std::string command_line;
    for (const auto& a : o.argv) command_line += (command_line.empty() ? "" : " ") + a;
    log_(fmi2OK, "logFip", "started tool pid " + std::to_string(process_->pid()) + ": " + command_line);

    // Wait for the tool to connect and prove it knows the secret, watching it: a tool that dies at start-up (bad
    // command line, missing library) is reported at once with its exit status and output, not after the time-out.
    // Anyone else who connects meanwhile is refused and logged, and the wait goes on.
    connection_options co;
    co.spin = tune.spin;
    const auto deadline = clock::now() + tune.startup;
    std::size_t refused = 0;
    std::string last_refusal;
    tool_gate gate(lst, &*secret_, co, process_->pid(), [&](challenge& c) {
        ++refused;
        const std::string who = c.peer().describe();
        if (c.answered_failure() && c.peer().belongs_to(process_->pid()))
            throw error(label() + " cannot authenticate to the adapter on " + endpoint_text_ + ": " + c.why() +
                        output());
        last_refusal = who + ": " + c.why();
        log_(fmi2Warning, "logStatusWarning",
            "fmi2Instantiate: refused a connection to " + endpoint_text_ + " from " + who + ": " + c.why() +
                ". It is not the tool this FMU started (an intruder?); still waiting for " + label());
    });
    const auto refusals = [&] {
        if (refused == 0) return std::string();
        return " (meanwhile " + std::to_string(refused) + " connection(s) were refused, the last from " +
               last_refusal + ")";
    };
    for (;;) {
        if (auto admitted = gate.wait(std::min(milliseconds(20), remaining(deadline)))) {
            link_ = std::make_unique<socket_link>(std::move(admitted->conn()));
            tool_name_ = admitted->hello().tool_name;
            prove_ = admitted->prove_payload();
            for (const auto& l : admitted->early_logs()) {
                const log_reply r = read_log(l);
                log_(static_cast<fmi2Status>(r.status), r.category.c_str(), r.message);
            }
            ++round_trips_; // chello and cauth
            gate.refuse_waiting("it had not answered the challenge when the tool did");
            break;
        }
        if (const auto& st = process_->poll())
            throw error(label() + " " + st->text() + " before connecting to the adapter" + refusals() +
                        output());
        if (clock::now() >= deadline)
            throw error(label() + " did not connect to " + endpoint_text_ + " within " +
                        seconds_text(tune.startup) +
                        " s (the limit is FIP_CONNECT_TIMEOUT or timeouts.connect_s in fip.json; a tool built on "
                        "adas::fip::serve connects to --fip ENDPOINT or $FIP_ENDPOINT)" + refusals() + output());
    }
}

bool tool_coupling::load()
{
    if (!config_.in_process || config_.process_forced) return false;
    for (const auto& n : config_.isolate)
        if (n == "all" || n == name_) return false;
    if (config_.launch && (!config_.launch->env.empty() || !config_.launch->working_dir.empty())) {
        log_(fmi2OK, "logFip", "the tool runs as a process: fip.json gives it its own environment or working "
                              "directory, which an in-process tool cannot have");
        return false;
    }
    const std::map<std::string, std::string> substitutions = {{"FMU_RESOURCES", config_.resources.string()},
                                                              {"FIP_INSTANCE", name_}};
    std::vector<std::string> args;
    for (const auto& a : config_.in_process->args) args.push_back(expand(a, substitutions));
    try {
        auto link = std::make_unique<in_process_link>(config_.in_process->library, args);
        tool_name_ = link->tool_name();
        link_ = std::move(link);
    } catch (const in_process_busy& e) {
        log_(fmi2OK, "logFip", std::string(e.what()) + ": starting it as a process");
        return false;
    }
    in_process_ = true;
    exe_name_ = config_.in_process->library.filename().string();
    endpoint_text_ = "in-process";
    log_(fmi2OK, "logFip", "loaded " + label() + " into this process");
    return true;
}

void tool_coupling::connect()
{
    const fip::endpoint where = fip::endpoint::parse(*config_.connect);
    endpoint_text_ = where.to_string();
    tool_name_ = endpoint_text_;
    connection_options co;
    co.spin = config_.tune.spin;
    const auto deadline = clock::now() + config_.tune.startup;
    connection c;
    try {
        c = fip::connect(where, config_.tune.startup, co);
    } catch (const error& e) {
        throw error(std::string(e.what()) + " (" + config_.file.string() +
                    " says the tool is already running there: start it with --fip-listen " + endpoint_text_ + ")");
    }
    // A tool started by hand shares a secret with the FMU only if the user gave both the same file.
    if (config_.tune.secret_file) {
        try {
            secret_ = read_secret_file(*config_.tune.secret_file);
        } catch (const error& e) {
            throw error(std::string("FIP_SECRET_FILE: ") + e.what());
        }
    }
    peer_info who = identify_peer(c);
    challenge ch(std::move(c), std::move(who), secret_ ? &*secret_ : nullptr);
    if (ch.wait(remaining(deadline)) != challenge::state::admitted)
        throw error("refused the peer at " + endpoint_text_ + ": " + ch.why() +
                    (secret_ ? " (it is not the tool, or it was given another secret: FIP_SECRET_FILE here, "
                               "--fip-secret-file there)"
                             : ""));
    link_ = std::make_unique<socket_link>(std::move(ch.conn()));
    tool_name_ = ch.hello().tool_name;
    prove_ = ch.prove_payload();
    ++round_trips_;
    log_(fmi2OK, "logFip",
        "connected to the tool at " + endpoint_text_ +
            (secret_ ? ", authenticated with FIP_SECRET_FILE"
                     : " without authentication (no FIP_SECRET_FILE: any process there could pose as the tool)"));
}

std::string tool_coupling::label() const
{
    if (in_process_) return "the tool '" + tool_name_ + "' (in-process, " + exe_name_ + ")";
    if (!process_) return "the tool at " + endpoint_text_;
    std::string label = "the tool '" + tool_name_ + "' (";
    if (tool_name_ != exe_name_) label += exe_name_ + ", ";
    return label + "pid " + std::to_string(process_->pid()) + ")";
}

std::string tool_coupling::output() const
{
    if (!process_) return {};
    if (config_.tune.inherit_stderr) return " (its output went to the importer's stderr: FIP_TOOL_STDERR=inherit)";
    const std::string tail = process_->log_tail(2048);
    if (tail.empty()) return " (the tool wrote nothing to stdout or stderr)";
    return ". The tool's last output:\n" + tail;
}

} // namespace adas::fip::adapter
