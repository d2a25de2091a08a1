#include "match/bound.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

#include <fmt/format.h>

#include "common/error.h"

namespace topomatch {

namespace {

constexpr std::uint8_t k_compact_version = 2;            // with the edge counts
constexpr std::uint8_t k_compact_version_uncounted = 1;  // without them: still read
constexpr double k_steps = 65535.0;

std::uint32_t cell_key(std::uint32_t level, std::uint32_t range) { return (1u << level) - 1 + range; }

// Views of one cell of either kind of sums. find(key): the cell of that key,
// or size() when there is none; O(1) when the cells are dense (cell c has key
// c, as on a connected surface), else a binary search.
template <class Cells>
std::size_t find_cell(const Cells& cells, bool dense, std::uint32_t key) {
  if (dense) return key < cells.size() ? key : cells.size();
  std::size_t lo = 0, hi = cells.size();
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (cells.key(mid) < key) lo = mid + 1;
    else hi = mid;
  }
  return lo < cells.size() && cells.key(lo) == key ? lo : cells.size();
}

bool is_dense(const RangeSums& r);

struct ExactCells {
  const RangeSums& s;
  bool dense = is_dense(s);
  std::size_t size() const { return s.size(); }
  std::size_t find(std::uint32_t key) const { return find_cell(*this, dense, key); }
  std::uint32_t key(std::size_t c) const { return cell_key(s[c].level, s[c].range); }
  double a(std::size_t c) const { return s[c].a; }
  double l(std::size_t c) const { return s[c].l; }
  double bin(std::size_t c, std::uint32_t b) const { return s[c].bins[b]; }
  // up_edges (infinite when unknown); a range without a cell has none.
  double edges(std::size_t c) const {
    return s[c].up_edges == RangeSum::unknown_edges ? std::numeric_limits<double>::infinity() : double(s[c].up_edges);
  }
  bool counted() const { return true; }
};
struct CompactCells {
  const CompactRangeSums& s;
  std::size_t size() const { return s.cell_count(); }
  std::size_t find(std::uint32_t key) const { return find_cell(*this, s.dense(), key); }
  std::uint32_t key(std::size_t c) const { return s.key(c); }
  double a(std::size_t c) const { return s.a(c); }
  double l(std::size_t c) const { return s.l(c); }
  double bin(std::size_t c, std::uint32_t b) const { return s.bin(c, b); }
  double edges(std::size_t c) const {
    const std::uint8_t e = s.edge_count(c);
    return e == CompactRangeSums::unknown_count ? std::numeric_limits<double>::infinity() : double(e);
  }
  // Without counts (version 1) every range's count is unknown, also where there is no cell.
  bool counted() const { return s.edge_counts() != nullptr; }
};

// The bound of bound.h over two sorted lists of cells; `bins` bins compared
// with weight `bin_weight` (0 bins: areas only).
template <class R, class S>
double merged_bound(const R& r, const S& s, double w, std::uint32_t bins, double bin_weight) {
  double bound = 0;
  std::size_t i = 0, j = 0;
  while (i < r.size() && j < s.size()) {
    const std::uint32_t kr = r.key(i), ks = s.key(j);
    if (kr < ks) {
      ++i;
    } else if (ks < kr) {
      ++j;
    } else {
      double area = std::min(r.a(i), s.a(j));
      if (bins > 0) {
        double binned = 0;
        for (std::uint32_t b = 0; b < bins; ++b) binned += std::min(r.bin(i, b), s.bin(j, b));
        area = bin_weight * binned + (1 - bin_weight) * area;
      }
      bound += w * area + (1 - w) * std::min(r.l(i), s.l(j));
      ++i;
      ++j;
    }
  }
  return bound;
}

// merged_bound when both sides hold cells 0, 1, 2, ... (a connected surface
// has a node in every range): level by level, no key comparisons.
double dense_bound(const RangeSums& r, const CompactRangeSums& s, double w, std::uint32_t bins, double bin_weight) {
  const std::size_t n = std::min(r.size(), s.cell_count());
  double bound = 0;
  for (std::uint32_t level = 0; (std::size_t{1} << level) - 1 < n; ++level) {
    const double step = s.step(level);
    const std::size_t end = std::min(n, (std::size_t{2} << level) - 1);
    for (std::size_t c = (std::size_t{1} << level) - 1; c < end; ++c) {
      const std::uint16_t* v = s.raw(c);
      double area = std::min(r[c].a, double(v[0]) * step);
      if (bins > 0) {
        double binned = 0;
        for (std::uint32_t b = 0; b < bins; ++b) binned += std::min(r[c].bins[b], double(v[2 + b]) * step);
        area = bin_weight * binned + (1 - bin_weight) * area;
      }
      bound += w * area + (1 - w) * std::min(r[c].l, double(v[1]) * step);
    }
  }
  return bound;
}

bool is_dense(const RangeSums& r) {
  for (std::size_t c = 0; c < r.size(); ++c)
    if (cell_key(r[c].level, r[c].range) != c) return false;
  return true;
}

std::uint32_t compared_bins(std::uint32_t r_bins, std::uint32_t s_bins, const MatchOptions& o) {
  return r_bins == s_bins && o.bin_weight != 0 ? r_bins : 0;
}

std::uint32_t bins_of(const RangeSums& s) { return s.empty() ? 0 : static_cast<std::uint32_t>(s[0].bins.size()); }

// The a (term 0) or l (term 1) sum of the cell `key` of `cells` (sorted by
// key), 0 if it has none.
template <class C>
double cell_term(const C& cells, std::uint32_t key, int term) {
  const std::size_t c = cells.find(key);
  if (c == cells.size()) return 0;
  return term == 0 ? cells.a(c) : cells.l(c);
}

// How many ranges away the drift credit can carry attribute at `level`: 2 at
// levels >= MatchOptions::drift_wide_from, else 1.
std::uint32_t band_of(std::uint32_t level, std::uint32_t wide_from) { return level >= wide_from ? 2 : 1; }

// Per level: the sum over the cells x of `from` of min(x, the window of `to`
// over x's range and the band_of ranges on each side of it in that level).
template <class F, class T>
void add_windowed(const F& from, const T& to, int term, std::uint32_t wide_from,
                  std::array<double, max_rnum>& per_level) {
  for (std::size_t c = 0; c < from.size(); ++c) {
    const std::uint32_t key = from.key(c);
    const auto level = static_cast<std::uint32_t>(std::bit_width(key + 1u)) - 1;
    const std::uint32_t first = (1u << level) - 1, last = (2u << level) - 2, band = band_of(level, wide_from);
    double window = 0;
    for (std::uint32_t k = key - std::min(band, key - first); k <= std::min(last, key + band); ++k)
      window += cell_term(to, k, term);
    per_level[level] += std::min(term == 0 ? from.a(c) : from.l(c), window);
  }
}

// The bound under the drift credit (bound.h): per level and term the smaller
// of the two windowed sums. Area bins need no term of their own: per cell
// their minima sum to at most the areas' (the bins of a node sum to its a).
template <class R, class S>
double drift_bound(const R& r, const S& s, double w, std::uint32_t wide_from) {
  std::array<double, max_rnum> ra{}, sa{}, rl{}, sl{};
  add_windowed(r, s, 0, wide_from, ra);
  add_windowed(s, r, 0, wide_from, sa);
  add_windowed(r, s, 1, wide_from, rl);
  add_windowed(s, r, 1, wide_from, sl);
  double bound = 0;
  for (std::uint32_t level = 0; level < max_rnum; ++level)
    bound += w * std::min(ra[level], sa[level]) + (1 - w) * std::min(rl[level], sl[level]);
  return bound;
}

// The largest total that x (one side's amounts per range of one level, n
// ranges) can meet of y when the amount of range i may meet y's in ranges
// i - band .. i + band, each amount at most once: a transport on a band. The
// greedy that gives each x[i] to the leftmost y it reaches is optimal here
// (every y[d] is reachable only from x[d - band .. d + band], so a y left for
// later can only serve fewer amounts). Consumes x and y.
double band_transport(double* x, double* y, std::size_t n, std::size_t band) {
  double total = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t d = i < band ? 0 : i - band; d <= i + band && d < n && x[i] > 0; ++d) {
      const double m = std::min(x[i], y[d]);
      x[i] -= m;
      y[d] -= m;
      total += m;
    }
  return total;
}

