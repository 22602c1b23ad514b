// The live view without a browser: the civetweb server's HTTP documents and assets, its WebSocket frame stream and
// messages back, the controls' parsing, and live_view on a real execution (documented frame fields; a pause message
// holds the simulated time, resume and speed act). Its defences (docs/live.md "Security"): foreign Host and Origin
// headers and missing tokens refused, idle and half-sent connections and a viewer that never reads do not lock
// out a viewer (raw sockets on loopback, bounded in count and time). docs/live.md.
#include <gtest/gtest.h>

#include <civetweb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <condition_variable>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "adas/core/error.h"
#include "adas/live/allowed_hosts.h"
#include "adas/live/live_server.h"
#include "adas/live/live_view.h"
#include "adas/master/run.h"
#include "../support/test_system.h"

using namespace adas;
using adas::test::ssd_builder;
using adas::test::temp_dir;
using namespace std::chrono_literals;

namespace {

struct http_reply {
    int status = 0;
    std::string body;
};

/// GET over HTTP/1.0 with civetweb's client.
http_reply http_get(int port, const std::string& path)
{
    char err[256] = "";
    const std::string request = "GET " + path + " HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n";
    mg_connection* c = mg_download("127.0.0.1", port, 0, err, sizeof err, "%s", request.c_str());
    if (!c) throw error(std::string("GET failed: ") + err);
    http_reply r;
    r.status = mg_get_response_info(c)->status_code;
    char buf[4096];
    for (int n; (n = mg_read(c, buf, sizeof buf)) > 0;) r.body.append(buf, static_cast<std::size_t>(n));
    mg_close_connection(c);
    return r;
}

/// A WebSocket client that keeps every text message it receives.
class ws_client {
public:
    explicit ws_client(int port)
    {
        char err[256] = "";
        conn_ = mg_connect_websocket_client("127.0.0.1", port, 0, err, sizeof err, "/ws", nullptr, &ws_client::on_data,
                                            nullptr, this);
        if (!conn_) throw error(std::string("WebSocket connect failed: ") + err);
    }
    ~ws_client() { mg_close_connection(conn_); }
    void send(const std::string& text)
    {
        mg_websocket_client_write(conn_, MG_WEBSOCKET_OPCODE_TEXT, text.data(), text.size());
    }
    /// Waits (up to 20 s) for a message, after `after` messages, for which `pred` holds; returns it (or null).
    nlohmann::json wait_for(const std::function<bool(const nlohmann::json&)>& pred, std::size_t* after = nullptr)
    {
        std::unique_lock lock(m_);
        std::size_t i = after ? *after : 0;
        const auto deadline = std::chrono::steady_clock::now() + 20s;
        for (;;) {
            for (; i < messages_.size(); ++i) {
                auto j = nlohmann::json::parse(messages_[i], nullptr, false);
                if (pred(j)) {
                    if (after) *after = i + 1;
                    return j;
                }
            }
            if (cv_.wait_until(lock, deadline) == std::cv_status::timeout) return nullptr;
        }
    }
    std::size_t count()
    {
        std::lock_guard lock(m_);
        return messages_.size();
    }

private:
    static int on_data(mg_connection*, int bits, char* data, std::size_t len, void* self_ptr)
    {
        auto* self = static_cast<ws_client*>(self_ptr);
        if ((bits & 0x0f) == MG_WEBSOCKET_OPCODE_TEXT) {
            std::lock_guard lock(self->m_);
            self->messages_.emplace_back(data, len);
            self->cv_.notify_all();
        }
        return 1;
    }
    mg_connection* conn_ = nullptr;
    std::mutex m_;
    std::condition_variable cv_;
    std::vector<std::string> messages_;
};

/// Waits (up to 10 s) until the server counts a client: a client counts once its handshake is done, and frames
/// published before that reach nobody. Returns the count.
std::size_t connected_clients(const live::live_server& server)
{
    for (int i = 0; i < 2000 && server.clients() == 0; ++i) std::this_thread::sleep_for(5ms);
    return server.clients();
}

/// clock.time → gain (k = 2), 10 ms steps, stopping at 100000 s: longer than any test, which ends it by cancelling (unpaced, 10⁷ steps take seconds).
std::filesystem::path clock_into_gain(const temp_dir& d)
{
    ssd_builder b;
    b.component("clock", "clock").component("gain", "gain", 1, {{"k", "2"}});
    b.connect("clock.time", "gain.u");
    b.stop = 100000;
    b.base_step = "0.01";
    return b.write(d);
}

/// run_to_end on a thread of its own, observed by the live view and the pacer; join() gives what it threw ("" if
/// nothing). A test that ends early (a failed ASSERT) cancels the run and waits for it.
class background_run {
public:
    background_run(master::execution& ex, live::live_view& view, master::realtime_pacer& pacer,
                   std::atomic<bool>& cancel)
        : cancel_(cancel), thread_([this, &ex, &view, &pacer, &cancel] {
              master::observer* obs[] = {&view, &pacer};
              try {
                  master::run_to_end(ex, obs, &cancel);
              } catch (const std::exception& e) {
                  failure_ = e.what();
              }
          })
    {
    }
    ~background_run()
    {
        if (!thread_.joinable()) return;
        cancel_ = true;
        thread_.join();
    }
    std::string join()
    {
        thread_.join();
        return failure_;
    }

private:
    std::atomic<bool>& cancel_;
    std::string failure_; // before thread_: set up before the thread starts
    std::thread thread_;
};

live::live_server_options options_for(const temp_dir& d)
{
    std::ofstream(d.path() / "index.html") << "<html>live test page</html>";
    std::ofstream(d.path() / "live.js") << "// js";
    live::live_server_options o;
    o.port = 0;
    o.assets = d.path();
    return o;
}


/// A TCP connection to 127.0.0.1:port that the test drives byte by byte; closed on destruction.
class raw_socket {
public:
    explicit raw_socket(int port, int receive_buffer = 0)
    {
        fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
        if (fd_ < 0) throw error("socket() failed");
        // Before connect, so the window the server may fill is small too.
        if (receive_buffer > 0) ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof receive_buffer);
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_port = htons(static_cast<std::uint16_t>(port));
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        if (::connect(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
            ::close(fd_);
            throw error("connect to 127.0.0.1:" + std::to_string(port) + " failed");
        }
    }
    ~raw_socket() { ::close(fd_); }
    raw_socket(const raw_socket&) = delete;
    raw_socket& operator=(const raw_socket&) = delete;
    void send(const std::string& bytes)
    {
        (void)::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
    }
    /// Appends what arrives before `deadline` to `buf` until `done(buf)`; false on time-out, close or error.
    bool read_until(std::string& buf, std::chrono::steady_clock::time_point deadline,
                    const std::function<bool(const std::string&)>& done)
    {
        while (!done(buf)) {
            const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
            if (left.count() <= 0) return false;
            pollfd p{fd_, POLLIN, 0};
            if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
            char chunk[65536];
            const auto n = ::recv(fd_, chunk, sizeof chunk, 0);
            if (n <= 0) return false;
            buf.append(chunk, static_cast<std::size_t>(n));
        }
        return true;
    }
    /// Whether the server closes the connection (end of file or reset) before `deadline`; what it sent is skipped.
    bool closed_by_server_before(std::chrono::steady_clock::time_point deadline)
    {
        std::string ignored;
        for (;;) {
            const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
            if (left.count() <= 0) return false;
            pollfd p{fd_, POLLIN, 0};
            if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
            char chunk[65536];
            if (::recv(fd_, chunk, sizeof chunk, 0) <= 0) return true;
        }
    }

private:
    int fd_ = -1;
};

/// The status of an HTTP response head ("HTTP/1.1 403 Forbidden" → 403), 0 when there is none.
int status_of(const std::string& head)
{
    if (!head.starts_with("HTTP/1.") || head.size() < 12) return 0;
    return std::atoi(head.c_str() + 9);
}

bool has_head(const std::string& b) { return b.find("\r\n\r\n") != std::string::npos; }

/// One request with exactly the headers given (lines without CR LF); the response's status, 0 after 10 s.
int request_status(int port, const std::string& request_line, const std::vector<std::string>& headers)
{
    raw_socket s(port);
    std::string req = request_line + "\r\n";
    for (const auto& h : headers) req += h + "\r\n";
    s.send(req + "\r\n");
    std::string head;
    s.read_until(head, std::chrono::steady_clock::now() + 10s, has_head);
    return status_of(head);
}

std::string upgrade_request(const std::string& path, const std::vector<std::string>& headers)
{
    std::string req = "GET " + path + " HTTP/1.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                      "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n";
    for (const auto& h : headers) req += h + "\r\n";
    return req + "\r\n";
}

/// A WebSocket viewer on a raw socket: the handshake with the headers given, then it counts the server's (unmasked)
/// text frames when asked to read; one that is never asked never reads.
class raw_viewer {
public:
    raw_viewer(int port, const std::vector<std::string>& headers, const std::string& path = "/ws", int receive_buffer = 0)
        : sock_(port, receive_buffer)
    {
        sock_.send(upgrade_request(path, headers));
        sock_.read_until(buf_, std::chrono::steady_clock::now() + 10s, has_head);
        status_ = status_of(buf_);
        const auto end = buf_.find("\r\n\r\n");
        buf_ = end == std::string::npos ? "" : buf_.substr(end + 4);
    }
    int status() const { return status_; }
    /// Reads until `deadline`; returns the number of complete text frames received in that time.
    int count_frames_until(std::chrono::steady_clock::time_point deadline)
    {
        int frames = 0;
        for (;;) {
            std::size_t header = 0, length = 0;
            while (complete(header, length)) {
                if ((static_cast<unsigned char>(buf_[0]) & 0x0f) == MG_WEBSOCKET_OPCODE_TEXT) ++frames;
                buf_.erase(0, header + length);
            }
            if (!sock_.read_until(buf_, deadline, [&](const std::string&) { return complete(header, length); }))
                return frames;
        }
    }
    raw_socket& socket() { return sock_; }

private:
    /// Whether buf_ starts with a whole frame; its header and payload lengths.
    bool complete(std::size_t& header, std::size_t& length) const
    {
        if (buf_.size() < 2) return false;
        const auto b1 = static_cast<unsigned char>(buf_[1]) & 0x7f;
        header = b1 == 126 ? 4 : b1 == 127 ? 10 : 2;
        if (buf_.size() < header) return false;
        length = b1;
        if (b1 >= 126) {
            length = 0;
            for (std::size_t i = 2; i < header; ++i) length = (length << 8) | static_cast<unsigned char>(buf_[i]);
        }
        return buf_.size() >= header + length;
    }
    raw_socket sock_;
    std::string buf_;
    int status_ = 0;
};

/// Publishes a frame of `size` bytes every `period` on its own thread until destroyed.
class publisher {
public:
    publisher(live::live_server& server, std::size_t size, std::chrono::milliseconds period)
        : thread_([this, &server, size, period] {
              const std::string pad(size, 'x');
              for (int i = 1; !stop_.load(); ++i) {
                  server.publish(R"({"frame":)" + std::to_string(i) + R"(,"pad":")" + pad + "\"}");
                  std::this_thread::sleep_for(period);
              }
          })
    {
    }
    ~publisher()
    {
        stop_ = true;
        thread_.join();
    }

private:
    std::atomic<bool> stop_{false};
    std::thread thread_;
};

