// SHA-256 against the digests of FIPS 180-4's examples and of the NIST test vectors
// (empty, 448-bit and 896-bit messages, one million 'a'), plus the padding boundaries 55/56/63/64
// bytes against the system's sha256sum when it exists (coreutils; skipped otherwise).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "mdnpg/verify/sha256.hpp"

namespace mdnpg::verify {
namespace {

TEST(Sha256, StandardVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(
      sha256_hex("abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmnoijklmnopjklmnopqklmnopqrlmnopqrs"
                 "mnopqrstnopqrstu"),
      "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, PaddingBoundariesAgainstSha256sum) {
  if (std::system("command -v sha256sum > /dev/null 2>&1") != 0) GTEST_SKIP() << "no sha256sum";
  for (std::size_t len : {55u, 56u, 57u, 63u, 64u, 65u, 119u, 120u, 128u}) {
    std::string s;
    for (std::size_t i = 0; i < len; ++i) s += static_cast<char>('!' + (i * 7) % 90);
    const std::string path = testing::TempDir() + "sha256_case.txt";
    std::ofstream(path, std::ios::binary) << s;
    std::unique_ptr<FILE, int (*)(FILE*)> p(popen(("sha256sum " + path).c_str(), "r"), pclose);
    ASSERT_TRUE(p);
    char buf[65] = {};
    ASSERT_EQ(std::fread(buf, 1, 64, p.get()), 64u);
    EXPECT_EQ(sha256_hex(s), std::string(buf)) << "length " << len;
    EXPECT_EQ(sha256_file(path), std::string(buf));
  }
  // Negative control: one changed byte changes the digest.
  EXPECT_NE(sha256_hex("abd"), sha256_hex("abc"));
}

}  // namespace
}  // namespace mdnpg::verify
