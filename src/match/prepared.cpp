#include "match/prepared.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include <fmt/format.h>

#include "common/error.h"

namespace topomatch {

namespace {

[[noreturn]] void fail(const std::string& what, const std::string& reason) {
  throw InputError(fmt::format("{}: {}", what, reason));
}

std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  // splitmix64 finaliser over a running combination: cheap and well spread.
  h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ull;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebull;
  h ^= h >> 31;
  return h;
}

}  // namespace

PreparedMrg::PreparedMrg(const Mrg& mrg, const std::string& what) { assign(mrg, what); }

void PreparedMrg::assign(const Mrg& mrg, const std::string& what) {
  read(mrg, what);
  compute_fingerprint();
}

void PreparedMrg::assign(const Mrg& mrg, const std::string& what, std::uint64_t fingerprint) {
  read(mrg, what);
  fingerprint_ = fingerprint;
}

void PreparedMrg::read(const Mrg& mrg, const std::string& what) {
  read_levels(mrg, what);
  read_nodes(mrg, what);
  finish(mrg.edges, mrg.cross_edges, what);
}

void PreparedMrg::finish(std::span<const REdge> edges, std::span<const REdge> cross_edges, const std::string& what) {
  check_attributes(what);
  sum_cells();
  derive_children();
  read_edges(edges, cross_edges, what);
}

void PreparedMrg::check_attributes(const std::string& what) const {
  for (double b : bins_)
    if (!(b >= 0) || !std::isfinite(b)) fail(what, "an area bin is negative or not finite");
  for (std::uint32_t i = 0; i < attr_.size(); ++i) {
    const Attribute& x = attr_[i];
    if (!std::isfinite(x.a) || !std::isfinite(x.l) || x.a < 0 || x.l < 0)
      fail(what, fmt::format("R-node {} has attribute ({}, {}), expected finite and >= 0", i, x.a, x.l));
  }
}

// The cells that hold nodes in increasing key, then their counts and sums in
// node order (a dense slot per key, in this thread's buffer, while summing).
void PreparedMrg::sum_cells() {
  thread_local std::vector<std::uint32_t> slot;
  const auto n = static_cast<std::uint32_t>(level_.size());
  const std::uint32_t cells = (1u << rnum_) - 1, stride = 2 + bin_count_;
  slot.assign(cells, none);
  for (std::uint32_t i = 0; i < n; ++i) slot[(1u << level_[i]) - 1 + range_[i]] = 0;
  cell_key_.clear();
  for (std::uint32_t key = 0; key < cells; ++key)
    if (slot[key] != none) {
      slot[key] = static_cast<std::uint32_t>(cell_key_.size());
      cell_key_.push_back(key);
    }
  cell_count_.assign(cell_key_.size(), 0);
  cell_sum_.assign(cell_key_.size() * stride, 0.0);
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t k = slot[(1u << level_[i]) - 1 + range_[i]];
    double* sum = cell_sum_.data() + std::size_t{k} * stride;
    sum[0] += attr_[i].a;
    sum[1] += attr_[i].l;
    const double* b = bins_.data() + std::size_t{i} * bin_count_;
    for (std::uint32_t c = 0; c < bin_count_; ++c) sum[2 + c] += b[c];
    ++cell_count_[k];
  }
}

void PreparedMrg::read_levels(const Mrg& mrg, const std::string& what) {
  rnum_ = mrg.params.rnum;
  if (rnum_ < 1 || rnum_ > max_rnum) fail(what, fmt::format("rnum {} outside [1, {}]", rnum_, max_rnum));
  if (mrg.nodes.size() >= none) fail(what, "too many R-nodes");
  const auto n = static_cast<std::uint32_t>(mrg.nodes.size());
  if (mrg.level_offsets.size() != rnum_ + 1u)
    fail(what, fmt::format("{} level offsets for rnum {}", mrg.level_offsets.size(), rnum_));
  if (mrg.level_offsets.front() != 0 || mrg.level_offsets.back() != n)
    fail(what, "level offsets do not span the R-nodes");
  for (std::uint32_t l = 0; l < rnum_; ++l)
    if (mrg.level_offsets[l] > mrg.level_offsets[l + 1]) fail(what, "level offsets decrease");
  level_offsets_ = mrg.level_offsets;
}

