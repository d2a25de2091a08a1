// Properties of SIM on many random valid MRGs: SIM(R, R) = 1, 0 <= SIM <= 1,
// exact symmetry, consistency of every pair (independent validator), and
// SIM never above the best consistent MPAIR (exhaustive search).

#include <gtest/gtest.h>

#include <map>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "match/match.h"
#include "match/mrg_builder.h"
#include "match/reference.h"

namespace topomatch {
namespace {

using testing::FineGraph;
using testing::RandomMrgOptions;

RandomMrgOptions options_for(std::uint64_t seed) {
  std::mt19937_64 rng(seed * 7919 + 1);
  RandomMrgOptions o;
  o.rnum = 2 + static_cast<std::uint32_t>(rng() % 5);  // 2..6
  o.steps = 2 + static_cast<std::uint32_t>(rng() % 40);
  o.loop_probability = (rng() % 3) * 0.1;
  o.components = 1 + static_cast<std::uint32_t>(rng() % 4 == 0);
  o.spread = 0.3 + (rng() % 4) * 0.3;
  return o;
}

// A shape "like" g: attributes jittered, some nodes split at a region
// boundary into two siblings sharing a neighbour (Figure 11), some branches
// added.
FineGraph perturb(const FineGraph& g, std::uint64_t seed, double jitter = 0.2) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0, 1);
  std::uniform_real_distribution<double> unit(0, 1);
  FineGraph out = g;
  for (auto& n : out.nodes) {
    n.a *= std::exp(jitter * normal(rng));
    n.l *= std::exp(jitter * normal(rng));
  }
  const std::size_t edits = rng() % 4;
  const std::uint32_t K = 1u << (g.rnum - 1);
  for (std::size_t e = 0; e < edits && !out.edges.empty(); ++e) {
    const auto [u, v] = out.edges[rng() % out.edges.size()];
    const auto w = static_cast<std::uint32_t>(out.nodes.size());
    if (unit(rng) < 0.6) {  // split u in two, both adjacent to v
      const double t = 0.2 + 0.6 * unit(rng);
      out.nodes.push_back({out.nodes[u].range, out.nodes[u].a * (1 - t), out.nodes[u].l * (1 - t)});
      out.nodes[u].a *= t;
      out.nodes[u].l *= t;
      out.edges.emplace_back(v, w);
    } else {  // a new branch from u
      const std::uint32_t r = out.nodes[u].range;
      const std::uint32_t r2 = r + 1 < K ? r + 1 : r - 1;
      out.nodes.push_back({r2, std::exp(normal(rng)), std::exp(normal(rng))});
      out.edges.emplace_back(u, w);
    }
  }
  return out;
}

bool same_bits(double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; }

TEST(MatchProperties, SelfSimilarityIsOneAndEveryNodeMatchesItself) {
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    const Mrg r = testing::random_mrg(seed, options_for(seed));
    const MatchResult res = match(r, r);
    ASSERT_NEAR(res.similarity, 1.0, 1e-12) << "seed " << seed;
    ASSERT_EQ(res.pairs.size(), r.node_count()) << "seed " << seed;
    for (const auto& p : res.pairs) ASSERT_EQ(p.r_nodes, p.s_nodes) << "seed " << seed;
  }
}

TEST(MatchProperties, SelfSimilarityIgnoresNodeOrder) {
  // The same graph with its nodes listed in another order gets other ids.
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    const FineGraph g = testing::random_fine_graph(seed, options_for(seed));
    std::vector<std::uint32_t> perm(g.nodes.size());
    for (std::uint32_t k = 0; k < perm.size(); ++k) perm[k] = k;
    std::mt19937_64 rng(seed);
    std::shuffle(perm.begin(), perm.end(), rng);
    FineGraph h = g;
    for (std::uint32_t k = 0; k < perm.size(); ++k) h.nodes[perm[k]] = g.nodes[k];
    for (auto& [u, v] : h.edges) u = perm[u], v = perm[v];
    const Mrg r = testing::build_mrg_from_fine(g).mrg, s = testing::build_mrg_from_fine(h).mrg;
    ASSERT_NEAR(match(r, s).similarity, 1.0, 1e-12) << "seed " << seed;
  }
}

