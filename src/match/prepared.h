#pragma once
// An MRG in the flat form the matcher reads (paper section 5), built once per
// MRG and reused across many matches (a database search matches one query
// against every stored MRG).

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "reeb/mrg.h"

namespace topomatch {

struct PackedPrepare;

/// Where a neighbour lies relative to a node m of level L and range r. Each
/// slot is one mu_n-range [s, t), the same for every node of m's level and
/// range, so adj([s, t), m) of section 5.3 is one sum per slot.
enum class AdjSlot : std::uint8_t {
  same_below = 0,     ///< level L, range r - 1 (same-level R-edge)
  same_above = 1,     ///< level L, range r + 1
  coarser_below = 2,  ///< level L - 1, across m's lower boundary (cross R-edge)
  coarser_above = 3,  ///< level L - 1, across m's upper boundary
  finer_below = 4,    ///< level L + 1, range 2r - 1
  finer_above = 5,    ///< level L + 1, range 2r + 2
};
inline constexpr std::size_t adj_slot_count = 6;

/// Read-only matcher view of one Mrg: per-node level, range, attribute and
/// parent; CSR children; CSR same-level neighbours split by direction (for
/// label propagation and 5.5 common neighbours); CSR neighbours over all
/// R-edges with their AdjSlot (for mat); a content key giving MRGs a total
/// order (for argument-order-free matching). Size O(nodes + edges).
class PreparedMrg {
public:
  static constexpr std::uint32_t none = 0xffffffffu;

  /// Checks everything the matcher indexes (level offsets, levels and ranges
  /// of nodes, parents, every R-edge joins adjacent mu_n-ranges, attributes
  /// finite and >= 0); throws InputError naming `what` on the first problem.
  /// Does not require Mrg::child_offsets (children are derived from parents)
  /// nor part data.
  explicit PreparedMrg(const Mrg& mrg, const std::string& what = "MRG");
  /// An empty view (rnum 0, no nodes): a buffer for assign().
  PreparedMrg() = default;

  /// Makes this the view of `mrg`, exactly as PreparedMrg(mrg, what) would,
  /// reusing this object's buffers (a search unpacks many candidates into one
  /// per thread). Same checks and throws; on a throw the view is unusable
  /// until the next successful assign().
  void assign(const Mrg& mrg, const std::string& what = "MRG");
  /// assign() with the fingerprint given instead of hashed from the content:
  /// `fingerprint` must be fingerprint() of the view of `mrg` (PackedMrg
  /// stores it when it packs, so that a search does not hash every candidate).
  void assign(const Mrg& mrg, const std::string& what, std::uint64_t fingerprint);

  std::uint32_t rnum() const { return rnum_; }
  std::uint32_t node_count() const { return static_cast<std::uint32_t>(level_.size()); }
  std::uint32_t level_begin(std::uint32_t level) const { return level_offsets_[level]; }
  std::uint32_t level_end(std::uint32_t level) const { return level_offsets_[level + 1]; }

  std::uint32_t level(std::uint32_t i) const { return level_[i]; }
  std::uint32_t range(std::uint32_t i) const { return range_[i]; }
  const Attribute& attr(std::uint32_t i) const { return attr_[i]; }
  /// Bins of a(i) (Mrg::area_bins), bin_count() values; empty span when the MRG has none.
  std::uint32_t bin_count() const { return bin_count_; }
  std::span<const double> bins(std::uint32_t i) const {
    return {bins_.data() + std::size_t{i} * bin_count_, bin_count_};
  }
  /// Parent id, or `none` at level 0.
  std::uint32_t parent(std::uint32_t i) const { return parent_[i]; }

