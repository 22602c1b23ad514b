#include "adas/live/live_server.h"

#include <arpa/inet.h>
#include <civetweb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstring>
#include <iostream>
#include <vector>

#include "adas/core/error.h"

namespace adas::live {

/// One WebSocket client: its own writer thread and a queue of depth 1 (the newest frame not yet written).
struct live_server::viewer {
    mg_connection* conn = nullptr;
    int fd = -1;      ///< its socket, for shutdown() (civetweb 1.15 has no call that interrupts a blocked write)
    std::string peer; ///< "127.0.0.1:54321", for log lines
    std::mutex m;
    std::condition_variable cv;
    std::shared_ptr<const std::string> next;
    bool closing = false; ///< civetweb closes it: the writer ends
    bool cut = false;     ///< its socket is shut down
    bool writing = false;
    std::chrono::steady_clock::time_point write_start;
    std::thread writer;
};

namespace {

/// Opens and closes a TCP connection to address:port (errors ignored).
void poke(const std::string& address, int port)
{
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd < 0) return;
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    if (::inet_pton(AF_INET, address == "0.0.0.0" ? "127.0.0.1" : address.c_str(), &a.sin_addr) == 1)
        (void)::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a);
    ::close(fd);
}

/// civetweb's global state, set up once per process (it is reference-counted inside civetweb).
struct library_guard {
    library_guard() { mg_init_library(0); }
    ~library_guard() { mg_exit_library(); }
};

int port_of(const sockaddr_storage& a)
{
    if (a.ss_family == AF_INET) return ntohs(reinterpret_cast<const sockaddr_in&>(a).sin_port);
    if (a.ss_family == AF_INET6) return ntohs(reinterpret_cast<const sockaddr_in6&>(a).sin6_port);
    return -1;
}

std::string address_of(const sockaddr_storage& a)
{
    char buf[INET6_ADDRSTRLEN] = "";
    if (a.ss_family == AF_INET) ::inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in&>(a).sin_addr, buf, sizeof buf);
    if (a.ss_family == AF_INET6) ::inet_ntop(AF_INET6, &reinterpret_cast<const sockaddr_in6&>(a).sin6_addr, buf, sizeof buf);
    return buf;
}

/// The descriptor of the server's socket whose local port is `local_port` and whose peer is remote:remote_port, or
/// -1. civetweb does not give it out; the process's open descriptors are few (a viewer looks once).
int find_socket(int local_port, const std::string& remote, int remote_port)
{
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator("/proc/self/fd", ec)) {
        const std::string name = entry.path().filename().string();
        int fd = -1;
        if (std::from_chars(name.data(), name.data() + name.size(), fd).ec != std::errc{}) continue;
        sockaddr_storage local{}, peer{};
        socklen_t ll = sizeof local, pl = sizeof peer;
        if (::getsockname(fd, reinterpret_cast<sockaddr*>(&local), &ll) != 0 ||
            ::getpeername(fd, reinterpret_cast<sockaddr*>(&peer), &pl) != 0)
            continue;
        if (port_of(local) == local_port && port_of(peer) == remote_port && address_of(peer) == remote) return fd;
    }
    return -1;
}

/// A header value for a log line: at most 80 characters, nothing unprintable.
std::string printable(const char* s)
{
    std::string out;
    for (; *s && out.size() < 80; ++s) out += std::isprint(static_cast<unsigned char>(*s)) ? *s : '?';
    return *s ? out + "..." : out;
}

/// civetweb's listening_ports syntax: an IPv6 address in brackets.
std::string listen_spec(const std::string& address, int port)
{
    const bool v6 = address.find(':') != std::string::npos && !address.starts_with('[');
    return (v6 ? "[" + address + "]" : address) + ":" + std::to_string(port);
}

constexpr unsigned max_logged_refusals = 20; // a page that keeps knocking must not flood the terminal

} // namespace