// MatchOptions::matched_adjacency off (0), on (1) and on by presence
// (matched_presence, 2): the options change which candidate mat() prefers,
// never what the rules admit.
class MatchPropertiesByOption : public ::testing::TestWithParam<int> {
protected:
  MatchOptions options() const {
    MatchOptions o;
    o.matched_adjacency = GetParam() >= 1;
    o.matched_presence = GetParam() == 2;
    return o;
  }
};
INSTANTIATE_TEST_SUITE_P(MatchedAdjacency, MatchPropertiesByOption, ::testing::Values(0, 1, 2));

TEST_P(MatchPropertiesByOption, BoundedSymmetricAndConsistent) {
  const MatchOptions o = options();
  MatchScratch scratch;
  std::size_t sets = 0, deep = 0;
  for (std::uint64_t seed = 0; seed < 400; ++seed) {
    const FineGraph g = testing::random_fine_graph(seed, options_for(seed));
    const FineGraph h =
        seed % 2 ? perturb(g, seed + 1000) : testing::random_fine_graph(seed + 5000, options_for(seed / 2));
    if (h.rnum != g.rnum) continue;
    const Mrg r = testing::build_mrg_from_fine(g).mrg, s = testing::build_mrg_from_fine(h).mrg;
    const MatchResult rs = match(r, s, o), sr = match(s, r, o);
    ASSERT_GE(rs.similarity, 0.0);
    ASSERT_LE(rs.similarity, 1.0);
    ASSERT_TRUE(same_bits(rs.similarity, sr.similarity)) << "seed " << seed;
    ASSERT_EQ(rs.pairs.size(), sr.pairs.size());
    for (std::size_t k = 0; k < rs.pairs.size(); ++k) {
      ASSERT_EQ(rs.pairs[k].r_nodes, sr.pairs[k].s_nodes);
      ASSERT_EQ(rs.pairs[k].s_nodes, sr.pairs[k].r_nodes);
      ASSERT_TRUE(same_bits(rs.pairs[k].sim, sr.pairs[k].sim));
    }
    ASSERT_EQ(testing::check_match(r, s, rs, 0.5), "") << "seed " << seed;
    ASSERT_EQ(testing::check_match(s, r, sr, 0.5), "") << "seed " << seed;
    // The search fast path computes the same thing, with or without reuse.
    const PreparedMrg pr(r), ps(s);
    ASSERT_TRUE(same_bits(similarity(pr, ps, o, scratch), rs.similarity));
    ASSERT_TRUE(same_bits(similarity(ps, pr, o, scratch), rs.similarity));
    ASSERT_NEAR(match(r, r, o).similarity, 1.0, 1e-12) << "seed " << seed;
    sets += rs.stats.set_matches;
    deep += rs.pairs.size() > r.rnum() + 2;
  }
  EXPECT_GT(sets, 20u) << "the random pairs should exercise boundary sets";
  EXPECT_GT(deep, 100u) << "the random pairs should match below the coarse levels";
}

// The range-sum bound of docs/retrieval.md: matched nodes share level and
// range and each is matched once, whatever reading of rule 2 is used.
double range_bound(const Mrg& r, const Mrg& s, double w) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<Attribute, Attribute>> sums;
  for (const RNode& n : r.nodes) sums[{n.level, n.range}].first += n.attr;
  for (const RNode& n : s.nodes) sums[{n.level, n.range}].second += n.attr;
  double bound = 0;
  for (const auto& [key, v] : sums) bound += attribute_sim(v.first, v.second, w);
  return bound;
}

