#include "render/cairo_api.h"

#include "common/dynamic_library.h"

namespace topomatch {

CairoApi load_cairo(const std::string& library) {
  // Never closed: cairo and fontconfig keep process-wide caches.
  const std::string context = "render", hint = ", so it is not a usable cairo";
  void* handle = open_library(library, context, "; pictures need cairo (Debian package libcairo2)");
  CairoApi api;
  TOPOMATCH_CAIRO_FUNCTIONS(TOPOMATCH_RESOLVE_ENTRY_POINT)
  return api;
}

const CairoApi& cairo() {
  static const CairoApi api = load_cairo(cairo_library);
  return api;
}

}  // namespace topomatch
