#pragma once
/// Errors of the whole product: one exception type whose message says what, where and what to do.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace adas {

/// A failure a user can act on; `what()` names the file/line, FMU, function or time involved.
class error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// This process ran out of a resource (file descriptors, memory, threads): neither the input nor a peer is at
/// fault, and the message says which process and what to raise.
class resource_error : public error {
public:
    using error::error;
};

/// Throws for a failed system call: "what: <strerror>", and for EMFILE, ENFILE, ENOMEM and EAGAIN a
/// resource_error that names this program and pid and the limit to raise (ulimit -n, -v, -u); otherwise an error.
[[noreturn]] void throw_system_error(const std::string& what, int err);

/// For a program's last word on an error: when `message` reports running out of descriptors or memory (the
/// strerror texts of EMFILE, ENFILE, ENOMEM) without saying what to do, the hint with this process's limit
/// ("; out of file descriptors: the limit (ulimit -n) is 12 for adas-cosim and the tools it starts: raise it");
/// otherwise "".
std::string resource_hint(std::string_view message);

/// Builds "file:line: message" (line omitted when 0), the form every parser of ours reports.
std::string at_location(const std::string& file, int line, const std::string& message);

/// `text` safe to quote in a message, a log or JSON: control characters and bytes that are not valid UTF-8
/// become `\xNN`, so that a binary byte in a user's file is shown instead of breaking what reports it.
std::string printable(std::string_view text);

/// An address or register value for messages: "0x" and at least `digits` hex digits (0x10000000).
std::string hex(std::uint64_t value, int digits = 8);

} // namespace adas
