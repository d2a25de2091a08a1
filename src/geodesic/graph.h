#pragma once
// The edge graph Dijkstra runs on (paper section 4.1): mesh edges plus extra
// (short-cut) edges, in compressed sparse row form with fixed-point lengths.

#include <cstdint>
#include <span>
#include <vector>

#include "mesh/components.h"
#include "mesh/mesh.h"

namespace topomatch {

/// An undirected weighted graph over the mesh vertices, stored as CSR: the
/// neighbours of vertex v are targets[offsets[v] .. offsets[v + 1]) with
/// lengths in the same positions, sorted by target. Every undirected edge
/// appears once in each direction. Lengths are integers in units of `unit`
/// (mesh length units per integer step), so that sums along paths are exact
/// and equal path lengths tie exactly (docs/geodesic.md, "Fixed-point lengths").
struct GeodesicGraph {
  std::vector<std::uint32_t> offsets;  ///< size vertex_count() + 1
  std::vector<std::uint32_t> targets;  ///< size 2 * edge_count()
  std::vector<std::uint32_t> lengths;  ///< size 2 * edge_count(), in units
  double unit = 1.0;                   ///< mesh length of one integer step, > 0
  std::uint32_t median_length = 0;     ///< median undirected edge length, in units

  std::size_t vertex_count() const { return offsets.empty() ? 0 : offsets.size() - 1; }
  std::size_t edge_count() const { return targets.size() / 2; }
  /// Converts a length in mesh units to integer units (rounded to nearest).
  std::uint64_t to_units(double length) const;
};

/// One integer step is median_edge_length / 2^kUnitBits, unless the longest
/// edge would not fit 32 bits, in which case the unit grows to fit it.
inline constexpr int kUnitBits = 20;

/// Builds the graph of the mesh's triangle edges (each counted once, length
/// the 3D Euclidean distance) and `extra_edges` (length as given). When an
/// extra edge joins two vertices already joined, the shorter length is kept.
/// Self-loops are dropped. Cost O((V + E) log E), memory O(V + E).
/// Throws InputError if a triangle index is out of range, a coordinate is not
/// finite, an extra edge names a vertex >= vertex_count() or has
/// a negative or non-finite length, or if the mesh has more than 2^31 edges.
GeodesicGraph build_geodesic_graph(const TriMesh& mesh, std::span<const WeightedEdge> extra_edges);

/// Connected components of the graph (mesh/components.h's Components):
/// vertex_component[v] in [0, count), numbered in order of their lowest vertex index.
Components connected_components(const GeodesicGraph& graph);

/// A vertex order for cache locality: breadth-first, starting from the
/// lowest-index unvisited vertex, neighbours in adjacency order. Returns
/// new_id[v], a permutation of [0, V); each connected component gets one
/// contiguous range of new ids, the ranges in order of the components'
/// lowest vertex. Deterministic. Cost O(V + E).
std::vector<std::uint32_t> locality_order(const GeodesicGraph& graph);

/// The same graph with vertex v renamed new_id[v] (a permutation of
/// [0, V)): the same edges and integer lengths, unit and median, so every
/// graph distance d(u, v) becomes d'(new_id[u], new_id[v]) exactly.
/// Adjacency lists are sorted by new target. Cost O(V + E log deg).
GeodesicGraph permute_graph(const GeodesicGraph& graph, std::span<const std::uint32_t> new_id);

}  // namespace topomatch
