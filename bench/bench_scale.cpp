// Warm search at scale: N synthetic entries (tests/fixtures/synthetic.h,
// every one a distinct MRG) held resident as the service holds them, then
// queries that are not in the collection. Prints, per N: resident bytes per
// entry (Entry::memory and the process's RSS growth), build time, search
// latency p50/p99 over the queries (k = 10, exact) and the process's CPU time
// per query, comparisons per query and a digest of every hit (entry,
// similarity bits) and comparison count, equal when two builds agree.
//
//   bench_scale [--distinct D] [--queries Q] [--preset P] [--exact-only] [N...]   (default 1000
//                               10000 100000, 40 queries, the paper preset's
//                               matching options and level count (rnum); with
//                               D, entries beyond the first D are copies of them)
//   bench_scale --db FILE N [D] [--preset P] writes a database of N synthetic
//                               models (D distinct MRGs, default N; at the rnum
//                               of preset P, default the paper's) with its search index,
//                               then times loading its entries, with and
//                               without the packed MRGs (time a cold CLI
//                               search on it with `topomatch search s7 --db FILE`)

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <unistd.h>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "bench_util.h"
#include "common/timer.h"
#include "db/database.h"
#include "db/entries.h"
#include "db/preset.h"
#include "db/search.h"
#include "fixtures/synthetic.h"
#include "reeb/mrg_io.h"

using namespace topomatch;

