// FIP over TCP stays on the loopback interface unless the user names another address (docs/failure.md
// "Security"): the adapter of a TCP tool FMU listens on 127.0.0.1, a tool started with --fip-listen tcp:PORT
// listens on 127.0.0.1, and only an explicit address (tcp:0.0.0.0:PORT) opens it to other hosts. The sockets are
// read from /proc (/proc/<pid>/fd and /proc/net/tcp, tcp6), not from what the code says about itself.
#include <arpa/inet.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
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
#include "adas/fip/auth.h"
#include "adas/fip/protocol.h"
#include "adas/fip/transport.h"
#include "tool_gate.h"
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

// --- Start-up authentication (issue 21, finding 3) ------------------------------------------------------------------
// A local process that reaches the adapter's listening socket before the real tool must not become the tool: each
// peer has to answer a challenge with the launch's secret, which only the launched tool has (docs/fip.md).

namespace {


struct race_result {
    std::vector<double> positions;
    std::string error;      ///< what the run threw, if it failed
    pid_t impostor = 0;
    int impostor_exit = -1; ///< fip-impostor: 0 it was instantiated (hijack), 3 refused
    std::string log;        ///< everything the FMU logged
};

/// Runs a copy of FMU `name` (mass over TCP or a Unix socket) whose tool starts only once fip-impostor, speaking
/// `mode`, has connected to the adapter and read its first frame: the impostor always wins the race. It finds the
/// port as an attacker does, in /proc/net/tcp (the test process's listening socket); a Unix socket's path from the
/// adapter's log.
race_result race_impostor(const std::string& name, const std::string& mode)
{
    test::temp_dir dir;
    const fs::path marker = dir.path() / "impostor-connected";
    const auto fmu = test::fmu_variant(name, dir.path(), [&](nlohmann::json& j) {
        nlohmann::json cmd = {"/bin/sh", "-c",
                              "while [ ! -e \"$FIP_TEST_MARKER\" ]; do sleep 0.01; done; exec \"$0\" \"$@\""};
        for (const auto& a : j["launch"]["command"]) cmd.push_back(a);
        j["launch"]["command"] = cmd;
        j["launch"]["env"]["FIP_TEST_MARKER"] = marker.string();
    });
    test::scoped_env timeout("FIP_CONNECT_TIMEOUT", "5");
    race_result r;
    test::log_capture log;
    std::thread run([&] {
        fmi::instance_options o;
        o.logging_on = true;
        o.sink = log.sink();
        try {
            r.positions = test::mass_run(fmi::fmu_package::open(fmu), o, 200);
        } catch (const std::exception& e) {
            r.error = e.what();
        }
    });
    std::string where;
    EXPECT_TRUE(test::eventually([&] {
        if (name.find("tcp") != std::string::npos) {
            for (const auto& s : tcp_sockets_of(::getpid()))
                if (s.listening) where = "tcp:127.0.0.1:" + std::to_string(s.port);
        } else {
            const std::string started = log.find("started tool pid");
            if (const auto at = started.find("unix:"); at != std::string::npos)
                where = started.substr(at, started.find_first_of(" \n", at) - at);
        }
        return !where.empty();
    }, 5s)) << "the adapter's endpoint was not found";
    if (!where.empty()) {
        r.impostor = ::fork();
        if (r.impostor == 0) {
            const std::string exe = std::string(ADAS_TEST_BIN_DIR) + "/fip-impostor";
            ::execl(exe.c_str(), exe.c_str(), where.c_str(), marker.c_str(), mode.c_str(), static_cast<char*>(nullptr));
            ::_exit(127);
        }
    }
    run.join();
    if (r.impostor > 0) {
        // It exits when the adapter closes its connection; a hijacking one after cfree.
        if (!test::eventually([&] { return !test::alive(r.impostor); }, 10s)) ::kill(r.impostor, SIGKILL);
        int st = 0;
        ::waitpid(r.impostor, &st, 0);
        r.impostor_exit = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    }
    r.log = log.all();
    return r;
}

std::vector<double> native_positions()
{
    return test::mass_run(test::open_fmu("mass_native"), {}, 200);
}

void expect_refused_and_correct(const race_result& r)
{
    EXPECT_EQ(r.error, "") << r.log;
    EXPECT_EQ(r.positions, native_positions()) << "the results come from the real tool" << "\n" << r.log;
    EXPECT_EQ(r.impostor_exit, 3) << "fip-impostor: 0 = the adapter took it for the tool, 3 = refused\n" << r.log;
    EXPECT_NE(r.log.find("refused"), std::string::npos) << r.log;
    EXPECT_NE(r.log.find("pid " + std::to_string(r.impostor)), std::string::npos)
        << "the intruder is named by its pid\n" << r.log;
}

} // namespace

