#include "match/match.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <iterator>
#include <limits>
#include <utility>

#include <fmt/format.h>

#include "common/error.h"
#include "match/running_bound.h"

namespace topomatch {

namespace {

// Node states: outside NLIST (parent not matched yet), in NLIST, in MPAIR,
// removed from NLIST without a candidate.
enum : std::uint8_t { k_outside = 0, k_in_nlist = 1, k_matched = 2, k_removed = 3 };
constexpr std::uint32_t k_none = PreparedMrg::none;

struct HeapEntry {
  double key;  // sim(m, m)
  double a;
  std::uint32_t level, range, side, id;
};

// True when x is selected after y: sim(m, m) descending, then coarser level,
// lower range, larger area, canonical side, lower id.
bool selected_after(const HeapEntry& x, const HeapEntry& y) {
  if (x.key != y.key) return x.key < y.key;
  if (x.level != y.level) return x.level > y.level;
  if (x.range != y.range) return x.range > y.range;
  if (x.a != y.a) return x.a < y.a;
  if (x.side != y.side) return x.side > y.side;
  return x.id > y.id;
}

// NLIST in selection order: a 4-ary heap whose first entry is selected first
// (selected_after). Shallower than a binary heap: fewer comparisons and moves
// of 32-byte entries per selection. Entries that compare equal are the same
// node pushed again, so the order of selections is that of any priority queue.
class SelectionHeap {
public:
  void clear() { v_.clear(); }
  bool empty() const { return v_.empty(); }
  void push(const HeapEntry& e) {
    std::size_t i = v_.size();
    v_.push_back(e);
    while (i > 0) {
      const std::size_t parent = (i - 1) / 4;
      if (!selected_after(v_[parent], e)) break;
      v_[i] = v_[parent];
      i = parent;
    }
    v_[i] = e;
  }
  // Precondition: !empty().
  HeapEntry pop() {
    const HeapEntry first = v_[0];
    const HeapEntry last = v_.back();
    v_.pop_back();
    const std::size_t n = v_.size();
    if (n == 0) return first;
    std::size_t i = 0;
    for (std::size_t child = 1; child < n; child = 4 * i + 1) {
      std::size_t next = child;
      for (std::size_t j = child + 1; j < std::min(child + 4, n); ++j)
        if (selected_after(v_[next], v_[j])) next = j;
      if (!selected_after(last, v_[next])) break;
      v_[i] = v_[next];
      i = next;
    }
    v_[i] = last;
    return first;
  }

private:
  std::vector<HeapEntry> v_;
};

using AdjSums = std::array<Attribute, adj_slot_count>;

}  // namespace

struct MatchScratch::Impl {
  struct Side {
    std::vector<std::uint8_t> state;
    std::vector<std::uint32_t> pair_of;
    // MPAIR element of the nearest matched ancestor (k_none: none), set on
    // entering NLIST; rule 1 compares these.
    std::vector<std::uint32_t> anchor;
    // MLIST as a singly linked list in `pool` (labels are appended in
    // increasing order, so each list is sorted); count and hash pre-check.
    std::vector<std::uint32_t> ml_head, ml_tail, ml_count;
    std::vector<std::uint64_t> ml_hash;
    std::vector<std::uint32_t> stamp;
    std::uint32_t stamp_now = 0;

