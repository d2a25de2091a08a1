#include "geodesic/sweep.h"

#include <algorithm>
#include <cassert>
#include <cstring>
#include <iterator>

namespace topomatch {
namespace {

// One label per lane: lane-wise +, < and ?: compile to 16-wide instructions
// where the CPU has them. Rows are read and written with memcpy (one vector
// load or store), so no pointer to them changes type.
using Lanes = std::uint32_t __attribute__((vector_size(SweepDistances::kLanes * sizeof(std::uint32_t))));

// (By reference: a vector return value would get a different ABI per clone.)
[[gnu::always_inline]] inline void load(Lanes& x, const void* row) { std::memcpy(&x, row, sizeof x); }

// Recomputes the stale vertices of [begin, end), passes alternating in
// direction, until a pass changes nothing. Returns the work (SweepDistances::
// run), or more than `budget` if it stopped early. One clone per instruction set:
// the same integer operations, so the same labels, on every CPU.
__attribute__((target_clones("avx512f", "avx2", "default"))) std::uint64_t sweep(
    const std::uint32_t* offsets, const std::uint32_t* targets, const std::uint32_t* lengths, void* label_rows,
    std::uint8_t* stale, std::uint32_t begin, std::uint32_t end, std::uint64_t budget) {
  auto* const labels = static_cast<unsigned char*>(label_rows);
  constexpr std::size_t kRow = sizeof(Lanes);
  std::uint64_t work = 0;
  const std::uint64_t scan_work = (end - begin) / 16 + 1;
  bool forward = true;
  for (;;) {
    std::uint64_t changed = 0;
    auto visit = [&](std::uint32_t v) {
      if (!stale[v]) return;
      stale[v] = 0;
      ++work;
      Lanes current;
      load(current, labels + v * kRow);
      Lanes best = current;
      const std::uint32_t first = offsets[v], last = offsets[v + 1];
      for (std::uint32_t e = first; e < last; ++e) {
        Lanes through;
        load(through, labels + std::size_t{targets[e]} * kRow);
        through += lengths[e];
        best = best < through ? best : through;
      }
      // Any lane lower: OR of the lane differences, folded to one word.
      const Lanes lowered = current - best;
      std::uint64_t any = 0;
      for (unsigned k = 0; k < SweepDistances::kLanes; ++k) any |= lowered[k];
      if (any == 0) return;
      std::memcpy(labels + v * kRow, &best, kRow);
      ++changed;
      for (std::uint32_t e = first; e < last; ++e) stale[targets[e]] = 1;
    };
    if (forward)
      for (std::uint32_t v = begin; v < end; ++v) visit(v);
    else
      for (std::uint32_t v = end; v-- > begin;) visit(v);
    work += scan_work;
    if (changed == 0 || work > budget) return work;
    forward = !forward;
  }
}

}  // namespace

SweepDistances::SweepDistances(const GeodesicGraph& graph)
    : graph_(graph), rows_(graph.vertex_count()), stale_(graph.vertex_count(), 0) {
  for (std::uint32_t len : graph.lengths) longest_ = std::max(longest_, len);
  usable_ = longest_ < (std::uint32_t{1} << 31);
}

bool SweepDistances::run(std::span<const std::uint32_t> sources, std::uint32_t begin, std::uint32_t end,
                         std::uint64_t max_work) {
  assert(!sources.empty() && sources.size() <= kLanes && begin <= end && end <= rows_.size());
  work_ = 0;
  if (!usable_) return false;
  Row unreached;
  std::fill(std::begin(unreached.label), std::end(unreached.label), kSweepUnreached);
  std::fill(rows_.begin() + begin, rows_.begin() + end, unreached);
  std::fill(stale_.begin() + begin, stale_.begin() + end, std::uint8_t{0});
  const std::uint32_t* const offsets = graph_.offsets.data();
  const std::uint32_t* const targets = graph_.targets.data();
  for (unsigned k = 0; k < sources.size(); ++k) {
    const std::uint32_t s = sources[k];
    assert(s >= begin && s < end);
    rows_[s].label[k] = 0;
    for (std::uint32_t e = offsets[s]; e < offsets[s + 1]; ++e) stale_[targets[e]] = 1;
  }
  work_ =
      sweep(offsets, targets, graph_.lengths.data(), rows_.data(), stale_.data(), begin, end, max_work);
  if (work_ > max_work) return false;
  // A distance of 2^31 - 1 or more would read as unreached (labels are capped
  // there): if the largest label plus the longest edge stays below, none is.
  std::uint32_t largest = 0;
  for (std::uint32_t v = begin; v < end; ++v)
    for (std::uint32_t label : rows_[v].label)
      if (label != kSweepUnreached) largest = std::max(largest, label);
  return std::uint64_t{largest} + longest_ < kSweepUnreached;
}

}  // namespace topomatch
