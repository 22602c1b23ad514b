#include "adas/fip/frame.h"

#include <array>
#include <cstring>

namespace adas::fip {
namespace {

constexpr char hex_digits[] = "0123456789abcdef";

constexpr std::array<bool, 256> make_escape_table()
{
    std::array<bool, 256> t{};
    t['$'] = t['#'] = t['}'] = t['*'] = true;
    return t;
}
constexpr std::array<bool, 256> escaped = make_escape_table();

// Lowercase only, as the encoder writes them: then every single-bit error in a frame is detected (an uppercase
// digit would be a bit-5 flip of a lowercase one).
int hex_value(unsigned char c) noexcept
{
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    return -1;
}

std::string hex_byte(unsigned v)
{
    return {hex_digits[(v >> 4) & 0xf], hex_digits[v & 0xf]};
}

// A byte for a message: printable as 'c', otherwise 0xNN.
std::string describe_byte(unsigned char c)
{
    if (c >= 0x20 && c < 0x7f) return std::string("'") + static_cast<char>(c) + "'";
    return "0x" + hex_byte(c);
}

} // namespace

bool needs_escape(unsigned char byte) noexcept { return escaped[byte]; }

void append_frame(std::string& out, std::string_view payload)
{
    if (payload.size() > max_payload_size)
        throw frame_error("FIP frame payload of " + std::to_string(payload.size()) + " bytes exceeds the limit of " +
                          std::to_string(max_payload_size) + " bytes");
    // Typical payloads have few special bytes: reserve for none, let append grow in the rare other case.
    out.reserve(out.size() + payload.size() + 4);
    out.push_back('$');
    unsigned sum = 0;
    const char* p = payload.data();
    const char* const end = p + payload.size();
    while (p < end) {
        // Copy the run of ordinary bytes in one append.
        const char* run = p;
        unsigned run_sum = 0;
        while (p < end && !escaped[static_cast<unsigned char>(*p)]) run_sum += static_cast<unsigned char>(*p++);
        out.append(run, static_cast<std::size_t>(p - run));
        sum += run_sum;
        if (p < end) {
            const char e = static_cast<char>(*p++ ^ 0x20);
            out.push_back('}');
            out.push_back(e);
            sum += static_cast<unsigned char>('}') + static_cast<unsigned char>(e);
        }
    }
    out.push_back('#');
    out.push_back(hex_digits[(sum >> 4) & 0xf]);
    out.push_back(hex_digits[sum & 0xf]);
}

std::string encode_frame(std::string_view payload)
{
    std::string out;
    append_frame(out, payload);
    return out;
}

frame_decoder::frame_decoder(std::size_t max_payload) : max_payload_(max_payload) {}

std::string_view frame_decoder::payload() const noexcept
{
    return state_ == state::complete ? std::string_view(payload_) : std::string_view();
}

void frame_decoder::take(std::string& out)
{
    out.clear();
    out.swap(payload_);
    payload_.clear();
    state_ = state::idle;
    partial_ = 0;
}

void frame_decoder::reset() noexcept
{
    state_ = state::idle;
    payload_.clear();
    sum_ = 0;
    received_ = 0;
    partial_ = 0;
    offset_ = 0;
    failure_.clear();
}

void frame_decoder::fail(std::string message)
{
    state_ = state::failed;
    failure_ = "bad FIP frame: " + std::move(message);
    throw frame_error(failure_);
}

std::size_t frame_decoder::feed(std::string_view bytes)
{
    if (state_ == state::failed) throw frame_error(failure_);
    std::size_t i = 0;
    const std::size_t n = bytes.size();
    const auto at = [&] { return " at stream byte " + std::to_string(offset_ + i); };
    while (i < n && state_ != state::complete) {
        const auto c = static_cast<unsigned char>(bytes[i]);
        switch (state_) {
        case state::idle:
            if (c != '$')
                fail("garbage before '$': got " + describe_byte(c) + at() + " (the peer is not speaking FIP, or a"
                     " previous frame was corrupted)");
            state_ = state::payload;
            payload_.clear();
            sum_ = 0;
            partial_ = 1;
            ++i;
            break;
        case state::payload: {
            // Consume the run of ordinary bytes in one append.
            const std::size_t run = i;
            unsigned run_sum = 0;
            while (i < n) {
                const auto b = static_cast<unsigned char>(bytes[i]);
                if (escaped[b]) break;
                run_sum += b;
                ++i;
            }
            if (i > run) {
                if (payload_.size() + (i - run) > max_payload_)
                    fail("oversize: the payload exceeds the limit of " + std::to_string(max_payload_) + " bytes" +
                         at());
                payload_.append(bytes.data() + run, i - run);
                sum_ = static_cast<std::uint8_t>(sum_ + run_sum);
                partial_ += i - run;
            }
            if (i == n) break;
            const auto b = static_cast<unsigned char>(bytes[i]);
            if (b == '#') state_ = state::checksum_hi;
            else if (b == '}') state_ = state::escape, sum_ = static_cast<std::uint8_t>(sum_ + b);
            else if (b == '$') fail("unescaped '$' inside a payload" + at() + " (a truncated frame followed by another?)");
            else fail("unescaped '*' inside a payload" + at() + " (FIP has no run-length encoding)");
            ++partial_;
            ++i;
            break;
        }
        case state::escape: {
            const auto decoded = static_cast<unsigned char>(c ^ 0x20);
            if (!escaped[decoded])
                fail("bad escape: '}' followed by " + describe_byte(c) + at() +
                     " (only $ # } * are escaped, as '}' + byte XOR 0x20)");
            if (payload_.size() + 1 > max_payload_)
                fail("oversize: the payload exceeds the limit of " + std::to_string(max_payload_) + " bytes" + at());
            payload_.push_back(static_cast<char>(decoded));
            sum_ = static_cast<std::uint8_t>(sum_ + c);
            state_ = state::payload;
            ++partial_;
            ++i;
            break;
        }
        case state::checksum_hi:
        case state::checksum_lo: {
            const int v = hex_value(c);
            if (v < 0) fail("bad checksum digit " + describe_byte(c) + at() + " (two lowercase hex digits follow '#')");
            if (state_ == state::checksum_hi) {
                received_ = static_cast<std::uint8_t>(v << 4);
                state_ = state::checksum_lo;
                ++partial_;
                ++i;
            } else {
                received_ = static_cast<std::uint8_t>(received_ | v);
                if (received_ != sum_)
                    fail("bad checksum: expected " + hex_byte(sum_) + " (sum of the " +
                         std::to_string(payload_.size()) + "-byte payload), got " + hex_byte(received_) +
                         " in the frame ending" + at());
                ++i;
                state_ = state::complete;
                partial_ = 0;
            }
            break;
        }
        case state::complete:
        case state::failed:
            break;
        }
    }
    offset_ += i;
    return i;
}

} // namespace adas::fip
