#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>

#include "common/error.h"
#include "db/search.h"
#include "fixtures/synthetic.h"
#include "match/match.h"
#include "match/packed.h"
#include "mesh/generate.h"
#include "reeb/pipeline.h"

namespace topomatch {
namespace {

std::vector<Entry> synthetic_entries(std::size_t n, const SyntheticMrgOptions& options = {}) {
  std::vector<Entry> entries;
  for (std::size_t i = 0; i < n; ++i) {
    const std::string name = "s" + std::to_string(i);
    entries.push_back(make_entry(name, "/synthetic/" + name, synthetic_mrg(i, options)));
  }
  return entries;
}

Query query_of(const Entry& e) {
  Query q;
  if (e.has_mrg) {
    q.mrg.emplace(e.mrg.prepare());
    q.sums = range_sums(*q.mrg);
  }
  q.d2 = e.d2;
  return q;
}

double full_sim(const PreparedMrg& r, const PreparedMrg& s, const MatchOptions& options = {}) {
  MatchScratch scratch;
  return match(r, s, options, scratch).similarity;
}

// The exhaustive ranking computed the obvious way, independent of top_k.
std::vector<std::pair<double, std::string>> brute_force(const Query& q, const std::vector<Entry>& entries,
                                                        std::size_t k) {
  std::vector<std::pair<double, std::string>> all;
  for (const Entry& e : entries) all.emplace_back(full_sim(*q.mrg, e.mrg.prepare()), e.name);
  std::sort(all.begin(), all.end(),
            [](const auto& x, const auto& y) { return x.first != y.first ? x.first > y.first : x.second < y.second; });
  all.resize(std::min(k, all.size()));
  return all;
}

TEST(SyntheticMrg, IsValidDeterministicAndVaried) {
  Mrg a = synthetic_mrg(3), b = synthetic_mrg(3), c = synthetic_mrg(4);
  EXPECT_NO_THROW(validate_mrg(a));
  EXPECT_EQ(a.nodes.size(), b.nodes.size());
  EXPECT_EQ(a.edges, b.edges);
  EXPECT_EQ(a.rnum(), 7u);
  std::set<std::size_t> sizes;
  for (std::uint64_t i = 0; i < 40; ++i) sizes.insert(synthetic_mrg(i).nodes.size());
  EXPECT_GT(sizes.size(), 5u);  // not all the same graph
  (void)c;
}

TEST(Bound, RangeSumsAddUpPerLevel) {
  Mrg m = synthetic_mrg(7);
  PreparedMrg p(m);
  RangeSums sums = range_sums(p);
  std::vector<double> a(m.rnum(), 0), l(m.rnum(), 0);
  for (const RangeSum& s : sums) {
    a[s.level] += s.a;
    l[s.level] += s.l;
  }
  for (std::uint32_t level = 0; level < m.rnum(); ++level) {
    EXPECT_NEAR(a[level], 1.0 / m.rnum(), 1e-9);
    EXPECT_NEAR(l[level], 1.0 / m.rnum(), 1e-9);
  }
  EXPECT_TRUE(std::is_sorted(sums.begin(), sums.end(), [](const RangeSum& x, const RangeSum& y) {
    return std::pair(x.level, x.range) < std::pair(y.level, y.range);
  }));
  EXPECT_NEAR(similarity_upper_bound(sums, sums, 0.5), 1.0, 1e-9);
}

TEST(Bound, IsAtLeastSimForManyPairsAndWeights) {
  std::vector<Entry> entries = synthetic_entries(60);
  std::size_t pairs = 0, tight = 0;
  // matched_adjacency changes which candidate is chosen, never what may pair.
  for (bool matched_adjacency : {false, true})
    for (double w : {0.0, 0.5, 1.0}) {
      MatchOptions mo;
      mo.w = w;
      mo.matched_adjacency = matched_adjacency;
      for (std::size_t i = 0; i < entries.size(); ++i)
        for (std::size_t j = i; j < entries.size(); j += 3) {
          const PreparedMrg pi = entries[i].mrg.prepare(), pj = entries[j].mrg.prepare();
          double sim = full_sim(pi, pj, mo);
          double bound = similarity_upper_bound(range_sums(pi), range_sums(pj), w);
          ASSERT_GE(similarity_upper_bound(range_sums(pi), entries[j].sums, mo) + 1e-12, bound - 1e-12);
          ASSERT_GE(bound + 1e-12, sim) << entries[i].name << " vs " << entries[j].name << " w " << w;
          EXPECT_LE(bound, 1.0 + 1e-9);
          ++pairs;
          if (bound - sim < 0.05) ++tight;
        }
    }
  EXPECT_GT(pairs, 1500u);
  EXPECT_GT(tight, 0u);  // the bound is not vacuous
}

TEST(Search, PrunedEqualsExhaustiveForSeveralKAndQueries) {
  std::vector<Entry> entries = synthetic_entries(120);
  std::size_t total_saved = 0, total_stopped = 0;
  for (std::size_t qi : {0u, 17u, 55u, 119u}) {
    // A query that is in the collection and one that is not.
    for (bool outside : {false, true}) {
      Query q;
      if (outside) {
        Mrg m = synthetic_mrg(1000 + qi);
        q.mrg.emplace(m);
        q.sums = range_sums(*q.mrg);
      } else {
        q = query_of(entries[qi]);
      }
      const auto ranking = brute_force(q, entries, entries.size());
      SearchOptions exhaustive;
      exhaustive.k = entries.size();
      exhaustive.prune = false;
      SearchResult full = search(q, entries, Descriptor::mrg, exhaustive);
      EXPECT_EQ(full.comparisons, entries.size());
      ASSERT_EQ(full.hits.size(), ranking.size());
      for (std::size_t r = 0; r < ranking.size(); ++r) {
        EXPECT_EQ(entries[full.hits[r].entry].name, ranking[r].second) << "rank " << r;
        EXPECT_EQ(full.hits[r].similarity, ranking[r].first);
      }
      for (std::size_t k : {1u, 3u, 10u, 200u}) {
        SearchOptions so;
        so.k = k;
        SearchResult pruned = search(q, entries, Descriptor::mrg, so);
        ASSERT_EQ(pruned.hits.size(), std::min(k, ranking.size()));
        for (std::size_t r = 0; r < pruned.hits.size(); ++r) {
          EXPECT_EQ(entries[pruned.hits[r].entry].name, ranking[r].second) << "k " << k << " rank " << r;
          EXPECT_EQ(pruned.hits[r].similarity, ranking[r].first);
        }
        EXPECT_EQ(pruned.comparisons + pruned.saved, entries.size());
        if (!outside && k == 1) {
          EXPECT_EQ(entries[pruned.hits[0].entry].name, entries[qi].name);
          EXPECT_DOUBLE_EQ(pruned.hits[0].similarity, 1.0);
        }
        total_saved += pruned.saved;
        total_stopped += pruned.stopped;
        EXPECT_LE(pruned.stopped, pruned.comparisons);
      }
    }
  }
  EXPECT_GT(total_saved, 0u);
  EXPECT_GT(total_stopped, 0u);  // comparisons stopped by the running bound, results unchanged
}

TEST(TopK, TiesAreOrderedByNameAndBoundsStopEarly) {
  std::vector<std::string> names{"d", "b", "a", "c", "e", "f"};
  std::vector<double> sims{0.5, 0.9, 0.5, 0.9, 0.1, 0.2};
  std::vector<const std::string*> ptrs;
  for (const auto& n : names) ptrs.push_back(&n);
  auto sim = [&](std::size_t i) { return sims[i]; };
  SearchResult all = top_k(ptrs, {}, sim, 4, 1);
  ASSERT_EQ(all.hits.size(), 4u);
  std::vector<std::string> got;
  for (const auto& h : all.hits) got.push_back(names[h.entry]);
  EXPECT_EQ(got, (std::vector<std::string>{"b", "c", "a", "d"}));
  // Tight bounds, one at a time: after b, c (0.9) the next bound 0.5 is below 0.9.
  SearchResult pruned = top_k(ptrs, sims, sim, 2, 1);
  EXPECT_EQ(pruned.comparisons, 2u);
  EXPECT_EQ(pruned.saved, 4u);
  // A bound equal to the k-th similarity must still be compared (it may tie and win on name).
  std::vector<double> bounds{0.9, 0.9, 0.9, 0.9, 0.1, 0.2};
  std::vector<double> sims2{0.5, 0.9, 0.9, 0.9, 0.1, 0.2};
  auto sim2 = [&](std::size_t i) { return sims2[i]; };
  SearchResult tie = top_k(ptrs, bounds, sim2, 2, 1);
  EXPECT_EQ(names[tie.hits[0].entry], "a");
  EXPECT_EQ(names[tie.hits[1].entry], "b");
  EXPECT_TRUE(top_k(ptrs, {}, sim, 0, 1).hits.empty());
}

TEST(Search, MissingDescriptorOrOtherRnumIsAnError) {
  std::vector<Entry> entries = synthetic_entries(3);
  Query q = query_of(entries[0]);
  EXPECT_THROW(search(q, entries, Descriptor::d2), InputError);  // no D2 built
  SyntheticMrgOptions five;
  five.rnum = 5;
  Query q5;
  q5.mrg.emplace(synthetic_mrg(1, five));
  q5.sums = range_sums(*q5.mrg);
  EXPECT_THROW(search(q5, entries, Descriptor::mrg), InputError);
  EXPECT_THROW(parse_descriptor("both"), InputError);
  EXPECT_EQ(parse_descriptor("d2"), Descriptor::d2);
}

TEST(Matrix, AllPairsIsSymmetricAndEqualsMatch) {
  std::vector<Entry> entries = synthetic_entries(12);
  std::size_t calls = 0, last = 0;
  SimilarityMatrix m = similarity_matrix(entries, Descriptor::mrg, {}, [&](std::size_t done, std::size_t total) {
    ++calls;
    EXPECT_EQ(total, 12u);
    EXPECT_EQ(done, last + 1);
    last = done;
  });
  EXPECT_EQ(calls, 12u);
  ASSERT_EQ(m.size(), 12u);
  for (std::size_t i = 0; i < 12; ++i) {
    EXPECT_DOUBLE_EQ(m.at(i, i), 1.0);
    for (std::size_t j = 0; j < 12; ++j) {
      EXPECT_EQ(m.at(i, j), m.at(j, i));
      if (j % 5 == 0) {
        EXPECT_EQ(m.at(i, j), full_sim(entries[i].mrg.prepare(), entries[j].mrg.prepare()));
      }
    }
  }
}

}  // namespace
}  // namespace topomatch

