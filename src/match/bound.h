#pragma once
// Upper bounds on SIM (section 5), a property of the matcher: they let an
// exact top-k search skip most comparisons (db/search.h, docs/retrieval.md).

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "match/match.h"
#include "match/prepared.h"

namespace topomatch {

/// Sums of a(m), l(m) and of each area bin over the R-nodes of one (level,
/// range), for every (level, range) that holds a node, in increasing (level,
/// range) order. `bins` holds PreparedMrg::bin_count() values (none without bins).
struct RangeSum {
  std::uint32_t level = 0;
  std::uint32_t range = 0;
  double a = 0;
  double l = 0;
  std::vector<double> bins;
  /// R-edges from these nodes to nodes of range + 1 of the level (the drift
  /// credit's boundaries); unknown_edges when not counted (no reach cap).
  std::uint32_t up_edges = unknown_edges;
  static constexpr std::uint32_t unknown_edges = 0xffffffffu;
};
using RangeSums = std::vector<RangeSum>;

/// The range sums of an MRG; O(nodes x bins).
RangeSums range_sums(const PreparedMrg& mrg);

/// Range sums in 2 x (2 + bins) + 1 bytes per (level, range), for a
/// resident search index: each value is stored as a 16-bit multiple of one
/// step per level (the level's largest value / 65535), rounded up, so that
/// the bound computed from them is still >= SIM (and above the exact bound by
/// at most one step per value), and RangeSum::up_edges in one byte,
/// unknown_count (255) when it is not known or above 254 (the bound then uses
/// the other side's count only: a saturated byte is never a count). The
/// (level, range) keys are stored only when some range between the first and
/// the last holds no node (a connected surface has a node in every range).
/// Format version 2; version 1 (no edge counts: every count unknown) is
/// still read.
class CompactRangeSums {
public:
  CompactRangeSums() = default;
  /// Precondition: every value finite and >= 0 (as PreparedMrg guarantees).
  explicit CompactRangeSums(const RangeSums& sums);

  std::size_t cell_count() const { return cells_; }
  std::uint32_t bin_count() const { return bin_count_; }
  /// Heap bytes held.
  std::size_t memory() const {
    return values_.capacity() * sizeof(std::uint16_t) + keys_.capacity() * sizeof(std::uint16_t);
  }

  /// Serialised form (for a database index): version, bin count, steps, keys, values, edge counts.
  std::vector<std::byte> bytes() const;
  /// Reads bytes() of version 1 or 2; checks the version, counts, keys
  /// (increasing, below 2^max_rnum - 1), the steps and the edge counts (0 or
  /// unknown where the level has no next range). Throws InputError naming `what`.
  static CompactRangeSums from_bytes(std::span<const std::byte> bytes, const std::string& what);

