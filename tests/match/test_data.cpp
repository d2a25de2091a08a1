// SIM on real MRGs of SHREC watertight-train (skipped without ../shared/data).
// Building an MRG takes about a second, so by default one model per class is
// built (a quarter of that under a sanitizer); with TOPOMATCH_MRG_CACHE
// naming a folder of <id>.tmrg files (bench_match writes them) every model
// found there is checked as well.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "common/sanitizers.h"
#include "match/match.h"
#include "match/reference.h"
#include "reeb/mrg_io.h"
#include "reeb/pipeline.h"
#include "testing/testing.h"

namespace topomatch {
namespace {

namespace fs = std::filesystem;

#if TOPOMATCH_ASAN || TOPOMATCH_TSAN
constexpr std::uint32_t class_step = 4;  // 5 of the 20 classes
#else
constexpr std::uint32_t class_step = 1;
#endif

struct Collection {
  std::vector<std::string> names;
  std::vector<Mrg> mrgs;
};

// Built once per test executable.
const Collection& collection(const fs::path& data) {
  static const Collection c = [&] {
    Collection out;
    const fs::path dir = data / "watertight-train";
    PipelineOptions options;
    options.keep_parts = false;
    for (std::uint32_t cls = 0; cls < 20; cls += class_step) {
      const fs::path file = dir / (std::to_string(20 * cls + 1) + ".off.gz");
      if (!fs::exists(file)) continue;
      out.names.push_back(file.filename().string());
      out.mrgs.push_back(build_mrg_from_file(file, options).mrg);
    }
    if (const char* cache = std::getenv("TOPOMATCH_MRG_CACHE"); cache && fs::is_directory(cache)) {
      std::vector<fs::path> files;
      for (const auto& e : fs::directory_iterator(cache))
        if (e.path().extension() == ".tmrg") files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) {
        out.names.push_back(f.filename().string());
        out.mrgs.push_back(load_mrg(f));
      }
    }
    return out;
  }();
  return c;
}

TEST(MatchData, SelfSimilarityIsOneOnWatertightModels) {
  TOPOMATCH_REQUIRE_SHARED_DATA(data);
  const Collection& c = collection(data);
  ASSERT_FALSE(c.mrgs.empty());
  MatchScratch scratch;
  for (std::size_t i = 0; i < c.mrgs.size(); ++i) {
    const PreparedMrg p(c.mrgs[i], c.names[i]);
    EXPECT_NEAR(similarity(p, p, {}, scratch), 1.0, 1e-12) << c.names[i];
  }
}

TEST(MatchData, PairsAreBoundedSymmetricAndConsistent) {
  TOPOMATCH_REQUIRE_SHARED_DATA(data);
  const Collection& c = collection(data);
  const std::size_t n = std::min<std::size_t>(c.mrgs.size(), 20 / class_step);
  std::size_t matched_below_coarse = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const MatchResult rs = match(c.mrgs[i], c.mrgs[j]);
      const MatchResult sr = match(c.mrgs[j], c.mrgs[i]);
      EXPECT_GE(rs.similarity, 0.0);
      EXPECT_LE(rs.similarity, 1.0);
      EXPECT_EQ(rs.similarity, sr.similarity) << c.names[i] << " " << c.names[j];
      ASSERT_EQ(rs.pairs.size(), sr.pairs.size());
      for (std::size_t k = 0; k < rs.pairs.size(); ++k) EXPECT_EQ(rs.pairs[k].r_nodes, sr.pairs[k].s_nodes);
      if ((i + j) % 5 == 0) {
        EXPECT_EQ(testing::check_match(c.mrgs[i], c.mrgs[j], rs, 0.5), "");
      }
      matched_below_coarse += rs.pairs.size() > c.mrgs[i].rnum();
    }
  }
  EXPECT_GT(matched_below_coarse, 0u);
}

}  // namespace
}  // namespace topomatch
