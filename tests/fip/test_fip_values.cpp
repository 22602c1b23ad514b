// FIP payload text: scalar encodings (bit-exact Reals), value lists, text fields, messages, and the worked
// example of PROTOCOL.md (every frame there must be what this codec produces).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "adas/fip/frame.h"
#include "adas/fip/protocol.h"
#include "adas/fip/values.h"

using namespace adas::fip;

namespace {

std::string real_text(double v)
{
    std::string s;
    append_real(s, v);
    return s;
}

double read_real_text(const std::string& s)
{
    cursor c(s);
    const double v = c.read_real();
    c.expect_end();
    return v;
}

std::string grammar_error_of(const std::function<void()>& f)
{
    try {
        f();
    } catch (const grammar_error& e) {
        return e.what();
    }
    return "(no error)";
}

} // namespace

TEST(FipValues, RealsAreShortestText)
{
    EXPECT_EQ(real_text(0.1), "0.1");
    EXPECT_EQ(real_text(-2.5e-07), "-2.5e-07");
    EXPECT_EQ(real_text(1.0), "1");
    EXPECT_EQ(real_text(0.002), "0.002");
    EXPECT_EQ(real_text(-0.0), "-0");
    EXPECT_EQ(real_text(std::numeric_limits<double>::infinity()), "inf");
    EXPECT_EQ(real_text(-std::numeric_limits<double>::infinity()), "-inf");
    EXPECT_EQ(real_text(std::numeric_limits<double>::quiet_NaN()), "nan");
    EXPECT_EQ(real_text(-std::numeric_limits<double>::quiet_NaN()), "-nan");
    EXPECT_EQ(real_text(std::numeric_limits<double>::denorm_min()), "5e-324");
    EXPECT_EQ(real_text(std::bit_cast<double>(0x7ff0000000000001ull)), "nan(7ff0000000000001)");
}

TEST(FipValues, RealsRoundTripBitExact)
{
    std::vector<double> values{0.0,
                               -0.0,
                               0.1,
                               1.0 / 3.0,
                               std::numeric_limits<double>::denorm_min(),
                               -std::numeric_limits<double>::denorm_min(),
                               std::numeric_limits<double>::min(),
                               std::bit_cast<double>(0x000fffffffffffffull), // largest denormal
                               std::numeric_limits<double>::max(),
                               std::numeric_limits<double>::lowest(),
                               std::numeric_limits<double>::epsilon(),
                               std::numeric_limits<double>::infinity(),
                               -std::numeric_limits<double>::infinity(),
                               std::numeric_limits<double>::quiet_NaN(),
                               -std::numeric_limits<double>::quiet_NaN(),
                               std::numeric_limits<double>::signaling_NaN(),
                               std::bit_cast<double>(0xfff0000000000abcull)};
    std::mt19937_64 rng(42);
    for (int i = 0; i < 200000; ++i) values.push_back(std::bit_cast<double>(rng())); // every class, NaN payloads too
    std::uniform_real_distribution<double> small(-1e-3, 1e-3);
    for (int i = 0; i < 20000; ++i) values.push_back(small(rng));
    for (std::uint64_t denormal = 1; denormal < (1ull << 52); denormal = denormal * 3 + 1)
        values.push_back(std::bit_cast<double>(denormal));
    for (const double v : values) {
        const std::string text = real_text(v);
        const double back = read_real_text(text);
        ASSERT_EQ(std::bit_cast<std::uint64_t>(back), std::bit_cast<std::uint64_t>(v)) << text;
    }
}

