#pragma once
/// The adapter's side of FIP start-up authentication (fip/PROTOCOL.md, "Authentication"). Whoever connects to the
/// listener of a launched tool is challenged, and only a peer that proves it knows the launch's secret is taken for
/// the tool; any other is refused and reported with what is known of it (address, pid, uid). Peers are served side
/// by side, so an intruder that connects first and then stays silent does not keep the tool out.
#include <sys/types.h>

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "adas/fip/auth.h"
#include "adas/fip/protocol.h"
#include "adas/fip/transport.h"

namespace adas::fip::adapter {

/// What is known about the process at the other end of a connection.
struct peer_info {
    std::string address;          ///< "tcp:127.0.0.1:40312", or "a local process" on a Unix socket
    std::optional<pid_t> pid;     ///< Unix: SO_PEERCRED; TCP: the process holding the socket, if /proc shows it
    std::optional<uid_t> uid;     ///< Unix: SO_PEERCRED; TCP: the socket's owner in /proc/net/tcp{,6}
    std::string inode;            ///< TCP: the peer socket's inode (to find its pid later), else empty

    /// Finds the pid from the inode if it is not known yet: process `likely` first, else a scan of /proc.
    void resolve(std::optional<pid_t> likely = std::nullopt);
    /// "tcp:127.0.0.1:40312 (pid 1234, uid 1000)".
    std::string describe();
    /// The peer is process `root` or one of its descendants (as far as /proc tells).
    bool belongs_to(pid_t root);
};

/// Looks up the peer of the connected socket `c`. Cheap (SO_PEERCRED, or one read of /proc/net/tcp{,6}).
peer_info identify_peer(const connection& c);

/// One peer being authenticated. The constructor sends `chello` and, with a secret, `cauth<fresh nonce>` in one
/// write; poll() reads what has arrived and decides.
class challenge {
public:
    enum class state { waiting, admitted, refused };

    /// `secret` null: no authentication (connect mode without FIP_SECRET_FILE), only the version is checked.
    challenge(connection conn, peer_info who, const std::string* secret);

    /// Reads the frames that have arrived without waiting; never throws (a failure is `refused`, see why()).
    state poll();
    /// As poll(), blocking up to `timeout` for the outcome (then refused: "did not answer within …").
    state wait(std::chrono::milliseconds timeout);

    state current() const noexcept { return state_; }
    /// Why it was refused, in words that complete "refused … from <peer>: …".
    const std::string& why() const noexcept { return why_; }
    /// Refused because it answered with a failure or another version: what a real tool that cannot authenticate
    /// (an old one, one without the secret) does, unlike an intruder.
    bool answered_failure() const noexcept { return answered_failure_; }
    /// Refuses it now (closing its connection) with `reason`.
    void refuse(std::string reason);

    connection& conn() noexcept { return conn_; }
    peer_info& peer() noexcept { return who_; }
    const hello_ack& hello() const noexcept { return hello_; }
    /// Its `l` payloads received before its answers, to be logged once it is admitted.
    const std::vector<std::string>& early_logs() const noexcept { return early_logs_; }
    /// With a secret: `cprove<adapter proof>` for the admitted peer; empty without one.
    std::string prove_payload() const;

private:
    void take(const std::string& payload);

    connection conn_;
    peer_info who_;
    const std::string* secret_;
    state state_ = state::waiting;
    std::string why_;
    bool answered_failure_ = false;
    bool got_hello_ = false;
    hello_ack hello_;
    nonce adapter_nonce_{}, tool_nonce_{};
    std::vector<std::string> early_logs_;
    std::string rx_;
};

/// Challenges every peer that connects to `lst` until one is admitted. `on_refused` is called for each peer
/// refused (it may throw: the exception leaves wait()).
class tool_gate {
public:
    /// `tool`: the launched tool's pid, the likely owner of a peer's socket.
    tool_gate(listener& lst, const std::string* secret, connection_options options, pid_t tool,
              std::function<void(challenge&)> on_refused);
    /// Accepts and serves peers for up to `slice`; the admitted one, or null.
    std::unique_ptr<challenge> wait(std::chrono::milliseconds slice);
    /// Refuses every peer still waiting with `reason` (after the tool was admitted, or before giving up).
    void refuse_waiting(const std::string& reason);

    /// At most this many peers are served at once; one more refuses the oldest.
    static constexpr std::size_t max_waiting = 16;

private:
    void refused(std::unique_ptr<challenge> c);

    listener& lst_;
    const std::string* secret_;
    connection_options options_;
    pid_t tool_;
    std::function<void(challenge&)> on_refused_;
    std::vector<std::unique_ptr<challenge>> waiting_;
};

} // namespace adas::fip::adapter