    // Only what a run reads before writing it is cleared: state and
    // ml_count. pair_of is read only for matched nodes, anchor only for
    // nodes in NLIST, an MLIST's head, tail and hash only once its count is
    // non-zero, all written before; stamps keep counting across runs (any
    // older stamp is below the next one; the wrap clears them), so a
    // comparison that stops early does not pay for clearing them.
    void reset(std::uint32_t n) {
      state.assign(n, k_outside);
      ml_count.assign(n, 0);
      pair_of.resize(n);
      anchor.resize(n);
      ml_head.resize(n);
      ml_tail.resize(n);
      ml_hash.resize(n);
      stamp.resize(n, 0);
    }
    std::uint32_t next_stamp() {
      if (++stamp_now == 0) {  // wrapped: start over
        std::fill(stamp.begin(), stamp.end(), 0u);
        stamp_now = 1;
      }
      return stamp_now;
    }
  };
  Side side[2];
  std::vector<std::uint32_t> pool_label, pool_next;
  SelectionHeap heap;
  std::vector<std::uint32_t> queue, walk;
  // MPAIR: pair k holds side-0 nodes pair_nodes[pair_off[k] .. pair_mid[k])
  // and side-1 nodes pair_nodes[pair_mid[k] .. pair_off[k + 1]).
  std::vector<std::uint32_t> pair_nodes, pair_off, pair_mid;
  std::vector<std::uint32_t> cand, rule1_only, cur_set, best_set, group;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> common;  // (common neighbour, candidate index)
  // Matched neighbours per MPAIR label (MatchOptions::matched_adjacency).
  std::vector<std::pair<std::uint32_t, Attribute>> matched_m, matched_n;
  // MatchOptions::drift_credit: residual excess per element and component,
  // element pairs (lower range, upper range) adjacent in MRG 0 and in MRG 1.
  std::vector<double> drift_excess, drift_side0, drift_near;
  std::vector<std::uint32_t> drift_walk;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> drift_edges, drift_edges_other, drift_edges_both;
  RunningBound bound;  // similarity_bounded
};

struct MatchAccess {
  static MatchScratch::Impl& get(MatchScratch& s) { return *s.impl_; }
};

MatchScratch::MatchScratch() : impl_(std::make_unique<Impl>()) {}
MatchScratch::~MatchScratch() = default;
MatchScratch::MatchScratch(MatchScratch&&) noexcept = default;
MatchScratch& MatchScratch::operator=(MatchScratch&&) noexcept = default;

namespace {

void check_options(const MatchOptions& o) {
  if (!(o.w >= 0 && o.w <= 1)) throw InputError(fmt::format("match: w = {} outside [0, 1]", o.w));
  if (!(o.bin_weight >= 0 && o.bin_weight <= 1))
    throw InputError(fmt::format("match: bin_weight = {} outside [0, 1]", o.bin_weight));
  if (!(o.drift_reach > 0 && o.drift_reach <= 1))
    throw InputError(fmt::format("match: drift_reach = {} outside (0, 1]", o.drift_reach));
  if (o.drift_wide_from > max_rnum)
    throw InputError(fmt::format("match: drift_wide_from = {} outside [0, {}]", o.drift_wide_from, max_rnum));
  if (o.max_exhaustive_set < 2 || o.max_exhaustive_set > 16)
    throw InputError(fmt::format("match: max_exhaustive_set = {} outside [2, 16]", o.max_exhaustive_set));
}

void check_comparable(const PreparedMrg& r, const PreparedMrg& s) { require_same_rnum(r.rnum(), s.rnum(), "match"); }

// One run of the matching algorithm on (g0, g1) in canonical order.
class Matcher {
public:
  Matcher(const PreparedMrg& g0, const PreparedMrg& g1, const MatchOptions& o, MatchScratch::Impl& sc,
          MatchStats& stats)
      : mrg_{&g0, &g1},
        options_(o),
        w_(o.w),
        sets_(o.boundary_sets),
        matched_adj_(o.matched_adjacency),
        matched_presence_(o.matched_presence),
        max_exhaustive_set_(o.max_exhaustive_set),
        label_rule_(o.label_rule),
        unpack_removed_(o.unpack_removed),
        bin_weight_(o.bin_weight),
        drift_credit_(o.drift_credit),
        drift_reach_(o.drift_reach),
        drift_wide_from_(o.drift_wide_from),
        drift_either_edge_(o.drift_either_edge),
        scratch_(sc),
        stats_(stats) {}

  // similarity_bounded: keep the running bound (match/running_bound.h) and
  // stop once it is below `threshold`; `lowest` records its lowest value.
  void bound_by(double threshold, double* lowest) {
    bounded_ = true;
    threshold_ = threshold;
    lowest_ = lowest;
  }
  bool stopped() const { return stopped_; }

  double run(std::vector<MatchedPair>* pairs) {
    for (int t = 0; t < 2; ++t) scratch_.side[t].reset(mrg_[t]->node_count());
    scratch_.pool_label.clear();
    scratch_.pool_next.clear();
    scratch_.heap.clear();
    scratch_.pair_nodes.clear();
    scratch_.pair_off.assign(1, 0);
    scratch_.pair_mid.clear();

    if (bounded_) scratch_.bound.reset(*mrg_[0], *mrg_[1], options_);
    // Step 1: the coarsest R-nodes of both MRGs.
    for (std::uint32_t t = 0; t < 2; ++t)
      for (std::uint32_t i = mrg_[t]->level_begin(0); i < mrg_[t]->level_end(0); ++i) enter(t, i, k_none);

    double total = 0;
    if (bounded_ && below_threshold(total)) return bound_value_;
    while (!scratch_.heap.empty()) {
      const HeapEntry e = scratch_.heap.pop();
      if (scratch_.side[e.side].state[e.id] != k_in_nlist) continue;  // lazy deletion
      ++stats_.selections;
      const double sim = select(e.side, e.id, pairs);
      if (sim >= 0) total += sim;
      if (bounded_ && below_threshold(total)) return bound_value_;
    }
    if (lowest_) *lowest_ = std::min(*lowest_, scratch_.bound.value(total));
    if (drift_credit_) total += credit_drift(pairs);
    return std::min(total, 1.0);
  }

private:
  // The running bound's check (its value with the MPAIR sims so far).
  bool below_threshold(double total) {
    bound_value_ = scratch_.bound.value(total);
    if (lowest_) *lowest_ = std::min(*lowest_, bound_value_);
    stopped_ = bound_value_ < threshold_;
    return stopped_;
  }

  double self_sim(const Attribute& x) const { return w_ * x.a + (1 - w_) * x.l; }
  double loss(const Attribute& x, const Attribute& y) const {
    return 0.5 * (self_sim(x) + self_sim(y)) - attribute_sim(x, y, w_);
  }

  void enter(std::uint32_t t, std::uint32_t i, std::uint32_t anchor) {
    const PreparedMrg& g = *mrg_[t];
    scratch_.side[t].state[i] = k_in_nlist;
    scratch_.side[t].anchor[i] = anchor;
    scratch_.heap.push({self_sim(g.attr(i)), g.attr(i).a, g.level(i), g.range(i), t, i});
    if (bounded_) scratch_.bound.enter(t, i, anchor);
  }

