/// libFuzzer target: the FIP message grammar (fip/include/adas/fip/protocol.h, values.h) on one payload, read the
/// way both sides read it: a command (`c<verb>...`, the tool's dispatch) or a reply (`a`/`e`/`l`, the adapter's).
/// grammar_error is an adas::error. Invariant: a parsed step or set command, written again, parses to the same
/// value lists.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "adas/fip/protocol.h"
#include "fuzz_support.h"

namespace {

using namespace adas::fip;

/// Same values, Reals compared bit for bit (append_real writes the shortest text that reads back exactly).
bool same(const value_lists& a, const value_lists& b)
{
    if (a.reals.size() != b.reals.size()) return false;
    for (std::size_t k = 0; k < a.reals.size(); ++k)
        if (a.reals[k].first != b.reals[k].first ||
            std::memcmp(&a.reals[k].second, &b.reals[k].second, sizeof(double)) != 0)
            return false;
    return a.integers == b.integers && a.booleans == b.booleans && a.strings == b.strings;
}

void read_command(std::string_view payload)
{
    cursor c(payload);
    c.expect('c');
    switch (read_verb(c)) {
    case verb::hello: (void)read_hello(c); break;
    case verb::inst: (void)read_inst(c); break;
    case verb::debug: (void)read_debug(c); break;
    case verb::setup: (void)read_setup(c); break;
    case verb::set: {
        value_lists values;
        read_value_lists(c, values);
        c.expect_end();
        std::string again;
        append_set(again, values);
        cursor c2(again);
        c2.expect("cset");
        value_lists reread;
        read_value_lists(c2, reread);
        c2.expect_end();
        if (!same(reread, values))
            adas::fuzz::invariant_failed("cset written again reads differently");
        break;
    }
    case verb::get: {
        vr_lists vrs;
        read_vr_lists(c, vrs);
        c.expect_end();
        break;
    }
    case verb::step: {
        step_command step;
        read_step(c, step);
        std::string again;
        append_command(again, step);
        cursor c2(again);
        c2.expect('c');
        if (read_verb(c2) != verb::step) adas::fuzz::invariant_failed("cstep written again is another verb");
        step_command reread;
        read_step(c2, reread);
        if (!same(reread.inputs, step.inputs) || reread.t.has_value() != step.t.has_value())
            adas::fuzz::invariant_failed("cstep written again reads differently");
        break;
    }
    case verb::auth: {
        const nonce n = read_auth(c);
        std::string again;
        append_auth(again, n);
        if (again != payload) adas::fuzz::invariant_failed("cauth written again differs");
        break;
    }
    case verb::prove: {
        const proof p = read_prove(c);
        std::string again;
        append_prove(again, p);
        if (again != payload) adas::fuzz::invariant_failed("cprove written again differs");
        break;
    }
    case verb::sset:
    case verb::sfree: (void)c.read_unsigned("a state id"); c.expect_end(); break;
    default: c.expect_end(); break;
    }
}

void read_reply(std::string_view payload)
{
    switch (classify_reply(payload)) {
    case reply_kind::log: (void)read_log(payload); break;
    case reply_kind::failure: (void)read_failure(payload); break;
    case reply_kind::ack:
        if (payload.starts_with("ahello")) {
            (void)read_hello_ack(payload);
        } else if (payload.starts_with("aauth")) {
            const auth_ack a = read_auth_ack(payload);
            std::string again;
            append_auth_ack(again, a);
            if (again != payload) adas::fuzz::invariant_failed("aauth written again differs");
        } else {
            cursor c = expect_ack(payload, verb::step);
            value_lists outputs;
            read_value_lists(c, outputs);
            c.expect_end();
        }
        break;
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const std::string_view payload = adas::fuzz::as_text(data, size);
    if (!payload.empty() && payload[0] == 'c') return adas::fuzz::reject_adas_errors([&] { read_command(payload); });
    return adas::fuzz::reject_adas_errors([&] { read_reply(payload); });
}
