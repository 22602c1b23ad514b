#pragma once
/// The names the live view answers to: a request's Host and a browser's Origin must name this server, so that a web
/// page from elsewhere cannot drive the run (cross-site WebSocket) nor read its data through a name it controls
/// (DNS rebinding). docs/live.md "Security".
#include <string>
#include <string_view>
#include <vector>

namespace adas::live {

/// The loopback names (localhost, 127.0.0.1, [::1]) and the listen address, with the server's port: an Origin must
/// have it (none only when it is 80), a Host may leave it out. A wildcard listen address (0.0.0.0, ::) also admits IP literals and this machine's host
/// name: a rebinding attack needs a name of its own, never an address typed by the user.
class allowed_hosts {
public:
    allowed_hosts(std::string listen_address, int port);
    /// A Host header value such as "127.0.0.1:8080" or "[::1]:8080"; names compare without case.
    bool host_ok(std::string_view host) const;
    /// An Origin header value such as "http://localhost:8080" ("null" and other schemes are refused).
    bool origin_ok(std::string_view origin) const;
    /// "localhost, 127.0.0.1, [::1] with port 8080" for error and log lines.
    std::string describe() const;

private:
    bool name_ok(const std::string& name) const;
    std::vector<std::string> names_; ///< lower case, IPv6 in brackets
    bool wildcard_ = false;
    int port_;
};

/// Whether `query` ("a=1&token=x") has token=`token`, compared in constant time.
bool query_has_token(std::string_view query, std::string_view token);

} // namespace adas::live