  bool mlist_equal(std::uint32_t s, std::uint32_t m, std::uint32_t o, std::uint32_t n) const {
    const auto& x = scratch_.side[s];
    const auto& y = scratch_.side[o];
    const std::uint32_t count = x.ml_count[m];
    if (count != y.ml_count[n]) return false;
    if (count == 0) return true;  // two empty MLISTs (head and hash unset)
    if (x.ml_hash[m] != y.ml_hash[n]) return false;
    for (std::uint32_t p = x.ml_head[m], q = y.ml_head[n]; p != k_none;
         p = scratch_.pool_next[p], q = scratch_.pool_next[q])
      if (scratch_.pool_label[p] != scratch_.pool_label[q]) return false;
    return true;
  }

  void append_label(std::uint32_t t, std::uint32_t i, std::uint32_t label) {
    auto& sd = scratch_.side[t];
    if (sd.state[i] == k_matched || sd.state[i] == k_removed) return;  // never compared again
    if (label_rule_ == LabelRule::in_nlist && sd.state[i] != k_in_nlist) return;
    const auto slot = static_cast<std::uint32_t>(scratch_.pool_label.size());
    scratch_.pool_label.push_back(label);
    scratch_.pool_next.push_back(k_none);
    if (sd.ml_count[i] == 0) {  // head, tail and hash are set here first
      sd.ml_head[i] = slot;
      sd.ml_hash[i] = 0;
    } else {
      scratch_.pool_next[sd.ml_tail[i]] = slot;
    }
    sd.ml_tail[i] = slot;
    ++sd.ml_count[i];
    sd.ml_hash[i] = (sd.ml_hash[i] ^ (label + 1ull)) * 0x100000001b3ull;
    ++stats_.label_appends;
  }

  // Section 5.2: the label goes from the matched nodes along same-level
  // R-edges in the direction of monotonic increase and of monotonic decrease
  // of the mu_n-range, through any node, to every node of that level reached.
  void propagate(std::uint32_t t, const std::uint32_t* seeds, std::size_t count, std::uint32_t label) {
    if (label_rule_ == LabelRule::none) return;
    const bool one_step = label_rule_ == LabelRule::one_step;
    const PreparedMrg& g = *mrg_[t];
    auto& sd = scratch_.side[t];
    const std::uint32_t now = sd.next_stamp();
    for (std::size_t k = 0; k < count; ++k) sd.stamp[seeds[k]] = now;
    for (int dir = 0; dir < 2; ++dir) {
      scratch_.queue.assign(seeds, seeds + count);
      for (std::size_t head = 0; head < scratch_.queue.size(); ++head) {
        const std::uint32_t x = scratch_.queue[head];
        for (std::uint32_t y : dir == 0 ? g.up(x) : g.down(x)) {
          if (sd.stamp[y] == now) continue;
          sd.stamp[y] = now;
          append_label(t, y, label);
          if (!one_step) scratch_.queue.push_back(y);
        }
      }
    }
  }

  // adj([s, t), x) of section 5.3 for a set of nodes of side t, limited to
  // nodes in NLIST, over same-level and cross-level R-edges; a neighbour of
  // several members counts once. With `matched`, the same walk also collects
  // the neighbours in MPAIR, summed per MPAIR label and sorted by label
  // (MatchOptions::matched_adjacency).
  AdjSums adj_sums(std::uint32_t t, const std::uint32_t* nodes, std::size_t count,
                   std::vector<std::pair<std::uint32_t, Attribute>>* matched = nullptr) {
    const PreparedMrg& g = *mrg_[t];
    auto& sd = scratch_.side[t];
    AdjSums sums{};
    if (matched) matched->clear();
    // adj(i) holds no repeats, so one member needs no stamps.
    const std::uint32_t now = count > 1 ? sd.next_stamp() : 0;
    for (std::size_t k = 0; k < count; ++k) {
      const auto nb = g.adj(nodes[k]);
      const auto slots = g.adj_slots(nodes[k]);
      for (std::size_t j = 0; j < nb.size(); ++j) {
        const std::uint32_t y = nb[j];
        const bool in_nlist = sd.state[y] == k_in_nlist;
        if (!in_nlist && !(matched && sd.state[y] == k_matched)) continue;
        if (count > 1) {
          if (sd.stamp[y] == now) continue;
          sd.stamp[y] = now;
        }
        if (in_nlist) sums[slots[j]] += g.attr(y);
        else matched->emplace_back(sd.pair_of[y], g.attr(y));
      }
    }
    if (matched) combine_by_label(*matched);
    return sums;
  }

  // Sorts (label, attribute) entries and sums those of one label.
  static void combine_by_label(std::vector<std::pair<std::uint32_t, Attribute>>& out) {
    // Total order (label, a, l): equal keys are equal values, so sums do not depend on the sort.
    std::sort(out.begin(), out.end(), [](const auto& x, const auto& y) {
      if (x.first != y.first) return x.first < y.first;
      return x.second.a != y.second.a ? x.second.a < y.second.a : x.second.l < y.second.l;
    });
    std::size_t w = 0;
    for (std::size_t k = 0; k < out.size(); ++k) {
      if (w > 0 && out[w - 1].first == out[k].first) out[w - 1].second += out[k].second;
      else out[w++] = out[k];
    }
    out.resize(w);
  }

