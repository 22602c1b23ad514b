// FIP start-up authentication, the primitives: HMAC-SHA256 against RFC 4231, the proofs' dependence on secret,
// nonces and role, the wire form of cauth/aauth/cprove, and the shared secret file's checks.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "adas/core/error.h"
#include "adas/fip/auth.h"
#include "adas/fip/frame.h"
#include "adas/fip/protocol.h"

using namespace adas::fip;
namespace fs = std::filesystem;

TEST(FipAuth, HmacSha256MatchesRfc4231)
{
    EXPECT_EQ(to_hex(hmac_sha256(std::string(20, '\x0b'), "Hi There")),
              "b0344c61d8db38535ca8afceaf0bf12b881dc200c9833da726e9376c2e32cff7"); // test case 1
    EXPECT_EQ(to_hex(hmac_sha256("Jefe", "what do ya want for nothing?")),
              "5bdcc146bf60754e6a042426089575c75a003f089d2739839dec58b964ec3843"); // test case 2
}

TEST(FipAuth, ProofsDependOnTheSecretBothNoncesAndTheRole)
{
    const std::string secret = "0123456789abcdef0123456789abcdef";
    const nonce a = random_nonce(), t = random_nonce();
    const proof p = tool_proof(secret, a, t);
    EXPECT_TRUE(same_proof(p, tool_proof(secret, a, t)));
    EXPECT_FALSE(same_proof(p, adapter_proof(secret, a, t))) << "a tool's proof is no adapter's proof";
    EXPECT_FALSE(same_proof(p, tool_proof(secret + "x", a, t)));
    EXPECT_FALSE(same_proof(p, tool_proof(secret, t, a)));
    nonce flipped = a;
    flipped[31] ^= 1;
    EXPECT_FALSE(same_proof(p, tool_proof(secret, flipped, t)));
    proof q = p;
    q[0] ^= 0x80;
    EXPECT_FALSE(same_proof(p, q));
    // The exact construction PROTOCOL.md documents.
    std::string m = "FIP2 tool";
    m.append(reinterpret_cast<const char*>(a.data()), a.size());
    m.append(reinterpret_cast<const char*>(t.data()), t.size());
    EXPECT_TRUE(same_proof(p, hmac_sha256(secret, m)));
}

TEST(FipAuth, SecretsAndNoncesAreFresh)
{
    const std::string s = random_secret();
    EXPECT_EQ(s.size(), 64u);
    EXPECT_EQ(s.find_first_not_of("0123456789abcdef"), std::string::npos) << s;
    EXPECT_NE(s, random_secret());
    EXPECT_NE(random_nonce(), random_nonce());
}

TEST(FipAuth, WireForms)
{
    nonce n{};
    for (std::size_t k = 0; k < n.size(); ++k) n[k] = static_cast<std::uint8_t>(k * 9);
    std::string c;
    append_auth(c, n);
    EXPECT_EQ(c, "cauth" + to_hex(n));
    cursor cc(c);
    cc.expect('c');
    EXPECT_EQ(read_verb(cc), verb::auth);
    EXPECT_EQ(read_auth(cc), n);

    std::string a;
    const proof p = hmac_sha256("k", "m");
    append_auth_ack(a, {n, p});
    EXPECT_EQ(a, "aauth" + to_hex(n) + "," + to_hex(p));
    const auth_ack back = read_auth_ack(a);
    EXPECT_EQ(back.tool_nonce, n);
    EXPECT_EQ(back.tool_proof, p);

    std::string upper = a;
    upper[5] = 'A';
    EXPECT_THROW(read_auth_ack(upper), grammar_error) << "hex is lowercase only";
    EXPECT_THROW(read_auth_ack(a.substr(0, a.size() - 2)), grammar_error) << "a proof is 64 digits";
    EXPECT_THROW(read_auth_ack(a + "0"), grammar_error);

    std::string pr;
    append_prove(pr, p);
    EXPECT_EQ(pr, "cprove" + to_hex(p));
}

TEST(FipAuth, SecretFile)
{
    const fs::path dir = fs::temp_directory_path() / ("fip-auth-test-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const fs::path f = dir / "secret";
    std::ofstream(f) << "a shared secret of some length\n";
    ::chmod(f.c_str(), 0600);
    EXPECT_EQ(read_secret_file(f), "a shared secret of some length") << "trailing white space is not part of it";
    ::chmod(f.c_str(), 0644);
    try {
        read_secret_file(f);
        ADD_FAILURE() << "a file others can read is refused";
    } catch (const adas::error& e) {
        EXPECT_NE(std::string(e.what()).find("chmod 600"), std::string::npos) << e.what();
    }
    std::ofstream(f) << "short\n";
    ::chmod(f.c_str(), 0600);
    EXPECT_THROW(read_secret_file(f), adas::error);
    EXPECT_THROW(read_secret_file(dir / "missing"), adas::error);
    fs::remove_all(dir);
}

// PROTOCOL.md's example authenticates with a documented secret and nonces: its proofs must be the real ones.
TEST(FipAuth, DocumentExampleProofsAreExact)
{
    std::ifstream in(ADAS_FIP_PROTOCOL_MD);
    ASSERT_TRUE(in) << ADAS_FIP_PROTOCOL_MD;
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string doc = ss.str().substr(ss.str().find("## Example session"));
    const auto at = doc.find("FIP_SECRET=");
    ASSERT_NE(at, std::string::npos);
    const std::string secret = doc.substr(at + 11, 64);
    std::optional<nonce> na;
    std::optional<auth_ack> tool;
    std::optional<proof> pa;
    std::istringstream lines(doc);
    for (std::string line; std::getline(lines, line);) {
        const auto dollar = line.find('$');
        if (dollar == std::string::npos || !(line.starts_with("→ ") || line.starts_with("← "))) continue;
        frame_decoder d;
        d.feed(line.substr(dollar));
        if (!d.has_frame()) continue;
        const std::string payload(d.payload());
        cursor c(payload);
        if (payload.starts_with("cauth")) {
            c.expect("cauth");
            na = read_auth(c);
        } else if (payload.starts_with("aauth")) {
            tool = read_auth_ack(payload);
        } else if (payload.starts_with("cprove")) {
            c.expect("cprove");
            pa = read_prove(c);
        }
    }
    ASSERT_TRUE(na && tool && pa) << "the example shows cauth, aauth and cprove";
    EXPECT_TRUE(same_proof(tool->tool_proof, tool_proof(secret, *na, tool->tool_nonce)));
    EXPECT_TRUE(same_proof(*pa, adapter_proof(secret, *na, tool->tool_nonce)));
}
