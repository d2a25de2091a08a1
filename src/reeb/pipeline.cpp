#include "reeb/pipeline.h"

#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "common/error.h"
#include "common/limits.h"
#include "geodesic/mu.h"
#include "mesh/clean.h"
#include "mesh/components.h"
#include "mesh/height.h"
#include "mesh/holes.h"
#include "mesh/io.h"
#include "mesh/resample.h"
#include "mesh/shortcut.h"
#include "mesh/smooth.h"
#include "reeb/area_bins.h"
#include "reeb/build.h"

namespace topomatch {

MrgParams mrg_params(const PipelineOptions& options) {
  MrgParams p = options;
  if (!p.resample) p.resample_factor = 0.0;
  if (p.scalar_function == ScalarFunction::height) p.shortcut_edges = false;  // only mu's distances use them
  return p;
}

PipelineOptions pipeline_options_for(const MrgParams& params) {
  PipelineOptions po;
  static_cast<MrgParams&>(po) = params;
  po.keep_parts = false;
  if (!(mrg_params(po) == params))
    throw InputError("MRG parameters that this version's pipeline options cannot reproduce");
  return po;
}

namespace {

void drop_parts(Mrg& mrg) {
  std::vector<double>().swap(mrg.vertex_mu_n);
  std::vector<std::uint32_t>().swap(mrg.part_offsets);
  std::vector<std::uint32_t>().swap(mrg.part_triangles);
}

// The memory budget of one build (--max-build-memory), checked before each
// stage whose cost grows with the mesh.
void check_budget(const TriMesh& mesh, const char* stage) {
  const std::uint64_t budget = input_limits().max_build_memory;
  const std::uint64_t need = estimated_build_bytes(mesh.vertex_count(), mesh.triangle_count());
  if (need > budget)
    throw InputError(
        fmt::format("{} vertices and {} triangles {} need about {} to build, over the budget of {} "
                    "(--max-build-memory)",
                    mesh.vertex_count(), mesh.triangle_count(), stage, format_bytes(need), format_bytes(budget)));
}

// The chosen scalar function on every vertex, normalised to [0, 1] (section 3
// and 4.1 for mu, section 7 for height), with the statistics it yields.
std::vector<double> scalar_values(const TriMesh& mesh, const PipelineOptions& options, MeshStats& stats,
                                  StageTimes& times, Stopwatch& watch) {
  const auto stage = [&](const char* name) {
    if (options.on_stage) options.on_stage(name);
  };
  if (options.scalar_function == ScalarFunction::height) {
    stage("height");
    stats.components = connected_components(mesh).count;
    std::vector<double> height = height_function(mesh, options.height_axis);
    times.add("height", watch.lap());
    return height;
  }
  stage("shortcut");
  std::vector<WeightedEdge> shortcuts;
  if (options.shortcut_edges) shortcuts = shortcut_edges(mesh);
  stats.shortcut_edges = shortcuts.size();
  times.add("shortcut", watch.lap());

  stage("mu");
  MuOptions mu_options;
  mu_options.base_radius_factor = options.base_radius_factor;
  MuResult mu = compute_mu(mesh, shortcuts, mu_options);
  stats.base_vertices = mu.bases.size();
  stats.components = mu.components;
  times.add("mu", watch.lap());
  return std::move(mu.mu_n);
}

PipelineResult build(const TriMesh& raw, const PipelineOptions& options, StageTimes times) {
  check_mrg_params(options);
  Stopwatch watch;
  PipelineResult result;
  MeshStats stats;  // written into the MRG once, at the end
  const auto stage = [&](const char* name) {
    if (options.on_stage) options.on_stage(name);
  };

  stage("clean");
  CleanResult cleaned = clean_mesh(raw);
  if (cleaned.mesh.triangles.empty()) throw InputError("mesh has no triangle of non-zero area");
  stats.vertices = cleaned.mesh.vertex_count();
  stats.triangles = cleaned.mesh.triangle_count();
  stats.welded_vertices = cleaned.welded_vertices;
  stats.dropped_triangles = cleaned.dropped_triangles;
  stats.area = surface_area(cleaned.mesh);
  times.add("clean", watch.lap());
  check_budget(cleaned.mesh, "after cleaning");

  if (options.keep_parts) {
    result.input.vertices = std::move(cleaned.vertex_map);
    result.input.triangles = std::move(cleaned.triangle_map);
    result.input.cleaned_triangles = static_cast<std::uint32_t>(cleaned.mesh.triangle_count());
  }
  TriMesh mesh = std::move(cleaned.mesh);
  double area = stats.area;
  if (options.fill_holes > 0 && fill_small_holes(mesh, options.fill_holes * stats.area).filled > 0) {
    area = surface_area(mesh);  // r of the closed surface
    if (options.keep_parts) result.input.cleaned_triangles = static_cast<std::uint32_t>(mesh.triangle_count());
  }
  double radius = std::sqrt(options.base_radius_factor * area);
  if (options.denoise > 0) {
    stage("denoise");
    SmoothOptions smooth_options;
    smooth_options.scale = options.denoise * radius;
    mesh = smooth_mesh(mesh, smooth_options).mesh;
    radius = std::sqrt(options.base_radius_factor * surface_area(mesh));
    times.add("denoise", watch.lap());
  }
  if (options.resample) {
    stage("resample");
    ResampleOptions resample_options;
    resample_options.max_edge_length = options.resample_factor * radius;
    resample_options.max_vertices = std::max<std::size_t>(options.max_resampled_vertices, mesh.vertex_count());
    resample_options.track_sources = options.keep_parts;
    ResampleResult resampled = resample(mesh, resample_options);
    mesh = std::move(resampled.mesh);
    result.input.sources = std::move(resampled.sources);
  } else if (options.keep_parts) {
    result.input.sources.resize(mesh.triangle_count());
    std::iota(result.input.sources.begin(), result.input.sources.end(), std::uint32_t{0});
  }
  stats.vertices_resampled = mesh.vertex_count();
  times.add("resample", watch.lap());
  check_budget(mesh, "after resampling");

  const std::vector<double> values = scalar_values(mesh, options, stats, times, watch);

  stage("mrg");
  MrgOptions mrg_options;
  mrg_options.rnum = options.rnum;
  mrg_options.keep_parts = options.keep_parts || options.area_bins > 0;  // the bins need the parts
  result.mrg = build_mrg(mesh, values, mrg_options);
  if (options.area_bins > 0) add_curvature_area_bins(result.mrg, mesh, options.area_bins);
  if (!options.keep_parts) drop_parts(result.mrg);
  result.mrg.stats = stats;
  result.mrg.params = mrg_params(options);
  times.add("mrg", watch.lap());

  result.mesh = std::move(mesh);
  result.times = std::move(times);
  return result;
}

}  // namespace

PipelineResult build_mrg_from_mesh(const TriMesh& raw, const PipelineOptions& options) {
  return build(raw, options, {});
}

PipelineResult build_mrg_from_file(const std::filesystem::path& path, const PipelineOptions& options) {
  Stopwatch watch;
  if (options.on_stage) options.on_stage("load");
  TriMesh raw = load_mesh(path);
  StageTimes times;
  times.add("load", watch.lap());
  try {
    return build(raw, options, std::move(times));
  } catch (const InputError& e) {
    throw InputError(path.string() + ": " + e.what());
  }
}

}  // namespace topomatch
