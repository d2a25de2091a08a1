#pragma once
// Connected components of a triangle mesh.

#include <cstdint>
#include <vector>

#include "mesh/mesh.h"

namespace topomatch {

struct Components {
  std::uint32_t count = 0;                      ///< number of components
  std::vector<std::uint32_t> vertex_component;  ///< size vertex_count(), values < count
};

/// Vertices joined through triangles form a component; a vertex no triangle
/// uses is a component of its own. Component ids are numbered in the order of
/// the smallest vertex index of each component, so vertex 0 is in component 0
/// (deterministic). O(V + T). Throws InputError if an index is out of range.
Components connected_components(const TriMesh& mesh);

}  // namespace topomatch
