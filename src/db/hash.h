#pragma once
// Content hash of model files, so that `topomatch index` can skip unchanged
// files (docs/database.md). SHA-256 as specified in FIPS 180-4.

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

namespace topomatch {

/// Incremental SHA-256.
class Sha256 {
public:
  Sha256();
  void update(std::span<const std::uint8_t> bytes);
  /// The 32-byte digest; the object must not be updated afterwards.
  std::array<std::uint8_t, 32> finish();

private:
  void block(const std::uint8_t* p);
  std::array<std::uint32_t, 8> h_;
  std::array<std::uint8_t, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t length_ = 0;
};

/// Lower-case hex SHA-256 of `bytes` (64 characters).
std::string sha256_hex(std::span<const std::uint8_t> bytes);

/// Lower-case hex SHA-256 of the file's raw bytes (compressed files are hashed
/// as stored). Throws InputError naming the file if it cannot be read.
std::string sha256_file(const std::filesystem::path& path);

}  // namespace topomatch
