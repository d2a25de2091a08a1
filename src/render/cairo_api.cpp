#include "render/cairo_api.h"

#include "common/dynamic_library.h"

namespace topomatch {

CairoApi load_cairo(const std::string& library) {
  // Never closed: cairo and fontconfig keep process-wide caches.
  void* handle = open_library(library, "render", "; pictures need cairo (Debian package libcairo2)");
  CairoApi api;
#define TOPOMATCH_CAIRO_RESOLVE(name) \
  resolve_symbol(api.name, handle, #name, library, "render", ", so it is not a usable cairo");
  TOPOMATCH_CAIRO_FUNCTIONS(TOPOMATCH_CAIRO_RESOLVE)
#undef TOPOMATCH_CAIRO_RESOLVE
  return api;
}

const CairoApi& cairo() {
  static const CairoApi api = load_cairo(cairo_library);
  return api;
}

}  // namespace topomatch
