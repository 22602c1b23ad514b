#include "adas/core/error.h"

#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace adas {

std::string at_location(const std::string& file, int line, const std::string& message)
{
    if (file.empty()) return message;
    if (line <= 0) return file + ": " + message;
    return file + ":" + std::to_string(line) + ": " + message;
}

namespace {

/// Length of the valid UTF-8 sequence at `s[i]` (1–4), or 0 if none starts there (overlong forms, surrogates and
/// code points beyond U+10FFFF count as invalid, as RFC 3629 says).
std::size_t utf8_length(std::string_view s, std::size_t i)
{
    const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
    const unsigned c = b(i);
    std::size_t n = 0;
    unsigned lo = 0x80, hi = 0xBF; // the allowed range of the second byte
    if (c >= 0xC2 && c <= 0xDF) n = 2;
    else if (c >= 0xE0 && c <= 0xEF) {
        n = 3;
        if (c == 0xE0) lo = 0xA0;
        if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
        n = 4;
        if (c == 0xF0) lo = 0x90;
        if (c == 0xF4) hi = 0x8F;
    } else return 0;
    if (i + n > s.size() || b(i + 1) < lo || b(i + 1) > hi) return 0;
    for (std::size_t k = 2; k < n; ++k)
        if (b(i + k) < 0x80 || b(i + k) > 0xBF) return 0;
    return n;
}

} // namespace

namespace {

/// "12" or "unlimited": the soft limit of `resource`.
std::string limit_text(int resource)
{
    rlimit r{};
    if (::getrlimit(resource, &r) != 0) return "?";
    return r.rlim_cur == RLIM_INFINITY ? "unlimited" : std::to_string(r.rlim_cur);
}

} // namespace

void throw_system_error(const std::string& what, int err)
{
    const std::string text = what + ": " + std::strerror(err);
    const std::string who = std::string(program_invocation_short_name) + " (pid " + std::to_string(::getpid()) + ")";
    switch (err) {
    case EMFILE:
        throw resource_error(text + " — " + who + " is out of file descriptors (its limit, ulimit -n, is " +
                             limit_text(RLIMIT_NOFILE) + "): raise it, e.g. ulimit -n 4096");
    case ENFILE:
        throw resource_error(text + " — the system's table of open files is full (" + who +
                             " could not open another): close programs or raise fs.file-max");
    case ENOMEM: {
        rlimit r{};
        const bool limited = ::getrlimit(RLIMIT_AS, &r) == 0 && r.rlim_cur != RLIM_INFINITY;
        throw resource_error(text + " — " + who + " is out of memory" +
                             (limited ? " (its address-space limit, ulimit -v, is " + std::to_string(r.rlim_cur >> 10) +
                                            " KiB): raise it or free memory"
                                      : ": free memory"));
    }
    case EAGAIN:
        throw resource_error(text + " — " + who + " could not get a process or thread (ulimit -u is " +
                             limit_text(RLIMIT_NPROC) + "): raise it");
    default: throw error(text);
    }
}

std::string resource_hint(std::string_view message)
{
    if (message.find("ulimit") != std::string_view::npos) return {}; // the message says it already
    const std::string who = std::string(program_invocation_short_name) + " and the tools it starts";
    if (message.find(std::strerror(EMFILE)) != std::string_view::npos)
        return "; out of file descriptors: the limit (ulimit -n) is " + limit_text(RLIMIT_NOFILE) + " for " + who +
               ": raise it, e.g. ulimit -n 4096";
    if (message.find(std::strerror(ENFILE)) != std::string_view::npos)
        return "; the system's table of open files is full: close programs or raise fs.file-max";
    if (message.find(std::strerror(ENOMEM)) != std::string_view::npos) {
        rlimit r{};
        if (::getrlimit(RLIMIT_AS, &r) == 0 && r.rlim_cur != RLIM_INFINITY)
            return "; out of memory: the address-space limit (ulimit -v) is " + std::to_string(r.rlim_cur >> 10) +
                   " KiB for " + who + ": raise it";
        return "; out of memory: free memory";
    }
    return {};
}

std::string hex(std::uint64_t value, int digits)
{
    char buf[24];
    std::snprintf(buf, sizeof buf, "0x%0*llx", digits, static_cast<unsigned long long>(value));
    return buf;
}

std::string printable(std::string_view text)
{
    static const char hex[] = "0123456789ABCDEF";
    std::string out;
    out.reserve(text.size());
    for (std::size_t i = 0; i < text.size();) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c >= 0x20 && c < 0x7F) {
            out += static_cast<char>(c);
            ++i;
        } else if (const std::size_t n = c >= 0x80 ? utf8_length(text, i) : 0; n > 0) {
            out.append(text.substr(i, n));
            i += n;
        } else if (c == '\t') {
            out += "\\t";
            ++i;
        } else {
            out += "\\x";
            out += hex[c >> 4];
            out += hex[c & 0xF];
            ++i;
        }
    }
    return out;
}

} // namespace adas
