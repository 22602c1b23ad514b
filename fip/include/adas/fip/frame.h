#pragma once
/// FIP frames: `$<escaped payload>#<checksum>`, the framing of GDB's remote serial protocol in no-ack mode.
/// See fip/PROTOCOL.md, section "Frames". Encoding and decoding never allocate per byte.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "adas/core/error.h"

namespace adas::fip {

/// The largest payload (after unescaping) a frame may carry: 16 MiB. Larger frames are a protocol error.
inline constexpr std::size_t max_payload_size = 16u * 1024u * 1024u;

/// A malformed frame (bad checksum, bad escape, garbage between frames, oversize). The byte stream cannot be
/// re-synchronised after it: the connection that produced it is unusable.
class frame_error : public adas::error {
public:
    using adas::error::error;
};

/// True for the bytes that are escaped inside a payload: `$`, `#`, `}` and `*`.
bool needs_escape(unsigned char byte) noexcept;

/// Appends the complete frame of `payload` (any bytes, including NUL) to `out`, which is not cleared, so frames can
/// be batched into one buffer and sent with one write. Escapes `$ # } *` as `}` + (byte XOR 0x20); the checksum
/// is the modulo-256 sum of the escaped payload bytes as two lowercase hex digits.
/// Throws frame_error if payload is longer than max_payload_size.
void append_frame(std::string& out, std::string_view payload);

/// The frame of `payload` as a new string (convenience for tests and one-off messages).
std::string encode_frame(std::string_view payload);

/// Incremental frame decoder: feed it the bytes of a stream in pieces of any size; it yields one payload at a time.
///
/// Usage:
/// ```
///   while (!bytes.empty()) {
///       bytes.remove_prefix(decoder.feed(bytes));   // consumes up to the end of one frame
///       if (decoder.has_frame()) { decoder.take(payload); handle(payload); }
///   }
/// ```
/// The payload buffer is reused: after warm-up, decoding allocates nothing.
/// Any violation throws frame_error with what was wrong and at which byte of the stream; the decoder then stays
/// failed (every later feed() throws the same message) until reset().
class frame_decoder {
public:
    /// `max_payload` limits the decoded payload; a longer frame throws frame_error as soon as the limit is passed.
    explicit frame_decoder(std::size_t max_payload = max_payload_size);

    /// Consumes bytes from `bytes` until one frame is complete or the bytes run out, and returns how many bytes it
    /// consumed (so the bytes after a complete frame stay with the caller). While a complete frame has not been
    /// taken, feed() consumes nothing and returns 0.
    /// Throws frame_error: byte other than `$` between frames ("garbage before '$'"), `$` inside a payload,
    /// an unescaped `*`, an escape `}` not followed by one of the four escaped bytes XOR 0x20 ("bad escape"),
    /// a checksum digit that is not lowercase hex (so every single-bit error is detected), a checksum mismatch ("bad checksum: expected xx, got yy" where expected is the sum
    /// of the received payload and got is the frame's), a payload longer than the limit ("oversize").
    std::size_t feed(std::string_view bytes);

    /// A complete frame is ready for take().
    bool has_frame() const noexcept { return state_ == state::complete; }
    /// The completed payload (valid until take(), feed() or reset()); empty unless has_frame().
    std::string_view payload() const noexcept;
    /// Moves the completed payload into `out` (swapping buffers, so both keep their capacity) and starts the next
    /// frame. Precondition: has_frame().
    void take(std::string& out);

    /// True between frames: no partial frame is buffered (used to tell "peer closed" from "peer closed mid-frame").
    bool idle() const noexcept { return state_ == state::idle; }
    /// Bytes of the frame in progress consumed so far, including `$` (0 when idle).
    std::size_t partial_bytes() const noexcept { return partial_; }
    /// Forgets any partial frame, completed payload and failure.
    void reset() noexcept;
    /// The limit given to the constructor.
    std::size_t max_payload() const noexcept { return max_payload_; }

private:
    enum class state { idle, payload, escape, checksum_hi, checksum_lo, complete, failed };
    [[noreturn]] void fail(std::string message);

    std::size_t max_payload_;
    state state_ = state::idle;
    std::string payload_;      // decoded bytes of the current frame
    std::uint8_t sum_ = 0;     // running sum of the escaped payload bytes
    std::uint8_t received_ = 0; // checksum digits read so far
    std::size_t partial_ = 0;  // bytes of the current frame consumed
    std::uint64_t offset_ = 0; // bytes consumed since construction/reset, for messages
    std::string failure_;      // message of the failure, repeated by later feeds
};

} // namespace adas::fip
