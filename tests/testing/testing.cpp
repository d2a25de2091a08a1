#include "testing/testing.h"

#include <cstdlib>
#include <system_error>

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

}  // namespace topomatch::testing
