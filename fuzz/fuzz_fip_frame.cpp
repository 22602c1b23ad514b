/// libFuzzer target: the FIP frame decoder (fip/include/adas/fip/frame.h) on an arbitrary byte stream.
/// The first input byte picks how the stream is cut into feed() pieces (1..16 bytes, or all at once) and whether a
/// small payload limit is set, so split frames and the oversize path are covered. Invariant: every decoded frame,
/// encoded again, is byte for byte the frame that was read (the encoding is canonical), and decodes to itself.
#include <cstddef>
#include <cstdint>
#include <string>

#include "adas/fip/frame.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    if (size == 0) return 0;
    const unsigned mode = data[0];
    std::string_view stream = adas::fuzz::as_text(data + 1, size - 1);
    const std::size_t piece = (mode & 0x0f) == 0 ? stream.size() : (mode & 0x0f);
    adas::fip::frame_decoder decoder((mode & 0x10) ? 64 : adas::fip::max_payload_size);
    return adas::fuzz::reject_adas_errors([&] {
        std::string payload;
        std::size_t frame_start = 0, pos = 0;
        while (pos < stream.size()) {
            const std::size_t n = decoder.feed(stream.substr(pos, std::min(piece, stream.size() - pos)));
            pos += n;
            if (!decoder.has_frame()) {
                if (n == 0) adas::fuzz::invariant_failed("feed() consumed nothing without a complete frame");
                continue;
            }
            decoder.take(payload);
            const std::string_view read = stream.substr(frame_start, pos - frame_start);
            frame_start = pos;
            const std::string again = adas::fip::encode_frame(payload);
            if (again != read) adas::fuzz::invariant_failed("a decoded frame does not encode to the bytes read");
            adas::fip::frame_decoder check;
            if (check.feed(again) != again.size() || !check.has_frame() || check.payload() != payload)
                adas::fuzz::invariant_failed("an encoded frame does not decode to its payload");
        }
    });
}
