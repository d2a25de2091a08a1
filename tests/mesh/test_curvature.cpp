// Scaled mean curvature (mesh/curvature.h): 1 on a sphere whatever its size,
// larger where the surface is more curved than the sphere of its area.

#include <gtest/gtest.h>

#include <algorithm>

#include "mesh/curvature.h"
#include "mesh/generate.h"

namespace topomatch {
namespace {

TEST(Curvature, SphereIsOneAtAnyRadius) {
  for (double radius : {0.01, 1.0, 250.0}) {
    const std::vector<double> h = scaled_mean_curvature(make_icosphere(4, radius));
    // Barycentric vertex areas on the icosphere's uneven triangles: within
    // 20 % per vertex, 2 % on average.
    double mean = 0;
    for (double v : h) {
      ASSERT_NEAR(v, 1.0, 0.2) << "radius " << radius;
      mean += v / static_cast<double>(h.size());
    }
    EXPECT_NEAR(mean, 1.0, 0.02) << "radius " << radius;
  }
}

TEST(Curvature, ThinTubeIsMoreCurvedThanItsSphere) {
  // A long thin capped cylinder: the tube's |H| = 1 / (2 rho) is far above
  // that of the sphere of the same area.
  const TriMesh m = make_capped_cylinder(0.1, 4.0, 48);
  const std::vector<double> h = scaled_mean_curvature(m);
  std::vector<double> sorted = h;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_GT(sorted[sorted.size() / 2], 2.0);
}

}  // namespace
}  // namespace topomatch
