#include "geodesic/sweep.h"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <cstring>
#include <iterator>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "common/huge_pages.h"

namespace topomatch {
namespace {

// One label per lane: lane-wise +, < and ?: compile to 16-wide instructions
// where the CPU has them. Rows are read and written with memcpy (one vector
// load or store), so no pointer to them changes type.
using Lanes = std::uint32_t __attribute__((vector_size(SweepDistances::kLanes * sizeof(std::uint32_t))));

using Words = std::uint64_t __attribute__((vector_size(sizeof(Lanes))));
static_assert(sizeof(Lanes) == 64, "the OR fold below assumes 8 words");

std::uint32_t longest_length(const GeodesicGraph& graph) {
  return graph.lengths.empty() ? 0 : *std::max_element(graph.lengths.begin(), graph.lengths.end());
}

// Whether a run was told to give up (checked between passes).
inline bool abandoned(const std::atomic<bool>* keep_going) {
  return keep_going != nullptr && !keep_going->load(std::memory_order_relaxed);
}

// (By reference: a vector return value would get a different ABI per clone.)
[[gnu::always_inline]] inline void load(Lanes& x, const void* row) { std::memcpy(&x, row, sizeof x); }

// Whether any lane is non-zero: an OR fold in three shuffles (a loop over
// the lanes compiles to 16 scalar extracts).
[[gnu::always_inline]] inline bool any_lane(const Lanes& x) {
  Words w = reinterpret_cast<const Words&>(x);
  w |= __builtin_shufflevector(w, w, 4, 5, 6, 7, 0, 1, 2, 3);
  w |= __builtin_shufflevector(w, w, 2, 3, 0, 1, 4, 5, 6, 7);
  w |= __builtin_shufflevector(w, w, 1, 0, 2, 3, 4, 5, 6, 7);
  return w[0] != 0;
}

// Passes over [begin, end), alternating in direction, over the due vertices:
// visit(v, forward) (with due[v] already cleared) returns whether another
// pass is needed. Returns the work (SweepDistances::run), or more than
// `budget` if it stopped early.
template <class Visit>
[[gnu::always_inline]] inline std::uint64_t passes(std::uint8_t* due, std::uint32_t begin, std::uint32_t end,
                                                   std::uint64_t budget, const std::atomic<bool>* keep_going,
                                                   Visit&& visit) {
  std::uint64_t work = 0;
  const std::uint64_t scan_work = (end - begin) / 16 + 1;
  bool forward = true;
  for (;;) {
    bool again = false;
    auto step = [&](std::uint32_t v) {
      if (!due[v]) return;
      due[v] = 0;
      ++work;
      again |= visit(v, forward);
    };
    if (forward)
      for (std::uint32_t v = begin; v < end; ++v) step(v);
    else
      for (std::uint32_t v = end; v-- > begin;) step(v);
    work += scan_work;
    if (!again || work > budget) return work;
    if (abandoned(keep_going)) return budget + 1;
    forward = !forward;
  }
}

// Pulling: a vertex one of whose neighbours changed recomputes its labels as
// the lane-wise minimum over its arcs, and if they changed makes its
// neighbours due; until a pass changes nothing. One clone per instruction
// set: the same integer operations, so the same labels, on every CPU.
__attribute__((target_clones("avx512f", "avx2", "default"))) std::uint64_t sweep(
    const std::uint32_t* offsets, const std::uint32_t* targets, const std::uint32_t* lengths, void* label_rows,
    std::uint8_t* stale, std::uint32_t begin, std::uint32_t end, std::uint64_t budget,
    const std::atomic<bool>* keep_going) {
  auto* const labels = static_cast<unsigned char*>(label_rows);
  constexpr std::size_t kRow = sizeof(Lanes);
  auto recompute = [&](std::uint32_t v, bool) {
    Lanes current;
    load(current, labels + std::size_t{v} * kRow);
    Lanes best = current;
    const std::uint32_t first = offsets[v], last = offsets[v + 1];
    for (std::uint32_t e = first; e < last; ++e) {
      Lanes through;
      load(through, labels + std::size_t{targets[e]} * kRow);
      through += lengths[e];
      best = best < through ? best : through;
    }
    if (!any_lane(current - best)) return false;
    std::memcpy(labels + std::size_t{v} * kRow, &best, kRow);
    for (std::uint32_t e = first; e < last; ++e) stale[targets[e]] = 1;
    return true;
  };
  return passes(stale, begin, end, budget, keep_going, recompute);
}

// Pushing: a vertex whose labels dropped since it last pushed (dirty) sends
// them, plus each arc's length, to the arc's target (the lane-wise minimum is
// stored), and a target that drops in any lane becomes dirty. Another pass
// is needed only for a target made dirty behind the scan (one ahead of it is
// pushed in this pass). Branch-free: whether a lane drops is data-dependent
// and unpredictable.
__attribute__((target_clones("avx2", "default"))) std::uint64_t push_sweep_generic(
    const std::uint32_t* offsets, const std::uint32_t* targets, const std::uint32_t* lengths, void* label_rows,
    std::uint8_t* dirty, std::uint32_t begin, std::uint32_t end, std::uint64_t budget,
    const std::atomic<bool>* keep_going) {
  auto* const labels = static_cast<unsigned char*>(label_rows);
  constexpr std::size_t kRow = sizeof(Lanes);
  auto push = [&](std::uint32_t v, bool forward) {
    Lanes from;
    load(from, labels + std::size_t{v} * kRow);
    bool again = false;
    for (std::uint32_t e = offsets[v]; e < offsets[v + 1]; ++e) {
      const std::uint32_t w = targets[e];
      unsigned char* const row = labels + std::size_t{w} * kRow;
      Lanes to;
      load(to, row);
      const Lanes through = from + lengths[e];
      const Lanes lower = through < to;
      to = lower ? through : to;
      std::memcpy(row, &to, kRow);
      const bool dropped = any_lane(lower);
      dirty[w] |= dropped;
      again |= dropped & (forward ? w < v : w > v);
    }
    return again;
  };
  return passes(dirty, begin, end, budget, keep_going, push);
}

#if defined(__x86_64__)
// push_sweep_generic with AVX-512 intrinsics: the comparison lands in a mask
// register, so "any lane dropped" is one test instead of a fold (~1.4x less
// time on the 1M torus). The same integer operations, so the same labels.
// The pass loop is written out here, not taken from passes(): a lambda
// with the avx512f target stays out of line there (a call per vertex:
// measured 1.6-2.3x slower).
__attribute__((target("avx512f"))) std::uint64_t push_sweep_avx512(
    const std::uint32_t* offsets, const std::uint32_t* targets, const std::uint32_t* lengths, void* label_rows,
    std::uint8_t* dirty, std::uint32_t begin, std::uint32_t end, std::uint64_t budget,
    const std::atomic<bool>* keep_going) {
  auto* const labels = static_cast<unsigned char*>(label_rows);
  constexpr std::size_t kRow = sizeof(Lanes);
  std::uint64_t work = 0;
  const std::uint64_t scan_work = (end - begin) / 16 + 1;
  bool forward = true;
  for (;;) {
    bool again = false;
    auto visit = [&](std::uint32_t v) __attribute__((target("avx512f"))) {
      {
        // The rows a vertex 4 ahead will push to, fetched now: their loads
        // stalled the loop (~1.8x faster on the 1M torus; no gain for the
        // pull kernel on small graphs, whose rows sit in L2).
        const std::uint32_t next = forward ? v + 4 : v - 4;
        if (next >= begin && next < end && dirty[next])
          for (std::uint32_t e = offsets[next]; e < offsets[next + 1]; ++e)
            __builtin_prefetch(labels + std::size_t{targets[e]} * kRow, 1);
      }
      if (!dirty[v]) return;
      dirty[v] = 0;
      ++work;
      const __m512i from = _mm512_load_si512(labels + std::size_t{v} * kRow);
      for (std::uint32_t e = offsets[v]; e < offsets[v + 1]; ++e) {
        const std::uint32_t w = targets[e];
        unsigned char* const row = labels + std::size_t{w} * kRow;
        const __m512i to = _mm512_load_si512(row);
        const __m512i through = _mm512_add_epi32(from, _mm512_set1_epi32(static_cast<int>(lengths[e])));
        const __mmask16 lower = _mm512_cmplt_epu32_mask(through, to);
        _mm512_mask_store_epi32(row, lower, through);  // only the lanes that drop
        const bool dropped = lower != 0;
        dirty[w] |= dropped;
        again |= dropped & (forward ? w < v : w > v);
      }
    };
    if (forward)
      for (std::uint32_t v = begin; v < end; ++v) visit(v);
    else
      for (std::uint32_t v = end; v-- > begin;) visit(v);
    work += scan_work;
    if (!again || work > budget) return work;
    if (abandoned(keep_going)) return budget + 1;
    forward = !forward;
  }
}
#endif

using SweepKernel = std::uint64_t (*)(const std::uint32_t*, const std::uint32_t*, const std::uint32_t*, void*,
                                      std::uint8_t*, std::uint32_t, std::uint32_t, std::uint64_t,
                                      const std::atomic<bool>*);

bool have_avx512() {
#if defined(__x86_64__)
  return __builtin_cpu_supports("avx512f");
#else
  return false;
#endif
}

SweepKernel push_sweep() {
#if defined(__x86_64__)
  if (have_avx512()) return push_sweep_avx512;
#endif
  return push_sweep_generic;
}

}  // namespace

SweepDistances::SweepDistances(const GeodesicGraph& graph)
    : SweepDistances(graph, longest_length(graph), Relaxation::pull, nullptr) {}

SweepDistances::SweepDistances(const GeodesicGraph& graph, std::uint32_t longest, Relaxation relaxation,
                               const std::atomic<bool>* keep_going)
    : graph_(graph),
      relaxation_(relaxation),
      keep_going_(keep_going),
      usable_(longest < (std::uint32_t{1} << 31)),
      longest_(longest),
      stale_(graph.vertex_count(), 0) {
  reserve_huge(rows_, graph.vertex_count());
  rows_.resize(graph.vertex_count());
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
    if (relaxation_ == Relaxation::push)
      stale_[s] = 1;  // due to push
    else
      for (std::uint32_t e = offsets[s]; e < offsets[s + 1]; ++e) stale_[targets[e]] = 1;  // due to pull
  }
  const SweepKernel kernel = relaxation_ == Relaxation::push ? push_sweep() : sweep;
  work_ = kernel(offsets, targets, graph_.lengths.data(), rows_.data(), stale_.data(), begin, end, max_work, keep_going_);
  if (work_ > max_work) return false;
  // A distance of 2^31 - 1 or more would read as unreached (labels are capped
  // there): if the largest label plus the longest edge stays below, none is.
  std::uint32_t largest = 0;
  for (std::uint32_t v = begin; v < end; ++v)
    for (std::uint32_t label : rows_[v].label)
      if (label != kSweepUnreached) largest = std::max(largest, label);
  return std::uint64_t{largest} + longest_ < kSweepUnreached;
}

