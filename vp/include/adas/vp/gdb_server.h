#pragma once
/// A GDB remote-serial-protocol server for one CPU, on a loopback TCP port (docs/debugging-with-gdb.md).
/// It runs on the vECU's own thread: while the CPU is stopped the vECU calls serve_stopped(), which answers
/// packets until gdb resumes; while it runs, the vECU polls for Ctrl-C between budgets. Supported: qSupported,
/// qXfer:features:read (target description with CPSR and VFP), ?, g/G, p/P, m/M/X, Z0/z0 (and Z1), Z2/Z3/Z4
/// watchpoints, c, s, vCont, Ctrl-C, D, k, no-ack mode. Exactly one stop reply is sent per resume.
#include <cstdint>
#include <string>

#include "adas/vp/cpu.h"

namespace adas::vp {

/// Why the CPU is stopped, for the stop reply.
struct gdb_stop {
    int signal = 5;         ///< SIGTRAP 5, SIGINT 2, SIGILL 4, SIGSEGV 11
    debug_event event;      ///< breakpoint / watchpoint details (kind none: plain signal)
};

/// What gdb asked for when it resumed the CPU.
enum class gdb_resume { run, step, detach, kill };

/// The server of one CPU.
class gdb_server {
public:
    /// Listens on 127.0.0.1:`port` (0: an ephemeral port, see port()). Throws if the port is taken.
    gdb_server(vecu_context& ctx, cpu& target, int port);
    ~gdb_server();
    gdb_server(const gdb_server&) = delete;
    gdb_server& operator=(const gdb_server&) = delete;

    /// The TCP port it listens on.
    int port() const { return port_; }
    /// Makes every server stop waiting for gdb (accept, or a stopped CPU's packets): they throw adas::error.
    /// Async-signal-safe (vp-run calls it from its SIGINT handler).
    static void cancel_waits();
    /// True while a gdb is attached.
    bool connected() const { return client_ >= 0; }
    /// Blocks until gdb connects.
    void accept_client();
    /// Non-blocking: true if gdb sent Ctrl-C (0x03) since the last call.
    bool poll_interrupt();
    /// The CPU has stopped: sends the stop reply (unless `initial`: gdb asks with '?'), then answers packets
    /// until gdb resumes. Returns `detach` as well when the connection is lost.
    gdb_resume serve_stopped(const gdb_stop& why, bool initial = false);
    /// The firmware exited: tells gdb (W packet) and closes the connection.
    void report_exit(std::uint32_t code);

private:
    bool read_packet(std::string& out);
    void send_packet(const std::string& payload);
    void send_raw(const std::string& bytes);
    std::string handle(const std::string& packet, bool& resume, gdb_resume& how);
    std::string stop_reply(const gdb_stop& why) const;
    std::string read_registers();
    bool write_registers(const std::string& hex);
    std::string read_one_register(unsigned n);
    bool write_one_register(unsigned n, const std::string& hex);
    std::string features(const std::string& annex, std::size_t offset, std::size_t length) const;
    void close_client();
    /// Waits until `fd` is readable; false if cancel_waits() was called.
    static bool wait_readable(int fd);

    vecu_context& ctx_;
    cpu& cpu_;
    int listen_fd_ = -1;
    int client_ = -1;
    int port_ = 0;
    bool no_ack_ = false;
    bool swbreak_ = false;
    std::string inbuf_;
    gdb_stop last_stop_;
};

} // namespace adas::vp
