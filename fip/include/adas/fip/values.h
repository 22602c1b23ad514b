#pragma once
/// FIP payload text: scalar values, value lists, value-reference lists, escaped text fields, and a cursor that
/// parses payloads with precise errors. Grammar: fip/PROTOCOL.md, section "Values".
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "adas/core/error.h"

namespace adas::fip {

/// An FMI 2.0 value reference (fmi2ValueReference).
using value_reference = std::uint32_t;

/// The four FMI 2.0 base types as they travel (Enumeration travels as Integer). The enumerator's value is the type
/// letter used on the wire.
enum class value_type : char { real = 'r', integer = 'i', boolean = 'b', string = 's' };

/// The wire letter of `t`: 'r', 'i', 'b' or 's'.
constexpr char type_letter(value_type t) noexcept { return static_cast<char>(t); }
/// The type of a wire letter, or nullopt.
std::optional<value_type> type_from_letter(char letter) noexcept;
/// The FMI name of `t`: "Real", "Integer", "Boolean", "String".
std::string_view type_name(value_type t) noexcept;

/// A payload that does not follow the grammar. The message names what was expected, the byte position and shows
/// the payload (shortened around the position when long), e.g.
/// `bad FIP payload: expected a Real at byte 5 of "cstepx"`.
class grammar_error : public adas::error {
public:
    using adas::error::error;
};

// --- Writing scalars (append to `out`; nothing is cleared) -------------------------------------------------------

/// Shortest decimal text that reads back to the same bits (std::to_chars), e.g. `0.1`, `-2.5e-07`, `-0`, `5e-324`;
/// `inf`, `-inf`; the default quiet NaN as `nan`, its negation as `-nan`, any other NaN as `nan(<16 hex digits of
/// the IEEE-754 bits>)`, so every double round-trips bit for bit.
void append_real(std::string& out, double value);
/// Decimal, e.g. `-42`.
void append_integer(std::string& out, std::int32_t value);
/// `0` or `1`.
void append_boolean(std::string& out, bool value);
/// Two lowercase hex digits per byte (any bytes, including NUL); the empty string is empty text.
void append_string(std::string& out, std::string_view value);
/// Decimal value reference.
void append_vr(std::string& out, value_reference vr);
/// A text field (names, GUIDs, URIs, categories): printable ASCII 0x21..0x7e is kept except `% , ; : =`, every other
/// byte is `%XX` (two uppercase hex digits), so the field never contains a delimiter or a space and stays readable:
/// `x[1%2C2]`, `my%20instance`.
void append_text(std::string& out, std::string_view text);

// --- Value lists -----------------------------------------------------------------------------------------------

/// Decoded value lists, one vector per type, in wire order. clear() keeps capacity, so a reused object allocates
/// nothing per step (except for String contents).
struct value_lists {
    std::vector<std::pair<value_reference, double>> reals;
    std::vector<std::pair<value_reference, std::int32_t>> integers;
    std::vector<std::pair<value_reference, bool>> booleans;
    std::vector<std::pair<value_reference, std::string>> strings;

    void clear() noexcept;
    bool empty() const noexcept;
    /// Total number of values.
    std::size_t size() const noexcept;
};

/// Appends `;<letter><vr>=<value>,...` for each non-empty list of `lists`, in the order r, i, b, s.
/// Appends nothing when all are empty.
void append_value_lists(std::string& out, const value_lists& lists);

/// Value-reference lists, as in `cget;r0,3;b1`.
struct vr_lists {
    std::vector<value_reference> reals, integers, booleans, strings;