/// Log lines of a server, kept for the test to read.
struct log_capture {
    std::mutex m;
    std::vector<std::string> lines;
    std::function<void(const std::string&)> sink()
    {
        return [this](const std::string& line) {
            std::lock_guard lock(m);
            lines.push_back(line);
        };
    }
    bool has(const std::string& text)
    {
        std::lock_guard lock(m);
        for (const auto& l : lines)
            if (l.find(text) != std::string::npos) return true;
        return false;
    }
    std::string all()
    {
        std::lock_guard lock(m);
        std::string out;
        for (const auto& l : lines) out += l + "\n";
        return out;
    }
};
} // namespace

TEST(LiveServer, ServesAssetsAndInMemoryDocuments)
{
    temp_dir d;
    live::live_server server(options_for(d), nullptr);
    ASSERT_GT(server.port(), 0);
    EXPECT_EQ(server.url(), "http://127.0.0.1:" + std::to_string(server.port()) + "/");
    server.set_document("/net.json", "application/json", R"({"lanes":[1]})");

    auto page = http_get(server.port(), "/");
    EXPECT_EQ(page.status, 200);
    EXPECT_EQ(page.body, "<html>live test page</html>");
    EXPECT_EQ(http_get(server.port(), "/live.js").body, "// js");
    auto net = http_get(server.port(), "/net.json");
    EXPECT_EQ(net.status, 200);
    EXPECT_EQ(net.body, R"({"lanes":[1]})");
    EXPECT_EQ(http_get(server.port(), "/missing.css").status, 404);
}