  // sum over MPAIR labels L of loss(matched neighbours of m in L, of n in L);
  // with matched_presence only the labels next to one of the two count.
  double matched_loss(const std::vector<std::pair<std::uint32_t, Attribute>>& x,
                      const std::vector<std::pair<std::uint32_t, Attribute>>& y) const {
    double v = 0;
    std::size_t i = 0, j = 0;
    while (i < x.size() || j < y.size()) {
      if (j == y.size() || (i < x.size() && x[i].first < y[j].first)) {
        v += loss(x[i++].second, Attribute{});
      } else if (i == x.size() || y[j].first < x[i].first) {
        v += loss(Attribute{}, y[j++].second);
      } else {
        if (!matched_presence_) v += loss(x[i].second, y[j].second);
        ++i;
        ++j;
      }
    }
    return v;
  }

  // sim(m, set) of section 5.4 for node m of side s and nodes `set` of side
  // o; with area bins (Mrg::area_bins) the area term is the sum over bins of
  // the smaller share, so that only area of like kind counts as matched.
  double pair_sim(std::uint32_t s, std::uint32_t m, const std::uint32_t* set, std::size_t count) const {
    const PreparedMrg& gs = *mrg_[s];
    const PreparedMrg& go = *mrg_[1 - s];
    Attribute sum;
    for (std::size_t k = 0; k < count; ++k) sum += go.attr(set[k]);
    const std::uint32_t nb = gs.bin_count();
    if (nb == 0 || go.bin_count() != nb || bin_weight_ == 0) return attribute_sim(gs.attr(m), sum, w_);
    const auto bm = gs.bins(m);
    double a = 0;
    for (std::uint32_t b = 0; b < nb; ++b) {
      double y = 0;
      for (std::size_t k = 0; k < count; ++k) y += go.bins(set[k])[b];
      a += std::min(bm[b], y);
    }
    a = bin_weight_ * a + (1 - bin_weight_) * std::min(gs.attr(m).a, sum.a);
    return w_ * a + (1 - w_) * std::min(gs.attr(m).l, sum.l);
  }

  double mat(const Attribute& am, const AdjSums& adj_m, const Attribute& an, const AdjSums& adj_n, double pair) const {
    double v = -(0.5 * (self_sim(am) + self_sim(an)) - pair);
    for (std::size_t k = 0; k < adj_slot_count; ++k) v -= loss(adj_m[k], adj_n[k]);
    return v;
  }

  // Is (value, members) a better choice than the best so far? Larger mat,
  // then fewer members, then lexicographically smaller ids.
  bool better(double v, const std::vector<std::uint32_t>& members) const {
    if (best_set_size_ == 0) return true;
    if (v != best_mat_) return v > best_mat_;
    if (members.size() != scratch_.best_set.size()) return members.size() < scratch_.best_set.size();
    return std::lexicographical_compare(members.begin(), members.end(), scratch_.best_set.begin(),
                                        scratch_.best_set.end());
  }

  void consider(double v, const std::vector<std::uint32_t>& members) {
    if (!better(v, members)) return;
    best_mat_ = v;
    scratch_.best_set.assign(members.begin(), members.end());
    best_set_size_ = members.size();
  }

  void try_set(std::uint32_t o, const Attribute& am, const AdjSums& adj_m) {
    std::sort(scratch_.cur_set.begin(), scratch_.cur_set.end());
    const PreparedMrg& g = *mrg_[o];
    Attribute sum;
    for (std::uint32_t c : scratch_.cur_set) sum += g.attr(c);
    auto* matched = matched_adj_ ? &scratch_.matched_n : nullptr;
    const AdjSums adj_set = adj_sums(o, scratch_.cur_set.data(), scratch_.cur_set.size(), matched);
    ++stats_.sets_tried;
    double v = mat(am, adj_m, sum, adj_set, pair_sim(1 - o, m_, scratch_.cur_set.data(), scratch_.cur_set.size()));
    if (matched) v -= matched_loss(scratch_.matched_m, *matched);
    consider(v, scratch_.cur_set);
  }

  // Section 5.5: every set of >= 2 candidates adjacent (same-level R-edge) to
  // one common R-node, bounded as documented on MatchOptions.
  void try_boundary_sets(std::uint32_t o, const Attribute& am, const AdjSums& adj_m) {
    const PreparedMrg& g = *mrg_[o];
    auto& common = scratch_.common;
    common.clear();
    for (std::uint32_t k = 0; k < scratch_.cand.size(); ++k) {
      for (std::uint32_t y : g.up(scratch_.cand[k])) common.emplace_back(y, k);
      for (std::uint32_t y : g.down(scratch_.cand[k])) common.emplace_back(y, k);
    }
    std::sort(common.begin(), common.end());
    for (std::size_t b = 0; b < common.size();) {
      std::size_t e = b + 1;
      while (e < common.size() && common[e].first == common[b].first) ++e;
      const std::size_t k = e - b;
      if (k >= 2) {
        scratch_.group.clear();
        for (std::size_t j = b; j < e; ++j) scratch_.group.push_back(scratch_.cand[common[j].second]);
        if (k <= max_exhaustive_set_) {
          for (std::uint32_t mask = 1; mask < (1u << k); ++mask) {
            if (std::popcount(mask) < 2) continue;
            scratch_.cur_set.clear();
            for (std::size_t j = 0; j < k; ++j)
              if (mask & (1u << j)) scratch_.cur_set.push_back(scratch_.group[j]);
            try_set(o, am, adj_m);
          }
        } else {
          ++stats_.set_bound_hits;
          std::sort(scratch_.group.begin(), scratch_.group.end(), [&](std::uint32_t x, std::uint32_t y) {
            const double sx = self_sim(g.attr(x)), sy = self_sim(g.attr(y));
            return sx != sy ? sx > sy : x < y;
          });
          for (std::size_t len = 2; len <= k; ++len) {
            scratch_.cur_set.assign(scratch_.group.begin(), scratch_.group.begin() + static_cast<std::ptrdiff_t>(len));
            try_set(o, am, adj_m);
          }
        }
      }
      b = e;
    }
  }

