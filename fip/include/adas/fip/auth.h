#pragma once
/// FIP start-up authentication (fip/PROTOCOL.md, "Authentication"): a secret both ends know, never sent; each end
/// proves it knows it by an HMAC-SHA256 over two fresh random nonces, one from each end, so a peer that connects to
/// (or accepts) a FIP socket learns nothing it could replay. Crypto and randomness come from OpenSSL's libcrypto.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace adas::fip {

/// Bytes of a nonce and of a proof (an HMAC-SHA256).
inline constexpr std::size_t nonce_size = 32;
inline constexpr std::size_t proof_size = 32;
using nonce = std::array<std::uint8_t, nonce_size>;
using proof = std::array<std::uint8_t, proof_size>;

/// The shortest secret accepted (bytes).
inline constexpr std::size_t min_secret_size = 16;

/// A fresh nonce from the operating system's generator (OpenSSL RAND_bytes); throws adas::error if it fails.
nonce random_nonce();
/// A fresh secret for one launched tool: 32 random bytes as 64 lowercase hex digits (the key is this text).
std::string random_secret();

/// HMAC-SHA256 of `message` with `key` (RFC 2104).
proof hmac_sha256(std::string_view key, std::string_view message);
/// The tool's answer to the challenge: HMAC-SHA256(secret, "FIP2 tool" || adapter nonce || tool nonce).
proof tool_proof(std::string_view secret, const nonce& adapter, const nonce& tool);
/// The adapter's proof: HMAC-SHA256(secret, "FIP2 adapter" || adapter nonce || tool nonce). The two labels differ,
/// so neither end's proof can be reflected back as the other's.
proof adapter_proof(std::string_view secret, const nonce& adapter, const nonce& tool);
/// Compares in constant time (no early exit an attacker could time).
bool same_proof(const proof& a, const proof& b) noexcept;

/// Lowercase hex of `a` (inline: the codec, protocol.cpp, uses it without the crypto).
template <std::size_t N>
std::string to_hex(const std::array<std::uint8_t, N>& a)
{
    constexpr char digits[] = "0123456789abcdef";
    std::string s;
    s.reserve(2 * N);
    for (const std::uint8_t b : a) {
        s.push_back(digits[b >> 4]);
        s.push_back(digits[b & 15]);
    }
    return s;
}

/// The shared secret of a tool started by hand (--fip-listen) and its FMU: the file's bytes without trailing
/// white space. Throws adas::error naming the file when it cannot be read, is readable by group or others (chmod
/// 600 it), or is shorter than min_secret_size.
std::string read_secret_file(const std::filesystem::path& file);

} // namespace adas::fip
