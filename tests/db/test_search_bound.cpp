// The search's upper bound on SIM (match/bound.h) is never below SIM, for
// both presets and for options each preset leaves at its value: on random
// MRGs paired with jittered copies (their range sums differ by drift-sized
// amounts) and with unrelated ones, and on generated (synthetic) MRGs, with
// the exact sums of both sides and with the entry's compact sums.

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "common/error.h"
#include "db/preset.h"
#include "db/search.h"
#include "fixtures/synthetic.h"
#include "match/bound.h"
#include "match/match.h"
#include "match/mrg_builder.h"
#include "match/packed.h"
#include "match/prepared.h"

namespace topomatch {
namespace {

// Each preset's options, and with drift credit, matched adjacency and the
// removal rule toggled, another label rule, matched presence toggled, and the
// widest drift credit.
std::vector<MatchOptions> option_variants() {
  std::vector<MatchOptions> out;
  for (const std::string& preset : preset_names()) {
    const MatchOptions base = preset_configuration(preset).match;
    out.push_back(base);
    MatchOptions o = base;
    o.drift_credit = !o.drift_credit;
    out.push_back(o);
    o = base;
    o.matched_adjacency = !o.matched_adjacency;
    o.unpack_removed = !o.unpack_removed;
    out.push_back(o);
    o = base;
    o.label_rule = base.label_rule == LabelRule::none ? LabelRule::prefer : LabelRule::none;
    o.w = 0.3;
    out.push_back(o);
    o = base;  // matched adjacency with the other reading of matched pairs, the paper's set bound
    o.matched_adjacency = true;
    o.matched_presence = !base.matched_presence;
    o.max_exhaustive_set = 4;
    out.push_back(o);
    o = base;  // the drift credit across two ranges at every level, on edges of either MRG
    o.drift_credit = true;
    o.drift_wide_from = 0;
    o.drift_either_edge = true;
    out.push_back(o);
    o = base;  // the drift credit under several reaches (the bound's reach caps)
    o.drift_credit = true;
    for (double reach : {1.0, 0.5, 0.2, 1.0 / 16, 1.0 / 64, 1e-3}) {
      o.drift_reach = reach;
      out.push_back(o);
    }
  }
  return out;
}

// `mrg` with `count` area bins per node: each finest node's a split by
// weights drawn from `seed` (blended with `base_seed`'s by `mix`, so that a
// pair can have similar bins), coarser nodes the sums of their children's.
Mrg with_bins(Mrg mrg, std::uint32_t count, std::uint64_t base_seed, std::uint64_t seed, double mix) {
  std::mt19937_64 base(base_seed), own(seed);
  std::uniform_real_distribution<double> unit(0.05, 1.0);
  const std::size_t n = mrg.nodes.size();
  mrg.params.area_bins = count;
  mrg.area_bins.assign(n * count, 0.0);
  const std::uint32_t finest = mrg.params.rnum - 1;
  for (std::size_t i = mrg.level_offsets[finest]; i < n; ++i) {
    std::vector<double> weights(count);
    double total = 0;
    for (double& x : weights) total += x = (1 - mix) * unit(base) + mix * unit(own);
    for (std::uint32_t b = 0; b < count; ++b) mrg.area_bins[i * count + b] = mrg.nodes[i].attr.a * weights[b] / total;
  }
  for (std::uint32_t level = finest; level > 0; --level)
    for (std::size_t i = mrg.level_offsets[level]; i < mrg.level_offsets[level + 1]; ++i)
      for (std::uint32_t b = 0; b < count; ++b)
        mrg.area_bins[mrg.nodes[i].parent.index() * count + b] += mrg.area_bins[i * count + b];
  return mrg;
}

// Random pairs of one rnum: (g, jittered g) and (g, unrelated h).
std::vector<std::pair<Mrg, Mrg>> random_pairs(std::size_t count) {
  std::vector<std::pair<Mrg, Mrg>> pairs;
  for (std::uint64_t seed = 0; pairs.size() < count; ++seed) {
    std::mt19937_64 rng(seed * 131 + 5);
    testing::RandomMrgOptions ro;
    ro.rnum = 2 + static_cast<std::uint32_t>(rng() % 5);
    ro.steps = 2 + static_cast<std::uint32_t>(rng() % 40);
    ro.loop_probability = (rng() % 3) * 0.1;
    ro.components = 1 + static_cast<std::uint32_t>(rng() % 4 == 0);
    const testing::FineGraph g = testing::random_fine_graph(seed, ro);
    testing::FineGraph jittered = g;
    std::normal_distribution<double> normal(0, 0.1 + 0.2 * double(rng() % 3));
    for (auto& n : jittered.nodes) n.a *= std::exp(normal(rng)), n.l *= std::exp(normal(rng));
    const Mrg r = testing::build_mrg_from_fine(g).mrg;
    pairs.emplace_back(r, testing::build_mrg_from_fine(jittered).mrg);
    pairs.emplace_back(r, testing::random_mrg(seed + 100000, ro));
  }
  return pairs;
}

// The version 1 bytes of `s` (compact sums without the edge counts), as
// written before the counts were stored.
std::vector<std::byte> version1_bytes(const CompactRangeSums& s) {
  std::vector<std::byte> b = s.bytes();
  EXPECT_EQ(std::to_integer<int>(b[0]), 2);
  b[0] = std::byte{1};
  b.resize(b.size() - s.cell_count());
  return b;
}

// Both sides' edge counts enter (the entry's compact sums and the exact sums
// of either order), and with the entry's counts unknown (version 1 bytes) only
// the query's.
void expect_bounded(const Mrg& r, const Mrg& s, const std::vector<MatchOptions>& variants, MatchScratch& scratch,
                    const std::string& label) {
  const PreparedMrg pr(r), ps(s);
  const RangeSums sr = range_sums(pr), ss = range_sums(ps);
  const CompactRangeSums compact(ss);
  const CompactRangeSums read = CompactRangeSums::from_bytes(compact.bytes(), label);
  const CompactRangeSums uncounted = CompactRangeSums::from_bytes(version1_bytes(compact), label);
  ASSERT_EQ(uncounted.edge_counts(), nullptr);
  for (std::size_t v = 0; v < variants.size(); ++v) {
    const double sim = similarity(pr, ps, variants[v], scratch);
    const double exact = similarity_upper_bound(sr, ss, variants[v]);
    ASSERT_GE(exact + 1e-12, sim) << label << ", options variant " << v;
    const double from_compact = similarity_upper_bound(sr, compact, variants[v]);
    EXPECT_GE(from_compact + 1e-12, sim) << label << ", options variant " << v << " (the entry's counts)";
    ASSERT_GE(from_compact + 1e-12, exact) << label << ", options variant " << v;
    // The search's QueryBound gives the same value bit for bit, also on the read bytes.
    ASSERT_EQ(QueryBound(sr, variants[v])(compact), from_compact) << label << ", options variant " << v;
    ASSERT_EQ(QueryBound(sr, variants[v])(read), from_compact) << label << ", options variant " << v;
    // Without the entry's counts: only the query's, never lower.
    const double query_counts = similarity_upper_bound(sr, uncounted, variants[v]);
    ASSERT_EQ(QueryBound(sr, variants[v])(uncounted), query_counts) << label << ", options variant " << v;
    ASSERT_GE(query_counts + 1e-12, from_compact) << label << ", options variant " << v;
    // Either argument order bounds the same SIM.
    ASSERT_GE(similarity_upper_bound(ss, sr, variants[v]) + 1e-12, sim) << label << ", options variant " << v;
    ASSERT_GE(similarity_upper_bound(ss, CompactRangeSums(sr), variants[v]) + 1e-12, sim)
        << label << ", options variant " << v;
  }
}

TEST(SearchBound, AtLeastSimOnRandomPairs) {
  const std::vector<MatchOptions> variants = option_variants();
  MatchScratch scratch;
  const auto pairs = random_pairs(1200);
  for (std::size_t p = 0; p < pairs.size(); ++p)
    expect_bounded(pairs[p].first, pairs[p].second, variants, scratch, "random pair " + std::to_string(p));
}

TEST(SearchBound, AtLeastSimOnRandomPairsWithAreaBins) {
  const std::vector<MatchOptions> variants = option_variants();
  MatchScratch scratch;
  const auto pairs = random_pairs(600);
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const std::uint32_t bins = 2 + static_cast<std::uint32_t>(p % 6);
    const Mrg r = with_bins(pairs[p].first, bins, p, p + 7, 0.0);
    const Mrg s = with_bins(pairs[p].second, bins, p, p + 9, p % 3 == 0 ? 1.0 : 0.3);
    expect_bounded(r, s, variants, scratch, "random pair with bins " + std::to_string(p));
  }
}

// The reach caps (bound.h) lower the bound under the default preset: never
// above the bound that ignores the reach (reach 1, or the same sums with the
// R-edges of neither side counted, which is that bound bit for bit), and
// strictly below it on most pairs, jittered or unrelated; the entry's counts
// (min(E_R, E_S) per boundary) lower it further on many pairs.
TEST(SearchBound, TheReachTightensTheDefaultBound) {
  const MatchOptions capped = preset_configuration("topomatch").match;
  ASSERT_TRUE(capped.drift_credit);
  ASSERT_LT(capped.drift_reach, 1.0);
  MatchOptions uncapped = capped;
  uncapped.drift_reach = 1.0;
  const auto pairs = random_pairs(400);
  std::size_t tighter = 0, tighter_by_entry = 0, dense = 0;
  double sum_capped = 0, sum_uncapped = 0, sum_query_counts = 0;
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const PreparedMrg pr(pairs[p].first), ps(pairs[p].second);
    const RangeSums sr = range_sums(pr), ss = range_sums(ps);
    const CompactRangeSums compact(ss);
    const CompactRangeSums entry_uncounted = CompactRangeSums::from_bytes(version1_bytes(compact), "v1");
    RangeSums uncounted = sr;
    for (RangeSum& cell : uncounted) cell.up_edges = RangeSum::unknown_edges;
    const double old_bound = similarity_upper_bound(sr, compact, uncapped);
    const double bound = similarity_upper_bound(sr, compact, capped);
    ASSERT_LE(bound, old_bound) << "pair " << p;
    // The query's counts only (the entry's unknown, as read from version 1).
    const double query_counts = similarity_upper_bound(sr, entry_uncounted, capped);
    ASSERT_GE(query_counts + 1e-12, bound) << "pair " << p;
    ASSERT_LE(query_counts, old_bound) << "pair " << p;
    // The entry's counts only.
    const double entry_counts = similarity_upper_bound(uncounted, compact, capped);
    ASSERT_EQ(QueryBound(uncounted, capped)(compact), entry_counts) << "pair " << p;
    ASSERT_LE(entry_counts, old_bound) << "pair " << p;
    ASSERT_GE(entry_counts + 1e-12, bound) << "pair " << p;
    // Counts of neither side cap only boundaries next to a cell R lacks (no
    // R-edge there): on R's dense sums nothing.
    const double no_edges = similarity_upper_bound(uncounted, entry_uncounted, capped);
    ASSERT_EQ(QueryBound(uncounted, capped)(entry_uncounted), no_edges) << "pair " << p;
    ASSERT_GE(no_edges + 1e-12, query_counts) << "pair " << p;
    ASSERT_GE(no_edges + 1e-12, entry_counts) << "pair " << p;
    const bool is_dense = sr.size() == (std::size_t{2} << sr.back().level) - 1;
    dense += is_dense;
    if (is_dense) {
      ASSERT_EQ(no_edges, old_bound) << "pair " << p;
    }
    // The exact sums of both sides: both counts too.
    ASSERT_LE(similarity_upper_bound(sr, ss, capped), similarity_upper_bound(uncounted, ss, capped)) << "pair " << p;
    tighter += bound < old_bound - 1e-9;
    tighter_by_entry += bound < query_counts - 1e-9;
    sum_capped += bound;
    sum_uncapped += old_bound;
    sum_query_counts += query_counts;
  }
  EXPECT_GT(dense, pairs.size() / 4);
  EXPECT_GT(tighter, pairs.size() / 2);
  EXPECT_LT(sum_capped, 0.95 * sum_uncapped);
  EXPECT_GT(tighter_by_entry, pairs.size() / 10);
  EXPECT_LT(sum_capped, sum_query_counts);
  std::printf(
      "reach caps: %zu of %zu pairs tighter; with the entry's counts %zu tighter than with the query's only; "
      "sums %.3f (both counts) %.3f (query's) %.3f (uncapped)\n",
      tighter, pairs.size(), tighter_by_entry, sum_capped, sum_query_counts, sum_uncapped);
}