  // Candidates of m (5.2) into scratch_.cand, increasing id: nodes of the other
  // side in NLIST with m's level and range whose nearest matched ancestor lies
  // in the MPAIR element of m's (rule 1; without unpack_removed that ancestor
  // is the parent), and with m's MLIST (rule 2, as options.label_rule reads it).
  void find_candidates(std::uint32_t s, std::uint32_t m) {
    const std::uint32_t o = 1 - s;
    const PreparedMrg& gs = *mrg_[s];
    const PreparedMrg& go = *mrg_[o];
    const std::uint32_t level = gs.level(m), range = gs.range(m);
    const auto& so = scratch_.side[o];
    // Walk down from the anchor's nodes (or the other MRG's roots) through
    // removed nodes, which unpacked without a match, to m's level.
    scratch_.walk.clear();
    const std::uint32_t p = scratch_.side[s].anchor[m];
    if (p == k_none) {
      for (std::uint32_t c = go.level_begin(0); c < go.level_end(0); ++c) scratch_.walk.push_back(c);
    } else {
      const std::uint32_t b = o == 0 ? scratch_.pair_off[p] : scratch_.pair_mid[p];
      const std::uint32_t e = o == 0 ? scratch_.pair_mid[p] : scratch_.pair_off[p + 1];
      for (std::uint32_t k = b; k < e; ++k)
        for (std::uint32_t c : go.children(scratch_.pair_nodes[k])) scratch_.walk.push_back(c);
    }
    scratch_.cand.clear();
    scratch_.rule1_only.clear();  // candidates by rule 1 alone, for LabelRule::prefer
    while (!scratch_.walk.empty()) {
      const std::uint32_t c = scratch_.walk.back();
      scratch_.walk.pop_back();
      if (go.level(c) < level) {
        if (so.state[c] == k_removed)
          for (std::uint32_t x : go.children(c)) scratch_.walk.push_back(x);
        continue;
      }
      if (go.range(c) != range || so.state[c] != k_in_nlist || so.anchor[c] != p) continue;
      if (label_rule_ == LabelRule::none || mlist_equal(s, m, o, c)) scratch_.cand.push_back(c);
      else if (label_rule_ == LabelRule::prefer) scratch_.rule1_only.push_back(c);
    }
    if (scratch_.cand.empty()) scratch_.cand.swap(scratch_.rule1_only);
    std::sort(scratch_.cand.begin(), scratch_.cand.end());
  }

  // Steps 2 and 3 for the selected node m of side s; returns the sim added
  // to SIM, or -1 when m had no candidate and was removed.
  double select(std::uint32_t s, std::uint32_t m, std::vector<MatchedPair>* pairs) {
    const std::uint32_t o = 1 - s;
    const PreparedMrg& gs = *mrg_[s];
    const PreparedMrg& go = *mrg_[o];
    find_candidates(s, m);
    m_ = m;
    if (scratch_.cand.empty()) {
      scratch_.side[s].state[m] = k_removed;
      ++stats_.removed;
      if (bounded_) scratch_.bound.removed(s, m);
      if (unpack_removed_)
        for (std::uint32_t c : gs.children(m)) enter(s, c, scratch_.side[s].anchor[m]);
      return -1;
    }

    const Attribute& am = gs.attr(m);
    const AdjSums adj_m = adj_sums(s, &m, 1, matched_adj_ ? &scratch_.matched_m : nullptr);
    best_set_size_ = 0;
    best_mat_ = 0;
    for (std::uint32_t c : scratch_.cand) {
      scratch_.cur_set.assign(1, c);
      ++stats_.singles_tried;
      auto* matched = matched_adj_ ? &scratch_.matched_n : nullptr;
      double v = mat(am, adj_m, go.attr(c), adj_sums(o, &c, 1, matched), pair_sim(s, m, &c, 1));
      if (matched) v -= matched_loss(scratch_.matched_m, *matched);
      consider(v, scratch_.cur_set);
    }
    if (sets_ && scratch_.cand.size() >= 2) try_boundary_sets(o, am, adj_m);

    // Step 3: into MPAIR, label propagation, children into NLIST.
    const auto label = static_cast<std::uint32_t>(scratch_.pair_off.size() - 1);
    const double sim = pair_sim(s, m, scratch_.best_set.data(), scratch_.best_set.size());
    if (s == 0) {
      scratch_.pair_nodes.push_back(m);
      scratch_.pair_mid.push_back(static_cast<std::uint32_t>(scratch_.pair_nodes.size()));
      scratch_.pair_nodes.insert(scratch_.pair_nodes.end(), scratch_.best_set.begin(), scratch_.best_set.end());
    } else {
      scratch_.pair_nodes.insert(scratch_.pair_nodes.end(), scratch_.best_set.begin(), scratch_.best_set.end());
      scratch_.pair_mid.push_back(static_cast<std::uint32_t>(scratch_.pair_nodes.size()));
      scratch_.pair_nodes.push_back(m);
    }
    scratch_.pair_off.push_back(static_cast<std::uint32_t>(scratch_.pair_nodes.size()));
    scratch_.side[s].state[m] = k_matched;
    scratch_.side[s].pair_of[m] = label;
    for (std::uint32_t c : scratch_.best_set) {
      scratch_.side[o].state[c] = k_matched;
      scratch_.side[o].pair_of[c] = label;
    }
    if (bounded_) {
      scratch_.bound.matched(s, m);
      for (std::uint32_t c : scratch_.best_set) scratch_.bound.matched(o, c);
    }
    propagate(s, &m, 1, label);
    propagate(o, scratch_.best_set.data(), scratch_.best_set.size(), label);
    for (std::uint32_t c : gs.children(m)) enter(s, c, label);
    for (std::uint32_t n : scratch_.best_set)
      for (std::uint32_t c : go.children(n)) enter(o, c, label);
    ++stats_.matches;
    if (scratch_.best_set.size() > 1) ++stats_.set_matches;

    if (pairs) {
      MatchedPair mp;
      mp.level = gs.level(m);
      mp.sim = sim;
      std::vector<NodeId>& mine = s == 0 ? mp.r_nodes : mp.s_nodes;
      std::vector<NodeId>& theirs = s == 0 ? mp.s_nodes : mp.r_nodes;
      mine.push_back(NodeId(m));
      for (std::uint32_t c : scratch_.best_set) theirs.push_back(NodeId(c));
      pairs->push_back(std::move(mp));
    }
    return sim;
  }

