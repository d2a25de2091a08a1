// libFuzzer target: the readers of the search index's blobs (a packed MRG
// unpacked and prepared, the compact range sums and a bound with them).
// Anything but InputError, a crash, a hang or a sanitizer report is a bug.

#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "common/error.h"
#include "match/bound.h"
#include "match/packed.h"

namespace {

// The default preset's bound path: the drift credit with the reach caps,
// which read both sides' R-edge counts (compact sums version 2).
topomatch::MatchOptions drift_options() {
  topomatch::MatchOptions o;
  o.drift_credit = true;
  o.drift_reach = 1.0 / 64;
  o.bin_weight = 0.5;
  return o;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
  try {
    const topomatch::PackedMrg packed = topomatch::PackedMrg::from_bytes(bytes, "fuzz");
    const topomatch::PreparedMrg prepared = packed.prepare("fuzz");
    const topomatch::RangeSums sums = topomatch::range_sums(prepared);
    (void)topomatch::similarity_upper_bound(sums, topomatch::CompactRangeSums(sums), topomatch::MatchOptions{});
    (void)topomatch::similarity_upper_bound(sums, topomatch::CompactRangeSums(sums), drift_options());
  } catch (const topomatch::InputError&) {}
  try {
    const topomatch::CompactRangeSums sums = topomatch::CompactRangeSums::from_bytes(bytes, "fuzz");
    topomatch::RangeSums query;  // a query with every cell of the sums, so that each value is read
    for (std::size_t c = 0; c < sums.cell_count(); ++c) {
      const std::uint32_t key = sums.key(c), level = static_cast<std::uint32_t>(std::bit_width(key + 1u)) - 1;
      query.push_back({level, key + 1 - (1u << level), 1.0, 1.0, std::vector<double>(sums.bin_count(), 1.0), 1});
    }
    (void)topomatch::similarity_upper_bound(query, sums, topomatch::MatchOptions{});
    const topomatch::MatchOptions drift = drift_options();
    (void)topomatch::similarity_upper_bound(query, sums, drift);
    (void)topomatch::QueryBound(query, drift)(sums);
  } catch (const topomatch::InputError&) {}
  return 0;
}
