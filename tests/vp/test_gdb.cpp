// The GDB server against vp-run: a gdb-multiarch batch session (break, continue, step, print, info registers),
// and a raw remote-protocol client for what batch gdb cannot do (Ctrl-C, counting stop replies).
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "support/process.h"
#include "vp_test_support.h"

extern char** environ;

namespace {

using namespace std::chrono_literals;
namespace vt = adas::vp::test;

/// A port nobody listens on right now (bound once by us, then released). vp-run is retried if it loses a race.
int free_port()
{
    const int s = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t len = sizeof a;
    ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
    ::close(s);
    return ntohs(a.sin_port);
}

std::string slurp(const std::filesystem::path& p)
{
    std::stringstream ss;
    ss << std::ifstream(p).rdbuf();
    return ss.str();
}

/// vp-run in the background with --gdb, stdout/stderr into files.
class vp_run_process {
public:
    vp_run_process(const vt::temp_dir& dir, const std::string& firmware, const std::string& extra) : dir_(dir)
    {
        for (int attempt = 0; attempt < 5; ++attempt) {
            port_ = free_port();
            const std::string cmd = std::string(ADAS_TEST_BIN_DIR) + "/vp-run --gdb " + std::to_string(port_) + " " + extra + " " +
                                    vt::firmware(firmware).string() + " >" + (dir / "out.txt").string() + " 2>" +
                                    (dir / "err.txt").string();
            const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
            if (::posix_spawn(&pid_, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ) != 0) pid_ = -1;
            // Ready when it says so on stderr; a lost port race ends it with "cannot listen".
            const auto deadline = std::chrono::steady_clock::now() + 20s;
            while (std::chrono::steady_clock::now() < deadline) {
                const std::string err = slurp(dir / "err.txt");
                if (err.find("waiting for gdb") != std::string::npos || err.find("gdb server on") != std::string::npos) return;
                if (finished()) break;
                std::this_thread::sleep_for(20ms);
            }
            if (finished() && slurp(dir / "err.txt").find("cannot listen") != std::string::npos) continue;
            break;
        }
    }
    ~vp_run_process()
    {
        if (pid_ > 0 && !finished()) {
            ::kill(pid_, SIGKILL);
            ::waitpid(pid_, nullptr, 0);
        }
    }
    int port() const { return port_; }
    bool finished()
    {
        if (status_ >= 0) return true;
        int st = 0;
        if (pid_ > 0 && ::waitpid(pid_, &st, WNOHANG) == pid_) status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128;
        return status_ >= 0;
    }
    /// Waits up to `limit` for the exit; -1 if it is still running.
    int wait(std::chrono::seconds limit)
    {
        const auto deadline = std::chrono::steady_clock::now() + limit;
        while (!finished() && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(20ms);
        return status_;
    }
    std::string out() const { return slurp(dir_ / "out.txt"); }
    std::string err() const { return slurp(dir_ / "err.txt"); }

private:
    const vt::temp_dir& dir_;
    pid_t pid_ = -1;
    int port_ = 0;
    int status_ = -1;
};

/// A minimal remote-protocol client (no-ack mode is not requested: it checks the '+' acks too).
class rsp_client {
public:
    explicit rsp_client(int port)
    {
        fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        a.sin_port = htons(static_cast<std::uint16_t>(port));
        connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    }
    ~rsp_client() { ::close(fd_); }
    bool connected() const { return connected_; }
    void send(const std::string& payload)
    {
        unsigned sum = 0;
        for (unsigned char c : payload) sum += c;
        char tail[4];
        std::snprintf(tail, sizeof tail, "#%02x", sum & 0xFF);
        raw("$" + payload + tail);
    }
    void raw(const std::string& bytes) { ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL); }
    /// The next packet's payload ("" on timeout); acknowledges it.
    std::string receive(std::chrono::milliseconds timeout = 10s)
    {
        const auto deadline = std::chrono::steady_clock::now() + timeout;
        for (;;) {
            const auto start = buf_.find('$');
            const auto hash = start == std::string::npos ? std::string::npos : buf_.find('#', start);
            if (hash != std::string::npos && hash + 2 < buf_.size()) {
                const std::string p = buf_.substr(start + 1, hash - start - 1);
                buf_.erase(0, hash + 3);
                raw("+");
                return p;
            }
            const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
            if (left.count() <= 0) return "";
            pollfd pfd{fd_, POLLIN, 0};
            if (::poll(&pfd, 1, static_cast<int>(left.count())) <= 0) return "";
            char tmp[4096];
            const ssize_t n = ::recv(fd_, tmp, sizeof tmp, 0);
            if (n <= 0) return "";
            buf_.append(tmp, static_cast<std::size_t>(n));
        }
    }
    std::string ask(const std::string& payload)
    {
        send(payload);
        return receive();
    }

private:
    int fd_ = -1;
    bool connected_ = false;
    std::string buf_;
};

} // namespace