  /// Cell c: key (2^level - 1 + range) and the rounded-up values.
  std::uint32_t key(std::size_t c) const { return keys_.empty() ? static_cast<std::uint32_t>(c) : keys_[c]; }
  double a(std::size_t c) const { return value(c, 0); }
  double l(std::size_t c) const { return value(c, 1); }
  double bin(std::size_t c, std::uint32_t b) const { return value(c, 2 + b); }
  /// True when cell c has key c for every c (no keys stored).
  bool dense() const { return keys_.empty(); }
  /// The raw values of cell c (a, l, bins, in steps) and the step of a level.
  const std::uint16_t* raw(std::size_t c) const { return values_.data() + c * (bin_count_ + 2); }
  double step(std::uint32_t level) const { return level < levels_ ? double(float_step(level)) : 0.0; }
  /// R-edges from cell c's nodes to range + 1 (RangeSum::up_edges), or
  /// unknown_count; all unknown when read from version 1 bytes.
  std::uint8_t edge_count(std::size_t c) const { return counted_ ? counts()[c] : unknown_count; }
  /// The edge counts of all cells, or null when none are known (version 1).
  const std::uint8_t* edge_counts() const { return counted_ ? counts() : nullptr; }
  static constexpr std::uint8_t unknown_count = 0xff;

private:
  double value(std::size_t c, std::size_t k) const {
    const std::uint32_t level = static_cast<std::uint32_t>(std::bit_width(key(c) + 1u)) - 1;
    return double(values_[c * (bin_count_ + 2) + k]) * double(float_step(level));
  }
  // The steps, one float per level, held after the edge counts (or the values).
  std::size_t steps_at() const {
    return std::size_t{cells_} * (bin_count_ + 2) + (counted_ ? (std::size_t{cells_} + 1) / 2 : 0);
  }
  float float_step(std::uint32_t level) const {
    float step;
    std::memcpy(&step, values_.data() + steps_at() + 2 * std::size_t{level}, sizeof step);
    return step;
  }
  void append_steps(const std::vector<float>& steps);
  // The edge counts, one byte per cell, held after the cells' values (one heap block).
  const std::uint8_t* counts() const {
    return reinterpret_cast<const std::uint8_t*>(values_.data() + std::size_t{cells_} * (bin_count_ + 2));
  }
  std::uint32_t cells_ = 0;
  std::uint16_t bin_count_ = 0;
  bool counted_ = false;             // edge counts held (else all unknown)
  std::uint8_t levels_ = 0;          // steps held
  std::vector<std::uint16_t> keys_;  // empty when the keys are 0, 1, 2, ...
  // One heap block: per cell a, l, bins; the edge counts, 2 per value (when
  // counted); the steps, a float in 2 values per level.
  std::vector<std::uint16_t> values_;
};

/// Upper bound on SIM(R, S) (section 5). Matched R-nodes share level and
/// range and every node is in at most one MPAIR element (a 5.5 set is a
/// disjoint union of nodes of one range), so over the elements of one (level,
/// range) each of the terms of sim (section 5.4: min(a), min(l), and with
/// area bins the sum over bins of min(bin)) sums to at most the minimum of
/// the two sides' sums of that quantity: the sum of minima of disjoint pieces
/// is at most the minimum of the sums. The bound is the sum over (level,
/// range) of w [b sum_bins min(B_R, B_S) + (1 - b) min(A_R, A_S)] + (1 - w)
/// min(L_R, L_S), with b = options.bin_weight when both MRGs have the same
/// number of bins (b = 0 otherwise, as the matcher does). Matcher options
/// other than w, bin_weight and drift_credit change which pairs are chosen,
/// never what may pair, so the bound holds for all of them. O(ranges of R +
/// ranges of S).
/// With options.drift_credit, attribute of R in (level, range) can also be
/// matched to S's in the adjacent ranges of that level (the credit crosses one
/// range boundary, and counts each amount once), so per level and per
/// component (a, l, each compared area bin) what SIM counts is a transport
/// between the range sums of R and S along the ranges, each R_r meeting
/// S_{r-1}, S_r and S_{r+1}. The bound is the smaller of (1) the largest such
/// transport, found exactly by a greedy, with the components weighted as sim
/// weighs them, and (2) per level and term (a, l) the smaller of the sum over
/// ranges of min(R_r, S_{r-1} + S_r + S_{r+1}) and the same with R and S
/// exchanged (area bins covered: per cell their minima sum to at most the
/// areas'). options.drift_reach caps each edge's credit (match.cpp,
/// credit_edge): with D the finest level whose ranges are at least the reach
/// wide and fill = reach 2^D (at most 1), the credit of an element P (range
/// r) with an element Q (r + 1), for a move from P in one MRG to Q in the
/// other, is at most fill x the smaller of the first MRG's part of P in P's
/// top level-max(L, D) range and the other's part of Q in Q's bottom one
/// (mirrored for a move down); nothing is capped at levels >= D when fill is
/// 1. The parts of disjoint elements are disjoint (each node has one parent),
/// so each is at most that MRG's range sum of the piece, T (top of r) or B
/// (bottom of r + 1). The cap is per edge, and one element can have edges to
/// several (a body and two legs), so the boundary's total is not bounded by
/// the pieces alone: but every edge of the credit is an R-edge between the
/// two elements' nodes in both MRGs (disjoint elements: distinct pairs of
/// elements, distinct R-edges), so a boundary has at most E = min(E_R, E_S)
/// of them, E_R and E_S the R-edges of R and of S across it
/// (RangeSum::up_edges, counted by range_sums; CompactRangeSums::edge_count;
/// a side without a cell there has none; an unknown count leaves the other
/// side's, both unknown: no cap), and the credit between R's range r and S's
/// r + 1 is at most fill E min(T_R, B_S), between S's r and R's r + 1 at most
/// fill E min(T_S, B_R). The transport (1) then lets R_r meet S_{r+1} and
/// S_{r-1} only up to those caps; leftmost-first stays optimal (S_{r-1} has
/// no later chance; a unit of S_r or S_{r+1} that a later R took is given
/// back to it over an uncapped or the same edge). The caps apply when both
/// MRGs have one rnum, drift_wide_from is beyond it and drift_either_edge is
/// off (an edge of either MRG is not an edge of both); otherwise the
/// transport is uncapped as above. Compact (rounded-up) pieces only raise the
/// caps. Either argument order is >= SIM.
/// O((2 + bins) x (ranges of R + ranges of S)).
double similarity_upper_bound(const RangeSums& r, const RangeSums& s, const MatchOptions& options);
/// The same with the entry's sums compact (rounded up: the bound only grows).
double similarity_upper_bound(const RangeSums& r, const CompactRangeSums& s, const MatchOptions& options);
/// similarity_upper_bound(query, s, options) for many entries s: the same
/// value bit for bit, with the query's sums laid out once in flat arrays so
/// that the common case (both sides dense, as on connected surfaces) is a few
/// passes over the entry's values: one without the drift credit; with it the
/// entry's values decoded once per component, the query's windowed sums
/// computed once, and the same sums, minima and band transports in the same
/// order as drift_credit_bound's (cells the other side lacks count 0 in both).
/// Thread-safe (the entry's decoded values are in thread-local buffers).
class QueryBound {
public:
  QueryBound(const RangeSums& query, const MatchOptions& options);
  double operator()(const CompactRangeSums& s) const;

private:
  double drift(const CompactRangeSums& s) const;
  void decode_entry(const CompactRangeSums& s, bool key_major, std::uint32_t nc, std::uint32_t stride,
                    std::vector<double>& entry) const;
  double windowed_bound(const double* entry, std::size_t by_key, std::size_t by_comp) const;
  // The reach-capped transports of all components on the entry's key-major values.
  void transports_together(const double* entry, std::uint32_t stride, std::uint32_t nc, const CompactRangeSums& s,
                           double* sums) const;

