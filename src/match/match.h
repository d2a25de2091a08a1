#pragma once
// Topology Matching: SIM(R, S) of two MRGs and the matched R-node pairs
// (paper section 5). Choices the paper leaves open are in docs/matching.md.

#include <cstdint>
#include <memory>
#include <vector>

#include "match/comparable.h"
#include "match/prepared.h"
#include "reeb/mrg.h"

namespace topomatch {

/// How far the matching label of rule 2 (section 5.2) travels and where it is
/// kept; the paper says only "in the direction of a monotonic increase or
/// decrease" (docs/matching.md section 3).
enum class LabelRule : std::uint8_t {
  /// Along every strictly monotone same-level path, stored on every node not
  /// yet matched or removed, in NLIST or not (the widest reading).
  every_path = 0,
  /// Along every strictly monotone path, stored only on nodes in NLIST at the
  /// time of the match.
  in_nlist = 1,
  /// To the direct same-level neighbours of the matched nodes only.
  one_step = 2,
  /// Labels as every_path, but a preference, not a veto: when no candidate
  /// has m's MLIST, the candidates of rule 1 alone are taken.
  prefer = 3,
  /// No MLIST rule (rule 1 alone).
  none = 4,
};

struct MatchOptions {
  /// Weight of a(m) against l(m) in sim (section 5.4); the paper uses 0.5. In [0, 1].
  double w = 0.5;
  /// Section 5.5: let a node match a set of candidates adjacent to one common
  /// R-node. Off gives the one-to-one matcher of 5.3 alone.
  bool boundary_sets = true;
  /// Bound of the 5.5 search: for each common neighbour, every subset (of
  /// size >= 2) of the candidates adjacent to it is tried when there are at
  /// most this many; otherwise only the prefixes (size 2, 3, ...) of those
  /// candidates ordered by decreasing sim(n, n) (MatchStats::set_bound_hits
  /// counts these). In [2, 16].
  std::uint32_t max_exhaustive_set = 4;
  /// Not in the paper (docs/matching.md): mat() also compares the neighbours
  /// of m and n that are already in MPAIR, per matched pair, with the same
  /// loss as the adjacency term, so that a choice agrees with the matches
  /// made next to it (left/right decided once, not anew at every level).
  /// Off reproduces section 5.3, whose adj() sees only nodes in NLIST.
  bool matched_adjacency = false;
  /// With matched_adjacency (docs/matching.md section 10): an MPAIR element
  /// that both m and n touch costs nothing, whatever the attributes of the
  /// members that touch them; only elements next to one of the two count
  /// (loss of their adjacent attribute against nothing). Off compares the
  /// adjacent attributes, which for a 5.5 set element depend on which of its
  /// members happens to touch m or n, not on whether the choice agrees.
  bool matched_presence = false;
  /// Rule 2's reading (see LabelRule); every_path is this implementation's
  /// reading of the paper.
  LabelRule label_rule = LabelRule::every_path;
  /// Not in the paper (docs/matching.md): a node removed without a candidate
  /// still unpacks, and rule 1's "parents matched" becomes "nearest matched
  /// ancestors in one MPAIR element", so one missing match at a coarse level
  /// does not lose the whole subtree below it. Off is section 5.3's removal.
  bool unpack_removed = false;
  /// With area bins (Mrg::area_bins): the share of the area term that
  /// compares bins (sum over bins of the smaller share) instead of whole
  /// areas; 0 ignores the bins. In [0, 1].
  double bin_weight = 1.0;
  /// Not in the paper (docs/matching.md section 14): absorbs range drift.
  /// After the matching, for MPAIR elements P (range r) and Q (range r + 1)
  /// of one level whose nodes are joined by a same-level R-edge in both MRGs,
  /// attribute (a, l, each area bin) that one MRG has in excess in P and the
  /// other in excess in Q crossed the shared range boundary between the two
  /// shapes and counts as matched (each amount once). Changes SIM, not which
  /// nodes are matched; SIM(R, R) and the bounds hold (match/bound.h).
  bool drift_credit = false;
  /// With drift_credit: how far (in mu_n, which spans [0, 1]) attribute may
  /// have drifted between the two shapes. Only attribute within that reach of
  /// a boundary can have crossed it, so the credit across the boundary between
  /// P (below) and Q (above) is at most, per component, the attribute next to
  /// it: with D the finest level whose ranges (2^-D wide) are at least
  /// drift_reach wide, for a move from P in one MRG to Q in the other the
  /// smaller of the first MRG's part of P in P's top level-D range and the
  /// other's part of Q in Q's bottom one (mirrored for a move down), times
  /// drift_reach 2^D (at most 1: attribute spread evenly over that range).
  /// 1 never caps (the whole range may drift). In (0, 1].
  double drift_reach = 1.0;
  /// With drift_credit: at levels >= drift_wide_from, after the credit across
  /// one boundary, attribute still in excess in P (range r) on one side and in
  /// U (range r + 2) on the other, P, Q (r + 1) and U joined by same-level
  /// R-edges in both MRGs, crossed both boundaries and is credited too (not
  /// capped by drift_reach; each amount once). max_rnum (the default) never.
  /// In [0, max_rnum].
  std::uint32_t drift_wide_from = max_rnum;
  /// With drift_credit: the boundary between P and Q counts when their nodes
  /// are joined by a same-level R-edge in either MRG, not only in both (a
  /// T-set split at the boundary in one shape only leaves the edge in one).
  bool drift_either_edge = false;
};

/// One element of MPAIR: one node on one side and one or more on the other
/// (more only for a 5.5 boundary set). Ids are those of the Mrg passed in.
struct MatchedPair {
  std::uint32_t level = 0;
  std::vector<NodeId> r_nodes;  ///< increasing id
  std::vector<NodeId> s_nodes;  ///< increasing id
  double sim = 0;               ///< sim(sum of r attributes, sum of s attributes)
};

struct MatchStats {
  std::uint64_t selections = 0;      ///< nodes taken from NLIST (matched or removed)
  std::uint64_t matches = 0;         ///< elements of MPAIR
  std::uint64_t set_matches = 0;     ///< of which with a boundary set (5.5)
  std::uint64_t removed = 0;         ///< selected nodes without any candidate
  std::uint64_t singles_tried = 0;   ///< single candidates scored with mat
  std::uint64_t sets_tried = 0;      ///< boundary sets scored with mat
  std::uint64_t set_bound_hits = 0;  ///< common neighbours whose subsets were bounded to prefixes
  std::uint64_t label_appends = 0;   ///< matching labels appended to MLISTs
};

struct MatchResult {
  double similarity = 0;           ///< SIM(R, S) in [0, 1]
  std::vector<MatchedPair> pairs;  ///< MPAIR in match order
  MatchStats stats;
};

/// Reusable buffers of the matcher, so that matching one query against many
/// MRGs allocates nothing after the first few matches. One per thread.
class MatchScratch {
public:
  MatchScratch();
  ~MatchScratch();
  MatchScratch(MatchScratch&&) noexcept;
  MatchScratch& operator=(MatchScratch&&) noexcept;
  struct Impl;

private:
  friend struct MatchAccess;
  std::unique_ptr<Impl> impl_;
};

/// Runs the matching algorithm of section 5 (5.1 steps 1-4, 5.2 rules, 5.3
/// selection by sim(m, m) and choice by mat, 5.5 boundary sets) and returns
/// SIM(R, S) with MPAIR. Deterministic and argument-order free:
/// match(s, r) gives the same similarity bit for bit and the mirrored pairs.
/// Throws InputError if the MRGs cannot be compared (check_comparable: rnum,
/// scalar function; a PreparedMrg pair: rnum only), if either is malformed
/// (see PreparedMrg) or if options are out of range.
MatchResult match(const Mrg& r, const Mrg& s, const MatchOptions& options = {});
MatchResult match(const PreparedMrg& r, const PreparedMrg& s, const MatchOptions& options, MatchScratch& scratch);

/// SIM(R, S) only: the same computation as match() without recording pairs,
/// for search. Same throws.
double similarity(const PreparedMrg& r, const PreparedMrg& s, const MatchOptions& options, MatchScratch& scratch);

/// SIM(R, S) when it is at least `threshold` (a search's k-th similarity so
/// far): the match keeps the running upper bound of match/running_bound.h and
/// stops as soon as it is below `threshold`, returning that bound (a value >=
/// SIM and < threshold, *stopped set); otherwise returns similarity()'s value
/// bit for bit. -infinity never stops. With options.unpack_removed there is no
/// running bound and the match always runs to the end. `lowest` (for tests):
/// the lowest value the bound took (+infinity without one). Same throws.
double similarity_bounded(const PreparedMrg& r, const PreparedMrg& s, const MatchOptions& options,
                          MatchScratch& scratch, double threshold, bool* stopped = nullptr, double* lowest = nullptr);

/// sim(x, y) of section 5.4: w min(a) + (1 - w) min(l).
inline double attribute_sim(const Attribute& x, const Attribute& y, double w) {
  return w * (x.a < y.a ? x.a : y.a) + (1 - w) * (x.l < y.l ? x.l : y.l);
}

}  // namespace topomatch
