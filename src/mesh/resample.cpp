#include "mesh/resample.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <tuple>
#include <utility>
#include <vector>

#include "common/error.h"

namespace topomatch {

double resample_threshold(const TriMesh& mesh, double factor) {
  if (!(factor > 0) || !std::isfinite(factor)) throw InputError("resample: factor must be positive and finite");
  double area = surface_area(mesh);
  if (!(area > 0) || !std::isfinite(area)) throw InputError("resample: mesh has no positive finite area");
  return factor * std::sqrt(0.005 * area);
}

namespace {

using EdgeKey = std::uint64_t;

EdgeKey edge_key(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<EdgeKey>(a) << 32) | b;
}

// Edge table of one pass: the sorted distinct edges and, per triangle, the id
// of each local edge k = (tri[k], tri[k+1]) and of its longest edge.
struct EdgeTable {
  std::vector<EdgeKey> keys;
  std::vector<double> length;
  std::vector<std::array<std::uint32_t, 3>> tri_edges;
  std::vector<std::uint8_t> longest;       // local index 0..2
  std::vector<std::uint32_t> first, tris;  // CSR edge -> triangles
};

EdgeTable build_edges(const TriMesh& m) {
  EdgeTable t;
  const std::size_t nt = m.triangles.size();
  const std::size_t n = m.vertex_count();
  // (key, 3 * tri + k) in ascending order: a counting sort by the lower
  // vertex, then each vertex's few entries sorted. The pairs are distinct, so
  // this is exactly the order of one sort of them all, at O(T) cost.
  std::vector<std::uint32_t> bucket(n + 1, 0);
  for (const Triangle& tri : m.triangles)
    for (int k = 0; k < 3; ++k) ++bucket[std::min(tri[k], tri[(k + 1) % 3]) + 1];
  for (std::size_t v = 0; v < n; ++v) bucket[v + 1] += bucket[v];
  std::vector<std::pair<EdgeKey, std::uint32_t>> pairs(3 * nt);
  {
    std::vector<std::uint32_t> fill(bucket.begin(), bucket.end() - 1);
    for (std::size_t i = 0; i < nt; ++i)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = m.triangles[i][k], b = m.triangles[i][(k + 1) % 3];
        pairs[fill[std::min(a, b)]++] = {edge_key(a, b), static_cast<std::uint32_t>(3 * i + k)};
      }
  }
  for (std::size_t v = 0; v < n; ++v) std::sort(pairs.begin() + bucket[v], pairs.begin() + bucket[v + 1]);
  t.tri_edges.resize(nt);
  t.keys.reserve(pairs.size() / 2 + 1);
  t.length.reserve(pairs.size() / 2 + 1);
  t.first.reserve(pairs.size() / 2 + 2);
  t.tris.reserve(pairs.size());
  t.first.push_back(0);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (i == 0 || pairs[i].first != pairs[i - 1].first) {
      if (i > 0) t.first.push_back(static_cast<std::uint32_t>(i));
      EdgeKey key = pairs[i].first;
      t.keys.push_back(key);
      t.length.push_back(distance(m.positions[key >> 32], m.positions[key & 0xffffffffu]));
    }
    auto id = static_cast<std::uint32_t>(t.keys.size() - 1);
    t.tri_edges[pairs[i].second / 3][pairs[i].second % 3] = id;
    t.tris.push_back(pairs[i].second / 3);
  }
  t.first.push_back(static_cast<std::uint32_t>(pairs.size()));
  t.longest.resize(nt);
  for (std::size_t i = 0; i < nt; ++i) {
    int best = 0;
    for (int k = 1; k < 3; ++k) {
      std::uint32_t a = t.tri_edges[i][k], b = t.tri_edges[i][best];
      if (std::tie(t.length[a], t.keys[a]) > std::tie(t.length[b], t.keys[b])) best = k;
    }
    t.longest[i] = static_cast<std::uint8_t>(best);
  }
  return t;
}

}  // namespace

