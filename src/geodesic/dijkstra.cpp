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
  if (limit == kNoLimit)
    drain<false, false>(limit);
  else
    drain<false, true>(limit);
}

void Dijkstra::propagate(std::uint64_t limit) {
  assert(!owner_.empty() || pending_ == 0);
  if (limit == kNoLimit)
    drain<true, false>(limit);
  else
    drain<true, true>(limit);
}

template <bool kOwners, bool kLimit>
void Dijkstra::drain(std::uint64_t limit) {
  // Everything the inner loop touches lives in locals: the stores to the
  // queued bytes (unsigned char may alias anything) would otherwise force
  // members to be reloaded on every relaxation.
  const std::uint32_t* const offsets = graph_.offsets.data();
  const std::uint32_t* const targets = graph_.targets.data();
  const std::uint32_t* const lengths = graph_.lengths.data();
  std::uint64_t* const dist = dist_.data();
  std::uint8_t* const queued = queued_.data();
  std::uint32_t* const owner = owner_.data();
  std::vector<std::uint32_t>* const buckets = buckets_.data();
  std::vector<std::uint32_t>& reached = reached_;
  const int shift = shift_;
  const std::uint64_t mask = mask_;
  std::uint64_t current = current_;
  std::size_t pending = pending_;
  while (pending > 0) {
    std::vector<std::uint32_t>& bucket = buckets[current & mask];
    // Short edges can append to the bucket being drained: index, not iterators.
    for (std::size_t i = 0; i < bucket.size(); ++i) {
      const std::uint32_t u = bucket[i];
      if (!queued[u] || (dist[u] >> shift) != current) continue;  // stale entry
      queued[u] = 0;
      const std::uint64_t du = dist[u];
      [[maybe_unused]] std::uint32_t owner_u = 0;
      if constexpr (kOwners) owner_u = owner[u];
      const std::uint32_t* target = targets + offsets[u];
      const std::uint32_t* const target_end = targets + offsets[u + 1];
      const std::uint32_t* length = lengths + offsets[u];
      for (; target != target_end; ++target, ++length) {
        const std::uint64_t nd = du + *length;
        if constexpr (kLimit)
          if (nd >= limit) continue;
        const std::uint32_t v = *target;
        const std::uint64_t dv = dist[v];
        bool better = nd < dv;
        if constexpr (kOwners) better = better || (nd == dv && owner_u < owner[v]);
        if (!better) continue;
        if (dv == kUnreached) reached.push_back(v);
        dist[v] = nd;
        if constexpr (kOwners) owner[v] = owner_u;
        const std::uint64_t nb = nd >> shift;
        if (queued[v] && (dv >> shift) == nb) continue;  // its live entry is already there
        queued[v] = 1;
        buckets[nb & mask].push_back(v);
        ++pending;
      }
    }
    pending -= bucket.size();
    bucket.clear();
    ++current;
  }
  current_ = current;
  pending_ = pending;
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
