#pragma once
/// FIP transports: Unix-domain stream sockets (default) and TCP (a tool on another host). A connection carries
/// frames (frame.h); every blocking read and write has a time-out; nothing ever hangs.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "adas/core/error.h"
#include "adas/fip/frame.h"

namespace adas::fip {

using milliseconds = std::chrono::milliseconds;
using microseconds = std::chrono::microseconds;

/// A time-out that never expires (for a tool waiting for its next command: the adapter's EOF ends the wait).
inline constexpr milliseconds forever = milliseconds::max();

/// Nothing arrived (or could be sent) within the time-out. The connection stays usable: a partial frame is kept.
class timeout_error : public adas::error {
public:
    using adas::error::error;
};

/// The peer closed the connection (EOF, reset, broken pipe); the connection is closed.
class connection_closed : public adas::error {
public:
    using adas::error::error;
};

/// The transport of an endpoint.
enum class endpoint_kind { unix_socket, tcp };

/// Where to listen or connect.
/// Text forms: `unix:/path/to/socket`, `tcp:host:port`, `tcp:port` (= 127.0.0.1), `tcp:[ipv6]:port`.
struct endpoint {
    endpoint_kind kind = endpoint_kind::unix_socket;
    std::string path;             ///< unix_socket: the socket file (at most 107 bytes)
    std::string host = "127.0.0.1"; ///< tcp: name or address
    std::uint16_t port = 0;       ///< tcp: 0 lets listen pick a free port (see listener::local_endpoint)

    /// Parses the text forms; throws adas::error naming the text and the accepted forms.
    static endpoint parse(std::string_view text);
    static endpoint unix_socket(std::string path);
    static endpoint tcp(std::string host, std::uint16_t port);
    /// The canonical text form, which parse() reads back (`tcp:127.0.0.1:5000`, `unix:/tmp/a.sock`).
    std::string to_string() const;
};

/// Tuning of a connection.
struct connection_options {
    /// Before blocking in poll() for a frame, keep trying non-blocking reads for this long. A blocking wake-up on the
    /// other core costs ≈35–48 µs on VM-class machines, a spinning hand-off ≈0.2 µs (DESIGN §8), at the price of a
    /// busy core while spinning. 0 = block at once (the default, right for a tool waiting for commands).
    microseconds spin{0};
    /// A send that cannot make progress for this long throws timeout_error (the peer stopped reading).
    milliseconds send_timeout{60'000};
    /// Largest accepted payload.
    std::size_t max_payload = max_payload_size;
};

/// A connected stream socket carrying FIP frames. Move-only; closes the socket when destroyed.
/// One thread sends and receives at a time; or one sender thread (send_*) and one receiver thread
/// (receive_frame, poll_frame, has_buffered_frame) at once. close() and moves only when neither is active.
class connection {
public:
    connection() = default;
    /// Takes ownership of the connected socket `fd` (set to non-blocking here). `peer` names the other side in
    /// messages (e.g. "unix:/tmp/x.sock", "tcp:10.0.0.2:5000").
    connection(int fd, std::string peer, connection_options options = {});
    connection(connection&& other) noexcept;
    connection& operator=(connection&& other) noexcept;
    connection(const connection&) = delete;
    connection& operator=(const connection&) = delete;
    ~connection();

    /// Connected and usable: false after close(), and after EOF, a bad frame or a failed send (the socket is then
    /// shut down; its descriptor stays owned until close() or destruction, so a thread using the other direction
    /// never touches a reused descriptor number).
    bool is_open() const noexcept { return fd_ >= 0 && !broken_; }
    int fd() const noexcept { return fd_; }
    const std::string& peer() const noexcept { return peer_; }
    const connection_options& options() const noexcept { return options_; }
    /// Changes the spin time of later receives.
    void set_spin(microseconds spin) noexcept { options_.spin = spin; }

    /// Encodes `payload` and writes the frame completely (one send call in the common case).
    /// Throws connection_closed (peer gone), timeout_error (peer not reading for send_timeout), frame_error
    /// (payload over the limit), adas::error (other socket errors, with errno text).
    void send_frame(std::string_view payload);
    /// Writes a block of frames already encoded with append_frame (several frames, one write).
    void send_encoded(std::string_view frames);
    /// Writes raw bytes (tests use it to send garbage, split or corrupted frames).
    void send_raw(std::string_view bytes) { send_encoded(bytes); }

