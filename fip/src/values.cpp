#include "adas/fip/values.h"

#include <bit>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace adas::fip {
namespace {

constexpr char lower_hex[] = "0123456789abcdef";
constexpr char upper_hex[] = "0123456789ABCDEF";
constexpr std::uint64_t default_nan_bits = 0x7ff8000000000000ull;
constexpr std::uint64_t negative_nan_bits = 0xfff8000000000000ull;

// String bytes and NaN bits are written with lowercase digits, and read back only so: one spelling per value.
int lower_hex_value(char c) noexcept
{
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    return -1;
}

// %XX in text fields: either case.
int hex_value(char c) noexcept
{
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return lower_hex_value(c);
}

// Bytes a text field keeps as they are: printable ASCII without space and the delimiters.
bool text_raw(unsigned char c) noexcept
{
    return c > 0x20 && c < 0x7f && c != '%' && c != ',' && c != ';' && c != ':' && c != '=';
}

// The payload for an error message: printable, at most ~80 bytes around `pos`.
std::string show_payload(std::string_view text, std::size_t pos)
{
    constexpr std::size_t window = 40;
    const std::size_t from = pos > window ? pos - window : 0;
    const std::size_t to = std::min(text.size(), pos + window);
    std::string s = from > 0 ? "..." : "";
    for (std::size_t i = from; i < to; ++i) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c >= 0x20 && c < 0x7f && c != '\\' && c != '"') s.push_back(static_cast<char>(c));
        else {
            s += "\\x";
            s.push_back(lower_hex[c >> 4]);
            s.push_back(lower_hex[c & 0xf]);
        }
    }
    if (to < text.size()) s += "...";
    return s;
}

} // namespace

std::optional<value_type> type_from_letter(char letter) noexcept
{
    switch (letter) {
    case 'r': return value_type::real;
    case 'i': return value_type::integer;
    case 'b': return value_type::boolean;
    case 's': return value_type::string;
    default: return std::nullopt;
    }
}

std::string_view type_name(value_type t) noexcept
{
    switch (t) {
    case value_type::real: return "Real";
    case value_type::integer: return "Integer";
    case value_type::boolean: return "Boolean";
    case value_type::string: return "String";
    }
    return "?";
}

// --- writing -----------------------------------------------------------------------------------------------------

void append_real(std::string& out, double value)
{
    if (std::isnan(value)) {
        const auto bits = std::bit_cast<std::uint64_t>(value);
        if (bits == default_nan_bits) out += "nan";
        else if (bits == negative_nan_bits) out += "-nan";
        else {
            out += "nan(";
            for (int shift = 60; shift >= 0; shift -= 4) out.push_back(lower_hex[(bits >> shift) & 0xf]);
            out.push_back(')');
        }
        return;
    }
    if (std::isinf(value)) {
        out += value < 0 ? "-inf" : "inf";
        return;
    }
    char buf[32]; // the shortest form of a double is at most 24 characters
    const auto r = std::to_chars(buf, buf + sizeof buf, value);
    out.append(buf, r.ptr);
}

void append_integer(std::string& out, std::int32_t value)
{
    char buf[16];
    const auto r = std::to_chars(buf, buf + sizeof buf, value);
    out.append(buf, r.ptr);
}

void append_boolean(std::string& out, bool value) { out.push_back(value ? '1' : '0'); }

void append_string(std::string& out, std::string_view value)
{
    const std::size_t at = out.size();
    out.resize(at + 2 * value.size());
    char* p = out.data() + at;
    for (const char ch : value) {
        const auto c = static_cast<unsigned char>(ch);
        *p++ = lower_hex[c >> 4];
        *p++ = lower_hex[c & 0xf];
    }
}

void append_vr(std::string& out, value_reference vr)
{
    char buf[16];
    const auto r = std::to_chars(buf, buf + sizeof buf, vr);
    out.append(buf, r.ptr);
}

void append_text(std::string& out, std::string_view text)
{
    for (const char ch : text) {
        const auto c = static_cast<unsigned char>(ch);
        if (text_raw(c)) out.push_back(ch);
        else {
            out.push_back('%');
            out.push_back(upper_hex[c >> 4]);
            out.push_back(upper_hex[c & 0xf]);
        }
    }
}

// --- containers --------------------------------------------------------------------------------------------------

void value_lists::clear() noexcept
{
    reals.clear();
    integers.clear();
    booleans.clear();
    strings.clear();
}

bool value_lists::empty() const noexcept
{
    return reals.empty() && integers.empty() && booleans.empty() && strings.empty();
}

std::size_t value_lists::size() const noexcept
{
    return reals.size() + integers.size() + booleans.size() + strings.size();
}

