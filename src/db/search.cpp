#include "db/search.h"

#include <fmt/format.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <limits>
#include <mutex>
#include <numeric>

#include "common/error.h"
#include "match/comparable.h"

namespace topomatch {
namespace {

constexpr double k_bound_slack = 1e-9;
constexpr double k_no_threshold = -std::numeric_limits<double>::infinity();

void require_descriptor(const Entry& e, Descriptor d) {
  if (d == Descriptor::mrg ? !e.has_mrg : e.d2.empty())
    throw InputError(fmt::format("model '{}' ({}) has no {} descriptor; index it with --descriptor {} or both", e.name,
                                 e.path, descriptor_name(d), descriptor_name(d)));
}

// Candidates by (bound desc, index asc), taken lazily from a heap: a search
// that stops after a few hundred candidates does not sort a million.
class BoundOrder {
public:
  explicit BoundOrder(std::span<const double> bounds) : bounds_(bounds), heap_(bounds.size()) {
    std::iota(heap_.begin(), heap_.end(), std::size_t(0));
    std::make_heap(heap_.begin(), heap_.end(), after_);
  }
  bool empty() const { return heap_.empty(); }
  double next_bound() const { return bounds_[heap_.front()]; }
  std::size_t pop() {
    std::pop_heap(heap_.begin(), heap_.end(), after_);
    const std::size_t i = heap_.back();
    heap_.pop_back();
    return i;
  }

private:
  struct After {
    std::span<const double> b;
    bool operator()(std::size_t x, std::size_t y) const { return b[x] != b[y] ? b[x] < b[y] : x > y; }
  };
  std::span<const double> bounds_;
  std::vector<std::size_t> heap_;
  After after_{bounds_};
};

}  // namespace

SearchResult top_k(std::span<const std::string* const> names, std::span<const double> upper_bounds,
                   const std::function<double(std::size_t)>& similarity, std::size_t k, std::size_t batch,
                   const std::function<void(std::span<const std::size_t>)>& before_round, std::size_t max_comparisons) {
  return top_k(
      names, upper_bounds, [&](std::size_t i, double) { return similarity(i); }, k, batch, before_round,
      max_comparisons);
}

SearchResult top_k(std::span<const std::string* const> names, std::span<const double> upper_bounds,
                   const ThresholdSimilarity& similarity, std::size_t k, std::size_t batch,
                   const std::function<void(std::span<const std::size_t>)>& before_round, std::size_t max_comparisons) {
  const std::size_t n = names.size();
  auto better = [&](const SearchHit& x, const SearchHit& y) {
    if (x.similarity != y.similarity) return x.similarity > y.similarity;
    if (*names[x.entry] != *names[y.entry]) return *names[x.entry] < *names[y.entry];
    return x.entry < y.entry;
  };
  SearchResult result;
  k = std::min(k, n);
  if (k == 0) {
    result.saved = n;
    return result;
  }
  std::vector<SearchHit> scored;
  if (upper_bounds.empty()) {
    std::vector<std::size_t> all(n);
    std::iota(all.begin(), all.end(), std::size_t(0));
    if (before_round) before_round(all);
    scored.resize(n);
    tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) { scored[i] = {i, similarity(i, k_no_threshold)}; });
    result.comparisons = n;
  } else {
    BoundOrder order(upper_bounds);
    batch = std::max<std::size_t>(batch, 1);
    std::vector<SearchHit> best;  // the current top k, sorted
    std::vector<std::size_t> round;
    while (!order.empty()) {
      if (best.size() == k && order.next_bound() + k_bound_slack < best.back().similarity) break;
      if (max_comparisons > 0 && result.comparisons >= max_comparisons) {
        result.exact = false;
        break;
      }
      round.clear();
      while (round.size() < batch && !order.empty()) round.push_back(order.pop());
      if (before_round) before_round(round);
      // A candidate below the k-th found by more than the allowance cannot
      // enter the top k: its comparison may stop as soon as that is proved.
      const double threshold = best.size() == k ? best.back().similarity - k_bound_slack : k_no_threshold;
      const std::size_t first = best.size();
      best.resize(first + round.size());
      tbb::parallel_for(std::size_t(0), round.size(), [&](std::size_t t) {
        best[first + t] = {round[t], similarity(round[t], threshold)};
      });
      result.comparisons += round.size();
      std::sort(best.begin(), best.end(), better);
      if (best.size() > k) best.resize(k);
    }
    scored = std::move(best);
  }
  std::partial_sort(scored.begin(), scored.begin() + std::ptrdiff_t(k), scored.end(), better);
  scored.resize(k);
  result.hits = std::move(scored);
  result.saved = n - result.comparisons;
  return result;
}

