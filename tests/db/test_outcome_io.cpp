// Index results as bytes (db/outcome_io.h) and the checks a driver makes
// before it commits one (db/index.h's check_record).

#include <gtest/gtest.h>

#include <tuple>

#include "common/error.h"
#include "db/outcome_io.h"
#include "mesh/generate.h"
#include "mesh/io.h"
#include "testing/testing.h"

namespace topomatch {
namespace {

namespace fs = std::filesystem;

IndexOptions small_options() {
  IndexOptions o;
  o.d2.pairs = 1u << 12;
  o.pipeline.rnum = 4;
  return o;
}

IndexOutcome built_torus(const IndexOptions& o) {
  const fs::path file = testing::scratch_dir() / "outcome_torus.off";
  save_mesh(file, make_torus(1, 0.3, 24, 10));
  return run_index_task({file, "", false}, o);
}

TEST(OutcomeIo, EveryFieldSurvivesTheRoundTrip) {
  const IndexOutcome a = built_torus(small_options());
  ASSERT_TRUE(a.record.ok) << a.record.error;
  const IndexOutcome b = decode_index_outcome(encode_index_outcome(a));
  EXPECT_EQ(b.skipped, a.skipped);
  EXPECT_EQ(b.repaired, a.repaired);
  const ModelRecord &x = a.record, &y = b.record;
  EXPECT_EQ(std::tie(y.path, y.name, y.hash, y.size, y.ok, y.error, y.rnodes, y.build_ms),
            std::tie(x.path, x.name, x.hash, x.size, x.ok, x.error, x.rnodes, x.build_ms));
  EXPECT_EQ(y.stats, x.stats);
  EXPECT_EQ(y.mrg, x.mrg);
  EXPECT_EQ(y.d2, x.d2);
  EXPECT_EQ(y.search_sums, x.search_sums);
  EXPECT_EQ(y.search_mrg, x.search_mrg);
  check_record(y, database_params(small_options()), small_options());
}

TEST(OutcomeIo, TruncatedFlippedOrFutureBytesAreRefused) {
  const std::vector<std::byte> bytes = encode_index_outcome(built_torus(small_options()));
  for (std::size_t n : {std::size_t(0), std::size_t(8), std::size_t(40), bytes.size() / 2, bytes.size() - 1})
    EXPECT_THROW(decode_index_outcome(std::span(bytes).first(n)), InputError) << n;
  for (std::size_t at : {std::size_t(9), bytes.size() / 3, bytes.size() - 2}) {
    std::vector<std::byte> flipped = bytes;
    flipped[at] ^= std::byte{0x10};
    EXPECT_THROW(decode_index_outcome(flipped), InputError) << at;
  }
  std::vector<std::byte> longer = bytes;
  longer.insert(longer.end() - 4, std::byte{0});
  EXPECT_THROW(decode_index_outcome(longer), InputError);
}

TEST(OutcomeIo, CheckRecordRefusesOtherParametersAndMissingDescriptors) {
  const IndexOutcome built = built_torus(small_options());
  IndexOptions other = small_options();
  other.pipeline.rnum = 5;
  EXPECT_THROW(check_record(built.record, database_params(other), other), InputError);
  IndexOptions mrg_only = small_options();
  mrg_only.build_d2 = false;
  EXPECT_THROW(check_record(built.record, database_params(mrg_only), mrg_only), InputError);
  ModelRecord failed = failed_record("/x/broken.off", "/x/broken.off: the build process died");
  EXPECT_EQ(failed.name, "broken");
  check_record(failed, database_params(small_options()), small_options());
  failed.mrg = built.record.mrg;
  EXPECT_THROW(check_record(failed, database_params(small_options()), small_options()), InputError);
}

}  // namespace
}  // namespace topomatch
