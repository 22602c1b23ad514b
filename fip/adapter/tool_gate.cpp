#include "tool_gate.h"

#include <arpa/inet.h>
#include <dirent.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>

#include "adas/fip/frame.h"

namespace adas::fip::adapter {

namespace {

using clock = std::chrono::steady_clock;

/// `address:port` as /proc/net/tcp{,6} prints it: each 32-bit word of the address in the host's byte order, hex.
std::string proc_net_address(const sockaddr_storage& ss)
{
    char buf[64];
    if (ss.ss_family == AF_INET) {
        const auto& a = reinterpret_cast<const sockaddr_in&>(ss);
        std::snprintf(buf, sizeof buf, "%08X:%04X", a.sin_addr.s_addr, ntohs(a.sin_port));
        return buf;
    }
    const auto& a = reinterpret_cast<const sockaddr_in6&>(ss);
    std::string s;
    for (int w = 0; w < 4; ++w) {
        std::uint32_t word = 0;
        std::memcpy(&word, reinterpret_cast<const char*>(&a.sin6_addr) + 4 * w, 4);
        std::snprintf(buf, sizeof buf, "%08X", word);
        s += buf;
    }
    std::snprintf(buf, sizeof buf, ":%04X", ntohs(a.sin6_port));
    return s + buf;
}

/// Process `pid` holds socket `inode` (false if /proc does not let this process look).
bool holds_socket(pid_t pid, const std::string& inode)
{
    const std::string target = "socket:[" + inode + "]";
    DIR* fds = ::opendir(("/proc/" + std::to_string(pid) + "/fd").c_str());
    if (!fds) return false; // gone, or another user's process
    bool found = false;
    while (const dirent* f = ::readdir(fds)) {
        char link[64];
        const ssize_t n = ::readlinkat(::dirfd(fds), f->d_name, link, sizeof link);
        if (n > 0 && target == std::string_view(link, static_cast<std::size_t>(n))) {
            found = true;
            break;
        }
    }
    ::closedir(fds);
    return found;
}

/// The process holding socket `inode`, among those whose /proc/<pid>/fd this process may read.
std::optional<pid_t> pid_of_socket(const std::string& inode)
{
    DIR* proc = ::opendir("/proc");
    if (!proc) return std::nullopt;
    std::optional<pid_t> found;
    while (const dirent* e = ::readdir(proc)) {
        char* end = nullptr;
        const long pid = std::strtol(e->d_name, &end, 10);
        if (!end || *end || pid <= 0) continue;
        if (holds_socket(static_cast<pid_t>(pid), inode)) {
            found = static_cast<pid_t>(pid);
            break;
        }
    }
    ::closedir(proc);
    return found;
}

std::optional<pid_t> parent_of(pid_t pid)
{
    std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    if (!std::getline(in, line)) return std::nullopt;
    const auto close = line.rfind(')'); // the command name may hold spaces and parentheses
    if (close == std::string::npos) return std::nullopt;
    std::istringstream rest(line.substr(close + 2));
    char state = 0;
    long ppid = 0;
    if (!(rest >> state >> ppid)) return std::nullopt;
    return static_cast<pid_t>(ppid);
}

/// At most `limit` bytes of a peer's text, control and non-ASCII bytes as '?': it may come from an intruder.
std::string printable(std::string_view s, std::size_t limit = 300)
{
    std::string out;
    for (const char ch : s.substr(0, limit)) out += (ch >= 0x20 && ch < 0x7f) ? ch : '?';
    if (s.size() > limit) out += "…";
    return out;
}

} // namespace

// --- peer_info ----------------------------------------------------------------------------------------------------

void peer_info::resolve(std::optional<pid_t> likely)
{
    if (!pid && !inode.empty()) pid = likely && holds_socket(*likely, inode) ? likely : pid_of_socket(inode);
    inode.clear(); // looked up once
}

std::string peer_info::describe()
{
    resolve();
    std::string s = address;
    if (pid || uid) {
        s += " (";
        if (pid) s += "pid " + std::to_string(*pid);
        if (pid && uid) s += ", ";
        if (uid) s += "uid " + std::to_string(*uid);
        s += ")";
    }
    return s;
}

bool peer_info::belongs_to(pid_t root)
{
    resolve();
    std::optional<pid_t> p = pid;
    for (int depth = 0; p && *p > 1 && depth < 32; ++depth) {
        if (*p == root) return true;
        p = parent_of(*p);
    }
    return false;
}

peer_info identify_peer(const connection& c)
{
    peer_info who;
    who.address = c.peer();
    sockaddr_storage local{}, remote{};
    socklen_t local_len = sizeof local, remote_len = sizeof remote;
    if (::getsockname(c.fd(), reinterpret_cast<sockaddr*>(&local), &local_len) != 0) return who;
    if (local.ss_family == AF_UNIX) {
        who.address = "a local process"; // a Unix peer has no address of its own
        ucred cred{};
        socklen_t len = sizeof cred;
        if (::getsockopt(c.fd(), SOL_SOCKET, SO_PEERCRED, &cred, &len) == 0) {
            who.pid = cred.pid;
            who.uid = cred.uid;
        }
        return who;
    }
    if (::getpeername(c.fd(), reinterpret_cast<sockaddr*>(&remote), &remote_len) != 0) return who;
    // The peer's own socket: its local address is our remote one and the other way round. Only a peer on this host
    // has one; for another host the address is all there is.
    const std::string peer_local = proc_net_address(remote), peer_remote = proc_net_address(local);
    std::ifstream in(local.ss_family == AF_INET6 ? "/proc/net/tcp6" : "/proc/net/tcp");
    std::string line;
    std::getline(in, line); // header
    while (std::getline(in, line)) {
        std::istringstream f(line);
        std::string sl, loc, rem, st, queues, timer, retr, uid, timeout, inode;
        f >> sl >> loc >> rem >> st >> queues >> timer >> retr >> uid >> timeout >> inode;
        if (loc != peer_local || rem != peer_remote) continue;
        who.uid = static_cast<uid_t>(std::strtoul(uid.c_str(), nullptr, 10));
        if (inode != "0") who.inode = inode;
        break;
    }
    return who;
}

// --- challenge ----------------------------------------------------------------------------------------------------

challenge::challenge(connection conn, peer_info who, const std::string* secret)
    : conn_(std::move(conn)), who_(std::move(who)), secret_(secret)
{
    std::string frames, p;
    append_hello(p);
    append_frame(frames, p);
    if (secret_) {
        adapter_nonce_ = random_nonce();
        p.clear();
        append_auth(p, adapter_nonce_);
        append_frame(frames, p);
    }
    try {
        conn_.send_encoded(frames); // a few hundred bytes: they fit in the socket's buffer, nothing waits
    } catch (const std::exception& e) {
        refuse(std::string("the challenge could not be sent to it (") + e.what() + ")");
    }
}

void challenge::refuse(std::string reason)
{
    if (state_ != state::waiting) return;
    state_ = state::refused;
    why_ = std::move(reason);
    who_.resolve();
    conn_.close();
}

challenge::state challenge::poll()
{
    try {
        while (state_ == state::waiting && conn_.poll_frame(rx_)) take(rx_);
    } catch (const connection_closed& e) {
        refuse(std::string("it closed the connection without answering the challenge (") + e.what() + ")");
    } catch (const std::exception& e) { // frame_error, grammar_error
        refuse("it does not speak FIP: " + printable(e.what()));
    }
    return state_;
}

challenge::state challenge::wait(std::chrono::milliseconds timeout)
{
    const auto deadline = clock::now() + timeout;
    while (poll() == state::waiting) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - clock::now());
        if (left.count() <= 0) {
            refuse("it did not answer the challenge within " + std::to_string(timeout.count()) + " ms");
            break;
        }
        pollfd p{conn_.fd(), POLLIN, 0};
        ::poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 100)));
    }
    return state_;
}

