// Denoising by curvature flow (mesh/smooth.h): removes noise, keeps flat
// regions, and moves a surface by the same amount at any tessellation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "common/error.h"
#include "mesh/generate.h"
#include "fixtures/modify.h"
#include "mesh/smooth.h"

namespace topomatch {
namespace {

Vec3 centroid(const TriMesh& m) {
  Vec3 c{0, 0, 0};
  for (const Vec3& p : m.positions) c = c + p;
  return c * (1.0 / static_cast<double>(m.vertex_count()));
}

// Mean and standard deviation of the distance from the centroid.
std::pair<double, double> radius_stats(const TriMesh& m) {
  const Vec3 c = centroid(m);
  double sum = 0, sum2 = 0;
  for (const Vec3& p : m.positions) {
    const double r = distance(p, c);
    sum += r;
    sum2 += r * r;
  }
  const double n = static_cast<double>(m.vertex_count());
  const double mean = sum / n;
  return {mean, std::sqrt(std::max(0.0, sum2 / n - mean * mean))};
}

SmoothResult smooth(const TriMesh& m, double scale, std::uint32_t steps = 4) {
  SmoothOptions o;
  o.scale = scale;
  o.steps = steps;
  return smooth_mesh(m, o);
}

// An n x n grid in the plane through `origin` spanned by u and v, with the
// interior vertices moved inside the plane, so the triangles are irregular.
TriMesh jittered_plane(unsigned n, const Vec3& origin, const Vec3& u, const Vec3& v) {
  TriMesh m;
  for (unsigned i = 0; i <= n; ++i)
    for (unsigned j = 0; j <= n; ++j) {
      double a = i, b = j;
      if (i > 0 && i < n && j > 0 && j < n) {
        a += 0.3 * std::sin(1.7 * i + 2.3 * j);
        b += 0.3 * std::cos(2.9 * i - 1.1 * j);
      }
      m.positions.push_back(origin + u * a + v * b);
    }
  auto id = [n](unsigned i, unsigned j) { return static_cast<std::uint32_t>(i * (n + 1) + j); };
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

TEST(Smooth, NoisySphereGetsCloserToTheSphere) {
  const TriMesh sphere = make_icosphere(4);  // 2,562 vertices, edges ~0.08
  const TriMesh noisy = add_gaussian_noise(sphere, 0.02, 7);
  const auto [mean_before, spread_before] = radius_stats(noisy);
  ASSERT_GT(spread_before / mean_before, 0.015);
  const SmoothResult r = smooth(noisy, 0.1);
  const auto [mean_after, spread_after] = radius_stats(r.mesh);
  EXPECT_LT(spread_after / mean_after, 0.4 * spread_before / mean_before);
  EXPECT_EQ(r.fixed_vertices, 0u);
  EXPECT_GT(r.solver_iterations, 0u);
  // A sphere shrinks to about sqrt(R^2 - 2 h^2) = 0.990 under the flow.
  EXPECT_NEAR(mean_after, std::sqrt(1.0 - 2 * 0.1 * 0.1), 0.01);
  EXPECT_EQ(r.mesh.triangles, noisy.triangles);
}

TEST(Smooth, FlatRegionStaysInItsPlane) {
  // Irregular triangles in a tilted plane: the cotangent Laplacian of a linear
  // function vanishes inside, so interior vertices away from the rim do not
  // move (an umbrella operator would move them inside the plane); the rim
  // (natural boundary condition) moves inside the plane only.
  const Vec3 u{0.8, 0.6, 0.0}, v{-0.36, 0.48, 0.8}, origin{3, -2, 5};
  const Vec3 normal = cross(u, v);
  const TriMesh plane = jittered_plane(24, origin, u, v);
  const SmoothResult r = smooth(plane, 1.0);
  EXPECT_EQ(r.fixed_vertices, 0u);
  double off_plane = 0, centre_moved = 0, rim_moved = 0;
  for (std::size_t k = 0; k < plane.vertex_count(); ++k) {
    off_plane = std::max(off_plane, std::abs(dot(r.mesh.positions[k] - origin, normal)));
    const std::size_t i = k / 25, j = k % 25;
    const double moved = distance(plane.positions[k], r.mesh.positions[k]);
    if (i >= 8 && i <= 16 && j >= 8 && j <= 16) centre_moved = std::max(centre_moved, moved);
    if (i == 0 || i == 24 || j == 0 || j == 24) rim_moved = std::max(rim_moved, moved);
  }
  EXPECT_LT(off_plane, 1e-9);
  EXPECT_LT(centre_moved, 1e-3);
  EXPECT_GT(rim_moved, 0.05);
}

TEST(Smooth, BumpOnAPlaneIsFlattened) {
  const Vec3 u{1, 0, 0}, v{0, 1, 0}, origin{0, 0, 0};
  TriMesh plane = jittered_plane(20, origin, u, v);
  const std::size_t centre = 10 * 21 + 10;
  plane.positions[centre][2] = 1.0;
  const SmoothResult r = smooth(plane, 2.0);
  EXPECT_LT(std::abs(r.mesh.positions[centre][2]), 0.2);
  for (const Vec3& p : r.mesh.positions) EXPECT_GT(p[2], -0.02);  // little overshoot below the plane
}

TEST(Smooth, SameMovementAtTwoTessellations) {
  // The first 642 vertices of the level-5 ellipsoid are the level-3 one's; the
  // flow must move them alike though the meshes differ 16-fold in triangles.
  const TriMesh coarse = make_ellipsoid(2.0, 1.0, 0.6, 3), fine = make_ellipsoid(2.0, 1.0, 0.6, 5);
  const double h = 0.25;
  const SmoothResult a = smooth(coarse, h), b = smooth(fine, h);
  double largest_move = 0, largest_difference = 0;
  for (std::size_t i = 0; i < coarse.vertex_count(); ++i) {
    ASSERT_EQ(coarse.positions[i], fine.positions[i]);
    const Vec3 da = a.mesh.positions[i] - coarse.positions[i], db = b.mesh.positions[i] - fine.positions[i];
    largest_move = std::max(largest_move, norm(db));
    largest_difference = std::max(largest_difference, distance(da, db));
  }
  EXPECT_GT(largest_move, 0.05);
  EXPECT_LT(largest_difference, 0.15 * largest_move);
  // And a sphere's radius comes out the same at levels 2 and 5.
  const double r2 = radius_stats(smooth(make_icosphere(2), 0.2).mesh).first;
  const double r5 = radius_stats(smooth(make_icosphere(5), 0.2).mesh).first;
  EXPECT_NEAR(r2, r5, 0.005);
  EXPECT_NEAR(r5, std::sqrt(1.0 - 2 * 0.2 * 0.2), 0.005);
}

TEST(Smooth, DeterministicAndEquivariant) {
  const TriMesh noisy = add_gaussian_noise(make_torus(1.0, 0.4, 40, 16), 0.01, 3);
  const SmoothResult a = smooth(noisy, 0.1), b = smooth(noisy, 0.1);
  ASSERT_EQ(a.mesh.positions.size(), b.mesh.positions.size());
  EXPECT_EQ(std::memcmp(a.mesh.positions.data(), b.mesh.positions.data(), a.mesh.positions.size() * sizeof(Vec3)), 0);
  // Rotated, moved and scaled by 3: the result is the same map of the result.
  const auto rot = rotation_from_axis_angle({1, 2, 3}, 1.1);
  const Vec3 t{5, -7, 2};
  const SmoothResult c = smooth(transform_mesh(noisy, rot, t, 3.0), 0.3);
  const TriMesh expected = transform_mesh(a.mesh, rot, t, 3.0);
  double err = 0;
  for (std::size_t i = 0; i < noisy.vertex_count(); ++i)
    err = std::max(err, distance(c.mesh.positions[i], expected.positions[i]));
  EXPECT_LT(err, 1e-7);
}

TEST(Smooth, ScaleZeroAndEmptyAndDegenerateInput) {
  const TriMesh sphere = make_icosphere(2);
  const SmoothResult same = smooth(sphere, 0.0);
  EXPECT_EQ(same.mesh.positions, sphere.positions);
  EXPECT_EQ(same.solver_iterations, 0u);
  EXPECT_TRUE(smooth(TriMesh{}, 0.5).mesh.positions.empty());

  // One triangle: a flat region is its own smooth version, up to the rim
  // moving in; it stays in its plane and keeps its shape.
  TriMesh one;
  one.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  one.triangles = {{0, 1, 2}};
  for (const Vec3& p : smooth(one, 0.2).mesh.positions) EXPECT_EQ(p[2], 0.0);

  // A sphere with an unused vertex, a repeated-index triangle and a
  // zero-area sliver on a non-manifold edge: finite output, the unused vertex stays.
  TriMesh odd = make_icosphere(2);
  odd.positions.push_back({9, 9, 9});
  odd.positions.push_back(lerp(odd.positions[0], odd.positions[1], 0.5));
  odd.triangles.push_back({0, 0, 1});
  odd.triangles.push_back({0, 1, static_cast<std::uint32_t>(odd.vertex_count() - 1)});
  const SmoothResult r = smooth(odd, 0.2);
  for (const Vec3& p : r.mesh.positions)
    for (double c : p) EXPECT_TRUE(std::isfinite(c));
  EXPECT_EQ(r.mesh.positions[odd.vertex_count() - 2], (Vec3{9, 9, 9}));
  EXPECT_EQ(r.mesh.triangles, odd.triangles);
}

TEST(Smooth, RejectsBadOptionsAndInput) {
  const TriMesh sphere = make_icosphere(1);
  EXPECT_THROW(smooth(sphere, -1.0), InputError);
  EXPECT_THROW(smooth(sphere, std::numeric_limits<double>::quiet_NaN()), InputError);
  EXPECT_THROW(smooth(sphere, std::numeric_limits<double>::infinity()), InputError);
  EXPECT_THROW(smooth(sphere, 0.1, 0), InputError);
  EXPECT_THROW(smooth(sphere, 0.1, 1001), InputError);
  TriMesh bad = sphere;
  bad.triangles.push_back({0, 1, 999});
  EXPECT_THROW(smooth(bad, 0.1), InputError);
  TriMesh nan = sphere;
  nan.positions[3][1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(smooth(nan, 0.1), InputError);
}

}  // namespace
}  // namespace topomatch