std::size_t Entry::memory() const {
  auto heap = [](const std::string& s) { return s.size() > 15 ? s.capacity() + 1 : 0; };
  return sizeof(Entry) + heap(name) + heap(path) + mrg.memory() + sums.memory() + d2.capacity() * sizeof(double);
}

Entry make_entry(std::string name, std::string path, const Mrg& mrg) {
  Entry e;
  e.mrg = PackedMrg::pack(mrg, name);
  e.sums = CompactRangeSums(range_sums(PreparedMrg(mrg, name)));
  e.has_mrg = true;
  e.name = std::move(name);
  e.path = std::move(path);
  return e;
}

namespace {

std::vector<const std::string*> names_of(std::span<const Entry> entries, Descriptor descriptor) {
  std::vector<const std::string*> names;
  names.reserve(entries.size());
  for (const Entry& e : entries) {
    require_descriptor(e, descriptor);
    names.push_back(&e.name);
  }
  return names;
}

void require_query_rnum(const Query& query, std::span<const Entry> entries) {
  if (!query.mrg) throw InputError("the query has no MRG descriptor");
  const std::uint32_t rnum = query.mrg->rnum();
  for (const Entry& e : entries) {
    // An entry whose MRG is not loaded yet is checked when it is fetched.
    const std::uint32_t entry_rnum = e.mrg.rnum();
    if (entry_rnum != 0) require_same_rnum(rnum, entry_rnum, fmt::format("the query and model '{}'", e.name));
  }
}

// One parallel pass over the entries of an MRG search: their names, their
// bounds (with options.prune) and the checks of names_of, require_query_rnum
// and (with `loaded`) of every MRG being loaded. A failed check is thrown by
// those functions' serial scans, so the error names the first bad entry.
void mrg_pass(const Query& query, std::span<const Entry> entries, const SearchOptions& options, bool loaded,
              std::vector<const std::string*>& names, std::vector<double>& bounds) {
  if (!query.mrg) {
    names_of(entries, Descriptor::mrg);
    require_query_rnum(query, entries);
  }
  const std::uint32_t rnum = query.mrg->rnum();
  names.resize(entries.size());
  bounds.resize(options.prune ? entries.size() : 0);
  const QueryBound bound(query.sums, options.match);
  std::atomic<bool> bad{false};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, entries.size(), 256),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      bool ok = true;
                      for (std::size_t i = r.begin(); i != r.end(); ++i) {
                        const Entry& e = entries[i];
                        names[i] = &e.name;
                        const std::uint32_t entry_rnum = e.mrg.rnum();  // 0: not loaded
                        ok = ok && e.has_mrg && (entry_rnum == rnum || entry_rnum == 0) && (!loaded || entry_rnum != 0);
                        if (options.prune) bounds[i] = bound(e.sums);
                      }
                      if (!ok) bad = true;
                    });
  if (!bad) return;
  names_of(entries, Descriptor::mrg);
  require_query_rnum(query, entries);
  for (const Entry& e : entries)
    if (e.mrg.empty()) throw InputError(fmt::format("model '{}' ({}): its MRG is not loaded", e.name, e.path));
}

// One thread's buffers for comparisons: the matcher's and the unpacked candidate's.
struct CompareScratch {
  MatchScratch match;
  PreparedMrg entry;
};

// SIM of the query with a packed MRG, unpacked here into the thread's
// buffer, or a value below `threshold` once SIM is proved below it (counted
// in `stopped`).
double packed_similarity(const Query& query, const PackedMrg& packed, const Entry& e, const MatchOptions& options,
                         CompareScratch& scratch, double threshold, std::atomic<std::size_t>& stopped) {
  if (query.mrg->rnum() != packed.rnum())
    require_same_rnum(query.mrg->rnum(), packed.rnum(), fmt::format("the query and model '{}'", e.name));
  static const std::string unnamed;
  try {
    packed.prepare(scratch.entry, unnamed);
  } catch (const InputError& error) {
    // Every message is "what: reason": the entry is named only when one is
    // thrown, not formatted for each candidate.
    throw InputError(fmt::format("model '{}' ({}){}", e.name, e.path, error.what()));
  }
  bool stop = false;
  const double v = similarity_bounded(*query.mrg, scratch.entry, options, scratch.match, threshold, &stop);
  if (stop) stopped.fetch_add(1, std::memory_order_relaxed);
  return v;
}

}  // namespace

SearchResult search(const Query& query, std::span<const Entry> entries, Descriptor descriptor,
                    const SearchOptions& options) {
  if (descriptor == Descriptor::d2) {
    const std::vector<const std::string*> names = names_of(entries, descriptor);
    if (query.d2.empty()) throw InputError("the query has no D2 descriptor");
    return top_k(
        names, {}, [&](std::size_t i) { return d2_similarity(query.d2, entries[i].d2); }, options.k, options.batch);
  }
  std::vector<const std::string*> names;
  std::vector<double> bounds;
  mrg_pass(query, entries, options, true, names, bounds);
  tbb::enumerable_thread_specific<CompareScratch> scratch;
  std::atomic<std::size_t> stopped{0};
  auto sim = [&](std::size_t i, double threshold) {
    return packed_similarity(query, entries[i].mrg, entries[i], options.match, scratch.local(), threshold, stopped);
  };
  SearchResult result =
      top_k(names, bounds, ThresholdSimilarity(sim), options.k, options.batch, {}, options.max_comparisons);
  result.stopped = stopped.load();
  return result;
}

