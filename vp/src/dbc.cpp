#include "adas/vp/dbc.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "adas/core/error.h"

namespace adas::vp::dbc {

namespace {

constexpr std::string_view no_node = "Vector__XXX";
constexpr std::uint32_t extended_flag = 0x8000'0000u;
/// Vector's pseudo-message holding signals that belong to no message; it is not a frame.
constexpr std::string_view independent_signals = "VECTOR__INDEPENDENT_SIG_MSG";

std::uint64_t mask_of(unsigned length) { return length >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << length) - 1; }

/// Position of the signal's MSB counted from the MSB of byte 0 (Motorola) — the big-endian bit index.
unsigned motorola_msb_index(unsigned start_bit) { return (start_bit / 8) * 8 + (7 - start_bit % 8); }

std::uint64_t little_endian(const frame_data& d)
{
    std::uint64_t v = 0;
    for (int i = 7; i >= 0; --i) v = (v << 8) | d[static_cast<std::size_t>(i)];
    return v;
}
std::uint64_t big_endian(const frame_data& d)
{
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < 8; ++i) v = (v << 8) | d[i];
    return v;
}
void store_little_endian(std::uint64_t v, frame_data& d)
{
    for (std::size_t i = 0; i < 8; ++i, v >>= 8) d[i] = static_cast<std::uint8_t>(v);
}
void store_big_endian(std::uint64_t v, frame_data& d)
{
    for (int i = 7; i >= 0; --i, v >>= 8) d[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v);
}

/// Shift of the signal's LSB in the 64-bit word of its byte order (little endian for Intel, big endian for
/// Motorola). Only valid for signals that fit into 8 bytes (the parser checks).
unsigned lsb_shift(const signal& s)
{
    if (s.order == byte_order::intel) return s.start_bit;
    return 64 - motorola_msb_index(s.start_bit) - s.length;
}

// --- tokens -------------------------------------------------------------------------------------------------

enum class token_kind { word, string, punct, end };

struct token {
    token_kind kind = token_kind::end;
    std::string text;
    int line = 0;
    bool line_start = false; ///< first token of its line
    bool indented = false;   ///< first token of its line, after white space
};

/// Splits DBC text into words, "strings" and the punctuation : | @ ( ) [ ] , ;
class lexer {
public:
    lexer(std::string_view text, std::string source) : t_(text), source_(std::move(source)) { advance(); }

    const token& peek() const { return cur_; }
    token next()
    {
        token t = cur_;
        advance();
        return t;
    }
    const std::string& source() const { return source_; }

private:
    static bool is_punct(char c) { return std::string_view(":|@()[],;").find(c) != std::string_view::npos; }
    void advance()
    {
        bool line_start = i_ == 0, indented = false;
        while (i_ < t_.size() && std::isspace(static_cast<unsigned char>(t_[i_]))) {
            if (t_[i_] == '\n') {
                ++line_;
                line_start = true;
                indented = false;
            } else if (line_start) {
                indented = true;
            }
            ++i_;
        }
        cur_ = token{};
        cur_.line = line_;
        cur_.line_start = line_start;
        cur_.indented = line_start && indented;
        if (i_ >= t_.size()) return;
        const char c = t_[i_];
        if (c == '"') {
            cur_.kind = token_kind::string;
            ++i_;
            for (;;) {
                if (i_ >= t_.size())
                    throw error(at_location(source_, cur_.line, "string not closed (a '\"' is missing)"));
                const char d = t_[i_++];
                if (d == '"') break;
                if (d == '\\' && i_ < t_.size()) {
                    cur_.text.push_back(t_[i_++]);
                    continue;
                }
                if (d == '\n') ++line_;
                cur_.text.push_back(d);
            }
        } else if (is_punct(c)) {
            cur_.kind = token_kind::punct;
            cur_.text = std::string(1, c);
            ++i_;
        } else {
            cur_.kind = token_kind::word;
            while (i_ < t_.size() && !std::isspace(static_cast<unsigned char>(t_[i_])) && !is_punct(t_[i_]) &&
                   t_[i_] != '"')
                cur_.text.push_back(t_[i_++]);
        }
    }