// MatchOptions::drift_reach as the matcher applies it (match.cpp,
// credit_drift): `depth` the finest level whose ranges are at least the reach
// wide, `fill` the reach over that width. `on` when the reach caps are bounded
// (bound.h): both sides of one rnum (`levels`), no wide credit and only edges
// of both MRGs; else the transport is uncapped.
struct ReachCaps {
  bool on = false;
  std::uint32_t depth = 0;
  double fill = 1;
};

ReachCaps reach_caps(std::uint32_t levels_r, std::uint32_t levels_s, const MatchOptions& o) {
  ReachCaps c;
  if (levels_r == 0 || levels_r != levels_s || o.drift_either_edge || o.drift_wide_from < levels_r) return c;
  const std::uint32_t finest = levels_r - 1;
  while (c.depth < finest && std::ldexp(o.drift_reach, static_cast<int>(c.depth) + 1) <= 1) ++c.depth;
  c.fill = std::min(1.0, std::ldexp(o.drift_reach, static_cast<int>(c.depth)));
  c.on = true;
  return c;
}

template <class C>
std::uint32_t levels_of(const C& cells) {
  return cells.size() ? static_cast<std::uint32_t>(std::bit_width(cells.key(cells.size() - 1) + 1u)) : 0;
}

// Per boundary b of `level` (ranges b | b + 1, b < n - 1), the most of one
// component the credit can carry across it (bound.h): up[b] between R's
// range b and S's b + 1, down[b] between S's b and R's b + 1; infinite where
// the matcher does not cap. rk, sk: the component of R and S by key over
// every key of the levels; edges: R's up_edges by key (infinite if unknown).
void level_caps(const double* rk, const double* sk, const double* edges, std::uint32_t level, std::size_t n,
                const ReachCaps& c, double* up, double* down) {
  constexpr double none = std::numeric_limits<double>::infinity();
  const bool capped = c.fill < 1 || c.depth > level;
  const std::uint32_t piece = std::max(level, c.depth), shift = piece - level;
  for (std::uint32_t b = 0; b + 1 < n; ++b) {
    const double e = edges[cell_key(level, b)];
    if (!capped || std::isinf(e)) {
      up[b] = down[b] = none;
      continue;
    }
    const std::uint32_t top = cell_key(piece, ((b + 1) << shift) - 1), bottom = top + 1;
    up[b] = c.fill * e * std::min(rk[top], sk[bottom]);
    down[b] = c.fill * e * std::min(sk[top], rk[bottom]);
  }
}