// QueryBound runs the reach-capped transports of all components at once,
// with the stride known at compile time up to 8 bins and at run time beyond:
// the same value bit for bit as the bound computed component by component,
// for bin counts on both sides of that switch, up to max_area_bins.
TEST(SearchBound, QueryBoundIsTheBoundForEveryBinCount) {
  MatchOptions capped = preset_configuration("topomatch").match;
  ASSERT_TRUE(capped.drift_credit);
  MatchScratch scratch;
  const auto pairs = random_pairs(120);
  std::size_t together = 0;  // pairs on the path of capped_transports: both dense, one level count
  for (std::uint32_t bins : {1u, 8u, 9u, 13u, max_area_bins}) {
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      const Mrg r = with_bins(pairs[p].first, bins, p, p + 3, 0.0);
      const Mrg s = with_bins(pairs[p].second, bins, p, p + 5, 0.5);
      const PreparedMrg pr(r), ps(s);
      const RangeSums sr = range_sums(pr), ss = range_sums(ps);
      const CompactRangeSums compact(ss);
      together +=
          compact.dense() && sr.size() == (std::size_t{2} << sr.back().level) - 1 && sr.back().level == ss.back().level;
      for (double reach : {1.0 / 64, 0.2, 1.0}) {
        capped.drift_reach = reach;
        const double bound = similarity_upper_bound(sr, compact, capped);
        ASSERT_EQ(QueryBound(sr, capped)(compact), bound) << bins << " bins, pair " << p << ", reach " << reach;
        ASSERT_GE(bound + 1e-12, similarity(pr, ps, capped, scratch)) << bins << " bins, pair " << p;
      }
    }
  }
  EXPECT_GT(together, 5 * pairs.size() / 4);
}