live_server::live_server(live_server_options options, message_handler on_message)
    : options_(std::move(options)), on_message_(std::move(on_message))
{
    static library_guard guard;
    if (!std::filesystem::is_directory(options_.assets))
        throw error("live view: assets directory " + options_.assets.string() +
                    " does not exist (build the target adas-cosim, which copies fmi_master/live/www there)");
    if (options_.threads <= options_.max_viewers)
        throw error("live view: " + std::to_string(options_.threads) + " server threads leave none for pages beside " +
                    std::to_string(options_.max_viewers) + " viewers (each viewer keeps a thread)");
    if (!options_.log)
        options_.log = [](const std::string& line) { std::cerr << "adas-cosim: live view: " << line << std::endl; };
    const std::string ports = listen_spec(options_.address, options_.port);
    const std::string threads = std::to_string(options_.threads);
    const std::string request_timeout = std::to_string(options_.request_timeout.count());
    // No document_root: with one, civetweb's mg_stop takes 2 s; on_request serves the assets itself.
    // static_file_max_age 0: a browser reloads an edited page instead of caching it for civetweb's default hour.
    // A connection keeps one of `threads` workers until its request is answered (keep-alive is off, civetweb's
    // default), at most request_timeout_ms when the request does not come; a viewer keeps its worker while open.
    const char* config[] = {"listening_ports",      ports.c_str(),
                            "num_threads",          threads.c_str(),
                            "request_timeout_ms",   request_timeout.c_str(),
                            "enable_keep_alive",    "no",
                            "websocket_timeout_ms", "3600000",
                            "static_file_max_age",  "0",
                            nullptr};
    mg_callbacks callbacks{};
    ctx_ = mg_start(&callbacks, this, config);
    if (!ctx_)
        throw error("live view: cannot listen on " + ports +
                    " (is the port taken? choose another with --live PORT, or --live 0 for any free port)");
    mg_server_port bound[4]{};
    if (mg_get_server_ports(ctx_, 4, bound) < 1) {
        mg_stop(ctx_);
        throw error("live view: civetweb reports no listening port for " + ports);
    }
    port_ = bound[0].port;
    hosts_ = allowed_hosts(options_.address, port_);
    mg_set_request_handler(ctx_, "/", &live_server::on_request, this);
    mg_set_websocket_handler(ctx_, options_.websocket_path.c_str(), &live_server::on_ws_connect,
                             &live_server::on_ws_ready, &live_server::on_ws_data, &live_server::on_ws_close, this);
    watchdog_ = std::thread([this] { watch_loop(); });
}

