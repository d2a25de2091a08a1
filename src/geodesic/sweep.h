#pragma once
// Graph distances from 16 sources at once by relaxation sweeps: the searches
// of mu (paper section 4.1) on small graphs, where 16-wide vector minima
// beat one Dijkstra per source (docs/geodesic.md, "Sweeps").

#include <cstdint>
#include <span>
#include <vector>

#include "geodesic/graph.h"

namespace topomatch {

/// Reusable 16-lane distance computation over one graph. Lane k of a run
/// holds the graph distances from sources[k]. Each vertex keeps 16 labels;
/// a run alternates forward and backward passes over the vertices, and a
/// vertex is recomputed, as the minimum over its arcs of neighbour label +
/// length in every lane, only when a neighbour changed since it was last
/// computed. When no vertex is left to recompute, every arc satisfies
/// label(v) <= label(u) + length in every lane, so the labels are exactly the
/// distances Dijkstra computes (integer lengths: nothing is rounded). The
/// number of passes depends on the shape: a run gives up, leaving its labels
/// unusable, once its work exceeds a budget.
///
/// Memory: 64 bytes plus 1 byte per vertex. Not thread-safe; one instance per
/// thread. The graph must outlive it.
class SweepDistances {
public:
  static constexpr unsigned kLanes = 16;

  explicit SweepDistances(const GeodesicGraph& graph);

  /// Distances from up to kLanes sources (lanes beyond sources.size() stay
  /// unreached), over the vertex range [begin, end), which must hold every
  /// vertex of every source's connected component (one dense range per
  /// component after locality_order; other vertices are neither read nor
  /// written). Work counts one per vertex recomputation and one per 16
  /// vertices a pass scans. Returns false, and the labels are unusable, if
  /// the work would exceed `max_work`, a distance could reach 2^31 - 1 units,
  /// or an arc is 2^31 units or longer; the caller then falls back to Dijkstra.
  /// Preconditions: 1 <= sources.size() <= kLanes, every source in [begin, end).
  bool run(std::span<const std::uint32_t> sources, std::uint32_t begin, std::uint32_t end,
           std::uint64_t max_work);

  /// Lane `lane`'s distance of vertex v after a successful run, or
  /// kSweepUnreached if v is not in that source's component.
  std::uint32_t distance(std::uint32_t v, unsigned lane) const { return rows_[v].label[lane]; }

  /// Work of the last run (up to where it stopped; for measurement).
  std::uint64_t work() const { return work_; }

  static constexpr std::uint32_t kSweepUnreached = 0x7fffffffu;

private:
  const GeodesicGraph& graph_;
  bool usable_ = false;      // every length < 2^31, so label + length never wraps
  std::uint32_t longest_ = 0;
  struct alignas(64) Row {
    std::uint32_t label[kLanes];
  };
  std::vector<Row> rows_;  // one cache line of labels per vertex
  std::vector<std::uint8_t> stale_;    // 1: a neighbour changed since v was last computed
  std::uint64_t work_ = 0;
};

}  // namespace topomatch
