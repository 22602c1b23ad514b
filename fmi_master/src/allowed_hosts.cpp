#include "adas/live/allowed_hosts.h"

#include <arpa/inet.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <optional>

namespace adas::live {

namespace {

std::string lower(std::string_view s)
{
    std::string out(s);
    std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return out;
}

struct host_port {
    std::string name; ///< lower case; an IPv6 address keeps its brackets
    int port = -1;    ///< -1: none given
};

/// "name", "name:port", "[v6]", "[v6]:port"; nullopt when malformed.
std::optional<host_port> split(std::string_view s)
{
    host_port hp;
    std::string_view rest;
    if (s.starts_with('[')) {
        const auto close = s.find(']');
        if (close == std::string_view::npos) return std::nullopt;
        hp.name = lower(s.substr(0, close + 1));
        rest = s.substr(close + 1);
    } else {
        const auto colon = s.find(':');
        hp.name = lower(s.substr(0, colon));
        rest = colon == std::string_view::npos ? std::string_view{} : s.substr(colon);
    }
    if (hp.name.empty() || hp.name == "[]") return std::nullopt;
    if (!rest.empty()) {
        if (rest[0] != ':' || rest.size() < 2 || rest.size() > 6) return std::nullopt;
        const auto digits = rest.substr(1);
        const auto r = std::from_chars(digits.data(), digits.data() + digits.size(), hp.port);
        if (r.ec != std::errc{} || r.ptr != digits.data() + digits.size()) return std::nullopt;
    }
    return hp;
}

bool ip_literal(const std::string& name)
{
    unsigned char buf[16];
    if (name.size() > 2 && name.front() == '[' && name.back() == ']')
        return ::inet_pton(AF_INET6, name.substr(1, name.size() - 2).c_str(), buf) == 1;
    return ::inet_pton(AF_INET, name.c_str(), buf) == 1;
}

} // namespace

allowed_hosts::allowed_hosts(std::string listen_address, int port) : port_(port)
{
    names_ = {"localhost", "127.0.0.1", "[::1]"};
    std::string a = lower(listen_address);
    if (a.find(':') != std::string::npos && !a.starts_with('[')) a = "[" + a + "]";
    wildcard_ = a.empty() || a == "0.0.0.0" || a == "[::]";
    if (wildcard_) {
        char name[256] = "";
        if (::gethostname(name, sizeof name - 1) == 0 && name[0]) names_.push_back(lower(name));
    } else if (std::find(names_.begin(), names_.end(), a) == names_.end()) {
        names_.push_back(a);
    }
}

bool allowed_hosts::name_ok(const std::string& name) const
{
    return std::find(names_.begin(), names_.end(), name) != names_.end() || (wildcard_ && ip_literal(name));
}

bool allowed_hosts::host_ok(std::string_view host) const
{
    // Without a port it is taken as ours: civetweb's own client writes "Host: 127.0.0.1", and a page of a foreign
    // name or another port is told apart by its name or by its Origin.
    const auto hp = split(host);
    return hp && (hp->port < 0 || hp->port == port_) && name_ok(hp->name);
}

bool allowed_hosts::origin_ok(std::string_view origin) const
{
    constexpr std::string_view scheme = "http://";
    if (origin.size() <= scheme.size() || lower(origin.substr(0, scheme.size())) != scheme) return false;
    // The port counts: a page of another server on localhost (another port) is another origin.
    const auto hp = split(origin.substr(scheme.size()));
    return hp && hp->port == (hp->port < 0 && port_ == 80 ? -1 : port_) && name_ok(hp->name);
}

std::string allowed_hosts::describe() const
{
    std::string out;
    for (const auto& n : names_) out += (out.empty() ? "" : ", ") + n;
    if (wildcard_) out += ", any IP address";
    return out + " with port " + std::to_string(port_);
}

bool query_has_token(std::string_view query, std::string_view token)
{
    if (token.empty()) return true;
    while (!query.empty()) {
        const auto amp = query.find('&');
        const std::string_view pair = query.substr(0, amp);
        query = amp == std::string_view::npos ? std::string_view{} : query.substr(amp + 1);
        if (!pair.starts_with("token=")) continue;
        const std::string_view value = pair.substr(6);
        if (value.size() != token.size()) continue;
        unsigned char diff = 0; // constant time: a wrong token does not tell how much of it was right
        for (std::size_t i = 0; i < value.size(); ++i)
            diff = static_cast<unsigned char>(diff | (value[i] ^ token[i]));
        if (diff == 0) return true;
    }
    return false;
}

} // namespace adas::live