TEST(FipValues, RealGrammar)
{
    EXPECT_EQ(read_real_text("1e3"), 1000.0);
    EXPECT_EQ(read_real_text("-0.5"), -0.5);
    EXPECT_NE(grammar_error_of([] { read_real_text("+1"); }).find("expected a Real at byte 0"), std::string::npos);
    EXPECT_NE(grammar_error_of([] { read_real_text("1e400"); }).find("within the range"), std::string::npos);
    EXPECT_NE(grammar_error_of([] { read_real_text("0x1p3"); }).find("the end of the payload at byte 1"),
              std::string::npos);
    EXPECT_NE(grammar_error_of([] { read_real_text("nan(7ff8)"); }).find("16 hex digits"), std::string::npos);
    EXPECT_NE(grammar_error_of([] { read_real_text("nan(0000000000000001)"); }).find("the bits of a NaN"),
              std::string::npos);
}

TEST(FipValues, IntegersBooleansVrs)
{
    for (const std::int32_t v : {0, 1, -1, 42, std::numeric_limits<std::int32_t>::min(),
                                 std::numeric_limits<std::int32_t>::max()}) {
        std::string s;
        append_integer(s, v);
        cursor c(s);
        EXPECT_EQ(c.read_integer(), v);
        EXPECT_TRUE(c.at_end());
    }
    EXPECT_NE(grammar_error_of([] { cursor("2147483648").read_integer(); }).find("within -2147483648..2147483647"),
              std::string::npos);
    EXPECT_NE(grammar_error_of([] { cursor("2").read_boolean(); }).find("a Boolean (0 or 1)"), std::string::npos);
    EXPECT_EQ(cursor("4294967295").read_vr(), 4294967295u);
    EXPECT_THROW(cursor("4294967296").read_vr(), grammar_error);
    EXPECT_THROW(cursor("-1").read_vr(), grammar_error);
}

