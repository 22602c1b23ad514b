#pragma once
/// FIP messages: commands (adapter → tool), acknowledgements, failures and log records (tool → adapter), written
/// and parsed by one piece of code for both sides. The grammar is fip/PROTOCOL.md; every reader throws
/// grammar_error (values.h) on a payload that does not follow it.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "adas/fip/auth.h"
#include "adas/fip/values.h"

namespace adas::fip {

/// The protocol version spoken by this library, sent in `chello`/`ahello`. Version 2 added start-up
/// authentication (`cauth`, `cprove`); a version-1 peer answers `chello2` with its own clear version error.
inline constexpr int protocol_version = 2;

/// Outcome of an FMI call; the values are those of fmi2Status (so static_cast<fmi2Status>(s) is exact).
enum class status : int { ok = 0, warning = 1, discard = 2, error = 3, fatal = 4 };
/// "OK", "Warning", "Discard", "Error", "Fatal".
std::string_view to_string(status s) noexcept;

/// Causality of a variable as the adapter's modelDescription.xml says; the value is the wire letter.
enum class causality : char {
    parameter = 'p',
    calculated_parameter = 'c',
    input = 'i',
    output = 'o',
    local = 'l',
    independent = 'x',
};
/// The FMI spelling: "parameter", "calculatedParameter", "input", "output", "local", "independent".
std::string_view to_string(causality c) noexcept;
std::optional<causality> causality_from_letter(char letter) noexcept;

/// The commands. The wire name is `c` + verb_name(), the acknowledgement `a` + verb_name().
enum class verb {
    hello, auth, prove, inst, debug, setup, enter, exit, set, get, step, cancel, term, reset, sget, sset, sfree, free
};
/// "hello", "auth", "prove", "inst", "debug", "setup", "enter", "exit", "set", "get", "step", "cancel", "term",
/// "reset", "sget", "sset", "sfree", "free".
std::string_view verb_name(verb v) noexcept;
/// Reads a verb name (longest match, so `setup` is not `set`); throws grammar_error "expected a command verb".
verb read_verb(cursor& c);

// --- Commands ----------------------------------------------------------------------------------------------------

/// One variable of the FMU as the adapter sends it in `cinst`: `<type letter><vr><causality letter>:<name>`, name
/// as a text field (append_text), e.g. `r0o:speed`.
struct variable_decl {
    value_type type = value_type::real;
    value_reference vr = 0;
    fip::causality causality = fip::causality::local;
    std::string name;
};

/// fmi2Instantiate: `cinst<instance>;<guid>;<resource URI>;<loggingOn 0/1>;<variable>,<variable>...`
/// (text fields; the variable list may be empty).
struct inst_command {
    std::string instance_name;
    std::string guid;
    std::string resource_uri; ///< fmuResourceLocation as given to fmi2Instantiate, e.g. `file:///tmp/x/resources`
    bool logging_on = false;
    std::vector<variable_decl> variables;
};

/// fmi2SetDebugLogging: `cdebug<loggingOn 0/1>[;<category>,<category>...]` (no categories = all).
struct debug_command {
    bool logging_on = false;
    std::vector<std::string> categories;
};

/// fmi2SetupExperiment: `csetup<tolDefined 0/1>,<tol>,<start>,<stopDefined 0/1>,<stop>` (Reals in seconds).
struct setup_command {
    bool tolerance_defined = false;
    double tolerance = 0;
    double start = 0;
    bool stop_defined = false;
    double stop = 0;
};

/// fmi2DoStep: `cstep<h>[@<t>][;<value lists>]` (h, t in seconds). `t` is sent only when the communication point is
/// not the end of the previous step (the first step starts at the setup start time): the tool keeps time in integer
/// nanoseconds, so steps never drift. The lists carry the inputs set since the last step.
struct step_command {
    double h = 0;
    std::optional<double> t;
    value_lists inputs;
};

/// `chello<version>`.
void append_hello(std::string& out, int version = protocol_version);
/// `cauth<adapter nonce: 64 hex>`: the challenge (PROTOCOL.md, "Authentication").
void append_auth(std::string& out, const nonce& adapter_nonce);
/// `cprove<adapter proof: 64 hex>`: the adapter proves it knows the secret too.
void append_prove(std::string& out, const proof& adapter_proof);
void append_command(std::string& out, const inst_command& cmd);
void append_command(std::string& out, const debug_command& cmd);
void append_command(std::string& out, const setup_command& cmd);
void append_command(std::string& out, const step_command& cmd);
/// `cset;<value lists>`.
void append_set(std::string& out, const value_lists& values);
/// `cget;<vr lists>`.
void append_get(std::string& out, const vr_lists& vrs);
/// `csset<id>` / `csfree<id>`.
void append_state_command(std::string& out, verb v, std::uint64_t state_id);
/// A command without arguments: `center`, `cexit`, `ccancel`, `cterm`, `creset`, `csget`, `cfree`.
void append_simple_command(std::string& out, verb v);

/// Readers of command arguments: `c` is positioned right after `c<verb>`; each reads to the end of the payload
/// (expect_end() included).
int read_hello(cursor& c);
nonce read_auth(cursor& c);
proof read_prove(cursor& c);
inst_command read_inst(cursor& c);
debug_command read_debug(cursor& c);
setup_command read_setup(cursor& c);
/// Clears `into` first; reuses its capacity.
void read_step(cursor& c, step_command& into);

// --- Replies -----------------------------------------------------------------------------------------------------

/// What the first byte of a reply says.
enum class reply_kind { ack, failure, log };
/// Throws grammar_error unless the payload starts with `a`, `e` or `l`.
reply_kind classify_reply(std::string_view payload);

/// `a<verb>` (results, if any, are appended by the caller: value lists, `<id>`, or for hello `<version>,<name>`).
void append_ack(std::string& out, verb v);
/// Checks that `payload` is `a<verb of v>…` and returns a cursor right after it; throws grammar_error naming the
/// expected acknowledgement otherwise.
cursor expect_ack(std::string_view payload, verb v);

/// `ahello<version>,<tool name>`.
struct hello_ack {
    int version = 0;
    std::string tool_name;
};
void append_hello_ack(std::string& out, std::string_view tool_name, int version = protocol_version);
hello_ack read_hello_ack(std::string_view payload);

/// `aauth<tool nonce: 64 hex>,<tool proof: 64 hex>`: the answer to the challenge.
struct auth_ack {
    nonce tool_nonce{};
    proof tool_proof{};
};
void append_auth_ack(std::string& out, const auth_ack& ack);
auth_ack read_auth_ack(std::string_view payload);

/// `e<status digit 2..4> <message>`: the command failed; message is raw bytes to the end of the payload.
struct failure_reply {
    fip::status status = fip::status::error;
    std::string message;
};
void append_failure(std::string& out, fip::status s, std::string_view message);
failure_reply read_failure(std::string_view payload);

/// `l<status digit 0..4> <category>: <message>`: category is a text field, message raw bytes to the end.
struct log_reply {
    fip::status status = fip::status::ok;
    std::string category;
    std::string message;
};
void append_log(std::string& out, fip::status s, std::string_view category, std::string_view message);
log_reply read_log(std::string_view payload);

} // namespace adas::fip
