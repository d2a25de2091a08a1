// libFuzzer target: the binary and JSON MRG readers must reject any input with
// InputError and never crash, hang or leak.

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <span>
#include <string_view>

#include "common/error.h"
#include "reeb/mrg_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto bytes = std::as_bytes(std::span(data, size));
  try {
    topomatch::Mrg mrg = topomatch::decode_mrg(bytes, "fuzz");
    // Whatever is accepted must encode again to the same length, plus the
    // parameters older versions lack: version 1 input is written 8 (denoise)
    // + 4 (area_bins) + 32 (scalar function, height axis, attributes) + 8
    // (fill_holes) bytes longer, version 2 44, version 3 40 and version 4 8.
    static constexpr std::size_t added_by_version[] = {0, 52, 44, 40, 8, 0};
    static_assert(std::size(added_by_version) == topomatch::mrg_format_version + 1);
    const std::size_t added = added_by_version[data[8]];
    if (topomatch::encode_mrg(mrg, mrg.has_parts()).size() != size + added) __builtin_trap();
  } catch (const topomatch::InputError&) {}
  try {
    topomatch::mrg_from_json(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz");
  } catch (const topomatch::InputError&) {}
  return 0;
}
