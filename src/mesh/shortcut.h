#pragma once
// Short-cut edges (paper section 4.1, Figure 6): extra graph edges that make
// edge directions more isotropic before Dijkstra's geodesic distances.

#include <vector>

#include "mesh/mesh.h"

namespace topomatch {

/// For every triangle t_c = (u1, u2, u3) and each of its edges that is shared
/// by exactly two triangles, the neighbour's opposite vertex v_i is unfolded into
/// t_c's plane (rotated about the shared edge to the far side), forming the
/// polygon <u1 v1 u2 v2 u3 v3>. Candidate pairs are (v_i, v_j) and
/// (v_i, u opposite that edge); a pair becomes an edge when
///   - its vertices differ and it is not already a mesh edge,
///   - the straight segment lies inside the union of the unfolded triangles it
///     has to cross (t_c and the neighbours of its endpoints; closed, with a
///     tolerance of 1e-9 times t_c's longest edge), and
///   - the segment does not pass through a corner u_k of t_c (then it is the
///     concatenation of two existing edges and changes no distance).
/// The length is the distance in the unfolded plane; a pair produced by several
/// triangles keeps its minimum length. Skipped, deterministically: triangles
/// with a repeated vertex index (ignored everywhere), zero-area t_c, zero-area
/// neighbours, boundary and non-manifold edges (1 or >= 3 triangles).
/// docs/preprocessing.md lists the rules. Output: u < v, sorted by (u, v), unique.
/// At most 6 edges per triangle. Throws InputError if an index is out of range.
std::vector<WeightedEdge> shortcut_edges(const TriMesh& mesh);

}  // namespace topomatch
