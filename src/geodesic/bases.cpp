#include "geodesic/bases.h"

#include <cassert>

#include "geodesic/dijkstra.h"

namespace topomatch {

BaseSelection select_bases(const GeodesicGraph& graph, std::span<const double> vertex_areas,
                           std::span<const std::uint32_t> component, std::span<const std::uint64_t> component_limit,
                           std::span<const std::uint32_t> scan_order) {
  const std::size_t n = graph.vertex_count();
  assert(vertex_areas.size() == n && component.size() == n && (scan_order.empty() || scan_order.size() == n));
  auto at = [&](std::size_t k) { return scan_order.empty() ? static_cast<std::uint32_t>(k) : scan_order[k]; };
  BaseSelection s;
  Dijkstra search(graph);
  std::size_t next = 0;  // every vertex before position `next` of the scan is reached
  for (;;) {
    while (next < n && search.distance(at(next)) != kUnreached) ++next;
    if (next == n) break;
    const std::uint32_t base = at(next);
    search.add_source(base, static_cast<std::uint32_t>(s.bases.size()));
    s.bases.push_back(base);
    search.propagate(component_limit[component[base]]);  // never leaves the component
  }
  s.owner.resize(n);
  s.base_areas.assign(s.bases.size(), 0.0);
  for (std::size_t v = 0; v < n; ++v) s.owner[v] = search.owner(static_cast<std::uint32_t>(v));
  for (std::size_t k = 0; k < n; ++k) s.base_areas[s.owner[at(k)]] += vertex_areas[at(k)];
  return s;
}

}  // namespace topomatch
