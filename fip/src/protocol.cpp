#include "adas/fip/protocol.h"

#include <array>

namespace adas::fip {
namespace {

constexpr std::array<std::pair<verb, std::string_view>, 18> verbs{{
    {verb::hello, "hello"}, {verb::auth, "auth"},   {verb::prove, "prove"}, {verb::inst, "inst"},   {verb::debug, "debug"}, {verb::setup, "setup"},
    {verb::enter, "enter"}, {verb::exit, "exit"},   {verb::set, "set"},     {verb::get, "get"},
    {verb::step, "step"},   {verb::cancel, "cancel"}, {verb::term, "term"}, {verb::reset, "reset"},
    {verb::sget, "sget"},   {verb::sset, "sset"},   {verb::sfree, "sfree"}, {verb::free, "free"},
}};

fip::status read_status_digit(cursor& c, int lowest)
{
    const char d = c.peek();
    if (c.at_end() || d < '0' + lowest || d > '4')
        c.fail(lowest == 0 ? "a status digit 0..4" : "a status digit 2..4 (Discard, Error, Fatal)");
    c.accept(d);
    return static_cast<fip::status>(d - '0');
}

/// Exactly 2·N lowercase hex digits (a nonce or a proof).
template <std::size_t N>
std::array<std::uint8_t, N> read_hex_bytes(cursor& c, std::string_view what)
{
    std::array<std::uint8_t, N> out{};
    const auto digit = [](char d) { return d >= '0' && d <= '9' ? d - '0' : d >= 'a' && d <= 'f' ? d - 'a' + 10 : -1; };
    for (std::size_t k = 0; k < N; ++k) {
        const int hi = c.at_end() ? -1 : digit(c.peek());
        if (hi < 0) c.fail(what);
        c.accept(c.peek());
        const int lo = c.at_end() ? -1 : digit(c.peek());
        if (lo < 0) c.fail(what);
        c.accept(c.peek());
        out[k] = static_cast<std::uint8_t>(hi << 4 | lo);
    }
    return out;
}

} // namespace

std::string_view to_string(status s) noexcept
{
    switch (s) {
    case status::ok: return "OK";
    case status::warning: return "Warning";
    case status::discard: return "Discard";
    case status::error: return "Error";
    case status::fatal: return "Fatal";
    }
    return "?";
}

std::string_view to_string(causality c) noexcept
{
    switch (c) {
    case causality::parameter: return "parameter";
    case causality::calculated_parameter: return "calculatedParameter";
    case causality::input: return "input";
    case causality::output: return "output";
    case causality::local: return "local";
    case causality::independent: return "independent";
    }
    return "?";
}

std::optional<causality> causality_from_letter(char letter) noexcept
{
    switch (letter) {
    case 'p': return causality::parameter;
    case 'c': return causality::calculated_parameter;
    case 'i': return causality::input;
    case 'o': return causality::output;
    case 'l': return causality::local;
    case 'x': return causality::independent;
    default: return std::nullopt;
    }
}

std::string_view verb_name(verb v) noexcept
{
    for (const auto& [k, name] : verbs)
        if (k == v) return name;
    return "?";
}

verb read_verb(cursor& c)
{
    const std::string_view r = c.rest();
    const std::pair<verb, std::string_view>* best = nullptr;
    for (const auto& entry : verbs)
        if (r.substr(0, entry.second.size()) == entry.second && (!best || entry.second.size() > best->second.size()))
            best = &entry;
    if (!best) c.fail("a command verb (hello, inst, setup, enter, exit, set, get, step, ...)");
    c.accept(best->second);
    return best->first;
}

// --- commands ----------------------------------------------------------------------------------------------------

void append_hello(std::string& out, int version)
{
    out += "chello";
    out += std::to_string(version);
}

void append_command(std::string& out, const inst_command& cmd)
{
    out += "cinst";
    append_text(out, cmd.instance_name);
    out.push_back(';');
    append_text(out, cmd.guid);
    out.push_back(';');
    append_text(out, cmd.resource_uri);
    out.push_back(';');
    append_boolean(out, cmd.logging_on);
    out.push_back(';');
    for (std::size_t k = 0; k < cmd.variables.size(); ++k) {
        const variable_decl& v = cmd.variables[k];
        if (k > 0) out.push_back(',');
        out.push_back(type_letter(v.type));
        append_vr(out, v.vr);
        out.push_back(static_cast<char>(v.causality));
        out.push_back(':');
        append_text(out, v.name);
    }
}

void append_command(std::string& out, const debug_command& cmd)
{
    out += "cdebug";
    append_boolean(out, cmd.logging_on);
    for (std::size_t k = 0; k < cmd.categories.size(); ++k) {
        out.push_back(k == 0 ? ';' : ',');
        append_text(out, cmd.categories[k]);
    }
}

void append_command(std::string& out, const setup_command& cmd)
{
    out += "csetup";
    append_boolean(out, cmd.tolerance_defined);
    out.push_back(',');
    append_real(out, cmd.tolerance);
    out.push_back(',');
    append_real(out, cmd.start);
    out.push_back(',');
    append_boolean(out, cmd.stop_defined);
    out.push_back(',');
    append_real(out, cmd.stop);
}

void append_command(std::string& out, const step_command& cmd)
{
    out += "cstep";
    append_real(out, cmd.h);
    if (cmd.t) {
        out.push_back('@');
        append_real(out, *cmd.t);
    }
    append_value_lists(out, cmd.inputs);
}

void append_set(std::string& out, const value_lists& values)
{
    out += "cset";
    append_value_lists(out, values);
}

void append_get(std::string& out, const vr_lists& vrs)
{
    out += "cget";
    append_vr_lists(out, vrs);
}

void append_state_command(std::string& out, verb v, std::uint64_t state_id)
{
    out.push_back('c');
    out += verb_name(v);
    out += std::to_string(state_id);
}

void append_simple_command(std::string& out, verb v)
{
    out.push_back('c');
    out += verb_name(v);
}

void append_auth(std::string& out, const nonce& adapter_nonce)
{
    append_simple_command(out, verb::auth);
    out += to_hex(adapter_nonce);
}

void append_prove(std::string& out, const proof& adapter_proof)
{
    append_simple_command(out, verb::prove);
    out += to_hex(adapter_proof);
}

nonce read_auth(cursor& c)
{
    const nonce n = read_hex_bytes<nonce_size>(c, "a nonce (64 lowercase hex digits)");
    c.expect_end();
    return n;
}

proof read_prove(cursor& c)
{
    const proof p = read_hex_bytes<proof_size>(c, "a proof (64 lowercase hex digits)");
    c.expect_end();
    return p;
}

int read_hello(cursor& c)
{
    const auto v = c.read_unsigned("a protocol version");
    c.expect_end();
    return static_cast<int>(v);
}

inst_command read_inst(cursor& c)
{
    inst_command cmd;
    cmd.instance_name = c.read_text();
    c.expect(';');
    cmd.guid = c.read_text();
    c.expect(';');
    cmd.resource_uri = c.read_text();
    c.expect(';');
    cmd.logging_on = c.read_boolean();
    c.expect(';');
    if (!c.at_end()) {
        do {
            variable_decl v;
            v.type = c.read_type();
            v.vr = c.read_vr();
            const auto caus = causality_from_letter(c.peek());
            if (!caus || c.at_end()) c.fail("a causality letter (p, c, i, o, l or x)");
            c.accept(static_cast<char>(*caus));
            v.causality = *caus;
            c.expect(':');
            v.name = c.read_text();
            if (v.name.empty()) c.fail("a variable name");
            cmd.variables.push_back(std::move(v));
        } while (c.accept(','));
    }
    c.expect_end();
    return cmd;
}

debug_command read_debug(cursor& c)
{
    debug_command cmd;
    cmd.logging_on = c.read_boolean();
    if (c.accept(';')) {
        do cmd.categories.push_back(c.read_text());
        while (c.accept(','));
    }
    c.expect_end();
    return cmd;
}

setup_command read_setup(cursor& c)
{
    setup_command cmd;
    cmd.tolerance_defined = c.read_boolean();
    c.expect(',');
    cmd.tolerance = c.read_real();
    c.expect(',');
    cmd.start = c.read_real();
    c.expect(',');
    cmd.stop_defined = c.read_boolean();
    c.expect(',');
    cmd.stop = c.read_real();
    c.expect_end();
    return cmd;
}

void read_step(cursor& c, step_command& into)
{
    into.t.reset();
    into.inputs.clear();
    into.h = c.read_real();
    if (c.accept('@')) into.t = c.read_real();
    read_value_lists(c, into.inputs);
    c.expect_end();
}

// --- replies -----------------------------------------------------------------------------------------------------

reply_kind classify_reply(std::string_view payload)
{
    if (!payload.empty()) {
        switch (payload.front()) {
        case 'a': return reply_kind::ack;
        case 'e': return reply_kind::failure;
        case 'l': return reply_kind::log;
        default: break;
        }
    }
    cursor(payload).fail("a reply: 'a' (acknowledgement), 'e' (failure) or 'l' (log)");
}

void append_ack(std::string& out, verb v)
{
    out.push_back('a');
    out += verb_name(v);
}

cursor expect_ack(std::string_view payload, verb v)
{
    cursor c(payload);
    const std::string expected = "the acknowledgement 'a" + std::string(verb_name(v)) + "'";
    if (!c.accept('a')) c.fail(expected);
    const std::size_t at = c.position();
    verb got{};
    try {
        got = read_verb(c);
    } catch (const grammar_error&) {
        c.fail(expected);
    }
    if (got != v) cursor(payload, at - 1).fail(expected);
    return c;
}

void append_hello_ack(std::string& out, std::string_view tool_name, int version)
{
    append_ack(out, verb::hello);
    out += std::to_string(version);
    out.push_back(',');
    append_text(out, tool_name);
}

hello_ack read_hello_ack(std::string_view payload)
{
    cursor c = expect_ack(payload, verb::hello);
    hello_ack a;
    a.version = static_cast<int>(c.read_unsigned("a protocol version"));
    c.expect(',');
    a.tool_name = c.read_text();
    c.expect_end();
    return a;
}

void append_auth_ack(std::string& out, const auth_ack& ack)
{
    append_ack(out, verb::auth);
    out += to_hex(ack.tool_nonce);
    out.push_back(',');
    out += to_hex(ack.tool_proof);
}

auth_ack read_auth_ack(std::string_view payload)
{
    cursor c = expect_ack(payload, verb::auth);
    auth_ack a;
    a.tool_nonce = read_hex_bytes<nonce_size>(c, "the tool's nonce (64 lowercase hex digits)");
    c.expect(',');
    a.tool_proof = read_hex_bytes<proof_size>(c, "the tool's proof (64 lowercase hex digits)");
    c.expect_end();
    return a;
}

void append_failure(std::string& out, status s, std::string_view message)
{
    out.push_back('e');
    out.push_back(static_cast<char>('0' + static_cast<int>(s)));
    out.push_back(' ');
    out += message;
}

failure_reply read_failure(std::string_view payload)
{
    cursor c(payload);
    c.expect('e');
    failure_reply r;
    r.status = read_status_digit(c, 2);
    c.expect(' ');
    r.message = c.take_rest();
    return r;
}

void append_log(std::string& out, status s, std::string_view category, std::string_view message)
{
    out.push_back('l');
    out.push_back(static_cast<char>('0' + static_cast<int>(s)));
    out.push_back(' ');
    append_text(out, category);
    out += ": ";
    out += message;
}

log_reply read_log(std::string_view payload)
{
    cursor c(payload);
    c.expect('l');
    log_reply r;
    r.status = read_status_digit(c, 0);
    c.expect(' ');
    r.category = c.read_text();
    c.expect(": ");
    r.message = c.take_rest();
    return r;
}

} // namespace adas::fip