live_server::~live_server()
{
    {
        std::lock_guard lock(watch_mutex_);
        stopping_ = true;
    }
    watch_cv_.notify_all();
    if (watchdog_.joinable()) watchdog_.join();
    // Viewers end now rather than at civetweb's next 2 s poll (its SOCKET_TIMEOUT_QUANTUM): their sockets shut down,
    // reads and writes fail, and civetweb runs their close handlers.
    {
        std::lock_guard lock(clients_mutex_);
        for (auto& [conn, v] : clients_) {
            std::lock_guard vl(v->m);
            v->closing = true;
            if (!v->cut && v->fd >= 0) ::shutdown(v->fd, SHUT_RDWR);
            v->cut = true;
            v->cv.notify_all();
        }
    }
    // mg_stop closes every connection (their close handlers run) and joins civetweb's threads. Its listening thread
    // notices the stop only when poll() returns, which is after 2 s without a connection; connecting to ourselves
    // wakes it at once.
    std::atomic<bool> stopped{false};
    std::thread waker([this, &stopped] {
        while (!stopped.load()) {
            poke(options_.address, port_);
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
    });
    mg_stop(ctx_);
    stopped = true;
    waker.join();
    for (auto& [conn, v] : clients_) // none: every close handler has run
        if (v->writer.joinable()) v->writer.join();
}

std::string live_server::url() const
{
    const bool v6 = options_.address.find(':') != std::string::npos && !options_.address.starts_with('[');
    const std::string host = v6 ? "[" + options_.address + "]" : options_.address;
    return "http://" + host + ":" + std::to_string(port_) + "/" + (options_.token.empty() ? "" : "?token=" + options_.token);
}

void live_server::set_document(const std::string& path, std::string content_type, std::string body)
{
    std::lock_guard lock(docs_mutex_);
    docs_[path] = document{std::move(content_type), std::move(body)};
}

void live_server::publish(std::string frame)
{
    const auto shared = std::make_shared<const std::string>(std::move(frame));
    ++published_;
    std::lock_guard lock(clients_mutex_);
    for (auto& [conn, v] : clients_) {
        {
            std::lock_guard vl(v->m);
            if (v->closing || v->cut) continue;
            if (v->next) ++dropped_; // not yet taken by its writer: this viewer skips it
            v->next = shared;
        }
        v->cv.notify_one();
    }
}

void live_server::write_loop(viewer& v)
{
    for (;;) {
        std::shared_ptr<const std::string> frame;
        {
            std::unique_lock lock(v.m);
            v.cv.wait(lock, [&] { return v.closing || v.next; });
            if (v.closing) return;
            frame.swap(v.next);
            v.writing = true;
            v.write_start = std::chrono::steady_clock::now();
        }
        // Blocks only this viewer; the watchdog shuts its socket down when this takes longer than write_timeout.
        const int n = mg_websocket_write(v.conn, MG_WEBSOCKET_OPCODE_TEXT, frame->data(), frame->size());
        std::lock_guard lock(v.m);
        v.writing = false;
        if (n <= 0 || static_cast<std::size_t>(n) < frame->size()) {
            // Gone, or cut in the middle of a frame (the stream is broken): end it so civetweb closes it.
            if (!v.cut && !v.closing && v.fd >= 0) ::shutdown(v.fd, SHUT_RDWR);
            v.cut = true;
            return;
        }
        ++sent_;
    }
}

void live_server::watch_loop()
{
    const auto period = std::clamp(options_.write_timeout / 5, std::chrono::milliseconds(10), std::chrono::milliseconds(250));
    for (;;) {
        {
            std::unique_lock lock(watch_mutex_);
            if (watch_cv_.wait_for(lock, period, [this] { return stopping_; })) return;
        }
        const auto now = std::chrono::steady_clock::now();
        std::lock_guard lock(clients_mutex_);
        for (auto& [conn, v] : clients_) {
            std::lock_guard vl(v->m);
            if (v->writing && !v->cut && now - v->write_start > options_.write_timeout)
                cut(*v, "a frame took longer than " + std::to_string(options_.write_timeout.count()) +
                            " ms to write (the browser does not read)");
        }
    }
}

void live_server::cut(viewer& v, const std::string& why)
{
    v.cut = true;
    ++closed_;
    if (v.fd >= 0) ::shutdown(v.fd, SHUT_RDWR);
    else mg_disable_connection_keep_alive(v.conn); // its read loop ends at its next time-out
    report("closed viewer " + v.peer + ": " + why);
}

void live_server::report(const std::string& line)
{
    std::lock_guard lock(log_mutex_);
    options_.log(line);
}

std::string live_server::check(const mg_connection* conn, bool websocket, bool needs_token, int& status) const
{
    status = 403;
    const mg_request_info* ri = mg_get_request_info(conn);
    const char* host = mg_get_header(conn, "Host");
    if (!host) return "no Host header";
    if (!hosts_.host_ok(host))
        return "Host '" + printable(host) + "' is not this server (allowed: " + hosts_.describe() + ")";
    // Browsers send Origin with every WebSocket and every cross-site request; a client without one is no web page.
    if (const char* origin = mg_get_header(conn, "Origin"); origin && !hosts_.origin_ok(origin))
        return "Origin '" + printable(origin) + "' is not this server's page (allowed: http:// and " +
               hosts_.describe() + ")";
    if (!websocket && std::strcmp(ri->request_method, "GET") != 0 && std::strcmp(ri->request_method, "HEAD") != 0) {
        status = 405;
        return "method " + printable(ri->request_method) + " (the live view serves GET only)";
    }
    if (needs_token && !query_has_token(ri->query_string ? ri->query_string : "", options_.token))
        return "no valid token (open the URL adas-cosim printed, with its ?token=)";
    return "";
}

void live_server::refuse(mg_connection* conn, int status, const std::string& why, bool websocket)
{
    const mg_request_info* ri = mg_get_request_info(conn);
    const auto n = ++refused_;
    {
        std::lock_guard lock(log_mutex_);
        if (logged_ < max_logged_refusals)
            options_.log("refused " + printable(ri->request_method) + " " + printable(ri->local_uri ? ri->local_uri : "?") +
                         " from " + ri->remote_addr + ":" + std::to_string(ri->remote_port) + ": " + why);
        else if (logged_ == max_logged_refusals)
            options_.log(std::to_string(n) + " requests refused; further refusals are counted, not logged");
        ++logged_;
    }
    const std::string body = "live view: " + why + "\n";
    if (!websocket) {
        mg_send_http_error(conn, status, "%s", body.c_str());
        return;
    }
    // civetweb's response calls refuse a connection it already counts as a WebSocket: the answer is written here.
    const char* reason = status == 503 ? "Service Unavailable" : "Forbidden";
    const std::string head = "HTTP/1.1 " + std::to_string(status) + " " + reason +
                             "\r\nContent-Type: text/plain; charset=utf-8\r\nContent-Length: " +
                             std::to_string(body.size()) + "\r\nConnection: close\r\n\r\n";
    mg_write(conn, head.data(), head.size());
    mg_write(conn, body.data(), body.size());
}

int live_server::on_request(mg_connection* conn, void* self_ptr)
{
    auto* self = static_cast<live_server*>(self_ptr);
    const mg_request_info* info = mg_get_request_info(conn);
    std::string uri = info->local_uri ? info->local_uri : "/";
    bool is_document = false;
    {
        std::lock_guard lock(self->docs_mutex_);
        is_document = self->docs_.count(uri) > 0;
    }
    int status = 0;
    if (const auto why = self->check(conn, false, is_document, status); !why.empty()) {
        self->refuse(conn, status, why, false);
        return status;
    }
    {
        std::lock_guard lock(self->docs_mutex_);
        const auto it = self->docs_.find(uri);
        if (it != self->docs_.end()) {
            mg_send_http_ok(conn, it->second.content_type.c_str(), static_cast<long long>(it->second.body.size()));
            mg_write(conn, it->second.body.data(), it->second.body.size());
            return 200;
        }
    }
    // A file of the assets directory, by its plain name only (no sub-directories, no way out of it).
    if (uri == "/") uri = "/index.html";
    const std::string name = uri.substr(1);
    const auto file = self->options_.assets / name;
    if (name.empty() || name.find('/') != std::string::npos || name.starts_with(".") || !std::filesystem::is_regular_file(file)) {
        mg_send_http_error(conn, 404, "%s", "not found");
        return 404;
    }
    mg_send_file(conn, file.c_str());
    return 200;
}

int live_server::on_ws_connect(const mg_connection* conn, void* self_ptr)
{
    auto* self = static_cast<live_server*>(self_ptr);
    auto* writable = const_cast<mg_connection*>(conn); // civetweb passes it const, yet it is the open request
    int status = 0;
    if (const auto why = self->check(conn, true, true, status); !why.empty()) {
        self->refuse(writable, status, why, true);
        return 1; // no handshake
    }
    std::size_t viewers = 0;
    {
        std::lock_guard lock(self->clients_mutex_);
        viewers = self->clients_.size();
    }
    // Checked before the handshake, so viewers connecting at the same instant may pass it together.
    if (viewers >= self->options_.max_viewers) {
        self->refuse(writable, 503, std::to_string(viewers) + " viewers are connected, the most this server takes", true);
        return 1;
    }
    return 0;
}

void live_server::on_ws_ready(mg_connection* conn, void* self_ptr)
{
    auto* self = static_cast<live_server*>(self_ptr);
    const mg_request_info* ri = mg_get_request_info(conn);
    auto v = std::make_shared<viewer>();
    v->conn = conn;
    v->peer = std::string(ri->remote_addr) + ":" + std::to_string(ri->remote_port);
    v->fd = find_socket(self->port_, ri->remote_addr, ri->remote_port);
    v->writer = std::thread([self, raw = v.get()] { self->write_loop(*raw); });
    std::lock_guard lock(self->clients_mutex_);
    self->clients_[conn] = v;
    self->client_count_ = self->clients_.size();
}

int live_server::on_ws_data(mg_connection*, int bits, char* data, std::size_t len, void* self_ptr)
{
    auto* self = static_cast<live_server*>(self_ptr);
    const int opcode = bits & 0x0f;
    if (opcode == MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE) return 0;
    if (opcode == MG_WEBSOCKET_OPCODE_TEXT && self->on_message_) self->on_message_(std::string(data, len));
    return 1; // keep the connection open
}

void live_server::on_ws_close(const mg_connection* conn, void* self_ptr)
{
    auto* self = static_cast<live_server*>(self_ptr);
    std::shared_ptr<viewer> v;
    {
        std::lock_guard lock(self->clients_mutex_);
        const auto it = self->clients_.find(conn);
        if (it == self->clients_.end()) return;
        v = it->second;
    }
    {
        std::lock_guard lock(v->m);
        v->closing = true;
    }
    v->cv.notify_all();
    // A write in progress ends when it fails or the watchdog cuts it, so this wait is bounded by write_timeout; the
    // viewer stays listed until then, for the watchdog to see it. civetweb reuses `conn` after this returns.
    v->writer.join();
    std::lock_guard lock(self->clients_mutex_);
    self->clients_.erase(conn);
    self->client_count_ = self->clients_.size();
}

} // namespace adas::live