// band_transport with band 1 and the boundaries' caps: x[i] meets y[i - 1]
// up to down[i - 1] and y[i + 1] up to up[i] (each cap serves only x[i]).
// Leftmost-first stays optimal: y[i - 1] has no later chance, and a unit of
// y[i] or y[i + 1] taken from a later x is given back to it through an
// uncapped or the same edge (bound.h). Consumes x and y.
double capped_transport(double* x, double* y, std::size_t n, const double* up, const double* down) {
  double total = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t d = i == 0 ? 0 : i - 1; d <= i + 1 && d < n && x[i] > 0; ++d) {
      double m = std::min(x[i], y[d]);
      if (d < i) m = std::min(m, down[d]);
      else if (d > i) m = std::min(m, up[i]);
      x[i] -= m;
      y[d] -= m;
      total += m;
    }
  return total;
}

// The largest transport of one component over every level: rk and sk (R's
// and S's component by key, `keys` of them: every key of the levels when
// caps.on) are copied, not consumed.
double component_transport(const double* rk, const double* sk, const double* edges, std::uint32_t keys,
                           const ReachCaps& caps, std::uint32_t wide_from) {
  thread_local std::vector<double> x, y, up, down;
  x.assign(rk, rk + keys);
  y.assign(sk, sk + keys);
  double sum = 0;
  for (std::uint32_t first = 0, n = 1, level = 0; first < keys; first += n, n *= 2, ++level) {
    const std::size_t m = std::min<std::size_t>(n, keys - first);
    if (!caps.on) {
      sum += band_transport(x.data() + first, y.data() + first, m, band_of(level, wide_from));
      continue;
    }
    up.resize(m);
    down.resize(m);
    level_caps(rk, sk, edges, level, m, caps, up.data(), down.data());
    sum += capped_transport(x.data() + first, y.data() + first, m, up.data(), down.data());
  }
  return sum;
}

// component_transport with caps.on for `nc` components at once, key-major
// (value of key k, component c at k * stride + c; nc <= stride, even): q the
// query's (R's) components (stride q_stride), e the entry's (S's), bc the
// boundaries' caps (boundary_factor); sums[c] = the transport of component c. The same
// minima, differences and sums in the same order as component_transport's,
// component by component, without its branches: a step it skips (x[i] == 0)
// moves min(0, ...) = +0 here, which changes neither x, y nor a sum of values
// >= +0, so each sum is component_transport's bit for bit. x[i] and y[i - 1]
// are not read after step i, so the amounts stay in local arrays. S: the
// stride when known at compile time (0: `stride`, at most k_max_stride).
constexpr std::uint32_t k_max_stride = 2 + max_area_bins + 1;

struct BoundaryCaps {
  const double* cap;           // per boundary key: fill x the query's count (infinite: uncapped or unknown)
  const double* fill;          // per boundary key: the fill where the level is capped, else 0
  const std::uint32_t* top;    // per boundary key: its top piece's key
  const std::uint8_t* counts;  // the entry's edge counts by cell (null: none known)
  std::uint32_t cells;         // the entry's cells (a key beyond them has no edge)
};

// The factor of boundary `key`: fill x min(the query's, the entry's count)
// as level_caps computes it (min(fill x a, fill x b) = fill x min(a, b):
// rounding is monotone), infinite where nothing is capped.
inline double boundary_factor(const BoundaryCaps& bc, std::uint32_t key) {
  double f = bc.cap[key];
  if (bc.counts && bc.fill[key] > 0) {
    const std::uint8_t count = key < bc.cells ? bc.counts[key] : 0;
    if (count != CompactRangeSums::unknown_count) f = std::min(f, bc.fill[key] * double(count));
  }
  return f;
}