TEST(Impostor, SpeakingFipOverTcpWithoutTheSecretIsRefusedAndTheToolsResultsAreUsed)
{
    expect_refused_and_correct(race_impostor("mass_tcp", "fip"));
}

TEST(Impostor, SpeakingGarbageOverTcpDoesNotFailTheRun)
{
    expect_refused_and_correct(race_impostor("mass_tcp", "garbage"));
}

TEST(Impostor, SilentOnTcpDoesNotKeepTheToolOut)
{
    expect_refused_and_correct(race_impostor("mass_tcp", "silent"));
}

TEST(Impostor, SpeakingFipOnTheUnixSocketWithoutTheSecretIsRefused)
{
    expect_refused_and_correct(race_impostor("mass", "fip"));
}

TEST(Impostor, AToolOfFipVersion1IsReportedAtOnceNotTakenForAnIntruder)
{
    // The refused peer is the launched process itself: no reason to wait for the start-up time-out.
    test::temp_dir dir;
    const auto fmu = test::fmu_variant("mass", dir.path(), [&](nlohmann::json& j) {
        j["launch"]["command"] = {std::string(ADAS_TEST_BIN_DIR) + "/fip-impostor", "${FIP_ENDPOINT}",
                                  (dir.path() / "marker").string(), "v1"};
    });
    test::scoped_env timeout("FIP_CONNECT_TIMEOUT", "60");
    try {
        fmi::fmu_instance m(fmi::fmu_package::open(fmu), "old");
        ADD_FAILURE() << "a version-1 tool was coupled";
    } catch (const error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("cannot authenticate to the adapter"), std::string::npos) << m;
        EXPECT_NE(m.find("the adapter speaks FIP version 2, this tool version 1"), std::string::npos) << m;
        EXPECT_EQ(m.find("did not connect"), std::string::npos) << "not the time-out: " << m;
    }
}

// --- The adapter's side of the challenge, alone -------------------------------------------------------------------

namespace {

const std::string launch_secret = "0f1e2d3c4b5a69788796a5b4c3d2e1f00f1e2d3c4b5a69788796a5b4c3d2e1f0";

/// The adapter end under test and the peer's end, after the peer has read `chello2` and the adapter's nonce.
struct challenged_peer {
    fip::connection peer;
    std::unique_ptr<fip::adapter::challenge> ch;
    fip::nonce adapter_nonce{};

    explicit challenged_peer(const std::string* secret = &launch_secret)
    {
        auto [adapter_end, peer_end] = fip::connection_pair();
        peer = std::move(peer_end);
        ch = std::make_unique<fip::adapter::challenge>(std::move(adapter_end), fip::adapter::peer_info{}, secret);
        EXPECT_EQ(peer.receive_frame(1000ms), "chello2");
        if (!secret) return;
        const std::string auth = peer.receive_frame(1000ms);
        fip::cursor c(auth);
        c.expect("cauth");
        adapter_nonce = fip::read_auth(c);
    }
    /// Sends `aauth` with a fresh tool nonce and the proof made with `secret`; returns the tool nonce.
    fip::nonce answer(const std::string& secret)
    {
        const fip::nonce mine = fip::random_nonce();
        std::string a;
        fip::append_auth_ack(a, {mine, fip::tool_proof(secret, adapter_nonce, mine)});
        peer.send_frame(a);
        return mine;
    }
};

} // namespace

TEST(Challenge, AdmitsThePeerThatProvesTheSecretAndProvesItselfInTurn)
{
    challenged_peer p;
    EXPECT_EQ(p.ch->poll(), fip::adapter::challenge::state::waiting);
    p.peer.send_frame("l1 logFip: a record before the answer");
    p.peer.send_frame("ahello2,mass");
    const fip::nonce tool_nonce = p.answer(launch_secret);
    ASSERT_EQ(p.ch->wait(2000ms), fip::adapter::challenge::state::admitted) << p.ch->why();
    EXPECT_EQ(p.ch->hello().tool_name, "mass");
    EXPECT_EQ(p.ch->early_logs(), std::vector<std::string>{"l1 logFip: a record before the answer"});
    const std::string prove = p.ch->prove_payload();
    fip::cursor c(prove);
    c.expect("cprove");
    EXPECT_TRUE(fip::same_proof(fip::read_prove(c), fip::adapter_proof(launch_secret, p.adapter_nonce, tool_nonce)));
}