TEST(LiveServer, PortInUseIsAnErrorThatSaysWhatToDo)
{
    temp_dir d;
    live::live_server first(options_for(d), nullptr);
    auto o = options_for(d);
    o.port = first.port();
    try {
        live::live_server second(o, nullptr);
        FAIL() << "a second server on port " << o.port << " started";
    } catch (const error& e) {
        EXPECT_NE(std::string(e.what()).find("--live 0"), std::string::npos) << e.what();
    }
}

TEST(LiveServer, MissingAssetsDirectoryIsAnError)
{
    temp_dir d;
    auto o = options_for(d);
    o.assets = d.path() / "nowhere";
    EXPECT_THROW(live::live_server(o, nullptr), error);
}

TEST(LiveServer, StreamsPublishedFramesAndHandsMessagesBack)
{
    temp_dir d;
    std::mutex m;
    std::vector<std::string> received;
    live::live_server server(options_for(d), [&](const std::string& msg) {
        std::lock_guard lock(m);
        received.push_back(msg);
    });
    ws_client client(server.port());
    ASSERT_EQ(connected_clients(server), 1u);
    server.publish(R"({"type":"frame","frame":1})");
    auto f = client.wait_for([](const nlohmann::json& j) { return j.value("frame", 0) == 1; });
    ASSERT_FALSE(f.is_null());
    EXPECT_EQ(f["type"], "frame");

    client.send(R"({"cmd":"pause"})");
    for (int i = 0; i < 2000; ++i) {
        std::lock_guard lock(m);
        if (!received.empty()) break;
        std::this_thread::sleep_for(1ms);
    }
    std::lock_guard lock(m);
    ASSERT_EQ(received.size(), 1u);
    EXPECT_EQ(received[0], R"({"cmd":"pause"})");
}

