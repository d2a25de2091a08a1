#include "mesh/components.h"

#include <fmt/core.h>

#include "common/error.h"

namespace topomatch {

namespace {

std::uint32_t find(std::vector<std::uint32_t>& parent, std::uint32_t v) {
  while (parent[v] != v) {
    parent[v] = parent[parent[v]];  // path halving
    v = parent[v];
  }
  return v;
}

void unite(std::vector<std::uint32_t>& parent, std::uint32_t a, std::uint32_t b) {
  a = find(parent, a);
  b = find(parent, b);
  if (a == b) return;
  if (a < b) parent[b] = a;  // the smaller index is the root: keeps trees shallow enough and the rule simple
  else parent[a] = b;
}

}  // namespace

Components connected_components(const TriMesh& mesh) {
  const std::size_t n = mesh.vertex_count();
  std::vector<std::uint32_t> parent(n);
  for (std::size_t i = 0; i < n; ++i) parent[i] = static_cast<std::uint32_t>(i);
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const Triangle& tri = mesh.triangles[t];
    for (std::uint32_t v : tri)
      if (v >= n)
        throw InputError(fmt::format("connected_components: triangle {} has vertex index {} out of range ({} vertices)",
                                     t, v, n));
    unite(parent, tri[0], tri[1]);
    unite(parent, tri[1], tri[2]);
  }
  Components c;
  c.vertex_component.resize(n);
  constexpr std::uint32_t kNone = ~std::uint32_t{0};
  std::vector<std::uint32_t> id_of_root(n, kNone);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t root = find(parent, static_cast<std::uint32_t>(i));
    if (id_of_root[root] == kNone) id_of_root[root] = c.count++;
    c.vertex_component[i] = id_of_root[root];
  }
  return c;
}

}  // namespace topomatch