namespace {

// A graph with the vertex count and unit of `graph` and room for all its arcs.
GeodesicGraph renaming_space(const GeodesicGraph& graph) {
  GeodesicGraph g;
  g.unit = graph.unit;
  g.median_length = graph.median_length;
  reserve_huge(g.targets, graph.targets.size());
  reserve_huge(g.lengths, graph.lengths.size());
  g.offsets.resize(graph.offsets.size());
  g.targets.resize(graph.targets.size());
  g.lengths.resize(graph.lengths.size());
  return g;
}

}  // namespace

bool OrderedSweepDistances::fast_on_this_cpu() { return have_avx512(); }

OrderedSweepDistances::OrderedSweepDistances(const GeodesicGraph& graph, const std::atomic<bool>* keep_going)
    : graph_(graph),
      search_(graph),
      renamed_(renaming_space(graph)),
      lanes_(renamed_, longest_length(graph), SweepDistances::Relaxation::push, keep_going) {
  reserve_huge(name_, graph.vertex_count());
  reserve_huge(order_, graph.vertex_count());
  reserve_huge(distance_, graph.vertex_count());
  name_.resize(graph.vertex_count());
  order_.resize(graph.vertex_count());
  distance_.resize(graph.vertex_count());
}

bool OrderedSweepDistances::run(std::span<const std::uint32_t> sources, std::uint32_t begin, std::uint32_t end,
                                std::uint64_t max_work, Renaming renaming) {
  assert(!sources.empty() && begin < end && end <= graph_.vertex_count());
  if (renaming == Renaming::fresh || begin != renamed_begin_ || end != renamed_end_) rename(sources[0], begin, end);
  std::uint32_t renamed_sources[SweepDistances::kLanes];
  for (std::size_t k = 0; k < sources.size(); ++k) renamed_sources[k] = name_[sources[k]];
  return lanes_.run({renamed_sources, sources.size()}, begin, end, max_work);
}

