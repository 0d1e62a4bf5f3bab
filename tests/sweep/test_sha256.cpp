#include "es/sweep/sha256.hpp"

#include <gtest/gtest.h>

namespace es::sweep {
namespace {

// FIPS 180-2 appendix B test vectors.
TEST(Sha256, FipsVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, PiecewiseUpdatesEqualOneShot) {
  std::string message;
  for (int i = 0; i < 300; ++i) message += static_cast<char>('A' + i % 50);
  for (std::size_t split : {0u, 1u, 55u, 56u, 63u, 64u, 65u, 200u, 300u}) {
    Sha256 hash;
    hash.update(std::string_view(message).substr(0, split));
    hash.update(std::string_view(message).substr(split));
    const auto digest = hash.finish();
    std::string hex;
    for (const auto byte : digest) {
      static const char* digits = "0123456789abcdef";
      hex += digits[byte >> 4];
      hex += digits[byte & 0xf];
    }
    EXPECT_EQ(hex, sha256_hex(message)) << "split at " << split;
  }
}

}  // namespace
}  // namespace es::sweep
