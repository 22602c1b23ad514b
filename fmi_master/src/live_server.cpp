#include "adas/live/live_server.h"

#include <arpa/inet.h>
#include <civetweb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>
#include <vector>

#include "adas/core/error.h"

namespace adas::live {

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

} // namespace

live_server::live_server(live_server_options options, message_handler on_message)
    : options_(std::move(options)), on_message_(std::move(on_message))
{
    static library_guard guard;
    if (!std::filesystem::is_directory(options_.assets))
        throw error("live view: assets directory " + options_.assets.string() +
                    " does not exist (build the target adas-cosim, which copies fmi_master/live/www there)");
    const std::string ports = options_.address + ":" + std::to_string(options_.port);
    // No document_root: with one, civetweb's mg_stop takes 2 s; on_request serves the assets itself.
    // static_file_max_age 0: a browser reloads an edited page instead of caching it for civetweb's default hour.
    const char* config[] = {"listening_ports",      ports.c_str(),
                            "num_threads",          "4",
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
    mg_set_request_handler(ctx_, "/", &live_server::on_request, this);
    mg_set_websocket_handler(ctx_, options_.websocket_path.c_str(), &live_server::on_ws_connect,
                             &live_server::on_ws_ready, &live_server::on_ws_data, &live_server::on_ws_close, this);
    sender_ = std::thread([this] { send_loop(); });
}

live_server::~live_server()
{
    {
        std::lock_guard lock(frame_mutex_);
        stopping_ = true;
    }
    frame_cv_.notify_all();
    if (sender_.joinable()) sender_.join();
    // mg_stop closes every connection (their close handlers run) and joins civetweb's threads. Its listening thread
    // notices the stop only when poll() returns, which is after 2 s without a connection (civetweb's compiled-in
    // SOCKET_TIMEOUT_QUANTUM); connecting to ourselves wakes it at once.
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
}

std::string live_server::url() const
{
    return "http://" + options_.address + ":" + std::to_string(port_) + "/";
}

void live_server::set_document(const std::string& path, std::string content_type, std::string body)
{
    std::lock_guard lock(docs_mutex_);
    docs_[path] = document{std::move(content_type), std::move(body)};
}

void live_server::publish(std::string frame)
{
    {
        std::lock_guard lock(frame_mutex_);
        if (has_pending_) ++dropped_;
        pending_ = std::move(frame);
        has_pending_ = true;
    }
    ++published_;
    frame_cv_.notify_one();
}

void live_server::send_loop()
{
    std::string frame;
    for (;;) {
        {
            std::unique_lock lock(frame_mutex_);
            frame_cv_.wait(lock, [this] { return has_pending_ || stopping_; });
            if (stopping_) return;
            frame.swap(pending_);
            has_pending_ = false;
        }
        // A slow browser delays only this thread; the co-simulation keeps publishing and older frames are dropped.
        std::lock_guard lock(clients_mutex_);
        bool any = false;
        for (auto* c : clients_)
            any |= mg_websocket_write(c, MG_WEBSOCKET_OPCODE_TEXT, frame.data(), frame.size()) > 0;
        if (any) ++sent_;
    }
}

int live_server::on_request(mg_connection* conn, void* self_ptr)
{
    auto* self = static_cast<live_server*>(self_ptr);
    const mg_request_info* info = mg_get_request_info(conn);
    std::string uri = info->local_uri ? info->local_uri : "/";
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

int live_server::on_ws_connect(const mg_connection*, void*)
{
    return 0; // accept
}

void live_server::on_ws_ready(mg_connection* conn, void* self_ptr)
{
    auto* self = static_cast<live_server*>(self_ptr);
    std::lock_guard lock(self->clients_mutex_);
    self->clients_.insert(conn);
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
    std::lock_guard lock(self->clients_mutex_);
    self->clients_.erase(const_cast<mg_connection*>(conn));
    self->client_count_ = self->clients_.size();
}

} // namespace adas::live