TEST(Gdb, BatchSessionBreaksStepsPrintsAndShowsRegisters)
{
    vt::temp_dir dir;
    vp_run_process vp(dir, "gdb_target", "--time 5s");
    ASSERT_NE(vp.err().find("waiting for gdb"), std::string::npos) << vp.err();
    const std::string gdb = std::string("timeout 60 ") + ADAS_GDB + " -nx -batch -ex 'set confirm off' -ex 'target remote :" +
                            std::to_string(vp.port()) + "' -ex 'break compute' -ex continue -ex step -ex 'print n' -ex next " +
                            "-ex 'info registers' -ex 'print/x $cpsr' " + vt::firmware("gdb_target").string();
    const auto r = adas::test::run_command(gdb);
    EXPECT_TRUE(std::regex_search(r.output, std::regex("Breakpoint 1, compute \\(n=n(@entry)?=10\\)"))) << r.output;
    EXPECT_NE(r.output.find("$1 = 10"), std::string::npos) << "print n:\n" << r.output;
    EXPECT_TRUE(std::regex_search(r.output, std::regex("\ncpsr +0x[0-9a-f]+"))) << "info registers:\n" << r.output;
    EXPECT_TRUE(std::regex_search(r.output, std::regex("\npc +0x[0-9a-f]+ +0x[0-9a-f]+ <compute\\+[0-9]+>"))) << r.output;
    EXPECT_TRUE(std::regex_search(r.output, std::regex("\\$2 = 0x[0-9a-f]*[13579bdf]f\\b"))) << "CPSR in SYS mode:\n" << r.output;
    // gdb detaches at the end of the batch; the firmware then finishes on its own.
    EXPECT_EQ(vp.wait(30s), 0) << vp.err();
    EXPECT_NE(vp.out().find("compute(10) = 385"), std::string::npos) << vp.out();
}

TEST(Gdb, RemoteProtocolInterruptStepBreakpointKillAndOneStopReplyPerResume)
{
    vt::temp_dir dir;
    vp_run_process vp(dir, "bench_idle", "--time 600s"); // long enough never to end on its own here
    ASSERT_NE(vp.err().find("waiting for gdb"), std::string::npos) << vp.err();
    rsp_client c(vp.port());
    ASSERT_TRUE(c.connected());
    const std::string sup = c.ask("qSupported:multiprocess+;swbreak+;hwbreak+");
    EXPECT_NE(sup.find("qXfer:features:read+"), std::string::npos) << sup;
    EXPECT_NE(c.ask("qXfer:features:read:target.xml:0,fff").find("org.gnu.gdb.arm.core"), std::string::npos);
    EXPECT_EQ(c.ask("?").substr(0, 3), "T05") << "halted at reset";
    const std::string regs = c.ask("g");
    EXPECT_EQ(regs.size(), 2u * (17 * 4 + 32 * 8 + 4)) << "r0-r15, cpsr, d0-d31, fpscr";
    EXPECT_EQ(regs.substr(15 * 8, 8), "00000000") << "pc at the reset vector";
    EXPECT_EQ(c.ask("m0,4"), "18f09fe5") << "ldr pc, [pc, #24] at address 0";
    EXPECT_EQ(c.ask("Mf00000,4:78563412"), "OK") << "RAM is writable";
    EXPECT_EQ(c.ask("mf00000,4"), "78563412");
    EXPECT_EQ(c.ask("p19").size(), 8u) << "cpsr is register 25";

    // Single step: exactly one stop reply, the PC moved to the reset handler.
    c.send("s");
    EXPECT_EQ(c.receive().substr(0, 3), "T05");
    EXPECT_NE(c.ask("p0f"), "00000000");
    EXPECT_EQ(c.receive(300ms), "") << "a second stop reply";

    // Continue, then Ctrl-C: one T02.
    c.send("c");
    EXPECT_EQ(c.receive(300ms), "") << "stopped without a reason";
    c.raw("\x03");
    EXPECT_EQ(c.receive().substr(0, 3), "T02");
    EXPECT_EQ(c.receive(300ms), "");

    // A software breakpoint on the timer handler: hit once per continue.
    const auto image = adas::vp::load_elf(vt::firmware("bench_idle"));
    char z[48];
    std::snprintf(z, sizeof z, "Z0,%x,4", image.symbol("on_tick"));
    EXPECT_EQ(c.ask(z), "OK");
    for (int i = 0; i < 2; ++i) {
        c.send("c");
        EXPECT_EQ(c.receive().substr(0, 12), "T05swbreak:;") << "hit " << i;
        char pc[16];
        const std::uint32_t want = image.symbol("on_tick");
        std::snprintf(pc, sizeof pc, "%02x%02x%02x%02x", want & 0xFF, (want >> 8) & 0xFF, (want >> 16) & 0xFF, want >> 24);
        EXPECT_EQ(c.ask("p0f"), pc);
        EXPECT_EQ(c.receive(200ms), "");
    }
    z[0] = 'z';
    EXPECT_EQ(c.ask(z), "OK");
    c.send("k"); // kill: the vECU stops, and with it the run
    EXPECT_EQ(vp.wait(30s), 0) << vp.err();
    EXPECT_NE(vp.err().find("killed"), std::string::npos) << vp.err();
}