template <std::uint32_t S>
void capped_transports(const double* q, std::uint32_t q_stride, const double* e, std::uint32_t stride, std::uint32_t nc,
                       std::uint32_t keys, const BoundaryCaps& bc, double* sums) {
  constexpr std::uint32_t size = S ? S : k_max_stride;
  const std::uint32_t w = S ? S : stride;
  constexpr double none = std::numeric_limits<double>::infinity();
  std::fill(sums, sums + w, 0.0);
  for (std::uint32_t first = 0, n = 1; first < keys; first += n, n *= 2) {
    const std::uint32_t m = std::min(n, keys - first);
    double x[size], below[size], here[size], above[size], up[size], down[size], total[size];
    // y of ranges i - 1 (below), i (here), i + 1 (above) as left by the steps so far.
    for (std::uint32_t c = 0; c < w; ++c) {
      below[c] = 0;
      down[c] = none;
      total[c] = 0;
      here[c] = e[std::size_t{first} * stride + c];
    }
    for (std::uint32_t i = 0; i < m; ++i) {
      const std::uint32_t key = first + i;
      for (std::uint32_t c = 0; c < w; ++c) x[c] = c < nc ? q[std::size_t{key} * q_stride + c] : 0.0;
      const bool has_above = i + 1 < m;
      // level_caps of boundary i (ranges i | i + 1): up between R's i and
      // S's i + 1, down (used by step i + 1) between S's i and R's i + 1.
      double next_down[size];
      const double f = has_above ? boundary_factor(bc, key) : 0.0;
      if (has_above && !std::isinf(f)) {
        const double* qt = q + std::size_t{bc.top[key]} * q_stride;
        const double* qb = qt + q_stride;
        const double* et = e + std::size_t{bc.top[key]} * stride;
        const double* eb = et + stride;
        for (std::uint32_t c = 0; c < w; ++c) {
          up[c] = c < nc ? f * std::min(qt[c], eb[c]) : 0.0;
          next_down[c] = c < nc ? f * std::min(et[c], qb[c]) : 0.0;
        }
      } else {
        for (std::uint32_t c = 0; c < w; ++c) up[c] = next_down[c] = none;
      }
      for (std::uint32_t c = 0; c < w; ++c) above[c] = has_above ? e[std::size_t{key + 1} * stride + c] : 0.0;
      // capped_transport's step i: x[i] meets y[i - 1] (cap down), y[i], y[i + 1] (cap up).
      for (std::uint32_t c = 0; c < w; ++c) {
        double v;
        if (i > 0) {
          v = std::min(std::min(x[c], below[c]), down[c]);
          x[c] -= v;
          total[c] += v;
        }
        v = std::min(x[c], here[c]);
        x[c] -= v;
        here[c] -= v;
        total[c] += v;
        if (has_above) {
          v = std::min(std::min(x[c], above[c]), up[c]);
          x[c] -= v;
          above[c] -= v;
          total[c] += v;
        }
        below[c] = here[c];
        here[c] = above[c];
        down[c] = next_down[c];
      }
    }
    for (std::uint32_t c = 0; c < w; ++c) sums[c] += total[c];
  }
}

// Component k of `cells` (0: a, 1: l, 2 + b: area bin b) indexed by cell
// key (0 where there is no cell).
template <class C>
void by_key(const C& cells, std::uint32_t k, std::vector<double>& out) {
  for (std::size_t c = 0; c < cells.size(); ++c)
    out[cells.key(c)] = k == 0 ? cells.a(c) : k == 1 ? cells.l(c) : cells.bin(c, k - 2);
}

// The up_edges of `cells` by key: 0 where there is no cell (if counted),
// infinite when not known.
template <class C>
void edges_by_key(const C& cells, std::vector<double>& out) {
  if (!cells.counted()) std::fill(out.begin(), out.end(), std::numeric_limits<double>::infinity());
  for (std::size_t c = 0; c < cells.size(); ++c) out[cells.key(c)] = cells.edges(c);
}

// The most credit edges per boundary by key: min(R's, S's) (bound.h).
template <class S>
void both_edges_by_key(const ExactCells& r, const S& s, std::vector<double>& out) {
  thread_local std::vector<double> other;
  out.assign(out.size(), 0.0);
  edges_by_key(r, out);
  other.assign(out.size(), 0.0);
  edges_by_key(s, other);
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = std::min(out[k], other[k]);
}

// A bound under the drift credit, at most drift_bound's: what the matcher
// counts at one level of one component (a, l, each compared area bin) is a
// transport between the two MRGs' range sums, each amount counted once:
// matched within one (level, range), or credited across one boundary between
// ranges r and r + 1 (the credit uses residual excesses, so no amount is
// counted twice), up to the reach's cap of that boundary (bound.h). Its
// largest total is component_transport per level; the components are
// weighted as sim weighs them (w, and bin_weight between bins and areas when
// `bins` bins are compared). O((2 + bins) x cells).
template <class S>
double drift_transport_bound(const ExactCells& r, const S& s, double w, std::uint32_t bins, double bin_weight,
                             const ReachCaps& caps, std::uint32_t wide_from) {
  thread_local std::vector<double> x, y, edges;
  const std::uint32_t keys =
      caps.on ? (1u << levels_of(r)) - 1
              : std::max(r.size() ? r.key(r.size() - 1) + 1 : 0u, s.size() ? s.key(s.size() - 1) + 1 : 0u);
  edges.resize(keys);
  both_edges_by_key(r, s, edges);
  std::array<double, 2> totals{};  // a, l
  double binned = 0;
  for (std::uint32_t k = 0; k < 2 + bins; ++k) {
    x.assign(keys, 0.0);
    y.assign(keys, 0.0);
    by_key(r, k, x);
    by_key(s, k, y);
    (k < 2 ? totals[k] : binned) += component_transport(x.data(), y.data(), edges.data(), keys, caps, wide_from);
  }
  const double area = bins > 0 ? bin_weight * binned + (1 - bin_weight) * totals[0] : totals[0];
  return w * area + (1 - w) * totals[1];
}

