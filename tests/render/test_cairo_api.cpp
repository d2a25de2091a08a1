#include <gtest/gtest.h>

#include <string>

#include "common/error.h"
#include "loaded_libraries.h"
#include "render/cairo_api.h"

namespace topomatch {
namespace {

using testing::is_loaded;

TEST(RenderCairo, LoadsOnFirstUseAndResolvesEveryEntryPoint) {
  // The test binary does not link libcairo: it is mapped only once asked for.
  // (gtest runs this test first in this file; other files' tests draw.)
  if (!is_loaded("libcairo.so")) {
    const CairoApi& api = cairo();
    EXPECT_TRUE(is_loaded("libcairo.so"));
    EXPECT_NE(api.cairo_create, nullptr);
  }
  const CairoApi& api = cairo();
#define TOPOMATCH_CAIRO_CHECK(name) EXPECT_NE(api.name, nullptr) << #name;
  TOPOMATCH_CAIRO_FUNCTIONS(TOPOMATCH_CAIRO_CHECK)
#undef TOPOMATCH_CAIRO_CHECK
  // Loaded once: every call returns the same table, and loading again finds
  // the same library.
  EXPECT_EQ(&cairo(), &cairo());
  EXPECT_EQ(load_cairo(cairo_library).cairo_show_text, cairo().cairo_show_text);
}

TEST(RenderCairo, MissingLibraryIsAnInputErrorNamingIt) {
  try {
    load_cairo("libtopomatch-no-such-cairo.so.2");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("libtopomatch-no-such-cairo.so.2"), std::string::npos) << what;
    EXPECT_NE(what.find("libcairo2"), std::string::npos) << what;
  }
}

TEST(RenderCairo, LibraryWithoutTheEntryPointsIsAnInputErrorNamingTheSymbol) {
  // zlib is installed wherever topomatch builds (the mesh layer reads .gz) and
  // has no cairo symbols.
  try {
    load_cairo("libz.so.1");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("libz.so.1"), std::string::npos) << what;
    EXPECT_NE(what.find("cairo_arc"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace topomatch
