// FIP transports over Unix sockets and TCP: split and batched frames, time-outs, EOF, bad frames, connect retry,
// and a quick round-trip measurement with and without spinning (printed, not asserted).
#include <gtest/gtest.h>

#include <sched.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

#include "adas/fip/transport.h"

using namespace adas::fip;
using namespace std::chrono_literals;
using steady = std::chrono::steady_clock;

namespace {

std::string temp_socket_path()
{
    static std::atomic<int> n{0};
    return "/tmp/fip-test-" + std::to_string(::getpid()) + "-" + std::to_string(n++) + ".sock";
}

std::string error_text(const std::function<void()>& f)
{
    try {
        f();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "(no error)";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

/// A connected pair over a real listener of the given kind.
struct test_link {
    listener l;
    connection client, server;
};

test_link open_link(endpoint_kind kind, connection_options options = {})
{
    test_link k;
    k.l = listener(kind == endpoint_kind::unix_socket ? endpoint::unix_socket(temp_socket_path())
                                                       : endpoint::tcp("127.0.0.1", 0));
    k.client = connect(k.l.local_endpoint(), 2000ms, options);
    k.server = k.l.accept(2000ms, options);
    return k;
}

class FipTransport : public ::testing::TestWithParam<endpoint_kind> {};

} // namespace

TEST(FipEndpoint, Parse)
{
    const endpoint u = endpoint::parse("unix:/tmp/a.sock");
    EXPECT_EQ(u.kind, endpoint_kind::unix_socket);
    EXPECT_EQ(u.path, "/tmp/a.sock");
    const endpoint t = endpoint::parse("tcp:sim-host:5000");
    EXPECT_EQ(t.kind, endpoint_kind::tcp);
    EXPECT_EQ(t.host, "sim-host");
    EXPECT_EQ(t.port, 5000);
    const endpoint p = endpoint::parse("tcp:5001");
    EXPECT_EQ(p.host, "127.0.0.1") << "a bare port means loopback";
    EXPECT_EQ(p.port, 5001);
    const endpoint v6 = endpoint::parse("tcp:[::1]:80");
    EXPECT_EQ(v6.host, "::1");
    EXPECT_EQ(v6.to_string(), "tcp:[::1]:80");
    for (const char* s : {"unix:/tmp/a.sock", "tcp:127.0.0.1:5000", "tcp:[::1]:80"})
        EXPECT_EQ(endpoint::parse(s).to_string(), s);
    for (const char* bad : {"foo", "/tmp/a.sock", "unix:", "tcp:", "tcp:host:99999", "tcp:host:", "tcp::5",
                            "tcp:[::1]5"}) {
        const std::string e = error_text([&] { endpoint::parse(bad); });
        EXPECT_TRUE(contains(e, "invalid FIP endpoint '" + std::string(bad) + "'")) << e;
        EXPECT_TRUE(contains(e, "use unix:/path/to/socket, tcp:host:port or tcp:port")) << e;
    }
}

TEST_P(FipTransport, FramesBothWays)
{
    test_link k = open_link(GetParam());
    k.client.send_frame("chello1");
    EXPECT_EQ(k.server.receive_frame(1000ms), "chello1");
    k.server.send_frame("ahello1,x");
    EXPECT_EQ(k.client.receive_frame(1000ms), "ahello1,x");
    // A large frame with every byte value crosses many reads.
    std::string big(3 * 1024 * 1024 + 7, '\0');
    for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<char>(i * 131 + 7);
    std::thread sender([&] { k.client.send_frame(big); });
    EXPECT_EQ(k.server.receive_frame(5000ms), big);
    sender.join();
}

TEST_P(FipTransport, FrameSplitAcrossReads)
{
    test_link k = open_link(GetParam());
    const std::string frame = encode_frame("cstep0.002;r0=1.5,1=-2");
    std::thread trickle([&] {
        for (char c : frame) {
            k.client.send_raw(std::string(1, c));
            std::this_thread::sleep_for(200us);
        }
    });
    EXPECT_EQ(k.server.receive_frame(2000ms), "cstep0.002;r0=1.5,1=-2");
    trickle.join();
}

TEST_P(FipTransport, SeveralFramesInOneRead)
{
    test_link k = open_link(GetParam());
    std::string batch;
    for (int i = 0; i < 100; ++i) append_frame(batch, "l0 info: message " + std::to_string(i));
    append_frame(batch, "astep");
    k.client.send_encoded(batch);
    std::string payload;
    // Wait until the first arrives; the rest must then come from the buffer, without touching the socket.
    k.server.receive_frame(payload, 1000ms);
    EXPECT_EQ(payload, "l0 info: message 0");
    ASSERT_TRUE(k.server.has_buffered_frame());
    for (int i = 1; i < 100; ++i) {
        k.server.receive_frame(payload, 0ms);
        ASSERT_EQ(payload, "l0 info: message " + std::to_string(i));
    }
    k.server.receive_frame(payload, 1000ms);
    EXPECT_EQ(payload, "astep");
}

TEST_P(FipTransport, ReceiveTimeOutKeepsTheConnectionUsable)
{
    test_link k = open_link(GetParam());
    const auto t0 = steady::now();
    const std::string e = error_text([&] { k.server.receive_frame(50ms); });
    const auto waited = steady::now() - t0;
    EXPECT_TRUE(contains(e, "no FIP frame from")) << e;
    EXPECT_TRUE(contains(e, "within 50 ms")) << e;
    EXPECT_GE(waited, 50ms);
    EXPECT_LT(waited, 1000ms);

    // A truncated frame: the decoder waits, then the time-out fires and says the frame is incomplete.
    const std::string frame = encode_frame("cget;r0,1");
    k.client.send_raw(frame.substr(0, 5));
    const std::string partial = error_text([&] { k.server.receive_frame(50ms); });
    EXPECT_TRUE(contains(partial, "a frame is incomplete: 5 bytes of it received")) << partial;
    EXPECT_THROW(k.server.receive_frame(50ms), timeout_error);
    k.client.send_raw(frame.substr(5));
    EXPECT_EQ(k.server.receive_frame(1000ms), "cget;r0,1");
}

TEST_P(FipTransport, PeerClosed)
{
    {
        test_link k = open_link(GetParam());
        k.client.send_frame("afree");
        k.client.close();
        EXPECT_EQ(k.server.receive_frame(1000ms), "afree") << "frames sent before the close still arrive";
        const std::string e = error_text([&] { k.server.receive_frame(1000ms); });
        EXPECT_TRUE(contains(e, "closed the FIP connection")) << e;
        EXPECT_FALSE(k.server.is_open());
        EXPECT_THROW(k.server.receive_frame(10ms), connection_closed);
    }
    {
        test_link k = open_link(GetParam());
        k.client.send_raw("$cst");
        k.client.close();
        const std::string e = error_text([&] { k.server.receive_frame(1000ms); });
        EXPECT_TRUE(contains(e, "closed the FIP connection in the middle of a frame (4 bytes of it received)")) << e;
    }
    {
        // Sending to a closed peer is an error, never a SIGPIPE.
        test_link k = open_link(GetParam());
        k.client.close();
        EXPECT_THROW(
            {
                for (int i = 0; i < 1000; ++i) k.server.send_frame(std::string(1000, 'x'));
            },
            connection_closed);
    }
}

TEST_P(FipTransport, BadFrameClosesTheConnection)
{
    test_link k = open_link(GetParam());
    k.client.send_raw("$cstep1#51");
    std::string e;
    try {
        k.server.receive_frame(1000ms);
    } catch (const frame_error& x) {
        e = x.what();
    }
    EXPECT_TRUE(contains(e, "bad FIP frame from")) << e;
    EXPECT_TRUE(contains(e, "bad checksum: expected 50")) << e;
    EXPECT_TRUE(contains(e, "the connection is closed")) << e;
    EXPECT_FALSE(k.server.is_open());
}

TEST_P(FipTransport, PollFrameNeverBlocks)
{
    test_link k = open_link(GetParam());
    std::string p;
    EXPECT_FALSE(k.server.poll_frame(p));
    k.client.send_frame("astep;r0=1");
    const auto deadline = steady::now() + 2s;
    bool got = false;
    while (!got && steady::now() < deadline) got = k.server.poll_frame(p);
    ASSERT_TRUE(got);
    EXPECT_EQ(p, "astep;r0=1");
    EXPECT_FALSE(k.server.poll_frame(p));
}

TEST_P(FipTransport, SpinningReceive)
{
    test_link k = open_link(GetParam(), connection_options{500us});
    std::thread echo([&] {
        std::string p;
        for (int i = 0; i < 200; ++i) {
            k.server.receive_frame(p, 2000ms);
            k.server.send_frame(p);
        }
    });
    for (int i = 0; i < 200; ++i) {
        k.client.send_frame("cstep0.002;r0=" + std::to_string(i));
        ASSERT_EQ(k.client.receive_frame(2000ms), "cstep0.002;r0=" + std::to_string(i));
    }
    echo.join();
    // A spinning receive still times out correctly when nothing comes.
    EXPECT_THROW(k.client.receive_frame(20ms), timeout_error);
}

INSTANTIATE_TEST_SUITE_P(UnixAndTcp, FipTransport,
                         ::testing::Values(endpoint_kind::unix_socket, endpoint_kind::tcp),
                         [](const auto& info) { return info.param == endpoint_kind::tcp ? "tcp" : "unix"; });

TEST(FipConnect, RetriesUntilTheListenerAppears)
{
    for (const bool tcp : {false, true}) {
        endpoint where = endpoint::unix_socket(temp_socket_path());
        if (tcp) {
            listener probe(endpoint::tcp("127.0.0.1", 0)); // find a free port, then free it again
            where = probe.local_endpoint();
        }
        std::optional<connection> client;
        std::thread t([&] { client = connect(where, 3000ms); });
        std::this_thread::sleep_for(100ms);
        listener l(where);
        connection server = l.accept(3000ms);
        t.join();
        ASSERT_TRUE(client && client->is_open());
        client->send_frame("chello1");
        EXPECT_EQ(server.receive_frame(1000ms), "chello1");
    }
}

TEST(FipConnect, TimeOut)
{
    const std::string path = temp_socket_path();
    auto t0 = steady::now();
    std::string e = error_text([&] { connect(endpoint::unix_socket(path), 100ms); });
    EXPECT_GE(steady::now() - t0, 100ms);
    EXPECT_LT(steady::now() - t0, 1000ms);
    EXPECT_TRUE(contains(e, "cannot connect to unix:" + path + " within 100 ms")) << e;
    EXPECT_TRUE(contains(e, "No such file or directory")) << e;

    std::uint16_t port = 0;
    {
        listener probe(endpoint::tcp("127.0.0.1", 0));
        port = probe.local_endpoint().port;
    }
    t0 = steady::now();
    e = error_text([&] { connect(endpoint::tcp("127.0.0.1", port), 100ms); });
    EXPECT_GE(steady::now() - t0, 100ms);
    EXPECT_TRUE(contains(e, "within 100 ms")) << e;
    EXPECT_TRUE(contains(e, "Connection refused")) << e;

    EXPECT_THROW(connect(endpoint::tcp("no-such-host.invalid", 1), 100ms), adas::error);
    e = error_text([&] { connect(endpoint::unix_socket("/tmp/" + std::string(200, 'x')), 100ms); });
    EXPECT_TRUE(contains(e, "at most 107")) << e;
}

TEST(FipListener, AcceptTimeOutAndSocketFiles)
{
    const std::string path = temp_socket_path();
    {
        listener l(endpoint::unix_socket(path));
        EXPECT_EQ(::access(path.c_str(), F_OK), 0);
        const std::string e = error_text([&] { l.accept(30ms); });
        EXPECT_TRUE(contains(e, "no connection on unix:" + path + " within 30 ms")) << e;
        EXPECT_FALSE(l.try_accept(10ms).has_value());
        // A second listener on a live path is refused.
        const std::string busy = error_text([&] { listener second(endpoint::unix_socket(path)); });
        EXPECT_TRUE(contains(busy, "another process is listening there")) << busy;
    }
    EXPECT_NE(::access(path.c_str(), F_OK), 0) << "the listener removes its socket file";

    // A stale socket file (a crashed run's) is replaced.
    {
        const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
        sockaddr_un a{};
        a.sun_family = AF_UNIX;
        std::snprintf(a.sun_path, sizeof a.sun_path, "%s", path.c_str());
        ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
        ::close(fd);
    }
    ASSERT_EQ(::access(path.c_str(), F_OK), 0);
    EXPECT_NO_THROW(listener l(endpoint::unix_socket(path)));

    const std::string e = error_text([] { listener l(endpoint::unix_socket("/nonexistent-dir/x.sock")); });
    EXPECT_TRUE(contains(e, "cannot listen on unix:/nonexistent-dir/x.sock")) << e;

    listener tcp(endpoint::tcp("127.0.0.1", 0));
    EXPECT_NE(tcp.local_endpoint().port, 0) << "port 0 is replaced by the real port";
    const std::string in_use = error_text([&] { listener again(tcp.local_endpoint()); });
    EXPECT_TRUE(contains(in_use, "Address already in use")) << in_use;
}

TEST(FipConnectionPair, InProcess)
{
    auto [a, b] = connection_pair();
    a.send_frame("x");
    EXPECT_EQ(b.receive_frame(100ms), "x");
}

// Round trip between two processes over a Unix socket: payload "cstep..." out, "astep..." back. The numbers go to
// the test log (DESIGN §8: blocking wake-ups on the other core cost tens of µs, spinning hand-offs far less).
TEST(FipRoundTrip, MeasureUnixSocketWithAndWithoutSpinning)
{
#if defined(ADAS_SANITIZE_ADDRESS) || defined(ADAS_SANITIZE_THREAD)
    // A measurement with pinned, spinning processes: a sanitizer's slowdown on a loaded host can stall a frame past
    // the 2 s receive time-out. The code paths are checked by the FipTransport tests (docs/sanitizers.md).
    GTEST_SKIP() << "a timing measurement; not run in sanitizer builds";
#endif
    struct config {
        const char* name;
        microseconds adapter_spin, tool_spin;
    };
    const config configs[] = {{"no spin", 0us, 0us}, {"adapter spins 200us", 200us, 0us},
                              {"both spin 200us", 200us, 200us}};
    cpu_set_t original;
    ASSERT_EQ(::sched_getaffinity(0, sizeof original, &original), 0);
    const bool two_cpus = CPU_ISSET(0, &original) && CPU_ISSET(1, &original);
    for (const bool same_core : {false, true})
    for (const config& cfg : configs) {
        if (!two_cpus && !same_core) continue;
        // Pin the two processes to one core or to two: wake-up costs differ by an order of magnitude (DESIGN §8).
        cpu_set_t mine;
        CPU_ZERO(&mine);
        CPU_SET(0, &mine);
        ::sched_setaffinity(0, sizeof mine, &mine);
        listener l(endpoint::unix_socket(temp_socket_path()));
        const endpoint where = l.local_endpoint();
        const pid_t child = ::fork();
        ASSERT_GE(child, 0);
        if (child == 0) {
            // The "tool": echo every frame until EOF.
            cpu_set_t theirs;
            CPU_ZERO(&theirs);
            CPU_SET(same_core ? 0 : 1, &theirs);
            ::sched_setaffinity(0, sizeof theirs, &theirs);
            try {
                connection c = connect(where, 2000ms, connection_options{cfg.tool_spin});
                std::string p;
                for (;;) {
                    c.receive_frame(p, 5000ms);
                    p[0] = 'a';
                    c.send_frame(p);
                }
            } catch (...) {
            }
            ::_exit(0);
        }
        connection c = l.accept(2000ms, connection_options{cfg.adapter_spin});
        const int rounds = 2000;
        std::vector<double> us;
        us.reserve(rounds);
        std::string p;
        for (int i = 0; i < rounds + 100; ++i) {
            const auto t0 = steady::now();
            c.send_frame("cstep0.002;r0=1.5,1=2.5");
            c.receive_frame(p, 2000ms);
            if (i >= 100) us.push_back(std::chrono::duration<double, std::micro>(steady::now() - t0).count());
        }
        c.close();
        int st = 0;
        ::waitpid(child, &st, 0);
        std::sort(us.begin(), us.end());
        ::sched_setaffinity(0, sizeof original, &original);
        std::printf("[ round trip ] unix socket, %-10s %-20s median %7.1f us, p90 %7.1f us, p99 %7.1f us\n",
                    same_core ? "same core" : "two cores", cfg.name, us[us.size() / 2], us[us.size() * 9 / 10],
                    us[us.size() * 99 / 100]);
        EXPECT_EQ(p, "astep0.002;r0=1.5,1=2.5");
    }
}