TEST(SearchBound, AtLeastSimOnGeneratedPairs) {
  const std::vector<MatchOptions> variants = option_variants();
  MatchScratch scratch;
  std::vector<Mrg> mrgs;
  for (std::uint64_t i = 0; i < 60; ++i) mrgs.push_back(synthetic_mrg(i));
  for (std::size_t i = 0; i < mrgs.size(); ++i)
    for (std::size_t j = i + 1; j < mrgs.size(); j += 3)
      expect_bounded(mrgs[i], mrgs[j], variants, scratch, "s" + std::to_string(i) + " vs s" + std::to_string(j));
}

// The compact sums' edge counts (format version 2): read back as written,
// above 254 stored as unknown (never as a count), a count where the level has
// no next range refused; version 1 bytes read without counts; a later
// version refused saying so.
TEST(SearchBound, CompactSumsStoreTheEdgeCountsAndReadVersionOne) {
  const PreparedMrg p(synthetic_mrg(3));
  RangeSums sums = range_sums(p);
  ASSERT_GT(sums.size(), 3u);
  sums[1].up_edges = 300;
  sums[2].up_edges = RangeSum::unknown_edges;
  const CompactRangeSums compact(sums);
  const std::vector<std::byte> bytes = compact.bytes();
  const CompactRangeSums read = CompactRangeSums::from_bytes(bytes, "v2");
  ASSERT_NE(read.edge_counts(), nullptr);
  std::size_t counted = 0;
  for (std::size_t c = 0; c < sums.size(); ++c) {
    const std::uint8_t expected = c == 1 || c == 2 ? CompactRangeSums::unknown_count : sums[c].up_edges;
    EXPECT_EQ(read.edge_count(c), expected) << "cell " << c;
    EXPECT_EQ(compact.edge_count(c), expected) << "cell " << c;
    counted += expected > 0 && expected != CompactRangeSums::unknown_count;
  }
  EXPECT_GT(counted, 3u);
  EXPECT_EQ(read.bytes(), bytes);
  const CompactRangeSums old = CompactRangeSums::from_bytes(version1_bytes(compact), "v1");
  EXPECT_EQ(old.edge_counts(), nullptr);
  EXPECT_EQ(old.edge_count(0), CompactRangeSums::unknown_count);
  EXPECT_EQ(old.cell_count(), compact.cell_count());
  EXPECT_EQ(old.a(5), compact.a(5));
  // Version 1 bytes are not read as version 2, nor the reverse.
  std::vector<std::byte> wrong = version1_bytes(compact);
  wrong[0] = std::byte{2};
  EXPECT_THROW(CompactRangeSums::from_bytes(wrong, "v1 as v2"), InputError);
  wrong = bytes;
  wrong[0] = std::byte{1};
  EXPECT_THROW(CompactRangeSums::from_bytes(wrong, "v2 as v1"), InputError);
  wrong = bytes;
  wrong[0] = std::byte{3};
  try {
    (void)CompactRangeSums::from_bytes(wrong, "v3");
    ADD_FAILURE() << "version 3 was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("version 3 is not supported"), std::string::npos) << e.what();
  }
  // Cell 0 (level 0, one range) has no next range: a count there is refused.
  wrong = bytes;
  wrong[wrong.size() - compact.cell_count()] = std::byte{1};
  EXPECT_THROW(CompactRangeSums::from_bytes(wrong, "count at level 0"), InputError);
  wrong[wrong.size() - compact.cell_count()] = std::byte{CompactRangeSums::unknown_count};
  EXPECT_NO_THROW(CompactRangeSums::from_bytes(wrong, "unknown at level 0"));
}

