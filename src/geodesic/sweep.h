#pragma once
// Graph distances from 16 sources at once by relaxation sweeps: the searches
// of mu (paper section 4.1), where 16-wide vector minima beat one Dijkstra
// per source (docs/geodesic.md, "Sweeps" and "Ordered sweeps").

#include <atomic>
#include <cstdint>
#include <span>
#include <vector>

#include "common/cpu.h"
#include "geodesic/dijkstra.h"
#include "geodesic/graph.h"

namespace topomatch {

/// Reusable 16-lane distance computation over one graph. Lane k of a run
/// holds the graph distances from sources[k]. Each vertex keeps 16 labels;
/// a run alternates forward and backward passes over the vertices, and
/// updates the labels of the vertices that are due (Relaxation: pulling, a
/// vertex is recomputed as the minimum over its arcs of neighbour label +
/// length in every lane when a neighbour changed; pushing, a vertex whose
/// labels dropped lowers its neighbours'). When no vertex is left due, every
/// arc satisfies label(v) <= label(u) + length in every lane, so the labels
/// are exactly the distances Dijkstra computes (integer lengths: nothing is
/// rounded). The number of passes depends on the shape: a run gives up,
/// leaving its labels unusable, once its work exceeds a budget.
///
/// The kernel is chosen at construction for cpu_isa() (AVX-512, AVX2 or
/// baseline x86-64); every kernel computes the same labels.
///
/// Memory: 64 bytes plus 1 byte per vertex. Not thread-safe; one instance per
/// thread. The graph must outlive it.
class SweepDistances {
public:
  static constexpr unsigned kLanes = 16;

  /// How a pass updates labels. pull: a vertex one of whose neighbours
  /// changed recomputes its labels from all its neighbours (fewer writes;
  /// faster on small graphs in locality order). push: a vertex whose labels
  /// dropped sends them to its neighbours, which become due only if one of
  /// their lanes drops (far less work when the vertex order follows the
  /// distances: OrderedSweepDistances). The same distances either way.
  enum class Relaxation { pull, push };

  explicit SweepDistances(const GeodesicGraph& graph);

  /// Whether the CPU has AVX2 or AVX-512 (cpu_isa()), where sweeps beat
  /// Dijkstra's searches. The baseline kernel (SSE2 has no unsigned 32-bit
  /// minimum) was measured ~2.5x slower than Dijkstra at 10k vertices: mu
  /// does not sweep there.
  static bool fast_on_this_cpu();
  /// For a graph whose arcs may change between runs (OrderedSweepDistances):
  /// `longest` bounds every arc length it will ever hold. If `keep_going` is
  /// not null, a run gives up (returns false) at the end of a pass once it
  /// reads false: another thread found sweeps not worth it.
  SweepDistances(const GeodesicGraph& graph, std::uint32_t longest, Relaxation relaxation,
                 const std::atomic<bool>* keep_going);

  /// Distances from up to kLanes sources (lanes beyond sources.size() stay
  /// unreached), over the vertex range [begin, end), which must hold every
  /// vertex of every source's connected component (one dense range per
  /// component after locality_order; other vertices are neither read nor
  /// written). Work counts one per vertex recomputation (pull) or push, and
  /// one per 16 vertices a pass scans. Returns false, and the labels are unusable, if
  /// the work would exceed `max_work`, a distance could reach 2^31 - 1 units,
  /// or an arc is 2^31 units or longer; the caller then falls back to Dijkstra.
  /// Preconditions: 1 <= sources.size() <= kLanes, every source in [begin, end).
  bool run(std::span<const std::uint32_t> sources, std::uint32_t begin, std::uint32_t end,
           std::uint64_t max_work);

  /// Lane `lane`'s distance of vertex v after a successful run, or
  /// kSweepUnreached if v is not in that source's component.
  std::uint32_t distance(std::uint32_t v, unsigned lane) const { return rows_[v].label[lane]; }

