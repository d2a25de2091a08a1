#include "descriptors/descriptor.h"

#include <fmt/format.h>

#include "common/error.h"

namespace topomatch {

const char* descriptor_name(Descriptor d) { return d == Descriptor::mrg ? "mrg" : "d2"; }

Descriptor parse_descriptor(const std::string& text) {
  if (text == "mrg") return Descriptor::mrg;
  if (text == "d2") return Descriptor::d2;
  throw InputError(fmt::format("unknown descriptor '{}' (expected mrg or d2)", text));
}

}  // namespace topomatch