    std::string_view t_;
    std::string source_;
    std::size_t i_ = 0;
    int line_ = 1;
    token cur_;
};

// --- the parser -----------------------------------------------------------------------------------------------

/// Keywords whose statements we do not need and that change nothing we read; skipped up to their ';'.
const std::set<std::string, std::less<>> harmless_keywords = {
    "VAL_",          "VAL_TABLE_",  "EV_",     "ENVVAR_DATA_", "SGTYPE_",      "SGTYPE_VAL_",     "SIG_GROUP_",
    "BO_TX_BU_",     "BA_DEF_REL_", "BA_REL_", "BA_DEF_DEF_REL_", "BA_DEF_SGTYPE_", "BA_SGTYPE_", "SIG_TYPE_REF_",
    "CAT_DEF_",      "CAT_",        "FILTER",  "NS_DESC_"};

class parser {
public:
    parser(std::string_view text, const std::filesystem::path& source) : lex_(text, source.string())
    {
        db_.source = source;
    }

    database run()
    {
        while (lex_.peek().kind != token_kind::end) statement();
        finish();
        return std::move(db_);
    }

private:
    [[noreturn]] void fail(int line, const std::string& what) const { throw error(at_location(lex_.source(), line, what)); }

    token expect_word(const char* what)
    {
        const token t = lex_.next();
        if (t.kind != token_kind::word)
            fail(t.line, std::string("expected ") + what + ", found " + describe(t));
        return t;
    }
    token expect_string(const char* what)
    {
        const token t = lex_.next();
        if (t.kind != token_kind::string)
            fail(t.line, std::string("expected ") + what + " (a quoted string), found " + describe(t));
        return t;
    }
    void expect_punct(char c, const char* where)
    {
        const token t = lex_.next();
        if (t.kind != token_kind::punct || t.text[0] != c)
            fail(t.line, std::string("expected '") + c + "' " + where + ", found " + describe(t));
    }
    bool accept_punct(char c)
    {
        if (lex_.peek().kind == token_kind::punct && lex_.peek().text[0] == c) {
            lex_.next();
            return true;
        }
        return false;
    }
    static std::string describe(const token& t)
    {
        switch (t.kind) {
        case token_kind::end: return "the end of the file";
        case token_kind::string: return "\"" + t.text + "\"";
        default: return "'" + t.text + "'";
        }
    }

    double number(const token& t, const char* what) const
    {
        double v = 0;
        const char* b = t.text.data();
        const char* e = b + t.text.size();
        if (b != e && *b == '+') ++b;
        auto [p, ec] = std::from_chars(b, e, v);
        if (t.kind != token_kind::word || ec != std::errc{} || p != e || !std::isfinite(v))
            fail(t.line, std::string(what) + ": expected a number, found " + describe(t));
        return v;
    }
    std::uint64_t unsigned_number(const token& t, const char* what, std::uint64_t max) const
    {
        std::uint64_t v = 0;
        const char* b = t.text.data();
        const char* e = b + t.text.size();
        auto [p, ec] = std::from_chars(b, e, v);
        if (t.kind != token_kind::word || ec != std::errc{} || p != e || b == e)
            fail(t.line, std::string(what) + ": expected an unsigned integer, found " + describe(t));
        if (v > max) fail(t.line, std::string(what) + " " + t.text + " is out of range (0.." + std::to_string(max) + ")");
        return v;
    }

    /// Skips the rest of a statement up to and including its ';'.
    void skip_statement(const token& keyword)
    {
        for (;;) {
            const token t = lex_.next();
            if (t.kind == token_kind::end) fail(keyword.line, keyword.text + " statement not closed (a ';' is missing)");
            if (t.kind == token_kind::punct && t.text == ";") return;
        }
    }
    /// Skips the remaining tokens of `line`.
    void skip_line(int line)
    {
        while (lex_.peek().kind != token_kind::end && lex_.peek().line == line && !lex_.peek().line_start) lex_.next();
    }