void append_value_lists(std::string& out, const value_lists& lists)
{
    list_writer r(out, value_type::real);
    for (const auto& [vr, v] : lists.reals) r.add_real(vr, v);
    list_writer i(out, value_type::integer);
    for (const auto& [vr, v] : lists.integers) i.add_integer(vr, v);
    list_writer b(out, value_type::boolean);
    for (const auto& [vr, v] : lists.booleans) b.add_boolean(vr, v);
    list_writer s(out, value_type::string);
    for (const auto& [vr, v] : lists.strings) s.add_string(vr, v);
}

void vr_lists::clear() noexcept
{
    reals.clear();
    integers.clear();
    booleans.clear();
    strings.clear();
}

bool vr_lists::empty() const noexcept
{
    return reals.empty() && integers.empty() && booleans.empty() && strings.empty();
}

std::size_t vr_lists::size() const noexcept
{
    return reals.size() + integers.size() + booleans.size() + strings.size();
}

std::vector<value_reference>& vr_lists::of(value_type t) noexcept
{
    switch (t) {
    case value_type::real: return reals;
    case value_type::integer: return integers;
    case value_type::boolean: return booleans;
    case value_type::string: break;
    }
    return strings;
}

const std::vector<value_reference>& vr_lists::of(value_type t) const noexcept
{
    return const_cast<vr_lists*>(this)->of(t);
}

void append_vr_lists(std::string& out, const vr_lists& lists)
{
    for (const value_type t : {value_type::real, value_type::integer, value_type::boolean, value_type::string}) {
        const auto& vrs = lists.of(t);
        if (vrs.empty()) continue;
        out.push_back(';');
        out.push_back(type_letter(t));
        for (std::size_t k = 0; k < vrs.size(); ++k) {
            if (k > 0) out.push_back(',');
            append_vr(out, vrs[k]);
        }
    }
}

void list_writer::begin_entry(value_type t, value_reference vr)
{
    if (t != type_)
        throw std::logic_error("fip::list_writer: a " + std::string(type_name(t)) + " value added to a " +
                               std::string(type_name(type_)) + " list");
    if (count_ == 0) {
        out_.push_back(';');
        out_.push_back(type_letter(type_));
    } else {
        out_.push_back(',');
    }
    append_vr(out_, vr);
    out_.push_back('=');
    ++count_;
}

void list_writer::add_real(value_reference vr, double value)
{
    begin_entry(value_type::real, vr);
    append_real(out_, value);
}

void list_writer::add_integer(value_reference vr, std::int32_t value)
{
    begin_entry(value_type::integer, vr);
    append_integer(out_, value);
}

void list_writer::add_boolean(value_reference vr, bool value)
{
    begin_entry(value_type::boolean, vr);
    append_boolean(out_, value);
}

void list_writer::add_string(value_reference vr, std::string_view value)
{
    begin_entry(value_type::string, vr);
    append_string(out_, value);
}

// --- reading -----------------------------------------------------------------------------------------------------

void cursor::fail(std::string_view expected) const
{
    throw grammar_error("bad FIP payload: expected " + std::string(expected) + " at byte " + std::to_string(pos_) +
                        " of \"" + show_payload(text_, pos_) + "\"");
}

bool cursor::accept(char c) noexcept
{
    if (at_end() || text_[pos_] != c) return false;
    ++pos_;
    return true;
}

bool cursor::accept(std::string_view word) noexcept
{
    if (rest().substr(0, word.size()) != word) return false;
    pos_ += word.size();
    return true;
}

void cursor::expect(char c)
{
    if (!accept(c)) fail(std::string("'") + c + "'");
}

void cursor::expect(std::string_view word)
{
    if (!accept(word)) fail("'" + std::string(word) + "'");
}

void cursor::expect_end() const
{
    if (!at_end()) fail("the end of the payload");
}

std::string_view cursor::take_until(std::string_view stops) noexcept
{
    const std::string_view r = rest();
    const std::size_t n = std::min(r.find_first_of(stops), r.size());
    pos_ += n;
    return r.substr(0, n);
}

std::string_view cursor::take_rest() noexcept
{
    const std::string_view r = rest();
    pos_ = text_.size();
    return r;
}

value_type cursor::read_type()
{
    if (const auto t = type_from_letter(peek()); t && !at_end()) {
        ++pos_;
        return *t;
    }
    fail("a type letter (r, i, b or s)");
}

value_reference cursor::read_vr()
{
    const std::string_view r = rest();
    value_reference vr = 0;
    const auto res = std::from_chars(r.data(), r.data() + r.size(), vr);
    if (res.ec != std::errc{}) fail("a value reference (0..4294967295)");
    pos_ += static_cast<std::size_t>(res.ptr - r.data());
    return vr;
}

