#include <gtest/gtest.h>

#include <link.h>

#include <string>

#include "common/error.h"
#include "render/osmesa.h"

namespace topomatch {
namespace {

// Whether a shared object whose path contains `part` is mapped into this process.
bool is_loaded(const std::string& part) {
  struct Query {
    const std::string* part;
    bool found = false;
  } query{&part};
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void* data) {
        auto* q = static_cast<Query*>(data);
        if (info->dlpi_name && std::string(info->dlpi_name).find(*q->part) != std::string::npos) q->found = true;
        return 0;
      },
      &query);
  return query.found;
}

TEST(RenderOsMesa, LoadsOnFirstUseAndResolvesEveryEntryPoint) {
  // The test binary does not link libOSMesa: it is mapped only once asked for.
  // (gtest runs this test first in this file; other files' tests draw.)
  if (!is_loaded("libOSMesa")) {
    const OsMesaApi& api = osmesa();
    EXPECT_TRUE(is_loaded("libOSMesa"));
    EXPECT_NE(api.OSMesaCreateContextExt, nullptr);
    EXPECT_NE(api.glVertex3d, nullptr);
    EXPECT_NE(api.glFinish, nullptr);
  }
  // Loaded once: every call returns the same table.
  EXPECT_EQ(&osmesa(), &osmesa());
  EXPECT_EQ(load_osmesa(osmesa_library).glBegin, osmesa().glBegin);
}

TEST(RenderOsMesa, MissingLibraryIsAnInputErrorNamingIt) {
  try {
    load_osmesa("libtopomatch-no-such-osmesa.so.8");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("libtopomatch-no-such-osmesa.so.8"), std::string::npos) << what;
    EXPECT_NE(what.find("libosmesa6"), std::string::npos) << what;
  }
}

TEST(RenderOsMesa, LibraryWithoutTheEntryPointsIsAnInputErrorNamingTheSymbol) {
  // zlib is loaded anyway (mesh layer) and has no OSMesa symbols.
  try {
    load_osmesa("libz.so.1");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("libz.so.1"), std::string::npos) << what;
    EXPECT_NE(what.find("OSMesaCreateContextExt"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace topomatch
