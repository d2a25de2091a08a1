// --preset: the default is "topomatch", "paper" is the paper's configuration,
// flags given explicitly override the preset, and every JSON result records
// what made it.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli/cli_run.h"
#include "mesh/generate.h"
#include "mesh/io.h"
#include "testing/testing.h"

namespace fs = std::filesystem;

namespace topomatch {
namespace {

using CliRun = testing::CliResult;

CliRun run(const std::string& args, const fs::path& dir) { return testing::run_topomatch(args, dir); }

TEST(Presets, DefaultPaperAndOverridesAreRecorded) {
  const fs::path dir = testing::scratch_dir();
  LimbOptions bent;
  bent.length_scale = {1.0, 0.7, 1.2, 0.9};
  save_mesh(dir / "a.off", make_limbs(4));
  save_mesh(dir / "b.off", make_limbs(4, bent));
  const std::string pair = "'" + (dir / "a.off").string() + "' '" + (dir / "b.off").string() + "' --json";

  const CliRun def = run("compare " + pair, dir);
  ASSERT_EQ(def.code, 0) << def.err;
  const auto d = nlohmann::json::parse(def.out);
  EXPECT_EQ(d["made_with"]["preset"], "topomatch");
  EXPECT_EQ(d["made_with"]["mrg"]["area_bins"], 7);
  EXPECT_EQ(d["made_with"]["match"]["label_rule"], "none");
  EXPECT_EQ(d["made_with"]["match"]["matched_adjacency"], true);
  EXPECT_EQ(d["made_with"]["match"]["matched_presence"], true);
  EXPECT_EQ(d["made_with"]["match"]["max_exhaustive_set"], 6);

  const CliRun paper = run("compare " + pair + " --preset paper", dir);
  ASSERT_EQ(paper.code, 0) << paper.err;
  const auto p = nlohmann::json::parse(paper.out);
  EXPECT_EQ(p["made_with"]["preset"], "paper");
  EXPECT_EQ(p["made_with"]["mrg"]["area_bins"], 0);
  EXPECT_EQ(p["made_with"]["match"]["label_rule"], "every_path");
  EXPECT_EQ(p["made_with"]["match"]["matched_adjacency"], false);
  EXPECT_EQ(p["made_with"]["match"]["matched_presence"], false);
  EXPECT_EQ(p["made_with"]["match"]["max_exhaustive_set"], 4);
  EXPECT_NE(p["similarity"], d["similarity"]);

  // An explicit flag wins over the preset, wherever it stands.
  const CliRun mixed = run("compare --matched-adjacency " + pair + " --preset paper", dir);
  ASSERT_EQ(mixed.code, 0) << mixed.err;
  const auto m = nlohmann::json::parse(mixed.out);
  EXPECT_EQ(m["made_with"]["match"]["matched_adjacency"], true);
  EXPECT_EQ(m["made_with"]["mrg"]["area_bins"], 0);

  EXPECT_EQ(run("compare " + pair + " --preset nonsense", dir).code, 2);
}

TEST(Presets, ADatabaseRefusesAnotherPresetAndNamesIt) {
  const fs::path dir = testing::scratch_dir();
  fs::create_directories(dir / "m");
  save_mesh(dir / "m" / "a.off", make_limbs(3));
  const std::string db = "'" + (dir / "x.db").string() + "'";
  ASSERT_EQ(run("index '" + (dir / "m").string() + "' --db " + db + " --preset paper", dir).code, 0);
  const CliRun other = run("index '" + (dir / "m").string() + "' --db " + db, dir);
  EXPECT_EQ(other.code, 4);
  EXPECT_NE(other.err.find("--preset paper"), std::string::npos) << other.err;
}

}  // namespace
}  // namespace topomatch
