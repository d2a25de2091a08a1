#include "mesh/mesh.h"

#include <algorithm>
#include <limits>

namespace topomatch {

double triangle_area(const TriMesh& mesh, std::size_t t) {
  const Triangle& tri = mesh.triangles[t];
  const Vec3& a = mesh.positions[tri[0]];
  return 0.5 * norm(cross(mesh.positions[tri[1]] - a, mesh.positions[tri[2]] - a));
}

double surface_area(const TriMesh& mesh) {
  double area = 0;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) area += triangle_area(mesh, t);
  return area;
}

std::vector<double> vertex_areas(const TriMesh& mesh) {
  std::vector<double> areas(mesh.vertex_count(), 0.0);
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    double third = triangle_area(mesh, t) / 3.0;
    for (std::uint32_t v : mesh.triangles[t]) areas[v] += third;
  }
  return areas;
}

double bounding_box_diagonal(const TriMesh& mesh) {
  if (mesh.positions.empty()) return 0;
  Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  Vec3 hi = lo * -1.0;
  for (const Vec3& p : mesh.positions)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  return distance(lo, hi);
}

}  // namespace topomatch
