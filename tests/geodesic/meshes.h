#pragma once
// Test meshes and transforms for the geodesic tests.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "mesh/generate.h"
#include "mesh/mesh.h"

namespace topomatch::geotest {

/// Applies p -> scale * R(axis-angle) p + shift to every vertex.
inline TriMesh transformed(TriMesh m, Vec3 axis, double angle, double scale, Vec3 shift) {
  axis = axis * (1.0 / norm(axis));
  const double c = std::cos(angle), s = std::sin(angle);
  for (Vec3& p : m.positions) {
    // Rodrigues' rotation formula.
    const Vec3 r = p * c + cross(axis, p) * s + axis * (dot(axis, p) * (1 - c));
    p = r * scale + shift;
  }
  return m;
}

/// Scales coordinates axis by axis (an ellipsoid from an icosphere).
inline TriMesh stretched(TriMesh m, Vec3 factors) {
  for (Vec3& p : m.positions)
    for (int k = 0; k < 3; ++k) p[k] *= factors[k];
  return m;
}

/// Moves every vertex by a deterministic pseudo-random offset of size <= amount,
/// so that the mesh has no symmetry and no two edges of equal length.
inline TriMesh jittered(TriMesh m, double amount, std::uint64_t seed = 1) {
  std::uint64_t x = seed * 0x9E3779B97F4A7C15ull + 1;
  auto next = [&x] {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    return double(x >> 11) / double(1ull << 53) * 2 - 1;
  };
  for (Vec3& p : m.positions)
    for (int k = 0; k < 3; ++k) p[k] += amount * next();
  return m;
}

/// Appends `b` to `a` as a separate component.
inline TriMesh joined(TriMesh a, const TriMesh& b) {
  const auto offset = static_cast<std::uint32_t>(a.positions.size());
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  for (Triangle t : b.triangles) a.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  return a;
}

/// Hand-made short-cut edges for tests: for every two triangles sharing an
/// edge (a, b) whose unfolded quad is convex, the edge between their apexes
/// with its length in the unfolded plane (the v_i - u_j edges of the paper's
/// Figure 6). mesh/shortcut.h is the real generator.
inline std::vector<WeightedEdge> flip_diagonals(const TriMesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::uint32_t>> apexes;
  for (const Triangle& t : m.triangles)
    for (int k = 0; k < 3; ++k) apexes[std::minmax(t[k], t[(k + 1) % 3])].push_back(t[(k + 2) % 3]);
  std::vector<WeightedEdge> out;
  for (const auto& [edge, apex] : apexes) {
    if (apex.size() != 2) continue;
    const Vec3 a = m.positions[edge.first];
    const Vec3 axis = m.positions[edge.second] - a;
    const double length = norm(axis);
    const Vec3 x = axis * (1 / length);
    auto plane = [&](const Vec3& p) {  // (along the edge, distance from its line)
      const double along = dot(p - a, x);
      return std::pair{along, norm(p - a - x * along)};
    };
    const auto [cx, cy] = plane(m.positions[apex[0]]);
    const auto [dx, dy] = plane(m.positions[apex[1]]);  // unfolded to the other side
    const double cross_at = cx + (dx - cx) * (cy / (cy + dy));
    if (cross_at > 0 && cross_at < length) out.push_back({apex[0], apex[1], std::hypot(cx - dx, cy + dy)});
  }
  return out;
}

}  // namespace topomatch::geotest