TEST(LiveServer, APublishBurstNeverBlocksAndTheLastFrameArrives)
{
    temp_dir d;
    live::live_server server(options_for(d), nullptr);
    ws_client client(server.port());
    ASSERT_EQ(connected_clients(server), 1u);
    const std::string big(100000, 'x');
    for (int i = 1; i <= 500; ++i) server.publish(R"({"frame":)" + std::to_string(i) + R"(,"pad":")" + big + "\"}");
    auto last = client.wait_for([](const nlohmann::json& j) { return j.value("frame", 0) == 500; });
    ASSERT_FALSE(last.is_null());
    EXPECT_EQ(server.frames_published(), 500u);
    // Every frame was either written or replaced by a newer one before the sender took it (the sender counts the
    // last one just after writing it).
    for (int i = 0; i < 2000 && server.frames_sent() + server.frames_dropped() < 500; ++i) std::this_thread::sleep_for(1ms);
    EXPECT_EQ(server.frames_sent() + server.frames_dropped(), 500u);
    EXPECT_LE(client.count(), 500u);
}

TEST(AllowedHosts, LoopbackNamesAndTheListenAddressWithThisPort)
{
    live::allowed_hosts h("127.0.0.1", 8080);
    for (const char* ok : {"127.0.0.1:8080", "localhost:8080", "LocalHost:8080", "[::1]:8080", "127.0.0.1", "localhost"})
        EXPECT_TRUE(h.host_ok(ok)) << ok;
    for (const char* bad : {"evil.example:8080", "evil.example", "127.0.0.1:8081", "localhost.evil.example:8080",
                            "127.0.0.2:8080", "10.0.0.1:8080", "", ":8080", "[::1", "localhost:80x", "localhost:"})
        EXPECT_FALSE(h.host_ok(bad)) << bad;
    EXPECT_TRUE(h.origin_ok("http://localhost:8080"));
    EXPECT_TRUE(h.origin_ok("http://127.0.0.1:8080"));
    EXPECT_TRUE(h.origin_ok("HTTP://[::1]:8080"));
    for (const char* bad : {"http://evil.example", "http://evil.example:8080", "http://localhost:3000", "http://localhost",
                            "null", "https://localhost:8080", "file://", "http://"})
        EXPECT_FALSE(h.origin_ok(bad)) << bad;
    EXPECT_EQ(h.describe(), "localhost, 127.0.0.1, [::1] with port 8080");

    live::allowed_hosts lan("192.168.1.5", 80); // the listen address counts; port 80 may be left out of an Origin
    EXPECT_TRUE(lan.host_ok("192.168.1.5"));
    EXPECT_TRUE(lan.origin_ok("http://192.168.1.5"));
    EXPECT_FALSE(lan.host_ok("192.168.1.6"));
    live::allowed_hosts any("0.0.0.0", 8080); // all interfaces: addresses typed by a user, never a foreign name
    EXPECT_TRUE(any.host_ok("192.168.1.5:8080"));
    EXPECT_TRUE(any.origin_ok("http://[fe80::1]:8080"));
    EXPECT_FALSE(any.host_ok("evil.example:8080"));
}

TEST(AllowedHosts, TokenInTheQueryString)
{
    EXPECT_TRUE(live::query_has_token("", ""));
    EXPECT_TRUE(live::query_has_token("token=abc", "abc"));
    EXPECT_TRUE(live::query_has_token("x=1&token=abc", "abc"));
    EXPECT_FALSE(live::query_has_token("", "abc"));
    EXPECT_FALSE(live::query_has_token("token=abd", "abc"));
    EXPECT_FALSE(live::query_has_token("token=abcd", "abc"));
    EXPECT_FALSE(live::query_has_token("mytoken=abc", "abc"));
}

