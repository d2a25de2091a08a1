#include "geodesic/dijkstra.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <functional>
#include <queue>
#include <utility>

namespace topomatch {
namespace {

// Beyond this many buckets the width grows instead (only meshes with edges
// thousands of times longer than the median get there).
constexpr std::uint64_t kMaxBuckets = std::uint64_t{1} << 16;

}  // namespace

Dijkstra::Dijkstra(const GeodesicGraph& graph)
    : graph_(graph),
      dist_(graph.vertex_count(), kUnreached),
      queued_(graph.vertex_count(), 0) {
  const std::uint64_t half_median = std::max<std::uint64_t>(1, graph.median_length / 2);
  shift_ = std::bit_width(half_median) - 1;  // largest power of two <= half the median
  std::uint64_t longest = 0;
  for (std::uint32_t len : graph.lengths) longest = std::max<std::uint64_t>(longest, len);
  // A relaxation from bucket k lands at most (longest >> shift) + 1 buckets
  // ahead, so this many buckets never wrap onto a live one.
  while (((longest >> shift_) + 2) > kMaxBuckets) ++shift_;
  const std::uint64_t count = std::bit_ceil((longest >> shift_) + 2);
  mask_ = count - 1;
  buckets_.resize(count);
}

void Dijkstra::clear() {
  assert(pending_ == 0);
  for (std::uint32_t v : reached_) dist_[v] = kUnreached;
  reached_.clear();
  current_ = 0;
}

void Dijkstra::add_source(std::uint32_t source, std::uint32_t owner) {
  assert(pending_ == 0 && source < dist_.size());
  if (owner_.empty()) owner_.assign(dist_.size(), 0);
  current_ = 0;  // the queue is empty, so the circular window can restart at 0
  if (dist_[source] == kUnreached) reached_.push_back(source);
  dist_[source] = 0;
  owner_[source] = owner;
  queued_[source] = 1;
  buckets_[0].push_back(source);
  ++pending_;
}

void Dijkstra::run(std::uint32_t source, std::uint64_t limit) {
  assert(source < dist_.size());
  clear();
  reached_.push_back(source);
  dist_[source] = 0;
  queued_[source] = 1;
  buckets_[0].push_back(source);
  pending_ = 1;
  drain<false>(limit);
}

void Dijkstra::propagate(std::uint64_t limit) {
  assert(!owner_.empty() || pending_ == 0);
  drain<true>(limit);
}

template <bool kOwners>
void Dijkstra::drain(std::uint64_t limit) {
  const std::uint32_t* offsets = graph_.offsets.data();
  const std::uint32_t* targets = graph_.targets.data();
  const std::uint32_t* lengths = graph_.lengths.data();
  std::uint64_t* dist = dist_.data();
  std::uint8_t* queued = queued_.data();
  while (pending_ > 0) {
    std::vector<std::uint32_t>& bucket = buckets_[current_ & mask_];
    // Short edges can append to the bucket being drained: index, not iterators.
    for (std::size_t i = 0; i < bucket.size(); ++i) {
      const std::uint32_t u = bucket[i];
      if (!queued[u] || (dist[u] >> shift_) != current_) continue;  // stale entry
      queued[u] = 0;
      const std::uint64_t du = dist[u];
      for (std::uint32_t e = offsets[u], end = offsets[u + 1]; e < end; ++e) {
        const std::uint64_t nd = du + lengths[e];
        if (nd >= limit) continue;
        const std::uint32_t v = targets[e];
        const std::uint64_t dv = dist[v];
        bool better = nd < dv;
        if constexpr (kOwners) better = better || (nd == dv && owner_[u] < owner_[v]);
        if (!better) continue;
        if (dv == kUnreached) reached_.push_back(v);
        dist[v] = nd;
        if constexpr (kOwners) owner_[v] = owner_[u];
        const std::uint64_t nb = nd >> shift_;
        if (queued[v] && (dv >> shift_) == nb) continue;  // its live entry is already there
        queued[v] = 1;
        buckets_[nb & mask_].push_back(v);
        ++pending_;
      }
    }
    pending_ -= bucket.size();
    bucket.clear();
    ++current_;
  }
}

std::vector<std::uint64_t> heap_dijkstra(const GeodesicGraph& graph, std::uint32_t source, std::uint64_t limit) {
  std::vector<std::uint64_t> dist(graph.vertex_count(), kUnreached);
  using Entry = std::pair<std::uint64_t, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap;
  dist[source] = 0;
  heap.emplace(0, source);
  while (!heap.empty()) {
    const auto [d, u] = heap.top();
    heap.pop();
    if (d != dist[u]) continue;
    for (std::uint32_t e = graph.offsets[u]; e < graph.offsets[u + 1]; ++e) {
      const std::uint64_t nd = d + graph.lengths[e];
      const std::uint32_t v = graph.targets[e];
      if (nd < limit && nd < dist[v]) {
        dist[v] = nd;
        heap.emplace(nd, v);
      }
    }
  }
  return dist;
}

}  // namespace topomatch