void PreparedMrg::read_nodes(const Mrg& mrg, const std::string& what) {
  const auto n = static_cast<std::uint32_t>(mrg.nodes.size());
  level_.resize(n);
  range_.resize(n);
  parent_.resize(n);
  attr_.resize(n);
  if (mrg.params.area_bins > max_area_bins)
    fail(what, fmt::format("{} area bins, more than {}", mrg.params.area_bins, max_area_bins));
  if (mrg.area_bins.size() != std::size_t{n} * mrg.params.area_bins) fail(what, "area bins do not match the nodes");
  bin_count_ = mrg.params.area_bins;
  bins_ = mrg.area_bins;
  for (std::uint32_t l = 0; l < rnum_; ++l) {
    for (std::uint32_t i = level_offsets_[l]; i < level_offsets_[l + 1]; ++i) {
      const RNode& node = mrg.nodes[i];
      if (node.level != l) fail(what, fmt::format("R-node {} has level {}, expected {}", i, node.level, l));
      if (node.range >= (1u << l)) fail(what, fmt::format("R-node {} has range {} at level {}", i, node.range, l));
      level_[i] = l;
      range_[i] = node.range;
      attr_[i] = node.attr;
      if (l == 0) {
        if (node.parent.valid()) fail(what, fmt::format("coarsest R-node {} has a parent", i));
        parent_[i] = none;
      } else {
        const std::uint32_t p = node.parent.value;
        if (!node.parent.valid() || p >= n) fail(what, fmt::format("R-node {} has no valid parent", i));
        if (mrg.nodes[p].level + 1 != l || mrg.nodes[p].range != node.range / 2)
          fail(what, fmt::format("R-node {} and its parent {} do not nest", i, p));
        parent_[i] = p;
      }
    }
  }
}

// Children from parents: increasing id order falls out of the scan.
void PreparedMrg::derive_children() {
  const auto n = static_cast<std::uint32_t>(level_.size());
  child_off_.assign(n + 1, 0);
  for (std::uint32_t i = 0; i < n; ++i)
    if (parent_[i] != none) ++child_off_[parent_[i] + 1];
  for (std::uint32_t i = 0; i < n; ++i) child_off_[i + 1] += child_off_[i];
  child_.resize(child_off_[n]);
  // child_off_[p] serves as p's cursor, then is shifted back to p's start.
  for (std::uint32_t i = 0; i < n; ++i)
    if (parent_[i] != none) child_[child_off_[parent_[i]]++] = i;
  for (std::uint32_t i = n; i > 0; --i) child_off_[i] = child_off_[i - 1];
  child_off_[0] = 0;
}

