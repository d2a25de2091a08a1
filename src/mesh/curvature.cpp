#include "mesh/curvature.h"

#include <cmath>
#include <numbers>

namespace topomatch {

std::vector<double> scaled_mean_curvature(const TriMesh& mesh) {
  const std::size_t n = mesh.vertex_count();
  std::vector<Vec3> laplacian(n, Vec3{0, 0, 0});
  std::vector<double> area(n, 0.0);
  double total = 0;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const auto& tri = mesh.triangles[t];
    const double at = triangle_area(mesh, t);
    total += at;
    for (int k = 0; k < 3; ++k) {
      // Corner o faces edge (i, j): its cotangent weighs that edge.
      const std::uint32_t i = tri[k], j = tri[(k + 1) % 3], o = tri[(k + 2) % 3];
      area[i] += at / 3;
      const Vec3 a = mesh.positions[i] - mesh.positions[o], b = mesh.positions[j] - mesh.positions[o];
      const double sine = norm(cross(a, b));
      const double cot = sine > 0 ? dot(a, b) / sine : 0;
      const Vec3 d = (mesh.positions[j] - mesh.positions[i]) * (0.5 * cot);
      laplacian[i] = laplacian[i] + d;
      laplacian[j] = laplacian[j] - d;
    }
  }
  const double radius = std::sqrt(total / (4 * std::numbers::pi));
  std::vector<double> h(n, 0.0);
  for (std::size_t v = 0; v < n; ++v)
    if (area[v] > 0) h[v] = norm(laplacian[v]) / (2 * area[v]) * radius;
  return h;
}

}  // namespace topomatch