TEST(LiveServer, RefusesAForeignOriginOrHostAndServesLoopbackNames)
{
    temp_dir d;
    log_capture log;
    std::atomic<int> messages{0};
    auto o = options_for(d);
    o.log = log.sink();
    live::live_server server(o, [&](const std::string&) { ++messages; });
    server.set_document("/net.json", "application/json", "{}");
    const int port = server.port();
    const std::string self = "127.0.0.1:" + std::to_string(port);

    // Another web page's WebSocket (a browser always names the page's origin): no handshake, so none of its
    // pause, speed or drive messages can arrive.
    raw_viewer evil(port, {"Host: " + self, "Origin: http://evil.example"});
    EXPECT_EQ(evil.status(), 403);
    EXPECT_EQ(server.clients(), 0u);
    EXPECT_EQ(raw_viewer(port, {"Host: " + self, "Origin: http://localhost:3000"}).status(), 403); // another local server
    EXPECT_EQ(raw_viewer(port, {"Host: " + self, "Origin: null"}).status(), 403);
    EXPECT_EQ(raw_viewer(port, {"Host: evil.example:" + std::to_string(port)}).status(), 403); // DNS rebinding
    EXPECT_TRUE(log.has("Origin 'http://evil.example'")) << log.all();
    EXPECT_TRUE(log.has("refused GET /ws from 127.0.0.1:")) << log.all();

    // The page's own WebSocket, by every loopback name, and a client that is no browser (no Origin).
    for (const std::string& name : {std::string("127.0.0.1"), std::string("localhost"), std::string("[::1]")}) {
        const std::string host = name + ":" + std::to_string(port);
        raw_viewer ok(port, {"Host: " + host, "Origin: http://" + host});
        EXPECT_EQ(ok.status(), 101) << name;
    }
    EXPECT_EQ(raw_viewer(port, {"Host: " + self}).status(), 101);
    ws_client page(port); // civetweb's client ("Host: 127.0.0.1", no Origin)
    page.send(R"({"cmd":"pause"})");
    for (int i = 0; i < 2000 && messages == 0; ++i) std::this_thread::sleep_for(1ms);
    EXPECT_EQ(messages, 1);

    // Plain requests: a foreign Host (DNS rebinding reads the data through its own name) and a foreign Origin.
    const std::string get = "GET /net.json HTTP/1.1";
    EXPECT_EQ(request_status(port, get, {"Host: evil.example:" + std::to_string(port)}), 403);
    EXPECT_EQ(request_status(port, get, {"Host: evil.example"}), 403);
    EXPECT_EQ(request_status(port, get, {"Host: 127.0.0.1:" + std::to_string(port + 1)}), 403);
    EXPECT_EQ(request_status(port, get, {}), 403); // no Host at all
    EXPECT_EQ(request_status(port, get, {"Host: " + self, "Origin: http://evil.example"}), 403);
    EXPECT_EQ(request_status(port, "POST / HTTP/1.1", {"Host: " + self, "Content-Length: 0"}), 405);
    EXPECT_EQ(request_status(port, get, {"Host: " + self}), 200);
    EXPECT_EQ(request_status(port, get, {"Host: localhost:" + std::to_string(port)}), 200);
    EXPECT_EQ(request_status(port, get, {"Host: [::1]:" + std::to_string(port)}), 200);
    EXPECT_EQ(request_status(port, "GET / HTTP/1.1", {"Host: " + self, "Origin: http://" + self}), 200);
    EXPECT_TRUE(log.has("Host 'evil.example:" + std::to_string(port) + "' is not this server")) << log.all();
    EXPECT_GE(server.refused(), 10u);
}

TEST(LiveServer, ATokenGuardsTheDataAndTheWebSocketButNotThePage)
{
    temp_dir d;
    log_capture log;
    auto o = options_for(d);
    o.token = "5ec4e7";
    o.log = log.sink();
    live::live_server server(o, nullptr);
    server.set_document("/net.json", "application/json", "{}");
    const int port = server.port();
    EXPECT_EQ(server.url(), "http://127.0.0.1:" + std::to_string(port) + "/?token=5ec4e7");
    const std::vector<std::string> host = {"Host: 127.0.0.1:" + std::to_string(port)};
    EXPECT_EQ(request_status(port, "GET /net.json HTTP/1.1", host), 403);
    EXPECT_EQ(request_status(port, "GET /net.json?token=5ec4e8 HTTP/1.1", host), 403);
    EXPECT_EQ(request_status(port, "GET /net.json?token=5ec4e7 HTTP/1.1", host), 200);
    EXPECT_EQ(request_status(port, "GET /?token=5ec4e7 HTTP/1.1", host), 200);
    EXPECT_EQ(request_status(port, "GET / HTTP/1.1", host), 200); // the page itself holds nothing of the run
    EXPECT_EQ(raw_viewer(port, host).status(), 403);
    EXPECT_EQ(raw_viewer(port, host, "/ws?token=5ec4e7").status(), 101);
    EXPECT_TRUE(log.has("no valid token")) << log.all();
    EXPECT_FALSE(log.has("5ec4e")) << log.all(); // the log never shows a token
}