TEST(FipValues, StringsCarryEveryByte)
{
    std::string all;
    for (int b = 0; b < 256; ++b) all.push_back(static_cast<char>(b));
    std::mt19937 rng(3);
    std::vector<std::string> strings{"", all, std::string(5, '\0'), "hello"};
    for (int i = 0; i < 500; ++i) {
        std::string s(rng() % 64, '\0');
        for (char& c : s) c = static_cast<char>(rng());
        strings.push_back(s);
    }
    for (const auto& s : strings) {
        std::string text;
        append_string(text, s);
        EXPECT_EQ(text.size(), 2 * s.size());
        for (char c : text) ASSERT_TRUE((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'));
        cursor c(text);
        EXPECT_EQ(c.read_string(), s);
        EXPECT_TRUE(c.at_end());
    }
    std::string hello;
    append_string(hello, "hello");
    EXPECT_EQ(hello, "68656c6c6f");
    EXPECT_NE(grammar_error_of([] { cursor("abc").read_string(); }).find("even number of lowercase hex digits"),
              std::string::npos);
    EXPECT_THROW(cursor("6F6B").read_string(), grammar_error) << "one spelling per value";
}

TEST(FipValues, TextFieldsAreReadableAndCarryEveryByte)
{
    std::string t;
    append_text(t, "x[1,2]");
    EXPECT_EQ(t, "x[1%2C2]");
    t.clear();
    append_text(t, "my instance");
    EXPECT_EQ(t, "my%20instance");
    t.clear();
    append_text(t, "file:///tmp/a;b=c%");
    EXPECT_EQ(t, "file%3A///tmp/a%3Bb%3Dc%25");
    std::string all;
    for (int b = 0; b < 256; ++b) all.push_back(static_cast<char>(b));
    t.clear();
    append_text(t, all);
    for (char c : t) ASSERT_FALSE(c == ',' || c == ';' || c == ':' || c == '=' || c == ' ');
    const std::string with_rest = t + ";rest"; // the cursor does not own its text
    cursor c(with_rest);
    EXPECT_EQ(c.read_text(), all);
    EXPECT_EQ(c.rest(), ";rest");
    EXPECT_THROW(cursor("a%4").read_text(), grammar_error);
}

TEST(FipValues, ValueListsRoundTrip)
{
    std::mt19937_64 rng(11);
    for (int i = 0; i < 2000; ++i) {
        value_lists in;
        for (int k = rng() % 5; k > 0; --k) in.reals.emplace_back(rng() % 1000, std::bit_cast<double>(rng()));
        for (int k = rng() % 4; k > 0; --k) in.integers.emplace_back(rng() % 1000, static_cast<std::int32_t>(rng()));
        for (int k = rng() % 3; k > 0; --k) in.booleans.emplace_back(rng() % 1000, rng() % 2 == 0);
        for (int k = rng() % 3; k > 0; --k) {
            std::string s(rng() % 20, '\0');
            for (char& ch : s) ch = static_cast<char>(rng());
            in.strings.emplace_back(rng() % 1000, s);
        }
        std::string text;
        append_value_lists(text, in);
        if (in.empty()) {
            EXPECT_EQ(text, "");
        }
        value_lists out;
        cursor c(text);
        read_value_lists(c, out);
        c.expect_end();
        ASSERT_EQ(out.size(), in.size()) << text;
        for (std::size_t k = 0; k < in.reals.size(); ++k) {
            EXPECT_EQ(out.reals[k].first, in.reals[k].first);
            EXPECT_EQ(std::bit_cast<std::uint64_t>(out.reals[k].second), std::bit_cast<std::uint64_t>(in.reals[k].second));
        }
        EXPECT_EQ(out.integers, in.integers);
        EXPECT_EQ(out.booleans, in.booleans);
        EXPECT_EQ(out.strings, in.strings);
    }
}

TEST(FipValues, ValueListText)
{
    value_lists v;
    v.reals = {{0, 1.5}, {3, -2}};
    v.booleans = {{7, true}};
    v.strings = {{2, "ok"}};
    std::string text;
    append_value_lists(text, v);
    EXPECT_EQ(text, ";r0=1.5,3=-2;b7=1;s2=6f6b");

    value_lists out;
    cursor c(";r;i4=-9;r5=nan");
    read_value_lists(c, out); // an empty list is allowed; a type may come twice
    c.expect_end();
    ASSERT_EQ(out.integers.size(), 1u);
    EXPECT_EQ(out.integers[0], (std::pair<value_reference, std::int32_t>{4, -9}));
    ASSERT_EQ(out.reals.size(), 1u);
    EXPECT_TRUE(std::isnan(out.reals[0].second));

    vr_lists vrs;
    vrs.reals = {0, 3};
    vrs.booleans = {1};
    text.clear();
    append_vr_lists(text, vrs);
    EXPECT_EQ(text, ";r0,3;b1");
    vr_lists back;
    cursor vc(text);
    read_vr_lists(vc, back);
    EXPECT_EQ(back.reals, vrs.reals);
    EXPECT_EQ(back.booleans, vrs.booleans);

    std::string w;
    list_writer lw(w, value_type::integer);
    EXPECT_THROW(lw.add_real(0, 1.0), std::logic_error);
}

TEST(FipValues, GrammarErrorsSayWhatWhereAndShowThePayload)
{
    const auto lists_error = [](std::string text) {
        return grammar_error_of([&] {
            value_lists out;
            cursor c(text);
            read_value_lists(c, out);
            c.expect_end();
        });
    };
    EXPECT_EQ(lists_error(";r0=x"), "bad FIP payload: expected a Real at byte 4 of \";r0=x\"");
    EXPECT_EQ(lists_error(";q0=1"), "bad FIP payload: expected a type letter (r, i, b or s) at byte 1 of \";q0=1\"");
    EXPECT_EQ(lists_error(";r0"), "bad FIP payload: expected '=' at byte 3 of \";r0\"");
    EXPECT_EQ(lists_error(";b0=1,"), "bad FIP payload: expected a value reference (0..4294967295) at byte 6 of \";b0=1,\"");
    EXPECT_EQ(lists_error(";i1=2x"), "bad FIP payload: expected the end of the payload at byte 5 of \";i1=2x\"");
    // Long payloads are shortened around the position; control bytes are shown as \xNN.
    const std::string long_error = lists_error(";r0=1" + std::string(200, ',') + "\x01");
    EXPECT_LT(long_error.size(), 200u);
    EXPECT_NE(long_error.find("..."), std::string::npos);
}

TEST(FipProtocol, VerbsMatchLongestFirst)
{
    for (const auto& [text, v] : std::vector<std::pair<std::string, verb>>{
             {"setup", verb::setup}, {"set;r", verb::set}, {"sset3", verb::sset}, {"step1", verb::step},
             {"sget", verb::sget}, {"sfree1", verb::sfree}, {"free", verb::free}, {"exit", verb::exit}}) {
        cursor c(text);
        EXPECT_EQ(read_verb(c), v) << text;
    }
    EXPECT_THROW({ cursor c("bogus"); read_verb(c); }, grammar_error);
}

TEST(FipProtocol, CommandsRoundTrip)
{
    inst_command inst{"vehicle 1", "{8c4e810f-3df3-4a00-8276-176fa3c9f000}", "file:///tmp/my%20fmu/resources", true,
                      {{value_type::real, 0, causality::input, "throttle"},
                       {value_type::integer, 1, causality::output, "gear"},
                       {value_type::boolean, 2, causality::parameter, "x[1,2]"},
                       {value_type::string, 3, causality::local, "name:with;delims"}}};
    std::string text;
    append_command(text, inst);
    cursor c(text);
    c.expect('c');
    ASSERT_EQ(read_verb(c), verb::inst);
    const inst_command back = read_inst(c);
    EXPECT_EQ(back.instance_name, inst.instance_name);
    EXPECT_EQ(back.guid, inst.guid);
    EXPECT_EQ(back.resource_uri, inst.resource_uri);
    EXPECT_TRUE(back.logging_on);
    ASSERT_EQ(back.variables.size(), 4u);
    for (std::size_t k = 0; k < 4; ++k) {
        EXPECT_EQ(back.variables[k].name, inst.variables[k].name);
        EXPECT_EQ(back.variables[k].vr, inst.variables[k].vr);
        EXPECT_EQ(back.variables[k].type, inst.variables[k].type);
        EXPECT_EQ(back.variables[k].causality, inst.variables[k].causality);
    }

    setup_command setup{true, 1e-6, 0.5, true, 10};
    text.clear();
    append_command(text, setup);
    EXPECT_EQ(text, "csetup1,1e-06,0.5,1,10");
    cursor sc(text, 6);
    const setup_command sb = read_setup(sc);
    EXPECT_EQ(sb.tolerance, 1e-6);
    EXPECT_EQ(sb.start, 0.5);
    EXPECT_TRUE(sb.stop_defined);

    step_command step;
    step.h = 0.002;
    step.t = 1.5;
    step.inputs.reals = {{0, 0.25}};
    text.clear();
    append_command(text, step);
    EXPECT_EQ(text, "cstep0.002@1.5;r0=0.25");
    step_command sb2;
    cursor stc(text, 5);
    read_step(stc, sb2);
    EXPECT_EQ(sb2.h, 0.002);
    EXPECT_EQ(sb2.t, 1.5);
    EXPECT_EQ(sb2.inputs.reals, step.inputs.reals);
    text.clear();
    append_command(text, step_command{0.01, std::nullopt, {}});
    EXPECT_EQ(text, "cstep0.01");

    debug_command dbg{true, {"logEvents", "logAll"}};
    text.clear();
    append_command(text, dbg);
    EXPECT_EQ(text, "cdebug1;logEvents,logAll");
    cursor dc(text, 6);
    EXPECT_EQ(read_debug(dc).categories, dbg.categories);

    text.clear();
    append_state_command(text, verb::sset, 7);
    EXPECT_EQ(text, "csset7");
    text.clear();
    append_simple_command(text, verb::enter);
    EXPECT_EQ(text, "center");
}

TEST(FipProtocol, Replies)
{
    std::string text;
    append_hello_ack(text, "mass tool");
    EXPECT_EQ(text, "ahello2,mass%20tool");
    EXPECT_EQ(read_hello_ack(text).tool_name, "mass tool");
    EXPECT_EQ(classify_reply(text), reply_kind::ack);

    text.clear();
    append_failure(text, status::discard, "step too large: h = 1 s");
    EXPECT_EQ(text, "e2 step too large: h = 1 s");
    EXPECT_EQ(classify_reply(text), reply_kind::failure);
    const failure_reply f = read_failure(text);
    EXPECT_EQ(f.status, status::discard);
    EXPECT_EQ(f.message, "step too large: h = 1 s");
    EXPECT_THROW(read_failure("e0 fine"), grammar_error) << "a failure is 2, 3 or 4";

    text.clear();
    append_log(text, status::warning, "log Events", "x: y");
    EXPECT_EQ(text, "l1 log%20Events: x: y");
    EXPECT_EQ(classify_reply(text), reply_kind::log);
    const log_reply l = read_log(text);
    EXPECT_EQ(l.status, status::warning);
    EXPECT_EQ(l.category, "log Events");
    EXPECT_EQ(l.message, "x: y");

    EXPECT_THROW(classify_reply("x"), grammar_error);
    EXPECT_THROW(classify_reply(""), grammar_error);
    cursor after = expect_ack("astep;r0=1", verb::step);
    EXPECT_EQ(after.rest(), ";r0=1");
    EXPECT_NE(grammar_error_of([] { expect_ack("asetup", verb::set); }).find("the acknowledgement 'aset'"),
              std::string::npos);
    EXPECT_THROW(expect_ack("e3 no", verb::set), grammar_error);
}

// Every frame in PROTOCOL.md's example section must carry a correct checksum and parse with this codec.
TEST(FipProtocol, DocumentExampleFramesAreExact)
{
    std::ifstream in(ADAS_FIP_PROTOCOL_MD);
    ASSERT_TRUE(in) << ADAS_FIP_PROTOCOL_MD;
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string doc = ss.str();
    const auto at = doc.find("## Example session");
    ASSERT_NE(at, std::string::npos) << "PROTOCOL.md has no '## Example session'";
    // Frames are the lines "→ $…#xx" (adapter to tool) and "← $…#xx" (tool to adapter).
    std::istringstream example(doc.substr(at));
    int frames = 0;
    for (std::string line; std::getline(example, line);) {
        std::string f;
        for (const char* arrow : {"→ ", "← "})
            if (line.starts_with(arrow)) f = line.substr(std::string(arrow).size());
        if (f.empty()) continue;
        frame_decoder d;
        ASSERT_NO_THROW(d.feed(f)) << f;
        ASSERT_TRUE(d.has_frame()) << f;
        const std::string payload(d.payload());
        EXPECT_EQ(encode_frame(payload), f);
        ASSERT_FALSE(payload.empty());
        cursor c(payload);
        if (payload[0] == 'c') {
            c.expect('c');
            switch (read_verb(c)) {
            case verb::hello: read_hello(c); break;
            case verb::inst: read_inst(c); break;
            case verb::debug: read_debug(c); break;
            case verb::setup: read_setup(c); break;
            case verb::step: {
                step_command s;
                read_step(c, s);
                break;
            }
            case verb::set: {
                value_lists v;
                read_value_lists(c, v);
                c.expect_end();
                break;
            }
            case verb::get: {
                vr_lists v;
                read_vr_lists(c, v);
                c.expect_end();
                break;
            }
            default: break;
            }
        } else {
            EXPECT_NO_THROW(classify_reply(payload)) << f;
        }
        ++frames;
    }
    EXPECT_GE(frames, 20) << "the example session should show a whole lifecycle";
}