TEST(Challenge, RefusesAWrongAnswerAndClosesTheConnection)
{
    challenged_peer p;
    p.peer.send_frame("ahello2,mass");
    p.answer("a guessed secret, not the launch's one");
    EXPECT_EQ(p.ch->wait(2000ms), fip::adapter::challenge::state::refused);
    EXPECT_NE(p.ch->why().find("its answer to the challenge is wrong"), std::string::npos) << p.ch->why();
    EXPECT_FALSE(p.ch->answered_failure()) << "an intruder, not a tool that cannot authenticate";
    EXPECT_THROW(p.peer.receive_frame(1000ms), fip::connection_closed) << "nothing more for a refused peer";
}

TEST(Challenge, RefusesAReplayedAnswer)
{
    // An answer recorded from another connection proves nothing: this one's nonce is new.
    challenged_peer first, second;
    first.peer.send_frame("ahello2,mass");
    const fip::nonce nt = first.answer(launch_secret);
    ASSERT_EQ(first.ch->wait(2000ms), fip::adapter::challenge::state::admitted);
    std::string replay;
    fip::append_auth_ack(replay, {nt, fip::tool_proof(launch_secret, first.adapter_nonce, nt)});
    second.peer.send_frame("ahello2,mass");
    second.peer.send_frame(replay);
    EXPECT_EQ(second.ch->wait(2000ms), fip::adapter::challenge::state::refused);
}

TEST(Challenge, RefusesGarbageAnOldVersionAndAFailure)
{
    {
        challenged_peer p;
        p.peer.send_raw("GET / HTTP/1.1\r\n\r\n");
        EXPECT_EQ(p.ch->wait(2000ms), fip::adapter::challenge::state::refused);
        EXPECT_NE(p.ch->why().find("it does not speak FIP"), std::string::npos) << p.ch->why();
    }
    {
        challenged_peer p;
        p.peer.send_frame("ahello1,mass");
        EXPECT_EQ(p.ch->wait(2000ms), fip::adapter::challenge::state::refused);
        EXPECT_NE(p.ch->why().find("it speaks FIP version 1, this adapter version 2"), std::string::npos) << p.ch->why();
        EXPECT_TRUE(p.ch->answered_failure());
    }
    {
        challenged_peer p;
        p.peer.send_frame("e4 tool 'mass': the adapter speaks FIP version 2, this tool version 1");
        EXPECT_EQ(p.ch->wait(2000ms), fip::adapter::challenge::state::refused);
        EXPECT_TRUE(p.ch->answered_failure());
    }
    {
        challenged_peer p;
        p.peer.close();
        EXPECT_EQ(p.ch->wait(2000ms), fip::adapter::challenge::state::refused);
        EXPECT_NE(p.ch->why().find("closed the connection"), std::string::npos) << p.ch->why();
    }
}

TEST(Challenge, WithoutASecretOnlyTheVersionIsChecked)
{
    challenged_peer p(nullptr);
    p.peer.send_frame("ahello2,mass");
    EXPECT_EQ(p.ch->wait(2000ms), fip::adapter::challenge::state::admitted);
    EXPECT_EQ(p.ch->prove_payload(), "");
}

TEST(Challenge, NamesThePeerByPidAndUid)
{
    {
        auto [a, b] = fip::connection_pair();
        auto who = fip::adapter::identify_peer(a);
        EXPECT_EQ(who.pid, ::getpid()) << "SO_PEERCRED";
        EXPECT_EQ(who.uid, ::getuid());
    }
    {
        // TCP: the peer's socket is found in /proc/net/tcp (uid) and in /proc/<pid>/fd (pid).
        fip::listener l(fip::endpoint::tcp("127.0.0.1", 0));
        fip::connection client = fip::connect(l.local_endpoint(), 2000ms);
        fip::connection server = l.accept(2000ms);
        auto who = fip::adapter::identify_peer(server);
        EXPECT_EQ(who.uid, ::getuid());
        const std::string text = who.describe();
        EXPECT_NE(text.find("pid " + std::to_string(::getpid()) + ", uid " + std::to_string(::getuid())),
                  std::string::npos) << text;
        EXPECT_TRUE(text.starts_with("tcp:127.0.0.1:")) << text;
    }
}

