// What the bound saves on real shapes, and that it is a bound: every model of
// a database as a query against all the others (k = 10), comparisons with
// the range-sum bound without area bins (areas only) and with them (the
// bound of match/bound.h), SIM <= bound on every pair, and pruned top-k ==
// exhaustive top-k. Matching options: the database's preset, given as
// --preset (default topomatch).
//
//   bench_prune DATABASE [--preset paper|topomatch] [-k 10] [--drift-wide-from L]

#include <fmt/format.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <atomic>

#include <cstdio>
#include <cstring>
#include <string>

#include "common/timer.h"
#include "db/database.h"
#include "db/preset.h"
#include "db/search.h"

using namespace topomatch;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_prune DATABASE [--preset NAME] [-k K]\n");
    return 2;
  }
  std::string preset = std::string(default_preset);
  std::size_t k = 10;
  long wide_from = -1;  // the preset's
  for (int i = 2; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--preset")) preset = argv[i + 1];
    if (!std::strcmp(argv[i], "-k")) k = std::stoul(argv[i + 1]);
    if (!std::strcmp(argv[i], "--drift-wide-from")) wide_from = std::stol(argv[i + 1]);
  }
  MatchOptions options = preset_configuration(preset).match;
  if (wide_from >= 0) options.drift_wide_from = static_cast<std::uint32_t>(wide_from);
  const Database db = Database::open(argv[1]);
  const std::vector<Entry> entries = db.load_entries(Descriptor::mrg);
  const std::size_t n = entries.size();
  std::vector<PreparedMrg> prepared;
  std::vector<RangeSums> sums;
  for (const Entry& e : entries) {
    prepared.push_back(e.mrg.prepare());
    sums.push_back(range_sums(prepared.back()));
  }
  // All pairs once (SIM is symmetric bit for bit).
  std::vector<double> sim(n * n);
  Stopwatch watch;
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
    MatchScratch scratch;
    for (std::size_t j = i; j < n; ++j)
      sim[i * n + j] = sim[j * n + i] = similarity(prepared[i], prepared[j], options, scratch);
  });
  const double matrix_ms = watch.lap();
  MatchOptions areas_only = options;
  areas_only.bin_weight = 0;
  std::size_t violations = 0, mismatches = 0, old_comparisons = 0, new_comparisons = 0, stopped = 0;
  double to_end_ms = 0, stopping_ms = 0;
  double old_gap = 0, new_gap = 0;
  for (std::size_t q = 0; q < n; ++q) {
    std::vector<const std::string*> names;
    std::vector<double> old_bounds, new_bounds;
    std::vector<std::size_t> ids;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == q) continue;
      ids.push_back(j);
      names.push_back(&entries[j].name);
      old_bounds.push_back(similarity_upper_bound(sums[q], entries[j].sums, areas_only));
      new_bounds.push_back(similarity_upper_bound(sums[q], entries[j].sums, options));
      const double s = sim[q * n + j];
      if (new_bounds.back() + 1e-9 < s || old_bounds.back() + 1e-9 < s) ++violations;
      old_gap += old_bounds.back() - s;
      new_gap += new_bounds.back() - s;
    }
    auto similarity_of = [&](std::size_t t) { return sim[q * n + ids[t]]; };
    const SearchResult full = top_k(names, {}, similarity_of, k, 16);
    const SearchResult with_old = top_k(names, old_bounds, similarity_of, k, 16);
    const SearchResult with_new = top_k(names, new_bounds, similarity_of, k, 16);
    for (std::size_t t = 0; t < full.hits.size(); ++t)
      if (full.hits[t].entry != with_new.hits[t].entry || full.hits[t].entry != with_old.hits[t].entry) ++mismatches;
    old_comparisons += with_old.comparisons;
    new_comparisons += with_new.comparisons;
    // The same search matching for real, each comparison run to the end or
    // stopped by the running bound (similarity_bounded) below the k-th found.
    tbb::enumerable_thread_specific<MatchScratch> scratches;
    Stopwatch timed;
    const SearchResult to_end = top_k(
        names, new_bounds,
        [&](std::size_t t) { return similarity(prepared[q], prepared[ids[t]], options, scratches.local()); }, k, 16);
    to_end_ms += timed.lap();
    std::atomic<std::size_t> stops{0};
    const SearchResult stopping = top_k(names, new_bounds, ThresholdSimilarity([&](std::size_t t, double threshold) {
                                          bool stop = false;
                                          const double v = similarity_bounded(prepared[q], prepared[ids[t]], options,
                                                                              scratches.local(), threshold, &stop);
                                          if (stop) ++stops;
                                          return v;
                                        }),
                                        k, 16);
    stopping_ms += timed.lap();
    stopped += stops.load();
    for (std::size_t t = 0; t < full.hits.size(); ++t)
      if (to_end.hits[t].entry != full.hits[t].entry || stopping.hits[t].entry != full.hits[t].entry ||
          stopping.hits[t].similarity != to_end.hits[t].similarity || stopping.comparisons != with_new.comparisons)
        ++mismatches;
  }
  const double queries = double(n), others = double(n - 1);
  double held = 0, packed = 0;
  for (const Entry& e : entries) {
    held += double(e.memory());
    packed += double(e.mrg.memory());
  }
  std::printf("%s", fmt::format("resident entry: {:.0f} B mean ({:.0f} packed MRG), {:.0f} R-nodes mean\n",
                                held / queries, packed / queries,
                                [&] {
                                  double nodes = 0;
                                  for (const PreparedMrg& p : prepared) nodes += p.node_count();
                                  return nodes / queries;
                                }())
                        .c_str());
  std::printf("%s", fmt::format("database {}: {} models, preset {}, k {}; all pairs in {:.0f} ms\n", argv[1], n, preset,
                                k, matrix_ms)
                        .c_str());
  std::printf("%s",
              fmt::format("bound without bins: {:.1f} of {} compared per query ({:.1f} % saved), mean bound - SIM "
                          "{:.4f}\n",
                          old_comparisons / queries, n - 1, 100 * (1 - old_comparisons / queries / others),
                          old_gap / (queries * others))
                  .c_str());
  std::printf("%s",
              fmt::format("bound with bins:    {:.1f} of {} compared per query ({:.1f} % saved), mean bound - SIM "
                          "{:.4f}\n",
                          new_comparisons / queries, n - 1, 100 * (1 - new_comparisons / queries / others),
                          new_gap / (queries * others))
                  .c_str());
  std::printf("%s", fmt::format("searches matching for real (2 threads): {:.1f} ms per query with every comparison "
                                "run to the end, {:.1f} ms with {:.1f} of the {:.1f} stopped by the running bound\n",
                                to_end_ms / queries, stopping_ms / queries, double(stopped) / queries,
                                new_comparisons / queries)
                        .c_str());
  std::printf(
      "%s",
      fmt::format("pairs with bound < SIM: {}; top-k different from exhaustive: {}\n", violations, mismatches).c_str());
  return violations == 0 && mismatches == 0 ? 0 : 1;
}
