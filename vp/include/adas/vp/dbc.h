#pragma once
/// CAN databases in (a subset of) Vector's DBC format, and packing signals into frames (docs/vp-residual-bus.md).
///
/// Read: VERSION, NS_ (skipped), BS_, BU_, BO_ with its SG_ lines, CM_ (comments of messages and signals kept),
/// BA_DEF_/BA_DEF_DEF_/BA_ (kept; GenMsgCycleTime gives a message's cycle, GenSigStartValue a signal's start
/// value), VAL_ and a list of other harmless keywords (skipped to their ';'). Multiplexed signals, float signals
/// (SIG_VALTYPE_) and unknown keywords are errors naming file:line. Signal values: physical = raw·factor + offset,
/// raw in two's complement for signed signals, Intel (@1) and Motorola (@0, Vector's start bit = MSB in the
/// sawtooth numbering) byte order, 1..64 bits.
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "adas/core/time.h"

namespace adas::vp::dbc {

/// How a signal's bits lie in the data bytes.
enum class byte_order {
    intel,    ///< @1: little endian; the start bit is the LSB
    motorola, ///< @0: big endian; the start bit is the MSB (bit 7 of byte 0 is 7, bit 0 of byte 1 is 8, ...)
};

/// The eight data bytes of a classic CAN frame.
using frame_data = std::array<std::uint8_t, 8>;

/// One signal of a message (an SG_ line).
struct signal {
    std::string name;
    unsigned start_bit = 0; ///< as written in the DBC (see byte_order)
    unsigned length = 1;    ///< bits, 1..64
    byte_order order = byte_order::intel;
    bool is_signed = false; ///< '-': two's complement raw value
    double factor = 1;
    double offset = 0;
    double minimum = 0; ///< physical range; used for clamping only when minimum < maximum
    double maximum = 0;
    std::string unit;
    std::vector<std::string> receivers;
    std::string comment;               ///< from CM_ SG_
    std::map<std::string, std::string> attributes; ///< BA_ ... SG_ values as written (strings unquoted)
    int line = 0;                      ///< where it was defined

    /// The raw bits (length bits, two's complement for signed signals) for `physical`: clamped to
    /// [minimum, maximum] when minimum < maximum, rounded to the nearest raw value (halves away from zero), then
    /// saturated to what `length` bits can hold. NaN packs as raw 0.
    std::uint64_t raw_of(double physical) const;
    /// The physical value of raw bits (sign-extended for signed signals; not clamped).
    double physical_of(std::uint64_t raw) const;
    /// The value before any frame was received: GenSigStartValue (raw) if given, else the offset (raw 0),
    /// clamped into [minimum, maximum] when minimum < maximum.
    double initial_value() const;
    /// True when every raw value maps to an integer and the signal is used like one: factor 1, offset 0.
    bool is_integer() const { return factor == 1 && offset == 0; }
    /// The bits set in the data bytes by this signal (bit p of the result = bit p%8 of byte p/8).
    std::uint64_t occupied_bits() const;
};

/// One message (a BO_ line and its signals).
struct message {
    std::uint32_t id = 0;   ///< without the extended flag
    bool extended = false;  ///< bit 31 of the DBC id: 29-bit identifier
    std::string name;
    std::uint8_t dlc = 8;
    std::string transmitter; ///< a BU_ node, or Vector__XXX (none)
    std::vector<signal> signals;
    sim_duration cycle_time{}; ///< GenMsgCycleTime; 0 = sent on change only
    std::string comment;       ///< from CM_ BO_
    std::map<std::string, std::string> attributes; ///< BA_ ... BO_ values as written
    int line = 0;

    /// The signal named `name`, or nullptr.
    const signal* find(std::string_view name) const;
};

/// One attribute definition (BA_DEF_) with its default (BA_DEF_DEF_).
struct attribute_definition {
    std::string object;        ///< "", "BU_", "BO_", "SG_" or "EV_"
    std::string type;          ///< INT, HEX, FLOAT, STRING or ENUM
    std::vector<std::string> values; ///< the ENUM's names, or the range's two bounds
    std::string default_value; ///< from BA_DEF_DEF_ (empty: none)
    int line = 0;
};

/// A whole DBC file.
struct database {
    std::filesystem::path source;
    std::string version;
    std::vector<std::string> nodes; ///< BU_
    std::vector<message> messages;  ///< in file order
    std::map<std::string, attribute_definition> attribute_definitions;

    /// The message with this identifier, or nullptr.
    const message* find(std::uint32_t id, bool extended) const;
    /// The message named `name`, or nullptr.
    const message* find(std::string_view name) const;
    /// True if `node` is in the BU_ list.
    bool has_node(std::string_view node) const;
};

/// Reads a DBC file; throws adas::error "file:line: what is wrong" for anything it cannot use.
database load(const std::filesystem::path& file);
/// Parses DBC `text`; `source` names it in messages.
database parse(std::string_view text, const std::filesystem::path& source);

/// The raw bits of `s` in `data`.
std::uint64_t extract_raw(const signal& s, const frame_data& data);
/// Writes the raw bits of `s` into `data`, leaving the other bits alone.
void insert_raw(const signal& s, std::uint64_t raw, frame_data& data);
/// The physical value of `s` in `data`.
inline double unpack(const signal& s, const frame_data& data) { return s.physical_of(extract_raw(s, data)); }
/// Writes `physical` as `s` into `data` (see signal::raw_of).
inline void pack(const signal& s, double physical, frame_data& data) { insert_raw(s, s.raw_of(physical), data); }

} // namespace adas::vp::dbc
