// FIP frame codec: round trips over every byte value, escaping, and every kind of malformed frame.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "adas/fip/frame.h"

using namespace adas::fip;

namespace {

std::string random_payload(std::mt19937& rng, std::size_t max_len)
{
    std::uniform_int_distribution<std::size_t> len(0, max_len);
    std::uniform_int_distribution<int> byte(0, 255);
    std::string s(len(rng), '\0');
    for (char& c : s) c = static_cast<char>(byte(rng));
    return s;
}

/// Feeds `stream` in chunks of the given sizes (cycled) and returns every payload.
std::vector<std::string> decode_chunked(frame_decoder& d, std::string_view stream, const std::vector<std::size_t>& chunks)
{
    std::vector<std::string> out;
    std::size_t k = 0;
    while (!stream.empty()) {
        std::string_view piece = stream.substr(0, chunks[k++ % chunks.size()]);
        stream.remove_prefix(piece.size());
        while (!piece.empty() || d.has_frame()) {
            piece.remove_prefix(d.feed(piece));
            if (!d.has_frame()) break;
            std::string p;
            d.take(p);
            out.push_back(std::move(p));
        }
    }
    return out;
}

std::string decode_one(std::string_view stream)
{
    frame_decoder d;
    const auto all = decode_chunked(d, stream, {stream.size() + 1});
    EXPECT_EQ(all.size(), 1u);
    return all.empty() ? std::string() : all.front();
}

std::string error_of(std::string_view stream, std::size_t max = max_payload_size)
{
    frame_decoder d(max);
    try {
        decode_chunked(d, stream, {1});
    } catch (const frame_error& e) {
        return e.what();
    }
    return "(no error)";
}

} // namespace

TEST(FipFrame, KnownFrames)
{
    // 'c'+'s'+'t'+'e'+'p'+'1' = 592 = 0x250 → checksum 50 (the paper's fmi2DoStep example).
    EXPECT_EQ(encode_frame("cstep1"), "$cstep1#50");
    EXPECT_EQ(encode_frame(""), "$#00");
    // Escaped bytes: } followed by the byte XOR 0x20; the checksum covers the escaped bytes: 97+125+4+98 = 324.
    EXPECT_EQ(encode_frame("a$b"), std::string("$a}\x04" "b#44"));
    EXPECT_EQ(encode_frame("#"), std::string("$}\x03#80"));
    EXPECT_EQ(encode_frame("}"), "$}]#da");
    EXPECT_EQ(encode_frame("*"), std::string("$}\x0a#87"));
    EXPECT_EQ(decode_one("$cstep1#50"), "cstep1");
    EXPECT_EQ(decode_one("$cstep1#50"), "cstep1");
    EXPECT_EQ(decode_one("$a}\x04" "b#44"), "a$b");
}

TEST(FipFrame, ChecksumDigitsAreLowercase)
{
    // Strict, so that a flipped bit 5 of a digit ('d' → 'D') is an error like any other single-bit flip.
    EXPECT_NE(error_of("$}]#DA").find("bad checksum digit 'D'"), std::string::npos);
}

TEST(FipFrame, RoundTripRandomPayloadsOfAllByteValues)
{
    std::mt19937 rng(20240601);
    std::string all_bytes;
    for (int b = 0; b < 256; ++b) all_bytes.push_back(static_cast<char>(b));
    std::vector<std::string> payloads{all_bytes, "", "$$$$", "}}}}", "####", "****", std::string(1000, '}')};
    for (int i = 0; i < 3000; ++i) payloads.push_back(random_payload(rng, i % 10 == 0 ? 4000 : 64));

    std::string stream;
    for (const auto& p : payloads) {
        const std::string f = encode_frame(p);
        // Between '$' and '#' there is no raw special byte, so a reader can always find frame boundaries.
        const std::string_view inner = std::string_view(f).substr(1, f.size() - 4);
        for (char c : inner) ASSERT_FALSE(c == '$' || c == '#' || c == '*') << "raw special byte in a frame";
        ASSERT_EQ(decode_one(f), p);
        append_frame(stream, p); // appended, not replaced: frames batch into one buffer
    }
    // The whole stream in pieces of awkward sizes, including one byte at a time.
    for (const std::vector<std::size_t>& chunks :
         std::vector<std::vector<std::size_t>>{{1}, {2, 3, 5}, {7, 1, 4096}, {65536}, {stream.size()}}) {
        frame_decoder d;
        const auto out = decode_chunked(d, stream, chunks);
        ASSERT_EQ(out, payloads);
        EXPECT_TRUE(d.idle());
    }
}

TEST(FipFrame, FeedStopsAtTheEndOfAFrame)
{
    frame_decoder d;
    const std::string two = encode_frame("one") + encode_frame("two");
    const std::size_t used = d.feed(two);
    EXPECT_EQ(used, encode_frame("one").size());
    ASSERT_TRUE(d.has_frame());
    EXPECT_EQ(d.payload(), "one");
    EXPECT_EQ(d.feed(std::string_view(two).substr(used)), 0u) << "an untaken frame blocks further input";
    std::string p;
    d.take(p);
    EXPECT_EQ(p, "one");
    EXPECT_EQ(d.feed(std::string_view(two).substr(used)), two.size() - used);
    d.take(p);
    EXPECT_EQ(p, "two");
}