std::uint64_t cursor::read_unsigned(std::string_view what)
{
    const std::string_view r = rest();
    std::uint64_t v = 0;
    const auto res = std::from_chars(r.data(), r.data() + r.size(), v);
    if (res.ec != std::errc{}) fail(what);
    pos_ += static_cast<std::size_t>(res.ptr - r.data());
    return v;
}

double cursor::read_real()
{
    if (accept("nan(")) {
        std::uint64_t bits = 0;
        for (int k = 0; k < 16; ++k) {
            const int v = lower_hex_value(peek());
            if (at_end() || v < 0) fail("16 hex digits of a NaN's bits");
            bits = bits << 4 | static_cast<std::uint64_t>(v);
            ++pos_;
        }
        expect(')');
        const double d = std::bit_cast<double>(bits);
        if (!std::isnan(d)) fail("the bits of a NaN");
        return d;
    }
    if (accept("nan")) return std::bit_cast<double>(default_nan_bits);
    if (accept("-nan")) return std::bit_cast<double>(negative_nan_bits);
    if (accept("inf")) return std::numeric_limits<double>::infinity();
    if (accept("-inf")) return -std::numeric_limits<double>::infinity();
    const std::string_view r = rest();
    double v = 0;
    const auto res = std::from_chars(r.data(), r.data() + r.size(), v, std::chars_format::general);
    if (res.ec == std::errc::result_out_of_range) fail("a Real within the range of a double");
    if (res.ec != std::errc{}) fail("a Real");
    pos_ += static_cast<std::size_t>(res.ptr - r.data());
    return v;
}

std::int32_t cursor::read_integer()
{
    const std::string_view r = rest();
    std::int32_t v = 0;
    const auto res = std::from_chars(r.data(), r.data() + r.size(), v);
    if (res.ec == std::errc::result_out_of_range) fail("an Integer within -2147483648..2147483647");
    if (res.ec != std::errc{}) fail("an Integer");
    pos_ += static_cast<std::size_t>(res.ptr - r.data());
    return v;
}

bool cursor::read_boolean()
{
    if (accept('0')) return false;
    if (accept('1')) return true;
    fail("a Boolean (0 or 1)");
}

void cursor::read_string(std::string& out)
{
    out.clear();
    const std::size_t start = pos_;
    while (!at_end() && lower_hex_value(text_[pos_]) >= 0) ++pos_;
    const std::size_t n = pos_ - start;
    if (n % 2 != 0) fail("an even number of lowercase hex digits in a String");
    out.resize(n / 2);
    for (std::size_t k = 0; k < n / 2; ++k)
        out[k] = static_cast<char>(lower_hex_value(text_[start + 2 * k]) << 4 | lower_hex_value(text_[start + 2 * k + 1]));
}

std::string cursor::read_string()
{
    std::string s;
    read_string(s);
    return s;
}

std::string cursor::read_text()
{
    std::string s;
    while (!at_end()) {
        const char c = text_[pos_];
        if (c == '%') {
            const int hi = pos_ + 1 < text_.size() ? hex_value(text_[pos_ + 1]) : -1;
            const int lo = pos_ + 2 < text_.size() ? hex_value(text_[pos_ + 2]) : -1;
            if (hi < 0 || lo < 0) fail("two hex digits after '%' in a text field");
            s.push_back(static_cast<char>(hi << 4 | lo));
            pos_ += 3;
        } else if (text_raw(static_cast<unsigned char>(c))) {
            s.push_back(c);
            ++pos_;
        } else {
            break;
        }
    }
    return s;
}

void read_value_lists(cursor& c, value_lists& into)
{
    std::string text;
    while (c.accept(';')) {
        const value_type t = c.read_type();
        if (c.at_end() || c.peek() == ';') continue; // an empty list
        do {
            const value_reference vr = c.read_vr();
            c.expect('=');
            switch (t) {
            case value_type::real: into.reals.emplace_back(vr, c.read_real()); break;
            case value_type::integer: into.integers.emplace_back(vr, c.read_integer()); break;
            case value_type::boolean: into.booleans.emplace_back(vr, c.read_boolean()); break;
            case value_type::string:
                c.read_string(text);
                into.strings.emplace_back(vr, text);
                break;
            }
        } while (c.accept(','));
    }
}

void read_vr_lists(cursor& c, vr_lists& into)
{
    while (c.accept(';')) {
        auto& vrs = into.of(c.read_type());
        if (c.at_end() || c.peek() == ';') continue;
        do vrs.push_back(c.read_vr());
        while (c.accept(','));
    }
}

} // namespace adas::fip