    void statement()
    {
        const token k = lex_.next();
        if (k.kind != token_kind::word)
            fail(k.line, "expected a keyword (BO_, SG_, BU_, CM_, BA_, ...) at the start of a statement, found " + describe(k));
        const std::string& w = k.text;
        if (w == "VERSION") db_.version = expect_string("the version after VERSION").text;
        else if (w == "NS_") new_symbols(k);
        else if (w == "BS_") {
            expect_punct(':', "after BS_");
            skip_line(k.line); // the obsolete bit timing
        } else if (w == "BU_") nodes(k);
        else if (w == "BO_") message_line(k);
        else if (w == "SG_") signal_line(k);
        else if (w == "CM_") comment(k);
        else if (w == "BA_DEF_") attribute_definition_statement(k);
        else if (w == "BA_DEF_DEF_") attribute_default(k);
        else if (w == "BA_") attribute_value(k);
        else if (w == "SIG_VALTYPE_")
            fail(k.line, "SIG_VALTYPE_ (IEEE float signals) is not supported: use an integer signal with a factor");
        else if (w == "SG_MUL_VAL_")
            fail(k.line, "SG_MUL_VAL_ (extended multiplexing) is not supported: give every signal its own bits");
        else if (harmless_keywords.contains(w)) skip_statement(k);
        else
            fail(k.line, "unknown keyword '" + w + "' (this reader knows VERSION, NS_, BS_, BU_, BO_, SG_, CM_, BA_DEF_, "
                         "BA_DEF_DEF_, BA_ and skips VAL_, VAL_TABLE_, EV_, BO_TX_BU_, SIG_GROUP_ and the other "
                         "attribute/type keywords; docs/vp-residual-bus.md)");
    }

    void new_symbols(const token& k)
    {
        expect_punct(':', "after NS_");
        // The list of new symbols: the rest of the line and the indented lines after it.
        skip_line(k.line);
        while (lex_.peek().kind == token_kind::word && lex_.peek().indented) {
            const int l = lex_.next().line;
            skip_line(l);
        }
    }

    void nodes(const token& k)
    {
        expect_punct(':', "after BU_");
        while (lex_.peek().kind == token_kind::word && lex_.peek().line == k.line) {
            const token n = lex_.next();
            if (db_.has_node(n.text)) fail(n.line, "node '" + n.text + "' is listed twice in BU_");
            db_.nodes.push_back(n.text);
        }
    }

    void check_node(const token& n, const std::string& role)
    {
        if (n.text != no_node && !db_.has_node(n.text))
            fail(n.line, role + " '" + n.text + "' is not a node of the BU_ list (add it there, or write " +
                             std::string(no_node) + ")");
    }