TEST(LiveServer, IdleAndHalfSentConnectionsAndOpenViewersDoNotLockOutAViewer)
{
    temp_dir d;
    auto o = options_for(d);
    o.request_timeout = 6s; // the idle connections stay through the whole measurement
    o.log = [](const std::string&) {};
    live::live_server server(o, nullptr);
    const int port = server.port();
    const std::string host = "Host: 127.0.0.1:" + std::to_string(port);
    publisher frames(server, 200, 10ms);

    std::vector<std::unique_ptr<ws_client>> viewers; // open WebSockets that read
    for (int i = 0; i < 4; ++i) viewers.push_back(std::make_unique<ws_client>(port));
    std::vector<std::unique_ptr<raw_socket>> idle; // 100 that never send, 100 that send half a request
    for (int i = 0; i < 200; ++i) {
        idle.push_back(std::make_unique<raw_socket>(port));
        if (i % 2) idle.back()->send("GET / HTTP/1.1\r\n" + host + "\r\n");
    }
    std::this_thread::sleep_for(200ms); // the server takes them up

    const auto start = std::chrono::steady_clock::now();
    raw_viewer viewer(port, {host, "Origin: http://127.0.0.1:" + std::to_string(port)});
    ASSERT_EQ(viewer.status(), 101) << "a new viewer was not served beside 200 idle connections and 4 viewers";
    EXPECT_EQ(request_status(port, "GET /live.js HTTP/1.1", {host}), 200);
    const auto window_start = std::chrono::steady_clock::now();
    const int received = viewer.count_frames_until(window_start + 2s);
    const double fps = received / std::chrono::duration<double>(std::chrono::steady_clock::now() - window_start).count();
    std::cout << "viewer beside 200 idle connections: " << received << " frames in 2 s (" << fps << " frames/s), "
              << "served after " << std::chrono::duration<double>(window_start - start).count() << " s\n";
    // Published at up to 100 frames/s; a locked-out viewer gets none. Generous for a loaded machine.
    EXPECT_GE(received, 30);

    // The idle and half-sent ones are closed by the server once request_timeout has passed.
    EXPECT_TRUE(idle[0]->closed_by_server_before(std::chrono::steady_clock::now() + 20s)) << "never sent";
    EXPECT_TRUE(idle[1]->closed_by_server_before(std::chrono::steady_clock::now() + 20s)) << "half a request";
}

TEST(LiveServer, AViewerThatNeverReadsDoesNotStopAnotherAndIsClosed)
{
    temp_dir d;
    log_capture log;
    auto o = options_for(d);
    o.write_timeout = 1s;
    o.log = log.sink();
    live::live_server server(o, nullptr);
    const int port = server.port();
    const std::vector<std::string> host = {"Host: 127.0.0.1:" + std::to_string(port)};
    raw_viewer stuck(port, host, "/ws", 4096); // never reads; a small window fills at once
    ASSERT_EQ(stuck.status(), 101);
    raw_viewer reader(port, host);
    ASSERT_EQ(reader.status(), 101);
    // A viewer counts once its ready handler has run, just after the handshake's answer.
    for (int i = 0; i < 2000 && server.clients() < 2; ++i) std::this_thread::sleep_for(5ms);
    ASSERT_EQ(server.clients(), 2u);
    int received = 0;
    {
        publisher frames(server, 64 * 1024, 10ms); // up to 6.4 MB/s: the stuck viewer's buffers are full within a second
        received = reader.count_frames_until(std::chrono::steady_clock::now() + 4s);
    }
    std::cout << "viewer beside one that never reads: " << received << " frames in 4 s\n";
    // Up to 400 were published; with one writer for all, the reader got none once the stuck one's buffers were full.
    EXPECT_GE(received, 60);

    // The stuck viewer is closed after its write stalled for write_timeout; the reader stays and gets the next frame.
    for (int i = 0; i < 2000 && server.clients() > 1; ++i) std::this_thread::sleep_for(5ms);
    EXPECT_EQ(server.clients(), 1u);
    EXPECT_EQ(server.viewers_closed(), 1u);
    EXPECT_TRUE(log.has("does not read")) << log.all();
    EXPECT_TRUE(stuck.socket().closed_by_server_before(std::chrono::steady_clock::now() + 10s));
    server.publish(R"({"frame":0})");
    EXPECT_GE(reader.count_frames_until(std::chrono::steady_clock::now() + 1s), 1);
}

