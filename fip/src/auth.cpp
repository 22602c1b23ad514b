#include "adas/fip/auth.h"

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>
#include <openssl/rand.h>
#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

#include "adas/core/error.h"

namespace adas::fip {

nonce random_nonce()
{
    nonce n{};
    if (RAND_bytes(n.data(), static_cast<int>(n.size())) != 1)
        throw adas::error("FIP: the random number generator failed (OpenSSL RAND_bytes); cannot authenticate");
    return n;
}

std::string random_secret() { return to_hex(random_nonce()); }

proof hmac_sha256(std::string_view key, std::string_view message)
{
    proof p{};
    unsigned int len = 0;
    if (!HMAC(EVP_sha256(), key.data(), static_cast<int>(key.size()),
              reinterpret_cast<const unsigned char*>(message.data()), message.size(), p.data(), &len) ||
        len != p.size())
        throw adas::error("FIP: HMAC-SHA256 failed (OpenSSL)");
    return p;
}

namespace {

proof labelled_proof(std::string_view label, std::string_view secret, const nonce& adapter, const nonce& tool)
{
    std::string m(label);
    m.append(reinterpret_cast<const char*>(adapter.data()), adapter.size());
    m.append(reinterpret_cast<const char*>(tool.data()), tool.size());
    return hmac_sha256(secret, m);
}

} // namespace

proof tool_proof(std::string_view secret, const nonce& adapter, const nonce& tool)
{
    return labelled_proof("FIP2 tool", secret, adapter, tool);
}

proof adapter_proof(std::string_view secret, const nonce& adapter, const nonce& tool)
{
    return labelled_proof("FIP2 adapter", secret, adapter, tool);
}

bool same_proof(const proof& a, const proof& b) noexcept { return CRYPTO_memcmp(a.data(), b.data(), a.size()) == 0; }

std::string read_secret_file(const std::filesystem::path& file)
{
    const std::string where = "FIP secret file " + file.string();
    struct stat st{};
    if (::stat(file.c_str(), &st) != 0)
        throw adas::error(where + ": " + std::strerror(errno) + " (create it with e.g. `head -c 32 /dev/urandom | "
                          "base64 > FILE; chmod 600 FILE` and give the same file to the tool and the FMU)");
    if (st.st_mode & 077)
        throw adas::error(where + " is readable or writable by group or others (mode " +
                          std::to_string((st.st_mode >> 6) & 7) + std::to_string((st.st_mode >> 3) & 7) +
                          std::to_string(st.st_mode & 7) + "): chmod 600 it");
    std::ifstream in(file, std::ios::binary);
    std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof()) throw adas::error(where + ": cannot be read");
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
    if (s.size() < min_secret_size)
        throw adas::error(where + " holds " + std::to_string(s.size()) + " bytes; a secret needs at least " +
                          std::to_string(min_secret_size) + " (e.g. `head -c 32 /dev/urandom | base64`)");
    return s;
}

} // namespace adas::fip
