#include "adas/vp/gdb_server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>
#include <unicorn/unicorn.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

#include "adas/core/error.h"

namespace adas::vp {

namespace {

constexpr unsigned reg_cpsr = 25, reg_d0 = 26, reg_fpscr = 58; // gdb numbering of our target description

const char* hexdigits = "0123456789abcdef";
/// handle()'s answer when it has already replied itself.
const std::string no_reply = "\x01";

std::string to_hex(const std::uint8_t* p, std::size_t n)
{
    std::string s;
    s.reserve(2 * n);
    for (std::size_t i = 0; i < n; ++i) {
        s.push_back(hexdigits[p[i] >> 4]);
        s.push_back(hexdigits[p[i] & 0xF]);
    }
    return s;
}
template <class T>
std::string le_hex(T v)
{
    return to_hex(reinterpret_cast<const std::uint8_t*>(&v), sizeof v);
}
int nibble(char c)
{
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}
bool from_hex(const std::string& s, std::vector<std::uint8_t>& out)
{
    if (s.size() % 2) return false;
    out.clear();
    for (std::size_t i = 0; i < s.size(); i += 2) {
        const int a = nibble(s[i]), b = nibble(s[i + 1]);
        if (a < 0 || b < 0) return false;
        out.push_back(static_cast<std::uint8_t>(a << 4 | b));
    }
    return true;
}
bool parse_hex(const std::string& s, std::uint64_t& v)
{
    if (s.empty()) return false;
    v = 0;
    for (char c : s) {
        const int d = nibble(c);
        if (d < 0) return false;
        v = v << 4 | static_cast<unsigned>(d);
    }
    return true;
}
/// "ADDR,LEN" (followed by ':' or end).
bool parse_addr_len(const std::string& s, std::uint64_t& addr, std::uint64_t& len)
{
    const auto comma = s.find(',');
    if (comma == std::string::npos) return false;
    const auto end = s.find_first_of(":;", comma);
    return parse_hex(s.substr(0, comma), addr) && parse_hex(s.substr(comma + 1, end == std::string::npos ? end : end - comma - 1), len);
}

const std::string& target_xml()
{
    static const std::string xml = [] {
        std::string x = "<?xml version=\"1.0\"?>\n<!DOCTYPE target SYSTEM \"gdb-target.dtd\">\n<target version=\"1.0\">\n"
                        "<architecture>arm</architecture>\n<feature name=\"org.gnu.gdb.arm.core\">\n";
        for (int i = 0; i < 13; ++i) x += "<reg name=\"r" + std::to_string(i) + "\" bitsize=\"32\" type=\"uint32\"/>\n";
        x += "<reg name=\"sp\" bitsize=\"32\" type=\"data_ptr\"/>\n<reg name=\"lr\" bitsize=\"32\"/>\n"
             "<reg name=\"pc\" bitsize=\"32\" type=\"code_ptr\"/>\n<reg name=\"cpsr\" bitsize=\"32\" regnum=\"25\"/>\n"
             "</feature>\n<feature name=\"org.gnu.gdb.arm.vfp\">\n";
        for (int i = 0; i < 32; ++i) x += "<reg name=\"d" + std::to_string(i) + "\" bitsize=\"64\" type=\"ieee_double\"/>\n";
        x += "<reg name=\"fpscr\" bitsize=\"32\" type=\"int\" group=\"float\"/>\n</feature>\n</target>\n";
        return x;
    }();
    return xml;
}

std::atomic<bool> g_cancel_waits{false};

int uc_core_reg(unsigned n)
{
    if (n < 13) return UC_ARM_REG_R0 + static_cast<int>(n);
    if (n == 13) return UC_ARM_REG_SP;
    if (n == 14) return UC_ARM_REG_LR;
    return UC_ARM_REG_PC;
}

} // namespace

gdb_server::gdb_server(vecu_context& ctx, cpu& target, int port) : ctx_(ctx), cpu_(target)
{
    listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (listen_fd_ < 0) throw error(ctx_.name() + ": gdb server: socket(): " + std::strerror(errno));
    int one = 1;
    ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(listen_fd_, 1) != 0) {
        const std::string why = std::strerror(errno);
        ::close(listen_fd_);
        throw error(ctx_.name() + ": gdb server cannot listen on 127.0.0.1:" + std::to_string(port) + ": " + why +
                    " (choose another port with --gdb PORT or \"gdb_port\")");
    }
    socklen_t len = sizeof a;
    ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
}

gdb_server::~gdb_server()
{
    close_client();
    if (listen_fd_ >= 0) ::close(listen_fd_);
}

void gdb_server::close_client()
{
    if (client_ >= 0) ::close(client_);
    client_ = -1;
    inbuf_.clear();
    no_ack_ = false;
}