TEST(FipFrame, TruncatedFrameWaitsForMore)
{
    const std::string f = encode_frame("cstep0.002;r0=1.5");
    for (std::size_t cut = 1; cut < f.size(); ++cut) {
        frame_decoder d;
        EXPECT_EQ(d.feed(std::string_view(f).substr(0, cut)), cut);
        EXPECT_FALSE(d.has_frame());
        EXPECT_FALSE(d.idle());
        EXPECT_EQ(d.partial_bytes(), cut);
        d.feed(std::string_view(f).substr(cut));
        ASSERT_TRUE(d.has_frame()) << "cut at " << cut;
        EXPECT_EQ(d.payload(), "cstep0.002;r0=1.5");
    }
}

TEST(FipFrame, CorruptedChecksumNamesBothSums)
{
    const std::string e = error_of("$cstep1#51");
    EXPECT_NE(e.find("bad checksum: expected 50"), std::string::npos) << e;
    EXPECT_NE(e.find("got 51"), std::string::npos) << e;
    EXPECT_NE(error_of("$cstep1#5g").find("bad checksum digit 'g'"), std::string::npos);
}

TEST(FipFrame, EverySingleBitFlipIsDetected)
{
    std::mt19937 rng(7);
    int flips = 0;
    for (int i = 0; i < 400; ++i) {
        const std::string payload = random_payload(rng, 48);
        const std::string frame = encode_frame(payload);
        for (std::size_t byte = 0; byte < frame.size(); ++byte) {
            for (int bit = 0; bit < 8; ++bit) {
                std::string bad = frame;
                bad[byte] = static_cast<char>(bad[byte] ^ (1 << bit));
                // A valid frame follows: a corrupted terminator must not swallow it silently either.
                const std::string stream = bad + encode_frame("next");
                frame_decoder d;
                std::vector<std::string> got;
                bool failed = false;
                try {
                    got = decode_chunked(d, stream, {3});
                } catch (const frame_error&) {
                    failed = true;
                }
                ASSERT_TRUE(failed) << "undetected flip of bit " << bit << " of byte " << byte << " in "
                                    << ::testing::PrintToString(frame) << " → " << ::testing::PrintToString(bad)
                                    << ", decoded " << got.size() << " frames, idle " << d.idle();
                ++flips;
            }
        }
    }
    EXPECT_GT(flips, 10000);
}

TEST(FipFrame, GarbageBeforeDollar)
{
    const std::string e = error_of("x$cstep1#50");
    EXPECT_NE(e.find("garbage before '$': got 'x'"), std::string::npos) << e;
    EXPECT_NE(error_of(std::string("\x01")).find("got 0x01"), std::string::npos);
    // Garbage between two frames is also caught, at the right stream position.
    const std::string between = error_of("$cstep1#50+$cstep1#50");
    EXPECT_NE(between.find("at stream byte 10"), std::string::npos) << between;
}

TEST(FipFrame, BadEscapeAndUnescapedSpecials)
{
    EXPECT_NE(error_of("$}a#00").find("bad escape: '}' followed by 'a'"), std::string::npos);
    EXPECT_NE(error_of("$a}#00").find("bad escape"), std::string::npos);
    EXPECT_NE(error_of("$a*b#00").find("unescaped '*'"), std::string::npos);
    EXPECT_NE(error_of("$ab$cd#00").find("unescaped '$'"), std::string::npos);
}

TEST(FipFrame, Oversize)
{
    EXPECT_EQ(decode_one(encode_frame(std::string(100, 'x'))), std::string(100, 'x'));
    {
        frame_decoder d(100);
        d.feed(encode_frame(std::string(100, 'x')));
        EXPECT_TRUE(d.has_frame()) << "exactly the limit is fine";
    }
    EXPECT_NE(error_of(encode_frame(std::string(101, 'x')), 100).find("oversize"), std::string::npos);
    EXPECT_NE(error_of(encode_frame(std::string(99, 'x') + "$$"), 100).find("oversize"), std::string::npos);
    // The default limit: 16 MiB.
    EXPECT_THROW(encode_frame(std::string(max_payload_size + 1, 'x')), frame_error);
    frame_decoder d;
    const std::string big = encode_frame(std::string(max_payload_size, '#'));
    d.feed(big);
    EXPECT_TRUE(d.has_frame());
    EXPECT_EQ(d.payload().size(), max_payload_size);
}

TEST(FipFrame, AFailedDecoderStaysFailedUntilReset)
{
    frame_decoder d;
    EXPECT_THROW(d.feed("?"), frame_error);
    EXPECT_THROW(d.feed("$a#61"), frame_error);
    d.reset();
    d.feed("$a#61");
    EXPECT_TRUE(d.has_frame());
}
