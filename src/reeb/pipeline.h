#pragma once
// The whole of paper sections 3 and 4 in one call: a mesh in, an MRG out.
// load -> clean -> [fill small holes, denoise: options] -> resample -> the scalar function
// (short-cut edges, base vertices and mu; or the height of section 7) -> MRG.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "common/timer.h"
#include "mesh/mesh.h"
#include "reeb/mrg.h"
#include "reeb/params.h"

namespace topomatch {

/// The MRG parameters (recorded in the MRG) and how to run the pipeline
/// (not recorded: they do not change the result's meaning).
struct PipelineOptions : MrgParams {
  std::size_t max_resampled_vertices = 4'000'000;  ///< bound on resampling work
  bool keep_parts = true;                          ///< keep per-vertex mu_n and finest T-set triangles
  /// Called on the calling thread as each stage starts ("load", "clean",
  /// "denoise", "resample", "shortcut", "mu", "mrg"), for progress display.
  std::function<void(const std::string& stage)> on_stage;
};

/// The MRG parameters recorded in an Mrg built with these options: the
/// MrgParams part, with resample_factor 0 when resampling is off and
/// shortcut_edges false for the height function (which uses none).
MrgParams mrg_params(const PipelineOptions& options);

/// Pipeline options that reproduce `params` (mrg_params of the result equals
/// params; keep_parts off). Throws InputError if no options do.
PipelineOptions pipeline_options_for(const MrgParams& params);

/// Where the input mesh's vertices and triangles went in PipelineResult::mesh,
/// so that results on that mesh can be put back on the input (api/parts.h).
/// Cleaning welds, drops and renumbers (mesh/clean.h); resampling keeps the
/// vertices and splits triangles (mesh/resample.h); denoising moves vertices
/// only. "Cleaned triangle" is the index into the cleaned mesh's triangles.
struct InputMap {
  /// Input vertex i became mesh vertex vertices[i], or kDropped (unreferenced).
  std::vector<std::uint32_t> vertices;
  /// Input triangle t became cleaned triangle triangles[t] (a repeat: the
  /// kept copy), or kDropped (degenerate).
  std::vector<std::uint32_t> triangles;
  /// Mesh triangle k lies in cleaned triangle sources[k].
  std::vector<std::uint32_t> sources;
  std::uint32_t cleaned_triangles = 0;  ///< triangle count of the cleaned mesh
};

/// An MRG with the mesh it was built on (cleaned and resampled, the mesh whose
/// vertices Mrg::vertex_mu_n and triangles Mrg::part_triangles refer to).
struct PipelineResult {
  Mrg mrg;
  TriMesh mesh;
  StageTimes times;  ///< load, clean, resample, shortcut, bases+mu, mrg
  InputMap input;    ///< filled with keep_parts, empty otherwise
};

/// Builds the MRG of an already loaded mesh. Throws InputError if the mesh has
/// no usable triangle after cleaning, if its estimated build memory
/// (estimated_build_bytes, after cleaning and after resampling) exceeds
/// input_limits().max_build_memory (--max-build-memory), or if a parameter is
/// outside its range (check_mrg_params, reeb/params.h).
/// With denoise > 0 the MRG and PipelineResult::mesh describe the denoised
/// (then resampled) mesh; MeshStats::area stays the cleaned mesh's.
PipelineResult build_mrg_from_mesh(const TriMesh& raw, const PipelineOptions& options = {});

/// Loads `path` (any supported format, optionally .gz) and builds its MRG.
/// Throws InputError naming the file on any problem with it.
PipelineResult build_mrg_from_file(const std::filesystem::path& path, const PipelineOptions& options = {});

}  // namespace topomatch
