// The topomatch command end to end: JSON shapes, exit codes, one-line errors.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

#include "cli/cli_run.h"
#include "mesh/generate.h"
#include "mesh/io.h"
#include "testing/testing.h"

namespace fs = std::filesystem;

namespace topomatch {
namespace {

using Result = testing::CliResult;
using testing::q;
using testing::read_file;

Result run(const std::string& args, const fs::path& dir) { return testing::run_topomatch(args, dir); }

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

TEST(Cli, InfoJsonHasTheDocumentedFields) {
  fs::path dir = testing::scratch_dir();
  save_mesh(dir / "torus.off", make_torus(1.0, 0.4, 48, 16));
  Result r = run("info --json " + q(dir / "torus.off"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"vertices", "vertices_resampled", "base_vertices", "components", "area"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["vertices"], 48 * 16);
  EXPECT_GE(j["vertices_resampled"].get<int>(), 48 * 16);
  EXPECT_EQ(j["components"], 1);
  EXPECT_GT(j["base_vertices"].get<int>(), 50);
  EXPECT_NEAR(j["area"].get<double>(), 4 * M_PI * M_PI * 0.4, 0.02 * 4 * M_PI * M_PI * 0.4);  // polyhedral
  ASSERT_EQ(j["levels"].size(), j["made_with"]["mrg"]["rnum"].get<std::size_t>());
  EXPECT_EQ(j["made_with"]["preset"], "topomatch");
  EXPECT_EQ(j["levels"][0]["nodes"], 1);
  EXPECT_EQ(j["levels"][0]["edges"], 0);
  for (const auto& level : j["levels"]) {
    EXPECT_TRUE(level.contains("nodes"));
    EXPECT_TRUE(level.contains("edges"));
  }
  EXPECT_EQ(j["levels"].back()["cycle_rank"], 1);  // a torus, at the finest level
  ASSERT_TRUE(j["time_ms"].is_object());
  for (const char* stage : {"load", "clean", "resample", "shortcut", "mu", "mrg"})
    EXPECT_TRUE(j["time_ms"].contains(stage)) << stage;
}

TEST(Cli, MrgFilesRoundTripThroughInfo) {
  fs::path dir = testing::scratch_dir();
  save_mesh(dir / "limbs.ply", make_limbs(3));
  ASSERT_EQ(run("mrg " + q(dir / "limbs.ply") + " -o " + q(dir / "limbs.tmrg"), dir).code, 0);
  ASSERT_EQ(run("mrg " + q(dir / "limbs.ply") + " -o " + q(dir / "limbs.json"), dir).code, 0);
  Result mesh = run("info --json " + q(dir / "limbs.ply"), dir);
  Result binary = run("info --json " + q(dir / "limbs.tmrg"), dir);
  Result json = run("info --json " + q(dir / "limbs.json"), dir);
  ASSERT_EQ(binary.code, 0) << binary.err;
  ASSERT_EQ(json.code, 0) << json.err;
  auto a = nlohmann::json::parse(mesh.out), b = nlohmann::json::parse(binary.out), c = nlohmann::json::parse(json.out);
  EXPECT_EQ(a["levels"], b["levels"]);
  EXPECT_EQ(a["levels"], c["levels"]);
  EXPECT_EQ(a["nodes"], b["nodes"]);
}

TEST(Cli, CompareGivesSimilarityPairsAndMatrix) {
  fs::path dir = testing::scratch_dir();
  save_mesh(dir / "a.off", make_limbs(4));
  save_mesh(dir / "b.off.gz", make_limbs(2));
  save_mesh(dir / "c.obj", make_torus(1.0, 0.3, 64, 24));
  std::string a = q(dir / "a.off"), b = q(dir / "b.off.gz"), c = q(dir / "c.obj");
  Result self = run("compare --json " + a + " " + a, dir);
  ASSERT_EQ(self.code, 0) << self.err;
  EXPECT_NEAR(nlohmann::json::parse(self.out)["similarity"].get<double>(), 1.0, 1e-12);

  Result ab = run("compare --json --pairs " + a + " " + b, dir);
  Result ba = run("compare --json --pairs " + b + " " + a, dir);
  ASSERT_EQ(ab.code, 0) << ab.err;
  auto jab = nlohmann::json::parse(ab.out), jba = nlohmann::json::parse(ba.out);
  double sim = jab["similarity"];
  EXPECT_GT(sim, 0.0);
  EXPECT_LT(sim, 1.0);
  EXPECT_EQ(sim, jba["similarity"].get<double>());
  ASSERT_FALSE(jab["pairs"].empty());
  EXPECT_EQ(jab["pairs"].size(), jba["pairs"].size());

  // The matcher option beyond the paper reaches the library and keeps symmetry.
  Result mab = run("compare --json --matched-adjacency " + a + " " + b, dir);
  Result mba = run("compare --json --matched-adjacency " + b + " " + a, dir);
  ASSERT_EQ(mab.code, 0) << mab.err;
  ASSERT_EQ(mba.code, 0) << mba.err;
  double msim = nlohmann::json::parse(mab.out)["similarity"];
  EXPECT_EQ(msim, nlohmann::json::parse(mba.out)["similarity"].get<double>());
  EXPECT_GT(msim, 0.0);
  EXPECT_LE(msim, 1.0);

  Result matrix = run("compare " + a + " " + b + " " + c + " -o " + q(dir / "m.tsv"), dir);
  ASSERT_EQ(matrix.code, 0) << matrix.err;
  std::string tsv = read_file(dir / "m.tsv");
  std::istringstream lines(tsv);
  std::string header;
  std::getline(lines, header);
  EXPECT_EQ(header, "\ta\tb\tc");
  std::string row;
  std::getline(lines, row);
  ASSERT_EQ(row.substr(0, 2), "a\t");
  EXPECT_NEAR(std::stod(row.substr(2)), 1.0, 1e-12);
}

TEST(Cli, SynthWritesALabelledCollection) {
  fs::path dir = testing::scratch_dir();
  Result r = run("synth " + q(dir / "synth") + " --per-class 1", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "synth" / "classes.cla"));
  EXPECT_TRUE(fs::exists(dir / "synth" / "1.off"));
}

TEST(Cli, SynthArticulatedWritesPosesAndCorrespondence) {
  fs::path dir = testing::scratch_dir();
  Result r = run("synth " + q(dir / "art") + " --articulated --poses 2 --tessellations 1 --detail 0.5", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "art" / "classes.cla"));
  EXPECT_TRUE(fs::exists(dir / "art" / "16.off"));
  EXPECT_FALSE(fs::exists(dir / "art" / "17.off"));
  std::ifstream tsv(dir / "art" / "correspondence.tsv");
  std::string magic;
  std::getline(tsv, magic);
  EXPECT_EQ(magic, "# topomatch articulated correspondence 1");
  // The flags of one kind of collection are refused with the other.
  EXPECT_EQ(run("synth " + q(dir / "x") + " --poses 2", dir).code, 2);
  EXPECT_EQ(run("synth " + q(dir / "x") + " --articulated --per-class 2", dir).code, 2);
}

// The harder articulated collection: characters of one topology, holes and
// noise; the holed figures go through compare (with the identity truth map of
// one group) and index without errors.
TEST(Cli, SynthArticulatedWithHolesGoesThroughCompareAndIndex) {
  fs::path dir = testing::scratch_dir();
  Result r = run("synth " + q(dir / "hard") +
                     " --articulated --characters cat,horse --poses 2 --tessellations 1 --detail 0.5 --holes 3"
                     " --noise 0.05",
                 dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("4 posed figures of 2 characters"), std::string::npos) << r.out;
  std::ofstream(dir / "id.map") << "# topomatch vertex map 1\nidentity\n";
  Result c = run(
      "compare " + q(dir / "hard" / "1.off") + " " + q(dir / "hard" / "2.off") + " --truth " + q(dir / "id.map"), dir);
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_NE(c.out.find("random same-range"), std::string::npos) << c.out;
  Result i = run("index " + q(dir / "hard") + " --db " + q(dir / "hard.db"), dir);
  ASSERT_EQ(i.code, 0) << i.err;
  EXPECT_EQ(run("synth " + q(dir / "x") + " --articulated --characters unicorn", dir).code, 3);
  EXPECT_EQ(run("synth " + q(dir / "x") + " --articulated --holes 51", dir).code, 2);
  EXPECT_EQ(run("synth " + q(dir / "x") + " --holes 2", dir).code, 2);
}

TEST(Cli, UsageErrorsExitTwo) {
  fs::path dir = testing::scratch_dir();
  EXPECT_EQ(run("", dir).code, 2);
  EXPECT_EQ(run("frobnicate", dir).code, 2);
  EXPECT_EQ(run("info", dir).code, 2);
  EXPECT_EQ(run("info x.off --rnum 0", dir).code, 2);
  EXPECT_EQ(run("--help", dir).code, 0);
}

// Every malformed input gives exit code 3 and one line on stderr naming the file.
TEST(Cli, MalformedInputsGiveOneLineErrors) {
  fs::path dir = testing::scratch_dir();
  std::vector<std::pair<std::string, std::string>> corpus = {
      {"truncated.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n"},
      {"wrong_counts.off", "OFF\n3 5 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"},
      {"index_out_of_range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"},
      {"nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n"},
      {"inf.obj", "v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n"},
      {"empty.off", "OFF\n0 0 0\n"},
      {"zero_bytes.ply", ""},
      {"garbage.stl", std::string("\x01\x02\xff\xfe garbage \x00\x13", 16)},
      {"zero.off.gz", ""},
      {"corrupt.off.gz", std::string("\x1f\x8b\x08\x00\x00\x00\x00\x00\x00\x03garbage-garbage", 25)},
      {"unknown.xyz123", "hello"},
  };
  for (const auto& [name, content] : corpus) write_text(dir / name, content);
  fs::create_directories(dir / "folder.off");
  std::vector<std::string> names;
  for (const auto& entry : corpus) names.push_back(entry.first);
  names.push_back("folder.off");
  names.push_back("missing.off");
  for (const std::string& name : names) {
    Result r = run("info " + q(dir / name), dir);
    EXPECT_EQ(r.code, 3) << name << ": " << r.err;
    EXPECT_NE(r.err.find(name), std::string::npos) << name << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << name << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << name;
  }
}

}  // namespace
}  // namespace topomatch
