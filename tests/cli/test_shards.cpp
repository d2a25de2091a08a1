// Shards on the command line: `db merge SHARD... --db FILE`, and `search` /
// `matrix` with `--db A --db B` reading them as one database.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

#include "cli/cli_run.h"
#include "mesh/generate.h"
#include "mesh/io.h"
#include "testing/testing.h"

namespace fs = std::filesystem;

namespace topomatch {
namespace {

using testing::CliResult;
using testing::q;

CliResult run(const std::string& args, const fs::path& dir) { return testing::run_topomatch(args, dir); }

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// 8 generated shapes; shard a holds 1-3, shard b 4-8.
fs::path make_shards(const fs::path& dir) {
  EXPECT_EQ(run("synth --per-class 1 --detail 0.5 " + q(dir / "col"), dir).code, 0);
  std::string first, second;
  for (int i = 1; i <= 8; ++i) (i <= 3 ? first : second) += " " + q(dir / "col" / (std::to_string(i) + ".off"));
  const std::string flags = " --descriptor mrg --rnum 4 --resample-factor 1";
  EXPECT_EQ(run("index" + first + " --db " + q(dir / "a.db") + flags, dir).code, 0);
  EXPECT_EQ(run("index" + second + " --db " + q(dir / "b.db") + flags, dir).code, 0);
  EXPECT_EQ(run("index " + q(dir / "col") + " --db " + q(dir / "one.db") + flags, dir).code, 0);
  return dir / "col";
}

TEST(Shards, MergeThenSearchAndMatrixOverShardsAreTheMergedDatabases) {
  const fs::path dir = testing::scratch_dir();
  const fs::path col = make_shards(dir);
  const std::string shards = " --db " + q(dir / "a.db") + " --db " + q(dir / "b.db");
  CliResult merge =
      run("db merge " + q(dir / "a.db") + " " + q(dir / "b.db") + " --db " + q(dir / "m.db") + " --json", dir);
  ASSERT_EQ(merge.code, 0) << merge.err;
  const nlohmann::json summary = nlohmann::json::parse(merge.out);
  EXPECT_EQ(summary["written"], 8);
  EXPECT_EQ(summary["conflicts"].size(), 0u);
  CliResult again = run("db merge " + q(dir / "a.db") + " " + q(dir / "b.db") + " --db " + q(dir / "m.db"), dir);
  EXPECT_EQ(again.code, 0);
  EXPECT_TRUE(contains(again.out, "0 written, 8 unchanged")) << again.out;
  for (const char* query : {"1", "6"}) {
    CliResult split = run(std::string("search ") + query + shards + " -k 5 --json", dir);
    CliResult merged = run(std::string("search ") + query + " --db " + q(dir / "m.db") + " -k 5 --json", dir);
    ASSERT_EQ(split.code, 0) << split.err;
    ASSERT_EQ(merged.code, 0) << merged.err;
    nlohmann::json a = nlohmann::json::parse(split.out)["results"], b = nlohmann::json::parse(merged.out)["results"];
    ASSERT_EQ(a.size(), 5u);
    for (auto& hit : a) {
      const int model = std::stoi(hit["name"].get<std::string>());
      EXPECT_EQ(hit["database"], (dir / (model <= 3 ? "a.db" : "b.db")).string());
      hit.erase("database");
    }
    EXPECT_EQ(a, b);
  }
  ASSERT_EQ(run("matrix" + shards + " -o " + q(dir / "split.tsv"), dir).code, 0);
  ASSERT_EQ(run("matrix --db " + q(dir / "one.db") + " -o " + q(dir / "one.tsv"), dir).code, 0);
  EXPECT_EQ(testing::read_file(dir / "split.tsv"), testing::read_file(dir / "one.tsv"));
}

TEST(Shards, MergeRefusesOtherParametersWritingNothingAndReportsConflicts) {
  const fs::path dir = testing::scratch_dir();
  make_shards(dir);
  ASSERT_EQ(run("db merge " + q(dir / "a.db") + " --db " + q(dir / "m.db"), dir).code, 0);
  const std::string before = testing::read_file(dir / "m.db");
  ASSERT_EQ(
      run("index " + q(dir / "col" / "1.off") + " --db " + q(dir / "rnum5.db") + " --descriptor mrg --rnum 5", dir)
          .code,
      0);
  CliResult refused = run("db merge " + q(dir / "b.db") + " " + q(dir / "rnum5.db") + " --db " + q(dir / "m.db"), dir);
  EXPECT_EQ(refused.code, 4);
  EXPECT_TRUE(contains(refused.err, (dir / "rnum5.db").string())) << refused.err;
  EXPECT_TRUE(contains(refused.err, "rnum 5 vs 4")) << refused.err;
  EXPECT_EQ(testing::read_file(dir / "m.db"), before);
  CliResult search = run("search 1 --db " + q(dir / "a.db") + " --db " + q(dir / "rnum5.db"), dir);
  EXPECT_EQ(search.code, 4);
  EXPECT_TRUE(contains(search.err, "rnum 5 vs 4")) << search.err;

  // The same path with other content, indexed later into another shard.
  const fs::path changing = dir / "changing.off";
  save_mesh(changing, make_icosphere(2));
  const std::string flags = " --descriptor mrg --rnum 4 --resample-factor 1";
  ASSERT_EQ(run("index " + q(changing) + " --db " + q(dir / "old.db") + flags, dir).code, 0);
  save_mesh(changing, make_torus(1, 0.3, 24, 10));
  ASSERT_EQ(run("index " + q(changing) + " --db " + q(dir / "new.db") + flags, dir).code, 0);
  CliResult conflict = run("db merge " + q(dir / "new.db") + " " + q(dir / "old.db") + " --db " + q(dir / "c.db"), dir);
  EXPECT_EQ(conflict.code, 0) << conflict.err;
  EXPECT_TRUE(contains(conflict.err, "conflict: " + changing.string())) << conflict.err;
  EXPECT_TRUE(contains(conflict.err, "of " + (dir / "new.db").string() + " (the newest)")) << conflict.err;
  EXPECT_TRUE(contains(conflict.out, "1 conflict(s)")) << conflict.out;
  // Shards holding the same path are not searched as one.
  CliResult twice = run("search 1 --db " + q(dir / "new.db") + " --db " + q(dir / "old.db"), dir);
  EXPECT_EQ(twice.code, 4);
  EXPECT_TRUE(contains(twice.err, "db merge")) << twice.err;
}

}  // namespace
}  // namespace topomatch
