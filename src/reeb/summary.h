#pragma once
// Per-level facts about an MRG (`topomatch info`): nodes, same-level R-edges,
// connected components and cycle rank.

#include <cstddef>
#include <vector>

#include "reeb/mrg.h"

namespace topomatch {

/// One level of an MRG seen as a graph of its R-nodes and same-level R-edges.
struct LevelSummary {
  std::size_t nodes = 0;
  std::size_t edges = 0;
  std::size_t components = 0;
  /// First Betti number of the level's graph, E - V + C (a torus: 1 at fine levels).
  std::size_t cycle_rank() const { return edges + components - nodes; }
};

/// One summary per level, coarsest first; O(nodes + edges).
std::vector<LevelSummary> level_summaries(const Mrg& mrg);

}  // namespace topomatch
