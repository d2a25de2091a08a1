#pragma once
// Shared test helpers: where ../shared/data is, scratch folders, mesh checks.

#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <string>

#include "mesh/mesh.h"

namespace topomatch::testing {

/// ../shared/data beside the source tree, or TOPOMATCH_SHARED_DATA if set;
/// nullopt when absent (a user's clone has none).
std::optional<std::filesystem::path> shared_data_dir();

/// A fresh, empty folder under the system temp dir, unique to this test.
std::filesystem::path scratch_dir();

/// True when every directed edge of m's triangles occurs once and its reverse
/// once: closed, edge-manifold and consistently oriented over the used vertices.
bool closed_and_oriented(const TriMesh& m);

}  // namespace topomatch::testing

/// Skips the current test with a message when ../shared/data is absent;
/// otherwise defines `data` as its path.
#define TOPOMATCH_REQUIRE_SHARED_DATA(data)                                        \
  auto data##_opt = ::topomatch::testing::shared_data_dir();                       \
  if (!data##_opt) GTEST_SKIP() << "../shared/data not found; skipping data test"; \
  const std::filesystem::path data = *data##_opt