void challenge::take(const std::string& payload)
{
    switch (classify_reply(payload)) {
    case reply_kind::log:
        // A tool may log before it answers; kept until it has proved itself (an intruder's records are dropped).
        if (early_logs_.size() >= 64) refuse("it sent more than 64 log records without answering the challenge");
        else early_logs_.push_back(payload);
        return;
    case reply_kind::failure:
        answered_failure_ = true;
        refuse("it answered the challenge with an error: " + printable(read_failure(payload).message));
        return;
    case reply_kind::ack: break;
    }
    if (!got_hello_) {
        hello_ = read_hello_ack(payload);
        got_hello_ = true;
        if (hello_.version != protocol_version) {
            answered_failure_ = true;
            refuse("it speaks FIP version " + std::to_string(hello_.version) + ", this adapter version " +
                   std::to_string(protocol_version) + " (build the tool and the FMU from the same release)");
            return;
        }
        if (!secret_) state_ = state::admitted;
        return;
    }
    const auth_ack a = read_auth_ack(payload);
    if (!same_proof(a.tool_proof, tool_proof(*secret_, adapter_nonce_, a.tool_nonce))) {
        refuse("its answer to the challenge is wrong: it does not know the secret the adapter gave the tool it started");
        return;
    }
    tool_nonce_ = a.tool_nonce;
    state_ = state::admitted;
}