TEST(LiveServer, ViewersBeyondTheLimitAreRefusedUntilOneLeaves)
{
    temp_dir d;
    log_capture log;
    auto o = options_for(d);
    o.max_viewers = 2;
    o.log = log.sink();
    live::live_server server(o, nullptr);
    const int port = server.port();
    const std::vector<std::string> host = {"Host: 127.0.0.1:" + std::to_string(port)};
    auto first = std::make_unique<raw_viewer>(port, host);
    raw_viewer second(port, host);
    ASSERT_EQ(first->status(), 101);
    ASSERT_EQ(second.status(), 101);
    for (int i = 0; i < 2000 && server.clients() < 2; ++i) std::this_thread::sleep_for(5ms);
    EXPECT_EQ(raw_viewer(port, host).status(), 503);
    EXPECT_TRUE(log.has("2 viewers are connected")) << log.all();
    first.reset();
    for (int i = 0; i < 2000 && server.clients() > 1; ++i) std::this_thread::sleep_for(5ms);
    EXPECT_EQ(raw_viewer(port, host).status(), 101);
}

TEST(LiveControl, ParsesPauseResumeSpeedAndRejectsTheRest)
{
    live::live_control c;
    EXPECT_FALSE(c.paused());
    EXPECT_FALSE(c.take_speed());
    c.handle(R"({"cmd":"pause"})");
    EXPECT_TRUE(c.paused());
    c.handle(R"({"cmd":"resume"})");
    EXPECT_FALSE(c.paused());
    c.handle(R"({"cmd":"speed","value":2})");
    EXPECT_EQ(c.take_speed(), 2.0);
    EXPECT_FALSE(c.take_speed()); // once
    c.handle(R"({"cmd":"speed","value":0})");
    EXPECT_EQ(c.take_speed(), 0.0);
    EXPECT_EQ(c.rejected(), 0u);
    c.handle("not json");
    c.handle(R"({"cmd":"speed","value":-1})");
    c.handle(R"({"cmd":"fly"})");
    EXPECT_EQ(c.rejected(), 3u);
    EXPECT_FALSE(c.paused());
    EXPECT_FALSE(c.take_speed());
}

namespace {

/// clock_into_gain() under a live view with 20 ms frames, paced at `speed`, and one connected viewer.
struct clock_into_gain_live {
    clock_into_gain_live(const temp_dir& d, double speed)
        : sys(ssp::load_system_structure(clock_into_gain(d))), ex(sys, {}),
          server(options_for(d), [this](const std::string& m) { control.handle(m); }), pacer(speed),
          view(ex, server, control, pacer, &cancel, frames_every_20ms()), client(server.port())
    {
    }
    static live::live_view_options frames_every_20ms()
    {
        live::live_view_options vo;
        vo.frame_interval = 20ms;
        return vo;
    }
    ssp::system_structure sys;
    master::execution ex;
    live::live_control control;
    live::live_server server;
    master::realtime_pacer pacer;
    std::atomic<bool> cancel{false};
    live::live_view view;
    ws_client client;
};

} // namespace

TEST(LiveView, FramesOfARunFollowTheDocumentAndAPauseHoldsSimulatedTime)
{
    temp_dir d;
    clock_into_gain_live live(d, 1.0);
    ASSERT_EQ(connected_clients(live.server), 1u);
    auto& client = live.client;
    auto& cancel = live.cancel;

    background_run runner(live.ex, live.view, live.pacer, cancel);
    std::size_t seen = 0;
    auto running = client.wait_for([](const nlohmann::json& j) { return j.value("state", "") == "running" && j.value("t", 0.0) > 0.1; }, &seen);
    ASSERT_FALSE(running.is_null());
    EXPECT_EQ(running["type"], "frame");
    EXPECT_EQ(running["system"], "test");
    EXPECT_DOUBLE_EQ(running["stop"].get<double>(), 100000.0);
    EXPECT_DOUBLE_EQ(running["speed"].get<double>(), 1.0);
    EXPECT_GT(running["frame"].get<int>(), 1);
    EXPECT_GT(running["steps"].get<int>(), 0);
    ASSERT_TRUE(running["signals"].contains("gain.y"));
    EXPECT_NEAR(running["signals"]["gain.y"].get<double>(), 2 * running["signals"]["clock.time"].get<double>(), 0.05);
    EXPECT_FALSE(running.contains("vehicles")); // no traffic in this system

    client.send(R"({"cmd":"pause"})");
    auto paused = client.wait_for([](const nlohmann::json& j) { return j.value("state", "") == "paused"; }, &seen);
    ASSERT_FALSE(paused.is_null());
    for (int k = 0; k < 3; ++k) {
        auto later = client.wait_for([](const nlohmann::json& j) { return j.value("state", "") == "paused"; }, &seen);
        ASSERT_FALSE(later.is_null());
        EXPECT_EQ(later["t"], paused["t"]);
        EXPECT_EQ(later["steps"], paused["steps"]);
        EXPECT_EQ(later["signals"]["clock.time"], paused["signals"]["clock.time"]);
    }

    client.send(R"({"cmd":"speed","value":0})");
    client.send(R"({"cmd":"resume"})");
    const double t_paused = paused["t"].get<double>();
    auto resumed = client.wait_for([&](const nlohmann::json& j) {
        return j.value("state", "") == "running" && j.value("t", 0.0) > t_paused && j.value("speed", 1.0) == 0.0;
    }, &seen);
    ASSERT_FALSE(resumed.is_null());

    cancel = true;
    const std::string failure = runner.join();
    EXPECT_NE(failure.find("interrupted"), std::string::npos) << failure;
    auto last = client.wait_for([](const nlohmann::json& j) { return j.value("state", "") == "failed"; }, &seen);
    ASSERT_FALSE(last.is_null());
    EXPECT_NE(last.value("error", "").find("interrupted"), std::string::npos);
}

