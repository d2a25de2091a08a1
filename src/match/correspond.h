#pragma once
// Corresponding parts of two shapes from a match (paper section 6.1, Figure 12).

#include <cstdint>
#include <vector>

#include "match/match.h"
#include "reeb/mrg.h"

namespace topomatch {

/// The T-sets of one finest-level element of MPAIR: triangles of R's mesh and
/// of S's mesh (as in Mrg::part_triangles), each sorted and without repeats.
struct PartPair {
  std::vector<NodeId> r_nodes, s_nodes;
  std::vector<std::uint32_t> r_triangles, s_triangles;
  double sim = 0;
};

/// One PartPair per finest-level pair of `result` (in match order), so that a
/// caller can colour corresponding parts. `result` must come from
/// match(r, s). Throws InputError if either MRG lacks part data
/// (Mrg::has_parts), its part offsets are inconsistent, or a pair names a
/// node that is not a finest-level node of its MRG.
std::vector<PartPair> correspond_parts(const Mrg& r, const Mrg& s, const MatchResult& result);

}  // namespace topomatch