std::string challenge::prove_payload() const
{
    std::string p;
    if (secret_) append_prove(p, adapter_proof(*secret_, adapter_nonce_, tool_nonce_));
    return p;
}

// --- tool_gate ----------------------------------------------------------------------------------------------------

tool_gate::tool_gate(listener& lst, const std::string* secret, connection_options options, pid_t tool,
                     std::function<void(challenge&)> on_refused)
    : lst_(lst), secret_(secret), options_(options), tool_(tool), on_refused_(std::move(on_refused))
{
}

void tool_gate::refused(std::unique_ptr<challenge> c)
{
    if (on_refused_) on_refused_(*c);
}

std::unique_ptr<challenge> tool_gate::wait(std::chrono::milliseconds slice)
{
    const auto deadline = clock::now() + slice;
    for (;;) {
        while (auto c = lst_.try_accept(std::chrono::milliseconds(0), options_)) {
            peer_info who = identify_peer(*c);
            // Now, while the peer surely holds its socket: a refused one may exit before it could be named. The
            // tool's own connection costs one look at /proc/<tool>/fd, anyone else's a scan of /proc.
            who.resolve(tool_);
            waiting_.push_back(std::make_unique<challenge>(std::move(*c), std::move(who), secret_));
            if (waiting_.size() > max_waiting) {
                auto oldest = std::move(waiting_.front());
                waiting_.erase(waiting_.begin());
                oldest->refuse("more than " + std::to_string(max_waiting) +
                               " peers were connected at once without answering the challenge");
                refused(std::move(oldest));
            }
        }
        for (std::size_t k = 0; k < waiting_.size();) {
            const auto st = waiting_[k]->poll();
            if (st == challenge::state::waiting) {
                ++k;
                continue;
            }
            auto c = std::move(waiting_[k]);
            waiting_.erase(waiting_.begin() + static_cast<std::ptrdiff_t>(k));
            if (st == challenge::state::admitted) return c;
            refused(std::move(c));
        }
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - clock::now());
        if (left.count() <= 0) return nullptr;
        std::vector<pollfd> fds{{lst_.fd(), POLLIN, 0}};
        for (const auto& c : waiting_) fds.push_back({c->conn().fd(), POLLIN, 0});
        ::poll(fds.data(), fds.size(), static_cast<int>(left.count()));
    }
}

void tool_gate::refuse_waiting(const std::string& reason)
{
    auto rest = std::move(waiting_);
    waiting_.clear();
    for (auto& c : rest) {
        c->refuse(reason);
        refused(std::move(c));
    }
}

} // namespace adas::fip::adapter
