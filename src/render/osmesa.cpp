#include "render/osmesa.h"

#include <dlfcn.h>

#include <type_traits>

#include "common/error.h"

namespace topomatch {

OsMesaApi load_osmesa(const std::string& library) {
  // RTLD_LOCAL: nothing else in the process sees Mesa's symbols; never closed,
  // as Mesa keeps process-wide state.
  void* handle = dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = dlerror();
    throw InputError("render: cannot load " + library + " (" + (why ? why : "unknown reason") +
                     "); pictures need Mesa's off-screen renderer (Debian package libosmesa6)");
  }
  OsMesaApi api;
  auto resolve = [&](auto& slot, const char* name) {
    void* symbol = dlsym(handle, name);
    if (!symbol) throw InputError("render: " + library + " has no symbol " + name + ", so it is not a usable OSMesa");
    slot = reinterpret_cast<std::remove_reference_t<decltype(slot)>>(symbol);
  };
#define TOPOMATCH_OSMESA_RESOLVE(name) resolve(api.name, #name);
  TOPOMATCH_OSMESA_FUNCTIONS(TOPOMATCH_OSMESA_RESOLVE)
#undef TOPOMATCH_OSMESA_RESOLVE
  return api;
}

const OsMesaApi& osmesa() {
  static const OsMesaApi api = load_osmesa(osmesa_library);
  return api;
}

}  // namespace topomatch