namespace {

double rss_bytes() {
  std::ifstream statm("/proc/self/statm");
  double size = 0, resident = 0;
  statm >> size >> resident;
  return resident * double(::sysconf(_SC_PAGESIZE));
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / double(v.size());
}

// --exact-only: skip the approximate mode's runs.
bool approximate = true;

// The synthetic MRGs' options: --preset sets their rnum to the preset's.
SyntheticMrgOptions synthetic;

void run(std::size_t n, std::size_t distinct, std::size_t queries, const MatchOptions& match) {
  const double rss_before = rss_bytes();
  Stopwatch watch;
  std::vector<Entry> entries(n);
  tbb::parallel_for(std::size_t(0), std::min(n, distinct), [&](std::size_t i) {
    const std::string name = "s" + std::to_string(i);
    entries[i] = make_entry(name, "/synthetic/" + name, synthetic_mrg(i, synthetic));
  });
  // Beyond `distinct`, copies (own bytes, own names) of the first MRGs.
  for (std::size_t i = distinct; i < n; ++i) {
    entries[i] = entries[i % distinct];
    entries[i].name = "s" + std::to_string(i);
    entries[i].path = "/synthetic/" + entries[i].name;
  }
  const double build_ms = watch.lap();
  const double rss_growth = rss_bytes() - rss_before;
  double held = 0, packed = 0, sums = 0;
  for (const Entry& e : entries) {
    held += double(e.memory());
    packed += double(e.mrg.memory());
    sums += double(e.sums.memory());
  }
  std::vector<double> ms, cpu_ms;
  double comparisons = 0, stopped = 0;
  std::uint64_t digest = 0xcbf29ce484222325ull;  // FNV-1a of every hit and count
  auto add = [&](std::uint64_t v) {
    for (int b = 0; b < 8; ++b) digest = (digest ^ ((v >> (8 * b)) & 0xff)) * 0x100000001b3ull;
  };
  std::vector<Query> query_list(queries);
  std::vector<SearchResult> exact(queries);
  for (std::size_t q = 0; q < queries; ++q) {
    Query& query = query_list[q];
    query.mrg.emplace(synthetic_mrg(std::max(n, distinct) + q, synthetic));  // not in the collection
    query.sums = range_sums(*query.mrg);
    SearchOptions options;
    options.match = match;
    const double cpu = bench::process_ms();
    Stopwatch t;
    exact[q] = search(query, entries, Descriptor::mrg, options);
    ms.push_back(t.lap());
    cpu_ms.push_back(bench::process_ms() - cpu);
    add(exact[q].comparisons);
    for (const SearchHit& h : exact[q].hits) {
      add(h.entry);
      add(std::bit_cast<std::uint64_t>(h.similarity));
    }
    comparisons += double(exact[q].comparisons);
    stopped += double(exact[q].stopped);
  }
  std::printf("%s",
              fmt::format("{:>8} entries ({} distinct): {:7.0f} B/entry held ({:.0f} packed MRG, {:.0f} range sums), "
                          "{:7.0f} B/entry RSS; built in {:.1f} s; search p50 {:.1f} ms, p99 {:.1f} ms, "
                          "CPU p50 {:.1f} ms, mean {:.1f} ms; {:.0f} comparisons/query ({:.2f} %, {:.0f} stopped "
                          "early); hits and counts {:016x}\n",
                          n, std::min(n, distinct), held / double(n), packed / double(n), sums / double(n),
                          rss_growth / double(n), build_ms / 1000, bench::quantile(ms, 0.5), bench::quantile(ms, 0.99),
                          bench::quantile(cpu_ms, 0.5), mean(cpu_ms), comparisons / double(queries),
                          100 * comparisons / double(queries) / double(n), stopped / double(queries), digest)
                  .c_str());
  std::fflush(stdout);
  if (!approximate) return;
  // The approximate mode: recall@10 of the first hits against the exact ones.
  for (std::size_t budget : {64u, 256u}) {
    std::vector<double> approx_ms;
    double found = 0, wanted = 0;
    SearchOptions options;
    options.match = match;
    options.max_comparisons = budget;
    for (std::size_t q = 0; q < queries; ++q) {
      Stopwatch t;
      const SearchResult r = search(query_list[q], entries, Descriptor::mrg, options);
      approx_ms.push_back(t.lap());
      for (const SearchHit& h : exact[q].hits) {
        wanted += 1;
        for (const SearchHit& g : r.hits) found += g.entry == h.entry ? 1 : 0;
      }
    }
    std::printf(
        "%s", fmt::format("{:>8} entries, at most {} comparisons: recall@10 {:.3f}, p50 {:.1f} ms, p99 {:.1f} ms\n", n,
                          budget, found / wanted, bench::quantile(approx_ms, 0.5), bench::quantile(approx_ms, 0.99))
                  .c_str());
  }
  std::fflush(stdout);
}

void write_database(const std::string& path, std::size_t n, std::size_t distinct) {
  Stopwatch watch;
  std::vector<ModelRecord> base(distinct);
  tbb::parallel_for(std::size_t(0), distinct, [&](std::size_t i) {
    const Mrg m = synthetic_mrg(i, synthetic);
    base[i].hash = std::string(64, '0');
    base[i].ok = true;
    base[i].rnodes = m.nodes.size();
    base[i].mrg = encode_mrg(m, false);
    add_search_index(base[i], m);
  });
  std::filesystem::remove(path);
  DatabaseParams params;  // the paper's, at the synthetic MRGs' rnum
  params.mrg.rnum = synthetic.rnum;
  Database db = Database::open_for_writing(path, params, false);
  for (std::size_t first = 0; first < n; first += 10000) {
    std::vector<ModelRecord> rows;
    for (std::size_t i = first; i < std::min(n, first + 10000); ++i) {
      rows.push_back(base[i % distinct]);
      rows.back().name = "s" + std::to_string(i);
      rows.back().path = "/synthetic/" + rows.back().name;
    }
    db.put_all(rows);
  }
  std::printf("%s", fmt::format("wrote {} ({} models, {} distinct MRGs, {:.0f} MB) in {:.1f} s\n", path, n, distinct,
                                double(std::filesystem::file_size(path)) / 1e6, watch.lap() / 1000)
                        .c_str());
  for (bool with_mrgs : {false, true}) {
    Stopwatch load;
    const Database reader = Database::open(path, OpenCheck::search_index);
    const std::vector<Entry> entries = reader.load_entries(Descriptor::mrg, nullptr, with_mrgs);
    std::printf(
        "%s", fmt::format("load_entries of {} entries {}: {:.0f} ms\n", entries.size(),
                          with_mrgs ? "with packed MRGs (a service's start)" : "sums only (a cold search)", load.lap())
                  .c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 4 && std::string(argv[1]) == "--db") {
    std::vector<std::size_t> counts;
    for (int i = 3; i < argc; ++i) {
      if (std::string(argv[i]) == "--preset" && i + 1 < argc)
        synthetic.rnum = preset_configuration(argv[++i]).pipeline.rnum;
      else counts.push_back(std::stoul(argv[i]));
    }
    if (counts.empty()) throw std::invalid_argument("bench_scale --db FILE N [D] [--preset P]");
    write_database(argv[2], counts[0], counts.size() > 1 ? counts[1] : counts[0]);
    return 0;
  }
  std::vector<std::size_t> sizes;
  std::size_t distinct = std::size_t(-1), queries = 40;
  std::string preset = "paper";
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--distinct" && i + 1 < argc) distinct = std::stoul(argv[++i]);
    else if (std::string(argv[i]) == "--queries" && i + 1 < argc) queries = std::stoul(argv[++i]);
    else if (std::string(argv[i]) == "--preset" && i + 1 < argc) preset = argv[++i];
    else if (std::string(argv[i]) == "--exact-only") approximate = false;
    else sizes.push_back(std::stoul(argv[i]));
  }
  if (sizes.empty()) sizes = {1000, 10000, 100000};
  const Configuration config = preset_configuration(preset);
  synthetic.rnum = config.pipeline.rnum;
  std::printf("matching options and rnum (%u) of the %s preset\n", synthetic.rnum, preset.c_str());
  for (std::size_t n : sizes) run(n, distinct, queries, config.match);
  return 0;
}
