#include "adas/fip/transport.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <thread>

namespace adas::fip {
namespace {

using clock = std::chrono::steady_clock;

constexpr std::size_t receive_buffer_size = 64 * 1024;

std::string errno_text(int err) { return std::strerror(err); }

std::string ms_text(milliseconds t) { return std::to_string(t.count()) + " ms"; }

/// The moment a time-out expires, or nullopt for `forever`.
std::optional<clock::time_point> deadline_after(milliseconds timeout)
{
    if (timeout == forever) return std::nullopt;
    return clock::now() + timeout;
}

/// Waits for `events` on fd until the deadline; true if ready (or error/hang-up, which the next call reports).
bool wait_for(int fd, short events, const std::optional<clock::time_point>& deadline)
{
    for (;;) {
        pollfd p{fd, events, 0};
        timespec ts{};
        timespec* tsp = nullptr;
        if (deadline) {
            const auto left = std::max(clock::duration::zero(), *deadline - clock::now());
            const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
            ts.tv_sec = static_cast<time_t>(ns / 1'000'000'000);
            ts.tv_nsec = static_cast<long>(ns % 1'000'000'000);
            tsp = &ts;
        }
        const int r = ::ppoll(&p, 1, tsp, nullptr);
        if (r > 0) return true;
        if (r == 0) return false;
        if (errno != EINTR) throw adas::error("FIP: poll failed: " + errno_text(errno));
    }
}

void set_nonblocking(int fd)
{
    const int flags = ::fcntl(fd, F_GETFL, 0);
    if (flags < 0 || ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) < 0)
        throw adas::error("FIP: cannot make a socket non-blocking: " + errno_text(errno));
}

void set_nodelay(int fd)
{
    // Frames are small and every one is waited for: Nagle's delay would add up to 40 ms per round trip.
    const int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
}

sockaddr_un unix_address(const endpoint& where)
{
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    if (where.path.empty()) throw adas::error("FIP endpoint 'unix:' needs a socket path");
    if (where.path.size() >= sizeof a.sun_path)
        throw adas::error("FIP socket path '" + where.path + "' is " + std::to_string(where.path.size()) +
                          " bytes long; Unix sockets allow at most " + std::to_string(sizeof a.sun_path - 1) +
                          " (choose a shorter directory, e.g. under /tmp)");
    std::memcpy(a.sun_path, where.path.c_str(), where.path.size() + 1);
    return a;
}

struct addrinfo_list {
    addrinfo* head = nullptr;
    ~addrinfo_list() { if (head) ::freeaddrinfo(head); }
};

void resolve(const endpoint& where, bool passive, addrinfo_list& out)
{
    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_STREAM;
    hints.ai_flags = AI_NUMERICSERV | (passive ? AI_PASSIVE : 0);
    const std::string port = std::to_string(where.port);
    const int r = ::getaddrinfo(where.host.c_str(), port.c_str(), &hints, &out.head);
    if (r != 0)
        throw adas::error("FIP endpoint " + where.to_string() + ": cannot resolve host '" + where.host +
                          "': " + ::gai_strerror(r));
}

std::string address_text(const sockaddr* sa)
{
    char host[INET6_ADDRSTRLEN] = "?";
    std::uint16_t port = 0;
    if (sa->sa_family == AF_INET) {
        const auto* in = reinterpret_cast<const sockaddr_in*>(sa);
        ::inet_ntop(AF_INET, &in->sin_addr, host, sizeof host);
        port = ntohs(in->sin_port);
    } else if (sa->sa_family == AF_INET6) {
        const auto* in6 = reinterpret_cast<const sockaddr_in6*>(sa);
        ::inet_ntop(AF_INET6, &in6->sin6_addr, host, sizeof host);
        port = ntohs(in6->sin6_port);
    }
    return endpoint::tcp(host, port).to_string();
}

std::uint16_t parse_port(std::string_view text, std::string_view whole)
{
    unsigned v = 0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || r.ec != std::errc{} || r.ptr != text.data() + text.size() || v > 65535)
        throw adas::error("invalid FIP endpoint '" + std::string(whole) + "': port '" + std::string(text) +
                          "' is not a number 0..65535 (use unix:/path/to/socket, tcp:host:port or tcp:port)");
    return static_cast<std::uint16_t>(v);
}

} // namespace

// --- endpoint ----------------------------------------------------------------------------------------------------

endpoint endpoint::unix_socket(std::string path)
{
    endpoint e;
    e.kind = endpoint_kind::unix_socket;
    e.path = std::move(path);
    return e;
}

endpoint endpoint::tcp(std::string host, std::uint16_t port)
{
    endpoint e;
    e.kind = endpoint_kind::tcp;
    e.host = std::move(host);
    e.port = port;
    return e;
}

endpoint endpoint::parse(std::string_view text)
{
    const auto bad = [&](const std::string& why) {
        return adas::error("invalid FIP endpoint '" + std::string(text) + "': " + why +
                           " (use unix:/path/to/socket, tcp:host:port or tcp:port)");
    };
    if (text.starts_with("unix:")) {
        const std::string_view path = text.substr(5);
        if (path.empty()) throw bad("the socket path is missing");
        return unix_socket(std::string(path));
    }
    if (text.starts_with("tcp:")) {
        std::string_view rest = text.substr(4);
        if (rest.empty()) throw bad("the port is missing");
        if (rest.front() == '[') {
            const auto close = rest.find(']');
            if (close == std::string_view::npos || close + 1 >= rest.size() || rest[close + 1] != ':')
                throw bad("an IPv6 address is written [address]:port");
            return tcp(std::string(rest.substr(1, close - 1)), parse_port(rest.substr(close + 2), text));
        }
        const auto colon = rest.rfind(':');
        if (colon == std::string_view::npos) return tcp("127.0.0.1", parse_port(rest, text));
        if (colon == 0) throw bad("the host is empty");
        return tcp(std::string(rest.substr(0, colon)), parse_port(rest.substr(colon + 1), text));
    }
    throw bad("unknown kind");
}

std::string endpoint::to_string() const
{
    if (kind == endpoint_kind::unix_socket) return "unix:" + path;
    const bool v6 = host.find(':') != std::string::npos;
    return "tcp:" + (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

// --- connection --------------------------------------------------------------------------------------------------

connection::connection(int fd, std::string peer, connection_options options)
    : fd_(fd), peer_(std::move(peer)), options_(options), decoder_(options.max_payload), rx_(receive_buffer_size)
{
    set_nonblocking(fd_);
}

connection::connection(connection&& o) noexcept
    : fd_(std::exchange(o.fd_, -1)), broken_(o.broken_.exchange(false)), peer_(std::move(o.peer_)), options_(o.options_),
      decoder_(std::move(o.decoder_)), rx_(std::move(o.rx_)), rx_begin_(o.rx_begin_), rx_end_(o.rx_end_),
      tx_(std::move(o.tx_))
{
    o.rx_begin_ = o.rx_end_ = 0;
}

connection& connection::operator=(connection&& o) noexcept
{
    if (this != &o) {
        close();
        fd_ = std::exchange(o.fd_, -1);
        broken_ = o.broken_.exchange(false);
        peer_ = std::move(o.peer_);
        options_ = o.options_;
        decoder_ = std::move(o.decoder_);
        rx_ = std::move(o.rx_);
        rx_begin_ = std::exchange(o.rx_begin_, 0);
        rx_end_ = std::exchange(o.rx_end_, 0);
        tx_ = std::move(o.tx_);
    }
    return *this;
}

connection::~connection() { close(); }

void connection::close() noexcept
{
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    broken_ = false;
}

void connection::break_down() noexcept
{
    // shutdown, not close: another thread may be using the other direction, and a closed descriptor number could
    // be reused by an unrelated file before it notices. The owner closes.
    if (fd_ >= 0) ::shutdown(fd_, SHUT_RDWR);
    broken_ = true;
}

void connection::shutdown_send() noexcept
{
    if (fd_ >= 0) ::shutdown(fd_, SHUT_WR);
}

void connection::send_frame(std::string_view payload)
{
    tx_.clear();
    append_frame(tx_, payload);
    send_encoded(tx_);
}

void connection::send_encoded(std::string_view bytes)
{
    if (!is_open()) throw connection_closed("FIP connection to " + peer_ + " is closed");
    std::optional<clock::time_point> deadline;
    while (!bytes.empty()) {
        const ssize_t n = ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
        if (n > 0) {
            bytes.remove_prefix(static_cast<std::size_t>(n));
            deadline.reset(); // progress: the time-out counts from the last byte that went out
            continue;
        }
        const int err = errno;
        if (n < 0 && err == EINTR) continue;
        if (n < 0 && (err == EAGAIN || err == EWOULDBLOCK)) {
            if (!deadline) deadline = deadline_after(options_.send_timeout);
            if (!wait_for(fd_, POLLOUT, deadline))
                throw timeout_error("FIP: " + peer_ + " has not read for " + ms_text(options_.send_timeout) +
                                    " (" + std::to_string(bytes.size()) + " bytes still to send): is it stuck?");
            continue;
        }
        if (err == EPIPE || err == ECONNRESET) {
            break_down();
            throw connection_closed(peer_ + " closed the FIP connection (while sending to it)");
        }
        throw adas::error("FIP: sending to " + peer_ + " failed: " + errno_text(err));
    }
}

connection::read_result connection::read_some()
{
    if (rx_begin_ == rx_end_) rx_begin_ = rx_end_ = 0;
    for (;;) {
        const ssize_t n = ::recv(fd_, rx_.data() + rx_end_, rx_.size() - rx_end_, MSG_DONTWAIT);
        if (n > 0) {
            rx_end_ += static_cast<std::size_t>(n);
            return read_result::data;
        }
        if (n == 0) return read_result::eof;
        const int err = errno;
        if (err == EINTR) continue;
        if (err == EAGAIN || err == EWOULDBLOCK) return read_result::would_block;
        if (err == ECONNRESET) return read_result::eof;
        throw adas::error("FIP: receiving from " + peer_ + " failed: " + errno_text(err));
    }
}

void connection::fail_frame(const frame_error& e)
{
    break_down();
    std::string m = e.what();
    const std::string_view prefix = "bad FIP frame";
    if (m.starts_with(prefix)) m.insert(prefix.size(), " from " + peer_);
    else m = "bad FIP frame from " + peer_ + ": " + m;
    throw frame_error(m + "; the connection is closed");
}

bool connection::has_buffered_frame()
{
    try {
        while (rx_begin_ < rx_end_ && !decoder_.has_frame())
            rx_begin_ += decoder_.feed(std::string_view(rx_.data() + rx_begin_, rx_end_ - rx_begin_));
    } catch (const frame_error& e) {
        fail_frame(e);
    }
    return decoder_.has_frame();
}

bool connection::next_buffered(std::string& payload)
{
    if (!has_buffered_frame()) return false;
    decoder_.take(payload);
    return true;
}

void connection::closed_by_peer()
{
    std::string m = peer_ + " closed the FIP connection";
    if (!decoder_.idle())
        m += " in the middle of a frame (" + std::to_string(decoder_.partial_bytes()) + " bytes of it received)";
    break_down();
    throw connection_closed(m);
}

void connection::receive_frame(std::string& payload, milliseconds timeout)
{
    if (!is_open()) throw connection_closed("FIP connection to " + peer_ + " is closed");
    if (next_buffered(payload)) return;
    const auto deadline = deadline_after(timeout);
    if (options_.spin > microseconds::zero()) {
        // Busy-poll first: a blocking wake-up on the other core costs tens of microseconds (DESIGN §8).
        const auto spin_end = clock::now() + options_.spin;
        do {
            switch (read_some()) {
            case read_result::data:
                if (next_buffered(payload)) return;
                break;
            case read_result::eof: closed_by_peer();
            case read_result::would_block:
                // Give the core away if someone else wants it: the peer may be waiting for this very core, and
                // spinning against it would delay the answer by the whole spin time.
                std::this_thread::yield();
                break;
            }
        } while (clock::now() < spin_end);
    }
    for (;;) {
        switch (read_some()) {
        case read_result::data:
            if (next_buffered(payload)) return;
            continue;
        case read_result::eof: closed_by_peer();
        case read_result::would_block: break;
        }
        if (!wait_for(fd_, POLLIN, deadline)) {
            std::string m = "no FIP frame from " + peer_ + " within " + ms_text(timeout);
            if (!decoder_.idle())
                m += " (a frame is incomplete: " + std::to_string(decoder_.partial_bytes()) +
                     " bytes of it received)";
            throw timeout_error(m);
        }
    }
}

std::string connection::receive_frame(milliseconds timeout)
{
    std::string payload;
    receive_frame(payload, timeout);
    return payload;
}

bool connection::poll_frame(std::string& payload)
{
    if (!is_open()) throw connection_closed("FIP connection to " + peer_ + " is closed");
    if (next_buffered(payload)) return true;
    for (;;) {
        switch (read_some()) {
        case read_result::data:
            if (next_buffered(payload)) return true;
            continue;
        case read_result::eof: closed_by_peer();
        case read_result::would_block: return false;
        }
    }
}

std::pair<connection, connection> connection_pair(connection_options options)
{
    int fds[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0)
        throw adas::error("FIP: socketpair failed: " + errno_text(errno));
    return {connection(fds[0], "in-process peer", options), connection(fds[1], "in-process peer", options)};
}

// --- listener ----------------------------------------------------------------------------------------------------

listener::listener(const endpoint& where, int backlog) : local_(where)
{
    const std::string name = where.to_string();
    if (where.kind == endpoint_kind::unix_socket) {
        const sockaddr_un a = unix_address(where);
        fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
        if (fd_ < 0) throw adas::error("FIP: cannot create a socket for " + name + ": " + errno_text(errno));
        const auto bind_error = [&] { return ::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0 ? 0 : errno; };
        int err = bind_error();
        if (err == EADDRINUSE) {
            // A file is there: replace it only if it is a socket nobody listens on (left over by a crashed run).
            struct stat st{};
            const bool is_socket = ::stat(where.path.c_str(), &st) == 0 && S_ISSOCK(st.st_mode);
            const int probe = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
            const bool alive = probe >= 0 && ::connect(probe, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0;
            if (probe >= 0) ::close(probe);
            if (alive || !is_socket) {
                close();
                throw adas::error("FIP: cannot listen on " + name + ": " +
                                  (alive ? "another process is listening there" : "the path exists and is not a socket") +
                                  " (choose another path)");
            }
            ::unlink(where.path.c_str());
            err = bind_error();
        }
        if (err != 0) {
            close();
            throw adas::error("FIP: cannot listen on " + name + ": " + errno_text(err) +
                              " (does the directory exist and is it writable?)");
        }
        unlink_on_close_ = true;
        if (::listen(fd_, backlog) != 0) {
            err = errno;
            close();
            throw adas::error("FIP: cannot listen on " + name + ": " + errno_text(err));
        }
        return;
    }
    addrinfo_list addrs;
    resolve(where, true, addrs);
    int last_error = EADDRNOTAVAIL;
    for (const addrinfo* ai = addrs.head; ai; ai = ai->ai_next) {
        const int fd = ::socket(ai->ai_family, ai->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, ai->ai_protocol);
        if (fd < 0) {
            last_error = errno;
            continue;
        }
        const int one = 1;
        ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
        if (::bind(fd, ai->ai_addr, ai->ai_addrlen) == 0 && ::listen(fd, backlog) == 0) {
            fd_ = fd;
            break;
        }
        last_error = errno;
        ::close(fd);
    }
    if (fd_ < 0)
        throw adas::error("FIP: cannot listen on " + name + ": " + errno_text(last_error) +
                          (last_error == EADDRINUSE ? " (another process uses the port: choose another, or tcp:0)" : ""));
    sockaddr_storage ss{};
    socklen_t len = sizeof ss;
    if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&ss), &len) == 0) {
        if (ss.ss_family == AF_INET) local_.port = ntohs(reinterpret_cast<sockaddr_in*>(&ss)->sin_port);
        else if (ss.ss_family == AF_INET6) local_.port = ntohs(reinterpret_cast<sockaddr_in6*>(&ss)->sin6_port);
    }
}

listener::listener(listener&& o) noexcept
    : fd_(std::exchange(o.fd_, -1)), local_(std::move(o.local_)), unlink_on_close_(std::exchange(o.unlink_on_close_, false))
{
}

listener& listener::operator=(listener&& o) noexcept
{
    if (this != &o) {
        close();
        fd_ = std::exchange(o.fd_, -1);
        local_ = std::move(o.local_);
        unlink_on_close_ = std::exchange(o.unlink_on_close_, false);
    }
    return *this;
}

listener::~listener() { close(); }

void listener::close() noexcept
{
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    if (unlink_on_close_) ::unlink(local_.path.c_str());
    unlink_on_close_ = false;
}

std::optional<connection> listener::try_accept(milliseconds timeout, connection_options options)
{
    if (fd_ < 0) throw adas::error("FIP: listener on " + local_.to_string() + " is closed");
    const auto deadline = deadline_after(timeout);
    for (;;) {
        sockaddr_storage ss{};
        socklen_t len = sizeof ss;
        const int fd = ::accept4(fd_, reinterpret_cast<sockaddr*>(&ss), &len, SOCK_CLOEXEC);
        if (fd >= 0) {
            std::string peer = local_.to_string();
            if (local_.kind == endpoint_kind::tcp) {
                set_nodelay(fd);
                peer = address_text(reinterpret_cast<const sockaddr*>(&ss));
            }
            return connection(fd, std::move(peer), options);
        }
        const int err = errno;
        if (err == EINTR || err == ECONNABORTED) continue;
        if (err != EAGAIN && err != EWOULDBLOCK)
            throw adas::error("FIP: accepting on " + local_.to_string() + " failed: " + errno_text(err));
        if (!wait_for(fd_, POLLIN, deadline)) return std::nullopt;
    }
}

connection listener::accept(milliseconds timeout, connection_options options)
{
    auto c = try_accept(timeout, options);
    if (!c) throw timeout_error("FIP: no connection on " + local_.to_string() + " within " + ms_text(timeout));
    return std::move(*c);
}

// --- connect -----------------------------------------------------------------------------------------------------

namespace {

/// One non-blocking connect attempt bounded by the deadline; returns the fd or -1 with `err` set.
int try_connect(const sockaddr* addr, socklen_t len, int family, const std::optional<clock::time_point>& deadline,
                int& err)
{
    const int fd = ::socket(family, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    if (fd < 0) {
        err = errno;
        return -1;
    }
    if (::connect(fd, addr, len) == 0) return fd;
    err = errno;
    if (err == EINPROGRESS) {
        if (wait_for(fd, POLLOUT, deadline)) {
            socklen_t l = sizeof err;
            if (::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &l) == 0 && err == 0) return fd;
        } else {
            err = ETIMEDOUT;
        }
    }
    ::close(fd);
    return -1;
}

bool worth_retrying(int err)
{
    return err == ENOENT || err == ECONNREFUSED || err == EAGAIN || err == ETIMEDOUT || err == ECONNRESET ||
           err == EHOSTUNREACH || err == ENETUNREACH;
}

} // namespace

connection connect(const endpoint& where, milliseconds timeout, connection_options options)
{
    const auto deadline = deadline_after(timeout);
    const std::string name = where.to_string();
    addrinfo_list addrs;
    sockaddr_un ua{};
    if (where.kind == endpoint_kind::unix_socket) ua = unix_address(where);
    else resolve(where, false, addrs);

    auto backoff = std::chrono::milliseconds(1);
    int err = 0;
    for (;;) {
        if (where.kind == endpoint_kind::unix_socket) {
            const int fd = try_connect(reinterpret_cast<const sockaddr*>(&ua), sizeof ua, AF_UNIX, deadline, err);
            if (fd >= 0) return connection(fd, name, options);
        } else {
            for (const addrinfo* ai = addrs.head; ai; ai = ai->ai_next) {
                const int fd = try_connect(ai->ai_addr, ai->ai_addrlen, ai->ai_family, deadline, err);
                if (fd >= 0) {
                    set_nodelay(fd);
                    return connection(fd, name, options);
                }
            }
        }
        if (!worth_retrying(err))
            throw adas::error("FIP: cannot connect to " + name + ": " + errno_text(err));
        auto pause = clock::duration(backoff);
        if (deadline) {
            const auto now = clock::now();
            if (now >= *deadline)
                throw timeout_error("FIP: cannot connect to " + name + " within " + ms_text(timeout) + ": " +
                                    errno_text(err) + " (is the other side running and listening there?)");
            pause = std::min(pause, *deadline - now);
        }
        std::this_thread::sleep_for(pause);
        backoff = std::min(backoff * 2, std::chrono::milliseconds(50));
    }
}

} // namespace adas::fip
