#include "mesh/generate.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>

#include "common/error.h"

namespace topomatch {

TriMesh make_icosphere(unsigned subdivisions, double radius) {
  if (subdivisions > 10) throw InputError("icosphere: subdivisions must be at most 10");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  TriMesh mesh;
  mesh.positions = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  mesh.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                    {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                    {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (unsigned s = 0; s < subdivisions; ++s) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoint;
    auto mid = [&](std::uint32_t a, std::uint32_t b) {
      auto key = std::minmax(a, b);
      auto [it, inserted] = midpoint.try_emplace(key, static_cast<std::uint32_t>(mesh.positions.size()));
      if (inserted) mesh.positions.push_back(lerp(mesh.positions[a], mesh.positions[b], 0.5));
      return it->second;
    };
    std::vector<Triangle> finer;
    finer.reserve(mesh.triangles.size() * 4);
    for (const Triangle& tri : mesh.triangles) {
      std::uint32_t ab = mid(tri[0], tri[1]), bc = mid(tri[1], tri[2]), ca = mid(tri[2], tri[0]);
      finer.push_back(Triangle{tri[0], ab, ca});
      finer.push_back(Triangle{tri[1], bc, ab});
      finer.push_back(Triangle{tri[2], ca, bc});
      finer.push_back(Triangle{ab, bc, ca});
    }
    mesh.triangles = std::move(finer);
  }
  for (Vec3& p : mesh.positions) p = p * (radius / norm(p));
  return mesh;
}

TriMesh make_torus(double major_radius, double minor_radius, unsigned major_segments, unsigned minor_segments) {
  if (!(minor_radius > 0 && minor_radius < major_radius) || major_segments < 3 || minor_segments < 3)
    throw InputError("torus: need 0 < minor < major radius and at least 3 segments each way");
  TriMesh mesh;
  const double two_pi = 2.0 * std::numbers::pi;
  for (unsigned i = 0; i < major_segments; ++i) {
    double u = two_pi * i / major_segments;
    for (unsigned j = 0; j < minor_segments; ++j) {
      double v = two_pi * j / minor_segments;
      double ring = major_radius + minor_radius * std::cos(v);
      mesh.positions.push_back({ring * std::cos(u), ring * std::sin(u), minor_radius * std::sin(v)});
    }
  }
  auto id = [&](unsigned i, unsigned j) -> std::uint32_t { return (i % major_segments) * minor_segments + (j % minor_segments); };
  for (unsigned i = 0; i < major_segments; ++i)
    for (unsigned j = 0; j < minor_segments; ++j) {
      mesh.triangles.push_back(Triangle{id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      mesh.triangles.push_back(Triangle{id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return mesh;
}

}  // namespace topomatch