    /// Waits up to `timeout` for the next complete frame and stores its payload in `payload` (its capacity is
    /// reused). Frames already buffered are returned before the socket is read again, so several frames arriving
    /// in one read are all delivered. Spins for options().spin first (see connection_options).
    /// Throws timeout_error ("no FIP frame from <peer> within N ms", telling whether a frame is incomplete; the
    /// connection stays usable), connection_closed ("<peer> closed the FIP connection", or "... in the middle of a
    /// frame (N bytes of it received)"), frame_error ("bad FIP frame from <peer>: ...; the connection is closed":
    /// the stream cannot be re-synchronised). After connection_closed and frame_error, is_open() is false.
    void receive_frame(std::string& payload, milliseconds timeout);
    std::string receive_frame(milliseconds timeout);

    /// Non-blocking: returns true and fills `payload` if a complete frame is buffered or can be read right now
    /// without waiting; false otherwise. Throws like receive_frame (never timeout_error).
    bool poll_frame(std::string& payload);

    /// A complete frame is already buffered (receive_frame would return without touching the socket).
    bool has_buffered_frame();

    /// Shuts down the sending direction (the peer reads EOF after the frames sent so far).
    void shutdown_send() noexcept;
    /// Closes the socket (idempotent).
    void close() noexcept;

private:
    enum class read_result { data, would_block, eof };
    read_result read_some();
    bool next_buffered(std::string& payload);
    [[noreturn]] void closed_by_peer();
    [[noreturn]] void fail_frame(const frame_error& e);
    void break_down() noexcept;

    int fd_ = -1;
    std::atomic<bool> broken_{false}; // shut down after EOF/bad frame/failed send; set by either direction
    std::string peer_;
    connection_options options_;
    frame_decoder decoder_;
    std::vector<char> rx_;        // bytes read from the socket, not yet fed to the decoder: [rx_begin_, rx_end_)
    std::size_t rx_begin_ = 0, rx_end_ = 0;
    std::string tx_;              // encode buffer reused by send_frame
};

/// Two connected connections in one process (socketpair): for tests and in-process tools.
std::pair<connection, connection> connection_pair(connection_options options = {});

/// A listening socket. Unix: the socket file is created (a stale one nobody listens on is replaced) and removed
/// when the listener is destroyed. TCP: SO_REUSEADDR; port 0 picks a free port.
class listener {
public:
    listener() = default;
    /// Binds and listens; throws adas::error naming the endpoint and the reason (in use, path too long, ...).
    explicit listener(const endpoint& where, int backlog = 8);
    listener(listener&& other) noexcept;
    listener& operator=(listener&& other) noexcept;
    listener(const listener&) = delete;
    listener& operator=(const listener&) = delete;
    ~listener();

    bool is_open() const noexcept { return fd_ >= 0; }
    int fd() const noexcept { return fd_; }
    /// The bound address, with the real port for TCP port 0.
    const endpoint& local_endpoint() const noexcept { return local_; }

    /// Waits up to `timeout` for a peer; throws timeout_error ("no connection on <endpoint> within N ms").
    /// TCP connections get TCP_NODELAY.
    connection accept(milliseconds timeout, connection_options options = {});
    /// As accept(), but returns nullopt on time-out (for loops that also watch a child process).
    std::optional<connection> try_accept(milliseconds timeout, connection_options options = {});
    void close() noexcept;

private:
    int fd_ = -1;
    endpoint local_;
    bool unlink_on_close_ = false;
};

/// Connects to `where`, retrying (refused, socket file not there yet) with a short back-off until `timeout` has
/// passed; then throws timeout_error "cannot connect to <endpoint> within N ms: <last reason>". Other failures (bad
/// host name, path too long) throw adas::error at once. TCP connections get TCP_NODELAY.
connection connect(const endpoint& where, milliseconds timeout, connection_options options = {});

} // namespace adas::fip