  std::span<const std::uint32_t> children(std::uint32_t i) const { return span(child_off_, child_, i); }
  /// Same-level neighbours in range r + 1 (monotonic increase), increasing id.
  std::span<const std::uint32_t> up(std::uint32_t i) const { return span(up_off_, up_, i); }
  /// Same-level neighbours in range r - 1 (monotonic decrease), increasing id.
  std::span<const std::uint32_t> down(std::uint32_t i) const { return span(down_off_, down_, i); }
  /// Neighbours over same-level and cross-level R-edges, increasing id;
  /// adj_slots(i)[k] is the AdjSlot of adj(i)[k].
  std::span<const std::uint32_t> adj(std::uint32_t i) const { return span(adj_off_, adj_, i); }
  std::span<const std::uint8_t> adj_slots(std::uint32_t i) const {
    return {adj_slot_.data() + adj_off_[i], adj_off_[i + 1] - adj_off_[i]};
  }

  /// The (level, range) cells that hold nodes, in increasing key (1 << level) - 1 + range;
  /// per such cell its node count and the sums of a, l and each area bin over
  /// its nodes (2 + bin_count() values per cell), each added in increasing node
  /// id from 0.0: what RunningBound::reset puts in its pools (the same sums bit
  /// for bit as adding them there, computed once per view).
  std::span<const std::uint32_t> cell_keys() const { return cell_key_; }
  std::span<const std::uint32_t> cell_counts() const { return cell_count_; }
  std::span<const double> cell_sums() const { return cell_sum_; }

  /// Total order on MRG content (rnum, nodes, R-edges): -1, 0 or 1. Two MRGs
  /// compare 0 only if the matcher sees them as identical. A 64-bit
  /// fingerprint decides first; equal fingerprints fall back to the content
  /// (rebuilt then, O(nodes + edges); the fingerprint is all that is kept).
  static int compare(const PreparedMrg& x, const PreparedMrg& y);
  std::uint64_t fingerprint() const { return fingerprint_; }

private:
  friend struct PackedPrepare;  // PackedMrg::prepare (packed.cpp): fills the view from the bytes, then finish()

  // read_levels, read_nodes, then finish: every step of assign but the fingerprint.
  void read(const Mrg& mrg, const std::string& what);
  // The constructor's steps, in order; each throws InputError naming `what`.
  void read_levels(const Mrg& mrg, const std::string& what);  // rnum and level offsets
  void read_nodes(const Mrg& mrg, const std::string& what);   // level, range, attribute, bins, parent
  // With rnum, level offsets, levels, ranges, parents, attributes and bins
  // set (and checked but for the attributes): check_attributes, sum_cells,
  // derive_children and read_edges.
  void finish(std::span<const REdge> edges, std::span<const REdge> cross_edges, const std::string& what);
  void check_attributes(const std::string& what) const;  // a, l and bins finite and >= 0
  void sum_cells();                                      // cell keys, counts and sums
  void derive_children();                                // CSR children from the parents
  // adj CSR with slots, then up and down; checks every R-edge.
  void read_edges(std::span<const REdge> edges, std::span<const REdge> cross_edges, const std::string& what);
  // adj's rows from the entries read_edges placed, with up and down.
  void build_rows(const std::vector<std::uint64_t>& keys);
  void compute_fingerprint();  // fingerprint_ of content()
  // The content key: everything the matcher reads, in a canonical order.
  std::vector<std::uint64_t> content() const;
  // Calls put(v) for each value of the content key, in order.
  template <class Put>
  void for_each_content(Put&& put) const;

  static std::span<const std::uint32_t> span(const std::vector<std::uint32_t>& off,
                                             const std::vector<std::uint32_t>& data, std::uint32_t i) {
    return {data.data() + off[i], off[i + 1] - off[i]};
  }

  std::uint32_t rnum_ = 0;
  std::vector<std::uint32_t> level_offsets_;
  std::vector<std::uint32_t> level_, range_, parent_;
  std::vector<Attribute> attr_;
  std::uint32_t bin_count_ = 0;
  std::vector<double> bins_;
  std::vector<std::uint32_t> child_off_, child_;
  std::vector<std::uint32_t> up_off_, up_, down_off_, down_;
  std::vector<std::uint32_t> adj_off_, adj_;
  std::vector<std::uint8_t> adj_slot_;
  std::vector<std::uint32_t> cell_key_, cell_count_;
  std::vector<double> cell_sum_;
  std::uint64_t fingerprint_ = 0;
};

}  // namespace topomatch
