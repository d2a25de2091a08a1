#include "geodesic/sweep.h"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <iterator>

#include "common/cpu.h"
#include "common/huge_pages.h"
#include "geodesic/sweep_kernels.h"

namespace topomatch {

bool sweep_kernels::abandoned(const void* keep_going) {
  const auto* flag = static_cast<const std::atomic<bool>*>(keep_going);
  return flag != nullptr && !flag->load(std::memory_order_relaxed);
}

namespace {

std::uint32_t longest_length(const GeodesicGraph& graph) {
  return graph.lengths.empty() ? 0 : *std::max_element(graph.lengths.begin(), graph.lengths.end());
}

using SweepKernel = std::uint64_t (*)(const sweep_kernels::Sweep&);

// One kernel per instruction set (sweep_kernels.h): the same integer
// operations, so the same labels, on every CPU.
SweepKernel sweep_kernel(SweepDistances::Relaxation relaxation, CpuIsa isa) {
  namespace k = sweep_kernels;
  const bool push = relaxation == SweepDistances::Relaxation::push;
#if defined(__x86_64__)
  switch (isa) {
    case CpuIsa::avx512:
      return push ? k::push_avx512 : k::pull_avx512;
    case CpuIsa::avx2:
      return push ? k::push_avx2 : k::pull_avx2;
    case CpuIsa::baseline:
      break;
  }
#else
  (void)isa;
#endif
  return push ? k::push_baseline : k::pull_baseline;
}

}  // namespace

SweepDistances::SweepDistances(const GeodesicGraph& graph)
    : SweepDistances(graph, longest_length(graph), Relaxation::pull, nullptr) {}

bool SweepDistances::fast_on_this_cpu() { return cpu_isa() >= CpuIsa::avx2; }

SweepDistances::SweepDistances(const GeodesicGraph& graph, std::uint32_t longest, Relaxation relaxation,
                               const std::atomic<bool>* keep_going)
    : graph_(graph),
      relaxation_(relaxation),
      isa_(cpu_isa()),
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
  const sweep_kernels::Sweep sweep{offsets, targets, graph_.lengths.data(), reinterpret_cast<unsigned char*>(rows_.data()),
                                   stale_.data(), begin, end, max_work, keep_going_};
  work_ = sweep_kernel(relaxation_, isa_)(sweep);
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