namespace topomatch {
namespace {

// Every MRG of the collection and of generated meshes with area bins packs
// and unpacks to the same matcher view, bit for bit.
TEST(Packed, UnpacksToTheSamePreparedMrgAndSimilarities) {
  std::vector<Mrg> mrgs;
  for (std::uint64_t i = 0; i < 30; ++i) mrgs.push_back(synthetic_mrg(i));
  PipelineOptions binned;
  binned.area_bins = 7;
  binned.resample_factor = 1.0;
  for (const TriMesh& mesh : {make_limbs(3), make_torus(1.0, 0.3, 32, 12), make_limbs(5)})
    mrgs.push_back(build_mrg_from_mesh(mesh, binned).mrg);
  MatchScratch scratch;
  MatchOptions with_bins;
  with_bins.bin_weight = 0.5;
  with_bins.matched_adjacency = true;
  PreparedMrg buffer;  // reused across MRGs with and without bins, as a search does
  for (std::size_t i = 0; i < mrgs.size(); ++i) {
    const PreparedMrg direct(mrgs[i]);
    const PackedMrg packed = PackedMrg::pack(mrgs[i]);
    const PreparedMrg unpacked = packed.prepare();
    EXPECT_EQ(PreparedMrg::compare(direct, unpacked), 0) << i;
    packed.prepare(buffer);
    EXPECT_EQ(PreparedMrg::compare(direct, buffer), 0) << i;
    EXPECT_LT(packed.bytes().size(), direct.node_count() * (24 + 8 * std::size_t{direct.bin_count()}) + 64) << i;
    const PackedMrg again = PackedMrg::from_bytes(packed.bytes(), "again");
    EXPECT_EQ(PreparedMrg::compare(direct, again.prepare()), 0) << i;
    EXPECT_EQ(unpacked.fingerprint(), direct.fingerprint()) << i;  // stored (version 2), not hashed
    // Version 1 bytes (no stored fingerprint: it is hashed) read to the same view.
    std::vector<std::byte> v1(packed.bytes().begin(), packed.bytes().end());
    ASSERT_EQ(std::to_integer<int>(v1[0]), 2);
    v1[0] = std::byte{1};
    v1.erase(v1.begin() + 4, v1.begin() + 12);
    PackedMrg::from_bytes(v1, "version 1").prepare(buffer);
    EXPECT_EQ(PreparedMrg::compare(direct, buffer), 0) << i;
    const std::size_t j = (i + 7) % mrgs.size();
    if (mrgs[j].params.area_bins != mrgs[i].params.area_bins) continue;
    const PreparedMrg other(mrgs[j]);
    for (const MatchOptions& o : {MatchOptions{}, with_bins}) {
      const double expected = similarity(direct, other, o, scratch);
      EXPECT_EQ(similarity(unpacked, PackedMrg::pack(mrgs[j]).prepare(), o, scratch), expected) << i;
      // The compact sums round up: the bound stays above SIM and near the exact bound.
      const double exact = similarity_upper_bound(range_sums(direct), range_sums(other), o);
      const double compact = similarity_upper_bound(range_sums(direct), CompactRangeSums(range_sums(other)), o);
      EXPECT_GE(compact, exact);
      EXPECT_LE(compact, exact + 1e-3);
      EXPECT_GE(exact + 1e-9, expected);
    }
  }
}

TEST(Packed, DamagedBytesAreAnInputErrorNeverACrash) {
  const PackedMrg packed = PackedMrg::pack(synthetic_mrg(5));
  const std::vector<std::byte> bytes(packed.bytes().begin(), packed.bytes().end());
  std::size_t caught = 0;
  for (std::size_t cut = 0; cut < bytes.size(); cut += 3) {
    try {
      PackedMrg::from_bytes(std::span(bytes).first(cut), "cut").prepare("cut");
    } catch (const InputError&) {
      ++caught;
    }
  }
  EXPECT_EQ(caught, (bytes.size() + 2) / 3);  // every truncation is refused
  for (std::size_t at = 0; at < bytes.size(); at += 5) {
    std::vector<std::byte> flipped = bytes;
    flipped[at] ^= std::byte{0x5a};
    try {
      (void)PackedMrg::from_bytes(flipped, "flipped").prepare("flipped");
    } catch (const InputError&) {}
  }
  const CompactRangeSums sums(range_sums(PreparedMrg(synthetic_mrg(5))));
  const std::vector<std::byte> sb = sums.bytes();
  for (std::size_t cut = 0; cut < sb.size(); cut += 7)
    EXPECT_THROW(CompactRangeSums::from_bytes(std::span(sb).first(cut), "cut"), InputError);
  EXPECT_EQ(CompactRangeSums::from_bytes(sb, "whole").cell_count(), sums.cell_count());
}

TEST(Search, FetchingSearchEqualsResidentSearch) {
  std::vector<Entry> entries = synthetic_entries(80);
  std::vector<Entry> cold = entries;
  for (Entry& e : cold) e.mrg = PackedMrg();
  std::size_t fetched = 0;
  const MrgFetch fetch = [&](std::size_t i) {
    ++fetched;
    return entries[i].mrg;
  };
  for (std::size_t qi : {3u, 41u}) {
    const Query q = query_of(entries[qi]);
    for (bool prune : {true, false}) {
      SearchOptions so;
      so.k = 7;
      so.prune = prune;
      const SearchResult warm = search(q, entries, Descriptor::mrg, so);
      fetched = 0;
      const SearchResult got = search_fetching(q, cold, fetch, so);
      EXPECT_EQ(fetched, got.comparisons);  // only the candidates are fetched
      EXPECT_EQ(got.comparisons, warm.comparisons);
      ASSERT_EQ(got.hits.size(), warm.hits.size());
      for (std::size_t i = 0; i < got.hits.size(); ++i) {
        EXPECT_EQ(got.hits[i].entry, warm.hits[i].entry);
        EXPECT_EQ(got.hits[i].similarity, warm.hits[i].similarity);
      }
    }
  }
}

}  // namespace
}  // namespace topomatch
