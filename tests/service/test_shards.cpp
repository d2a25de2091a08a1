// The service over two shards read as one (ServiceOptions::more_databases):
// it answers searches as over the merged database, and says which shard
// holds each result.

#include <gtest/gtest.h>

#include "service/service_fixture.h"
#include "testing/testing.h"

namespace fs = std::filesystem;
using namespace topomatch;
using namespace topomatch::testing;

TEST(ServiceShards, TwoShardsAnswerASearchAsTheMergedDatabase) {
  const ServiceData& data = service_data();
  const fs::path dir = scratch_dir();
  IndexOptions index;
  index.pipeline = service_pipeline();
  std::vector<fs::path> first, second;
  for (int i = 1; i <= 8; ++i) (i <= 3 ? first : second).push_back(data.dir / (std::to_string(i) + ".off"));
  api::index_database(dir / "a.db", first, index);
  api::index_database(dir / "b.db", second, index);
  api::merge_shards(dir / "merged.db", {dir / "a.db", dir / "b.db"});

  service::ServiceOptions o = test_options(dir / "a.db");
  o.more_databases = {dir / "b.db"};
  service::Service shards(o);
  shards.start();
  service::Service merged(test_options(dir / "merged.db"));
  merged.start();
  EXPECT_EQ(get(shards.port(), "/api/health").json()["models"], 8);
  for (const char* name : {"1", "5", "8"}) {
    const Reply over_shards = get(shards.port(), std::string("/api/search?model=") + name + "&k=5");
    const Reply over_merged = get(merged.port(), std::string("/api/search?model=") + name + "&k=5");
    ASSERT_EQ(over_shards.status, 200) << over_shards.body;
    ASSERT_EQ(over_merged.status, 200) << over_merged.body;
    const nlohmann::json a = over_shards.json()["results"], b = over_merged.json()["results"];
    ASSERT_EQ(a.size(), 5u);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i]["name"], b[i]["name"]);
      EXPECT_EQ(a[i]["similarity"], b[i]["similarity"]);
      const int model = std::stoi(a[i]["name"].get<std::string>());
      EXPECT_EQ(a[i]["database"], (dir / (model <= 3 ? "a.db" : "b.db")).string());
    }
    EXPECT_EQ(over_shards.json()["database"].size(), 2u);
  }
  shards.stop();
  merged.stop();
}
