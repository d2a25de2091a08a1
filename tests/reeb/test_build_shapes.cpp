// build_mrg with the height function on the generated shapes of mesh/generate.h.

#include <gtest/gtest.h>

#include "mesh/generate.h"
#include "reeb/build.h"
#include "reeb/test_build_util.h"

namespace topomatch {
namespace {

using test::cycle_rank;
using test::height_mu;
using test::level_size;

TEST(BuildShapes, CappedCylinderAlongItsAxisIsAPath) {
  const TriMesh capsule = make_capped_cylinder(0.5, 2.0, 32);
  const Mrg mrg = build_mrg(capsule, height_mu(capsule, 2));
  validate_mrg(mrg);
  for (std::uint32_t level = 0; level < 7; ++level) {
    EXPECT_EQ(level_size(mrg, level), 1u << level) << "level " << level;
    EXPECT_EQ(cycle_rank(mrg, level), 0) << "level " << level;
  }
}

TEST(BuildShapes, CappedCylinderAcrossItsAxisIsAPathToo) {
  const TriMesh capsule = make_capped_cylinder(0.5, 2.0, 32);
  const Mrg mrg = build_mrg(capsule, height_mu(capsule, 0));
  validate_mrg(mrg);
  for (std::uint32_t level = 0; level < 7; ++level) EXPECT_EQ(cycle_rank(mrg, level), 0) << "level " << level;
}

TEST(BuildShapes, GenusSurfaceAlongItsChainHasOneLoopPerHole) {
  for (unsigned genus = 1; genus <= 3; ++genus) {
    const TriMesh surface = make_genus_surface(genus, 32);
    const Mrg mrg = build_mrg(surface, height_mu(surface, 0));
    validate_mrg(mrg);
    EXPECT_EQ(cycle_rank(mrg, 6), static_cast<long>(genus)) << "genus " << genus;
    EXPECT_EQ(level_size(mrg, 0), 1u);
  }
}

TEST(BuildShapes, GenusSurfaceStandingUpHasOneLoopPerHole) {
  const TriMesh surface = make_genus_surface(2, 32);
  const Mrg mrg = build_mrg(surface, height_mu(surface, 1));
  validate_mrg(mrg);
  EXPECT_EQ(cycle_rank(mrg, 6), 2);
}

}  // namespace
}  // namespace topomatch