// The drift credit's bound: the smaller of the two.
template <class S>
double drift_credit_bound(const ExactCells& r, const S& s, const MatchOptions& o, std::uint32_t bins) {
  const ReachCaps caps = reach_caps(levels_of(r), levels_of(s), o);
  return std::min(drift_bound(r, s, o.w, o.drift_wide_from),
                  drift_transport_bound(r, s, o.w, bins, o.bin_weight, caps, o.drift_wide_from));
}

}  // namespace

RangeSums range_sums(const PreparedMrg& mrg) {
  RangeSums sums;
  const std::uint32_t nb = mrg.bin_count();
  for (std::uint32_t i = 0; i < mrg.node_count(); ++i) {
    std::uint32_t level = mrg.level(i), range = mrg.range(i);
    if (sums.empty() || sums.back().level != level || sums.back().range != range)
      sums.push_back({level, range, 0, 0, std::vector<double>(nb, 0.0), 0});
    sums.back().up_edges += static_cast<std::uint32_t>(mrg.up(i).size());
    sums.back().a += mrg.attr(i).a;
    sums.back().l += mrg.attr(i).l;
    const auto bins = mrg.bins(i);
    for (std::uint32_t b = 0; b < nb; ++b) sums.back().bins[b] += bins[b];
  }
  return sums;
}

namespace {

// A float step with 65535 steps >= largest.
float step_for(double largest) {
  if (!(largest > 0)) return 0;
  float step = static_cast<float>(largest / k_steps);
  while (double(step) * k_steps < largest) step = std::nextafter(step, std::numeric_limits<float>::infinity());
  return step;
}

std::uint16_t steps_of(double v, float step) {
  if (step == 0) return 0;
  double q = std::min(k_steps, std::ceil(v / double(step)));
  while (q < k_steps && q * double(step) < v) ++q;  // rounded up, whatever the division's rounding
  return static_cast<std::uint16_t>(q);
}

}  // namespace

CompactRangeSums::CompactRangeSums(const RangeSums& sums) {
  bin_count_ = bins_of(sums);
  const std::uint32_t levels = sums.empty() ? 0 : sums.back().level + 1;
  std::vector<double> largest(levels, 0.0);
  bool dense = true;
  for (std::size_t c = 0; c < sums.size(); ++c) {
    const RangeSum& cell = sums[c];
    double& m = largest[cell.level];
    m = std::max({m, cell.a, cell.l});
    for (double b : cell.bins) m = std::max(m, b);
    dense = dense && cell_key(cell.level, cell.range) == c;
  }
  std::vector<float> steps;
  for (double m : largest) steps.push_back(step_for(m));
  if (!dense)
    for (const RangeSum& cell : sums) keys_.push_back(static_cast<std::uint16_t>(cell_key(cell.level, cell.range)));
  cells_ = static_cast<std::uint32_t>(sums.size());
  values_.reserve(sums.size() * (bin_count_ + 2) + (sums.size() + 1) / 2 + 2 * steps.size());
  for (const RangeSum& cell : sums) {
    const float step = steps[cell.level];
    values_.push_back(steps_of(cell.a, step));
    values_.push_back(steps_of(cell.l, step));
    for (double b : cell.bins) values_.push_back(steps_of(b, step));
  }
  values_.resize(values_.size() + (sums.size() + 1) / 2, 0);
  counted_ = true;
  auto* counts = reinterpret_cast<std::uint8_t*>(values_.data() + sums.size() * (bin_count_ + 2));
  for (std::size_t c = 0; c < sums.size(); ++c)
    counts[c] = static_cast<std::uint8_t>(std::min<std::uint32_t>(sums[c].up_edges, unknown_count));
  append_steps(steps);
}

void CompactRangeSums::append_steps(const std::vector<float>& steps) {
  levels_ = static_cast<std::uint8_t>(steps.size());
  if (steps.empty()) return;
  const std::size_t at = values_.size();
  values_.resize(at + 2 * steps.size());
  std::memcpy(values_.data() + at, steps.data(), steps.size() * sizeof(float));
}

std::vector<std::byte> CompactRangeSums::bytes() const {
  std::vector<std::byte> out;
  auto put = [&](std::uint64_t v, int n) {
    for (int k = 0; k < n; ++k) out.push_back(std::byte(static_cast<std::uint8_t>(v >> (8 * k))));
  };
  put(k_compact_version, 1);
  put(bin_count_, 1);
  put(levels_, 1);
  for (std::uint32_t level = 0; level < levels_; ++level) put(std::bit_cast<std::uint32_t>(float_step(level)), 4);
  put(cell_count(), 4);
  put(keys_.empty() ? 0 : 1, 1);
  for (std::uint16_t k : keys_) put(k, 2);
  const std::size_t n = std::size_t{cells_} * (bin_count_ + 2);
  for (std::size_t k = 0; k < n; ++k) put(values_[k], 2);
  for (std::size_t c = 0; c < cells_; ++c) put(edge_count(c), 1);
  return out;
}

