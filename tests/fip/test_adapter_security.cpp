// FIP over TCP stays on the loopback interface unless the user names another address (docs/failure.md
// "Security"): the adapter of a TCP tool FMU listens on 127.0.0.1, a tool started with --fip-listen tcp:PORT
// listens on 127.0.0.1, and only an explicit address (tcp:0.0.0.0:PORT) opens it to other hosts. The sockets are
// read from /proc (/proc/<pid>/fd and /proc/net/tcp, tcp6), not from what the code says about itself.
#include <arpa/inet.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "adapter_support.h"
#include "adas/core/error.h"
#include "support/test_system.h"

using namespace adas;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

/// A TCP socket of a process as /proc/net/tcp{,6} shows it.
struct tcp_socket {
    std::string local;  ///< address as text, e.g. "127.0.0.1" or "::1"
    unsigned port = 0;
    bool listening = false;
};

/// The inodes of the sockets process `pid` holds open.
std::set<std::string> socket_inodes(pid_t pid)
{
    std::set<std::string> out;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec)) {
        const std::string target = fs::read_symlink(e.path(), ec).string();
        if (!ec && target.rfind("socket:[", 0) == 0) out.insert(target.substr(8, target.size() - 9));
    }
    return out;
}

/// Decodes /proc/net/tcp's "0100007F:1F90" (the address in the kernel's byte order, printed as host words).
tcp_socket decode(const std::string& field, bool v6)
{
    tcp_socket s;
    const auto colon = field.find(':');
    s.port = static_cast<unsigned>(std::stoul(field.substr(colon + 1), nullptr, 16));
    char text[INET6_ADDRSTRLEN] = "?";
    if (!v6) {
        in_addr a{};
        a.s_addr = static_cast<std::uint32_t>(std::stoul(field.substr(0, 8), nullptr, 16));
        ::inet_ntop(AF_INET, &a, text, sizeof text);
    } else {
        in6_addr a{};
        for (int w = 0; w < 4; ++w) {
            const auto word = static_cast<std::uint32_t>(std::stoul(field.substr(8 * w, 8), nullptr, 16));
            std::memcpy(reinterpret_cast<char*>(&a) + 4 * w, &word, 4);
        }
        ::inet_ntop(AF_INET6, &a, text, sizeof text);
    }
    s.local = text;
    return s;
}

/// Every TCP socket process `pid` holds.
std::vector<tcp_socket> tcp_sockets_of(pid_t pid)
{
    const auto inodes = socket_inodes(pid);
    std::vector<tcp_socket> out;
    for (const bool v6 : {false, true}) {
        std::ifstream in(std::string("/proc/") + std::to_string(pid) + (v6 ? "/net/tcp6" : "/net/tcp"));
        std::string line;
        std::getline(in, line); // header
        while (std::getline(in, line)) {
            std::istringstream f(line);
            std::string sl, local, remote, state, queues, timer, retr, uid, timeout, inode;
            f >> sl >> local >> remote >> state >> queues >> timer >> retr >> uid >> timeout >> inode;
            if (!inodes.count(inode)) continue;
            tcp_socket s = decode(local, v6);
            s.listening = state == "0A";
            out.push_back(s);
        }
    }
    return out;
}

bool loopback(const std::string& address) { return address.rfind("127.", 0) == 0 || address == "::1"; }

/// Starts fip-test-tool with `args`, reads its "listening on" line, returns the pid (and that line).
pid_t start_listening_tool(const std::vector<std::string>& args, std::string& line)
{
    int out[2];
    if (::pipe(out) != 0) return -1;
    const pid_t pid = ::fork();
    if (pid == 0) {
        ::dup2(out[1], 1);
        ::close(out[0]);
        const std::string exe = std::string(ADAS_TEST_BIN_DIR) + "/fip-test-tool";
        std::vector<char*> argv{const_cast<char*>(exe.c_str())};
        for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        ::execv(exe.c_str(), argv.data());
        ::_exit(127);
    }
    ::close(out[1]);
    char c;
    while (::read(out[0], &c, 1) == 1 && c != '\n') line += c;
    ::close(out[0]);
    return pid;
}

void stop(pid_t pid)
{
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
}

} // namespace

TEST(Loopback, AdapterOfATcpToolListensOnLoopbackOnly)
{
    // A tool that never connects (sleep) keeps the adapter listening for the start-up time-out: meanwhile its
    // listening socket is looked up in /proc.
    test::temp_dir dir;
    const auto fmu = test::fmu_variant("echo_tcp", dir.path(), [](nlohmann::json& j) {
        j["launch"]["command"] = {"sleep", "60"};
    });
    test::scoped_env timeout("FIP_CONNECT_TIMEOUT", "2");
    std::thread instantiate([&] {
        EXPECT_THROW(fmi::fmu_instance(fmi::fmu_package::open(fmu), "listener"), error);
    });
    std::vector<tcp_socket> listening;
    EXPECT_TRUE(test::eventually([&] {
        listening.clear();
        for (const auto& s : tcp_sockets_of(::getpid()))
            if (s.listening) listening.push_back(s);
        return !listening.empty();
    }, 3s)) << "the adapter never listened on TCP";
    for (const auto& s : listening) EXPECT_TRUE(loopback(s.local)) << s.local << ":" << s.port;
    instantiate.join();
}

TEST(Loopback, AdapterAndToolTalkOverLoopback)
{
    fmi::fmu_instance e(test::open_fmu("echo_tcp"), "tcp");
    const auto kids = test::children_of();
    ASSERT_EQ(kids.size(), 1u);
    std::size_t seen = 0;
    for (const pid_t pid : {::getpid(), kids.front().pid})
        for (const auto& s : tcp_sockets_of(pid)) {
            ++seen;
            EXPECT_TRUE(loopback(s.local)) << "pid " << pid << ": " << s.local << ":" << s.port;
        }
    EXPECT_GE(seen, 2u) << "both ends of the FIP connection";
}

TEST(Loopback, ToolListensOnLoopbackUnlessAnAddressIsNamed)
{
    {
        std::string line;
        const pid_t tool = start_listening_tool({"--fip-listen", "tcp:0", "--fip-accept-timeout", "5000"}, line);
        ASSERT_GT(tool, 0);
        EXPECT_NE(line.find("listening on tcp:127.0.0.1:"), std::string::npos) << line;
        const auto sockets = tcp_sockets_of(tool);
        ASSERT_EQ(sockets.size(), 1u);
        EXPECT_TRUE(sockets[0].listening);
        EXPECT_EQ(sockets[0].local, "127.0.0.1");
        stop(tool);
    }
    {
        // The user names every interface: then, and only then, the tool is reachable from other hosts.
        std::string line;
        const pid_t tool = start_listening_tool({"--fip-listen", "tcp:0.0.0.0:0", "--fip-accept-timeout", "5000"}, line);
        ASSERT_GT(tool, 0);
        EXPECT_NE(line.find("listening on tcp:0.0.0.0:"), std::string::npos) << line;
        const auto sockets = tcp_sockets_of(tool);
        ASSERT_EQ(sockets.size(), 1u);
        EXPECT_EQ(sockets[0].local, "0.0.0.0");
        stop(tool);
    }
}
