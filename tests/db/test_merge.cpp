// Shards: merge_databases (db/merge.h) and DatabaseSet (db/shards.h) over
// databases indexed from generated meshes.

#include <gtest/gtest.h>

#include <sqlite3.h>

#include <fstream>
#include <map>
#include <sstream>

#include "common/error.h"
#include "db/database.h"
#include "db/index.h"
#include "db/merge.h"
#include "db/query.h"
#include "db/shards.h"
#include "mesh/generate.h"
#include "mesh/io.h"
#include "testing/testing.h"

#include <unistd.h>

namespace topomatch {
namespace {

namespace fs = std::filesystem;

IndexOptions options_with_rnum(std::uint32_t rnum) {
  IndexOptions o;
  o.d2.pairs = 1u << 12;
  o.pipeline.resample_factor = 1.0;  // small meshes stay small
  o.pipeline.rnum = rnum;
  return o;
}

void index_into(const fs::path& db, const std::vector<fs::path>& files, std::uint32_t rnum = 4) {
  Database d = Database::open_for_writing(db, database_params(options_with_rnum(rnum)), false);
  const IndexSummary s = index_files(d, files, options_with_rnum(rnum));
  ASSERT_EQ(s.indexed + s.failed, files.size());
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

// Every column and index blob except the times of the run (build_ms, indexed_at).
void expect_same_content(const fs::path& a, const fs::path& b) {
  const std::vector<ModelRecord> x = Database::open(a).records(), y = Database::open(b).records();
  ASSERT_EQ(x.size(), y.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_EQ(x[i].path, y[i].path);
    EXPECT_EQ(x[i].name, y[i].name);
    EXPECT_EQ(x[i].hash, y[i].hash);
    EXPECT_EQ(x[i].size, y[i].size);
    EXPECT_EQ(x[i].ok, y[i].ok) << x[i].path;
    EXPECT_EQ(x[i].error, y[i].error);
    EXPECT_EQ(x[i].stats, y[i].stats) << x[i].path;
    EXPECT_EQ(x[i].rnodes, y[i].rnodes);
    EXPECT_EQ(x[i].mrg, y[i].mrg) << x[i].path;
    EXPECT_EQ(x[i].d2, y[i].d2) << x[i].path;
    EXPECT_EQ(x[i].search_sums, y[i].search_sums) << x[i].path;
    EXPECT_EQ(x[i].search_mrg, y[i].search_mrg) << x[i].path;
  }
}

// Byte for byte, times included.
void expect_identical_rows(const std::vector<ModelRecord>& x, const std::vector<ModelRecord>& y) {
  ASSERT_EQ(x.size(), y.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_EQ(x[i].path, y[i].path);
    EXPECT_EQ(x[i].hash, y[i].hash);
    EXPECT_EQ(x[i].mrg, y[i].mrg);
    EXPECT_EQ(x[i].d2, y[i].d2);
    EXPECT_EQ(x[i].search_sums, y[i].search_sums);
    EXPECT_EQ(x[i].search_mrg, y[i].search_mrg);
    EXPECT_EQ(x[i].build_ms, y[i].build_ms);
    EXPECT_EQ(x[i].indexed_at, y[i].indexed_at);
  }
}

// Nine generated meshes (one broken), indexed once as one database and once
// as two shards of alternate files.
class Shards : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("topomatch-test-" + std::to_string(::getpid()) + "-shards");
    fs::remove_all(dir_);
    const fs::path m = dir_ / "meshes";
    fs::create_directories(m);
    save_mesh(m / "sphere_a.off", make_icosphere(2));
    save_mesh(m / "sphere_b.off", make_icosphere(2, 2.0));
    save_mesh(m / "ellipsoid_a.off", make_ellipsoid(1, 1, 2, 2));
    save_mesh(m / "torus_a.off", make_torus(1, 0.3, 24, 10));
    save_mesh(m / "torus_b.off", make_torus(1, 0.4, 20, 8));
    save_mesh(m / "capsule_a.off", make_capped_cylinder(0.4, 3, 12));
    LimbOptions limbs;
    limbs.resolution = 8;
    save_mesh(m / "limbs_3.off", make_limbs(3, limbs));
    save_mesh(m / "limbs_4.off", make_limbs(4, limbs));
    std::ofstream(m / "broken.off") << "OFF\n4 2 0\n0 0 0\n1 0 0\n";
    files_ = collect_model_files({m});
    std::vector<fs::path> even, odd;
    for (std::size_t i = 0; i < files_.size(); ++i) (i % 2 ? odd : even).push_back(files_[i]);
    index_into(dir_ / "single.db", files_);
    index_into(dir_ / "a.db", even);
    index_into(dir_ / "b.db", odd);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  void SetUp() override { test_dir_ = testing::scratch_dir(); }
  static fs::path shard(const char* name) { return dir_ / name; }
  fs::path fresh(const std::string& name) const { return test_dir_ / name; }
  fs::path test_dir_;
  static inline fs::path dir_;
  static inline std::vector<fs::path> files_;
};

TEST_F(Shards, MergeOfShardsEqualsASingleDatabaseRun) {
  const fs::path target = fresh("merged.db");
  const std::vector<fs::path> shards{shard("a.db"), shard("b.db")};
  const MergeSummary s = merge_databases(target, shards);
  EXPECT_EQ(s.shards, 2u);
  EXPECT_EQ(s.rows, files_.size());
  EXPECT_EQ(s.written, files_.size());
  EXPECT_EQ(s.unchanged, 0u);
  EXPECT_TRUE(s.conflicts.empty());
  EXPECT_TRUE(s.damaged.empty());
  expect_same_content(target, shard("single.db"));
  // Rows are copied as stored, times included.
  const std::vector<ModelRecord> a = Database::open(shard("a.db")).records();
  const std::vector<ModelRecord> merged = Database::open(target).records_of({a[0].path});
  expect_identical_rows({merged.begin(), merged.end()}, {a[0]});
  EXPECT_GT(a[0].indexed_at, 0);
}

TEST_F(Shards, MergingTheSameShardAgainChangesNothing) {
  const fs::path target = fresh("twice.db");
  const std::vector<fs::path> shards{shard("a.db"), shard("b.db")};
  merge_databases(target, shards);
  const std::vector<ModelRecord> first = Database::open(target).records();
  for (const std::vector<fs::path>& again : {shards, std::vector<fs::path>{shard("a.db"), shard("a.db")}}) {
    const MergeSummary s = merge_databases(target, again);
    EXPECT_EQ(s.written, 0u);
    EXPECT_EQ(s.unchanged, first.size());
    expect_identical_rows(Database::open(target).records(), first);
  }
}

TEST_F(Shards, AShardWithOtherParametersIsRefusedAndNothingIsWritten) {
  const fs::path other = fresh("other.db");
  index_into(other, {files_[0]}, /*rnum=*/5);
  const fs::path target = fresh("target.db");
  merge_databases(target, std::vector<fs::path>{shard("a.db")});
  const std::string before = bytes_of(target);
  for (const std::vector<fs::path>& shards :
       {std::vector<fs::path>{shard("b.db"), other}, std::vector<fs::path>{other, shard("b.db")}}) {
    try {
      merge_databases(target, shards);
      ADD_FAILURE() << "merged shards of other parameters";
    } catch (const DatabaseError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("rnum"), std::string::npos) << msg;
      EXPECT_NE(msg.find("nothing was written"), std::string::npos) << msg;
      EXPECT_TRUE(msg.find(other.string()) != std::string::npos || msg.find(target.string()) != std::string::npos)
          << msg;
    }
    EXPECT_EQ(bytes_of(target), before);
    EXPECT_FALSE(fs::exists(target.string() + "-wal"));
  }
  // A new target is not even created.
  const fs::path none = fresh("none.db");
  EXPECT_THROW(merge_databases(none, std::vector<fs::path>{shard("a.db"), other}), DatabaseError);
  EXPECT_FALSE(fs::exists(none));
}

TEST_F(Shards, TheNewestRowOfAPathIsKeptAndConflictsAreReported) {
  const fs::path dir = test_dir_;
  const fs::path mesh = dir / "changing.off";
  save_mesh(mesh, make_icosphere(2));
  index_into(dir / "old.db", {mesh});
  save_mesh(mesh, make_torus(1, 0.3, 24, 10));  // the file changed, then indexed elsewhere
  index_into(dir / "new.db", {mesh});
  const std::string new_hash = Database::open(dir / "new.db").records(false).at(0).hash;
  for (const std::vector<fs::path>& shards :
       {std::vector<fs::path>{dir / "old.db", dir / "new.db"}, std::vector<fs::path>{dir / "new.db", dir / "old.db"}}) {
    const fs::path target = fresh("conflict-" + shards.front().filename().string());
    const MergeSummary s = merge_databases(target, shards);
    ASSERT_EQ(s.conflicts.size(), 1u);
    EXPECT_EQ(s.conflicts[0].path, mesh.string());
    EXPECT_EQ(s.conflicts[0].kept.database, (dir / "new.db").string());
    EXPECT_EQ(s.conflicts[0].kept.hash, new_hash);
    ASSERT_EQ(s.conflicts[0].others.size(), 1u);
    EXPECT_EQ(s.conflicts[0].others[0].database, (dir / "old.db").string());
    EXPECT_EQ(s.older, 1u);
    EXPECT_EQ(Database::open(target).records(false).at(0).hash, new_hash);
  }
}

TEST_F(Shards, AnInterruptedMergeIsCompletedByARerun) {
  const fs::path target = fresh("interrupted.db");
  const std::vector<fs::path> shards{shard("a.db"), shard("b.db")};
  MergeOptions small;
  small.batch = 2;
  struct Stop {};
  try {
    merge_databases(target, shards, small, [](std::size_t done, std::size_t) {
      if (done >= 4) throw Stop{};  // as a kill after two committed transactions
    });
    FAIL() << "not interrupted";
  } catch (const Stop&) {}
  EXPECT_EQ(Database::open(target).count(), 4u);
  const MergeSummary s = merge_databases(target, shards, small);
  EXPECT_EQ(s.unchanged, 4u);
  EXPECT_EQ(s.written, files_.size() - 4);
  const fs::path whole = fresh("whole.db");
  merge_databases(whole, shards);
  expect_identical_rows(Database::open(target).records(), Database::open(whole).records());
}

TEST_F(Shards, DamagedShardRowsAreReportedNotCopied) {
  const fs::path damaged = fresh("damaged.db");
  fs::copy_file(shard("a.db"), damaged);
  std::string victim;
  for (const ModelRecord& r : Database::open(damaged).records(false))
    if (r.ok && victim.empty()) victim = r.path;
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(damaged.c_str(), &h), SQLITE_OK);
  const std::string sql = "UPDATE search_mrg SET packed = zeroblob(64) WHERE path = '" + victim + "'";
  ASSERT_EQ(sqlite3_exec(h, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(h);
  const fs::path target = fresh("from-damaged.db");
  const MergeSummary s = merge_databases(target, std::vector<fs::path>{damaged});
  ASSERT_EQ(s.damaged.size(), 1u);
  EXPECT_EQ(s.damaged[0].path, victim);
  EXPECT_EQ(s.damaged[0].database, damaged.string());
  const std::map<std::string, StoredFile> stored = Database::open(target).stored_files(true);
  EXPECT_EQ(stored.count(victim), 0u);
  EXPECT_EQ(stored.size(), Database::open(damaged).count() - 1);
  for (const auto& [path, f] : stored) EXPECT_FALSE(f.damaged) << path;
}

TEST_F(Shards, ShardsReadAsOneGiveTheMergedDatabasesEntriesAndSearch) {
  const fs::path target = fresh("as-one.db");
  const std::vector<fs::path> shards{shard("b.db"), shard("a.db")};
  merge_databases(target, shards);
  const DatabaseSet set = DatabaseSet::open(shards, OpenCheck::search_index);
  const DatabaseSet::ReadSnapshot snapshot(set);
  std::vector<std::uint32_t> shard_of;
  std::size_t missing = 0;
  const std::vector<Entry> entries = set.load_entries(Descriptor::mrg, &missing, /*with_mrgs=*/false, &shard_of);
  const Database merged = Database::open(target);
  const std::vector<Entry> one = merged.load_entries(Descriptor::mrg);
  ASSERT_EQ(entries.size(), one.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(entries[i].name, one[i].name);
    EXPECT_EQ(entries[i].path, one[i].path);
  }
  const MrgFetch fetch = [&](std::size_t i) { return set.fetch_packed_mrg(entries[i], shard_of[i]); };
  SearchOptions options;
  options.k = 4;
  for (std::size_t q = 0; q < one.size(); q += 3) {
    const Query query = query_of_entry(one[q]);
    const SearchResult over_shards = search_fetching(query, entries, fetch, options);
    const SearchResult over_one = search(query, one, Descriptor::mrg, options);
    ASSERT_EQ(over_shards.hits.size(), over_one.hits.size());
    for (std::size_t h = 0; h < over_one.hits.size(); ++h) {
      EXPECT_EQ(over_shards.hits[h].entry, over_one.hits[h].entry);
      EXPECT_EQ(over_shards.hits[h].similarity, over_one.hits[h].similarity);
    }
  }
}

TEST_F(Shards, DatabasesReadAsOneNeedTheSameParametersAndDistinctPaths) {
  const fs::path other = fresh("params.db");
  index_into(other, {files_[0]}, /*rnum=*/5);
  try {
    DatabaseSet::open(std::vector<fs::path>{shard("a.db"), other});
    ADD_FAILURE() << "opened databases of other parameters as one";
  } catch (const DatabaseError& e) {
    EXPECT_NE(std::string(e.what()).find("rnum 5 vs 4"), std::string::npos) << e.what();
  }
  EXPECT_THROW(DatabaseSet::open(std::vector<fs::path>{shard("a.db"), shard("a.db")}), InputError);
  const DatabaseSet overlapping = DatabaseSet::open(std::vector<fs::path>{shard("a.db"), shard("single.db")});
  try {
    overlapping.load_entries(Descriptor::mrg);
    ADD_FAILURE() << "a path in two databases was read twice";
  } catch (const DatabaseError& e) {
    EXPECT_NE(std::string(e.what()).find("db merge"), std::string::npos) << e.what();
  }
}

TEST(Database, RowsWithoutTheIndexedAtColumnAreReadAndTheColumnIsAdded) {
  const fs::path path = testing::scratch_dir() / "old.db";
  ModelRecord r;
  r.path = "/x/a.off";
  r.name = "a";
  r.hash = std::string(64, '0');
  r.error = "failed to read";
  Database::open_for_writing(path, {}, false).put(r);
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &h), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(h, "ALTER TABLE models DROP COLUMN indexed_at", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(h);
  EXPECT_EQ(Database::open(path).records(false).at(0).indexed_at, 0);
  EXPECT_EQ(Database::open(path).stored_files().at(r.path).indexed_at, 0);
  Database::open_for_writing(path, {}, false).put(r);
  EXPECT_GT(Database::open(path).records(false).at(0).indexed_at, 0);
}

}  // namespace
}  // namespace topomatch