CompactRangeSums CompactRangeSums::from_bytes(std::span<const std::byte> bytes, const std::string& what) {
  auto fail = [&](const std::string& reason) { throw InputError(fmt::format("{}: range sums: {}", what, reason)); };
  std::size_t pos = 0;
  auto get = [&](int n) {
    if (bytes.size() - pos < std::size_t(n)) fail("truncated");
    std::uint64_t v = 0;
    for (int k = 0; k < n; ++k) v |= std::uint64_t{std::to_integer<std::uint8_t>(bytes[pos + k])} << (8 * k);
    pos += std::size_t(n);
    return v;
  };
  const std::uint64_t version = get(1);
  if (version != k_compact_version && version != k_compact_version_uncounted)
    fail(fmt::format("format version {} is not supported (this topomatch reads versions {} and {}){}", version,
                     k_compact_version_uncounted, k_compact_version,
                     version > k_compact_version ? "; it was written by a newer topomatch" : ""));
  CompactRangeSums out;
  out.counted_ = version == k_compact_version;
  out.bin_count_ = static_cast<std::uint32_t>(get(1));
  if (out.bin_count_ > max_area_bins) fail(fmt::format("{} area bins", out.bin_count_));
  const std::uint64_t levels = get(1);
  if (levels > max_rnum) fail(fmt::format("{} levels", levels));
  std::vector<float> steps;
  for (std::uint64_t l = 0; l < levels; ++l) {
    const float step = std::bit_cast<float>(static_cast<std::uint32_t>(get(4)));
    if (!std::isfinite(step) || step < 0) fail("bad step");
    steps.push_back(step);
  }
  const std::uint64_t cells = get(4), width = out.bin_count_ + 2;
  const bool keyed = get(1) != 0;
  if (cells > 0xffff || cells * ((width + (keyed ? 1 : 0)) * 2 + (out.counted_ ? 1 : 0)) != bytes.size() - pos)
    fail(fmt::format("{} cells do not fill {} bytes", cells, bytes.size()));
  out.cells_ = static_cast<std::uint32_t>(cells);
  if (keyed)
    for (std::uint64_t c = 0; c < cells; ++c) out.keys_.push_back(static_cast<std::uint16_t>(get(2)));
  out.values_.reserve(cells * width + (out.counted_ ? (cells + 1) / 2 : 0) + 2 * levels);
  out.values_.resize(cells * width + (out.counted_ ? (cells + 1) / 2 : 0));
  for (std::size_t k = 0; k < cells * width; ++k) out.values_[k] = static_cast<std::uint16_t>(get(2));
  if (out.counted_) {
    auto* counts = reinterpret_cast<std::uint8_t*>(out.values_.data() + cells * width);
    for (std::size_t c = 0; c < cells; ++c) counts[c] = static_cast<std::uint8_t>(get(1));
  }
  out.append_steps(steps);
  for (std::size_t c = 0; c < cells; ++c) {
    const std::uint32_t level = static_cast<std::uint32_t>(std::bit_width(out.key(c) + 1u)) - 1;
    if (level >= levels || (c > 0 && out.key(c) <= out.key(c - 1)))
      fail("cell keys are not increasing or beyond the levels");
    // No R-edge leads to a range without a node (nor beyond the level's last).
    const bool next = c + 1 < cells && out.key(c + 1) == out.key(c) + 1 && out.key(c) + 2 < (2u << level);
    const std::uint8_t e = out.edge_count(c);
    if (!next && e != 0 && e != unknown_count)
      fail(fmt::format("cell {} counts {} R-edges to a range that holds no node", c, e));
  }
  return out;
}

double similarity_upper_bound(const RangeSums& r, const RangeSums& s, const MatchOptions& options) {
  if (options.drift_credit)
    return drift_credit_bound(ExactCells{r}, ExactCells{s}, options, compared_bins(bins_of(r), bins_of(s), options));
  return merged_bound(ExactCells{r}, ExactCells{s}, options.w, compared_bins(bins_of(r), bins_of(s), options),
                      options.bin_weight);
}

double similarity_upper_bound(const RangeSums& r, const CompactRangeSums& s, const MatchOptions& options) {
  if (options.drift_credit)
    return drift_credit_bound(ExactCells{r}, CompactCells{s}, options,
                              compared_bins(bins_of(r), s.bin_count(), options));
  if (s.dense() && is_dense(r))
    return dense_bound(r, s, options.w, compared_bins(bins_of(r), s.bin_count(), options), options.bin_weight);
  return merged_bound(ExactCells{r}, CompactCells{s}, options.w, compared_bins(bins_of(r), s.bin_count(), options),
                      options.bin_weight);
}

