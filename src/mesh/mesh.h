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
