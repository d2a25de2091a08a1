#pragma once
// Independent checks of a MatchResult, written from the rules of paper
// section 5.2 / 5.5 and sharing no code with src/match: a validator that
// replays MPAIR, and an exhaustive search for the best consistent MPAIR.

#include <optional>
#include <string>

#include "match/match.h"
#include "reeb/mrg.h"

namespace topomatch::testing {

/// Empty if every pair of `result`, in order, satisfies: one node on one
/// side, one or more on the other, all unmatched before, same level and
/// range; parents all in one earlier pair (not at level 0); MLISTs of all
/// its nodes equal, MLISTs being replayed from the earlier pairs (a pair's
/// label reaches the nodes of its level joined to its nodes by a path of
/// same-level R-edges whose ranges strictly increase, or strictly decrease);
/// several nodes on one side only if they share a same-level neighbour;
/// pair.sim and SIM recomputed from the attributes. Otherwise the first
/// violation found.
std::string check_match(const Mrg& r, const Mrg& s, const MatchResult& result, double w);

/// Largest SIM over every MPAIR that the rules allow to be built one pair at
/// a time in some order (any selection, any candidate, any admissible set,
/// unbounded). nullopt if more than `max_states` states would be visited.
std::optional<double> best_consistent_sim(const Mrg& r, const Mrg& s, double w, std::size_t max_states = 200000);

}  // namespace topomatch::testing
