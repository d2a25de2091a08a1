#include "match/bound.h"

#include <algorithm>
#include <utility>

namespace topomatch {

RangeSums range_sums(const PreparedMrg& mrg) {
  RangeSums sums;
  for (std::uint32_t i = 0; i < mrg.node_count(); ++i) {
    std::uint32_t level = mrg.level(i), range = mrg.range(i);
    if (sums.empty() || sums.back().level != level || sums.back().range != range) sums.push_back({level, range, 0, 0});
    sums.back().a += mrg.attr(i).a;
    sums.back().l += mrg.attr(i).l;
  }
  return sums;
}

double similarity_upper_bound(const RangeSums& r, const RangeSums& s, double w) {
  double bound = 0;
  std::size_t i = 0, j = 0;
  while (i < r.size() && j < s.size()) {
    auto kr = std::pair(r[i].level, r[i].range), ks = std::pair(s[j].level, s[j].range);
    if (kr < ks) {
      ++i;
    } else if (ks < kr) {
      ++j;
    } else {
      bound += w * std::min(r[i].a, s[j].a) + (1 - w) * std::min(r[i].l, s[j].l);
      ++i;
      ++j;
    }
  }
  return bound;
}

}  // namespace topomatch
