#include <gtest/gtest.h>

#include "common/error.h"
#include "mesh/components.h"
#include "mesh/generate.h"

namespace topomatch {
namespace {

// b's vertices appended after a's, moved by `offset`.
TriMesh disjoint_union(const TriMesh& a, const TriMesh& b, const Vec3& offset) {
  TriMesh out = a;
  const auto base = static_cast<std::uint32_t>(a.vertex_count());
  for (const Vec3& p : b.positions) out.positions.push_back(p + offset);
  for (const Triangle& t : b.triangles) out.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  return out;
}

TEST(Components, SingleClosedMeshIsOneComponent) {
  const Components c = connected_components(make_icosphere(2));
  EXPECT_EQ(c.count, 1u);
  for (std::uint32_t id : c.vertex_component) EXPECT_EQ(id, 0u);
}

TEST(Components, DisjointGeneratedMeshesAreSeparated) {
  const TriMesh sphere = make_icosphere(1);
  const TriMesh torus = make_torus(2, 0.5, 12, 6);
  const TriMesh m = disjoint_union(disjoint_union(sphere, torus, {5, 0, 0}), sphere, {0, 5, 0});
  const Components c = connected_components(m);
  ASSERT_EQ(c.count, 3u);
  ASSERT_EQ(c.vertex_component.size(), m.vertex_count());
  const std::size_t s = sphere.vertex_count(), t = torus.vertex_count();
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    const std::uint32_t expected = v < s ? 0 : v < s + t ? 1 : 2;
    ASSERT_EQ(c.vertex_component[v], expected) << v;
  }
}

TEST(Components, IdsFollowTheSmallestVertexIndex) {
  // Component {0, 3, 4} is id 0, {1, 2, 5} id 1 although its triangle comes first;
  // the isolated vertex 6 is a component of its own.
  TriMesh m;
  m.positions.assign(7, Vec3{0, 0, 0});
  m.triangles = {{5, 2, 1}, {4, 3, 0}};
  const Components c = connected_components(m);
  EXPECT_EQ(c.count, 3u);
  EXPECT_EQ(c.vertex_component, (std::vector<std::uint32_t>{0, 1, 1, 0, 0, 1, 2}));
}

TEST(Components, ChainsMergeThroughSharedVertices) {
  // Triangles joined only through single shared vertices, listed in an order
  // that merges two partial components late.
  TriMesh m;
  m.positions.assign(9, Vec3{0, 0, 0});
  m.triangles = {{0, 1, 2}, {6, 7, 8}, {4, 5, 6}, {2, 3, 4}};
  EXPECT_EQ(connected_components(m).count, 1u);
}

TEST(Components, OutOfRangeIndexThrows) {
  TriMesh m;
  m.positions.assign(3, Vec3{0, 0, 0});
  m.triangles = {{0, 1, 3}};
  EXPECT_THROW(connected_components(m), InputError);
}

}  // namespace
}  // namespace topomatch
