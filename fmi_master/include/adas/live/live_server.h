#pragma once
/// The live view's web server (civetweb): static assets from a directory, documents held in memory (the road map),
/// and one WebSocket end point that streams the newest frame to every browser and hands their messages back.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>

struct mg_context;
struct mg_connection;

namespace adas::live {

/// Where and what the server serves.
struct live_server_options {
    std::string address = "127.0.0.1"; ///< loopback only by default
    int port = 8080;                    ///< 0: the system picks a free port (see live_server::port())
    std::filesystem::path assets;       ///< directory served at "/" (index.html, live.js, live.css)
    std::string websocket_path = "/ws"; ///< the frame stream
};

/// An HTTP + WebSocket server on its own threads. publish() never blocks on a browser: a sender thread writes the
/// newest frame to every client, and frames published while it is still writing are dropped (only the last counts).
class live_server {
public:
    /// Called on a server thread for every text message a browser sends.
    using message_handler = std::function<void(const std::string&)>;

    /// Starts listening; throws adas::error when the port is taken or the assets directory is missing.
    live_server(live_server_options options, message_handler on_message);
    ~live_server();
    live_server(const live_server&) = delete;
    live_server& operator=(const live_server&) = delete;

    /// The port listened on (the chosen one when the options said 0).
    int port() const { return port_; }
    /// "http://127.0.0.1:<port>/".
    std::string url() const;
    /// Serves `body` at `path` (e.g. "/net.json") from memory; replaces an earlier document at that path.
    void set_document(const std::string& path, std::string content_type, std::string body);
    /// Queues a text frame for every connected browser; replaces a frame not yet sent.
    void publish(std::string frame);
    /// Browsers connected to the WebSocket now (never waits for the sender thread).
    std::size_t clients() const { return client_count_.load(); }
    /// Frames handed to publish() so far, frames written to at least one browser, frames replaced before sending.
    std::uint64_t frames_published() const { return published_.load(); }
    std::uint64_t frames_sent() const { return sent_.load(); }
    std::uint64_t frames_dropped() const { return dropped_.load(); }

private:
    struct document {
        std::string content_type;
        std::string body;
    };
    static int on_request(mg_connection* conn, void* self);
    static int on_ws_connect(const mg_connection* conn, void* self);
    static void on_ws_ready(mg_connection* conn, void* self);
    static int on_ws_data(mg_connection* conn, int bits, char* data, std::size_t len, void* self);
    static void on_ws_close(const mg_connection* conn, void* self);
    void send_loop();

    live_server_options options_;
    message_handler on_message_;
    mg_context* ctx_ = nullptr;
    int port_ = 0;

    mutable std::mutex docs_mutex_;
    std::map<std::string, document> docs_;

    mutable std::mutex clients_mutex_; ///< held while writing, so a closing connection waits for its write
    std::set<mg_connection*> clients_;
    std::atomic<std::size_t> client_count_{0};

    std::mutex frame_mutex_;
    std::condition_variable frame_cv_;
    std::string pending_;
    bool has_pending_ = false;
    bool stopping_ = false;
    std::thread sender_;

    std::atomic<std::uint64_t> published_{0}, sent_{0}, dropped_{0};
};

} // namespace adas::live
