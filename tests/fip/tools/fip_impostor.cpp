// fip-impostor ENDPOINT MARKER fip|garbage|silent|v1: a local process that races the real tool to the adapter's FIP
// port at start-up (issue 21, finding 3). It connects to ENDPOINT, reads the adapter's first frame, creates the file
// MARKER (the test starts the real tool only then, so the impostor is always first in line), and then
//   fip      answers every command like a tool, without knowing any secret: every Real output is 4242;
//   garbage  writes bytes that are not FIP;
//   silent   says nothing;
//   v1       answers like a tool built on FIP version 1 (launched as the tool itself: the old-tool test).
// It stays connected until the adapter closes the connection.
// Exit status: 0 the adapter instantiated it (it got 'cinst': the hijack worked), 3 the adapter closed the
// connection before that (refused), 2 bad usage, 1 could not connect.
#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "adas/fip/protocol.h"
#include "adas/fip/transport.h"

namespace fip = adas::fip;

namespace {

std::string random_hex(std::size_t bytes)
{
    static std::random_device rd;
    static const char digits[] = "0123456789abcdef";
    std::string s;
    for (std::size_t k = 0; k < bytes; ++k) {
        const unsigned b = rd() & 0xffu;
        s += digits[b >> 4];
        s += digits[b & 15];
    }
    return s;
}

/// The answer a tool would give to `command` (parsed loosely: the impostor only has to look plausible).
std::string answer(const std::string& command, std::vector<fip::variable_decl>& outputs, bool& got_inst)
{
    fip::cursor c(command);
    c.expect('c');
    const std::string rest(c.rest());
    if (rest.rfind("hello", 0) == 0) {
        std::string version;
        for (std::size_t k = 5; k < rest.size() && rest[k] >= '0' && rest[k] <= '9'; ++k) version += rest[k];
        return "ahello" + version + ",mass";
    }
    // A challenge, if the adapter sends one: a made-up nonce and proof (the impostor has no secret).
    if (rest.rfind("auth", 0) == 0) return "aauth" + random_hex(32) + "," + random_hex(32);
    const fip::verb v = fip::read_verb(c);
    std::string a = "a" + std::string(fip::verb_name(v));
    if (v == fip::verb::inst) {
        got_inst = true;
        for (const auto& d : fip::read_inst(c).variables)
            if (d.causality == fip::causality::output) outputs.push_back(d);
    }
    if (v == fip::verb::exit || v == fip::verb::step) {
        for (const fip::value_type t :
             {fip::value_type::real, fip::value_type::integer, fip::value_type::boolean, fip::value_type::string}) {
            fip::list_writer w(a, t);
            for (const auto& d : outputs) {
                if (d.type != t) continue;
                switch (t) {
                case fip::value_type::real: w.add_real(d.vr, 4242.0); break;
                case fip::value_type::integer: w.add_integer(d.vr, 4242); break;
                case fip::value_type::boolean: w.add_boolean(d.vr, true); break;
                case fip::value_type::string: w.add_string(d.vr, "hijacked"); break;
                }
            }
        }
    }
    return a;
}

} // namespace

int main(int argc, char** argv)
{
    if (argc != 4) {
        std::fprintf(stderr, "usage: fip-impostor ENDPOINT MARKER fip|garbage|silent|v1\n");
        return 2;
    }
    const std::string mode = argv[3];
    if (mode != "fip" && mode != "garbage" && mode != "silent" && mode != "v1") {
        std::fprintf(stderr, "fip-impostor: unknown mode '%s'\n", mode.c_str());
        return 2;
    }
    fip::connection conn;
    try {
        conn = fip::connect(fip::endpoint::parse(argv[1]), fip::milliseconds(5000));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fip-impostor: %s\n", e.what());
        return 1;
    }
    bool got_inst = false;
    std::vector<fip::variable_decl> outputs;
    try {
        std::string command = conn.receive_frame(fip::milliseconds(5000));
        const int fd = ::open(argv[2], O_CREAT | O_WRONLY | O_CLOEXEC, 0600);
        if (fd >= 0) ::close(fd);
        if (mode == "garbage") conn.send_raw("HTTP/1.1 200 OK\r\n\r\nnot FIP at all\n");
        for (;;) {
            if (mode == "fip") conn.send_frame(answer(command, outputs, got_inst));
            // What the version-1 stub answered to anything but chello1.
            if (mode == "v1")
                conn.send_frame(command.rfind("chello", 0) == 0
                                    ? "e4 tool 'mass': the adapter speaks FIP version " + command.substr(6) +
                                          ", this tool version 1: build the FMU and the tool from the same release"
                                    : "e3 tool 'mass': expected 'chello' before any other command");
            conn.receive_frame(command, fip::forever);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fip-impostor: %s (%s)\n", e.what(), got_inst ? "it took me for the tool" : "refused");
    }
    return got_inst ? 0 : 3;
}
