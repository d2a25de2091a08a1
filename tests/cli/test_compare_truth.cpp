// topomatch compare A B --truth MAP: the correspondence accuracy per level,
// as a table and in JSON; bad maps and MRG inputs exit non-zero with a message.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

#include "cli/cli_run.h"
#include "mesh/generate.h"
#include "mesh/io.h"
#include "testing/testing.h"

namespace fs = std::filesystem;

namespace topomatch {
namespace {

using testing::q;

TEST(CompareTruth, ReportsEveryLevelInTextAndJson) {
  const fs::path dir = testing::scratch_dir();
  save_mesh(dir / "a.off", make_limbs(4));
  std::ofstream(dir / "id.map") << "# topomatch vertex map 1\nidentity\n";
  const std::string a = q(dir / "a.off");
  const auto text = testing::run_topomatch("compare " + a + " " + a + " --truth " + q(dir / "id.map"), dir);
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("random same-range"), std::string::npos);
  const auto json = testing::run_topomatch("compare --json " + a + " " + a + " --truth " + q(dir / "id.map"), dir);
  ASSERT_EQ(json.code, 0) << json.err;
  const nlohmann::json j = nlohmann::json::parse(json.out);
  ASSERT_EQ(j["truth"]["levels"].size(), j["made_with"]["mrg"]["rnum"].get<std::size_t>());
  EXPECT_GE(j["truth"]["levels"].size(), 6u);
  for (const auto& level : j["truth"]["levels"]) EXPECT_NEAR(level["accuracy"].get<double>(), 1.0, 1e-12);
  EXPECT_TRUE(j.contains("made_with"));
}

TEST(CompareTruth, BadMapsAndMrgInputsFailWithAMessage) {
  const fs::path dir = testing::scratch_dir();
  save_mesh(dir / "a.off", make_limbs(3));
  std::ofstream(dir / "bad.map") << "0 1\n";
  const std::string a = q(dir / "a.off");
  const auto bad = testing::run_topomatch("compare " + a + " " + a + " --truth " + q(dir / "bad.map"), dir);
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.err.find("bad.map: line 1: not a vertex map"), std::string::npos) << bad.err;
  ASSERT_EQ(testing::run_topomatch("mrg " + a + " -o " + q(dir / "a.tmrg"), dir).code, 0);
  std::ofstream(dir / "id.map") << "# topomatch vertex map 1\nidentity\n";
  const auto mrg =
      testing::run_topomatch("compare " + q(dir / "a.tmrg") + " " + a + " --truth " + q(dir / "id.map"), dir);
  EXPECT_NE(mrg.code, 0);
  EXPECT_NE(mrg.err.find("needs the mesh files"), std::string::npos) << mrg.err;
}

}  // namespace
}  // namespace topomatch
