#include "render/osmesa.h"

#include "common/dynamic_library.h"

namespace topomatch {

OsMesaApi load_osmesa(const std::string& library) {
  // Never closed: Mesa keeps process-wide state.
  void* handle = open_library(library, "render", "; pictures need Mesa's off-screen renderer (Debian package libosmesa6)");
  OsMesaApi api;
#define TOPOMATCH_OSMESA_RESOLVE(name) resolve_symbol(api.name, handle, #name, library, "render", ", so it is not a usable OSMesa");
  TOPOMATCH_OSMESA_FUNCTIONS(TOPOMATCH_OSMESA_RESOLVE)
#undef TOPOMATCH_OSMESA_RESOLVE
  return api;
}

const OsMesaApi& osmesa() {
  static const OsMesaApi api = load_osmesa(osmesa_library);
  return api;
}

}  // namespace topomatch