void OrderedSweepDistances::rename(std::uint32_t source, std::uint32_t begin, std::uint32_t end) {
  const std::uint32_t size = end - begin;
  // Order [begin, end) by (distance from the source, index): any order gives
  // the same distances, this one few passes (even a small inversion makes
  // everything reached through it drop again in a later pass). A counting
  // sort in buckets 1/16 of the search's, each then sorted; where that would
  // make more than a few buckets per vertex (edge lengths far apart), one
  // comparison sort.
  search_.run(source);
  const int shift = std::max(0, search_.bucket_shift() - 4);
  std::uint64_t* const distance = distance_.data();  // of begin + i, at i
  std::uint64_t last_bucket = 0;
  for (std::uint32_t i = 0; i < size; ++i) {
    distance[i] = search_.distance(begin + i);
    assert(distance[i] != kUnreached);  // [begin, end) is the source's component
    last_bucket = std::max(last_bucket, distance[i] >> shift);
  }
  std::uint32_t* const order = order_.data() + begin;
  auto closer = [&](std::uint32_t a, std::uint32_t b) {
    return distance[a - begin] < distance[b - begin] || (distance[a - begin] == distance[b - begin] && a < b);
  };
  if (last_bucket <= 4 * std::uint64_t{size}) {
    std::vector<std::uint32_t> start(last_bucket + 2, 0);
    for (std::uint32_t i = 0; i < size; ++i) ++start[(distance[i] >> shift) + 1];
    for (std::uint64_t k = 0; k <= last_bucket; ++k) start[k + 1] += start[k];
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::uint32_t i = 0; i < size; ++i) order[fill[distance[i] >> shift]++] = begin + i;
    for (std::uint64_t k = 0; k <= last_bucket; ++k) std::sort(order + start[k], order + start[k + 1], closer);
  } else {
    for (std::uint32_t i = 0; i < size; ++i) order[i] = begin + i;
    std::sort(order, order + size, closer);
  }
  for (std::uint32_t i = 0; i < size; ++i) name_[order[i]] = begin + i;
  // The component's arcs, renamed, in the new order.
  std::uint32_t* const offsets = renamed_.offsets.data();
  std::uint32_t* const targets = renamed_.targets.data();
  std::uint32_t* const lengths = renamed_.lengths.data();
  offsets[begin] = 0;
  std::uint32_t out = 0;
  // The source arcs are scattered: their offsets are fetched kFar vertices
  // ahead, the arcs themselves kNear ahead (as in Dijkstra's drain).
  constexpr std::uint32_t kNear = 8, kFar = 24;
  for (std::uint32_t i = 0; i < size; ++i) {
    const std::uint32_t u = order[i];
    if (i + kFar < size) __builtin_prefetch(graph_.offsets.data() + order[i + kFar]);
    if (i + kNear < size) {
      const std::uint32_t ahead = graph_.offsets[order[i + kNear]];
      __builtin_prefetch(graph_.targets.data() + ahead);
      __builtin_prefetch(graph_.lengths.data() + ahead);
    }
    for (std::uint32_t e = graph_.offsets[u]; e < graph_.offsets[u + 1]; ++e) {
      targets[out] = name_[graph_.targets[e]];
      lengths[out++] = graph_.lengths[e];
    }
    offsets[begin + i + 1] = out;
  }
  renamed_begin_ = begin;
  renamed_end_ = end;
}

}  // namespace topomatch
