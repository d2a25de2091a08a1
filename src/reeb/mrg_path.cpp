#include <system_error>

#include "reeb/mrg_io.h"

namespace topomatch {

bool is_mrg_file(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  if (ext == ".tmrg" || ext == ".json") return true;
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec) && looks_like_mrg_file(path);
}

}  // namespace topomatch