TEST(LiveView, TheRealTimeFactorIsWallPerSimulatedTimeAsInTheSummary)
{
    // Paced at half real time, a simulated second takes at least two wall seconds: the frame's rtf is about 2
    // (wall / simulated, as summary.json and the progress bar have it), not its inverse 0.5.
    temp_dir d;
    clock_into_gain_live live(d, 0.5);
    ASSERT_EQ(connected_clients(live.server), 1u);
    auto& client = live.client;
    auto& cancel = live.cancel;
    background_run runner(live.ex, live.view, live.pacer, cancel);
    std::size_t seen = 0;
    auto frame = client.wait_for([](const nlohmann::json& j) { return j.value("state", "") == "running" && j.value("t", 0.0) > 0.4; }, &seen);
    ASSERT_FALSE(frame.is_null());
    EXPECT_GT(frame["rtf"].get<double>(), 1.2) << frame.dump();
    cancel = true;
    runner.join();
}

TEST(LiveView, StartedPausedItHoldsTimeZeroAndSamplesUnrecordedVariables)
{
    temp_dir d;
    ssd_builder b;
    b.component("clock", "clock").component("gain", "gain", 1, {{"k", "3"}});
    b.connect("clock.time", "gain.u");
    b.stop = 0.5;
    b.base_step = "0.01";
    const auto sys = ssp::load_system_structure(b.write(d));
    master::execution ex(sys, {});
    live::live_control control;
    live::live_server server(options_for(d), [&](const std::string& m) { control.handle(m); });
    master::realtime_pacer pacer(0.0); // unpaced once resumed
    std::atomic<bool> cancel{false};
    live::live_view_options vo;
    vo.frame_interval = 20ms;
    vo.local_signals = {"gain.k", "gain.no_such_variable"}; // a parameter: not recorded; unknown names are skipped
    live::live_view view(ex, server, control, pacer, &cancel, vo);
    for (const auto& p : ex.probes()) EXPECT_NE(p.name, "gain.k"); // not a results.csv column
    control.handle(R"({"cmd":"pause"})"); // --live-paused
    ws_client client(server.port());
    ASSERT_EQ(connected_clients(server), 1u);

    background_run runner(ex, view, pacer, cancel);
    std::size_t seen = 0;
    for (int k = 0; k < 3; ++k) {
        auto held = client.wait_for([](const nlohmann::json& j) { return j.value("state", "") == "paused"; }, &seen);
        ASSERT_FALSE(held.is_null());
        EXPECT_EQ(held["t"].get<double>(), 0.0); // not one step taken
        EXPECT_EQ(held["steps"].get<int>(), 0);
        EXPECT_EQ(held["signals"]["gain.k"].get<double>(), 3.0);
        EXPECT_FALSE(held["signals"].contains("gain.no_such_variable"));
    }
    client.send(R"({"cmd":"resume"})");
    auto done = client.wait_for([](const nlohmann::json& j) { return j.value("state", "") == "finished"; }, &seen);
    ASSERT_FALSE(done.is_null());
    EXPECT_DOUBLE_EQ(done["t"].get<double>(), 0.5);
    EXPECT_EQ(done["signals"]["gain.k"].get<double>(), 3.0);
    EXPECT_EQ(runner.join(), "");
}

TEST(LiveControl, KeepsTheNewestDriveCommandWithTheFieldsItHad)
{
    live::live_control c;
    EXPECT_FALSE(c.take_drive());
    c.handle(R"({"cmd":"drive","throttle":0.2,"steer":-0.1})");
    c.handle(R"({"cmd":"drive","throttle":0.7,"brake":0,"lka_mode":2,"gear":3})");
    const auto d = c.take_drive();
    ASSERT_TRUE(d);
    EXPECT_EQ(d->throttle, 0.7);
    EXPECT_EQ(d->brake, 0.0);
    EXPECT_FALSE(d->steer); // the newest command had no steer
    EXPECT_EQ(d->lka_mode, 2.0);
    EXPECT_FALSE(d->lane_select);
    EXPECT_EQ(d->gear, 3.0);
    EXPECT_FALSE(c.take_drive()); // once
    EXPECT_EQ(c.rejected(), 0u);
}