  // Attribute components of the sum over side t's nodes of MPAIR element k:
  // a, l, then the area bins; out has 2 + bins values.
  void element_components(std::uint32_t t, std::uint32_t k, std::uint32_t bins, double* out) const {
    const PreparedMrg& g = *mrg_[t];
    const std::uint32_t b = t == 0 ? scratch_.pair_off[k] : scratch_.pair_mid[k];
    const std::uint32_t e = t == 0 ? scratch_.pair_mid[k] : scratch_.pair_off[k + 1];
    std::fill(out, out + 2 + bins, 0.0);
    for (std::uint32_t j = b; j < e; ++j) {
      const std::uint32_t x = scratch_.pair_nodes[j];
      out[0] += g.attr(x).a;
      out[1] += g.attr(x).l;
      for (std::uint32_t c = 0; c < bins; ++c) out[2 + c] += g.bins(x)[c];
    }
  }

  // Attribute components (as element_components) of the part of side t's
  // nodes of MPAIR element k that lies in the level-`depth` range next to the
  // element's upper (top) or lower boundary: the descendants reached by
  // always taking the upper (lower) half of a node's range.
  void boundary_components(std::uint32_t t, std::uint32_t k, bool top, std::uint32_t depth, std::uint32_t bins,
                           double* out) {
    const PreparedMrg& g = *mrg_[t];
    const std::uint32_t b = t == 0 ? scratch_.pair_off[k] : scratch_.pair_mid[k];
    const std::uint32_t e = t == 0 ? scratch_.pair_mid[k] : scratch_.pair_off[k + 1];
    auto& walk = scratch_.drift_walk;
    walk.assign(scratch_.pair_nodes.begin() + b, scratch_.pair_nodes.begin() + e);
    std::fill(out, out + 2 + bins, 0.0);
    while (!walk.empty()) {
      const std::uint32_t x = walk.back();
      walk.pop_back();
      if (g.level(x) < depth) {
        const std::uint32_t half = 2 * g.range(x) + (top ? 1 : 0);
        for (std::uint32_t c : g.children(x))
          if (g.range(c) == half) walk.push_back(c);
        continue;
      }
      out[0] += g.attr(x).a;
      out[1] += g.attr(x).l;
      for (std::uint32_t c = 0; c < bins; ++c) out[2 + c] += g.bins(x)[c];
    }
  }

  // MatchOptions::drift_reach: the most of each component that can have
  // crossed the boundary between P (below) and Q (above) by a drift of one
  // level-depth range: near[0 .. nc) for a move from P on side 0 to Q on side
  // 1 (the smaller of P's top piece on side 0 and Q's bottom piece on side 1),
  // near[nc .. 2 nc) for a move from Q on side 0 to P on side 1.
  void drift_caps(std::uint32_t p, std::uint32_t q, std::uint32_t depth, std::uint32_t bins, double* near) {
    const std::uint32_t nc = 2 + bins;
    double* piece = near + 2 * nc;  // 2 nc more: scratch
    boundary_components(0, p, true, depth, bins, near);
    boundary_components(1, q, false, depth, bins, piece);
    for (std::uint32_t c = 0; c < nc; ++c) near[c] = std::min(near[c], piece[c]);
    boundary_components(0, q, false, depth, bins, near + nc);
    boundary_components(1, p, true, depth, bins, piece);
    for (std::uint32_t c = 0; c < nc; ++c) near[nc + c] = std::min(near[nc + c], piece[c]);
  }