// The running bound of match/running_bound.h (similarity_bounded): never
// below the final SIM at any step, never stops a match whose SIM reaches the
// threshold, and returns SIM bit for bit when it does not stop. Counts the
// stops with a threshold above SIM into `stops`.
void expect_running_bound(const Mrg& r, const Mrg& s, const std::vector<MatchOptions>& variants, MatchScratch& scratch,
                          const std::string& label, std::size_t& stops) {
  const PreparedMrg pr(r), ps(s);
  for (std::size_t v = 0; v < variants.size(); ++v) {
    const MatchOptions& o = variants[v];
    const double sim = similarity(pr, ps, o, scratch);
    bool stopped = true;
    double lowest = 0;
    const double tracked =
        similarity_bounded(pr, ps, o, scratch, -std::numeric_limits<double>::infinity(), &stopped, &lowest);
    ASSERT_EQ(tracked, sim) << label << ", options variant " << v;
    ASSERT_FALSE(stopped);
    if (o.unpack_removed) {
      ASSERT_EQ(lowest, std::numeric_limits<double>::infinity());  // no running bound with it
      continue;
    }
    ASSERT_GE(lowest + 1e-12, sim) << label << ", options variant " << v;
    // A threshold at SIM (less the rounding allowance) never stops the match.
    ASSERT_EQ(similarity_bounded(pr, ps, o, scratch, sim - 1e-12, &stopped), sim) << label << ", variant " << v;
    ASSERT_FALSE(stopped) << label << ", options variant " << v;
    // Above SIM it may stop, with a value in [SIM, threshold).
    for (double above : {1e-3, 0.05, 0.3}) {
      const double value = similarity_bounded(pr, ps, o, scratch, sim + above, &stopped);
      if (stopped) {
        ++stops;
        ASSERT_LT(value, sim + above) << label << ", options variant " << v;
        ASSERT_GE(value + 1e-12, sim) << label << ", options variant " << v;
      } else {
        ASSERT_EQ(value, sim) << label << ", options variant " << v;
      }
    }
  }
}

