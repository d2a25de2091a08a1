#include "mesh/clean.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

#include <fmt/core.h>

#include "common/error.h"

namespace topomatch {

namespace {

struct PositionKey {
  std::uint64_t x, y, z;
  bool operator==(const PositionKey&) const = default;
};

// splitmix64 finaliser: float-derived doubles have ~29 zero low bits, so the
// components must be mixed thoroughly before bucketing.
std::uint64_t mix(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 27;
  x *= 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

struct PositionHash {
  std::size_t operator()(const PositionKey& k) const {
    return static_cast<std::size_t>(mix(mix(mix(k.x) ^ k.y) ^ k.z));
  }
};

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v == 0 ? 0.0 : v); }  // -0.0 welds with 0.0

using TriangleKey = std::array<std::uint32_t, 3>;
struct TriangleHash {
  std::size_t operator()(const TriangleKey& k) const {
    return static_cast<std::size_t>(mix((std::uint64_t{k[0]} << 32 | k[1]) ^ mix(k[2])));
  }
};

}  // namespace

CleanResult clean_mesh(const TriMesh& mesh) {
  const std::size_t n = mesh.vertex_count();
  for (std::size_t i = 0; i < n; ++i)
    for (double c : mesh.positions[i])
      if (!std::isfinite(c)) throw InputError(fmt::format("clean_mesh: vertex {} has a NaN or Inf coordinate", i));
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
    for (std::uint32_t v : mesh.triangles[t])
      if (v >= n) throw InputError(fmt::format("clean_mesh: triangle {} has vertex index {} out of range ({} vertices)", t, v, n));

  CleanResult result;
  // 1. Weld: representative = first vertex at that exact position.
  std::vector<std::uint32_t> rep(n);
  {
    std::unordered_map<PositionKey, std::uint32_t, PositionHash> first;
    first.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& p = mesh.positions[i];
      auto [it, inserted] = first.try_emplace(PositionKey{bits(p[0]), bits(p[1]), bits(p[2])}, static_cast<std::uint32_t>(i));
      rep[i] = it->second;
      if (!inserted) ++result.welded_vertices;
    }
  }
  // 2. Triangles.
  const double diagonal = bounding_box_diagonal(mesh);
  const double min_double_area = kZeroAreaRelative * diagonal * diagonal;
  std::vector<Triangle> kept;
  kept.reserve(mesh.triangle_count());
  std::unordered_set<TriangleKey, TriangleHash> seen;
  seen.reserve(mesh.triangle_count());
  for (const Triangle& t : mesh.triangles) {
    const Triangle w{rep[t[0]], rep[t[1]], rep[t[2]]};
    const Vec3 &a = mesh.positions[w[0]], &b = mesh.positions[w[1]], &c = mesh.positions[w[2]];
    const bool repeated = w[0] == w[1] || w[1] == w[2] || w[0] == w[2];
    if (repeated || norm(cross(b - a, c - a)) <= min_double_area) {
      ++result.dropped_triangles;
      continue;
    }
    TriangleKey key = w;
    std::sort(key.begin(), key.end());
    if (!seen.insert(key).second) {
      ++result.dropped_triangles;
      continue;
    }
    kept.push_back(w);
  }
  // 3. Compact: referenced representatives, in index order.
  std::vector<std::uint8_t> used(n, 0);
  for (const Triangle& t : kept)
    for (std::uint32_t v : t) used[v] = 1;
  constexpr std::uint32_t kNone = ~std::uint32_t{0};
  std::vector<std::uint32_t> new_index(n, kNone);
  for (std::size_t i = 0; i < n; ++i) {
    if (rep[i] != i) continue;
    if (!used[i]) {
      ++result.unreferenced_vertices;
      continue;
    }
    new_index[i] = static_cast<std::uint32_t>(result.mesh.positions.size());
    result.mesh.positions.push_back(mesh.positions[i]);
  }
  result.mesh.triangles.reserve(kept.size());
  for (const Triangle& t : kept) result.mesh.triangles.push_back({new_index[t[0]], new_index[t[1]], new_index[t[2]]});
  return result;
}

}  // namespace topomatch
