// The HTTP service's request parsing (service/request.h) without a socket:
// the first byte picks the part, the rest is parameter lines ("name=value"),
// a JSON body, or an upload whose name is its first line. Uploads go to our
// own parsers (OFF, OBJ, PLY, STL, plain or gzip) unless TOPOMATCH_FUZZ_ASSIMP
// is set, as in fuzz_mesh_load: the system assimp runs in a forked child whose
// crashes libFuzzer's inherited handlers would report as ours.

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "service/request.h"

using namespace topomatch;
using namespace topomatch::service;

namespace {

Params lines_to_params(std::string_view text) {
  Params params;
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    const std::string_view line = text.substr(0, end);
    const std::size_t eq = line.find('=');
    params.emplace(std::string(line.substr(0, eq)),
                   eq == std::string_view::npos ? "" : std::string(line.substr(eq + 1)));
    if (end == std::string_view::npos) break;
    text.remove_prefix(end + 1);
  }
  return params;
}

// True if the upload name ends in one of our own parsers' extensions.
bool own_parser(std::string_view name) {
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (lower.size() > 3 && lower.ends_with(".gz")) lower.resize(lower.size() - 3);
  for (const char* ext : {".off", ".obj", ".ply", ".stl"})
    if (lower.ends_with(ext)) return true;
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  RequestLimits limits;
  limits.max_upload_bytes = 1 << 20;
  try {
    switch (data[0] % 4) {
      case 0:
        parse_match_request(params_to_json(lines_to_params(text)), limits);
        break;
      case 1:
        parse_match_request(parse_json_body(text, 1 << 20), limits);
        break;
      case 2:
        parse_page_request(params_to_json(lines_to_params(text)), limits);
        break;
      default: {
        const std::size_t end = text.find('\n');
        const std::string_view name = text.substr(0, end);
        const std::string_view bytes = end == std::string_view::npos ? "" : text.substr(end + 1);
        static const bool with_assimp = std::getenv("TOPOMATCH_FUZZ_ASSIMP") != nullptr;
        if (!with_assimp && !own_parser(name)) return 0;
        parse_upload({reinterpret_cast<const std::byte*>(bytes.data()), bytes.size()}, name, limits);
      }
    }
  } catch (const RequestError&) {
  } catch (const nlohmann::json::exception&) {}
  return 0;
}
