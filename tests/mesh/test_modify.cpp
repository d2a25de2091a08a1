#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "common/error.h"
#include "mesh/clean.h"
#include "mesh/components.h"
#include "mesh/generate.h"
#include "fixtures/modify.h"

namespace topomatch {
namespace {

TEST(Simplify, ReachesAboutTheTargetAndKeepsOnlyUsedVertices) {
  const TriMesh m = make_icosphere(4);  // 5120 triangles
  for (double ratio : {0.5, 0.2, 0.05}) {
    const TriMesh s = simplify_mesh(m, ratio);
    const double target = ratio * static_cast<double>(m.triangle_count());
    EXPECT_LE(static_cast<double>(s.triangle_count()), 1.1 * target) << ratio;
    EXPECT_GE(static_cast<double>(s.triangle_count()), 0.8 * target) << ratio;
    std::vector<bool> used(s.vertex_count(), false);
    for (const Triangle& t : s.triangles)
      for (std::uint32_t v : t) {
        ASSERT_LT(v, s.vertex_count());
        used[v] = true;
      }
    for (bool u : used) EXPECT_TRUE(u);
    // Topology kept: still one closed sphere (V - E + F = 2 for a closed mesh: V - T/2 = 2).
    EXPECT_EQ(connected_components(s).count, 1u);
    EXPECT_EQ(static_cast<long>(s.vertex_count()) - static_cast<long>(s.triangle_count() / 2), 2);
    // Vertices are input vertices (a subset: simplification does not move them).
    EXPECT_NEAR(norm(s.positions[0]), 1.0, 1e-12);
  }
}

TEST(Simplify, TorusKeepsItsHole) {
  const TriMesh s = simplify_mesh(make_torus(2, 0.6, 48, 24), 0.25);
  EXPECT_EQ(static_cast<long>(s.vertex_count()) - static_cast<long>(s.triangle_count() / 2), 0);  // genus 1
}

TEST(Simplify, RejectsBadRatio) {
  const TriMesh m = make_icosphere(1);
  EXPECT_THROW(simplify_mesh(m, 0.0), InputError);
  EXPECT_THROW(simplify_mesh(m, 1.5), InputError);
  EXPECT_THROW(simplify_mesh(m, std::nan("")), InputError);
  EXPECT_EQ(simplify_mesh(m, 1.0).triangle_count(), m.triangle_count());
}

TEST(Rotation, AxisAngleMatchesKnownRotations) {
  const auto r = rotation_from_axis_angle({0, 0, 2}, std::numbers::pi / 2);  // x -> y
  const Vec3 x{1, 0, 0};
  const Vec3 y{r[0] * x[0] + r[1] * x[1] + r[2] * x[2], r[3] * x[0] + r[4] * x[1] + r[5] * x[2],
               r[6] * x[0] + r[7] * x[1] + r[8] * x[2]};
  EXPECT_NEAR(y[0], 0, 1e-15);
  EXPECT_NEAR(y[1], 1, 1e-15);
  EXPECT_NEAR(y[2], 0, 1e-15);
  // A third of a turn about (1,1,1) cycles the axes: x -> y.
  const auto c = rotation_from_axis_angle({1, 1, 1}, 2 * std::numbers::pi / 3);
  EXPECT_NEAR(c[3], 1, 1e-12);  // row 1, column 0
  EXPECT_THROW(rotation_from_axis_angle({0, 0, 0}, 1), InputError);
}

TEST(Transform, PreservesShapeUpToScale) {
  const TriMesh m = make_torus(2, 0.5, 16, 8);
  const auto r = rotation_from_axis_angle({0.3, -1, 0.5}, 0.7);
  const TriMesh t = transform_mesh(m, r, {10, -4, 3}, 2.5);
  ASSERT_EQ(t.triangles, m.triangles);
  EXPECT_NEAR(surface_area(t), 2.5 * 2.5 * surface_area(m), 1e-9);
  for (std::size_t i = 1; i < m.vertex_count(); i += 17)
    EXPECT_NEAR(distance(t.positions[i], t.positions[0]), 2.5 * distance(m.positions[i], m.positions[0]), 1e-12);
  // The origin (torus centre) goes to the translation: the mean of the vertices.
  Vec3 mean{0, 0, 0};
  for (const Vec3& p : t.positions) mean = mean + p * (1.0 / static_cast<double>(t.vertex_count()));
  EXPECT_NEAR(mean[0], 10, 1e-9);
  EXPECT_NEAR(mean[1], -4, 1e-9);
  EXPECT_NEAR(mean[2], 3, 1e-9);
}

TEST(Transform, RejectsNonRotationsAndBadScale) {
  const TriMesh m = make_icosphere(0);
  const std::array<double, 9> id{1, 0, 0, 0, 1, 0, 0, 0, 1};
  const std::array<double, 9> mirror{-1, 0, 0, 0, 1, 0, 0, 0, 1};
  const std::array<double, 9> shear{1, 0.5, 0, 0, 1, 0, 0, 0, 1};
  EXPECT_THROW(transform_mesh(m, mirror, {0, 0, 0}, 1), InputError);
  EXPECT_THROW(transform_mesh(m, shear, {0, 0, 0}, 1), InputError);
  EXPECT_THROW(transform_mesh(m, id, {0, 0, 0}, 0), InputError);
  EXPECT_THROW(transform_mesh(m, id, {0, std::nan(""), 0}, 1), InputError);
}

TEST(Noise, DeterministicBySeedAndGaussianWithSigma) {
  const TriMesh m = make_icosphere(4);  // 2562 vertices, 7686 samples
  const double sigma = 0.01;
  const TriMesh a = add_gaussian_noise(m, sigma, 42), b = add_gaussian_noise(m, sigma, 42);
  const TriMesh c = add_gaussian_noise(m, sigma, 43);
  EXPECT_EQ(a.positions, b.positions);  // bit for bit
  EXPECT_NE(a.positions, c.positions);
  EXPECT_EQ(a.triangles, m.triangles);
  double sum = 0, sum2 = 0, n = 0;
  std::size_t within_one_sigma = 0;
  for (std::size_t i = 0; i < m.vertex_count(); ++i)
    for (int k = 0; k < 3; ++k) {
      const double d = a.positions[i][k] - m.positions[i][k];
      sum += d;
      sum2 += d * d;
      n += 1;
      if (std::abs(d) < sigma) ++within_one_sigma;
    }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0, 4 * sigma / std::sqrt(n));
  EXPECT_NEAR(sd, sigma, 0.05 * sigma);
  EXPECT_NEAR(static_cast<double>(within_one_sigma) / n, 0.6827, 0.03);
  EXPECT_EQ(add_gaussian_noise(m, 0, 1).positions, m.positions);
  EXPECT_THROW(add_gaussian_noise(m, -1, 1), InputError);
}

TEST(Noise, FirstValuesArePinned) {
  // Guards the generator against silent changes (std::normal_distribution would differ by library).
  TriMesh m;
  m.positions = {{0, 0, 0}};
  const TriMesh a = add_gaussian_noise(m, 1.0, 7);
  std::mt19937_64 rng(7);
  const double u1 = 1.0 - static_cast<double>(rng() >> 11) * 0x1.0p-53;
  const double u2 = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  const double r = std::sqrt(-2 * std::log(u1));
  EXPECT_EQ(a.positions[0][0], r * std::cos(2 * std::numbers::pi * u2));
  EXPECT_EQ(a.positions[0][1], r * std::sin(2 * std::numbers::pi * u2));
}

}  // namespace
}  // namespace topomatch
