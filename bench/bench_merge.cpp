// Merging database shards (db/merge.h): rows per second of a first merge into
// a new target, of merging the same shards again (every row found
// unchanged), and of shards read as one for a cold search's entries.
//   bench_merge [ROWS_PER_SHARD=5000] [SHARDS=2]

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include "common/timer.h"
#include "db/database.h"
#include "db/entries.h"
#include "db/merge.h"
#include "db/shards.h"
#include "fixtures/synthetic.h"
#include "reeb/mrg_io.h"

namespace fs = std::filesystem;
using namespace topomatch;

namespace {

// `n` synthetic MRG rows with their search index, paths /synthetic/s<first + i>.
void write_shard(const fs::path& path, std::size_t first, std::size_t n) {
  std::vector<ModelRecord> rows(n);
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
    ModelRecord& r = rows[i];
    r.name = "s" + std::to_string(first + i);
    r.path = "/synthetic/" + r.name;
    r.hash = std::string(64, '0');
    r.ok = true;
    const Mrg m = synthetic_mrg(first + i);
    r.rnodes = m.nodes.size();
    r.mrg = encode_mrg(m, false);
    add_search_index(r, m);
  });
  Database::open_for_writing(path, {}, false).put_all(rows);
}

}  // namespace

int main(int argc, char** argv) {
  const std::size_t per_shard = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 5000;
  const std::size_t count = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 2;
  const fs::path dir = fs::temp_directory_path() / ("topomatch-bench-merge-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::vector<fs::path> shards;
  for (std::size_t s = 0; s < count; ++s) {
    shards.push_back(dir / fmt::format("shard{}.db", s));
    write_shard(shards.back(), s * per_shard, per_shard);
  }
  const std::size_t rows = per_shard * count;
  Stopwatch watch;
  const MergeSummary first = merge_databases(dir / "merged.db", shards);
  const double first_ms = watch.lap();
  const MergeSummary again = merge_databases(dir / "merged.db", shards);
  const double again_ms = watch.lap();
  std::size_t entries = 0;
  {
    const DatabaseSet set = DatabaseSet::open(shards, OpenCheck::search_index);
    entries = set.load_entries(Descriptor::mrg, nullptr, /*with_mrgs=*/false).size();
  }
  const double as_one_ms = watch.lap();
  std::printf("%s", fmt::format("{} shards x {} rows ({:.1f} MB merged)\n", count, per_shard,
                                double(fs::file_size(dir / "merged.db")) / 1e6)
                        .c_str());
  std::printf("%s", fmt::format("  first merge:  {} written in {:.0f} ms = {:.0f} rows/s\n", first.written, first_ms,
                                double(rows) / first_ms * 1e3)
                        .c_str());
  std::printf("%s", fmt::format("  merge again:  {} written, {} unchanged in {:.0f} ms = {:.0f} rows/s\n",
                                again.written, again.unchanged, again_ms, double(rows) / again_ms * 1e3)
                        .c_str());
  std::printf("%s",
              fmt::format("  read as one:  {} entries (names and sums) in {:.0f} ms\n", entries, as_one_ms).c_str());
  fs::remove_all(dir);
  return first.written == rows && again.written == 0 && entries == rows ? 0 : 1;
}
