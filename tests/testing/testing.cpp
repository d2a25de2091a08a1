#include "testing/testing.h"

#include <cstdlib>
#include <map>
#include <system_error>
#include <utility>

#include <unistd.h>

namespace topomatch::testing {

std::optional<std::filesystem::path> shared_data_dir() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("TOPOMATCH_SHARED_DATA")) {
    if (fs::is_directory(env)) return fs::path(env);
  }
  fs::path candidate = fs::path(TOPOMATCH_SOURCE_DIR).parent_path() / "shared" / "data";
  if (fs::is_directory(candidate)) return candidate;
  return std::nullopt;
}

std::filesystem::path scratch_dir() {
  namespace fs = std::filesystem;
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "topomatch";
  fs::path dir = fs::temp_directory_path() / ("topomatch-test-" + std::to_string(::getpid()) + "-" + name);
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir);
  return dir;
}

bool closed_and_oriented(const TriMesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const Triangle& t : m.triangles)
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  for (const auto& [e, count] : directed)
    if (count != 1 || !directed.contains({e.second, e.first})) return false;
  return true;
}

}  // namespace topomatch::testing
