// Closing small holes (mesh/holes.h): the closed result is a closed, oriented
// surface with the input's elements first; long rims and pinched boundaries
// stay open; a closed mesh is left as it is.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "mesh/generate.h"
#include "mesh/holes.h"
#include "mesh/mesh.h"
#include "testing/testing.h"

namespace topomatch {
namespace {

// Removes the triangles within `radius` of `centre` (by their first corner).
TriMesh without_patch(const TriMesh& m, const Vec3& centre, double radius) {
  TriMesh out = m;
  std::erase_if(out.triangles, [&](const Triangle& t) { return distance(m.positions[t[0]], centre) < radius; });
  return out;
}

TEST(Holes, TwoSmallHolesOfASphereAreClosedAndTheInputComesFirst) {
  const TriMesh sphere = make_icosphere(3);
  TriMesh holed = without_patch(without_patch(sphere, {0, 0, 1}, 0.2), {1, 0, 0}, 0.25);
  ASSERT_LT(holed.triangle_count(), sphere.triangle_count());
  ASSERT_FALSE(testing::closed_and_oriented(holed));
  const TriMesh before = holed;
  const HoleFillResult r = fill_small_holes(holed, 0.05 * surface_area(sphere));
  EXPECT_EQ(r.filled, 2u);
  EXPECT_EQ(r.skipped, 0u);
  EXPECT_EQ(holed.vertex_count(), before.vertex_count() + 2);
  EXPECT_TRUE(std::equal(before.positions.begin(), before.positions.end(), holed.positions.begin()));
  EXPECT_TRUE(std::equal(before.triangles.begin(), before.triangles.end(), holed.triangles.begin()));
  EXPECT_TRUE(testing::closed_and_oriented(holed));
  // The fan over a small cap of the unit sphere: its area is close to the removed one.
  EXPECT_NEAR(surface_area(holed), surface_area(sphere), 0.02 * surface_area(sphere));
}

TEST(Holes, APatchLargerThanTheLimitStaysOpen) {
  TriMesh holed = without_patch(make_icosphere(3), {0, 0, 1}, 0.5);
  const TriMesh before = holed;
  const HoleFillResult r = fill_small_holes(holed, 0.5);  // the patch is about pi 0.5^2 = 0.79
  EXPECT_EQ(r.filled, 0u);
  EXPECT_EQ(r.skipped, 1u);
  EXPECT_EQ(holed.positions, before.positions);
  EXPECT_EQ(holed.triangles, before.triangles);
}

TEST(Holes, AClosedMeshIsUnchanged) {
  TriMesh torus = make_torus(1.0, 0.4, 24, 12);
  const TriMesh before = torus;
  const HoleFillResult r = fill_small_holes(torus, 100.0);
  EXPECT_EQ(r.filled + r.skipped, 0u);
  EXPECT_EQ(torus.triangles, before.triangles);
}

TEST(Holes, ABoundaryPinchedAtAVertexStaysOpen) {
  // Two triangles of a fan removed on both sides of a vertex leave it on two
  // holes: its two outgoing boundary edges make either loop ambiguous.
  TriMesh m = make_icosphere(2);
  const std::uint32_t v = 0;
  std::vector<std::size_t> around;
  for (std::size_t t = 0; t < m.triangle_count(); ++t)
    if (std::find(m.triangles[t].begin(), m.triangles[t].end(), v) != m.triangles[t].end()) around.push_back(t);
  ASSERT_GE(around.size(), 5u);
  // Remove two triangles around v that share no edge: v then has two boundary
  // edges leaving it.
  std::size_t second = around.size();
  for (std::size_t i = 1; i < around.size() && second == around.size(); ++i) {
    std::set<std::uint32_t> a(m.triangles[around[0]].begin(), m.triangles[around[0]].end());
    int shared = 0;
    for (std::uint32_t x : m.triangles[around[i]]) shared += a.count(x) ? 1 : 0;
    if (shared == 1) second = i;
  }
  ASSERT_LT(second, around.size());
  const Triangle t0 = m.triangles[around[0]], t1 = m.triangles[around[second]];
  std::erase_if(m.triangles, [&](const Triangle& t) { return t == t0 || t == t1; });
  const TriMesh before = m;
  const HoleFillResult r = fill_small_holes(m, 100.0);
  EXPECT_EQ(r.filled, 0u);
  EXPECT_GE(r.skipped, 1u);
  EXPECT_EQ(m.triangles, before.triangles);
}

}  // namespace
}  // namespace topomatch