    void message_line(const token& k)
    {
        const token id_t = expect_word("the message identifier after BO_");
        const auto raw_id = unsigned_number(id_t, "message identifier", 0xFFFF'FFFFu);
        const token name = expect_word("the message name");
        expect_punct(':', "after the message name");
        const token dlc_t = expect_word("the message length (DLC)");
        const auto dlc = unsigned_number(dlc_t, "message length", 8);
        const token tx = expect_word("the transmitting node");
        current_ = nullptr;
        if (name.text == independent_signals) { // signals of no message follow: read and drop them
            skipping_ = true;
            return;
        }
        skipping_ = false;
        message m;
        m.extended = (raw_id & extended_flag) != 0;
        m.id = static_cast<std::uint32_t>(raw_id & ~std::uint64_t{extended_flag});
        if (m.extended ? m.id > 0x1FFF'FFFFu : m.id > 0x7FFu)
            fail(id_t.line, "message identifier " + id_t.text + " is out of range (standard ids 0..2047; an extended "
                            "29-bit id is written with bit 31 set, i.e. 2147483648 + id)");
        m.name = name.text;
        m.dlc = static_cast<std::uint8_t>(dlc);
        m.transmitter = tx.text;
        m.line = k.line;
        check_node(tx, "transmitter");
        if (db_.find(m.id, m.extended))
            fail(k.line, "message identifier " + id_t.text + " is used twice (also by '" + db_.find(m.id, m.extended)->name + "')");
        if (db_.find(m.name)) fail(k.line, "message name '" + m.name + "' is used twice");
        db_.messages.push_back(std::move(m));
        current_ = &db_.messages.back();
    }

    void signal_line(const token& k)
    {
        if (!current_ && !skipping_) fail(k.line, "SG_ outside a message (a BO_ line must come first)");
        signal s;
        s.line = k.line;
        s.name = expect_word("the signal name").text;
        if (lex_.peek().kind == token_kind::word)
            fail(k.line, "signal '" + s.name + "': multiplexed signals (" + lex_.peek().text + ") are not supported");
        expect_punct(':', "after the signal name");
        const token start = expect_word("the start bit");
        s.start_bit = static_cast<unsigned>(unsigned_number(start, "start bit", 63));
        expect_punct('|', "between start bit and length");
        // "<length>@<order><sign>": the lexer splits at '@'.
        const token len = expect_word("the signal length");
        s.length = static_cast<unsigned>(unsigned_number(len, "signal length", 64));
        if (s.length == 0) fail(len.line, "signal '" + s.name + "': length 0 (use 1..64 bits)");
        expect_punct('@', "after the signal length");
        const token os = expect_word("the byte order and sign (1+, 1-, 0+ or 0-)");
        if (os.text.size() != 2 || (os.text[0] != '0' && os.text[0] != '1') || (os.text[1] != '+' && os.text[1] != '-'))
            fail(os.line, "signal '" + s.name + "': byte order and sign '" + os.text + "' is not one of 1+ 1- 0+ 0- "
                          "(1 Intel, 0 Motorola; + unsigned, - signed)");
        s.order = os.text[0] == '1' ? byte_order::intel : byte_order::motorola;
        s.is_signed = os.text[1] == '-';
        expect_punct('(', "before the factor");
        s.factor = number(lex_.next(), "factor");
        expect_punct(',', "between factor and offset");
        s.offset = number(lex_.next(), "offset");
        expect_punct(')', "after the offset");
        expect_punct('[', "before the minimum");
        s.minimum = number(lex_.next(), "minimum");
        expect_punct('|', "between minimum and maximum");
        s.maximum = number(lex_.next(), "maximum");
        expect_punct(']', "after the maximum");
        s.unit = expect_string("the unit").text;
        // Receivers: comma-separated names up to the end of the line.
        while (lex_.peek().kind == token_kind::word && lex_.peek().line == k.line && !lex_.peek().line_start) {
            const token r = lex_.next();
            check_node(r, "receiver");
            s.receivers.push_back(r.text);
            if (!accept_punct(',')) break;
        }
        if (s.factor == 0) fail(k.line, "signal '" + s.name + "': factor 0 (every raw value would be the offset)");
        if (skipping_) return;
        const unsigned bits = current_->dlc * 8u;
        const unsigned msb = s.order == byte_order::intel ? s.start_bit + s.length : motorola_msb_index(s.start_bit) + s.length;
        if (msb > bits)
            fail(k.line, "signal '" + s.name + "' (start " + std::to_string(s.start_bit) + ", " + std::to_string(s.length) +
                         " bits, " + (s.order == byte_order::intel ? "Intel" : "Motorola") + ") does not fit into the " +
                         std::to_string(current_->dlc) + " data bytes of message '" + current_->name + "'");
        for (const auto& o : current_->signals) {
            if (o.name == s.name) fail(k.line, "signal '" + s.name + "' appears twice in message '" + current_->name + "'");
            if (o.occupied_bits() & s.occupied_bits())
                fail(k.line, "signal '" + s.name + "' overlaps signal '" + o.name + "' (line " + std::to_string(o.line) +
                             ") in message '" + current_->name + "'");
        }
        current_->signals.push_back(std::move(s));
    }

    message& message_by_id(const token& id_t)
    {
        const auto raw_id = unsigned_number(id_t, "message identifier", 0xFFFF'FFFFu);
        const bool ext = (raw_id & extended_flag) != 0;
        const auto id = static_cast<std::uint32_t>(raw_id & ~std::uint64_t{extended_flag});
        for (auto& m : db_.messages)
            if (m.id == id && m.extended == ext) return m;
        fail(id_t.line, "no message with identifier " + id_t.text + " (BO_ " + id_t.text + " must be defined)");
    }

    signal& signal_of(message& m, const token& name)
    {
        for (auto& s : m.signals)
            if (s.name == name.text) return s;
        fail(name.line, "message '" + m.name + "' has no signal '" + name.text + "'");
    }

    void comment(const token&)
    {
        if (lex_.peek().kind == token_kind::string) {
            lex_.next(); // a comment of the network
        } else {
            const token obj = expect_word("BU_, BO_, SG_, EV_ or a string after CM_");
            if (obj.text == "BO_") {
                message& m = message_by_id(expect_word("the message identifier"));
                m.comment = expect_string("the comment").text;
            } else if (obj.text == "SG_") {
                message& m = message_by_id(expect_word("the message identifier"));
                signal& s = signal_of(m, expect_word("the signal name"));
                s.comment = expect_string("the comment").text;
            } else if (obj.text == "BU_" || obj.text == "EV_") {
                expect_word("the name");
                expect_string("the comment");
            } else {
                fail(obj.line, "CM_ " + obj.text + ": expected BU_, BO_, SG_, EV_ or a string");
            }
        }
        expect_punct(';', "at the end of CM_");
    }

    /// An attribute value as written: a number or a string (unquoted).
    std::string attribute_literal(const char* what)
    {
        const token t = lex_.next();
        if (t.kind == token_kind::string) return t.text;
        if (t.kind == token_kind::word) {
            number(t, what);
            return t.text;
        }
        fail(t.line, std::string("expected ") + what + " (a number or a string), found " + describe(t));
    }

    void attribute_definition_statement(const token& k)
    {
        attribute_definition d;
        d.line = k.line;
        if (lex_.peek().kind == token_kind::word) {
            d.object = lex_.next().text;
            if (d.object != "BU_" && d.object != "BO_" && d.object != "SG_" && d.object != "EV_")
                fail(k.line, "BA_DEF_ " + d.object + ": expected BU_, BO_, SG_ or EV_ (or nothing for the network)");
        }
        const std::string name = expect_string("the attribute name").text;
        d.type = expect_word("the attribute type (INT, HEX, FLOAT, STRING or ENUM)").text;
        if (d.type == "INT" || d.type == "HEX" || d.type == "FLOAT") {
            d.values.push_back(std::to_string(number(lex_.next(), "attribute minimum")));
            d.values.push_back(std::to_string(number(lex_.next(), "attribute maximum")));
        } else if (d.type == "ENUM") {
            do d.values.push_back(expect_string("an ENUM value").text);
            while (accept_punct(','));
        } else if (d.type != "STRING") {
            fail(k.line, "attribute '" + name + "': unknown type '" + d.type + "' (INT, HEX, FLOAT, STRING or ENUM)");
        }
        expect_punct(';', "at the end of BA_DEF_");
        if (db_.attribute_definitions.contains(name)) fail(k.line, "attribute '" + name + "' is defined twice");
        db_.attribute_definitions[name] = std::move(d);
    }

    attribute_definition& definition_of(const token& name)
    {
        auto it = db_.attribute_definitions.find(name.text);
        if (it == db_.attribute_definitions.end())
            fail(name.line, "attribute '" + name.text + "' has no definition (add BA_DEF_ ... \"" + name.text + "\" ...; before it)");
        return it->second;
    }

    void attribute_default(const token&)
    {
        const token name = expect_string("the attribute name");
        attribute_definition& d = definition_of(name);
        d.default_value = attribute_literal("the default value");
        expect_punct(';', "at the end of BA_DEF_DEF_");
    }

    void attribute_value(const token&)
    {
        const token name = expect_string("the attribute name");
        const attribute_definition& d = definition_of(name);
        std::string object;
        if (lex_.peek().kind == token_kind::word) object = lex_.peek().text;
        const auto wrong_object = [&](const token& at) {
            if (d.object != object)
                fail(at.line, "attribute '" + name.text + "' is defined for " + (d.object.empty() ? "the network" : d.object) +
                              " but given for " + (object.empty() ? "the network" : object));
        };
        if (object == "BO_") {
            const token o = lex_.next();
            wrong_object(o);
            message& m = message_by_id(expect_word("the message identifier"));
            m.attributes[name.text] = attribute_literal("the attribute value");
            values_.push_back({name.text, static_cast<std::size_t>(&m - db_.messages.data()), no_signal, name.line});
        } else if (object == "SG_") {
            const token o = lex_.next();
            wrong_object(o);
            message& m = message_by_id(expect_word("the message identifier"));
            signal& s = signal_of(m, expect_word("the signal name"));
            s.attributes[name.text] = attribute_literal("the attribute value");
            values_.push_back({name.text, static_cast<std::size_t>(&m - db_.messages.data()),
                                static_cast<std::size_t>(&s - m.signals.data()), name.line});
        } else if (object == "BU_" || object == "EV_") {
            const token o = lex_.next();
            wrong_object(o);
            expect_word("the name");
            attribute_literal("the attribute value");
        } else {
            wrong_object(name);
            attribute_literal("the attribute value");
        }
        expect_punct(';', "at the end of BA_");
    }

    /// Applies the attributes we use, with their defaults, once everything is read.
    void finish()
    {
        const auto integer_value = [&](const std::string& text, int line, const std::string& what, double lo) {
            double v = 0;
            auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
            if (ec != std::errc{} || p != text.data() + text.size() || v != std::floor(v) || v < lo)
                fail(line, what + " '" + text + "' is not an integer >= " + std::to_string(static_cast<long long>(lo)));
            return v;
        };
        std::string cycle_default = "0";
        int cycle_default_line = 0;
        if (auto it = db_.attribute_definitions.find("GenMsgCycleTime"); it != db_.attribute_definitions.end()) {
            if (it->second.object != "BO_")
                fail(it->second.line, "GenMsgCycleTime must be a message attribute (BA_DEF_ BO_ \"GenMsgCycleTime\" INT 0 65535;)");
            if (!it->second.default_value.empty()) cycle_default = it->second.default_value;
            cycle_default_line = it->second.line;
        }
        for (auto& m : db_.messages) {
            auto it = m.attributes.find("GenMsgCycleTime");
            const std::string& text = it == m.attributes.end() ? cycle_default : it->second;
            int line = cycle_default_line;
            for (const auto& v : values_)
                if (&db_.messages[v.msg] == &m && v.sig == no_signal && v.name == "GenMsgCycleTime") line = v.line;
            const double ms = integer_value(text, line, "GenMsgCycleTime of message '" + m.name + "'", 0);
            m.cycle_time = std::chrono::milliseconds(static_cast<std::int64_t>(ms));
        }
        for (const auto& v : values_)
            if (v.sig != no_signal && v.name == "GenSigStartValue") {
                // A raw value: it must fit the signal's bits.
                const signal& s = db_.messages[v.msg].signals[v.sig];
                const double raw = integer_value(s.attributes.at(v.name), v.line, "GenSigStartValue of signal '" + s.name + "'",
                                                 s.is_signed ? -std::ldexp(1.0, static_cast<int>(s.length) - 1) : 0);
                const double top = std::ldexp(1.0, static_cast<int>(s.length) - (s.is_signed ? 1 : 0));
                if (raw >= top)
                    fail(v.line, "GenSigStartValue of signal '" + s.name + "' does not fit its " +
                                     std::to_string(s.length) + " bits");
            }
    }

    /// A BA_ value of a message or signal, by index (the vectors may still grow while the file is read).
    static constexpr std::size_t no_signal = static_cast<std::size_t>(-1);
    struct attribute_use {
        std::string name;
        std::size_t msg;
        std::size_t sig; // no_signal: a message attribute
        int line;
    };

    lexer lex_;
    database db_;
    message* current_ = nullptr; // the message SG_ lines belong to (db_.messages only grows at BO_)
    bool skipping_ = false;      // inside VECTOR__INDEPENDENT_SIG_MSG
    std::vector<attribute_use> values_;
};

} // namespace

std::uint64_t signal::occupied_bits() const
{
    if (order == byte_order::intel) {
        if (start_bit + length > 64) return ~std::uint64_t{0};
        return mask_of(length) << start_bit;
    }
    std::uint64_t bits = 0;
    const unsigned msb = motorola_msb_index(start_bit);
    for (unsigned i = msb; i < msb + length && i < 64; ++i) bits |= std::uint64_t{1} << ((i / 8) * 8 + (7 - i % 8));
    if (msb + length > 64) bits = ~std::uint64_t{0};
    return bits;
}

std::uint64_t signal::raw_of(double physical) const
{
    if (std::isnan(physical)) return 0;
    if (minimum < maximum) physical = std::clamp(physical, minimum, maximum);
    const double r = std::round((physical - offset) / factor);
    const std::uint64_t mask = mask_of(length);
    if (is_signed) {
        const double lo = -std::ldexp(1.0, static_cast<int>(length) - 1);
        const double hi_excl = std::ldexp(1.0, static_cast<int>(length) - 1);
        std::int64_t v;
        if (r < lo) v = length >= 64 ? std::numeric_limits<std::int64_t>::min() : -(std::int64_t{1} << (length - 1));
        else if (r >= hi_excl) v = length >= 64 ? std::numeric_limits<std::int64_t>::max() : (std::int64_t{1} << (length - 1)) - 1;
        else v = static_cast<std::int64_t>(r);
        return static_cast<std::uint64_t>(v) & mask;
    }
    if (r <= 0) return 0;
    if (r >= std::ldexp(1.0, static_cast<int>(length))) return mask;
    return static_cast<std::uint64_t>(r) & mask;
}

double signal::physical_of(std::uint64_t raw) const
{
    const std::uint64_t mask = mask_of(length);
    raw &= mask;
    double v;
    if (is_signed && length < 64 && (raw >> (length - 1)) & 1) v = static_cast<double>(static_cast<std::int64_t>(raw | ~mask));
    else if (is_signed) v = static_cast<double>(static_cast<std::int64_t>(raw));
    else v = static_cast<double>(raw);
    return v * factor + offset;
}

double signal::initial_value() const
{
    double v = offset;
    if (auto it = attributes.find("GenSigStartValue"); it != attributes.end()) {
        double raw = 0;
        std::from_chars(it->second.data(), it->second.data() + it->second.size(), raw);
        v = raw * factor + offset;
    }
    if (minimum < maximum) v = std::clamp(v, minimum, maximum);
    return v;
}

const signal* message::find(std::string_view n) const
{
    for (const auto& s : signals)
        if (s.name == n) return &s;
    return nullptr;
}

const message* database::find(std::uint32_t id, bool extended) const
{
    for (const auto& m : messages)
        if (m.id == id && m.extended == extended) return &m;
    return nullptr;
}

const message* database::find(std::string_view n) const
{
    for (const auto& m : messages)
        if (m.name == n) return &m;
    return nullptr;
}

bool database::has_node(std::string_view node) const { return std::find(nodes.begin(), nodes.end(), node) != nodes.end(); }

database parse(std::string_view text, const std::filesystem::path& source) { return parser(text, source).run(); }

database load(const std::filesystem::path& file)
{
    std::ifstream in(file, std::ios::binary);
    if (!in) throw error("cannot read the DBC file " + file.string() + " (does it exist?)");
    std::ostringstream s;
    s << in.rdbuf();
    return parse(s.str(), file);
}

std::uint64_t extract_raw(const signal& s, const frame_data& data)
{
    const std::uint64_t word = s.order == byte_order::intel ? little_endian(data) : big_endian(data);
    return (word >> lsb_shift(s)) & mask_of(s.length);
}

void insert_raw(const signal& s, std::uint64_t raw, frame_data& data)
{
    const unsigned shift = lsb_shift(s);
    const std::uint64_t mask = mask_of(s.length) << shift;
    if (s.order == byte_order::intel)
        store_little_endian((little_endian(data) & ~mask) | ((raw << shift) & mask), data);
    else
        store_big_endian((big_endian(data) & ~mask) | ((raw << shift) & mask), data);
}

} // namespace adas::vp::dbc
