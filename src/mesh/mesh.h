#pragma once
// The indexed triangle mesh every layer works on.

#include <array>
#include <cstdint>
#include <vector>

#include "mesh/vec3.h"

namespace topomatch {

using Triangle = std::array<std::uint32_t, 3>;

/// An indexed triangle mesh: positions[i] is vertex i; each triangle holds
/// three vertex indices < positions.size(). Orientation is not relied on.
struct TriMesh {
  std::vector<Vec3> positions;
  std::vector<Triangle> triangles;

  std::size_t vertex_count() const { return positions.size(); }
  std::size_t triangle_count() const { return triangles.size(); }
};

/// An undirected graph edge between vertices u and v with a length, used for
/// short-cut edges (paper section 4.1, Figure 6) and by the geodesic layer.
struct WeightedEdge {
  std::uint32_t u = 0;
  std::uint32_t v = 0;
  double length = 0;
  friend bool operator==(const WeightedEdge&, const WeightedEdge&) = default;
};

/// Area of triangle t. Precondition: t < mesh.triangle_count().
double triangle_area(const TriMesh& mesh, std::size_t t);

/// Sum of all triangle areas.
double surface_area(const TriMesh& mesh);

/// Per-vertex area: a third of the area of every incident triangle, so that
/// the entries sum to surface_area(mesh). Size vertex_count().
std::vector<double> vertex_areas(const TriMesh& mesh);

/// Axis-aligned bounding box diagonal length (0 for an empty mesh).
double bounding_box_diagonal(const TriMesh& mesh);

}  // namespace topomatch