void gdb_server::cancel_waits() { g_cancel_waits.store(true); }

bool gdb_server::wait_readable(int fd)
{
    // Poll in slices so that a cancellation (Ctrl-C in vp-run) is seen whichever thread got the signal.
    for (;;) {
        if (g_cancel_waits.load()) return false;
        pollfd p{fd, POLLIN, 0};
        const int n = ::poll(&p, 1, 200);
        if (n > 0) return true;
        if (n < 0 && errno != EINTR) return true; // let the following call report the error
    }
}

void gdb_server::accept_client()
{
    while (client_ < 0) {
        if (!wait_readable(listen_fd_)) throw error(ctx_.name() + ": stopped while waiting for gdb to attach");
        client_ = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
        if (client_ < 0 && errno != EINTR) throw error(ctx_.name() + ": gdb server: accept(): " + std::strerror(errno));
    }
    int one = 1;
    ::setsockopt(client_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
}

bool gdb_server::poll_interrupt()
{
    if (client_ < 0) return false;
    char buf[256];
    const ssize_t n = ::recv(client_, buf, sizeof buf, MSG_DONTWAIT);
    if (n == 0) {
        close_client(); // gdb went away: keep running
        return false;
    }
    if (n < 0) return false;
    bool interrupt = false;
    for (ssize_t i = 0; i < n; ++i) {
        if (buf[i] == 0x03) interrupt = true;
        else inbuf_.push_back(buf[i]);
    }
    return interrupt;
}

void gdb_server::send_raw(const std::string& bytes)
{
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::send(client_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
        if (n <= 0) {
            if (n < 0 && errno == EINTR) continue;
            close_client();
            return;
        }
        done += static_cast<std::size_t>(n);
    }
}

void gdb_server::send_packet(const std::string& payload)
{
    if (client_ < 0) return;
    unsigned sum = 0;
    for (unsigned char c : payload) sum += c;
    char tail[4];
    std::snprintf(tail, sizeof tail, "#%02x", sum & 0xFF);
    send_raw("$" + payload + tail);
    // With acknowledgements on, gdb answers '+' (consumed by read_packet) or '-' (we do not resend: loopback).
}

bool gdb_server::read_packet(std::string& out)
{
    for (;;) {
        // Find "$...#xx" in the buffer; skip acks and stray bytes.
        const auto start = inbuf_.find('$');
        if (start != std::string::npos) {
            const auto hash = inbuf_.find('#', start);
            if (hash != std::string::npos && hash + 2 < inbuf_.size()) {
                out = inbuf_.substr(start + 1, hash - start - 1);
                inbuf_.erase(0, hash + 3);
                if (!no_ack_) send_raw("+");
                // Unescape binary data ('}' then byte ^ 0x20), used by X packets.
                std::string u;
                for (std::size_t i = 0; i < out.size(); ++i) {
                    if (out[i] == '}' && i + 1 < out.size()) u.push_back(static_cast<char>(out[++i] ^ 0x20));
                    else u.push_back(out[i]);
                }
                out.swap(u);
                return true;
            }
        } else {
            inbuf_.clear();
        }
        if (!wait_readable(client_)) throw error(ctx_.name() + ": stopped while the CPU was halted for gdb");
        char buf[4096];
        const ssize_t n = ::recv(client_, buf, sizeof buf, 0);
        if (n <= 0) {
            if (n < 0 && errno == EINTR) continue;
            close_client();
            return false;
        }
        inbuf_.append(buf, static_cast<std::size_t>(n));
    }
}

std::string gdb_server::stop_reply(const gdb_stop& why) const
{
    char sig[4];
    std::snprintf(sig, sizeof sig, "%02x", why.signal & 0xFF);
    std::string r = std::string("T") + sig;
    char addr[16];
    std::snprintf(addr, sizeof addr, "%x", why.event.address);
    switch (why.event.what) {
    case debug_event::kind::breakpoint:
        if (swbreak_) r += "swbreak:;";
        break;
    case debug_event::kind::watch_write: r += std::string("watch:") + addr + ";"; break;
    case debug_event::kind::watch_read: r += std::string("rwatch:") + addr + ";"; break;
    case debug_event::kind::watch_access: r += std::string("awatch:") + addr + ";"; break;
    default: break;
    }
    return r;
}

gdb_resume gdb_server::serve_stopped(const gdb_stop& why, bool initial)
{
    last_stop_ = why;
    if (client_ < 0) accept_client();
    if (!initial) send_packet(stop_reply(why));
    std::string packet;
    while (read_packet(packet)) {
        bool resume = false;
        gdb_resume how = gdb_resume::run;
        const std::string reply = handle(packet, resume, how);
        if (resume) return how;
        if (reply != no_reply) send_packet(reply);
    }
    return gdb_resume::detach; // connection lost: run on
}

void gdb_server::report_exit(std::uint32_t code)
{
    if (client_ < 0) return;
    char buf[8];
    std::snprintf(buf, sizeof buf, "W%02x", code & 0xFF);
    send_packet(buf);
    close_client();
}

std::string gdb_server::read_registers()
{
    std::string s;
    for (unsigned n = 0; n < 16; ++n) s += le_hex(cpu_.read_register(uc_core_reg(n)));
    s += le_hex(cpu_.read_register(UC_ARM_REG_CPSR));
    for (int d = 0; d < 32; ++d) s += le_hex(cpu_.read_register64(UC_ARM_REG_D0 + d));
    s += le_hex(cpu_.read_register(UC_ARM_REG_FPSCR));
    return s;
}

bool gdb_server::write_registers(const std::string& hex)
{
    std::vector<std::uint8_t> b;
    if (!from_hex(hex, b) || b.size() < 17 * 4) return false;
    auto u32 = [&](std::size_t off) {
        std::uint32_t v;
        std::memcpy(&v, b.data() + off, 4);
        return v;
    };
    for (unsigned n = 0; n < 16; ++n) cpu_.write_register(uc_core_reg(n), u32(4 * n));
    cpu_.write_register(UC_ARM_REG_CPSR, u32(64));
    if (b.size() >= 68 + 32 * 8 + 4) {
        for (int d = 0; d < 32; ++d) {
            std::uint64_t v;
            std::memcpy(&v, b.data() + 68 + 8 * d, 8);
            cpu_.write_register64(UC_ARM_REG_D0 + d, v);
        }
        cpu_.write_register(UC_ARM_REG_FPSCR, u32(68 + 256));
    }
    return true;
}

std::string gdb_server::read_one_register(unsigned n)
{
    if (n < 16) return le_hex(cpu_.read_register(uc_core_reg(n)));
    if (n == reg_cpsr) return le_hex(cpu_.read_register(UC_ARM_REG_CPSR));
    if (n >= reg_d0 && n < reg_d0 + 32) return le_hex(cpu_.read_register64(UC_ARM_REG_D0 + static_cast<int>(n - reg_d0)));
    if (n == reg_fpscr) return le_hex(cpu_.read_register(UC_ARM_REG_FPSCR));
    return "E01";
}

bool gdb_server::write_one_register(unsigned n, const std::string& hex)
{
    std::vector<std::uint8_t> b;
    if (!from_hex(hex, b)) return false;
    if (n >= reg_d0 && n < reg_d0 + 32) {
        if (b.size() != 8) return false;
        std::uint64_t v;
        std::memcpy(&v, b.data(), 8);
        cpu_.write_register64(UC_ARM_REG_D0 + static_cast<int>(n - reg_d0), v);
        return true;
    }
    if (b.size() != 4) return false;
    std::uint32_t v;
    std::memcpy(&v, b.data(), 4);
    if (n < 16) cpu_.write_register(uc_core_reg(n), v);
    else if (n == reg_cpsr) cpu_.write_register(UC_ARM_REG_CPSR, v);
    else if (n == reg_fpscr) cpu_.write_register(UC_ARM_REG_FPSCR, v);
    else return false;
    return true;
}

std::string gdb_server::features(const std::string& annex, std::size_t offset, std::size_t length) const
{
    if (annex != "target.xml") return "E00";
    const std::string& x = target_xml();
    if (offset >= x.size()) return "l";
    const std::string chunk = x.substr(offset, length);
    return (offset + chunk.size() >= x.size() ? "l" : "m") + chunk;
}

std::string gdb_server::handle(const std::string& p, bool& resume, gdb_resume& how)
{
    if (p.empty()) return "";
    const char c = p[0];
    const std::string arg = p.substr(1);
    auto resume_at = [&](const std::string& addr, gdb_resume h) {
        std::uint64_t a;
        if (parse_hex(addr, a)) cpu_.write_register(UC_ARM_REG_PC, static_cast<std::uint32_t>(a));
        resume = true;
        how = h;
        return std::string();
    };
    switch (c) {
    case '?': return stop_reply(last_stop_);
    case 'g': return read_registers();
    case 'G': return write_registers(arg) ? "OK" : "E01";
    case 'p': {
        std::uint64_t n;
        return parse_hex(arg, n) ? read_one_register(static_cast<unsigned>(n)) : "E01";
    }
    case 'P': {
        const auto eq = arg.find('=');
        std::uint64_t n;
        if (eq == std::string::npos || !parse_hex(arg.substr(0, eq), n)) return "E01";
        return write_one_register(static_cast<unsigned>(n), arg.substr(eq + 1)) ? "OK" : "E01";
    }
    case 'm': {
        std::uint64_t addr, len;
        if (!parse_addr_len(arg, addr, len) || len > 0x10000) return "E01";
        std::vector<std::uint8_t> buf(len);
        if (!cpu_.read_memory(static_cast<std::uint32_t>(addr), buf.data(), buf.size())) return "E14"; // EFAULT
        return to_hex(buf.data(), buf.size());
    }
    case 'M':
    case 'X': {
        std::uint64_t addr, len;
        const auto colon = arg.find(':');
        if (colon == std::string::npos || !parse_addr_len(arg, addr, len)) return "E01";
        std::vector<std::uint8_t> data;
        if (c == 'M') {
            if (!from_hex(arg.substr(colon + 1), data)) return "E01";
        } else {
            const std::string bin = arg.substr(colon + 1);
            data.assign(bin.begin(), bin.end());
        }
        if (data.size() != len) return "E01";
        return cpu_.write_memory(static_cast<std::uint32_t>(addr), data.data(), data.size()) ? "OK" : "E14";
    }
    case 'c': return resume_at(arg, gdb_resume::run);
    case 's': return resume_at(arg, gdb_resume::step);
    case 'C': // continue with signal: the signal is dropped (no guest-visible effect)
    case 'S': {
        const auto semi = arg.find(';');
        return resume_at(semi == std::string::npos ? "" : arg.substr(semi + 1), c == 'C' ? gdb_resume::run : gdb_resume::step);
    }
    case 'D':
        send_packet("OK");
        resume = true;
        how = gdb_resume::detach;
        return "";
    case 'k':
        resume = true;
        how = gdb_resume::kill;
        return "";
    case 'H':
    case 'T': return "OK"; // one thread
    case 'Z':
    case 'z': {
        // Z<type>,<addr>,<kind>
        if (arg.size() < 3 || arg[1] != ',') return "E01";
        const char type = arg[0];
        std::uint64_t addr, len;
        if (!parse_addr_len(arg.substr(2), addr, len)) return "E01";
        const bool add = c == 'Z';
        const auto a = static_cast<std::uint32_t>(addr);
        switch (type) {
        case '0':
        case '1':
            if (add) cpu_.add_breakpoint(a);
            else cpu_.remove_breakpoint(a);
            return "OK";
        case '2':
        case '3':
        case '4': {
            const auto k = type == '2' ? debug_event::kind::watch_write
                           : type == '3' ? debug_event::kind::watch_read
                                         : debug_event::kind::watch_access;
            if (add) cpu_.add_watchpoint(a, static_cast<std::uint32_t>(len), k);
            else cpu_.remove_watchpoint(a, static_cast<std::uint32_t>(len), k);
            return "OK";
        }
        default: return "";
        }
    }
    case 'v':
        if (p == "vCont?") return "vCont;c;C;s;S";
        if (p.rfind("vCont;", 0) == 0) {
            // The first action applies to our only thread.
            const char a = p.size() > 6 ? p[6] : 'c';
            resume = true;
            how = (a == 's' || a == 'S') ? gdb_resume::step : gdb_resume::run;
            return "";
        }
        if (p.rfind("vKill", 0) == 0) {
            send_packet("OK");
            resume = true;
            how = gdb_resume::kill;
            return "";
        }
        return ""; // vMustReplyEmpty and other v packets we do not support
    case 'q':
        if (p.rfind("qSupported", 0) == 0) {
            swbreak_ = p.find("swbreak+") != std::string::npos;
            return "PacketSize=4000;qXfer:features:read+;swbreak+;hwbreak+;QStartNoAckMode+;vContSupported+";
        }
        if (p.rfind("qXfer:features:read:", 0) == 0) {
            const std::string rest = p.substr(20);
            const auto colon = rest.find(':');
            std::uint64_t off, len;
            if (colon == std::string::npos || !parse_addr_len(rest.substr(colon + 1), off, len)) return "E00";
            return features(rest.substr(0, colon), off, len);
        }
        if (p == "qAttached") return "1";
        if (p == "qC") return "QC1";
        if (p == "qfThreadInfo") return "m1";
        if (p == "qsThreadInfo") return "l";
        if (p.rfind("qSymbol", 0) == 0) return "OK";
        if (p == "qOffsets") return "Text=0;Data=0;Bss=0";
        return "";
    case 'Q':
        if (p == "QStartNoAckMode") {
            send_packet("OK");
            no_ack_ = true;
            return no_reply;
        }
        return "";
    default: return "";
    }
}

} // namespace adas::vp
