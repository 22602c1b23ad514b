#pragma once
/// The live view's web server (civetweb): static assets from a directory, documents held in memory (the road map),
/// and one WebSocket end point that streams the newest frame to every browser and hands their messages back.
/// Only requests that name this server (Host, Origin; allowed_hosts.h) and carry the token, when there is one, are
/// served; connections, viewers and their time-outs are bounded (docs/live.md "Security").
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "adas/live/allowed_hosts.h"

struct mg_context;
struct mg_connection;

namespace adas::live {

/// Where and what the server serves.
struct live_server_options {
    std::string address = "127.0.0.1"; ///< loopback only by default
    int port = 8080;                    ///< 0: the system picks a free port (see live_server::port())
    std::filesystem::path assets;       ///< directory served at "/" (index.html, live.js, live.css)
    std::string websocket_path = "/ws"; ///< the frame stream
    std::string token;                  ///< non-empty: the WebSocket and the in-memory documents need ?token=<this>
    unsigned threads = 256;             ///< civetweb's workers: connections served at once (a viewer keeps one)
    unsigned max_viewers = 16;          ///< WebSocket clients at once; more are refused with 503
    /// A request's header must have arrived this long after the connection was taken up (civetweb's
    /// request_timeout_ms, also its limit for a write that makes no progress): idle and half-sent connections go.
    std::chrono::milliseconds request_timeout{3000};
    /// A viewer whose current frame takes longer than this to write (it does not read) is closed.
    std::chrono::milliseconds write_timeout{5000};
    /// Where refusals and closed viewers are reported (one line each, without a newline); default: stderr.
    std::function<void(const std::string&)> log;
};

/// An HTTP + WebSocket server on its own threads. publish() never blocks on a browser: every viewer has its own
/// writer thread and a queue of depth 1, so a slow viewer skips to the newest frame and never delays another, and a
/// viewer whose write stalls longer than write_timeout is closed.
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
    /// "http://127.0.0.1:<port>/", with "?token=<token>" when there is one.
    std::string url() const;
    /// Serves `body` at `path` (e.g. "/net.json") from memory; replaces an earlier document at that path.
    void set_document(const std::string& path, std::string content_type, std::string body);
    /// Queues a text frame for every connected browser; replaces a frame a browser has not been sent yet.
    void publish(std::string frame);
    /// Browsers connected to the WebSocket now (never waits for a writer).
    std::size_t clients() const { return client_count_.load(); }
    /// Frames handed to publish() so far; frames written to a browser and frames replaced in a browser's queue
    /// before it was written, both summed over the browsers (one browser: sent + dropped = published).
    std::uint64_t frames_published() const { return published_.load(); }
    std::uint64_t frames_sent() const { return sent_.load(); }
    std::uint64_t frames_dropped() const { return dropped_.load(); }
    /// Requests refused (Host, Origin, token, method, too many viewers) and viewers closed for not reading.
    std::uint64_t refused() const { return refused_.load(); }
    std::uint64_t viewers_closed() const { return closed_.load(); }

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
    struct viewer;
    /// "" when `conn` may be served, else why not (and the HTTP status to answer in `status`).
    std::string check(const mg_connection* conn, bool websocket, bool needs_token, int& status) const;
    void refuse(mg_connection* conn, int status, const std::string& why, bool websocket);
    void report(const std::string& line);
    void write_loop(viewer& v);
    void watch_loop();
    /// Shuts the viewer's socket down (its reads and writes fail at once, civetweb closes it); v.m held.
    void cut(viewer& v, const std::string& why);

    live_server_options options_;
    message_handler on_message_;
    mg_context* ctx_ = nullptr;
    int port_ = 0;

    mutable std::mutex docs_mutex_;
    std::map<std::string, document> docs_;

    allowed_hosts hosts_{"127.0.0.1", 0}; ///< set once the port is known, before the first request

    mutable std::mutex clients_mutex_; ///< never held during a write
    std::map<const mg_connection*, std::shared_ptr<viewer>> clients_;
    std::atomic<std::size_t> client_count_{0};

    std::mutex watch_mutex_;
    std::condition_variable watch_cv_;
    bool stopping_ = false;
    std::thread watchdog_; ///< closes viewers whose write stalls

    std::mutex log_mutex_;
    unsigned logged_ = 0;

    std::atomic<std::uint64_t> published_{0}, sent_{0}, dropped_{0}, refused_{0}, closed_{0};
};

} // namespace adas::live