  /// Asks for v's labels to be fetched into the caches.
  void prefetch(std::uint32_t v) const { __builtin_prefetch(&rows_[v]); }

  /// Work of the last run (up to where it stopped; for measurement).
  std::uint64_t work() const { return work_; }

  static constexpr std::uint32_t kSweepUnreached = 0x7fffffffu;

private:
  const GeodesicGraph& graph_;
  Relaxation relaxation_ = Relaxation::pull;
  CpuIsa isa_ = CpuIsa::baseline;  // the kernel's instruction set, chosen at construction
  const std::atomic<bool>* keep_going_ = nullptr;
  bool usable_ = false;      // every length < 2^31, so label + length never wraps
  std::uint32_t longest_ = 0;
  struct alignas(64) Row {  // sweep_kernels::kRowBytes
    std::uint32_t label[kLanes];
  };
  std::vector<Row> rows_;  // one cache line of labels per vertex
  std::vector<std::uint8_t> stale_;    // 1: v is due (pull: a neighbour changed; push: its labels dropped)
  std::uint64_t work_ = 0;
};

/// SweepDistances for graphs beyond the caches. A run first renames the
/// vertices of [begin, end) in the order of their distance from sources[0]
/// (one Dijkstra search, then a counting sort by bucket), and sweeps a copy
/// of that part of the graph in the new order: passes then follow the
/// shortest paths from sources near sources[0], and read labels and arcs
/// close to each other in memory (docs/geodesic.md, "Ordered sweeps").
///
/// Memory: about 100 bytes per vertex (labels, names, the search) and 8 per
/// arc of the graph (the renamed copy). Not thread-safe; one instance per
/// thread. The graph must outlive it.
class OrderedSweepDistances {
public:
  /// `keep_going`: as for SweepDistances (may be null).
  explicit OrderedSweepDistances(const GeodesicGraph& graph, const std::atomic<bool>* keep_going = nullptr);
  // lanes_ refers to renamed_: not copyable or movable.
  OrderedSweepDistances(const OrderedSweepDistances&) = delete;
  OrderedSweepDistances& operator=(const OrderedSweepDistances&) = delete;

  /// fresh: order by the distance from sources[0]. reuse_last: keep the
  /// order and renamed copy of the last run if it covered the same range
  /// (a batch next to the last one: a few more pushes, one search, sort and
  /// copy fewer); otherwise as fresh.
  enum class Renaming { fresh, reuse_last };

  /// As SweepDistances::run, with one more precondition: [begin, end) is
  /// exactly the connected component of every source.
  bool run(std::span<const std::uint32_t> sources, std::uint32_t begin, std::uint32_t end, std::uint64_t max_work,
           Renaming renaming = Renaming::fresh);

  /// As SweepDistances::distance, for v in [begin, end) of the last run.
  std::uint32_t distance(std::uint32_t v, unsigned lane) const { return lanes_.distance(name_[v], lane); }

  /// Asks for v's labels to be fetched into the caches (they lie in another
  /// order than the vertices): for callers reading all of [begin, end).
  void prefetch(std::uint32_t v) const { lanes_.prefetch(name_[v]); }

  /// Work of the last run's sweep (SweepDistances::work).
  std::uint64_t work() const { return lanes_.work(); }

private:
  // Orders [begin, end) by the distance from `source` and fills renamed_.
  void rename(std::uint32_t source, std::uint32_t begin, std::uint32_t end);

  const GeodesicGraph& graph_;
  Dijkstra search_;
  std::uint32_t renamed_begin_ = 0, renamed_end_ = 0;  // the range renamed_ holds (empty: none)
  std::vector<std::uint32_t> name_;   // vertex -> its name in renamed_, within [begin, end)
  std::vector<std::uint32_t> order_;  // the vertices of [begin, end) by distance
  std::vector<std::uint64_t> distance_;  // from sources[0], of begin + i at i
  GeodesicGraph renamed_;             // [begin, end) renamed; offsets valid over that range only
  SweepDistances lanes_;              // over renamed_
};

}  // namespace topomatch