ResampleResult resample(const TriMesh& mesh, const ResampleOptions& options) {
  const double p = options.max_edge_length;
  if (!(p > 0) || !std::isfinite(p)) throw InputError("resample: max_edge_length must be positive and finite");
  const std::size_t n = mesh.vertex_count();
  if (n >= (std::size_t{1} << 32)) throw InputError("resample: too many vertices");
  ResampleResult result;
  result.mesh.positions = mesh.positions;
  result.mesh.triangles.reserve(mesh.triangles.size());
  for (const Triangle& tri : mesh.triangles) {
    for (std::uint32_t v : tri) {
      if (v >= n) throw InputError("resample: triangle index out of range");
      const Vec3& q = mesh.positions[v];
      if (!std::isfinite(q[0]) || !std::isfinite(q[1]) || !std::isfinite(q[2]))
        throw InputError("resample: a vertex position is not finite");
    }
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0])
      ++result.dropped_triangles;
    else
      result.mesh.triangles.push_back(tri);
  }
  TriMesh& m = result.mesh;

  // The longest edge decides whether a pass is needed; most meshes need none,
  // and the last pass is known without the edge table (a sort of 3 T entries).
  // (distance is symmetric bit for bit, so this equals the table's maximum.)
  auto longest_edge = [&m] {
    double longest = 0;
    for (const Triangle& tri : m.triangles)
      for (int k = 0; k < 3; ++k)
        longest = std::max(longest, distance(m.positions[tri[k]], m.positions[tri[(k + 1) % 3]]));
    return longest;
  };
  for (;;) {
    const double longest = longest_edge();
    result.longest_edge = longest;
    if (longest <= p) break;
    EdgeTable t = build_edges(m);
    const double q = std::max(p, longest / 2);

    // Mark the longest edge of every long triangle, then close: a triangle with
    // any marked edge gets its longest edge marked too (keeps shapes bounded).
    std::vector<std::uint8_t> marked(t.keys.size(), 0);
    std::vector<std::uint32_t> work;
    for (std::size_t i = 0; i < m.triangles.size(); ++i) {
      std::uint32_t e = t.tri_edges[i][t.longest[i]];
      if (t.length[e] > q && !marked[e]) marked[e] = 1, work.push_back(e);
    }
    while (!work.empty()) {
      std::uint32_t e = work.back();
      work.pop_back();
      for (std::uint32_t s = t.first[e]; s < t.first[e + 1]; ++s) {
        std::uint32_t tri = t.tris[s];
        std::uint32_t l = t.tri_edges[tri][t.longest[tri]];
        if (!marked[l]) marked[l] = 1, work.push_back(l);
      }
    }
    std::size_t splits = static_cast<std::size_t>(std::count(marked.begin(), marked.end(), 1));
    if (m.vertex_count() + splits > options.max_vertices || m.vertex_count() + splits >= (std::size_t{1} << 32)) {
      result.budget_exhausted = true;
      break;
    }

    std::vector<std::uint32_t> midpoint(t.keys.size(), 0);
    for (std::size_t e = 0; e < t.keys.size(); ++e)
      if (marked[e]) {
        midpoint[e] = static_cast<std::uint32_t>(m.positions.size());
        Vec3 mid = lerp(m.positions[t.keys[e] >> 32], m.positions[t.keys[e] & 0xffffffffu], 0.5);
        m.positions.push_back(mid);
      }
    std::vector<Triangle> next;
    next.reserve(m.triangles.size() * 2);
    for (std::size_t i = 0; i < m.triangles.size(); ++i) {
      const int l = t.longest[i];
      const Triangle& tri = m.triangles[i];
      const std::uint32_t le = t.tri_edges[i][l], ne = t.tri_edges[i][(l + 1) % 3], pe = t.tri_edges[i][(l + 2) % 3];
      if (!marked[le]) {
        next.push_back(tri);
        continue;
      }
      // a-b is the longest edge, then b-c, c-a; mab, mbc, mca their midpoints.
      const std::uint32_t a = tri[l], b = tri[(l + 1) % 3], c = tri[(l + 2) % 3];
      const std::uint32_t mab = midpoint[le], mbc = midpoint[ne], mca = midpoint[pe];
      if (marked[ne] && marked[pe]) {
        next.push_back(Triangle{a, mab, mca});
        next.push_back(Triangle{mab, b, mbc});
        next.push_back(Triangle{mca, mbc, c});
        next.push_back(Triangle{mab, mbc, mca});
      } else if (marked[ne]) {
        next.push_back(Triangle{a, mab, c});
        next.push_back(Triangle{mab, b, mbc});
        next.push_back(Triangle{mab, mbc, c});
      } else if (marked[pe]) {
        next.push_back(Triangle{mab, b, c});
        next.push_back(Triangle{a, mab, mca});
        next.push_back(Triangle{mab, c, mca});
      } else {
        next.push_back(Triangle{a, mab, c});
        next.push_back(Triangle{mab, b, c});
      }
    }
    m.triangles = std::move(next);
    ++result.passes;
  }
  result.added_vertices = m.vertex_count() - n;
  return result;
}

}  // namespace topomatch
