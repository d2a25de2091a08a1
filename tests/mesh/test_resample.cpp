// Resampling (paper 4.1, Figure 5): every edge <= p, conforming, nothing moves.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <utility>

#include "common/error.h"
#include "mesh/generate.h"
#include "mesh/io.h"
#include "mesh/resample.h"
#include "testing/testing.h"

namespace topomatch {
namespace {

std::map<std::pair<std::uint32_t, std::uint32_t>, int> edge_counts(const TriMesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> c;
  for (const Triangle& t : m.triangles)
    for (int k = 0; k < 3; ++k) ++c[std::minmax(t[k], t[(k + 1) % 3])];
  return c;
}

double longest_edge(const TriMesh& m) {
  double l = 0;
  for (auto [e, c] : edge_counts(m)) l = std::max(l, distance(m.positions[e.first], m.positions[e.second]));
  return l;
}

double min_angle(const TriMesh& m) {
  double best = std::numbers::pi;
  for (const Triangle& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      Vec3 a = m.positions[t[(k + 1) % 3]] - m.positions[t[k]], b = m.positions[t[(k + 2) % 3]] - m.positions[t[k]];
      best = std::min(best, std::acos(std::clamp(dot(a, b) / (norm(a) * norm(b)), -1.0, 1.0)));
    }
  return best;
}

// No vertex lies strictly inside an edge it is not an end of (a T-junction).
bool has_t_junction(const TriMesh& m) {
  for (auto [e, c] : edge_counts(m)) {
    const Vec3 &a = m.positions[e.first], &b = m.positions[e.second];
    for (std::uint32_t w = 0; w < m.vertex_count(); ++w) {
      if (w == e.first || w == e.second) continue;
      Vec3 ab = b - a, aw = m.positions[w] - a;
      double t = dot(aw, ab) / dot(ab, ab);
      if (t > 1e-9 && t < 1 - 1e-9 && norm(aw - ab * t) < 1e-12 * norm(ab)) return true;
    }
  }
  return false;
}

// A strip of long, skinny triangles like those of CAD models.
TriMesh skinny_strip() {
  TriMesh m;
  for (int i = 0; i <= 4; ++i) {
    m.positions.push_back({0.25 * i, 0, 0});
    m.positions.push_back({0.25 * i, 4.0, 0.1 * i});
  }
  for (std::uint32_t i = 0; i < 4; ++i) {
    m.triangles.push_back(Triangle{2 * i, 2 * i + 2, 2 * i + 3});
    m.triangles.push_back(Triangle{2 * i, 2 * i + 3, 2 * i + 1});
  }
  return m;
}

TEST(Resample, ClosedMeshStaysClosedAndEveryEdgeShort) {
  TriMesh in = make_genus_surface(2, 20);
  const double p = 0.5 * longest_edge(in);
  ResampleResult r = resample(in, {p, 1'000'000});
  EXPECT_FALSE(r.budget_exhausted);
  EXPECT_LE(longest_edge(r.mesh), p);
  EXPECT_DOUBLE_EQ(r.longest_edge, longest_edge(r.mesh));
  EXPECT_GT(r.added_vertices, 0u);
  EXPECT_EQ(r.mesh.vertex_count(), in.vertex_count() + r.added_vertices);
  for (std::size_t v = 0; v < in.vertex_count(); ++v) EXPECT_EQ(r.mesh.positions[v], in.positions[v]);
  EXPECT_NEAR(surface_area(r.mesh), surface_area(in), 1e-9 * surface_area(in));
  // Still closed, oriented, genus 2: V - E + F = -2.
  auto ec = edge_counts(r.mesh);
  for (auto [e, c] : ec) EXPECT_EQ(c, 2);
  std::set<std::pair<std::uint32_t, std::uint32_t>> directed;
  for (const Triangle& t : r.mesh.triangles)
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(directed.insert({t[k], t[(k + 1) % 3]}).second);
  EXPECT_EQ(long(r.mesh.vertex_count()) - long(ec.size()) + long(r.mesh.triangle_count()), -2);
}

TEST(Resample, SkinnyTrianglesAreSplitConformingWithBoundedAngles) {
  TriMesh in = skinny_strip();
  const double before = min_angle(in);
  ResampleResult r = resample(in, {0.2, 100'000});
  EXPECT_LE(longest_edge(r.mesh), 0.2);
  EXPECT_FALSE(has_t_junction(r.mesh));
  EXPECT_GE(min_angle(r.mesh), before / 2);  // longest-edge refinement keeps angles bounded
  EXPECT_NEAR(surface_area(r.mesh), surface_area(in), 1e-12 * surface_area(in));
  // Boundary edges stay boundary, interior ones stay shared by two triangles.
  int boundary = 0;
  for (auto [e, c] : edge_counts(r.mesh)) {
    EXPECT_LE(c, 2);
    boundary += c == 1;
  }
  double perimeter = 0;
  for (auto [e, c] : edge_counts(r.mesh))
    if (c == 1) perimeter += distance(r.mesh.positions[e.first], r.mesh.positions[e.second]);
  // Bottom side 1, top polyline 4 * |(0.25, 0, 0.1)|, long sides 4 and |(0, 4, 0.4)|.
  const double expected = 1.0 + 4 * std::sqrt(0.0725) + 4.0 + std::sqrt(16.16);
  EXPECT_NEAR(perimeter, expected, 1e-9);
  EXPECT_GT(boundary, 4);
}

TEST(Resample, NonManifoldFinEdgeIsSplitInEveryTriangle) {
  // Three triangles on one edge (0, 1) of length 4.
  TriMesh in;
  in.positions = {{0, 0, 0}, {4, 0, 0}, {2, 1, 0}, {2, -1, 0}, {2, 0, 1}};
  in.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  ResampleResult r = resample(in, {1.0, 10'000});
  EXPECT_LE(longest_edge(r.mesh), 1.0);
  EXPECT_FALSE(has_t_junction(r.mesh));
  int fins = 0;
  for (auto [e, c] : edge_counts(r.mesh)) {
    EXPECT_LE(c, 3);
    if (c == 3) {
      ++fins;
      EXPECT_EQ(r.mesh.positions[e.first][1], 0);  // on the original fin edge
      EXPECT_EQ(r.mesh.positions[e.second][2], 0);
    }
  }
  EXPECT_GE(fins, 4);  // the fin edge of length 4 is now at least 4 shared pieces
}

TEST(Resample, AlreadyFineMeshIsUnchanged) {
  TriMesh in = make_icosphere(2);
  ResampleResult r = resample(in, {1.0, 100});
  EXPECT_EQ(r.passes, 0u);
  EXPECT_EQ(r.mesh.positions, in.positions);
  EXPECT_EQ(r.mesh.triangles, in.triangles);
  EXPECT_FALSE(r.budget_exhausted);
}

TEST(Resample, BudgetStopsDeterministically) {
  TriMesh in = make_icosphere(1);
  ResampleOptions o{0.01, 2000};
  ResampleResult a = resample(in, o), b = resample(in, o);
  EXPECT_TRUE(a.budget_exhausted);
  EXPECT_LE(a.mesh.vertex_count(), 2000u);
  EXPECT_GT(a.mesh.vertex_count(), 500u);  // it did refine up to the budget
  EXPECT_GT(a.longest_edge, 0.01);
  EXPECT_EQ(a.mesh.positions, b.mesh.positions);
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
  EXPECT_FALSE(has_t_junction(a.mesh));
}

TEST(Resample, ThresholdFollowsBaseRadius) {
  TriMesh s = make_icosphere(3);
  EXPECT_NEAR(resample_threshold(s, 1.0), std::sqrt(0.005 * surface_area(s)), 1e-15);
  EXPECT_NEAR(resample_threshold(s), kResampleFactor * std::sqrt(0.005 * surface_area(s)), 1e-15);
  EXPECT_THROW(resample_threshold(s, 0), InputError);
  EXPECT_THROW(resample_threshold(TriMesh{}), InputError);
}

TEST(Resample, BadInput) {
  TriMesh in = make_icosphere(0);
  EXPECT_THROW(resample(in, {0, 100}), InputError);
  EXPECT_THROW(resample(in, {std::nan(""), 100}), InputError);
  TriMesh bad = in;
  bad.triangles[3][2] = 99;
  EXPECT_THROW(resample(bad, {1, 100}), InputError);
  bad = in;
  bad.positions[5][1] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(resample(bad, {1, 100}), InputError);
  TriMesh degenerate = in;
  degenerate.triangles.push_back(Triangle{1, 1, 2});
  ResampleResult r = resample(degenerate, {0.5, 10'000});
  EXPECT_EQ(r.dropped_triangles, 1u);
  EXPECT_LE(longest_edge(r.mesh), 0.5);
}

// The recommended factor on real meshes (docs/preprocessing.md): the long,
// skinny triangles of a CAD model are split; a dense scanned mesh barely grows.
TEST(Resample, RecommendedFactorOnRealMeshes) {
  TOPOMATCH_REQUIRE_SHARED_DATA(data);
  TriMesh cad = load_mesh(data / "models" / "fandisk.obj.gz");
  const double p = resample_threshold(cad);
  ResampleResult r = resample(cad, {p, 1'000'000});
  EXPECT_FALSE(r.budget_exhausted);
  EXPECT_LE(r.longest_edge, p);
  EXPECT_GT(r.mesh.vertex_count(), cad.vertex_count() * 5 / 4);
  TriMesh scan = load_mesh(data / "watertight-train" / "109.off.gz");  // 10,301 vertices
  ResampleResult s = resample(scan, {resample_threshold(scan), 1'000'000});
  EXPECT_LE(s.longest_edge, resample_threshold(scan));
  EXPECT_LT(s.mesh.vertex_count(), scan.vertex_count() * 21 / 20);
}

}  // namespace
}  // namespace topomatch
