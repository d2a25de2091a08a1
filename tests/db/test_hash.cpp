#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "common/error.h"
#include "db/hash.h"
#include "testing/testing.h"

namespace topomatch {
namespace {

std::span<const std::uint8_t> bytes_of(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

TEST(Sha256, KnownVectors) {
  EXPECT_EQ(sha256_hex(bytes_of("")), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex(bytes_of("abc")), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex(bytes_of("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq")),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256, IncrementalEqualsOneShotAcrossBlockBoundaries) {
  std::string text;
  for (int i = 0; i < 1000; ++i) text += char('a' + i % 26);
  std::string whole = sha256_hex(bytes_of(text));
  for (std::size_t chunk : {1u, 7u, 55u, 56u, 63u, 64u, 65u, 300u}) {
    Sha256 h;
    for (std::size_t i = 0; i < text.size(); i += chunk) h.update(bytes_of(text.substr(i, chunk)));
    auto d = h.finish();
    std::string hex;
    for (auto b : d) hex += "0123456789abcdef"[b >> 4], hex += "0123456789abcdef"[b & 15];
    EXPECT_EQ(hex, whole) << "chunk " << chunk;
  }
}

TEST(Sha256, FileHashMatchesBytesAndMissingFileThrows) {
  auto dir = testing::scratch_dir();
  std::string text(200000, 'x');
  text[12345] = 'y';
  { std::ofstream(dir / "f.bin", std::ios::binary) << text; }
  EXPECT_EQ(sha256_file(dir / "f.bin"), sha256_hex(bytes_of(text)));
  EXPECT_THROW(sha256_file(dir / "missing.bin"), InputError);
}

}  // namespace
}  // namespace topomatch