TEST(RunningBound, NeverBelowSimOnRandomPairs) {
  const std::vector<MatchOptions> variants = option_variants();
  MatchScratch scratch;
  const auto pairs = random_pairs(1200);
  std::size_t stops = 0;
  for (std::size_t p = 0; p < pairs.size(); ++p)
    expect_running_bound(pairs[p].first, pairs[p].second, variants, scratch, "random pair " + std::to_string(p), stops);
  EXPECT_GT(stops, 1000u);  // it does stop matches
}

TEST(RunningBound, NeverBelowSimOnRandomPairsWithAreaBins) {
  const std::vector<MatchOptions> variants = option_variants();
  MatchScratch scratch;
  const auto pairs = random_pairs(600);
  std::size_t stops = 0;
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const std::uint32_t bins = 2 + static_cast<std::uint32_t>(p % 6);
    const Mrg r = with_bins(pairs[p].first, bins, p, p + 7, 0.0);
    const Mrg s = with_bins(pairs[p].second, bins, p, p + 9, p % 3 == 0 ? 1.0 : 0.3);
    expect_running_bound(r, s, variants, scratch, "random pair with bins " + std::to_string(p), stops);
  }
  EXPECT_GT(stops, 500u);
}

TEST(RunningBound, NeverBelowSimOnGeneratedPairs) {
  const std::vector<MatchOptions> variants = option_variants();
  MatchScratch scratch;
  std::vector<Mrg> mrgs;
  for (std::uint64_t i = 0; i < 60; ++i) mrgs.push_back(synthetic_mrg(i));
  std::size_t stops = 0;
  for (std::size_t i = 0; i < mrgs.size(); ++i)
    for (std::size_t j = i + 1; j < mrgs.size(); j += 3)
      expect_running_bound(mrgs[i], mrgs[j], variants, scratch, "s" + std::to_string(i) + " vs s" + std::to_string(j),
                           stops);
  EXPECT_GT(stops, 100u);
}

