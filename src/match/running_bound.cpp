#include "match/running_bound.h"

#include <algorithm>
#include <cassert>

namespace topomatch {

namespace {

constexpr std::uint32_t k_out = PreparedMrg::none;
constexpr std::uint32_t k_pool = PreparedMrg::none - 1;  // in the pool of its cell

std::uint32_t cell_key(std::uint32_t level, std::uint32_t range) { return (1u << level) - 1 + range; }

}  // namespace

void RunningBound::reset(const PreparedMrg& g0, const PreparedMrg& g1, const MatchOptions& o) {
  assert(!o.unpack_removed);
  mrg_[0] = &g0;
  mrg_[1] = &g1;
  drift_ = o.drift_credit;
  bins_ = g0.bin_count() == g1.bin_count() && o.bin_weight > 0 ? g0.bin_count() : 0;
  nc_ = 2 + bins_;
  weight_.assign(nc_, o.w * o.bin_weight);
  weight_[0] = bins_ > 0 ? o.w * (1 - o.bin_weight) : o.w;
  weight_[1] = 1 - o.w;
  levels_ = std::max(g0.rnum(), g1.rnum());
  cells_ = (1u << levels_) - 1;
  bucket_level_.clear();
  for (std::uint32_t level = 0; level < levels_; ++level) bucket_level_.resize(cell_key(level + 1, 0), level);
  for (std::uint32_t t = 0; t < 2; ++t) {
    amount_[t].assign(std::size_t{cells_} * nc_, 0.0);
    count_[t].assign(cells_, 0);
    total_[t].assign(std::size_t{levels_} * nc_, 0.0);
  }
  level_value_.assign(levels_, 0.0);
  dirty_.assign(levels_, 1);
  // Every node into its pool: the pools' sums are the views' cell sums (the
  // same additions in the same order as adding the nodes here), and where_
  // says "in its pool" (k_pool) until a node leaves it.
  for (std::uint32_t t = 0; t < 2; ++t) {
    const PreparedMrg& g = *mrg_[t];
    where_[t].assign(g.node_count(), k_pool);
    const auto keys = g.cell_keys();
    const auto counts = g.cell_counts();
    const double* sums = g.cell_sums().data();
    const std::size_t stride = 2 + std::size_t{g.bin_count()};
    for (std::size_t k = 0; k < keys.size(); ++k) {
      std::copy_n(sums + k * stride, nc_, amount_[t].data() + std::size_t{keys[k]} * nc_);
      count_[t][keys[k]] = counts[k];
    }
  }
  open_ = 0;
  for (std::uint32_t cell = 0; cell < cells_; ++cell) {
    if (!drift_) {
      open_ += contribution(cell);
      continue;
    }
    for (std::uint32_t t = 0; t < 2; ++t) {
      if (count_[1 - t][cell] == 0) continue;
      double* own_total = total_[t].data() + std::size_t{bucket_level_[cell]} * nc_;
      const double* mine = amount_[t].data() + std::size_t{cell} * nc_;
      for (std::uint32_t c = 0; c < nc_; ++c) own_total[c] += mine[c];
    }
  }
}

// Node i's bucket: where_, or its cell's pool for k_pool.
std::uint32_t RunningBound::bucket_of(std::uint32_t t, std::uint32_t i) const {
  const std::uint32_t w = where_[t][i];
  return w == k_pool ? cell_key(mrg_[t]->level(i), mrg_[t]->range(i)) : w;
}

namespace {

// Node i's components: a, l, then its area bins, read where the view keeps
// them (a copy into a buffer, stored as doubles and read back as pairs,
// stalled each load on the store).
struct NodeAmounts {
  double a, l;
  const double* bins;
  double operator[](std::uint32_t c) const { return c == 0 ? a : c == 1 ? l : bins[c - 2]; }
};

NodeAmounts amounts_of(const PreparedMrg& g, std::uint32_t i) { return {g.attr(i).a, g.attr(i).l, g.bins(i).data()}; }

// to[c] += f * x[c] over the nc components, a and l first, then the bins.
void add_scaled(double* to, const NodeAmounts& x, double f, std::uint32_t nc) {
  to[0] += f * x.a;
  to[1] += f * x.l;
  for (std::uint32_t c = 2; c < nc; ++c) to[c] += f * x.bins[c - 2];
}

}  // namespace

void RunningBound::ensure_bucket(std::uint32_t bucket, std::uint32_t level) {
  if (bucket >= bucket_level_.size()) {
    bucket_level_.resize(bucket + 1, 0);
    for (std::uint32_t t = 0; t < 2; ++t) {
      amount_[t].resize(std::size_t{bucket + 1} * nc_, 0.0);
      count_[t].resize(bucket + 1, 0);
    }
  }
  bucket_level_[bucket] = level;
}

double RunningBound::contribution(std::uint32_t bucket) const {
  const double* x = amount_[0].data() + std::size_t{bucket} * nc_;
  const double* y = amount_[1].data() + std::size_t{bucket} * nc_;
  double v = 0;
  for (std::uint32_t c = 0; c < nc_; ++c) v += weight_[c] * std::min(x[c], y[c]);
  return v;
}

// Adds (sign 1) or takes out (sign -1) node i of side t to or from `bucket`,
// keeping open_ (without the drift credit) or the totals T (with it) exact.
void RunningBound::move(std::uint32_t t, std::uint32_t bucket, std::uint32_t i, double sign) {
  const NodeAmounts x = amounts_of(*mrg_[t], i);
  double* mine = amount_[t].data() + std::size_t{bucket} * nc_;
  if (!drift_) {
    const double* theirs = amount_[1 - t].data() + std::size_t{bucket} * nc_;
    double change = 0;
    for (std::uint32_t c = 0; c < nc_; ++c) {
      const double before = std::min(mine[c], theirs[c]);
      mine[c] += sign * x[c];
      change += weight_[c] * (std::min(mine[c], theirs[c]) - before);
    }
    count_[t][bucket] += sign > 0 ? 1u : -1u;
    open_ += change;
    return;
  }
  const std::uint32_t level = bucket_level_[bucket];
  double* own_total = total_[t].data() + std::size_t{level} * nc_;
  if (count_[1 - t][bucket] > 0) add_scaled(own_total, x, sign, nc_);  // this node counts in T_t
  std::uint32_t& n = count_[t][bucket];
  const bool had = n > 0;
  n += sign > 0 ? 1u : -1u;
  if (had != (n > 0)) {  // the other side's nodes here start or stop counting
    double* other_total = total_[1 - t].data() + std::size_t{level} * nc_;
    const double* theirs = amount_[1 - t].data() + std::size_t{bucket} * nc_;
    const double f = n > 0 ? 1.0 : -1.0;
    for (std::uint32_t c = 0; c < nc_; ++c) other_total[c] += f * theirs[c];
  }
  add_scaled(mine, x, sign, nc_);
  dirty_[level] = 1;
}

void RunningBound::enter(std::uint32_t t, std::uint32_t i, std::uint32_t anchor) {
  const PreparedMrg& g = *mrg_[t];
  const std::uint32_t bucket = anchor == PreparedMrg::none ? cells_ : cells_ + 1 + 2 * anchor + (g.range(i) & 1u);
  ensure_bucket(bucket, g.level(i));
  move(t, bucket_of(t, i), i, -1);
  where_[t][i] = bucket;
  move(t, bucket, i, 1);
}

void RunningBound::matched(std::uint32_t t, std::uint32_t i) {
  if (drift_) {  // it counts in T_t for good
    const NodeAmounts x = amounts_of(*mrg_[t], i);
    double* own_total = total_[t].data() + std::size_t{mrg_[t]->level(i)} * nc_;
    own_total[0] += x.a;
    own_total[1] += x.l;
    for (std::uint32_t c = 2; c < nc_; ++c) own_total[c] += x.bins[c - 2];
  }
  move(t, bucket_of(t, i), i, -1);
  where_[t][i] = k_out;
}

void RunningBound::removed(std::uint32_t t, std::uint32_t i) {
  const PreparedMrg& g = *mrg_[t];
  walk_.assign(1, i);
  while (!walk_.empty()) {
    const std::uint32_t x = walk_.back();
    walk_.pop_back();
    if (where_[t][x] != k_out) {
      move(t, bucket_of(t, x), x, -1);
      where_[t][x] = k_out;
    }
    for (std::uint32_t c : g.children(x)) walk_.push_back(c);
  }
}

double RunningBound::value(double matched_total) {
  if (!drift_) return matched_total + open_;
  double v = 0;
  for (std::uint32_t level = 0; level < levels_; ++level) {
    if (dirty_[level]) {
      const double* x = total_[0].data() + std::size_t{level} * nc_;
      const double* y = total_[1].data() + std::size_t{level} * nc_;
      double s = 0;
      for (std::uint32_t c = 0; c < nc_; ++c) s += weight_[c] * std::min(x[c], y[c]);
      level_value_[level] = s;
      dirty_[level] = 0;
    }
    v += level_value_[level];
  }
  return v;
}

}  // namespace topomatch
