// The live view without a browser: the civetweb server's HTTP documents and assets, its WebSocket frame stream and
// messages back, the controls' parsing, and live_view on a real execution (documented frame fields; a pause message
// holds the simulated time, resume and speed act). docs/live.md.
#include <gtest/gtest.h>

#include <civetweb.h>

#include <condition_variable>
#include <fstream>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "adas/core/error.h"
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

/// clock.time → gain (k = 2), 10 ms steps, stopping at 600 s: longer than any test, which ends it by cancelling.
std::filesystem::path clock_into_gain(const temp_dir& d)
{
    ssd_builder b;
    b.component("clock", "clock").component("gain", "gain", 1, {{"k", "2"}});
    b.connect("clock.time", "gain.u");
    b.stop = 600;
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

TEST(LiveView, FramesOfARunFollowTheDocumentAndAPauseHoldsSimulatedTime)
{
    temp_dir d;
    const auto sys = ssp::load_system_structure(clock_into_gain(d));
    master::execution ex(sys, {});
    live::live_control control;
    live::live_server server(options_for(d), [&](const std::string& m) { control.handle(m); });
    master::realtime_pacer pacer(1.0);
    std::atomic<bool> cancel{false};
    live::live_view_options vo;
    vo.frame_interval = 20ms;
    live::live_view view(ex, server, control, pacer, &cancel, vo);
    ws_client client(server.port());
    ASSERT_EQ(connected_clients(server), 1u);

    background_run runner(ex, view, pacer, cancel);
    std::size_t seen = 0;
    auto running = client.wait_for([](const nlohmann::json& j) { return j.value("state", "") == "running" && j.value("t", 0.0) > 0.1; }, &seen);
    ASSERT_FALSE(running.is_null());
    EXPECT_EQ(running["type"], "frame");
    EXPECT_EQ(running["system"], "test");
    EXPECT_DOUBLE_EQ(running["stop"].get<double>(), 600.0);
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
    const auto sys = ssp::load_system_structure(clock_into_gain(d));
    master::execution ex(sys, {});
    live::live_control control;
    live::live_server server(options_for(d), [&](const std::string& m) { control.handle(m); });
    master::realtime_pacer pacer(0.5);
    std::atomic<bool> cancel{false};
    live::live_view_options vo;
    vo.frame_interval = 20ms;
    live::live_view view(ex, server, control, pacer, &cancel, vo);
    ws_client client(server.port());
    ASSERT_EQ(connected_clients(server), 1u);
    background_run runner(ex, view, pacer, cancel);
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
