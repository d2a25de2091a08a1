// MatchOptions::drift_credit (docs/matching.md section 14): attribute that
// crossed a range boundary between two matched pairs counts as matched.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "match/bound.h"
#include "match/match.h"
#include "match/mrg_builder.h"

namespace topomatch {
namespace {

using testing::FineGraph;

bool same_bits(double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; }

// Two finest ranges joined by an edge; `lower` of the area in range 0.
FineGraph two_ranges(double lower) {
  FineGraph g;
  g.rnum = 2;
  g.nodes = {{0, lower, 1}, {1, 2 - lower, 1}};
  g.edges = {{0, 1}};
  return g;
}

TEST(DriftCredit, AreaThatCrossedTheBoundaryOfTwoMatchedPairsCountsAsMatched) {
  const Mrg r = testing::build_mrg_from_fine(two_ranges(1.0)).mrg;
  const Mrg s = testing::build_mrg_from_fine(two_ranges(0.8)).mrg;
  MatchOptions o;
  // Level 1 (a = 1/4 each in R; 0.2 and 0.3 in S): the paper's sim loses 0.05 of area.
  EXPECT_NEAR(match(r, s, o).similarity, 0.5 + 0.5 * 0.45 + 0.5 * 0.5, 1e-12);
  o.drift_credit = true;
  const MatchResult m = match(r, s, o);
  EXPECT_NEAR(m.similarity, 1.0, 1e-12);
  double sum = 0;
  for (const MatchedPair& p : m.pairs) sum += p.sim;
  EXPECT_NEAR(sum, m.similarity, 1e-12);
}

TEST(DriftCredit, NoCreditWithoutAnEdgeBetweenThePairs) {
  // The two pieces are not joined: the surplus of one did not cross into the other.
  FineGraph g = two_ranges(1.0), h = two_ranges(0.8);
  g.edges.clear();
  h.edges.clear();
  const Mrg r = testing::build_mrg_from_fine(g).mrg, s = testing::build_mrg_from_fine(h).mrg;
  MatchOptions o;
  const double plain = match(r, s, o).similarity;
  EXPECT_LT(plain, 1.0);
  o.drift_credit = true;
  EXPECT_TRUE(same_bits(match(r, s, o).similarity, plain));
}

// MatchOptions::drift_reach: with rnum 2 the finest ranges are 1/2 wide, so
// a reach R lets at most 2 R of the smaller near-boundary piece cross: here
// 0.05 of area moved from range 0 of R (a = 1/4) into range 1 of S (a = 0.3),
// so the credit is w min(0.05, 2 R min(1/4, 0.3)).
TEST(DriftCredit, CreditNeverExceedsWhatLiesWithinTheReachOfTheBoundary) {
  const Mrg r = testing::build_mrg_from_fine(two_ranges(1.0)).mrg;
  const Mrg s = testing::build_mrg_from_fine(two_ranges(0.8)).mrg;
  MatchOptions o;
  const double plain = match(r, s, o).similarity;
  o.drift_credit = true;
  for (double reach : {1.0, 0.5, 0.1, 1.0 / 16, 1.0 / 32, 1.0 / 256}) {
    o.drift_reach = reach;
    const double single_boundary = std::min(0.05, std::min(1.0, 2 * reach) * 0.25);
    EXPECT_NEAR(match(r, s, o).similarity, plain + 0.5 * single_boundary, 1e-12) << "reach " << reach;
  }
}

// At a coarser level only the finest pieces next to the boundary can have
// crossed it, not the whole of the two ranges: rnum 3, four finest ranges;
// S moved 0.5 (of 4) from finest range 1 into 2, which is level 1's boundary.
// Level 1 then may credit at most the smaller of R's finest range 1 (1 of 4)
// and S's finest range 2 (1.5 of 4), times reach / (1/4).
TEST(DriftCredit, CoarseLevelsAreCappedByTheFinestPiecesAtTheBoundary) {
  FineGraph g, h;
  g.rnum = h.rnum = 3;
  g.nodes = {{0, 1, 1}, {1, 1, 1}, {2, 1, 1}, {3, 1, 1}};
  h.nodes = {{0, 1, 1}, {1, 0.5, 1}, {2, 1.5, 1}, {3, 1, 1}};
  g.edges = h.edges = {{0, 1}, {1, 2}, {2, 3}};
  const Mrg r = testing::build_mrg_from_fine(g).mrg, s = testing::build_mrg_from_fine(h).mrg;
  auto level1 = [&](const MatchOptions& o) {
    double sum = 0;
    for (const MatchedPair& p : match(r, s, o).pairs)
      if (p.level == 1) sum += p.sim;
    return sum;
  };
  MatchOptions o;
  const double plain = level1(o);   // loses 0.5 / 4 / 3 of area at level 1
  const double unit = 1.0 / 4 / 3;  // raw attribute 1 at one level, normalised
  o.drift_credit = true;
  for (double reach : {1.0, 0.25, 1.0 / 16}) {
    o.drift_reach = reach;
    const double cap = std::min(1.0, 4 * reach) * std::min(1.0, 1.5) * unit;
    EXPECT_NEAR(level1(o), plain + 0.5 * std::min(0.5 * unit, cap), 1e-12) << "reach " << reach;
  }
}

// MatchOptions::drift_wide_from: 0.2 of area moved from range 0 across range
// 1 (unchanged) into range 2 of the finest level (rnum 3). The credit across
// one boundary finds no excess in range 1; from level 2 on the wide credit
// pairs ranges 0 and 2 up, w a = 0.5 x 0.2 / 4 / rnum exactly; from level 3 on
// (no such level) nothing changes.
TEST(DriftCredit, TheWideCreditPairsUpAreaMovedAcrossTwoRanges) {
  FineGraph g, h;
  g.rnum = h.rnum = 3;
  g.nodes = {{0, 1, 1}, {1, 1, 1}, {2, 1, 1}, {3, 1, 1}};
  h.nodes = {{0, 0.8, 1}, {1, 1, 1}, {2, 1.2, 1}, {3, 1, 1}};
  g.edges = h.edges = {{0, 1}, {1, 2}, {2, 3}};
  const Mrg r = testing::build_mrg_from_fine(g).mrg, s = testing::build_mrg_from_fine(h).mrg;
  MatchOptions o;
  o.drift_credit = true;
  const double one = match(r, s, o).similarity;
  o.drift_wide_from = 3;
  EXPECT_TRUE(same_bits(match(r, s, o).similarity, one));
  o.drift_wide_from = 2;
  const MatchResult wide = match(r, s, o);
  EXPECT_NEAR(wide.similarity - one, 0.5 * 0.2 / 4 / 3, 1e-12);
  double level2 = 0;
  for (const MatchedPair& p : wide.pairs) level2 += p.level == 2 ? p.sim : 0;
  EXPECT_NEAR(level2, 1.0 / 3, 1e-12);  // the finest level is whole again
  EXPECT_NEAR(wide.similarity, 1.0, 1e-12);
  const PreparedMrg pr(r), ps(s);
  EXPECT_LE(wide.similarity, similarity_upper_bound(range_sums(pr), range_sums(ps), o) + 1e-12);
}

// On random MRGs and their perturbed copies, for every label rule and with
// matched adjacency off and on, with and without a reach, with the credit
// across two ranges (drift_wide_from) and on edges of either MRG
// (drift_either_edge): SIM(R, R) = 1, argument-order freedom bit for
// bit, similarity() == match(), pair sims sum to SIM, the credit never lowers
// SIM, and SIM stays under the drift-aware bound of match/bound.h.
TEST(DriftCredit, KeepsTheInvariantsAndTheBound) {
  MatchScratch scratch;
  for (LabelRule rule : {LabelRule::every_path, LabelRule::none}) {
    for (int variant = 0; variant < 10; ++variant) {
      MatchOptions o;
      o.label_rule = rule;
      o.matched_adjacency = variant % 2 == 1;
      o.drift_credit = true;
      o.drift_reach = variant < 2 || variant >= 8 ? 1.0 : 1.0 / 64;
      if (variant >= 4) o.drift_wide_from = variant < 6 ? 1 : variant < 8 ? max_rnum : 0;
      o.drift_either_edge = variant >= 6;
      MatchOptions plain = o;
      plain.drift_credit = false;
      for (std::uint64_t seed = 0; seed < 80; ++seed) {
        std::mt19937_64 rng(seed * 31 + 7);
        testing::RandomMrgOptions ro;
        ro.rnum = 2 + static_cast<std::uint32_t>(rng() % 5);
        ro.steps = 2 + static_cast<std::uint32_t>(rng() % 40);
        ro.loop_probability = (rng() % 3) * 0.1;
        const FineGraph g = testing::random_fine_graph(seed, ro);
        FineGraph h = g;
        std::normal_distribution<double> normal(0, 0.2);
        for (auto& n : h.nodes) n.a *= std::exp(normal(rng)), n.l *= std::exp(normal(rng));
        const Mrg r = testing::build_mrg_from_fine(g).mrg, s = testing::build_mrg_from_fine(h).mrg;
        const MatchResult rs = match(r, s, o), sr = match(s, r, o);
        ASSERT_TRUE(same_bits(rs.similarity, sr.similarity)) << "seed " << seed;
        ASSERT_GE(rs.similarity, match(r, s, plain).similarity - 1e-12) << "seed " << seed;
        ASSERT_LE(rs.similarity, 1.0);
        double sum = 0;
        for (const MatchedPair& p : rs.pairs) sum += p.sim;
        ASSERT_NEAR(sum, rs.similarity, 1e-9) << "seed " << seed;
        const PreparedMrg pr(r), ps(s);
        ASSERT_TRUE(same_bits(similarity(pr, ps, o, scratch), rs.similarity)) << "seed " << seed;
        ASSERT_LE(rs.similarity, similarity_upper_bound(range_sums(pr), range_sums(ps), o) + 1e-12) << "seed " << seed;
        ASSERT_NEAR(match(r, r, o).similarity, 1.0, 1e-12) << "seed " << seed;
      }
    }
  }
}

}  // namespace
}  // namespace topomatch
