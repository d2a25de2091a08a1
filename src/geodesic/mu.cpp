#include "geodesic/mu.h"

#include <fmt/format.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "geodesic/bases.h"
#include "geodesic/dijkstra.h"

namespace topomatch {
namespace {

// Bases per chunk. Fixed, so the order of floating-point additions (within a
// chunk in base order, then chunks in chunk order) never depends on threads.
constexpr std::size_t kBasesPerChunk = 8;

// One chunk's partial sums: dense values, plus the list of vertices touched,
// so merging and resetting cost what the searches reached, not V.
struct ChunkSums {
  std::vector<double> sum;
  std::vector<std::uint8_t> touched_flag;
  std::vector<std::uint32_t> touched;
};

std::uint64_t radius_in_units(const GeodesicGraph& graph, double radius) {
  const double steps = std::ceil(radius / graph.unit);
  if (!(steps < 1.8e19)) return kNoLimit;
  return static_cast<std::uint64_t>(steps);
}

}  // namespace

MuResult compute_mu(const TriMesh& mesh, std::span<const WeightedEdge> extra_edges, const MuOptions& options) {
  if (mesh.vertex_count() == 0 || mesh.triangle_count() == 0)
    throw InputError(fmt::format("mesh: empty ({} vertices, {} triangles): mu needs a surface", mesh.vertex_count(),
                                 mesh.triangle_count()));
  const GeodesicGraph graph = build_geodesic_graph(mesh, extra_edges);  // validates indices first
  const std::vector<double> areas = vertex_areas(mesh);
  return compute_mu(graph, areas, options);
}

MuResult compute_mu(const GeodesicGraph& graph, std::span<const double> vertex_areas, const MuOptions& options) {
  const std::size_t n = graph.vertex_count();
  if (n == 0) throw InputError("mesh: empty (0 vertices): mu needs a surface");
  if (vertex_areas.size() != n)
    throw InputError(fmt::format("mu: {} vertex areas for {} vertices", vertex_areas.size(), n));
  if (!(options.base_radius_factor > 0) || !std::isfinite(options.base_radius_factor))
    throw InputError(fmt::format("mu: base radius factor {} must be finite and > 0", options.base_radius_factor));

  MuResult result;
  Components comps = connected_components(graph);
  std::vector<double> component_area(comps.count, 0.0);
  for (std::size_t v = 0; v < n; ++v) {
    if (!(vertex_areas[v] >= 0) || !std::isfinite(vertex_areas[v]))
      throw InputError(fmt::format("mu: vertex {} has invalid area {}", v, vertex_areas[v]));
    component_area[comps.component[v]] += vertex_areas[v];
  }
  std::vector<std::uint64_t> limits(comps.count);
  result.component_radius.resize(comps.count);
  std::uint32_t largest = 0;
  for (std::uint32_t c = 0; c < comps.count; ++c) {
    result.component_radius[c] = std::sqrt(options.base_radius_factor * component_area[c]);
    limits[c] = radius_in_units(graph, result.component_radius[c]);
    if (component_area[c] > component_area[largest]) largest = c;
  }
  result.radius = result.component_radius[largest];
  result.components = comps.count;
  {
    BaseSelection sel = select_bases(graph, vertex_areas, comps.component, limits);
    result.bases = std::move(sel.bases);
    result.base_areas = std::move(sel.base_areas);
  }

  // Bases of zero area add exactly +0.0 to every sum: their searches are skipped.
  std::vector<std::uint32_t> active;
  for (std::uint32_t i = 0; i < result.bases.size(); ++i)
    if (result.base_areas[i] > 0) active.push_back(i);
  const std::size_t chunks = (active.size() + kBasesPerChunk - 1) / kBasesPerChunk;

  // Chunks are computed a group at a time, into as many buffers as the group
  // has chunks; the group size only affects scheduling, never the result.
  const std::size_t threads = static_cast<std::size_t>(std::max(1, tbb::this_task_arena::max_concurrency()));
  const std::size_t group = std::max<std::size_t>(1, std::min(chunks, 2 * threads));
  std::vector<ChunkSums> slots(group);
  tbb::enumerable_thread_specific<Dijkstra> searches([&graph] { return Dijkstra(graph); });

  std::vector<double>& mu = result.mu;
  mu.assign(n, 0.0);
  for (std::size_t first = 0; first < chunks; first += group) {
    const std::size_t last = std::min(chunks, first + group);
    tbb::parallel_for(first, last, [&](std::size_t c) {
      ChunkSums& s = slots[c - first];
      if (s.sum.empty()) {
        s.sum.assign(n, 0.0);
        s.touched_flag.assign(n, 0);
      }
      Dijkstra& search = searches.local();
      const std::size_t end = std::min(active.size(), (c + 1) * kBasesPerChunk);
      for (std::size_t k = c * kBasesPerChunk; k < end; ++k) {
        const std::uint32_t i = active[k];
        const double a = result.base_areas[i];
        search.run(result.bases[i]);
        for (std::uint32_t v : search.reached()) {
          if (!s.touched_flag[v]) {
            s.touched_flag[v] = 1;
            s.touched.push_back(v);
          }
          s.sum[v] += static_cast<double>(search.distance(v)) * a;
        }
      }
    });
    for (std::size_t c = first; c < last; ++c) {  // chunk order
      ChunkSums& s = slots[c - first];
      for (std::uint32_t v : s.touched) {
        mu[v] += s.sum[v];
        s.sum[v] = 0.0;
        s.touched_flag[v] = 0;
      }
      s.touched.clear();
    }
  }
  for (double& m : mu) m *= graph.unit;

  // Normalise each component by its own min and max (section 3).
  std::vector<double> lo(comps.count, std::numeric_limits<double>::infinity());
  std::vector<double> hi(comps.count, 0.0);
  for (std::size_t v = 0; v < n; ++v) {
    const std::uint32_t c = comps.component[v];
    lo[c] = std::min(lo[c], mu[v]);
    hi[c] = std::max(hi[c], mu[v]);
  }
  result.mu_n.resize(n);
  for (std::size_t v = 0; v < n; ++v) {
    const std::uint32_t c = comps.component[v];
    result.mu_n[v] = hi[c] > 0 ? (mu[v] - lo[c]) / hi[c] : 0.0;
  }
  result.component = std::move(comps.component);
  return result;
}

}  // namespace topomatch