  // MatchOptions::drift_credit: MPAIR elements P (range r) and Q (range r + 1)
  // joined by a same-level R-edge in both MRGs share a boundary; attribute
  // that one MRG has in excess in P and the other in Q moved across that
  // boundary and is credited as matched, at most what lies within
  // MatchOptions::drift_reach of the boundary. Elements are visited in MPAIR
  // order, each amount is credited once (residuals). Returns the credit; half of
  // each edge's credit is added to the sim of each of its two pairs.
  double credit_drift(std::vector<MatchedPair>* pairs) {
    const std::uint32_t count = static_cast<std::uint32_t>(scratch_.pair_mid.size());
    const std::uint32_t nb = mrg_[0]->bin_count() == mrg_[1]->bin_count() && bin_weight_ > 0 ? mrg_[0]->bin_count() : 0;
    const std::uint32_t nc = 2 + nb;
    auto& excess = scratch_.drift_excess;  // per element and component: side 1 minus side 0
    excess.assign(std::size_t{count} * nc, 0.0);
    auto& side0 = scratch_.drift_side0;
    side0.resize(nc);
    for (std::uint32_t k = 0; k < count; ++k) {
      element_components(0, k, nb, side0.data());
      double* e = excess.data() + std::size_t{k} * nc;
      element_components(1, k, nb, e);
      for (std::uint32_t c = 0; c < nc; ++c) e[c] -= side0[c];
    }
    collect_drift_edges(count);
    // The reach as a piece of level `depth` (the finest whose ranges are at
    // least drift_reach wide) scaled by `fill` (drift_reach over its width).
    const std::uint32_t finest = mrg_[0]->rnum() - 1;
    std::uint32_t depth = 0;
    while (depth < finest && std::ldexp(drift_reach_, static_cast<int>(depth) + 1) <= 1) ++depth;
    const double fill = std::min(1.0, std::ldexp(drift_reach_, static_cast<int>(depth)));
    scratch_.drift_near.resize(4 * std::size_t{nc});
    double credit = 0;
    for (const auto& [p, q] : scratch_.drift_edges_both)
      credit += credit_to(p, q, credit_edge(p, q, nb, depth, fill), pairs);
    if (drift_wide_from_ < mrg_[0]->rnum()) credit += credit_wide(nb, pairs);
    return credit;
  }

  // Adds half of `v` to the sim of each of elements p and q; returns v.
  static double credit_to(std::uint32_t p, std::uint32_t q, double v, std::vector<MatchedPair>* pairs) {
    if (pairs) {
      (*pairs)[p].sim += 0.5 * v;
      (*pairs)[q].sim += 0.5 * v;
    }
    return v;
  }

  // MatchOptions::drift_wide_from: the residual excesses of P and U two
  // ranges apart at levels >= drift_wide_from, joined through a Q by edges
  // (P, Q) and (Q, U) of drift_edges_both, paired up uncapped, in the order of
  // those edges. Returns the credit.
  double credit_wide(std::uint32_t nb, std::vector<MatchedPair>* pairs) {
    const auto& both = scratch_.drift_edges_both;
    double credit = 0;
    for (const auto& [p, q] : both) {
      if (mrg_[0]->level(scratch_.pair_nodes[scratch_.pair_off[p]]) < drift_wide_from_) continue;
      const auto from = std::lower_bound(both.begin(), both.end(), std::pair<std::uint32_t, std::uint32_t>{q, 0});
      for (auto it = from; it != both.end() && it->first == q; ++it)
        credit += credit_to(p, it->second, credit_edge(p, it->second, nb, 0, 1.0), pairs);
    }
    return credit;
  }

  // The pairs (lower range, upper range) of MPAIR elements joined by a
  // same-level R-edge in both MRGs, sorted, into scratch_.drift_edges_both.
  void collect_drift_edges(std::uint32_t count) {
    for (std::uint32_t t = 0; t < 2; ++t) {
      auto& list = t == 0 ? scratch_.drift_edges : scratch_.drift_edges_other;
      list.clear();
      const PreparedMrg& g = *mrg_[t];
      const auto& sd = scratch_.side[t];
      for (std::uint32_t k = 0; k < count; ++k) {
        const std::uint32_t b = t == 0 ? scratch_.pair_off[k] : scratch_.pair_mid[k];
        const std::uint32_t e = t == 0 ? scratch_.pair_mid[k] : scratch_.pair_off[k + 1];
        for (std::uint32_t j = b; j < e; ++j)
          for (std::uint32_t y : g.up(scratch_.pair_nodes[j]))
            if (sd.state[y] == k_matched && sd.pair_of[y] != k) list.emplace_back(k, sd.pair_of[y]);
      }
      std::sort(list.begin(), list.end());
      list.erase(std::unique(list.begin(), list.end()), list.end());
    }
    auto& both = scratch_.drift_edges_both;
    both.clear();
    if (drift_either_edge_)
      std::set_union(scratch_.drift_edges.begin(), scratch_.drift_edges.end(), scratch_.drift_edges_other.begin(),
                     scratch_.drift_edges_other.end(), std::back_inserter(both));
    else
      std::set_intersection(scratch_.drift_edges.begin(), scratch_.drift_edges.end(),
                            scratch_.drift_edges_other.begin(), scratch_.drift_edges_other.end(),
                            std::back_inserter(both));
  }

