#pragma once
// One index result as bytes, for building a model on one machine and
// committing it on another (the Python module's distributed driver,
// docs/scale.md). Format "TMIO" version 1, little-endian:
//   magic "TMIO", u32 version, u8 flags (1 skipped, 2 repaired, 4 ok),
//   the record's text fields path, name, hash, error (u64 length + UTF-8),
//   u64 size, the MeshStats fields in for_each_field order (u64, area f64),
//   u64 rnodes, f64 build_ms, the blobs mrg, d2, search_sums, search_mrg
//   (u64 length + bytes), then a CRC32 of everything before it.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "db/index.h"

namespace topomatch {

/// Version written by encode_index_outcome.
inline constexpr std::uint32_t index_outcome_version = 1;

/// The bytes of `outcome` (the format above). Size: about the record's blobs plus 150 bytes.
std::vector<std::byte> encode_index_outcome(const IndexOutcome& outcome);

/// Inverse of encode_index_outcome. Checks magic, version, every length
/// against the bytes left, that nothing follows, and the CRC32. Throws
/// InputError("<what>: <reason>") otherwise. The blobs themselves are
/// checked by check_record (db/index.h) before a commit.
IndexOutcome decode_index_outcome(std::span<const std::byte> bytes, const std::string& what = "index result");

}  // namespace topomatch
