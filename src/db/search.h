#pragma once
// Exact top-k search over a collection of descriptors, pruned by the upper
// bound on SIM of match/bound.h (docs/retrieval.md), and the all-pairs
// similarity matrix.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "db/matrix.h"
#include "descriptors/d2.h"
#include "descriptors/descriptor.h"
#include "match/bound.h"
#include "match/match.h"
#include "match/packed.h"
#include "match/prepared.h"
#include "reeb/mrg.h"

namespace topomatch {

/// One searchable model, compact enough to keep a million resident: the MRG
/// packed (match/packed.h, unpacked only when the bound keeps the entry) and
/// its range sums rounded up to 16 bits (match/bound.h).
struct Entry {
  std::string name;
  std::string path;
  PackedMrg mrg;          ///< empty if the MRG descriptor was not built, or not loaded (see search_fetching)
  CompactRangeSums sums;  ///< of the MRG, when it was built
  D2Histogram d2;         ///< empty if the D2 descriptor was not built
  bool has_mrg = false;   ///< the MRG descriptor was built (sums are set; mrg may be fetched later)

  /// Heap and inline bytes held.
  std::size_t memory() const;
};

/// The entry of a model with this MRG (checked as PreparedMrg checks it;
/// throws InputError naming `name`).
Entry make_entry(std::string name, std::string path, const Mrg& mrg);

/// Returns entry i's packed MRG when the entries hold only their sums.
using MrgFetch = std::function<PackedMrg(std::size_t)>;

/// A query: the descriptor in use must be present.
struct Query {
  std::optional<PreparedMrg> mrg;
  RangeSums sums;
  D2Histogram d2;
};

struct SearchOptions {
  std::size_t k = 10;
  /// Skip comparisons that the upper bound shows cannot enter the top k
  /// (MRG only; D2 comparisons are cheap and always exhaustive).
  bool prune = true;
  /// Candidates compared per parallel round while pruning. Fixed, not tied to
  /// the thread count, so that `comparisons` does not depend on it either.
  std::size_t batch = 16;
  /// Approximate search when > 0 (MRG with prune only): compare at most this
  /// many candidates, the highest bounds first (rounded up to whole batches),
  /// and return the best found; SearchResult::exact says whether the bound
  /// proved them the exact top k anyway. 0: exact (the default).
  std::size_t max_comparisons = 0;
  MatchOptions match;
};

struct SearchHit {
  std::size_t entry = 0;  ///< index into the entries searched
  double similarity = 0;
};

struct SearchResult {
  /// min(k, entries) hits ordered by (similarity desc, name asc, entry asc):
  /// exactly the first k of the exhaustive ranking.
  std::vector<SearchHit> hits;
  std::size_t comparisons = 0;  ///< similarities computed
  std::size_t saved = 0;        ///< entries - comparisons
  /// Of the comparisons, those stopped once the running bound of
  /// match/running_bound.h proved SIM below the k-th similarity found.
  std::size_t stopped = 0;
  /// The hits are the exhaustive ranking's first k (always, unless
  /// SearchOptions::max_comparisons stopped the search early).
  bool exact = true;
};

/// The generic exact top-k: `similarity(i)` must be thread-safe. With
/// `upper_bounds` (one per entry, each >= similarity(i)) candidates are
/// compared in decreasing bound order (ties by entry index), `batch` at a
/// time, until the next bound is below the k-th similarity found (by more
/// than 1e-9, the rounding allowance); without, every entry is compared. Hits
/// tied in similarity are ordered by name, then entry index. `before_round`
/// (if given) is called on the calling thread with the entries of each round
/// before they are compared (to fetch what they need). With bounds and
/// `max_comparisons` > 0, stops after the round that reaches that many
/// comparisons (SearchResult::exact is then false unless the bound proved the
/// hits anyway).
SearchResult top_k(std::span<const std::string* const> names, std::span<const double> upper_bounds,
                   const std::function<double(std::size_t)>& similarity, std::size_t k, std::size_t batch,
                   const std::function<void(std::span<const std::size_t>)>& before_round = {},
                   std::size_t max_comparisons = 0);

/// `similarity(i, threshold)`: the similarity of entry i, or any value below
/// `threshold` when the similarity is below it (a comparison that stopped as
/// soon as it proved that).
using ThresholdSimilarity = std::function<double(std::size_t, double)>;

/// top_k with comparisons that may stop early: each round's are given the
/// k-th similarity found before the round minus the rounding allowance
/// (-infinity until k are found), so the hits, their similarities and
/// `comparisons` are those of the top_k above.
SearchResult top_k(std::span<const std::string* const> names, std::span<const double> upper_bounds,
                   const ThresholdSimilarity& similarity, std::size_t k, std::size_t batch,
                   const std::function<void(std::span<const std::size_t>)>& before_round = {},
                   std::size_t max_comparisons = 0);

/// Top-k of `query` among `entries` by the chosen descriptor. Throws
/// InputError if the query or an entry lacks that descriptor (naming the
/// entry), or if MRGs have different rnum.
SearchResult search(const Query& query, std::span<const Entry> entries, Descriptor descriptor,
                    const SearchOptions& options = {});

/// The same for MRGs when the entries hold only their range sums (a cold
/// search reading the database's index table): the MRGs of the entries the
/// bound keeps are fetched, a round at a time on the calling thread, by
/// `fetch` (which may read a database). The hits are search()'s.
SearchResult search_fetching(const Query& query, std::span<const Entry> entries, const MrgFetch& fetch,
                             const SearchOptions& options = {});

/// All pairs (each unordered pair computed once, in parallel; SIM and the D2
/// similarity are symmetric), diagonal included. `progress(done, total)` is
/// called with rows finished, serialised. Same throws as search.
SimilarityMatrix similarity_matrix(std::span<const Entry> entries, Descriptor descriptor,
                                   const MatchOptions& options = {},
                                   const std::function<void(std::size_t, std::size_t)>& progress = {});

/// The same for MRGs outside a database; row i is named names[i]
/// (names.size() == mrgs.size()). Throws what match() throws.
SimilarityMatrix similarity_matrix(std::span<const PreparedMrg> mrgs, std::vector<std::string> names,
                                   const MatchOptions& options = {},
                                   const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace topomatch
