#include <gtest/gtest.h>

#include <string>

#include "common/error.h"
#include "loaded_libraries.h"
#include "render/osmesa.h"

namespace topomatch {
namespace {

using testing::is_loaded;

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
  // zlib is installed wherever topomatch builds (the mesh layer reads .gz) and
  // has no OSMesa symbols.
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
