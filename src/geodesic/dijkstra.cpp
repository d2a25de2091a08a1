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

Dijkstra::Dijkstra(const GeodesicGraph& graph) : graph_(graph), queued_(graph.vertex_count(), 0) {
  const std::uint64_t half_median = std::max<std::uint64_t>(1, graph.median_length / 2);
  shift_ = std::bit_width(half_median) - 1;  // largest power of two <= half the median
  std::uint64_t longest = 0;
  for (std::uint32_t len : graph.lengths) longest = std::max<std::uint64_t>(longest, len);
  longest_ = longest;
  // A relaxation from bucket k lands at most (longest >> shift) + 1 buckets
  // ahead, so this many buckets never wrap onto a live one.
  while (((longest >> shift_) + 2) > kMaxBuckets) ++shift_;
  const std::uint64_t count = std::bit_ceil((longest >> shift_) + 2);
  mask_ = count - 1;
  buckets_.resize(count);
}

void Dijkstra::clear_labels() {
  if (narrow_)
    for (std::uint32_t v : reached_) dist32_[v] = kUnreached32;
  else
    for (std::uint32_t v : reached_) dist_[v] = kUnreached;
  reached_.clear();
}

void Dijkstra::clear() {
  assert(pending_ == 0);
  clear_labels();
  current_ = 0;
}

void Dijkstra::add_source(std::uint32_t source, std::uint32_t owner) {
  assert(pending_ == 0 && source < queued_.size());
  if (dist_.empty()) dist_.assign(queued_.size(), kUnreached);
  if (narrow_) {  // the labels of a preceding run() carry over, as 64-bit labels
    for (std::uint32_t v : reached_) {
      dist_[v] = dist32_[v];
      dist32_[v] = kUnreached32;
    }
    narrow_ = false;
  }
  if (owner_.empty()) owner_.assign(queued_.size(), 0);
  current_ = 0;  // the queue is empty, so the circular window can restart at 0
  if (dist_[source] == kUnreached) reached_.push_back(source);
  dist_[source] = 0;
  owner_[source] = owner;
  queued_[source] = 1;
  buckets_[0].push_back(source);
  ++pending_;
}

void Dijkstra::run(std::uint32_t source, std::uint64_t limit) {
  assert(source < queued_.size());
  clear();
  if (!force_wide_) {
    if (dist32_.empty()) dist32_.assign(queued_.size(), kUnreached32);
    narrow_ = true;
    reached_.push_back(source);
    dist32_[source] = 0;
    queued_[source] = 1;
    buckets_[0].push_back(source);
    pending_ = 1;
    if (limit == kNoLimit ? drain<std::uint32_t, false, false>(limit) : drain<std::uint32_t, false, true>(limit)) return;
    clear();  // a label did not fit 32 bits: redo this search, and all later ones, in 64
    force_wide_ = true;
  }
  narrow_ = false;
  if (dist_.empty()) dist_.assign(queued_.size(), kUnreached);
  reached_.push_back(source);
  dist_[source] = 0;
  queued_[source] = 1;
  buckets_[0].push_back(source);
  pending_ = 1;
  if (limit == kNoLimit)
    drain<std::uint64_t, false, false>(limit);
  else
    drain<std::uint64_t, false, true>(limit);
}

void Dijkstra::propagate(std::uint64_t limit) {
  assert(!owner_.empty() || pending_ == 0);
  if (pending_ == 0) return;
  if (limit == kNoLimit)
    drain<std::uint64_t, true, false>(limit);
  else
    drain<std::uint64_t, true, true>(limit);
}

void Dijkstra::add_scaled_distances(std::uint32_t begin, std::uint32_t end, double factor, double* sum) const {
  if (narrow_) {
    const std::uint32_t* dist = dist32_.data();
    for (std::uint32_t v = begin; v < end; ++v) sum[v] += static_cast<double>(dist[v]) * factor;
  } else {
    const std::uint64_t* dist = dist_.data();
    for (std::uint32_t v = begin; v < end; ++v) sum[v] += static_cast<double>(dist[v]) * factor;
  }
}

// Returns false iff a 32-bit search dropped a label below `limit` because it
// did not fit (then the distances are incomplete and the caller redoes it).
template <class Label, bool kOwners, bool kLimit>
bool Dijkstra::drain(std::uint64_t limit) {
  constexpr bool kNarrow = sizeof(Label) == 4;
  constexpr std::uint64_t unreached = kNarrow ? kUnreached32 : kUnreached;
  // Labels must stay below the "unreached" value of their width.
  const std::uint64_t cap = kNarrow ? std::min<std::uint64_t>(limit, kUnreached32) : limit;
  bool overflow = false;
  // Everything the inner loop touches lives in locals: the stores to the
  // queued bytes (unsigned char may alias anything) would otherwise force
  // members to be reloaded on every relaxation.
  const std::uint32_t* const offsets = graph_.offsets.data();
  const std::uint32_t* const targets = graph_.targets.data();
  const std::uint32_t* const lengths = graph_.lengths.data();
  Label* const dist = [this] {
    if constexpr (kNarrow)
      return dist32_.data();
    else
      return dist_.data();
  }();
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
      if (i + 2 < bucket.size()) {  // the adjacency of a vertex two entries on is likely to be needed soon
        const std::uint32_t w = offsets[bucket[i + 2]];
        __builtin_prefetch(targets + w);
        __builtin_prefetch(lengths + w);
      }
      if (!queued[u] || (std::uint64_t{dist[u]} >> shift) != current) continue;  // stale entry
      queued[u] = 0;
      const std::uint64_t du = dist[u];
      [[maybe_unused]] std::uint32_t owner_u = 0;
      if constexpr (kOwners) owner_u = owner[u];
      // Relaxes u's edges; kCheck: test each new label against the cap.
      auto relax = [&]<bool kCheck>() {
        const std::uint32_t* target = targets + offsets[u];
        const std::uint32_t* const target_end = targets + offsets[u + 1];
        const std::uint32_t* length = lengths + offsets[u];
        for (; target != target_end; ++target, ++length) {
          const std::uint64_t nd = du + *length;
          if constexpr (kCheck) {
            if (nd >= cap) {
              if constexpr (kNarrow) overflow |= nd < limit;
              continue;
            }
          }
          const std::uint32_t v = *target;
          const std::uint64_t dv = dist[v];
          bool better = nd < dv;
          if constexpr (kOwners) better = better || (nd == dv && owner_u < owner[v]);
          if (!better) continue;
          if (dv == unreached) reached.push_back(v);
          dist[v] = static_cast<Label>(nd);
          if constexpr (kOwners) owner[v] = owner_u;
          const std::uint64_t nb = nd >> shift;
          if (queued[v] && (dv >> shift) == nb) continue;  // its live entry is already there
          queued[v] = 1;
          buckets[nb & mask].push_back(v);
          ++pending;
        }
      };
      if constexpr (kLimit)
        relax.template operator()<true>();
      else if constexpr (kNarrow) {
        // Unlimited 32-bit search: only a label within the longest edge of
        // 2^32 - 1 can overflow, so the per-edge test is needed only there.
        if (du + longest_ < kUnreached32)
          relax.template operator()<false>();
        else
          relax.template operator()<true>();
      } else {
        relax.template operator()<false>();
      }
    }
    pending -= bucket.size();
    bucket.clear();
    ++current;
  }
  current_ = current;
  pending_ = pending;
  return !overflow;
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