  // The credit across the boundary of elements p (below) and q (above):
  // opposite residual excesses paired up, each component capped by the
  // attribute within the reach (level `depth` pieces times `fill`) when p's
  // level is coarser than depth or fill < 1; residuals updated.
  double credit_edge(std::uint32_t p, std::uint32_t q, std::uint32_t nb, std::uint32_t depth, double fill) {
    const std::uint32_t nc = 2 + nb;
    double* ep = scratch_.drift_excess.data() + std::size_t{p} * nc;
    double* eq = scratch_.drift_excess.data() + std::size_t{q} * nc;
    const double* near = scratch_.drift_near.data();
    const bool capped = fill < 1 || depth > mrg_[0]->level(scratch_.pair_nodes[scratch_.pair_off[p]]);
    bool caps_known = false;  // computed on the first component that moved
    double moved_a = 0, moved_l = 0, moved_bins = 0;
    for (std::uint32_t c = 0; c < nc; ++c) {
      double m = 0;
      if (ep[c] < 0 && eq[c] > 0) m = std::min(-ep[c], eq[c]);
      else if (ep[c] > 0 && eq[c] < 0) m = std::min(ep[c], -eq[c]);
      if (m == 0) continue;
      if (capped) {
        if (!caps_known) drift_caps(p, q, depth, nb, scratch_.drift_near.data());
        caps_known = true;
        m = std::min(m, fill * near[ep[c] < 0 ? c : nc + c]);
        if (m == 0) continue;
      }
      ep[c] += ep[c] < 0 ? m : -m;
      eq[c] += eq[c] < 0 ? m : -m;
      (c == 0 ? moved_a : c == 1 ? moved_l : moved_bins) += m;
    }
    const double area = nb ? (1 - bin_weight_) * moved_a + bin_weight_ * moved_bins : moved_a;
    return w_ * area + (1 - w_) * moved_l;
  }

  const PreparedMrg* mrg_[2];  // the two MRGs in canonical order (side 0, side 1)
  const MatchOptions& options_;
  double w_;
  bool sets_;
  bool matched_adj_;
  bool matched_presence_;
  std::uint32_t max_exhaustive_set_;
  LabelRule label_rule_;
  bool unpack_removed_;
  double bin_weight_;
  bool drift_credit_;
  double drift_reach_;
  std::uint32_t drift_wide_from_;
  bool drift_either_edge_;
  MatchScratch::Impl& scratch_;  // NLIST, MPAIR, MLISTs and buffers, reused across matches
  MatchStats& stats_;
  double best_mat_ = 0;
  std::uint32_t m_ = 0;  // the node being matched (for try_set)
  std::size_t best_set_size_ = 0;
  bool bounded_ = false;  // bound_by
  bool stopped_ = false;
  double threshold_ = 0;
  double bound_value_ = 0;
  double* lowest_ = nullptr;
};

// What similarity_bounded asks of a run.
struct RunBound {
  double threshold = 0;
  bool* stopped = nullptr;
  double* lowest = nullptr;
};

// Runs on the canonical order of (r, s); mirrors pairs back when swapped.
double run_canonical(const PreparedMrg& r, const PreparedMrg& s, const MatchOptions& options, MatchScratch& scratch,
                     MatchStats& stats, std::vector<MatchedPair>* pairs, const RunBound* bound = nullptr) {
  check_options(options);
  check_comparable(r, s);
  const bool swapped = PreparedMrg::compare(r, s) > 0;
  Matcher matcher(swapped ? s : r, swapped ? r : s, options, MatchAccess::get(scratch), stats);
  if (bound && !options.unpack_removed) matcher.bound_by(bound->threshold, bound->lowest);
  const double sim = matcher.run(pairs);
  if (bound && bound->stopped) *bound->stopped = matcher.stopped();
  if (swapped && pairs)
    for (auto& p : *pairs) std::swap(p.r_nodes, p.s_nodes);
  return sim;
}

}  // namespace

MatchResult match(const PreparedMrg& r, const PreparedMrg& s, const MatchOptions& options, MatchScratch& scratch) {
  MatchResult result;
  result.similarity = run_canonical(r, s, options, scratch, result.stats, &result.pairs);
  return result;
}

MatchResult match(const Mrg& r, const Mrg& s, const MatchOptions& options) {
  check_comparable(r, s, "match");
  const PreparedMrg pr(r, "first MRG");
  const PreparedMrg ps(s, "second MRG");
  MatchScratch scratch;
  return match(pr, ps, options, scratch);
}

double similarity(const PreparedMrg& r, const PreparedMrg& s, const MatchOptions& options, MatchScratch& scratch) {
  MatchStats stats;
  return run_canonical(r, s, options, scratch, stats, nullptr);
}

double similarity_bounded(const PreparedMrg& r, const PreparedMrg& s, const MatchOptions& options,
                          MatchScratch& scratch, double threshold, bool* stopped, double* lowest) {
  MatchStats stats;
  if (lowest) *lowest = std::numeric_limits<double>::infinity();
  if (stopped) *stopped = false;
  const RunBound bound{threshold, stopped, lowest};
  const bool keep_bound = lowest || threshold > -std::numeric_limits<double>::infinity();
  return run_canonical(r, s, options, scratch, stats, nullptr, keep_bound ? &bound : nullptr);
}

}  // namespace topomatch
