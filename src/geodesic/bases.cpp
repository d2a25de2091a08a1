#include "geodesic/bases.h"

#include <cassert>

#include "geodesic/dijkstra.h"

namespace topomatch {

BaseSelection select_bases(const GeodesicGraph& graph, std::span<const double> vertex_areas,
                           std::span<const std::uint32_t> component, std::span<const std::uint64_t> component_limit) {
  const std::size_t n = graph.vertex_count();
  assert(vertex_areas.size() == n && component.size() == n);
  BaseSelection s;
  Dijkstra search(graph);
  std::size_t next = 0;  // every vertex below `next` is reached
  for (;;) {
    while (next < n && search.distance(static_cast<std::uint32_t>(next)) != kUnreached) ++next;
    if (next == n) break;
    const auto base = static_cast<std::uint32_t>(next);
    search.add_source(base, static_cast<std::uint32_t>(s.bases.size()));
    s.bases.push_back(base);
    search.propagate(component_limit[component[base]]);  // never leaves the component
  }
  s.owner.resize(n);
  s.base_areas.assign(s.bases.size(), 0.0);
  for (std::size_t v = 0; v < n; ++v) {
    const std::uint32_t i = search.owner(static_cast<std::uint32_t>(v));
    s.owner[v] = i;
    s.base_areas[i] += vertex_areas[v];
  }
  return s;
}

}  // namespace topomatch