QueryBound::QueryBound(const RangeSums& query, const MatchOptions& options) : query_(query), options_(options) {
  flat_ = !options.drift_credit && is_dense(query);
  flat_drift_ = options.drift_credit && is_dense(query) && !query.empty();
  bins_ = bins_of(query);
  if (flat_drift_) {
    // Every key of the query's levels; an entry with more is left to the general path.
    keys_ = (2u << query.back().level) - 1;
    const std::uint32_t nc = 2 + bins_;
    by_component_.assign(std::size_t{nc} * keys_, 0.0);
    for (std::size_t c = 0; c < query.size(); ++c) {
      by_component_[c] = query[c].a;
      by_component_[keys_ + c] = query[c].l;
      for (std::uint32_t b = 0; b < bins_; ++b) by_component_[std::size_t{2 + b} * keys_ + c] = query[c].bins[b];
    }
    edges_.assign(keys_, 0.0);
    edges_by_key(ExactCells{query}, edges_);
    key_major_.assign(std::size_t{nc} * keys_, 0.0);
    for (std::uint32_t k = 0; k < nc; ++k)
      for (std::uint32_t key = 0; key < keys_; ++key)
        key_major_[std::size_t{key} * nc + k] = by_component_[std::size_t{k} * keys_ + key];
    const std::uint32_t levels = query.back().level + 1;
    const ReachCaps caps = reach_caps(levels, levels, options);
    caps_on_ = caps.on;
    if (caps_on_) {
      // level_caps' factors with the query's counts, its fill and pieces, per boundary key.
      cap_.assign(keys_, std::numeric_limits<double>::infinity());
      cap_fill_.assign(keys_, 0.0);
      cap_top_.assign(keys_, 0);
      for (std::uint32_t level = 0; level < levels; ++level) {
        const bool capped = caps.fill < 1 || caps.depth > level;
        const std::uint32_t piece = std::max(level, caps.depth), shift = piece - level;
        for (std::uint32_t b = 0; b + 1 < (1u << level); ++b) {
          const std::uint32_t key = cell_key(level, b);
          if (!capped) continue;
          cap_fill_[key] = caps.fill;
          cap_top_[key] = cell_key(piece, ((b + 1) << shift) - 1);
          if (!std::isinf(edges_[key])) cap_[key] = caps.fill * edges_[key];
        }
      }
    }
    // add_windowed(s, r, term): the window of r (the query) over each key.
    window_a_.assign(keys_, 0.0);
    window_l_.assign(keys_, 0.0);
    for (std::uint32_t key = 0; key < keys_; ++key) {
      const auto level = static_cast<std::uint32_t>(std::bit_width(key + 1u)) - 1;
      const std::uint32_t first = (1u << level) - 1, last = (2u << level) - 2;
      const std::uint32_t band = band_of(level, options.drift_wide_from);
      for (std::uint32_t k = key - std::min(band, key - first); k <= std::min(last, key + band); ++k) {
        window_a_[key] += cell_term(ExactCells{query}, k, 0);
        window_l_[key] += cell_term(ExactCells{query}, k, 1);
      }
    }
    return;
  }
  if (!flat_) return;
  for (const RangeSum& cell : query) {
    a_.push_back(cell.a);
    l_.push_back(cell.l);
    bin_.insert(bin_.end(), cell.bins.begin(), cell.bins.end());
  }
}

// drift_credit_bound(ExactCells{query}, CompactCells{s}) on flat arrays:
// drift_bound's windowed sums, then drift_transport_bound's transports, each
// value added in the same order (a missing cell adds +0, which changes no
// sum of values >= 0).
double QueryBound::drift(const CompactRangeSums& s) const {
  const std::uint32_t bins = compared_bins(bins_, s.bin_count(), options_);
  const std::uint32_t wide_from = options_.drift_wide_from;
  // capped_transports on key-major values when the reach caps are on (the
  // query's caps_on_ and the same level count: reach_caps(...).on).
  const bool together = caps_on_ && levels_of(CompactCells{s}) == query_.back().level + 1;
  // The entry's a, l and compared bins over the keys: value (key, k) at
  // key * by_key + k * by_comp (key-major for capped_transports, else
  // component-major for component_transport).
  const std::uint32_t nc = 2 + bins, stride = (nc + 1) & ~1u;
  const std::size_t by_key = together ? stride : 1, by_comp = together ? 1 : keys_;
  thread_local std::vector<double> entry;
  decode_entry(s, together, nc, stride, entry);
  const double windowed = windowed_bound(entry.data(), by_key, by_comp);
  // drift_transport_bound.
  double sums[k_max_stride];
  if (together) {
    transports_together(entry.data(), stride, nc, s, sums);
  } else {
    const ReachCaps caps = reach_caps(query_.back().level + 1, levels_of(CompactCells{s}), options_);
    for (std::uint32_t k = 0; k < nc; ++k)
      sums[k] = component_transport(by_component_.data() + std::size_t{k} * keys_, entry.data() + k * by_comp,
                                    edges_.data(), keys_, caps, wide_from);
  }
  std::array<double, 2> totals{};
  double binned = 0;
  for (std::uint32_t k = 0; k < nc; ++k) (k < 2 ? totals[k] : binned) += sums[k];
  const double w = options_.w;
  const double area = bins > 0 ? options_.bin_weight * binned + (1 - options_.bin_weight) * totals[0] : totals[0];
  return std::min(windowed, w * area + (1 - w) * totals[1]);
}

// The entry's nc components decoded over the query's keys (0 beyond its
// cells): key-major with `stride` (its padding component 0) when `key_major`,
// else component-major.
void QueryBound::decode_entry(const CompactRangeSums& s, bool key_major, std::uint32_t nc, std::uint32_t stride,
                              std::vector<double>& entry) const {
  const auto n = static_cast<std::uint32_t>(s.cell_count());
  const std::size_t by_key = key_major ? stride : 1, by_comp = key_major ? 1 : keys_;
  // Key-major: every value below n cells is written (the padding too), the
  // rest zeroed after; component-major: zeroed first.
  if (key_major) entry.resize(std::size_t{stride} * keys_);
  else entry.assign(std::size_t{nc} * keys_, 0.0);
  double* out = entry.data();
  for (std::uint32_t level = 0, first = 0; first < n; first += 1u << level, ++level) {
    const double step = s.step(level);
    for (std::uint32_t c = first; c < std::min(n, first + (1u << level)); ++c) {
      const std::uint16_t* v = s.raw(c);
      for (std::uint32_t k = 0; k < nc; ++k) out[c * by_key + k * by_comp] = double(v[k]) * step;
      if (key_major && nc < stride) out[c * by_key + nc] = 0.0;
    }
  }
  if (key_major) std::fill(out + std::size_t{n} * stride, out + std::size_t{keys_} * stride, 0.0);
}

