#pragma once
// Test meshes and transforms for the geodesic tests.

#include <cmath>
#include <cstdint>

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

}  // namespace topomatch::geotest
