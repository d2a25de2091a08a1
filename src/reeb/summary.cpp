#include "reeb/summary.h"

#include "common/union_find.h"

namespace topomatch {

std::vector<LevelSummary> level_summaries(const Mrg& mrg) {
  std::vector<LevelSummary> levels(mrg.rnum());
  DisjointSets sets(mrg.node_count());
  for (const REdge& e : mrg.edges) {
    ++levels[mrg.node(e.lower).level].edges;
    sets.unite(e.lower.value, e.upper.value);
  }
  for (std::uint32_t i = 0; i < mrg.node_count(); ++i) {
    LevelSummary& level = levels[mrg.nodes[i].level];
    ++level.nodes;
    if (sets.find(i) == i) ++level.components;
  }
  return levels;
}

}  // namespace topomatch