SearchResult search_fetching(const Query& query, std::span<const Entry> entries, const MrgFetch& fetch,
                             const SearchOptions& options) {
  std::vector<const std::string*> names;
  std::vector<double> bounds;
  mrg_pass(query, entries, options, false, names, bounds);
  std::vector<PackedMrg> fetched(entries.size());
  auto before_round = [&](std::span<const std::size_t> round) {
    for (std::size_t i : round)
      if (entries[i].mrg.empty()) fetched[i] = fetch(i);
  };
  tbb::enumerable_thread_specific<CompareScratch> scratch;
  std::atomic<std::size_t> stopped{0};
  auto sim = [&](std::size_t i, double threshold) {
    const PackedMrg& packed = entries[i].mrg.empty() ? fetched[i] : entries[i].mrg;
    const double s = packed_similarity(query, packed, entries[i], options.match, scratch.local(), threshold, stopped);
    if (&packed == &fetched[i]) fetched[i] = PackedMrg();  // compared once: let it go
    return s;
  };
  SearchResult result =
      top_k(names, bounds, ThresholdSimilarity(sim), options.k, options.batch, before_round, options.max_comparisons);
  result.stopped = stopped.load();
  return result;
}

namespace {

// Every unordered pair (i, j >= i) once, in parallel, mirrored.
SimilarityMatrix all_pairs(std::vector<std::string> names, const std::function<double(std::size_t, std::size_t)>& sim,
                           const std::function<void(std::size_t, std::size_t)>& progress) {
  const std::size_t n = names.size();
  SimilarityMatrix m;
  m.names = std::move(names);
  m.values.assign(n * n, 0.0);
  std::size_t done = 0;  // guarded by progress_mutex
  std::mutex progress_mutex;
  // Row i computes j >= i; rows are uneven, so let TBB split finely.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1), [&](const tbb::blocked_range<std::size_t>& rows) {
    for (std::size_t i = rows.begin(); i != rows.end(); ++i) {
      for (std::size_t j = i; j < n; ++j) {
        const double s = sim(i, j);
        m.at(i, j) = s;
        m.at(j, i) = s;
      }
      if (progress) {
        std::lock_guard lock(progress_mutex);
        progress(++done, n);
      }
    }
  });
  return m;
}

}  // namespace

SimilarityMatrix similarity_matrix(std::span<const Entry> entries, Descriptor descriptor, const MatchOptions& options,
                                   const std::function<void(std::size_t, std::size_t)>& progress) {
  for (const Entry& e : entries) {
    require_descriptor(e, descriptor);
    if (descriptor == Descriptor::mrg)
      require_same_rnum(entries[0].mrg.rnum(), e.mrg.rnum(),
                        fmt::format("models '{}' and '{}'", entries[0].name, e.name));
  }
  std::vector<std::string> names;
  for (const Entry& e : entries) names.push_back(e.name);
  std::vector<PreparedMrg> prepared;
  if (descriptor == Descriptor::mrg) {
    std::vector<std::optional<PreparedMrg>> unpacked(entries.size());
    tbb::parallel_for(std::size_t(0), entries.size(), [&](std::size_t i) {
      unpacked[i].emplace(entries[i].mrg.prepare(fmt::format("model '{}' ({})", entries[i].name, entries[i].path)));
    });
    prepared.reserve(entries.size());
    for (auto& p : unpacked) prepared.push_back(std::move(*p));
    return similarity_matrix(prepared, std::move(names), options, progress);
  }
  return all_pairs(
      std::move(names), [&](std::size_t i, std::size_t j) { return d2_similarity(entries[i].d2, entries[j].d2); },
      progress);
}

SimilarityMatrix similarity_matrix(std::span<const PreparedMrg> mrgs, std::vector<std::string> names,
                                   const MatchOptions& options,
                                   const std::function<void(std::size_t, std::size_t)>& progress) {
  if (names.size() != mrgs.size())
    throw InputError(fmt::format("similarity_matrix: {} names for {} MRGs", names.size(), mrgs.size()));
  tbb::enumerable_thread_specific<MatchScratch> scratch;
  return all_pairs(
      std::move(names),
      [&](std::size_t i, std::size_t j) { return similarity(mrgs[i], mrgs[j], options, scratch.local()); }, progress);
}

}  // namespace topomatch