// Per (level, range) cell of `g`'s nodes: count and a, l, bins summed in node
// order from 0.0, as RunningBound::reset added them node by node.
struct CellSums {
  std::vector<std::uint32_t> keys, counts;
  std::vector<double> sums;
};

CellSums cell_sums_from_nodes(const PreparedMrg& g) {
  const std::uint32_t cells = (1u << g.rnum()) - 1, stride = 2 + g.bin_count();
  std::vector<std::uint32_t> count(cells, 0);
  std::vector<double> sum(std::size_t{cells} * stride, 0.0);
  for (std::uint32_t i = 0; i < g.node_count(); ++i) {
    const std::uint32_t key = (1u << g.level(i)) - 1 + g.range(i);
    double* s = sum.data() + std::size_t{key} * stride;
    s[0] += g.attr(i).a;
    s[1] += g.attr(i).l;
    for (std::uint32_t b = 0; b < g.bin_count(); ++b) s[2 + b] += g.bins(i)[b];
    ++count[key];
  }
  CellSums out;
  for (std::uint32_t key = 0; key < cells; ++key) {
    if (count[key] == 0) continue;
    out.keys.push_back(key);
    out.counts.push_back(count[key]);
    for (std::uint32_t c = 0; c < stride; ++c) out.sums.push_back(sum[std::size_t{key} * stride + c]);
  }
  return out;
}

void expect_cell_sums(const PreparedMrg& g, const CellSums& want, const std::string& label) {
  ASSERT_EQ(std::vector<std::uint32_t>(g.cell_keys().begin(), g.cell_keys().end()), want.keys) << label;
  ASSERT_EQ(std::vector<std::uint32_t>(g.cell_counts().begin(), g.cell_counts().end()), want.counts) << label;
  ASSERT_EQ(g.cell_sums().size(), want.sums.size()) << label;
  for (std::size_t k = 0; k < want.sums.size(); ++k)
    ASSERT_EQ(std::bit_cast<std::uint64_t>(g.cell_sums()[k]), std::bit_cast<std::uint64_t>(want.sums[k]))
        << label << ", value " << k;
}

// `pairs[p]` with area bins for two of every three p (2-7 of them).
std::pair<Mrg, Mrg> maybe_with_bins(const std::pair<Mrg, Mrg>& pair, std::size_t p) {
  if (p % 3 == 0) return pair;
  const std::uint32_t bins = 2 + static_cast<std::uint32_t>(p % 6);
  return {with_bins(pair.first, bins, p, p + 7, 0.0), with_bins(pair.second, bins, p, p + 9, 0.5)};
}

// The pools' sums that the views keep (and RunningBound::reset copies) are
// the node-by-node sums bit for bit, for views built from an Mrg, unpacked
// from packed bytes, and reused from MRG to MRG.
TEST(RunningBound, PoolSumsKeptByTheViewAreTheNodeSums) {
  const auto pairs = random_pairs(300);
  PreparedMrg buffer;
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const auto [r, s] = maybe_with_bins(pairs[p], p);
    for (const Mrg* m : {&r, &s}) {
      const PreparedMrg direct(*m);
      const CellSums want = cell_sums_from_nodes(direct);
      expect_cell_sums(direct, want, "pair " + std::to_string(p));
      PackedMrg::pack(*m).prepare(buffer);
      expect_cell_sums(buffer, want, "unpacked, pair " + std::to_string(p));
    }
  }
}

