// The command line as a new user meets it (issue 16): range messages in
// words, global options anywhere, clear refusals, help without CLI11's
// internal notation, progress on standard error only.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli/cli_run.h"
#include "mesh/generate.h"
#include "mesh/io.h"
#include "testing/testing.h"

namespace fs = std::filesystem;

namespace topomatch {
namespace {

using Result = testing::CliResult;
using testing::q;

Result run(const std::string& args, const fs::path& dir) { return testing::run_topomatch(args, dir); }

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(Usability, OutOfRangeNumbersSayTheRangeInWords) {
  fs::path dir = testing::scratch_dir();
  Result k = run("search x.off -k 0", dir);
  EXPECT_EQ(k.code, 2);
  EXPECT_TRUE(contains(k.err, "-k: must be at least 1 (got 0)")) << k.err;
  EXPECT_LT(k.err.size(), 200u) << k.err;  // no 309-digit bound
  Result rnum = run("info --rnum 0 x.off", dir);
  EXPECT_EQ(rnum.code, 2);
  EXPECT_TRUE(contains(rnum.err, "--rnum: must be between 1 and 16 (got 0)")) << rnum.err;
  Result w = run("compare a.off b.off -w 2", dir);
  EXPECT_TRUE(contains(w.err, "must be between 0 and 1 (got 2)")) << w.err;
  Result threads = run("--threads -1 info x.off", dir);
  EXPECT_TRUE(contains(threads.err, "--threads: must be at least 0 (got -1)")) << threads.err;
  Result word = run("search x.off -k many", dir);
  EXPECT_TRUE(contains(word.err, "'many' is not a number; it must be at least 1")) << word.err;
}

TEST(Usability, GlobalOptionsAreAcceptedAfterTheSubcommand) {
  fs::path dir = testing::scratch_dir();
  save_mesh(dir / "t.off", make_torus(1.0, 0.4, 24, 8));
  Result before = run("--threads 1 info --json " + q(dir / "t.off"), dir);
  Result after = run("info --threads 1 --json " + q(dir / "t.off"), dir);
  Result nested = run("render mu " + q(dir / "t.off") + " --threads 1 -o " + q(dir / "t.png"), dir);
  ASSERT_EQ(before.code, 0) << before.err;
  ASSERT_EQ(after.code, 0) << after.err;
  EXPECT_EQ(nested.code, 0) << nested.err;
  auto a = nlohmann::json::parse(before.out), b = nlohmann::json::parse(after.out);
  EXPECT_EQ(a["levels"], b["levels"]);
}

TEST(Usability, HelpShowsNeitherFlagValuesNorCountsNorTheBinaryPath) {
  fs::path dir = testing::scratch_dir();
  Result compare = run("compare --help", dir);
  ASSERT_EQ(compare.code, 0);
  EXPECT_FALSE(contains(compare.out, "{false}")) << compare.out;
  EXPECT_FALSE(contains(compare.out, "x 2")) << compare.out;
  EXPECT_TRUE(contains(compare.out, "INPUTS TEXT ... REQUIRED")) << compare.out;
  EXPECT_TRUE(contains(compare.out, "--no-boundary-sets ")) << compare.out;
  EXPECT_TRUE(contains(compare.out, "Usage: topomatch compare [OPTIONS] INPUTS...")) << compare.out;
  EXPECT_FALSE(contains(compare.out, TOPOMATCH_EXE));
}

TEST(Usability, EvalSaysWhatItNeeds) {
  fs::path dir = testing::scratch_dir();
  std::ofstream(dir / "c.cla") << "PSB 1\n1 1\n\na 0 1\nx\n";
  Result r = run("eval --classes " + q(dir / "c.cla"), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "topomatch: error: eval: give one of --db or --matrix\n");
}

TEST(Usability, RenderRefusesANameOfAnotherPictureFormat) {
  fs::path dir = testing::scratch_dir();
  save_mesh(dir / "t.off", make_torus(1.0, 0.4, 24, 8));
  for (const char* name : {"out.jpg", "out.JPEG", "out.svg"}) {
    Result r = run("render mu " + q(dir / "t.off") + " -o " + q(dir / name), dir);
    EXPECT_EQ(r.code, 2) << name;
    EXPECT_TRUE(contains(r.err, "pictures are written as PNG only")) << r.err;
    EXPECT_FALSE(fs::exists(dir / name)) << name;
  }
  EXPECT_EQ(run("render mu " + q(dir / "t.off") + " -o " + q(dir / "out.PNG"), dir).code, 0);
}

TEST(Usability, RenderMuHasAColourBarThatCanBeLeftOut) {
  fs::path dir = testing::scratch_dir();
  save_mesh(dir / "t.off", make_torus(1.0, 0.4, 24, 8));
  const std::string mesh = q(dir / "t.off") + " --width 320 --height 200 -o ";
  ASSERT_EQ(run("render mu " + mesh + q(dir / "bar.png"), dir).code, 0);
  ASSERT_EQ(run("render mu --no-legend " + mesh + q(dir / "plain.png"), dir).code, 0);
  ASSERT_EQ(run("render mu --color-scale values " + mesh + q(dir / "values.png"), dir).code, 0);
  auto bytes = [&](const char* name) {
    std::ifstream in(dir / name, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_NE(bytes("bar.png"), bytes("plain.png"));
  EXPECT_NE(bytes("bar.png"), bytes("values.png"));
  Result bad = run("render mu --color-scale log " + mesh + q(dir / "x.png"), dir);
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(contains(bad.err, "--color-scale")) << bad.err;
  Result tiny = run("render mu " + q(dir / "t.off") + " --width 100 --height 80 -o " + q(dir / "tiny.png"), dir);
  EXPECT_NE(tiny.code, 0);
  EXPECT_TRUE(contains(tiny.err, "--no-legend")) << tiny.err;
}

TEST(Usability, InfoTimesHaveNoTrailingComma) {
  fs::path dir = testing::scratch_dir();
  save_mesh(dir / "t.off", make_torus(1.0, 0.4, 24, 8));
  Result r = run("info " + q(dir / "t.off"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::size_t at = r.out.find("  time: load ");
  ASSERT_NE(at, std::string::npos) << r.out;
  const std::string line = r.out.substr(at, r.out.find('\n', at) - at);
  EXPECT_EQ(line.back(), 's') << line;
  EXPECT_TRUE(contains(line, " ms, total ")) << line;
}

TEST(Usability, ProgressOfOneBuildGoesToStandardErrorOnlyWhenAsked) {
  fs::path dir = testing::scratch_dir();
  save_mesh(dir / "t.off", make_torus(1.0, 0.4, 24, 8));
  Result quiet = run("info --json " + q(dir / "t.off"), dir);
  Result shown = run("info --json --progress " + q(dir / "t.off"), dir);
  ASSERT_EQ(quiet.code, 0) << quiet.err;
  ASSERT_EQ(shown.code, 0) << shown.err;
  EXPECT_EQ(quiet.err, "");  // not a terminal
  for (const char* stage : {": load...", ": clean...", ": resample...", ": shortcut...", ": mu...", ": mrg..."})
    EXPECT_TRUE(contains(shown.err, stage)) << stage << " in " << shown.err;
  EXPECT_EQ(nlohmann::json::parse(quiet.out)["levels"], nlohmann::json::parse(shown.out)["levels"]);
}

TEST(Usability, CompareOfThreeGivesJsonAndRefusesPairsAndAlikeNames) {
  fs::path dir = testing::scratch_dir();
  fs::create_directories(dir / "x");
  save_mesh(dir / "a.off", make_torus(1.0, 0.4, 24, 8));
  save_mesh(dir / "b.off", make_limbs(2));
  save_mesh(dir / "c.off", make_limbs(3));
  save_mesh(dir / "x" / "a.off", make_limbs(4));
  const std::string a = q(dir / "a.off"), b = q(dir / "b.off"), c = q(dir / "c.off"), xa = q(dir / "x" / "a.off");
  Result json = run("compare --json " + a + " " + b + " " + c, dir);
  ASSERT_EQ(json.code, 0) << json.err;
  const nlohmann::json j = nlohmann::json::parse(json.out);
  EXPECT_EQ(j["names"], (nlohmann::json{"a", "b", "c"}));
  ASSERT_EQ(j["similarity"].size(), 3u);
  EXPECT_EQ(j["similarity"][0][1], j["similarity"][1][0]);
  EXPECT_TRUE(j.contains("made_with"));
  Result tsv = run("compare " + a + " " + b + " " + c, dir);  // the same numbers as the TSV
  ASSERT_EQ(tsv.code, 0) << tsv.err;
  EXPECT_TRUE(contains(tsv.out, "\n" + std::string("b\t") + fmt::format("{}", j["similarity"][1][0].get<double>())));

  Result pairs = run("compare --pairs " + a + " " + b + " " + c, dir);
  EXPECT_EQ(pairs.code, 2);
  EXPECT_TRUE(contains(pairs.err, "--pairs: lists the pairs of two inputs, not 3")) << pairs.err;
  Result alike = run("compare " + a + " " + b + " " + xa, dir);
  EXPECT_EQ(alike.code, 3);
  EXPECT_TRUE(contains(alike.err, "are both named 'a'")) << alike.err;
  Result two = run("compare --pairs " + a + " " + xa, dir);  // two alike: the header shows the paths
  ASSERT_EQ(two.code, 0) << two.err;
  EXPECT_TRUE(contains(two.out, (dir / "x" / "a.off").string())) << two.out;
}

TEST(Usability, UnsupportedExtensionsAndPointCloudsSayWhatIsWrong) {
  fs::path dir = testing::scratch_dir();
  std::ofstream(dir / "cloud.xyz") << "0 0 0\n1 0 0\n0 1 0\n";
  Result xyz = run("info " + q(dir / "cloud.xyz"), dir);
  EXPECT_EQ(xyz.code, 3);
  EXPECT_TRUE(contains(xyz.err, "unknown mesh file extension '.xyz'; supported: .off .obj .ply .stl (also .gz)"))
      << xyz.err;
  std::ofstream(dir / "cloud.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  std::ofstream(dir / "cloud.off") << "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n";
  for (const char* name : {"cloud.obj", "cloud.off"}) {
    Result r = run("info " + q(dir / name), dir);
    EXPECT_EQ(r.code, 3) << name;
    EXPECT_TRUE(contains(r.err, "a point cloud (3 vertices, no faces)")) << r.err;
  }
}

TEST(Usability, SelfSimilarityPrintsAsOne) {
  fs::path dir = testing::scratch_dir();
  save_mesh(dir / "b.off", make_limbs(3));
  Result r = run("compare " + q(dir / "b.off") + " " + q(dir / "b.off"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "1.000000\n");
  Result json = run("compare --json " + q(dir / "b.off") + " " + q(dir / "b.off"), dir);
  EXPECT_NEAR(nlohmann::json::parse(json.out)["similarity"].get<double>(), 1.0, 1e-12);  // exact, not rounded
}

}  // namespace
}  // namespace topomatch