  const RangeSums& query_;
  const MatchOptions& options_;
  bool flat_ = false;        // the query is dense and there is no drift credit
  bool flat_drift_ = false;  // the query is dense, with the drift credit
  std::uint32_t bins_ = 0;
  std::vector<double> a_, l_, bin_;  // per cell; bins cell-major
  // With the drift credit: the query's components (a, l, bins) component-
  // major over all 2^rnum - 1 keys (0 beyond its cells), and per key its
  // windowed a and l sums (add_windowed's window over the query).
  std::uint32_t keys_ = 0;
  std::vector<double> by_component_, window_a_, window_l_, edges_;  // edges_: up_edges by key
  // The same components key-major (stride 2 + bins), and per boundary key
  // (level, b) the reach cap's factor with the query's count (fill x
  // up_edges; infinite where nothing is capped or the count is unknown), the
  // fill where the level is capped (0 where not) and its top piece's key,
  // for entries of the query's level count (the reach caps on).
  bool caps_on_ = false;
  std::vector<double> key_major_, cap_, cap_fill_;
  std::vector<std::uint32_t> cap_top_;
};

/// The bound without area bins (bin_weight 0), weight w.
double similarity_upper_bound(const RangeSums& r, const RangeSums& s, double w);

}  // namespace topomatch