// The readings of rule 2 and unpack_removed (not the paper's; docs/matching.md)
// relax what may pair, so the paper's validator does not apply; what must
// still hold: SIM(R, R) = 1, 0 <= SIM <= the range bound, argument-order
// freedom bit for bit, similarity() == match().
TEST(MatchProperties, RuleReadingsKeepTheInvariants) {
  MatchScratch scratch;
  for (LabelRule rule :
       {LabelRule::every_path, LabelRule::in_nlist, LabelRule::one_step, LabelRule::prefer, LabelRule::none}) {
    for (int variant = 0; variant < 6; ++variant) {
      MatchOptions o;
      o.label_rule = rule;
      o.unpack_removed = variant & 1;
      o.matched_adjacency = variant & 6;
      o.matched_presence = variant & 4;
      for (std::uint64_t seed = 0; seed < 60; ++seed) {
        const FineGraph g = testing::random_fine_graph(seed, options_for(seed));
        const FineGraph h = perturb(g, seed + 1000);
        const Mrg r = testing::build_mrg_from_fine(g).mrg, s = testing::build_mrg_from_fine(h).mrg;
        const MatchResult rs = match(r, s, o), sr = match(s, r, o);
        ASSERT_GE(rs.similarity, 0.0);
        ASSERT_LE(rs.similarity, range_bound(r, s, o.w) + 1e-12) << "seed " << seed;
        ASSERT_TRUE(same_bits(rs.similarity, sr.similarity)) << "seed " << seed;
        const PreparedMrg pr(r), ps(s);
        ASSERT_TRUE(same_bits(similarity(pr, ps, o, scratch), rs.similarity));
        ASSERT_NEAR(match(r, r, o).similarity, 1.0, 1e-12) << "seed " << seed;
      }
    }
  }
}

// Without a candidate, unpack_removed lets the children of a removed node
// still match: never fewer matched pairs on perturbed copies than without it,
// summed over many pairs.
TEST(MatchProperties, UnpackRemovedRecoversSubtrees) {
  std::size_t with = 0, without = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const FineGraph g = testing::random_fine_graph(seed, options_for(seed));
    const Mrg r = testing::build_mrg_from_fine(g).mrg;
    const Mrg s = testing::build_mrg_from_fine(perturb(g, seed + 31, 0.5)).mrg;
    MatchOptions o;
    without += match(r, s, o).pairs.size();
    o.unpack_removed = true;
    with += match(r, s, o).pairs.size();
  }
  EXPECT_GT(with, without);
}

TEST(MatchProperties, OtherWeightsAndNoSets) {
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    const FineGraph g = testing::random_fine_graph(seed, options_for(seed));
    const Mrg r = testing::build_mrg_from_fine(g).mrg;
    const Mrg s = testing::build_mrg_from_fine(perturb(g, seed + 77, 0.5)).mrg;
    for (double w : {0.0, 0.3, 1.0}) {
      for (bool sets : {false, true}) {
        MatchOptions o;
        o.w = w;
        o.boundary_sets = sets;
        const MatchResult rs = match(r, s, o), sr = match(s, r, o);
        ASSERT_TRUE(same_bits(rs.similarity, sr.similarity));
        ASSERT_EQ(testing::check_match(r, s, rs, w), "") << "seed " << seed;
        if (!sets) {
          ASSERT_EQ(rs.stats.set_matches, 0u);
        }
        ASSERT_NEAR(match(r, r, o).similarity, 1.0, 1e-12);
      }
    }
  }
}

TEST_P(MatchPropertiesByOption, NeverAboveTheBestConsistentMatching) {
  const MatchOptions match_options = options();
  std::size_t checked = 0, below = 0;
  for (std::uint64_t seed = 0; seed < 150; ++seed) {
    RandomMrgOptions o;
    o.rnum = 2 + seed % 2;
    o.steps = 2 + seed % 4;
    o.loop_probability = 0.2;
    const FineGraph g = testing::random_fine_graph(seed, o);
    const FineGraph h = perturb(g, seed + 99, 0.4);
    const Mrg r = testing::build_mrg_from_fine(g).mrg, s = testing::build_mrg_from_fine(h).mrg;
    const auto best = testing::best_consistent_sim(r, s, 0.5);
    if (!best) continue;
    ++checked;
    const MatchResult res = match(r, s, match_options);
    ASSERT_LE(res.similarity, *best + 1e-12) << "seed " << seed;
    below += res.similarity < *best - 1e-9;
    // Both sides of the bound, on an identical pair: the greedy run reaches it.
    ASSERT_NEAR(*testing::best_consistent_sim(r, r, 0.5), 1.0, 1e-12);
  }
  EXPECT_GT(checked, 140u);
  // The greedy matcher is not optimal: some instances stay below the bound.
  RecordProperty("greedy_below_best", static_cast<int>(below));
}

