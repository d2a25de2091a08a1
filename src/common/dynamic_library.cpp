#include "common/dynamic_library.h"

#include <dlfcn.h>

#include "common/error.h"

namespace topomatch {

void* open_library(const std::string& library, const std::string& context, const std::string& hint) {
  // RTLD_LOCAL: nothing else in the process sees the library's symbols.
  void* handle = dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = dlerror();
    throw InputError(context + ": cannot load " + library + " (" + (why ? why : "unknown reason") + ")" + hint);
  }
  return handle;
}

void* library_symbol(void* handle, const char* symbol, const std::string& library, const std::string& context,
                     const std::string& hint) {
  dlerror();
  void* address = dlsym(handle, symbol);
  if (!address) throw InputError(context + ": " + library + " has no symbol " + symbol + hint);
  return address;
}

}  // namespace topomatch
