#pragma once
// Closing small holes before geodesic distances are computed (not in the
// paper; docs/preprocessing.md, "Small holes"). A hole makes geodesics detour
// around its rim, so mu_n near it, and the MRG, differ from those of the same
// shape without it; scans and real models often have a few.

#include <cstddef>

#include "mesh/mesh.h"

namespace topomatch {

struct HoleFillResult {
  std::size_t filled = 0;   ///< boundary loops closed
  std::size_t skipped = 0;  ///< loops left open: patch larger than the limit, or the walk was ambiguous
};

/// Closes every simple boundary loop of `mesh` whose patch has at most
/// `max_area`: the patch is a vertex at the mean of the loop's vertices joined
/// to each rim edge by a triangle oriented like the rim edge's triangle, and
/// its area is the sum of those triangles' (an irregular rim around a small
/// hole has a long rim but a small patch, so area rather than rim length tells
/// a hole from an opening that belongs to the shape). A boundary edge is an undirected edge of exactly one
/// triangle (orientation is not relied on); a loop is followed along the
/// boundary edges, each in the direction its triangle gives it, and is left
/// open when a vertex on it starts more than one boundary edge (a pinched or
/// non-manifold boundary, where the continuation is ambiguous). Existing
/// vertices and triangles keep their indices and order; new vertices and
/// triangles are appended in the order of each loop's smallest boundary edge,
/// so the result is deterministic. Precondition: indices in range (as after
/// clean_mesh). O(triangles log triangles).
HoleFillResult fill_small_holes(TriMesh& mesh, double max_area);

}  // namespace topomatch