// --- Connect mode: a tool started by hand, a secret file on both sides ----------------------------------------------

namespace {

fs::path secret_file(const fs::path& dir, const std::string& name, const std::string& content)
{
    const fs::path f = dir / name;
    std::ofstream(f) << content << "\n";
    ::chmod(f.c_str(), 0600);
    return f;
}

/// A copy of echo_tcp that connects to `where` instead of starting its tool.
fs::path connecting_echo(const fs::path& dir, const std::string& where)
{
    return test::fmu_variant("echo_tcp", dir, [&](nlohmann::json& j) {
        j.erase("launch");
        j["connect"] = where;
    });
}

std::string listening_endpoint(const std::string& line)
{
    const auto at = line.find("tcp:");
    return at == std::string::npos ? std::string() : line.substr(at);
}

/// One step of echo through `fmu`: y = gain · u = 2.5.
double echo_once(const fs::path& fmu)
{
    fmi::fmu_instance e(fmi::fmu_package::open(fmu), "remote");
    e.setup_experiment(sim_time{}, std::nullopt);
    e.enter_initialization_mode();
    e.exit_initialization_mode();
    const fmi2ValueReference u[] = {test::vr_of(e, "u")}, y[] = {test::vr_of(e, "y")};
    const fmi2Real in[] = {2.5};
    e.set_real(u, in);
    e.do_step(sim_time{}, 10ms);
    fmi2Real out[1];
    e.get_real(y, out);
    e.terminate();
    return out[0];
}

int exit_code(pid_t pid)
{
    int st = 0;
    ::waitpid(pid, &st, 0);
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

} // namespace

TEST(ConnectMode, ASharedSecretFileAuthenticatesBothEnds)
{
    test::temp_dir dir;
    const auto secret = secret_file(dir.path(), "secret", "the secret both ends were given");
    std::string line;
    const pid_t tool = start_listening_tool(
        {"--fip-listen", "tcp:0", "--fip-accept-timeout", "20000", "--fip-secret-file", secret.string()}, line);
    ASSERT_GT(tool, 0);
    const auto fmu = connecting_echo(dir.path(), listening_endpoint(line));
    test::scoped_env env("FIP_SECRET_FILE", secret.string());
    EXPECT_EQ(echo_once(fmu), 2.5);
    EXPECT_EQ(exit_code(tool), 0) << "freed by the FMU";
}

TEST(ConnectMode, TheToolRefusesAnAdapterWithAnotherSecretOrNoneAndWaitsForTheRightOne)
{
    test::temp_dir dir;
    const auto secret = secret_file(dir.path(), "secret", "the secret both ends were given");
    const auto other = secret_file(dir.path(), "other", "a secret of some other deployment");
    std::string line;
    const pid_t tool = start_listening_tool(
        {"--fip-listen", "tcp:0", "--fip-accept-timeout", "20000", "--fip-secret-file", secret.string()}, line);
    ASSERT_GT(tool, 0);
    const auto fmu = connecting_echo(dir.path(), listening_endpoint(line));
    {
        test::scoped_env env("FIP_SECRET_FILE", other.string());
        try {
            echo_once(fmu);
            ADD_FAILURE() << "an adapter with another secret was served";
        } catch (const error& e) {
            EXPECT_NE(std::string(e.what()).find("refused the peer at tcp:127.0.0.1:"), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find("its answer to the challenge is wrong"), std::string::npos) << e.what();
        }
    }
    try {
        echo_once(fmu); // no FIP_SECRET_FILE at all
        ADD_FAILURE() << "an adapter without the secret was served";
    } catch (const error& e) {
        EXPECT_NE(std::string(e.what()).find("without authenticating"), std::string::npos) << e.what();
    }
    test::scoped_env env("FIP_SECRET_FILE", secret.string());
    EXPECT_EQ(echo_once(fmu), 2.5) << "the tool still waits for the adapter that knows the secret";
    EXPECT_EQ(exit_code(tool), 0);
}

TEST(ConnectMode, WithoutASecretNothingIsAuthenticatedAsBefore)
{
    test::temp_dir dir;
    std::string line;
    const pid_t tool = start_listening_tool({"--fip-listen", "tcp:0", "--fip-accept-timeout", "20000"}, line);
    ASSERT_GT(tool, 0);
    EXPECT_EQ(echo_once(connecting_echo(dir.path(), listening_endpoint(line))), 2.5);
    EXPECT_EQ(exit_code(tool), 0);
}
