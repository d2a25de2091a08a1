#pragma once
// The whole of paper sections 3 and 4 in one call: a mesh in, an MRG out.
// load -> clean -> [denoise, an option] -> resample -> short-cut edges ->
// base vertices and mu -> MRG.

#include <cstdint>
#include <filesystem>

#include "common/timer.h"
#include "mesh/mesh.h"
#include "reeb/mrg.h"

namespace topomatch {

/// Every parameter of MRG construction; defaults are the paper's configuration.
struct PipelineOptions {
  std::uint32_t rnum = 7;              ///< resolution number (section 6): K = 2^(rnum-1) ranges
  double base_radius_factor = 0.005;   ///< r = sqrt(factor * area(S)) (section 4.1)
  /// Denoising before resampling (not in the paper, 0 = off): curvature flow
  /// with length scale denoise * r (mesh/smooth.h, docs/preprocessing.md).
  double denoise = 0.0;
  bool resample = true;                ///< split edges longer than p (section 4.1, Figure 5)
  double resample_factor = 0.25;       ///< p = resample_factor * r (docs/preprocessing.md)
  std::size_t max_resampled_vertices = 4'000'000;  ///< bound on resampling work
  bool shortcut_edges = true;          ///< Figure 6
  bool keep_parts = true;              ///< keep per-vertex mu_n and finest T-set triangles
  /// Section 7 (not in the paper's experiments): split a(m) by this many
  /// bins of scaled mean curvature (reeb/area_bins.h); 0 = off, at most max_area_bins.
  std::uint32_t area_bins = 0;
};

/// The MRG parameters recorded in an Mrg built with these options.
MrgParams mrg_params(const PipelineOptions& options);

/// Pipeline options that reproduce `params` (the inverse of mrg_params:
/// mrg_params of the result equals params; other options at their defaults,
/// keep_parts off). Throws InputError if no options do.
PipelineOptions pipeline_options_for(const MrgParams& params);

/// An MRG with the mesh it was built on (cleaned and resampled, the mesh whose
/// vertices Mrg::vertex_mu_n and triangles Mrg::part_triangles refer to).
struct PipelineResult {
  Mrg mrg;
  TriMesh mesh;
  StageTimes times;  ///< load, clean, resample, shortcut, bases+mu, mrg
};

/// Builds the MRG of an already loaded mesh. Throws InputError if the mesh has
/// no usable triangle after cleaning, if its estimated build memory
/// (estimated_build_bytes, after cleaning and after resampling) exceeds
/// input_limits().max_build_memory (--max-build-memory), or if an option is out of range (rnum
/// not in [1, 16], base radius factor not > 0, denoise negative or not finite).
/// With denoise > 0 the MRG and PipelineResult::mesh describe the denoised
/// (then resampled) mesh; MeshStats::area stays the cleaned mesh's.
PipelineResult build_mrg_from_mesh(const TriMesh& raw, const PipelineOptions& options = {});

/// Loads `path` (any supported format, optionally .gz) and builds its MRG.
/// Throws InputError naming the file on any problem with it.
PipelineResult build_mrg_from_file(const std::filesystem::path& path, const PipelineOptions& options = {});

}  // namespace topomatch
