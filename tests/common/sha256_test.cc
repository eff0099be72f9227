#include "src/common/sha256.h"

#include <gtest/gtest.h>

#include <fstream>

#include "src/common/error.h"

namespace proofline {
namespace {

// FIPS 180-2 Appendix B test vectors.
TEST(Sha256, MatchesFipsVectorForAbc) {
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Sha256, MatchesFipsVectorForTwoBlockMessage) {
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256, EmptyStringIsTheRfc6962EmptyRoot) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Sha256, PrefixedFormEqualsHashOfConcatenation) {
  const std::string joined = std::string(1, '\x01') + "left" + "right";
  EXPECT_EQ(sha256(0x01, "left", "right"), sha256(joined));
}

TEST(Sha256, HexRoundTrips) {
  const Sha256Digest digest = sha256("round trip");
  Sha256Digest parsed{};
  ASSERT_TRUE(from_hex(to_hex(digest), &parsed));
  EXPECT_EQ(parsed, digest);
  EXPECT_FALSE(from_hex("zz", &parsed));
  EXPECT_FALSE(from_hex(std::string(64, 'g'), &parsed));
}

TEST(Sha256, FileDigestEqualsDigestOfItsBytes) {
  const std::string path = ::testing::TempDir() + "sha256_file_test.bin";
  std::string bytes(200000, '\0');
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>(i * 7919 % 251);
  std::ofstream(path, std::ios::binary) << bytes;
  EXPECT_EQ(sha256_file_hex(path), sha256_hex(bytes));
}

TEST(Sha256, MissingFileIsAnInputErrorNamingIt) {
  try {
    sha256_file_hex("/nonexistent/agent");
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent/agent"), std::string::npos);
  }
}

}  // namespace
}  // namespace proofline
