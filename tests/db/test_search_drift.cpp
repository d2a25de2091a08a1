// Search stays exact under MatchOptions::drift_credit (docs/matching.md
// section 14): the widened bound of match/bound.h is never below SIM, and a
// pruned top-k equals the exhaustive ranking.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "db/preset.h"
#include "db/search.h"
#include "fixtures/synthetic.h"
#include "match/bound.h"
#include "match/match.h"
#include "match/prepared.h"

namespace topomatch {
namespace {

// Synthetic models: their MRGs prepared and exact sums, and the search entries.
struct Models {
  std::vector<std::string> names;
  std::vector<PreparedMrg> mrgs;
  std::vector<RangeSums> sums;
  std::vector<Entry> entries;
};

Models models_of(std::size_t n) {
  Models m;
  for (std::size_t i = 0; i < n; ++i) {
    const Mrg mrg = synthetic_mrg(i);
    m.names.push_back("s" + std::to_string(i));
    m.mrgs.emplace_back(mrg, m.names.back());
    m.sums.push_back(range_sums(m.mrgs.back()));
    m.entries.push_back(make_entry(m.names.back(), "/synthetic/" + m.names.back(), mrg));
  }
  return m;
}

MatchOptions drift_options() {
  MatchOptions o = preset_configuration(default_preset).match;
  EXPECT_TRUE(o.drift_credit);  // the default preset uses it
  return o;
}

TEST(DriftSearch, BoundIsAtLeastSim) {
  const Models m = models_of(50);
  const MatchOptions o = drift_options();
  MatchScratch scratch;
  std::size_t above_paper_bound = 0;
  for (std::size_t i = 0; i < m.mrgs.size(); ++i)
    for (std::size_t j = i; j < m.mrgs.size(); j += 2) {
      const double sim = match(m.mrgs[i], m.mrgs[j], o, scratch).similarity;
      ASSERT_GE(similarity_upper_bound(m.sums[i], m.sums[j], o) + 1e-12, sim) << m.names[i] << " vs " << m.names[j];
      // The entries' compact sums are rounded up: that bound is at least the exact one.
      ASSERT_GE(similarity_upper_bound(m.sums[i], m.entries[j].sums, o) + 1e-12,
                similarity_upper_bound(m.sums[i], m.sums[j], o))
          << m.names[i] << " vs " << m.names[j];
      above_paper_bound += sim > similarity_upper_bound(m.sums[i], m.sums[j], o.w) + 1e-12;
    }
  // The credit does cross range boundaries, so the same-range bound alone would not hold.
  EXPECT_GT(above_paper_bound, 0u);
}

TEST(DriftSearch, PrunedEqualsExhaustive) {
  const Models m = models_of(80);
  std::size_t stopped = 0;  // comparisons stopped by the running bound (its drift form)
  for (std::size_t qi : {0u, 31u, 79u}) {
    Query q;
    q.mrg = m.mrgs[qi];
    q.sums = m.sums[qi];
    SearchOptions all;
    all.match = drift_options();
    all.k = m.entries.size();
    all.prune = false;
    const SearchResult full = search(q, m.entries, Descriptor::mrg, all);
    for (std::size_t k : {1u, 5u, 20u}) {
      SearchOptions so = all;
      so.k = k;
      so.prune = true;
      const SearchResult pruned = search(q, m.entries, Descriptor::mrg, so);
      ASSERT_EQ(pruned.hits.size(), k);
      stopped += pruned.stopped;
      for (std::size_t r = 0; r < k; ++r) {
        EXPECT_EQ(pruned.hits[r].entry, full.hits[r].entry) << "query " << qi << " k " << k << " rank " << r;
        EXPECT_EQ(pruned.hits[r].similarity, full.hits[r].similarity);
      }
    }
  }
  EXPECT_GT(stopped, 0u);
}

}  // namespace
}  // namespace topomatch