// The adjacency CSR of all R-edges (each node's neighbours in increasing
// id, without repeats, each with its AdjSlot): each node's entries counted
// while the R-edges are checked, placed as (to << 8) | slot in any order,
// then transposed into rows sorted by id (build_rows). Buffers are this
// thread's.
void PreparedMrg::read_edges(std::span<const REdge> edges, std::span<const REdge> cross_edges,
                             const std::string& what) {
  thread_local std::vector<std::uint64_t> keys;
  thread_local std::vector<std::uint32_t> cursor;
  const auto n = static_cast<std::uint32_t>(level_.size());
  auto check_ids = [&](const REdge& e, const char* kind, std::size_t k) {
    if (!e.lower.valid() || !e.upper.valid() || e.lower.value >= n || e.upper.value >= n)
      fail(what, fmt::format("{} R-edge {} has an invalid end", kind, k));
  };
  adj_off_.assign(n + 1, 0);
  up_off_.assign(n + 1, 0);
  down_off_.assign(n + 1, 0);
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const REdge& e = edges[k];
    check_ids(e, "same-level", k);
    const std::uint32_t lo = e.lower.value, hi = e.upper.value;
    if (level_[lo] != level_[hi] || range_[lo] + 1 != range_[hi])
      fail(what, fmt::format("same-level R-edge {} ({}, {}) does not join adjacent ranges of one level", k, lo, hi));
    ++adj_off_[lo + 1];
    ++adj_off_[hi + 1];
    ++up_off_[lo + 1];
    ++down_off_[hi + 1];
  }
  for (std::size_t k = 0; k < cross_edges.size(); ++k) {
    const REdge& e = cross_edges[k];
    check_ids(e, "cross-level", k);
    const std::uint32_t lo = e.lower.value, hi = e.upper.value;
    const std::uint32_t llo = level_[lo], lhi = level_[hi];
    if (llo + 1 != lhi && lhi + 1 != llo)
      fail(what, fmt::format("cross-level R-edge {} ({}, {}) does not join adjacent levels", k, lo, hi));
    // The end of lower's range must be the start of upper's: (r+1)/2^L == r'/2^L'.
    const std::uint64_t end_lo = (std::uint64_t{range_[lo]} + 1) << lhi;
    const std::uint64_t start_hi = std::uint64_t{range_[hi]} << llo;
    if (end_lo != start_hi)
      fail(what, fmt::format("cross-level R-edge {} ({}, {}) does not cross one range boundary", k, lo, hi));
    ++adj_off_[lo + 1];
    ++adj_off_[hi + 1];
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    adj_off_[i + 1] += adj_off_[i];
    up_off_[i + 1] += up_off_[i];
    down_off_[i + 1] += down_off_[i];
  }
  keys.resize(adj_off_[n]);
  cursor.assign(adj_off_.begin(), adj_off_.end() - 1);
  auto place = [&](std::uint32_t from, std::uint32_t to, AdjSlot slot) {
    keys[cursor[from]++] = (std::uint64_t{to} << 8) | static_cast<std::uint8_t>(slot);
  };
  for (const REdge& e : edges) {
    place(e.lower.value, e.upper.value, AdjSlot::same_above);
    place(e.upper.value, e.lower.value, AdjSlot::same_below);
  }
  for (const REdge& e : cross_edges) {
    const std::uint32_t lo = e.lower.value, hi = e.upper.value;
    const bool hi_coarser = level_[hi] < level_[lo];
    place(lo, hi, hi_coarser ? AdjSlot::coarser_above : AdjSlot::finer_above);
    place(hi, lo, hi_coarser ? AdjSlot::finer_below : AdjSlot::coarser_below);
  }
  build_rows(keys);
}

namespace {

// The AdjSlot of y as seen from x, given that of x as seen from y.
constexpr std::uint8_t k_mirror[adj_slot_count] = {
    static_cast<std::uint8_t>(AdjSlot::same_above),    static_cast<std::uint8_t>(AdjSlot::same_below),
    static_cast<std::uint8_t>(AdjSlot::finer_above),   static_cast<std::uint8_t>(AdjSlot::finer_below),
    static_cast<std::uint8_t>(AdjSlot::coarser_above), static_cast<std::uint8_t>(AdjSlot::coarser_below)};

// Rows [off[i], end[i]) moved down to close the gaps left by skipped repeats.
void close_gaps(std::vector<std::uint32_t>& off, const std::vector<std::uint32_t>& end,
                std::vector<std::uint32_t>& data, std::vector<std::uint8_t>* slots) {
  const auto n = static_cast<std::uint32_t>(end.size());
  std::uint32_t kept = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t begin = off[i];
    off[i] = kept;
    for (std::uint32_t k = begin; k < end[i]; ++k, ++kept) {
      data[kept] = data[k];
      if (slots) (*slots)[kept] = (*slots)[k];
    }
  }
  off[n] = kept;
  data.resize(kept);
  if (slots) slots->resize(kept);
}

}  // namespace