// Views unpacked from bytes into a reused buffer, matched with a scratch used
// for MRGs of other sizes in between, stop where the views built from the
// MRGs with a fresh scratch stop, with the same value and lowest running
// bound bit for bit (the search's path against the plain one).
TEST(RunningBound, UnpackedViewsAndReusedScratchStopAsFreshOnes) {
  const std::vector<MatchOptions> variants = option_variants();
  const auto pairs = random_pairs(200);
  MatchScratch reused;
  PreparedMrg buffer_r, buffer_s;
  std::size_t stops = 0;
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const auto [r, s] = maybe_with_bins(pairs[p], p);
    const PreparedMrg pr(r), ps(s);
    PackedMrg::pack(r).prepare(buffer_r);
    PackedMrg::pack(s).prepare(buffer_s);
    for (std::size_t v = 0; v < variants.size(); ++v) {
      MatchScratch fresh;
      const double sim = similarity(pr, ps, variants[v], fresh);
      for (double above : {-1e-12, 1e-3, 0.05, 0.3}) {
        bool stopped_fresh = false, stopped_reused = false;
        double lowest_fresh = 0, lowest_reused = 0;
        MatchScratch once;
        const double want = similarity_bounded(pr, ps, variants[v], once, sim + above, &stopped_fresh, &lowest_fresh);
        const double got =
            similarity_bounded(buffer_r, buffer_s, variants[v], reused, sim + above, &stopped_reused, &lowest_reused);
        const std::string label = "pair " + std::to_string(p) + ", variant " + std::to_string(v);
        ASSERT_EQ(std::bit_cast<std::uint64_t>(got), std::bit_cast<std::uint64_t>(want)) << label;
        ASSERT_EQ(std::bit_cast<std::uint64_t>(lowest_reused), std::bit_cast<std::uint64_t>(lowest_fresh)) << label;
        ASSERT_EQ(stopped_reused, stopped_fresh) << label;
        stops += stopped_fresh;
      }
    }
  }
  EXPECT_GT(stops, 500u);  // the stopping path is exercised
}

// Repeated R-edges (same-level and cross-level) give the same view as the
// MRG without the repeats: rows in increasing id without repeats, the same
// slots, up and down lists.
TEST(Prepared, RepeatedREdgesGiveTheSameView) {
  const auto pairs = random_pairs(100);
  std::size_t repeated = 0;
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const Mrg& m = pairs[p].second;
    Mrg twice = m;
    for (std::size_t k = 0; k < m.edges.size(); k += 2) twice.edges.push_back(m.edges[k]);
    for (std::size_t k = 0; k < m.cross_edges.size(); k += 3) twice.cross_edges.push_back(m.cross_edges[k]);
    repeated += twice.edges.size() + twice.cross_edges.size() - m.edges.size() - m.cross_edges.size();
    const PreparedMrg want(m), got(twice);
    ASSERT_EQ(PreparedMrg::compare(want, got), 0) << p;
    for (std::uint32_t i = 0; i < want.node_count(); ++i) {
      const auto same = [](auto x, auto y) { return std::equal(x.begin(), x.end(), y.begin(), y.end()); };
      ASSERT_TRUE(same(want.adj(i), got.adj(i))) << p << ", node " << i;
      ASSERT_TRUE(same(want.adj_slots(i), got.adj_slots(i))) << p << ", node " << i;
      ASSERT_TRUE(same(want.up(i), got.up(i))) << p << ", node " << i;
      ASSERT_TRUE(same(want.down(i), got.down(i))) << p << ", node " << i;
      ASSERT_TRUE(std::is_sorted(got.adj(i).begin(), got.adj(i).end())) << p << ", node " << i;
      ASSERT_EQ(std::adjacent_find(got.adj(i).begin(), got.adj(i).end()), got.adj(i).end()) << p << ", node " << i;
    }
  }
  EXPECT_GT(repeated, 100u);
}

}  // namespace
}  // namespace topomatch
