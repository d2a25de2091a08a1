#pragma once
// An upper bound on the SIM that a match in progress can still reach, kept
// up to date by the matcher (match.cpp) as nodes enter NLIST, are matched or
// removed, so that a search can stop a comparison as soon as it is below the
// k-th similarity found (match.h, similarity_bounded; docs/retrieval.md).
//
// Proof. Let a node's components be a, l and, when bins are compared, each
// area bin, weighted as sim weighs them (a: w (1 - b) or w without bins, l:
// 1 - w, each bin: w b). sim of an MPAIR element is the weighted sum over
// components of min(x, y), x and y that component summed over the element's
// two sides. Without MatchOptions::unpack_removed (the bound is not kept
// with it) a node can only ever be matched with nodes of its *bucket*:
//   - a node in NLIST entered it when its parent was matched, as element P,
//     and carries P as its anchor; rule 1 (5.2) pairs it only with nodes of
//     the other side in NLIST with the same anchor, level and range, and
//     every node with anchor P entered NLIST at once, when P was made (the
//     children of P's nodes, in the ranges 2r and 2r + 1 of P's range r).
//     So the bucket "children of P in range 2r (2r + 1)" of either side only
//     loses nodes, and its nodes pair only among themselves. The roots form
//     one bucket (anchor none).
//   - a node not in NLIST yet will enter with the anchor of an element not
//     made yet, so it can pair only with another node not in NLIST yet, of
//     its level and range: these form one pool per (level, range), a
//     relaxation (the pool joins buckets of several future anchors).
//   - a matched node is never matched again; a node removed without a
//     candidate is never matched, and neither is any node below it (its
//     children never enter NLIST): they leave their bucket or pool.
// Pairs are disjoint, so, as in match/bound.h, the components that the
// elements still to be made count sum, per bucket, to at most the minimum of
// the two sides' totals still in it.
//   Without the drift credit: SIM <= (sum of the sims of MPAIR so far) +
//   sum over buckets and pools of sum over components of weight x min(X_0,
//   X_1), X_t side t's total of that component still in it.
//   With it (MatchOptions::drift_credit): per level and component, what SIM
//   counts is M + C, M the sum over elements of min(x, y) and C the credit.
//   Each unit of credit pairs a unit of one side's residual excess (its x
//   beyond y) with one of the other's, and side t's excesses sum to at most
//   its total over the matched nodes minus M, so M + C <= min(T_0, T_1),
//   T_t side t's total over the nodes of that level that end up matched. A
//   node ends up matched only if it is matched already or still in a bucket
//   or pool in which the other side has a node (buckets and pools only lose
//   nodes), so with T_t the total of those (matched, or in a bucket or pool
//   where the other side has a node), SIM <= sum over levels and components
//   of weight x min(T_0, T_1) (drift_reach only lowers C).
// min(1, .) never raises SIM above the bound. The bound is updated with each
// move (O(components)); the rounding of these running sums is many orders of
// magnitude below the search's 1e-9 allowance (db/search.h). Tests:
// RunningBound.* (tests/db/test_search_bound.cpp).

#include <cstdint>
#include <vector>

#include "match/match.h"
#include "match/prepared.h"

namespace topomatch {

class RunningBound {
public:
  /// Starts a match of g0 (side 0) and g1 (side 1): every node in its pool.
  /// Precondition: !o.unpack_removed.
  void reset(const PreparedMrg& g0, const PreparedMrg& g1, const MatchOptions& o);
  /// Node i of side t enters NLIST with anchor `anchor` (an MPAIR element, or
  /// PreparedMrg::none for a root).
  void enter(std::uint32_t t, std::uint32_t i, std::uint32_t anchor);
  /// Node i of side t, in NLIST, is matched.
  void matched(std::uint32_t t, std::uint32_t i);
  /// Node i of side t, in NLIST, is removed without a candidate: it and every
  /// node below it drop out.
  void removed(std::uint32_t t, std::uint32_t i);
  /// The bound on SIM, given the sum of the sims of MPAIR so far.
  double value(double matched_total);

private:
  void move(std::uint32_t t, std::uint32_t bucket, std::uint32_t i, double sign);
  void ensure_bucket(std::uint32_t bucket, std::uint32_t level);
  double contribution(std::uint32_t bucket) const;
  std::uint32_t bucket_of(std::uint32_t t, std::uint32_t i) const;

  const PreparedMrg* mrg_[2] = {nullptr, nullptr};
  bool drift_ = false;
  std::uint32_t nc_ = 2, bins_ = 0, cells_ = 0, levels_ = 0;
  std::vector<double> weight_;               // per component
  std::vector<double> amount_[2];            // per bucket and component
  std::vector<std::uint32_t> count_[2];      // nodes per bucket
  std::vector<std::uint32_t> bucket_level_;  // per bucket
  std::vector<std::uint32_t> where_[2];      // per node: its bucket (or none once out)
  std::vector<std::uint32_t> walk_;
  double open_ = 0;  // without the drift credit: sum of the buckets' contributions
  // With it: per side, level and component the total T_t; per level its
  // weighted sum of minima, recomputed when dirty.
  std::vector<double> total_[2];
  std::vector<double> level_value_;
  std::vector<std::uint8_t> dirty_;
};

}  // namespace topomatch
