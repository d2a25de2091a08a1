#include "mesh/holes.h"

#include <algorithm>
#include <utility>
#include <vector>

#include "common/edge_key.h"

namespace topomatch {

namespace {

using DirectedEdges = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

// Directed boundary edges (from, to), each in its triangle's direction,
// sorted by (from, to).
DirectedEdges boundary_edges(const TriMesh& mesh) {
  std::vector<std::pair<EdgeKey, std::pair<std::uint32_t, std::uint32_t>>> edges;
  edges.reserve(3 * mesh.triangle_count());
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) edges.push_back({edge_key(t[k], t[(k + 1) % 3]), {t[k], t[(k + 1) % 3]}});
  std::sort(edges.begin(), edges.end());
  DirectedEdges out;
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].first == edges[i].first) ++j;
    if (j - i == 1) out.push_back(edges[i].second);
    i = j;
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Follows the boundary from edge `first` (an index into `edges`), marking
// every edge it walks in `done`. Returns the loop's edges, or empty when the
// walk meets a vertex that starts several boundary edges or none, or an edge
// already walked before closing (each edge is walked once over all calls).
std::vector<std::size_t> follow_loop(const DirectedEdges& edges, std::size_t first, std::vector<bool>& done) {
  std::vector<std::size_t> loop{first};
  done[first] = true;
  while (true) {
    const std::uint32_t v = edges[loop.back()].second;
    if (v == ~std::uint32_t{0}) return {};
    const auto lo = std::lower_bound(edges.begin(), edges.end(), std::pair<std::uint32_t, std::uint32_t>{v, 0});
    const auto hi = std::lower_bound(lo, edges.end(), std::pair<std::uint32_t, std::uint32_t>{v + 1, 0});
    if (hi - lo != 1) return {};
    const auto next = static_cast<std::size_t>(lo - edges.begin());
    if (next == first) return loop;
    if (done[next]) return {};
    done[next] = true;
    loop.push_back(next);
  }
}

Vec3 loop_mean(const TriMesh& mesh, const DirectedEdges& edges, const std::vector<std::size_t>& loop) {
  Vec3 mean{0, 0, 0};
  for (std::size_t e : loop) mean = mean + mesh.positions[edges[e].first];
  return mean * (1.0 / double(loop.size()));
}

double patch_area(const TriMesh& mesh, const DirectedEdges& edges, const std::vector<std::size_t>& loop,
                  const Vec3& centre) {
  double area = 0;
  for (std::size_t e : loop) {
    const Vec3& a = mesh.positions[edges[e].first];
    const Vec3& b = mesh.positions[edges[e].second];
    area += 0.5 * norm(cross(a - centre, b - centre));
  }
  return area;
}

// Appends the centre and a triangle per rim edge (to, from, centre): the rim
// edge runs the other way in the new triangle, as in an oriented closed surface.
void close_loop(TriMesh& mesh, const DirectedEdges& edges, const std::vector<std::size_t>& loop, const Vec3& centre) {
  const auto c = static_cast<std::uint32_t>(mesh.positions.size());
  mesh.positions.push_back(centre);
  for (std::size_t e : loop) mesh.triangles.push_back({edges[e].second, edges[e].first, c});
}

}  // namespace

HoleFillResult fill_small_holes(TriMesh& mesh, double max_area) {
  HoleFillResult result;
  const auto edges = boundary_edges(mesh);
  std::vector<bool> done(edges.size(), false);
  for (std::size_t e = 0; e < edges.size(); ++e) {
    if (done[e]) continue;
    const std::vector<std::size_t> loop = follow_loop(edges, e, done);
    if (loop.empty()) {
      ++result.skipped;
      continue;
    }
    const Vec3 centre = loop.size() >= 3 ? loop_mean(mesh, edges, loop) : Vec3{0, 0, 0};
    if (loop.size() < 3 || patch_area(mesh, edges, loop, centre) > max_area) {
      ++result.skipped;
      continue;
    }
    close_loop(mesh, edges, loop, centre);
    ++result.filled;
  }
  return result;
}

}  // namespace topomatch