TEST(MatchProperties, SetSearchBoundKicksInOnWideFans) {
  // S: one range-0 node with seven range-1 neighbours; R: one of each.
  FineGraph gs{2, {{0, 0.5, 0.5}}, {}};
  const double fan[7] = {0.04, 0.05, 0.06, 0.07, 0.08, 0.09, 0.11};  // sums to 0.5
  for (std::uint32_t k = 0; k < 7; ++k) {
    gs.nodes.push_back({1, fan[k], fan[k]});
    gs.edges.emplace_back(0, k + 1);
  }
  FineGraph gr{2, {{0, 0.5, 0.5}, {1, 0.5, 0.5}}, {{0, 1}}};
  const Mrg r = testing::build_mrg_from_fine(gr).mrg, s = testing::build_mrg_from_fine(gs).mrg;
  const MatchResult bounded = match(r, s);
  EXPECT_EQ(bounded.stats.set_bound_hits, 1u);
  EXPECT_EQ(bounded.stats.sets_tried, 6u);  // prefixes of length 2..7
  EXPECT_EQ(testing::check_match(r, s, bounded, 0.5), "");
  // The prefix of all seven, in decreasing sim, sums to m1 exactly.
  EXPECT_NEAR(bounded.similarity, 1.0, 1e-12);
  MatchOptions o;
  o.max_exhaustive_set = 8;
  const MatchResult full = match(r, s, o);
  EXPECT_EQ(full.stats.set_bound_hits, 0u);
  EXPECT_EQ(full.stats.sets_tried, 120u);  // 2^7 - 7 - 1
  EXPECT_NEAR(full.similarity, 1.0, 1e-12);
}

TEST(MatchProperties, ScratchReuseAcrossSizes) {
  MatchScratch scratch;
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    const Mrg r = testing::random_mrg(seed, options_for(seed));
    const Mrg s = testing::random_mrg(seed + 1, options_for(seed));
    if (r.rnum() != s.rnum()) continue;
    const PreparedMrg pr(r), ps(s);
    const MatchResult fresh = match(r, s);
    const MatchResult reused = match(pr, ps, {}, scratch);
    ASSERT_TRUE(same_bits(fresh.similarity, reused.similarity));
    ASSERT_EQ(fresh.pairs.size(), reused.pairs.size());
  }
}

// PreparedMrg::assign into one buffer, over MRGs of growing and shrinking
// size, is the view a fresh PreparedMrg gives: the same fingerprint, order
// and neighbour lists, and the same SIM bit for bit.
TEST(MatchProperties, AssignReusesBuffersAndEqualsAFreshView) {
  PreparedMrg reused;
  MatchScratch scratch;
  const Mrg query = testing::random_mrg(1000, options_for(3));
  const PreparedMrg pq(query);
  for (std::uint64_t seed = 0; seed < 80; ++seed) {
    const Mrg m = testing::random_mrg(seed, options_for(seed % 2 == 0 ? seed : 3));
    const PreparedMrg fresh(m);
    reused.assign(m);
    ASSERT_EQ(reused.fingerprint(), fresh.fingerprint()) << seed;
    ASSERT_EQ(PreparedMrg::compare(reused, fresh), 0) << seed;
    ASSERT_EQ(reused.node_count(), fresh.node_count());
    for (std::uint32_t i = 0; i < fresh.node_count(); ++i) {
      const auto a = reused.adj(i), b = fresh.adj(i);
      ASSERT_TRUE(std::equal(a.begin(), a.end(), b.begin(), b.end())) << seed << " node " << i;
      const auto sa = reused.adj_slots(i), sb = fresh.adj_slots(i);
      ASSERT_TRUE(std::equal(sa.begin(), sa.end(), sb.begin(), sb.end())) << seed << " node " << i;
      const auto ua = reused.up(i), ub = fresh.up(i), da = reused.down(i), db = fresh.down(i);
      ASSERT_TRUE(std::equal(ua.begin(), ua.end(), ub.begin(), ub.end()));
      ASSERT_TRUE(std::equal(da.begin(), da.end(), db.begin(), db.end()));
      const auto ca = reused.children(i), cb = fresh.children(i);
      ASSERT_TRUE(std::equal(ca.begin(), ca.end(), cb.begin(), cb.end()));
    }
    if (m.rnum() != query.rnum()) continue;
    ASSERT_TRUE(same_bits(similarity(pq, reused, {}, scratch), match(query, m).similarity)) << seed;
  }
}

}  // namespace
}  // namespace topomatch