// drift_bound on the decoded entry (R the query): per level and term the
// smaller of the two windowed sums, each window and sum added in
// add_windowed's order (a window's first term added to +0 is that term).
double QueryBound::windowed_bound(const double* ea, std::size_t by_key, std::size_t by_comp) const {
  const std::uint32_t wide_from = options_.drift_wide_from;
  const double* qa = by_component_.data();
  const double* ql = qa + keys_;
  const double* el = ea + by_comp;
  const double w = options_.w;
  double windowed = 0;
  for (std::uint32_t level = 0, first = 0; first < keys_; first += 1u << level, ++level) {
    const std::uint32_t count = 1u << level, band = band_of(level, wide_from);
    double ra = 0, sa = 0, rl = 0, sl = 0;
    for (std::uint32_t i = 0; i < count; ++i) {
      const std::uint32_t key = first + i;
      double wa, wl;
      if (band == 1) {
        wa = i > 0 ? ea[(key - 1) * by_key] + ea[key * by_key] : ea[key * by_key];
        wl = i > 0 ? el[(key - 1) * by_key] + el[key * by_key] : el[key * by_key];
        if (i + 1 < count) {
          wa += ea[(key + 1) * by_key];
          wl += el[(key + 1) * by_key];
        }
      } else {
        wa = wl = 0;
        for (std::uint32_t k = key - std::min(band, i); k <= std::min(first + count - 1, key + band); ++k) {
          wa += ea[k * by_key];
          wl += el[k * by_key];
        }
      }
      ra += std::min(qa[key], wa);
      rl += std::min(ql[key], wl);
      sa += std::min(ea[key * by_key], window_a_[key]);
      sl += std::min(el[key * by_key], window_l_[key]);
    }
    windowed += w * std::min(ra, sa) + (1 - w) * std::min(rl, sl);
  }
  return windowed;
}

// capped_transports with the stride known at compile time for the usual
// component counts (up to 8 area bins).
void QueryBound::transports_together(const double* entry, std::uint32_t stride, std::uint32_t nc,
                                     const CompactRangeSums& s, double* sums) const {
  const BoundaryCaps bc{cap_.data(), cap_fill_.data(), cap_top_.data(), s.edge_counts(),
                        static_cast<std::uint32_t>(s.cell_count())};
  auto run = [&](auto known) {
    capped_transports<decltype(known)::value>(key_major_.data(), 2 + bins_, entry, stride, nc, keys_, bc, sums);
  };
  switch (stride) {
    case 2:
      run(std::integral_constant<std::uint32_t, 2>{});
      break;
    case 4:
      run(std::integral_constant<std::uint32_t, 4>{});
      break;
    case 6:
      run(std::integral_constant<std::uint32_t, 6>{});
      break;
    case 8:
      run(std::integral_constant<std::uint32_t, 8>{});
      break;
    case 10:
      run(std::integral_constant<std::uint32_t, 10>{});
      break;
    default:
      run(std::integral_constant<std::uint32_t, 0>{});
      break;
  }
}

// dense_bound's arithmetic, in its order, on the flat arrays.
double QueryBound::operator()(const CompactRangeSums& s) const {
  if (flat_drift_ && s.dense() && s.cell_count() <= keys_) return drift(s);
  if (!flat_ || !s.dense()) return similarity_upper_bound(query_, s, options_);
  const std::uint32_t bins = compared_bins(bins_, s.bin_count(), options_);
  const double w = options_.w, bin_weight = options_.bin_weight;
  const std::size_t n = std::min(a_.size(), s.cell_count());
  double bound = 0;
  for (std::uint32_t level = 0; (std::size_t{1} << level) - 1 < n; ++level) {
    const double step = s.step(level);
    const std::size_t end = std::min(n, (std::size_t{2} << level) - 1);
    for (std::size_t c = (std::size_t{1} << level) - 1; c < end; ++c) {
      const std::uint16_t* v = s.raw(c);
      double area = std::min(a_[c], double(v[0]) * step);
      if (bins > 0) {
        double binned = 0;
        for (std::uint32_t b = 0; b < bins; ++b) binned += std::min(bin_[c * bins_ + b], double(v[2 + b]) * step);
        area = bin_weight * binned + (1 - bin_weight) * area;
      }
      bound += w * area + (1 - w) * std::min(l_[c], double(v[1]) * step);
    }
  }
  return bound;
}

double similarity_upper_bound(const RangeSums& r, const RangeSums& s, double w) {
  return merged_bound(ExactCells{r}, ExactCells{s}, w, 0, 0);
}

}  // namespace topomatch
