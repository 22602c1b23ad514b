#pragma once
/// How an adapter instance reaches its tool, as fip.json and the environment say: loaded into this process
/// (in_process), started as a process that connects back over a private socket (launch), or connected to where it
/// already runs (connect). Owns what that takes — the link, the tool process, its private directory — and names the
/// tool in messages. The FIP exchange over the link is the instance's job (adapter_instance.h). docs/fip.md.
#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "adas/fmi/fmi2.h"
#include "tool_config.h"
#include "tool_link.h"
#include "tool_process.h"

namespace adas::fip::adapter {

class tool_coupling {
public:
    using logger = std::function<void(fmi2Status, const char* category, const std::string& message)>;

    /// Couples `instance_name` as `config` says. Throws adas::error saying what failed and what to do, with the
    /// tool's output; whatever was started is stopped and removed first.
    tool_coupling(const tool_config& config, std::string instance_name, logger log);
    /// Closes the link; a tool process still running is killed and reaped, its directory removed.
    ~tool_coupling();
    tool_coupling(const tool_coupling&) = delete;
    tool_coupling& operator=(const tool_coupling&) = delete;

    tool_link& link() noexcept { return *link_; }
    /// The tool process, if this instance started one (nullptr in-process and in connect mode).
    tool_process* process() noexcept { return process_.get(); }
    bool in_process() const noexcept { return in_process_; }
    /// Where the tool is: "unix:/tmp/…/tool.sock", "tcp:host:port", "in-process".
    const std::string& endpoint() const noexcept { return endpoint_text_; }
    /// The `cprove` payload that authenticates this adapter to the tool (empty: no authentication).
    const std::string& prove_payload() const noexcept { return prove_; }
    /// Round trips spent coupling (`chello` and the challenge).
    int round_trips() const noexcept { return round_trips_; }

    /// "the tool 'mass' (pid 1234)", "the tool 'vp' (in-process, libadas-vp-fip.so)", "the tool at tcp:host:5555".
    std::string label() const;
    /// The tool's last output as a message suffix (". The tool's last output:\n…"), or a note that it wrote nothing;
    /// empty when there is no process.
    std::string output() const;
    /// The process is gone (reaped elsewhere): forget it.
    void release_process() { process_.reset(); }

private:
    bool load();    ///< in-process; false when the tool is to be a process instead
    void launch();
    void connect();
    void clean_up() noexcept;

    const tool_config& config_;
    std::string name_;
    logger log_;
    std::unique_ptr<tool_link> link_;
    std::unique_ptr<tool_process> process_;
    std::filesystem::path temp_dir_;
    std::string tool_name_;  ///< from `ahello`, else the executable's file name
    std::string exe_name_;   ///< the executable's (or library's) file name
    std::string endpoint_text_;
    std::optional<std::string> secret_; ///< launch: this launch's secret; connect: FIP_SECRET_FILE's, if given
    std::string prove_;
    bool in_process_ = false;
    int round_trips_ = 0;
};

/// Seconds for messages, shortest form ("2.5", "0.002").
std::string seconds_text(double s);
std::string seconds_text(std::chrono::milliseconds ms);
/// What is left until `deadline` (0 when it has passed).
std::chrono::milliseconds remaining(std::chrono::steady_clock::time_point deadline);

} // namespace adas::fip::adapter