// The placed entries transposed: the adjacency is symmetric, so taking each
// node y in increasing id and appending y to the row of each of its
// neighbours x (with the mirrored slot) fills every row in increasing id,
// without a sort; a repeated R-edge gives y twice in a row, one after the
// other, and the second is skipped (a repeat has the same slot: two nodes
// are joined only by same-level or only by cross-level R-edges, and only in
// one direction). up and down in the same pass, as adj's entries of slot
// same_above and same_below: a neighbour in range r + 1 (r - 1) of one level
// is joined only by same-level R-edges, so they are each node's same-level
// neighbours of that direction in increasing id without repeats, as a CSR
// of those edges would give.
void PreparedMrg::build_rows(const std::vector<std::uint64_t>& keys) {
  thread_local std::vector<std::uint32_t> end, up_end, down_end;
  const auto n = static_cast<std::uint32_t>(level_.size());
  adj_.resize(adj_off_[n]);
  adj_slot_.resize(adj_off_[n]);
  up_.resize(up_off_[n]);
  down_.resize(down_off_[n]);
  end.assign(adj_off_.begin(), adj_off_.end() - 1);
  up_end.assign(up_off_.begin(), up_off_.end() - 1);
  down_end.assign(down_off_.begin(), down_off_.end() - 1);
  bool repeats = false;
  for (std::uint32_t y = 0; y < n; ++y)
    for (std::uint32_t k = adj_off_[y]; k < adj_off_[y + 1]; ++k) {
      const auto x = static_cast<std::uint32_t>(keys[k] >> 8);
      const std::uint8_t slot = k_mirror[keys[k] & 0xff];
      std::uint32_t& at = end[x];
      if (at > adj_off_[x] && adj_[at - 1] == y) {
        repeats = true;
        continue;
      }
      adj_[at] = y;
      adj_slot_[at++] = slot;
      if (slot == static_cast<std::uint8_t>(AdjSlot::same_above)) up_[up_end[x]++] = y;
      else if (slot == static_cast<std::uint8_t>(AdjSlot::same_below)) down_[down_end[x]++] = y;
    }
  if (!repeats) return;
  close_gaps(adj_off_, end, adj_, &adj_slot_);
  close_gaps(up_off_, up_end, up_, nullptr);
  close_gaps(down_off_, down_end, down_, nullptr);
}

// Content key: everything the matcher reads, in a canonical order (R-edges as
// the (from, to) entries of adj, which are sorted and without repeats).
template <class Put>
void PreparedMrg::for_each_content(Put&& put) const {
  const auto n = static_cast<std::uint32_t>(level_.size());
  put(rnum_);
  put(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    put((std::uint64_t{level_[i]} << 32) | range_[i]);
    put(std::bit_cast<std::uint64_t>(attr_[i].a));
    put(std::bit_cast<std::uint64_t>(attr_[i].l));
    for (double b : bins(i)) put(std::bit_cast<std::uint64_t>(b));
    put(parent_[i]);
  }
  put(adj_.size());
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t to : adj(i)) put((std::uint64_t{i} << 32) | to);
}

void PreparedMrg::compute_fingerprint() {
  std::uint64_t h = 0x6a09e667f3bcc908ull;
  for_each_content([&](std::uint64_t v) { h = mix(h, v); });
  fingerprint_ = h;
}

std::vector<std::uint64_t> PreparedMrg::content() const {
  std::vector<std::uint64_t> out;
  out.reserve(2 + (4 + std::size_t{bin_count_}) * level_.size() + adj_.size() + 1);
  for_each_content([&](std::uint64_t v) { out.push_back(v); });
  return out;
}

int PreparedMrg::compare(const PreparedMrg& x, const PreparedMrg& y) {
  if (x.fingerprint_ != y.fingerprint_) return x.fingerprint_ < y.fingerprint_ ? -1 : 1;
  const std::vector<std::uint64_t> cx = x.content(), cy = y.content();
  const auto c = std::lexicographical_compare_three_way(cx.begin(), cx.end(), cy.begin(), cy.end());
  return c < 0 ? -1 : (c > 0 ? 1 : 0);
}

}  // namespace topomatch