    void clear() noexcept;
    bool empty() const noexcept;
    std::size_t size() const noexcept;
    std::vector<value_reference>& of(value_type t) noexcept;
    const std::vector<value_reference>& of(value_type t) const noexcept;
};

/// Appends `;<letter><vr>,<vr>...` for each non-empty list, in the order r, i, b, s.
void append_vr_lists(std::string& out, const vr_lists& lists);

/// Streams one value list into `out` without an intermediate container: `;<letter>` is written before the first
/// value, `,` between values; a writer that gets no value writes nothing. Adding a value of another type than the
/// writer's throws std::logic_error (a programming error, not a protocol one).
class list_writer {
public:
    list_writer(std::string& out, value_type type) noexcept : out_(out), type_(type) {}
    void add_real(value_reference vr, double value);
    void add_integer(value_reference vr, std::int32_t value);
    void add_boolean(value_reference vr, bool value);
    void add_string(value_reference vr, std::string_view value);
    /// Values written so far.
    std::size_t count() const noexcept { return count_; }
    value_type type() const noexcept { return type_; }

private:
    void begin_entry(value_type t, value_reference vr);
    std::string& out_;
    value_type type_;
    std::size_t count_ = 0;
};

// --- Reading ---------------------------------------------------------------------------------------------------

/// Reads a payload left to right. Every read either consumes what it returns or throws grammar_error (the position
/// is then unspecified). The cursor does not own the text: it must outlive the cursor.
class cursor {
public:
    explicit cursor(std::string_view text, std::size_t position = 0) noexcept : text_(text), pos_(position) {}

    std::string_view text() const noexcept { return text_; }
    std::size_t position() const noexcept { return pos_; }
    bool at_end() const noexcept { return pos_ >= text_.size(); }
    /// The next byte, or '\0' at the end (check at_end() when NUL can occur).
    char peek() const noexcept { return at_end() ? '\0' : text_[pos_]; }
    /// The unread rest.
    std::string_view rest() const noexcept { return text_.substr(pos_ < text_.size() ? pos_ : text_.size()); }

    /// Consumes `c` if it is next.
    bool accept(char c) noexcept;
    /// Consumes `word` if it is next.
    bool accept(std::string_view word) noexcept;
    /// Consumes `c` or throws "expected 'c'".
    void expect(char c);
    /// Consumes `word` or throws "expected 'word'".
    void expect(std::string_view word);
    /// Throws "expected the end of the payload" unless at_end().
    void expect_end() const;

    /// Consumes and returns the bytes up to (not including) the first of `stops`, or to the end.
    std::string_view take_until(std::string_view stops) noexcept;
    /// Consumes and returns the rest.
    std::string_view take_rest() noexcept;

    /// A type letter r/i/b/s.
    value_type read_type();
    /// A decimal value reference (0..4294967295).
    value_reference read_vr();
    /// An unsigned decimal integer (0..2^64-1); `what` names it in the error ("a state id").
    std::uint64_t read_unsigned(std::string_view what);
    /// A Real as written by append_real (also accepts any decimal/exponent text std::from_chars reads, but no
    /// hex floats, no leading '+', no out-of-range values).
    double read_real();
    /// A 32-bit signed decimal integer; out of range is an error.
    std::int32_t read_integer();
    /// `0` or `1`.
    bool read_boolean();
    /// Hex-encoded String bytes (lowercase digits, as written) up to the next other byte, into `out` (cleared
    /// first); an odd digit count is an error.
    void read_string(std::string& out);
    std::string read_string();
    /// A text field written by append_text: stops at the first byte append_text never emits raw (`, ; : =` space,
    /// control bytes…) or the end; `%XX` is decoded; a bad `%` escape is an error.
    std::string read_text();

    /// Throws grammar_error "bad FIP payload: expected <expected> at byte <pos> of "<payload>"".
    [[noreturn]] void fail(std::string_view expected) const;

private:
    std::string_view text_;
    std::size_t pos_;
};

/// Reads value lists `;<letter><vr>=<value>,...` while the next byte is `;` and appends them to `into` (not
/// cleared). An empty list (`;r` followed by `;` or the end) is allowed. Stops before the first byte that is not
/// `;`, so the caller decides what may follow (usually expect_end()).
void read_value_lists(cursor& c, value_lists& into);
/// Reads vr lists `;<letter><vr>,<vr>...` while the next byte is `;`; appends to `into`.
void read_vr_lists(cursor& c, vr_lists& into);

} // namespace adas::fip
